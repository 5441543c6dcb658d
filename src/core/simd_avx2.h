/* simd_avx2.h — AVX2 helpers of the vector loops (internal; SL_AVX2
 * builds).  The functions carry target("avx2,popcnt") attributes, so the
 * files that use them need no -mavx2; they are called only when
 * sl_renderer.simd is SL_SIMD_AVX2.  Each does in eight lanes what its
 * SSE2 twin in simd.h does in four, with the same operations.
 */
#ifndef SCANLIT_SIMD_AVX2_H
#define SCANLIT_SIMD_AVX2_H

#include "simd.h"

#if SL_AVX2
#include <immintrin.h>

#define SL_AVX2_FN static inline __attribute__((target("avx2,popcnt"), always_inline))

SL_AVX2_FN __m256 sl_clamp01_8(__m256 v) /* sse_clamp01 */
{
    /* max(v, 0) is v > 0 ? v : 0 (NaN -> 0), then min(., 1): sl_clampf */
    return _mm256_min_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(1.0f));
}

SL_AVX2_FN __m256i sl_unorm8_8(__m256 c) /* sse_unorm8 */
{
    __m256 t = _mm256_mul_ps(sl_clamp01_8(c), _mm256_set1_ps(255.0f));
    t = _mm256_add_ps(t, _mm256_set1_ps(12582912.0f));
    return _mm256_and_si256(_mm256_castps_si256(t), _mm256_set1_epi32(0xff));
}

/* The 8-bit pixels r | g << 8 | b << 16 of colours c[0..2] in eight lanes
 * (sse_unorm8 each channel). */
SL_AVX2_FN __m256i sl_rgb8_8(__m256 r, __m256 g, __m256 b)
{
    return _mm256_or_si256(sl_unorm8_8(r), _mm256_or_si256(_mm256_slli_epi32(sl_unorm8_8(g), 8),
                                                            _mm256_slli_epi32(sl_unorm8_8(b), 16)));
}

/* sl_store12 with the four pixels packed by one byte shuffle. */
SL_AVX2_FN void sl_store12_avx2(uint8_t *p, __m128i rgb, int m)
{
    const __m128i pack = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    __m128i v = _mm_shuffle_epi8(rgb, pack);
    sl_store12_packed(p, (uint64_t)_mm_cvtsi128_si64(v), (uint32_t)_mm_extract_epi32(v, 2), m);
}

/* The pixels of rgb's eight lanes (r | g << 8 | b << 16) where m is set:
 * lanes 0-3 at p, lanes 4-7 at p4. */
SL_AVX2_FN void sl_store24_avx2(uint8_t *p, uint8_t *p4, __m256i rgb, int m)
{
    if (m & 15)
        sl_store12_avx2(p, _mm256_castsi256_si128(rgb), m & 15);
    if (m >> 4)
        sl_store12_avx2(p4, _mm256_extracti128_si256(rgb, 1), m >> 4);
}

#endif
#endif
