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
 * the walk's edge DDA (edge.h).
 */
#include <stddef.h>
#include <string.h>
#include "draw.h"
#include "edge.h"
#include "simd.h"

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

/* ---- tiny triangles: 32-bit edge lanes ---------------------------------- */

/* The four 3-byte pixels of rgb's lanes (r | g << 8 | b << 16) packed into
 * 12 bytes (lo: 8, hi: 4), and stored at p where mask m is set. */
static const uint64_t keep_lo[16] = {
    0, 0xffffffull, 0xffffff000000ull, 0xffffffffffffull, 0xffff000000000000ull,
    0xffff000000ffffffull, 0xffffffffff000000ull, 0xffffffffffffffffull,
    0, 0xffffffull, 0xffffff000000ull, 0xffffffffffffull, 0xffff000000000000ull,
    0xffff000000ffffffull, 0xffffffffff000000ull, 0xffffffffffffffffull};
static const uint32_t keep_hi[16] = {0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 0xffffff00u, 0xffffff00u,
                                     0xffffff00u, 0xffffff00u, 0xffffffffu, 0xffffffffu,
                                     0xffffffffu, 0xffffffffu};
static inline void store12(uint8_t *p, __m128i rgb, int m)
{
    uint64_t a = (uint64_t)_mm_cvtsi128_si64(rgb), b = (uint64_t)_mm_cvtsi128_si64(_mm_srli_si128(rgb, 8));
    uint64_t lo = (a & 0xffffffu) | (a >> 32) << 24 | b << 48;
    uint32_t hi = (uint32_t)((b >> 16) & 0xffu) | (uint32_t)(b >> 32) << 8;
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

/* Whether a triangle's edge functions over its box fit 32-bit lanes: its
 * extent under 64 pixels each way (then |E| < 2^30 in the box, and a lane
 * started at -2^30 stays negative for the box's rows). */
static inline int tiny_fits(const int64_t *X, const int64_t *Y)
{
    int64_t xl = X[0] < X[1] ? X[0] : X[1], xh = X[0] < X[1] ? X[1] : X[0];
    int64_t yl = Y[0] < Y[1] ? Y[0] : Y[1], yh = Y[0] < Y[1] ? Y[1] : Y[0];
    xl = X[2] < xl ? X[2] : xl; xh = X[2] > xh ? X[2] : xh;
    yl = Y[2] < yl ? Y[2] : yl; yh = Y[2] > yh ? Y[2] : yh;
    return xh - xl < 64 * SUBPIXEL && yh - yl < 64 * SUBPIXEL;
}

/* Edge i at the box's first row: columns 0..3 (+4 for the second group)
 * in 32-bit lanes, minus the bias (>= 0: inside), columns past the box
 * dead (-2^30); and its step a row. */
static inline void edge_lanes32(const int64_t *X, const int64_t *Y, const int64_t *box, int i,
                                int ncols, __m128i *e, __m128i *e4, __m128i *ey)
{
    int j = i == 2 ? 0 : i + 1;
    int32_t A = (int32_t)(Y[i] - Y[j]), dx = (int32_t)(X[j] - X[i]), ex = SUBPIXEL * A;
    int32_t bias = (A > 0 || (A == 0 && dx > 0)) ? 0 : 1;
    int32_t F = dx * (int32_t)(box[2] * SUBPIXEL - Y[i]) + A * (int32_t)(box[0] * SUBPIXEL - X[i]) - bias;
    const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3), dead = _mm_set1_epi32(-(1 << 30));
    __m128i f = _mm_add_epi32(_mm_set1_epi32(F), _mm_setr_epi32(0, ex, 2 * ex, 3 * ex));
    __m128i live = _mm_cmplt_epi32(lanes, _mm_set1_epi32(ncols));
    __m128i live4 = _mm_cmplt_epi32(_mm_add_epi32(lanes, _mm_set1_epi32(4)), _mm_set1_epi32(ncols));
    __m128i f4 = _mm_add_epi32(f, _mm_set1_epi32(4 * ex));
    *e = _mm_or_si128(_mm_and_si128(live, f), _mm_andnot_si128(live, dead));
    *e4 = _mm_or_si128(_mm_and_si128(live4, f4), _mm_andnot_si128(live4, dead));
    *ey = _mm_set1_epi32(SUBPIXEL * dx);
}

