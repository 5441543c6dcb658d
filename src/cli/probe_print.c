/* probe_print.c — prints what probe_find.c worked out for one pixel.
 *
 * Sections: the pixel and options; coverage (the triangle hit, its window
 * coordinates, edge functions, weights, depth); the chosen method step by
 * step, in the textbook's names (N, L, V, R, H, Ka*Ia, Kd*IL*(N.L),
 * Ks*Is*(R.V)^n per light, the clamped sum, the 8-bit value); then the
 * pixel under flat, Gouraud and Phong side by side with what `scanlit
 * render` writes there and the ground truth.  Vectors are eye space.
 */
#include <stdio.h>
#include <string.h>
#include "probe.h"

static const char *const method_title[PROBE_METHODS] = {
    "flat: lit once per face",
    "gouraud: lit at the vertices, the colour interpolated",
    "phong: position and normal interpolated, lit per fragment",
};

static void pv(const char *fmt_label, sl_vec3 v)
{
    printf("%s(%.6f, %.6f, %.6f)\n", fmt_label, (double)v.x, (double)v.y, (double)v.z);
}

static void pd(const char *label, const double *v)
{
    printf("%s(%.6f, %.6f, %.6f)\n", label, v[0], v[1], v[2]);
}

static const char *form_name(const probe_ctx *c)
{
    return c->r.env.form == SL_SPECULAR_REFLECT ? "R.V" : "N.H";
}

/* One light's share at P with normal N, every working value. */
static void print_light(const probe_ctx *c, int i, const sl_material *m, sl_vec3 P, sl_vec3 N,
                        sl_terms *acc, const char *ind)
{
    const sl_eye_light *l = &c->r.env.light[i];
    sl_light_detail d;
    const char *b = form_name(c);
    float n = c->r.env.gl_shininess ? sl_clampf(m->n, 0.0f, 128.0f) : m->n;
    sl_illuminate_light(&c->r.env, i, m, P, N, &d, acc);
    printf("%slight %d: %s ", ind, i, l->directional ? "directional, towards" : "point at eye-space");
    pv("", l->pos);
    printf("%s  L = ", ind);
    pv("", d.L);
    printf("%s  N.L = %.6f\n", ind, (double)d.NdotL);
    if (d.NdotL > 0.0f) {
        if (c->r.env.form == SL_SPECULAR_REFLECT) {
            printf("%s  R = 2(N.L)N - L = ", ind);
            pv("", d.R);
        } else {
            printf("%s  H = (L+V)/|L+V| = ", ind);
            pv("", d.H);
        }
        printf("%s  %s = %.6f   max(%s,0)^n = %.6g   (n = %g)\n", ind, b, (double)d.spec_base, b,
               (double)sl_spec_pow(d.spec_base, n), (double)n);
    } else {
        printf("%s  N.L <= 0: no diffuse, no highlight (f = 0)\n", ind);
    }
    if (d.att != 1.0f || d.spot != 1.0f)
        printf("%s  attenuation %.6g, spot %.6g (both scale every term)\n", ind, (double)d.att,
               (double)d.spot);
    printf("%s  Ka*Ia          = ", ind);
    pv("", d.ambient);
    printf("%s  Kd*IL*(N.L)    = ", ind);
    pv("", d.diffuse);
    printf("%s  Ks*Is*(%s)^n  = ", ind, b);
    pv("", d.specular);
}

/* The equation at P with normal N, light by light; returns the clamped
 * colour as the span loop forms it. */
