/* probe_find.c — the render path retraced for one pixel.
 *
 * First the scene is drawn by the library into a one-row band holding the
 * pixel's row: that is what `scanlit render` writes there, and (each object
 * drawn with its own scratch buffer) it leaves every vertex as the vertex
 * stage made it: clip and eye position, unit normal.
 *
 * Then each triangle, in draw order, goes through what vertex.c and
 * raster.c do with it: outcodes and clipping (sl_clip_triangle), window
 * coordinates, snapping and culling (sl_setup_triangle), the counter-
 * clockwise swap, the span of the pixel's row from the exact edge
 * functions and the fill rule, the depth plane at the pixel's centre
 * (sl_plane_at_centre), and the depth test "less" against what the pixel
 * holds.
 * The last fragment to pass is the one visible.  Its triangle is then
 * shaded with the span loop's arithmetic (shade.c): the same planes, the
 * same stepping, the same illumination calls.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "probe.h"
#include "core/shade.h"

const sl_material *probe_material(const probe_ctx *c, int obj, int t, int side)
{
    const sl_scene *s = c->scene;
    const sl_object *o = &s->objects[obj];
    const sl_mesh *m = &o->mesh;
    if (side && o->back_material >= 0)
        return &s->materials[o->back_material];
    if (o->material >= 0)
        return &s->materials[o->material];
    if (m->materials && m->nmaterials > 0) {
        int k = m->tri_material ? m->tri_material[t] : 0;
        return &m->materials[k < m->nmaterials ? k : 0];
    }
    return &c->r.default_material;
}

/* As the vertex stage lights a Gouraud vertex (vertex.c, light_vertex). */
void probe_vertex_color(const probe_ctx *c, const sl_material *m, sl_vec3 P, sl_vec3 N,
                        sl_vec3 out[2])
{
    sl_terms t;
    sl_illuminate(&c->r.env, m, P, N, &t);
    if (c->r.opts.separate_specular) {
        out[0] = sl_terms_primary(&t);
        out[1] = sl_terms_secondary(&t);
    } else {
        out[0] = sl_terms_sum(&t);
        out[1] = sl_v3(0.0f, 0.0f, 0.0f);
    }
}

static void put3(float *v, sl_vec3 a)
{
    v[0] = a.x;
    v[1] = a.y;
    v[2] = a.z;
}

/* The three corners of triangle t with the varyings of `mode` (the layout
 * of pipeline.h); returns the varying count, *side_offset where the back
 * side's start. */
static int has_map(const sl_material *m)
{
    return m->map_kd.tex || m->map_ka.tex || m->map_ks.tex;
}

/* 1 when triangle t of object obj is drawn textured (draw.c, vertex.c's
 * prim_textured): the mesh has uv and a side's material a map. */
static int textured(const probe_ctx *c, int obj, int t)
{
    if (!SL_TEXTURES || !c->scene->objects[obj].mesh.uv)
        return 0;
    return has_map(probe_material(c, obj, t, 0)) ||
           (c->r.opts.two_sided && has_map(probe_material(c, obj, t, 1)));
}

/* The corners' varyings as corners() makes them, then (textured) u v. */
static int corners_uv(const probe_ctx *c, int n, int obj, int t, sl_cvert cv[3])
{
    const sl_mesh *m = &c->scene->objects[obj].mesh;
    int k;
    if (!textured(c, obj, t))
        return n;
    for (k = 0; k < 3; k++) {
        cv[k].v[n] = m->uv[2 * (size_t)m->tri[3 * t + k]];
        cv[k].v[n + 1] = m->uv[2 * (size_t)m->tri[3 * t + k] + 1];
    }
    return n + 2;
}

