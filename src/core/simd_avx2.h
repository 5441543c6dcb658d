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

/* sl_unorm8 of colours r, g, b in eight lanes, as each four lanes' 12
 * bytes of pixels (lanes 0-3 in the low 128 bits, 4-7 in the high), each
 * followed by four zero bytes.  min(255, c*255) rounded by the conversion
 * and saturated by the packs is clamp(c)*255 rounded, NaN and infinities
 * included (NaN and -inf convert to the negative integer the packs make 0). */
SL_AVX2_FN __m256i sl_rgb12_8(__m256 r, __m256 g, __m256 b)
{
    const __m256 k = _mm256_set1_ps(255.0f);
    const __m256i order = _mm256_setr_epi8(0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11, -1, -1, -1, -1,
                                           0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11, -1, -1, -1, -1);
    __m256i ir = _mm256_cvtps_epi32(_mm256_min_ps(k, _mm256_mul_ps(r, k)));
    __m256i ig = _mm256_cvtps_epi32(_mm256_min_ps(k, _mm256_mul_ps(g, k)));
    __m256i ib = _mm256_cvtps_epi32(_mm256_min_ps(k, _mm256_mul_ps(b, k)));
    __m256i v = _mm256_packus_epi16(_mm256_packus_epi32(ir, ig), _mm256_packus_epi32(ib, _mm256_setzero_si256()));
    return _mm256_shuffle_epi8(v, order); /* r0 r1 r2 r3 g0 .. b3 0 0 0 0 -> r0 g0 b0 r1 .. */
}

/* The lanes of an 8-bit mask m as a vector mask (lane k: bit k). */
SL_AVX2_FN __m256i sl_mask8(int m)
{
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(m), bit), bit);
}

/* The permute that packs the lanes of an 8-bit mask m to the front, in
 * lane order (the lanes after them: any): for _mm256_permutevar8x32_*. */
extern const uint64_t sl_compress_idx[256]; /* (cull_avx2.c) */
SL_AVX2_FN __m256i sl_compress_perm8(int m)
{
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)(const void *)&sl_compress_idx[m]));
}

/* The byte mask of sl_rgb12_8's layout for the vector mask `lanes` (each
 * lane all ones or all zeros). */
SL_AVX2_FN __m256i sl_bytes12_8(__m256i lanes)
{
    const __m256i spread = _mm256_setr_epi8(0, 0, 0, 4, 4, 4, 8, 8, 8, 12, 12, 12, -1, -1, -1, -1,
                                            0, 0, 0, 4, 4, 4, 8, 8, 8, 12, 12, 12, -1, -1, -1, -1);
    return _mm256_shuffle_epi8(lanes, spread);
}

/* The bytes of v where mask is set into p[0..15] (a read-modify-write of
 * 16 bytes: the caller's own, within the row). */
SL_AVX2_FN void sl_blend16(uint8_t *p, __m128i v, __m128i mask)
{
    __m128i old = _mm_loadu_si128((const __m128i *)(const void *)p);
    _mm_storeu_si128((__m128i *)(void *)p, _mm_blendv_epi8(old, v, mask));
}

/* sl_rgb12_8's pixels of the lanes set in the vector mask `lanes` (each
 * lane all ones or all zeros; m: its bits): lanes 0-3 at p, 4-7 at p4,
 * each as 16 bytes read and written (4 past the pixels: the caller's, in
 * the row). */
SL_AVX2_FN void sl_store12x2_avx2(uint8_t *p, uint8_t *p4, __m256i rgb12, __m256i lanes, int m)
{
    __m256i mask = sl_bytes12_8(lanes);
    if (m & 15)
        sl_blend16(p, _mm256_castsi256_si128(rgb12), _mm256_castsi256_si128(mask));
    if (m >> 4)
        sl_blend16(p4, _mm256_extracti128_si256(rgb12, 1), _mm256_extracti128_si256(mask, 1));
}

