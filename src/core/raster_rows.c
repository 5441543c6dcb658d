/* raster_rows.c — flat and Gouraud, row by row.
 *
 * Each attribute is a plane a(x,y) = a0 + dx x + dy y (shade.h), and at
 * the pixel centre (xc, yc) these loops evaluate it as
 *     a = (a0 + dy*yc) + dx*xc
 * a row's part first, then the column's: a function of the pixel alone,
 * so a row shaded in pieces, four columns at a time or in bands gets the
 * same bytes.  Gouraud's colour is (colour/w) / (1/w) there (perspective-
 * correct; with affine interpolation 1/w is 1), depth is clamped to [0,1]
 * and tested "less" before the colour is computed.
 *
 * The portable loop (sl_span_rows, a span loop of the walk) takes any
 * framebuffer.  The SSE2 loops (SL_SIMD, the
 * RGB888 framebuffer with float depth) do the same operations in
 * each of four lanes and give the same bytes; with the triangle's planes
 * held in registers they cost no call and no set-up per row.  Rows of a
 * triangle at most eight columns wide are found from the edge functions
 * themselves, four centres at once in exact 64-bit lanes; wider ones with
 * the walk's edge DDA (edge.h), with AVX2 its three edges stepped in four
 * 32-bit lanes when the values fit (walk_kind4).  With AVX-512 a Gouraud
 * row goes sixteen columns a step (span16_k; walk16 with the rows inline),
 * the same operations in each lane, its loads and stores masked to the
 * span: the 12-stack canonical frame 0.1066 -> 0.0873 ms.
 */
#include <string.h>
#include "shade.h"
#include "edge.h"
#include "simd_avx512.h"

/* ---- portable: any framebuffer ------------------------------------------ */

/* Gouraud's colour at column centre xc from the row's parts cr[] of the
 * colour planes (and specular ones, with separate specular) and of 1/w. */
static sl_vec3 gouraud_at(const sl_tri *t, const float *cr, float wr, float xc)
{
    float inv = 1.0f / (wr + t->w.dx * xc);
    sl_vec3 c = sl_v3((cr[0] + t->vary[0].dx * xc) * inv, (cr[1] + t->vary[1].dx * xc) * inv,
                      (cr[2] + t->vary[2].dx * xc) * inv);
    if (t->sep_spec) { /* primary and secondary clamped apart, then summed */
        sl_vec3 sp = sl_v3((cr[3] + t->vary[3].dx * xc) * inv, (cr[4] + t->vary[4].dx * xc) * inv,
                           (cr[5] + t->vary[5].dx * xc) * inv);
        c = sl_v3_add(sl_v3_clamp01(c), sl_v3_clamp01(sp));
    }
    return c;
}

/* Columns x..hi of one row, one by one: its depth and colour rows, the
 * pixel format, the row's centre yc. */
static void row_pixels(const sl_tri *t, float *zb, uint16_t *zb16, uint8_t *crow,
                       sl_pixel_format format, float yc, int x, int hi)
{
    size_t n = (size_t)t->flat_bytes;
    float zr = t->z.a0 + t->z.dy * yc, wr = t->w.a0 + t->w.dy * yc, cr[6];
    int k;
    for (k = 0; k < t->nvary; k++)
        cr[k] = t->vary[k].a0 + t->vary[k].dy * yc;
    for (; x <= hi; x++) {
        float xc = (float)x + 0.5f;
        if (!sl_depth_test(zb, zb16, x, sl_clampf(zr + t->z.dx * xc, 0.0f, 1.0f)))
            continue;
        if (t->mode == SL_SHADE_FLAT)
            memcpy(crow + n * (size_t)x, t->flat_px, n);
        else
            sl_row_store(crow, format, x, gouraud_at(t, cr, wr, xc));
    }
}

void sl_span_rows(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y)
{
    (void)r;
    row_pixels(t, s->zb, s->zb16, s->crow, s->format, y, xl, xr);
}

#if SL_SIMD

/* ---- SSE2: the RGB888 + float depth framebuffer ---------------------------------------- */

typedef struct rows {
    const sl_tri *t;
    __m128 a0, dy;                /* gouraud: planes [1/w, r/w, g/w, b/w]: a0 and dy */
    __m128 dw, dr, dg, db, dz;    /* x steps of 1/w, r/w, g/w, b/w and depth, in all lanes */
    uint32_t px[4];               /* flat: the pixel, in each lane's low 3 bytes */
    float *depth;
    uint8_t *color;
    size_t stride;
    int width, gl_top;            /* band row of GL row `row`: gl_top - row */
    int avx2;                     /* 1: the walk's AVX2 rows (SL_SIMD_AVX2) */
    int avx512;                   /* 1: Gouraud's rows sixteen columns a step (SL_SIMD_AVX512) */
    long fragments;
} rows;

