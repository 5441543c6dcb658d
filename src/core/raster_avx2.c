/* raster_avx2.c — a batch's triangles eight at a time (AVX2, chosen at
 * run time: sl_renderer.simd = SL_SIMD_AVX2).
 *
 * Set-up: the corners of eight triangles loaded from the vertex cache
 * (window position, colour or eye-space P and N; each record's fields read
 * whole and transposed into lanes, cheaper than gathers), then the planes
 * of depth, 1/w and the varyings over w (shade.h's sl_plane_setup: the same
 * operations in each lane, so the same floats), and for the tiny
 * triangles (under 64 px each way) the edge functions at the box's first
 * centre, E = dx (Y0 - Yi) + A (X0 - Xi) - bias, exact in 32 bits.
 * Drawing: a tiny triangle at most eight columns wide as 4x2 stamps (at
 * most four columns) or 8x1, eight centres a step, each lane doing what
 * the four-lane code does at its centre — the edge functions stepped in
 * integers; depth (a0 + dy*yc) + dx*xc clamped and tested "less" before
 * the colour; Gouraud's colour (c/w) / (1/w) — in IEEE single precision
 * with no fused multiply-add; any other by raster_rows.c's row loops.  The
 * bytes are those of the scalar loops.
 */
#include <stddef.h>
#include <string.h>
#include "batch.h"

#if SL_SIMD && SL_AVX2
/* A box of one piece (at most eight columns) and at most this many rows
 * is drawn "dense" (tiny8_k's dense): every step computes its depths and
 * colours and stores them, whether or not a centre is covered or passes,
 * instead of branching on it.  With a few steps a triangle the branches'
 * outcomes are too irregular to predict: the canonical Gouraud frame at
 * 128 stacks 0.860 -> 0.750 ms; taller boxes have rows empty at their ends
 * often enough that the work costs more than the branches (64 stacks:
 * 0.299 ms, 0.302 at this limit, 0.311 at 10 rows, 0.314 for every
 * one-piece box; 0.342 with narrow boxes and last pieces up to 12 rows). */
#define SL_DENSE_ROWS 6
/* The set-up reads a corner's record as columns (columns8, columns4x8):
 * win's 32 bytes, wx wy wz iw then X and Y (64-bit, little-endian: their
 * low halves are floats 4 and 6); color[side] and the float after it;
 * eye and n and the two floats after them. */
typedef char sl_win_as_columns[offsetof(sl_wvert, X) == 16 && offsetof(sl_wvert, Y) == 24 ? 1 : -1];
typedef char sl_colour_then_a_float[offsetof(sl_xvertex, color) + 2 * sizeof(sl_vec3) + 4 <= sizeof(sl_xvertex) ? 1 : -1];
typedef char sl_eye_then_n[offsetof(sl_xvertex, n) == offsetof(sl_xvertex, eye) + 12 &&
                           offsetof(sl_xvertex, eye) + 32 <= sizeof(sl_xvertex) ? 1 : -1];

/* sl_plane_setup in eight lanes, into o[0..2][8] (a0, dx, dy). */
SL_AVX2_FN void plane8(const __m256 s[7], __m256 a0, __m256 a1, __m256 a2, float o[3][8])
{
    /* s: x0, y0, dx1, dy1, dx2, dy2, inv_area */
    __m256 da1 = _mm256_sub_ps(a1, a0), da2 = _mm256_sub_ps(a2, a0);
    __m256 dx = _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(da1, s[5]), _mm256_mul_ps(da2, s[3])), s[6]);
    __m256 dy = _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(da2, s[2]), _mm256_mul_ps(da1, s[4])), s[6]);
    _mm256_storeu_ps(o[0], _mm256_sub_ps(_mm256_sub_ps(a0, _mm256_mul_ps(dx, s[0])), _mm256_mul_ps(dy, s[1])));
    _mm256_storeu_ps(o[1], dx);
    _mm256_storeu_ps(o[2], dy);
}

