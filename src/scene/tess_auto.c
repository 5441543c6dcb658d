/* tess_auto.c — `tess auto`: conforming newest-vertex bisection of the
 * procedural shapes, driven by the estimate of tess_error.c.
 *
 * Base meshes: a sphere starts as a cube's 6 faces (2 triangles each)
 * projected onto it, a torus as 8 rings x 4 sides, a plane as one quad;
 * each quad is split along a diagonal, and that diagonal is the refinement
 * edge of both its triangles.  A triangle (v0, v1, v2), counter-clockwise,
 * has refinement edge v0-v1 and newest vertex v2; bisection puts m on
 * v0-v1 (the chord's midpoint carried onto the exact surface, with the
 * surface's exact normal there) and makes (v2, v0, m) and (v1, v2, m).
 *
 * A pass marks the triangles to split: the ones holding most of the
 * estimated squared error, while the sum is above target^2 x the pixels
 * shaded (the fewest whose share is at least half the sum, or 1.5 times the
 * excess when that is less), and every contour triangle whose outline sags
 * more than the outline's tolerance: TESS_SAG_PX pixels at the default
 * target and finer, TESS_SAG_PX x target / TESS_DEFAULT_ERROR for a
 * coarser one (a mesh asked for an error of 8 steps may sag as a uniform
 * mesh of that error does, about 3 pixels, instead of spending most of its
 * triangles on a tenth of a pixel of outline).  Marking an edge creates its midpoint;
 * the closure then marks the refinement edge of every triangle with a
 * marked edge, until none is left, so that bisecting every triangle along
 * its marked refinement edge (again, until no triangle has a marked edge)
 * leaves no hanging vertex: every edge is shared by two triangles, once in
 * each direction, as in the uniform meshes.  Triangles below a tenth of a
 * pixel (flat: two pixels), or whose own mean squared error per pixel is
 * under LOCAL_SHARE x target^2, are not split for shading; the passes stop
 * when nothing is marked or the mesh reaches half of
 * SL_TESS_AUTO_MAX_TRIANGLES, and a pass marks for shading at most a
 * quarter of what is left below it.  Everything is deterministic:
 * the same scene makes the same mesh, bit for bit.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/mesh.h"
#include "tess_auto.h"

#define MIN_AREA 0.1      /* pixels: smaller triangles are not split for shading ... */
#define MIN_AREA_FLAT 2.0 /* ... or, flat, smaller facets than two pixels */
#define MAX_LEVEL 60      /* bisections from the base mesh */
#define LOCAL_SHARE 0.25
#define MAX_PASSES 400
#define NO_VERTEX UINT32_MAX
#define EMPTY_KEY UINT64_MAX

typedef struct ttri {
    uint32_t v[3];        /* v0-v1 the refinement edge, v2 the newest vertex */
    float sq, area, sag;  /* the estimate (tess_estimate) */
    int level;
    int fresh;            /* 1: not estimated yet */
} ttri;

typedef struct tess {
    const tess_view *view;
    sl_vec3 *pos, *nrm;
    int nv, capv;
    ttri *t;
    int nt, capt;
    uint64_t *key;        /* edge (lo << 32 | hi) -> its midpoint, open addressing */
    uint32_t *val;
    size_t hcap, hcount;
    int failed;           /* out of memory */
    double min_area;      /* MIN_AREA or MIN_AREA_FLAT */
    double target2;       /* the target error, squared */
    double sag;           /* the outline's tolerance, pixels */
} tess;

