/* vertex.c — the renderer's set-up and the vertex stage.
 *
 * Vertex stage, per vertex: model -> eye (normals by the inverse transpose
 * of the model-view matrix, renormalized), eye -> clip, and for Gouraud
 * the illumination equation at the vertex, clamped per vertex (as GL).
 * With enough scratch memory each vertex is transformed once per draw
 * (vertex_simd.c does four at a time); without, once per triangle corner.
 * Per triangle: its material, its varyings and its constants (sl_prim);
 * draw.c assembles the triangles.
 *
 * Flat shading: textbook mode lights the face once at its centroid with
 * the geometric normal; GL mode takes the colour lit at the triangle's last
 * vertex (GL's provoking vertex).
 */
#include <string.h>
#include "draw.h"

sl_render_opts sl_render_opts_default(void)
{
    sl_render_opts o;
    memset(&o, 0, sizeof o);
    o.shading = SL_SHADE_PHONG;
    o.specular = SL_SPECULAR_REFLECT;
    o.viewer = SL_VIEWER_LOCAL;
    o.interp = SL_INTERP_PERSPECTIVE;
    o.lighting = SL_LIGHTING_TEXTBOOK;
    o.cull_back = 1;
    return o;
}

sl_render_opts sl_render_opts_effective(const sl_render_opts *o)
{
    sl_render_opts e = *o;
    if (e.lighting == SL_LIGHTING_GL)
        e.specular = SL_SPECULAR_HALFWAY;
    return e;
}

static const char *const shading_names[] = {"flat", "gouraud", "phong"
#if SL_FAST_METHODS
                                            , "phong-fast", "bishop-weimer", "adaptive"
#endif
};

int sl_shading_count(void)
{
    return (int)(sizeof shading_names / sizeof shading_names[0]);
}

const char *sl_shading_name(sl_shading mode)
{
    return (unsigned)mode < (unsigned)sl_shading_count() ? shading_names[mode] : "?";
}

int sl_shading_parse(const char *name)
{
    int i;
    for (i = 0; i < sl_shading_count(); i++)
        if (strcmp(name, shading_names[i]) == 0)
            return i;
    return -1;
}

void sl_renderer_init(sl_renderer *r, sl_framebuffer *fb, const sl_camera *cam,
                      const sl_light *lights, int nlights, sl_vec3 global_ambient,
                      const sl_render_opts *opts)
{
    float aspect = (float)fb->full_width / (float)fb->full_height;
    int gl = opts->lighting == SL_LIGHTING_GL;
    memset(r, 0, sizeof *r);
    r->fb = fb;
    r->opts = sl_render_opts_effective(opts);
    r->view = sl_mat4_look_at(cam->eye, cam->at, cam->up);
    r->proj = sl_mat4_perspective(cam->fovy_degrees, aspect, cam->znear, cam->zfar);
    /* GL has the halfway form only, and caps the exponent at 128 */
    sl_lighting_prepare(&r->env, lights, nlights, &r->view, global_ambient,
                        r->opts.specular, opts->viewer);
    r->env.gl_shininess = gl;
    r->default_material = sl_material_default();
    r->small_box = SL_SMALL_BOX;
    r->simd = sl_simd_best();
}

int sl_simd_best(void)
{
#if SL_AVX2
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt")) {
        if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
            __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
            __builtin_cpu_supports("bmi2"))
            return SL_SIMD_AVX512;
        return SL_SIMD_AVX2;
    }
#endif
    return SL_SIMD ? SL_SIMD_SSE2 : SL_SIMD_SCALAR;
}

int sl_renderer_set_simd(sl_renderer *r, int level)
{
    int best = sl_simd_best();
    r->simd = level < SL_SIMD_SCALAR ? SL_SIMD_SCALAR : level > best ? best : level;
    return r->simd;
}

/* The scratch: the transformed vertices (sl_xvertex, what the probe
 * reads back), then their packed cull data. */
size_t sl_scratch_bytes_for(int nverts)
{
    return nverts > 0 ? (size_t)nverts * SL_SCRATCH_VERTEX_BYTES : 0;
}

size_t sl_scratch_bytes_for_mesh(int nverts, int ntris)
{
    /* the cache, the list of the triangles left to draw with their boxes
     * and chains (draw_jobs.c) */
    size_t n = sl_scratch_bytes_for(nverts);
    return n ? n + 6 * sizeof(int32_t) * (size_t)(ntris > 0 ? ntris : 0) + 8 : 0;
}

void sl_renderer_set_jobs(sl_renderer *r, const sl_jobs *jobs)
{
    r->jobs = jobs;
}

void sl_renderer_set_scratch(sl_renderer *r, void *scratch, size_t bytes)
{
    r->scratch = scratch;
    r->scratch_bytes = scratch ? bytes : 0;
}


/* Gouraud colour of one side, clamped per vertex. */
static void light_vertex(const sl_draw *d, const sl_material *m, sl_vec3 N, int side, sl_xvertex *o)
{
    sl_terms t;
    sl_illuminate(&d->r->env, m, o->eye, N, &t);
    if (d->sep_spec) {
        o->color[side] = sl_terms_primary(&t);
        o->spec[side] = sl_terms_secondary(&t);
    } else {
        o->color[side] = sl_terms_sum(&t);
        o->spec[side] = sl_v3(0.0f, 0.0f, 0.0f);
    }
}