/* Four planes' parts (their a0, or dy, in eight lanes each) lane by lane:
 * lane l's four at o + sl_lane4(l). */
SL_AVX2_FN void lanes4(const float *p0, const float *p1, const float *p2, const float *p3, float *o)
{
    __m256 w = _mm256_loadu_ps(p0), r = _mm256_loadu_ps(p1);
    __m256 g = _mm256_loadu_ps(p2), b = _mm256_loadu_ps(p3);
    __m256 t0 = _mm256_unpacklo_ps(w, r), t1 = _mm256_unpackhi_ps(w, r); /* w0 r0 w1 r1 | w4 .., w2 r2 w3 r3 | .. */
    __m256 t2 = _mm256_unpacklo_ps(g, b), t3 = _mm256_unpackhi_ps(g, b);
    _mm256_storeu_ps(o, _mm256_shuffle_ps(t0, t2, 0x44));      /* w0 r0 g0 b0 | w4 r4 g4 b4 */
    _mm256_storeu_ps(o + 8, _mm256_shuffle_ps(t0, t2, 0xee));  /* lanes 1 and 5 */
    _mm256_storeu_ps(o + 16, _mm256_shuffle_ps(t1, t3, 0x44)); /* 2 and 6 */
    _mm256_storeu_ps(o + 24, _mm256_shuffle_ps(t1, t3, 0xee)); /* 3 and 7 */
}

/* The boxes' first pixels' offsets (64-bit products of 32-bit factors:
 * rows, width and stride under 2^31) and how each lane is drawn
 * (sl_stamps_fit). */
SL_AVX2_FN void lane_kinds(const sl_framebuffer *fb, const sl_batch *b, int g, group8 *q)
{
    __m256i x0 = _mm256_loadu_si256((const __m256i *)(const void *)&b->box[0][g]);
    __m256i x1 = _mm256_loadu_si256((const __m256i *)(const void *)&b->box[1][g]);
    __m256i y0 = _mm256_loadu_si256((const __m256i *)(const void *)&b->box[2][g]);
    __m256i tiny = _mm256_loadu_si256((const __m256i *)(const void *)&b->tiny[g]);
    __m256i br0 = _mm256_sub_epi32(_mm256_set1_epi32(fb->full_height - 1 - fb->y0), y0), w = _mm256_sub_epi32(x1, x0);
    __m256i width = _mm256_set1_epi32(fb->full_width), stride = _mm256_set1_epi32((int)fb->stride);
    __m256i fit = _mm256_and_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(SL_STAMP_COLS), w),
                                   _mm256_cmpgt_epi32(width, _mm256_add_epi32(x0, _mm256_or_si256(w, _mm256_set1_epi32(7)))));
    int h;
    for (h = 0; h < 2; h++) {
        __m256i r64 = _mm256_cvtepi32_epi64(h ? _mm256_extracti128_si256(br0, 1) : _mm256_castsi256_si128(br0));
        __m256i x64 = _mm256_cvtepi32_epi64(h ? _mm256_extracti128_si256(x0, 1) : _mm256_castsi256_si128(x0));
        _mm256_storeu_si256((__m256i *)(void *)(q->zo + 4 * h), _mm256_add_epi64(_mm256_mul_epi32(r64, width), x64));
        _mm256_storeu_si256((__m256i *)(void *)(q->co + 4 * h),
                            _mm256_add_epi64(_mm256_mul_epi32(r64, stride), _mm256_add_epi64(x64, _mm256_add_epi64(x64, x64))));
    }
    fit = _mm256_andnot_si256(_mm256_cmpeq_epi32(tiny, _mm256_setzero_si256()), fit);
    q->rows = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(fit)) ^ 0xffu;
    q->narrow = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(4), w)));
    q->one8 = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(8), w)));
}

