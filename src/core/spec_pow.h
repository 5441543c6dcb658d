/* spec_pow.h — the constants of max(x,0)^n (internal): sl_spec_pow
 * (light.c) and its vector lanes (pow_simd.h) do the same single-precision
 * operations in the same order, so every build gets the same bits.
 *
 *   x = m 2^e, m in [sqrt(1/2), sqrt(2)]   (a subnormal x scaled by 2^24 first)
 *   s = (m - 1) / (m + 1), |s| <= 0.1716
 *   log2 m = (2 / ln 2) (s + s^3/3 + s^5/5 + s^7/7 + s^9/9)   (next term under 1e-9)
 *   t = n (e + log2 m), in (-126, 0) or the power is 0
 *   k = t rounded to an integer, f = t - k exactly, |f| <= 1/2
 *   x^n = 2^k 2^f,  2^f = sum (f ln 2)^i / i!, i = 0 .. 7   (next term 5e-9)
 *
 * Single precision throughout, one division, no table: log2 m is found to
 * a few units in its last place, so t is off by about |t| 2^-22 and the
 * power by about (1 + |t|) 2^-22 of itself; tests/test_pow_simd.c checks
 * that bound against pow in double over every binade of (0, 1).  An 8-bit
 * channel needs 2^-9.
 */
#ifndef SCANLIT_SPEC_POW_H
#define SCANLIT_SPEC_POW_H

#define SL_POW_SQRT2 1.41421356f
#define SL_POW_TINY 1.17549435e-38f     /* the least normal float */
#define SL_POW_TWO24 16777216.0f
#define SL_POW_ROUND 12582912.0f        /* 1.5 2^23: adding it rounds to an integer */
#define SL_POW_LOW (-126.0f)            /* t below it: the power is 0 */
/* (2 / ln 2) / (2i + 1), i = 0 .. 4 */
#define SL_POW_L1 2.88539008f
#define SL_POW_L3 0.961796694f
#define SL_POW_L5 0.577078016f
#define SL_POW_L7 0.412198583f
#define SL_POW_L9 0.320598898f
/* (ln 2)^i / i!, i = 1 .. 7 */
#define SL_POW_E1 0.693147181f
#define SL_POW_E2 0.240226507f
#define SL_POW_E3 0.0555041087f
#define SL_POW_E4 0.00961812911f
#define SL_POW_E5 0.00133335581f
#define SL_POW_E6 0.000154035304f
#define SL_POW_E7 1.52527338e-05f

#endif