/* sl_rgb12_8's pixels of the lanes set in the vector mask `lanes` (each
 * lane all ones or all zeros), packed as 24 bytes at p: a 32-byte
 * read-modify-write (the 8 bytes after them the caller's, in the row). */
SL_AVX2_FN void sl_store24x32_avx2(uint8_t *p, __m256i rgb12, __m256i lanes)
{
    const __m256i perm6 = _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7); /* the two 12s together */
    __m256i old = _mm256_loadu_si256((const __m256i *)(const void *)p);
    _mm256_storeu_si256((__m256i *)(void *)p,
                        _mm256_blendv_epi8(old, _mm256_permutevar8x32_epi32(rgb12, perm6),
                                           _mm256_permutevar8x32_epi32(sl_bytes12_8(lanes), perm6)));
}

/* Pixels r | g << 8 | b << 16 in eight lanes (sl_rgb8_8's) in sl_rgb12_8's
 * layout, by one byte shuffle. */
SL_AVX2_FN __m256i sl_rgb12_of_rgb8(__m256i rgb)
{
    return _mm256_shuffle_epi8(rgb, _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,
                                                     0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1));
}

/* sl_rgb12_8's pixels where m is set: lanes 0-3 at p, 4-7 at p4, no byte
 * but theirs written (sl_store12_packed). */
SL_AVX2_FN void sl_store12x2_exact_avx2(uint8_t *p, uint8_t *p4, __m256i rgb12, int m)
{
    __m128i lo = _mm256_castsi256_si128(rgb12), hi = _mm256_extracti128_si256(rgb12, 1);
    if (m & 15)
        sl_store12_packed(p, (uint64_t)_mm_cvtsi128_si64(lo), (uint32_t)_mm_extract_epi32(lo, 2), m & 15);
    if (m >> 4)
        sl_store12_packed(p4, (uint64_t)_mm_cvtsi128_si64(hi), (uint32_t)_mm_extract_epi32(hi, 2), m >> 4);
}

/* The pixels of rgb's eight lanes (r | g << 8 | b << 16) where m is set:
 * lanes 0-3 at p, lanes 4-7 at p4. */
SL_AVX2_FN void sl_store24_avx2(uint8_t *p, uint8_t *p4, __m256i rgb, int m)
{
    sl_store12x2_exact_avx2(p, p4, sl_rgb12_of_rgb8(rgb), m);
}

/* Four floats of eight records as four rows: r[k] holds record k's four
 * in its low half and record k + 4's in its high; o[j] gets float j of
 * records 0..7 (a 4x4 transpose in each half). */
SL_AVX2_FN void sl_transpose4_8(const __m256 r[4], __m256 o[4])
{
    __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
    __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
    o[0] = _mm256_shuffle_ps(t0, t2, 0x44);
    o[1] = _mm256_shuffle_ps(t0, t2, 0xee);
    o[2] = _mm256_shuffle_ps(t1, t3, 0x44);
    o[3] = _mm256_shuffle_ps(t1, t3, 0xee);
}

/* The 24 bytes of eight pixels in sl_rgb12_8's layout (each half's 12
 * bytes and 4 zeros) stored at p, no byte past them written. */
SL_AVX2_FN void sl_store24_packed(uint8_t *p, __m256i rgb12)
{
    __m256i v = _mm256_permutevar8x32_epi32(rgb12, _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 7, 7));
    _mm_storeu_si128((__m128i *)(void *)p, _mm256_castsi256_si128(v));
    _mm_storel_epi64((__m128i *)(void *)(p + 16), _mm256_extracti128_si256(v, 1));
}

/* A row's last columns, rare: kept out of the steps' loops. */
__attribute__((target("avx2,popcnt"), noinline, unused)) static void sl_store_exact8(uint8_t *p, __m256i rgb12, int m)
{
    sl_store12x2_exact_avx2(p, p + 12, rgb12, m);
}

