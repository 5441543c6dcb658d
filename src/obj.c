/* obj.c — the Wavefront OBJ loader: polygons, smoothing groups, materials.
 *
 * Read:    v x y z [w] (w ignored; 6 numbers, x y z r g b, also accepted,
 *          colour ignored), vn x y z (normalized; zero length is an error),
 *          vt u [v [w]] (counted for index checks, otherwise ignored),
 *          f with 3 or more corners v, v/vt, v//vn or v/vt/vn (all corners
 *          of a face with a normal, or none), fan-triangulated from its
 *          first corner; s N, s off, s 0; usemtl NAME; mtllib FILE...
 *          (each resolved beside the OBJ file, read at once: a material is
 *          known from its mtllib line on).
 * Ignored: o, g, vp, and the display attributes bevel, c_interp, d_interp,
 *          lod, mg, usemap, maplib, shadow_obj, trace_obj.
 * Refused: the other element and free-form keywords (l, p, curv, curv2,
 *          surf, cstype, deg, bmat, step, parm, trim, hole, scrv, sp, end,
 *          con, ctech, stech) with "unsupported keyword", anything else with
 *          "unknown keyword".
 *
 * Indices count from 1; negative ones count back from the last element
 * read so far; an index must name an element defined above it.  Triangles
 * before the first usemtl use material 0, sl_material_default(); a usemtl
 * naming no material of an earlier mtllib is an error.  Without any usemtl
 * the mesh has tri_material NULL, so the draw call's material applies.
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
 * the same final normal (bit for bit).
 */
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/mesh.h"
#include "objtext.h"

#define DEFAULT_GROUP (-1)
/* Smoothing costs (corners at a position)^2; past this many, flat. */
#define MAX_SMOOTH_VALENCE 4096

typedef struct obj_corner {
    int p, n;                 /* position index; normal index or -1 */
} obj_corner;

typedef struct obj_face {
    int first, count;         /* its corners */
    int group;                /* smoothing group; 0: flat */
    int material;
} obj_face;

typedef struct obj_data {
    sl_vec3 *v, *vn;
    int nv, cap_v, nvn, cap_vn, nvt;
    obj_corner *c;
    int nc, cap_c;
    obj_face *f;
    int nf, cap_f, ntris;
    sl_material *mats;        /* [0] is the default material */
    int nmats;
    int group, material, used_mtl;
} obj_data;

static const char *const ignored_kw[] = {
    "o", "g", "vp", "bevel", "c_interp", "d_interp", "lod", "mg", "usemap", "maplib",
    "shadow_obj", "trace_obj",
};
static const char *const refused_kw[] = {
    "l", "p", "curv", "curv2", "surf", "cstype", "deg", "bmat", "step", "parm", "trim",
    "hole", "scrv", "sp", "end", "con", "ctech", "stech",
};

static int in_list(const char *k, const char *const *list, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (strcmp(k, list[i]) == 0)
            return 1;
    return 0;
}

/* p itself when it has room for `need` elements (capacity *cap), else a
 * bigger block, or NULL (p still valid) when memory is short. */
static void *grow(void *p, int *cap, int need, size_t elem)
{
    void *q;
    int c = *cap ? *cap : 256;
    if (need <= *cap)
        return p;
    while (c < need)
        c *= 2;
    q = realloc(p, (size_t)c * elem);
    if (q)
        *cap = c;
    return q;
}

static int parse_floats(sl_objtext *t, float *f, int n, sl_error *err)
{
    int i;
    for (i = 0; i < n; i++)
        if (sl_objtext_float(t, 1 + i, &f[i], err))
            return SL_FAIL;
    return SL_OK;
}

static int parse_v(sl_objtext *t, obj_data *d, sl_error *err)
{
    float f[6];
    sl_vec3 *q;
    int n = t->ntok - 1;
    if (n != 3 && n != 4 && n != 6)
        return sl_objtext_fail(t, err, "v takes 3 numbers (x y z [w]), got %d", n);
    if (d->nv >= SL_MAX_MESH_VERTICES)
        return sl_objtext_fail(t, err, "more than %d vertices", SL_MAX_MESH_VERTICES);
    if (parse_floats(t, f, n, err))
        return SL_FAIL;
    if (!(q = grow(d->v, &d->cap_v, d->nv + 1, sizeof *q)))
        return sl_objtext_fail(t, err, "out of memory");
    d->v = q;
    d->v[d->nv++] = sl_v3(f[0], f[1], f[2]);
    return SL_OK;
}

