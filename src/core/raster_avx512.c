/* raster_avx512.c — Gouraud's tiny triangles two rows a step (AVX-512,
 * chosen at run time: sl_renderer.simd = SL_SIMD_AVX512, which is the AVX2
 * loops everywhere else).
 *
 * raster_avx2.c draws a tiny triangle's box five to eight columns wide
 * as 8x1 stamps, eight centres a row.  Here a step is 8x2, sixteen lanes:
 * the row's eight centres and the row above's, each lane doing what the
 * 8x1 stamp's lane does at its centre — the edge functions stepped in
 * integers, depth (a0 + dy*yc) + dx*xc clamped and tested "less" before
 * the colour, (c/w) / (1/w) — in IEEE single precision with no fused
 * multiply-add, so the same bytes.  The depth and colour stores are
 * masked: a lane that does not pass has its bytes neither read nor
 * written (the 8x1 stamps read and write back 32 bytes).  Half the steps
 * of a box: the canonical Gouraud frame at 32 and 64 stacks 13% and 5%
 * faster (docs/bench.md).  (Gouraud's wider triangles, by rows sixteen
 * columns a step, are raster_rows.c's span16_k.)  Measured and not kept: 4x4 stamps for the boxes
 * up to four columns (the 128-stack frame 12% slower than by the 4x2
 * ones, most of those boxes being two to four rows) and 8x2 for flat
 * (1-3% slower: its step is too cheap for the wider one to pay).
 */
#include <stddef.h>
#include "batch.h"
#include "simd_avx512.h"

#if SL_SIMD && SL_AVX2

#define SL_AVX512_KERNEL __attribute__((SL_AVX512_TARGET))

/* Gouraud's colour at the sixteen centres: rp holds the rows' parts
 * a0 + dy*yc of [1/w r/w g/w b/w], each lane's row's in the positions
 * the permutes idx[0..3] pick; c[0..3] the column parts dx*xc. */
SL_AVX512_FN __m512i gouraud16(__m512 rp, const __m512i idx[4], const __m512 c[4])
{
    __m512 inv = _mm512_div_ps(_mm512_set1_ps(1.0f), _mm512_add_ps(_mm512_permutexvar_ps(idx[0], rp), c[0]));
    return sl_rgb12_16(_mm512_mul_ps(_mm512_add_ps(_mm512_permutexvar_ps(idx[1], rp), c[1]), inv),
                    _mm512_mul_ps(_mm512_add_ps(_mm512_permutexvar_ps(idx[2], rp), c[2]), inv),
                    _mm512_mul_ps(_mm512_add_ps(_mm512_permutexvar_ps(idx[3], rp), c[3]), inv));
}

/* The column parts dx*xc of [1/w r/w g/w b/w] of lane l at the centres xc. */
SL_AVX512_FN void columns16(const group8 *q, int l, __m512 xc, __m512 c[4])
{
    int k;
    for (k = 0; k < 4; k++)
        c[k] = _mm512_mul_ps(_mm512_set1_ps(q->pl[k][1][l]), xc);
}

/* Lane l's box (five to eight columns, xoff on from its box's first) as
 * 8x2 stamps: lanes 0-7 a row's columns, 8-15 the row above's. */
