/* test_compare_images.c — `scanlit compare A B` on two image files, and
 * the heat map `--diff` writes: each pixel of a known difference has the
 * colour of the legend's swatch for it, --amplify changes both, a 1-LSB
 * difference is visible at the default, and a bad pair of images is one
 * line and no image. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "scanlit/metrics.h"

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif
#define W 40
#define H 30
#define TMP "out/test-tmp/"

static char err_text[4096];

static int run(const char *args)
{
    char cmd[1024], *e;
    int st;
    tu_tmp_path("x");
    snprintf(cmd, sizeof cmd, "%s/scanlit %s >" TMP "ci_out.txt 2>" TMP "ci_err.txt", SL_BUILD_DIR, args);
    st = system(cmd);
    e = tu_read_file(TMP "ci_err.txt", NULL);
    snprintf(err_text, sizeof err_text, "%s", e ? e : "");
    free(e);
    assert_true(st != -1 && WIFEXITED(st));
    return WEXITSTATUS(st);
}

/* A: grey 100 everywhere.  B: the same in columns 0-9, red +1 in 10-19,
 * green +4 in 20-29, blue +64 in 30-39. */
static void write_pair(void)
{
    static uint8_t a[3 * W * H], b[3 * W * H];
    sl_error err;
    int x, y;
    tu_tmp_path("x");
    memset(a, 100, sizeof a);
    memcpy(b, a, sizeof b);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            uint8_t *p = b + 3 * (y * W + x);
            if (x >= 30) p[2] += 64;
            else if (x >= 20) p[1] += 4;
            else if (x >= 10) p[0] += 1;
        }
    assert_int_equal(sl_image_write_ppm(TMP "ci_a.ppm", W, H, a, &err), SL_OK);
    assert_int_equal(sl_image_write_ppm(TMP "ci_b.ppm", W, H, b, &err), SL_OK);
}

typedef struct picture {
    int w, h;
    uint8_t *rgb;
} picture;

static picture read_diff(const char *path)
{
    picture p = {0, 0, NULL};
    sl_error err;
    assert_int_equal(sl_image_read(path, &p.w, &p.h, &p.rgb, &err), SL_OK);
    assert_true(p.w >= W && p.h > H); /* the map and, under it, the legend */
    return p;
}

static int same(const uint8_t *p, const uint8_t *q)
{
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
}

/* The colour the map gives a difference of d LSB at amplification k. */
static void ramp(int d, int k, uint8_t rgb[3])
{
    sl_heat_color(d * k > 255 ? 255 : d * k, rgb);
}

/* 1 when the legend (rows H..) holds a block of at least 12 x 10 pixels
 * of colour c: a swatch. */
static int legend_has(const picture *p, const uint8_t c[3])
{
    int x, y, i, j;
    for (y = H; y + 10 <= p->h; y++)
        for (x = 0; x + 12 <= p->w; x++) {
            int ok = 1;
            for (j = 0; j < 10 && ok; j++)
                for (i = 0; i < 12 && ok; i++)
                    ok = same(p->rgb + 3 * ((y + j) * p->w + x + i), c);
            if (ok)
                return 1;
        }
    return 0;
}

/* The map's pixel in the middle of column band `band` (0..3). */
static const uint8_t *band_pixel(const picture *p, int band)
{
    return p->rgb + 3 * ((H / 2) * p->w + band * 10 + 5);
}

static void check_bands(const picture *p, int k)
{
    static const int d[4] = {0, 1, 4, 64};
    int i;
    for (i = 0; i < 4; i++) {
        uint8_t want[3];
        ramp(d[i], k, want);
        assert_true(same(band_pixel(p, i), want));
        assert_true(legend_has(p, want));
    }
}

