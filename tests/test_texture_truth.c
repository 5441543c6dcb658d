/* test_texture_truth.c — textured renders against the truths: the tilted
 * checkerboard plane ray-cast in the test in double and sampled nearest,
 * perspective-correct against affine; the mesh truth (src/reference/
 * truth_mesh.c, truth_texture.c) on the lit plane with each filter; the
 * analytic truth (truth_shapes.c) on a textured procedural plane.  Every
 * file is generated here, under out/test-tmp/texture_truth/.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "scanlit/truth.h"
#include "scanlit/metrics.h"
#define OBJ_FIXTURE_DIR "texture_truth"
#include "obj_fixture.h"
#include "texture_fixture.h"

/* The checkerboard plane ray-cast at each pixel centre in double, sampled
 * nearest: the truth perspective-correct interpolation approximates. */
static void plane_truth(const sl_scene *s, const sl_texmap *map, uint8_t *rgb, uint8_t *mask)
{
    const sl_camera *c = &s->camera;
    double f[3] = {c->at.x - c->eye.x, c->at.y - c->eye.y, c->at.z - c->eye.z}, r[3], u[3];
    double up[3] = {c->up.x, c->up.y, c->up.z}, t = tan(c->fovy_degrees * 3.14159265358979323846 / 360.0);
    double aspect = (double)s->width / s->height, len;
    int x, y, k;
    len = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (k = 0; k < 3; k++)
        f[k] /= len;
    r[0] = f[1] * up[2] - f[2] * up[1]; /* f x up */
    r[1] = f[2] * up[0] - f[0] * up[2];
    r[2] = f[0] * up[1] - f[1] * up[0];
    len = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (k = 0; k < 3; k++)
        r[k] /= len;
    u[0] = r[1] * f[2] - r[2] * f[1]; /* r x f */
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    for (y = 0; y < s->height; y++)
        for (x = 0; x < s->width; x++) {
            double sx = (2.0 * (x + 0.5) / s->width - 1.0) * t * aspect;
            double sy = (1.0 - 2.0 * (y + 0.5) / s->height) * t, d[3], h, px, pz;
            size_t i = (size_t)y * s->width + x;
            for (k = 0; k < 3; k++)
                d[k] = f[k] + sx * r[k] + sy * u[k];
            mask[i] = 0;
            if (!(d[1] < 0.0))
                continue;
            h = -c->eye.y / d[1];
            px = c->eye.x + h * d[0];
            pz = c->eye.z + h * d[2];
            /* d's component along the view is 1: h is the eye depth */
            if (px < -4.0 || px > 4.0 || pz > 3.5 || pz < -40.0 || h < 0.5 || h > 100.0)
                continue;
            {
                sl_vec3 col = sl_texmap_sample(map, SL_FILTER_NEAREST, (float)(8.0 * (px + 4.0) / 8.0),
                                               (float)(8.0 * (3.5 - pz) / 43.5), 0.0f);
                rgb[3 * i] = sl_unorm8(col.x);
                rgb[3 * i + 1] = sl_unorm8(col.y);
                rgb[3 * i + 2] = sl_unorm8(col.z);
                mask[i] = 1;
            }
        }
}

/* Channels of pixels both cover that differ, per covered pixel. */
static double mismatch(const uint8_t *a, const uint8_t *ma, const uint8_t *b, const uint8_t *mb,
                       size_t n)
{
    size_t i, both = 0, diff = 0;
    for (i = 0; i < n; i++)
        if (ma[i] && mb[i]) {
            both++;
            diff += memcmp(a + 3 * i, b + 3 * i, 3) != 0;
        }
    assert_true(both > n / 3);
    return (double)diff / (double)both;
}