SL_AVX512_FN long stamps8x2(const sl_renderer *r, const group8 *restrict q, int l, const int64_t *box, int xoff)
{
    const sl_framebuffer *fb = r->fb;
    const int last = (int)box[3], ncols = (int)(box[1] - box[0] + 1);
    const ptrdiff_t width = fb->full_width, stride = (ptrdiff_t)fb->stride;
    const __m512i col = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
    /* the rows' 24 bytes each from sl_rgb12_16's layout: dwords 0-5 and 8-13 */
    const __m512i two_rows = _mm512_setr_epi32(0, 1, 2, 4, 5, 6, 0, 0, 8, 9, 10, 12, 13, 14, 0, 0);
    const __mmask16 cols = (__mmask16)(((1u << ncols) - 1u) * 0x0101u);
    const __m512 xc = _mm512_add_ps(_mm512_set1_ps((float)box[0] + 0.5f), _mm512_cvtepi32_ps(col));
    const __m512 za0 = _mm512_set1_ps(q->za0[l]), zdy = _mm512_set1_ps(q->zdy[l]);
    const __m512 cz = _mm512_mul_ps(_mm512_set1_ps(q->zdx[l]), xc);
    __m512i idx[4], e[3], st[3];
    __m512 c[4], yc;
    __m256 a4, y4;
    float *zb = fb->depth + q->zo[l] + xoff;
    uint8_t *cp = fb->color + q->co[l] + 3 * xoff;
    int row = (int)box[2], i;
    long fragments = 0;
    for (i = 0; i < 3; i++) { /* the row's lanes from F, the row above's from Fu; two rows a step */
        __m512i f0 = _mm512_mask_blend_epi32(0xff00, _mm512_set1_epi32(q->F[i][l]), _mm512_set1_epi32(q->Fu[i][l]));
        e[i] = _mm512_add_epi32(f0, _mm512_mullo_epi32(_mm512_set1_epi32(q->ex[i][l]),
                                                        _mm512_add_epi32(_mm512_set1_epi32(xoff), col)));
        st[i] = _mm512_set1_epi32(q->ey2[i][l]);
    }
    /* [1/w r/w g/w b/w]'s a0 and dy twice: a step's rows' parts are then
     * in the low four (the row) and the next four (the row above) */
    a4 = _mm256_broadcast_ps((const __m128 *)(const void *)(q->a4 + sl_lane4(l)));
    y4 = _mm256_broadcast_ps((const __m128 *)(const void *)(q->dy4 + sl_lane4(l)));
    for (i = 0; i < 4; i++)
        idx[i] = _mm512_mask_blend_epi32(0xff00, _mm512_set1_epi32(i), _mm512_set1_epi32(4 + i));
    columns16(q, l, xc, c);
    yc = _mm512_add_ps(_mm512_set1_ps((float)row + 0.5f),
                       _mm512_setr_ps(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1));
    for (; row <= last; row += 2, zb -= 2 * width, cp -= 2 * stride, yc = _mm512_add_ps(yc, _mm512_set1_ps(2.0f))) {
        __mmask16 in = _mm512_mask_cmpgt_epi32_mask(cols, _mm512_or_si512(_mm512_or_si512(e[0], e[1]), e[2]),
                                                    _mm512_set1_epi32(-1));
        const int upper = row < last;
        /* the row above's depth and pixels (past the box: the row's own, its lanes out) */
        float *zu = upper ? zb - width : zb;
        uint8_t *cu = upper ? cp - stride : cp;
        __m512 z, old;
        __mmask16 pass;
        e[0] = _mm512_add_epi32(e[0], st[0]);
        e[1] = _mm512_add_epi32(e[1], st[1]);
        e[2] = _mm512_add_epi32(e[2], st[2]);
        if (!upper) /* the box's last row: the upper lanes are past it */
            in &= 0x00ff;
        if (!in)
            continue;
        fragments += __builtin_popcount((unsigned)in);
        z = _mm512_add_ps(_mm512_add_ps(za0, _mm512_mul_ps(zdy, yc)), cz);
        z = _mm512_min_ps(_mm512_max_ps(z, _mm512_setzero_ps()), _mm512_set1_ps(1.0f)); /* sl_clampf */
        old = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(zb)), _mm256_loadu_ps(zu), 1);
        pass = _mm512_mask_cmp_ps_mask(in, z, old, _CMP_LT_OQ);
        if (pass) {
            __m256 yc2 = _mm256_add_ps(_mm256_set1_ps((float)row + 0.5f), _mm256_setr_ps(0, 0, 0, 0, 1, 1, 1, 1));
            __m512i rgb = _mm512_permutexvar_epi32(
                two_rows, gouraud16(_mm512_castps256_ps512(_mm256_add_ps(a4, _mm256_mul_ps(y4, yc2))), idx, c));
            _mm256_mask_storeu_ps(zb, (__mmask8)pass, _mm512_castps512_ps256(z));
            _mm256_mask_storeu_ps(zu, (__mmask8)(pass >> 8), _mm512_extractf32x8_ps(z, 1));
            _mm256_mask_storeu_epi8(cp, (__mmask32)sl_bytes3(pass & 0xffu), _mm512_castsi512_si256(rgb));
            _mm256_mask_storeu_epi8(cu, (__mmask32)sl_bytes3((unsigned)pass >> 8), _mm512_extracti64x4_epi64(rgb, 1));
        }
    }
    return fragments;
}

SL_AVX512_KERNEL long sl_stamps8x2_gouraud(const sl_renderer *r, const group8 *q, int l, const int64_t *box, int xoff)
{
    return stamps8x2(r, q, l, box, xoff);
}

#endif
