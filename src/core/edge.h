/* edge.h — the edges of a set-up triangle, as the scanline walk steps them
 * (internal; raster.c and the fused row loops of raster_rows.c).
 *
 * Coordinates are fixed point, 1/SL_SUBPIXEL pixel, relative to the pixel
 * centres.  An edge a -> b of a counter-clockwise triangle has the edge
 * function E(X,Y) = (bx-ax)(Y-ay) - (by-ay)(X-ax), > 0 inside; a centre
 * with E = 0 is in when the edge is a left or a horizontal bottom edge
 * (bias 0), out on the others (bias 1).
 */
#ifndef SCANLIT_EDGE_H
#define SCANLIT_EDGE_H

#include "pipeline.h"

#define SUBPIXEL SL_SUBPIXEL

/* An edge as the walk uses it.  A non-horizontal edge bounds the span by
 * f(Y) = floor((B(Y) - bias) / D), D = 256|A|, B(Y) = E(0,Y): the first
 * column is -f on a left edge (A > 0), the last is f on a right edge
 * (A < 0).  f is stepped from row to row exactly, DDA-style: B grows by
 * 256*dx a row, split into a quotient sq and a remainder sr of D. */
typedef struct edge {
    /* f and rem are kept apart in memory (docs/bench.md: store forwarding);
     * the snapped coordinates and their differences fit 32 bits (|X| <
     * 2^24, snap), their products do not */
    int64_t f;
    int32_t A, dx, dy, ax, ay, bias;
    int64_t D, rem, sq, sr;
} edge;

static inline int64_t edge_B(const edge *e, int64_t Y)
{
    return (int64_t)e->dx * (Y - e->ay) + (int64_t)e->dy * e->ax;
}

/* Sets up edge a -> b and its bound at the first row Y0 (fixed point). */
static inline void edge_setup(edge *e, int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t Y0)
{
    int owns;
    e->A = (int32_t)(ay - by);
    e->dx = (int32_t)(bx - ax);
    e->dy = (int32_t)(by - ay);
    e->ax = (int32_t)ax;
    e->ay = (int32_t)ay;
    owns = e->A > 0 || (e->A == 0 && e->dx > 0); /* left edge, or bottom edge */
    e->bias = owns ? 0 : 1;
    if (e->A != 0) {
        int64_t num = edge_B(e, Y0) - e->bias;
        e->D = (int64_t)SUBPIXEL * (e->A > 0 ? e->A : -e->A);
        e->f = sl_floor_div(num, e->D);
        e->rem = num - e->f * e->D;
        e->sq = sl_floor_div((int64_t)SUBPIXEL * e->dx, e->D);
        e->sr = (int64_t)SUBPIXEL * e->dx - e->sq * e->D;
    }
}

static inline void edge_step(edge *e)
{
    /* the carry without a branch */
    int64_t carry;
    e->rem += e->sr;
    carry = e->rem >= e->D;
    e->rem -= e->D & -carry;
    e->f += e->sq + carry;
}

/* Narrows [*lo, *hi] to the columns of row Y that edge e admits. */
static inline void edge_span(const edge *e, int64_t Y, int64_t *lo, int64_t *hi)
{
    if (e->A > 0) {
        if (-e->f > *lo)
            *lo = -e->f;
    } else if (e->A < 0) {
        if (e->f < *hi)
            *hi = e->f;
    } else if (edge_B(e, Y) < e->bias) {
        *hi = *lo - 1; /* a horizontal edge with the row outside */
    }
}

/* The triangle's three edges (counter-clockwise snapped vertices X, Y),
 * set up at its first row box[2]. */
static inline void edges_setup(edge e[3], const int64_t *X, const int64_t *Y, const int64_t *box)
{
    int i;
    for (i = 0; i < 3; i++)
        edge_setup(&e[i], X[i], Y[i], X[(i + 1) % 3], Y[(i + 1) % 3], box[2] * SUBPIXEL);
}

/* Row `row`'s first and last column, within [0, wmax] (*lo > *hi: none),
 * the edges then stepped to the next row. */
static inline void edges_row(edge e[3], int64_t row, int64_t wmax, int64_t *lo, int64_t *hi)
{
    int64_t Yf = row * SUBPIXEL;
    int i;
    *lo = 0;
    *hi = wmax;
    for (i = 0; i < 3; i++) {
        edge_span(&e[i], Yf, lo, hi);
        if (e[i].A != 0)
            edge_step(&e[i]);
    }
}

#endif
