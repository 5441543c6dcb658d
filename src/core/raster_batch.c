/* raster_batch.c — flat and Gouraud triangles set up and drawn four at a
 * time (SSE2 builds).
 *
 * A batch (draw.h) holds up to SL_BATCH culled, boxed triangles whose
 * corners are lit.  Four at a time, in four lanes:
 *   - their corners' window positions and colours, transposed from the
 *     cache into one vector a quantity;
 *   - the planes of depth, 1/w and colour/w (shade.h's sl_plane_setup,
 *     the same operations lane by lane, so the same floats);
 *   - for the tiny ones (under 64 px each way, so that an edge function
 *     over the box fits 32 bits and its set-up 16-bit products), the edge
 *     functions at the box's first row, E = dx (Y0 - Yi) + A (X0 - Xi) -
 *     bias, from paired 16-bit multiplies.
 * Then each triangle in turn: a tiny one at most eight columns wide as
 * four-column groups of 32-bit edge lanes, row by row; any other by the
 * row loops of raster_rows.c.  Every pixel is computed as raster_rows.c
 * computes it ((a0 + dy*yc) + dx*xc, depth first), and the triangles are
 * drawn in the batch's order: the bytes are those of one at a time.
 */
#include <stddef.h>
#include <string.h>
#include "batch.h"
#include "pow_simd.h"

#if SL_SIMD

int sl_batch_usable(const sl_renderer *r)
{
    if (!(r->simd && !r->count_only && r->fb->depth && r->fb->format == SL_RGB888))
        return 0;
    if (r->opts.shading == SL_SHADE_PHONG) /* the equation in lanes: sl_shade4 */
        return sl_light4_usable(&r->env);
    return !r->opts.separate_specular &&
           (r->opts.shading == SL_SHADE_FLAT || r->opts.shading == SL_SHADE_GOURAUD);
}


#define T4(a, b, c, d) _MM_TRANSPOSE4_PS(a, b, c, d)

/* The corners' window x, y, depth, 1/w (wv) and colours (col) of the
 * group's lanes; spare lanes repeat the group's first. */
static void corners(const sl_renderer *r, const sl_batch *b, int g, int n, int c, __m128 wv[4],
                    __m128 col[4], __m128i *X, __m128i *Y)
{
    const sl_xvertex *v[4];
    __m128i s[4], u01, u23;
    int l;
    (void)n; /* the batch's spare entries are copies of its first (sl_batch_flush) */
    for (l = 0; l < 4; l++)
        v[l] = sl_batch_corner(b, g + l, c);
    for (l = 0; l < 4; l++) {
        wv[l] = _mm_loadu_ps(&v[l]->win.wx); /* wx wy wz iw */
        s[l] = _mm_shuffle_epi32(_mm_loadu_si128((const __m128i *)(const void *)&v[l]->win.X),
                                 _MM_SHUFFLE(2, 0, 2, 0)); /* X Y X Y (low halves) */
    }
    T4(wv[0], wv[1], wv[2], wv[3]);
    if (r->opts.interp == SL_INTERP_AFFINE)
        wv[3] = _mm_set1_ps(1.0f);
    u01 = _mm_unpacklo_epi32(s[0], s[1]);
    u23 = _mm_unpacklo_epi32(s[2], s[3]);
    *X = _mm_unpacklo_epi64(u01, u23);
    *Y = _mm_unpackhi_epi64(u01, u23);
    if (!col)
        return;
    for (l = 0; l < 4; l++) /* r g b and the next float of the vertex */
        col[l] = _mm_loadu_ps(&v[l]->color[b->side[g + l]].x);
    T4(col[0], col[1], col[2], col[3]);
}

/* sl_tri_shape in four lanes. */
typedef struct shape4 { __m128 x0, y0, dx1, dy1, dx2, dy2, inv; } shape4;

/* sl_plane_setup in four lanes: a0, dx, dy. */
static inline void plane4(const shape4 *s, __m128 a0, __m128 a1, __m128 a2, __m128 o[3])
{
    __m128 da1 = _mm_sub_ps(a1, a0), da2 = _mm_sub_ps(a2, a0);
    o[1] = _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(da1, s->dy2), _mm_mul_ps(da2, s->dy1)), s->inv);
    o[2] = _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(da2, s->dx1), _mm_mul_ps(da1, s->dx2)), s->inv);
    o[0] = _mm_sub_ps(_mm_sub_ps(a0, _mm_mul_ps(o[1], s->x0)), _mm_mul_ps(o[2], s->y0));
}