void sl_vertex_transform(const sl_draw *d, int i, sl_xvertex *o)
{
    sl_vec3 p = d->mesh->pos[i], n = d->mesh->nrm[i];
    sl_vec4 e = sl_mat4_mul_xyzw(&d->mv, p.x, p.y, p.z, 1.0f);
    sl_vec4 ne = sl_mat4_mul_xyzw(&d->nm, n.x, n.y, n.z, 0.0f);
    o->eye = sl_v3(e.x, e.y, e.z);
    o->n = sl_v3_normalize(sl_v3(ne.x, ne.y, ne.z));
    o->clip = sl_mat4_mul_xyzw(&d->r->proj, e.x, e.y, e.z, e.w);
    o->lit = NULL;
    {
        float c[4];
        c[0] = o->clip.x; c[1] = o->clip.y; c[2] = o->clip.z; c[3] = o->clip.w;
        o->code = sl_clip_outcode(c, d->gx, d->gy);
        if (!o->code)
            sl_project_vertex(d->r, c, &o->win);
    }
}

void sl_vertex_light(const sl_draw *d, const sl_material *front, const sl_material *back,
                     sl_xvertex *o)
{
    light_vertex(d, front, o->n, 0, o);
    if (d->two_sided)
        light_vertex(d, back, sl_v3_neg(o->n), 1, o);
    o->lit = front;
}

const sl_material *sl_tri_material(const sl_draw *d, int t)
{
    const sl_mesh *m = d->mesh;
    if (d->front)
        return d->front;
    if (m->materials && m->nmaterials > 0) {
        int k = m->tri_material ? m->tri_material[t] : 0;
        return &m->materials[k < m->nmaterials ? k : 0];
    }
    return &d->r->default_material;
}

/* The three corners of triangle t, transformed: from the cache, or
 * transformed here into local[]. */
void sl_vertex_corners(const sl_draw *d, int t, sl_xvertex local[3], sl_xvertex *xv[3])
{
    const uint32_t *idx = d->mesh->tri + 3 * (size_t)t;
    int c;
    if (d->cache) {
        xv[0] = &d->cache[idx[0]];
        xv[1] = &d->cache[idx[1]];
        xv[2] = &d->cache[idx[2]];
        return;
    }
    for (c = 0; c < 3; c++) {
        sl_vertex_transform(d, (int)idx[c], &local[c]);
        xv[c] = &local[c];
    }
}

/* Gouraud: lights the corners not yet lit with this material (a cached
 * vertex is lit once, by the first drawn triangle that uses it). */
void sl_vertex_light_corners(const sl_draw *d, const sl_material *front, const sl_material *back,
                          sl_xvertex *const xv[3])
{
    int c;
    for (c = 0; c < 3; c++)
        if (xv[c]->lit != front)
            sl_vertex_light(d, front, back, xv[c]);
}

/* Flat colour of one side.  Textbook: the face lit once at its centroid with
 * its geometric normal.  GL: the colour lit at the last vertex. */
static inline void flat_terms(const sl_draw *d, const sl_xvertex *const xv[3], const sl_material *m,
                       int side, sl_terms *t)
{
    const sl_lighting *env = &d->r->env;
    sl_vec3 N, P;
    if (d->r->opts.lighting == SL_LIGHTING_GL) {
        N = xv[2]->n;
        P = xv[2]->eye;
    } else {
        N = sl_v3_normalize(sl_v3_cross(sl_v3_sub(xv[1]->eye, xv[0]->eye),
                                        sl_v3_sub(xv[2]->eye, xv[0]->eye)));
        P = sl_v3_scale(sl_v3_add(sl_v3_add(xv[0]->eye, xv[1]->eye), xv[2]->eye), 1.0f / 3.0f);
    }
    if (side)
        N = sl_v3_neg(N);
    sl_illuminate(env, m, P, N, t);
}

sl_vec3 sl_flat_color(const sl_draw *d, const sl_xvertex *const xv[3], const sl_material *m, int side)
{
    sl_terms t;
    flat_terms(d, xv, m, side, &t);
    return sl_terms_color(&t, d->sep_spec);
}

#if SL_TEXTURES
static int has_map(const sl_material *m)
{
    return m && (m->map_kd.tex || m->map_ka.tex || m->map_ks.tex);
}

int sl_draw_textured(const sl_mesh *m, const sl_material *front, const sl_material *back)
{
    int i;
    if (front)
        return has_map(front) || has_map(back);
    if (has_map(back))
        return 1;
    for (i = 0; m->materials && i < m->nmaterials; i++)
        if (has_map(&m->materials[i]))
            return 1;
    return 0;
}

void sl_corner_uvs(const sl_draw *d, int t, const sl_prim *p, sl_cvert cv[3])
{
    const uint32_t *idx = d->mesh->tri + 3 * (size_t)t;
    int c;
    for (c = 0; c < 3; c++) {
        cv[c].v[p->uv_at] = d->mesh->uv[2 * (size_t)idx[c]];
        cv[c].v[p->uv_at + 1] = d->mesh->uv[2 * (size_t)idx[c] + 1];
    }
}

