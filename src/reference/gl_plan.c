/* gl_plan.c — how the OpenGL reference draws a scene, and what it refuses.
 *
 * The plan maps scanlit's render options onto one of four GL paths (fixed
 * function, GLSL per vertex, per fragment, per face) and an interpolation
 * qualifier; see the table in scanlit/reference.h.  Fixed function is used
 * only where it computes the requested equation exactly: the halfway form
 * (GL 2.1 spec 2.14.1) with perspective-correct colours, and a shininess GL
 * can hold (0..128).  This file needs no GL, so sl_gl_method() works in a
 * build without OSMesa.
 */
#include <math.h>
#include "gl_internal.h"

static const sl_material *default_material(void)
{
    static sl_material m;
    static int made;
    if (!made) {
        m = sl_material_default();
        made = 1;
    }
    return &m;
}

const sl_material *sl_glref_front_material(const sl_scene *s, const sl_object *o, int t)
{
    const sl_mesh *mesh = &o->mesh;
    if (o->material >= 0 && o->material < s->nmaterials)
        return &s->materials[o->material];
    if (mesh->tri_material && mesh->materials) {
        int k = mesh->tri_material[t];
        if (k < mesh->nmaterials)
            return &mesh->materials[k];
    }
    return default_material();
}

const sl_material *sl_glref_back_material(const sl_scene *s, const sl_object *o, int t)
{
    if (o->back_material >= 0 && o->back_material < s->nmaterials)
        return &s->materials[o->back_material];
    return sl_glref_front_material(s, o, t);
}

static int has_map(const sl_material *m)
{
    return m->map_kd.tex || m->map_ka.tex || m->map_ks.tex;
}

int sl_glref_scene_textured(const sl_scene *s)
{
    int i, k;
    for (i = 0; i < s->nobjects; i++) {
        const sl_object *o = &s->objects[i];
        const sl_mesh *m = &o->mesh;
        if (!m->uv)
            continue;
        if (o->material >= 0 && o->material < s->nmaterials) {
            if (has_map(&s->materials[o->material]))
                return 1;
            continue;
        }
        for (k = 0; m->materials && k < m->nmaterials; k++)
            if (has_map(&m->materials[k]))
                return 1;
    }
    return 0;
}

/* Largest specular exponent any triangle can be drawn with. */
static float max_shininess(const sl_scene *s)
{
    float n = default_material()->n;
    int i, k;
    for (i = 0; i < s->nmaterials; i++)
        n = s->materials[i].n > n ? s->materials[i].n : n;
    for (i = 0; i < s->nobjects; i++) {
        const sl_mesh *mesh = &s->objects[i].mesh;
        for (k = 0; mesh->materials && k < mesh->nmaterials; k++)
            n = mesh->materials[k].n > n ? mesh->materials[k].n : n;
    }
    return n;
}

void sl_glref_make_plan(const sl_scene *s, sl_gl_pipeline pipeline, sl_glref_plan *out)
{
    sl_render_opts eff = sl_render_opts_effective(&s->opts);
    const sl_render_opts *o = &eff;
    int textbook = o->lighting != SL_LIGHTING_GL;
    int fixed_ok = pipeline == SL_GL_AUTO && o->specular == SL_SPECULAR_HALFWAY &&
                   !(textbook && max_shininess(s) > 128.0f);

    out->flat_model = 0;
    out->interp = SL_GLREF_SMOOTH;
    if (o->shading >= SL_SHADE_PHONG) { /* phong and its faster variants: one equation */
        out->path = SL_GLREF_FRAGMENT;
        if (o->interp == SL_INTERP_AFFINE)
            out->interp = SL_GLREF_AFFINE;
    } else if (o->shading == SL_SHADE_FLAT && textbook) {
        out->path = SL_GLREF_FACE;
        out->interp = SL_GLREF_FLAT;
    } else if (o->shading == SL_SHADE_FLAT) {
        out->path = fixed_ok ? SL_GLREF_FIXED : SL_GLREF_VERTEX;
        out->flat_model = 1;
        out->interp = SL_GLREF_FLAT;
    } else {
        int affine = o->interp == SL_INTERP_AFFINE;
        out->path = fixed_ok && !affine ? SL_GLREF_FIXED : SL_GLREF_VERTEX;
        out->interp = affine ? SL_GLREF_AFFINE : SL_GLREF_SMOOTH;
    }
    /* textured: (u, v) screen-linear with --interp affine, which fixed
     * function cannot do (its flat colour could, its texture coordinates not) */
    out->uv_affine = sl_glref_scene_textured(s) && o->interp == SL_INTERP_AFFINE;
    if (out->uv_affine && out->path == SL_GLREF_FIXED) {
        out->path = SL_GLREF_VERTEX;
        out->interp = out->flat_model ? SL_GLREF_FLAT : SL_GLREF_AFFINE;
    }
    out->clamp_shininess = !textbook || out->path == SL_GLREF_FIXED;
}

