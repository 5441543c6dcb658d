/* test_simd.c — the vector loops (SSE2, AVX2: sl_renderer_set_simd,
 * sl_scene.simd) against the portable C: every model, stress and OpenGL
 * feature scene, every method, both lighting models, at 512x512 (where
 * the canonical sphere's triangles are the tiny ones of the batch's
 * eight-lane stamps) and at an odd 97x61: the same bytes, the same
 * counts, for each level this build and processor have. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "testutil.h"

static void draw(sl_scene *s, int level, tu_frame *f)
{
    s->simd = level;
    assert_int_equal(tu_frame_render(s, f), SL_OK);
}

static int same(const sl_scene *s, const tu_frame *a, const tu_frame *b, int level)
{
    if (!tu_frame_same(s, a, b)) {
        print_message("%s, %s, %dx%d: %s differs from the scalar loops\n", s->path,
                      sl_shading_name(s->opts.shading), s->width, s->height,
                      tu_simd_name(level));
        tu_write_failure("simd", s->width, s->height, b->rgb, a->rgb, NULL);
        return 0;
    }
    return 1;
}

static void test_every_level_draws_the_same_bytes(void **state)
{
    static const int sizes[2][2] = {{512, 512}, {97, 61}};
    glob_t g;
    size_t i;
    int m, gl, z, level, bad = 0, compared = 0;
    (void)state;
    if (sl_simd_best() == SL_SIMD_SCALAR)
        skip(); /* a build without vector loops */
    assert_int_equal(glob("models/*.scene", 0, NULL, &g), 0);
    assert_int_equal(glob("models/stress/*.scene", GLOB_APPEND, NULL, &g), 0);
    assert_int_equal(glob("models/gl/*.scene", GLOB_APPEND, NULL, &g), 0);
    for (i = 0; i < g.gl_pathc; i++)
        for (m = 0; m < sl_shading_count(); m++)
            for (gl = 0; gl < 2; gl++)
                for (z = 0; z < 2; z++) {
                    sl_scene s;
                    sl_error err;
                    tu_frame scalar, vec;
                    sl_scene_init(&s);
                    assert_int_equal(sl_scene_load(&s, g.gl_pathv[i], &err), SL_OK);
                    s.width = sizes[z][0];
                    s.height = sizes[z][1];
                    s.opts.shading = (sl_shading)m;
                    s.opts.lighting = gl ? SL_LIGHTING_GL : SL_LIGHTING_TEXTBOOK;
                    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
                    draw(&s, SL_SIMD_SCALAR, &scalar);
                    for (level = SL_SIMD_SSE2; level <= sl_simd_best(); level++) {
                        draw(&s, level, &vec);
                        bad += !same(&s, &scalar, &vec, level);
                        compared++;
                        tu_frame_release(&vec);
                    }
                    tu_frame_release(&scalar);
                    sl_scene_release(&s);
                }
    globfree(&g);
    assert_int_equal(bad, 0);
    assert_true(compared > 200);
    printf("  %d frames drawn by each vector level (best here: %s) and by the scalar loops\n",
           compared / sl_simd_best(), tu_simd_name(sl_simd_best()));
}

/* A level above what there is falls back to the best there is. */
/* The clear at every level: the same bytes as the portable loops, for
 * each pixel format, rows with padding after them or none, float or
 * 16-bit depth, sizes around the wide loops' 96-byte step, a colour of
 * three bytes and colours of one byte repeated (AVX2's string stores);
 * what lies past a row's pixels is left alone. */
