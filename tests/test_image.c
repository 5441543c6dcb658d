/* test_image.c — PPM and PNG writing and reading (src/io/image.c, image_ppm.c, image_png.c).
 *
 * Round trips through both formats, extension dispatch, the atomic-write
 * promise (a failed write leaves an existing file byte-identical and no
 * temporary behind) and the readers' refusal of malformed files.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "scanlit/image.h"
#if defined(SL_HAVE_PNG) && SL_HAVE_PNG
#include <png.h>
#endif

/* A w x h image whose every byte depends on its position. */
static uint8_t *pattern(int w, int h)
{
    uint8_t *p = malloc((size_t)w * h * 3);
    int i;
    assert_non_null(p);
    for (i = 0; i < w * h * 3; i++)
        p[i] = (uint8_t)((i * 37 + (i / 3) * 11 + 5) & 0xff);
    return p;
}

static void put_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* Temporary files this process left in out/test-tmp ("*.tmp.<pid>*"). */
static int temp_files(void)
{
    DIR *d = opendir("out/test-tmp");
    struct dirent *e;
    char mark[32];
    int n = 0;
    assert_non_null(d);
    snprintf(mark, sizeof mark, ".tmp.%ld", (long)getpid());
    while ((e = readdir(d)) != NULL)
        n += strstr(e->d_name, mark) != NULL;
    closedir(d);
    return n;
}

static void round_trip(const char *name, int use_generic_writer)
{
    char path[512];
    uint8_t *img = pattern(7, 5), *back = NULL;
    int w = 0, h = 0;
    sl_error err;
    snprintf(path, sizeof path, "%s", tu_tmp_path(name));
    remove(path);
    if (use_generic_writer)
        assert_int_equal(sl_image_write(path, 7, 5, img, &err), SL_OK);
    else if (sl_path_has_ext(path, ".ppm"))
        assert_int_equal(sl_image_write_ppm(path, 7, 5, img, &err), SL_OK);
    else
        assert_int_equal(sl_image_write_png(path, 7, 5, img, &err), SL_OK);
    assert_int_equal(sl_image_read(path, &w, &h, &back, &err), SL_OK);
    assert_int_equal(w, 7);
    assert_int_equal(h, 5);
    assert_memory_equal(back, img, 7 * 5 * 3);
    assert_int_equal(temp_files(), 0);
    free(back);
    free(img);
}

static void test_ppm_round_trip(void **state)
{
    long n;
    char *bytes;
    (void)state;
    round_trip("rt.ppm", 0);
    round_trip("rt2.PPM", 1);
    bytes = tu_read_file(tu_tmp_path("rt.ppm"), &n);
    assert_non_null(bytes);
    assert_int_equal(n, 11 + 7 * 5 * 3);
    assert_memory_equal(bytes, "P6\n7 5\n255\n", 11);
    free(bytes);
}

static void test_png_round_trip(void **state)
{
    long n;
    char *bytes;
    (void)state;
    if (!sl_png_available()) {
        print_message("PNG support not built: PNG round trip skipped\n");
        skip();
    }
    round_trip("rt.png", 0);
    round_trip("rt2.Png", 1);
    bytes = tu_read_file(tu_tmp_path("rt.png"), &n);
    assert_non_null(bytes);
    assert_true(n > 8);
    assert_memory_equal(bytes, "\x89PNG\r\n\x1a\n", 8);
    free(bytes);
}

static void test_png_missing(void **state)
{
    uint8_t px[3] = { 1, 2, 3 }, *back = (uint8_t *)1;
    int w, h;
    sl_error err;
    (void)state;
    if (sl_png_available()) {
        print_message("PNG support built: the not-built messages are not reachable\n");
        skip();
    }
    assert_int_equal(sl_image_write_png(tu_tmp_path("no.png"), 1, 1, px, &err), SL_FAIL);
    assert_non_null(strstr(err.msg, "PNG support not built (rebuild with libpng)"));
    assert_int_equal(sl_image_read_png(tu_tmp_path("no.png"), &w, &h, &back, &err), SL_FAIL);
    assert_null(back);
}

static void test_path_has_ext(void **state)
{
    (void)state;
    assert_true(sl_path_has_ext("a/b.png", ".png"));
    assert_true(sl_path_has_ext("B.PnG", ".png"));
    assert_true(sl_path_has_ext(".ppm", ".PPM"));
    assert_false(sl_path_has_ext("b.png.txt", ".png"));
    assert_false(sl_path_has_ext("png", ".png"));
    assert_false(sl_path_has_ext("", ".png"));
    assert_false(sl_path_has_ext(NULL, ".png"));
}

