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

#define SUBPIXEL 256 /* 1/256 pixel: llvmpipe's FIXED_ORDER 8 */

typedef struct edge {
    int64_t A;      /* dE/dX */
    int64_t dx, ax, ay, dy; /* for B(Y) = dx*(Y-ay) + dy*ax */
    int64_t bias;
} edge;

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

static int64_t ceil_div(int64_t a, int64_t b) /* b > 0 */
{
    return -floor_div(-a, b);
}

static void edge_setup(edge *e, int64_t ax, int64_t ay, int64_t bx, int64_t by)
{
    int owns;
    e->A = ay - by;
    e->dx = bx - ax;
    e->dy = by - ay;
    e->ax = ax;
    e->ay = ay;
    owns = e->A > 0 || (e->A == 0 && e->dx > 0); /* left edge, or bottom edge */
    e->bias = owns ? 0 : 1;
}

/* Narrows [*lo, *hi] to the columns of row Y (fixed point) that edge e
 * admits; returns 0 when the row is empty. */
static int edge_span(const edge *e, int64_t Y, int64_t *lo, int64_t *hi)
{
    int64_t B = e->dx * (Y - e->ay) + e->dy * e->ax;
    if (e->A > 0) {
        int64_t x = ceil_div(e->bias - B, SUBPIXEL * e->A);
        if (x > *lo)
            *lo = x;
    } else if (e->A < 0) {
        int64_t x = floor_div(B - e->bias, SUBPIXEL * -e->A);
        if (x < *hi)
            *hi = x;
    } else if (B < e->bias) {
        return 0;
    }
    return *lo <= *hi;
}

static int64_t snap(float v)
{
    return (int64_t)lrintf((v - 0.5f) * (float)SUBPIXEL);
}

/* a(x,y) = a0 + dadx (x - x0) + dady (y - y0) through three vertices. */
static void plane_setup(sl_plane *pl, const float *wx, const float *wy, float a0, float a1,
                        float a2, float inv_area)
{
    float dx1 = wx[1] - wx[0], dy1 = wy[1] - wy[0];
    float dx2 = wx[2] - wx[0], dy2 = wy[2] - wy[0];
    float da1 = a1 - a0, da2 = a2 - a0;
    pl->dx = (da1 * dy2 - da2 * dy1) * inv_area;
    pl->dy = (da2 * dx1 - da1 * dx2) * inv_area;
    pl->a0 = a0 - pl->dx * wx[0] - pl->dy * wy[0];
}

static void setup_planes(sl_tri *t, const sl_renderer *r, const sl_prim *p,
                         const sl_cvert *v[3], const float *wx, const float *wy,
                         const float *wz, const float *iw, int side)
{
    float area = (wx[1] - wx[0]) * (wy[2] - wy[0]) - (wx[2] - wx[0]) * (wy[1] - wy[0]);
    /* A sliver whose float area vanishes although its snapped one does not
     * gets constant attributes (those of vertex 0) instead of NaN gradients. */
    float inv_area = (area > 1e-30f || area < -1e-30f) && area - area == 0.0f ? 1.0f / area : 0.0f;
    int affine = r->opts.interp == SL_INTERP_AFFINE;
    int k, first = side ? p->side_offset : 0;
    plane_setup(&t->z, wx, wy, wz[0], wz[1], wz[2], inv_area);
    plane_setup(&t->w, wx, wy, affine ? 1.0f : iw[0], affine ? 1.0f : iw[1],
                affine ? 1.0f : iw[2], inv_area);
    for (k = 0; k < t->nvary; k++) {
        float a[3];
        int i;
        for (i = 0; i < 3; i++)
            a[i] = v[i]->v[first + k] * (affine ? 1.0f : iw[i]); /* a/w */
        plane_setup(&t->vary[k], wx, wy, a[0], a[1], a[2], inv_area);
    }
}

/* Rows of the GL window (y up) that the framebuffer band holds. */
static void band_rows(const sl_framebuffer *fb, int64_t *rlo, int64_t *rhi)
{
    *rlo = fb->full_height - fb->y0 - fb->height;
    *rhi = fb->full_height - fb->y0 - 1;
}

static void walk(sl_renderer *r, sl_tri *t, const int64_t *X, const int64_t *Y)
{
    edge e[3];
    int64_t ylo, yhi, rlo, rhi, row;
    int i;
    for (i = 0; i < 3; i++)
        edge_setup(&e[i], X[i], Y[i], X[(i + 1) % 3], Y[(i + 1) % 3]);
    ylo = ceil_div(Y[0] < Y[1] ? (Y[0] < Y[2] ? Y[0] : Y[2]) : (Y[1] < Y[2] ? Y[1] : Y[2]), SUBPIXEL);
    yhi = floor_div(Y[0] > Y[1] ? (Y[0] > Y[2] ? Y[0] : Y[2]) : (Y[1] > Y[2] ? Y[1] : Y[2]), SUBPIXEL);
    band_rows(r->fb, &rlo, &rhi);
    if (ylo < rlo)
        ylo = rlo;
    if (yhi > rhi)
        yhi = rhi;
    for (row = ylo; row <= yhi; row++) {
        int64_t lo = 0, hi = r->fb->full_width - 1, Yf = row * SUBPIXEL;
        if (!edge_span(&e[0], Yf, &lo, &hi) || !edge_span(&e[1], Yf, &lo, &hi) ||
            !edge_span(&e[2], Yf, &lo, &hi))
            continue;
        sl_shade_span(r, t, (int)row, (int)lo, (int)hi);
    }
}

void sl_raster_triangle(sl_renderer *r, const sl_prim *p, const sl_cvert *v0,
                        const sl_cvert *v1, const sl_cvert *v2)
{
    const sl_framebuffer *fb = r->fb;
    const sl_cvert *v[3];
    float wx[3], wy[3], wz[3], iw[3];
    float sx = 0.5f * (float)fb->full_width, sy = 0.5f * (float)fb->full_height;
    int64_t X[3], Y[3], det;
    int i, back;
    sl_tri t;

    v[0] = v0; v[1] = v1; v[2] = v2;
    for (i = 0; i < 3; i++) {
        iw[i] = 1.0f / v[i]->clip[3];
        wx[i] = v[i]->clip[0] * iw[i] * sx + sx;
        wy[i] = v[i]->clip[1] * iw[i] * sy + sy;
        wz[i] = v[i]->clip[2] * iw[i] * 0.5f + 0.5f;
        X[i] = snap(wx[i]);
        Y[i] = snap(wy[i]);
    }
    det = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (det == 0)
        return;
    back = det < 0;
    if (back && r->opts.cull_back) {
        r->stats.triangles_culled++;
        return;
    }
    if (back) { /* make it counter-clockwise; attributes travel with vertices */
        const sl_cvert *tv = v[1]; int64_t ti; float tf;
        v[1] = v[2]; v[2] = tv;
        ti = X[1]; X[1] = X[2]; X[2] = ti;
        ti = Y[1]; Y[1] = Y[2]; Y[2] = ti;
        tf = wx[1]; wx[1] = wx[2]; wx[2] = tf;
        tf = wy[1]; wy[1] = wy[2]; wy[2] = tf;
        tf = wz[1]; wz[1] = wz[2]; wz[2] = tf;
        tf = iw[1]; iw[1] = iw[2]; iw[2] = tf;
    }
    sl_tri_init(&t, r, p, back && r->opts.two_sided);
    setup_planes(&t, r, p, v, wx, wy, wz, iw, t.side);
    r->stats.triangles_drawn++;
    walk(r, &t, X, Y);
}
