/* test_metrics.c — image comparison (src/reference/metrics.c): hand-computed cases on
 * tiny images, coverage from masks and from a background colour, the
 * summary line, the heat map, and a random case against a direct
 * evaluation of the definitions. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/metrics.h"

/* |a - b| <= eps, in double (cmocka 1.1 compares floats only). */
#define assert_near(a, b, eps)                                                            \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(fabs(a_ - b_) <= (eps))) {                                                  \
            print_error("%s = %.17g, want %.17g (within %g)\n", #a, a_, b_, (double)(eps)); \
            fail();                                                                       \
        }                                                                                 \
    } while (0)

static void set_px(uint8_t *img, int i, int r, int g, int b)
{
    img[3 * i] = (uint8_t)r;
    img[3 * i + 1] = (uint8_t)g;
    img[3 * i + 2] = (uint8_t)b;
}

static void test_identical(void **state)
{
    uint8_t a[3 * 6];
    sl_metrics m;
    int i;
    (void)state;
    for (i = 0; i < 18; i++)
        a[i] = (uint8_t)(i * 13);
    assert_int_equal(sl_metrics_compute(3, 2, a, NULL, a, NULL, NULL, &m, NULL), SL_OK);
    assert_int_equal(m.pixels, 6);
    assert_int_equal(m.covered_both, 6);
    assert_int_equal(m.coverage_mismatch, 0);
    assert_int_equal(m.channels, 18);
    assert_int_equal(m.max_abs, 0);
    assert_true(m.rmse == 0.0);
    assert_true(m.psnr == SL_PSNR_CAP);
    assert_true(m.exact_pct == 100.0);
    assert_true(m.within1_pct == 100.0);
}

/* 2x2, all covered.  Channel differences 1,0,0 | 3,0,0 | 0,0,0 | 5,0,2:
 * sum of squares 39 over 12 channels, 8 exact, 9 within 1, max 5. */
static void test_hand_computed(void **state)
{
    uint8_t a[12], b[12], mask[4] = {1, 1, 1, 1};
    sl_metrics m;
    (void)state;
    set_px(a, 0, 0, 0, 0);       set_px(b, 0, 1, 0, 0);
    set_px(a, 1, 10, 10, 10);    set_px(b, 1, 13, 10, 10);
    set_px(a, 2, 7, 8, 9);       set_px(b, 2, 7, 8, 9);
    set_px(a, 3, 255, 0, 0);     set_px(b, 3, 250, 0, 2);
    assert_int_equal(sl_metrics_compute(2, 2, a, mask, b, mask, NULL, &m, NULL), SL_OK);
    assert_int_equal(m.channels, 12);
    assert_int_equal(m.max_abs, 5);
    assert_near(m.rmse, sqrt(39.0 / 12.0), 1e-12);
    assert_near(m.exact_pct, 100.0 * 8.0 / 12.0, 1e-12);
    assert_near(m.within1_pct, 100.0 * 9.0 / 12.0, 1e-12);
    assert_near(m.psnr, 20.0 * log10(255.0 / sqrt(3.25)), 1e-12);
    /* symmetric in its two images */
    assert_int_equal(sl_metrics_compute(2, 2, b, mask, a, mask, NULL, &m, NULL), SL_OK);
    assert_near(m.rmse, sqrt(3.25), 1e-12);
}

/* Masks: a covers pixels 0,1; b covers 0,2.  Only pixel 0 is measured;
 * pixels 1 and 2 are mismatches; the huge differences there do not count. */
static void test_masks(void **state)
{
    uint8_t a[12] = {0}, b[12] = {0};
    uint8_t ma[4] = {1, 1, 0, 0}, mb[4] = {1, 0, 1, 0};
    sl_metrics m;
    (void)state;
    set_px(a, 0, 100, 100, 100); set_px(b, 0, 102, 100, 100);
    set_px(a, 1, 255, 255, 255); set_px(b, 2, 255, 255, 255);
    set_px(a, 3, 0, 0, 0);       set_px(b, 3, 200, 0, 0);
    assert_int_equal(sl_metrics_compute(2, 2, a, ma, b, mb, NULL, &m, NULL), SL_OK);
    assert_int_equal(m.covered_both, 1);
    assert_int_equal(m.coverage_mismatch, 2);
    assert_near(m.coverage_mismatch_pct, 50.0, 1e-12);
    assert_int_equal(m.channels, 3);
    assert_int_equal(m.max_abs, 2);
    assert_near(m.rmse, sqrt(4.0 / 3.0), 1e-12);
    assert_near(m.within1_pct, 100.0 * 2.0 / 3.0, 1e-12);
}

