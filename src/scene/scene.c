/* scene.c — scenes: defaults, loading, building meshes, rendering, release.
 *
 * sl_scene_load reads a scene file and hands its text to sl_scene_parse
 * (scene_parse.c).  sl_scene_build makes each object's mesh, resolving
 * tessellation: an explicit N means sphere N stacks x 2N slices, torus
 * 2N rings x N sides, plane N x N; `auto` (0) refines a sphere, a torus or
 * a plane where the render needs it, for its camera, lights, method and
 * lighting equation, until the estimated error is within the target
 * (tess_auto.c).  sl_scene_render draws a built scene without allocating.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scene.h"
#include "scanlit/obj.h"
#include "tess_auto.h"

#define MAX_SCENE_BYTES (64L * 1024 * 1024)

sl_camera sl_camera_canonical(void)
{
    sl_camera c;
    c.eye = sl_v3(0.0f, 0.0f, 3.0f);
    c.at = sl_v3(0.0f, 0.0f, 0.0f);
    c.up = sl_v3(0.0f, 1.0f, 0.0f);
    c.fovy_degrees = (float)(2.0 * atan(0.5) * 180.0 / SL_PI); /* tan(fovy/2) = 0.5 */
    c.znear = 1.0f;
    c.zfar = 10.0f;
    return c;
}

sl_mat4 sl_camera_view(const sl_camera *c)
{
    return sl_mat4_look_at(c->eye, c->at, c->up);
}

sl_mat4 sl_camera_projection(const sl_camera *c, int width, int height)
{
    float aspect = height > 0 && width > 0 ? (float)width / (float)height : 1.0f;
    return sl_mat4_perspective(c->fovy_degrees, aspect, c->znear, c->zfar);
}

void sl_scene_init(sl_scene *s)
{
    memset(s, 0, sizeof *s);
    s->width = 512;
    s->height = 512;
    s->background = sl_v3(0.0f, 0.0f, 0.0f);
    s->camera = sl_camera_canonical();
    s->global_ambient = sl_v3(0.0f, 0.0f, 0.0f);
    s->opts = sl_render_opts_default();
    s->tess_override = -1;
    s->simd = -1;
    s->cones = 1;
}

/* All of stream f in a malloc'd buffer with a terminating NUL; `path`
 * names it in messages. */
static int read_text(FILE *f, const char *path, char **out, size_t *size, sl_error *err)
{
    size_t n = 0, cap = 8192, got;
    char *buf = NULL, *b;
    do {
        if (!buf || cap - n < 2) {
            if (buf && cap >= (size_t)MAX_SCENE_BYTES) {
                free(buf);
                return sl_error_set(err, path, 0, "file too large for a scene");
            }
            cap = buf ? 2 * cap : cap;
            b = realloc(buf, cap);
            if (!b) {
                free(buf);
                return sl_error_set(err, path, 0, "out of memory");
            }
            buf = b;
        }
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
    } while (got > 0);
    if (ferror(f)) {
        int e = errno; /* EISDIR for a folder */
        free(buf);
        return sl_error_set(err, path, 0, "read error: %s", strerror(e));
    }
    buf[n] = 0;
    *out = buf;
    *size = n;
    return SL_OK;
}

int sl_scene_load(sl_scene *s, const char *path, sl_error *err)
{
    FILE *f;
    int rc;
    if (!s || !path)
        return sl_error_set(err, path ? path : "", 0, "no scene or no path");
    sl_scene_init(s);
    f = fopen(path, "rb");
    if (!f)
        return sl_error_set(err, path, 0, "cannot open: %s", strerror(errno));
    rc = sl_scene_load_stream(s, f, path, err);
    fclose(f);
    return rc;
}