static uint64_t edge_key(uint32_t a, uint32_t b)
{
    return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

static size_t slot_of(const tess *ts, uint64_t k)
{
    size_t i = (size_t)((k * 0x9E3779B97F4A7C15ull) >> 17) & (ts->hcap - 1);
    while (ts->key[i] != EMPTY_KEY && ts->key[i] != k)
        i = (i + 1) & (ts->hcap - 1);
    return i;
}

static uint32_t midpoint_of(const tess *ts, uint32_t a, uint32_t b)
{
    size_t i;
    if (ts->hcap == 0)
        return NO_VERTEX;
    i = slot_of(ts, edge_key(a, b));
    return ts->key[i] == EMPTY_KEY ? NO_VERTEX : ts->val[i];
}

static int hash_grow(tess *ts)
{
    size_t cap = ts->hcap ? 2 * ts->hcap : 1024, old = ts->hcap, i;
    uint64_t *ok = ts->key;
    uint32_t *ov = ts->val;
    ts->key = malloc(cap * sizeof *ts->key);
    ts->val = malloc(cap * sizeof *ts->val);
    if (!ts->key || !ts->val) {
        free(ts->key);
        free(ts->val);
        ts->key = ok;
        ts->val = ov;
        return ts->failed = 1, 0;
    }
    ts->hcap = cap;
    for (i = 0; i < cap; i++)
        ts->key[i] = EMPTY_KEY;
    for (i = 0; i < old; i++) {
        if (ok[i] != EMPTY_KEY) {
            size_t j = slot_of(ts, ok[i]);
            ts->key[j] = ok[i];
            ts->val[j] = ov[i];
        }
    }
    free(ok);
    free(ov);
    return 1;
}

static int grow(void **p, int *cap, int need, size_t size, int *failed)
{
    void *q;
    int c = *cap ? *cap : 256;
    if (need <= *cap)
        return 1;
    while (c < need)
        c *= 2;
    q = realloc(*p, (size_t)c * size);
    if (!q)
        return *failed = 1, 0;
    *p = q;
    *cap = c;
    return 1;
}

static uint32_t add_vertex(tess *ts, const double q[3], const double n[3])
{
    int cap = ts->capv;
    if (!grow((void **)&ts->pos, &cap, ts->nv + 1, sizeof *ts->pos, &ts->failed) ||
        !grow((void **)&ts->nrm, &ts->capv, ts->nv + 1, sizeof *ts->nrm, &ts->failed))
        return NO_VERTEX;
    ts->pos[ts->nv] = sl_v3((float)q[0], (float)q[1], (float)q[2]);
    ts->nrm[ts->nv] = sl_v3((float)n[0], (float)n[1], (float)n[2]);
    return (uint32_t)ts->nv++;
}

/* Marks edge a-b: its midpoint on the surface, made once.  0: no memory. */
static int mark_edge(tess *ts, uint32_t a, uint32_t b)
{
    double p[3], q[3], n[3];
    uint32_t m;
    size_t i;
    if ((ts->hcount + 1) * 2 > ts->hcap && !hash_grow(ts))
        return 0;
    i = slot_of(ts, edge_key(a, b));
    if (ts->key[i] != EMPTY_KEY)
        return 1;
    p[0] = 0.5 * ((double)ts->pos[a].x + ts->pos[b].x);
    p[1] = 0.5 * ((double)ts->pos[a].y + ts->pos[b].y);
    p[2] = 0.5 * ((double)ts->pos[a].z + ts->pos[b].z);
    tess_surface_project(ts->view, p, q, n);
    if ((m = add_vertex(ts, q, n)) == NO_VERTEX)
        return 0;
    ts->key[i] = edge_key(a, b);
    ts->val[i] = m;
    ts->hcount++;
    return 1;
}

static int add_tri(tess *ts, uint32_t a, uint32_t b, uint32_t c, int level)
{
    ttri *t;
    if (!grow((void **)&ts->t, &ts->capt, ts->nt + 1, sizeof *ts->t, &ts->failed))
        return 0;
    t = &ts->t[ts->nt++];
    t->v[0] = a;
    t->v[1] = b;
    t->v[2] = c;
    t->level = level;
    t->fresh = 1;
    t->sq = t->area = t->sag = 0.0f;
    return 1;
}

/* Marks the refinement edge of every triangle that has a marked edge. */
static int closure(tess *ts)
{
    int changed = 1, i;
    while (changed && !ts->failed) {
        changed = 0;
        for (i = 0; i < ts->nt; i++) {
            const uint32_t *v = ts->t[i].v;
            if (midpoint_of(ts, v[0], v[1]) != NO_VERTEX)
                continue;
            if (midpoint_of(ts, v[1], v[2]) != NO_VERTEX ||
                midpoint_of(ts, v[2], v[0]) != NO_VERTEX) {
                if (!mark_edge(ts, v[0], v[1]))
                    return 0;
                changed = 1;
            }
        }
    }
    return !ts->failed;
}

/* Bisects every triangle along its marked refinement edge, the children
 * too, until no triangle has a marked edge. */
static int split_marked(tess *ts)
{
    int i;
    for (i = 0; i < ts->nt; i++) {
        for (;;) {
            ttri t = ts->t[i];
            uint32_t m = midpoint_of(ts, t.v[0], t.v[1]);
            if (m == NO_VERTEX)
                break;
            if (!add_tri(ts, t.v[1], t.v[2], m, t.level + 1))
                return 0;
            ts->t[i].v[0] = t.v[2];
            ts->t[i].v[1] = t.v[0];
            ts->t[i].v[2] = m;
            ts->t[i].level = t.level + 1;
            ts->t[i].fresh = 1;
        }
    }
    return 1;
}

static void estimate_fresh(tess *ts)
{
    int i, k;
    for (i = 0; i < ts->nt; i++) {
        ttri *t = &ts->t[i];
        sl_vec3 p[3], n[3];
        tess_estimate e;
        if (!t->fresh)
            continue;
        for (k = 0; k < 3; k++) {
            p[k] = ts->pos[t->v[k]];
            n[k] = ts->nrm[t->v[k]];
        }
        tess_estimate_tri(ts->view, p, n, &e);
        t->sq = (float)e.sq;
        t->area = (float)e.area;
        t->sag = (float)e.sag;
        t->fresh = 0;
    }
}

static int cmp_desc(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x < y) - (x > y);
}

