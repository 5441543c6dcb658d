/* obj_tri.c — an OBJ file's polygons cut into triangles (obj_build.h).
 *
 * A polygon is projected onto the plane of its Newell normal (the best-fit
 * plane of a non-planar one), in a frame whose third axis is that normal,
 * so that the polygon winds counter-clockwise there.  A convex polygon (every
 * turn to the left, one turn in all) is fanned from its first corner, the
 * triangles every OBJ reader makes of it.  Any other is cut by ear
 * clipping: a corner whose turn is to the left and whose triangle with its
 * two neighbours holds no other remaining corner (on its edges counts as
 * in) is cut off, until three corners remain.  When no corner is an ear,
 * a corner on a straight line (or a spike) is cut off instead, a triangle
 * of no area.  When there is none of those either (a polygon that crosses
 * itself, or one folded onto a line), or the search exceeds its budget of
 * 8 k^2 point tests for k corners, the corners left are fanned and the face
 * is counted as failed, for the loader's warning; so is a polygon whose
 * Newell normal is zero (no plane: no area, or lobes of opposite turn
 * that cancel), which is fanned.  Every polygon of k
 * corners gives k - 2 triangles, in its own orientation.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include "obj_build.h"

typedef struct poly {
    double *x, *y;            /* the corners in the plane */
    int *next, *prev;
    long budget;              /* point tests left */
} poly;

/* Twice the signed area of (a, b, c): > 0 when it turns left. */
static double turn(const poly *p, int a, int b, int c)
{
    return (p->x[b] - p->x[a]) * (p->y[c] - p->y[a]) - (p->y[b] - p->y[a]) * (p->x[c] - p->x[a]);
}

/* Projects face f onto the plane of its Newell normal; 0 when that normal
 * is zero (no plane). */
static int project(const sl_obj_data *d, const sl_obj_face *f, poly *p)
{
    double n[3] = {0.0, 0.0, 0.0}, u[3], v[3], len;
    int i;
    for (i = 0; i < f->count; i++) {
        sl_vec3 a = d->v[d->c[f->first + i].p], b = d->v[d->c[f->first + (i + 1) % f->count].p];
        n[0] += ((double)a.y - b.y) * ((double)a.z + b.z);
        n[1] += ((double)a.z - b.z) * ((double)a.x + b.x);
        n[2] += ((double)a.x - b.x) * ((double)a.y + b.y);
    }
    len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0.0) || !(len < HUGE_VAL))
        return 0;
    n[0] /= len, n[1] /= len, n[2] /= len;
    /* u: perpendicular to n, from the axis least along it; v = n x u */
    if (fabs(n[0]) <= fabs(n[1]) && fabs(n[0]) <= fabs(n[2]))
        u[0] = 0.0, u[1] = n[2], u[2] = -n[1];
    else if (fabs(n[1]) <= fabs(n[2]))
        u[0] = -n[2], u[1] = 0.0, u[2] = n[0];
    else
        u[0] = n[1], u[1] = -n[0], u[2] = 0.0;
    len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    u[0] /= len, u[1] /= len, u[2] /= len;
    v[0] = n[1] * u[2] - n[2] * u[1];
    v[1] = n[2] * u[0] - n[0] * u[2];
    v[2] = n[0] * u[1] - n[1] * u[0];
    for (i = 0; i < f->count; i++) {
        sl_vec3 a = d->v[d->c[f->first + i].p];
        p->x[i] = a.x * u[0] + a.y * u[1] + a.z * u[2];
        p->y[i] = a.x * v[0] + a.y * v[1] + a.z * v[2];
    }
    return 1;
}

/* Convex: no turn to the right and the turns add up to one full turn (a
 * pentagram turns left at every corner, but twice around). */
static int convex(const poly *p, int k)
{
    double sum = 0.0;
    int i;
    for (i = 0; i < k; i++) {
        int a = (i + k - 1) % k, c = (i + 1) % k;
        double ex = p->x[i] - p->x[a], ey = p->y[i] - p->y[a];
        double fx = p->x[c] - p->x[i], fy = p->y[c] - p->y[i];
        double cr = ex * fy - ey * fx;
        if (cr < 0.0)
            return 0;
        sum += atan2(cr, ex * fx + ey * fy);
    }
    return fabs(sum - 2.0 * SL_PI) < 1e-6;
}

