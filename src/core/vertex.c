/* vertex.c — the vertex stage and triangle assembly.
 *
 * Vertex stage, per vertex: model -> eye (normals by the inverse transpose
 * of the model-view matrix, renormalized), eye -> clip, and for Gouraud
 * the illumination equation at the vertex, clamped per vertex (as GL).
 * With enough scratch memory each vertex is transformed once per draw;
 * without, once per triangle corner.  Then each triangle gets its
 * varyings, is clipped, and its fan goes to the rasterizer.
 *
 * Flat shading: textbook mode lights the face once at its centroid with
 * the geometric normal; GL mode takes the colour lit at the triangle's last
 * vertex (GL's provoking vertex).
 */
#include <string.h>
#include "pipeline.h"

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
    r->simd = 1;
}

/* What the cull reads of a cached vertex, packed: the snapped window
 * position and the outcode, with NOT_OK set for a vertex inside the clip
 * volume whose window position is unusable. */
typedef struct cull_vert {
    int32_t X, Y;
    uint32_t code;
} cull_vert;
#define NOT_OK 0x100u

/* The scratch: the transformed vertices (sl_xvertex, what the probe
 * reads back), then their packed cull data. */
size_t sl_scratch_bytes_for(int nverts)
{
    return nverts > 0 ? (size_t)nverts * (sizeof(sl_xvertex) + sizeof(cull_vert)) : 0;
}

void sl_renderer_set_scratch(sl_renderer *r, void *scratch, size_t bytes)
{
    r->scratch = scratch;
    r->scratch_bytes = scratch ? bytes : 0;
}

typedef struct draw {
    sl_renderer *r;
    const sl_mesh *mesh;
    sl_mat4 mv, nm;
    const sl_material *front, *back;
    sl_xvertex *cache;      /* NULL: transform per corner */
    float gx, gy;           /* guard band in clip-space units of w */
    int gouraud, two_sided, sep_spec;
    int plain;              /* flat or Gouraud: sl_raster_cached draws them */
} draw;

/* Gouraud colour of one side, clamped per vertex. */
static void light_vertex(const draw *d, const sl_material *m, sl_vec3 N, int side, sl_xvertex *o)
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

static void transform_vertex(const draw *d, int i, sl_xvertex *o)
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

static void light_both(const draw *d, const sl_material *front, const sl_material *back,
                       sl_xvertex *o)
{
    light_vertex(d, front, o->n, 0, o);
    if (d->two_sided)
        light_vertex(d, back, sl_v3_neg(o->n), 1, o);
    o->lit = front;
}

static const sl_material *tri_material(const draw *d, int t)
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
static void fetch_corners(const draw *d, int t, sl_xvertex local[3], sl_xvertex *xv[3])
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
        transform_vertex(d, (int)idx[c], &local[c]);
        xv[c] = &local[c];
    }
}

/* Gouraud: lights the corners not yet lit with this material (a cached
 * vertex is lit once, by the first drawn triangle that uses it). */
static void light_corners(const draw *d, const sl_material *front, const sl_material *back,
                          sl_xvertex *const xv[3])
{
    int c;
    for (c = 0; c < 3; c++)
        if (xv[c]->lit != front)
            light_both(d, front, back, xv[c]);
}

/* Flat colour of one side.  Textbook: the face lit once at its centroid with
 * its geometric normal.  GL: the colour lit at the last vertex. */
static sl_vec3 flat_color(const draw *d, const sl_xvertex *const xv[3], const sl_material *m, int side)
{
    const sl_lighting *env = &d->r->env;
    sl_vec3 N, P;
    sl_terms t;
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
    sl_illuminate(env, m, P, N, &t);
    return sl_terms_color(&t, d->sep_spec);
}

static void put3(float *v, sl_vec3 a)
{
    v[0] = a.x;
    v[1] = a.y;
    v[2] = a.z;
}

/* Varyings of one corner, in the layout of pipeline.h. */
static void corner_varyings(const draw *d, sl_shading mode, const sl_xvertex *x, sl_cvert *o)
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
static int adaptive_too_small(const sl_setup *s)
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
static void prim_setup(const draw *d, const sl_xvertex *const xv[3], const sl_material *front,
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
        p->flat[0] = flat_color(d, xv, front, 0);
        p->flat[1] = d->two_sided ? flat_color(d, xv, back, 1) : p->flat[0];
    }
}