static void shape_init(shape4 *s, const __m128 x[3], const __m128 y[3])
{
    __m128 area, ok;
    s->x0 = x[0];
    s->y0 = y[0];
    s->dx1 = _mm_sub_ps(x[1], x[0]);
    s->dy1 = _mm_sub_ps(y[1], y[0]);
    s->dx2 = _mm_sub_ps(x[2], x[0]);
    s->dy2 = _mm_sub_ps(y[2], y[0]);
    area = _mm_sub_ps(_mm_mul_ps(s->dx1, s->dy2), _mm_mul_ps(s->dx2, s->dy1));
    /* a sliver whose float area vanishes: constant planes (sl_tri_shape_init) */
    ok = _mm_and_ps(_mm_or_ps(_mm_cmpgt_ps(area, _mm_set1_ps(1e-30f)),
                              _mm_cmplt_ps(area, _mm_set1_ps(-1e-30f))),
                    _mm_cmpeq_ps(_mm_sub_ps(area, area), _mm_setzero_ps()));
    s->inv = _mm_and_ps(ok, _mm_div_ps(_mm_set1_ps(1.0f), area));
}

/* Edge i -> j of the lanes at their boxes' first row (X0, Y0: its first
 * centre, fixed point).  Valid in the tiny lanes: there the differences
 * fit 16 bits and E fits 32. */
static void edge4(group *q, int i, const __m128i X[3], const __m128i Y[3], __m128i X0, __m128i Y0)
{
    int j = i == 2 ? 0 : i + 1;
    __m128i A = _mm_sub_epi32(Y[i], Y[j]), dx = _mm_sub_epi32(X[j], X[i]);
    __m128i rx = _mm_sub_epi32(X0, X[i]), ry = _mm_sub_epi32(Y0, Y[i]);
    __m128i pa = _mm_unpacklo_epi16(_mm_packs_epi32(dx, dx), _mm_packs_epi32(A, A));
    __m128i pr = _mm_unpacklo_epi16(_mm_packs_epi32(ry, ry), _mm_packs_epi32(rx, rx));
    /* a left edge, or a horizontal bottom one, owns its centres: bias 0 */
    __m128i zero = _mm_setzero_si128();
    __m128i owns = _mm_or_si128(_mm_cmpgt_epi32(A, zero),
                                _mm_and_si128(_mm_cmpeq_epi32(A, zero), _mm_cmpgt_epi32(dx, zero)));
    __m128i F = _mm_sub_epi32(_mm_madd_epi16(pa, pr), _mm_andnot_si128(owns, _mm_set1_epi32(1)));
    __m128i ex = _mm_slli_epi32(A, 8), F1 = _mm_add_epi32(F, ex), F2 = _mm_add_epi32(F1, ex);
    __m128 c0 = _mm_castsi128_ps(F), c1 = _mm_castsi128_ps(F1), c2 = _mm_castsi128_ps(F2);
    __m128 c3 = _mm_castsi128_ps(_mm_add_epi32(F2, ex));
    T4(c0, c1, c2, c3); /* lane l: its four columns */
    q->e[i][0] = _mm_castps_si128(c0);
    q->e[i][1] = _mm_castps_si128(c1);
    q->e[i][2] = _mm_castps_si128(c2);
    q->e[i][3] = _mm_castps_si128(c3);
    _mm_storeu_si128((__m128i *)(void *)q->ey[i], _mm_slli_epi32(dx, 8));
    _mm_storeu_si128((__m128i *)(void *)q->ex4[i], _mm_slli_epi32(A, 10));
}

