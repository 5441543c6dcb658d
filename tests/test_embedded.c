/* test_embedded.c — what a firmware relies on: the pixel formats (RGB888,
 * RGB565, 8-bit gray) store the right values, 16-bit depth draws the same
 * canonical sphere as float depth, and a frame drawn in horizontal bands of
 * K rows, each in its own band-sized memory, equals the frame drawn whole,
 * bit for bit, for every scene in models/. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "pipeline.h"

/* A one-row framebuffer of n pixels in format f over buf. */
static sl_framebuffer row_fb(uint8_t *buf, int n, sl_pixel_format f)
{
    sl_framebuffer fb;
    memset(&fb, 0, sizeof fb);
    fb.full_width = n;
    fb.full_height = 1;
    fb.height = 1;
    fb.format = f;
    fb.color = buf;
    fb.stride = sl_pixel_bytes(f) * (size_t)n;
    return fb;
}

static unsigned load565(const uint8_t *p)
{
    return (unsigned)p[0] | (unsigned)p[1] << 8; /* little-endian */
}

static void test_pixel_bytes(void **state)
{
    (void)state;
    assert_int_equal(sl_pixel_bytes(SL_RGB888), 3);
    assert_int_equal(sl_pixel_bytes(SL_RGB565), 2);
    assert_int_equal(sl_pixel_bytes(SL_GRAY8), 1);
}

/* RGB565: red in bits 15..11, green 10..5, blue 4..0, stored low byte
 * first; each channel clamped to [0,1] and rounded to nearest. */
static void test_rgb565_layout(void **state)
{
    static const struct { float r, g, b; unsigned want; } cases[] = {
        {1, 0, 0, 0xF800}, {0, 1, 0, 0x07E0}, {0, 0, 1, 0x001F}, {1, 1, 1, 0xFFFF},
        {0, 0, 0, 0x0000}, {0.5f, 0.5f, 0.5f, 0x8410}, /* 16, 32, 16 */
        {2, -1, 0.5f, 0xF810},                          /* clamped: 31, 0, 16 */
        {1.0f / 31, 1.0f / 63, 30.0f / 31, 0x083E},     /* 1, 1, 30 */
    };
    uint8_t buf[2 * 4];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sl_framebuffer fb = row_fb(buf, 4, SL_RGB565);
        memset(buf, 0xAA, sizeof buf);
        sl_fb_store(&fb, 2, 0, sl_v3(cases[i].r, cases[i].g, cases[i].b));
        assert_int_equal(load565(buf + 4), cases[i].want);
        assert_int_equal(buf[4], cases[i].want & 0xff);
        assert_int_equal(load565(buf + 2), 0xAAAA); /* neighbours untouched */
        assert_int_equal(load565(buf + 6), 0xAAAA);
    }
    { /* NaN stores 0 */
        sl_framebuffer fb = row_fb(buf, 4, SL_RGB565);
        sl_fb_store(&fb, 0, 0, sl_v3(NAN, NAN, NAN));
        assert_int_equal(load565(buf), 0);
    }
}

/* Every 5- and 6-bit level v survives the trip v/max -> stored -> v. */
static void test_rgb565_levels_round_trip(void **state)
{
    uint8_t buf[2];
    unsigned v;
    (void)state;
    for (v = 0; v < 64; v++) {
        sl_framebuffer fb = row_fb(buf, 1, SL_RGB565);
        float c5 = (float)(v & 31) / 31.0f, c6 = (float)v / 63.0f;
        sl_fb_store(&fb, 0, 0, sl_v3(c5, c6, c5));
        assert_int_equal(load565(buf) >> 11, v & 31);
        assert_int_equal((load565(buf) >> 5) & 63, v);
        assert_int_equal(load565(buf) & 31, v & 31);
    }
}

/* 8-bit gray is Rec. 601 luma 0.299 R + 0.587 G + 0.114 B, rounded. */
static void test_gray8_luma(void **state)
{
    static const struct { float r, g, b; int want; } cases[] = {
        {1, 0, 0, 76},  /* 76.245 */
        {0, 1, 0, 150}, /* 149.685 */
        {0, 0, 1, 29},  /* 29.07 */
        {1, 1, 1, 255}, {0, 0, 0, 0},
        {0.5f, 0.5f, 0.5f, 128},         /* 127.5 rounds up */
        {0.2f, 0.4f, 0.6f, 93},          /* 92.565 */
        {3, 3, 3, 255},                  /* clamped */
    };
    uint8_t buf[3];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sl_framebuffer fb = row_fb(buf, 3, SL_GRAY8);
        memset(buf, 0xAA, sizeof buf);
        sl_fb_store(&fb, 1, 0, sl_v3(cases[i].r, cases[i].g, cases[i].b));
        assert_int_equal(buf[1], cases[i].want);
        assert_int_equal(buf[0], 0xAA);
        assert_int_equal(buf[2], 0xAA);
    }
}

