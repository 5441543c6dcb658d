/* cull_avx2.c — the cull of eight triangles at once (AVX2, chosen at run
 * time: sl_renderer.simd = SL_SIMD_AVX2).
 *
 * sl_cull_triangle (draw.h) for triangles whose corners are all inside
 * the clip volume: the sign of the snapped determinant
 *     (bx - ax)(cy - ay) - (cx - ax)(by - ay)
 * exactly, in 64-bit lanes (the differences are under 2^25: 32 bits hold
 * them, 64 their products).  The corners' indices come from three loads,
 * their snapped X | Y pairs from 64-bit loads, four triangles a vector;
 * a corner with an outcode is known by its X (SL_CV_CODED), so no code is
 * loaded.  A triangle with an outcode (to clip, to drop,
 * or unusable) is left to the scalar sl_cull_triangle.  Also here: a
 * group's front faces onto the batch in one go (sl_batch_put8), and the
 * mesh's index check 32 indices a step.
 */
#include "draw.h"

#if SL_AVX2
#include <immintrin.h>
#include "simd_avx2.h" /* sl_mask8, sl_compress_perm8 */

/* The corners' indices of triangles ix[0 .. 23] as three 8-lane vectors
 * (corner 0, 1, 2 of each), from three loads: each lane's corner sits in
 * one of them, the blends gather it and a permute puts it in order. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
corners8(const uint32_t *ix, __m256i *v0, __m256i *v1, __m256i *v2)
{
    __m256i l0 = _mm256_loadu_si256((const __m256i *)(const void *)ix);
    __m256i l1 = _mm256_loadu_si256((const __m256i *)(const void *)(ix + 8));
    __m256i l2 = _mm256_loadu_si256((const __m256i *)(const void *)(ix + 16));
    *v0 = _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(l0, l1, 0x92), l2, 0x24),
                                      _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
    *v1 = _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(l2, l0, 0x92), l1, 0x24),
                                      _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6));
    *v2 = _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(l1, l2, 0x92), l0, 0x24),
                                      _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
}

/* Eight lanes of [lo, hi) (four triangles each, one 64-bit lane a
 * triangle, its x in the low half, y in the high) as the x's (odd 0) or
 * y's (odd 1) of the eight triangles in order. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) __m256i halves8(__m256i lo, __m256i hi, const int odd)
{
    __m256 t = odd ? _mm256_shuffle_ps(_mm256_castsi256_ps(lo), _mm256_castsi256_ps(hi), _MM_SHUFFLE(3, 1, 3, 1))
                   : _mm256_shuffle_ps(_mm256_castsi256_ps(lo), _mm256_castsi256_ps(hi), _MM_SHUFFLE(2, 0, 2, 0));
    return _mm256_permute4x64_epi64(_mm256_castps_si256(t), _MM_SHUFFLE(3, 1, 2, 0));
}

/* The boxes of boxes8 as rows over the eight lanes: first and last
 * column, first and last GL row. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void box_rows8(const __m256i mn[2], const __m256i mx[2],
                                                                                 __m256i box[4])
{
    box[0] = halves8(mn[0], mn[1], 0);
    box[1] = halves8(mx[0], mx[1], 0);
    box[2] = halves8(mn[0], mn[1], 1);
    box[3] = halves8(mx[0], mx[1], 1);
}

/* Four triangles (a, b, c: their corners' X | Y, 64 bits a lane): the
 * signs of the snapped determinant (bits 0..3 of *pos, *neg), the corners
 * with SL_CV_CODED (*coded), and the minimum and maximum corner. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
quad4(__m256i a, __m256i b, __m256i c, int *pos, int *neg, int *coded, __m256i *mn, __m256i *mx)
{
    const __m256i zero = _mm256_setzero_si256();
    __m256i e1 = _mm256_sub_epi32(b, a), e2 = _mm256_sub_epi32(c, a); /* x and y at once (32 bits hold them) */
    /* e1x e2y - e2x e1y: signed 32 x 32 -> 64 */
    __m256i de = _mm256_sub_epi64(_mm256_mul_epi32(e1, _mm256_srli_epi64(e2, 32)),
                                  _mm256_mul_epi32(e2, _mm256_srli_epi64(e1, 32)));
    *pos = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(de, zero)));
    *neg = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(zero, de)));
    *mn = _mm256_min_epi32(_mm256_min_epi32(a, b), c);
    *mx = _mm256_max_epi32(_mm256_max_epi32(a, b), c);
    /* the x of the minimum is SL_CV_CODED exactly when a corner's is
     * (shifted up to the lane's sign bit) */
    *coded = _mm256_movemask_pd(_mm256_castsi256_pd(
        _mm256_slli_epi64(_mm256_cmpeq_epi32(*mn, _mm256_set1_epi32(SL_CV_CODED)), 32)));
}

