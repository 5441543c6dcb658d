/* raster_avx2.c — a batch's tiny triangles eight lanes at a time (AVX2,
 * chosen at run time: sl_renderer.simd = SL_SIMD_AVX2).
 *
 * raster_batch.c draws a tiny triangle (under 64 px each way, its box at
 * most eight columns wide) as four-column groups of 32-bit edge lanes, one
 * row at a time.  Here a step covers eight centres: two rows of four
 * columns (a 4x2 stamp) when the box is at most four columns wide, one
 * row of eight (8x1) when it is wider.  Each lane does what the four-lane
 * code does at its centre — the edge functions stepped exactly in
 * integers; depth (a0 + dy*yc) + dx*xc clamped and tested "less" before
 * the colour; Gouraud's colour (c/w) / (1/w) — with the same IEEE single
 * precision operations and no fused multiply-add, so the bytes are the
 * same as SSE2's and the scalar loops'.
 */
#include <string.h>
#include "batch.h"

#if SL_SIMD && SL_AVX2
#include <immintrin.h>

#define SL_AVX2_FN static inline __attribute__((target("avx2"), always_inline))

SL_AVX2_FN __m256 clamp01_8(__m256 v)
{
    /* max(v, 0) is v > 0 ? v : 0 (NaN -> 0), then min(., 1): sl_clampf */
    return _mm256_min_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(1.0f));
}

SL_AVX2_FN __m256i unorm8_8(__m256 c) /* sse_unorm8 in eight lanes */
{
    __m256 t = _mm256_mul_ps(clamp01_8(c), _mm256_set1_ps(255.0f));
    t = _mm256_add_ps(t, _mm256_set1_ps(12582912.0f));
    return _mm256_and_si256(_mm256_castps_si256(t), _mm256_set1_epi32(0xff));
}

/* The 3-byte pixels of rgb's four lanes (r | g << 8 | b << 16) where m is
 * set, at p: packed into 12 bytes by one byte shuffle, merged with what is
 * there unless all four are set. */
SL_AVX2_FN void store4(uint8_t *p, __m128i rgb, int m)
{
    const __m128i pack = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    __m128i v = _mm_shuffle_epi8(rgb, pack);
    uint64_t lo = (uint64_t)_mm_cvtsi128_si64(v);
    uint32_t hi = (uint32_t)_mm_extract_epi32(v, 2);
    if (m != 15) {
        uint64_t olo;
        uint32_t ohi;
        memcpy(&olo, p, 8);
        memcpy(&ohi, p + 8, 4);
        lo = (lo & sl_keep_lo[m]) | (olo & ~sl_keep_lo[m]);
        hi = (hi & sl_keep_hi[m]) | (ohi & ~sl_keep_hi[m]);
    }
    memcpy(p, &lo, 8);
    memcpy(p + 8, &hi, 4);
}

/* Lane l of the group: a 4x2 stamp a step (wide 0: the box at most four
 * columns wide; lanes 4-7 are the row above) or 8x1 (wide 1: lanes 4-7 are
 * columns 4-7). */