/* Phong: the planes of 1/w and of the corners' eye-space P/w and N/w. */
static void phong_planes(const sl_batch *b, int g, const shape4 *s, __m128 wv[3][4], group *q)
{
    __m128 v[3][8], p[3];
    int c, l, k;
    for (c = 0; c < 3; c++) {
        const sl_xvertex *x[4];
        for (l = 0; l < 4; l++)
            x[l] = sl_batch_corner(b, g + l, c);
        for (l = 0; l < 4; l++) { /* eye x y z, n x; n y z and two more */
            v[c][l] = _mm_loadu_ps(&x[l]->eye.x);
            v[c][4 + l] = _mm_loadu_ps(&x[l]->n.y);
        }
        T4(v[c][0], v[c][1], v[c][2], v[c][3]);
        T4(v[c][4], v[c][5], v[c][6], v[c][7]);
    }
    plane4(s, wv[0][3], wv[1][3], wv[2][3], p);
    for (k = 0; k < 3; k++)
        _mm_storeu_ps(q->pw[k], p[k]);
    for (k = 0; k < 6; k++) { /* P x y z, N x y z: what sl_corner_varyings puts, times 1/w */
        plane4(s, _mm_mul_ps(v[0][k], wv[0][3]), _mm_mul_ps(v[1][k], wv[1][3]),
               _mm_mul_ps(v[2][k], wv[2][3]), p);
        for (l = 0; l < 3; l++)
            _mm_storeu_ps(q->pv[k][l], p[l]);
    }
}

static void group_setup(const sl_renderer *r, const sl_batch *b, int g, group *q)
{
    int gouraud = r->opts.shading == SL_SHADE_GOURAUD, c, k;
    __m128 wv[3][4], col[3][4], z[3];
    __m128i X[3], Y[3];
    shape4 s;
    __m128 p[5][3];
    q->b = b;
    q->g = g;
    q->n = b->n - g < 4 ? b->n - g : 4;
    for (c = 0; c < 3; c++)
        corners(r, b, g, q->n, c, wv[c], gouraud ? col[c] : NULL, &X[c], &Y[c]);
    {
        __m128 x[3], y[3];
        for (c = 0; c < 3; c++) {
            x[c] = wv[c][0];
            y[c] = wv[c][1];
            z[c] = wv[c][2];
        }
        shape_init(&s, x, y);
    }
    plane4(&s, z[0], z[1], z[2], p[0]);
    _mm_storeu_ps(q->za0, p[0][0]);
    _mm_storeu_ps(q->zdx, p[0][1]);
    _mm_storeu_ps(q->zdy, p[0][2]);
    if (r->opts.shading == SL_SHADE_PHONG) /* 1/w, and (P, N)/w */
        phong_planes(b, g, &s, wv, q);
    if (gouraud) {
        plane4(&s, wv[0][3], wv[1][3], wv[2][3], p[1]);
        for (k = 0; k < 3; k++) /* colour/w */
            plane4(&s, _mm_mul_ps(col[0][k], wv[0][3]), _mm_mul_ps(col[1][k], wv[1][3]),
                   _mm_mul_ps(col[2][k], wv[2][3]), p[2 + k]);
        for (k = 0; k < 3; k++) { /* lane l: [1/w, r/w, g/w, b/w] */
            __m128 a = p[1][k], bb = p[2][k], cc = p[3][k], d = p[4][k];
            __m128 *o = k == 0 ? q->a0 : k == 1 ? q->dx : q->dy;
            T4(a, bb, cc, d);
            o[0] = a; o[1] = bb; o[2] = cc; o[3] = d;
        }
    }
    {
        __m128i X0 = _mm_loadu_si128((const __m128i *)(const void *)&b->box[0][g]);
        __m128i Y0 = _mm_loadu_si128((const __m128i *)(const void *)&b->box[2][g]);
        X0 = _mm_slli_epi32(X0, 8);
        Y0 = _mm_slli_epi32(Y0, 8);
        for (c = 0; c < 3; c++)
            edge4(q, c, X, Y, X0, Y0);
    }
}

