/* test_math.c — src/core/math.c: matrices against their defining formulas. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include "testutil.h"
#include "scanlit/math.h"

#define EPS 1e-5f
#define A(mat, row, col) ((mat).m[(col) * 4 + (row)])

static void assert_near(float got, float want, float eps)
{
    if (!(fabsf(got - want) <= eps))
        fail_msg("got %.9g, want %.9g (eps %g)", got, want, eps);
}

static void assert_v3(sl_vec3 a, float x, float y, float z)
{
    assert_near(a.x, x, EPS);
    assert_near(a.y, y, EPS);
    assert_near(a.z, z, EPS);
}

static void test_mul_identity_and_order(void **state)
{
    sl_mat4 t = sl_mat4_translate(1, 2, 3), s = sl_mat4_scale(2, 2, 2), i = sl_mat4_identity();
    sl_mat4 ts = sl_mat4_mul(&t, &s), st = sl_mat4_mul(&s, &t), ti = sl_mat4_mul(&t, &i);
    (void)state;
    assert_memory_equal(ti.m, t.m, sizeof t.m);
    /* T*S scales first: (1,1,1) -> (2,2,2) -> (3,4,5) */
    assert_v3(sl_mat4_mul_point(&ts, sl_v3(1, 1, 1)), 3, 4, 5);
    /* S*T translates first: (1,1,1) -> (2,3,4) -> (4,6,8) */
    assert_v3(sl_mat4_mul_point(&st, sl_v3(1, 1, 1)), 4, 6, 8);
    /* directions ignore translation */
    assert_v3(sl_mat4_mul_dir(&t, sl_v3(1, 0, 0)), 1, 0, 0);
}

static void test_rotate_right_handed(void **state)
{
    sl_mat4 rz = sl_mat4_rotate(90, sl_v3(0, 0, 1)), rx = sl_mat4_rotate(90, sl_v3(1, 0, 0));
    sl_mat4 r0 = sl_mat4_rotate(37, sl_v3(0, 0, 0));
    (void)state;
    assert_v3(sl_mat4_mul_dir(&rz, sl_v3(1, 0, 0)), 0, 1, 0);
    assert_v3(sl_mat4_mul_dir(&rx, sl_v3(0, 1, 0)), 0, 0, 1);
    assert_v3(sl_mat4_mul_dir(&r0, sl_v3(1, 2, 3)), 1, 2, 3); /* zero axis: identity */
}

static void test_look_at_canonical(void **state)
{
    sl_mat4 v = sl_mat4_look_at(sl_v3(0, 0, 3), sl_v3(0, 0, 0), sl_v3(0, 1, 0));
    sl_mat4 v2 = sl_mat4_look_at(sl_v3(5, 0, 0), sl_v3(0, 0, 0), sl_v3(0, 1, 0));
    (void)state;
    assert_v3(sl_mat4_mul_point(&v, sl_v3(0, 0, 0)), 0, 0, -3);
    assert_v3(sl_mat4_mul_point(&v, sl_v3(2, 2, 5)), 2, 2, 2);
    /* camera on +x looking at the origin: world -z is to its right (+x eye) */
    assert_v3(sl_mat4_mul_point(&v2, sl_v3(0, 0, 0)), 0, 0, -5);
    assert_v3(sl_mat4_mul_dir(&v2, sl_v3(0, 0, -1)), 1, 0, 0);
}

static void test_perspective_maps_near_far(void **state)
{
    float n = 1, f = 10, t = 0.5f; /* tan(fovy/2) */
    float fovy = 2.0f * atanf(t) * 180.0f / (float)SL_PI;
    sl_mat4 p = sl_mat4_perspective(fovy, 2.0f, n, f);
    sl_vec4 a = sl_mat4_mul_vec4(&p, sl_v4(0, 0, -n, 1));
    sl_vec4 b = sl_mat4_mul_vec4(&p, sl_v4(0, 0, -f, 1));
    sl_vec4 c = sl_mat4_mul_vec4(&p, sl_v4(2.0f * t * 4, t * 4, -4, 1)); /* top right corner at z=-4 */
    (void)state;
    assert_near(a.z / a.w, -1, EPS);
    assert_near(b.z / b.w, 1, EPS);
    assert_near(c.x / c.w, 1, EPS);
    assert_near(c.y / c.w, 1, EPS);
    assert_near(c.w, 4, EPS);
    assert_near(A(p, 3, 2), -1, 0);
}

static void test_inverse(void **state)
{
    sl_mat4 r = sl_mat4_rotate(33, sl_v3(1, 2, 3)), t = sl_mat4_translate(4, -5, 6);
    sl_mat4 s = sl_mat4_scale(2, 3, 0.5f), rt = sl_mat4_mul(&r, &t), m = sl_mat4_mul(&rt, &s);
    sl_mat4 inv, prod, sing = sl_mat4_scale(1, 0, 1);
    int i;
    (void)state;
    assert_int_equal(sl_mat4_inverse(&m, &inv), 1);
    prod = sl_mat4_mul(&m, &inv);
    for (i = 0; i < 16; i++)
        assert_near(prod.m[i], (i % 5 == 0) ? 1.0f : 0.0f, 1e-5f);
    assert_int_equal(sl_mat4_inverse(&sing, &inv), 0);
}

/* Under non-uniform scale a normal transformed by the inverse transpose
 * stays perpendicular to the transformed surface; by M itself it does not. */
static void test_normal_matrix_keeps_perpendicular(void **state)
{
    sl_mat4 m = sl_mat4_scale(4, 1, 1), nm = sl_mat4_normal_matrix(&m);
    sl_vec3 tangent = sl_v3(1, -1, 0), normal = sl_v3(1, 1, 0); /* plane x + y = c */
    sl_vec3 t2 = sl_mat4_mul_dir(&m, tangent), n2 = sl_mat4_mul_dir(&nm, normal), bad = sl_mat4_mul_dir(&m, normal);
    (void)state;
    assert_near(sl_v3_dot(t2, n2), 0, EPS);
    assert_true(fabsf(sl_v3_dot(t2, bad)) > 1.0f);
}

static void test_vector_helpers(void **state)
{
    sl_vec3 z = sl_v3_normalize(sl_v3(0, 0, 0)), nan = sl_v3_normalize(sl_v3(NAN, 0, 0));
    sl_vec3 big = sl_v3_normalize(sl_v3(INFINITY, 0, 0));
    (void)state;
    assert_v3(sl_v3_normalize(sl_v3(3, 0, 4)), 0.6f, 0, 0.8f);
    assert_v3(z, 0, 0, 0);
    assert_v3(nan, 0, 0, 0);
    assert_v3(big, 0, 0, 0);
    assert_v3(sl_v3_cross(sl_v3(1, 0, 0), sl_v3(0, 1, 0)), 0, 0, 1);
    assert_near(sl_clampf(NAN, 0, 1), 0, 0);
    assert_near(sl_clampf(2, 0, 1), 1, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mul_identity_and_order),
        cmocka_unit_test(test_rotate_right_handed),
        cmocka_unit_test(test_look_at_canonical),
        cmocka_unit_test(test_perspective_maps_near_far),
        cmocka_unit_test(test_inverse),
        cmocka_unit_test(test_normal_matrix_keeps_perpendicular),
        cmocka_unit_test(test_vector_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
