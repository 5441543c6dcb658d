/* raster.c — triangle setup and the scanline walk.
 *
 * Setup: divide by w, viewport to GL window coordinates (y up, pixel
 * centres at half-integers), snap x and y to 1/256 pixel (relative to the
 * pixel centre, rounding to nearest), take the sign of the exact integer
 * area for facing and culling.
 *
 * Coverage is decided exactly, in integers, by the three edge functions
 *     E(X,Y) = (bx-ax)(Y-ay) - (by-ay)(X-ax)      (> 0 inside, CCW)
 * of a counter-clockwise triangle.  A pixel centre with E = 0 on an edge
 * belongs to the triangle when the edge is a left edge (dE/dX > 0) or a
 * horizontal bottom edge (dE/dX = 0, dE/dY > 0): the pixel is in when
 * E >= bias with bias 0 on those edges and 1 on the others.  Two triangles
 * sharing an edge see E and -E with opposite biases, so every pixel centre
 * of a closed mesh is covered exactly once.
 *
 * The walk is a scanline one: for each pixel row the edges give the first
 * and last covered column in closed form (a ceiling or floor division), and
 * the span between them goes to the shading loop of the mode (shade.c).
 */
#include <stdint.h>
#include "pipeline.h"
#include "shade.h"
#include "edge.h"


/* (v - 1/2) * 256 rounded to nearest, ties to even, as llvmpipe's
 * cvtps2dq, in single precision and without a library call.  Vertices
 * are snapped only inside the guard band, so |t| < (SL_GUARD_BAND +
 * SL_MAX_IMAGE_SIDE/2) * 256 < 2^24: its integer part r fits an int32 and
 * the fraction t - r is exact. */
static int64_t snap(float v)
{
    float t = (v - 0.5f) * (float)SUBPIXEL, u;
    int32_t r;
    if (!(t > -16777216.0f && t < 16777216.0f))
        return 0; /* NaN or beyond the guard band: sl_setup_from drops it */
    if (t > -4194304.0f && t < 4194304.0f) {
        /* |t| < 2^22 (every vertex within 16384 px): adding 1.5 * 2^23
         * rounds t to an integer, to nearest, ties to even (the default
         * rounding mode), with no branch on its fraction */
        u = t + 12582912.0f;
        return (int32_t)(u - 12582912.0f);
    }
    r = (int32_t)t; /* towards zero */
    float f = t - (float)r;
    if (f > 0.5f || (f == 0.5f && (r & 1)))
        r++;
    else if (f < -0.5f || (f == -0.5f && (r & 1)))
        r--;
    return r;
}

/* Rows of the GL window (y up) that the framebuffer band holds. */
static void band_rows(const sl_framebuffer *fb, int64_t *rlo, int64_t *rhi)
{
    *rlo = fb->full_height - fb->y0 - fb->height;
    *rhi = fb->full_height - fb->y0 - 1;
}

static int64_t min3(int64_t a, int64_t b, int64_t c)
{
    return a < b ? (a < c ? a : c) : (b < c ? b : c);
}

static int64_t max3(int64_t a, int64_t b, int64_t c)
{
    return a > b ? (a > c ? a : c) : (b > c ? b : c);
}

/* floor(a / 256) and ceil(a / 256) of a snapped coordinate (|a| < 2^24,
 * snap): shifted while positive, so without a division or a branch. */
#define PX_BIAS ((int64_t)1 << 30)
static int64_t floor_px(int64_t a)
{
    return ((a + PX_BIAS) >> 8) - (PX_BIAS >> 8);
}

static int64_t ceil_px(int64_t a)
{
    return ((a + PX_BIAS + SUBPIXEL - 1) >> 8) - (PX_BIAS >> 8);
}

/* The pixel centres a set-up triangle's bounding box holds, clipped to the
 * framebuffer band: columns [b[0], b[1]], rows [b[2], b[3]] (GL rows, y up).
 * Empty when b[0] > b[1] or b[2] > b[3]. */
void sl_pixel_box(const sl_framebuffer *fb, const int64_t *X, const int64_t *Y, int64_t b[4])
{
    int64_t rlo, rhi;
    band_rows(fb, &rlo, &rhi);
    b[0] = ceil_px(min3(X[0], X[1], X[2]));
    b[1] = floor_px(max3(X[0], X[1], X[2]));
    b[2] = ceil_px(min3(Y[0], Y[1], Y[2]));
    b[3] = floor_px(max3(Y[0], Y[1], Y[2]));
    if (b[0] < 0)
        b[0] = 0;
    if (b[1] > fb->full_width - 1)
        b[1] = fb->full_width - 1;
    if (b[2] < rlo)
        b[2] = rlo;
    if (b[3] > rhi)
        b[3] = rhi;
}

/* The edge walk: each row's first and last column from the edges' DDA. */
static SL_NOINLINE void walk(sl_renderer *r, sl_tri *t, const int64_t *X, const int64_t *Y,
                             const int64_t *box)
{
    edge e[3];
    int64_t row, lo, hi, wmax = r->fb->full_width - 1;
    edges_setup(e, X, Y, box);
    for (row = box[2]; row <= box[3]; row++) {
        edges_row(e, row, wmax, &lo, &hi);
        if (lo <= hi)
            sl_shade_span(r, t, (int)row, (int)lo, (int)hi);
    }
}