static int parse_vn(sl_objtext *t, obj_data *d, sl_error *err)
{
    float f[3];
    sl_vec3 *q;
    double len;
    if (t->ntok != 4)
        return sl_objtext_fail(t, err, "vn takes 3 numbers (x y z), got %d", t->ntok - 1);
    if (d->nvn >= SL_MAX_MESH_VERTICES)
        return sl_objtext_fail(t, err, "more than %d normals", SL_MAX_MESH_VERTICES);
    if (parse_floats(t, f, 3, err))
        return SL_FAIL;
    if (!(q = grow(d->vn, &d->cap_vn, d->nvn + 1, sizeof *q)))
        return sl_objtext_fail(t, err, "out of memory");
    d->vn = q;
    len = sqrt((double)f[0] * f[0] + (double)f[1] * f[1] + (double)f[2] * f[2]);
    if (!(len > 1e-30))
        return sl_objtext_fail(t, err, "zero-length normal");
    d->vn[d->nvn++] = sl_v3((float)(f[0] / len) + 0.0f, (float)(f[1] / len) + 0.0f,
                            (float)(f[2] / len) + 0.0f);
    return SL_OK;
}

static int parse_vt(sl_objtext *t, obj_data *d, sl_error *err)
{
    float f[3];
    int n = t->ntok - 1;
    if (n < 1 || n > 3)
        return sl_objtext_fail(t, err, "vt takes 1 to 3 numbers (u [v [w]]), got %d", n);
    if (d->nvt >= SL_MAX_MESH_VERTICES)
        return sl_objtext_fail(t, err, "more than %d texture coordinates", SL_MAX_MESH_VERTICES);
    if (parse_floats(t, f, n, err))
        return SL_FAIL;
    d->nvt++;
    return SL_OK;
}

/* One index of a corner, s[0..len), into an array of `count` elements. */
static int parse_index(sl_objtext *t, const char *tok, const char *s, size_t len, int count,
                       const char *what, int *out, sl_error *err)
{
    size_t i = (len > 0 && s[0] == '-') ? 1 : 0;
    long long v = 0;
    if (i == len)
        return sl_objtext_fail(t, err, "bad face corner '%.40s'", tok);
    for (; i < len; i++) {
        if (s[i] < '0' || s[i] > '9')
            return sl_objtext_fail(t, err, "bad face corner '%.40s'", tok);
        if (v <= INT_MAX)
            v = v * 10 + (s[i] - '0');
    }
    if (v == 0)
        return sl_objtext_fail(t, err, "index 0 in face corner '%.40s' (OBJ counts from 1)", tok);
    v = s[0] == '-' ? count + 1 - v : v;
    if (v < 1 || v > count)
        return sl_objtext_fail(t, err, "%s index in '%.40s' out of range (%d defined so far)",
                               what, tok, count);
    *out = (int)v - 1;
    return SL_OK;
}

static int parse_corner(sl_objtext *t, obj_data *d, const char *tok, obj_corner *c,
                        sl_error *err)
{
    const char *s1 = strchr(tok, '/'), *s2 = s1 ? strchr(s1 + 1, '/') : NULL;
    size_t len = strlen(tok);
    int vt;
    if (s2 && strchr(s2 + 1, '/'))
        return sl_objtext_fail(t, err, "bad face corner '%.40s'", tok);
    c->n = -1;
    if (parse_index(t, tok, tok, s1 ? (size_t)(s1 - tok) : len, d->nv, "vertex", &c->p, err))
        return SL_FAIL;
    if (!s1)
        return SL_OK;
    if (s2 ? s2 > s1 + 1 : 1) { /* a vt is given, or required by v/vt */
        size_t n = s2 ? (size_t)(s2 - s1 - 1) : strlen(s1 + 1);
        if (parse_index(t, tok, s1 + 1, n, d->nvt, "texture coordinate", &vt, err))
            return SL_FAIL;
    }
    if (s2)
        return parse_index(t, tok, s2 + 1, strlen(s2 + 1), d->nvn, "normal", &c->n, err);
    return SL_OK;
}

static int parse_f(sl_objtext *t, obj_data *d, sl_error *err)
{
    obj_face *f;
    obj_corner *c;
    int i, k = t->ntok - 1;
    if (k < 3)
        return sl_objtext_fail(t, err, "face has %d corner%s, needs at least 3", k,
                               k == 1 ? "" : "s");
    if (d->ntris + (k - 2) > SL_MAX_MESH_TRIANGLES)
        return sl_objtext_fail(t, err, "more than %d triangles", SL_MAX_MESH_TRIANGLES);
    if (!(c = grow(d->c, &d->cap_c, d->nc + k, sizeof *c)))
        return sl_objtext_fail(t, err, "out of memory");
    d->c = c;
    if (!(f = grow(d->f, &d->cap_f, d->nf + 1, sizeof *f)))
        return sl_objtext_fail(t, err, "out of memory");
    d->f = f;
    for (i = 0, c = d->c + d->nc; i < k; i++) {
        if (parse_corner(t, d, t->tok[1 + i], &c[i], err))
            return SL_FAIL;
        if ((c[i].n < 0) != (c[0].n < 0))
            return sl_objtext_fail(t, err, "face mixes corners with and without normals");
    }
    f = &d->f[d->nf++];
    f->first = d->nc;
    f->count = k;
    f->group = d->group;
    f->material = d->material;
    d->nc += k;
    d->ntris += k - 2;
    return SL_OK;
}