/* Four triangles' boxes from the minimum and maximum corners (sl_cull_box32
 * on x | y pairs; lo, hi: the band's limits as pairs): the first and last
 * pixel centres, bits 0..3 of *tiny and *empty. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
box4(__m256i *mn, __m256i *mx, __m256i lo, __m256i hi, int *tiny, int *empty)
{
    const __m256i bias = _mm256_set1_epi32(1 << 30), lim = _mm256_set1_epi32(64 * SL_SUBPIXEL);
    const __m256i off = _mm256_set1_epi32(1 << 22), up = _mm256_set1_epi32(SL_SUBPIXEL - 1);
    const __m256i ones = _mm256_set1_epi32(-1);
    __m256i small = _mm256_cmpgt_epi32(lim, _mm256_sub_epi32(*mx, *mn));
    *tiny = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(small, ones))); /* both ways */
    /* floor(a / 256) = ((a + 2^30) >> 8) - 2^22; ceil: of a + 255 */
    *mn = _mm256_max_epi32(_mm256_sub_epi32(_mm256_srai_epi32(_mm256_add_epi32(_mm256_add_epi32(*mn, up), bias), 8), off), lo);
    *mx = _mm256_min_epi32(_mm256_sub_epi32(_mm256_srai_epi32(_mm256_add_epi32(*mx, bias), 8), off), hi);
    *empty = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_cmpgt_epi32(*mn, *mx), _mm256_setzero_si256()))) ^ 15;
}

/* Triangles ix[0 .. 23]: the masks of front and back faces and of those
 * with a corner's outcode, the corners' indices (v) and each four's
 * minimum and maximum corner (mn, mx).  The corners' X | Y are loaded as
 * 64-bit pairs, four triangles a vector (scalar loads: they cost less time
 * than gathers); no code is loaded (SL_CV_CODED). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
masks8(const cull_vert *cv, const uint32_t *ix, unsigned *front, unsigned *back, unsigned *coded, __m256i v[3],
       __m256i mn[2], __m256i mx[2])
{
    int pos[2], neg[2], cd[2], h;
    corners8(ix, &v[0], &v[1], &v[2]);
    for (h = 0; h < 2; h++) { /* triangles 0..3, then 4..7 */
        const uint32_t *q = ix + 12 * h;
        __m256i a, b, c;
#define XY(k, c) _mm_loadl_epi64((const __m128i *)(const void *)&cv[q[3 * (k) + (c)]])
#define XY4(c) _mm256_set_m128i(_mm_unpacklo_epi64(XY(2, c), XY(3, c)), _mm_unpacklo_epi64(XY(0, c), XY(1, c)))
        a = XY4(0);
        b = XY4(1);
        c = XY4(2);
#undef XY4
#undef XY
        quad4(a, b, c, &pos[h], &neg[h], &cd[h], &mn[h], &mx[h]);
    }
    *front = (unsigned)(pos[0] | pos[1] << 4);
    *back = (unsigned)(neg[0] | neg[1] << 4);
    *coded = (unsigned)(cd[0] | cd[1] << 4);
}

