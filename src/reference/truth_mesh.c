/* truth_mesh.c — the mesh truth: each object's built mesh ray-cast in
 * double precision, one ray a pixel centre.
 *
 * Per triangle (eye space, vertices v0 v1 v2 counter-clockwise from the
 * front): e1 = v1 - v0, e2 = v2 - v0, face normal e1 x e2.  The eye (the
 * origin) sees the back when (e1 x e2).v0 > 0, and sees nothing of it when
 * that is 0 (edge-on); both are per triangle, so culling happens once.
 * The hit is Moller-Trumbore's: t, and barycentrics (1-u-v, u, v) that
 * weight the vertex normals; the sum is normalised (0 when it vanishes).
 * They weight the texture coordinates too, and their derivatives across
 * the pixel are exact: along the ray d, u = (e2 x s).d / (e2 x e1).d and
 * v = (s x e1).d / (e2 x e1).d (s = -v0), quotients of linear functions
 * of d, differentiated along d's steps of one pixel in x and in y.
 * Barycentric tests allow 1e-12 of slack so that a ray through a shared
 * edge cannot slip between its two triangles.
 *
 * Acceleration: the image is cut into TILE x TILE pixel tiles; each
 * triangle, clipped to the near plane and projected, is listed in the tiles
 * its pixel bounding box (widened by BOX_SLACK pixel) touches, and a pixel
 * tests only its tile's list.  The lists keep triangle order (objects in
 * scene order), so the nearest hit and its ties are those a brute-force
 * loop finds: sl_truth_pixel does that loop and gives the same pixels.
 */
#include <stdlib.h>
#include <string.h>
#include "truth_internal.h"

#define TILE 4
#define BOX_SLACK 0.01
#define BARY_SLACK 1e-12
#define MAX_TILE_ENTRIES ((size_t)1 << 27)

typedef struct mtri {
    double v0[3], e1[3], e2[3];
    int object, local;   /* scene object, triangle in its mesh */
    int back;
} mtri;

typedef struct mframe {
    mtri *tri;
    int ntri;
    double *nrm;         /* eye-space unit vertex normals, all objects */
    int *vbase;          /* first vertex of each object in nrm */
    int tw, th;
    size_t *start;       /* tw*th + 1 offsets into list */
    int *list;
} mframe;

static void eye_vertex(const sl_tr_xform *x, const sl_mesh *m, uint32_t i, double p[3])
{
    double q[3];
    tr_set(q, m->pos[i].x, m->pos[i].y, m->pos[i].z);
    sl_tr_xform_point(x->mv, q, p);
}

static void eye_normal(const sl_tr_xform *x, const sl_mesh *m, uint32_t i, double n[3])
{
    double q[3];
    tr_set(q, m->nrm[i].x, m->nrm[i].y, m->nrm[i].z);
    sl_tr_xform_normal(x->inv, q, n);
}

/* 0 when the triangle is edge-on, degenerate, or culled. */
static int tri_setup(double v[3][3], int cull, mtri *t)
{
    double fn[3], facing;
    memcpy(t->v0, v[0], sizeof t->v0);
    tr_sub(v[1], v[0], t->e1);
    tr_sub(v[2], v[0], t->e2);
    tr_cross(t->e1, t->e2, fn);
    facing = tr_dot(fn, v[0]);
    if (!(facing != 0.0) || !isfinite(facing))
        return 0;
    t->back = facing > 0.0;
    return !(cull && t->back);
}

/* Moller-Trumbore from the origin along d; 1 and t, u, v on a hit with
 * znear <= t <= zfar. */
