/* terms.c — `scanlit render --terms PREFIX`: the equation's terms, the
 * normal and the depth as images (what each holds: terms.h).
 *
 * The render path needs nothing special for them.  A term image is the
 * scene drawn with the other coefficients of every material set to zero:
 * the span loops evaluate the same equation, and adding exact zeros leaves
 * the one term, so e.g. the diffuse image holds clamp(sum Kd*IL*max(N.L,0))
 * lit per face, per vertex or per fragment exactly as the colour is.  The
 * meshes are drawn as built, so `tess auto` cannot change between images.
 *
 * The normal image is the equation too: a material with Ka = Kd = 1 and
 * Ks = Ke = 0 under a global ambient of 0.5 and six directional lights
 * along the eye-space axes, one channel each, +0.5 towards +axis and -0.5
 * towards -axis:  0.5 + 0.5 max(N.x,0) - 0.5 max(-N.x,0) = 0.5 + 0.5 N.x.
 * N is the normal as lit: the face normal (flat), the vertex normals
 * interpolated (Gouraud), the interpolated normal renormalized (Phong).
 *
 * The depth image is the depth buffer of the first pass.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "terms.h"

const char *cli_terms_help =
    "  --terms PREFIX              also write PREFIX_ambient, _diffuse, _specular,\n"
    "                              _normal and _depth images (the terms, N*0.5+0.5,\n"
    "                              the depth buffer)\n";

typedef enum term { T_AMBIENT = 0, T_DIFFUSE, T_SPECULAR, T_NORMAL, T_COUNT } term;

static const char *const term_names[T_COUNT] = {"ambient", "diffuse", "specular", "normal"};

int cli_parse_terms_opt(int argc, char **argv, int *i, const char **prefix)
{
    if (strcmp(argv[*i], "--terms") != 0)
        return 0;
    if (*i + 1 >= argc || !argv[*i + 1][0]) {
        fprintf(stderr, "scanlit render: --terms needs a value (the images' path prefix)\n");
        return -1;
    }
    *prefix = argv[++*i];
    return 1;
}

/* The material that leaves only term t (or lights the normal). */
static sl_material keep(const sl_material *m, term t)
{
    sl_material o = *m;
    sl_vec3 zero = sl_v3(0.0f, 0.0f, 0.0f), one = sl_v3(1.0f, 1.0f, 1.0f);
    switch (t) {
    case T_AMBIENT: o.kd = o.ks = zero; break;
    case T_DIFFUSE: o.ka = o.ks = o.ke = zero; break;
    case T_SPECULAR: o.ka = o.kd = o.ke = zero; break;
    default: o.ka = o.kd = one; o.ks = o.ke = zero; break;
    }
    return o;
}

/* Six directional lights, +-0.5 along each eye-space axis in its channel.
 * The world direction of eye axis a is row a of the view's rotation. */
static void normal_lights(const sl_scene *s, sl_light out[6])
{
    sl_mat4 v = sl_camera_view(&s->camera);
    int a, k;
    for (a = 0; a < 3; a++) {
        sl_vec3 dir = sl_v3(v.m[a], v.m[4 + a], v.m[8 + a]);
        for (k = 0; k < 2; k++) {
            sl_light *l = &out[2 * a + k];
            float c[3] = {0.0f, 0.0f, 0.0f};
            *l = sl_light_default();
            l->kind = SL_LIGHT_DIRECTIONAL;
            l->position = k ? sl_v3_neg(dir) : dir;
            c[a] = k ? -0.5f : 0.5f;
            l->ambient = l->specular = sl_v3(0.0f, 0.0f, 0.0f);
            l->diffuse = sl_v3(c[0], c[1], c[2]);
        }
    }
}

/* One object with its materials reduced to term t. */
static int draw_object(sl_renderer *r, const sl_scene *s, const sl_object *o, term t,
                       sl_error *err)
{
    sl_mesh mesh = o->mesh;
    sl_material front, back, *own = NULL;
    int k, rc;
    if (o->material < 0 && mesh.materials && mesh.nmaterials > 0) {
        own = malloc((size_t)mesh.nmaterials * sizeof *own);
        if (!own)
            return sl_error_set(err, s->path, o->line, "out of memory");
        for (k = 0; k < mesh.nmaterials; k++)
            own[k] = keep(&mesh.materials[k], t);
        mesh.materials = own;
    }
    if (o->material >= 0)
        front = keep(&s->materials[o->material], t);
    if (o->back_material >= 0)
        back = keep(&s->materials[o->back_material], t);
    rc = sl_draw_mesh(r, &mesh, &o->model, o->material >= 0 ? &front : NULL,
                      o->back_material >= 0 ? &back : NULL, err);
    free(own);
    return rc;
}