/* The triangle crosses a clip plane: clip, then draw the polygon as a fan. */
static void draw_clipped(draw *d, const sl_prim *p, const sl_cvert cv[3], unsigned outside_any)
{
    sl_cvert poly[SL_MAX_CLIP_VERTS];
    const sl_cvert *in[3];
    sl_setup s;
    int c, n;
    in[0] = &cv[0]; in[1] = &cv[1]; in[2] = &cv[2];
    n = sl_clip_triangle(in, outside_any, p->nvary, d->gx, d->gy, poly);
    d->r->stats.triangles_clipped++;
    for (c = 1; c + 1 < n; c++)
        if (sl_setup_triangle(d->r, poly[0].clip, poly[c].clip, poly[c + 1].clip, &s) &&
            sl_setup_has_pixels(d->r, &s))
            sl_raster_triangle(d->r, p, &poly[0], &poly[c], &poly[c + 1], &s);
}

/* What follows the cull: the triangle's material and lighting, its
 * varyings, then clipping or the rasterizer.  s: its set-up when it lies
 * inside the clip volume (NULL: it crosses a plane). */
static void draw_culled(draw *d, int t, sl_xvertex *xo[3], const sl_setup *s)
{
    const sl_material *front = tri_material(d, t), *back = d->back ? d->back : front;
    const sl_xvertex *xv[3];
    sl_cvert cv[3];
    sl_prim p;
    sl_setup sc;
    int c, small = 0;
    xv[0] = xo[0];
    xv[1] = xo[1];
    xv[2] = xo[2];
#if SL_FAST_METHODS
    small = s && d->r->opts.shading == SL_SHADE_ADAPTIVE && adaptive_too_small(s);
#endif
    if (d->gouraud && !small)
        light_corners(d, front, back, xo);
    if (s && d->plain) { /* flat or Gouraud, nothing to clip */
        sl_vec3 flat[2];
        if (d->r->opts.shading == SL_SHADE_FLAT) {
            flat[0] = flat_color(d, xv, front, 0);
            flat[1] = d->two_sided ? flat_color(d, xv, back, 1) : flat[0];
        }
        sl_raster_cached(d->r, xv, s, flat);
        return;
    }
    for (c = 0; c < 3; c++) {
        cv[c].clip[0] = xv[c]->clip.x;
        cv[c].clip[1] = xv[c]->clip.y;
        cv[c].clip[2] = xv[c]->clip.z;
        cv[c].clip[3] = xv[c]->clip.w;
    }
    prim_setup(d, xv, front, back, small, &p);
    for (c = 0; c < 3; c++)
        corner_varyings(d, p.mode, xv[c], &cv[c]);
    if (!s) {
        draw_clipped(d, &p, cv, xv[0]->code | xv[1]->code | xv[2]->code);
        return;
    }
    sc = *s;
    sl_raster_triangle(d->r, &p, &cv[0], &cv[1], &cv[2], &sc);
}

/* One triangle whose corners were transformed into local[]. */
static void draw_triangle(draw *d, int t)
{
    sl_xvertex local[3], *xo[3];
    sl_setup s;
    unsigned any;
    fetch_corners(d, t, local, xo);
    any = xo[0]->code | xo[1]->code | xo[2]->code;
    if ((xo[0]->code & xo[1]->code & xo[2]->code) || (any & SL_CLIP_NONFINITE))
        return;                               /* wholly outside one plane, or NaN/Inf */
    if (!any) {                               /* inside: cull before any lighting */
        if (!sl_setup_from(d->r, &xo[0]->win, &xo[1]->win, &xo[2]->win, &s) ||
            !sl_setup_has_pixels(d->r, &s))
            return;
        draw_culled(d, t, xo, &s);
        return;
    }
    draw_culled(d, t, xo, NULL);
}

/* The triangles of a mesh whose vertices are all in the cache: the trivial
 * reject and the back-face cull on the snapped positions first, in one
 * tight loop, and only what survives goes on. */
