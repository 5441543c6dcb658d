/* scene_parse.c — the scene file: lines, tokens, statements.
 *
 * The format is in docs/scene-format.md.  A scene file is read line by
 * line; '#' starts a comment; tokens are separated by spaces or tabs; each
 * statement is a keyword and its arguments, and key/value options may come
 * in any order.  Every problem stops the parse with one error naming the
 * file and the line.  The parse fills a scene of its own and hands it over
 * only when the whole file is good, so a failed parse leaves *s empty (as
 * sl_scene_init makes it) and owning nothing.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scene.h"

#define MAX_LINE 4096                 /* characters, without the line break */
#define MAX_TOKENS (MAX_LINE / 2 + 1)
#define MATERIAL_UNSET (-2)           /* object without `material`: "default" */

typedef struct parser {
    sl_scene *s;
    const char *file;                 /* names the scene in messages */
    char dir[512];                    /* folder of the scene file, with its '/' */
    int line;
    char buf[MAX_LINE + 1];
    char *tok[MAX_TOKENS];
    int ntok, pos;
    int cap_materials, cap_objects;
    sl_error *err;
} parser;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int fail(parser *p, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return sl_error_set(p->err, p->file, p->line, "%s", msg);
}

static const char *peek(const parser *p)
{
    return p->pos < p->ntok ? p->tok[p->pos] : NULL;
}

static const char *take(parser *p)
{
    return p->pos < p->ntok ? p->tok[p->pos++] : NULL;
}

/* 1: a finite decimal number; 0: not a number; -1: a number, not finite. */
static int to_number(const char *t, float *out)
{
    char *end;
    double v;
    if (strpbrk(t, "xX"))
        return 0;
    v = strtod(t, &end);
    if (end == t || *end)
        return 0;
    if (!isfinite(v) || fabs(v) > FLT_MAX)
        return -1;
    *out = (float)v;
    return 1;
}

static int num(parser *p, const char *what, float *out)
{
    const char *t = peek(p);
    int k;
    if (!t)
        return fail(p, "'%s' needs a number", what);
    k = to_number(t, out);
    if (k == 0)
        return fail(p, "expected a number for '%s', got '%s'", what, t);
    if (k < 0)
        return fail(p, "'%s' is not a finite number (in '%s')", t, what);
    p->pos++;
    return SL_OK;
}

static int nums(parser *p, const char *what, float *v, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        if (!peek(p) && n == 1)
            return fail(p, "'%s' needs a number", what);
        if (!peek(p))
            return fail(p, "'%s' needs %d numbers, got %d", what, n, i);
        if (num(p, what, &v[i]) != SL_OK)
            return SL_FAIL;
    }
    return SL_OK;
}

static int vec3(parser *p, const char *what, sl_vec3 *out)
{
    float v[3];
    if (nums(p, what, v, 3) != SL_OK)
        return SL_FAIL;
    *out = sl_v3(v[0], v[1], v[2]);
    return SL_OK;
}

/* A colour or coefficient: three numbers, each >= 0. */
static int color(parser *p, const char *what, sl_vec3 *out)
{
    if (vec3(p, what, out) != SL_OK)
        return SL_FAIL;
    if (out->x < 0.0f || out->y < 0.0f || out->z < 0.0f)
        return fail(p, "'%s' values must be >= 0", what);
    return SL_OK;
}

/* One number (used for all three) or three, each > 0 (positive) or >= 0. */
static int one_or_three(parser *p, const char *what, int positive, sl_vec3 *out)
{
    float v[3];
    int k = 0;
    while (k < 3 && p->pos + k < p->ntok && to_number(p->tok[p->pos + k], &v[0]) != 0)
        k++;
    if (k == 2)
        return fail(p, "'%s' takes 1 or 3 numbers, got 2", what);
    if (nums(p, what, v, k == 3 ? 3 : 1) != SL_OK)
        return SL_FAIL;
    *out = k == 3 ? sl_v3(v[0], v[1], v[2]) : sl_v3(v[0], v[0], v[0]);
    if (positive ? !(out->x > 0.0f && out->y > 0.0f && out->z > 0.0f)
                 : (out->x < 0.0f || out->y < 0.0f || out->z < 0.0f))
        return fail(p, "'%s' values must be %s", what, positive ? "> 0" : ">= 0");
    return SL_OK;
}

