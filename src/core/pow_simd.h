/* pow_simd.h — max(x,0)^n in vector lanes for exact Phong (internal;
 * SL_SIMD builds).
 *
 * sl_spec_pow (light.c) is the scalar reference: powf of the C library.
 * The lanes compute the same power as 2^(n log2 x) in double precision:
 *
 *   x = m 2^e, m in [sqrt(1/2), sqrt(2));  s = (m - 1) / (m + 1),
 *   ln m = 2 s (1 + s^2/3 + s^4/5 + ... + s^16/17)      |s| <= 0.1716
 *   t = n (e + ln m / ln 2);   t = k + f, k an integer, |f| <= 1/2,
 *   2^f = sum (f ln 2)^i / i!, i = 0 .. 11;   x^n = 2^f 2^k
 *
 * (both series by Estrin's scheme, eight multiply-adds deep where
 * Horner's rule is 16 and 22: the power is a dependency chain, and its
 * latency was most of an exact Phong pixel's time).
 *
 * The truncation errors are below 1e-12 relative (t is clamped at -200,
 * where the float result is 0), so the one rounding that counts is the
 * last, double to float: the result is powf's correctly rounded value,
 * or one ulp from it where the exact power lies within about 1e-9 ulp of
 * a midpoint.  The SSE2 (two doubles a step) and AVX2 (four) versions do
 * the same operations, so they give the same bits.  Only exact Phong
 * (shading phong) uses it: Gouraud's vertex lighting and the fast
 * methods keep the scalar power, so that their images are the portable
 * build's to the byte.
 */
#ifndef SCANLIT_POW_SIMD_H
#define SCANLIT_POW_SIMD_H

#include "simd.h"

#if SL_SIMD

/* 1 when the loops take the power in lanes: a scene shaded `phong`.  The
 * Phong triangles of `adaptive` and the fast methods' fallbacks keep
 * sl_spec_pow, so that those methods' bytes are the portable build's. */
static inline int sl_pow_in_lanes(const sl_renderer *r)
{
    return r->opts.shading == SL_SHADE_PHONG;
}

#define SL_POW_LN2 0.69314718055994530942
#define SL_POW_MAGIC 6755399441055744.0 /* 1.5 * 2^52: adding it rounds to an integer */