static void test_perspective_and_affine(void **state)
{
    sl_scene s;
    sl_texture *tex;
    sl_texmap map;
    sl_error err;
    sl_render_stats st;
    uint8_t *truth, *tmask, *rgb[2], *mask[2];
    double miss[2];
    size_t n;
    int k;
    (void)state;
    write_checker("check.ppm", 64, 64, 8, ORANGE, BLUE);
    write_text("check.mtl", "newmtl m\nKa 1 1 1\nKd 0 0 0\nKs 0 0 0\nmap_Kd check.ppm\n");
    write_text("plane.obj", PLANE_OBJ("check.mtl"));
    load_scene(&s, "check.scene", PLANE_SCENE);
    s.opts.filter = SL_FILTER_NEAREST;
    n = (size_t)s.width * s.height;
    assert_int_equal(sl_texture_load(tmp_path("check.ppm"), &tex, &err), SL_OK);
    map = sl_texmap_of(tex);
    truth = malloc(3 * n);
    tmask = malloc(n);
    plane_truth(&s, &map, truth, tmask);
    for (k = 0; k < 2; k++) {
        s.opts.interp = k ? SL_INTERP_AFFINE : SL_INTERP_PERSPECTIVE;
        memset(&st, 0, sizeof st);
        rgb[k] = render(&s, &mask[k], &st);
        assert_true(st.triangles_clipped > 0); /* the plane crosses the near plane */
        miss[k] = mismatch(rgb[k], mask[k], truth, tmask, n);
    }
    print_message("texels unlike the ray-cast plane's: perspective %.4f, affine %.4f of pixels\n",
                  miss[0], miss[1]);
    if (!(miss[0] < 0.01 && miss[1] > 0.25)) {
        tu_write_failure("checker_perspective", s.width, s.height, rgb[0], truth, NULL);
        tu_write_failure("checker_affine", s.width, s.height, rgb[1], truth, NULL);
        fail_msg("perspective %.4f (want < 0.01), affine %.4f (want > 0.25)", miss[0], miss[1]);
    }
    for (k = 0; k < 2; k++) {
        free(rgb[k]);
        free(mask[k]);
    }
    free(truth);
    free(tmask);
    free(tex);
    sl_scene_release(&s);
}

/* The mesh truth (src/reference/truth_texture.c: the same texture sampled
 * in double, the level from the exact derivatives of the ray's
 * barycentrics) against Phong on the lit, textured plane, each filter:
 * perspective-correct agrees but for the last bit of a few channels,
 * affine is far off.  Bilinear alone parts by more on a few pixels at the
 * horizon, where (u/w)/(1/w) in single precision is off by some
 * hundredths of a texel and a pixel spans tens of texels: there the
 * bilinear weights of two checker cells move with it (nearest changes
 * only where a cell boundary falls within that error, trilinear reads
 * a level where the cells are blurred).  Measured: bilinear max 7,
 * 99.96% within 1; the others max 1. */
static void test_mesh_truth_samples_the_texture(void **state)
{
    sl_scene s;
    sl_error err;
    sl_metrics m[2];
    size_t n;
    uint8_t *truth, *tmask, *rgb, *mask;
    int f, k;
    (void)state;
    write_checker("check.ppm", 64, 64, 8, ORANGE, BLUE);
    write_text("lit.mtl", "newmtl m\nKa 0.3 0.3 0.3\nKd 0.9 0.9 0.9\nKs 0.5 0.5 0.5\nNs 30\n"
               "map_Kd -s 1 1 -o 0.25 0 check.ppm\nmap_Ks -s 3 3 check.ppm\n");
    write_text("plane.obj", PLANE_OBJ("lit.mtl"));
    load_scene(&s, "lit.scene", PLANE_SCENE "light point 0 3 -2\n");
    n = (size_t)s.width * s.height;
    truth = malloc(3 * n);
    tmask = malloc(n);
    for (f = 0; f < 3; f++) {
        s.opts.filter = f;
        s.opts.interp = SL_INTERP_PERSPECTIVE;
        assert_int_equal(sl_truth_render(&s, SL_TRUTH_MESH, truth, tmask, &err), SL_OK);
        for (k = 0; k < 2; k++) {
            s.opts.interp = k ? SL_INTERP_AFFINE : SL_INTERP_PERSPECTIVE;
            rgb = render(&s, &mask, NULL);
            assert_int_equal(sl_metrics_compute(s.width, s.height, rgb, mask, truth, tmask, NULL,
                                                &m[k], &err), SL_OK);
            free(rgb);
            free(mask);
        }
        print_message("filter %d against the mesh truth: perspective exact %.3f%% max %d, "
                      "affine exact %.3f%% max %d\n", f, m[0].exact_pct, m[0].max_abs,
                      m[1].exact_pct, m[1].max_abs);
        assert_int_equal(m[0].coverage_mismatch, 0);
        assert_true(m[0].exact_pct > 99.5 && m[0].within1_pct > 99.9);
        assert_true(m[0].max_abs <= (f == SL_FILTER_BILINEAR ? 8 : 1));
        assert_true(m[1].exact_pct < 60.0 && m[1].rmse > 10.0 * (m[0].rmse + 0.1));
    }
    free(truth);
    free(tmask);
    sl_scene_release(&s);
}