static int corners(const probe_ctx *c, sl_shading mode, int obj, int t, sl_cvert cv[3],
                   int *side_offset)
{
    const sl_mesh *m = &c->scene->objects[obj].mesh;
    int two = c->r.opts.two_sided != 0, sep = c->r.opts.separate_specular != 0;
    int per_side = sep ? 6 : 3, k;
    *side_offset = 0;
    for (k = 0; k < 3; k++) {
        const sl_xvertex *x = &c->xv[obj][m->tri[3 * t + k]];
        memset(&cv[k], 0, sizeof cv[k]);
        cv[k].clip[0] = x->clip.x;
        cv[k].clip[1] = x->clip.y;
        cv[k].clip[2] = x->clip.z;
        cv[k].clip[3] = x->clip.w;
        if (mode == SL_SHADE_PHONG) {
            put3(cv[k].v, x->eye);
            put3(cv[k].v + 3, x->n);
        } else if (mode == SL_SHADE_GOURAUD) {
            int side, j = 0;
            for (side = 0; side <= two; side++) {
                sl_vec3 col[2];
                probe_vertex_color(c, probe_material(c, obj, t, side), x->eye,
                                   side ? sl_v3_neg(x->n) : x->n, col);
                put3(cv[k].v + j, col[0]);
                j += 3;
                if (sep) {
                    put3(cv[k].v + j, col[1]);
                    j += 3;
                }
            }
        }
    }
    if (mode == SL_SHADE_PHONG)
        return corners_uv(c, 6, obj, t, cv);
    if (mode != SL_SHADE_GOURAUD)
        return corners_uv(c, 0, obj, t, cv);
    *side_offset = two ? per_side : 0;
    return corners_uv(c, per_side * (two ? 2 : 1), obj, t, cv);
}

/* Makes the set-up triangle counter-clockwise as sl_raster_triangle does. */
static void orient(sl_setup *s, int order[3])
{
    order[0] = 0;
    order[1] = 1;
    order[2] = 2;
    if (s->back) {
        int64_t ti;
        float tf;
        int k;
        order[1] = 2;
        order[2] = 1;
        ti = s->X[1]; s->X[1] = s->X[2]; s->X[2] = ti;
        ti = s->Y[1]; s->Y[1] = s->Y[2]; s->Y[2] = ti;
        for (k = 0; k < 4; k++) {
            float *a = k == 0 ? s->wx : k == 1 ? s->wy : k == 2 ? s->wz : s->iw;
            tf = a[1]; a[1] = a[2]; a[2] = tf;
        }
    }
}

/* Whether the walk of raster.c covers column x of GL row `row`; *xl gets
 * the first column of that row's span. */
static int span_covers(const probe_ctx *c, const sl_setup *s, int *xl)
{
    int64_t Y = (int64_t)c->row * SL_SUBPIXEL, lo = 0, hi = c->scene->width - 1;
    int64_t ymin = s->Y[0], ymax = s->Y[0];
    int i;
    for (i = 1; i < 3; i++) {
        ymin = s->Y[i] < ymin ? s->Y[i] : ymin;
        ymax = s->Y[i] > ymax ? s->Y[i] : ymax;
    }
    if (c->row < -sl_floor_div(-ymin, SL_SUBPIXEL) || c->row > sl_floor_div(ymax, SL_SUBPIXEL))
        return 0;
    for (i = 0; i < 3; i++) {
        int j = (i + 1) % 3;
        int64_t A = s->Y[i] - s->Y[j], dx = s->X[j] - s->X[i], dy = s->Y[j] - s->Y[i];
        int64_t bias = (A > 0 || (A == 0 && dx > 0)) ? 0 : 1;
        int64_t B = dx * (Y - s->Y[i]) + dy * s->X[i];
        if (A != 0) {
            int64_t f = sl_floor_div(B - bias, SL_SUBPIXEL * (A > 0 ? A : -A));
            if (A > 0 && -f > lo)
                lo = -f;
            if (A < 0 && f < hi)
                hi = f;
        } else if (B < bias) {
            return 0;
        }
    }
    *xl = (int)lo;
    return lo <= c->x && c->x <= hi;
}

/* Edge functions and fill-rule biases at the pixel centre (snapped, exact),
 * and the weights of the vertices there (from the unsnapped window
 * coordinates, which the attribute planes are set up from). */
static void weights(const probe_ctx *c, probe_frag *f)
{
    const sl_setup *s = &f->s;
    int64_t X = (int64_t)c->x * SL_SUBPIXEL, Y = (int64_t)c->row * SL_SUBPIXEL;
    double px = c->x + 0.5, py = c->row + 0.5, sum = 0.0, e[3], area = 0.0;
    int i;
    f->area2 = 0;
    for (i = 0; i < 3; i++) {
        int j = (i + 1) % 3;
        int64_t dx = s->X[j] - s->X[i], dy = s->Y[j] - s->Y[i], A = -dy;
        f->E[i] = dx * (Y - s->Y[i]) - dy * (X - s->X[i]);
        f->bias[i] = (A > 0 || (A == 0 && dx > 0)) ? 0 : 1;
        f->area2 += f->E[i];
        e[i] = ((double)s->wx[j] - s->wx[i]) * (py - s->wy[i]) -
               ((double)s->wy[j] - s->wy[i]) * (px - s->wx[i]);
        area += e[i];
    }
    for (i = 0; i < 3; i++) /* vertex i is opposite edge i+1 -> i+2 */
        f->bary[i] = area != 0.0 ? e[(i + 1) % 3] / area : 0.0;
    for (i = 0; i < 3; i++)
        sum += f->bary[i] * s->iw[i];
    for (i = 0; i < 3; i++)
        f->persp[i] = sum != 0.0 ? f->bary[i] * s->iw[i] / sum : 0.0;
}