static void rows_init(rows *k, sl_renderer *r, const sl_tri *t)
{
    const sl_framebuffer *fb = r->fb;
    int i;
    k->t = t;
    k->dz = _mm_set1_ps(t->z.dx);
    if (t->mode == SL_SHADE_GOURAUD) {
        k->a0 = _mm_setr_ps(t->w.a0, t->vary[0].a0, t->vary[1].a0, t->vary[2].a0);
        k->dy = _mm_setr_ps(t->w.dy, t->vary[0].dy, t->vary[1].dy, t->vary[2].dy);
        k->dw = _mm_set1_ps(t->w.dx);
        k->dr = _mm_set1_ps(t->vary[0].dx);
        k->dg = _mm_set1_ps(t->vary[1].dx);
        k->db = _mm_set1_ps(t->vary[2].dx);
    } else {
        for (i = 0; i < 4; i++)
            k->px[i] = (uint32_t)t->flat_px[0] | (uint32_t)t->flat_px[1] << 8 |
                       (uint32_t)t->flat_px[2] << 16;
    }
    k->depth = fb->depth;
    k->color = fb->color;
    k->stride = fb->stride;
    k->width = fb->full_width;
    k->gl_top = fb->full_height - 1 - fb->y0;
    k->avx2 = SL_AVX2 && r->simd >= SL_SIMD_AVX2;
    k->avx512 = SL_AVX2 && r->simd >= SL_SIMD_AVX512;
    k->fragments = 0;
}

/* A row's parts of the planes: depth in all lanes, and 1/w, r/w, g/w, b/w
 * each in all lanes of its own vector. */
typedef struct row_base { __m128 z, w, r, g, b; } row_base;

SL_SPAN_LOOP void row_base_at(const rows *k, int row, row_base *o, int gouraud)
{
    float yc = (float)row + 0.5f;
    o->z = _mm_set1_ps(k->t->z.a0 + k->t->z.dy * yc);
    if (gouraud) {
        __m128 q = _mm_add_ps(k->a0, _mm_mul_ps(k->dy, _mm_set1_ps(yc)));
        o->w = _mm_shuffle_ps(q, q, 0x00);
        o->r = _mm_shuffle_ps(q, q, 0x55);
        o->g = _mm_shuffle_ps(q, q, 0xaa);
        o->b = _mm_shuffle_ps(q, q, 0xff);
    }
}

/* Stores the 3-byte pixels of the mask's lanes at p: as store3, lane by
 * lane only for the lanes set. */
static inline void store_lanes(uint8_t *p, __m128i rgb, int m)
{
    uint32_t px[4];
    _mm_storeu_si128((__m128i *)(void *)px, rgb);
    if (m == 15) {
        store3(p, px, m);
        return;
    }
    while (m) {
        int l = __builtin_ctz((unsigned)m);
        memcpy(p + 3 * l, &px[l], 3);
        m &= m - 1;
    }
}

/* Four columns from x (centres xc), the lanes of `live` only: depth test,
 * then colour.  zx, wx, ...: the planes' column parts dx*xc. */
SL_SPAN_LOOP void shade4(const rows *k, const row_base *b, float *zb, uint8_t *p, __m128 live,
                         __m128 xc, int gouraud)
{
    __m128 z = sse_clamp01(_mm_add_ps(b->z, _mm_mul_ps(k->dz, xc)));
    __m128 old = _mm_loadu_ps(zb), pass = _mm_and_ps(_mm_cmplt_ps(z, old), live);
    int m = _mm_movemask_ps(pass);
    if (!m)
        return;
    _mm_storeu_ps(zb, sse_select(pass, z, old));
    if (gouraud) {
        __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_add_ps(b->w, _mm_mul_ps(k->dw, xc)));
        __m128i r8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(b->r, _mm_mul_ps(k->dr, xc)), inv));
        __m128i g8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(b->g, _mm_mul_ps(k->dg, xc)), inv));
        __m128i b8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(b->b, _mm_mul_ps(k->db, xc)), inv));
        store_lanes(p, _mm_or_si128(r8, _mm_or_si128(_mm_slli_epi32(g8, 8), _mm_slli_epi32(b8, 16))), m);
    } else {
        store3(p, k->px, m);
    }
}

static inline __m128 centres(int x)
{
    return _mm_add_ps(_mm_set1_ps((float)x + 0.5f), _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f));
}

/* Columns lo..hi of GL row `row`. */
SL_SPAN_LOOP void shade_row(rows *k, int row, int lo, int hi, int gouraud)
{
    size_t br = (size_t)(k->gl_top - row);
    float *zb = k->depth + br * (size_t)k->width;
    uint8_t *crow = k->color + br * k->stride;
    row_base b;
    int x;
    row_base_at(k, row, &b, gouraud);
    k->fragments += hi - lo + 1;
    for (x = lo; x <= hi; x += 4) {
        if (x + 3 >= k->width) { /* a step would pass the row's end */
            row_pixels(k->t, zb, NULL, crow, SL_RGB888, (float)row + 0.5f, x, hi);
            return;
        }
        shade4(k, &b, zb + x, crow + 3 * (size_t)x,
               _mm_cmplt_ps(_mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f), _mm_set1_ps((float)(hi - x + 1))),
               centres(x), gouraud);
    }
}

