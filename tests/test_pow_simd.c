/* test_pow_simd.c — max(x,0)^n: sl_spec_pow (light.c) within its stated
 * error of x^n over every binade of (0, 1) and several exponents, its
 * special cases, and its vector lanes (pow_simd.h: SSE2 and AVX2) the
 * same bits as it, everywhere tested. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/light.h"
#include "pow_simd.h"

static const float exponents[] = {0.25f, 1.0f, 2.5f, 10.0f, 50.0f, 128.0f, 1000.0f, 1e5f};
#define NEXP ((int)(sizeof exponents / sizeof exponents[0]))

static float float_of(uint32_t bits)
{
    float x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* spec_pow.h's bound: |p - x^n| <= (1 + |t|) 2^-22 x^n, t = n log2 x,
 * where x^n is a normal float; under that, p is 0 or below 2^-125. */
static void test_error_bound(void **state)
{
    long tested = 0, exact = 0;
    double worst = 0.0;
    int e;
    (void)state;
    for (e = 0; e < NEXP; e++) {
        uint32_t bits;
        for (bits = 1; bits < 0x3f800000u; bits += 613) { /* every binade, subnormals included */
            float x = float_of(bits), n = exponents[e], p = sl_spec_pow(x, n);
            double want = pow((double)x, (double)n), t = (double)n * log2((double)x);
            if (want >= (double)FLT_MIN) {
                double rel = fabs((double)p - want) / want / (1.0 + fabs(t));
                worst = rel > worst ? rel : worst;
                exact += p == (float)want;
                tested++;
            } else {
                assert_true(p >= 0.0f && p < ldexpf(1.0f, -125));
            }
        }
    }
    printf("  %ld powers: worst %.3g of (1 + |t|) x^n (bound %.3g), %.1f%% the nearest float\n", tested,
           worst, ldexp(1.0, -22), 100.0 * (double)exact / (double)tested);
    assert_true(tested > 2000000);
    assert_true(worst <= ldexp(1.0, -22));
}

/* max(x,0)^0 = 1, 0 for x <= 0 and NaN, 1 for x >= 1, powers that
 * underflow 0, and exact where the steps are: 2^-k. */
static void test_special_cases(void **state)
{
    (void)state;
    assert_true(sl_spec_pow(0.0f, 0.0f) == 1.0f && sl_spec_pow(-0.5f, 0.0f) == 1.0f);
    assert_true(sl_spec_pow(0.5f, NAN) == 1.0f);
    assert_true(sl_spec_pow(-0.5f, 10.0f) == 0.0f && sl_spec_pow(0.0f, 10.0f) == 0.0f);
    assert_true(sl_spec_pow(NAN, 10.0f) == 0.0f && sl_spec_pow(-INFINITY, 10.0f) == 0.0f);
    assert_true(sl_spec_pow(1.0f, 1e6f) == 1.0f && sl_spec_pow(1.0000001f, 50.0f) == 1.0f);
    assert_true(sl_spec_pow(INFINITY, 50.0f) == 1.0f);
    assert_true(sl_spec_pow(0.5f, 2.0f) == 0.25f && sl_spec_pow(0.25f, 0.5f) == 0.5f);
    assert_true(sl_spec_pow(0.5f, 126.0f) == ldexpf(1.0f, -126));
    assert_true(sl_spec_pow(0.5f, 1e6f) == 0.0f && sl_spec_pow(0.9999999f, 1e30f) == 0.0f);
    assert_true(sl_spec_pow(1e-30f, INFINITY) == 0.0f);
    assert_true(sl_spec_pow(1e-45f, 0.01f) > 0.3f); /* a subnormal base: (1.4e-45)^0.01 = 0.357 */
}

#if SL_SIMD
static void pow4(const float *x, float n, int live, float *out)
{
    _mm_storeu_ps(out, sl_pow4(_mm_loadu_ps(x), n, sl_mask4(live)));
}

#if SL_AVX2
__attribute__((target("avx2,popcnt"))) static void pow8(const float *x, float n, int live, float *out)
{
    _mm256_storeu_ps(out, sl_pow8(_mm256_loadu_ps(x), n, sl_mask8(live)));
}
#endif

/* lanes where bit k of live is set: sl_spec_pow's bits; others +0 */
static long check_lanes(const float *x, float n, int lanes, int live, const float *got)
{
    long differ = 0;
    int k;
    for (k = 0; k < lanes; k++) {
        float want = live >> k & 1 ? sl_spec_pow(x[k], n) : 0.0f;
        differ += memcmp(&want, &got[k], sizeof want) != 0;
    }
    return differ;
}

static const float odd[] = {-0.5f, -0.0f, 0.0f, NAN, 1.0f, 1.0000001f, INFINITY, -INFINITY,
                            1e-45f, 1e-40f, FLT_MIN, 0.70710677f, 0.70710683f, 0.99999994f, 0.5f, 1e-30f};
static const float odd_n[] = {0.0f, -1.0f, NAN, 1e-3f, 0.25f, 1.0f, 50.0f, 128.0f, 1e5f, 1e30f, INFINITY};

static void test_lanes_are_the_scalar_bits(void **state)
{
    long tested = 0, differ = 0;
    int e, k, avx2 = 0;
    float x[8], got[8];
    (void)state;
#if SL_AVX2
    avx2 = __builtin_cpu_supports("avx2");
#endif
    for (e = 0; e < NEXP; e++) {
        uint32_t bits = 1;
        while (bits < 0x3f800000u) {
            for (k = 0; k < 8; k++, bits += 977)
                x[k] = float_of(bits);
            pow4(x, exponents[e], 15, got);
            pow4(x + 4, exponents[e], 11, got + 4);
            differ += check_lanes(x, exponents[e], 4, 15, got) + check_lanes(x + 4, exponents[e], 4, 11, got + 4);
#if SL_AVX2
            if (avx2) {
                pow8(x, exponents[e], 0xbf, got);
                differ += check_lanes(x, exponents[e], 8, 0xbf, got);
            }
#endif
            tested += 8;
        }
    }
    for (e = 0; e < (int)(sizeof odd_n / sizeof odd_n[0]); e++) /* the special cases, in every lane */
        for (k = 0; k < (int)(sizeof odd / sizeof odd[0]); k += 8) {
            pow4(odd + k, odd_n[e], 15, got);
            pow4(odd + k + 4, odd_n[e], 15, got + 4);
            differ += check_lanes(odd + k, odd_n[e], 4, 15, got) + check_lanes(odd + k + 4, odd_n[e], 4, 15, got + 4);
#if SL_AVX2
            if (avx2) {
                pow8(odd + k, odd_n[e], 0xff, got);
                differ += check_lanes(odd + k, odd_n[e], 8, 0xff, got);
            }
#endif
            tested += 8;
        }
    printf("  %ld inputs (%s): %ld lanes differ from sl_spec_pow\n", tested, avx2 ? "SSE2 and AVX2" : "SSE2", differ);
    assert_true(tested > 1000000);
    assert_int_equal(differ, 0);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_bound),
        cmocka_unit_test(test_special_cases),
#if SL_SIMD
        cmocka_unit_test(test_lanes_are_the_scalar_bits),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
