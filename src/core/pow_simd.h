/* pow_simd.h — max(x,0)^n in vector lanes for exact Phong (internal;
 * SL_SIMD builds).
 *
 * sl_spec_pow (light.c) is the scalar reference: powf of the C library.
 * The lanes compute the same power as 2^(n log2 x) in double precision,
 * from tables (pow_tables.c) and short series:
 *
 *   x = m 2^e, m in [1, 2);  j = the top 7 bits of m's fraction;
 *   u = m r_j - 1 (exact: r_j has 9 significant bits), |u| < 0.0046;
 *   log2 x = (e + l_j) + ln(1 + u) / ln 2,  l_j = -log2 r_j,
 *   ln(1 + u) = u - u^2/2 + u^3/3 - ... - u^6/6;
 *   t = n log2 x, in [-200, 0];  K = t 64 rounded, t = K / 64 + f exactly,
 *   |f| <= 1/128;  x^n = 2^(K div 64) 2^((K mod 64) / 64) 2^f,
 *   2^f = sum (f ln 2)^i / i!, i = 0 .. 5, times the table's 2^(j / 64),
 *   and 2^(K div 64) added to the exponent's bits.
 *
 * No division, and each series is five multiply-adds deep (the power is a
 * dependency chain, and its latency was most of an exact Phong pixel's
 * time).  The truncation errors are below 1e-16 relative, the tables' and
 * the arithmetic's roundings about 1e-15 of t (t is clamped at -200,
 * where the float result is 0), so the one rounding that counts is the
 * last, double to float: the result is powf's correctly rounded value,
 * or one ulp from it where the exact power lies within about 1e-7 ulp of
 * a midpoint.  The SSE2 (two doubles a step, the tables read lane by
 * lane) and AVX2 (four, gathered) versions do the same operations, so
 * they give the same bits.  Only exact Phong (shading phong) uses it:
 * Gouraud's vertex lighting and the fast methods keep the scalar power,
 * so that their images are the portable build's to the byte.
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

extern const double sl_pow_r[128], sl_pow_l[128], sl_pow_t[64];

/* ln(1 + u) for |u| < 0.0046, by Estrin's scheme: u (c0 + c1 u) + u^3
 * ((c2 + c3 u) + u^2 (c4 + c5 u)). */
static inline __m128d sl_log1p_sse2(__m128d u)
{
    __m128d u2 = _mm_mul_pd(u, u);
    __m128d a = _mm_add_pd(_mm_set1_pd(1.0), _mm_mul_pd(u, _mm_set1_pd(-0.5)));
    __m128d b = _mm_add_pd(_mm_set1_pd(1.0 / 3.0), _mm_mul_pd(u, _mm_set1_pd(-0.25)));
    __m128d c = _mm_add_pd(_mm_set1_pd(0.2), _mm_mul_pd(u, _mm_set1_pd(-1.0 / 6.0)));
    __m128d p = _mm_add_pd(a, _mm_mul_pd(u2, _mm_add_pd(b, _mm_mul_pd(u2, c))));
    return _mm_mul_pd(u, p);
}

/* 2^f as sum (f ln 2)^i / i!, i = 0 .. 5, |f| <= 1/128. */
static inline __m128d sl_exp2s_sse2(__m128d f)
{
    __m128d g = _mm_mul_pd(f, _mm_set1_pd(SL_POW_LN2)), g2 = _mm_mul_pd(g, g);
    __m128d a = _mm_add_pd(_mm_set1_pd(1.0), g);
    __m128d b = _mm_add_pd(_mm_set1_pd(0.5), _mm_mul_pd(g, _mm_set1_pd(1.0 / 6.0)));
    __m128d c = _mm_add_pd(_mm_set1_pd(1.0 / 24.0), _mm_mul_pd(g, _mm_set1_pd(1.0 / 120.0)));
    return _mm_add_pd(a, _mm_mul_pd(g2, _mm_add_pd(b, _mm_mul_pd(g2, c))));
}

/* 2^(n log2 x) of two lanes, x in (0, 1) from floats (other lanes:
 * anything, a finite or infinite result replaced by the caller). */