static int tri_intersect(const mtri *t, const double d[3], double znear, double zfar, double *tt,
                         double *u, double *v)
{
    double p[3], q[3], s[3], det, inv;
    tr_cross(d, t->e2, p);
    det = tr_dot(t->e1, p);
    if (det == 0.0)
        return 0;
    inv = 1.0 / det;
    tr_set(s, -t->v0[0], -t->v0[1], -t->v0[2]);
    *u = tr_dot(s, p) * inv;
    if (!(*u >= -BARY_SLACK && *u <= 1.0 + BARY_SLACK))
        return 0;
    tr_cross(s, t->e1, q);
    *v = tr_dot(d, q) * inv;
    if (!(*v >= -BARY_SLACK && *u + *v <= 1.0 + BARY_SLACK))
        return 0;
    *tt = tr_dot(t->e2, q) * inv;
    return *tt >= znear && *tt <= zfar;
}

/* The derivatives of the barycentrics (u, v) of the ray d along dd. */
static void bary_deriv(const mtri *t, const double d[3], const double dd[3], double *du, double *dv)
{
    double s[3], au[3], av[3], cv[3], D, dD;
    tr_set(s, -t->v0[0], -t->v0[1], -t->v0[2]);
    tr_cross(t->e2, s, au);
    tr_cross(s, t->e1, av);
    tr_cross(t->e2, t->e1, cv);
    D = tr_dot(cv, d);
    dD = tr_dot(cv, dd);
    /* (a.dd D - a.d dD) / D^2 */
    *du = (tr_dot(au, dd) * D - tr_dot(au, d) * dD) / (D * D);
    *dv = (tr_dot(av, dd) * D - tr_dot(av, d) * dD) / (D * D);
}

/* The texture coordinates at the hit and their derivatives per pixel. */
static void hit_uv(const sl_tr_ctx *c, const mtri *t, const sl_mesh *m, const double d[3],
                   sl_tr_hit *h)
{
    const uint32_t *idx = m->tri + 3 * (size_t)t->local;
    double uv[3][2], dd[2][3], du, dv;
    int k, j;
    h->has_uv = m->uv != NULL;
    if (!h->has_uv)
        return;
    for (k = 0; k < 3; k++) {
        uv[k][0] = m->uv[2 * (size_t)idx[k]];
        uv[k][1] = m->uv[2 * (size_t)idx[k] + 1];
    }
    /* one pixel right, one pixel down: the eye-space ray's steps */
    tr_set(dd[0], 2.0 / c->w * c->aspect * c->tan_half, 0.0, 0.0);
    tr_set(dd[1], 0.0, -2.0 / c->h * c->tan_half, 0.0);
    for (j = 0; j < 2; j++)
        h->uv[j] = h->bary[0] * uv[0][j] + h->bary[1] * uv[1][j] + h->bary[2] * uv[2][j];
    for (k = 0; k < 2; k++) {
        bary_deriv(t, d, dd[k], &du, &dv);
        for (j = 0; j < 2; j++) /* (1-u-v) uv0 + u uv1 + v uv2 */
            h->duv[2 * k + j] = -(du + dv) * uv[0][j] + du * uv[1][j] + dv * uv[2][j];
    }
}

/* The hit record: position on the flat triangle, normal interpolated. */
static void make_hit(const sl_tr_ctx *c, const mtri *t, const sl_mesh *m, double n[3][3],
                     const double d[3], double tt, double u, double v, sl_tr_hit *h)
{
    const uint32_t *idx = m->tri + 3 * (size_t)t->local;
    double p[3][3];
    int k;
    h->object = t->object;
    h->triangle = t->local;
    h->t = tt;
    h->back = t->back;
    tr_set(h->P, tt * d[0], tt * d[1], tt * d[2]);
    tr_set(h->bary, 1.0 - u - v, u, v);
    for (k = 0; k < 3; k++)
        tr_set(p[k], m->pos[idx[k]].x, m->pos[idx[k]].y, m->pos[idx[k]].z);
    for (k = 0; k < 3; k++) {
        h->N[k] = h->bary[0] * n[0][k] + h->bary[1] * n[1][k] + h->bary[2] * n[2][k];
        h->P_object[k] = h->bary[0] * p[0][k] + h->bary[1] * p[1][k] + h->bary[2] * p[2][k];
    }
    tr_normalize(h->N);
    hit_uv(c, t, m, d, h);
}