const char *sl_gl_method(const sl_scene *s, sl_gl_pipeline pipeline)
{
    sl_glref_plan p;
    sl_glref_make_plan(s, pipeline, &p);
    switch (p.path) {
    case SL_GLREF_FIXED:
        return p.flat_model ? "fixed function, GL_FLAT" : "fixed function, GL_SMOOTH";
    case SL_GLREF_VERTEX:
        if (p.interp == SL_GLREF_FLAT)
            return "GLSL per-vertex, flat (last vertex)";
        return p.interp == SL_GLREF_AFFINE ? "GLSL per-vertex, noperspective" : "GLSL per-vertex";
    case SL_GLREF_FRAGMENT:
        return p.interp == SL_GLREF_AFFINE ? "GLSL per-fragment, noperspective" : "GLSL per-fragment";
    case SL_GLREF_FACE:
        return "GLSL per-face (face normal at the centroid)";
    }
    return "unknown";
}

static int check_light(const sl_scene *s, int i, sl_error *err)
{
    const sl_light *l = &s->lights[i];
    if (!(l->k0 >= 0.0f && l->k1 >= 0.0f && l->k2 >= 0.0f))
        return sl_error_set(err, s->path, 0, "light %d: GL needs attenuation k0 k1 k2 >= 0", i + 1);
    if (!(l->spot_cutoff == 180.0f || (l->spot_cutoff >= 0.0f && l->spot_cutoff <= 90.0f)))
        return sl_error_set(err, s->path, 0, "light %d: spot cutoff %g has no GL equivalent (0..90 or 180)",
                            i + 1, (double)l->spot_cutoff);
    if (!(l->spot_exponent >= 0.0f && l->spot_exponent <= 128.0f))
        return sl_error_set(err, s->path, 0, "light %d: GL needs a spot exponent in 0..128", i + 1);
    return SL_OK;
}

static int check_object(const sl_scene *s, const sl_object *o, sl_error *err)
{
    const sl_mesh *m = &o->mesh;
    long i, n = 3L * m->ntris;
    if (o->material < -1 || o->material >= s->nmaterials ||
        o->back_material < -1 || o->back_material >= s->nmaterials)
        return sl_error_set(err, s->path, o->line, "object material index out of range");
    if (m->ntris < 0 || m->nverts < 0)
        return sl_error_set(err, s->path, o->line, "object mesh has a negative size");
    if (m->ntris == 0)
        return SL_OK;
    if (!m->pos || !m->nrm || !m->tri)
        return sl_error_set(err, s->path, o->line, "object mesh not built (call sl_scene_build)");
    for (i = 0; i < n; i++)
        if (m->tri[i] >= (uint32_t)m->nverts)
            return sl_error_set(err, s->path, o->line, "triangle %ld: vertex index %lu out of range",
                                i / 3, (unsigned long)m->tri[i]);
    return SL_OK;
}

int sl_glref_check_scene(const sl_scene *s, sl_error *err)
{
    int i;
    if (s->width < 1 || s->height < 1 || s->width > SL_MAX_IMAGE_SIDE || s->height > SL_MAX_IMAGE_SIDE)
        return sl_error_set(err, s->path, 0, "image size %dx%d out of range (1..%d)",
                            s->width, s->height, SL_MAX_IMAGE_SIDE);
    if (s->nlights < 0 || s->nlights > SL_MAX_LIGHTS || s->nlights > SL_GLREF_MAX_LIGHTS)
        return sl_error_set(err, s->path, 0, "%d lights: GL has %d", s->nlights, SL_GLREF_MAX_LIGHTS);
    if (s->nobjects < 0 || (s->nobjects > 0 && !s->objects))
        return sl_error_set(err, s->path, 0, "scene has no object array");
    for (i = 0; i < s->nlights; i++)
        if (check_light(s, i, err) != SL_OK)
            return SL_FAIL;
    for (i = 0; i < s->nobjects; i++)
        if (check_object(s, &s->objects[i], err) != SL_OK)
            return SL_FAIL;
    return SL_OK;
}