/* masks8's mn, mx made the eight boxes in the band (box4 on each four). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
boxes8(__m256i mn[2], __m256i mx[2], const int32_t band[3], unsigned *tiny, unsigned *empty)
{
    const __m256i lo = _mm256_setr_epi32(0, band[1], 0, band[1], 0, band[1], 0, band[1]);
    const __m256i hi = _mm256_setr_epi32(band[0], band[2], band[0], band[2], band[0], band[2], band[0], band[2]);
    int t[2], e[2];
    box4(&mn[0], &mx[0], lo, hi, &t[0], &e[0]);
    box4(&mn[1], &mx[1], lo, hi, &t[1], &e[1]);
    *tiny = (unsigned)(t[0] | t[1] << 4);
    *empty = (unsigned)(e[0] | e[1] << 4);
}

/* sl_cull8_avx2; fronts: the boxes only when a front face without an
 * outcode needs them (else every lane empty). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
cull8(const cull_vert *cv, const uint32_t *ix, unsigned *front, unsigned *back, unsigned *coded,
      const int32_t band[3], sl_box8 *boxes, const int fronts)
{
    __m256i v[3], mn[2], mx[2];
    masks8(cv, ix, front, back, coded, v, mn, mx);
    if (boxes && fronts && !(*front & ~*coded)) {
        boxes->tiny = 0;
        boxes->empty = 0xffu;
        boxes->nback = _mm_popcnt_u32(*back & ~*coded);
        boxes->nempty = 0;
        return;
    }
    if (boxes) { /* sl_cull_box32 in eight lanes (meaningful where no outcode) */
        __m256i box[4];
        int c;
        boxes8(mn, mx, band, &boxes->tiny, &boxes->empty);
        box_rows8(mn, mx, box);
        for (c = 0; c < 4; c++)
            _mm256_storeu_si256((__m256i *)(void *)boxes->b[c], box[c]);
        _mm256_storeu_si256((__m256i *)(void *)boxes->v[0], v[0]);
        _mm256_storeu_si256((__m256i *)(void *)boxes->v[1], v[1]);
        _mm256_storeu_si256((__m256i *)(void *)boxes->v[2], v[2]);
        boxes->nback = _mm_popcnt_u32(*back & ~*coded);
        boxes->nempty = _mm_popcnt_u32(*front & ~*coded & boxes->empty);
    }
}

__attribute__((target("avx2,popcnt"))) void sl_cull8_avx2(const cull_vert *cv, const uint32_t *ix,
                                                   unsigned *front, unsigned *back, unsigned *coded,
                                                   const int32_t band[3], sl_box8 *boxes)
{
    cull8(cv, ix, front, back, coded, band, boxes, 0);
}

__attribute__((target("avx2,popcnt"))) void sl_cull8_front_avx2(const cull_vert *cv, const uint32_t *ix,
                                                         unsigned *front, unsigned *back, unsigned *coded,
                                                         const int32_t band[3], sl_box8 *boxes)
{
    cull8(cv, ix, front, back, coded, band, boxes, 1);
}

/* draw.h; an index is at least nverts exactly when the unsigned max with
 * nverts - 1 is not nverts - 1. */
__attribute__((target("avx2,popcnt"))) int sl_first_bad_block_avx2(const uint32_t *idx, int n, int nverts)
{
    const __m256i last = _mm256_set1_epi32(nverts - 1);
    int i;
    for (i = 0; i + 32 <= n; i += 32) { /* unsigned max of 32 indices against nverts - 1 */
        const __m256i *p = (const __m256i *)(const void *)(idx + i);
        __m256i m = _mm256_max_epu32(_mm256_max_epu32(_mm256_loadu_si256(p), _mm256_loadu_si256(p + 1)),
                                     _mm256_max_epu32(_mm256_loadu_si256(p + 2), _mm256_loadu_si256(p + 3)));
        __m256i over = _mm256_xor_si256(_mm256_max_epu32(m, last), last); /* nonzero: above last */
        if (!_mm256_testz_si256(over, over))
            break;
    }
    return i;
}