static void test_unknown_extension(void **state)
{
    uint8_t px[3] = { 9, 8, 7 };
    char path[512];
    sl_error err;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("picture.bmp"));
    remove(path);
    assert_int_equal(sl_image_write(path, 1, 1, px, &err), SL_FAIL);
    assert_string_equal(err.file, path);
    assert_non_null(strstr(err.msg, ".png or .ppm"));
    assert_false(tu_exists(path));
    assert_int_equal(temp_files(), 0);
}

/* A failed write over an existing file leaves it as it was. */
static void check_untouched(const char *path, const char *before, long size)
{
    long n;
    char *now = tu_read_file(path, &n);
    assert_non_null(now);
    assert_int_equal(n, size);
    assert_memory_equal(now, before, (size_t)size);
    free(now);
    assert_int_equal(temp_files(), 0);
}

static void test_atomic_failures(void **state)
{
    static const char old[] = "precious bytes, not an image";
    uint8_t *img = pattern(4, 4);
    char path[600], dir[512];
    sl_error err;
    (void)state;
    /* bad extension over an existing file */
    snprintf(path, sizeof path, "%s", tu_tmp_path("keep.bmp"));
    put_file(path, old, sizeof old);
    assert_int_equal(sl_image_write(path, 4, 4, img, &err), SL_FAIL);
    check_untouched(path, old, sizeof old);
    /* invalid size over an existing file */
    snprintf(path, sizeof path, "%s", tu_tmp_path("keep.ppm"));
    put_file(path, old, sizeof old);
    assert_int_equal(sl_image_write(path, 0, 4, img, &err), SL_FAIL);
    assert_string_equal(err.file, path);
    check_untouched(path, old, sizeof old);
    /* into a folder that does not exist */
    snprintf(path, sizeof path, "%s", tu_tmp_path("no-such-dir/x.ppm"));
    assert_int_equal(sl_image_write(path, 4, 4, img, &err), SL_FAIL);
    assert_string_equal(err.file, path);
    assert_false(tu_exists(path));
    /* the body is written, the rename fails: the target is a folder */
    snprintf(dir, sizeof dir, "%s", tu_tmp_path("a-folder.ppm"));
    mkdir(dir, 0777);
    snprintf(path, sizeof path, "%s/inside", dir);
    put_file(path, old, sizeof old);
    assert_int_equal(sl_image_write(dir, 4, 4, img, &err), SL_FAIL);
    assert_string_equal(err.file, dir);
    check_untouched(path, old, sizeof old);
    free(img);
}

static void test_atomic_replace(void **state)
{
    uint8_t *img = pattern(3, 2), *back = NULL;
    char path[512];
    int w, h;
    sl_error err;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("replace.ppm"));
    put_file(path, "old", 3);
    assert_int_equal(sl_image_write(path, 3, 2, img, &err), SL_OK);
    assert_int_equal(sl_image_read_ppm(path, &w, &h, &back, &err), SL_OK);
    assert_memory_equal(back, img, 3 * 2 * 3);
    assert_int_equal(temp_files(), 0);
    free(back);
    free(img);
}

static void test_ppm_comments(void **state)
{
    static const char file[] = "P6\n# made by hand\n2 # width\n# height next\n1\n255\n"
                               "\x01\x02\x03\xfd\xfe\xff";
    uint8_t *back = NULL;
    int w = 0, h = 0;
    char path[512];
    sl_error err;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("comments.ppm"));
    put_file(path, file, sizeof file - 1);
    assert_int_equal(sl_image_read_ppm(path, &w, &h, &back, &err), SL_OK);
    assert_int_equal(w, 2);
    assert_int_equal(h, 1);
    assert_memory_equal(back, "\x01\x02\x03\xfd\xfe\xff", 6);
    free(back);
    /* a comment right after a number, no space between */
    put_file(path, "P6 1#w\n2#h\n255\n\x07\x08\x09\x0a\x0b\x0c", 21);
    assert_int_equal(sl_image_read_ppm(path, &w, &h, &back, &err), SL_OK);
    assert_int_equal(w, 1);
    assert_int_equal(h, 2);
    assert_memory_equal(back, "\x07\x08\x09\x0a\x0b\x0c", 6);
    free(back);
}

