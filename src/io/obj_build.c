/* obj_build.c — an OBJ file's faces made a mesh: normals, vertices, triangles.
 *
 * Normals: a face's corners without vn get generated normals.  Faces after
 * `s off` or `s 0` are flat.  Faces before any `s` form one default
 * smoothing group, like an `s 1` at the top of the file.  Within a group, a
 * corner's normal is the angle-weighted mean of the normals of the faces
 * around its position whose angle to this face's normal is below
 * crease_degrees (the face itself, and any face whose normal is the same
 * bit for bit, always counts).  Face normals come from Newell's formula, so
 * n-gons count once, not once per fan triangle.  A degenerate face (zero
 * normal) takes the mean of its group around each corner, also after
 * `s off`.  The corners are sorted by position, group and normal, and each
 * distinct normal of a group around a position is computed once, in
 * O(corners of that group there): repeated faces cost nothing more.  A
 * position shared by more than 1024 corners (a pathological fan) is left
 * flat but for its degenerate faces, which bounds the work to 1024 steps a
 * corner; the sorts make it O(c log c) for c corners besides.
 * Output vertices are shared by corners with the same position index, the
 * same final normal (bit for bit) and the same vt index (a seam of the
 * texture splits a vertex, as a crease does).  The faces are cut into triangles
 * by obj_tri.c.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "obj_build.h"

/* Smoothing a position costs (its distinct normals) x (its corners); past
 * this many corners there, its faces stay flat. */
#define MAX_SMOOTH_VALENCE 1024

/* Working arrays for generated normals. */
typedef struct gen {
    sl_vec3 *fn;              /* unit face normal, or zero for a degenerate face */
    float *w;                 /* corner angle, radians */
    int *cface;               /* face of each corner */
} gen;

static sl_vec3 unit_or_zero(double x, double y, double z)
{
    double len = sqrt(x * x + y * y + z * z);
    if (!(len > 0.0) || !(len < HUGE_VAL))
        return sl_v3(0.0f, 0.0f, 0.0f);
    /* + 0.0f: -0 becomes +0, so equal normals have equal bits */
    return sl_v3((float)(x / len) + 0.0f, (float)(y / len) + 0.0f, (float)(z / len) + 0.0f);
}

/* Newell's normal of each face and the angle at each of its corners. */
static void face_geometry(const sl_obj_data *d, gen *g)
{
    int fi, i;
    for (fi = 0; fi < d->nf; fi++) {
        const sl_obj_face *f = &d->f[fi];
        double n[3] = {0.0, 0.0, 0.0};
        for (i = 0; i < f->count; i++) {
            sl_vec3 a = d->v[d->c[f->first + i].p];
            sl_vec3 b = d->v[d->c[f->first + (i + 1) % f->count].p];
            sl_vec3 z = d->v[d->c[f->first + (i + f->count - 1) % f->count].p];
            double e1[3] = {(double)z.x - a.x, (double)z.y - a.y, (double)z.z - a.z};
            double e2[3] = {(double)b.x - a.x, (double)b.y - a.y, (double)b.z - a.z};
            double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2];
            double cz = e1[0] * e2[1] - e1[1] * e2[0];
            n[0] += ((double)a.y - b.y) * ((double)a.z + b.z);
            n[1] += ((double)a.z - b.z) * ((double)a.x + b.x);
            n[2] += ((double)a.x - b.x) * ((double)a.y + b.y);
            g->w[f->first + i] = (float)atan2(sqrt(cx * cx + cy * cy + cz * cz),
                                              e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]);
            g->cface[f->first + i] = fi;
        }
        g->fn[fi] = unit_or_zero(n[0], n[1], n[2]);
    }
}