/* Pixel rows and columns whose centres the triangle can cover: 0 if none.
 * The triangle is clipped to -z >= znear first, so all it keeps projects. */
static int tri_box(const sl_tr_ctx *c, double v[3][3], int box[4])
{
    double poly[4][3], x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    double sx = 0.5 * c->w / (c->aspect * c->tan_half), sy = 0.5 * c->h / c->tan_half;
    int i, n = 0;
    for (i = 0; i < 3; i++) {
        const double *a = v[i], *b = v[(i + 1) % 3];
        double da = -a[2] - c->znear, db = -b[2] - c->znear;
        if (da >= 0.0)
            memcpy(poly[n++], a, sizeof poly[0]);
        if ((da >= 0.0) != (db >= 0.0)) {
            double f = da / (da - db);
            tr_set(poly[n++], a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), -c->znear);
        }
    }
    for (i = 0; i < n; i++) {
        double w = -poly[i][2] > c->znear ? -poly[i][2] : c->znear;
        double x = 0.5 * c->w + sx * poly[i][0] / w, y = 0.5 * c->h - sy * poly[i][1] / w;
        x0 = x < x0 ? x : x0; x1 = x > x1 ? x : x1;
        y0 = y < y0 ? y : y0; y1 = y > y1 ? y : y1;
    }
    if (n == 0 || !(x1 >= -1.0 && x0 <= c->w + 1.0 && y1 >= -1.0 && y0 <= c->h + 1.0))
        return 0;
    /* centre i + 0.5 in [x0, x1], in image rows (y down) likewise */
    x0 = ceil(x0 - 0.5 - BOX_SLACK); x1 = floor(x1 - 0.5 + BOX_SLACK);
    y0 = ceil(y0 - 0.5 - BOX_SLACK); y1 = floor(y1 - 0.5 + BOX_SLACK);
    box[0] = x0 > 0.0 ? (int)x0 : 0;
    box[1] = y0 > 0.0 ? (int)y0 : 0;
    box[2] = x1 < c->w - 1 ? (int)x1 : c->w - 1;
    box[3] = y1 < c->h - 1 ? (int)y1 : c->h - 1;
    return box[0] <= box[2] && box[1] <= box[3];
}

static void frame_free(mframe *f)
{
    free(f->tri);
    free(f->nrm);
    free(f->vbase);
    free(f->start);
    free(f->list);
}

/* Eye-space normals and triangles of every object; pos is scratch for
 * the eye-space positions.  Triangles that cannot show get object -1. */
static void frame_triangles(const sl_tr_ctx *c, mframe *f, double *pos)
{
    const sl_scene *s = c->s;
    int i, j, k, nv = 0, nt = 0;
    for (i = 0; i < s->nobjects; i++) {
        const sl_mesh *m = &s->objects[i].mesh;
        sl_tr_xform x;
        sl_tr_object_xform(c, &s->objects[i], &x);
        f->vbase[i] = nv;
        for (j = 0; j < m->nverts; j++) {
            eye_vertex(&x, m, (uint32_t)j, pos + 3 * (size_t)(nv + j));
            eye_normal(&x, m, (uint32_t)j, f->nrm + 3 * (size_t)(nv + j));
        }
        for (j = 0; j < m->ntris; j++, nt++) {
            double v[3][3];
            mtri *t = &f->tri[nt];
            for (k = 0; k < 3; k++)
                memcpy(v[k], pos + 3 * (size_t)(nv + (int)m->tri[3 * j + k]), sizeof v[k]);
            t->object = x.ok && tri_setup(v, s->opts.cull_back, t) ? i : -1;
            t->local = j;
        }
        nv += m->nverts;
    }
}

