/* obj.c — the Wavefront OBJ loader: polygons, smoothing groups, materials.
 *
 * Read:    v x y z [w] (w ignored; x y z r g b also, its colour skipped),
 *          vn x y z (normalized; vn 0 0 0 is read as no normal: the corners
 *          naming it get computed ones), vt u [v [w]] (u and v per corner,
 *          kept when a material has a map; v defaults to 0, w is ignored), f with 3 or more corners v, v/vt,
 *          v//vn, v/vt/vn, v/vt/ or v/ (all corners of a face written with
 *          a normal, or none), cut into triangles by obj_tri.c; s N, s off,
 *          s 0, s alone (s off); usemtl NAME (words joined by one space),
 *          usemtl alone (the default material); mtllib FILE... (each
 *          resolved beside the OBJ file, read at once: a material is known
 *          from its mtllib line on; a file named again, by any path, is not
 *          read again); o and g (names, nothing to draw).
 * Skipped, one warning a kind (first line, count; scanlit/obj.h): l and p,
 *          the free-form statements (vp cstype deg bmat step curv curv2
 *          surf parm trim hole scrv sp end con mg ctech stech), the display
 *          attributes (bevel c_interp d_interp lod usemap maplib shadow_obj
 *          trace_obj), call and csh (never read, never run), vertex
 *          colours, zero normals, a usemtl naming no
 *          material of an earlier mtllib (material 0, the default), and,
 *          one warning each, an mtllib file that cannot be opened.
 * Refused: any other keyword ("unknown keyword"), and every bad number,
 *          count or index, with the file and the line.
 *
 * Indices count from 1 (a leading '+' allowed); negative ones count back
 * from the last element read so far; an index must name an element defined
 * above it.  Triangles before the first usemtl use material 0,
 * sl_material_default().  Without any usemtl that finds a material the
 * mesh has tri_material NULL, so the draw call's material applies.
 *
 * Normals not given with vn are generated, from the smoothing groups and
 * the crease angle, and corners are shared as vertices, as obj_build.c
 * describes.  Every mesh limit (SL_MAX_MESH_*) is checked here.
 */
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "scanlit/mesh.h"
#include "obj_build.h"
#include "objtext.h"
#include "grow.h"

#define DEFAULT_GROUP (-1)

/* What is skipped with a warning, one a kind (sl_objtext_skip). */
enum { K_ELEMENT, K_FREEFORM, K_DISPLAY, K_VT, K_COLOR, K_ZERO_VN, K_USEMTL, K_CALL, K_NKINDS };

static const char *const skip_what[K_NKINDS] = {
    "line and point elements are not drawn",
    "free-form geometry (curves, surfaces) is not drawn",
    "display and render attributes are not used",
    NULL, /* (vt is read now) */
    "vertex colours are not drawn (the material's colour is)",
    "zero-length normal: the corners using it get normals computed from the faces",
    "no such material in any mtllib above: the default material is used",
    "other files and commands are not read or run",
};

static const char *const element_kw[] = {"l", "p"};
static const char *const freeform_kw[] = {
    "vp", "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole",
    "scrv", "sp", "end", "con", "mg", "ctech", "stech",
};
static const char *const display_kw[] = {
    "bevel", "c_interp", "d_interp", "lod", "usemap", "maplib", "shadow_obj", "trace_obj",
};

static int in_list(const char *k, const char *const *list, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (strcmp(k, list[i]) == 0)
            return 1;
    return 0;
}

/* Room for need elements in an array of the loader's, growing from 256. */
static void *grow(void *p, int *cap, int need, size_t elem)
{
    return sl_grow(p, cap, need, 256, INT_MAX, elem);
}

static int parse_floats(sl_objtext *t, float *f, int n, sl_error *err)
{
    int i;
    for (i = 0; i < n; i++)
        if (sl_objtext_float(t, 1 + i, &f[i], err))
            return SL_FAIL;
    return SL_OK;
}