static void test_clear_same_bytes_at_every_level(void **state)
{
    static const int sizes[][2] = {{1, 1}, {31, 3}, {32, 2}, {97, 61}, {512, 7}};
    const sl_vec3 bgs[3] = {{0.1f, 0.6f, 0.9f}, {0.0f, 0.0f, 0.0f}, {0.5f, 0.5f, 0.5f}};
    size_t k;
    int f, pad, d16, lv, i, compared = 0;
    (void)state;
    for (i = 0; i < 3; i++)
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
        for (f = 0; f < 3; f++)
            for (pad = 0; pad < 2; pad++)
                for (d16 = 0; d16 < 2; d16++) {
                    const sl_vec3 bg = bgs[i];
                    int w = sizes[k][0], h = sizes[k][1];
                    size_t px = sl_pixel_bytes((sl_pixel_format)f), stride = px * (size_t)w + (size_t)pad * 5;
                    size_t cbytes = stride * (size_t)h, n = (size_t)w * (size_t)h;
                    uint8_t *c0 = malloc(cbytes), *c1 = malloc(cbytes);
                    float *z0 = malloc(n * sizeof *z0), *z1 = malloc(n * sizeof *z1);
                    uint16_t *q0 = malloc(n * sizeof *q0), *q1 = malloc(n * sizeof *q1);
                    assert_true(c0 && c1 && z0 && z1 && q0 && q1);
                    for (lv = SL_SIMD_SSE2; lv <= SL_SIMD_AVX2; lv++) {
                        sl_framebuffer a, b;
                        memset(c0, 0x5a, cbytes);
                        memset(c1, 0x5a, cbytes);
                        memset(z0, 0x33, n * sizeof *z0);
                        memset(z1, 0x33, n * sizeof *z1);
                        memset(q0, 0x33, n * sizeof *q0);
                        memset(q1, 0x33, n * sizeof *q1);
                        sl_framebuffer_init(&a, w, h, c0, d16 ? NULL : z0);
                        sl_framebuffer_init(&b, w, h, c1, d16 ? NULL : z1);
                        a.format = b.format = (sl_pixel_format)f;
                        a.stride = b.stride = stride;
                        a.depth16 = d16 ? q0 : NULL;
                        b.depth16 = d16 ? q1 : NULL;
                        sl_framebuffer_clear_at(&a, bg, SL_SIMD_SCALAR);
                        sl_framebuffer_clear_at(&b, bg, lv);
                        assert_memory_equal(c0, c1, cbytes);
                        assert_memory_equal(z0, z1, n * sizeof *z0);
                        assert_memory_equal(q0, q1, n * sizeof *q0);
                        assert_int_equal(c0[stride - 1], pad ? 0x5a : c0[px - 1]); /* the padding kept */
                        assert_true(d16 ? q0[n - 1] == 0xffff : z0[n - 1] == 1.0f);
                        compared++;
                    }
                    free(c0); free(c1); free(z0); free(z1); free(q0); free(q1);
                }
    assert_int_equal(compared, 3 * 5 * 3 * 2 * 2 * 2);
}

static void test_set_simd_clamps(void **state)
{
    sl_renderer r;
    sl_framebuffer fb;
    sl_camera cam;
    sl_render_opts o = sl_render_opts_default();
    uint8_t px[3];
    (void)state;
    sl_framebuffer_init(&fb, 1, 1, px, NULL);
    memset(&cam, 0, sizeof cam);
    cam.eye = sl_v3(0, 0, 3);
    cam.up = sl_v3(0, 1, 0);
    cam.fovy_degrees = 45.0f;
    cam.znear = 1.0f;
    cam.zfar = 10.0f;
    sl_renderer_init(&r, &fb, &cam, NULL, 0, sl_v3(0, 0, 0), &o);
    assert_int_equal(r.simd, sl_simd_best());
    assert_int_equal(sl_renderer_set_simd(&r, 99), sl_simd_best());
    assert_int_equal(sl_renderer_set_simd(&r, -5), SL_SIMD_SCALAR);
    assert_int_equal(sl_renderer_set_simd(&r, SL_SIMD_SCALAR), SL_SIMD_SCALAR);
}

/* Bands that cut the tiny triangles: the canonical sphere (Gouraud, and
 * flat) drawn band by band, each band into memory of its own rows only
 * with guard bytes around it, at each vector level, against the whole
 * frame by the scalar loops.  A stamp two or four rows tall whose box the
 * band's edge cuts must draw its rows in the band and nothing past it. */
#define BAND_GUARD 64