/* One edge's functions at the four centres of the box's first row, minus
 * the bias (>= 0: inside), as two vectors of 64-bit lanes (columns 0-1,
 * 2-3), and their step from row to row. */
static inline void edge_lanes(const int64_t *X, const int64_t *Y, const int64_t *box, int i,
                              __m128i *lo, __m128i *hi, __m128i *ey)
{
    int j = i == 2 ? 0 : i + 1;
    int64_t A = Y[i] - Y[j], dx = X[j] - X[i], ex = SUBPIXEL * A;
    int64_t bias = (A > 0 || (A == 0 && dx > 0)) ? 0 : 1;
    int64_t F = dx * (box[2] * SUBPIXEL - Y[i]) + A * (box[0] * SUBPIXEL - X[i]) - bias;
    *lo = _mm_set_epi64x(F + ex, F);
    *hi = _mm_set_epi64x(F + 3 * ex, F + 2 * ex);
    *ey = _mm_set1_epi64x(SUBPIXEL * dx);
}

/* The lanes whose four-bit count a narrow row adds to the fragments. */
static const unsigned char bits4[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

/* A triangle at most four columns wide (two: eight) whose box ends at least
 * four (eight) columns before the row's end: every row is one four-column
 * step at the box's first column (two: and one four columns on).  A lane is
 * covered when no edge function is negative there. */
/* The lanes of a four-column group that no edge excludes (the sign bits of
 * the OR of the three edges' lanes), among the box's columns `cols`. */
static inline __m128 covered(__m128i a0, __m128i a1, __m128i a2, __m128i c0, __m128i c1,
                             __m128i c2, __m128 cols)
{
    __m128i a = _mm_or_si128(_mm_or_si128(a0, a1), a2), c = _mm_or_si128(_mm_or_si128(c0, c1), c2);
    __m128 out = _mm_shuffle_ps(_mm_castsi128_ps(a), _mm_castsi128_ps(c), 0xdd);
    return _mm_andnot_ps(_mm_castsi128_ps(_mm_srai_epi32(_mm_castps_si128(out), 31)), cols);
}

SL_SPAN_LOOP void rows_narrow(rows *k, const int64_t *X, const int64_t *Y, const int64_t *box,
                              int gouraud, int two)
{
    __m128i lo0, hi0, ey0, lo1, hi1, ey1, lo2, hi2, ey2, f0 = _mm_setzero_si128(), f1 = f0, f2 = f0;
    int x0 = (int)box[0], row;
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    __m128 xc = centres(x0), xc4 = centres(x0 + 4), n = _mm_set1_ps((float)(box[1] - box[0] + 1));
    __m128 cols = _mm_cmplt_ps(lanes, n), cols4 = _mm_cmplt_ps(_mm_add_ps(lanes, _mm_set1_ps(4.0f)), n);
    edge_lanes(X, Y, box, 0, &lo0, &hi0, &ey0);
    edge_lanes(X, Y, box, 1, &lo1, &hi1, &ey1);
    edge_lanes(X, Y, box, 2, &lo2, &hi2, &ey2);
    if (two) { /* the second group's lanes are the first's four columns on */
        f0 = _mm_slli_epi64(_mm_sub_epi64(hi0, lo0), 1);
        f1 = _mm_slli_epi64(_mm_sub_epi64(hi1, lo1), 1);
        f2 = _mm_slli_epi64(_mm_sub_epi64(hi2, lo2), 1);
    }
    for (row = (int)box[2]; row <= (int)box[3]; row++) {
        __m128 in = covered(lo0, lo1, lo2, hi0, hi1, hi2, cols), in4 = _mm_setzero_ps();
        int m = _mm_movemask_ps(in), m4 = 0;
        if (two) {
            in4 = covered(_mm_add_epi64(lo0, f0), _mm_add_epi64(lo1, f1), _mm_add_epi64(lo2, f2),
                          _mm_add_epi64(hi0, f0), _mm_add_epi64(hi1, f1), _mm_add_epi64(hi2, f2), cols4);
            m4 = _mm_movemask_ps(in4);
        }
        if (m | m4) {
            size_t br = (size_t)(k->gl_top - row);
            float *zb = k->depth + br * (size_t)k->width + x0;
            uint8_t *cr = k->color + br * k->stride + 3 * (size_t)x0;
            row_base b;
            row_base_at(k, row, &b, gouraud);
            k->fragments += bits4[m] + bits4[m4];
            if (m)
                shade4(k, &b, zb, cr, in, xc, gouraud);
            if (m4)
                shade4(k, &b, zb + 4, cr + 12, in4, xc4, gouraud);
        }
        lo0 = _mm_add_epi64(lo0, ey0);
        hi0 = _mm_add_epi64(hi0, ey0);
        lo1 = _mm_add_epi64(lo1, ey1);
        hi1 = _mm_add_epi64(hi1, ey1);
        lo2 = _mm_add_epi64(lo2, ey2);
        hi2 = _mm_add_epi64(hi2, ey2);
    }
}

/* A wider triangle: each row's first and last column from the edges' DDA,
 * as raster.c's walk finds them. */
SL_SPAN_LOOP void rows_walk(rows *k, const int64_t *X, const int64_t *Y, const int64_t *box,
                            int gouraud)
{
    edge e[3];
    int64_t row, lo, hi, wmax = k->width - 1;
    edges_setup(e, X, Y, box);
    for (row = box[2]; row <= box[3]; row++) {
        edges_row(e, row, wmax, &lo, &hi);
        if (lo <= hi)
            shade_row(k, (int)row, (int)lo, (int)hi, gouraud);
    }
}

#if SL_AVX2
#define AVX2_FN SL_AVX2_FN

/* The planes of one row of shade_row8, in all eight lanes. */
typedef struct row8 {
    __m256 bz, bw, bR, bG, bB, dz, dw, dr, dg, db;
    __m256 a0, dy;                /* gouraud: planes [depth, 1/w, r/w, g/w, b/w]: a0 and dy */
    __m256i px;                   /* flat: the pixel in sl_rgb12_8's layout */
} row8;

/* One eight-column step at column x (centres xc) of the row whose depth
 * and colour rows are zb and crow, the lanes of `live` only: the same
 * operations as shade4 in each lane (the colour packed by sl_rgb12_8,
 * which gives sse_unorm8's bytes). */
AVX2_FN void step8(const row8 *q, float *zb, uint8_t *crow, int x, int width, __m256 xc,
                   __m256 live, int gouraud)
{
    __m256 z = sl_clamp01_8(_mm256_add_ps(q->bz, _mm256_mul_ps(q->dz, xc)));
    __m256 old = _mm256_loadu_ps(zb + x), pass = _mm256_and_ps(_mm256_cmp_ps(z, old, _CMP_LT_OQ), live);
    __m256i px = q->px;
    int m = _mm256_movemask_ps(pass);
    if (!m)
        return;
    _mm256_storeu_ps(zb + x, _mm256_blendv_ps(old, z, pass));
    if (gouraud) {
        __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_add_ps(q->bw, _mm256_mul_ps(q->dw, xc)));
        px = sl_rgb12_8(_mm256_mul_ps(_mm256_add_ps(q->bR, _mm256_mul_ps(q->dr, xc)), inv),
                        _mm256_mul_ps(_mm256_add_ps(q->bG, _mm256_mul_ps(q->dg, xc)), inv),
                        _mm256_mul_ps(_mm256_add_ps(q->bB, _mm256_mul_ps(q->db, xc)), inv));
    }
    sl_store_step8(crow + 3 * (size_t)x, px, pass, m, x, width);
}