static int parse_v(sl_objtext *t, sl_obj_data *d, sl_error *err)
{
    float f[6];
    sl_vec3 *q;
    int n = t->ntok - 1;
    if (n != 3 && n != 4 && n != 6)
        return sl_objtext_fail(t, err, "v takes 3 numbers (x y z [w]), got %d", n);
    if (n == 6)
        sl_objtext_skip(t, K_COLOR, "v");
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

static int parse_vn(sl_objtext *t, sl_obj_data *d, sl_error *err)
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
    if (!(len > 1e-30)) { /* read as no normal: corners naming it get computed ones */
        sl_objtext_skip(t, K_ZERO_VN, "vn");
        d->vn[d->nvn++] = sl_v3(0.0f, 0.0f, 0.0f);
        return SL_OK;
    }
    d->vn[d->nvn++] = sl_v3((float)(f[0] / len) + 0.0f, (float)(f[1] / len) + 0.0f,
                            (float)(f[2] / len) + 0.0f);
    return SL_OK;
}

static int parse_vt(sl_objtext *t, sl_obj_data *d, sl_error *err)
{
    float f[3] = {0.0f, 0.0f, 0.0f}, *q;
    int n = t->ntok - 1;
    if (n < 1 || n > 3)
        return sl_objtext_fail(t, err, "vt takes 1 to 3 numbers (u [v [w]]), got %d", n);
    if (d->nvt >= SL_MAX_MESH_VERTICES)
        return sl_objtext_fail(t, err, "more than %d texture coordinates", SL_MAX_MESH_VERTICES);
    if (parse_floats(t, f, n, err))
        return SL_FAIL;
    if (!(q = grow(d->vt, &d->cap_vt, d->nvt + 1, 2 * sizeof *q)))
        return sl_objtext_fail(t, err, "out of memory");
    d->vt = q;
    d->vt[2 * d->nvt] = f[0];
    d->vt[2 * d->nvt + 1] = f[1];
    d->nvt++;
    return SL_OK;
}