/* the batch's materials stored as 64-bit lanes */
typedef char sl_pointers_are_64_bits[sizeof(const sl_material *) == 8 ? 1 : -1];

/* simd_avx2.h's table of compress permutations: for an 8-bit mask m,
 * byte j of sl_compress_idx[m] is the lane of m's j-th set bit (j under
 * the bits set). */
const uint64_t sl_compress_idx[256] = {
    0x0, 0x0, 0x1, 0x100,
    0x2, 0x200, 0x201, 0x20100,
    0x3, 0x300, 0x301, 0x30100,
    0x302, 0x30200, 0x30201, 0x3020100,
    0x4, 0x400, 0x401, 0x40100,
    0x402, 0x40200, 0x40201, 0x4020100,
    0x403, 0x40300, 0x40301, 0x4030100,
    0x40302, 0x4030200, 0x4030201, 0x403020100,
    0x5, 0x500, 0x501, 0x50100,
    0x502, 0x50200, 0x50201, 0x5020100,
    0x503, 0x50300, 0x50301, 0x5030100,
    0x50302, 0x5030200, 0x5030201, 0x503020100,
    0x504, 0x50400, 0x50401, 0x5040100,
    0x50402, 0x5040200, 0x5040201, 0x504020100,
    0x50403, 0x5040300, 0x5040301, 0x504030100,
    0x5040302, 0x504030200, 0x504030201, 0x50403020100,
    0x6, 0x600, 0x601, 0x60100,
    0x602, 0x60200, 0x60201, 0x6020100,
    0x603, 0x60300, 0x60301, 0x6030100,
    0x60302, 0x6030200, 0x6030201, 0x603020100,
    0x604, 0x60400, 0x60401, 0x6040100,
    0x60402, 0x6040200, 0x6040201, 0x604020100,
    0x60403, 0x6040300, 0x6040301, 0x604030100,
    0x6040302, 0x604030200, 0x604030201, 0x60403020100,
    0x605, 0x60500, 0x60501, 0x6050100,
    0x60502, 0x6050200, 0x6050201, 0x605020100,
    0x60503, 0x6050300, 0x6050301, 0x605030100,
    0x6050302, 0x605030200, 0x605030201, 0x60503020100,
    0x60504, 0x6050400, 0x6050401, 0x605040100,
    0x6050402, 0x605040200, 0x605040201, 0x60504020100,
    0x6050403, 0x605040300, 0x605040301, 0x60504030100,
    0x605040302, 0x60504030200, 0x60504030201, 0x6050403020100,
    0x7, 0x700, 0x701, 0x70100,
    0x702, 0x70200, 0x70201, 0x7020100,
    0x703, 0x70300, 0x70301, 0x7030100,
    0x70302, 0x7030200, 0x7030201, 0x703020100,
    0x704, 0x70400, 0x70401, 0x7040100,
    0x70402, 0x7040200, 0x7040201, 0x704020100,
    0x70403, 0x7040300, 0x7040301, 0x704030100,
    0x7040302, 0x704030200, 0x704030201, 0x70403020100,
    0x705, 0x70500, 0x70501, 0x7050100,
    0x70502, 0x7050200, 0x7050201, 0x705020100,
    0x70503, 0x7050300, 0x7050301, 0x705030100,
    0x7050302, 0x705030200, 0x705030201, 0x70503020100,
    0x70504, 0x7050400, 0x7050401, 0x705040100,
    0x7050402, 0x705040200, 0x705040201, 0x70504020100,
    0x7050403, 0x705040300, 0x705040301, 0x70504030100,
    0x705040302, 0x70504030200, 0x70504030201, 0x7050403020100,
    0x706, 0x70600, 0x70601, 0x7060100,
    0x70602, 0x7060200, 0x7060201, 0x706020100,
    0x70603, 0x7060300, 0x7060301, 0x706030100,
    0x7060302, 0x706030200, 0x706030201, 0x70603020100,
    0x70604, 0x7060400, 0x7060401, 0x706040100,
    0x7060402, 0x706040200, 0x706040201, 0x70604020100,
    0x7060403, 0x706040300, 0x706040301, 0x70604030100,
    0x706040302, 0x70604030200, 0x70604030201, 0x7060403020100,
    0x70605, 0x7060500, 0x7060501, 0x706050100,
    0x7060502, 0x706050200, 0x706050201, 0x70605020100,
    0x7060503, 0x706050300, 0x706050301, 0x70605030100,
    0x706050302, 0x70605030200, 0x70605030201, 0x7060503020100,
    0x7060504, 0x706050400, 0x706050401, 0x70605040100,
    0x706050402, 0x70605040200, 0x70605040201, 0x7060504020100,
    0x706050403, 0x70605040300, 0x70605040301, 0x7060504030100,
    0x70605040302, 0x7060504030200, 0x7060504030201, 0x706050403020100,
};

