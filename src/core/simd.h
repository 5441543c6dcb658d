/* simd.h — SSE2 helpers of the span loops (internal; SL_SIMD builds).
 *
 * Each does, lane by lane, exactly what the scalar code it stands for
 * does (the same operations in the same order; min and max clamp as
 * sl_clampf does, NaN included), so the SSE2 loops and the scalar loops
 * give the same bytes.
 */
#ifndef SCANLIT_SIMD_H
#define SCANLIT_SIMD_H

#include "shade.h"

#if SL_SIMD
#include <emmintrin.h>
#include <string.h>

static inline __m128 sse_select(__m128 mask, __m128 a, __m128 b) /* mask ? a : b */
{
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}

/* The lanes of a 4-bit mask m as a vector mask (lane k: bit k). */
static inline __m128 sl_mask4(int m)
{
    const __m128i bit = _mm_setr_epi32(1, 2, 4, 8);
    return _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(m), bit), bit));
}

static inline __m128 sse_clamp01(__m128 v)
{
    /* max(v, 0) is v > 0 ? v : 0 (NaN -> 0), then min(., 1): sl_clampf */
    return _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(1.0f));
}

/* sl_unorm8 of each lane, in the low byte of each 32-bit lane. */
static inline __m128i sse_unorm8(__m128 c)
{
    __m128 t = _mm_mul_ps(sse_clamp01(c), _mm_set1_ps(255.0f));
    t = _mm_add_ps(t, _mm_set1_ps(12582912.0f));
    return _mm_and_si128(_mm_castps_si128(t), _mm_set1_epi32(0xff));
}

/* Depth at the centres of columns x .. x+3, clamped (sl_depth_pass_k). */
static inline __m128 sse_span_z(const sl_span *s, int x, __m128 lanes)
{
    __m128 xc = _mm_add_ps(_mm_set1_ps((float)x + 0.5f), lanes);
    return sse_clamp01(_mm_add_ps(_mm_set1_ps(s->zr), _mm_mul_ps(_mm_set1_ps(s->dz), xc)));
}

/* The depth test of columns x .. x+3 (sl_depth_pass_k, rgb888_zf32): writes
 * the passing lanes' depth and returns their mask (bit k: column x+k). */
static inline int sse_depth_pass(const sl_span *s, int x, __m128 lanes)
{
    __m128 z = sse_span_z(s, x, lanes), old = _mm_loadu_ps(s->zb + x), pass = _mm_cmplt_ps(z, old);
    int m = _mm_movemask_ps(pass);
    if (m)
        _mm_storeu_ps(s->zb + x, sse_select(pass, z, old));
    return m;
}

/* ... of the lanes of `live` only: the others do not pass, and their depth
 * is written back as it was. */
static inline int sse_depth_pass_live(const sl_span *s, int x, __m128 lanes, __m128 live)
{
    __m128 z = sse_span_z(s, x, lanes), old = _mm_loadu_ps(s->zb + x);
    __m128 pass = _mm_and_ps(_mm_cmplt_ps(z, old), live);
    int m = _mm_movemask_ps(pass);
    if (m)
        _mm_storeu_ps(s->zb + x, sse_select(pass, z, old));
    return m;
}

/* The lanes of a four-column step at x that lie in the span (x .. xr), or
 * none when the step would read past the row of `width` columns (it is
 * left to the scalar loop): a span's last one to three columns can take
 * one masked step instead of the scalar loop, worth it where a pixel costs
 * much. */
static inline int sse_tail_lanes(int width, int x, int xr, __m128 lanes, __m128 *live)
{
    if (x > xr || x + 3 >= width)
        return 0;
    *live = _mm_cmplt_ps(lanes, _mm_set1_ps((float)(xr - x + 1)));
    return 1;
}

/* Stores the 3-byte pixels of the mask's lanes at p (RGB888; x86 is
 * little-endian, so a lane's bytes in memory are R, G, B, 0). */
static inline void store3(uint8_t *p, const uint32_t px[4], int m)
{
    int k;
    if (m == 15) { /* each 4-byte store's last byte is the next pixel's first */
        memcpy(p, &px[0], 4);
        memcpy(p + 3, &px[1], 4);
        memcpy(p + 6, &px[2], 4);
        memcpy(p + 9, &px[3], 3);
        return;
    }
    for (k = 0; k < 4; k++)
        if (m >> k & 1)
            memcpy(p + 3 * k, &px[k], 3);
}

/* Packs the 8-bit R, G, B lanes into the 3-byte pixels of the mask's
 * lanes, stored at column x of s's row. */