static const unsigned char bits4[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

/* One triangle's constants in the tiny kernel's registers. */
typedef struct tiny {
    __m128 dz, a0, dy;            /* depth's x step; [1/w r/w g/w b/w]: a0, dy */
    __m128 cz, cw, cr, cg, cb;    /* the planes' column parts at the group's centres */
    __m128 cz4, cw4, cr4, cg4, cb4; /* ... at the second group's */
    float za0, zdy;
    __m128i px;                   /* flat: the pixel in each lane */
} tiny;

/* Four columns at p, zb of one row (its planes' row parts b*), lanes in
 * live only: depth test, then colour.  The operations of raster_rows.c's
 * shade4. */
SL_SPAN_LOOP void shade_cols(const tiny *k, __m128 bz, __m128 bw, __m128 br, __m128 bg, __m128 bb,
                             __m128 cz, __m128 cw, __m128 cr, __m128 cg, __m128 cb, float *zb,
                             uint8_t *p, __m128 live, int gouraud)
{
    __m128 z = sse_clamp01(_mm_add_ps(bz, cz));
    __m128 old = _mm_loadu_ps(zb), pass = _mm_and_ps(_mm_cmplt_ps(z, old), live);
    int m = _mm_movemask_ps(pass);
    if (!m)
        return;
    _mm_storeu_ps(zb, sse_select(pass, z, old));
    if (gouraud) {
        __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_add_ps(bw, cw));
        __m128i r8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(br, cr), inv));
        __m128i g8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(bg, cg), inv));
        __m128i b8 = sse_unorm8(_mm_mul_ps(_mm_add_ps(bb, cb), inv));
        sl_store12(p, _mm_or_si128(r8, _mm_or_si128(_mm_slli_epi32(g8, 8), _mm_slli_epi32(b8, 16))), m);
    } else {
        sl_store12(p, k->px, m);
    }
}

static inline __m128 centres4(int x)
{
    return _mm_add_ps(_mm_set1_ps((float)x + 0.5f), _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f));
}

/* Lane l of the group, a tiny triangle at most four (two: eight) columns
 * wide whose box ends four (eight) columns before the row's end. */
