/* test_gallery.c — the failure gallery's labels.  The font
 * (src/tools/font5x9.c, compiled in here: it is a part of the CLI and the
 * gallery, not of libscanlit): the small letters g j p q y reach below the
 * baseline, nothing else does, and a drawn line of text keeps within
 * FONT_HEIGHT rows.  And every case in models/stress/ says what it shows
 * (its "# shows:" line, the caption the gallery draws under its name). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "tools/font5x9.c"

#define W 64
#define H 32

/* The rows of a W x H image (white text on black, drawn at y = 4) that
 * have ink, as a bit mask of rows 0..FONT_HEIGHT-1 from the text's top. */
static unsigned ink_rows(const char *text)
{
    static uint8_t img[3 * W * H];
    const uint8_t white[3] = {255, 255, 255};
    unsigned rows = 0;
    int x, y;
    memset(img, 0, sizeof img);
    font_draw(img, W, H, 1, 4, text, white, 1);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            if (img[3 * (y * W + x)]) {
                assert_true(y >= 4 && y < 4 + FONT_HEIGHT);
                rows |= 1u << (y - 4);
            }
    return rows;
}

static void test_descenders(void **state)
{
    const unsigned below = ((1u << FONT_HEIGHT) - 1) & ~((1u << FONT_BASELINE) - 1);
    const char *all = "abcdefghijklmnopqrstuvwxyz0123456789-_.,:/()+=^*%'?<>#!";
    char one[2] = "x";
    (void)state;
    assert_int_equal(FONT_HEIGHT, 9);
    for (; *all; all++) {
        unsigned r;
        one[0] = *all;
        r = ink_rows(one);
        if (strchr("gjpqy,", *all))
            assert_true((r & below) != 0);
        else
            assert_int_equal(r & below, 0);
        /* every glyph but the space has ink above the baseline */
        assert_true((r & ((1u << FONT_BASELINE) - 1)) != 0);
    }
    /* the word that read "9ouraud": its g reaches below the baseline, its
     * bowl sits on it, as the other letters' do */
    assert_true((ink_rows("gouraud") & below) != 0);
    assert_int_equal(ink_rows("ouraud") & below, 0);
}

/* A g is no longer a 9: the two glyphs differ below the baseline. */
static void test_g_is_not_9(void **state)
{
    (void)state;
    assert_int_not_equal(ink_rows("g"), ink_rows("9"));
    assert_int_equal(font_width("phong", 2), 5 * FONT_ADVANCE * 2);
}

/* Each stress scene has one "# shows: ..." line, short enough to fit the
 * block of six 96-pixel thumbnails (the gallery's default) uncut. */
static void test_every_case_says_what_it_shows(void **state)
{
    DIR *d = opendir("models/stress");
    struct dirent *e;
    int cases = 0;
    (void)state;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL) {
        char path[512], *text, *at;
        size_t n = strlen(e->d_name), len;
        if (n < 7 || strcmp(e->d_name + n - 6, ".scene"))
            continue;
        snprintf(path, sizeof path, "models/stress/%s", e->d_name);
        text = tu_read_file(path, NULL);
        assert_non_null(text);
        at = strstr(text, "\n# shows: ");
        if (!at)
            fprintf(stderr, "%s: no '# shows:' line\n", path);
        assert_non_null(at);
        assert_null(strstr(at + 1, "\n# shows: "));
        len = strcspn(at + 10, "\n");
        assert_true(len >= 10 && len * FONT_ADVANCE <= 6 * 96 + 5 * 4);
        free(text);
        cases++;
    }
    closedir(d);
    assert_true(cases >= 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descenders),
        cmocka_unit_test(test_g_is_not_9),
        cmocka_unit_test(test_every_case_says_what_it_shows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
