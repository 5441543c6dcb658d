/* simd_avx512.h — AVX-512 helpers of the vector loops (internal; SL_AVX2
 * builds): the target the SL_SIMD_AVX512 functions carry, and what
 * raster_avx512.c's stamps and raster_rows.c's rows share.  Called only
 * when sl_renderer.simd is SL_SIMD_AVX512.
 */
#ifndef SCANLIT_SIMD_AVX512_H
#define SCANLIT_SIMD_AVX512_H

#include "simd_avx2.h"

#if SL_AVX2
/* The AVX-512 functions' target: F, BW, VL, DQ and BMI2 (sl_simd_best). */
#define SL_AVX512_TARGET target("avx512f,avx512bw,avx512vl,avx512dq,bmi2,avx2,popcnt")
#define SL_AVX512_FN static inline __attribute__((SL_AVX512_TARGET, always_inline))

/* The byte mask of up to 21 3-byte pixels for the pixel mask m (bit k:
 * pixel k's three bytes). */
SL_AVX512_FN uint64_t sl_bytes3(uint64_t m)
{
    return _pdep_u64(m, 0x1249249249249249ull) * 7u;
}

/* sl_rgb12_8 in sixteen lanes: each 128-bit quarter's four pixels as 12
 * bytes, then four zero bytes (the same bytes for the same colours). */
SL_AVX512_FN __m512i sl_rgb12_16(__m512 r, __m512 g, __m512 b)
{
    const __m512 k = _mm512_set1_ps(255.0f);
    const __m512i order = _mm512_broadcast_i32x4(_mm_setr_epi8(0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11, -1, -1, -1, -1));
    __m512i ir = _mm512_cvtps_epi32(_mm512_min_ps(k, _mm512_mul_ps(r, k)));
    __m512i ig = _mm512_cvtps_epi32(_mm512_min_ps(k, _mm512_mul_ps(g, k)));
    __m512i ib = _mm512_cvtps_epi32(_mm512_min_ps(k, _mm512_mul_ps(b, k)));
    __m512i v = _mm512_packus_epi16(_mm512_packus_epi32(ir, ig), _mm512_packus_epi32(ib, _mm512_setzero_si512()));
    return _mm512_shuffle_epi8(v, order);
}
#endif

#endif