/* Gouraud: the corners of the batch's triangles [n, end) not yet lit
 * with mat onto its list, once each, in order (lit at the flush). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
put_lit(sl_batch *b, sl_xvertex *cache, int n, int end, const sl_material *mat)
{
    int c;
    for (; n < end; n++)
        for (c = 0; c < 3; c++)
            sl_batch_list_corner(b, cache + b->vi[c][n], mat);
}

/* Gouraud with sl_draw.lit_blocks: the blocks of eight vertices that the
 * corners v of the lanes of live are in, those not listed yet onto the
 * batch's list (lit whole at the flush); one gather a corner tells which
 * are new (each block's byte and the three after it read). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
put_blocks(sl_batch *b, uint8_t *listed, const __m256i v[3], unsigned live)
{
    const __m256i byte = _mm256_set1_epi32(0xff), zero = _mm256_setzero_si256();
    __m256i on = sl_mask8((int)live), blk[3];
    unsigned fresh[3], any = 0;
    int c;
    for (c = 0; c < 3; c++) {
        __m256i m;
        blk[c] = _mm256_srli_epi32(v[c], 3);
        m = _mm256_mask_i32gather_epi32(zero, (const int *)(const void *)listed, blk[c], on, 1);
        fresh[c] = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(
                       _mm256_cmpeq_epi32(_mm256_and_si256(m, byte), zero))) & live;
        any |= fresh[c];
    }
    if (!any) /* (most groups: their blocks are listed already) */
        return;
    for (c = 0; c < 3; c++) {
        uint32_t k[8];
        unsigned todo;
        _mm256_storeu_si256((__m256i *)(void *)k, blk[c]);
        for (todo = fresh[c]; todo; todo &= todo - 1) {
            uint32_t q = k[__builtin_ctz(todo)];
            if (!listed[q]) {
                listed[q] = 1;
                b->lit_block[b->nlit_block++] = q;
            }
        }
    }
}