/* No mask: coverage is "differs from bg".  bg = (10,20,30). */
static void test_background_coverage(void **state)
{
    const uint8_t bg[3] = {10, 20, 30};
    uint8_t a[12], b[12], ones[4] = {1, 1, 1, 1};
    sl_metrics m;
    (void)state;
    set_px(a, 0, 10, 20, 30); set_px(b, 0, 10, 20, 30); /* neither */
    set_px(a, 1, 10, 20, 31); set_px(b, 1, 10, 20, 30); /* a only */
    set_px(a, 2, 50, 50, 50); set_px(b, 2, 53, 50, 50); /* both */
    set_px(a, 3, 10, 20, 30); set_px(b, 3, 0, 0, 0);    /* b only */
    assert_int_equal(sl_metrics_compute(2, 2, a, NULL, b, NULL, bg, &m, NULL), SL_OK);
    assert_int_equal(m.covered_both, 1);
    assert_int_equal(m.coverage_mismatch, 2);
    assert_int_equal(m.max_abs, 3);
    assert_near(m.rmse, sqrt(3.0), 1e-12);
    /* a mask on one side overrides the background test on that side */
    assert_int_equal(sl_metrics_compute(2, 2, a, ones, b, NULL, bg, &m, NULL), SL_OK);
    assert_int_equal(m.covered_both, 2);
    assert_int_equal(m.coverage_mismatch, 2);
    /* neither masks nor bg: everything is covered */
    assert_int_equal(sl_metrics_compute(2, 2, a, NULL, b, NULL, NULL, &m, NULL), SL_OK);
    assert_int_equal(m.covered_both, 4);
    assert_int_equal(m.coverage_mismatch, 0);
    assert_int_equal(m.max_abs, 30);
}

static void test_nothing_covered(void **state)
{
    uint8_t a[6] = {1, 2, 3, 4, 5, 6}, b[6] = {9, 9, 9, 9, 9, 9}, ma[2] = {1, 0}, mb[2] = {0, 0};
    sl_metrics m;
    (void)state;
    assert_int_equal(sl_metrics_compute(2, 1, a, ma, b, mb, NULL, &m, NULL), SL_OK);
    assert_int_equal(m.covered_both, 0);
    assert_int_equal(m.coverage_mismatch, 1);
    assert_int_equal(m.channels, 0);
    assert_true(m.rmse == 0.0 && m.psnr == SL_PSNR_CAP && m.max_abs == 0);
    assert_true(m.exact_pct == 100.0 && m.within1_pct == 100.0);
}

static void test_bad_arguments(void **state)
{
    uint8_t a[3] = {0};
    sl_metrics m;
    sl_error err;
    (void)state;
    sl_error_clear(&err);
    assert_int_equal(sl_metrics_compute(1, 1, a, NULL, NULL, NULL, NULL, &m, &err), SL_FAIL);
    assert_true(err.msg[0] != 0);
    assert_int_equal(sl_metrics_compute(0, 1, a, NULL, a, NULL, NULL, &m, &err), SL_FAIL);
    assert_int_equal(sl_metrics_compute(1, 16385, a, NULL, a, NULL, NULL, &m, &err), SL_FAIL);
    assert_int_equal(sl_metrics_heatmap(1, 1, a, NULL, a, NULL, NULL, 1, NULL, &err), SL_FAIL);
}

static void test_format(void **state)
{
    sl_metrics m;
    char buf[256], tiny[8];
    (void)state;
    memset(&m, 0, sizeof m);
    m.coverage_mismatch = 12;
    m.coverage_mismatch_pct = 100.0 * 12.0 / 262144.0;
    m.exact_pct = 97.123449;
    m.within1_pct = 100.0;
    m.max_abs = 3;
    m.rmse = 0.1704;
    assert_string_equal(sl_metrics_format(&m, buf, sizeof buf),
                        "coverage_mismatch=12 (0.0046%) exact=97.1234% within1=100.0000% max=3 rmse=0.170");
    assert_string_equal(sl_metrics_format(&m, tiny, sizeof tiny), "coverag");
}