/* The pixels (sl_rgb12_8's layout) of the lanes of pass (m: its bits) of
 * an eight-column step at column x of a row `width` wide: all eight as 24
 * bytes; others by one 32-byte read-modify-write where the row holds the
 * 8 bytes past them (x + 11 <= width), else by 16-byte ones where it holds
 * the 4 past each half (x + 10 <= width), else exactly theirs.  (Two
 * 16-byte ones where one would do cost a stall: the second half's load
 * overlaps the first's store, which the store buffer cannot forward.) */
SL_AVX2_FN void sl_store_step8(uint8_t *p, __m256i rgb12, __m256 pass, int m, int x, int width)
{
    if (m == 0xff) {
        sl_store24_packed(p, rgb12);
    } else if (x + 11 <= width) {
        sl_store24x32_avx2(p, rgb12, _mm256_castps_si256(pass));
    } else if (x + 10 <= width) {
        sl_store12x2_avx2(p, p + 12, rgb12, _mm256_castps_si256(pass), m);
    } else {
        sl_store_exact8(p, rgb12, m);
    }
}

/* sse_depth_pass for an eight-column step at x of a span ending at xr
 * (depth row zb, the span's depth zr + dz xc at the centres xc): the
 * span's last step only in its columns (the row holds all eight).  Writes
 * the passing lanes' depth; returns their mask, *pass the lanes. */
SL_AVX2_FN int sl_depth_step8(float *zb, int x, int xr, __m256 xc, __m256 zr, __m256 dz, __m256 *pass)
{
    __m256 z = sl_clamp01_8(_mm256_add_ps(zr, _mm256_mul_ps(dz, xc)));
    __m256 old = _mm256_loadu_ps(zb + x), p = _mm256_cmp_ps(z, old, _CMP_LT_OQ);
    int m;
    if (xr - x < 7)
        p = _mm256_and_ps(p, _mm256_cmp_ps(_mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_ps((float)(xr - x)),
                                           _CMP_LE_OQ));
    if ((m = _mm256_movemask_ps(p)))
        _mm256_storeu_ps(zb + x, _mm256_blendv_ps(old, z, p));
    *pass = p;
    return m;
}

/* sse_log2, sse_exp2 and sse_fast_spec (the fast methods' power) in eight
 * lanes. */
SL_AVX2_FN __m256 sl_log2_8(__m256 x)
{
    __m256i i = _mm256_castps_si256(x);
    __m256i e = _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(i, 23), _mm256_set1_epi32(0xff)),
                                 _mm256_set1_epi32(127));
    __m256 m = _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(i, _mm256_set1_epi32(0x007fffff)),
                                                   _mm256_set1_epi32(0x3f800000)));
    __m256 big = _mm256_cmp_ps(m, _mm256_set1_ps(1.41421356f), _CMP_GT_OQ), t, t2, p;
    m = _mm256_blendv_ps(m, _mm256_mul_ps(m, _mm256_set1_ps(0.5f)), big);
    e = _mm256_sub_epi32(e, _mm256_castps_si256(big)); /* big lanes are -1: e + 1 */
    t = _mm256_div_ps(_mm256_sub_ps(m, _mm256_set1_ps(1.0f)), _mm256_add_ps(m, _mm256_set1_ps(1.0f)));
    t2 = _mm256_mul_ps(t, t);
    p = _mm256_add_ps(_mm256_set1_ps(0.57707801f), _mm256_mul_ps(t2, _mm256_set1_ps(0.41219858f)));
    p = _mm256_add_ps(_mm256_set1_ps(0.96179669f), _mm256_mul_ps(t2, p));
    p = _mm256_add_ps(_mm256_set1_ps(2.88539008f), _mm256_mul_ps(t2, p));
    return _mm256_add_ps(_mm256_cvtepi32_ps(e), _mm256_mul_ps(t, p));
}