static inline void sse_store_rgb(const sl_span *s, int x, __m128i r, __m128i g, __m128i b, int m)
{
    __m128i rgb = _mm_or_si128(r, _mm_or_si128(_mm_slli_epi32(g, 8), _mm_slli_epi32(b, 16)));
    uint32_t px[4];
    _mm_storeu_si128((__m128i *)(void *)px, rgb);
    store3(s->crow + 3 * (size_t)x, px, m);
}

/* Four 3-byte pixels already packed into 12 bytes (lo: the first 8, hi:
 * the last 4) stored at p where mask m is set: the whole 12 bytes, or
 * merged with what is there (the lanes of m only). */
static inline void sl_store12_packed(uint8_t *p, uint64_t lo, uint32_t hi, int m)
{
    static const uint64_t keep_lo[16] = {
        0, 0xffffffull, 0xffffff000000ull, 0xffffffffffffull, 0xffff000000000000ull,
        0xffff000000ffffffull, 0xffffffffff000000ull, 0xffffffffffffffffull,
        0, 0xffffffull, 0xffffff000000ull, 0xffffffffffffull, 0xffff000000000000ull,
        0xffff000000ffffffull, 0xffffffffff000000ull, 0xffffffffffffffffull};
    static const uint32_t keep_hi[16] = {0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 0xffffff00u, 0xffffff00u,
                                         0xffffff00u, 0xffffff00u, 0xffffffffu, 0xffffffffu,
                                         0xffffffffu, 0xffffffffu};
    if (m != 15) {
        uint64_t olo;
        uint32_t ohi;
        memcpy(&olo, p, 8);
        memcpy(&ohi, p + 8, 4);
        lo = (lo & keep_lo[m]) | (olo & ~keep_lo[m]);
        hi = (hi & keep_hi[m]) | (ohi & ~keep_hi[m]);
    }
    memcpy(p, &lo, 8);
    memcpy(p + 8, &hi, 4);
}

/* The pixels of rgb's four lanes (r | g << 8 | b << 16) where m is set,
 * at p: packed into 12 bytes by shifts (SSE2 has no byte shuffle). */
static inline void sl_store12(uint8_t *p, __m128i rgb, int m)
{
    uint64_t a = (uint64_t)_mm_cvtsi128_si64(rgb), b = (uint64_t)_mm_cvtsi128_si64(_mm_srli_si128(rgb, 8));
    sl_store12_packed(p, (a & 0xffffffu) | (a >> 32) << 24 | b << 48,
                      (uint32_t)((b >> 16) & 0xffu) | (uint32_t)(b >> 32) << 8, m);
}

/* sl_v3_dot of three-lane-vector pairs: (a.x b.x + a.y b.y) + a.z b.z */
static inline __m128 sse_dot(const __m128 *a, const __m128 *b)
{
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a[0], b[0]), _mm_mul_ps(a[1], b[1])), _mm_mul_ps(a[2], b[2]));
}

/* sl_v3_normalize of each lane's (x, y, z): the zero vector where the
 * squared length (x x + y y) + z z is not a positive finite number, else
 * each component times 1 / sqrt of it (correctly rounded, so the scalar
 * function's floats). */
static inline void sse_normalize3(__m128 *x, __m128 *y, __m128 *z)
{
    __m128 len2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(*x, *x), _mm_mul_ps(*y, *y)), _mm_mul_ps(*z, *z));
    __m128 ok = _mm_and_ps(_mm_cmpgt_ps(len2, _mm_setzero_ps()), _mm_cmplt_ps(len2, _mm_set1_ps(INFINITY)));
    __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(len2));
    *x = _mm_and_ps(ok, _mm_mul_ps(*x, inv));
    *y = _mm_and_ps(ok, _mm_mul_ps(*y, inv));
    *z = _mm_and_ps(ok, _mm_mul_ps(*z, inv));
}

/* sl_rsqrt of each lane: the same guess and two Newton steps. */
static inline __m128 sse_rsqrt(__m128 x)
{
    __m128i i = _mm_sub_epi32(_mm_set1_epi32(0x5f375a86), _mm_srli_epi32(_mm_castps_si128(x), 1));
    __m128 y = _mm_castsi128_ps(i), h = _mm_set1_ps(0.5f), k = _mm_set1_ps(1.5f);
    y = _mm_mul_ps(y, _mm_sub_ps(k, _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(h, x), y), y)));
    y = _mm_mul_ps(y, _mm_sub_ps(k, _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(h, x), y), y)));
    return y;
}

/* v > 0 ? sl_rsqrt(v) : 0, lane by lane */
static inline __m128 sse_rsqrt_pos(__m128 v)
{
    return _mm_and_ps(_mm_cmpgt_ps(v, _mm_setzero_ps()), sse_rsqrt(v));
}