static int whole(parser *p, const char *what, long lo, long hi, int *out)
{
    const char *t = peek(p);
    char *end;
    long v;
    if (!t)
        return fail(p, "'%s' needs a whole number", what);
    errno = 0;
    v = strtol(t, &end, 10);
    if (end == t || *end || errno == ERANGE)
        return fail(p, "expected a whole number for '%s', got '%s'", what, t);
    if (v < lo || v > hi)
        return fail(p, "'%s' must be %ld..%ld, got %ld", what, lo, hi, v);
    p->pos++;
    *out = (int)v;
    return SL_OK;
}

/* `N` or `auto` (0). */
static int tess_value(parser *p, int *out)
{
    const char *t = peek(p);
    if (t && strcmp(t, "auto") == 0) {
        p->pos++;
        *out = 0;
        return SL_OK;
    }
    return whole(p, "tess", 1, SL_MAX_TESS, out);
}

/* The index of names[] equal to the next word. */
static int choice(parser *p, const char *what, const char *const names[3], int *out)
{
    const char *t = take(p);
    int i;
    for (i = 0; t && i < 3 && names[i]; i++) {
        if (strcmp(t, names[i]) == 0) {
            *out = i;
            return SL_OK;
        }
    }
    if (names[2])
        return fail(p, "'%s' must be %s, %s or %s%s%s%s", what, names[0], names[1], names[2],
                    t ? ", got '" : "", t ? t : "", t ? "'" : "");
    return fail(p, "'%s' must be %s or %s%s%s%s", what, names[0], names[1],
                t ? ", got '" : "", t ? t : "", t ? "'" : "");
}

static int find_material(const sl_scene *s, const char *name)
{
    int i;
    for (i = 0; i < s->nmaterials; i++)
        if (strcmp(s->materials[i].name, name) == 0)
            return i;
    return -1;
}

static int add_material(parser *p, const sl_material *m)
{
    sl_scene *s = p->s;
    if (find_material(s, m->name) >= 0)
        return fail(p, "material '%s' is already defined", m->name);
    if (s->nmaterials >= SL_MAX_MATERIALS)
        return fail(p, "too many materials (at most %d)", SL_MAX_MATERIALS);
    if (s->nmaterials == p->cap_materials) {
        int cap = p->cap_materials ? 2 * p->cap_materials : 16;
        sl_material *a = realloc(s->materials, (size_t)cap * sizeof *a);
        if (!a)
            return fail(p, "out of memory");
        s->materials = a;
        p->cap_materials = cap;
    }
    s->materials[s->nmaterials++] = *m;
    return SL_OK;
}

static int add_object(parser *p, const sl_object *o)
{
    sl_scene *s = p->s;
    if (s->nobjects == p->cap_objects) {
        int cap = p->cap_objects ? 2 * p->cap_objects : 16;
        sl_object *a;
        if (cap > SL_MAX_OBJECTS)
            cap = SL_MAX_OBJECTS;
        a = realloc(s->objects, (size_t)cap * sizeof *a);
        if (!a)
            return fail(p, "out of memory");
        s->objects = a;
        p->cap_objects = cap;
    }
    s->objects[s->nobjects++] = *o;
    return SL_OK;
}

/* A file named in the scene, resolved against the scene's folder; it must
 * be readable.  `what` says what it is in the message. */