/* One index of a corner, s[0..len), into an array of `count` elements. */
static int parse_index(sl_objtext *t, const char *tok, const char *s, size_t len, int count,
                       const char *what, int *out, sl_error *err)
{
    size_t i = (len > 0 && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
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

static int parse_corner(sl_objtext *t, sl_obj_data *d, const char *tok, sl_obj_corner *c,
                        sl_error *err)
{
    const char *s1 = strchr(tok, '/'), *s2 = s1 ? strchr(s1 + 1, '/') : NULL;
    size_t len = strlen(tok);
    if (s2 && strchr(s2 + 1, '/'))
        return sl_objtext_fail(t, err, "bad face corner '%.40s'", tok);
    c->n = -1;
    c->t = -1;
    if (parse_index(t, tok, tok, s1 ? (size_t)(s1 - tok) : len, d->nv, "vertex", &c->p, err))
        return SL_FAIL;
    if (!s1)
        return SL_OK;
    if (s2 ? s2 > s1 + 1 : s1[1] != 0) { /* a vt is given (v/ has none) */
        size_t n = s2 ? (size_t)(s2 - s1 - 1) : strlen(s1 + 1);
        if (parse_index(t, tok, s1 + 1, n, d->nvt, "texture coordinate", &c->t, err))
            return SL_FAIL;
        d->corners_vt++;
    }
    if (s2 && s2[1]) /* v/vt/ (nothing after the second '/'): no normal */
        return parse_index(t, tok, s2 + 1, strlen(s2 + 1), d->nvn, "normal", &c->n, err);
    return SL_OK;
}

static int parse_f(sl_objtext *t, sl_obj_data *d, sl_error *err)
{
    sl_obj_face *f;
    sl_obj_corner *c;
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
    for (i = 0; i < k; i++) /* a zero vn is no normal */
        if (c[i].n >= 0 && d->vn[c[i].n].x == 0.0f && d->vn[c[i].n].y == 0.0f &&
            d->vn[c[i].n].z == 0.0f)
            c[i].n = -1;
    f = &d->f[d->nf++];
    f->first = d->nc;
    f->count = k;
    f->group = d->group;
    f->material = d->material;
    f->line = t->line;
    d->nc += k;
    d->ntris += k - 2;
    return SL_OK;
}

static int parse_s(sl_objtext *t, sl_obj_data *d, sl_error *err)
{
    const char *s;
    char *end;
    long g;
    if (t->ntok > 2)
        return sl_objtext_fail(t, err, "s takes one argument (a group number or off), got %d",
                               t->ntok - 1);
    s = t->ntok == 2 ? t->tok[1] : "off"; /* `s` alone: as `s off` */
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

/* FNV-1a, then a final mix so that the low bits depend on every byte. */
static uint32_t name_hash(const char *s)
{
    uint64_t h = 0xcbf29ce484222325u;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 0x100000001b3u;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdu;
    h ^= h >> 33;
    return (uint32_t)h;
}

/* The slot of name in the table: its material, or the empty slot for it. */
static int *name_slot(const sl_obj_data *d, const char *name)
{
    uint32_t mask = (uint32_t)d->cap_names - 1, h = name_hash(name) & mask;
    while (d->names[h] >= 0 && strcmp(d->mats[d->names[h]].name, name) != 0)
        h = (h + 1) & mask;
    return &d->names[h];
}

/* Adds mats[from..nmats) to the name table, the first of equal names kept
 * (as a linear search would find it); the table stays under half full. */
static int index_names(sl_obj_data *d, int from)
{
    int i;
    if (2 * d->nmats > d->cap_names) {
        int cap = 64, *t;
        while (cap < 2 * d->nmats)
            cap *= 2;
        if (!(t = malloc((size_t)cap * sizeof *t)))
            return SL_FAIL;
        free(d->names);
        d->names = t;
        d->cap_names = cap;
        memset(t, 0xff, (size_t)cap * sizeof *t);
        from = 1;
    }
    for (i = from; i < d->nmats; i++) {
        int *slot = name_slot(d, d->mats[i].name);
        if (*slot < 0)
            *slot = i;
    }
    return SL_OK;
}

static int parse_usemtl(sl_objtext *t, sl_obj_data *d, sl_error *err)
{
    char name[sizeof d->mats[0].name];
    int i;
    if (t->ntok == 1) { /* `usemtl` alone: the default material */
        d->material = 0;
        return SL_OK;
    }
    if (sl_objtext_name(t, name, sizeof name, err))
        return SL_FAIL;
    i = d->names ? *name_slot(d, name) : -1;
    if (i < 1) {
        sl_objtext_skip(t, K_USEMTL, name);
        i = 0;
    }
    d->material = i;
    d->used_mtl |= i > 0;
    return SL_OK;
}

/* An MTL file read already, known by its device and inode. */
struct sl_obj_lib {
    dev_t dev;
    ino_t ino;
};

/* 1 when the file at path was read already, else 0 and it is noted. */
static int read_before(sl_obj_data *d, const struct stat *st)
{
    struct sl_obj_lib *l;
    int i;
    for (i = 0; i < d->nlibs; i++)
        if (d->libs[i].dev == st->st_dev && d->libs[i].ino == st->st_ino)
            return 1;
    if (!(l = grow(d->libs, &d->cap_libs, d->nlibs + 1, sizeof *l)))
        return SL_FAIL;
    d->libs = l;
    l[d->nlibs].dev = st->st_dev;
    l[d->nlibs++].ino = st->st_ino;
    return 0;
}

static int parse_mtllib(sl_objtext *t, sl_obj_data *d, sl_error *err)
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
        struct stat st;
        int from = d->nmats, seen;
        if (n + len + 1 > sizeof path)
            return sl_objtext_fail(t, err, "mtllib path too long");
        memcpy(path, t->path, n);
        memcpy(path + n, name, len + 1);
        if (stat(path, &st) != 0) { /* legal, and common: the default material */
            sl_warnings_add(d->warn, t->path, t->line, "mtllib: cannot open '%.100s': %s; "
                            "its materials are not known (the default material is used)",
                            path, strerror(errno));
            continue;
        }
        if ((seen = read_before(d, &st)) != 0) {
            if (seen < 0)
                return sl_objtext_fail(t, err, "out of memory");
            continue; /* its materials are known: reading it again adds none usemtl finds */
        }
        if (sl_mtl_load(&d->mats, &d->nmats, path, &d->texs, d->warn, err))
            return SL_FAIL;
        if (index_names(d, from))
            return sl_objtext_fail(t, err, "out of memory");
    }
    return SL_OK;
}

static int unknown_keyword(sl_objtext *t, const char *k, sl_error *err);

static int obj_statement(sl_objtext *t, sl_obj_data *d, sl_error *err)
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
    if (!strcmp(k, "o") || !strcmp(k, "g")) /* names: nothing to draw */
        return SL_OK;
    if (in_list(k, element_kw, sizeof element_kw / sizeof element_kw[0]))
        sl_objtext_skip(t, K_ELEMENT, k);
    else if (in_list(k, freeform_kw, sizeof freeform_kw / sizeof freeform_kw[0]))
        sl_objtext_skip(t, K_FREEFORM, k);
    else if (in_list(k, display_kw, sizeof display_kw / sizeof display_kw[0]))
        sl_objtext_skip(t, K_DISPLAY, k);
    else if (!strcmp(k, "call") || !strcmp(k, "csh"))
        sl_objtext_skip(t, K_CALL, k);
    else
        return unknown_keyword(t, k, err);
    return SL_OK;
}

