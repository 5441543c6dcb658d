/* test_truth.c — the analytic ground truth (src/reference/truth.c,
 * truth_shade.c) on the canonical scene: pixels, silhouette, highlight,
 * symmetry, background, the equation's options, errors.
 *
 * Expected values are computed here independently, in world space (the
 * truth works in eye space): the ray-sphere quadratic, the illumination
 * equation term by term, the silhouette circle, the mirror point of the
 * highlight, the torus distance function.  No stored images. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

#include "truth_fixture.h"

/* Canonical sphere at pixel (x,y), from scratch: 1 and the colour (one
 * channel: the scene is gray) if the ray hits, P world. */
static int expected_canonical(const sl_scene *s, int x, int y, double P[3], double *I)
{
    double d[3], E[3] = {0, 0, 3}, Lp[3] = {2, 2, 5}, a, b, c, disc, t, N[3], L[3], V[3], R[3], NL, RV;
    int k;
    world_ray(s, x, y, d);
    a = dot3(d, d); b = 2.0 * dot3(E, d); c = dot3(E, E) - 1.0;
    disc = b * b - 4.0 * a * c;
    if (disc < 0.0)
        return 0;
    t = (-b - sqrt(disc)) / (2.0 * a);
    for (k = 0; k < 3; k++) {
        P[k] = E[k] + t * d[k];
        N[k] = P[k];
        L[k] = Lp[k] - P[k];
        V[k] = E[k] - P[k];
    }
    unit3(N); unit3(L); unit3(V);
    NL = dot3(N, L);
    for (k = 0; k < 3; k++)
        R[k] = 2.0 * NL * N[k] - L[k];
    RV = dot3(R, V);
    /* I = Ka*Ia + Kd*IL*max(N.L,0) + Ks*Is*max(R.V,0)^n */
    *I = (double)0.2f + (double)0.8f * (NL > 0 ? NL : 0) + (NL > 0 && RV > 0 ? pow(RV, 50.0) : 0.0);
    *I = *I > 1.0 ? 1.0 : *I;
    return 1;
}

static void test_centre_pixel(void **state)
{
    fixture *f = canonical();
    sl_truth_sample sm;
    double P[3], I;
    (void)state;
    assert_near(tan_half(&f->s), 0.5, 1e-7);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_true(expected_canonical(&f->s, 256, 256, P, &I));
    assert_int_equal(sm.hit, 1);
    assert_int_equal(sm.object, 0);
    assert_int_equal(sm.back, 0);
    /* the hit: eye space is world shifted by -3 in z */
    assert_near(sm.P[0], P[0], 1e-12);
    assert_near(sm.P[1], P[1], 1e-12);
    assert_near(sm.P[2], P[2] - 3.0, 1e-12);
    assert_near(sm.depth, 3.0 - P[2], 1e-12);
    assert_near(sm.N[0], P[0], 1e-12);
    assert_near(sm.N[2], P[2], 1e-12);
    assert_near(sm.N[2], 1.0, 1e-5);
    assert_near(sm.P_object[1], P[1], 1e-12);
    assert_near(sm.color[0], I, 1e-12);
    assert_near(sm.color[2], I, 1e-12);
    assert_int_equal(sm.rgb[1], (int)(I * 255.0 + 0.5));
    assert_near(sm.ambient[0], (double)0.2f, 0.0);
    assert_near(sm.light[0].att, 1.0, 0.0);
    assert_near(sm.light[0].spot, 1.0, 0.0);
    free(f);
}

/* Every pixel against the from-scratch evaluation (rounding ties aside). */
static void test_whole_image(void **state)
{
    fixture *f = canonical();
    int x, y, bad = 0, hits = 0;
    (void)state;
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    for (y = 0; y < IMG_H; y++)
        for (x = 0; x < IMG_W; x++) {
            double P[3], I, frac;
            int hit = expected_canonical(&f->s, x, y, P, &I), want = hit ? (int)(I * 255.0 + 0.5) : 0;
            const uint8_t *p = f->rgb + 3 * (y * IMG_W + x);
            hits += hit;
            frac = I * 255.0 + 0.5 - floor(I * 255.0 + 0.5);
            if (hit && (frac < 1e-9 || frac > 1.0 - 1e-9))
                continue; /* a rounding tie: either side is right */
            if (f->mask[y * IMG_W + x] != hit || p[0] != want || p[1] != want || p[2] != want)
                bad++;
        }
    assert_int_equal(bad, 0);
    assert_true(hits > 100000);
    free(f);
}

/* Silhouette: a circle of radius 256 * tan(asin(1/3)) / tan(fovy/2) px. */
static void test_silhouette(void **state)
{
    fixture *f = canonical();
    double r = 256.0 * tan(asin(1.0 / 3.0)) / tan_half(&f->s);
    long covered = 0;
    int x, y, bad = 0;
    (void)state;
    assert_near(r, 181.019, 0.01);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    for (y = 0; y < IMG_H; y++)
        for (x = 0; x < IMG_W; x++) {
            double dx = x + 0.5 - 256.0, dy = (IMG_H - (y + 0.5)) - 256.0, dist = sqrt(dx * dx + dy * dy);
            covered += f->mask[y * IMG_W + x];
            if (fabs(dist - r) > 1e-6 && f->mask[y * IMG_W + x] != (dist < r))
                bad++;
        }
    assert_int_equal(bad, 0);
    assert_true(fabs((double)covered - 3.14159265 * r * r) < 2.0 * 3.14159265 * r);
    free(f);
}