SL_AVX2_FN long tiny8(const sl_renderer *r, const group *q, int l, const int64_t *box,
                      const int gouraud, const int wide)
{
    const sl_framebuffer *fb = r->fb;
    const int rows = wide ? 1 : 2, last = (int)box[3];
    int row = (int)box[2], x0 = (int)box[0], ncols = (int)(box[1] - box[0] + 1), i;
    ptrdiff_t br0 = fb->full_height - 1 - fb->y0 - row, width = fb->full_width;
    ptrdiff_t zo = br0 * width + x0, co = br0 * (ptrdiff_t)fb->stride + 3 * x0;
    /* where the upper four lanes' depth and pixels are: the row above, or
     * four columns on */
    const ptrdiff_t hz = wide ? 4 : -width, hc = wide ? 12 : -(ptrdiff_t)fb->stride;
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m128 xc4 = _mm_add_ps(_mm_set1_ps((float)x0 + 0.5f), _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f));
    const __m256 xc = wide ? _mm256_set_m128(_mm_add_ps(xc4, _mm_set1_ps(4.0f)), xc4) : _mm256_set_m128(xc4, xc4);
    const __m256 up = wide ? _mm256_setzero_ps() : _mm256_setr_ps(0, 0, 0, 0, 1, 1, 1, 1);
    const __m256i cols = _mm256_cmpgt_epi32(_mm256_set1_epi32(ncols),
                                            wide ? lanes : _mm256_and_si256(lanes, _mm256_set1_epi32(3)));
    __m256i e[3], st[3];
    __m256 za0 = _mm256_set1_ps(q->za0[l]), zdy = _mm256_set1_ps(q->zdy[l]);
    __m256 cz = _mm256_mul_ps(_mm256_set1_ps(q->zdx[l]), xc);
    __m256 cw = _mm256_setzero_ps(), cr = cw, cg = cw, cb = cw;
    __m256 aw = cw, ar = cw, ag = cw, ab = cw, yw = cw, yr = cw, yg = cw, yb = cw;
    __m256i px = _mm256_setzero_si256();
    long fragments = 0;
    for (i = 0; i < 3; i++) {
        __m128i f = q->e[i][l];
        __m128i hi = _mm_add_epi32(f, _mm_set1_epi32(wide ? q->ex4[i][l] : q->ey[i][l]));
        e[i] = _mm256_inserti128_si256(_mm256_castsi128_si256(f), hi, 1);
        st[i] = _mm256_set1_epi32(rows * q->ey[i][l]);
    }
    if (gouraud) {
        float a0[4], dx[4], dy[4];
        _mm_storeu_ps(a0, q->a0[l]);
        _mm_storeu_ps(dx, q->dx[l]);
        _mm_storeu_ps(dy, q->dy[l]);
        cw = _mm256_mul_ps(_mm256_set1_ps(dx[0]), xc);
        cr = _mm256_mul_ps(_mm256_set1_ps(dx[1]), xc);
        cg = _mm256_mul_ps(_mm256_set1_ps(dx[2]), xc);
        cb = _mm256_mul_ps(_mm256_set1_ps(dx[3]), xc);
        aw = _mm256_set1_ps(a0[0]); ar = _mm256_set1_ps(a0[1]);
        ag = _mm256_set1_ps(a0[2]); ab = _mm256_set1_ps(a0[3]);
        yw = _mm256_set1_ps(dy[0]); yr = _mm256_set1_ps(dy[1]);
        yg = _mm256_set1_ps(dy[2]); yb = _mm256_set1_ps(dy[3]);
    } else {
        uint8_t c[3];
        sl_row_store(c, SL_RGB888, 0, q->b->flat[q->g + l]);
        px = _mm256_set1_epi32((int)((uint32_t)c[0] | (uint32_t)c[1] << 8 | (uint32_t)c[2] << 16));
    }
    for (; row <= last; row += rows, zo -= rows * width, co -= rows * (ptrdiff_t)fb->stride) {
        __m256i in = _mm256_and_si256(cols, _mm256_cmpgt_epi32(
            _mm256_or_si256(_mm256_or_si256(e[0], e[1]), e[2]), _mm256_set1_epi32(-1)));
        int m = _mm256_movemask_ps(_mm256_castsi256_ps(in)), upper = wide || row < last;
        e[0] = _mm256_add_epi32(e[0], st[0]);
        e[1] = _mm256_add_epi32(e[1], st[1]);
        e[2] = _mm256_add_epi32(e[2], st[2]);
        if (!upper)
            m &= 15; /* the box's last row: the upper lanes are past it */
        if (m) {
            /* the lanes' rows' centres, (float)row + 0.5f each */
            __m256 yc = _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps((float)row), up), _mm256_set1_ps(0.5f));
            __m256 z = clamp01_8(_mm256_add_ps(_mm256_add_ps(za0, _mm256_mul_ps(zdy, yc)), cz));
            float *zb = fb->depth + zo;
            uint8_t *cp = fb->color + co;
            __m128 olo = _mm_loadu_ps(zb);
            __m256 old = _mm256_set_m128(upper ? _mm_loadu_ps(zb + hz) : olo, olo), pass;
            int pm;
            pass = _mm256_and_ps(_mm256_cmp_ps(z, old, _CMP_LT_OQ), _mm256_castsi256_ps(in));
            pm = _mm256_movemask_ps(pass) & m;
            fragments += __builtin_popcount((unsigned)m);
            if (pm) {
                __m256 nz = _mm256_blendv_ps(old, z, pass);
                __m256i rgb = px;
                _mm_storeu_ps(zb, _mm256_castps256_ps128(nz));
                if (pm >> 4)
                    _mm_storeu_ps(zb + hz, _mm256_extractf128_ps(nz, 1));
                if (gouraud) {
                    __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f),
                                               _mm256_add_ps(_mm256_add_ps(aw, _mm256_mul_ps(yw, yc)), cw));
                    __m256i r8 = unorm8_8(_mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(ar, _mm256_mul_ps(yr, yc)), cr), inv));
                    __m256i g8 = unorm8_8(_mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(ag, _mm256_mul_ps(yg, yc)), cg), inv));
                    __m256i b8 = unorm8_8(_mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(ab, _mm256_mul_ps(yb, yc)), cb), inv));
                    rgb = _mm256_or_si256(r8, _mm256_or_si256(_mm256_slli_epi32(g8, 8), _mm256_slli_epi32(b8, 16)));
                }
                if (pm & 15)
                    store4(cp, _mm256_castsi256_si128(rgb), pm & 15);
                if (pm >> 4)
                    store4(cp + hc, _mm256_extracti128_si256(rgb, 1), pm >> 4);
            }
        }
    }
    return fragments;
}

__attribute__((target("avx2"))) long sl_draw_tiny_avx2(const sl_renderer *r, const group *q, int l,
                                                      const int64_t *box, int gouraud)
{
    if (box[1] - box[0] < 4)
        return gouraud ? tiny8(r, q, l, box, 1, 0) : tiny8(r, q, l, box, 0, 0);
    return gouraud ? tiny8(r, q, l, box, 1, 1) : tiny8(r, q, l, box, 0, 1);
}

#endif