static sl_vec3 print_lighting(const probe_ctx *c, const sl_material *m, sl_vec3 P, sl_vec3 N,
                              const char *ind)
{
    sl_terms acc, check;
    sl_vec3 sum, col;
    int i;
    printf("%smaterial %s: Ka ", ind, m->name);
    pv("", m->ka);
    printf("%s  Kd ", ind);
    pv("", m->kd);
    printf("%s  Ks ", ind);
    printf("(%.6f, %.6f, %.6f)  n %g\n", (double)m->ks.x, (double)m->ks.y, (double)m->ks.z,
           (double)m->n);
    printf("%sV = %s", ind, c->r.env.viewer == SL_VIEWER_INFINITE ? "(0,0,1) (infinite viewer) = "
                                                                 : "normalize(-P) = ");
    pv("", c->r.env.viewer == SL_VIEWER_INFINITE ? sl_v3(0, 0, 1) : sl_v3_normalize(sl_v3_neg(P)));
    acc.emission = m->ke;
    acc.ambient = sl_v3_mul(m->ka, c->r.env.global_ambient);
    acc.diffuse = acc.specular = sl_v3(0.0f, 0.0f, 0.0f);
    printf("%semission Ke      = ", ind);
    pv("", acc.emission);
    printf("%sglobal Ka*Ig     = ", ind);
    pv("", acc.ambient);
    for (i = 0; i < c->r.env.nlights; i++)
        print_light(c, i, m, P, N, &acc, ind);
    sl_illuminate(&c->r.env, m, P, N, &check);
    if (memcmp(&check, &acc, sizeof acc) != 0)
        printf("%swarning: the lights summed one by one differ from sl_illuminate\n", ind);
    sum = sl_v3_add(sl_v3_add(acc.emission, acc.ambient), sl_v3_add(acc.diffuse, acc.specular));
    printf("%ssum of terms     = ", ind);
    pv("", sum);
    col = sl_terms_color(&acc, c->r.opts.separate_specular);
    if (c->r.opts.separate_specular)
        printf("%sclamp(Ke+amb+diff) + clamp(spec) = ", ind);
    else
        printf("%sclamped to [0,1] = ", ind);
    pv("", col);
    return col;
}

static void print_8bit(sl_vec3 col, const uint8_t rgb[3])
{
    printf("  colour handed to the framebuffer = ");
    pv("", col);
    printf("  8-bit = round(255 * clamp(c)) = %d %d %d\n", rgb[0], rgb[1], rgb[2]);
}

static void print_header(const probe_ctx *c, sl_shading chosen)
{
    const sl_scene *s = c->scene;
    const sl_render_opts *o = &c->r.opts;
    printf("scanlit probe: %s, pixel (%d, %d) of %dx%d, row 0 at the top\n", s->path, c->x, c->y,
           s->width, s->height);
    printf("  GL window point (%.1f, %.1f), y up: pixel centres at half-integers\n",
           c->x + 0.5, c->row + 0.5);
    printf("  method %s; specular %s, viewer %s, lighting %s, interpolation %s, cull %s%s%s\n",
           sl_shading_name(chosen), c->r.env.form == SL_SPECULAR_REFLECT ? "reflect" : "halfway",
           c->r.env.viewer == SL_VIEWER_LOCAL ? "local" : "infinite",
           o->lighting == SL_LIGHTING_GL ? "gl" : "textbook",
           o->interp == SL_INTERP_AFFINE ? "affine" : "perspective", o->cull_back ? "back" : "none",
           o->two_sided ? ", two-sided" : "", o->separate_specular ? ", separate specular" : "");
}

