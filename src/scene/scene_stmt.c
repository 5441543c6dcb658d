/* scene_stmt.c — the scene file's statements: their arguments and options.
 *
 * One handler per keyword of docs/scene-format.md.  A handler reads its
 * arguments with the readers of scene_parse.c, checks them together and
 * stores them in the parser's scene; options (`name value...`) come in any
 * order, each at most once.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_parse.h"
#include "io/grow.h"
#include "io/mtl_map.h"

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

static int in_range(sl_parser *p, const option *o)
{
    float v = *(const float *)o->target;
    if (o->lo == -FLT_MAX || (v <= o->hi && (o->lo_open ? v > o->lo : v >= o->lo)))
        return SL_OK;
    if (o->hi == FLT_MAX)
        return sl_parser_fail(p, "'%s' must be %s %g", o->name, o->lo_open ? ">" : ">=",
                              (double)o->lo);
    return sl_parser_fail(p, "'%s' must be %g..%g", o->name, (double)o->lo, (double)o->hi);
}

static int option_value(sl_parser *p, const option *o)
{
    switch (o->type) {
    case O_NUM:
        return sl_parser_num(p, o->name, o->target) != SL_OK ? SL_FAIL : in_range(p, o);
    case O_VEC3:
        return sl_parser_vec3(p, o->name, o->target);
    case O_NUMS3:
        return sl_parser_nums(p, o->name, o->target, 3);
    case O_COLOR:
        return sl_parser_color(p, o->name, o->target);
    case O_COEF:
        return sl_parser_one_or_three(p, o->name, 0, o->target);
    case O_TESS:
        return sl_parser_tess(p, o->target);
    default:
        return sl_parser_material(p, o->name, o->target);
    }
}

/* Parses the option named t: 1 done, 0 t is none of opts[], SL_FAIL. */
static int option_parse(sl_parser *p, const option *opts, int n, const char *t, unsigned *seen)
{
    int i;
    for (i = 0; i < n; i++) {
        if (strcmp(opts[i].name, t) != 0)
            continue;
        if (*seen & (1u << i))
            return sl_parser_fail(p, "'%s' given twice", t);
        *seen |= 1u << i;
        return option_value(p, &opts[i]) != SL_OK ? SL_FAIL : 1;
    }
    return 0;
}

/* A statement made of options only. */
static int options(sl_parser *p, const char *what, const option *opts, int n, unsigned *seen)
{
    const char *t;
    while ((t = sl_parser_take(p)) != NULL) {
        int rc = option_parse(p, opts, n, t, seen);
        if (rc == SL_FAIL)
            return SL_FAIL;
        if (rc == 0)
            return sl_parser_fail(p, "unknown option '%s' for '%s'", t, what);
    }
    return SL_OK;
}

/* ---- statements ------------------------------------------------------ */

static int st_size(sl_parser *p)
{
    if (p->ntok - p->pos < 2)
        return sl_parser_fail(p, "'size' needs 2 numbers (W H), got %d", p->ntok - p->pos);
    if (sl_parser_whole(p, "size", 1, SL_MAX_IMAGE_SIDE, &p->s->width) != SL_OK)
        return SL_FAIL;
    return sl_parser_whole(p, "size", 1, SL_MAX_IMAGE_SIDE, &p->s->height);
}

static int st_background(sl_parser *p)
{
    sl_vec3 c;
    if (sl_parser_color(p, "background", &c) != SL_OK)
        return SL_FAIL;
    if (c.x > 1.0f || c.y > 1.0f || c.z > 1.0f)
        return sl_parser_fail(p, "'background' values must be 0..1");
    p->s->background = c;
    return SL_OK;
}

static int st_ambient(sl_parser *p)
{
    return sl_parser_color(p, "ambient", &p->s->global_ambient);
}

/* The narrowest view: clip coordinates are eye coordinates times
 * 1/tan(fovy/2), which must leave the guard-band cuts their precision. */
#define MIN_FOVY 1e-5

/* The depth buffer holds 1 - near/z to 24 bits: past near x 2^24 it is 1. */
#define MAX_FAR_NEAR 1e7

/* |a - b| in double, where float's square under- or overflows. */
static double length_d(sl_vec3 a, sl_vec3 b)
{
    double x = (double)a.x - b.x, y = (double)a.y - b.y, z = (double)a.z - b.z;
    return sqrt(x * x + y * y + z * z);
}