static uint32_t float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* A corner without vn, as sorted: by position, group, then either corner
 * index (a group's corners around a position in file order) or face normal
 * bits and corner index (the same corners, those of one normal together). */
typedef struct ckey {
    int p, group, c;
    uint32_t nb[3];
} ckey;

static int cmp_int(int a, int b)
{
    return (a > b) - (a < b);
}

static int cmp_order(const void *pa, const void *pb)
{
    const ckey *a = pa, *b = pb;
    int r = cmp_int(a->p, b->p);
    if (!r)
        r = cmp_int(a->group, b->group);
    return r ? r : cmp_int(a->c, b->c);
}

static int cmp_class(const void *pa, const void *pb)
{
    const ckey *a = pa, *b = pb;
    int r = cmp_int(a->p, b->p), i;
    if (!r)
        r = cmp_int(a->group, b->group);
    for (i = 0; i < 3 && !r; i++)
        r = (a->nb[i] > b->nb[i]) - (a->nb[i] < b->nb[i]);
    return r ? r : cmp_int(a->c, b->c);
}

static int same_class(const ckey *a, const ckey *b)
{
    return a->p == b->p && a->group == b->group && a->nb[0] == b->nb[0] &&
           a->nb[1] == b->nb[1] && a->nb[2] == b->nb[2];
}

/* The normal of a class of corners (one face normal nf, bit for bit, in one
 * group around one position): the angle-weighted mean of the face normals
 * of seg[0..n) (that group's corners there, in file order) within the
 * crease angle of nf, nf's own included; all of them when nf is zero (a
 * degenerate face). */
static sl_vec3 class_normal(const gen *g, const ckey *seg, int n, sl_vec3 nf, double cos_crease)
{
    int any = nf.x == 0.0f && nf.y == 0.0f && nf.z == 0.0f, k;
    double s[3] = {0.0, 0.0, 0.0};
    sl_vec3 r;
    for (k = 0; k < n; k++) {
        int c2 = seg[k].c;
        sl_vec3 n2 = g->fn[g->cface[c2]];
        if (!any &&
            !(float_bits(n2.x) == float_bits(nf.x) && float_bits(n2.y) == float_bits(nf.y) &&
              float_bits(n2.z) == float_bits(nf.z)) &&
            (double)sl_v3_dot(nf, n2) <= cos_crease)
            continue;
        s[0] += (double)g->w[c2] * n2.x;
        s[1] += (double)g->w[c2] * n2.y;
        s[2] += (double)g->w[c2] * n2.z;
    }
    r = unit_or_zero(s[0], s[1], s[2]);
    if (r.x == 0.0f && r.y == 0.0f && r.z == 0.0f)
        r = any ? sl_v3(0.0f, 1.0f, 0.0f) : nf;
    return r;
}

/* Generated normals of the corners in ord (sorted by cmp_order) and cls
 * (the same, by cmp_class), n of them.  Each class's normal is computed
 * once, over its group's corners at its position: a degenerate face costs
 * that many steps once per group and position, any other normal at most
 * MAX_SMOOTH_VALENCE steps once per distinct normal there. */
static void smooth_normals(const gen *g, const ckey *ord, const ckey *cls, int n, sl_vec3 *cn,
                           double cos_crease)
{
    int pa = 0, pb, a, b, u, v, k;
    for (; pa < n; pa = pb) {
        for (pb = pa; pb < n && ord[pb].p == ord[pa].p; pb++)
            ;
        for (a = pa; a < pb; a = b) {
            for (b = a; b < pb && ord[b].group == ord[a].group; b++)
                ;
            for (u = a; u < b; u = v) {
                sl_vec3 nf = g->fn[g->cface[cls[u].c]], r;
                int any = nf.x == 0.0f && nf.y == 0.0f && nf.z == 0.0f;
                for (v = u + 1; v < b && same_class(&cls[v], &cls[u]); v++)
                    ;
                if (!any && (ord[a].group == 0 || pb - pa > MAX_SMOOTH_VALENCE))
                    r = nf;
                else
                    r = class_normal(g, ord + a, b - a, nf, cos_crease);
                for (k = u; k < v; k++)
                    cn[cls[k].c] = r;
            }
        }
    }
}

/* Sorts a[0..n) with cmp: by insertion when short (most positions have a
 * handful of corners), else with qsort. */
static void sort_run(ckey *a, int n, int (*cmp)(const void *, const void *))
{
    int i, j;
    if (n > 16) {
        qsort(a, (size_t)n, sizeof *a, cmp);
        return;
    }
    for (i = 1; i < n; i++) {
        ckey k = a[i];
        for (j = i; j > 0 && cmp(&a[j - 1], &k) > 0; j--)
            a[j] = a[j - 1];
        a[j] = k;
    }
}

/* The n corners without vn by position (a counting sort, so in file order
 * within each), then each position's run sorted as cmp_order into ord and
 * as cmp_class into cls.  start: nv + 1 zeroed ints. */
static void by_position(const sl_obj_data *d, const gen *g, ckey *ord, ckey *cls, int n,
                        int *start)
{
    int i, p;
    for (i = 0; i < d->nc; i++)
        if (d->c[i].n < 0)
            start[d->c[i].p + 1]++;
    for (p = 0; p < d->nv; p++)
        start[p + 1] += start[p];
    for (i = 0; i < d->nc; i++) {
        sl_vec3 nf = g->fn[g->cface[i]];
        ckey *k;
        if (d->c[i].n >= 0)
            continue;
        k = &ord[start[d->c[i].p]++]; /* start[p] is the fill point, then the end */
        k->p = d->c[i].p;
        k->group = d->f[g->cface[i]].group;
        k->c = i;
        k->nb[0] = float_bits(nf.x);
        k->nb[1] = float_bits(nf.y);
        k->nb[2] = float_bits(nf.z);
    }
    memcpy(cls, ord, (size_t)n * sizeof *cls);
    for (p = 0, i = 0; p < d->nv; i = start[p++]) {
        sort_run(ord + i, start[p] - i, cmp_order);
        sort_run(cls + i, start[p] - i, cmp_class);
    }
}

int sl_obj_corner_normals(const sl_obj_data *d, sl_vec3 *cn, float crease_degrees)
{
    gen g;
    ckey *ord, *cls;
    int i, n = 0, r = SL_FAIL, *start;
    for (i = 0; i < d->nc; i++) {
        if (d->c[i].n >= 0)
            cn[i] = d->vn[d->c[i].n];
        else
            n++;
    }
    if (!n)
        return SL_OK;
    g.fn = malloc((size_t)d->nf * sizeof *g.fn);
    g.w = malloc((size_t)d->nc * sizeof *g.w);
    g.cface = malloc((size_t)d->nc * sizeof *g.cface);
    ord = malloc((size_t)n * sizeof *ord);
    cls = malloc((size_t)n * sizeof *cls);
    start = calloc((size_t)d->nv + 1, sizeof *start);
    if (g.fn && g.w && g.cface && ord && cls && start) {
        face_geometry(d, &g);
        by_position(d, &g, ord, cls, n, start);
        smooth_normals(&g, ord, cls, n, cn, cos(crease_degrees * (SL_PI / 180.0)));
        r = SL_OK;
    }
    free(g.fn);
    free(g.w);
    free(g.cface);
    free(ord);
    free(cls);
    free(start);
    return r;
}

static uint32_t vertex_hash(int p, sl_vec3 n, int t)
{
    uint32_t h = (uint32_t)p * 0x9E3779B1u ^ (uint32_t)(t + 1) * 0x165667B1u;
    h = (h ^ float_bits(n.x)) * 0x85EBCA6Bu;
    h = (h ^ float_bits(n.y)) * 0xC2B2AE35u;
    h = (h ^ float_bits(n.z)) * 0x27D4EB2Fu;
    return h ^ (h >> 15);
}

static int same_vertex(const sl_obj_verts *o, int v, int p, sl_vec3 n, int t)
{
    return o->vp[v] == p && o->vt[v] == t && float_bits(o->nrm[v].x) == float_bits(n.x) &&
           float_bits(o->nrm[v].y) == float_bits(n.y) && float_bits(o->nrm[v].z) == float_bits(n.z);
}

/* Fills cv[i], the output vertex of corner i. */
int sl_obj_weld(const sl_obj_data *d, const sl_vec3 *cn, sl_obj_verts *o, uint32_t *cv)
{
    size_t size = 1, mask, i;
    int *table;
    while (size < 2 * (size_t)d->nc)
        size *= 2;
    mask = size - 1;
    table = malloc(size * sizeof *table);
    if (!table)
        return SL_FAIL;
    memset(table, 0xff, size * sizeof *table);
    for (i = 0; i < (size_t)d->nc; i++) {
        int p = d->c[i].p, t = d->c[i].t;
        size_t h = vertex_hash(p, cn[i], t) & mask;
        while (table[h] >= 0 && !same_vertex(o, table[h], p, cn[i], t))
            h = (h + 1) & mask;
        if (table[h] < 0) {
            table[h] = o->n;
            o->vp[o->n] = p;
            o->vt[o->n] = t;
            o->pos[o->n] = d->v[p];
            o->nrm[o->n++] = cn[i];
        }
        cv[i] = (uint32_t)table[h];
    }
    free(table);
    return SL_OK;
}