/* Depth of the set-up (oriented) triangle at the pixel's centre, as
 * every span and row loop evaluates it (sl_plane_at_centre). */
static float depth_at(const probe_ctx *c, const sl_setup *s)
{
    sl_tri_shape g;
    sl_plane z;
    sl_tri_shape_init(&g, s->wx, s->wy);
    sl_plane_setup(&z, &g, s->wz[0], s->wz[1], s->wz[2]);
    return sl_plane_at_centre(&z, (float)c->x + 0.5f, (float)c->row + 0.5f);
}

/* One candidate: a set-up triangle (or fan piece); joins the depth test. */
static void candidate(probe_ctx *c, int obj, int t, int clipped, int piece, int npoly,
                      sl_setup *s, float *zbuf)
{
    probe_frag f;
    memset(&f, 0, sizeof f);
    f.s = *s;
    f.back = s->back;
    orient(&f.s, f.order);
    if (!span_covers(c, &f.s, &f.xl))
        return;
    f.z = depth_at(c, &f.s);
    c->nfrags++;
    if (!(f.z < *zbuf))
        return;
    *zbuf = f.z;
    c->npassed++;
    f.object = obj;
    f.triangle = t;
    f.clipped = clipped;
    f.piece = piece;
    f.npoly = npoly;
    f.side = f.back && c->r.opts.two_sided;
    weights(c, &f);
    c->hit = f;
    c->found = 1;
}

/* Every fragment of triangle t at the pixel, in the order they are drawn. */
static void triangle_fragments(probe_ctx *c, int obj, int t, float *zbuf)
{
    sl_cvert cv[3], poly[SL_MAX_CLIP_VERTS];
    const sl_cvert *in[3];
    unsigned code[3], any;
    sl_setup s;
    int k, n, off;
    corners(c, SL_SHADE_FLAT, obj, t, cv, &off);
    for (k = 0; k < 3; k++)
        code[k] = sl_clip_outcode(cv[k].clip, c->gx, c->gy);
    any = code[0] | code[1] | code[2];
    if ((code[0] & code[1] & code[2]) || (any & SL_CLIP_NONFINITE))
        return;
    if (!any) {
        if (sl_setup_triangle(&c->r, cv[0].clip, cv[1].clip, cv[2].clip, &s))
            candidate(c, obj, t, 0, 0, 3, &s, zbuf);
        return;
    }
    in[0] = &cv[0]; in[1] = &cv[1]; in[2] = &cv[2];
    n = sl_clip_triangle(in, any, 0, c->gx, c->gy, poly);
    for (k = 1; k + 1 < n; k++)
        if (sl_setup_triangle(&c->r, poly[0].clip, poly[k].clip, poly[k + 1].clip, &s))
            candidate(c, obj, t, 1, k, n, &s, zbuf);
}

/* The visible fragment's triangle with `mode`'s varyings, as drawn:
 * clipped to the same fan piece, set up and oriented; v gets the three
 * counter-clockwise vertices, *side_offset where the back side's varyings
 * start. */
static void drawn_vertices(const probe_ctx *c, sl_shading mode, sl_cvert v[3], sl_setup *s,
                           int *side_offset)
{
    const probe_frag *f = &c->hit;
    sl_cvert cv[3], poly[SL_MAX_CLIP_VERTS], fan[3];
    const sl_cvert *in[3];
    sl_renderer r = c->r;
    int nv = corners(c, mode, f->object, f->triangle, cv, side_offset), k, order[3];
    if (f->clipped) {
        unsigned any = 0;
        for (k = 0; k < 3; k++)
            any |= sl_clip_outcode(cv[k].clip, c->gx, c->gy);
        in[0] = &cv[0]; in[1] = &cv[1]; in[2] = &cv[2];
        sl_clip_triangle(in, any, nv, c->gx, c->gy, poly);
        fan[0] = poly[0];
        fan[1] = poly[f->piece];
        fan[2] = poly[f->piece + 1];
    } else {
        memcpy(fan, cv, sizeof fan);
    }
    sl_setup_triangle(&r, fan[0].clip, fan[1].clip, fan[2].clip, s);
    orient(s, order);
    for (k = 0; k < 3; k++)
        v[k] = fan[order[k]];
}