static void print_coverage(const probe_ctx *c)
{
    const probe_frag *f = &c->hit;
    const sl_object *o = &c->scene->objects[f->object];
    const char *kind = sl_object_kind_name(o->kind);
    int k;
    printf("\n== coverage\n");
    printf("fragments at this pixel: %ld; %ld passed the depth test \"less\" when drawn; "
           "the last to pass is visible\n", c->nfrags, c->npassed);
    printf("hit: object %d (%s, scene line %d), triangle %d of %d, %s face%s\n", f->object,
           kind ? kind : "?", o->line, f->triangle, o->mesh.ntris,
           f->back ? "back" : "front", f->side ? ", lit as the back side" : "");
    if (f->clipped)
        printf("  clipped: fan piece %d of a %d-vertex polygon (vertices made by clipping "
               "interpolate their attributes)\n", f->piece, f->npoly);
    printf("  vertices, counter-clockwise on screen: window x, y, depth z, 1/w; snapped X, Y "
           "(1/256 px from the pixel centre at the origin)\n");
    for (k = 0; k < 3; k++) {
        char id[32] = "made by clipping";
        if (!f->clipped)
            snprintf(id, sizeof id, "mesh vertex %u",
                     (unsigned)o->mesh.tri[3 * f->triangle + f->order[k]]);
        printf("  v%d  %12.6f %12.6f %10.7f %10.7f   %8lld %8lld   %s\n", k,
               (double)f->s.wx[k], (double)f->s.wy[k], (double)f->s.wz[k], (double)f->s.iw[k],
               (long long)f->s.X[k], (long long)f->s.Y[k], id);
    }
    printf("  edge functions at the pixel centre, E = (bx-ax)(Y-ay) - (by-ay)(X-ax); inside when "
           "E >= bias (left and bottom edges own their pixels: bias 0)\n");
    for (k = 0; k < 3; k++)
        printf("  E(v%d->v%d) = %lld   bias %lld\n", k, (k + 1) % 3, (long long)f->E[k],
               (long long)f->bias[k]);
    printf("  twice the area 2A = E(v0->v1) + E(v1->v2) + E(v2->v0) = %lld\n", (long long)f->area2);
    printf("  barycentric (screen) b = (%.6f, %.6f, %.6f)   b_k = E(opposite edge) / 2A, "
           "unsnapped\n", f->bary[0], f->bary[1], f->bary[2]);
    printf("  perspective-correct  p = (%.6f, %.6f, %.6f)   p_k = (b_k/w_k) / sum_j (b_j/w_j)\n",
           f->persp[0], f->persp[1], f->persp[2]);
    printf("  depth z = %.7f (the span starts at column %d; z = z there + (x - start) dz/dx)\n",
           (double)f->z, f->xl);
}

/* The attribute the weights give, to hold against the stepped value. */
static sl_vec3 weighted(const probe_ctx *c, const probe_shade *o, int first)
{
    double v[3] = {0, 0, 0};
    int k, i;
    for (k = 0; k < 3; k++)
        for (i = 0; i < 3; i++)
            v[i] += (c->r.opts.interp == SL_INTERP_AFFINE ? c->hit.bary[k] : c->hit.persp[k]) *
                    o->vert[k][first + i];
    return sl_v3((float)v[0], (float)v[1], (float)v[2]);
}

static void print_phong(const probe_ctx *c, const probe_shade *o)
{
    int k;
    for (k = 0; k < 3; k++) {
        printf("  v%d  P = (%.6f, %.6f, %.6f)   N = ", k, (double)o->vert[k][0],
               (double)o->vert[k][1], (double)o->vert[k][2]);
        pv("", sl_v3(o->vert[k][3], o->vert[k][4], o->vert[k][5]));
    }
    printf("  interpolated P = ");
    pv("", o->P);
    printf("  interpolated N = (%.6f, %.6f, %.6f)   |N| = %.6f   (before normalization%s)\n",
           (double)o->N.x, (double)o->N.y, (double)o->N.z, (double)sl_v3_length(o->N),
           c->hit.side ? "; negated for the back side" : "");
    printf("    (from the weights: P ");
    pv("", weighted(c, o, 0));
    printf("     N ");
    pv("", weighted(c, o, 3));
    printf("    the span loop steps P/w, N/w and 1/w along the row and divides)\n");
    printf("  normalized N   = ");
    pv("", sl_v3_normalize(o->N));
    print_8bit(print_lighting(c, o->mat, o->P, o->N, "  "), o->rgb);
}