int sl_scene_load_stream(sl_scene *s, FILE *f, const char *path, sl_error *err)
{
    char *text = NULL, *nul;
    size_t size = 0;
    int rc;
    if (!s || !f || !path)
        return sl_error_set(err, path ? path : "", 0, "no scene, stream or name");
    sl_scene_init(s);
    if (read_text(f, path, &text, &size, err) != SL_OK)
        return SL_FAIL;
    nul = memchr(text, 0, size);
    if (nul) {
        int line = 1;
        const char *c;
        for (c = text; c < nul; c++)
            line += *c == '\n';
        free(text);
        return sl_error_set(err, path, line, "NUL byte in the scene file");
    }
    rc = sl_scene_parse(s, text, path, err);
    free(text);
    return rc;
}

/* The largest factor by which the model matrix stretches a length. */
static float max_scale(const sl_mat4 *m)
{
    float best = 0.0f;
    int c;
    for (c = 0; c < 3; c++) {
        const float *col = m->m + 4 * c;
        float len = sqrtf(col[0] * col[0] + col[1] * col[1] + col[2] * col[2]);
        if (len > best)
            best = len;
    }
    return best;
}

/* r_px = (height/2) * R / (sqrt(d^2 - R^2) * tan(fovy/2)): the projected
 * radius of a sphere of radius R at distance d, seen head on. */
float sl_object_screen_radius(const sl_scene *s, const sl_object *o, float object_radius)
{
    const sl_camera *c = &s->camera;
    sl_vec3 centre = sl_mat4_mul_point(&o->model, sl_v3(0.0f, 0.0f, 0.0f));
    sl_vec3 to = sl_v3_sub(centre, c->eye);
    sl_vec3 fwd = sl_v3_normalize(sl_v3_sub(c->at, c->eye));
    double R = (double)object_radius * max_scale(&o->model);
    double d2 = sl_v3_dot(to, to);
    double t = tan(c->fovy_degrees * SL_PI / 360.0);
    double r;
    if (!(d2 > R * R) || !(sl_v3_dot(to, fwd) > 0.0f) || !(t > 0.0))
        return 0.0f; /* eye inside, or centre behind the camera */
    r = s->height * 0.5 * R / (sqrt(d2 - R * R) * t);
    return r < 1e30 ? (float)r : 1e30f;
}

/* A procedural shape's divisions at `tess`: sphere stacks a and slices b,
 * torus rings a and sides b, plane a x a quads; returns the triangles they
 * make (12 for a cube; 0 for a mesh and for `auto`, 0, which are counted
 * once built). */
static long long shape_dims(const sl_scene *s, const sl_object *o, int tess, int *a, int *b)
{
    (void)s;
    if (tess == 0 && sl_object_min_tess(o->kind) > 0) {
        *a = *b = 0;
        return 0;
    }
    switch (o->kind) {
    case SL_OBJ_SPHERE:
        *b = 2 * tess;
        *a = tess;
        return 2LL * *b * (*a - 1); /* two pole fans and the bands between */
    case SL_OBJ_TORUS:
        *a = 2 * tess;
        *b = tess;
        return 2LL * *a * *b;
    case SL_OBJ_PLANE:
        *a = *b = tess;
        return 2LL * *a * *a;
    default:
        *a = *b = 0;
        return o->kind == SL_OBJ_CUBE ? 12 : 0; /* a mesh is counted once loaded */
    }
}

int sl_tess_error_parse(const char *text, float *out)
{
    char *end;
    double e;
    if (!text || !*text)
        return 0;
    errno = 0;
    e = strtod(text, &end);
    if (end == text || *end || errno == ERANGE || !(e > 0.0 && e <= 255.0))
        return 0;
    *out = (float)e;
    return *out > 0.0f;
}

static int object_tess(const sl_scene *s, const sl_object *o)
{
    return s->tess_override >= 0 ? s->tess_override : o->tess;
}

/* auto's target error for the object: the override's or the object's own. */
static double object_tess_error(const sl_scene *s, const sl_object *o)
{
    return s->tess_override == 0 ? s->tess_error : o->tess_error;
}