/* Flat colour of one side (vertex.c, flat_color). */
static sl_vec3 flat_color(const probe_ctx *c, probe_shade *o)
{
    const probe_frag *f = &c->hit;
    const sl_mesh *m = &c->scene->objects[f->object].mesh;
    const sl_xvertex *xv[3];
    sl_terms t;
    int k;
    for (k = 0; k < 3; k++)
        xv[k] = &c->xv[f->object][m->tri[3 * f->triangle + k]];
    if (c->r.opts.lighting == SL_LIGHTING_GL) {
        o->face_N = xv[2]->n;
        o->face_P = xv[2]->eye;
    } else {
        o->face_N = sl_v3_normalize(sl_v3_cross(sl_v3_sub(xv[1]->eye, xv[0]->eye),
                                                sl_v3_sub(xv[2]->eye, xv[0]->eye)));
        o->face_P = sl_v3_scale(sl_v3_add(sl_v3_add(xv[0]->eye, xv[1]->eye), xv[2]->eye),
                                1.0f / 3.0f);
    }
    if (f->side)
        o->face_N = sl_v3_neg(o->face_N);
    sl_illuminate(&c->r.env, o->mat, o->face_P, o->face_N, &t);
    if (o->tex && c->r.opts.separate_specular) /* GL_MODULATE: the primary times the texel */
        return sl_v3_add(sl_v3_mul(sl_terms_primary(&t), o->texel), sl_terms_secondary(&t));
    if (o->tex)
        return sl_v3_mul(sl_terms_color(&t, 0), o->texel);
    return sl_terms_color(&t, c->r.opts.separate_specular);
}

/* Map m's texel at the pixel (shade_tex.c, texel_at); white without it. */
static sl_vec3 probe_texel(const probe_ctx *c, const sl_texmap *m, const probe_shade *o, float *lambda)
{
    sl_tex_filter f = (sl_tex_filter)c->r.opts.filter;
    float l = 0.0f;
    if (!m->tex)
        return sl_v3(1.0f, 1.0f, 1.0f);
    if (f == SL_FILTER_TRILINEAR)
        l = sl_texmap_lod(m, o->duv[0], o->duv[1], o->duv[2], o->duv[3]);
    if (lambda)
        *lambda = l;
    return sl_texmap_sample(m, f, o->uv[0], o->uv[1], l);
}

/* The texture coordinates at the pixel and their derivatives (shade_tex.c):
 * u = (u/w) / (1/w), du/dx = (d(u/w)/dx - u d(1/w)/dx) / (1/w). */
static void probe_uv(const probe_ctx *c, probe_shade *o, const sl_plane *w, const sl_plane uvp[2])
{
    float y = (float)c->row + 0.5f, xc = (float)c->x + 0.5f, inv = 1.0f / o->w;
    int k;
    for (k = 0; k < 2; k++) {
        o->uv[k] = ((uvp[k].a0 + uvp[k].dy * y) + uvp[k].dx * xc) * inv;
        o->duv[k] = (uvp[k].dx - o->uv[k] * w->dx) * inv;
        o->duv[2 + k] = (uvp[k].dy - o->uv[k] * w->dy) * inv;
    }
    o->texel = probe_texel(c, &o->mat->map_kd, o, &o->lambda);
}

/* The colour from the interpolants (raster_rows.c, gouraud_at, and
 * shade.c, span_phong): a = (a/w) / (1/w). */