/* A scene's own mtllib with a map on a procedural plane (texture
 * coordinates u = x/size + 1/2, v = 1/2 - z/size): the analytic truth
 * (exact ray differentials on the plane) and the mesh truth against
 * Phong, each filter, perspective-correct and affine.  Measured: max 1
 * against either truth, perspective-correct; affine wrong by whole cells. */
static void test_analytic_truth_textured_plane(void **state)
{
    sl_scene s;
    sl_error err;
    sl_metrics m;
    size_t n;
    uint8_t *truth, *tmask, *rgb, *mask;
    int f, k, t;
    (void)state;
    write_checker("check.ppm", 64, 64, 8, ORANGE, BLUE);
    write_text("scn.mtl", "newmtl chk\nKa 0.3 0.3 0.3\nKd 0.9 0.9 0.9\nKs 0.5 0.5 0.5\nNs 30\n"
               "map_Kd -s 8 8 check.ppm\n");
    load_scene(&s, "scn.scene", "size 160 120\n"
               "camera eye 0 1 3 at 0 0 -4 up 0 1 0 fovy 60 near 0.5 far 100\n"
               "ambient 0.1 0.1 0.1\nlight point 0 3 -2\nmtllib scn.mtl\n"
               "plane size 40 tess 4 material chk\n");
    assert_int_equal(s.ntextures, 1);
    assert_non_null(s.objects[0].mesh.uv);
    n = (size_t)s.width * s.height;
    truth = malloc(3 * n);
    tmask = malloc(n);
    for (t = 0; t < 2; t++)
        for (f = 0; f < 3; f++)
            for (k = 0; k < 2; k++) {
                s.opts.filter = f;
                s.opts.interp = k ? SL_INTERP_AFFINE : SL_INTERP_PERSPECTIVE;
                assert_int_equal(sl_truth_render(&s, t ? SL_TRUTH_MESH : SL_TRUTH_ANALYTIC, truth,
                                                 tmask, &err), SL_OK);
                rgb = render(&s, &mask, NULL);
                assert_int_equal(sl_metrics_compute(s.width, s.height, rgb, mask, truth, tmask,
                                                    NULL, &m, &err), SL_OK);
                free(rgb);
                free(mask);
                if (k == 0 && !(m.coverage_mismatch == 0 && m.max_abs <= 1 && m.exact_pct > 99.5))
                    fail_msg("%s truth, filter %d: exact %.3f%%, max %d, %ld pixels' coverage",
                             t ? "mesh" : "analytic", f, m.exact_pct, m.max_abs,
                             m.coverage_mismatch);
                if (k == 1)
                    assert_true(m.exact_pct < 20.0 && m.rmse > 50.0);
            }
    free(truth);
    free(tmask);
    sl_scene_release(&s);
}


int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perspective_and_affine),
        cmocka_unit_test(test_mesh_truth_samples_the_texture),
        cmocka_unit_test(test_analytic_truth_textured_plane),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