/* Tile lists: count, offsets, fill (boxes kept from the count pass). */
static int frame_tiles(const sl_tr_ctx *c, mframe *f, const double *pos, int *boxes, sl_error *err)
{
    size_t ntiles = (size_t)f->tw * (size_t)f->th, k, *cur;
    int i, tx, ty;
    for (i = 0; i < f->ntri; i++) {
        mtri *t = &f->tri[i];
        const sl_mesh *m = t->object >= 0 ? &c->s->objects[t->object].mesh : NULL;
        double v[3][3];
        int *b = boxes + 4 * (size_t)i, j;
        if (!m)
            continue;
        for (j = 0; j < 3; j++)
            memcpy(v[j], pos + 3 * (size_t)(f->vbase[t->object] + (int)m->tri[3 * t->local + j]),
                   sizeof v[j]);
        if (!tri_box(c, v, b)) {
            t->object = -1;
            continue;
        }
        for (ty = b[1] / TILE; ty <= b[3] / TILE; ty++)
            for (tx = b[0] / TILE; tx <= b[2] / TILE; tx++)
                f->start[(size_t)ty * f->tw + tx + 1]++;
    }
    for (k = 0; k < ntiles; k++)
        f->start[k + 1] += f->start[k];
    if (f->start[ntiles] > MAX_TILE_ENTRIES)
        return sl_error_set(err, c->s->path, 0, "mesh truth: triangles cover too many tiles (%lu)",
                            (unsigned long)f->start[ntiles]);
    f->list = malloc((f->start[ntiles] ? f->start[ntiles] : 1) * sizeof *f->list);
    cur = malloc(ntiles * sizeof *cur);
    if (!f->list || !cur) {
        free(cur);
        return sl_error_set(err, c->s->path, 0, "mesh truth: out of memory");
    }
    memcpy(cur, f->start, ntiles * sizeof *cur);
    for (i = 0; i < f->ntri; i++) {
        const int *b = boxes + 4 * (size_t)i;
        if (f->tri[i].object < 0)
            continue;
        for (ty = b[1] / TILE; ty <= b[3] / TILE; ty++)
            for (tx = b[0] / TILE; tx <= b[2] / TILE; tx++)
                f->list[cur[(size_t)ty * f->tw + tx]++] = i;
    }
    free(cur);
    return SL_OK;
}

static int frame_build(const sl_tr_ctx *c, mframe *f, sl_error *err)
{
    const sl_scene *s = c->s;
    size_t nv = 0, nt = 0;
    double *pos;
    int *boxes, i, rc;
    memset(f, 0, sizeof *f);
    for (i = 0; i < s->nobjects; i++) {
        nv += (size_t)s->objects[i].mesh.nverts;
        nt += (size_t)s->objects[i].mesh.ntris;
    }
    if (nv > (size_t)1 << 28 || nt > (size_t)1 << 28)
        return sl_error_set(err, s->path, 0, "mesh truth: too many vertices or triangles");
    f->ntri = (int)nt;
    f->tw = (c->w + TILE - 1) / TILE;
    f->th = (c->h + TILE - 1) / TILE;
    f->tri = malloc((nt ? nt : 1) * sizeof *f->tri);
    f->nrm = malloc((nv ? nv : 1) * 3 * sizeof *f->nrm);
    f->vbase = malloc(((size_t)s->nobjects + 1) * sizeof *f->vbase);
    f->start = calloc((size_t)f->tw * (size_t)f->th + 1, sizeof *f->start);
    pos = malloc((nv ? nv : 1) * 3 * sizeof *pos);
    boxes = malloc((nt ? nt : 1) * 4 * sizeof *boxes);
    if (!f->tri || !f->nrm || !f->vbase || !f->start || !pos || !boxes) {
        rc = sl_error_set(err, s->path, 0, "mesh truth: out of memory");
    } else {
        frame_triangles(c, f, pos);
        rc = frame_tiles(c, f, pos, boxes, err);
    }
    free(pos);
    free(boxes);
    return rc;
}

static void frame_normals(const mframe *f, const sl_mesh *m, const mtri *t, double n[3][3])
{
    int k;
    for (k = 0; k < 3; k++) {
        size_t vi = (size_t)f->vbase[t->object] + m->tri[3 * (size_t)t->local + k];
        memcpy(n[k], f->nrm + 3 * vi, sizeof n[k]);
    }
}