/* The eight floats at p[0..7] + off (bytes) as columns: o[k] holds float
 * k of each (an 8x8 transpose of eight 32-byte loads: cheaper than
 * gathers). */
SL_AVX2_FN void columns8(const char *const p[8], size_t off, __m256 o[8])
{
    __m256 r[8], t[8], u[8];
    int k;
    for (k = 0; k < 8; k++)
        r[k] = _mm256_loadu_ps((const float *)(const void *)(p[k] + off));
    for (k = 0; k < 8; k += 2) {
        t[k] = _mm256_unpacklo_ps(r[k], r[k + 1]);     /* a0 b0 a1 b1 | a4 b4 a5 b5 */
        t[k + 1] = _mm256_unpackhi_ps(r[k], r[k + 1]); /* a2 b2 a3 b3 | a6 b6 a7 b7 */
    }
    for (k = 0; k < 8; k += 4) {
        u[k] = _mm256_shuffle_ps(t[k], t[k + 2], 0x44);     /* a0 b0 c0 d0 | a4 .. */
        u[k + 1] = _mm256_shuffle_ps(t[k], t[k + 2], 0xee); /* a1 b1 c1 d1 | a5 .. */
        u[k + 2] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0x44);
        u[k + 3] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0xee);
    }
    for (k = 0; k < 4; k++) {
        o[k] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x20);
        o[k + 4] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x31);
    }
}

/* The first four floats at p[0..7] + off[0..7] (bytes) as columns o[0..3]
 * (a 4x4 transpose in each half of eight 16-byte loads). */
SL_AVX2_FN void columns4x8(const char *const p[8], const size_t *off, __m256 o[4])
{
    __m256 r[4];
    int k;
    for (k = 0; k < 4; k++) /* record k low, k + 4 high */
        r[k] = _mm256_set_m128(_mm_loadu_ps((const float *)(const void *)(p[k + 4] + off[k + 4])),
                               _mm_loadu_ps((const float *)(const void *)(p[k] + off[k])));
    sl_transpose4_8(r, o);
}

