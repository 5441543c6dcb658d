/* test_render.c — whole images against the analytic truth.
 *
 * The canonical scene (models/sphere.scene) is rendered by
 * scanlit and ray-cast exactly in double precision (src/reference/truth.c);
 * the two are compared over the pixels both cover.  A failing test writes
 * both images and an amplified diff under out/test-failures/. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "scanlit/truth.h"
#include "scanlit/metrics.h"

typedef struct frame {
    int w, h;
    uint8_t *rgb, *mask;
} frame;

static void load_canonical(sl_scene *s, int tess, sl_shading mode, sl_specular_form form,
                           sl_viewer viewer)
{
    sl_error err;
    sl_scene_init(s);
    if (sl_scene_load(s, "models/sphere.scene", &err) != SL_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.msg);
    s->tess_override = tess;
    s->opts.shading = mode;
    s->opts.specular = form;
    s->opts.viewer = viewer;
    if (sl_scene_build(s, &err) != SL_OK)
        fail_msg("%s", err.msg);
}

/* scanlit's image and coverage (depth < 1 where a fragment was written) */
static frame render(const sl_scene *s)
{
    frame f;
    size_t n = (size_t)s->width * (size_t)s->height, i;
    float *z = malloc(n * sizeof *z);
    size_t sb = sl_scene_scratch_bytes(s);
    void *scratch = malloc(sb ? sb : 1);
    sl_framebuffer fb;
    sl_error err;
    f.w = s->width;
    f.h = s->height;
    f.rgb = malloc(n * 3);
    f.mask = malloc(n);
    sl_framebuffer_init(&fb, f.w, f.h, f.rgb, z);
    assert_int_equal(sl_scene_render(s, &fb, scratch, sb, NULL, &err), SL_OK);
    for (i = 0; i < n; i++)
        f.mask[i] = z[i] < 1.0f;
    free(z);
    free(scratch);
    return f;
}

static frame truth(const sl_scene *s, sl_truth_mode mode)
{
    frame f;
    size_t n = (size_t)s->width * (size_t)s->height;
    sl_error err;
    f.w = s->width;
    f.h = s->height;
    f.rgb = malloc(n * 3);
    f.mask = malloc(n);
    if (sl_truth_render(s, mode, f.rgb, f.mask, &err) != SL_OK)
        fail_msg("truth: %s", err.msg);
    return f;
}

static void frame_free(frame *f)
{
    free(f->rgb);
    free(f->mask);
}

static sl_metrics compare(const char *name, const frame *got, const frame *want)
{
    sl_metrics m;
    sl_error err;
    char line[256];
    assert_int_equal(sl_metrics_compute(got->w, got->h, got->rgb, got->mask, want->rgb, want->mask,
                                        NULL, &m, &err), SL_OK);
    printf("  %-28s %s\n", name, sl_metrics_format(&m, line, sizeof line));
    return m;
}

/* The core issue's targets at --tess 64: Phong RMSE <= 0.35, Gouraud <= 0.6,
 * for reflect/local and halfway/infinite; the silhouette differs from the
 * true sphere's by well under 0.1% of the image. */
static void check_canonical(sl_shading mode, sl_specular_form form, sl_viewer viewer,
                            double max_rmse, const char *name)
{
    sl_scene s;
    frame got, want;
    sl_metrics m;
    load_canonical(&s, 64, mode, form, viewer);
    got = render(&s);
    want = truth(&s, SL_TRUTH_ANALYTIC);
    m = compare(name, &got, &want);
    if (!(m.rmse <= max_rmse) || !(m.coverage_mismatch_pct < 0.1)) {
        tu_write_failure(name, got.w, got.h, got.rgb, want.rgb, NULL);
        fail_msg("%s: rmse %.3f (limit %.2f), coverage mismatch %.4f%%", name, m.rmse, max_rmse,
                 m.coverage_mismatch_pct);
    }
    frame_free(&got);
    frame_free(&want);
    sl_scene_release(&s);
}

static void test_phong_reflect_local(void **state)
{
    (void)state;
    check_canonical(SL_SHADE_PHONG, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL, 0.35, "phong_reflect_local");
}

static void test_phong_halfway_infinite(void **state)
{
    (void)state;
    check_canonical(SL_SHADE_PHONG, SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE, 0.35, "phong_halfway_infinite");
}

static void test_gouraud_reflect_local(void **state)
{
    (void)state;
    check_canonical(SL_SHADE_GOURAUD, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL, 0.6, "gouraud_reflect_local");
}

static void test_gouraud_halfway_infinite(void **state)
{
    (void)state;
    check_canonical(SL_SHADE_GOURAUD, SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE, 0.6, "gouraud_halfway_infinite");
}

/* Against the truth of the same mesh shaded per pixel in double, Phong's
 * error is only its float arithmetic: nearly every channel within 1 LSB. */
static void test_phong_matches_mesh_truth(void **state)
{
    sl_scene s;
    frame got, want;
    sl_metrics m;
    (void)state;
    load_canonical(&s, 16, SL_SHADE_PHONG, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    got = render(&s);
    want = truth(&s, SL_TRUTH_MESH);
    m = compare("phong_vs_mesh_truth_tess16", &got, &want);
    if (!(m.within1_pct >= 99.9) || m.max_abs > 2 || !(m.coverage_mismatch_pct < 0.05)) {
        tu_write_failure("phong_mesh_truth", got.w, got.h, got.rgb, want.rgb, NULL);
        fail_msg("within1 %.4f%% max %d coverage %.4f%%", m.within1_pct, m.max_abs, m.coverage_mismatch_pct);
    }
    frame_free(&got);
    frame_free(&want);
    sl_scene_release(&s);
}

/* Error falls as the mesh is refined, for both smooth methods; flat is far
 * worse than either at the same mesh. */
static void test_error_falls_with_tessellation(void **state)
{
    static const int tess[3] = {8, 16, 32};
    double last[3] = {1e9, 1e9, 1e9};
    int mode, k;
    (void)state;
    for (k = 0; k < 3; k++) {
        double rm[3];
        for (mode = 0; mode < 3; mode++) {
            sl_scene s;
            frame got, want;
            char name[64];
            load_canonical(&s, tess[k], (sl_shading)mode, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
            got = render(&s);
            want = truth(&s, SL_TRUTH_ANALYTIC);
            snprintf(name, sizeof name, "mode%d_tess%d", mode, tess[k]);
            rm[mode] = compare(name, &got, &want).rmse;
            assert_true(rm[mode] < last[mode]);
            last[mode] = rm[mode];
            frame_free(&got);
            frame_free(&want);
            sl_scene_release(&s);
        }
        assert_true(rm[SL_SHADE_PHONG] < rm[SL_SHADE_GOURAUD]);
        assert_true(rm[SL_SHADE_GOURAUD] < rm[SL_SHADE_FLAT]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phong_reflect_local),
        cmocka_unit_test(test_phong_halfway_infinite),
        cmocka_unit_test(test_gouraud_reflect_local),
        cmocka_unit_test(test_gouraud_halfway_infinite),
        cmocka_unit_test(test_phong_matches_mesh_truth),
        cmocka_unit_test(test_error_falls_with_tessellation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