/* The triangle's parts of row8: the x steps and the flat pixel. */
AVX2_FN void row8_init(const rows *k, row8 *q, int gouraud)
{
    q->dz = _mm256_set1_ps(_mm_cvtss_f32(k->dz));
    q->bz = q->bw = q->bR = q->bG = q->bB = q->dw = q->dr = q->dg = q->db = _mm256_setzero_ps();
    q->px = _mm256_setzero_si256();
    q->a0 = q->dy = _mm256_setzero_ps();
    if (gouraud) {
        const sl_tri *t = k->t;
        q->a0 = _mm256_setr_ps(t->z.a0, t->w.a0, t->vary[0].a0, t->vary[1].a0, t->vary[2].a0, 0, 0, 0);
        q->dy = _mm256_setr_ps(t->z.dy, t->w.dy, t->vary[0].dy, t->vary[1].dy, t->vary[2].dy, 0, 0, 0);
        q->dw = _mm256_set1_ps(_mm_cvtss_f32(k->dw)); q->dr = _mm256_set1_ps(_mm_cvtss_f32(k->dr));
        q->dg = _mm256_set1_ps(_mm_cvtss_f32(k->dg)); q->db = _mm256_set1_ps(_mm_cvtss_f32(k->db));
    } else {
        q->px = sl_rgb12_of_rgb8(_mm256_set1_epi32((int)k->px[0]));
    }
}

#define SL_AVX512_INLINE static inline __attribute__((SL_AVX512_TARGET, always_inline))

/* Gouraud's planes for span16_k, from row8_init's: a0 and dy of [depth,
 * 1/w, r/w, g/w, b/w], and the x steps in sixteen lanes.  Kept in a local
 * of the walk (the rows' byte stores could alias row8's fields, so the
 * steps would be loaded again every row). */
typedef struct planes16 { __m256 a0, dy; __m512 dz, dw, dr, dg, db; } planes16;