static void test_bands_cut_the_stamps_alike(void **state)
{
    static const int sizes[][2] = {{256, 16}, {256, 40}, {512, 64}};
    static const int heights[] = {1, 2, 3, 7, 16};
    size_t k, h;
    int m, level, compared = 0;
    (void)state;
    if (sl_simd_best() == SL_SIMD_SCALAR)
        skip(); /* a build without vector loops */
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
        for (m = 0; m < 2; m++) {
            sl_scene s;
            sl_error err;
            tu_frame whole;
            int w = sizes[k][0];
            size_t row = 3 * (size_t)w;
            uint8_t *c = malloc(2 * BAND_GUARD + row * 16);
            float *z = malloc(sizeof(float) * (2 * BAND_GUARD + (size_t)w * 16));
            void *scratch;
            size_t sb;
            assert_true(c && z);
            sl_scene_init(&s);
            assert_int_equal(sl_scene_load(&s, "models/sphere.scene", &err), SL_OK);
            s.width = s.height = w;
            s.tess_override = sizes[k][1];
            s.opts.shading = m ? SL_SHADE_FLAT : SL_SHADE_GOURAUD;
            assert_int_equal(sl_scene_build(&s, &err), SL_OK);
            draw(&s, SL_SIMD_SCALAR, &whole);
            sb = sl_scene_scratch_bytes(&s);
            scratch = malloc(sb);
            assert_non_null(scratch);
            for (level = SL_SIMD_SSE2; level <= sl_simd_best(); level++)
                for (h = 0; h < sizeof heights / sizeof heights[0]; h++) {
                    int y0, y;
                    s.simd = level;
                    for (y0 = 0; y0 < w; y0 += heights[h]) {
                        sl_framebuffer fb;
                        size_t i;
                        sl_framebuffer_init(&fb, w, w, c + BAND_GUARD, z + BAND_GUARD);
                        fb.y0 = y0;
                        fb.height = y0 + heights[h] <= w ? heights[h] : w - y0;
                        memset(c, 0x5a, 2 * BAND_GUARD + row * 16);
                        memset(z, 0x5a, sizeof(float) * (2 * BAND_GUARD + (size_t)w * 16));
                        assert_int_equal(sl_scene_render(&s, &fb, scratch, sb, NULL, &err), SL_OK);
                        for (i = 0; i < BAND_GUARD; i++) { /* nothing written around the band */
                            assert_int_equal(c[i], 0x5a);
                            assert_int_equal(c[BAND_GUARD + row * (size_t)fb.height + i], 0x5a);
                        }
                        for (i = 0; i < BAND_GUARD; i++) {
                            uint32_t a, b;
                            memcpy(&a, &z[i], 4);
                            memcpy(&b, &z[BAND_GUARD + (size_t)w * (size_t)fb.height + i], 4);
                            assert_int_equal(a, 0x5a5a5a5au);
                            assert_int_equal(b, 0x5a5a5a5au);
                        }
                        for (y = 0; y < fb.height; y++) {
                            if (memcmp(c + BAND_GUARD + row * (size_t)y, whole.rgb + row * (size_t)(y0 + y), row) ||
                                memcmp(z + BAND_GUARD + (size_t)w * (size_t)y, whole.depth + (size_t)w * (size_t)(y0 + y),
                                       sizeof(float) * (size_t)w))
                                fail_msg("%s, %dx%d, tess %d, %s, bands of %d: row %d differs from the scalar "
                                         "loops' whole frame", tu_simd_name(level), w, w, sizes[k][1],
                                         sl_shading_name(s.opts.shading), heights[h], y0 + y);
                        }
                        compared++;
                    }
                }
            free(scratch);
            tu_frame_release(&whole);
            sl_scene_release(&s);
            free(c);
            free(z);
        }
    assert_true(compared > 1000);
    printf("  %d bands drawn at each vector level and compared with the scalar loops' frames\n",
           compared / sl_simd_best());
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_level_draws_the_same_bytes),
        cmocka_unit_test(test_set_simd_clamps),
        cmocka_unit_test(test_clear_same_bytes_at_every_level),
        cmocka_unit_test(test_bands_cut_the_stamps_alike),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