static void draw_cached(draw *d)
{
    const uint32_t *ix = d->mesh->tri;
    sl_xvertex *cache = d->cache, *xo[3];
    cull_vert *cv = (cull_vert *)(void *)(cache + d->mesh->nverts);
    sl_renderer *r = d->r;
    int t, i, cull = r->opts.cull_back;
    for (i = 0; i < d->mesh->nverts; i++) {
        const sl_xvertex *x = &cache[i];
        cv[i].code = x->code;
        if (!x->code) {
            cv[i].X = (int32_t)x->win.X;
            cv[i].Y = (int32_t)x->win.Y;
            cv[i].code = x->win.ok ? 0u : NOT_OK;
        }
    }
    for (t = 0; t < d->mesh->ntris; t++, ix += 3) {
        const cull_vert *a = cv + ix[0], *b = cv + ix[1], *c = cv + ix[2];
        unsigned any = a->code | b->code | c->code, clip = any & ~NOT_OK;
        int64_t det;
        sl_setup s;
        if (clip) { /* crosses a plane, unless wholly outside one, or NaN/Inf */
            if (!(a->code & b->code & c->code & ~NOT_OK) && !(clip & SL_CLIP_NONFINITE)) {
                xo[0] = cache + ix[0]; xo[1] = cache + ix[1]; xo[2] = cache + ix[2];
                draw_culled(d, t, xo, NULL);
            }
            continue;
        }
        if (any) /* a vertex whose window position is unusable */
            continue;
        det = (int64_t)(b->X - a->X) * (c->Y - a->Y) - (int64_t)(c->X - a->X) * (b->Y - a->Y);
        if (det == 0)
            continue;
        if (det < 0 && cull) {
            r->stats.triangles_culled++;
            continue;
        }
        xo[0] = cache + ix[0]; xo[1] = cache + ix[1]; xo[2] = cache + ix[2];
        sl_setup_inside(r, &xo[0]->win, &xo[1]->win, &xo[2]->win, det < 0, &s);
        if (sl_setup_has_pixels(r, &s))
            draw_culled(d, t, xo, &s);
    }
}

int sl_draw_mesh(sl_renderer *r, const sl_mesh *mesh, const sl_mat4 *model,
                 const sl_material *front, const sl_material *back, sl_error *err)
{
    draw d;
    int t, i;
    for (t = 0; t < 3 * mesh->ntris; t++)
        if (mesh->tri[t] >= (uint32_t)mesh->nverts)
            return sl_error_set(err, "", 0, "triangle %d uses vertex %lu of %d", t / 3,
                                (unsigned long)mesh->tri[t], mesh->nverts);
    memset(&d, 0, sizeof d);
    d.r = r;
    d.mesh = mesh;
    d.mv = sl_mat4_mul(&r->view, model);
    d.nm = sl_mat4_normal_matrix(&d.mv);
    d.front = front;
    d.back = back;
    d.gouraud = r->opts.shading == SL_SHADE_GOURAUD ||
                (SL_FAST_METHODS && r->opts.shading == SL_SHADE_ADAPTIVE);
    d.plain = r->opts.shading == SL_SHADE_FLAT || r->opts.shading == SL_SHADE_GOURAUD;
    d.two_sided = r->opts.two_sided != 0;
    d.sep_spec = r->opts.separate_specular != 0;
    d.gx = SL_GUARD_BAND / (0.5f * (float)r->fb->full_width);
    d.gy = SL_GUARD_BAND / (0.5f * (float)r->fb->full_height);
    if (r->scratch && r->scratch_bytes >= sl_scratch_bytes_for(mesh->nverts)) {
        d.cache = (sl_xvertex *)r->scratch;
        i = r->simd ? sl_transform_sse2(r, &d.mv, &d.nm, mesh, d.gx, d.gy, d.cache) : 0;
        for (; i < mesh->nverts; i++)
            transform_vertex(&d, i, &d.cache[i]);
    }
    r->stats.triangles_in += mesh->ntris;
    if (d.cache) {
        draw_cached(&d);
        return SL_OK;
    }
    for (t = 0; t < mesh->ntris; t++)
        draw_triangle(&d, t);
    return SL_OK;
}