SL_AVX512_INLINE void planes16_init(planes16 *p, const row8 *q)
{
    p->a0 = q->a0;
    p->dy = q->dy;
    p->dz = _mm512_broadcastss_ps(_mm256_castps256_ps128(q->dz));
    p->dw = _mm512_broadcastss_ps(_mm256_castps256_ps128(q->dw));
    p->dr = _mm512_broadcastss_ps(_mm256_castps256_ps128(q->dr));
    p->dg = _mm512_broadcastss_ps(_mm256_castps256_ps128(q->dg));
    p->db = _mm512_broadcastss_ps(_mm256_castps256_ps128(q->db));
}

/* Gouraud's columns lo..hi of GL row `row` (its depth and colour rows zb
 * and crow) sixteen a step (AVX-512): step8's operations in each lane,
 * the row parts as shade_row8 has them, so the same bytes; the loads and
 * stores masked to the span's columns and the passing lanes (no byte
 * outside them read or written). */
SL_AVX512_INLINE void span16_k(const planes16 *p, int row, float *zb, uint8_t *crow, int lo, int hi)
{
    const __m512 lanes = _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m512i pack48 = _mm512_setr_epi32(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0, 0, 0, 0);
    /* the five planes' row parts a0 + dy*yc at once, then each spread */
    const __m512 v = _mm512_castps256_ps512(_mm256_add_ps(p->a0, _mm256_mul_ps(p->dy, _mm256_set1_ps((float)row + 0.5f))));
    const __m512 bz = _mm512_permutexvar_ps(_mm512_set1_epi32(0), v), bw = _mm512_permutexvar_ps(_mm512_set1_epi32(1), v);
    const __m512 bR = _mm512_permutexvar_ps(_mm512_set1_epi32(2), v), bG = _mm512_permutexvar_ps(_mm512_set1_epi32(3), v);
    const __m512 bB = _mm512_permutexvar_ps(_mm512_set1_epi32(4), v);
    const __m512 dz = p->dz, dw = p->dw, dr = p->dr, dg = p->dg, db = p->db;
    __m512 xc = _mm512_add_ps(_mm512_set1_ps((float)lo + 0.5f), lanes); /* exact: centres < 2^23 */
    int x;
    for (x = lo; x <= hi; x += 16, xc = _mm512_add_ps(xc, _mm512_set1_ps(16.0f))) {
        const __mmask16 live = hi - x >= 15 ? 0xffff : (__mmask16)((1u << (hi - x + 1)) - 1u);
        __m512 z = _mm512_min_ps(_mm512_max_ps(_mm512_add_ps(bz, _mm512_mul_ps(dz, xc)), _mm512_setzero_ps()),
                                 _mm512_set1_ps(1.0f)); /* sl_clamp01_8 */
        __mmask16 pass = _mm512_mask_cmp_ps_mask(live, z, _mm512_maskz_loadu_ps(live, zb + x), _CMP_LT_OQ);
        __m512 inv;
        __m512i px;
        if (!pass)
            continue;
        if (pass == 0xffff)
            _mm512_storeu_ps(zb + x, z);
        else
            _mm512_mask_storeu_ps(zb + x, pass, z);
        inv = _mm512_div_ps(_mm512_set1_ps(1.0f), _mm512_add_ps(bw, _mm512_mul_ps(dw, xc)));
        px = sl_rgb12_16(_mm512_mul_ps(_mm512_add_ps(bR, _mm512_mul_ps(dr, xc)), inv),
                         _mm512_mul_ps(_mm512_add_ps(bG, _mm512_mul_ps(dg, xc)), inv),
                         _mm512_mul_ps(_mm512_add_ps(bB, _mm512_mul_ps(db, xc)), inv));
        px = _mm512_permutexvar_epi32(pack48, px); /* 48 bytes, 16 pixels */
        if (pass == 0xffff) { /* all sixteen: plain stores */
            _mm256_storeu_si256((__m256i *)(void *)(crow + 3 * (size_t)x), _mm512_castsi512_si256(px));
            _mm_storeu_si128((__m128i *)(void *)(crow + 3 * (size_t)x + 32), _mm512_extracti32x4_epi32(px, 2));
        } else {
            _mm512_mask_storeu_epi8(crow + 3 * (size_t)x, sl_bytes3(pass), px);
        }
    }
}

/* shade_row eight columns a step (AVX2): the steps inside the span with
 * every lane live, then the last one masked; columns past the row's last
 * eight, the scalar loop's.  q: row8_init's, its row parts set here. */
