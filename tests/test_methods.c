/* test_methods.c — the fast shading methods against exact Phong and the
 * analytic truth (phong-fast, bishop-weimer, adaptive).
 *
 * Bounds asserted:
 *  - phong-fast is exact Phong with cheaper arithmetic: at most 1 LSB from
 *    it anywhere, on >= 99.5% of channels exactly equal;
 *  - bishop-weimer's quadratics: within 2 LSB of Phong at tess 16 and 64;
 *  - adaptive uses Gouraud only where it is within half a step of Phong,
 *    so it is within 1 LSB of phong-fast everywhere, and leaves triangles
 *    too small to repay the test to phong-fast;
 *  - each reaches exact Phong's RMSE against the analytic truth within 10%
 *    at tess 16 and 32 (adaptive within 40%: its half-step bound flips
 *    roundings; the figure is reported). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "scanlit/truth.h"
#include "scanlit/metrics.h"

typedef struct img { int w, h; uint8_t *rgb, *mask; } img;

static img render(const char *path, int tess, sl_shading mode)
{
    sl_scene s;
    sl_error err;
    img r;
    size_t n, i, sb;
    float *z;
    void *scratch;
    sl_framebuffer fb;
    sl_scene_init(&s);
    if (sl_scene_load(&s, path, &err) != SL_OK)
        fail_msg("%s", err.msg);
    s.tess_override = tess;
    s.opts.shading = mode;
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    r.w = s.width; r.h = s.height;
    n = (size_t)r.w * (size_t)r.h;
    r.rgb = malloc(n * 3); r.mask = malloc(n); z = malloc(n * sizeof *z);
    sb = sl_scene_scratch_bytes(&s);
    scratch = malloc(sb + 1);
    sl_framebuffer_init(&fb, r.w, r.h, r.rgb, z);
    assert_int_equal(sl_scene_render(&s, &fb, scratch, sb, NULL, &err), SL_OK);
    for (i = 0; i < n; i++) {
        r.mask[i] = z[i] < 1.0f;
        assert_true(z[i] == z[i]);
    }
    free(z); free(scratch);
    sl_scene_release(&s);
    return r;
}

static img truth(const char *path, int tess)
{
    sl_scene s;
    sl_error err;
    img r;
    sl_scene_init(&s);
    assert_int_equal(sl_scene_load(&s, path, &err), SL_OK);
    s.tess_override = tess;
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    r.w = s.width; r.h = s.height;
    r.rgb = malloc((size_t)r.w * r.h * 3); r.mask = malloc((size_t)r.w * r.h);
    assert_int_equal(sl_truth_render(&s, SL_TRUTH_ANALYTIC, r.rgb, r.mask, &err), SL_OK);
    sl_scene_release(&s);
    return r;
}

static sl_metrics cmp(const img *a, const img *b)
{
    sl_metrics m;
    sl_error err;
    assert_int_equal(sl_metrics_compute(a->w, a->h, a->rgb, a->mask, b->rgb, b->mask, NULL, &m, &err), SL_OK);
    return m;
}

static void drop(img *a)
{
    free(a->rgb);
    free(a->mask);
}

static void against_phong(const char *path, int tess, sl_shading mode, int max_abs, double min_exact)
{
    img p = render(path, tess, SL_SHADE_PHONG), f = render(path, tess, mode);
    sl_metrics m = cmp(&f, &p);
    char line[256];
    printf("  %s tess %d %s vs phong: %s\n", path, tess, sl_shading_name(mode), sl_metrics_format(&m, line, sizeof line));
    if (m.coverage_mismatch != 0 || m.max_abs > max_abs || m.exact_pct < min_exact) {
        tu_write_failure(sl_shading_name(mode), f.w, f.h, f.rgb, p.rgb, NULL);
        fail_msg("%s: max %d (limit %d), exact %.3f%% (limit %.1f%%)", sl_shading_name(mode),
                 m.max_abs, max_abs, m.exact_pct, min_exact);
    }
    drop(&p);
    drop(&f);
}

static void test_phong_fast_is_phong(void **state)
{
    (void)state;
    against_phong("models/sphere.scene", 16, SL_SHADE_PHONG_FAST, 1, 99.5);
    against_phong("models/sphere.scene", 64, SL_SHADE_PHONG_FAST, 1, 99.5);
    against_phong("models/three-lights.scene", 0, SL_SHADE_PHONG_FAST, 1, 99.5);
    against_phong("models/torus.scene", 0, SL_SHADE_PHONG_FAST, 1, 99.5);
}

static void test_bishop_weimer_near_phong(void **state)
{
    (void)state;
    against_phong("models/sphere.scene", 16, SL_SHADE_BISHOP_WEIMER, 2, 95.0);
    against_phong("models/sphere.scene", 64, SL_SHADE_BISHOP_WEIMER, 2, 95.0);
    against_phong("models/torus.scene", 0, SL_SHADE_BISHOP_WEIMER, 2, 95.0);
    /* Coarse meshes: triangles too large for one fit are shaded by span
     * fits.  Both kinds of fit leave up to a quarter of a step before
     * rounding, which on the 8-stack sphere's triangle fits flips 7% of
     * the channels by one step. */
    against_phong("models/sphere.scene", 4, SL_SHADE_BISHOP_WEIMER, 2, 90.0);
    against_phong("models/sphere.scene", 8, SL_SHADE_BISHOP_WEIMER, 2, 90.0);
    against_phong("models/torus.scene", 8, SL_SHADE_BISHOP_WEIMER, 2, 90.0);
    against_phong("models/three-lights.scene", 8, SL_SHADE_BISHOP_WEIMER, 2, 90.0);
    against_phong("models/teapot.scene", 0, SL_SHADE_BISHOP_WEIMER, 2, 90.0);
    against_phong("models/gl/attenuation.scene", 0, SL_SHADE_BISHOP_WEIMER, 2, 90.0);
}