static void test_ppm_malformed(void **state)
{
    static const struct { const char *bytes; size_t n; const char *msg; } bad[] = {
        { "P5\n1 1\n255\n\x01", 12, "P6" },
        { "P3\n1 1\n255\n1 2 3\n", 17, "P6" },
        { "P6\n1\n", 5, "header" },
        { "P6\n1 1\n", 7, "header" },
        { "P6\nx 1\n255\n\x01\x02\x03", 14, "header" },
        { "P6\n1 1\n255", 10, "header" },
        { "P6\n1 1\n65535\n\x01\x02\x03\x04\x05\x06", 19, "maxval" },
        { "P6\n1 1\n15\n\x01\x02\x03", 13, "maxval" },
        { "P6\n0 1\n255\n", 11, "outside" },
        { "P6\n16385 1\n255\n", 15, "outside" },
        { "P6\n99999999999 1\n255\n", 21, "header" },
        { "P6\n2 2\n255\n\x01\x02\x03\x04\x05\x06\x07\x08\x09\x0a\x0b", 22, "truncated" },
        { "P6\n2 2\n255\n", 11, "truncated" },
        { "", 0, "P6" },
    };
    char path[512];
    size_t i;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("bad.ppm"));
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        uint8_t *back = (uint8_t *)1;
        int w, h;
        sl_error err;
        put_file(path, bad[i].bytes, bad[i].n);
        sl_error_clear(&err);
        assert_int_equal(sl_image_read_ppm(path, &w, &h, &back, &err), SL_FAIL);
        assert_null(back);
        assert_string_equal(err.file, path);
        if (!strstr(err.msg, bad[i].msg))
            fail_msg("case %d: message '%s' lacks '%s'", (int)i, err.msg, bad[i].msg);
    }
}

static void test_read_dispatch(void **state)
{
    uint8_t *back = (uint8_t *)1;
    char path[512];
    int w, h;
    sl_error err;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("text.png"));
    put_file(path, "hello, world", 12);
    assert_int_equal(sl_image_read(path, &w, &h, &back, &err), SL_FAIL);
    assert_string_equal(err.file, path);
    assert_null(back);
    snprintf(path, sizeof path, "%s", tu_tmp_path("absent.ppm"));
    remove(path);
    assert_int_equal(sl_image_read(path, &w, &h, &back, &err), SL_FAIL);
    assert_string_equal(err.file, path);
    assert_non_null(strstr(err.msg, "cannot open"));
}

#if defined(SL_HAVE_PNG) && SL_HAVE_PNG
/* Writes a PNG of any type through libpng directly. */
static void write_raw_png(const char *path, png_uint_32 w, png_uint_32 h, int depth, int type,
                          const uint8_t *rows, size_t rowbytes)
{
    FILE *f = fopen(path, "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    png_uint_32 y;
    assert_non_null(f);
    if (setjmp(png_jmpbuf(png)))
        fail_msg("libpng failed writing %s", path);
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, depth, type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < h; y++)
        png_write_row(png, rows + y * rowbytes);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    fclose(f);
}
#endif

static void test_png_conversions_and_limits(void **state)
{
#if defined(SL_HAVE_PNG) && SL_HAVE_PNG
    /* 16-bit grey + alpha: (grey, alpha) big-endian pairs */
    static const uint8_t ga16[] = { 0x12, 0x00, 0xff, 0xff, 0xab, 0x00, 0x00, 0x00 };
    uint8_t *wide = calloc(20000, 1), *back = NULL;
    char path[512];
    long n;
    char *bytes;
    int w = 0, h = 0;
    sl_error err;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("ga16.png"));
    write_raw_png(path, 2, 1, 16, PNG_COLOR_TYPE_GRAY_ALPHA, ga16, sizeof ga16);
    assert_int_equal(sl_image_read_png(path, &w, &h, &back, &err), SL_OK);
    assert_int_equal(w, 2);
    assert_int_equal(h, 1);
    assert_memory_equal(back, "\x12\x12\x12\xab\xab\xab", 6);
    free(back);
    back = (uint8_t *)1;
    /* wider than 16384 */
    assert_non_null(wide);
    snprintf(path, sizeof path, "%s", tu_tmp_path("wide.png"));
    write_raw_png(path, 20000, 1, 8, PNG_COLOR_TYPE_GRAY, wide, 20000);
    free(wide);
    assert_int_equal(sl_image_read_png(path, &w, &h, &back, &err), SL_FAIL);
    assert_null(back);
    assert_string_equal(err.file, path);
    /* truncated */
    back = (uint8_t *)1;
    round_trip("whole.png", 0);
    bytes = tu_read_file(tu_tmp_path("whole.png"), &n);
    assert_non_null(bytes);
    snprintf(path, sizeof path, "%s", tu_tmp_path("cut.png"));
    put_file(path, bytes, (size_t)n / 2);
    free(bytes);
    assert_int_equal(sl_image_read(path, &w, &h, &back, &err), SL_FAIL);
    assert_null(back);
    assert_string_equal(err.file, path);
#else
    (void)state;
    print_message("PNG support not built: PNG reader tests skipped\n");
    skip();
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ppm_round_trip),
        cmocka_unit_test(test_png_round_trip),
        cmocka_unit_test(test_png_missing),
        cmocka_unit_test(test_path_has_ext),
        cmocka_unit_test(test_unknown_extension),
        cmocka_unit_test(test_atomic_failures),
        cmocka_unit_test(test_atomic_replace),
        cmocka_unit_test(test_ppm_comments),
        cmocka_unit_test(test_ppm_malformed),
        cmocka_unit_test(test_read_dispatch),
        cmocka_unit_test(test_png_conversions_and_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