static int parse_s(sl_objtext *t, obj_data *d, sl_error *err)
{
    const char *s;
    char *end;
    long g;
    if (t->ntok != 2)
        return sl_objtext_fail(t, err, "s takes one argument (a group number or off), got %d",
                               t->ntok - 1);
    s = t->tok[1];
    if (strcmp(s, "off") == 0) {
        d->group = 0;
        return SL_OK;
    }
    errno = 0;
    g = strtol(s, &end, 10);
    if (end == s || *end || s[0] == '-' || s[0] == '+' || errno || g > INT_MAX)
        return sl_objtext_fail(t, err, "s takes a group number >= 0 or off, not '%.40s'", s);
    d->group = (int)g;
    return SL_OK;
}

static int parse_usemtl(sl_objtext *t, obj_data *d, sl_error *err)
{
    int i;
    if (t->ntok != 2)
        return sl_objtext_fail(t, err, "usemtl takes one name, got %d words", t->ntok - 1);
    for (i = 1; i < d->nmats; i++) {
        if (strcmp(d->mats[i].name, t->tok[1]) == 0) {
            d->material = i;
            d->used_mtl = 1;
            return SL_OK;
        }
    }
    return sl_objtext_fail(t, err, "usemtl '%.60s': no such material in any mtllib above",
                           t->tok[1]);
}

static int parse_mtllib(sl_objtext *t, obj_data *d, sl_error *err)
{
    char path[4096];
    const char *slash = strrchr(t->path, '/');
    size_t dir = slash ? (size_t)(slash - t->path + 1) : 0;
    int i;
    if (t->ntok < 2)
        return sl_objtext_fail(t, err, "mtllib takes at least one file name");
    for (i = 1; i < t->ntok; i++) {
        const char *name = t->tok[i];
        size_t n = name[0] == '/' ? 0 : dir, len = strlen(name);
        FILE *f;
        if (n + len + 1 > sizeof path)
            return sl_objtext_fail(t, err, "mtllib path too long");
        memcpy(path, t->path, n);
        memcpy(path + n, name, len + 1);
        f = fopen(path, "rb");
        if (!f)
            return sl_objtext_fail(t, err, "mtllib: cannot open '%.100s': %s", path,
                                   strerror(errno));
        fclose(f);
        if (sl_material_load_mtl(&d->mats, &d->nmats, path, err))
            return SL_FAIL;
    }
    return SL_OK;
}

static int obj_statement(sl_objtext *t, obj_data *d, sl_error *err)
{
    const char *k = t->tok[0];
    if (!strcmp(k, "v"))
        return parse_v(t, d, err);
    if (!strcmp(k, "f"))
        return parse_f(t, d, err);
    if (!strcmp(k, "vn"))
        return parse_vn(t, d, err);
    if (!strcmp(k, "vt"))
        return parse_vt(t, d, err);
    if (!strcmp(k, "s"))
        return parse_s(t, d, err);
    if (!strcmp(k, "usemtl"))
        return parse_usemtl(t, d, err);
    if (!strcmp(k, "mtllib"))
        return parse_mtllib(t, d, err);
    if (in_list(k, ignored_kw, sizeof ignored_kw / sizeof ignored_kw[0]))
        return SL_OK;
    if (in_list(k, refused_kw, sizeof refused_kw / sizeof refused_kw[0]))
        return sl_objtext_fail(t, err, "unsupported keyword '%s'", k);
    return sl_objtext_fail(t, err, "unknown keyword '%.40s'", k);
}