/* Triangles g .. g+7 of the batch (spare entries: copies of the first). */
__attribute__((target("avx2,popcnt"))) static void setup8(const sl_renderer *r, const sl_batch *b,
                                                          int g, group8 *q)
{
    int shading = r->opts.shading, affine = r->opts.interp == SL_INTERP_AFFINE, c, k;
    const char *rec[3][8];
    __m256i X[3], Y[3], X0, Y0, zero = _mm256_setzero_si256();
    __m256 x[3], y[3], z[3], w[3], s[7], area, ok, zb[3];
    q->b = b;
    q->g = g;
    q->n = b->n - g < 8 ? b->n - g : 8;
    for (c = 0; c < 3; c++) { /* the corners' records */
        int l;
        for (l = 0; l < 8; l++)
            rec[c][l] = (const char *)(const void *)(b->cache + b->vi[c][g + l]);
    }
    for (c = 0; c < 3; c++) { /* win's wx wy wz iw, then X and Y's low halves */
        __m256 col[8];
        columns8(rec[c], offsetof(sl_xvertex, win), col);
        x[c] = col[0];
        y[c] = col[1];
        z[c] = col[2];
        w[c] = affine ? _mm256_set1_ps(1.0f) : col[3];
        X[c] = _mm256_castps_si256(col[4]);
        Y[c] = _mm256_castps_si256(col[6]);
    }
    /* sl_tri_shape_init */
    s[0] = x[0];
    s[1] = y[0];
    s[2] = _mm256_sub_ps(x[1], x[0]);
    s[3] = _mm256_sub_ps(y[1], y[0]);
    s[4] = _mm256_sub_ps(x[2], x[0]);
    s[5] = _mm256_sub_ps(y[2], y[0]);
    area = _mm256_sub_ps(_mm256_mul_ps(s[2], s[5]), _mm256_mul_ps(s[4], s[3]));
    ok = _mm256_and_ps(_mm256_or_ps(_mm256_cmp_ps(area, _mm256_set1_ps(1e-30f), _CMP_GT_OQ),
                                    _mm256_cmp_ps(area, _mm256_set1_ps(-1e-30f), _CMP_LT_OQ)),
                       _mm256_cmp_ps(_mm256_sub_ps(area, area), _mm256_setzero_ps(), _CMP_EQ_OQ));
    s[6] = _mm256_and_ps(ok, _mm256_div_ps(_mm256_set1_ps(1.0f), area));
    {
        float t[3][8];
        plane8(s, z[0], z[1], z[2], t);
        memcpy(q->za0, t[0], sizeof q->za0);
        memcpy(q->zdx, t[1], sizeof q->zdx);
        memcpy(q->zdy, t[2], sizeof q->zdy);
    }
    if (shading == SL_SHADE_GOURAUD || shading == SL_SHADE_PHONG)
        plane8(s, w[0], w[1], w[2], q->pl[0]);
    if (shading == SL_SHADE_GOURAUD) {
        /* the side's colour: color[side] (and the float after it, not used) */
        __m256 col[3][4];
        size_t off[8];
        int l;
        for (l = 0; l < 8; l++)
            off[l] = offsetof(sl_xvertex, color) + sizeof(sl_vec3) * (size_t)b->side[g + l];
        for (c = 0; c < 3; c++)
            columns4x8(rec[c], off, col[c]);
        for (k = 0; k < 3; k++) { /* colour/w */
            for (c = 0; c < 3; c++)
                zb[c] = _mm256_mul_ps(col[c][k], w[c]);
            plane8(s, zb[0], zb[1], zb[2], q->pl[1 + k]);
        }
        for (k = 0; k < 3; k += 2) /* a0, dy */
            lanes4(q->pl[0][k], q->pl[1][k], q->pl[2][k], q->pl[3][k], k ? q->dy4 : q->a4);
    } else if (shading == SL_SHADE_PHONG) {
        __m256 col[3][8];
        for (c = 0; c < 3; c++) /* eye and n (and the two floats after them, not used) */
            columns8(rec[c], offsetof(sl_xvertex, eye), col[c]);
        for (k = 0; k < 6; k++) { /* P/w, N/w: what sl_corner_varyings puts, times 1/w */
            for (c = 0; c < 3; c++)
                zb[c] = _mm256_mul_ps(col[c][k], w[c]);
            plane8(s, zb[0], zb[1], zb[2], q->pv[k]);
        }
    }
    /* the edges at the boxes' first centres (valid in the tiny lanes) */
    X0 = _mm256_slli_epi32(_mm256_loadu_si256((const __m256i *)(const void *)&b->box[0][g]), 8);
    Y0 = _mm256_slli_epi32(_mm256_loadu_si256((const __m256i *)(const void *)&b->box[2][g]), 8);
    for (c = 0; c < 3; c++) {
        int j = c == 2 ? 0 : c + 1;
        __m256i A = _mm256_sub_epi32(Y[c], Y[j]), dx = _mm256_sub_epi32(X[j], X[c]);
        __m256i owns = _mm256_or_si256(_mm256_cmpgt_epi32(A, zero),
                                       _mm256_and_si256(_mm256_cmpeq_epi32(A, zero), _mm256_cmpgt_epi32(dx, zero)));
        __m256i F = _mm256_add_epi32(_mm256_mullo_epi32(dx, _mm256_sub_epi32(Y0, Y[c])),
                                     _mm256_mullo_epi32(A, _mm256_sub_epi32(X0, X[c])));
        F = _mm256_sub_epi32(F, _mm256_andnot_si256(owns, _mm256_set1_epi32(1)));
        _mm256_storeu_si256((__m256i *)(void *)q->F[c], F);
        _mm256_storeu_si256((__m256i *)(void *)q->ex[c], _mm256_slli_epi32(A, 8));
        _mm256_storeu_si256((__m256i *)(void *)q->ey[c], _mm256_slli_epi32(dx, 8));
        _mm256_storeu_si256((__m256i *)(void *)q->Fu[c], _mm256_add_epi32(F, _mm256_slli_epi32(dx, 8)));
        _mm256_storeu_si256((__m256i *)(void *)q->ey2[c], _mm256_slli_epi32(dx, 9));
    }
    lane_kinds(r->fb, b, g, q);
}

