/* test_truth_shapes.c — the analytic shapes of the ground truth
 * (src/reference/truth_shapes.c): torus hits checked against the torus's
 * distance function and a sphere trace of it, the torus hole, normals of a
 * scaled sphere, the plane seen from behind, clip planes, nearest object.
 * Expected values are computed here, in world space.  No stored images. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

#include "truth_fixture.h"

/* World -> object for rot_x(): the exact inverse of its float
 * entries (c^2 + s^2 is 1 only to float precision). */
static void unrotate(const sl_mat4 *m, const double w[3], double o[3])
{
    double c = m->m[5], s = m->m[6], det = c * c + s * s;
    o[0] = w[0];
    o[1] = (c * w[1] + s * w[2]) / det;
    o[2] = (-s * w[1] + c * w[2]) / det;
}

#define TUBE ((double)0.4f) /* the tube radius as the scene stores it */

static double torus_sdf(const double p[3], double R, double r)
{
    double q = sqrt(p[0] * p[0] + p[2] * p[2]) - R;
    return sqrt(q * q + p[1] * p[1]) - r;
}

static fixture *torus_scene(double tilt)
{
    fixture *f = canonical();
    f->obj[0].kind = SL_OBJ_TORUS;
    f->obj[0].radius = 1.0f;
    f->obj[0].minor_radius = 0.4f;
    f->obj[0].model = rot_x(tilt);
    return f;
}

/* Smallest distance to the torus along the eye ray of (x, y) for t in
 * [t0, t1], by sphere tracing the exact distance function; -1 if the ray
 * enters the torus. */
static double min_sdf_along(const sl_scene *s, const sl_mat4 *m, int x, int y, double t0, double t1)
{
    double d[3], len, t = t0, best = INFINITY;
    int i;
    world_ray(s, x, y, d);
    len = sqrt(dot3(d, d));
    for (i = 0; i < 100000 && t <= t1; i++) {
        double w[3] = {t * d[0], t * d[1], 3.0 + t * d[2]}, o[3], g;
        unrotate(m, w, o);
        g = torus_sdf(o, 1.0, TUBE);
        if (g < 0.0)
            return -1.0;
        best = g < best ? g : best;
        t += (g > 1e-6 ? g : 1e-6) / len;
    }
    return best;
}

/* Hit points lie on the torus (distance < 1e-9), on their ray, with the
 * exact normal, and nothing of the torus lies in front of them; missed
 * rays stay clear of it. */
static void test_torus_hits(void **state)
{
    fixture *f = torus_scene(60.0);
    int x, y, hits = 0, misses = 0;
    (void)state;
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    for (y = 1; y < IMG_H; y += 6)
        for (x = 2; x < IMG_W; x += 6) {
            sl_truth_sample sm;
            double d[3], w[3], o[3], n[3], q, gap;
            int k;
            assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, x, y, &sm, NULL), SL_OK);
            assert_int_equal(sm.hit, f->mask[y * IMG_W + x]);
            assert_memory_equal(sm.rgb, f->rgb + 3 * (y * IMG_W + x), 3);
            if (!sm.hit) {
                gap = min_sdf_along(&f->s, &f->obj[0].model, x, y, 1.0, 10.0);
                assert_true(gap >= 0.0);
                misses++;
                continue;
            }
            world_ray(&f->s, x, y, d);
            for (k = 0; k < 3; k++) {
                assert_near(sm.P[k], sm.depth * d[k], 1e-12);
                w[k] = sm.P[k] + (k == 2 ? 3.0 : 0.0);
            }
            unrotate(&f->obj[0].model, w, o);
            assert_near(torus_sdf(o, 1.0, TUBE), 0.0, 1e-9);
            for (k = 0; k < 3; k++)
                assert_near(sm.P_object[k], o[k], 1e-9);
            /* exact normal: from the tube's centre circle to the point */
            q = sqrt(o[0] * o[0] + o[2] * o[2]);
            n[0] = (o[0] - o[0] / q) / TUBE; n[1] = o[1] / TUBE; n[2] = (o[2] - o[2] / q) / TUBE;
            assert_near(sm.N[0], n[0], 1e-6);
            assert_near(sm.N[1], f->obj[0].model.m[5] * n[1] + f->obj[0].model.m[9] * n[2], 1e-6);
            assert_near(sm.N[2], f->obj[0].model.m[6] * n[1] + f->obj[0].model.m[10] * n[2], 1e-6);
            assert_true(dot3(sm.N, d) < 0.0); /* culling on: front hits only */
            /* nothing nearer */
            assert_true(min_sdf_along(&f->s, &f->obj[0].model, x, y, 1.0, sm.depth - 1e-7) >= 0.0);
            hits++;
        }
    assert_true(hits > 500 && misses > 500);
    free(f);
}

/* Torus facing the camera (axis along z): the centre ray goes through the
 * hole; the ray towards (1,0,0) meets the tube's front where a bisection
 * of the distance along it says, with the normal pointing from the tube's
 * centre circle to the hit. */
static void test_torus_hole(void **state)
{
    fixture *f = torus_scene(90.0);
    sl_truth_sample sm;
    int px = (int)floor(256.0 + 256.0 * (1.0 / 3.0) / tan_half(&f->s)), i;
    double d[3], lo = 2.0, hi = 3.0, p[3], rho;
    (void)state;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    world_ray(&f->s, px, 255, d);
    for (i = 0; i < 100; i++) { /* outside at lo, inside at hi */
        double t = 0.5 * (lo + hi), q;
        p[0] = t * d[0]; p[1] = t * d[1]; p[2] = 3.0 - t;
        q = sqrt(p[0] * p[0] + p[1] * p[1]) - 1.0;
        if (sqrt(q * q + p[2] * p[2]) > TUBE) lo = t; else hi = t;
    }
    rho = sqrt(p[0] * p[0] + p[1] * p[1]);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, px, 255, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_near(sm.depth, lo, 1e-9);
    assert_near(sm.N[0], (p[0] - p[0] / rho) / TUBE, 1e-6);
    assert_near(sm.N[1], (p[1] - p[1] / rho) / TUBE, 1e-6);
    assert_near(sm.N[2], p[2] / TUBE, 1e-6);
    free(f);
}