SL_SPAN_LOOP long draw_tiny(const sl_renderer *r, const group *q, int l, const int64_t *box,
                            int gouraud, int two)
{
    const sl_framebuffer *fb = r->fb;
    int x0 = (int)box[0], ncols = (int)(box[1] - box[0] + 1), row;
    const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3);
    __m128i cols = _mm_cmplt_epi32(lanes, _mm_set1_epi32(ncols));
    __m128i cols4 = _mm_cmplt_epi32(_mm_add_epi32(lanes, _mm_set1_epi32(4)), _mm_set1_epi32(ncols));
    __m128i e0 = q->e[0][l], e1 = q->e[1][l], e2 = q->e[2][l], f0, f1, f2;
    __m128i y0 = _mm_set1_epi32(q->ey[0][l]), y1 = _mm_set1_epi32(q->ey[1][l]), y2 = _mm_set1_epi32(q->ey[2][l]);
    __m128 xc = centres4(x0), xc4 = centres4(x0 + 4);
    /* the band row of GL row box[2], then one up a row */
    ptrdiff_t br0 = fb->full_height - 1 - fb->y0 - (int)box[2];
    ptrdiff_t zo = br0 * fb->full_width + x0, co = br0 * (ptrdiff_t)fb->stride + 3 * x0;
    long fragments = 0;
    tiny k;
    k.za0 = q->za0[l];
    k.zdy = q->zdy[l];
    k.dz = _mm_set1_ps(q->zdx[l]);
    k.cz = _mm_mul_ps(k.dz, xc);
    k.cz4 = _mm_mul_ps(k.dz, xc4);
    if (gouraud) {
        __m128 d = q->dx[l];
        __m128 dw = _mm_shuffle_ps(d, d, 0x00), dr = _mm_shuffle_ps(d, d, 0x55);
        __m128 dg = _mm_shuffle_ps(d, d, 0xaa), db = _mm_shuffle_ps(d, d, 0xff);
        k.a0 = q->a0[l];
        k.dy = q->dy[l];
        k.cw = _mm_mul_ps(dw, xc); k.cr = _mm_mul_ps(dr, xc);
        k.cg = _mm_mul_ps(dg, xc); k.cb = _mm_mul_ps(db, xc);
        k.cw4 = _mm_mul_ps(dw, xc4); k.cr4 = _mm_mul_ps(dr, xc4);
        k.cg4 = _mm_mul_ps(dg, xc4); k.cb4 = _mm_mul_ps(db, xc4);
    } else {
        uint8_t px[3];
        sl_row_store(px, SL_RGB888, 0, q->b->flat[q->g + l]);
        k.px = _mm_set1_epi32((int)((uint32_t)px[0] | (uint32_t)px[1] << 8 | (uint32_t)px[2] << 16));
        k.a0 = k.dy = k.cw = k.cr = k.cg = k.cb = _mm_setzero_ps();
        k.cw4 = k.cr4 = k.cg4 = k.cb4 = k.cw;
    }
    f0 = _mm_add_epi32(e0, _mm_set1_epi32(q->ex4[0][l]));
    f1 = _mm_add_epi32(e1, _mm_set1_epi32(q->ex4[1][l]));
    f2 = _mm_add_epi32(e2, _mm_set1_epi32(q->ex4[2][l]));
    for (row = (int)box[2]; row <= (int)box[3];
         row++, zo -= fb->full_width, co -= (ptrdiff_t)fb->stride) {
        __m128i in = _mm_and_si128(cols, _mm_cmpgt_epi32(_mm_or_si128(_mm_or_si128(e0, e1), e2),
                                                         _mm_set1_epi32(-1)));
        __m128i in4 = _mm_setzero_si128();
        int m = _mm_movemask_ps(_mm_castsi128_ps(in)), m4 = 0;
        if (two) {
            in4 = _mm_and_si128(cols4, _mm_cmpgt_epi32(_mm_or_si128(_mm_or_si128(f0, f1), f2),
                                                       _mm_set1_epi32(-1)));
            m4 = _mm_movemask_ps(_mm_castsi128_ps(in4));
        }
        if (m | m4) {
            float yc = (float)row + 0.5f, *zb = fb->depth + zo;
            uint8_t *cp = fb->color + co;
            __m128 bz = _mm_set1_ps(k.za0 + k.zdy * yc), bw = bz, bR = bz, bG = bz, bB = bz;
            if (gouraud) {
                __m128 v = _mm_add_ps(k.a0, _mm_mul_ps(k.dy, _mm_set1_ps(yc)));
                bw = _mm_shuffle_ps(v, v, 0x00);
                bR = _mm_shuffle_ps(v, v, 0x55);
                bG = _mm_shuffle_ps(v, v, 0xaa);
                bB = _mm_shuffle_ps(v, v, 0xff);
            }
            fragments += bits4[m] + bits4[m4];
            if (m)
                shade_cols(&k, bz, bw, bR, bG, bB, k.cz, k.cw, k.cr, k.cg, k.cb, zb, cp,
                           _mm_castsi128_ps(in), gouraud);
            if (m4)
                shade_cols(&k, bz, bw, bR, bG, bB, k.cz4, k.cw4, k.cr4, k.cg4, k.cb4, zb + 4,
                           cp + 12, _mm_castsi128_ps(in4), gouraud);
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
    return fragments;
}

/* Phong, lane l of the group: a tiny triangle at most four (two: eight)
 * columns wide, row by row in four-column groups: depth first, then P and
 * N at the passing centres, the equation by sl_shade4 — shade.c's
 * span_phong, the same operations lane by lane. */
SL_SPAN_LOOP long phong_tiny(const sl_renderer *r, const group *q, int l, const int64_t *box, int two)
{
    const sl_framebuffer *fb = r->fb;
    const sl_batch *b = q->b;
    const sl_material *m = b->mat[q->g + l];
    int x0 = (int)box[0], ncols = (int)(box[1] - box[0] + 1), row, g, k;
    int sep = r->opts.separate_specular != 0;
    const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3);
    __m128i cols[2], e[2][3], ey[3];
    __m128 xc[2], dz = _mm_set1_ps(q->zdx[l]), dw = _mm_set1_ps(q->pw[1][l]), dq[6];
    __m128 sign = _mm_set1_ps(b->side[q->g + l] ? -1.0f : 1.0f);
    ptrdiff_t br0 = fb->full_height - 1 - fb->y0 - (int)box[2];
    ptrdiff_t zo = br0 * fb->full_width + x0, co = br0 * (ptrdiff_t)fb->stride + 3 * x0;
    long fragments = 0;
    cols[0] = _mm_cmplt_epi32(lanes, _mm_set1_epi32(ncols));
    cols[1] = _mm_cmplt_epi32(_mm_add_epi32(lanes, _mm_set1_epi32(4)), _mm_set1_epi32(ncols));
    xc[0] = centres4(x0);
    xc[1] = centres4(x0 + 4);
    for (k = 0; k < 3; k++) {
        e[0][k] = q->e[k][l];
        e[1][k] = _mm_add_epi32(e[0][k], _mm_set1_epi32(q->ex4[k][l]));
        ey[k] = _mm_set1_epi32(q->ey[k][l]);
    }
    for (k = 0; k < 6; k++)
        dq[k] = _mm_set1_ps(q->pv[k][1][l]);
    for (row = (int)box[2]; row <= (int)box[3]; row++, zo -= fb->full_width, co -= (ptrdiff_t)fb->stride) {
        float yc = (float)row + 0.5f;
        for (g = 0; g <= two; g++) {
            __m128i in = _mm_and_si128(cols[g], _mm_cmpgt_epi32(
                _mm_or_si128(_mm_or_si128(e[g][0], e[g][1]), e[g][2]), _mm_set1_epi32(-1)));
            int cm = _mm_movemask_ps(_mm_castsi128_ps(in)), pm;
            float *zb = fb->depth + zo + 4 * g;
            __m128 z, old, pass, inv, P[3], N[3], c[3], sec[3];
            for (k = 0; k < 3; k++)
                e[g][k] = _mm_add_epi32(e[g][k], ey[k]);
            if (!cm)
                continue;
            fragments += bits4[cm];
            /* the depth test (sl_depth_pass: the row's part, then the column's) */
            z = sse_clamp01(_mm_add_ps(_mm_set1_ps(q->za0[l] + q->zdy[l] * yc), _mm_mul_ps(dz, xc[g])));
            old = _mm_loadu_ps(zb);
            pass = _mm_and_ps(_mm_cmplt_ps(z, old), _mm_castsi128_ps(in));
            if (!(pm = _mm_movemask_ps(pass)))
                continue;
            _mm_storeu_ps(zb, sse_select(pass, z, old));
            inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_add_ps(_mm_set1_ps(q->pw[0][l] + q->pw[2][l] * yc),
                                                           _mm_mul_ps(dw, xc[g])));
            for (k = 0; k < 3; k++) { /* P = (P/w) w, N = ((N/w) w) sign */
                __m128 pr = _mm_set1_ps(q->pv[k][0][l] + q->pv[k][2][l] * yc);
                __m128 nr = _mm_set1_ps(q->pv[3 + k][0][l] + q->pv[3 + k][2][l] * yc);
                P[k] = _mm_mul_ps(_mm_add_ps(pr, _mm_mul_ps(dq[k], xc[g])), inv);
                N[k] = _mm_mul_ps(_mm_mul_ps(_mm_add_ps(nr, _mm_mul_ps(dq[3 + k], xc[g])), inv), sign);
            }
            sl_shade4(&r->env, m, sep, P, N, pm, c, sec);
            if (sep)
                for (k = 0; k < 3; k++)
                    c[k] = _mm_add_ps(c[k], sec[k]);
            sl_store12(fb->color + co + 12 * g,
                       _mm_or_si128(sse_unorm8(c[0]), _mm_or_si128(_mm_slli_epi32(sse_unorm8(c[1]), 8),
                                                                   _mm_slli_epi32(sse_unorm8(c[2]), 16))),
                       pm);
        }
    }
    return fragments;
}