/* A triangle the shading may split: not too small, and not already within
 * the target on its own by a wide margin (mean squared error per pixel
 * over LOCAL_SHARE x target^2), so that error no split can reduce (a
 * discontinuity at a terminator, under triangles at the least size) does
 * not make the rest of the mesh uniformly fine. */
static int splittable(const tess *ts, const ttri *t)
{
    return t->level < MAX_LEVEL && t->area >= ts->min_area &&
           t->sq > LOCAL_SHARE * ts->target2 * t->area;
}

/* The least squared error a triangle must carry to be split for shading
 * this pass; +inf when the sum is within budget.  -1: no memory. */
static double shading_threshold(tess *ts, double target)
{
    double sum = 0.0, area = 0.0, budget, need, acc = 0.0, thr = HUGE_VAL;
    float *sq;
    int i, n = 0, limit = (SL_TESS_AUTO_MAX_TRIANGLES - ts->nt) / 4;
    for (i = 0; i < ts->nt; i++) {
        sum += ts->t[i].sq;
        area += ts->t[i].area;
    }
    budget = target * target * area;
    if (!(sum > budget))
        return HUGE_VAL;
    if (!(sq = malloc((size_t)ts->nt * sizeof *sq)))
        return ts->failed = 1, -1.0;
    for (i = 0; i < ts->nt; i++)
        if (splittable(ts, &ts->t[i]))
            sq[n++] = ts->t[i].sq;
    qsort(sq, (size_t)n, sizeof *sq, cmp_desc);
    need = 0.5 * sum < 1.5 * (sum - budget) ? 0.5 * sum : 1.5 * (sum - budget);
    for (i = 0; i < n && i < limit && acc < need; i++) {
        acc += sq[i];
        thr = sq[i];
    }
    free(sq);
    return thr;
}

/* One pass; returns the triangles marked, -1 for no memory. */
static int mark_pass(tess *ts, double target)
{
    double thr = shading_threshold(ts, target);
    int i, marked = 0;
    if (thr < 0.0)
        return -1;
    for (i = 0; i < ts->nt; i++) {
        const ttri *t = &ts->t[i];
        int sh = splittable(ts, t) && t->sq >= thr;
        int sil = t->level < MAX_LEVEL && t->sag > ts->sag;
        if (!sh && !sil)
            continue;
        if (!mark_edge(ts, t->v[0], t->v[1]))
            return -1;
        marked++;
    }
    return marked;
}