static void test_heat_map_colours_match_the_legend(void **state)
{
    picture p;
    char *out;
    uint8_t black[3], one[3];
    (void)state;
    write_pair();
    remove(TMP "ci_d.ppm");
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --diff " TMP "ci_d.ppm"), 0);
    out = tu_read_file(TMP "ci_out.txt", NULL);
    assert_non_null(out);
    assert_non_null(strstr(out, "coverage_mismatch=0 "));
    assert_non_null(strstr(out, " max=64 "));
    free(out);
    p = read_diff(TMP "ci_d.ppm");
    check_bands(&p, 32);
    /* at the default, 1 LSB stands out from 0 LSB */
    ramp(0, 32, black);
    ramp(1, 32, one);
    assert_true(abs(one[0] - black[0]) + abs(one[1] - black[1]) + abs(one[2] - black[2]) >= 96);
    free(p.rgb);
}

static void test_amplify_changes_the_colours(void **state)
{
    picture p;
    uint8_t at32[3], at4[3];
    (void)state;
    write_pair();
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --amplify 4 --diff " TMP "ci_d4.ppm"), 0);
    p = read_diff(TMP "ci_d4.ppm");
    check_bands(&p, 4);
    ramp(1, 32, at32);
    ramp(1, 4, at4);
    assert_false(same(at32, at4));
    assert_true(same(band_pixel(&p, 1), at4));
    free(p.rgb);
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --amplify 0"), 2);
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --amplify 2.5"), 2);
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --amplify 256"), 2);
}

/* The limits hold for images as for scenes. */
static void test_image_limits(void **state)
{
    (void)state;
    write_pair();
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --max-diff 64"), 0);
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --max-diff 63"), 1);
    assert_non_null(strstr(err_text, "outside tolerance"));
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_a.ppm --max-diff 0 --min-within1 100"), 0);
}

static int lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

/* Sizes that differ, a missing file, render options: one line each, the
 * exit status of bad input or of a usage error, and no diff image. */
static void test_bad_pairs(void **state)
{
    static uint8_t small[3 * 8 * 8];
    sl_error err;
    (void)state;
    write_pair();
    assert_int_equal(sl_image_write_ppm(TMP "ci_small.ppm", 8, 8, small, &err), SL_OK);
    remove(TMP "ci_bad.ppm");
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_small.ppm --diff " TMP "ci_bad.ppm"), 1);
    assert_int_equal(lines(err_text), 1);
    assert_non_null(strstr(err_text, "ci_small.ppm: 8x8 pixels, but "));
    assert_non_null(strstr(err_text, "40x30"));
    assert_false(tu_exists(TMP "ci_bad.ppm"));
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_nosuch.ppm --diff " TMP "ci_bad.ppm"), 1);
    assert_int_equal(lines(err_text), 1);
    assert_non_null(strstr(err_text, "ci_nosuch.ppm:"));
    assert_false(tu_exists(TMP "ci_bad.ppm"));
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --shading flat"), 2);
    assert_non_null(strstr(err_text, "scanlit compare: "));
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --against mesh"), 2);
    assert_int_equal(run("compare " TMP "ci_a.ppm models/sphere.scene"), 2);
    assert_non_null(strstr(err_text, "two images"));
}

/* A scene's map shows coverage: its legend has the magenta swatch. */
static void test_scene_legend_has_coverage(void **state)
{
    const uint8_t magenta[3] = {SL_HEAT_MISMATCH_R, SL_HEAT_MISMATCH_G, SL_HEAT_MISMATCH_B};
    picture p;
    (void)state;
    assert_int_equal(run("compare models/sphere.scene --size 48x40 --against mesh --diff "
                         TMP "ci_scene.ppm"), 0);
    p = read_diff(TMP "ci_scene.ppm");
    assert_true(legend_has(&p, magenta));
    free(p.rgb);
    write_pair();
    assert_int_equal(run("compare " TMP "ci_a.ppm " TMP "ci_b.ppm --diff " TMP "ci_d.ppm"), 0);
    p = read_diff(TMP "ci_d.ppm");
    assert_false(legend_has(&p, magenta));
    free(p.rgb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heat_map_colours_match_the_legend),
        cmocka_unit_test(test_amplify_changes_the_colours),
        cmocka_unit_test(test_image_limits),
        cmocka_unit_test(test_bad_pairs),
        cmocka_unit_test(test_scene_legend_has_coverage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