/* sl_batch_put8 from the lanes' corners v, boxes (columns, GL rows) and
 * tiny bits in registers. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) int
put8(const sl_draw *d, const __m256i v[3], const __m256i box[4], unsigned tiny8, unsigned live)
{
    sl_batch *b = d->batch;
    const sl_material *mat = d->front;
    int width = d->r->fb->full_width, phong = d->r->opts.shading == SL_SHADE_PHONG;
    __m256i idx = sl_compress_perm8((int)(live & 255));
    __m256i tiny = sl_mask8((int)tiny8);
    __m256i m = _mm256_set1_epi64x((long long)(intptr_t)mat);
    int n = b->n, c;
    if (phong) { /* every lane tiny, under SL_STAMP_COLS columns, its pieces within the row */
        __m256i w = _mm256_sub_epi32(box[1], box[0]);
        __m256i fit = _mm256_and_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(SL_STAMP_COLS), w),
                                       _mm256_cmpgt_epi32(_mm256_set1_epi32(width),
                                                          _mm256_add_epi32(box[0], _mm256_or_si256(w, _mm256_set1_epi32(7)))));
        if (live & ~(tiny8 & (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(fit))))
            return 0;
    }
    for (c = 0; c < 3; c++)
        _mm256_storeu_si256((__m256i *)(void *)&b->vi[c][n], _mm256_permutevar8x32_epi32(v[c], idx));
    for (c = 0; c < 4; c++)
        _mm256_storeu_si256((__m256i *)(void *)&b->box[c][n], _mm256_permutevar8x32_epi32(box[c], idx));
    _mm256_storeu_si256((__m256i *)(void *)&b->tiny[n], _mm256_permutevar8x32_epi32(tiny, idx));
    _mm256_storeu_si256((__m256i *)(void *)&b->side[n], _mm256_setzero_si256());
    _mm256_storeu_si256((__m256i *)(void *)&b->back_face[n], _mm256_setzero_si256());
    _mm256_storeu_si256((__m256i *)(void *)&b->mat[n], m);
    _mm256_storeu_si256((__m256i *)(void *)&b->mat[n + 4], m);
    b->n = n + _mm_popcnt_u32(live);
    if (d->gouraud && d->lit_blocks)
        put_blocks(b, d->lit_blocks, v, live);
    else if (d->gouraud)
        put_lit(b, d->cache, n, b->n, mat);
    return 1;
}

__attribute__((target("avx2,popcnt"))) int sl_batch_put8(const sl_draw *d, const sl_box8 *boxes, unsigned live)
{
    __m256i v[3], box[4];
    int c;
    for (c = 0; c < 3; c++)
        v[c] = _mm256_loadu_si256((const __m256i *)(const void *)boxes->v[c]);
    for (c = 0; c < 4; c++)
        box[c] = _mm256_loadu_si256((const __m256i *)(const void *)boxes->b[c]);
    return put8(d, v, box, boxes->tiny, live);
}

__attribute__((target("avx2,popcnt"))) int sl_cull_batch(sl_draw *d, const cull_vert *cv, int t, int n,
                                                     const int32_t band[3])
{
    const uint32_t *tri = d->mesh->tri;
    sl_render_stats *st = &d->r->stats;
    const uint8_t *whole = d->cone_culled;
    long culled = 0, empty = 0; /* (in registers across the loop) */
    for (; t + 8 <= n; t += 8) {
        __m256i v[3], mn[2], mx[2], box[4];
        unsigned front, back, coded, tiny, bad, live;
        if (whole && whole[t >> 3]) { /* eight back faces, culled whole (cones.c) */
            culled += 8;
            continue;
        }
        masks8(cv, tri + 3 * (size_t)t, &front, &back, &coded, v, mn, mx);
        if (coded)
            break;
        if (front) {
            boxes8(mn, mx, band, &tiny, &bad);
            live = front & ~bad;
            box_rows8(mn, mx, box);
            if (live && !put8(d, v, box, tiny, live))
                break; /* (nothing put) */
            empty += _mm_popcnt_u32(front & bad);
            if (d->batch->n >= SL_BATCH)
                sl_draw_flush(d);
        }
        culled += _mm_popcnt_u32(back);
    }
    st->triangles_culled += culled;
    st->triangles_empty += empty;
    return t;
}

/* v's eight 32-bit codes as bytes at out. */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void store_codes(uint8_t *out, __m256i v)
{
    __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    _mm_storel_epi64((__m128i *)(void *)out, _mm_packus_epi16(w, w));
}