/* The canonical sphere at `tess` stacks shaded by method a, compared with
 * method b. */
static sl_metrics sphere_a_vs_b(int tess, sl_shading a, sl_shading b)
{
    img ia = render("models/sphere.scene", tess, a), ib = render("models/sphere.scene", tess, b);
    sl_metrics m = cmp(&ia, &ib);
    drop(&ia);
    drop(&ib);
    return m;
}

/* The span fits are really used: on a 4-stack sphere (no triangle fits one
 * pair of quadratics) bishop-weimer is not phong-fast pixel for pixel. */
static void test_span_fits_used(void **state)
{
    sl_metrics m = sphere_a_vs_b(4, SL_SHADE_PHONG_FAST, SL_SHADE_BISHOP_WEIMER);
    (void)state;
    assert_int_equal(m.coverage_mismatch, 0);
    assert_true(m.exact_pct < 99.0);
}

static void test_adaptive_within_bound(void **state)
{
    sl_metrics m = sphere_a_vs_b(64, SL_SHADE_ADAPTIVE, SL_SHADE_PHONG_FAST);
    (void)state;
    assert_int_equal(m.coverage_mismatch, 0);
    assert_true(m.max_abs <= 1);
    /* and it did pick Gouraud somewhere: the images are not identical */
    assert_true(m.exact_pct < 100.0);
}

/* A triangle too small for Gouraud to repay the test (a bounding box under
 * SL_ADAPTIVE_MIN_BOX, 16 square pixels) is phong-fast untested: at 256
 * stacks every triangle of the canonical sphere is, and adaptive is
 * phong-fast byte for byte; at 96 stacks the larger ones still take the
 * test and some get Gouraud. */
static void test_adaptive_small_triangles(void **state)
{
    sl_metrics m = sphere_a_vs_b(256, SL_SHADE_ADAPTIVE, SL_SHADE_PHONG_FAST);
    (void)state;
    assert_int_equal(m.coverage_mismatch, 0);
    assert_true(m.exact_pct == 100.0);
    m = sphere_a_vs_b(96, SL_SHADE_ADAPTIVE, SL_SHADE_PHONG_FAST);
    assert_true(m.max_abs <= 1);
    assert_true(m.exact_pct < 100.0);
}

static void test_rmse_against_truth(void **state)
{
    static const int tess[2] = {16, 32};
    int k, mode;
    (void)state;
    for (k = 0; k < 2; k++) {
        img t = truth("models/sphere.scene", tess[k]);
        img p = render("models/sphere.scene", tess[k], SL_SHADE_PHONG);
        double base = cmp(&p, &t).rmse;
        for (mode = SL_SHADE_PHONG_FAST; mode <= SL_SHADE_ADAPTIVE; mode++) {
            img f = render("models/sphere.scene", tess[k], (sl_shading)mode);
            double rm = cmp(&f, &t).rmse, limit = mode == SL_SHADE_ADAPTIVE ? 1.4 : 1.1;
            printf("  tess %d %-14s rmse %.3f (phong %.3f)\n", tess[k], sl_shading_name((sl_shading)mode), rm, base);
            assert_true(rm <= limit * base);
            drop(&f);
        }
        drop(&t);
        drop(&p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phong_fast_is_phong),
        cmocka_unit_test(test_bishop_weimer_near_phong),
        cmocka_unit_test(test_span_fits_used),
        cmocka_unit_test(test_adaptive_within_bound),
        cmocka_unit_test(test_adaptive_small_triangles),
        cmocka_unit_test(test_rmse_against_truth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