/* A plane whose material has a map gets texture coordinates: u = x/size +
 * 1/2, v = 1/2 - z/size, the texture once across it (-s repeats it), +x
 * to the right and -z up when seen from above (the analytic truth's
 * mapping, truth_shapes.c).  Other shapes carry none. */
static int plane_uv(const sl_scene *s, sl_object *o, sl_error *err)
{
    const sl_material *m = o->material >= 0 ? &s->materials[o->material] : NULL;
    float *uv;
    int i;
    if (o->kind != SL_OBJ_PLANE || !m || !(m->map_kd.tex || m->map_ka.tex || m->map_ks.tex))
        return SL_OK;
    if (!(uv = malloc(2 * (size_t)o->mesh.nverts * sizeof *uv))) {
        sl_mesh_release(&o->mesh);
        return sl_error_set(err, s->path, o->line, "out of memory (plane texture coordinates)");
    }
    for (i = 0; i < o->mesh.nverts; i++) {
        uv[2 * i] = o->mesh.pos[i].x / o->size + 0.5f;
        uv[2 * i + 1] = 0.5f - o->mesh.pos[i].z / o->size;
    }
    o->mesh.uv = uv;
    return SL_OK;
}

static int build_shape(const sl_scene *s, sl_object *o, int tess, sl_warnings *warn,
                       sl_error *err)
{
    int a, b;
    if (tess == 0 && sl_object_min_tess(o->kind) > 0)
        return sl_tess_auto_mesh(s, o, object_tess_error(s, o), &o->mesh, err);
    shape_dims(s, o, tess, &a, &b);
    switch (o->kind) {
    case SL_OBJ_SPHERE:
        return sl_mesh_sphere(&o->mesh, o->radius, a, b, err);
    case SL_OBJ_TORUS:
        return sl_mesh_torus(&o->mesh, o->radius, o->minor_radius, a, b, err);
    case SL_OBJ_PLANE:
        return sl_mesh_plane(&o->mesh, o->size, a, err);
    case SL_OBJ_CUBE:
        return sl_mesh_cube(&o->mesh, o->size, err);
    case SL_OBJ_MESH:
        return sl_mesh_load_obj_warn(&o->mesh, o->path, o->crease_degrees, warn, err);
    }
    return sl_error_set(err, s->path, o->line, "unknown object kind %d", (int)o->kind);
}

/* Each object kind's scene-file keyword and the least tessellation it
 * takes (0: none, for the cube and OBJ meshes), in the enum's order. */
static const struct object_kind {
    const char *name;
    int min_tess;
} object_kinds[] = {
    { "sphere", 2 }, /* 2 stacks x 4 slices */
    { "torus", 3 },  /* 6 rings x 3 sides */
    { "plane", 1 },  /* one quad */
    { "cube", 0 },
    { "mesh", 0 },
};
#define NKINDS ((unsigned)(sizeof object_kinds / sizeof object_kinds[0]))

const char *sl_object_kind_name(sl_object_kind k)
{
    return (unsigned)k < NKINDS ? object_kinds[k].name : NULL;
}

int sl_object_min_tess(sl_object_kind k)
{
    return (unsigned)k < NKINDS ? object_kinds[k].min_tess : 0;
}

static const char *kind_name(sl_object_kind k)
{
    const char *name = sl_object_kind_name(k);
    return name ? name : "object";
}