static int st_camera(sl_parser *p)
{
    sl_camera c = p->s->camera;
    const option opts[] = {
        { "eye", O_VEC3, &c.eye, ANY_NUMBER },  { "at", O_VEC3, &c.at, ANY_NUMBER },
        { "up", O_VEC3, &c.up, ANY_NUMBER },    { "fovy", O_NUM, &c.fovy_degrees, ANY_NUMBER },
        { "near", O_NUM, &c.znear, ANY_NUMBER }, { "far", O_NUM, &c.zfar, ANY_NUMBER },
    };
    sl_vec3 dir, up, side;
    unsigned seen = 0;
    if (options(p, "camera", opts, 6, &seen) != SL_OK)
        return SL_FAIL;
    dir = sl_v3_normalize(sl_v3_sub(c.at, c.eye));
    up = sl_v3_normalize(c.up);
    side = sl_v3_cross(dir, up);
    if (!(c.fovy_degrees > 0.0f && c.fovy_degrees < 180.0f))
        return sl_parser_fail(p, "camera 'fovy' must be between 0 and 180 degrees, got %g",
                              (double)c.fovy_degrees);
    if (!(c.fovy_degrees >= MIN_FOVY)) /* 1/tan(fovy/2) about 1.1e7 */
        return sl_parser_fail(p, "camera 'fovy' is %g degrees, at least %g: a narrower view "
                                 "scales clip coordinates past 2^23 and clipping loses them",
                              (double)c.fovy_degrees, MIN_FOVY);
    if (!(c.znear > 0.0f && c.znear < c.zfar))
        return sl_parser_fail(p, "camera needs 0 < near < far, got near %g far %g",
                              (double)c.znear, (double)c.zfar);
    if (c.eye.x == c.at.x && c.eye.y == c.at.y && c.eye.z == c.at.z)
        return sl_parser_fail(p, "camera 'eye' and 'at' must differ");
    if (!(c.zfar / c.znear <= MAX_FAR_NEAR))
        return sl_parser_fail(p, "camera far/near is %g, at most %g: depth past near x 2^24 "
                                 "rounds to the background's", (double)c.zfar / c.znear,
                              MAX_FAR_NEAR);
    if (sl_v3_dot(dir, dir) == 0.0f) /* |at - eye|^2 under- or overflows */
        return sl_parser_fail(p, "camera 'eye' and 'at' are too %s for single precision "
                                 "(|at - eye| must stay between 1e-19 and 1e19)",
                              length_d(c.at, c.eye) < 1.0
                                  ? "close together" : "far apart");
    if (sl_v3_dot(up, up) == 0.0f && (c.up.x != 0.0f || c.up.y != 0.0f || c.up.z != 0.0f))
        return sl_parser_fail(p, "camera 'up' is too %s for single precision (|up| must stay "
                                 "between 1e-19 and 1e19)",
                              length_d(c.up, sl_v3(0.0f, 0.0f, 0.0f)) < 1.0 ? "short"
                                                                                 : "long");
    if (!(sl_v3_length(side) > 1e-6f))
        return sl_parser_fail(p, "camera 'up' must not be zero or parallel to the view direction");
    p->s->camera = c;
    return SL_OK;
}

/* Checks a light's options together; `seen` has bit i for option i of
 * st_light's table. */
static int check_light(sl_parser *p, sl_light *l, unsigned seen, const float att[3])
{
    enum { COL = 8, ATT = 16, SPOT = 32, EXP = 64, CUT = 128 };
    if (l->kind == SL_LIGHT_DIRECTIONAL && sl_v3_dot(l->position, l->position) == 0.0f)
        return sl_parser_fail(p, "a directional light needs a non-zero direction");
    if ((seen & ATT) && (att[0] < 0.0f || att[1] < 0.0f || att[2] < 0.0f ||
                         att[0] + att[1] + att[2] == 0.0f))
        return sl_parser_fail(p, "'attenuation' needs K0 K1 K2 >= 0, not all zero");
    if ((seen & (EXP | CUT)) && !(seen & SPOT))
        return sl_parser_fail(p, "'exponent' and 'cutoff' need 'spot'");
    if ((seen & SPOT) && !(seen & CUT))
        return sl_parser_fail(p, "'spot' needs 'cutoff DEGREES' (0..90, or 180)");
    if ((seen & SPOT) && sl_v3_dot(l->spot_direction, l->spot_direction) == 0.0f)
        return sl_parser_fail(p, "'spot' direction must not be zero");
    if ((seen & CUT) && !((l->spot_cutoff >= 0.0f && l->spot_cutoff <= 90.0f) ||
                          l->spot_cutoff == 180.0f))
        return sl_parser_fail(p, "spot 'cutoff' must be 0..90 degrees, or 180");
    if (l->kind == SL_LIGHT_DIRECTIONAL && (seen & (ATT | SPOT)))
        return sl_parser_fail(p, "a directional light takes no 'attenuation' or 'spot'");
    if (seen & ATT) {
        l->k0 = att[0];
        l->k1 = att[1];
        l->k2 = att[2];
    }
    return SL_OK;
}