/* 2^(n log2 x) of two lanes, x in (0, 1) (other lanes: anything). */
static inline __m128d sl_pow2_sse2(__m128d x, __m128d n)
{
    const __m128i mant = _mm_set_epi32(0x000fffff, -1, 0x000fffff, -1);
    __m128i bits = _mm_castpd_si128(x);
    __m128d e = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(_mm_srli_epi64(bits, 52),
                                                         _mm_castpd_si128(_mm_set1_pd(4503599627370496.0)))),
                           _mm_set1_pd(4503599627370496.0 + 1023.0)); /* the exponent, as a double */
    __m128d m = _mm_castsi128_pd(_mm_or_si128(_mm_and_si128(bits, mant), _mm_castpd_si128(_mm_set1_pd(1.0))));
    __m128d big = _mm_cmpgt_pd(m, _mm_set1_pd(1.41421356237309504880));
    __m128d s, s2, p, t, k, g, scale;
    m = _mm_or_pd(_mm_and_pd(big, _mm_mul_pd(m, _mm_set1_pd(0.5))), _mm_andnot_pd(big, m));
    e = _mm_add_pd(e, _mm_and_pd(big, _mm_set1_pd(1.0)));
    s = _mm_div_pd(_mm_sub_pd(m, _mm_set1_pd(1.0)), _mm_add_pd(m, _mm_set1_pd(1.0)));
    s2 = _mm_mul_pd(s, s);
    {   /* Estrin's scheme: eight steps deep, not sixteen (Horner) */
        __m128d z2 = _mm_mul_pd(s2, s2), z4 = _mm_mul_pd(z2, z2), z8 = _mm_mul_pd(z4, z4);
        __m128d a0 = _mm_add_pd(_mm_set1_pd(1.0), _mm_mul_pd(s2, _mm_set1_pd(1.0 / 3.0)));
        __m128d a1 = _mm_add_pd(_mm_set1_pd(1.0 / 5.0), _mm_mul_pd(s2, _mm_set1_pd(1.0 / 7.0)));
        __m128d a2 = _mm_add_pd(_mm_set1_pd(1.0 / 9.0), _mm_mul_pd(s2, _mm_set1_pd(1.0 / 11.0)));
        __m128d a3 = _mm_add_pd(_mm_set1_pd(1.0 / 13.0), _mm_mul_pd(s2, _mm_set1_pd(1.0 / 15.0)));
        __m128d b0 = _mm_add_pd(a0, _mm_mul_pd(z2, a1)), b1 = _mm_add_pd(a2, _mm_mul_pd(z2, a3));
        p = _mm_add_pd(_mm_add_pd(b0, _mm_mul_pd(z4, b1)), _mm_mul_pd(z8, _mm_set1_pd(1.0 / 17.0)));
    }
    /* t = n (e + 2 s p / ln 2), at least -200 */
    t = _mm_mul_pd(n, _mm_add_pd(e, _mm_mul_pd(_mm_mul_pd(s, p), _mm_set1_pd(2.0 / SL_POW_LN2))));
    t = _mm_max_pd(t, _mm_set1_pd(-200.0));
    k = _mm_sub_pd(_mm_add_pd(t, _mm_set1_pd(SL_POW_MAGIC)), _mm_set1_pd(SL_POW_MAGIC));
    g = _mm_mul_pd(_mm_sub_pd(t, k), _mm_set1_pd(SL_POW_LN2));
    {   /* Estrin's scheme again: g^i / i!, i = 0 .. 11, eight steps deep */
        __m128d g2 = _mm_mul_pd(g, g), g4 = _mm_mul_pd(g2, g2), g8 = _mm_mul_pd(g4, g4);
        __m128d p0 = _mm_add_pd(_mm_set1_pd(1.0), g);
        __m128d p1 = _mm_add_pd(_mm_set1_pd(0.5), _mm_mul_pd(g, _mm_set1_pd(1.0 / 6.0)));
        __m128d p2 = _mm_add_pd(_mm_set1_pd(1.0 / 24.0), _mm_mul_pd(g, _mm_set1_pd(1.0 / 120.0)));
        __m128d p3 = _mm_add_pd(_mm_set1_pd(1.0 / 720.0), _mm_mul_pd(g, _mm_set1_pd(1.0 / 5040.0)));
        __m128d p4 = _mm_add_pd(_mm_set1_pd(1.0 / 40320.0), _mm_mul_pd(g, _mm_set1_pd(1.0 / 362880.0)));
        __m128d p5 = _mm_add_pd(_mm_set1_pd(1.0 / 3628800.0), _mm_mul_pd(g, _mm_set1_pd(1.0 / 39916800.0)));
        __m128d q0 = _mm_add_pd(p0, _mm_mul_pd(g2, p1)), q1 = _mm_add_pd(p2, _mm_mul_pd(g2, p3));
        __m128d q2 = _mm_add_pd(p4, _mm_mul_pd(g2, p5));
        p = _mm_add_pd(_mm_add_pd(q0, _mm_mul_pd(g4, q1)), _mm_mul_pd(g8, q2));
    }
    /* 2^k: k + 1023 in the low bits of k + 1023 + magic, shifted into the exponent */
    scale = _mm_castsi128_pd(_mm_slli_epi64(_mm_castpd_si128(_mm_add_pd(k, _mm_set1_pd(1023.0 + SL_POW_MAGIC))), 52));
    return _mm_mul_pd(p, scale);
}

/* sl_spec_pow(x, n) of four lanes where `live` (a lane mask) is set, 0
 * elsewhere; n > 0. */
static inline __m128 sl_pow4(__m128 x, float n, __m128 live)
{
    __m128d nd = _mm_set1_pd((double)n);
    __m128 lo = _mm_cvtpd_ps(sl_pow2_sse2(_mm_cvtps_pd(x), nd));
    __m128 hi = _mm_cvtpd_ps(sl_pow2_sse2(_mm_cvtps_pd(_mm_movehl_ps(x, x)), nd));
    __m128 p = _mm_movelh_ps(lo, hi);
    __m128 one = _mm_cmpge_ps(x, _mm_set1_ps(1.0f)), pos = _mm_cmpgt_ps(x, _mm_setzero_ps());
    p = sse_select(one, _mm_set1_ps(1.0f), p); /* a unit dot product rounded past 1 */
    return _mm_and_ps(_mm_and_ps(pos, live), p); /* negative, zero or NaN: 0 */
}

#if SL_AVX2
#include "simd_avx2.h"