static void frame_pixel(const sl_tr_ctx *c, const mframe *f, int x, int y, sl_truth_sample *out)
{
    size_t tile = (size_t)(y / TILE) * f->tw + (size_t)(x / TILE), e;
    const mtri *best = NULL;
    double d[3], bt = 0.0, bu = 0.0, bv = 0.0, n[3][3];
    sl_tr_hit h;
    sl_tr_pixel_ray(c, x, y, d);
    for (e = f->start[tile]; e < f->start[tile + 1]; e++) {
        const mtri *t = &f->tri[f->list[e]];
        double tt, u, v;
        if (tri_intersect(t, d, c->znear, c->zfar, &tt, &u, &v) && (!best || tt < bt)) {
            best = t;
            bt = tt; bu = u; bv = v;
        }
    }
    if (best) {
        const sl_mesh *m = &c->s->objects[best->object].mesh;
        frame_normals(f, m, best, n);
        make_hit(c, best, m, n, d, bt, bu, bv, &h);
    }
    sl_tr_shade(c, best ? &h : NULL, d, out);
}

int sl_tr_mesh_render(const sl_tr_ctx *c, uint8_t *rgb, uint8_t *mask, sl_error *err)
{
    mframe f;
    sl_truth_sample *sm = malloc(sizeof *sm);
    int x, y;
    if (!sm)
        return sl_error_set(err, c->s->path, 0, "mesh truth: out of memory");
    if (frame_build(c, &f, err) != SL_OK) {
        frame_free(&f);
        free(sm);
        return SL_FAIL;
    }
    for (y = 0; y < c->h; y++)
        for (x = 0; x < c->w; x++) {
            size_t p = (size_t)y * (size_t)c->w + (size_t)x;
            frame_pixel(c, &f, x, y, sm);
            memcpy(rgb + 3 * p, sm->rgb, 3);
            if (mask)
                mask[p] = (uint8_t)sm->hit;
        }
    frame_free(&f);
    free(sm);
    return SL_OK;
}

/* One pixel, every triangle tested (no lists): the same arithmetic as
 * the render, so the same result. */
int sl_tr_mesh_pixel(const sl_tr_ctx *c, int x, int y, sl_truth_sample *out)
{
    const sl_scene *s = c->s;
    double d[3], bt = 0.0, bu = 0.0, bv = 0.0;
    mtri best;
    sl_tr_xform bx;
    int i, j, k, found = 0;
    sl_tr_pixel_ray(c, x, y, d);
    for (i = 0; i < s->nobjects; i++) {
        const sl_mesh *m = &s->objects[i].mesh;
        sl_tr_xform xf;
        sl_tr_object_xform(c, &s->objects[i], &xf);
        for (j = 0; xf.ok && j < m->ntris; j++) {
            double v[3][3], tt, u, w;
            mtri t;
            for (k = 0; k < 3; k++)
                eye_vertex(&xf, m, m->tri[3 * j + k], v[k]);
            if (!tri_setup(v, s->opts.cull_back, &t) ||
                !tri_intersect(&t, d, c->znear, c->zfar, &tt, &u, &w) || (found && !(tt < bt)))
                continue;
            t.object = i;
            t.local = j;
            best = t;
            bx = xf;
            bt = tt; bu = u; bv = w;
            found = 1;
        }
    }
    if (found) {
        const sl_mesh *m = &s->objects[best.object].mesh;
        double n[3][3];
        sl_tr_hit h;
        for (k = 0; k < 3; k++)
            eye_normal(&bx, m, m->tri[3 * (size_t)best.local + k], n[k]);
        make_hit(c, &best, m, n, d, bt, bu, bv, &h);
        sl_tr_shade(c, &h, d, out);
        return SL_OK;
    }
    sl_tr_shade(c, NULL, d, out);
    return SL_OK;
}
