/* gen_teapot.c — writes Newell's teapot as an OBJ file of triangles.
 *
 * Build and run from the top of the tree:
 *
 *     cc -std=c99 -O2 tools/teapot/gen_teapot.c -lm -o build/gen_teapot
 *     build/gen_teapot 8 > models/teapot.obj
 *
 * The argument is the number of quads along each side of a patch (1..32,
 * default 8).  Each of the 32 bicubic Bezier patches of patches.h is
 * evaluated on an (n+1) x (n+1) grid; points that coincide (the seams
 * between patches, the poles of the lid and the bottom) are welded into
 * one vertex; triangles that collapse to zero area at a pole are dropped.
 * The triangles are then oriented consistently across shared edges, and
 * each connected piece (body with rim and bottom, lid, handle, spout) is
 * turned so its normals point outward: the flux of (x - c) through it is
 * positive, c the centre of the bounding box.  The output is y up (the
 * data's z), centred on the bounding box and scaled so every vertex lies
 * within distance 1 of the centre.  It has no vn lines and one smoothing
 * group (`s 1`): the loader generates normals with its crease angle, which
 * keeps the rim, the lid's edge, the spout's tip and the knob sharp.
 * Statistics go to stderr.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "patches.h"

#define WELD_EPS 1e-7

typedef struct { double x, y, z; } vec;
typedef struct { int v[3]; } tri;
typedef struct { int a, b, t, k, fwd; } edge; /* a < b; edge k of triangle t; fwd: a -> b */

static vec *verts;
static int nverts;
static tri *tris;
static int ntris;

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) {
        fprintf(stderr, "gen_teapot: out of memory\n");
        exit(1);
    }
    return p;
}