/* Draws s for term t into rgb, with float depth. */
static int draw_term(const sl_scene *s, term t, uint8_t *rgb, float *depth, void *scratch,
                     size_t scratch_bytes, sl_error *err)
{
    sl_light lights[6];
    const sl_light *l = s->lights;
    sl_vec3 ig = s->global_ambient;
    sl_framebuffer fb;
    sl_renderer r;
    int i, n = s->nlights;
    if (t == T_NORMAL) {
        if (SL_MAX_LIGHTS < 6)
            return sl_error_set(err, s->path, 0, "the normal image needs 6 lights (SL_MAX_LIGHTS)");
        normal_lights(s, lights);
        l = lights;
        n = 6;
        ig = sl_v3(0.5f, 0.5f, 0.5f);
    }
    sl_framebuffer_init(&fb, s->width, s->height, rgb, depth);
    sl_framebuffer_clear(&fb, sl_v3(0.0f, 0.0f, 0.0f));
    sl_renderer_init(&r, &fb, &s->camera, l, n, ig, &s->opts);
    sl_renderer_set_scratch(&r, scratch, scratch_bytes);
    r.default_material = keep(&r.default_material, t);
    for (i = 0; i < s->nobjects; i++)
        if (draw_object(&r, s, &s->objects[i], t, err) != SL_OK)
            return SL_FAIL;
    return SL_OK;
}

/* The depth buffer as gray: nearest covered 255, farthest 64, none 0. */
static void depth_image(const float *depth, size_t n, uint8_t *rgb)
{
    float lo = 1.0f, hi = 0.0f;
    size_t i;
    for (i = 0; i < n; i++)
        if (depth[i] < 1.0f) {
            lo = depth[i] < lo ? depth[i] : lo;
            hi = depth[i] > hi ? depth[i] : hi;
        }
    for (i = 0; i < n; i++) {
        float g = 0.0f;
        if (depth[i] < 1.0f)
            g = hi > lo ? 1.0f - 0.75f * (depth[i] - lo) / (hi - lo) : 1.0f;
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = sl_unorm8(g);
    }
}

static int write_one(const char *prefix, const char *name, const char *ext, const sl_scene *s,
                     const uint8_t *rgb)
{
    char path[1200];
    if ((size_t)snprintf(path, sizeof path, "%s_%s.%s", prefix, name, ext) >= sizeof path) {
        fprintf(stderr, "scanlit render: --terms: the prefix is too long\n");
        return EXIT_USAGE;
    }
    return cli_stage_image(path, s->width, s->height, rgb);
}

int cli_write_terms(const sl_scene *s, const char *prefix, const char *output)
{
    size_t n = (size_t)s->width * (size_t)s->height, sb = sl_scene_scratch_bytes(s);
    /* the main image's format; "-" (standard output) is PPM */
    const char *ext = (output && (sl_path_has_ext(output, ".ppm") || !strcmp(output, "-"))) ||
                      !sl_png_available() ? "ppm" : "png";
    uint8_t *rgb = malloc(3 * n), *gray = malloc(3 * n);
    float *depth = malloc(n * sizeof *depth);
    void *scratch = sb ? malloc(sb) : NULL;
    sl_error err;
    int t, rc = 0;
    if (!rgb || !gray || !depth || (sb && !scratch)) {
        fprintf(stderr, "%s: out of memory for the term images\n", s->path);
        rc = EXIT_BAD_INPUT;
    }
    for (t = 0; t < T_COUNT && !rc; t++) {
        if (draw_term(s, (term)t, rgb, depth, scratch, sb, &err) != SL_OK) {
            cli_print_error(&err);
            rc = EXIT_BAD_INPUT;
            break;
        }
        if (t == T_AMBIENT)
            depth_image(depth, n, gray);
        rc = write_one(prefix, term_names[t], ext, s, rgb);
    }
    if (!rc)
        rc = write_one(prefix, "depth", ext, s, gray);
    free(rgb);
    free(gray);
    free(depth);
    free(scratch);
    return rc;
}