static void test_rgb888_store(void **state)
{
    uint8_t buf[6];
    sl_framebuffer fb = row_fb(buf, 2, SL_RGB888);
    (void)state;
    memset(buf, 0xAA, sizeof buf);
    sl_fb_store(&fb, 1, 0, sl_v3(0.5f, 1.5f, -0.25f));
    assert_int_equal(buf[3], 128);
    assert_int_equal(buf[4], 255);
    assert_int_equal(buf[5], 0);
    assert_int_equal(buf[2], 0xAA);
}

/* Clearing stores the background in every pixel of every format and
 * leaves the bytes past each row's end (stride padding) alone. */
static void test_clear_formats_and_stride(void **state)
{
    enum { W = 5, H = 3, PAD = 3 };
    sl_pixel_format f;
    (void)state;
    for (f = SL_RGB888; f <= SL_GRAY8; f++) {
        size_t px = sl_pixel_bytes(f), stride = px * W + PAD;
        uint8_t buf[(3 * W + PAD) * H], one[3];
        uint16_t z16[W * H];
        sl_framebuffer fb, ref = row_fb(one, 1, f);
        int x, y;
        size_t k;
        sl_vec3 bg = sl_v3(0.2f, 0.6f, 0.9f);
        memset(buf, 0xAA, sizeof buf);
        fb = row_fb(buf, W, f);
        fb.full_height = fb.height = H;
        fb.stride = stride;
        fb.depth16 = z16;
        sl_framebuffer_clear(&fb, bg);
        sl_fb_store(&ref, 0, 0, bg);
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++)
                assert_memory_equal(buf + (size_t)y * stride + px * (size_t)x, one, px);
            for (k = px * W; k < stride && (size_t)y * stride + k < sizeof buf; k++)
                assert_int_equal(buf[(size_t)y * stride + k], 0xAA);
        }
        for (k = 0; k < W * H; k++)
            assert_int_equal(z16[k], 0xffff);
    }
}

/* Loads and builds a scene, optionally at another size. */
static void load_scene(sl_scene *s, const char *path, int w, int h)
{
    sl_error err;
    if (sl_scene_load(s, path, &err) != SL_OK)
        fail_msg("%s: %s", path, err.msg);
    if (w > 0) {
        s->width = w;
        s->height = h;
    }
    if (sl_scene_build(s, &err) != SL_OK)
        fail_msg("%s: %s", path, err.msg);
}

/* Renders the whole frame in format f, with float or 16-bit depth. */
static void render_whole(const sl_scene *s, sl_pixel_format f, int depth16, uint8_t *color)
{
    size_t n = (size_t)s->width * (size_t)s->height;
    size_t scratch_bytes = sl_scene_scratch_bytes(s);
    void *scratch = malloc(scratch_bytes ? scratch_bytes : 1);
    float *z = depth16 ? NULL : malloc(n * sizeof *z);
    uint16_t *z16 = depth16 ? malloc(n * sizeof *z16) : NULL;
    sl_framebuffer fb;
    sl_error err;
    sl_framebuffer_init(&fb, s->width, s->height, color, z);
    fb.format = f;
    fb.stride = sl_pixel_bytes(f) * (size_t)s->width;
    fb.depth16 = z16;
    assert_int_equal(sl_scene_render(s, &fb, scratch, scratch_bytes, NULL, &err), SL_OK);
    free(scratch);
    free(z);
    free(z16);
}

static const char *sphere_scene = "models/sphere.scene";

#define MAX_SCENES 256

/* Whether an 8-bit value v of channel c (c*255 rounded) admits the level
 * q of `levels` (c*levels rounded): c lies in [(v-0.5)/255, (v+0.5)/255]. */
static int level_consistent(int v, unsigned q, float levels)
{
    float lo = ((float)v - 0.5f) / 255.0f * levels, hi = ((float)v + 0.5f) / 255.0f * levels;
    float qlo = floorf(lo + 0.5f - 1e-3f), qhi = floorf(hi + 0.5f + 1e-3f);
    if (qlo < 0.0f)
        qlo = 0.0f;
    return (float)q >= qlo && (float)q <= qhi;
}

/* The canonical sphere in RGB565 and gray agrees with its RGB888 rendering
 * pixel by pixel, within the rounding of the 8-bit values. */