static void print_gouraud(const probe_ctx *c, const probe_shade *o)
{
    const probe_frag *f = &c->hit;
    const sl_mesh *m = &c->scene->objects[f->object].mesh;
    int k;
    printf("  the triangle's corners, lit by the vertex stage:\n");
    for (k = 0; k < 3; k++) {
        const sl_xvertex *x = &c->xv[f->object][m->tri[3 * f->triangle + k]];
        sl_vec3 N = f->side ? sl_v3_neg(x->n) : x->n;
        printf("  corner %d (mesh vertex %u): P = ", k, (unsigned)m->tri[3 * f->triangle + k]);
        pv("", x->eye);
        printf("    N = ");
        pv("", N);
        print_lighting(c, o->mat, x->eye, N, "    ");
    }
    printf("  colours at the drawn vertices (counter-clockwise):\n");
    for (k = 0; k < 3; k++) {
        printf("  v%d  c = ", k);
        pv("", sl_v3(o->vert[k][0], o->vert[k][1], o->vert[k][2]));
    }
    printf("  interpolated colour = ");
    pv("", sl_v3(o->q[0] / o->w, o->q[1] / o->w, o->q[2] / o->w));
    printf("    (from the weights: ");
    pv("", weighted(c, o, 0));
    printf("    the span loop takes c/w and 1/w at the column, start + (x - start) d/dx, and divides)\n");
    if (c->r.opts.separate_specular)
        printf("  separate specular: clamp(colour) + clamp(specular), each interpolated apart\n");
    print_8bit(o->color, o->rgb);
}

static void print_flat(const probe_ctx *c, const probe_shade *o)
{
    if (c->r.opts.lighting == SL_LIGHTING_GL)
        printf("  GL lighting: the colour lit at the triangle's last vertex (the provoking "
               "vertex)\n  P = ");
    else
        printf("  textbook: the face lit at its centroid with its geometric normal\n"
               "  centroid P = (P0+P1+P2)/3 = ");
    pv("", o->face_P);
    printf("  N = %s", c->r.opts.lighting == SL_LIGHTING_GL ? "" : "normalize((P1-P0) x (P2-P0)) = ");
    pv("", o->face_N);
    print_lighting(c, o->mat, o->face_P, o->face_N, "  ");
    print_8bit(o->color, o->rgb);
}

static void print_truth_sample(const char *what, const sl_truth_sample *t, const probe_ctx *c)
{
    int i;
    if (!t->hit) {
        printf("%s: background %d %d %d (the ray misses)\n", what, t->rgb[0], t->rgb[1], t->rgb[2]);
        return;
    }
    printf("%s: object %d, depth %.6f, %d %d %d\n", what, t->object, t->depth, t->rgb[0],
           t->rgb[1], t->rgb[2]);
    pd("  P = ", t->P);
    pd("  N = ", t->N);
    for (i = 0; i < t->nlights; i++) {
        printf("  light %d: N.L = %.6f   %s = %.6f\n", i, t->light[i].NdotL, form_name(c),
               t->light[i].spec_base);
        pd("    Kd*IL*(N.L)   = ", t->light[i].diffuse);
        pd("    Ks*Is*(.)^n   = ", t->light[i].specular);
    }
    pd("  ambient  = ", t->ambient);
    pd("  diffuse  = ", t->diffuse);
    pd("  specular = ", t->specular);
    pd("  clamped  = ", t->color);
}

/* The texture at the pixel: coordinates, their derivatives, the level and
 * the texel, and how it enters the colour (shade_tex.c). */