/* Lane l's columns box[0..1] (at most eight, xoff on from its box's
 * first) as 4x2 (wide 0) or 8x1 stamps; dense (SL_DENSE_ROWS): no branch
 * on whether a step covers a centre nor on whether one passed (the stores
 * then write back what they read; 4x2, the upper four whenever the row
 * above is in the box). */
SL_AVX2_FN long tiny8_k(const sl_renderer *r, const group8 *restrict q, int l, const int64_t *box,
                        const int gouraud, const int wide, const int wide16, int xoff, const int dense)
{
    const sl_framebuffer *fb = r->fb;
    const int rows = wide ? 1 : 2, last = (int)box[3];
    int row = (int)box[2], x0 = (int)box[0], ncols = (int)(box[1] - box[0] + 1), i;
    ptrdiff_t width = fb->full_width, zo = q->zo[l] + xoff, co = q->co[l] + 3 * xoff;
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
    __m256 a4 = cw, y4 = cw; /* [1/w r/w g/w b/w]'s a0 and dy, in both halves */
    __m256i px = _mm256_setzero_si256();
    long fragments = 0;
    for (i = 0; i < 3; i++)
        sl_edges8(q, l, i, wide, xoff, &e[i], &st[i]);
    if (gouraud) {
        cw = _mm256_mul_ps(_mm256_set1_ps(q->pl[0][1][l]), xc);
        cr = _mm256_mul_ps(_mm256_set1_ps(q->pl[1][1][l]), xc);
        cg = _mm256_mul_ps(_mm256_set1_ps(q->pl[2][1][l]), xc);
        cb = _mm256_mul_ps(_mm256_set1_ps(q->pl[3][1][l]), xc);
        a4 = _mm256_broadcast_ps((const __m128 *)(const void *)(q->a4 + sl_lane4(l)));
        y4 = _mm256_broadcast_ps((const __m128 *)(const void *)(q->dy4 + sl_lane4(l)));
    } else {
        uint8_t c[3];
        sl_row_store(c, SL_RGB888, 0, q->b->flat[q->g + l]);
        px = _mm256_set1_epi32((int)((uint32_t)c[0] | (uint32_t)c[1] << 8 | (uint32_t)c[2] << 16));
        if (wide16) /* the same pixels in sl_rgb12_8's layout */
            px = sl_rgb12_of_rgb8(px);
    }
    float *zb = fb->depth + zo;
    uint8_t *cp = fb->color + co;
    const ptrdiff_t zstep = rows * width, cstep = rows * (ptrdiff_t)fb->stride;
    /* the lanes' rows' centres, (float)row + 0.5f each: exact, so stepped */
    __m256 yc = _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps((float)row), up), _mm256_set1_ps(0.5f));
    const __m256 ystep = _mm256_set1_ps((float)rows);
    for (; row <= last; row += rows, zb -= zstep, cp -= cstep, yc = _mm256_add_ps(yc, ystep)) {
        __m256i in = _mm256_and_si256(cols, _mm256_cmpgt_epi32(
            _mm256_or_si256(_mm256_or_si256(e[0], e[1]), e[2]), _mm256_set1_epi32(-1)));
        int m, upper = wide || row < last;
        e[0] = _mm256_add_epi32(e[0], st[0]);
        e[1] = _mm256_add_epi32(e[1], st[1]);
        e[2] = _mm256_add_epi32(e[2], st[2]);
        if (!upper) /* the box's last row: the upper lanes are past it */
            in = _mm256_and_si256(in, _mm256_setr_epi32(-1, -1, -1, -1, 0, 0, 0, 0));
        m = _mm256_movemask_ps(_mm256_castsi256_ps(in));
        if (dense || m) {
            __m256 z = sl_clamp01_8(_mm256_add_ps(_mm256_add_ps(za0, _mm256_mul_ps(zdy, yc)), cz));
            __m128 olo = _mm_loadu_ps(zb);
            /* (8x1: the eight depths at once, all in the row: sl_stamps_fit) */
            __m256 old = wide ? _mm256_loadu_ps(zb) : _mm256_set_m128(upper ? _mm_loadu_ps(zb + hz) : olo, olo), pass;
            int pm;
            pass = _mm256_and_ps(_mm256_cmp_ps(z, old, _CMP_LT_OQ), _mm256_castsi256_ps(in));
            pm = _mm256_movemask_ps(pass);
            fragments += __builtin_popcount((unsigned)m);
            if (dense || pm) {
                __m256 nz = _mm256_blendv_ps(old, z, pass);
                __m256i rgb = px;
                /* (dense 4x2: the upper four whenever the row above is the box's) */
                sl_stamp_depths(zb, hz, nz, dense && upper ? 0xf0 : pm, wide);
                if (gouraud) {
                    /* the rows' parts a0 + dy*yc of the four planes at once: 4x2,
                     * row r's in the low half, r + 1's in the high; 8x1, row r's in
                     * both; then each plane's spread over its half */
                    __m256 rp = _mm256_add_ps(a4, _mm256_mul_ps(y4, yc));
                    __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_add_ps(_mm256_permute_ps(rp, 0x00), cw));
                    __m256 cr8 = _mm256_mul_ps(_mm256_add_ps(_mm256_permute_ps(rp, 0x55), cr), inv);
                    __m256 cg8 = _mm256_mul_ps(_mm256_add_ps(_mm256_permute_ps(rp, 0xaa), cg), inv);
                    __m256 cb8 = _mm256_mul_ps(_mm256_add_ps(_mm256_permute_ps(rp, 0xff), cb), inv);
                    rgb = wide16 ? sl_rgb12_8(cr8, cg8, cb8) : sl_rgb8_8(cr8, cg8, cb8);
                }
                if (wide16 && wide)
                    sl_store24x32_avx2(cp, rgb, _mm256_castps_si256(pass));
                else if (wide16)
                    sl_store12x2_avx2(cp, cp + hc, rgb, _mm256_castps_si256(pass), dense ? (upper ? 0xff : 0x0f) : pm);
                else
                    sl_store24_avx2(cp, cp + hc, rgb, pm);
            }
        }
    }
    return fragments;
}