/* A narrow triangle: every centre of its box is tested against the three
 * edge functions (E >= bias, the same test the walk solves in closed
 * form), E stepped by its exact integer increments; no division.  A
 * triangle is convex, so a row's centres inside are consecutive. */
static SL_NOINLINE void walk_small(sl_renderer *r, sl_tri *t, const int64_t *X, const int64_t *Y,
                       const int64_t *box)
{
    int64_t E[3], ex[3], ey[3], bias[3], row;
    int i;
    for (i = 0; i < 3; i++) {
        int j = (i + 1) % 3;
        int64_t A = Y[i] - Y[j], dx = X[j] - X[i];
        ex[i] = SUBPIXEL * A;  /* E one column right */
        ey[i] = SUBPIXEL * dx; /* E one row up */
        bias[i] = (A > 0 || (A == 0 && dx > 0)) ? 0 : 1;
        E[i] = dx * (box[2] * SUBPIXEL - Y[i]) + A * (box[0] * SUBPIXEL - X[i]);
    }
    for (row = box[2]; row <= box[3]; row++) {
        int64_t e0 = E[0], e1 = E[1], e2 = E[2], x, lo = -1, hi = -2;
        for (x = box[0]; x <= box[1]; x++, e0 += ex[0], e1 += ex[1], e2 += ex[2]) {
            /* & rather than &&, and selects: no branch on the edges */
            int in = (e0 >= bias[0]) & (e1 >= bias[1]) & (e2 >= bias[2]);
            lo = in && lo < 0 ? x : lo;
            hi = in ? x : hi;
        }
        if (lo <= hi)
            sl_shade_span(r, t, (int)row, (int)lo, (int)hi);
        for (i = 0; i < 3; i++)
            E[i] += ey[i];
    }
}

/* The walk, or centre by centre for a narrow triangle: the same pixels. */
static inline void scan(sl_renderer *r, sl_tri *t, const int64_t *X, const int64_t *Y,
                        const int64_t *box)
{
    if (box[1] - box[0] < r->small_box)
        walk_small(r, t, X, Y, box);
    else
        walk(r, t, X, Y, box);
}

int sl_setup_has_pixels(sl_renderer *r, const sl_setup *s)
{
    if (s->box[0] <= s->box[1] && s->box[2] <= s->box[3])
        return 1;
    r->stats.triangles_empty++;
    return 0;
}

void sl_project_vertex(const sl_renderer *r, const float *c, sl_wvert *o)
{
    const sl_framebuffer *fb = r->fb;
    float sx = 0.5f * (float)fb->full_width, sy = 0.5f * (float)fb->full_height;
    o->iw = 1.0f / c[3];
    o->wx = c[0] * o->iw * sx + sx;
    o->wy = c[1] * o->iw * sy + sy;
    o->wz = c[2] * o->iw * 0.5f + 0.5f;
    o->X = snap(o->wx);
    o->Y = snap(o->wy);
    o->ok = sl_wvert_ok(o);
}

/* Facing and culling come first, from the snapped positions alone: a
 * culled triangle costs one determinant. */
int sl_setup_from(sl_renderer *r, const sl_wvert *a, const sl_wvert *b, const sl_wvert *c,
                  sl_setup *s)
{
    int64_t det;
    if (!(a->ok && b->ok && c->ok))
        return 0; /* a clipped vertex at w = 0, or overflow in clipping */
    det = (b->X - a->X) * (c->Y - a->Y) - (c->X - a->X) * (b->Y - a->Y);
    if (det == 0)
        return 0;
    s->back = det < 0;
    if (s->back && r->opts.cull_back) {
        r->stats.triangles_culled++;
        return 0;
    }
    sl_setup_inside(r, a, b, c, s->back, s);
    return 1;
}

void sl_setup_inside(const sl_renderer *r, const sl_wvert *a, const sl_wvert *b, const sl_wvert *c,
                     int back, sl_setup *s)
{
    const sl_wvert *v[3];
    int i;
    v[0] = a; v[1] = b; v[2] = c;
    s->back = back;
    for (i = 0; i < 3; i++) {
        s->wx[i] = v[i]->wx;
        s->wy[i] = v[i]->wy;
        s->wz[i] = v[i]->wz;
        s->iw[i] = v[i]->iw;
        s->X[i] = v[i]->X;
        s->Y[i] = v[i]->Y;
    }
    sl_pixel_box(r->fb, s->X, s->Y, s->box);
}

int sl_setup_triangle(sl_renderer *r, const float *c0, const float *c1, const float *c2,
                      sl_setup *s)
{
    sl_wvert w[3];
    sl_project_vertex(r, c0, &w[0]);
    sl_project_vertex(r, c1, &w[1]);
    sl_project_vertex(r, c2, &w[2]);
    return sl_setup_from(r, &w[0], &w[1], &w[2], s);
}