static int build_object(const sl_scene *s, sl_object *o, sl_warnings *warn, sl_error *err)
{
    int tess = object_tess(s, o), least = sl_object_min_tess(o->kind);
    sl_error e;
    if (least > 0 && tess != 0 && (tess < least || tess > SL_MAX_TESS))
        return sl_error_set(err, s->path, o->line, "%s %d is outside %d..%d for a %s",
                            s->tess_override >= 0 ? "--tess" : "tess", tess, least,
                            SL_MAX_TESS, kind_name(o->kind));
    if (o->material >= s->nmaterials || o->back_material >= s->nmaterials)
        return sl_error_set(err, s->path, o->line, "material index out of range");
    sl_error_clear(&e);
    memset(&o->mesh, 0, sizeof o->mesh);
    if (build_shape(s, o, tess, warn, &e) == SL_OK) {
        /* the groups' cones (out of memory: drawn without them) */
        if (s->cones)
            (void)sl_mesh_add_cones(&o->mesh);
        return plane_uv(s, o, err);
    }
    memset(&o->mesh, 0, sizeof o->mesh);
    if (o->kind == SL_OBJ_MESH && e.file[0] && e.line > 0) /* the OBJ's own file and line */
        return sl_error_set(err, e.file, e.line, "%s", e.msg);
    if (o->kind == SL_OBJ_MESH && e.file[0]) /* the OBJ as a whole: the line naming it */
        return sl_error_set(err, s->path, o->line, "%s: %s", e.file, e.msg);
    /* the shapes' own messages begin with the shape's name */
    return sl_error_set(err, s->path, o->line, "%s%s", o->kind == SL_OBJ_MESH ? "mesh: " : "",
                        e.msg);
}

static void release_meshes(sl_scene *s)
{
    int i;
    for (i = 0; i < s->nobjects; i++) {
        sl_mesh_release(&s->objects[i].mesh);
        memset(&s->objects[i].mesh, 0, sizeof s->objects[i].mesh);
    }
}

static int too_many(const sl_scene *s, const sl_object *o, long long n, sl_error *err)
{
    return sl_error_set(err, s->path, o->line, "the objects up to this one make %lld triangles, "
                        "more than the limit of %d for a scene", n, SL_MAX_SCENE_TRIANGLES);
}

int sl_scene_build(sl_scene *s, sl_error *err)
{
    return sl_scene_build_warn(s, NULL, err);
}

int sl_scene_build_warn(sl_scene *s, sl_warnings *warn, sl_error *err)
{
    long long total = 0;
    int i, a, b;
    if (!s)
        return sl_error_set(err, "", 0, "no scene");
    release_meshes(s); /* building again, e.g. with another tess_override */
    /* the procedural shapes' count is known before anything is allocated */
    for (i = 0; i < s->nobjects; i++) {
        int tess = object_tess(s, &s->objects[i]);
        if (tess >= 0 && tess <= SL_MAX_TESS)
            total += shape_dims(s, &s->objects[i], tess, &a, &b);
        if (total > SL_MAX_SCENE_TRIANGLES)
            return too_many(s, &s->objects[i], total, err);
    }
    for (i = 0, total = 0; i < s->nobjects; i++) {
        if (build_object(s, &s->objects[i], warn, err) != SL_OK ||
            ((total += s->objects[i].mesh.ntris) > SL_MAX_SCENE_TRIANGLES &&
             too_many(s, &s->objects[i], total, err))) {
            release_meshes(s);
            return SL_FAIL;
        }
    }
    return SL_OK;
}

size_t sl_scene_scratch_bytes(const sl_scene *s)
{
    int i;
    size_t need = 0;
    for (i = 0; i < s->nobjects; i++) {
        size_t n = sl_scratch_bytes_for_mesh(s->objects[i].mesh.nverts, s->objects[i].mesh.ntris);
        need = n > need ? n : need;
    }
    return need;
}

typedef struct clear_job_arg {
    sl_framebuffer *fb;
    sl_vec3 background;
    int n, simd;
} clear_job_arg;

static void clear_job(void *arg, int k)
{
    const clear_job_arg *c = arg;
    sl_framebuffer band;
    sl_framebuffer_band(c->fb, k, c->n, &band);
    sl_framebuffer_clear_at(&band, c->background, c->simd);
}

