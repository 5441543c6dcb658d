/* pow_simd.h — max(x,0)^n in vector lanes (internal; SL_SIMD builds).
 *
 * sl_spec_pow (light.c) in four lanes (SSE2) or eight (AVX2): the same
 * single-precision operations in the same order (spec_pow.h), its
 * branches made selects, so every lane gets sl_spec_pow's bits and the
 * vector loops the portable loops' bytes, for every shading method.
 */
#ifndef SCANLIT_POW_SIMD_H
#define SCANLIT_POW_SIMD_H

#include "simd.h"
#include "spec_pow.h"

#if SL_SIMD

/* sl_spec_pow(x, n) of four lanes where `live` (a lane mask) is set, 0
 * elsewhere. */
static inline __m128 sl_pow4(__m128 x, float n, __m128 live)
{
    const __m128 one = _mm_set1_ps(1.0f);
    __m128 tiny, big, m, s, s2, t, k, f, q, p;
    __m128i b, e;
    if (!(n > 0.0f))
        return _mm_and_ps(live, one);
    tiny = _mm_cmplt_ps(x, _mm_set1_ps(SL_POW_TINY));
    b = _mm_castps_si128(sse_select(tiny, _mm_mul_ps(x, _mm_set1_ps(SL_POW_TWO24)), x));
    e = _mm_and_si128(_mm_castps_si128(tiny), _mm_set1_epi32(-24));
    e = _mm_add_epi32(e, _mm_sub_epi32(_mm_srli_epi32(b, 23), _mm_set1_epi32(127)));
    m = _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(b, _mm_set1_epi32(0x7fffff)), _mm_set1_epi32(0x3f800000)));
    big = _mm_cmpgt_ps(m, _mm_set1_ps(SL_POW_SQRT2));
    m = sse_select(big, _mm_mul_ps(m, _mm_set1_ps(0.5f)), m);
    e = _mm_sub_epi32(e, _mm_castps_si128(big)); /* big lanes are -1: e + 1 */
    s = _mm_div_ps(_mm_sub_ps(m, one), _mm_add_ps(m, one));
    s2 = _mm_mul_ps(s, s);
    p = _mm_add_ps(_mm_set1_ps(SL_POW_L7), _mm_mul_ps(s2, _mm_set1_ps(SL_POW_L9)));
    p = _mm_add_ps(_mm_set1_ps(SL_POW_L5), _mm_mul_ps(s2, p));
    p = _mm_add_ps(_mm_set1_ps(SL_POW_L3), _mm_mul_ps(s2, p));
    p = _mm_add_ps(_mm_set1_ps(SL_POW_L1), _mm_mul_ps(s2, p));
    t = _mm_mul_ps(_mm_set1_ps(n), _mm_add_ps(_mm_cvtepi32_ps(e), _mm_mul_ps(s, p)));
    k = _mm_sub_ps(_mm_add_ps(t, _mm_set1_ps(SL_POW_ROUND)), _mm_set1_ps(SL_POW_ROUND));
    f = _mm_sub_ps(t, k);
    q = _mm_add_ps(_mm_set1_ps(SL_POW_E6), _mm_mul_ps(f, _mm_set1_ps(SL_POW_E7)));
    q = _mm_add_ps(_mm_set1_ps(SL_POW_E5), _mm_mul_ps(f, q));
    q = _mm_add_ps(_mm_set1_ps(SL_POW_E4), _mm_mul_ps(f, q));
    q = _mm_add_ps(_mm_set1_ps(SL_POW_E3), _mm_mul_ps(f, q));
    q = _mm_add_ps(_mm_set1_ps(SL_POW_E2), _mm_mul_ps(f, q));
    q = _mm_add_ps(_mm_set1_ps(SL_POW_E1), _mm_mul_ps(f, q));
    q = _mm_add_ps(one, _mm_mul_ps(f, q));
    p = _mm_mul_ps(q, _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(_mm_cvttps_epi32(k), _mm_set1_epi32(127)), 23)));
    p = _mm_and_ps(_mm_cmpge_ps(t, _mm_set1_ps(SL_POW_LOW)), p); /* under the least normal float: 0 */
    p = sse_select(_mm_cmpge_ps(x, one), one, p);               /* a unit dot product rounded past 1 */
    return _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(x, _mm_setzero_ps()), live), p); /* x <= 0 or NaN: 0 */
}