static int parse_file(obj_data *d, const char *path, sl_error *err)
{
    sl_objtext *t = sl_objtext_open(path);
    int r;
    if (!t)
        return sl_error_set(err, path, 0, "cannot open: %s", strerror(errno));
    d->mats = malloc(sizeof *d->mats);
    if (!d->mats) {
        sl_objtext_close(t);
        return sl_error_set(err, path, 0, "out of memory");
    }
    d->mats[0] = sl_material_default();
    d->nmats = 1;
    d->group = DEFAULT_GROUP;
    while ((r = sl_objtext_next(t, err)) == 1)
        if (t->ntok > 0 && obj_statement(t, d, err))
            break;
    sl_objtext_close(t);
    if (r != 0)
        return SL_FAIL;
    if (d->nf == 0)
        return sl_error_set(err, path, 0, "no faces: nothing to draw");
    return SL_OK;
}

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
static void face_geometry(const obj_data *d, gen *g)
{
    int fi, i;
    for (fi = 0; fi < d->nf; fi++) {
        const obj_face *f = &d->f[fi];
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

static void incidence(const obj_data *d, gen *g)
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
static sl_vec3 smooth_normal(const obj_data *d, const gen *g, int ci, double cos_crease)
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

static int corner_normals(const obj_data *d, sl_vec3 *cn, float crease_degrees)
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

/* Output vertices, one per distinct (position index, normal bits). */
typedef struct verts {
    sl_vec3 *pos, *nrm;
    int *vp, n;
} verts;

static int same_vertex(const verts *o, int v, int p, sl_vec3 n)
{
    return o->vp[v] == p && float_bits(o->nrm[v].x) == float_bits(n.x) &&
           float_bits(o->nrm[v].y) == float_bits(n.y) && float_bits(o->nrm[v].z) == float_bits(n.z);
}

/* Fills cv[i], the output vertex of corner i. */
static int weld(const obj_data *d, const sl_vec3 *cn, verts *o, uint32_t *cv)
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

static void triangles(const obj_data *d, const uint32_t *cv, uint32_t *tri, uint16_t *tm)
{
    int fi, i, t = 0;
    for (fi = 0; fi < d->nf; fi++) {
        const obj_face *f = &d->f[fi];
        for (i = 1; i + 1 < f->count; i++, t++) {
            tri[3 * t] = cv[f->first];
            tri[3 * t + 1] = cv[f->first + i];
            tri[3 * t + 2] = cv[f->first + i + 1];
            if (tm)
                tm[t] = (uint16_t)f->material;
        }
    }
}

static int build_mesh(obj_data *d, sl_mesh *out, const char *path, float crease, sl_error *err)
{
    verts o = {NULL, NULL, NULL, 0};
    sl_vec3 *cn = malloc((size_t)d->nc * sizeof *cn);
    uint32_t *cv = malloc((size_t)d->nc * sizeof *cv);
    uint32_t *tri = malloc((size_t)d->ntris * 3 * sizeof *tri);
    uint16_t *tm = d->used_mtl ? malloc((size_t)d->ntris * sizeof *tm) : NULL;
    int r = SL_FAIL;
    o.pos = malloc((size_t)d->nc * sizeof *o.pos);
    o.nrm = malloc((size_t)d->nc * sizeof *o.nrm);
    o.vp = malloc((size_t)d->nc * sizeof *o.vp);
    if (!cn || !cv || !tri || (d->used_mtl && !tm) || !o.pos || !o.nrm || !o.vp ||
        corner_normals(d, cn, crease) || weld(d, cn, &o, cv))
        sl_error_set(err, path, 0, "out of memory (%d corners)", d->nc);
    else if (o.n > SL_MAX_MESH_VERTICES)
        sl_error_set(err, path, 0, "more than %d distinct vertices", SL_MAX_MESH_VERTICES);
    else
        r = SL_OK;
    if (r == SL_OK) {
        triangles(d, cv, tri, tm);
        out->pos = o.pos;
        out->nrm = o.nrm;
        out->nverts = o.n;
        out->tri = tri;
        out->ntris = d->ntris;
        out->tri_material = tm;
        out->owned = 1;
        if (d->used_mtl || d->nmats > 1) {
            out->materials = d->mats;
            out->nmaterials = d->nmats;
            d->mats = NULL;
        }
        o.pos = o.nrm = NULL;
        tri = NULL;
        tm = NULL;
    }
    free(o.pos);
    free(o.nrm);
    free(o.vp);
    free(cn);
    free(cv);
    free(tri);
    free(tm);
    return r;
}

static void obj_data_free(obj_data *d)
{
    free(d->v);
    free(d->vn);
    free(d->c);
    free(d->f);
    free(d->mats);
}

int sl_mesh_load_obj(sl_mesh *out, const char *path, float crease_degrees, sl_error *err)
{
    obj_data d;
    int r;
    if (!out || !path)
        return sl_error_set(err, path ? path : "", 0, "no mesh or no path");
    memset(out, 0, sizeof *out);
    if (!(crease_degrees >= 0.0f && crease_degrees <= 180.0f))
        return sl_error_set(err, path, 0, "crease angle must be between 0 and 180 degrees (got %g)",
                            (double)crease_degrees);
    memset(&d, 0, sizeof d);
    r = parse_file(&d, path, err);
    if (r == SL_OK)
        r = build_mesh(&d, out, path, crease_degrees, err);
    obj_data_free(&d);
    return r;
}