/* R.V along the great circle x = y (eye and light both lie in that plane). */
static double mirror_rv(double th)
{
    double P[3] = {sin(th) / sqrt(2.0), sin(th) / sqrt(2.0), cos(th)}, L[3], V[3], R[3], NL;
    int k;
    for (k = 0; k < 3; k++) {
        L[k] = (k == 2 ? 5.0 : 2.0) - P[k];
        V[k] = (k == 2 ? 3.0 : 0.0) - P[k];
    }
    unit3(L); unit3(V);
    NL = dot3(P, L);
    for (k = 0; k < 3; k++)
        R[k] = 2.0 * NL * P[k] - L[k];
    return dot3(R, V);
}

/* The highlight peaks at the pixel of the mirror point, where R.V = 1. */
static void test_highlight(void **state)
{
    fixture *f = canonical();
    double lo = 0.0, hi = 1.5, P[3], xw, yw, best = -2.0;
    int i, px, py, bx = -1, by = -1, x, y;
    (void)state;
    for (i = 0; i < 200; i++) { /* golden-section search for the maximum */
        double a = hi - 0.618034 * (hi - lo), b = lo + 0.618034 * (hi - lo);
        if (mirror_rv(a) < mirror_rv(b)) lo = a; else hi = b;
    }
    assert_near(mirror_rv(lo), 1.0, 1e-12);
    P[0] = P[1] = sin(lo) / sqrt(2.0);
    P[2] = cos(lo) - 3.0; /* eye space */
    xw = 256.0 + 256.0 * (P[0] / -P[2]) / tan_half(&f->s);
    yw = 256.0 + 256.0 * (P[1] / -P[2]) / tan_half(&f->s);
    px = (int)floor(xw);
    py = (int)floor(IMG_H - yw);
    for (y = py - 5; y <= py + 5; y++)
        for (x = px - 5; x <= px + 5; x++) {
            sl_truth_sample sm;
            assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, x, y, &sm, NULL), SL_OK);
            assert_int_equal(sm.hit, 1);
            if (sm.light[0].spec_base > best) {
                best = sm.light[0].spec_base;
                bx = x; by = y;
            }
        }
    assert_true(abs(bx - px) <= 1 && abs(by - py) <= 1);
    assert_true(best > 0.9999 && best <= 1.0 + 1e-12);
    free(f);
}

/* The light (2,2,5) and the eye lie in the plane x = y, so the image is
 * symmetric about the diagonal x = y of GL window coordinates:
 * pixel (i, j) mirrors to (511 - j, 511 - i).  Not about the other one. */
static void test_symmetry(void **state)
{
    fixture *f = canonical();
    int i, j, off = 0, maxd = 0, anti = 0;
    (void)state;
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    for (j = 0; j < IMG_H; j++)
        for (i = 0; i < IMG_W; i++) {
            int a = f->rgb[3 * (j * IMG_W + i)], b = f->rgb[3 * ((IMG_W - 1 - i) * IMG_W + (IMG_W - 1 - j))];
            int c = f->rgb[3 * (i * IMG_W + j)];
            off += a != b;
            maxd = abs(a - b) > maxd ? abs(a - b) : maxd;
            anti += abs(a - c) > 2;
        }
    assert_true(maxd <= 1);
    assert_true(off <= 16); /* rounding ties only */
    assert_true(anti > 1000);
    free(f);
}

static void test_background(void **state)
{
    fixture *f = canonical();
    sl_truth_sample sm;
    (void)state;
    f->s.background = sl_v3(0.25f, 0.5f, 0.75f);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    assert_true(f->rgb[0] == 64 && f->rgb[1] == 128 && f->rgb[2] == 191);
    assert_int_equal(f->mask[0], 0);
    assert_int_equal(f->mask[IMG_W * IMG_H - 1], 0);
    assert_int_equal(f->mask[256 * IMG_W + 256], 1);
    assert_memory_equal(f->rgb + 3 * (IMG_W * IMG_H - 1), f->rgb, 3);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 3, 500, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    assert_int_equal(sm.object, -1);
    assert_near(sm.color[2], 0.75, 1e-7);
    free(f);
}