static int scene_file(parser *p, const char *what, char *out, size_t size)
{
    const char *name = take(p);
    FILE *f;
    int n;
    if (!name)
        return fail(p, "'%s' needs a file name", what);
    n = snprintf(out, size, "%s%s", name[0] == '/' ? "" : p->dir, name);
    if (n < 0 || (size_t)n >= size)
        return fail(p, "path of '%s' is too long", name);
    f = fopen(out, "rb");
    if (!f)
        return fail(p, "cannot open %s '%s': %s", what, out, strerror(errno));
    fclose(f);
    return SL_OK;
}

/* ---- options: `name value...` words in any order, each at most once ---- */

enum { O_NUM, O_VEC3, O_NUMS3, O_COLOR, O_COEF, O_TESS, O_MATERIAL };

typedef struct option {
    const char *name;
    int type;
    void *target;        /* float, sl_vec3, float[3], int: as the type says */
    float lo, hi;        /* O_NUM: accepted range (lo excluded when lo_open) */
    int lo_open;
} option;

#define ANY_NUMBER (-FLT_MAX), FLT_MAX, 0

static int material_ref(parser *p, const char *what, int *out)
{
    const char *name = take(p);
    if (!name)
        return fail(p, "'%s' needs a material name", what);
    *out = find_material(p->s, name);
    if (*out < 0)
        return fail(p, "unknown material '%s' (define materials before using them)", name);
    return SL_OK;
}

static int in_range(parser *p, const option *o)
{
    float v = *(const float *)o->target;
    if (o->lo == -FLT_MAX || (v <= o->hi && (o->lo_open ? v > o->lo : v >= o->lo)))
        return SL_OK;
    if (o->hi == FLT_MAX)
        return fail(p, "'%s' must be %s %g", o->name, o->lo_open ? ">" : ">=", (double)o->lo);
    return fail(p, "'%s' must be %g..%g", o->name, (double)o->lo, (double)o->hi);
}

static int option_value(parser *p, const option *o)
{
    switch (o->type) {
    case O_NUM:
        return num(p, o->name, o->target) != SL_OK ? SL_FAIL : in_range(p, o);
    case O_VEC3:
        return vec3(p, o->name, o->target);
    case O_NUMS3:
        return nums(p, o->name, o->target, 3);
    case O_COLOR:
        return color(p, o->name, o->target);
    case O_COEF:
        return one_or_three(p, o->name, 0, o->target);
    case O_TESS:
        return tess_value(p, o->target);
    default:
        return material_ref(p, o->name, o->target);
    }
}

/* Parses the option named t: 1 done, 0 t is none of opts[], SL_FAIL. */
static int option_parse(parser *p, const option *opts, int n, const char *t, unsigned *seen)
{
    int i;
    for (i = 0; i < n; i++) {
        if (strcmp(opts[i].name, t) != 0)
            continue;
        if (*seen & (1u << i))
            return fail(p, "'%s' given twice", t);
        *seen |= 1u << i;
        return option_value(p, &opts[i]) != SL_OK ? SL_FAIL : 1;
    }
    return 0;
}

/* A statement made of options only. */
static int options(parser *p, const char *what, const option *opts, int n, unsigned *seen)
{
    const char *t;
    while ((t = take(p)) != NULL) {
        int rc = option_parse(p, opts, n, t, seen);
        if (rc == SL_FAIL)
            return SL_FAIL;
        if (rc == 0)
            return fail(p, "unknown option '%s' for '%s'", t, what);
    }
    return SL_OK;
}

/* ---- statements ------------------------------------------------------ */

static int st_size(parser *p)
{
    if (p->ntok - p->pos < 2)
        return fail(p, "'size' needs 2 numbers (W H), got %d", p->ntok - p->pos);
    if (whole(p, "size", 1, SL_MAX_IMAGE_SIDE, &p->s->width) != SL_OK)
        return SL_FAIL;
    return whole(p, "size", 1, SL_MAX_IMAGE_SIDE, &p->s->height);
}

