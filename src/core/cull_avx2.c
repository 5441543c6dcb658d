/* cull_avx2.c — the cull of eight triangles at once (AVX2, chosen at run
 * time: sl_renderer.simd = SL_SIMD_AVX2).
 *
 * sl_cull_triangle (draw.h) for triangles whose corners are all inside
 * the clip volume: the sign of the snapped determinant
 *     (bx - ax)(cy - ay) - (cx - ax)(by - ay)
 * exactly, in 64-bit lanes (the differences are under 2^25: 32 bits hold
 * them, 64 their products).  The corners' indices and packed copies are
 * gathered eight at a time.  A triangle with an outcode (to clip, to drop,
 * or unusable) is left to the scalar sl_cull_triangle.
 */
#include "draw.h"

#if SL_AVX2
#include <immintrin.h>

/* bits 0..3 of m spread to bits 0, 2, 4, 6 */
static const unsigned char spread4[16] = {0x00, 0x01, 0x04, 0x05, 0x10, 0x11, 0x14, 0x15,
                                          0x40, 0x41, 0x44, 0x45, 0x50, 0x51, 0x54, 0x55};

__attribute__((target("avx2"))) void sl_cull8_avx2(const cull_vert *cv, const uint32_t *ix,
                                                   unsigned *front, unsigned *back, unsigned *coded)
{
    const int *base = (const int *)(const void *)cv;
    const __m256i step = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21), three = _mm256_set1_epi32(3);
    __m256i i0 = _mm256_mullo_epi32(_mm256_i32gather_epi32((const int *)(const void *)ix, step, 4), three);
    __m256i i1 = _mm256_mullo_epi32(_mm256_i32gather_epi32((const int *)(const void *)(ix + 1), step, 4), three);
    __m256i i2 = _mm256_mullo_epi32(_mm256_i32gather_epi32((const int *)(const void *)(ix + 2), step, 4), three);
    __m256i ax = _mm256_i32gather_epi32(base, i0, 4), ay = _mm256_i32gather_epi32(base + 1, i0, 4);
    __m256i bx = _mm256_i32gather_epi32(base, i1, 4), by = _mm256_i32gather_epi32(base + 1, i1, 4);
    __m256i cx = _mm256_i32gather_epi32(base, i2, 4), cy = _mm256_i32gather_epi32(base + 1, i2, 4);
    __m256i any = _mm256_or_si256(_mm256_or_si256(_mm256_i32gather_epi32(base + 2, i0, 4),
                                                  _mm256_i32gather_epi32(base + 2, i1, 4)),
                                  _mm256_i32gather_epi32(base + 2, i2, 4));
    __m256i e1x = _mm256_sub_epi32(bx, ax), e1y = _mm256_sub_epi32(by, ay);
    __m256i e2x = _mm256_sub_epi32(cx, ax), e2y = _mm256_sub_epi32(cy, ay);
    /* even lanes, then odd ones shifted down: signed 32 x 32 -> 64 */
    __m256i de = _mm256_sub_epi64(_mm256_mul_epi32(e1x, e2y), _mm256_mul_epi32(e2x, e1y));
    __m256i dodd = _mm256_sub_epi64(_mm256_mul_epi32(_mm256_srli_epi64(e1x, 32), _mm256_srli_epi64(e2y, 32)),
                                    _mm256_mul_epi32(_mm256_srli_epi64(e2x, 32), _mm256_srli_epi64(e1y, 32)));
    __m256i zero = _mm256_setzero_si256();
    int pe = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(de, zero)));
    int po = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(dodd, zero)));
    int ne = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(zero, de)));
    int no = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(zero, dodd)));
    *front = (unsigned)(spread4[pe] | spread4[po] << 1);
    *back = (unsigned)(spread4[ne] | spread4[no] << 1);
    *coded = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(any, zero))) ^ 0xffu;
}

#endif