static inline __m128d sl_pow2_sse2(__m128d x, __m128d n)
{
    const __m128i mant = _mm_set_epi32(0x000fffff, -1, 0x000fffff, -1);
    const __m128d two52 = _mm_set1_pd(4503599627370496.0);
    __m128i bits = _mm_castpd_si128(x), idx, kb, j;
    __m128d e = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(_mm_srli_epi64(bits, 52), _mm_castpd_si128(two52))),
                           _mm_set1_pd(4503599627370496.0 + 1023.0)); /* the exponent, as a double */
    __m128d m = _mm_castsi128_pd(_mm_or_si128(_mm_and_si128(bits, mant), _mm_castpd_si128(_mm_set1_pd(1.0))));
    __m128d r, l, t, y, f, p;
    int j0, j1;
    idx = _mm_and_si128(_mm_srli_epi64(bits, 45), _mm_set_epi32(0, 127, 0, 127));
    j0 = _mm_cvtsi128_si32(idx);
    j1 = _mm_cvtsi128_si32(_mm_unpackhi_epi64(idx, idx));
    r = _mm_set_pd(sl_pow_r[j1], sl_pow_r[j0]);
    l = _mm_set_pd(sl_pow_l[j1], sl_pow_l[j0]);
    /* t = n ((e + l) + ln(1 + u) / ln 2), in [-200, 0] */
    t = _mm_add_pd(_mm_add_pd(e, l), _mm_mul_pd(sl_log1p_sse2(_mm_sub_pd(_mm_mul_pd(m, r), _mm_set1_pd(1.0))),
                                                _mm_set1_pd(1.0 / SL_POW_LN2)));
    t = _mm_min_pd(_mm_max_pd(_mm_mul_pd(n, t), _mm_set1_pd(-200.0)), _mm_setzero_pd());
    /* K = 64 t rounded, in the low bits of y (1.5 2^52 + K); f = t - K / 64 */
    y = _mm_add_pd(_mm_mul_pd(t, _mm_set1_pd(64.0)), _mm_set1_pd(SL_POW_MAGIC));
    f = _mm_sub_pd(t, _mm_mul_pd(_mm_sub_pd(y, _mm_set1_pd(SL_POW_MAGIC)), _mm_set1_pd(1.0 / 64.0)));
    kb = _mm_castpd_si128(y);
    j = _mm_and_si128(kb, _mm_set_epi32(0, 63, 0, 63));
    j0 = _mm_cvtsi128_si32(j);
    j1 = _mm_cvtsi128_si32(_mm_unpackhi_epi64(j, j));
    p = _mm_mul_pd(_mm_set_pd(sl_pow_t[j1], sl_pow_t[j0]), sl_exp2s_sse2(f));
    /* times 2^(K div 64): (K - j) / 64 added to the exponent's bits (the
     * magic's own bits shift out) */
    return _mm_castsi128_pd(_mm_add_epi64(_mm_castpd_si128(p),
                                          _mm_slli_epi64(_mm_srli_epi64(_mm_sub_epi64(kb, j), 6), 52)));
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

/* sl_log1p_sse2 in four lanes. */
SL_AVX2_FN __m256d sl_log1p_avx2(__m256d u)
{
    __m256d u2 = _mm256_mul_pd(u, u);
    __m256d a = _mm256_add_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(u, _mm256_set1_pd(-0.5)));
    __m256d b = _mm256_add_pd(_mm256_set1_pd(1.0 / 3.0), _mm256_mul_pd(u, _mm256_set1_pd(-0.25)));
    __m256d c = _mm256_add_pd(_mm256_set1_pd(0.2), _mm256_mul_pd(u, _mm256_set1_pd(-1.0 / 6.0)));
    __m256d p = _mm256_add_pd(a, _mm256_mul_pd(u2, _mm256_add_pd(b, _mm256_mul_pd(u2, c))));
    return _mm256_mul_pd(u, p);
}

/* sl_exp2s_sse2 in four lanes. */
SL_AVX2_FN __m256d sl_exp2s_avx2(__m256d f)
{
    __m256d g = _mm256_mul_pd(f, _mm256_set1_pd(SL_POW_LN2)), g2 = _mm256_mul_pd(g, g);
    __m256d a = _mm256_add_pd(_mm256_set1_pd(1.0), g);
    __m256d b = _mm256_add_pd(_mm256_set1_pd(0.5), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 6.0)));
    __m256d c = _mm256_add_pd(_mm256_set1_pd(1.0 / 24.0), _mm256_mul_pd(g, _mm256_set1_pd(1.0 / 120.0)));
    return _mm256_add_pd(a, _mm256_mul_pd(g2, _mm256_add_pd(b, _mm256_mul_pd(g2, c))));
}