static void test_formats_agree_on_sphere(void **state)
{
    enum { W = 160, H = 120 };
    static uint8_t rgb[W * H * 3], c565[W * H * 2], gray[W * H];
    sl_scene s;
    int i, lit = 0;
    (void)state;
    load_scene(&s, sphere_scene, W, H);
    render_whole(&s, SL_RGB888, 0, rgb);
    render_whole(&s, SL_RGB565, 1, c565);
    render_whole(&s, SL_GRAY8, 1, gray);
    for (i = 0; i < W * H; i++) {
        const uint8_t *p = rgb + 3 * i;
        unsigned v = load565(c565 + 2 * i);
        float luma = 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2];
        if (!level_consistent(p[0], v >> 11, 31.0f) || !level_consistent(p[1], (v >> 5) & 63, 63.0f) ||
            !level_consistent(p[2], v & 31, 31.0f))
            fail_msg("pixel %d: rgb888 %d %d %d vs rgb565 %04x", i, p[0], p[1], p[2], v);
        if (!((float)gray[i] >= floorf(luma - 1e-3f) && (float)gray[i] <= floorf(luma + 1.0f + 1e-3f)))
            fail_msg("pixel %d: rgb888 %d %d %d (luma %.3f) vs gray %d", i, p[0], p[1], p[2],
                     (double)luma, gray[i]);
        lit += p[0] > 0;
    }
    assert_true(lit > W * H / 4); /* the sphere is there */
    sl_scene_release(&s);
}

/* Pixels where two RGB888 images differ. */
static long count_diff(const uint8_t *a, const uint8_t *b, size_t npix)
{
    long n = 0;
    size_t i;
    for (i = 0; i < npix; i++)
        n += memcmp(a + 3 * i, b + 3 * i, 3) != 0;
    return n;
}

/* 16-bit depth gives the canonical sphere exactly as float depth does,
 * culled or not (unculled, the back half must lose every depth test). */
static void test_depth16_canonical_sphere(void **state)
{
    sl_scene s;
    uint8_t *a, *b;
    int cull;
    size_t n;
    (void)state;
    load_scene(&s, sphere_scene, 0, 0);
    n = (size_t)s.width * (size_t)s.height;
    a = malloc(3 * n);
    b = malloc(3 * n);
    for (cull = 1; cull >= 0; cull--) {
        long d;
        s.opts.cull_back = cull;
        render_whole(&s, SL_RGB888, 0, a);
        render_whole(&s, SL_RGB888, 1, b);
        d = count_diff(a, b, n);
        if (d)
            tu_write_failure(cull ? "depth16_sphere" : "depth16_sphere_nocull", s.width, s.height,
                             b, a, NULL);
        assert_int_equal(d, 0);
    }
    free(a);
    free(b);
    sl_scene_release(&s);
}

/* Appends the .scene files under dir (and its subfolders) to names. */
static void find_scenes(const char *dir, char names[][256], int max, int *n, int depth)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    if (!d)
        return;
    while ((e = readdir(d)) && *n < max) {
        size_t len = strlen(e->d_name);
        char path[256];
        DIR *sub;
        if (e->d_name[0] == '.' || strlen(dir) + len + 2 > sizeof path)
            continue;
        memcpy(path, dir, strlen(dir));
        path[strlen(dir)] = '/';
        memcpy(path + strlen(dir) + 1, e->d_name, len + 1);
        if (len > 6 && !strcmp(e->d_name + len - 6, ".scene"))
            memcpy(names[(*n)++], path, strlen(path) + 1);
        else if (depth < 3 && (sub = opendir(path)) != NULL) {
            closedir(sub);
            find_scenes(path, names, max, n, depth + 1);
        }
    }
    closedir(d);
}

/* Every scene file under models/, sorted; returns how many (at most max). */
static int list_scenes(char names[][256], int max)
{
    int n = 0, i, j;
    find_scenes("models", names, max, &n, 0);
    for (i = 1; i < n; i++) /* insertion sort, for a stable order */
        for (j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            char t[256];
            memcpy(t, names[j], 256);
            memcpy(names[j], names[j - 1], 256);
            memcpy(names[j - 1], t, 256);
        }
    return n;
}

/* Where 16-bit depth differs from float depth on the other scenes: shown,
 * not asserted (quantized depth may resolve near-coplanar surfaces
 * differently). */
static void test_depth16_other_scenes(void **state)
{
    char names[MAX_SCENES][256];
    int i, n = list_scenes(names, MAX_SCENES);
    (void)state;
    assert_true(n > 0);
    for (i = 0; i < n; i++) {
        sl_scene s;
        size_t npix;
        uint8_t *a, *b;
        load_scene(&s, names[i], 0, 0);
        npix = (size_t)s.width * (size_t)s.height;
        a = malloc(3 * npix);
        b = malloc(3 * npix);
        render_whole(&s, SL_RGB888, 0, a);
        render_whole(&s, SL_RGB888, 1, b);
        print_message("depth16 vs float depth: %-26s %ld of %lu pixels differ\n", names[i],
                      count_diff(a, b, npix), (unsigned long)npix);
        free(a);
        free(b);
        sl_scene_release(&s);
    }
}