static void print_texture(const probe_ctx *c, const probe_shade *o, sl_shading m)
{
    static const char *const filters[3] = {"trilinear", "bilinear", "nearest"};
    const sl_texmap *kd = &o->mat->map_kd;
    int f = c->r.opts.filter >= 0 && c->r.opts.filter <= 2 ? c->r.opts.filter : 0;
    printf("\n== texture (%s, %s)\n", filters[f],
           c->r.opts.interp == SL_INTERP_AFFINE ? "u, v screen-linear" : "u/w and v/w over 1/w");
    printf("  (u, v) = (%.6f, %.6f)   du/dx %.6g dv/dx %.6g du/dy %.6g dv/dy %.6g\n", o->uv[0],
           o->uv[1], o->duv[0], o->duv[1], o->duv[2], o->duv[3]);
    if (kd->tex) {
        printf("  map_Kd %dx%d, %d levels, -s %g %g -o %g %g, %s: (s, t) = (%.6f, %.6f)\n",
               kd->tex->width[0], kd->tex->height[0], kd->tex->levels, kd->scale[0],
               kd->scale[1], kd->offset[0], kd->offset[1], kd->clamp ? "clamped" : "repeated",
               o->uv[0] * kd->scale[0] + kd->offset[0], o->uv[1] * kd->scale[1] + kd->offset[1]);
        if (f == 0)
            printf("  lambda = log2 rho = %.4f: %s\n", o->lambda, o->lambda > 0.0f
                   ? "minified, levels floor(lambda) and the next blended" : "magnified, level 0");
        pv("  texel = ", o->texel);
    }
    if (m == SL_SHADE_PHONG)
        printf("  Kd and Ka multiplied by map_Kd's texel (Ka by map_Ka's%s), before lighting\n",
               o->mat->map_ks.tex ? "; Ks by map_Ks's" : "");
    else
        printf("  the lit colour multiplied by the texel%s (GL_MODULATE)\n",
               c->r.opts.separate_specular ? ", the separate specular added after" : "");
}

static void print_truth(const probe_ctx *c)
{
    static const char *const names[2] = {"truth (analytic)", "truth (mesh, double)"};
    int mode;
    for (mode = 0; mode < 2; mode++) {
        sl_truth_sample t;
        sl_error err;
        if (!sl_truth_available(c->scene, (sl_truth_mode)mode, &err) ||
            sl_truth_pixel(c->scene, (sl_truth_mode)mode, c->x, c->y, &t, &err) != SL_OK) {
            printf("%s: none (%s)\n", names[mode], err.msg);
            continue;
        }
        print_truth_sample(names[mode], &t, c);
    }
}

static void print_table(const probe_ctx *c, const probe_row *rows, int nrows)
{
    int i;
    printf("\n== the pixel under each method\n");
    printf("  method      probe         scanlit render   triangles (each method built on its own)\n");
    for (i = 0; i < nrows; i++) {
        const probe_row *w = &rows[i];
        if (w->retraced)
            printf("  %-9s %3d %3d %3d     %3d %3d %3d      %ld%s\n", sl_shading_name(w->mode),
                   w->probe[0], w->probe[1], w->probe[2], w->render[0], w->render[1], w->render[2],
                   w->triangles, memcmp(w->probe, w->render, 3) ? "   DIFFERENT" : "");
        else
            printf("  %-9s   (not retraced)  %3d %3d %3d      %ld\n", sl_shading_name(w->mode),
                   w->render[0], w->render[1], w->render[2], w->triangles);
    }
    printf("\n");
    print_truth(c);
}

void probe_print(const probe_ctx *c, const probe_row *rows, int nrows)
{
    sl_shading chosen = c->scene->opts.shading;
    int m = (int)chosen < PROBE_METHODS ? (int)chosen : SL_SHADE_PHONG;
    print_header(c, chosen);
    if (!c->found) {
        sl_vec3 bg = c->scene->background;
        printf("\n== coverage\nno triangle covers this pixel (%ld fragments): the background ",
               c->nfrags);
        pv("", bg);
    } else {
        print_coverage(c);
        printf("\n== %s\n", method_title[m]);
        if (m != (int)chosen)
            printf("  (%s is not retraced here; its reference, Phong, is, on the same mesh)\n",
                   sl_shading_name(chosen));
        if (m == SL_SHADE_PHONG)
            print_phong(c, &c->shade);
        else if (m == SL_SHADE_GOURAUD)
            print_gouraud(c, &c->shade);
        else
            print_flat(c, &c->shade);
        if (c->shade.tex)
            print_texture(c, &c->shade, (sl_shading)m);
    }
    print_table(c, rows, nrows);
}