/* The planes' column parts at the centres xc of a four-column group. */
typedef struct cols4 { __m128 z, w, r, g, b; } cols4;

static inline void cols_at(const rows *k, __m128 xc, cols4 *c, int gouraud)
{
    c->z = _mm_mul_ps(k->dz, xc);
    if (gouraud) {
        c->w = _mm_mul_ps(k->dw, xc);
        c->r = _mm_mul_ps(k->dr, xc);
        c->g = _mm_mul_ps(k->dg, xc);
        c->b = _mm_mul_ps(k->db, xc);
    }
}

/* shade4 with the column parts ready and the lanes of live (a 32-bit
 * mask) only: depth test, then colour, stored as 12 bytes. */
SL_SPAN_LOOP void shade4c(const rows *k, const row_base *b, const cols4 *c, float *zb, uint8_t *p,
                          __m128 live, int gouraud)
{
    __m128 z = sse_clamp01(_mm_add_ps(b->z, c->z));
    __m128 old = _mm_loadu_ps(zb), pass = _mm_and_ps(_mm_cmplt_ps(z, old), live);
    int m = _mm_movemask_ps(pass);
    if (!m)
        return;
    _mm_storeu_ps(zb, sse_select(pass, z, old));
    if (gouraud) {
        __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_add_ps(b->w, c->w));
        __m128i r8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(b->r, c->r), inv));
        __m128i g8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(b->g, c->g), inv));
        __m128i b8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(b->b, c->b), inv));
        store12(p, _mm_or_si128(r8, _mm_or_si128(_mm_slli_epi32(g8, 8), _mm_slli_epi32(b8, 16))), m);
    } else {
        store12(p, _mm_loadu_si128((const __m128i *)(const void *)k->px), m);
    }
}

/* A triangle at most four (two: eight) columns wide that tiny_fits, whose
 * box ends four (eight) columns before the row's end: each row one
 * four-column group at the box's first column (two: and the next). */