static sl_vec3 fragment_color(const probe_ctx *c, probe_shade *o)
{
    float inv = 1.0f / o->w, sign = c->hit.side ? -1.0f : 1.0f;
    sl_vec3 a = sl_v3(o->q[0] * inv, o->q[1] * inv, o->q[2] * inv);
    sl_terms t;
    if (o->mode == SL_SHADE_GOURAUD) {
        sl_vec3 T = o->tex ? o->texel : sl_v3(1.0f, 1.0f, 1.0f);
        if (c->r.opts.separate_specular) { /* clamp(primary) (x texel) + clamp(secondary) */
            sl_vec3 p = sl_v3_clamp01(a);
            return sl_v3_add(o->tex ? sl_v3_mul(p, T) : p,
                             sl_v3_clamp01(sl_v3(o->q[3] * inv, o->q[4] * inv, o->q[5] * inv)));
        }
        return o->tex ? sl_v3_mul(a, T) : a;
    }
    o->P = a;
    o->N = sl_v3(o->q[3] * inv * sign, o->q[4] * inv * sign, o->q[5] * inv * sign);
    if (o->tex) { /* Kd, Ka (map_Ka's, else map_Kd's texel) and Ks times the texels */
        sl_material mm = *o->mat;
        mm.kd = sl_v3_mul(o->mat->kd, o->texel);
        mm.ka = sl_v3_mul(o->mat->ka, o->mat->map_ka.tex ? probe_texel(c, &o->mat->map_ka, o, NULL)
                                                          : o->texel);
        mm.ks = o->mat->map_ks.tex ? sl_v3_mul(o->mat->ks, probe_texel(c, &o->mat->map_ks, o, NULL))
                                   : o->mat->ks;
        sl_illuminate(&c->r.env, &mm, o->P, o->N, &t);
    } else {
        sl_illuminate(&c->r.env, o->mat, o->P, o->N, &t);
    }
    return sl_terms_color(&t, c->r.opts.separate_specular);
}

/* Shades the visible fragment with `mode` as the span loop would. */
static void shade_method(probe_ctx *c, sl_shading mode, probe_shade *o)
{
    const probe_frag *f = &c->hit;
    sl_cvert v[3];
    sl_setup s;
    sl_tri_shape g;
    sl_plane w, q;
    float y = (float)c->row + 0.5f, iw[3];
    int off, k, i, affine = c->r.opts.interp == SL_INTERP_AFFINE;
    int sep = c->r.opts.separate_specular != 0;
    memset(o, 0, sizeof *o);
    o->mode = mode;
    o->mat = probe_material(c, f->object, f->triangle, f->side);
    drawn_vertices(c, mode, v, &s, &off);
    o->nvary = mode == SL_SHADE_GOURAUD ? (sep ? 6 : 3) : mode == SL_SHADE_PHONG ? 6 : 0;
    sl_tri_shape_init(&g, s.wx, s.wy);
    for (i = 0; i < 3; i++)
        iw[i] = affine ? 1.0f : s.iw[i];
    sl_plane_setup(&w, &g, iw[0], iw[1], iw[2]);
    for (k = 0; k < o->nvary; k++) {
        float a[3];
        int first = f->side ? off : 0;
        for (i = 0; i < 3; i++) {
            o->vert[i][k] = v[i].v[first + k];
            a[i] = v[i].v[first + k] * iw[i];
        }
        sl_plane_setup(&q, &g, a[0], a[1], a[2]);
        /* at the pixel's centre (raster_rows.c, shade.c's span_phong) */
        o->q[k] = sl_plane_at_centre(&q, (float)c->x + 0.5f, y);
    }
    o->w = sl_plane_at_centre(&w, (float)c->x + 0.5f, y);
    o->tex = textured(c, f->object, f->triangle);
    if (o->tex) { /* u v after the other varyings of both sides */
        sl_plane uvp[2];
        int at = mode == SL_SHADE_GOURAUD ? (sep ? 6 : 3) * (c->r.opts.two_sided ? 2 : 1)
               : mode == SL_SHADE_PHONG ? 6 : 0;
        for (k = 0; k < 2; k++)
            sl_plane_setup(&uvp[k], &g, v[0].v[at + k] * iw[0], v[1].v[at + k] * iw[1],
                           v[2].v[at + k] * iw[2]);
        probe_uv(c, o, &w, uvp);
    }
    o->color = mode == SL_SHADE_FLAT ? flat_color(c, o) : fragment_color(c, o);
    o->rgb[0] = sl_unorm8(o->color.x);
    o->rgb[1] = sl_unorm8(o->color.y);
    o->rgb[2] = sl_unorm8(o->color.z);
}

/* Draws the scene with `opts` into the one-row band of the pixel, and
 * returns its colour there; with xv, each object gets its own scratch
 * buffer, left holding its transformed vertices. */