static void swap_f(float *a, float *b)
{
    float t = *a;
    *a = *b;
    *b = t;
}

static void swap_i(int64_t *a, int64_t *b)
{
    int64_t t = *a;
    *a = *b;
    *b = t;
}

void sl_raster_triangle(sl_renderer *r, const sl_prim *p, const sl_cvert *v0,
                        const sl_cvert *v1, const sl_cvert *v2, sl_setup *s)
{
    const sl_cvert *v[3];
    const int64_t *box = s->box;
    sl_tri t;
    if (r->count_only) {
        r->stats.triangles_drawn++;
        return;
    }
    v[0] = v0; v[1] = v1; v[2] = v2;
    if (s->back) { /* make it counter-clockwise; attributes travel with vertices */
        v[1] = v2;
        v[2] = v1;
        swap_i(&s->X[1], &s->X[2]);
        swap_i(&s->Y[1], &s->Y[2]);
        swap_f(&s->wx[1], &s->wx[2]);
        swap_f(&s->wy[1], &s->wy[2]);
        swap_f(&s->wz[1], &s->wz[2]);
        swap_f(&s->iw[1], &s->iw[2]);
    }
    sl_tri_setup(&t, r, p, v, s->wx, s->wy, s->wz, s->iw, s->back && r->opts.two_sided);
    r->stats.triangles_drawn++;
    if ((t.mode == SL_SHADE_FLAT || t.mode == SL_SHADE_GOURAUD) && !SL_TRI_TEXTURED(&t) &&
        sl_raster_rows_sse2(r, &t, s->X, s->Y, box))
        return;
    scan(r, &t, s->X, s->Y, box);
}

/* The planes of r/w, g/w, b/w of the corners' colours (spec 0) or
 * specular parts (spec 1) of one side. */
static void colour_planes(sl_plane pl[3], const sl_tri_shape *g, const sl_xvertex *const v[3],
                          int spec, int side, const float iw[3])
{
    sl_vec3 c0 = spec ? v[0]->spec[side] : v[0]->color[side];
    sl_vec3 c1 = spec ? v[1]->spec[side] : v[1]->color[side];
    sl_vec3 c2 = spec ? v[2]->spec[side] : v[2]->color[side];
    sl_plane_setup(&pl[0], g, c0.x * iw[0], c1.x * iw[1], c2.x * iw[2]);
    sl_plane_setup(&pl[1], g, c0.y * iw[0], c1.y * iw[1], c2.y * iw[2]);
    sl_plane_setup(&pl[2], g, c0.z * iw[0], c1.z * iw[1], c2.z * iw[2]);
}

/* A flat or Gouraud triangle inside the clip volume, from its cached
 * corners (lit, for Gouraud): what sl_raster_triangle does with their
 * varyings, without building them. */
void sl_raster_cached(sl_renderer *r, const sl_xvertex *const xv[3], int back, const int64_t box[4],
                      const sl_vec3 flat[2])
{
    const sl_xvertex *v[3];
    float wx[3], wy[3], iw[3], a[3];
    int64_t X[3], Y[3];
    int i, k, affine = r->opts.interp == SL_INTERP_AFFINE;
    sl_tri_shape g;
    sl_tri t;
    if (r->count_only) {
        r->stats.triangles_drawn++;
        return;
    }
    v[0] = xv[0];
    v[1] = back ? xv[2] : xv[1]; /* counter-clockwise */
    v[2] = back ? xv[1] : xv[2];
    t.mode = r->opts.shading;
    t.side = back && r->opts.two_sided;
    t.sep_spec = r->opts.separate_specular != 0;
    t.nvary = t.mode == SL_SHADE_FLAT ? 0 : t.sep_spec ? 6 : 3;
    t.rgb888_zf32 = SL_SPAN_SPECIALIZE && r->fb->depth && r->fb->format == SL_RGB888;
    t.simd = SL_SIMD && r->simd;
    t.flat_bytes = 0;
    if (t.mode == SL_SHADE_FLAT) {
        t.flat = flat[t.side];
        t.flat_bytes = (int)sl_pixel_bytes(r->fb->format);
        sl_row_store(t.flat_px, r->fb->format, 0, t.flat);
    }
    for (i = 0; i < 3; i++) {
        wx[i] = v[i]->win.wx;
        wy[i] = v[i]->win.wy;
        iw[i] = affine ? 1.0f : v[i]->win.iw;
        X[i] = v[i]->win.X;
        Y[i] = v[i]->win.Y;
        a[i] = v[i]->win.wz;
    }
    sl_tri_shape_init(&g, wx, wy);
    sl_plane_setup(&t.z, &g, a[0], a[1], a[2]);
    sl_plane_setup(&t.w, &g, iw[0], iw[1], iw[2]);
    for (k = 0; k < t.nvary; k += 3) /* colour/w, then specular/w */
        colour_planes(&t.vary[k], &g, v, k ? 1 : 0, t.side, iw);
    t.span = sl_span_rows;
    r->stats.triangles_drawn++;
    if (!sl_raster_rows_sse2(r, &t, X, Y, box))
        scan(r, &t, X, Y, box);
}