static vec sub(vec a, vec b) { vec r = {a.x - b.x, a.y - b.y, a.z - b.z}; return r; }
static vec cross(vec a, vec b)
{
    vec r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    return r;
}
static double dot(vec a, vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static void bernstein(double t, double b[4])
{
    double s = 1.0 - t;
    b[0] = s * s * s;
    b[1] = 3.0 * t * s * s;
    b[2] = 3.0 * t * t * s;
    b[3] = t * t * t;
}

/* Point (u, v) of patch p, turned from z up to y up: (x, y, z) -> (x, z, -y). */
static vec patch_point(int p, double u, double v)
{
    double bu[4], bv[4], x = 0.0, y = 0.0, z = 0.0;
    int i, j;
    bernstein(u, bu);
    bernstein(v, bv);
    for (i = 0; i < 4; i++) {
        for (j = 0; j < 4; j++) {
            const double *c = teapot_point[teapot_patch[p][4 * i + j] - 1];
            double w = bu[i] * bv[j];
            x += w * c[0];
            y += w * c[1];
            z += w * c[2];
        }
    }
    {
        vec r = {x, z, -y};
        return r;
    }
}

static int weld(vec p)
{
    int i;
    for (i = 0; i < nverts; i++)
        if (fabs(verts[i].x - p.x) < WELD_EPS && fabs(verts[i].y - p.y) < WELD_EPS &&
            fabs(verts[i].z - p.z) < WELD_EPS)
            return i;
    verts[nverts] = p;
    return nverts++;
}

static void add_tri(int a, int b, int c)
{
    vec n = cross(sub(verts[b], verts[a]), sub(verts[c], verts[a]));
    if (a == b || b == c || a == c || dot(n, n) < 1e-20)
        return;
    tris[ntris].v[0] = a;
    tris[ntris].v[1] = b;
    tris[ntris].v[2] = c;
    ntris++;
}

static void tessellate(int n)
{
    int p, i, j, *idx = xmalloc((size_t)(n + 1) * (n + 1) * sizeof *idx);
    verts = xmalloc((size_t)TEAPOT_NPATCHES * (n + 1) * (n + 1) * sizeof *verts);
    tris = xmalloc((size_t)TEAPOT_NPATCHES * n * n * 2 * sizeof *tris);
    for (p = 0; p < TEAPOT_NPATCHES; p++) {
        for (i = 0; i <= n; i++)
            for (j = 0; j <= n; j++)
                idx[i * (n + 1) + j] = weld(patch_point(p, (double)i / n, (double)j / n));
        for (i = 0; i < n; i++) {
            for (j = 0; j < n; j++) {
                int a = idx[i * (n + 1) + j], b = idx[(i + 1) * (n + 1) + j];
                int c = idx[(i + 1) * (n + 1) + j + 1], d = idx[i * (n + 1) + j + 1];
                add_tri(a, b, c);
                add_tri(a, c, d);
            }
        }
    }
    free(idx);
}

static int edge_cmp(const void *pa, const void *pb)
{
    const edge *a = pa, *b = pb;
    if (a->a != b->a)
        return a->a < b->a ? -1 : 1;
    if (a->b != b->b)
        return a->b < b->b ? -1 : 1;
    return (a->t > b->t) - (a->t < b->t);
}

static edge *sorted_edges(void)
{
    edge *e = xmalloc((size_t)ntris * 3 * sizeof *e);
    int t, k;
    for (t = 0; t < ntris; t++) {
        for (k = 0; k < 3; k++) {
            int a = tris[t].v[k], b = tris[t].v[(k + 1) % 3];
            edge *x = &e[3 * t + k];
            x->a = a < b ? a : b;
            x->b = a < b ? b : a;
            x->t = t;
            x->k = k;
            x->fwd = a < b;
        }
    }
    qsort(e, (size_t)ntris * 3, sizeof *e, edge_cmp);
    return e;
}

/* The other triangle on edge k of the sorted list (and its index), or -1. */
static int partner(const edge *e, int ne, int k, int *other)
{
    int lo = k, hi = k;
    while (lo > 0 && e[lo - 1].a == e[k].a && e[lo - 1].b == e[k].b)
        lo--;
    while (hi + 1 < ne && e[hi + 1].a == e[k].a && e[hi + 1].b == e[k].b)
        hi++;
    if (hi - lo != 1)
        return hi == lo ? -1 : -2;
    *other = lo == k ? hi : lo;
    return e[*other].t;
}

static void flip(int t)
{
    int s = tris[t].v[1];
    tris[t].v[1] = tris[t].v[2];
    tris[t].v[2] = s;
}

/* Flood fill from triangle `seed`, turning neighbours to match; returns
 * the component's flux of (x - c). */
static double orient_component(int seed, int *comp, int id, const edge *e, int *where, vec c)
{
    int *queue = xmalloc((size_t)ntris * sizeof *queue), head = 0, tail = 0, ne = 3 * ntris;
    double flux = 0.0;
    comp[seed] = id;
    queue[tail++] = seed;
    while (head < tail) {
        int t = queue[head++], k;
        vec a = verts[tris[t].v[0]], b = verts[tris[t].v[1]], d = verts[tris[t].v[2]];
        vec m = {(a.x + b.x + d.x) / 3 - c.x, (a.y + b.y + d.y) / 3 - c.y, (a.z + b.z + d.z) / 3 - c.z};
        flux += dot(cross(sub(b, a), sub(d, a)), m);
        for (k = 0; k < 3; k++) {
            int other, u = tris[t].v[k], v = tris[t].v[(k + 1) % 3];
            int ek = where[3 * t + k], t2 = partner(e, ne, ek, &other);
            if (t2 == -2) {
                fprintf(stderr, "gen_teapot: an edge has more than two triangles\n");
                exit(1);
            }
            if (t2 < 0)
                continue;
            if (comp[t2] < 0) {
                /* t runs u -> v; t2 must run v -> u */
                int fwd_t2 = e[other].fwd, fwd_t = (u < v);
                if (fwd_t2 == fwd_t)
                    flip(t2);
                comp[t2] = id;
                queue[tail++] = t2;
            }
        }
    }
    free(queue);
    return flux;
}

/* Orients every component outward; returns the number of components. */
static int orient(void)
{
    edge *e = sorted_edges();
    int *where = xmalloc((size_t)ntris * 3 * sizeof *where);
    int *comp = xmalloc((size_t)ntris * sizeof *comp);
    int i, t, ncomp = 0;
    vec lo = verts[0], hi = verts[0], c;
    for (i = 1; i < nverts; i++) {
        lo.x = fmin(lo.x, verts[i].x); hi.x = fmax(hi.x, verts[i].x);
        lo.y = fmin(lo.y, verts[i].y); hi.y = fmax(hi.y, verts[i].y);
        lo.z = fmin(lo.z, verts[i].z); hi.z = fmax(hi.z, verts[i].z);
    }
    c.x = 0.5 * (lo.x + hi.x);
    c.y = 0.5 * (lo.y + hi.y);
    c.z = 0.5 * (lo.z + hi.z);
    for (i = 0; i < 3 * ntris; i++)
        where[3 * e[i].t + e[i].k] = i;
    for (t = 0; t < ntris; t++)
        comp[t] = -1;
    for (t = 0; t < ntris; t++) {
        if (comp[t] >= 0)
            continue;
        if (orient_component(t, comp, ncomp, e, where, c) < 0.0)
            for (i = 0; i < ntris; i++)
                if (comp[i] == ncomp)
                    flip(i);
        ncomp++;
    }
    free(e);
    free(where);
    free(comp);
    return ncomp;
}

/* Counts boundary edges; exits if a shared edge runs the same way twice. */
static int check(void)
{
    edge *e = sorted_edges();
    int i, boundary = 0, ne = 3 * ntris;
    for (i = 0; i < ne; i++) {
        int other, t2 = partner(e, ne, i, &other);
        if (t2 == -1)
            boundary++;
        else if (t2 >= 0 && e[other].fwd == e[i].fwd) {
            fprintf(stderr, "gen_teapot: triangles %d and %d disagree in orientation\n",
                    e[i].t, t2);
            exit(1);
        }
    }
    free(e);
    return boundary;
}

static void write_obj(int n, int ncomp, int boundary)
{
    vec lo = verts[0], hi = verts[0], c;
    double r = 0.0;
    int i;
    for (i = 1; i < nverts; i++) {
        lo.x = fmin(lo.x, verts[i].x); hi.x = fmax(hi.x, verts[i].x);
        lo.y = fmin(lo.y, verts[i].y); hi.y = fmax(hi.y, verts[i].y);
        lo.z = fmin(lo.z, verts[i].z); hi.z = fmax(hi.z, verts[i].z);
    }
    c.x = 0.5 * (lo.x + hi.x);
    c.y = 0.5 * (lo.y + hi.y);
    c.z = 0.5 * (lo.z + hi.z);
    for (i = 0; i < nverts; i++) {
        vec d = sub(verts[i], c);
        r = fmax(r, sqrt(dot(d, d)));
    }
    printf("# Newell's teapot: 32 bicubic Bezier patches, %d x %d quads each,\n", n, n);
    printf("# written by tools/teapot/gen_teapot.c.  y up, centred, within radius 1.\n");
    printf("# %d vertices, %d triangles, %d pieces, %d open edges (the lid's and the\n",
           nverts, ntris, ncomp, boundary);
    printf("# rim's edges, the ends of spout and handle).  No vn: normals are generated.\n");
    printf("o teapot\ns 1\n");
    for (i = 0; i < nverts; i++) {
        vec d = sub(verts[i], c);
        printf("v %.6f %.6f %.6f\n", d.x / r + 0.0, d.y / r + 0.0, d.z / r + 0.0);
    }
    for (i = 0; i < ntris; i++)
        printf("f %d %d %d\n", tris[i].v[0] + 1, tris[i].v[1] + 1, tris[i].v[2] + 1);
}

int main(int argc, char **argv)
{
    int n = 8, ncomp, boundary;
    char *end;
    if (argc > 2 || (argc == 2 && ((n = (int)strtol(argv[1], &end, 10)) < 1 || n > 32 || *end))) {
        fprintf(stderr, "usage: gen_teapot [quads per patch side, 1..32] > teapot.obj\n");
        return 2;
    }
    tessellate(n);
    ncomp = orient();
    boundary = check();
    write_obj(n, ncomp, boundary);
    fprintf(stderr, "gen_teapot: %d vertices, %d triangles, %d pieces, %d open edges\n",
            nverts, ntris, ncomp, boundary);
    free(verts);
    free(tris);
    return ferror(stdout) ? 1 : 0;
}