static int unknown_keyword(sl_objtext *t, const char *k, sl_error *err)
{
    if (!sl_objtext_quotable(t, k)) /* not an OBJ file, perhaps not one to quote */
        return sl_objtext_fail(t, err, "unknown keyword at the first statement: not an OBJ file");
    return sl_objtext_fail(t, err, "unknown keyword '%.40s'", k);
}

static int parse_file(sl_obj_data *d, const char *path, sl_error *err)
{
    sl_objtext *t = sl_objtext_open(path);
    int r;
    if (!t)
        return sl_objtext_open_fail(path, err);
    d->mats = malloc(sizeof *d->mats);
    if (!d->mats) {
        sl_objtext_close(t);
        return sl_error_set(err, path, 0, "out of memory");
    }
    d->mats[0] = sl_material_default();
    d->nmats = 1;
    d->group = DEFAULT_GROUP;
    while ((r = sl_objtext_next(t, err)) == 1) {
        if (t->ntok == 0)
            continue;
        if (obj_statement(t, d, err))
            break;
        t->statements++;
    }
    if (r == 0)
        sl_objtext_warn_skips(t, skip_what, K_NKINDS, d->warn);
    sl_objtext_close(t);
    if (r != 0)
        return SL_FAIL;
    if (d->nf == 0)
        return sl_error_set(err, path, 0, "no faces: nothing to draw");
    return SL_OK;
}

/* Texture coordinates are kept when a material has a map: without one a
 * mesh is welded as it was before they were read (a vertex a position and
 * normal, not split along the texture's seams), so that it costs no more
 * to draw. */
static void drop_unused_vt(sl_obj_data *d)
{
    int i;
    for (i = 0; i < d->nmats; i++)
        if (d->mats[i].map_kd.tex || d->mats[i].map_ka.tex || d->mats[i].map_ks.tex)
            return;
    for (i = 0; i < d->nc; i++)
        d->c[i].t = -1;
    d->corners_vt = 0;
}