/* sl_pow2_sse2 in four lanes: the same operations. */
SL_AVX2_FN __m256d sl_pow2_avx2(__m256d x, __m256d n)
{
    const __m256i mant = _mm256_set1_epi64x(0x000fffffffffffffLL);
    __m256i bits = _mm256_castpd_si256(x);
    __m256d e = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(bits, 52),
                                                                  _mm256_castpd_si256(_mm256_set1_pd(4503599627370496.0)))),
                              _mm256_set1_pd(4503599627370496.0 + 1023.0));
    __m256d m = _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(bits, mant), _mm256_castpd_si256(_mm256_set1_pd(1.0))));
    __m256d big = _mm256_cmp_pd(m, _mm256_set1_pd(1.41421356237309504880), _CMP_GT_OQ);
    __m256d s, s2, p, t, k, g, scale;
    m = _mm256_or_pd(_mm256_and_pd(big, _mm256_mul_pd(m, _mm256_set1_pd(0.5))), _mm256_andnot_pd(big, m));
    e = _mm256_add_pd(e, _mm256_and_pd(big, _mm256_set1_pd(1.0)));
    s = _mm256_div_pd(_mm256_sub_pd(m, _mm256_set1_pd(1.0)), _mm256_add_pd(m, _mm256_set1_pd(1.0)));
    s2 = _mm256_mul_pd(s, s);
    {   /* Estrin's scheme: eight steps deep, not sixteen (Horner) */
        __m256d z2 = _mm256_mul_pd(s2, s2), z4 = _mm256_mul_pd(z2, z2), z8 = _mm256_mul_pd(z4, z4);
        __m256d a0 = _mm256_add_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(s2, _mm256_set1_pd(1.0 / 3.0)));
        __m256d a1 = _mm256_add_pd(_mm256_set1_pd(1.0 / 5.0), _mm256_mul_pd(s2, _mm256_set1_pd(1.0 / 7.0)));
        __m256d a2 = _mm256_add_pd(_mm256_set1_pd(1.0 / 9.0), _mm256_mul_pd(s2, _mm256_set1_pd(1.0 / 11.0)));
        __m256d a3 = _mm256_add_pd(_mm256_set1_pd(1.0 / 13.0), _mm256_mul_pd(s2, _mm256_set1_pd(1.0 / 15.0)));
        __m256d b0 = _mm256_add_pd(a0, _mm256_mul_pd(z2, a1)), b1 = _mm256_add_pd(a2, _mm256_mul_pd(z2, a3));
        p = _mm256_add_pd(_mm256_add_pd(b0, _mm256_mul_pd(z4, b1)), _mm256_mul_pd(z8, _mm256_set1_pd(1.0 / 17.0)));
    }
    t = _mm256_mul_pd(n, _mm256_add_pd(e, _mm256_mul_pd(_mm256_mul_pd(s, p), _mm256_set1_pd(2.0 / SL_POW_LN2))));
    t = _mm256_max_pd(t, _mm256_set1_pd(-200.0));
    k = _mm256_sub_pd(_mm256_add_pd(t, _mm256_set1_pd(SL_POW_MAGIC)), _mm256_set1_pd(SL_POW_MAGIC));
    g = _mm256_mul_pd(_mm256_sub_pd(t, k), _mm256_set1_pd(SL_POW_LN2));
    {   /* Estrin's scheme again: g^i / i!, i = 0 .. 11, eight steps deep */
        __m256d g2 = _mm256_mul_pd(g, g), g4 = _mm256_mul_pd(g2, g2), g8 = _mm256_mul_pd(g4, g4);
        __m256d p0 = _mm256_add_pd(_mm256_set1_pd(1.0), g);
        __m256d p1 = _mm256_add_pd(_mm256_set1_pd(0.5), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 6.0)));
        __m256d p2 = _mm256_add_pd(_mm256_set1_pd(1.0 / 24.0), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 120.0)));
        __m256d p3 = _mm256_add_pd(_mm256_set1_pd(1.0 / 720.0), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 5040.0)));
        __m256d p4 = _mm256_add_pd(_mm256_set1_pd(1.0 / 40320.0), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 362880.0)));
        __m256d p5 = _mm256_add_pd(_mm256_set1_pd(1.0 / 3628800.0), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 39916800.0)));
        __m256d q0 = _mm256_add_pd(p0, _mm256_mul_pd(g2, p1)), q1 = _mm256_add_pd(p2, _mm256_mul_pd(g2, p3));
        __m256d q2 = _mm256_add_pd(p4, _mm256_mul_pd(g2, p5));
        p = _mm256_add_pd(_mm256_add_pd(q0, _mm256_mul_pd(g4, q1)), _mm256_mul_pd(g8, q2));
    }
    scale = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_castpd_si256(_mm256_add_pd(k, _mm256_set1_pd(1023.0 + SL_POW_MAGIC))), 52));
    return _mm256_mul_pd(p, scale);
}

/* sl_pow4 in eight lanes. */
SL_AVX2_FN __m256 sl_pow8(__m256 x, float n, __m256i live)
{
    __m256d nd = _mm256_set1_pd((double)n);
    __m128 lo = _mm256_cvtpd_ps(sl_pow2_avx2(_mm256_cvtps_pd(_mm256_castps256_ps128(x)), nd));
    __m128 hi = _mm256_cvtpd_ps(sl_pow2_avx2(_mm256_cvtps_pd(_mm256_extractf128_ps(x, 1)), nd));
    __m256 p = _mm256_set_m128(hi, lo);
    __m256 one = _mm256_cmp_ps(x, _mm256_set1_ps(1.0f), _CMP_GE_OQ), pos = _mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GT_OQ);
    p = _mm256_blendv_ps(p, _mm256_set1_ps(1.0f), one);
    return _mm256_and_ps(_mm256_and_ps(pos, _mm256_castsi256_ps(live)), p);
}

#endif

#endif
#endif