/* Phong, lane l. */
static long phong_one(const sl_renderer *r, const group *q, int l, const int64_t *box)
{
    return box[1] - box[0] < 4 ? phong_tiny(r, q, l, box, 0) : phong_tiny(r, q, l, box, 1);
}

void sl_batch_rows(sl_renderer *r, const sl_batch *b, int i, const float z[3], float pl[4][3],
                   int gouraud)
{
    int64_t X[3], Y[3], box[4];
    int c;
    sl_tri t;
    for (c = 0; c < 3; c++) {
        X[c] = sl_batch_corner(b, i, c)->win.X;
        Y[c] = sl_batch_corner(b, i, c)->win.Y;
    }
    t.mode = r->opts.shading;
    t.nvary = gouraud ? 3 : 0;
    t.sep_spec = 0;
    t.rgb888_zf32 = 1;
    t.simd = 1;
    t.span = sl_span_rows;
    t.z.a0 = z[0];
    t.z.dx = z[1];
    t.z.dy = z[2];
    t.flat_bytes = gouraud ? 0 : 3;
    if (gouraud) {
        t.w.a0 = pl[0][0]; t.w.dx = pl[0][1]; t.w.dy = pl[0][2];
        for (c = 0; c < 3; c++) {
            t.vary[c].a0 = pl[1 + c][0];
            t.vary[c].dx = pl[1 + c][1];
            t.vary[c].dy = pl[1 + c][2];
        }
    } else {
        sl_row_store(t.flat_px, SL_RGB888, 0, b->flat[i]);
    }
    sl_batch_box(b, i, box);
    sl_raster_rows_sse2(r, &t, X, Y, box);
}

