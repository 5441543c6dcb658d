/* test_pow_simd.c — src/core/pow_simd.h, exact Phong's power in vector
 * lanes: within one ulp of the correctly rounded x^n everywhere tested and
 * correctly rounded almost everywhere, sl_spec_pow's special cases, the
 * tables against the C library, the SSE2 and AVX2 versions the same
 * bits. */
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
#include "pow_simd.h"

#if SL_SIMD
/* The float nearest x^n (x^n in double is within 1e-15 of it). */
static float want_pow(float x, float n)
{
    return (float)pow((double)x, (double)n);
}

static int32_t ulps(float a, float b)
{
    int32_t ia, ib;
    memcpy(&ia, &a, 4);
    memcpy(&ib, &b, 4);
    return ia > ib ? ia - ib : ib - ia;
}

static void pow4(const float *x, float n, float *out)
{
    _mm_storeu_ps(out, sl_pow4(_mm_loadu_ps(x), n, sl_mask4(15)));
}

#if SL_AVX2
__attribute__((target("avx2,popcnt"))) static void pow8(const float *x, float n, float *out)
{
    _mm256_storeu_ps(out, sl_pow8(_mm256_loadu_ps(x), n, sl_mask8(255)));
}
#endif

static const float exponents[] = {0.25f, 1.0f, 2.5f, 10.0f, 50.0f, 128.0f, 1000.0f, 1e5f};

static void test_within_one_ulp(void **state)
{
    size_t e;
    long tested = 0, rounded = 0;
    int32_t worst = 0;
    (void)state;
    for (e = 0; e < sizeof exponents / sizeof exponents[0]; e++) {
        float n = exponents[e], x[4], got[4];
        uint32_t bits;
        int k = 0;
        /* every 613th float in (0, 1): all binades, denormals included */
        for (bits = 1; bits < 0x3f800000u; bits += 613) {
            memcpy(&x[k], &bits, 4);
            if (++k == 4) {
                pow4(x, n, got);
                for (k = 0; k < 4; k++) {
                    int32_t u = ulps(got[k], want_pow(x[k], n));
                    worst = u > worst ? u : worst;
                    rounded += u == 0;
                    tested++;
                }
                k = 0;
            }
        }
    }
    printf("  %ld powers: %ld correctly rounded, worst %d ulp\n", tested, rounded, (int)worst);
    assert_true(tested >= 8L * (0x3f800000L / 613 - 4));
    assert_true(worst <= 1);
    assert_true((double)rounded >= 0.99999 * (double)tested);
}

/* sl_spec_pow's cases: 0 for x <= 0 and NaN, 1 for x >= 1, 0 off the mask. */
static void test_special_cases(void **state)
{
    const float x[4] = {-0.5f, 0.0f, NAN, 1.0f}, y[4] = {1.0000001f, INFINITY, 0.5f, 0.5f};
    float got[4];
    (void)state;
    pow4(x, 50.0f, got);
    assert_true(got[0] == 0.0f && got[1] == 0.0f && got[2] == 0.0f && got[3] == 1.0f);
    pow4(y, 50.0f, got);
    assert_true(got[0] == 1.0f && got[1] == 1.0f && got[2] == want_pow(0.5f, 50.0f));
    _mm_storeu_ps(got, sl_pow4(_mm_loadu_ps(y), 2.0f, sl_mask4(5))); /* lanes 0 and 2 only */
    assert_true(got[0] == 1.0f && got[1] == 0.0f && got[2] == 0.25f && got[3] == 0.0f);
    /* a power that underflows: 0, not garbage from the exponent */
    pow4(x + 0, 1e30f, got);
    assert_true(got[3] == 1.0f);
    {
        const float z[4] = {0.5f, 0.999f, 1e-30f, 0.9999999f};
        pow4(z, 1e30f, got);
        assert_true(got[0] == 0.0f && got[1] == 0.0f && got[2] == 0.0f && got[3] == 0.0f);
    }
}

/* The tables of pow_tables.c: r_j within 2^-9 of 1 / c_j with at most 9
 * significant bits (so that m r_j is exact for a 24-bit mantissa), u =
 * m r_j - 1 under 0.0046 over the whole interval of j, l_j = -log2 r_j
 * and t_j = 2^(j / 64) to within an ulp of the C library's. */
static void test_tables(void **state)
{
    int j;
    (void)state;
    for (j = 0; j < 128; j++) {
        double c = 1.0 + (j + 0.5) / 128.0, r = sl_pow_r[j], lo = 1.0 + j / 128.0, hi = lo + 1.0 / 128.0;
        double scaled = ldexp(r, 9 - ilogb(r) - 1);
        assert_true(fabs(r * c - 1.0) <= ldexp(1.0, -9));
        assert_true(scaled == floor(scaled)); /* 9 significant bits */
        assert_true(fabs(lo * r - 1.0) < 0.0046 && fabs(hi * r - 1.0) < 0.0046);
        assert_true(fabs(sl_pow_l[j] + log2(r)) <= 2.0 * DBL_EPSILON);
    }
    for (j = 0; j < 64; j++)
        assert_true(fabs(sl_pow_t[j] - exp2(j / 64.0)) <= sl_pow_t[j] * DBL_EPSILON);
}

static void test_sse2_and_avx2_agree(void **state)
{
#if SL_AVX2
    size_t e;
    long differ = 0, tested = 0;
    (void)state;
    if (!__builtin_cpu_supports("avx2"))
        skip();
    for (e = 0; e < sizeof exponents / sizeof exponents[0]; e++) {
        uint32_t bits = 0x00000001u;
        while (bits < 0x3f800000u) {
            float x[8], a[8], b[8];
            int k;
            for (k = 0; k < 8; k++, bits += 977)
                memcpy(&x[k], &bits, 4);
            pow4(x, exponents[e], a);
            pow4(x + 4, exponents[e], a + 4);
            pow8(x, exponents[e], b);
            differ += memcmp(a, b, sizeof a) != 0;
            tested++;
        }
    }
    printf("  %ld groups of eight: %ld differ\n", tested, differ);
    assert_true(tested > 1000);
    assert_int_equal(differ, 0);
#else
    (void)state;
    skip();
#endif
}
#endif

int main(void)
{
#if SL_SIMD
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_within_one_ulp),
        cmocka_unit_test(test_special_cases),
        cmocka_unit_test(test_tables),
        cmocka_unit_test(test_sse2_and_avx2_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
#else
    printf("a build without vector loops: nothing to test\n");
    return 0;
#endif
}