static int st_background(parser *p)
{
    sl_vec3 c;
    if (color(p, "background", &c) != SL_OK)
        return SL_FAIL;
    if (c.x > 1.0f || c.y > 1.0f || c.z > 1.0f)
        return fail(p, "'background' values must be 0..1");
    p->s->background = c;
    return SL_OK;
}

static int st_ambient(parser *p)
{
    return color(p, "ambient", &p->s->global_ambient);
}

static int st_camera(parser *p)
{
    sl_camera c = p->s->camera;
    const option opts[] = {
        { "eye", O_VEC3, &c.eye, ANY_NUMBER },  { "at", O_VEC3, &c.at, ANY_NUMBER },
        { "up", O_VEC3, &c.up, ANY_NUMBER },    { "fovy", O_NUM, &c.fovy_degrees, ANY_NUMBER },
        { "near", O_NUM, &c.znear, ANY_NUMBER }, { "far", O_NUM, &c.zfar, ANY_NUMBER },
    };
    sl_vec3 dir, side;
    unsigned seen = 0;
    if (options(p, "camera", opts, 6, &seen) != SL_OK)
        return SL_FAIL;
    dir = sl_v3_normalize(sl_v3_sub(c.at, c.eye));
    side = sl_v3_cross(dir, sl_v3_normalize(c.up));
    if (!(c.fovy_degrees > 0.0f && c.fovy_degrees < 180.0f))
        return fail(p, "camera 'fovy' must be between 0 and 180 degrees, got %g",
                    (double)c.fovy_degrees);
    if (!(c.znear > 0.0f && c.znear < c.zfar))
        return fail(p, "camera needs 0 < near < far, got near %g far %g", (double)c.znear,
                    (double)c.zfar);
    if (sl_v3_dot(dir, dir) == 0.0f)
        return fail(p, "camera 'eye' and 'at' must differ");
    if (!(sl_v3_length(side) > 1e-6f))
        return fail(p, "camera 'up' must not be zero or parallel to the view direction");
    p->s->camera = c;
    return SL_OK;
}

/* Checks a light's options together; `seen` has bit i for option i of
 * st_light's table. */
static int check_light(parser *p, sl_light *l, unsigned seen, const float att[3])
{
    enum { COL = 8, ATT = 16, SPOT = 32, EXP = 64, CUT = 128 };
    if (l->kind == SL_LIGHT_DIRECTIONAL && sl_v3_dot(l->position, l->position) == 0.0f)
        return fail(p, "a directional light needs a non-zero direction");
    if ((seen & ATT) && (att[0] < 0.0f || att[1] < 0.0f || att[2] < 0.0f ||
                         att[0] + att[1] + att[2] == 0.0f))
        return fail(p, "'attenuation' needs K0 K1 K2 >= 0, not all zero");
    if ((seen & (EXP | CUT)) && !(seen & SPOT))
        return fail(p, "'exponent' and 'cutoff' need 'spot'");
    if ((seen & SPOT) && !(seen & CUT))
        return fail(p, "'spot' needs 'cutoff DEGREES' (0..90, or 180)");
    if ((seen & SPOT) && sl_v3_dot(l->spot_direction, l->spot_direction) == 0.0f)
        return fail(p, "'spot' direction must not be zero");
    if ((seen & CUT) && !((l->spot_cutoff >= 0.0f && l->spot_cutoff <= 90.0f) ||
                          l->spot_cutoff == 180.0f))
        return fail(p, "spot 'cutoff' must be 0..90 degrees, or 180");
    if (l->kind == SL_LIGHT_DIRECTIONAL && (seen & (ATT | SPOT)))
        return fail(p, "a directional light takes no 'attenuation' or 'spot'");
    if (seen & ATT) {
        l->k0 = att[0];
        l->k1 = att[1];
        l->k2 = att[2];
    }
    return SL_OK;
}