static int st_light(sl_parser *p)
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
    const char *t = sl_parser_take(p);
    unsigned seen = 0;
    if (p->s->nlights >= SL_MAX_LIGHTS)
        return sl_parser_fail(p, "too many lights (at most %d)", SL_MAX_LIGHTS);
    if (t && strcmp(t, "point") == 0)
        l.kind = SL_LIGHT_POINT;
    else if (t && strcmp(t, "directional") == 0)
        l.kind = SL_LIGHT_DIRECTIONAL;
    else
        return sl_parser_fail(p, "'light' must be 'point' or 'directional'%s%s%s",
                              t ? ", got '" : "", t ? t : "", t ? "'" : "");
    if (sl_parser_vec3(p, t, &l.position) != SL_OK ||
        options(p, "light", opts, 8, &seen) != SL_OK || check_light(p, &l, seen, att) != SL_OK)
        return SL_FAIL;
    /* `color` sets all three; ambient, diffuse, specular given too win */
    l.ambient = seen & 1u ? amb : seen & 8u ? col : l.ambient;
    l.diffuse = seen & 2u ? dif : seen & 8u ? col : l.diffuse;
    l.specular = seen & 4u ? spe : seen & 8u ? col : l.specular;
    p->s->lights[p->s->nlights++] = l;
    return SL_OK;
}

static int st_material(sl_parser *p)
{
    sl_material m = sl_material_default();
    sl_vec3 base = sl_v3(1.0f, 1.0f, 1.0f);
    const option opts[] = {
        { "color", O_COLOR, &base, ANY_NUMBER }, { "ka", O_COEF, &m.ka, ANY_NUMBER },
        { "kd", O_COEF, &m.kd, ANY_NUMBER },     { "ks", O_COEF, &m.ks, ANY_NUMBER },
        { "ke", O_COLOR, &m.ke, ANY_NUMBER },    { "n", O_NUM, &m.n, 0.0f, FLT_MAX, 0 },
    };
    const char *name = sl_parser_take(p);
    unsigned seen = 0;
    if (!name)
        return sl_parser_fail(p, "'material' needs a name");
    if (strlen(name) >= sizeof m.name)
        return sl_parser_fail(p, "material name '%s' is too long (at most %d characters)", name,
                              (int)sizeof m.name - 1);
    if (options(p, "material", opts, 6, &seen) != SL_OK)
        return SL_FAIL;
    m.ka = sl_v3_mul(base, m.ka); /* ka = color * ka, kd = color * kd; ks as given */
    m.kd = sl_v3_mul(base, m.kd);
    snprintf(m.name, sizeof m.name, "%s", name);
    return sl_parser_add_material(p, &m);
}

static int st_mtllib(sl_parser *p)
{
    char path[512], buf[300];
    sl_material *mats = NULL;
    sl_tex_list texs;
    int n = 0, i, rc = SL_OK;
    sl_error e;
    if (sl_parser_file(p, "material library", path, sizeof path) != SL_OK)
        return SL_FAIL;
    sl_error_clear(&e);
    memset(&texs, 0, sizeof texs);
    if (sl_mtl_load(&mats, &n, path, &texs, NULL, &e) != SL_OK)
        rc = sl_parser_fail(p, "in material library: %s", sl_error_format(&e, buf, sizeof buf));
    for (i = 0; rc == SL_OK && i < n; i++)
        rc = sl_parser_add_material(p, &mats[i]);
    free(mats);
    if (texs.n) { /* the scene keeps the textures its materials' maps point at */
        sl_texture **t = realloc(p->s->textures, ((size_t)p->s->ntextures + (size_t)texs.n) *
                                                     sizeof *t);
        if (!t) {
            sl_tex_list_free(&texs); /* the materials added point at them: drop them too */
            return sl_parser_fail(p, "out of memory");
        }
        memcpy(t + p->s->ntextures, texs.tex, (size_t)texs.n * sizeof *t);
        p->s->textures = t;
        p->s->ntextures += texs.n;
        free(texs.tex);
        texs.tex = NULL;
        sl_tex_list_keep(&texs);
    }
    return rc;
}