static int build_mesh(sl_obj_data *d, sl_mesh *out, const char *path, float crease, sl_error *err)
{
    sl_obj_verts o = {NULL, NULL, NULL, NULL, 0};
    float *uv = NULL;
    sl_vec3 *cn = malloc((size_t)d->nc * sizeof *cn);
    uint32_t *cv = malloc((size_t)d->nc * sizeof *cv);
    uint32_t *tri = malloc((size_t)d->ntris * 3 * sizeof *tri);
    uint16_t *tm = d->used_mtl ? malloc((size_t)d->ntris * sizeof *tm) : NULL;
    int r = SL_FAIL, fanned = 0, line = 0;
    o.pos = malloc((size_t)d->nc * sizeof *o.pos);
    o.nrm = malloc((size_t)d->nc * sizeof *o.nrm);
    o.vp = malloc((size_t)d->nc * sizeof *o.vp);
    o.vt = malloc((size_t)d->nc * sizeof *o.vt);
    drop_unused_vt(d);
    if (!cn || !cv || !tri || (d->used_mtl && !tm) || !o.pos || !o.nrm || !o.vp || !o.vt ||
        sl_obj_corner_normals(d, cn, crease) || sl_obj_weld(d, cn, &o, cv))
        sl_error_set(err, path, 0, "out of memory (%d corners)", d->nc);
    else if (o.n > SL_MAX_MESH_VERTICES)
        sl_error_set(err, path, 0, "more than %d distinct vertices", SL_MAX_MESH_VERTICES);
    else
        r = SL_OK;
    if (r == SL_OK && (fanned = sl_obj_triangles(d, cv, tri, tm, &line)) < 0)
        r = sl_error_set(err, path, 0, "out of memory (%d corners)", d->nc);
    if (r == SL_OK && d->corners_vt > 0) { /* corners without a vt: (0, 0) */
        int i;
        if (!(uv = malloc(2 * (size_t)o.n * sizeof *uv)))
            r = sl_error_set(err, path, 0, "out of memory (%d vertices)", o.n);
        for (i = 0; uv && i < o.n; i++) {
            uv[2 * i] = o.vt[i] >= 0 ? d->vt[2 * o.vt[i]] : 0.0f;
            uv[2 * i + 1] = o.vt[i] >= 0 ? d->vt[2 * o.vt[i] + 1] : 0.0f;
        }
    }
    if (fanned > 0)
        sl_warnings_add(d->warn, path, line, "polygon that ear clipping cannot cut (it crosses "
                        "itself or has no area) fanned from its first corner instead; may "
                        "not draw as meant (%d face%s, the first here)", fanned,
                        fanned == 1 ? "" : "s");
    if (r == SL_OK) {
        out->pos = o.pos;
        out->nrm = o.nrm;
        out->nverts = o.n;
        out->tri = tri;
        out->ntris = d->ntris;
        out->tri_material = tm;
        out->owned = 1;
        out->uv = uv;
        out->textures = d->texs.tex;
        out->ntextures = d->texs.n;
        uv = NULL;
        sl_tex_list_keep(&d->texs);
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
    free(o.vt);
    free(uv);
    free(cn);
    free(cv);
    free(tri);
    free(tm);
    return r;
}

static void obj_data_free(sl_obj_data *d)
{
    free(d->v);
    free(d->vn);
    free(d->vt);
    sl_tex_list_free(&d->texs);
    free(d->c);
    free(d->f);
    free(d->mats);
    free(d->names);
    free(d->libs);
}

int sl_mesh_load_obj(sl_mesh *out, const char *path, float crease_degrees, sl_error *err)
{
    return sl_mesh_load_obj_warn(out, path, crease_degrees, NULL, err);
}

int sl_mesh_load_obj_warn(sl_mesh *out, const char *path, float crease_degrees,
                          sl_warnings *warn, sl_error *err)
{
    sl_obj_data d;
    int r;
    if (!out || !path)
        return sl_error_set(err, path ? path : "", 0, "no mesh or no path");
    memset(out, 0, sizeof *out);
    if (!(crease_degrees >= 0.0f && crease_degrees <= 180.0f))
        return sl_error_set(err, path, 0, "crease angle must be between 0 and 180 degrees (got %g)",
                            (double)crease_degrees);
    memset(&d, 0, sizeof d);
    d.warn = warn;
    r = parse_file(&d, path, err);
    if (r == SL_OK)
        r = build_mesh(&d, out, path, crease_degrees, err);
    obj_data_free(&d);
    return r;
}