SL_SPAN_LOOP void rows_tiny(rows *k, const int64_t *X, const int64_t *Y, const int64_t *box,
                            int gouraud, int two)
{
    __m128i e0, e1, e2, f0, f1, f2, y0, y1, y2;
    int x0 = (int)box[0], ncols = (int)(box[1] - box[0] + 1), row;
    cols4 c, c4;
    edge_lanes32(X, Y, box, 0, ncols, &e0, &f0, &y0);
    edge_lanes32(X, Y, box, 1, ncols, &e1, &f1, &y1);
    edge_lanes32(X, Y, box, 2, ncols, &e2, &f2, &y2);
    cols_at(k, centres(x0), &c, gouraud);
    if (two)
        cols_at(k, centres(x0 + 4), &c4, gouraud);
    for (row = (int)box[2]; row <= (int)box[3]; row++) {
        __m128i in = _mm_cmpgt_epi32(_mm_or_si128(_mm_or_si128(e0, e1), e2), _mm_set1_epi32(-1));
        __m128i in4 = _mm_setzero_si128();
        int m = _mm_movemask_ps(_mm_castsi128_ps(in)), m4 = 0;
        if (two) {
            in4 = _mm_cmpgt_epi32(_mm_or_si128(_mm_or_si128(f0, f1), f2), _mm_set1_epi32(-1));
            m4 = _mm_movemask_ps(_mm_castsi128_ps(in4));
        }
        if (m | m4) {
            size_t br = (size_t)(k->gl_top - row);
            float *zb = k->depth + br * (size_t)k->width + x0;
            uint8_t *cr = k->color + br * k->stride + 3 * (size_t)x0;
            row_base b;
            row_base_at(k, row, &b, gouraud);
            k->fragments += bits4[m] + bits4[m4];
            if (m)
                shade4c(k, &b, &c, zb, cr, _mm_castsi128_ps(in), gouraud);
            if (m4)
                shade4c(k, &b, &c4, zb + 4, cr + 12, _mm_castsi128_ps(in4), gouraud);
        }
        e0 = _mm_add_epi32(e0, y0);
        e1 = _mm_add_epi32(e1, y1);
        e2 = _mm_add_epi32(e2, y2);
        if (two) {
            f0 = _mm_add_epi32(f0, y0);
            f1 = _mm_add_epi32(f1, y1);
            f2 = _mm_add_epi32(f2, y2);
        }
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

/* One method's raster: narrow triangles from their edge lanes, the
 * others by the walk. */
SL_SPAN_LOOP void rows_draw(rows *k, const int64_t *X, const int64_t *Y, const int64_t *box,
                            int gouraud)
{
    if (box[1] - box[0] < 8 && box[0] + 7 < k->width && tiny_fits(X, Y)) {
        if (box[1] - box[0] < 4)
            rows_tiny(k, X, Y, box, gouraud, 0);
        else
            rows_tiny(k, X, Y, box, gouraud, 1);
    } else if (box[1] - box[0] < 4 && box[0] + 3 < k->width)
        rows_narrow(k, X, Y, box, gouraud, 0);
    else if (box[1] - box[0] < 8 && box[0] + 7 < k->width)
        rows_narrow(k, X, Y, box, gouraud, 1);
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

/* ---- SSE2: flat and Gouraud triangles set up four at a time ------------------------------- */

int sl_batch_usable(const sl_renderer *r)
{
    return r->simd && !r->count_only && r->fb->depth && r->fb->format == SL_RGB888 &&
           !r->opts.separate_specular &&
           (r->opts.shading == SL_SHADE_FLAT || r->opts.shading == SL_SHADE_GOURAUD);
}

/* What the set-up reads of the batch's corners, by corner and triangle
 * (spare lanes: copies of the first triangle). */
typedef struct batch_soa {
    float x[3][SL_BATCH], y[3][SL_BATCH], z[3][SL_BATCH], w[3][SL_BATCH], c[3][3][SL_BATCH];
    int64_t X[SL_BATCH][3], Y[SL_BATCH][3];
} batch_soa;

static void batch_gather(const sl_renderer *r, const sl_batch *b, batch_soa *q)
{
    int k, c, affine = r->opts.interp == SL_INTERP_AFFINE;
    for (k = 0; k < SL_BATCH; k++) {
        int i = k < b->n ? k : 0;
        for (c = 0; c < 3; c++) {
            const sl_xvertex *v = b->v[i][c];
            const sl_vec3 *col = &v->color[b->side[i]];
            q->x[c][k] = v->win.wx;
            q->y[c][k] = v->win.wy;
            q->z[c][k] = v->win.wz;
            q->w[c][k] = affine ? 1.0f : v->win.iw;
            q->c[c][0][k] = col->x;
            q->c[c][1][k] = col->y;
            q->c[c][2][k] = col->z;
            q->X[k][c] = v->win.X;
            q->Y[k][c] = v->win.Y;
        }
    }
}

/* sl_tri_shape in four lanes. */
typedef struct shape4 { __m128 x0, y0, dx1, dy1, dx2, dy2, inv; } shape4;

/* sl_plane_setup of four triangles: a0, dx, dy of each lane into o[0..2]. */
static inline void plane4(const shape4 *g, __m128 a0, __m128 a1, __m128 a2, float o[3][4])
{
    __m128 da1 = _mm_sub_ps(a1, a0), da2 = _mm_sub_ps(a2, a0);
    __m128 dx = _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(da1, g->dy2), _mm_mul_ps(da2, g->dy1)), g->inv);
    __m128 dy = _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(da2, g->dx1), _mm_mul_ps(da1, g->dx2)), g->inv);
    _mm_storeu_ps(o[0], _mm_sub_ps(_mm_sub_ps(a0, _mm_mul_ps(dx, g->x0)), _mm_mul_ps(dy, g->y0)));
    _mm_storeu_ps(o[1], dx);
    _mm_storeu_ps(o[2], dy);
}

/* The planes of triangles g .. g+3 (what sl_raster_cached sets up one at a
 * time, the same operations lane by lane): depth, 1/w, r/w, g/w, b/w. */