static int st_light(parser *p)
{
    sl_light l = sl_light_default();
    sl_vec3 amb = l.ambient, dif = l.diffuse, spe = l.specular, col = l.diffuse;
    float att[3] = { 1.0f, 0.0f, 0.0f };
    const option opts[] = {
        { "ambient", O_COLOR, &amb, ANY_NUMBER },    { "diffuse", O_COLOR, &dif, ANY_NUMBER },
        { "specular", O_COLOR, &spe, ANY_NUMBER },   { "color", O_COLOR, &col, ANY_NUMBER },
        { "attenuation", O_NUMS3, att, ANY_NUMBER },
        { "spot", O_VEC3, &l.spot_direction, ANY_NUMBER },
        { "exponent", O_NUM, &l.spot_exponent, 0.0f, 128.0f, 0 },
        { "cutoff", O_NUM, &l.spot_cutoff, ANY_NUMBER },
    };
    const char *t = take(p);
    unsigned seen = 0;
    if (p->s->nlights >= SL_MAX_LIGHTS)
        return fail(p, "too many lights (at most %d)", SL_MAX_LIGHTS);
    if (t && strcmp(t, "point") == 0)
        l.kind = SL_LIGHT_POINT;
    else if (t && strcmp(t, "directional") == 0)
        l.kind = SL_LIGHT_DIRECTIONAL;
    else
        return fail(p, "'light' must be 'point' or 'directional'%s%s%s", t ? ", got '" : "",
                    t ? t : "", t ? "'" : "");
    if (vec3(p, t, &l.position) != SL_OK || options(p, "light", opts, 8, &seen) != SL_OK ||
        check_light(p, &l, seen, att) != SL_OK)
        return SL_FAIL;
    /* `color` sets all three; ambient, diffuse, specular given too win */
    l.ambient = seen & 1u ? amb : seen & 8u ? col : l.ambient;
    l.diffuse = seen & 2u ? dif : seen & 8u ? col : l.diffuse;
    l.specular = seen & 4u ? spe : seen & 8u ? col : l.specular;
    p->s->lights[p->s->nlights++] = l;
    return SL_OK;
}

static int st_material(parser *p)
{
    sl_material m = sl_material_default();
    sl_vec3 base = sl_v3(1.0f, 1.0f, 1.0f);
    const option opts[] = {
        { "color", O_COLOR, &base, ANY_NUMBER }, { "ka", O_COEF, &m.ka, ANY_NUMBER },
        { "kd", O_COEF, &m.kd, ANY_NUMBER },     { "ks", O_COEF, &m.ks, ANY_NUMBER },
        { "ke", O_COLOR, &m.ke, ANY_NUMBER },    { "n", O_NUM, &m.n, 0.0f, FLT_MAX, 0 },
    };
    const char *name = take(p);
    unsigned seen = 0;
    if (!name)
        return fail(p, "'material' needs a name");
    if (strlen(name) >= sizeof m.name)
        return fail(p, "material name '%s' is too long (at most %d characters)", name,
                    (int)sizeof m.name - 1);
    if (options(p, "material", opts, 6, &seen) != SL_OK)
        return SL_FAIL;
    m.ka = sl_v3_mul(base, m.ka); /* ka = color * ka, kd = color * kd; ks as given */
    m.kd = sl_v3_mul(base, m.kd);
    snprintf(m.name, sizeof m.name, "%s", name);
    return add_material(p, &m);
}

static int st_mtllib(parser *p)
{
    char path[512], buf[300];
    sl_material *mats = NULL;
    int n = 0, i, rc = SL_OK;
    sl_error e;
    if (scene_file(p, "material library", path, sizeof path) != SL_OK)
        return SL_FAIL;
    sl_error_clear(&e);
    if (sl_material_load_mtl(&mats, &n, path, &e) != SL_OK)
        rc = fail(p, "in material library: %s", sl_error_format(&e, buf, sizeof buf));
    for (i = 0; rc == SL_OK && i < n; i++)
        rc = add_material(p, &mats[i]);
    free(mats);
    return rc;
}

