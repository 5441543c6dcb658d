/* fastmath.h — the approximations the fast shading methods use (internal).
 *
 * Each states its error bound; tests/test_fastmath.c measures it.
 *
 * sl_rsqrt(x): 1/sqrt(x) from the exponent-halving initial guess and two
 *   Newton steps.  Relative error < 5e-6 for normal positive floats (one
 *   step alone leaves 1.75e-3, which would dim an n = 128 highlight by
 *   ~20%).  sl_rsqrt(0) is large but finite, so 0 * sl_rsqrt(0) = 0.
 * sl_fast_log2(x): log2 of a normal positive float: exponent plus an odd
 *   series in t = (m-1)/(m+1) with the mantissa m in [sqrt(1/2), sqrt(2)),
 *   |t| <= 0.1716, truncated after t^7 (series error < 5e-8); with float
 *   rounding the absolute error is < 2e-6 for x in [1/2, 1).
 * sl_fast_exp2(y): 2^y for y <= 0 (0 below -126): 2^round(y) from the
 *   exponent bits times a degree-6 series for 2^f, |f| <= 1/2; relative
 *   error < 3e-7.
 * sl_fast_pow(x, n) = 2^(n log2 x) for x in [1/2, 1), 0 < n <= 128:
 *   relative error < 1.2e-5 (a 1.0 highlight off by 0.003 LSB).
 */
#ifndef SCANLIT_FASTMATH_H
#define SCANLIT_FASTMATH_H

#include <stdint.h>
#include <string.h>

static inline float sl_rsqrt(float x)
{
    uint32_t i;
    float y;
    memcpy(&i, &x, sizeof i);
    i = 0x5f375a86u - (i >> 1);
    memcpy(&y, &i, sizeof y);
    y = y * (1.5f - 0.5f * x * y * y);
    y = y * (1.5f - 0.5f * x * y * y);
    return y;
}

static inline float sl_fast_log2(float x)
{
    uint32_t i;
    float m, t, t2;
    int e;
    memcpy(&i, &x, sizeof i);
    e = (int)((i >> 23) & 0xff) - 127;
    i = (i & 0x007fffffu) | 0x3f800000u; /* mantissa in [1,2) */
    memcpy(&m, &i, sizeof m);
    if (m > 1.41421356f) { /* to [sqrt(1/2), sqrt(2)) */
        m *= 0.5f;
        e += 1;
    }
    t = (m - 1.0f) / (m + 1.0f);
    t2 = t * t;
    /* log2(m) = (2/ln2) (t + t^3/3 + t^5/5 + t^7/7 + ...) */
    return (float)e + t * (2.88539008f + t2 * (0.96179669f + t2 * (0.57707801f + t2 * 0.41219858f)));
}

static inline float sl_fast_exp2(float y)
{
    float k, f, p, s;
    int32_t ki;
    uint32_t bits;
    if (!(y > -126.0f))
        return 0.0f;
    if (y > 0.0f)
        y = 0.0f;
    k = (float)(int32_t)(y - 0.5f);  /* round to nearest for y <= 0 */
    ki = (int32_t)k;
    f = y - k;                        /* in [-1/2, 1/2] */
    /* 2^f = e^(f ln2), Taylor to degree 6 */
    p = f * 0.69314718f;
    s = 1.0f + p * (1.0f + p * (0.5f + p * (0.16666667f + p * (0.04166667f +
        p * (0.00833333f + p * 0.00138889f)))));
    bits = (uint32_t)(ki + 127) << 23;
    memcpy(&k, &bits, sizeof k);
    return s * k;
}

/* x^n for x in (0,1), n > 0 (callers handle x <= 0, x >= 1 and n = 0). */
static inline float sl_fast_pow(float x, float n)
{
    return sl_fast_exp2(n * sl_fast_log2(x));
}

/* max(base,0)^n for the specular term, with n = 0 giving 1 and any base at
 * or below spec_min (where the term is under 1/16 LSB) giving 0. */
static inline float sl_fast_spec(float base, float n, float spec_min)
{
    if (!(n > 0.0f))
        return 1.0f;
    if (!(base > spec_min) || !(base > 0.0f))
        return 0.0f;
    return base >= 1.0f ? 1.0f : sl_fast_pow(base, n);
}

#endif