/* tiny8_k with wide16: the pixels as 16-byte (4x2) or 32-byte (8x1)
 * read-modify-writes where the 4 (8) bytes past the stamp's columns are
 * still in the row. */
SL_AVX2_FN long tiny8(const sl_renderer *r, const group8 *restrict q, int l, const int64_t *box,
                      const int gouraud, const int wide, int xoff, const int dense)
{
    if (box[0] + (wide ? 11 : 6) <= r->fb->full_width)
        return tiny8_k(r, q, l, box, gouraud, wide, 1, xoff, dense);
    return tiny8_k(r, q, l, box, gouraud, wide, 0, xoff, dense);
}

/* Lane l's columns box[0..1] (at most eight), xoff on from its box, by
 * the kernel of its method. */
SL_AVX2_FN long stamps(const sl_renderer *r, const group8 *q, int l, const int64_t *box, int gouraud, int xoff,
                      const int dense, const int x16)
{
    if (x16 && gouraud && box[1] - box[0] >= 4) /* 8x2, sixteen lanes (AVX-512) */
        return sl_stamps8x2_gouraud(r, q, l, box, xoff);
    if (box[1] - box[0] < 4) /* (the lane's q->narrow bit, in a piece of eight: its last) */
        return gouraud ? tiny8(r, q, l, box, 1, 0, xoff, dense) : tiny8(r, q, l, box, 0, 0, xoff, dense);
    return gouraud ? tiny8(r, q, l, box, 1, 1, xoff, dense) : tiny8(r, q, l, box, 0, 1, xoff, dense);
}