/* translate X Y Z, rotate DEG AX AY AZ, scale S | scale X Y Z. */
static int transform(sl_parser *p, sl_mat4 *model, const char *t)
{
    sl_mat4 m;
    sl_vec3 v;
    float deg;
    if (strcmp(t, "translate") == 0) {
        if (sl_parser_vec3(p, t, &v) != SL_OK)
            return SL_FAIL;
        m = sl_mat4_translate(v.x, v.y, v.z);
    } else if (strcmp(t, "rotate") == 0) {
        if (sl_parser_num(p, t, &deg) != SL_OK || sl_parser_vec3(p, t, &v) != SL_OK)
            return SL_FAIL;
        if (sl_v3_dot(v, v) == 0.0f)
            return sl_parser_fail(p, "'rotate' axis must not be zero");
        m = sl_mat4_rotate(deg, v);
    } else {
        if (sl_parser_one_or_three(p, t, 1, &v) != SL_OK)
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
    if (sl_object_min_tess(k) > 0) /* the procedural shapes */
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
    o->material = kind == SL_OBJ_MESH ? -1 : SL_SCENE_MATERIAL_UNSET;
    o->back_material = -1;
    o->model = sl_mat4_identity();
    o->line = line;
}

static int add_object(sl_parser *p, const sl_object *o)
{
    sl_scene *s = p->s;
    sl_object *a = sl_grow(s->objects, &p->cap_objects, s->nobjects + 1, 16, SL_MAX_OBJECTS,
                           sizeof *a);
    if (!a)
        return sl_parser_fail(p, "out of memory");
    s->objects = a;
    s->objects[s->nobjects++] = *o;
    return SL_OK;
}

static int st_object(sl_parser *p)
{
    const char *kw = p->tok[0], *t;
    sl_object o;
    option opts[8];
    unsigned seen = 0;
    int n, rc;
    float seen_tess_error = 0.0f;
    sl_object_kind kind = SL_OBJ_SPHERE;
    while (strcmp(sl_object_kind_name(kind), kw) != 0) /* kw is one of them */
        kind++;
    if (p->s->nobjects >= SL_MAX_OBJECTS)
        return sl_parser_fail(p, "too many objects (at most %d)", SL_MAX_OBJECTS);
    object_defaults(&o, kind, p->line);
    n = object_options(&o, opts);
    if (kind == SL_OBJ_MESH && sl_parser_file(p, "mesh file", o.path, sizeof o.path) != SL_OK)
        return SL_FAIL;
    while ((t = sl_parser_take(p)) != NULL) {
        if (strcmp(t, "translate") == 0 || strcmp(t, "rotate") == 0 || strcmp(t, "scale") == 0)
            rc = transform(p, &o.model, t) != SL_OK ? SL_FAIL : 1;
        else
            rc = option_parse(p, opts, n, t, &seen);
        if (strcmp(t, "tess") == 0)
            seen_tess_error = p->tess_error;
        if (rc == SL_FAIL)
            return SL_FAIL;
        if (rc == 0)
            return sl_parser_fail(p, "unknown option '%s' for '%s'", t, kw);
    }
    o.tess_error = seen_tess_error;
    if (o.tess != 0 && o.tess < sl_object_min_tess(kind))
        return sl_parser_fail(p, "'tess %d' is too coarse for a %s (at least %d)", o.tess, kw,
                              sl_object_min_tess(kind));
    if (kind == SL_OBJ_TORUS && !(o.minor_radius < o.radius))
        return sl_parser_fail(p, "torus 'tube' (%g) must be smaller than 'radius' (%g)",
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
    { "filter", { "trilinear", "bilinear", "nearest" } },
};

/* `shading METHOD`: any method the renderer knows (sl_shading_parse). */
static int shading_choice(sl_parser *p, int *out)
{
    const char *t = sl_parser_take(p);
    char list[256] = "";
    int i;
    if (t && (*out = sl_shading_parse(t)) >= 0)
        return SL_OK;
    for (i = 0; i < sl_shading_count(); i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, sl_shading_name((sl_shading)i), sizeof list - strlen(list) - 1);
    }
    return sl_parser_fail(p, "'shading' must be one of %s%s%s%s", list, t ? "; got '" : "",
                          t ? t : "", t ? "'" : "");
}

static int st_setting(sl_parser *p)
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
    if (sl_parser_choice(p, p->tok[0], SETTINGS[i].names, &v) != SL_OK)
        return SL_FAIL;
    switch (i) {
    case 0: o->shading = (sl_shading)v; break;
    case 1: o->specular = (sl_specular_form)v; break;
    case 2: o->viewer = (sl_viewer)v; break;
    case 3: o->interp = (sl_interp)v; break;
    case 4: o->lighting = (sl_lighting_model)v; break;
    case 5: o->cull_back = v; break;
    case 6: o->two_sided = v; break;
    case 7: o->separate_specular = v; break;
    default: o->filter = v; break;
    }
    return SL_OK;
}

static int st_tess(sl_parser *p)
{
    int rc = sl_parser_tess(p, &p->s->tess_override);
    p->s->tess_error = p->tess_error;
    return rc;
}

static const struct statement {
    const char *keyword;
    sl_statement_fn *parse;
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
    { "filter", st_setting },
    { "tess", st_tess },
};

sl_statement_fn *sl_statement_find(const char *keyword)
{
    size_t i;
    for (i = 0; i < sizeof STATEMENTS / sizeof STATEMENTS[0]; i++)
        if (strcmp(keyword, STATEMENTS[i].keyword) == 0)
            return STATEMENTS[i].parse;
    return NULL;
}