/* translate X Y Z, rotate DEG AX AY AZ, scale S | scale X Y Z. */
static int transform(parser *p, sl_mat4 *model, const char *t)
{
    sl_mat4 m;
    sl_vec3 v;
    float deg;
    if (strcmp(t, "translate") == 0) {
        if (vec3(p, t, &v) != SL_OK)
            return SL_FAIL;
        m = sl_mat4_translate(v.x, v.y, v.z);
    } else if (strcmp(t, "rotate") == 0) {
        if (num(p, t, &deg) != SL_OK || vec3(p, t, &v) != SL_OK)
            return SL_FAIL;
        if (sl_v3_dot(v, v) == 0.0f)
            return fail(p, "'rotate' axis must not be zero");
        m = sl_mat4_rotate(deg, v);
    } else {
        if (one_or_three(p, t, 1, &v) != SL_OK)
            return SL_FAIL;
        m = sl_mat4_scale(v.x, v.y, v.z);
    }
    *model = sl_mat4_mul(&m, model); /* the first written acts first */
    return SL_OK;
}

/* The options an object of this kind takes, besides transforms. */
static int object_options(sl_object *o, option *opts)
{
    sl_object_kind k = o->kind;
    int n = 0;
    if (k == SL_OBJ_SPHERE || k == SL_OBJ_TORUS)
        opts[n++] = (option){ "radius", O_NUM, &o->radius, 0.0f, FLT_MAX, 1 };
    if (k == SL_OBJ_TORUS)
        opts[n++] = (option){ "tube", O_NUM, &o->minor_radius, 0.0f, FLT_MAX, 1 };
    if (k == SL_OBJ_PLANE || k == SL_OBJ_CUBE)
        opts[n++] = (option){ "size", O_NUM, &o->size, 0.0f, FLT_MAX, 1 };
    if (k == SL_OBJ_SPHERE || k == SL_OBJ_TORUS || k == SL_OBJ_PLANE)
        opts[n++] = (option){ "tess", O_TESS, &o->tess, ANY_NUMBER };
    if (k == SL_OBJ_MESH)
        opts[n++] = (option){ "crease", O_NUM, &o->crease_degrees, 0.0f, 180.0f, 0 };
    opts[n++] = (option){ "material", O_MATERIAL, &o->material, ANY_NUMBER };
    opts[n++] = (option){ "back", O_MATERIAL, &o->back_material, ANY_NUMBER };
    return n;
}

static void object_defaults(sl_object *o, sl_object_kind kind, int line)
{
    memset(o, 0, sizeof *o);
    o->kind = kind;
    o->radius = 1.0f;
    o->minor_radius = 0.25f;
    o->size = 2.0f;
    o->crease_degrees = 60.0f;
    o->material = kind == SL_OBJ_MESH ? -1 : MATERIAL_UNSET;
    o->back_material = -1;
    o->model = sl_mat4_identity();
    o->line = line;
}

static int st_object(parser *p)
{
    static const char *const kinds[] = { "sphere", "torus", "plane", "cube", "mesh" };
    static const int min_tess[] = { 2, 3, 1 }; /* sphere, torus, plane */
    const char *kw = p->tok[0], *t;
    sl_object o;
    option opts[8];
    unsigned seen = 0;
    int n, rc;
    sl_object_kind kind = SL_OBJ_SPHERE;
    while (strcmp(kinds[kind], kw) != 0)
        kind++;
    if (p->s->nobjects >= SL_MAX_OBJECTS)
        return fail(p, "too many objects (at most %d)", SL_MAX_OBJECTS);
    object_defaults(&o, kind, p->line);
    n = object_options(&o, opts);
    if (kind == SL_OBJ_MESH && scene_file(p, "mesh file", o.path, sizeof o.path) != SL_OK)
        return SL_FAIL;
    while ((t = take(p)) != NULL) {
        if (strcmp(t, "translate") == 0 || strcmp(t, "rotate") == 0 || strcmp(t, "scale") == 0)
            rc = transform(p, &o.model, t) != SL_OK ? SL_FAIL : 1;
        else
            rc = option_parse(p, opts, n, t, &seen);
        if (rc == SL_FAIL)
            return SL_FAIL;
        if (rc == 0)
            return fail(p, "unknown option '%s' for '%s'", t, kw);
    }
    if (kind <= SL_OBJ_PLANE && o.tess != 0 && o.tess < min_tess[kind])
        return fail(p, "'tess %d' is too coarse for a %s (at least %d)", o.tess, kw,
                    min_tess[kind]);
    if (kind == SL_OBJ_TORUS && !(o.minor_radius < o.radius))
        return fail(p, "torus 'tube' (%g) must be smaller than 'radius' (%g)",
                    (double)o.minor_radius, (double)o.radius);
    return add_object(p, &o);
}