/* Lane l by raster_rows.c's row loops, from its planes. */
static void rows8(sl_renderer *r, const group8 *q, int l, int gouraud)
{
    float z[3], pl[4][3];
    int k, c;
    z[0] = q->za0[l]; z[1] = q->zdx[l]; z[2] = q->zdy[l];
    for (k = 0; gouraud && k < 4; k++) /* [1/w, r/w, g/w, b/w] of the lane */
        for (c = 0; c < 3; c++)
            pl[k][c] = q->pl[k][c][l];
    sl_batch_rows(r, q->b, q->g + l, z, pl, gouraud);
}

/* The batch's triangles, eight at a time, Gouraud (1) or flat (0): their
 * set-up, then each by its stamps or rows; x16: Gouraud's 8x2 stamps
 * (AVX-512), a function of their own, called from this loop's copy for
 * it only (the call's register saves would cost the other's). */
SL_AVX2_FN void flush8(sl_renderer *r, sl_batch *b, const int gouraud, const int x16)
{
    int g, l;
    long fragments = 0;
    group8 q;
    for (g = 0; g < b->n; g += 8) {
        setup8(r, b, g, &q);
        r->stats.triangles_drawn += q.n;
        for (l = 0; l < q.n; l++) {
            int64_t box[4];
            if (q.rows >> l & 1) {
                rows8(r, &q, l, gouraud);
                continue;
            }
            /* stamps; a box wider than eight columns in pieces of eight */
            sl_batch_box(b, g + l, box);
            if ((q.one8 >> l & 1) && box[3] - box[2] < SL_DENSE_ROWS) { /* one piece, short: dense */
                fragments += q.narrow >> l & 1 ? (gouraud ? tiny8(r, &q, l, box, 1, 0, 0, 1)
                                                          : tiny8(r, &q, l, box, 0, 0, 0, 1))
                                               : stamps(r, &q, l, box, gouraud, 0, 1, x16);
            } else {
                int64_t piece[4];
                int xoff;
                piece[2] = box[2];
                piece[3] = box[3];
                for (xoff = 0; box[0] + xoff <= box[1]; xoff += 8) {
                    piece[0] = box[0] + xoff;
                    piece[1] = piece[0] + 7 < box[1] ? piece[0] + 7 : box[1];
                    fragments += stamps(r, &q, l, piece, gouraud, xoff, 0, x16);
                }
            }
        }
    }
    r->stats.fragments_tested += fragments;
    b->n = 0;
}

/* One function a method: each holds only its own kernels (fewer spills). */
__attribute__((target("avx2,popcnt"), noinline)) static void flush_flat(sl_renderer *r, sl_batch *b)
{
    flush8(r, b, 0, 0);
}
__attribute__((target("avx2,popcnt"), noinline)) static void flush_gouraud(sl_renderer *r, sl_batch *b)
{
    flush8(r, b, 1, 0);
}

__attribute__((target("avx2,popcnt"), noinline)) static void flush_gouraud16(sl_renderer *r, sl_batch *b)
{
    flush8(r, b, 1, 1);
}
/* Exact Phong: the tiny triangles only (sl_batch_takes), by stamps, their
 * fragments through the queue. */