/* sl_fast_log2 of each lane (normal positive floats). */
static inline __m128 sse_log2(__m128 x)
{
    __m128i i = _mm_castps_si128(x);
    __m128i e = _mm_sub_epi32(_mm_and_si128(_mm_srli_epi32(i, 23), _mm_set1_epi32(0xff)),
                              _mm_set1_epi32(127));
    __m128 m = _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(i, _mm_set1_epi32(0x007fffff)),
                                             _mm_set1_epi32(0x3f800000)));
    __m128 big = _mm_cmpgt_ps(m, _mm_set1_ps(1.41421356f)), t, t2, p;
    m = sse_select(big, _mm_mul_ps(m, _mm_set1_ps(0.5f)), m);
    e = _mm_sub_epi32(e, _mm_castps_si128(big)); /* big lanes are -1: e + 1 */
    t = _mm_div_ps(_mm_sub_ps(m, _mm_set1_ps(1.0f)), _mm_add_ps(m, _mm_set1_ps(1.0f)));
    t2 = _mm_mul_ps(t, t);
    p = _mm_add_ps(_mm_set1_ps(0.57707801f), _mm_mul_ps(t2, _mm_set1_ps(0.41219858f)));
    p = _mm_add_ps(_mm_set1_ps(0.96179669f), _mm_mul_ps(t2, p));
    p = _mm_add_ps(_mm_set1_ps(2.88539008f), _mm_mul_ps(t2, p));
    return _mm_add_ps(_mm_cvtepi32_ps(e), _mm_mul_ps(t, p));
}

/* sl_fast_exp2 of each lane. */
static inline __m128 sse_exp2(__m128 y)
{
    __m128 live = _mm_cmpgt_ps(y, _mm_set1_ps(-126.0f)), k, f, p, s;
    __m128i ki;
    y = _mm_and_ps(live, y); /* dead lanes: 0, a harmless input */
    y = sse_select(_mm_cmpgt_ps(y, _mm_setzero_ps()), _mm_setzero_ps(), y);
    ki = _mm_cvttps_epi32(_mm_sub_ps(y, _mm_set1_ps(0.5f)));
    k = _mm_cvtepi32_ps(ki);
    f = _mm_sub_ps(y, k);
    p = _mm_mul_ps(f, _mm_set1_ps(0.69314718f));
    s = _mm_add_ps(_mm_set1_ps(0.00833333f), _mm_mul_ps(p, _mm_set1_ps(0.00138889f)));
    s = _mm_add_ps(_mm_set1_ps(0.04166667f), _mm_mul_ps(p, s));
    s = _mm_add_ps(_mm_set1_ps(0.16666667f), _mm_mul_ps(p, s));
    s = _mm_add_ps(_mm_set1_ps(0.5f), _mm_mul_ps(p, s));
    s = _mm_add_ps(_mm_set1_ps(1.0f), _mm_mul_ps(p, s));
    s = _mm_add_ps(_mm_set1_ps(1.0f), _mm_mul_ps(p, s));
    k = _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(ki, _mm_set1_epi32(127)), 23));
    return _mm_and_ps(live, _mm_mul_ps(s, k));
}

/* sl_fast_spec(base, n, spec_min) of each lane. */
static inline __m128 sse_fast_spec(__m128 base, float n, float spec_min)
{
    __m128 one = _mm_set1_ps(1.0f), live, sat, pw;
    if (!(n > 0.0f))
        return one;
    live = _mm_and_ps(_mm_cmpgt_ps(base, _mm_set1_ps(spec_min)), _mm_cmpgt_ps(base, _mm_setzero_ps()));
    if (!_mm_movemask_ps(live))
        return _mm_setzero_ps();
    sat = _mm_cmpge_ps(base, one);
    pw = sse_exp2(_mm_mul_ps(_mm_set1_ps(n), sse_log2(sse_select(live, base, one))));
    return _mm_and_ps(live, sse_select(sat, one, pw));
}

#if SL_AVX2
/* span_phong_sse2 eight fragments a step (shade_avx2.c); returns where it
 * stopped. */
int sl_span_phong_avx2(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y);
#endif
/* 1 when sl_light4 and sl_shade4 can light for env (no attenuation, no
 * spot). */
int sl_light4_usable(const sl_lighting *env);
/* The illumination equation at four points P with normals N (not yet
 * normalized) in four lanes (light_simd.c): sl_illuminate and
 * sl_terms_primary/secondary (sep_spec) or sl_terms_sum, the same
 * operations lane by lane, the power (pow_simd.h's sl_pow4) only in the
 * lanes of mask live.  Lights with attenuation or a spot are not for it
 * (sl_light4_usable). */
void sl_shade4(const sl_lighting *env, const sl_material *m, int sep_spec, const __m128 P[3],
               const __m128 N[3], int live, __m128 col[3], __m128 sec[3]);

#endif
#endif