/* GL lighting: n clamped to 128, halfway form; the infinite viewer. */
static void test_forms_and_viewer(void **state)
{
    fixture *f = canonical();
    sl_truth_sample sm;
    double H[3];
    int k;
    (void)state;
    f->mat[0].n = 500.0f;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 300, 200, &sm, NULL), SL_OK);
    assert_near(sm.n, 500.0, 0.0);
    assert_near(sm.light[0].spec_base, dot3(sm.light[0].R, sm.V), 1e-15);
    f->s.opts.specular = SL_SPECULAR_HALFWAY;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 300, 200, &sm, NULL), SL_OK);
    assert_near(sm.light[0].spec_base, dot3(sm.N, sm.light[0].H), 1e-15);
    f->s.opts.specular = SL_SPECULAR_REFLECT;
    f->s.opts.lighting = SL_LIGHTING_GL;
    f->s.opts.viewer = SL_VIEWER_INFINITE;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 300, 200, &sm, NULL), SL_OK);
    assert_near(sm.n, 128.0, 0.0);
    assert_true(sm.V[0] == 0.0 && sm.V[1] == 0.0 && sm.V[2] == 1.0);
    for (k = 0; k < 3; k++)
        H[k] = sm.light[0].L[k] + sm.V[k];
    unit3(H);
    for (k = 0; k < 3; k++)
        assert_near(sm.light[0].H[k], H[k], 1e-15);
    assert_near(sm.light[0].spec_base, dot3(sm.N, H), 1e-15);
    assert_near(sm.specular[0], pow(dot3(sm.N, H), 128.0), 1e-15);
    free(f);
}

/* att = 1/(k0 + k1 d + k2 d^2); spot = (-L.S)^e inside the cone, 0 outside
 * (ambient included); Ke and Ka*Ig add on top. */
static void test_attenuation_spot_emission(void **state)
{
    fixture *f = canonical();
    sl_light *l = &f->s.lights[0];
    double P[3], I, Lv[3], S[3] = {-2, -2, -5}, dist, cs;
    sl_truth_sample sm;
    int k;
    (void)state;
    l->k0 = 0.5f; l->k1 = 0.25f; l->k2 = 0.125f;
    l->spot_direction = sl_v3(-2, -2, -5);
    l->spot_cutoff = 8.0f;
    l->spot_exponent = 4.0f;
    assert_true(expected_canonical(&f->s, 256, 256, P, &I));
    for (k = 0; k < 3; k++)
        Lv[k] = (k == 2 ? 5.0 : 2.0) - P[k];
    dist = sqrt(dot3(Lv, Lv));
    unit3(Lv); unit3(S);
    cs = -dot3(Lv, S);
    assert_true(cs > cos(8.0 * 3.14159265358979323846 / 180.0));
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 256, 256, &sm, NULL), SL_OK);
    assert_near(sm.light[0].att, 1.0 / (0.5 + 0.25 * dist + 0.125 * dist * dist), 1e-12);
    assert_near(sm.light[0].spot, pow(cs, 4.0), 1e-12);
    assert_near(sm.ambient[0], (double)0.2f * sm.light[0].att * sm.light[0].spot, 1e-15);
    /* lower left of the sphere: outside the cone, black but covered */
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 150, 360, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_near(sm.light[0].spot, 0.0, 0.0);
    assert_true(sm.rgb[0] == 0 && sm.rgb[1] == 0 && sm.rgb[2] == 0);
    /* emission and global ambient: I grows by exactly Ke + Ka*Ig */
    f->mat[0].ke = sl_v3(0.125f, 0.0f, 0.0f);
    f->s.global_ambient = sl_v3(0.5f, 0.25f, 0.0f);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 150, 360, &sm, NULL), SL_OK);
    assert_near(sm.color[0], 0.125 + 0.2 * 0.5, 1e-7);
    assert_near(sm.color[1], 0.2 * 0.25, 1e-7);
    assert_near(sm.color[2], 0.0, 0.0);
    free(f);
}

static void test_errors(void **state)
{
    fixture *f = canonical();
    sl_error err;
    uint8_t px[3];
    sl_truth_sample sm;
    (void)state;
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_ANALYTIC, &err), 1);
    f->obj[0].kind = SL_OBJ_CUBE;
    f->obj[0].size = 1.0f;
    sl_error_clear(&err);
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_ANALYTIC, &err), 0);
    assert_string_equal(err.msg, "no analytic truth for cube");
    assert_int_equal(err.line, 7);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, NULL, &err), SL_FAIL);
    f->obj[0].kind = SL_OBJ_MESH;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 0, 0, &sm, &err), SL_FAIL);
    assert_string_equal(err.msg, "no analytic truth for mesh");
    /* mesh mode wants the built mesh */
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_MESH, &err), 0);
    f->obj[0].kind = SL_OBJ_SPHERE;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, 512, 0, &sm, &err), SL_FAIL);
    f->s.camera.znear = 0.0f;
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_ANALYTIC, &err), 0);
    f->s.camera.znear = 1.0f;
    f->obj[0].material = 3;
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_ANALYTIC, &err), 0);
    f->obj[0].material = 0;
    f->s.width = f->s.height = 1;
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, px, NULL, &err), SL_OK);
    assert_true(px[0] > 0); /* one pixel: its centre ray hits the sphere */
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_centre_pixel),
        cmocka_unit_test(test_whole_image),
        cmocka_unit_test(test_silhouette),
        cmocka_unit_test(test_highlight),
        cmocka_unit_test(test_symmetry),
        cmocka_unit_test(test_background),
        cmocka_unit_test(test_forms_and_viewer),
        cmocka_unit_test(test_attenuation_spot_emission),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