__attribute__((target("avx2,popcnt"), noinline)) static void flush_phong(sl_renderer *r, sl_batch *b)
{
    int g;
    long fragments = 0;
    sl_fragq fq;
    group8 q;
    fq.n = 0;
    fq.mat = NULL;
    q.fq = &fq;
    for (g = 0; g < b->n; g += 8) {
        setup8(r, b, g, &q);
        r->stats.triangles_drawn += q.n;
        fragments += sl_phong_group8(r, &q);
    }
    sl_phong_drain8(r, &fq);
    r->stats.fragments_tested += fragments;
    b->n = 0;
}

__attribute__((target("avx2,popcnt"))) void sl_batch_flush_avx2(sl_renderer *r, sl_batch *b)
{
    if (r->opts.shading == SL_SHADE_GOURAUD && r->simd >= SL_SIMD_AVX512)
        flush_gouraud16(r, b);
    else if (r->opts.shading == SL_SHADE_GOURAUD)
        flush_gouraud(r, b);
    else if (r->opts.shading == SL_SHADE_PHONG)
        flush_phong(r, b);
    else
        flush_flat(r, b);
}

/* The bytes pat[0 .. 95] repeated over n bytes at dst (96: a whole number
 * of 1, 2, 3 and 4-byte items): three 32-byte stores a step. */
__attribute__((target("avx2,popcnt"))) static void fill96(uint8_t *dst, size_t n, const uint8_t *pat)
{
    const __m256i a = _mm256_loadu_si256((const __m256i *)(const void *)pat);
    const __m256i b = _mm256_loadu_si256((const __m256i *)(const void *)(pat + 32));
    const __m256i c = _mm256_loadu_si256((const __m256i *)(const void *)(pat + 64));
    size_t i;
    for (i = 0; i + 96 <= n; i += 96) {
        _mm256_storeu_si256((__m256i *)(void *)(dst + i), a);
        _mm256_storeu_si256((__m256i *)(void *)(dst + i + 32), b);
        _mm256_storeu_si256((__m256i *)(void *)(dst + i + 64), c);
    }
    memcpy(dst + i, pat, n - i);
}

/* The 8-byte word v repeated over n bytes at dst (the tail: v's first
 * n % 8 bytes), by x86-64's string store rep stosq (which callgrind
 * counts as one instruction a word):
 * for a frame faster than any loop of vector stores here (canonical
 * scene, 512x512: the Gouraud frame 2-3% faster), as the processor writes
 * whole cache lines without reading them first. */
static void stos64(void *dst, size_t n, uint64_t v)
{
    size_t words = n / 8;
    __asm__ volatile("rep stosq" : "+D"(dst), "+c"(words) : "a"(v) : "memory");
    if (n % 8)
        memcpy(dst, &v, n % 8);
}

__attribute__((target("avx2,popcnt"))) void sl_clear_avx2(sl_framebuffer *fb, size_t px)
{
    size_t row = px * (size_t)fb->full_width, n = (size_t)fb->full_width * (size_t)fb->height, i;
    uint8_t pat[96];
    int y;
    for (i = 0; i < sizeof pat; i++)
        pat[i] = fb->color[i % px];
    if (fb->stride == row && memcmp(pat, pat + 1, px - 1) == 0) { /* one run of one byte */
        stos64(fb->color, row * (size_t)fb->height, 0x0101010101010101u * pat[0]);
    } else if (fb->stride == row) { /* the rows one run */
        fill96(fb->color, row * (size_t)fb->height, pat);
    } else {
        for (y = 0; y < fb->height; y++)
            fill96(fb->color + (size_t)y * fb->stride, row, pat);
    }
    if (fb->depth) {
        const float one[2] = {1.0f, 1.0f};
        uint64_t bits;
        memcpy(&bits, one, sizeof bits);
        stos64(fb->depth, n * sizeof *fb->depth, bits);
    } else if (fb->depth16) {
        memset(fb->depth16, 0xff, n * sizeof *fb->depth16);
    }
}

#endif