static inline __attribute__((target("avx2,popcnt"), always_inline)) unsigned
cull8_seg(const cull_vert *cv, const uint32_t *ix, const int32_t band[3], sl_seg *s, int t, const int32_t *lo, int njobs,
          long counts[3])
{
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), one = _mm256_set1_epi32(1);
    __m256i v[3], mn[2], mx[2], box[4], below, top, bot, code;
    unsigned front, back, coded, tiny, empty, live;
    int n = s->n, b, c;
    masks8(cv, ix, &front, &back, &coded, v, mn, mx);
    if (coded) /* one at a time, in order (and counted there) */
        return coded;
    counts[0] += _mm_popcnt_u32(back);
    if (!front)
        return 0;
    boxes8(mn, mx, band, &tiny, &empty);
    live = front & ~empty;
    counts[1] += _mm_popcnt_u32(front & empty);
    if (!live)
        return 0;
    counts[2] += _mm_popcnt_u32(live);
    box_rows8(mn, mx, box);
    below = _mm256_sub_epi32(box[2], one);
    top = bot = _mm256_setzero_si256();
    /* the bands above a row: those whose lowest row is over it (band_of) */
    for (b = 0; b + 1 < njobs; b++) {
        __m256i l = _mm256_set1_epi32(lo[b]);
        top = _mm256_sub_epi32(top, _mm256_cmpgt_epi32(l, box[3]));
        bot = _mm256_sub_epi32(bot, _mm256_cmpgt_epi32(l, below));
    }
    code = _mm256_blendv_epi8(_mm256_set1_epi32(njobs), top, _mm256_cmpeq_epi32(top, bot));
    code = _mm256_or_si256(code, _mm256_and_si256(sl_mask8((int)tiny), _mm256_set1_epi32(SL_SEG_TINY)));
    code = _mm256_blendv_epi8(_mm256_set1_epi32(SL_SEG_NONE), code, sl_mask8((int)live));
    /* all eight lanes, the others coded SL_SEG_NONE: no compress */
    _mm256_storeu_si256((__m256i *)(void *)(s->t + n), _mm256_add_epi32(_mm256_set1_epi32(t), lanes));
    for (c = 0; c < 4; c++)
        _mm256_storeu_si256((__m256i *)(void *)(s->box[c] + n), box[c]);
    store_codes(s->code + n, code);
    s->n = n + 8;
    return 0;
}

__attribute__((target("avx2,popcnt"))) int sl_cull_seg(const cull_vert *cv, const uint32_t *tri, int t, int end,
                                                   const int32_t band[3], sl_seg *s, const int32_t *lo, int njobs,
                                                   long counts[3], const uint8_t *whole,
                                                   const sl_cone_view *cones, const float *quads)
{
    long c[3] = {counts[0], counts[1], counts[2]}; /* (in registers across the loop) */
    int quad = -1, bits = 0;
    for (; t + 8 <= end; t += 8) {
        if (whole && !(t & 7)) { /* a whole group the marks say is culled whole */
            if (whole[t >> 3]) {
                c[0] += 8;
                continue;
            }
        } else if (cones && !(t & 7)) { /* a whole group: culled whole? (its quad's four tested at once) */
            if (t >> 5 != quad) {
                quad = t >> 5;
                bits = sl_cones_quad(cones, quads, quad);
            }
            if (bits >> (t >> 3 & 3) & 1) {
                c[0] += 8;
                continue;
            }
        }
        if (cull8_seg(cv, tri + 3 * (size_t)t, band, s, t, lo, njobs, c))
            break;
    }
    counts[0] = c[0];
    counts[1] = c[1];
    counts[2] = c[2];
    return t;
}