/* Lane l of the group by raster_rows.c's loops, from its planes. */
static void draw_rows(sl_renderer *r, const group *q, int l, int gouraud)
{
    float z[3], pl[4][3], a0[4], dx[4], dy[4];
    int k;
    z[0] = q->za0[l]; z[1] = q->zdx[l]; z[2] = q->zdy[l];
    if (gouraud) { /* [1/w, r/w, g/w, b/w] of the lane */
        _mm_storeu_ps(a0, q->a0[l]);
        _mm_storeu_ps(dx, q->dx[l]);
        _mm_storeu_ps(dy, q->dy[l]);
        for (k = 0; k < 4; k++) {
            pl[k][0] = a0[k];
            pl[k][1] = dx[k];
            pl[k][2] = dy[k];
        }
    }
    sl_batch_rows(r, q->b, q->g + l, z, pl, gouraud);
}

/* The triangles after the batch's first SL_BATCH (rest, at most eight:
 * sl_batch_put8's) to its front; eight entries each, whatever rest is. */
static void carry(sl_batch *b, int rest)
{
    int c;
    for (c = 0; c < 3; c++)
        memcpy(b->vi[c], b->vi[c] + SL_BATCH, 8 * sizeof b->vi[c][0]);
    for (c = 0; c < 4; c++)
        memcpy(b->box[c], b->box[c] + SL_BATCH, 8 * sizeof b->box[c][0]);
    memcpy(b->side, b->side + SL_BATCH, 8 * sizeof b->side[0]);
    memcpy(b->tiny, b->tiny + SL_BATCH, 8 * sizeof b->tiny[0]);
    memcpy(b->mat, b->mat + SL_BATCH, 8 * sizeof b->mat[0]);
    memcpy(b->back_face, b->back_face + SL_BATCH, 8 * sizeof b->back_face[0]);
    b->n = rest;
}

static void flush_n(sl_renderer *r, sl_batch *b)
{
    int g, l, c, gouraud = r->opts.shading == SL_SHADE_GOURAUD, width = r->fb->full_width;
    long fragments = 0;
    group q;
    for (l = b->n; l < SL_BATCH; l++) { /* the spare lanes: copies of the first */
        b->side[l] = b->side[0];
        b->tiny[l] = b->tiny[0];
        for (c = 0; c < 4; c++)
            b->box[c][l] = b->box[c][0];
        b->vi[0][l] = b->vi[0][0];
        b->vi[1][l] = b->vi[1][0];
        b->vi[2][l] = b->vi[2][0];
    }
#if SL_AVX2
    if (r->simd >= SL_SIMD_AVX2) { /* eight at a time */
        sl_batch_flush_avx2(r, b);
        return;
    }
#endif
    for (g = 0; g < b->n; g += 4) {
        group_setup(r, b, g, &q);
        for (l = 0; l < q.n; l++) {
            int64_t box[4];
            sl_batch_box(b, g + l, box);
            r->stats.triangles_drawn++;
            if (r->opts.shading == SL_SHADE_PHONG) /* tiny ones only (sl_batch_takes) */
                fragments += phong_one(r, &q, l, box);
            else if (!b->tiny[g + l] || box[1] - box[0] >= 8 || box[0] + 7 >= width)
                draw_rows(r, &q, l, gouraud);
            else if (box[1] - box[0] < 4)
                fragments += gouraud ? draw_tiny(r, &q, l, box, 1, 0) : draw_tiny(r, &q, l, box, 0, 0);
            else
                fragments += gouraud ? draw_tiny(r, &q, l, box, 1, 1) : draw_tiny(r, &q, l, box, 0, 1);
        }
    }
    r->stats.fragments_tested += fragments;
    b->n = 0;
}

void sl_batch_flush(sl_renderer *r, sl_batch *b)
{
    int rest = b->n - SL_BATCH;
    if (!b->n)
        return;
    if (rest > 0)
        b->n = SL_BATCH;
    flush_n(r, b);
    if (rest > 0)
        carry(b, rest);
}

#endif