AVX2_FN void shade_row8(rows *k, row8 *q, int row, int lo, int hi, int gouraud)
{
    size_t br = (size_t)(k->gl_top - row);
    float *zb = k->depth + br * (size_t)k->width;
    uint8_t *crow = k->color + br * k->stride;
    const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), eight = _mm256_set1_ps(8.0f);
    const __m256 all = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    __m256 xc;
    int x = lo;
    if (gouraud) { /* the five planes' row parts a0 + dy*yc at once (row_base_at's), then each spread */
        __m256 v = _mm256_add_ps(q->a0, _mm256_mul_ps(q->dy, _mm256_set1_ps((float)row + 0.5f)));
        q->bz = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(0));
        q->bw = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(1));
        q->bR = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(2));
        q->bG = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(3));
        q->bB = _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(4));
    } else {
        q->bz = _mm256_set1_ps(k->t->z.a0 + k->t->z.dy * ((float)row + 0.5f));
    }
    k->fragments += hi - lo + 1;
    xc = _mm256_add_ps(_mm256_set1_ps((float)lo + 0.5f), lanes); /* exact: centres < 2^23 */
    for (; x + 7 <= hi; x += 8, xc = _mm256_add_ps(xc, eight)) /* hi < width: inside the row */
        step8(q, zb, crow, x, k->width, xc, all, gouraud);
    if (x > hi)
        return;
    if (x + 7 >= k->width) /* a step would pass the row's end */
        row_pixels(k->t, zb, NULL, crow, SL_RGB888, (float)row + 0.5f, x, hi);
    else
        step8(q, zb, crow, x, k->width, xc,
              _mm256_cmp_ps(lanes, _mm256_set1_ps((float)(hi - x + 1)), _CMP_LT_OQ), gouraud);
}

/* rows_walk8's rows when the edges are two left ones and a right one
 * (kind 0), a left and two right (1), or a left, a right and a horizontal
 * one h (2): each row's columns as edges_row finds them (the larger of
 * the left bounds, the smaller of the right; a horizontal edge's rows
 * outside it left out), from local copies of the edges, which the
 * compiler keeps in registers (the array's stay in memory). */
typedef struct kind_walk {
    edge l0, l1, r0, r1;
    int64_t hB, hstep, hbias, wmax;
    int kind;
} kind_walk;

AVX2_FN void kind_walk_init(kind_walk *w, const rows *k, const edge *e, const int *li, const int *ri, int h,
                            const int64_t *box, const int kind)
{
    w->l0 = e[li[0]];
    w->l1 = e[kind == 0 ? li[1] : li[0]];
    w->r0 = e[ri[0]];
    w->r1 = e[kind == 1 ? ri[1] : ri[0]];
    w->hB = w->hstep = w->hbias = 0;
    w->wmax = k->width - 1;
    w->kind = kind;
    if (kind == 2) { /* edge_B at the box's first row, then 256 dx a row */
        w->hB = edge_B(&e[h], box[2] * SUBPIXEL);
        w->hstep = (int64_t)SUBPIXEL * e[h].dx;
        w->hbias = e[h].bias;
    }
}

/* The next row's columns *lo..*hi; 0 when the row is outside the
 * horizontal edge (kind 2). */
AVX2_FN int kind_walk_next(kind_walk *w, int64_t *lo, int64_t *hi)
{
    int in = 1;
    *lo = -w->l0.f;
    *hi = w->r0.f;
    if (w->kind == 0 && -w->l1.f > *lo)
        *lo = -w->l1.f;
    if (w->kind == 1 && w->r1.f < *hi)
        *hi = w->r1.f;
    if (w->kind == 2) {
        in = w->hB >= w->hbias;
        w->hB += w->hstep;
    }
    *lo = *lo > 0 ? *lo : 0;
    *hi = *hi < w->wmax ? *hi : w->wmax;
    edge_step(&w->l0);
    edge_step(&w->r0);
    if (w->kind == 0)
        edge_step(&w->l1);
    if (w->kind == 1)
        edge_step(&w->r1);
    return in;
}

AVX2_FN void walk_kind(rows *k, row8 *q, const edge *e, const int *li, const int *ri, int h,
                       const int64_t *box, const int kind, const int gouraud)
{
    kind_walk w;
    int64_t row, lo, hi;
    kind_walk_init(&w, k, e, li, ri, h, box, kind);
    for (row = box[2]; row <= box[3]; row++)
        if (kind_walk_next(&w, &lo, &hi) && lo <= hi)
            shade_row8(k, q, (int)row, (int)lo, (int)hi, gouraud);
}

/* walk_kind for Gouraud with AVX-512: each row's span by span16_k, inline. */
__attribute__((SL_AVX512_TARGET, noinline)) static void walk_kind16(rows *k, const row8 *q, const edge *e, const int *li,
                                                                 const int *ri, int h, const int64_t *box, const int kind)
{
    size_t br = (size_t)(k->gl_top - box[2]); /* the band row of `row` (after the last: wraps, unused) */
    long fragments = 0;
    planes16 p;
    kind_walk w;
    int64_t row, lo, hi;
    kind_walk_init(&w, k, e, li, ri, h, box, kind);
    planes16_init(&p, q);
    for (row = box[2]; row <= box[3]; row++, br--)
        if (kind_walk_next(&w, &lo, &hi) && lo <= hi) {
            fragments += hi - lo + 1;
            span16_k(&p, (int)row, k->depth + br * (size_t)k->width, k->color + br * k->stride, (int)lo, (int)hi);
        }
    k->fragments += fragments;
}