/* sl_pow2_sse2 in four lanes: the same operations, the tables gathered.
 * (The bit masks as doubles, and/or in the double domain: gcc makes an
 * integer constant in a general register and broadcasts it each time.) */
SL_AVX2_FN __m256d sl_pow2_avx2(__m256d x, __m256d n)
{
    const __m256d mant = _mm256_castsi256_pd(_mm256_set1_epi64x(0x000fffffffffffffLL));
    const __m256d two52 = _mm256_set1_pd(4503599627370496.0);
    __m256i bits = _mm256_castpd_si256(x), idx, kb, j;
    __m256d e = _mm256_sub_pd(_mm256_or_pd(_mm256_castsi256_pd(_mm256_srli_epi64(bits, 52)), two52),
                              _mm256_set1_pd(4503599627370496.0 + 1023.0));
    __m256d m = _mm256_or_pd(_mm256_and_pd(x, mant), _mm256_set1_pd(1.0));
    __m256d r, l, t, y, f, p;
    idx = _mm256_and_si256(_mm256_srli_epi64(bits, 45), _mm256_set1_epi64x(127));
    r = _mm256_i64gather_pd(sl_pow_r, idx, 8);
    l = _mm256_i64gather_pd(sl_pow_l, idx, 8);
    t = _mm256_add_pd(_mm256_add_pd(e, l),
                      _mm256_mul_pd(sl_log1p_avx2(_mm256_sub_pd(_mm256_mul_pd(m, r), _mm256_set1_pd(1.0))),
                                    _mm256_set1_pd(1.0 / SL_POW_LN2)));
    t = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(n, t), _mm256_set1_pd(-200.0)), _mm256_setzero_pd());
    y = _mm256_add_pd(_mm256_mul_pd(t, _mm256_set1_pd(64.0)), _mm256_set1_pd(SL_POW_MAGIC));
    f = _mm256_sub_pd(t, _mm256_mul_pd(_mm256_sub_pd(y, _mm256_set1_pd(SL_POW_MAGIC)), _mm256_set1_pd(1.0 / 64.0)));
    kb = _mm256_castpd_si256(y);
    j = _mm256_and_si256(kb, _mm256_set1_epi64x(63));
    p = _mm256_mul_pd(_mm256_i64gather_pd(sl_pow_t, j, 8), sl_exp2s_avx2(f));
    return _mm256_castsi256_pd(_mm256_add_epi64(_mm256_castpd_si256(p),
                                                _mm256_slli_epi64(_mm256_srli_epi64(_mm256_sub_epi64(kb, j), 6), 52)));
}

/* sl_pow4 in eight lanes but for the lane mask: 0 where x is not > 0; nd:
 * n in every lane, as doubles. */
SL_AVX2_FN __m256 sl_pow8_pos(__m256 x, __m256d nd)
{
    __m128 lo = _mm256_cvtpd_ps(sl_pow2_avx2(_mm256_cvtps_pd(_mm256_castps256_ps128(x)), nd));
    __m128 hi = _mm256_cvtpd_ps(sl_pow2_avx2(_mm256_cvtps_pd(_mm256_extractf128_ps(x, 1)), nd));
    __m256 p = _mm256_set_m128(hi, lo);
    __m256 one = _mm256_cmp_ps(x, _mm256_set1_ps(1.0f), _CMP_GE_OQ), pos = _mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GT_OQ);
    p = _mm256_blendv_ps(p, _mm256_set1_ps(1.0f), one);
    return _mm256_and_ps(pos, p);
}

/* sl_pow4 in eight lanes. */
SL_AVX2_FN __m256 sl_pow8(__m256 x, float n, __m256i live)
{
    return _mm256_and_ps(_mm256_castsi256_ps(live), sl_pow8_pos(x, _mm256_set1_pd((double)n)));
}

#endif

#endif
#endif