/* Render settings: keyword and its words, in the order of the enum values. */
static const struct setting {
    const char *keyword;
    const char *const names[3];
} SETTINGS[] = {
    { "shading", { "flat", "gouraud", "phong" } },
    { "specular", { "reflect", "halfway", NULL } },
    { "viewer", { "local", "infinite", NULL } },
    { "interp", { "perspective", "affine", NULL } },
    { "lighting", { "textbook", "gl", NULL } },
    { "cull", { "none", "back", NULL } },
    { "two_sided", { "off", "on", NULL } },
    { "separate_specular", { "off", "on", NULL } },
};

/* `shading METHOD`: any method the renderer knows (sl_shading_parse). */
static int shading_choice(parser *p, int *out)
{
    const char *t = take(p);
    char list[256] = "";
    int i;
    if (t && (*out = sl_shading_parse(t)) >= 0)
        return SL_OK;
    for (i = 0; i < sl_shading_count(); i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, sl_shading_name((sl_shading)i), sizeof list - strlen(list) - 1);
    }
    return fail(p, "'shading' must be one of %s%s%s%s", list, t ? "; got '" : "", t ? t : "",
                t ? "'" : "");
}

static int st_setting(parser *p)
{
    sl_render_opts *o = &p->s->opts;
    int i = 0, v = 0;
    while (strcmp(SETTINGS[i].keyword, p->tok[0]) != 0)
        i++;
    if (i == 0) {
        if (shading_choice(p, &v) != SL_OK)
            return SL_FAIL;
        o->shading = (sl_shading)v;
        return SL_OK;
    }
    if (choice(p, p->tok[0], SETTINGS[i].names, &v) != SL_OK)
        return SL_FAIL;
    switch (i) {
    case 0: o->shading = (sl_shading)v; break;
    case 1: o->specular = (sl_specular_form)v; break;
    case 2: o->viewer = (sl_viewer)v; break;
    case 3: o->interp = (sl_interp)v; break;
    case 4: o->lighting = (sl_lighting_model)v; break;
    case 5: o->cull_back = v; break;
    case 6: o->two_sided = v; break;
    default: o->separate_specular = v; break;
    }
    return SL_OK;
}

static int st_tess(parser *p) { return tess_value(p, &p->s->tess_override); }

static const struct statement {
    const char *keyword;
    int (*parse)(parser *p);
} STATEMENTS[] = {
    { "size", st_size },           { "background", st_background },
    { "camera", st_camera },       { "ambient", st_ambient },
    { "light", st_light },         { "material", st_material },
    { "mtllib", st_mtllib },       { "sphere", st_object },
    { "torus", st_object },        { "plane", st_object },
    { "cube", st_object },         { "mesh", st_object },
    { "shading", st_setting },     { "specular", st_setting },
    { "viewer", st_setting },      { "interp", st_setting },
    { "lighting", st_setting },    { "cull", st_setting },
    { "two_sided", st_setting },   { "separate_specular", st_setting },
    { "tess", st_tess },
};

