/* test_light.c — src/core/light.c against hand-computed textbook values.
 *
 * Every expected value below is worked out from the equation in the test
 * itself (in double), never copied from a run of the code under test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/light.h"

static void near(double got, double want, double eps)
{
    if (!(fabs(got - want) <= eps))
        fail_msg("got %.9g, want %.9g (eps %g)", got, want, eps);
}

static void finite3(sl_vec3 v)
{
    assert_true(isfinite(v.x) && isfinite(v.y) && isfinite(v.z));
}

/* Eye-space environment: view = identity, one light. */
static sl_lighting env1(sl_light l, sl_specular_form form, sl_viewer viewer)
{
    sl_lighting e;
    sl_mat4 id = sl_mat4_identity();
    sl_lighting_prepare(&e, &l, 1, &id, sl_v3(0, 0, 0), form, viewer);
    return e;
}

static sl_light point_at(float x, float y, float z)
{
    sl_light l = sl_light_default();
    l.position = sl_v3(x, y, z);
    return l;
}

static sl_light directional(float x, float y, float z)
{
    sl_light l = sl_light_default();
    l.kind = SL_LIGHT_DIRECTIONAL;
    l.position = sl_v3(x, y, z);
    return l;
}

/* Light, eye and normal in line: N.L = 1, R.V = 1: every term at its peak. */
static void test_head_on(void **state)
{
    sl_lighting e = env1(point_at(0, 0, 8), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_material m = sl_material_default();
    sl_terms t;
    (void)state;
    sl_illuminate(&e, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.ambient.x, 0.2, 1e-6);   /* Ka*Ia */
    near(t.diffuse.y, 0.8, 1e-6);   /* Kd*IL*1 */
    near(t.specular.z, 1.0, 1e-6);  /* Ks*Is*1^50 */
    near(sl_terms_sum(&t).x, 1.0, 0); /* 2.0 clamped */
}

/* Directional light at 45 degrees, viewer straight above. */
static void test_45_degrees_reflect_and_halfway(void **state)
{
    double c = sqrt(0.5);
    double RdotV = c;                                 /* R = (-c, 0, c) */
    double NdotH = (1.0 + c) / sqrt(c * c + (1.0 + c) * (1.0 + c)); /* cos 22.5 */
    sl_lighting er = env1(directional(1, 0, 1), SL_SPECULAR_REFLECT, SL_VIEWER_INFINITE);
    sl_lighting eh = env1(directional(1, 0, 1), SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE);
    sl_material m = sl_material_default();
    sl_terms t;
    sl_light_detail d;
    (void)state;
    sl_illuminate(&er, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.diffuse.x, 0.8 * c, 1e-6);
    near(t.specular.x, pow(RdotV, 50), 1e-9);
    sl_illuminate(&eh, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.specular.x, pow(NdotH, 50), 1e-5);
    near(NdotH, cos(22.5 * SL_PI / 180.0), 1e-12);
    /* the working values a teaching tool prints */
    memset(&t, 0, sizeof t);
    sl_illuminate_light(&er, 0, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &d, &t);
    near(d.R.x, -c, 1e-6);
    near(d.R.z, c, 1e-6);
    near(d.NdotL, c, 1e-6);
    near(d.spec_base, RdotV, 1e-6);
}

/* Local viewer: V depends on P; a point off-axis sees a different R.V. */
static void test_local_vs_infinite_viewer(void **state)
{
    sl_lighting el = env1(point_at(0, 0, 10), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_lighting ei = env1(point_at(0, 0, 10), SL_SPECULAR_REFLECT, SL_VIEWER_INFINITE);
    sl_material m = sl_material_default();
    sl_vec3 P = sl_v3(3, 0, -4), N = sl_v3(0, 0, 1);
    /* L = normalize((0,0,10) - P) = (-3, 0, 14)/|..|; R = 2(N.L)N - L */
    double len = sqrt(9.0 + 196.0), Lx = -3 / len, Lz = 14 / len;
    double Rx = -Lx, Rz = 2 * Lz - Lz; /* 2(N.L)N_z - L_z with N.L = Lz */
    double Vlx = -3 / 5.0, Vlz = 4 / 5.0;
    sl_terms tl, ti;
    (void)state;
    sl_illuminate(&el, &m, P, N, &tl);
    sl_illuminate(&ei, &m, P, N, &ti);
    near(tl.specular.x, pow(Rx * Vlx + Rz * Vlz, 50), 1e-5);
    near(ti.specular.x, pow(Rz, 50), 1e-5);
}

/* f_i: no specular where N.L <= 0, even if R.V > 0. */
static void test_no_specular_behind(void **state)
{
    sl_lighting e = env1(directional(0.2f, 0, -1), SL_SPECULAR_REFLECT, SL_VIEWER_INFINITE);
    sl_lighting eh = env1(directional(0.2f, 0, -1), SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE);
    sl_material m = sl_material_default();
    sl_terms t;
    (void)state;
    sl_illuminate(&e, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.diffuse.x, 0, 0);
    near(t.specular.x, 0, 0);
    near(t.ambient.x, 0.2, 1e-6);
    sl_illuminate(&eh, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.specular.x, 0, 0);
}

/* Degenerate inputs: zero normal, light on the surface, eye on the surface. */
static void test_degenerate_vectors_make_no_nan(void **state)
{
    sl_lighting e = env1(point_at(1, 1, 1), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_lighting eh = env1(point_at(1, 1, 1), SL_SPECULAR_HALFWAY, SL_VIEWER_LOCAL);
    sl_material m = sl_material_default();
    sl_vec3 c;
    (void)state;
    c = sl_shade_point(&e, &m, sl_v3(0, 0, -1), sl_v3(0, 0, 0)); /* N = 0 */
    finite3(c);
    near(c.x, 0.2, 1e-6);
    c = sl_shade_point(&e, &m, sl_v3(1, 1, 1), sl_v3(0, 0, 1)); /* |L| = 0 */
    finite3(c);
    near(c.x, 0.2, 1e-6);
    c = sl_shade_point(&eh, &m, sl_v3(0, 0, 0), sl_v3(0, 0, 1)); /* |V| = 0 */
    finite3(c);
    c = sl_shade_point(&e, &m, sl_v3(NAN, 0, 0), sl_v3(0, 0, 1));
    assert_true(c.x >= 0.0f && c.x <= 1.0f);
    /* L + V = 0 in the halfway form: H undefined, taken as 0 */
    eh = env1(directional(0, 0, -1), SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE);
    c = sl_shade_point(&eh, &m, sl_v3(0, 0, -1), sl_v3(0, 0, 1));
    finite3(c);
}

static void test_spec_pow_edges(void **state)
{
    (void)state;
    near(sl_spec_pow(0.0f, 0.0f), 1, 0);      /* 0^0 = 1 as Mesa */
    near(sl_spec_pow(-0.5f, 0.0f), 1, 0);     /* max(x,0)^0 */
    near(sl_spec_pow(-0.5f, 10.0f), 0, 0);
    near(sl_spec_pow(NAN, 10.0f), 0, 0);
    near(sl_spec_pow(1.0000001f, 1e6f), 1, 0);
    near(sl_spec_pow(0.5f, 1e6f), 0, 0);
    near(sl_spec_pow(0.5f, 2.0f), 0.25, 1e-7);
    near(sl_spec_pow(0.999f, 1e4f), pow(0.999, 1e4), 1e-6);
    assert_true(isfinite(sl_spec_pow(0.9999999f, 1e30f)));
}

static void test_attenuation_and_spot(void **state)
{
    sl_light l = point_at(0, 0, 0);
    sl_lighting e;
    sl_material m = sl_material_default();
    sl_terms t;
    double cs = cos(20.0 * SL_PI / 180.0);
    (void)state;
    l.k0 = 1; l.k1 = 0.5f; l.k2 = 0.25f;               /* d = 2: 1/(1+1+1) */
    e = env1(l, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_illuminate(&e, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.diffuse.x, 0.8 / 3.0, 1e-6);
    near(t.ambient.x, 0.2 / 3.0, 1e-6);
    /* spotlight pointing down -z, exponent 2, cutoff 30: a point 20 degrees off axis */
    l = point_at(0, 0, 0);
    l.spot_direction = sl_v3(0, 0, -1);
    l.spot_exponent = 2;
    l.spot_cutoff = 30;
    e = env1(l, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_illuminate(&e, &m, sl_v3((float)tan(20.0 * SL_PI / 180.0), 0, -1), sl_v3(0, 0, 1), &t);
    near(t.ambient.x, 0.2 * cs * cs, 1e-5);
    l.spot_cutoff = 15;                                 /* now outside the cone */
    e = env1(l, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_illuminate(&e, &m, sl_v3((float)tan(20.0 * SL_PI / 180.0), 0, -1), sl_v3(0, 0, 1), &t);
    near(t.ambient.x + t.diffuse.x + t.specular.x, 0, 0);
    /* a zero denominator saturates instead of dividing by zero */
    l = point_at(0, 0, -2);
    l.k0 = 0; l.k1 = 1; l.k2 = 0;
    e = env1(l, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    finite3(sl_shade_point(&e, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1)));
}

static void test_sum_clamp_global_ambient_emission(void **state)
{
    sl_light ls[3];
    sl_lighting e;
    sl_mat4 id = sl_mat4_identity();
    sl_material m = sl_material_default();
    sl_terms t;
    int i;
    (void)state;
    for (i = 0; i < 3; i++) {
        ls[i] = directional(0, 0, 1);
        ls[i].diffuse = sl_v3(0.5f, 0, 0);
        ls[i].ambient = ls[i].specular = sl_v3(0, 0, 0);
    }
    m.ke = sl_v3(0, 0, 0.25f);
    sl_lighting_prepare(&e, ls, 3, &id, sl_v3(0.5f, 0.5f, 0.5f), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_illuminate(&e, &m, sl_v3(0, 0, -2), sl_v3(0, 0, 1), &t);
    near(t.diffuse.x, 3 * 0.8 * 0.5, 1e-6);   /* summed over lights: 1.2 */
    near(t.ambient.x, 0.2 * 0.5, 1e-6);       /* Ka*Ig only */
    near(t.emission.z, 0.25, 0);
    near(sl_terms_sum(&t).x, 1.0, 0);         /* clamped */
    near(sl_terms_sum(&t).z, 0.25 + 0.1, 1e-6);
}

/* Lights are given in world space and moved into eye space by the view. */
static void test_prepare_uses_view(void **state)
{
    sl_light l = point_at(2, 2, 5), d = directional(0, 0, 1);
    sl_mat4 v = sl_mat4_look_at(sl_v3(0, 0, 3), sl_v3(0, 0, 0), sl_v3(0, 1, 0));
    sl_mat4 v2 = sl_mat4_look_at(sl_v3(3, 0, 0), sl_v3(0, 0, 0), sl_v3(0, 1, 0));
    sl_lighting e;
    (void)state;
    sl_lighting_prepare(&e, &l, 1, &v, sl_v3(0, 0, 0), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    near(e.light[0].pos.x, 2, 1e-6);
    near(e.light[0].pos.z, 2, 1e-6);
    assert_int_equal(e.light[0].attenuated, 0);
    assert_int_equal(e.light[0].spot, 0);
    sl_lighting_prepare(&e, &d, 1, &v2, sl_v3(0, 0, 0), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    near(e.light[0].pos.x, -1, 1e-6); /* world +z is eye -x for a camera on +x */
}

/* Attenuation that does not depend on the distance (k1 = k2 = 0) is a
 * constant of the light: folded into its colours once, so that no method
 * evaluates it per pixel, and lit exactly as a light of those colours.
 * Directional lights are not attenuated at all (as in GL). */
static void test_constant_attenuation_is_folded(void **state)
{
    sl_light l = point_at(2, 2, 5), half = point_at(2, 2, 5), d = directional(0, 0, 1);
    sl_mat4 v = sl_mat4_look_at(sl_v3(0, 0, 3), sl_v3(0, 0, 0), sl_v3(0, 1, 0));
    sl_material m = sl_material_default();
    sl_lighting e, eh;
    sl_terms a, b;
    (void)state;
    l.k0 = 2.0f;
    half.ambient = half.diffuse = half.specular = sl_v3(0.5f, 0.5f, 0.5f);
    sl_lighting_prepare(&e, &l, 1, &v, sl_v3(0, 0, 0), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    sl_lighting_prepare(&eh, &half, 1, &v, sl_v3(0, 0, 0), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    assert_int_equal(e.light[0].attenuated, 0);
    assert_true(e.light[0].w0 == 0.5f);
    assert_true(e.light[0].IL.x == 0.5f && e.light[0].Is.y == 0.5f && e.light[0].Ia.z == 0.5f);
    sl_illuminate(&e, &m, sl_v3(0.1f, 0.2f, -2.0f), sl_v3(0.3f, 0.4f, 0.866f), &a);
    sl_illuminate(&eh, &m, sl_v3(0.1f, 0.2f, -2.0f), sl_v3(0.3f, 0.4f, 0.866f), &b);
    assert_memory_equal(&a, &b, sizeof a);
    l.k1 = 0.1f; /* depends on the distance: evaluated, nothing folded */
    sl_lighting_prepare(&e, &l, 1, &v, sl_v3(0, 0, 0), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    assert_int_equal(e.light[0].attenuated, 1);
    assert_true(e.light[0].w0 == 1.0f && e.light[0].IL.x == 1.0f);
    d.k0 = 2.0f;
    sl_lighting_prepare(&e, &d, 1, &v, sl_v3(0, 0, 0), SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL);
    assert_int_equal(e.light[0].attenuated, 0);
    assert_true(e.light[0].w0 == 1.0f && e.light[0].IL.x == 1.0f);
}

static void test_gl_shininess_cap(void **state)
{
    sl_lighting e = env1(directional(1, 0, 1), SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE);
    sl_material m = sl_material_default();
    double NdotH = cos(22.5 * SL_PI / 180.0);
    sl_terms t;
    (void)state;
    m.n = 1000;
    sl_illuminate(&e, &m, sl_v3(0, 0, -1), sl_v3(0, 0, 1), &t);
    near(t.specular.x, pow(NdotH, 1000), 1e-9);
    e.gl_shininess = 1;
    sl_illuminate(&e, &m, sl_v3(0, 0, -1), sl_v3(0, 0, 1), &t);
    near(t.specular.x, pow(NdotH, 128), 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_head_on),
        cmocka_unit_test(test_45_degrees_reflect_and_halfway),
        cmocka_unit_test(test_local_vs_infinite_viewer),
        cmocka_unit_test(test_no_specular_behind),
        cmocka_unit_test(test_degenerate_vectors_make_no_nan),
        cmocka_unit_test(test_spec_pow_edges),
        cmocka_unit_test(test_attenuation_and_spot),
        cmocka_unit_test(test_sum_clamp_global_ambient_emission),
        cmocka_unit_test(test_prepare_uses_view),
        cmocka_unit_test(test_constant_attenuation_is_folded),
        cmocka_unit_test(test_gl_shininess_cap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