/* The quad a-b-d-c (a b one row, c d the next, as primitives.c's add_quad)
 * as two triangles sharing the diagonal a-d as their refinement edge. */
static int add_quad(tess *ts, uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    return add_tri(ts, d, a, c, 0) && add_tri(ts, a, d, b, 0);
}

/* A cube's corners projected onto the sphere; per face the normal N and
 * axes S, T with S x T = N, as sl_mesh_cube. */
static int base_sphere(tess *ts)
{
    static const int face[6][3][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    static const int corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    double s = 1.0 / sqrt(3.0);
    int f, c, k;
    for (c = 0; c < 8; c++) { /* corner c: x, y, z positive by bits 0, 1, 2 */
        double n[3], q[3];
        for (k = 0; k < 3; k++) {
            n[k] = (c >> k & 1) ? s : -s;
            q[k] = ts->view->R * n[k];
        }
        if (add_vertex(ts, q, n) == NO_VERTEX)
            return 0;
    }
    for (f = 0; f < 6; f++) {
        uint32_t q[4];
        for (c = 0; c < 4; c++) {
            int bits = 0;
            for (k = 0; k < 3; k++)
                bits |= (face[f][0][k] + corner[c][0] * face[f][1][k] +
                         corner[c][1] * face[f][2][k] > 0) << k;
            q[c] = (uint32_t)bits;
        }
        /* q0 q1 q2 q3 counter-clockwise from outside: diagonal q0-q2 */
        if (!add_tri(ts, q[2], q[0], q[1], 0) || !add_tri(ts, q[0], q[2], q[3], 0))
            return 0;
    }
    return 1;
}

#define TORUS_RINGS 8
#define TORUS_SIDES 4

/* The grid of primitives.c's torus_fill at 8 rings x 4 sides. */
static int base_torus(tess *ts)
{
    int i, k;
    for (i = 0; i < TORUS_RINGS; i++) {
        double u = 2.0 * SL_PI * i / TORUS_RINGS, su = sin(u), cu = cos(u);
        for (k = 0; k < TORUS_SIDES; k++) {
            double v = 2.0 * SL_PI * k / TORUS_SIDES, sv = sin(v), cv = cos(v);
            double d = ts->view->R + ts->view->r * cv;
            double n[3] = {cv * su, sv, cv * cu}, q[3] = {d * su, ts->view->r * sv, d * cu};
            if (add_vertex(ts, q, n) == NO_VERTEX)
                return 0;
        }
    }
    for (i = 0; i < TORUS_RINGS; i++) {
        uint32_t r0 = (uint32_t)(i * TORUS_SIDES), r1 = (uint32_t)((i + 1) % TORUS_RINGS * TORUS_SIDES);
        for (k = 0; k < TORUS_SIDES; k++) {
            uint32_t k1 = (uint32_t)((k + 1) % TORUS_SIDES);
            if (!add_quad(ts, r0 + k1, r1 + k1, r0 + (uint32_t)k, r1 + (uint32_t)k))
                return 0;
        }
    }
    return 1;
}

/* One quad, as sl_mesh_plane at one division. */
static int base_plane(tess *ts, double size)
{
    double n[3] = {0.0, 1.0, 0.0};
    int c;
    for (c = 0; c < 4; c++) {
        double q[3] = {size * ((c & 1) - 0.5), 0.0, size * ((c >> 1) - 0.5)};
        if (add_vertex(ts, q, n) == NO_VERTEX)
            return 0;
    }
    return add_quad(ts, 0, 1, 2, 3);
}

static void tess_free(tess *ts)
{
    free(ts->pos);
    free(ts->nrm);
    free(ts->t);
    free(ts->key);
    free(ts->val);
}

/* Bits 0..9 of v spread to every third bit. */
static uint64_t spread3(uint64_t v)
{
    uint64_t r = 0;
    int b;
    for (b = 0; b < 10; b++)
        r |= (v >> b & 1u) << (3 * b);
    return r;
}

typedef struct order {
    uint64_t key;   /* Morton code of the centroid, then the index: a total order */
} order;

static int cmp_order(const void *a, const void *b)
{
    uint64_t x = ((const order *)a)->key, y = ((const order *)b)->key;
    return (x > y) - (x < y);
}

/* The triangles in the order of their centroids along a Morton curve
 * through the shape's bounding box: neighbours on screen are drawn one
 * after the other, as in the uniform meshes' rows, and the depth and colour
 * rows they touch stay in cache.  0: no memory. */
static int sort_triangles(tess *ts)
{
    order *o = malloc((size_t)ts->nt * sizeof *o);
    ttri *t = malloc((size_t)ts->nt * sizeof *t);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    int i, k;
    if (!o || !t) {
        free(o);
        free(t);
        return 0;
    }
    for (i = 0; i < ts->nv; i++)
        for (k = 0; k < 3; k++) {
            double c = k == 0 ? ts->pos[i].x : k == 1 ? ts->pos[i].y : ts->pos[i].z;
            lo[k] = c < lo[k] ? c : lo[k];
            hi[k] = c > hi[k] ? c : hi[k];
        }
    for (i = 0; i < ts->nt; i++) {
        uint64_t code = 0;
        for (k = 0; k < 3; k++) {
            const uint32_t *v = ts->t[i].v;
            double c = k == 0 ? (double)ts->pos[v[0]].x + ts->pos[v[1]].x + ts->pos[v[2]].x
                     : k == 1 ? (double)ts->pos[v[0]].y + ts->pos[v[1]].y + ts->pos[v[2]].y
                              : (double)ts->pos[v[0]].z + ts->pos[v[1]].z + ts->pos[v[2]].z;
            double u = hi[k] > lo[k] ? (c / 3.0 - lo[k]) / (hi[k] - lo[k]) : 0.0;
            uint64_t q = (uint64_t)(u < 0.0 ? 0.0 : u > 1.0 ? 1023.0 : u * 1023.0);
            code |= spread3(q) << k;
        }
        o[i].key = code << 32 | (uint64_t)i;
    }
    qsort(o, (size_t)ts->nt, sizeof *o, cmp_order);
    for (i = 0; i < ts->nt; i++)
        t[i] = ts->t[o[i].key & 0xffffffffu];
    free(ts->t);
    free(o);
    ts->t = t;
    ts->capt = ts->nt;
    return 1;
}

/* The vertices numbered in the order the sorted triangles first use them
 * (any left over after them): the refinement made them level by level, so
 * a triangle's corners lay far apart in the arrays, and the frame's cull,
 * set-up and lighting, which fetch each corner's record, missed the cache
 * (the torus at auto:0.1, exact Phong: 7.1 ms a frame, 5.5 after).  The
 * triangles and their corners' order are kept: the same pixels.  0: no
 * memory. */
static int number_vertices(tess *ts)
{
    uint32_t *to = malloc((size_t)ts->nv * sizeof *to);
    sl_vec3 *pos = malloc((size_t)ts->nv * sizeof *pos), *nrm = malloc((size_t)ts->nv * sizeof *nrm);
    uint32_t n = 0;
    int i, c;
    if (!to || !pos || !nrm) {
        free(to);
        free(pos);
        free(nrm);
        return 0;
    }
    for (i = 0; i < ts->nv; i++)
        to[i] = UINT32_MAX;
    for (i = 0; i < ts->nt; i++)
        for (c = 0; c < 3; c++) {
            uint32_t v = ts->t[i].v[c];
            if (to[v] == UINT32_MAX)
                to[v] = n++;
            ts->t[i].v[c] = to[v];
        }
    for (i = 0; i < ts->nv; i++) {
        if (to[i] == UINT32_MAX)
            to[i] = n++;
        pos[to[i]] = ts->pos[i];
        nrm[to[i]] = ts->nrm[i];
    }
    free(to);
    free(ts->pos);
    free(ts->nrm);
    ts->pos = pos;
    ts->nrm = nrm;
    ts->capv = ts->nv;
    return 1;
}

/* Hands the arrays over to *out as an owned mesh, the triangles sorted. */
static int finish(tess *ts, sl_mesh *out)
{
    uint32_t *tri;
    int i;
    if (!sort_triangles(ts) || !number_vertices(ts) || !(tri = malloc((size_t)ts->nt * 3 * sizeof *tri)))
        return 0;
    for (i = 0; i < ts->nt; i++)
        memcpy(tri + 3 * (size_t)i, ts->t[i].v, sizeof ts->t[i].v);
    memset(out, 0, sizeof *out);
    out->pos = ts->pos;
    out->nrm = ts->nrm;
    out->nverts = ts->nv;
    out->tri = tri;
    out->ntris = ts->nt;
    out->owned = 1;
    ts->pos = ts->nrm = NULL;
    return 1;
}

static int refine(tess *ts, double target)
{
    int pass, marked = 1;
    for (pass = 0; pass < MAX_PASSES && marked > 0; pass++) {
        estimate_fresh(ts);
        if (ts->nt >= SL_TESS_AUTO_MAX_TRIANGLES / 2)
            break;
        if ((marked = mark_pass(ts, target)) < 0 || !closure(ts) || !split_marked(ts))
            return 0;
    }
    return 1;
}

static int size_ok(float v)
{
    return v > 0.0f && v <= 1e30f; /* false for NaN and Inf */
}

/* The shape's own sizes, refused with the messages of primitives.c. */
static int shape_ok(const sl_object *o, sl_error *err)
{
    if (o->kind == SL_OBJ_SPHERE && !size_ok(o->radius))
        return sl_error_set(err, "", 0, "sphere: radius must be positive and at most 1e30 (got %g)",
                            (double)o->radius);
    if (o->kind == SL_OBJ_TORUS && (!size_ok(o->radius) || !size_ok(o->minor_radius)))
        return sl_error_set(err, "", 0, "torus: radii must be positive and at most 1e30 (got R %g, r %g)",
                            (double)o->radius, (double)o->minor_radius);
    if (o->kind == SL_OBJ_TORUS && !(o->minor_radius < o->radius))
        return sl_error_set(err, "", 0,
                            "torus: tube radius %g must be smaller than the major radius %g",
                            (double)o->minor_radius, (double)o->radius);
    if (o->kind == SL_OBJ_PLANE && !size_ok(o->size))
        return sl_error_set(err, "", 0, "plane: size must be positive and at most 1e30 (got %g)",
                            (double)o->size);
    return SL_OK;
}

int sl_tess_auto_mesh(const sl_scene *s, const sl_object *o, double target, sl_mesh *out,
                      sl_error *err)
{
    tess_view view;
    tess ts;
    int ok;
    memset(out, 0, sizeof *out);
    if (shape_ok(o, err) != SL_OK)
        return SL_FAIL;
    memset(&ts, 0, sizeof ts);
    tess_view_init(&view, s, o);
    ts.view = &view;
    ts.min_area = s->opts.shading == SL_SHADE_FLAT ? MIN_AREA_FLAT : MIN_AREA;
    if (!(target > 0.0))
        target = TESS_DEFAULT_ERROR;
    ts.target2 = target * target;
    ts.sag = TESS_SAG_PX * (target > TESS_DEFAULT_ERROR ? target / TESS_DEFAULT_ERROR : 1.0);
    ok = o->kind == SL_OBJ_SPHERE ? base_sphere(&ts)
       : o->kind == SL_OBJ_TORUS ? base_torus(&ts) : base_plane(&ts, o->size);
    ok = ok && refine(&ts, target) && finish(&ts, out);
    tess_free(&ts);
    if (!ok)
        return sl_error_set(err, "", 0, "%s: out of memory for the auto tessellation",
                            sl_object_kind_name(o->kind));
    return SL_OK;
}