/* The clear, by the jobs' bands when there are jobs. */
static void clear(const sl_scene *s, sl_framebuffer *fb)
{
    clear_job_arg c;
    c.simd = s->simd >= 0 ? s->simd : sl_simd_best(); /* (the renderer's loops) */
    if (!s->jobs || !s->jobs->run || s->jobs->threads <= 1 || fb->height < s->jobs->threads) {
        sl_framebuffer_clear_at(fb, s->background, c.simd);
        return;
    }
    c.fb = fb;
    c.background = s->background;
    c.n = s->jobs->threads;
    s->jobs->run(s->jobs->ctx, c.n, clear_job, &c);
}

int sl_scene_render(const sl_scene *s, sl_framebuffer *fb, void *scratch, size_t scratch_bytes,
                    sl_render_stats *stats, sl_error *err)
{
    sl_renderer r;
    int i;
    if (stats)
        memset(stats, 0, sizeof *stats);
    if (!s || !fb)
        return sl_error_set(err, s ? s->path : "", 0, "no scene or no framebuffer to render");
    clear(s, fb);
    sl_renderer_init(&r, fb, &s->camera, s->lights, s->nlights, s->global_ambient, &s->opts);
    if (scratch && scratch_bytes > 0)
        sl_renderer_set_scratch(&r, scratch, scratch_bytes);
    sl_renderer_set_jobs(&r, s->jobs);
    if (s->simd >= 0)
        sl_renderer_set_simd(&r, s->simd);
    for (i = 0; i < s->nobjects; i++) {
        const sl_object *o = &s->objects[i];
        const sl_material *front = o->material >= 0 ? &s->materials[o->material] : NULL;
        const sl_material *back = o->back_material >= 0 ? &s->materials[o->back_material] : NULL;
        if (sl_draw_mesh(&r, &o->mesh, &o->model, front, back, err) != SL_OK) {
            if (stats)
                *stats = r.stats;
            return SL_FAIL;
        }
    }
    if (stats)
        *stats = r.stats;
    return SL_OK;
}

void sl_scene_release(sl_scene *s)
{
    if (!s)
        return;
    if (s->objects)
        release_meshes(s);
    free(s->objects);
    free(s->materials);
    for (int k = 0; k < s->ntextures; k++)
        free(s->textures[k]);
    free(s->textures);
    s->textures = NULL;
    s->ntextures = 0;
    s->objects = NULL;
    s->materials = NULL;
    s->nobjects = 0;
    s->nmaterials = 0;
}

/* Clipping works in single precision: a triangle cut by the near plane
 * whose eye-space coordinates pass near x 2^24 gets its cut point from
 * differences that have lost every bit of near, and may not be drawn (a
 * plane of size 3e8 with near 1 is not).  Legal, but undrawable: a warning. */
#define PRECISION_REACH 16777216.0 /* 2^24 */

int sl_scene_precision_warning(const sl_scene *s, sl_error *warn)
{
    sl_mat4 view = sl_camera_view(&s->camera);
    double bound = PRECISION_REACH * s->camera.znear;
    int i, k;
    for (i = 0; i < s->nobjects; i++) {
        const sl_object *o = &s->objects[i];
        sl_mat4 mv = sl_mat4_mul(&view, &o->model);
        double reach = 0.0;
        for (k = 0; k < o->mesh.nverts; k++) {
            sl_vec3 e = sl_mat4_mul_point(&mv, o->mesh.pos[k]);
            double m = fabs((double)e.x);
            if (fabs((double)e.y) > m)
                m = fabs((double)e.y);
            if (fabs((double)e.z) > m)
                m = fabs((double)e.z);
            if (!(m <= reach))
                reach = m; /* NaN too */
        }
        if (!(reach <= bound))
            return sl_error_set(warn, s->path, o->line,
                                "warning: the object reaches %g from the eye, past near x 2^24 "
                                "= %g: where the near plane cuts it, single precision is lost "
                                "and parts may not be drawn", reach, bound) != 0;
    }
    return 0;
}