/* Whether corner b (between a and c) is an ear: a left turn with no other
 * remaining corner in or on its triangle (corners at a, b or c's place
 * excepted). */
static int is_ear(poly *p, int a, int b, int c)
{
    int q;
    if (!(turn(p, a, b, c) > 0.0))
        return 0;
    for (q = p->next[c]; q != a; q = p->next[q]) {
        if (--p->budget < 0)
            return 0;
        if ((p->x[q] == p->x[a] && p->y[q] == p->y[a]) ||
            (p->x[q] == p->x[b] && p->y[q] == p->y[b]) ||
            (p->x[q] == p->x[c] && p->y[q] == p->y[c]))
            continue;
        if (turn(p, a, b, q) >= 0.0 && turn(p, b, c, q) >= 0.0 && turn(p, c, a, q) >= 0.0)
            return 0;
    }
    return 1;
}

/* A remaining corner to cut: an ear, else one on a line with its
 * neighbours; -1 when there is none. */
static int find_cut(poly *p, int start, int left)
{
    int b = start, i, best = -1;
    double flat = HUGE_VAL;
    for (i = 0; i < left; i++, b = p->next[b]) {
        double t;
        if (is_ear(p, p->prev[b], b, p->next[b]))
            return b;
        t = fabs(turn(p, p->prev[b], b, p->next[b]));
        if (t < flat)
            flat = t, best = b;
    }
    return flat == 0.0 ? best : -1;
}

/* Cuts face f (k > 3 corners, projected into p) into k - 2 triangles of
 * corner numbers at out; 0 when ear clipping failed and the rest was fanned. */
static int clip(poly *p, int k, int *out)
{
    int i, start = 0, left = k, ok = 1;
    for (i = 0; i < k; i++) {
        p->next[i] = (i + 1) % k;
        p->prev[i] = (i + k - 1) % k;
    }
    p->budget = 8L * k * k;
    while (left > 3) {
        int b = ok ? find_cut(p, start, left) : -1;
        if (b < 0) { /* fan what is left from start */
            b = p->next[start];
            ok = 0;
        }
        *out++ = p->prev[b], *out++ = b, *out++ = p->next[b];
        p->next[p->prev[b]] = p->next[b];
        p->prev[p->next[b]] = p->prev[b];
        if (ok)
            start = p->next[b];
        left--;
    }
    *out++ = p->prev[start], *out++ = start, *out++ = p->next[start];
    return ok;
}

int sl_obj_triangles(const sl_obj_data *d, const uint32_t *cv, uint32_t *tri, uint16_t *tm,
                     int *first_line)
{
    int fi, i, t = 0, kmax = 3, failed = 0, *corner;
    poly p;
    for (fi = 0; fi < d->nf; fi++)
        kmax = d->f[fi].count > kmax ? d->f[fi].count : kmax;
    p.x = malloc((size_t)kmax * sizeof *p.x);
    p.y = malloc((size_t)kmax * sizeof *p.y);
    p.next = malloc((size_t)kmax * sizeof *p.next);
    p.prev = malloc((size_t)kmax * sizeof *p.prev);
    corner = malloc((size_t)kmax * 3 * sizeof *corner);
    if (!p.x || !p.y || !p.next || !p.prev || !corner)
        failed = -1;
    for (fi = 0; fi < d->nf && failed >= 0; fi++) {
        const sl_obj_face *f = &d->f[fi];
        int k = f->count, flat = k > 3 && !project(d, f, &p);
        int fan = k == 3 || flat || convex(&p, k);
        if ((flat || (!fan && !clip(&p, k, corner))) && failed++ == 0)
            *first_line = f->line;
        for (i = 0; i < k - 2; i++, t++) {
            int j;
            for (j = 0; j < 3; j++)
                tri[3 * t + j] = cv[f->first + (fan ? (j ? i + j : 0) : corner[3 * i + j])];
            if (tm)
                tm[t] = (uint16_t)f->material;
        }
    }
    free(p.x);
    free(p.y);
    free(p.next);
    free(p.prev);
    free(corner);
    return failed;
}