static void test_heat_ramp(void **state)
{
    uint8_t c[3];
    int v, last = -1;
    (void)state;
    sl_heat_color(0, c);
    assert_true(c[0] == 0 && c[1] == 0 && c[2] == 0);
    sl_heat_color(64, c);
    assert_true(c[0] == 0 && c[1] == 0 && c[2] == 255);
    sl_heat_color(128, c);
    assert_true(c[0] == 0 && c[1] == 255 && c[2] == 0);
    sl_heat_color(192, c);
    assert_true(c[0] == 255 && c[1] == 255 && c[2] == 0);
    sl_heat_color(255, c);
    assert_true(c[0] == 255 && c[1] == 255 && c[2] == 255);
    sl_heat_color(1000, c);
    assert_true(c[0] == 255 && c[1] == 255 && c[2] == 255);
    /* luminance never drops along the ramp, and only 0 is black */
    for (v = 0; v <= 255; v++) {
        int lum;
        sl_heat_color(v, c);
        lum = 2 * c[0] + 5 * c[1] + c[2];
        assert_true(lum >= last);
        assert_true(v == 0 || lum > 0);
        assert_false(c[0] == SL_HEAT_MISMATCH_R && c[1] == SL_HEAT_MISMATCH_G &&
                     c[2] == SL_HEAT_MISMATCH_B);
        last = lum;
    }
}

static void test_heatmap(void **state)
{
    uint8_t a[12], b[12], out[12], want[3];
    uint8_t ma[4] = {1, 1, 1, 0}, mb[4] = {1, 1, 0, 0};
    (void)state;
    set_px(a, 0, 9, 9, 9);    set_px(b, 0, 9, 9, 9);     /* equal */
    set_px(a, 1, 9, 9, 9);    set_px(b, 1, 10, 13, 9);   /* max diff 4 */
    set_px(a, 2, 1, 1, 1);    set_px(b, 2, 1, 1, 1);     /* a only */
    set_px(a, 3, 1, 1, 1);    set_px(b, 3, 200, 1, 1);   /* neither */
    assert_int_equal(sl_metrics_heatmap(2, 2, a, ma, b, mb, NULL, 16, out, NULL), SL_OK);
    assert_true(out[0] == 0 && out[1] == 0 && out[2] == 0);
    sl_heat_color(64, want);
    assert_memory_equal(out + 3, want, 3);
    assert_true(out[6] == 255 && out[7] == 0 && out[8] == 255);
    assert_true(out[9] == SL_HEAT_EMPTY && out[10] == SL_HEAT_EMPTY && out[11] == SL_HEAT_EMPTY);
    /* automatic gain: the worst measured pixel is white */
    assert_int_equal(sl_metrics_heatmap(2, 2, a, ma, b, mb, NULL, 0, out, NULL), SL_OK);
    assert_true(out[3] == 255 && out[4] == 255 && out[5] == 255);
    /* saturation */
    assert_int_equal(sl_metrics_heatmap(2, 2, a, ma, b, mb, NULL, 100, out, NULL), SL_OK);
    assert_true(out[3] == 255 && out[4] == 255 && out[5] == 255);
}

/* Random images and masks, against the definitions evaluated directly. */
static void test_random_against_definition(void **state)
{
    enum { W = 37, H = 23, N = W * H };
    uint8_t a[3 * N], b[3 * N], ma[N], mb[N];
    double sq = 0.0;
    long both = 0, mis = 0, ex = 0, w1 = 0;
    int i, c, mx = 0;
    sl_metrics m;
    (void)state;
    srand(12345);
    for (i = 0; i < N; i++) {
        ma[i] = (uint8_t)(rand() % 5 != 0);
        mb[i] = (uint8_t)(rand() % 5 != 0);
        for (c = 0; c < 3; c++) {
            a[3 * i + c] = (uint8_t)(rand() % 256);
            b[3 * i + c] = (uint8_t)(rand() % 3 == 0 ? a[3 * i + c] : rand() % 256);
        }
        mis += ma[i] != mb[i];
        if (!(ma[i] && mb[i]))
            continue;
        both++;
        for (c = 0; c < 3; c++) {
            int d = abs(a[3 * i + c] - b[3 * i + c]);
            sq += (double)d * d;
            ex += d == 0;
            w1 += d <= 1;
            mx = d > mx ? d : mx;
        }
    }
    assert_int_equal(sl_metrics_compute(W, H, a, ma, b, mb, NULL, &m, NULL), SL_OK);
    assert_int_equal(m.covered_both, both);
    assert_int_equal(m.coverage_mismatch, mis);
    assert_int_equal(m.max_abs, mx);
    assert_near(m.rmse, sqrt(sq / (3.0 * both)), 1e-9);
    assert_near(m.exact_pct, 100.0 * ex / (3.0 * both), 1e-9);
    assert_near(m.within1_pct, 100.0 * w1 / (3.0 * both), 1e-9);
    assert_near(m.coverage_mismatch_pct, 100.0 * mis / N, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identical),
        cmocka_unit_test(test_hand_computed),
        cmocka_unit_test(test_masks),
        cmocka_unit_test(test_background_coverage),
        cmocka_unit_test(test_nothing_covered),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_heat_ramp),
        cmocka_unit_test(test_heatmap),
        cmocka_unit_test(test_random_against_definition),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
