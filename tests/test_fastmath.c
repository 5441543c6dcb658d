/* test_fastmath.c — src/core/fastmath.h: the error bounds its comments state. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include "testutil.h"
#include "fastmath.h"

static void test_rsqrt_bound(void **state)
{
    double worst = 0;
    float x;
    (void)state;
    for (x = 1e-30f; x < 1e30f; x *= 1.0003f) {
        double want = 1.0 / sqrt((double)x), e = fabs(sl_rsqrt(x) - want) / want;
        worst = e > worst ? e : worst;
    }
    printf("  rsqrt: max relative error %.3g (bound 5e-6)\n", worst);
    assert_true(worst < 5e-6);
    assert_true(isfinite(sl_rsqrt(0.0f)) && 0.0f * sl_rsqrt(0.0f) == 0.0f);
}

static void test_log2_exp2_bounds(void **state)
{
    double wl = 0, we = 0;
    float x, y;
    (void)state;
    for (x = 0.5f; x < 1.0f; x += 1e-6f) {
        double e = fabs(sl_fast_log2(x) - log2((double)x));
        wl = e > wl ? e : wl;
    }
    for (y = -125.0f; y <= 0.0f; y += 1e-4f) {
        double want = exp2((double)y), e = fabs(sl_fast_exp2(y) - want) / want;
        we = e > we ? e : we;
    }
    printf("  log2 on [1/2,1): max abs error %.3g (bound 2e-6); exp2: max rel error %.3g (bound 3e-7)\n", wl, we);
    assert_true(wl < 2e-6);
    assert_true(we < 3e-7);
    assert_true(sl_fast_exp2(-200.0f) == 0.0f);
}

static void test_pow_bound(void **state)
{
    double worst = 0;
    float n, x;
    (void)state;
    for (n = 0.5f; n <= 128.0f; n *= 1.5f)
        for (x = 0.5f; x < 1.0f; x += 2e-6f) {
            double want = pow((double)x, (double)n), e = fabs(sl_fast_pow(x, n) - want) / want;
            worst = e > worst ? e : worst;
        }
    printf("  pow on [1/2,1), n <= 128: max relative error %.3g (bound 1.2e-5)\n", worst);
    assert_true(worst < 1.2e-5);
}

static void test_fast_spec_edges(void **state)
{
    (void)state;
    assert_true(sl_fast_spec(0.3f, 0.0f, 0.5f) == 1.0f);   /* 0^0 = 1 */
    assert_true(sl_fast_spec(-0.3f, 10.0f, -1.0f) == 0.0f);
    assert_true(sl_fast_spec(NAN, 10.0f, -1.0f) == 0.0f);
    assert_true(sl_fast_spec(0.8f, 50.0f, 0.85f) == 0.0f);  /* under the threshold */
    assert_true(sl_fast_spec(1.5f, 50.0f, 0.85f) == 1.0f);
    assert_true(fabsf(sl_fast_spec(0.9f, 50.0f, 0.85f) - powf(0.9f, 50.0f)) < 1e-6f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rsqrt_bound),
        cmocka_unit_test(test_log2_exp2_bounds),
        cmocka_unit_test(test_pow_bound),
        cmocka_unit_test(test_fast_spec_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