/* A textured triangle's layout: u v after the other varyings; flat with
 * separate specular keeps each face's primary and secondary colours apart
 * (GL_MODULATE multiplies only the primary). */
static void prim_textured(const sl_draw *d, const sl_xvertex *const xv[3], sl_prim *p)
{
    int side;
    p->tex = has_map(p->mat[0]) || (d->two_sided && has_map(p->mat[1]));
    if (!p->tex)
        return;
    if (d->r->opts.shading > SL_SHADE_PHONG) { /* the fast methods (adaptive's pick of
                                                   Gouraud too) shade as Phong: its loop has
                                                   the texture */
        p->mode = SL_SHADE_PHONG;
        p->nvary = 6;
        p->side_offset = 0;
    }
    p->uv_at = p->nvary;
    p->nvary += 2;
    if (p->mode == SL_SHADE_FLAT && d->sep_spec)
        for (side = 0; side <= d->two_sided; side++) {
            sl_terms tm;
            flat_terms(d, xv, p->mat[side], side, &tm);
            p->flat[side] = sl_terms_primary(&tm);
            p->flat_spec[side] = sl_terms_secondary(&tm);
            if (!d->two_sided) {
                p->flat[1] = p->flat[0];
                p->flat_spec[1] = p->flat_spec[0];
            }
        }
}
#endif

static void put3(float *v, sl_vec3 a)
{
    v[0] = a.x;
    v[1] = a.y;
    v[2] = a.z;
}

/* Varyings of one corner, in the layout of pipeline.h. */
void sl_corner_varyings(const sl_draw *d, sl_shading mode, const sl_xvertex *x, sl_cvert *o)
{
    if (mode == SL_SHADE_FLAT)
        return;
    if (mode != SL_SHADE_GOURAUD) {
        put3(o->v, x->eye);
        put3(o->v + 3, x->n);
    } else {
        int side, k = 0;
        for (side = 0; side <= d->two_sided; side++) {
            put3(o->v + k, x->color[side]);
            k += 3;
            if (d->sep_spec) {
                put3(o->v + k, x->spec[side]);
                k += 3;
            }
        }
    }
}

#if SL_FAST_METHODS
#ifndef SL_ADAPTIVE_MIN_BOX
#define SL_ADAPTIVE_MIN_BOX 16
#endif
/* adaptive: 1 when the triangle is too small for Gouraud to repay its
 * test (sl_gouraud_suffices, some 900 instructions) and the lighting of
 * its corners: its bounding box under SL_ADAPTIVE_MIN_BOX square pixels.
 * Taken from the window positions of its vertices alone, so that every
 * band of a frame decides alike. */
int sl_adaptive_too_small(const sl_setup *s)
{
    float x0 = s->wx[0], x1 = s->wx[0], y0 = s->wy[0], y1 = s->wy[0];
    int i;
    for (i = 1; i < 3; i++) {
        x0 = s->wx[i] < x0 ? s->wx[i] : x0;
        x1 = s->wx[i] > x1 ? s->wx[i] : x1;
        y0 = s->wy[i] < y0 ? s->wy[i] : y0;
        y1 = s->wy[i] > y1 ? s->wy[i] : y1;
    }
    return (x1 - x0) * (y1 - y0) < (float)SL_ADAPTIVE_MIN_BOX;
}
#endif

/* Per-triangle constants: flat colours, materials, varying layout.  small:
 * an adaptive triangle goes to phong-fast untested. */
void sl_prim_setup(const sl_draw *d, const sl_xvertex *const xv[3], const sl_material *front,
                       const sl_material *back, int small, sl_prim *p)
{
    int per_side = d->sep_spec ? 6 : 3;
    memset(p, 0, sizeof *p);
    p->sep_spec = d->sep_spec;
    p->mat[0] = front;
    p->mat[1] = back;
    p->mode = d->r->opts.shading;
#if SL_FAST_METHODS
    if (p->mode == SL_SHADE_ADAPTIVE)
        p->mode = !small && sl_gouraud_suffices(&d->r->env, xv, front, d->two_sided || d->sep_spec)
                ? SL_SHADE_GOURAUD : SL_SHADE_PHONG_FAST;
#else
    (void)small;
#endif
    if (d->sep_spec && p->mode > SL_SHADE_PHONG) /* the fast methods sum one colour */
        p->mode = SL_SHADE_PHONG;
    if (p->mode == SL_SHADE_GOURAUD) {
        p->nvary = per_side * (d->two_sided ? 2 : 1);
        p->side_offset = d->two_sided ? per_side : 0;
    } else if (p->mode != SL_SHADE_FLAT) {
        p->nvary = 6;
    } else {
        p->flat[0] = sl_flat_color(d, xv, front, 0);
        p->flat[1] = d->two_sided ? sl_flat_color(d, xv, back, 1) : p->flat[0];
    }
#if SL_TEXTURES
    if (d->tex)
        prim_textured(d, xv, p);
#endif
}