__attribute__((target("avx2,popcnt"))) void sl_seg_draw(sl_draw *d, const sl_seg *s, int band, int njobs,
                                                    int32_t rlo, int32_t rhi)
{
    const int *tri = (const int *)(const void *)d->mesh->tri;
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), low = _mm256_set1_epi32(0x7f);
    const __m256i own = _mm256_set1_epi32(band), across = _mm256_set1_epi32(njobs), clip = _mm256_set1_epi32(SL_SEG_CLIP);
    const __m256i lo = _mm256_set1_epi32(rlo), hi = _mm256_set1_epi32(rhi), three = _mm256_set1_epi32(3);
    int i;
    for (i = 0; i < s->n; i += 8) {
        __m256i code = _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)(const void *)(s->code + i)));
        __m256i c7 = _mm256_and_si256(code, low), in = _mm256_cmpgt_epi32(_mm256_set1_epi32(s->n - i), lanes);
        __m256i y0 = _mm256_loadu_si256((const __m256i *)(const void *)(s->box[2] + i));
        __m256i y1 = _mm256_loadu_si256((const __m256i *)(const void *)(s->box[3] + i));
        __m256i meet = _mm256_andnot_si256(_mm256_or_si256(_mm256_cmpgt_epi32(lo, y1), _mm256_cmpgt_epi32(y0, hi)),
                                           _mm256_cmpeq_epi32(c7, across));
        unsigned live = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(
            _mm256_and_si256(in, _mm256_or_si256(_mm256_cmpeq_epi32(c7, own), meet))));
        unsigned clipped = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_and_si256(in, _mm256_cmpeq_epi32(c7, clip))));
        unsigned todo, tiny;
        __m256i t3, v[3], box[4];
        if (!(live | clipped))
            continue;
        t3 = _mm256_and_si256(_mm256_mullo_epi32(_mm256_loadu_si256((const __m256i *)(const void *)(s->t + i)), three),
                              in); /* (past the end: triangle 0's corners, unused) */
        v[0] = _mm256_i32gather_epi32(tri, t3, 4);
        v[1] = _mm256_i32gather_epi32(tri + 1, t3, 4);
        v[2] = _mm256_i32gather_epi32(tri + 2, t3, 4);
        box[0] = _mm256_loadu_si256((const __m256i *)(const void *)(s->box[0] + i));
        box[1] = _mm256_loadu_si256((const __m256i *)(const void *)(s->box[1] + i));
        box[2] = _mm256_max_epi32(y0, lo);
        box[3] = _mm256_min_epi32(y1, hi);
        tiny = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_slli_epi32(code, 24)));
        if (!clipped && put8(d, v, box, tiny, live)) {
            if (d->batch->n >= SL_BATCH)
                sl_draw_flush(d);
            continue;
        }
        for (todo = live | clipped; todo; todo &= todo - 1) { /* one at a time, in order */
            int k = __builtin_ctz(todo);
            int64_t b[4];
            if (clipped >> k & 1) {
                sl_draw_clipped(d, (int)s->t[i + k]);
                continue;
            }
            b[0] = s->box[0][i + k];
            b[1] = s->box[1][i + k];
            b[2] = s->box[2][i + k] < rlo ? rlo : s->box[2][i + k];
            b[3] = s->box[3][i + k] > rhi ? rhi : s->box[3][i + k];
            sl_draw_listed(d, (int)s->t[i + k], b, (int)(tiny >> k & 1));
        }
    }
}

__attribute__((target("avx2,popcnt"))) int sl_seg_next_across(const sl_seg *s, int i, int njobs)
{
    const __m256i low = _mm256_set1_epi8(0x7f), nj = _mm256_set1_epi8((char)njobs), clip = _mm256_set1_epi8(SL_SEG_CLIP);
    for (; i + 32 <= s->n; i += 32) { /* 32 codes a step: code & 0x7f is njobs or SL_SEG_CLIP */
        __m256i c = _mm256_and_si256(_mm256_loadu_si256((const __m256i *)(const void *)(s->code + i)), low);
        unsigned m = (unsigned)_mm256_movemask_epi8(_mm256_or_si256(_mm256_cmpeq_epi8(c, nj), _mm256_cmpeq_epi8(c, clip)));
        if (m)
            return i + __builtin_ctz(m);
    }
    for (; i < s->n && (s->code[i] & 0x7f) != njobs && s->code[i] != SL_SEG_CLIP; i++)
        ;
    return i;
}

#endif