/* 1 when the edges es[0..3] fit walk_kind4's 32-bit lanes over nrows
 * rows: D at most 2^30 (so rem + sr < 2^31), the quotient within 2^29,
 * and f within 2^31 - 1 all the way (each row moves it by sq + 1 at most). */
static inline int edges32_fit(const edge *const es[4], int64_t nrows)
{
    const int64_t lim = ((int64_t)1 << 31) - 1;
    int i;
    for (i = 0; i < 4; i++) {
        const edge *e = es[i];
        int64_t f = e->f < 0 ? -e->f : e->f, sq = e->sq < 0 ? -e->sq : e->sq;
        if (e->D > ((int64_t)1 << 30) || sq > ((int64_t)1 << 29) || f + nrows * (sq + 1) >= lim)
            return 0;
    }
    return 1;
}

/* walk_kind4's edges in four 32-bit lanes (the left bounds, then the
 * right ones), and each row's columns x0..x1 found while the row before it
 * is shaded: lane 0 the larger of the left bounds -f, lane 2 the smaller
 * of the right ones f, within [0, width - 1]; then the DDA's step. */
typedef struct walk4 { __m128i D, sr, sq, floor, ceil, f, rem; int x0, x1; } walk4;

AVX2_FN void walk4_init(walk4 *w, const rows *k, const edge *const es[4])
{
    w->D = _mm_setr_epi32((int)es[0]->D, (int)es[1]->D, (int)es[2]->D, (int)es[3]->D);
    w->sr = _mm_setr_epi32((int)es[0]->sr, (int)es[1]->sr, (int)es[2]->sr, (int)es[3]->sr);
    w->sq = _mm_setr_epi32((int)es[0]->sq, (int)es[1]->sq, (int)es[2]->sq, (int)es[3]->sq);
    w->floor = _mm_setr_epi32(0, 0, INT32_MIN, INT32_MIN);
    w->ceil = _mm_setr_epi32(INT32_MAX, INT32_MAX, k->width - 1, k->width - 1);
    w->f = _mm_setr_epi32((int)es[0]->f, (int)es[1]->f, (int)es[2]->f, (int)es[3]->f);
    w->rem = _mm_setr_epi32((int)es[0]->rem, (int)es[1]->rem, (int)es[2]->rem, (int)es[3]->rem);
}

AVX2_FN void walk4_next(walk4 *w)
{
    __m128i nf = _mm_sub_epi32(_mm_setzero_si128(), w->f), c;
    __m128i lo = _mm_max_epi32(nf, _mm_shuffle_epi32(nf, _MM_SHUFFLE(2, 3, 0, 1)));
    __m128i hi = _mm_min_epi32(w->f, _mm_shuffle_epi32(w->f, _MM_SHUFFLE(2, 3, 0, 1)));
    __m128i v = _mm_min_epi32(_mm_max_epi32(_mm_blend_epi16(lo, hi, 0xf0), w->floor), w->ceil);
    w->x0 = _mm_cvtsi128_si32(v);
    w->x1 = _mm_extract_epi32(v, 2);
    w->rem = _mm_add_epi32(w->rem, w->sr);
    c = _mm_cmpgt_epi32(w->rem, _mm_sub_epi32(w->D, _mm_set1_epi32(1))); /* the carry: rem >= D */
    w->rem = _mm_sub_epi32(w->rem, _mm_and_si128(c, w->D));
    w->f = _mm_sub_epi32(_mm_add_epi32(w->f, w->sq), c);
}

/* walk_kind's kinds 0 and 1 with the edges' DDA in four 32-bit lanes (the
 * left bounds, then the right ones; the kind's single edge in both of its
 * lanes): the same integers as edge_step and the same larger and smaller
 * of them, so the same columns, for a tenth of the instructions a row. */
AVX2_FN void walk_kind4(rows *k, row8 *q, const edge *const es[4], const int64_t *box, const int gouraud)
{
    walk4 w;
    int64_t row;
    walk4_init(&w, k, es);
    walk4_next(&w);
    for (row = box[2]; row <= box[3]; row++) {
        int c0 = w.x0, c1 = w.x1;
        walk4_next(&w);
        if (c0 <= c1)
            shade_row8(k, q, (int)row, c0, c1, gouraud);
    }
}

/* walk_kind4 for Gouraud with AVX-512: each row's span by span16_k, inline. */
__attribute__((SL_AVX512_TARGET, noinline)) static void walk16(rows *k, const row8 *q, const edge *const es[4],
                                                            const int64_t *box)
{
    size_t br = (size_t)(k->gl_top - box[2]); /* the band row of `row` (after the last: wraps, unused) */
    long fragments = 0;
    planes16 p;
    walk4 w;
    int64_t row;
    walk4_init(&w, k, es);
    planes16_init(&p, q);
    walk4_next(&w);
    for (row = box[2]; row <= box[3]; row++, br--) {
        int c0 = w.x0, c1 = w.x1;
        walk4_next(&w);
        if (c0 <= c1) {
            fragments += c1 - c0 + 1;
            span16_k(&p, (int)row, k->depth + br * (size_t)k->width, k->color + br * k->stride, c0, c1);
        }
    }
    k->fragments += fragments;
}