/* Renders s in bands of k rows, each into band-sized colour and depth
 * memory (then copied into `image`); scratch optional. */
static void render_bands(const sl_scene *s, int k, sl_pixel_format f, int depth16, int use_scratch,
                         uint8_t *image)
{
    size_t px = sl_pixel_bytes(f), row = px * (size_t)s->width;
    size_t scratch_bytes = use_scratch ? sl_scene_scratch_bytes(s) : 0;
    void *scratch = scratch_bytes ? malloc(scratch_bytes) : NULL;
    uint8_t *band = malloc(row * (size_t)k);
    float *z = malloc(sizeof(float) * (size_t)s->width * (size_t)k);
    uint16_t *z16 = malloc(sizeof(uint16_t) * (size_t)s->width * (size_t)k);
    int y0;
    for (y0 = 0; y0 < s->height; y0 += k) {
        sl_framebuffer fb;
        sl_error err;
        memset(band, 0x5A, row * (size_t)k); /* stale memory from the last band */
        memset(&fb, 0, sizeof fb);
        fb.full_width = s->width;
        fb.full_height = s->height;
        fb.y0 = y0;
        fb.height = y0 + k <= s->height ? k : s->height - y0;
        fb.format = f;
        fb.color = band;
        fb.stride = row;
        fb.depth = depth16 ? NULL : z;
        fb.depth16 = depth16 ? z16 : NULL;
        assert_int_equal(sl_scene_render(s, &fb, scratch, scratch_bytes, NULL, &err), SL_OK);
        memcpy(image + (size_t)y0 * row, band, row * (size_t)fb.height);
    }
    free(scratch);
    free(band);
    free(z);
    free(z16);
}

/* One scene: the whole frame against bands of several heights. */
static void check_bands(const char *path, sl_pixel_format f, int depth16, const int *ks, int nk)
{
    sl_scene s;
    size_t bytes;
    uint8_t *whole, *banded;
    int i;
    load_scene(&s, path, 0, 0);
    bytes = sl_pixel_bytes(f) * (size_t)s.width * (size_t)s.height;
    whole = malloc(bytes);
    banded = malloc(bytes);
    render_whole(&s, f, depth16, whole);
    for (i = 0; i < nk; i++) {
        int use_scratch = i % 2 == 0;
        memset(banded, 0, bytes);
        render_bands(&s, ks[i], f, depth16, use_scratch, banded);
        if (memcmp(whole, banded, bytes) != 0) {
            if (f == SL_RGB888)
                tu_write_failure("bands", s.width, s.height, banded, whole, NULL);
            fail_msg("%s: bands of %d rows (format %d, depth%s, scratch %d) differ from the whole "
                     "frame", path, ks[i], (int)f, depth16 ? "16" : " float", use_scratch);
        }
    }
    free(whole);
    free(banded);
    sl_scene_release(&s);
}

/* Every scene under models/, RGB888 with float depth: bands of 1 row, of a
 * height that does not divide the image, of 16 and of 64 rows. */
static void test_bands_every_scene(void **state)
{
    static const int ks[] = {1, 61, 16, 64};
    char names[MAX_SCENES][256];
    int i, n = list_scenes(names, MAX_SCENES);
    (void)state;
    assert_true(n >= 5);
    for (i = 0; i < n; i++)
        check_bands(names[i], SL_RGB888, 0, ks, 4);
}

/* The firmware's setting: RGB565 with 16-bit depth, and gray. */
static void test_bands_every_scene_rgb565_gray(void **state)
{
    static const int ks[] = {8, 30, 1};
    char names[MAX_SCENES][256];
    int i, n = list_scenes(names, MAX_SCENES);
    (void)state;
    for (i = 0; i < n; i++) {
        check_bands(names[i], SL_RGB565, 1, ks, 3);
        check_bands(names[i], SL_GRAY8, 1, ks, 2);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pixel_bytes),
        cmocka_unit_test(test_rgb565_layout),
        cmocka_unit_test(test_rgb565_levels_round_trip),
        cmocka_unit_test(test_gray8_luma),
        cmocka_unit_test(test_rgb888_store),
        cmocka_unit_test(test_clear_formats_and_stride),
        cmocka_unit_test(test_formats_agree_on_sphere),
        cmocka_unit_test(test_depth16_canonical_sphere),
        cmocka_unit_test(test_depth16_other_scenes),
        cmocka_unit_test(test_bands_every_scene),
        cmocka_unit_test(test_bands_every_scene_rgb565_gray),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