#if SL_AVX2
#include "simd_avx2.h"

/* sl_pow4 in eight lanes. */
SL_AVX2_FN __m256 sl_pow8(__m256 x, float n, __m256i live)
{
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256 tiny, big, m, s, s2, t, k, f, q, p;
    __m256i b, e;
    if (!(n > 0.0f))
        return _mm256_and_ps(_mm256_castsi256_ps(live), one);
    tiny = _mm256_cmp_ps(x, _mm256_set1_ps(SL_POW_TINY), _CMP_LT_OQ);
    b = _mm256_castps_si256(_mm256_blendv_ps(x, _mm256_mul_ps(x, _mm256_set1_ps(SL_POW_TWO24)), tiny));
    e = _mm256_and_si256(_mm256_castps_si256(tiny), _mm256_set1_epi32(-24));
    e = _mm256_add_epi32(e, _mm256_sub_epi32(_mm256_srli_epi32(b, 23), _mm256_set1_epi32(127)));
    m = _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(b, _mm256_set1_epi32(0x7fffff)),
                                            _mm256_set1_epi32(0x3f800000)));
    big = _mm256_cmp_ps(m, _mm256_set1_ps(SL_POW_SQRT2), _CMP_GT_OQ);
    m = _mm256_blendv_ps(m, _mm256_mul_ps(m, _mm256_set1_ps(0.5f)), big);
    e = _mm256_sub_epi32(e, _mm256_castps_si256(big));
    s = _mm256_div_ps(_mm256_sub_ps(m, one), _mm256_add_ps(m, one));
    s2 = _mm256_mul_ps(s, s);
    p = _mm256_add_ps(_mm256_set1_ps(SL_POW_L7), _mm256_mul_ps(s2, _mm256_set1_ps(SL_POW_L9)));
    p = _mm256_add_ps(_mm256_set1_ps(SL_POW_L5), _mm256_mul_ps(s2, p));
    p = _mm256_add_ps(_mm256_set1_ps(SL_POW_L3), _mm256_mul_ps(s2, p));
    p = _mm256_add_ps(_mm256_set1_ps(SL_POW_L1), _mm256_mul_ps(s2, p));
    t = _mm256_mul_ps(_mm256_set1_ps(n), _mm256_add_ps(_mm256_cvtepi32_ps(e), _mm256_mul_ps(s, p)));
    k = _mm256_sub_ps(_mm256_add_ps(t, _mm256_set1_ps(SL_POW_ROUND)), _mm256_set1_ps(SL_POW_ROUND));
    f = _mm256_sub_ps(t, k);
    q = _mm256_add_ps(_mm256_set1_ps(SL_POW_E6), _mm256_mul_ps(f, _mm256_set1_ps(SL_POW_E7)));
    q = _mm256_add_ps(_mm256_set1_ps(SL_POW_E5), _mm256_mul_ps(f, q));
    q = _mm256_add_ps(_mm256_set1_ps(SL_POW_E4), _mm256_mul_ps(f, q));
    q = _mm256_add_ps(_mm256_set1_ps(SL_POW_E3), _mm256_mul_ps(f, q));
    q = _mm256_add_ps(_mm256_set1_ps(SL_POW_E2), _mm256_mul_ps(f, q));
    q = _mm256_add_ps(_mm256_set1_ps(SL_POW_E1), _mm256_mul_ps(f, q));
    q = _mm256_add_ps(one, _mm256_mul_ps(f, q));
    p = _mm256_mul_ps(q, _mm256_castsi256_ps(_mm256_slli_epi32(
                             _mm256_add_epi32(_mm256_cvttps_epi32(k), _mm256_set1_epi32(127)), 23)));
    p = _mm256_and_ps(_mm256_cmp_ps(t, _mm256_set1_ps(SL_POW_LOW), _CMP_GE_OQ), p);
    p = _mm256_blendv_ps(p, one, _mm256_cmp_ps(x, one, _CMP_GE_OQ));
    return _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GT_OQ), _mm256_castsi256_ps(live)), p);
}

#endif

#endif
#endif