/* rows_walk with eight-column steps. */
__attribute__((target("avx2,popcnt"))) static void rows_walk8(rows *k, const int64_t *X, const int64_t *Y,
                                                       const int64_t *box, int gouraud)
{
    edge e[3];
    int64_t row, lo, hi, wmax = k->width - 1;
    int li[3], ri[3], hz[3], nl = 0, nr = 0, nh = 0, i;
    row8 q;
    if (gouraud)
        row8_init(k, &q, 1);
    else
        row8_init(k, &q, 0);
    edges_setup(e, X, Y, box);
    for (i = 0; i < 3; i++) {
        if (e[i].A > 0)
            li[nl++] = i;
        else if (e[i].A < 0)
            ri[nr++] = i;
        else
            hz[nh++] = i;
    }
    if (nl + nr == 3) { /* kinds 0 and 1: four lanes when they fit */
        const edge *es[4];
        es[0] = &e[li[0]];
        es[1] = &e[nl == 2 ? li[1] : li[0]];
        es[2] = &e[ri[0]];
        es[3] = &e[nr == 2 ? ri[1] : ri[0]];
        if (edges32_fit(es, box[3] - box[2] + 1)) {
            if (gouraud && k->avx512)
                walk16(k, &q, es, box);
            else if (gouraud)
                walk_kind4(k, &q, es, box, 1);
            else
                walk_kind4(k, &q, es, box, 0);
            return;
        }
    }
    if (gouraud && k->avx512) { /* walk_kind's kinds, sixteen columns a step */
        const int kind = nl == 2 && nr == 1 ? 0 : nl == 1 && nr == 2 ? 1 : nl == 1 && nr == 1 && nh == 1 ? 2 : -1;
        if (kind >= 0) {
            walk_kind16(k, &q, e, li, ri, kind == 2 ? hz[0] : 0, box, kind);
            return;
        }
    }
    if (nl == 2 && nr == 1) {
        if (gouraud)
            walk_kind(k, &q, e, li, ri, 0, box, 0, 1);
        else
            walk_kind(k, &q, e, li, ri, 0, box, 0, 0);
        return;
    }
    if (nl == 1 && nr == 2) {
        if (gouraud)
            walk_kind(k, &q, e, li, ri, 0, box, 1, 1);
        else
            walk_kind(k, &q, e, li, ri, 0, box, 1, 0);
        return;
    }
    if (nl == 1 && nr == 1 && nh == 1) {
        if (gouraud)
            walk_kind(k, &q, e, li, ri, hz[0], box, 2, 1);
        else
            walk_kind(k, &q, e, li, ri, hz[0], box, 2, 0);
        return;
    }
    for (row = box[2]; row <= box[3]; row++) {
        edges_row(e, row, wmax, &lo, &hi);
        if (lo <= hi) {
            if (gouraud)
                shade_row8(k, &q, (int)row, (int)lo, (int)hi, 1);
            else
                shade_row8(k, &q, (int)row, (int)lo, (int)hi, 0);
        }
    }
}
#endif

/* One method's raster: narrow triangles from their edge lanes, the
 * others by the walk. */
SL_SPAN_LOOP void rows_draw(rows *k, const int64_t *X, const int64_t *Y, const int64_t *box,
                            int gouraud)
{
    if (box[1] - box[0] < 4 && box[0] + 3 < k->width)
        rows_narrow(k, X, Y, box, gouraud, 0);
    else if (box[1] - box[0] < 8 && box[0] + 7 < k->width)
        rows_narrow(k, X, Y, box, gouraud, 1);
#if SL_AVX2
    else if (k->avx2)
        rows_walk8(k, X, Y, box, gouraud);
#endif
    else
        rows_walk(k, X, Y, box, gouraud);
}

int sl_raster_rows_sse2(sl_renderer *r, const sl_tri *t, const int64_t *X, const int64_t *Y,
                        const int64_t *box)
{
    rows k;
    if (!(t->simd && t->rgb888_zf32 && !t->sep_spec))
        return 0;
    rows_init(&k, r, t);
    if (t->mode == SL_SHADE_GOURAUD)
        rows_draw(&k, X, Y, box, 1);
    else
        rows_draw(&k, X, Y, box, 0);
    r->stats.fragments_tested += k.fragments;
    return 1;
}

#else

int sl_raster_rows_sse2(sl_renderer *r, const sl_tri *t, const int64_t *X, const int64_t *Y,
                        const int64_t *box)
{
    (void)r; (void)t; (void)X; (void)Y; (void)box;
    return 0;
}

#endif