static void setup4(const batch_soa *b, int g, int gouraud, float pl[5][3][4])
{
    __m128 q[3], area, ok;
    shape4 s;
    int c, k;
    s.x0 = _mm_loadu_ps(&b->x[0][g]);
    s.y0 = _mm_loadu_ps(&b->y[0][g]);
    s.dx1 = _mm_sub_ps(_mm_loadu_ps(&b->x[1][g]), s.x0);
    s.dy1 = _mm_sub_ps(_mm_loadu_ps(&b->y[1][g]), s.y0);
    s.dx2 = _mm_sub_ps(_mm_loadu_ps(&b->x[2][g]), s.x0);
    s.dy2 = _mm_sub_ps(_mm_loadu_ps(&b->y[2][g]), s.y0);
    area = _mm_sub_ps(_mm_mul_ps(s.dx1, s.dy2), _mm_mul_ps(s.dx2, s.dy1));
    ok = _mm_and_ps(_mm_or_ps(_mm_cmpgt_ps(area, _mm_set1_ps(1e-30f)),
                              _mm_cmplt_ps(area, _mm_set1_ps(-1e-30f))),
                    _mm_cmpeq_ps(_mm_sub_ps(area, area), _mm_setzero_ps()));
    s.inv = _mm_and_ps(ok, _mm_div_ps(_mm_set1_ps(1.0f), area));
    plane4(&s, _mm_loadu_ps(&b->z[0][g]), _mm_loadu_ps(&b->z[1][g]), _mm_loadu_ps(&b->z[2][g]), pl[0]);
    if (!gouraud)
        return;
    for (c = 0; c < 3; c++)
        q[c] = _mm_loadu_ps(&b->w[c][g]);
    plane4(&s, q[0], q[1], q[2], pl[1]);
    for (k = 0; k < 3; k++) /* colour/w */
        plane4(&s, _mm_mul_ps(_mm_loadu_ps(&b->c[0][k][g]), q[0]),
               _mm_mul_ps(_mm_loadu_ps(&b->c[1][k][g]), q[1]),
               _mm_mul_ps(_mm_loadu_ps(&b->c[2][k][g]), q[2]), pl[2 + k]);
}

static void plane_of(sl_plane *p, float pl[3][4], int l)
{
    p->a0 = pl[0][l];
    p->dx = pl[1][l];
    p->dy = pl[2][l];
}

void sl_batch_flush(sl_renderer *r, sl_batch *b)
{
    float pl[5][3][4];
    int g, l, gouraud = r->opts.shading == SL_SHADE_GOURAUD;
    sl_tri t;
    rows rk;
    batch_soa q;
    if (!b->n)
        return;
    batch_gather(r, b, &q);
    t.mode = r->opts.shading;
    t.nvary = gouraud ? 3 : 0;
    t.sep_spec = 0;
    t.rgb888_zf32 = 1;
    t.simd = 1;
    t.flat_bytes = gouraud ? 0 : 3;
    for (g = 0; g < b->n; g += 4) {
        setup4(&q, g, gouraud, pl);
        for (l = 0; l < 4 && g + l < b->n; l++) {
            int i = g + l;
            plane_of(&t.z, pl[0], l);
            if (gouraud) {
                plane_of(&t.w, pl[1], l);
                plane_of(&t.vary[0], pl[2], l);
                plane_of(&t.vary[1], pl[3], l);
                plane_of(&t.vary[2], pl[4], l);
            } else {
                sl_row_store(t.flat_px, SL_RGB888, 0, b->flat[i]);
            }
            r->stats.triangles_drawn++;
            rows_init(&rk, r, &t);
            rows_draw(&rk, q.X[i], q.Y[i], b->box[i], gouraud);
            r->stats.fragments_tested += rk.fragments;
        }
    }
    b->n = 0;
}

#else

int sl_raster_rows_sse2(sl_renderer *r, const sl_tri *t, const int64_t *X, const int64_t *Y,
                        const int64_t *box)
{
    (void)r; (void)t; (void)X; (void)Y; (void)box;
    return 0;
}

#endif