static int render_row(probe_ctx *c, const sl_render_opts *opts, sl_xvertex **xv,
                      uint8_t rgb[3])
{
    const sl_scene *s = c->scene;
    size_t W = (size_t)s->width;
    uint8_t *band = malloc(3 * W);
    float *depth = malloc(W * sizeof *depth);
    sl_framebuffer fb;
    sl_renderer r;
    sl_error err;
    int i, rc = 0;
    if (!band || !depth) {
        fprintf(stderr, "%s: out of memory\n", s->path);
        rc = EXIT_BAD_INPUT;
        goto done;
    }
    sl_framebuffer_init(&fb, s->width, s->height, band, depth);
    fb.y0 = c->y;
    fb.height = 1;
    sl_framebuffer_clear(&fb, s->background);
    sl_renderer_init(&r, &fb, &s->camera, s->lights, s->nlights, s->global_ambient, opts);
    for (i = 0; i < s->nobjects && !rc; i++) {
        const sl_object *o = &s->objects[i];
        const sl_material *front = o->material >= 0 ? &s->materials[o->material] : NULL;
        const sl_material *back = o->back_material >= 0 ? &s->materials[o->back_material] : NULL;
        if (xv) {
            sl_renderer_set_scratch(&r, xv[i], sl_scratch_bytes_for(o->mesh.nverts));
            r.full_records = 1; /* the probe reads the records back */
        }
        if (sl_draw_mesh(&r, &o->mesh, &o->model, front, back, &err) != SL_OK) {
            cli_print_error(&err);
            rc = EXIT_BAD_INPUT;
        }
    }
    memcpy(rgb, band + 3 * (size_t)c->x, 3);
done:
    free(band);
    free(depth);
    return rc;
}

static int transform_all(probe_ctx *c)
{
    const sl_scene *s = c->scene;
    int i;
    c->xv = calloc((size_t)(s->nobjects > 0 ? s->nobjects : 1), sizeof *c->xv);
    for (i = 0; c->xv && i < s->nobjects; i++) {
        size_t n = sl_scratch_bytes_for(s->objects[i].mesh.nverts);
        if (!(c->xv[i] = malloc(n ? n : sizeof(sl_xvertex)))) {
            fprintf(stderr, "%s: out of memory\n", s->path);
            return EXIT_BAD_INPUT;
        }
    }
    if (!c->xv) {
        fprintf(stderr, "%s: out of memory\n", s->path);
        return EXIT_BAD_INPUT;
    }
    return render_row(c, &s->opts, c->xv, c->rendered);
}

int probe_run(probe_ctx *c, const sl_scene *s, int x, int y)
{
    float zbuf = 1.0f; /* the cleared depth */
    int i, t, rc;
    memset(c, 0, sizeof *c);
    c->scene = s;
    c->x = x;
    c->y = y;
    c->row = s->height - 1 - y;
    sl_framebuffer_init(&c->fb, s->width, s->height, NULL, NULL);
    sl_renderer_init(&c->r, &c->fb, &s->camera, s->lights, s->nlights, s->global_ambient,
                     &s->opts);
    c->gx = SL_GUARD_BAND / (0.5f * (float)s->width);
    c->gy = SL_GUARD_BAND / (0.5f * (float)s->height);
    if ((rc = transform_all(c)) != 0)
        return rc;
    for (i = 0; i < s->nobjects; i++)
        for (t = 0; t < s->objects[i].mesh.ntris; t++)
            triangle_fragments(c, i, t, &zbuf);
    if (c->found)
        shade_method(c, (int)s->opts.shading < PROBE_METHODS ? s->opts.shading : SL_SHADE_PHONG,
                     &c->shade);
    return 0;
}

void probe_row_of(const probe_ctx *c, probe_row *row)
{
    const sl_scene *s = c->scene;
    int i;
    memset(row, 0, sizeof *row);
    row->mode = s->opts.shading;
    for (i = 0; i < s->nobjects; i++)
        row->triangles += s->objects[i].mesh.ntris;
    memcpy(row->render, c->rendered, 3);
    row->retraced = (int)row->mode < PROBE_METHODS;
    if (c->found) {
        memcpy(row->probe, c->shade.rgb, 3);
    } else {
        row->probe[0] = sl_unorm8(s->background.x);
        row->probe[1] = sl_unorm8(s->background.y);
        row->probe[2] = sl_unorm8(s->background.z);
    }
}

void probe_release(probe_ctx *c)
{
    int i;
    if (c->xv && c->scene)
        for (i = 0; i < c->scene->nobjects; i++)
            free(c->xv[i]);
    free(c->xv);
    c->xv = NULL;
}