/* An ellipsoid (sphere scaled 2,1,1): normals by the inverse transpose,
 * N ~ (x/4, y, z) at the hit, against the world-space quadratic. */
static void test_scaled_sphere(void **state)
{
    fixture *f = canonical();
    static const int px[4][2] = {{100, 250}, {300, 180}, {380, 300}, {256, 256}};
    int i, k;
    (void)state;
    f->obj[0].model.m[0] = 2.0f;
    for (i = 0; i < 4; i++) {
        sl_truth_sample sm;
        double d[3], a, b, c, t, P[3], N[3];
        world_ray(&f->s, px[i][0], px[i][1], d);
        a = d[0] * d[0] / 4 + d[1] * d[1] + d[2] * d[2];
        b = 2.0 * 3.0 * d[2];
        c = 9.0 - 1.0;
        t = (-b - sqrt(b * b - 4 * a * c)) / (2 * a);
        for (k = 0; k < 3; k++)
            P[k] = (k == 2 ? 3.0 : 0.0) + t * d[k];
        N[0] = P[0] / 4; N[1] = P[1]; N[2] = P[2];
        unit3(N);
        assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, px[i][0], px[i][1], &sm, NULL), SL_OK);
        assert_int_equal(sm.hit, 1);
        assert_near(sm.depth, t, 1e-12);
        for (k = 0; k < 3; k++)
            assert_near(sm.N[k], N[k], 1e-12);
        assert_near(sm.P_object[0], P[0] / 2, 1e-12);
    }
    free(f);
}

/* A square seen from below: culled; or its back lit with the front
 * normal and material; or, two-sided, with -N and the back material. */
static void test_two_sided_plane(void **state)
{
    fixture *f = canonical();
    sl_truth_sample sm;
    (void)state;
    f->obj[0].kind = SL_OBJ_PLANE;
    f->obj[0].size = 2.0f;
    f->obj[0].back_material = 1;
    f->mat[1] = f->mat[0];
    f->mat[1].ka = sl_v3(0.2f, 0.0f, 0.0f);
    f->mat[1].kd = sl_v3(0.8f, 0.0f, 0.0f);
    f->mat[1].ks = sl_v3(0.0f, 0.0f, 0.0f);
    f->s.nmaterials = 2;
    f->s.camera.eye = sl_v3(0.0f, -2.0f, 2.0f);
    f->s.lights[0].position = sl_v3(0.0f, -2.0f, 0.0f);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    f->s.opts.cull_back = 0;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_int_equal(sm.back, 1);
    assert_int_equal(sm.two_sided_back, 0);
    assert_ptr_equal(sm.material, &f->mat[0]);
    assert_near(sm.depth, sqrt(8.0), 5e-3); /* the ray is half a pixel off the origin */
    assert_near(sm.light[0].NdotL, -1.0, 1e-4); /* the light is right below */
    assert_near(sm.color[0], (double)0.2f, 0.0);
    assert_near(sm.color[1], (double)0.2f, 0.0);
    f->s.opts.two_sided = 1;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.two_sided_back, 1);
    assert_ptr_equal(sm.material, &f->mat[1]);
    assert_near(sm.light[0].NdotL, 1.0, 1e-4);
    /* Ka*Ia + Kd*IL*(N.L) of the red back material, no specular */
    assert_near(sm.color[0], (double)0.2f + (double)0.8f * sm.light[0].NdotL, 1e-15);
    assert_near(sm.color[1], 0.0, 0.0);
    free(f);
}

/* Near and far planes: a sphere cut by the near plane shows its inside
 * (a back face) unless culled; one beyond the far plane is not drawn. */
static void test_clip_planes(void **state)
{
    fixture *f = canonical();
    sl_truth_sample sm;
    (void)state;
    f->obj[0].radius = 0.5f;
    f->obj[0].model.m[14] = 2.0f; /* front at depth 0.5, back at 1.5 */
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    f->s.opts.cull_back = 0;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_int_equal(sm.back, 1);
    assert_near(sm.depth, 1.5, 1e-3);
    f->obj[0].model.m[14] = -7.4f; /* front at 10.4 - 0.5 */
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_near(sm.depth, 9.9, 1e-3);
    assert_int_equal(sm.back, 0);
    f->obj[0].model.m[14] = -7.7f;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    free(f);
}

/* Two spheres: the nearer one wins wherever they overlap. */
static void test_nearest_object(void **state)
{
    fixture *f = canonical();
    sl_truth_sample sm;
    (void)state;
    f->obj[1] = f->obj[0];
    f->obj[1].radius = 0.25f;
    f->obj[1].model.m[14] = 1.5f;
    f->s.nobjects = 2;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.object, 1);
    assert_near(sm.depth, 1.25, 1e-5);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 100, &sm, NULL), SL_OK);
    assert_int_equal(sm.object, 0);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torus_hits),
        cmocka_unit_test(test_torus_hole),
        cmocka_unit_test(test_scaled_sphere),
        cmocka_unit_test(test_two_sided_plane),
        cmocka_unit_test(test_clip_planes),
        cmocka_unit_test(test_nearest_object),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
