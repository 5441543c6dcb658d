/* obj_build.c — an OBJ file's faces made a mesh: normals, vertices, triangles.
 *
 * Normals: a face's corners without vn get generated normals.  Faces after
 * `s off` or `s 0` are flat.  Faces before any `s` form one default
 * smoothing group, like an `s 1` at the top of the file.  Within a group, a
 * corner's normal is the angle-weighted mean of the normals of the faces
 * around its position whose angle to this face's normal is below
 * crease_degrees (the face itself always counts).  Face normals come from
 * Newell's formula, so n-gons count once, not once per fan triangle.  A
 * position shared by more than 4096 such corners (a pathological fan) is
 * left flat, which bounds the work to 4096 steps a corner.  A degenerate
 * face (zero normal) takes the mean of its group around each corner.
 * Output vertices are shared by corners with the same position index and
 * the same final normal (bit for bit).  Faces are fan-triangulated from
 * their first corner.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "obj_build.h"

/* Smoothing costs (corners at a position)^2; past this many, flat. */
#define MAX_SMOOTH_VALENCE 4096

/* Working arrays for generated normals. */
typedef struct gen {
    sl_vec3 *fn;              /* unit face normal, or zero for a degenerate face */
    float *w;                 /* corner angle, radians */
    int *cface;               /* face of each corner */
    int *start, *list;        /* corners without vn around each position */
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

static void incidence(const sl_obj_data *d, gen *g)
{
    int i;
    for (i = 0; i < d->nc; i++)
        if (d->c[i].n < 0)
            g->start[d->c[i].p + 1]++;
    for (i = 0; i < d->nv; i++)
        g->start[i + 1] += g->start[i];
    for (i = 0; i < d->nc; i++) /* start[p] is the fill point, then the end */
        if (d->c[i].n < 0)
            g->list[g->start[d->c[i].p]++] = i;
    for (i = d->nv; i > 0; i--)
        g->start[i] = g->start[i - 1];
    g->start[0] = 0;
}

/* The corner's normal: the angle-weighted mean of its group's faces around
 * the position within the crease angle (all of them for a degenerate face). */
static sl_vec3 smooth_normal(const sl_obj_data *d, const gen *g, int ci, double cos_crease)
{
    int f = g->cface[ci], grp = d->f[f].group, p = d->c[ci].p, k;
    sl_vec3 nf = g->fn[f], n;
    int any = nf.x == 0.0f && nf.y == 0.0f && nf.z == 0.0f;
    double s[3] = {0.0, 0.0, 0.0};
    if ((grp == 0 || g->start[p + 1] - g->start[p] > MAX_SMOOTH_VALENCE) && !any)
        return nf;
    for (k = g->start[p]; k < g->start[p + 1]; k++) {
        int c2 = g->list[k], f2 = g->cface[c2];
        sl_vec3 n2 = g->fn[f2];
        if (d->f[f2].group != grp)
            continue;
        if (f2 != f && !any && (double)sl_v3_dot(nf, n2) <= cos_crease)
            continue;
        s[0] += (double)g->w[c2] * n2.x;
        s[1] += (double)g->w[c2] * n2.y;
        s[2] += (double)g->w[c2] * n2.z;
    }
    n = unit_or_zero(s[0], s[1], s[2]);
    if (n.x == 0.0f && n.y == 0.0f && n.z == 0.0f)
        n = any ? sl_v3(0.0f, 1.0f, 0.0f) : nf;
    return n;
}

int sl_obj_corner_normals(const sl_obj_data *d, sl_vec3 *cn, float crease_degrees)
{
    gen g;
    int i, need = 0, r = SL_FAIL;
    for (i = 0; i < d->nc; i++) {
        if (d->c[i].n >= 0)
            cn[i] = d->vn[d->c[i].n];
        else
            need = 1;
    }
    if (!need)
        return SL_OK;
    g.fn = malloc((size_t)d->nf * sizeof *g.fn);
    g.w = malloc((size_t)d->nc * sizeof *g.w);
    g.cface = malloc((size_t)d->nc * sizeof *g.cface);
    g.start = calloc((size_t)d->nv + 1, sizeof *g.start);
    g.list = malloc((size_t)d->nc * sizeof *g.list);
    if (g.fn && g.w && g.cface && g.start && g.list) {
        double cos_crease = cos(crease_degrees * (SL_PI / 180.0));
        face_geometry(d, &g);
        incidence(d, &g);
        for (i = 0; i < d->nc; i++)
            if (d->c[i].n < 0)
                cn[i] = smooth_normal(d, &g, i, cos_crease);
        r = SL_OK;
    }
    free(g.fn);
    free(g.w);
    free(g.cface);
    free(g.start);
    free(g.list);
    return r;
}

static uint32_t float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static uint32_t vertex_hash(int p, sl_vec3 n)
{
    uint32_t h = (uint32_t)p * 0x9E3779B1u;
    h = (h ^ float_bits(n.x)) * 0x85EBCA6Bu;
    h = (h ^ float_bits(n.y)) * 0xC2B2AE35u;
    h = (h ^ float_bits(n.z)) * 0x27D4EB2Fu;
    return h ^ (h >> 15);
}

static int same_vertex(const sl_obj_verts *o, int v, int p, sl_vec3 n)
{
    return o->vp[v] == p && float_bits(o->nrm[v].x) == float_bits(n.x) &&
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
        int p = d->c[i].p;
        size_t h = vertex_hash(p, cn[i]) & mask;
        while (table[h] >= 0 && !same_vertex(o, table[h], p, cn[i]))
            h = (h + 1) & mask;
        if (table[h] < 0) {
            table[h] = o->n;
            o->vp[o->n] = p;
            o->pos[o->n] = d->v[p];
            o->nrm[o->n++] = cn[i];
        }
        cv[i] = (uint32_t)table[h];
    }
    free(table);
    return SL_OK;
}

void sl_obj_triangles(const sl_obj_data *d, const uint32_t *cv, uint32_t *tri, uint16_t *tm)
{
    int fi, i, t = 0;
    for (fi = 0; fi < d->nf; fi++) {
        const sl_obj_face *f = &d->f[fi];
        for (i = 1; i + 1 < f->count; i++, t++) {
            tri[3 * t] = cv[f->first];
            tri[3 * t + 1] = cv[f->first + i];
            tri[3 * t + 2] = cv[f->first + i + 1];
            if (tm)
                tm[t] = (uint16_t)f->material;
        }
    }
}