SL_AVX2_FN __m256 sl_exp2_8(__m256 y)
{
    const __m256 zero = _mm256_setzero_ps();
    __m256 live = _mm256_cmp_ps(y, _mm256_set1_ps(-126.0f), _CMP_GT_OQ), k, f, p, s;
    __m256i ki;
    y = _mm256_and_ps(live, y); /* dead lanes: 0, a harmless input */
    y = _mm256_blendv_ps(y, zero, _mm256_cmp_ps(y, zero, _CMP_GT_OQ));
    ki = _mm256_cvttps_epi32(_mm256_sub_ps(y, _mm256_set1_ps(0.5f)));
    k = _mm256_cvtepi32_ps(ki);
    f = _mm256_sub_ps(y, k);
    p = _mm256_mul_ps(f, _mm256_set1_ps(0.69314718f));
    s = _mm256_add_ps(_mm256_set1_ps(0.00833333f), _mm256_mul_ps(p, _mm256_set1_ps(0.00138889f)));
    s = _mm256_add_ps(_mm256_set1_ps(0.04166667f), _mm256_mul_ps(p, s));
    s = _mm256_add_ps(_mm256_set1_ps(0.16666667f), _mm256_mul_ps(p, s));
    s = _mm256_add_ps(_mm256_set1_ps(0.5f), _mm256_mul_ps(p, s));
    s = _mm256_add_ps(_mm256_set1_ps(1.0f), _mm256_mul_ps(p, s));
    s = _mm256_add_ps(_mm256_set1_ps(1.0f), _mm256_mul_ps(p, s));
    k = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_add_epi32(ki, _mm256_set1_epi32(127)), 23));
    return _mm256_and_ps(live, _mm256_mul_ps(s, k));
}

SL_AVX2_FN __m256 sl_fast_spec8(__m256 base, float n, float spec_min)
{
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256 live, sat, pw;
    if (!(n > 0.0f))
        return one;
    live = _mm256_and_ps(_mm256_cmp_ps(base, _mm256_set1_ps(spec_min), _CMP_GT_OQ),
                         _mm256_cmp_ps(base, _mm256_setzero_ps(), _CMP_GT_OQ));
    if (!_mm256_movemask_ps(live))
        return _mm256_setzero_ps();
    sat = _mm256_cmp_ps(base, one, _CMP_GE_OQ);
    pw = sl_exp2_8(_mm256_mul_ps(_mm256_set1_ps(n), sl_log2_8(_mm256_blendv_ps(one, base, live))));
    return _mm256_and_ps(live, _mm256_blendv_ps(pw, one, sat));
}

/* sse_dot of three-lane-vector pairs in eight lanes. */
SL_AVX2_FN __m256 sl_dot8(const __m256 *a, const __m256 *b)
{
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a[0], b[0]), _mm256_mul_ps(a[1], b[1])),
                         _mm256_mul_ps(a[2], b[2]));
}

/* sse_rsqrt: the same guess and two Newton steps. */
SL_AVX2_FN __m256 sl_rsqrt8(__m256 x)
{
    __m256i i = _mm256_sub_epi32(_mm256_set1_epi32(0x5f375a86), _mm256_srli_epi32(_mm256_castps_si256(x), 1));
    __m256 y = _mm256_castsi256_ps(i), h = _mm256_set1_ps(0.5f), k = _mm256_set1_ps(1.5f);
    y = _mm256_mul_ps(y, _mm256_sub_ps(k, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(h, x), y), y)));
    y = _mm256_mul_ps(y, _mm256_sub_ps(k, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(h, x), y), y)));
    return y;
}

/* sse_rsqrt_pos: v > 0 ? sl_rsqrt(v) : 0 */
SL_AVX2_FN __m256 sl_rsqrt_pos8(__m256 v)
{
    return _mm256_and_ps(_mm256_cmp_ps(v, _mm256_setzero_ps(), _CMP_GT_OQ), sl_rsqrt8(v));
}

#endif
#endif