/* Splits p->buf into tokens, up to a '#'. */
static void tokenize(parser *p)
{
    char *c = p->buf;
    p->ntok = 0;
    p->pos = 0;
    for (;;) {
        while (*c == ' ' || *c == '\t' || *c == '\r' || *c == '\v' || *c == '\f')
            c++;
        if (!*c || *c == '#')
            return;
        p->tok[p->ntok++] = c;
        while (*c && *c != ' ' && *c != '\t' && *c != '\r' && *c != '\v' && *c != '\f' &&
               *c != '#')
            c++;
        if (*c == '#') {
            *c = 0;
            return;
        }
        if (*c)
            *c++ = 0;
    }
}

static int statement(parser *p)
{
    size_t i;
    tokenize(p);
    if (p->ntok == 0)
        return SL_OK;
    for (i = 0; i < sizeof STATEMENTS / sizeof STATEMENTS[0]; i++) {
        if (strcmp(p->tok[0], STATEMENTS[i].keyword) == 0) {
            p->pos = 1;
            if (STATEMENTS[i].parse(p) != SL_OK)
                return SL_FAIL;
            if (p->pos < p->ntok)
                return fail(p, "too many arguments for '%s': unexpected '%s'", p->tok[0],
                            p->tok[p->pos]);
            return SL_OK;
        }
    }
    return fail(p, "unknown keyword '%s'", p->tok[0]);
}

static int parse_lines(parser *p, const char *text)
{
    const char *c = text;
    while (*c) {
        const char *nl = strchr(c, '\n');
        size_t n = nl ? (size_t)(nl - c) : strlen(c);
        const char *next = nl ? nl + 1 : c + n; /* before the CR is dropped */
        p->line++;
        if (n > 0 && c[n - 1] == '\r')
            n--;
        if (n > MAX_LINE)
            return fail(p, "line is too long (more than %d characters)", MAX_LINE);
        memcpy(p->buf, c, n);
        p->buf[n] = 0;
        if (statement(p) != SL_OK)
            return SL_FAIL;
        c = next;
    }
    return SL_OK;
}

/* Objects written without `material` get the one named "default": the
 * scene's own if it defines one, else sl_material_default(). */
static int resolve_default_material(parser *p)
{
    int i, def = find_material(p->s, "default");
    for (i = 0; i < p->s->nobjects; i++) {
        sl_object *o = &p->s->objects[i];
        if (o->material != MATERIAL_UNSET)
            continue;
        if (def < 0) {
            sl_material m = sl_material_default();
            snprintf(m.name, sizeof m.name, "default");
            p->line = o->line;
            if (add_material(p, &m) != SL_OK)
                return SL_FAIL;
            def = p->s->nmaterials - 1;
        }
        o->material = def;
    }
    return SL_OK;
}

static int parse_into(parser *p, const char *text, const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t dir = slash ? (size_t)(slash - path) + 1 : 0;
    if (strlen(path) >= sizeof p->s->path)
        return sl_error_set(p->err, path, 0, "scene path is too long");
    memcpy(p->dir, path, dir);
    p->dir[dir] = 0;
    snprintf(p->s->path, sizeof p->s->path, "%s", path);
    if (!text)
        return sl_error_set(p->err, path, 0, "no scene text");
    if (parse_lines(p, text) != SL_OK)
        return SL_FAIL;
    return resolve_default_material(p);
}

int sl_scene_parse(sl_scene *s, const char *text, const char *path, sl_error *err)
{
    parser *p;
    sl_scene scene;
    int rc;
    if (!path)
        path = "";
    if (!s)
        return sl_error_set(err, path, 0, "no scene");
    sl_scene_init(s);
    p = calloc(1, sizeof *p);
    if (!p)
        return sl_error_set(err, path, 0, "out of memory");
    sl_scene_init(&scene);
    p->s = &scene;
    p->file = path;
    p->err = err;
    rc = parse_into(p, text, path);
    free(p);
    if (rc != SL_OK) {
        sl_scene_release(&scene);
        return SL_FAIL;
    }
    *s = scene;
    return SL_OK;
}
