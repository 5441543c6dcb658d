/* tess_error.c — how wrong one triangle of a procedural shape looks.
 *
 * The estimate compares, at a few points of the triangle, what the renderer
 * draws there with what the exact surface shows along the same ray:
 *
 *  - the mesh's colour at barycentric weights b: flat, one colour a face (lit
 *    as the renderer lights it: the face normal at the centroid, or vertex
 *    2 under GL lighting); Gouraud, sum b_i I(P_i, N_i); Phong and its fast
 *    variants, I(sum b_i P_i, normalize(sum b_i N_i));
 *  - the truth: the ray from the eye through the mesh point, carried on to
 *    the exact surface by Newton steps on the surface's distance function,
 *    lit there with the exact normal.
 *
 * Both go through sl_illuminate with the render's lights, specular form,
 * viewer and lighting model, so the estimate knows about local lights and
 * viewers, highlights and grazing light.  The squared difference in 8-bit
 * steps, averaged over the points, times the pixels the triangle covers, is
 * its share of the image's squared error.  A triangle where the surface
 * turns away from the eye (a contour, inner ones of a torus included)
 * reports instead how far, in pixels, its points lie from the exact surface
 * on screen: the sag of its edges against the true outline.
 */
#include <math.h>
#include <string.h>
#include "tess_auto.h"

#define MAX_K 12       /* sample grid: k subdivisions a side, 2..MAX_K */
#define SAMPLE_PX 6.0  /* about one sample every SAMPLE_PX pixels */

void tess_view_init(tess_view *v, const sl_scene *s, const sl_object *o)
{
    sl_render_opts eff = sl_render_opts_effective(&s->opts);
    sl_mat4 view = sl_camera_view(&s->camera), inv;
    sl_mat4 proj = sl_camera_projection(&s->camera, s->width, s->height);
    sl_vec3 e;
    memset(v, 0, sizeof *v);
    v->kind = o->kind;
    v->R = o->radius;
    v->r = o->minor_radius;
    v->mv = sl_mat4_mul(&view, &o->model);
    v->nm = sl_mat4_normal_matrix(&v->mv);
    v->mvp = sl_mat4_mul(&proj, &v->mv);
    e = sl_mat4_inverse(&o->model, &inv) ? sl_mat4_mul_point(&inv, s->camera.eye) : s->camera.eye;
    v->eye[0] = e.x;
    v->eye[1] = e.y;
    v->eye[2] = e.z;
    sl_lighting_prepare(&v->env, s->lights, s->nlights, &view, s->global_ambient, eff.specular,
                        s->opts.viewer);
    v->env.gl_shininess = v->gl = s->opts.lighting == SL_LIGHTING_GL;
    v->front = o->material >= 0 && o->material < s->nmaterials ? s->materials[o->material]
                                                               : sl_material_default();
    v->back = o->back_material >= 0 && o->back_material < s->nmaterials
                  ? s->materials[o->back_material] : v->front;
    v->mode = s->opts.shading;
    v->sep = s->opts.separate_specular;
    v->cull_back = s->opts.cull_back;
    v->two_sided = s->opts.two_sided;
    v->width = s->width;
    v->height = s->height;
    v->znear = s->camera.znear;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Sphere: q = R p/|p|.  Torus: the tube's centre circle point c = R (x, 0,
 * z)/|(x, z)|, q = c + r (p - c)/|p - c|.  Plane: q = (x, 0, z). */
void tess_surface_project(const tess_view *v, const double p[3], double q[3], double n[3])
{
    double len, c[3] = {0.0, 0.0, 0.0};
    int k;
    if (v->kind == SL_OBJ_PLANE) {
        q[0] = p[0], q[1] = 0.0, q[2] = p[2];
        n[0] = 0.0, n[1] = 1.0, n[2] = 0.0;
        return;
    }
    if (v->kind == SL_OBJ_TORUS) {
        double d = sqrt(p[0] * p[0] + p[2] * p[2]);
        c[0] = d > 0.0 ? v->R * p[0] / d : v->R;
        c[2] = d > 0.0 ? v->R * p[2] / d : 0.0;
    }
    for (k = 0; k < 3; k++)
        n[k] = p[k] - c[k];
    len = sqrt(dot3(n, n));
    if (!(len > 0.0)) {
        n[0] = 0.0, n[1] = 1.0, n[2] = 0.0;
        len = 1.0;
    } else {
        n[0] /= len, n[1] /= len, n[2] /= len;
    }
    for (k = 0; k < 3; k++)
        q[k] = c[k] + (v->kind == SL_OBJ_TORUS ? v->r : v->R) * n[k];
}

/* Signed distance to the surface (the plane's: its height), and its gradient. */
static double surface_distance(const tess_view *v, const double p[3], double g[3])
{
    double q[3], d[3];
    tess_surface_project(v, p, q, g);
    d[0] = p[0] - q[0], d[1] = p[1] - q[1], d[2] = p[2] - q[2];
    return dot3(d, g);
}

/* The exact surface along the ray from the eye through p (object space),
 * near p: Newton on f(t) = distance(eye + t (p - eye)) from t = 1.  0 when it
 * does not settle (the ray passes the outline). */
static int ray_hit(const tess_view *v, const double p[3], double q[3], double n[3])
{
    double d[3], x[3], t = 1.0, f = 1.0, scale = v->kind == SL_OBJ_PLANE ? 1.0 : v->R;
    int it, k;
    for (k = 0; k < 3; k++)
        d[k] = p[k] - v->eye[k];
    for (it = 0; it < 8; it++) {
        double slope;
        for (k = 0; k < 3; k++)
            x[k] = v->eye[k] + t * d[k];
        f = surface_distance(v, x, n);
        slope = dot3(n, d);
        if (fabs(f) <= 1e-9 * scale)
            break;
        if (!(fabs(slope) > 1e-12 * scale))
            return 0;
        t -= f / slope;
        if (!(t > 0.5 && t < 2.0))
            return 0;
    }
    if (!(fabs(f) <= 1e-6 * scale))
        return 0;
    tess_surface_project(v, x, q, n);
    return 1;
}

/* Window position (pixels, y up) of object point p; returns w (eye depth). */
static double to_screen(const tess_view *v, const double p[3], double xy[2])
{
    sl_vec4 c = sl_mat4_mul_vec4(&v->mvp, sl_v4((float)p[0], (float)p[1], (float)p[2], 1.0f));
    double w = c.w;
    if (w > 0.0) {
        xy[0] = ((double)c.x / w + 1.0) * 0.5 * v->width;
        xy[1] = ((double)c.y / w + 1.0) * 0.5 * v->height;
    }
    return w;
}

static sl_vec3 shade(const tess_view *v, const sl_material *m, sl_vec3 P, sl_vec3 N)
{
    sl_terms t;
    sl_illuminate(&v->env, m, P, N, &t);
    return sl_terms_color(&t, v->sep);
}

static double comp(sl_vec3 a, int k)
{
    return k == 0 ? a.x : k == 1 ? a.y : a.z;
}

static sl_vec3 v3d(const double a[3])
{
    return sl_v3((float)a[0], (float)a[1], (float)a[2]);
}

/* The triangle as the renderer lights it, in eye space. */
typedef struct lit_tri {
    const sl_material *m;
    float sign;             /* -1: lit from the back with -N */
    sl_vec3 P[3], N[3];     /* eye space */
    sl_vec3 C[3];           /* Gouraud's vertex colours */
    sl_vec3 flat;
    int near;               /* the near plane cuts it: points behind it are skipped */
} lit_tri;

static void light_tri(const tess_view *v, const sl_vec3 p[3], const sl_vec3 n[3], int back,
                      lit_tri *t)
{
    int i;
    t->m = back && v->two_sided ? &v->back : &v->front;
    t->sign = back && v->two_sided ? -1.0f : 1.0f;
    for (i = 0; i < 3; i++) {
        t->P[i] = sl_mat4_mul_point(&v->mv, p[i]);
        t->N[i] = sl_v3_scale(sl_v3_normalize(sl_mat4_mul_dir(&v->nm, n[i])), t->sign);
        if (v->mode == SL_SHADE_GOURAUD)
            t->C[i] = shade(v, t->m, t->P[i], t->N[i]);
    }
    if (v->mode == SL_SHADE_FLAT) {
        sl_vec3 N = sl_v3_normalize(sl_v3_cross(sl_v3_sub(t->P[1], t->P[0]),
                                                sl_v3_sub(t->P[2], t->P[0])));
        sl_vec3 P = sl_v3_scale(sl_v3_add(sl_v3_add(t->P[0], t->P[1]), t->P[2]), 1.0f / 3.0f);
        if (v->gl) {
            N = t->N[2];
            P = t->P[2];
        } else {
            N = sl_v3_scale(N, t->sign);
        }
        t->flat = shade(v, t->m, P, N);
    }
}

/* The renderer's colour at weights b. */
static sl_vec3 mesh_color(const tess_view *v, const lit_tri *t, const float b[3])
{
    sl_vec3 P, N;
    int i;
    if (v->mode == SL_SHADE_FLAT)
        return t->flat;
    if (v->mode == SL_SHADE_GOURAUD) {
        sl_vec3 c = sl_v3(0.0f, 0.0f, 0.0f);
        for (i = 0; i < 3; i++)
            c = sl_v3_add(c, sl_v3_scale(t->C[i], b[i]));
        return c;
    }
    P = N = sl_v3(0.0f, 0.0f, 0.0f);
    for (i = 0; i < 3; i++) {
        P = sl_v3_add(P, sl_v3_scale(t->P[i], b[i]));
        N = sl_v3_add(N, sl_v3_scale(t->N[i], b[i]));
    }
    return shade(v, t->m, P, sl_v3_normalize(N));
}

/* The mean squared difference of two 8-bit values rounded from reals
 * that differ by d steps, over the reals' position between two steps:
 * with |d| = m + f (m whole, 0 <= f < 1) they differ by m + 1 with
 * chance f and by m otherwise, so (1 - f) m^2 + f (m + 1)^2; about |d|
 * for |d| < 1, d^2 for large d.  This is what an error of d costs the
 * RMSE against the 8-bit truth. */
static double rounded_sq(float d)
{
    double a = fabs((double)d), m = floor(a), f = a - m;
    return (1.0 - f) * m * m + f * (m + 1.0) * (m + 1.0);
}

/* Samples of the k-grid, corners left out (there every method is exact). */
typedef struct sampling {
    double sq;       /* sum of squared errors, per channel averaged */
    int count;       /* points on the surface */
    int off;         /* points whose ray misses the surface or meets its back */
    double sag;      /* largest on-screen distance mesh point -> surface */
} sampling;

/* The on-screen distance from mesh point pl to the surface, into s->sag. */
static void sag_at(const tess_view *v, const double pl[3], sampling *s)
{
    double q[3], nq[3], xy0[2], xy1[2];
    tess_surface_project(v, pl, q, nq);
    if (to_screen(v, pl, xy0) > 0.0 && to_screen(v, q, xy1) > 0.0) {
        double d = hypot(xy1[0] - xy0[0], xy1[1] - xy0[1]);
        s->sag = d > s->sag ? d : s->sag;
    }
}

/* One point: its sag when the triangle holds a contour or the point's ray
 * leaves the surface; its error when the triangle is lit (not culled). */
static void sample_point(const tess_view *v, const lit_tri *t, const sl_vec3 p[3],
                         const float b[3], int lit, int contour, sampling *s)
{
    double pl[3], q[3], nq[3], toe[3];
    int k;
    for (k = 0; k < 3; k++)
        pl[k] = b[0] * comp(p[0], k) + b[1] * comp(p[1], k) + b[2] * comp(p[2], k);
    if (t->near && !(to_screen(v, pl, q) >= v->znear))
        return; /* not drawn */
    if (contour)
        sag_at(v, pl, s);
    if (!lit)
        return;
    if (!ray_hit(v, pl, q, nq)) {
        s->off++;
        if (!contour)
            sag_at(v, pl, s);
        return;
    }
    for (k = 0; k < 3; k++)
        toe[k] = v->eye[k] - q[k];
    if (dot3(nq, toe) * t->sign <= 0.0 && !(v->two_sided && !v->cull_back)) {
        s->off++;
        if (!contour)
            sag_at(v, pl, s);
        return;
    }
    {
        sl_vec3 N = sl_v3_scale(sl_v3_normalize(sl_mat4_mul_dir(&v->nm, v3d(nq))), t->sign);
        sl_vec3 exact = shade(v, t->m, sl_mat4_mul_point(&v->mv, v3d(q)), N);
        sl_vec3 d = sl_v3_scale(sl_v3_sub(mesh_color(v, t, b), exact), 255.0f);
        s->sq += (rounded_sq(d.x) + rounded_sq(d.y) + rounded_sq(d.z)) / 3.0;
        s->count++;
    }
}

/* Pixels the triangle covers on screen: its window area, the part nearer
 * than the near plane cut away (Sutherland-Hodgman on w >= near), at most
 * the image's; 0 when it lies wholly outside the image or behind the near
 * plane.  *longest: its longest edge on screen, pixels; *near: 1 when the
 * near plane cuts it. */
static double screen_area(const tess_view *v, const sl_vec3 p[3], double *longest, int *near)
{
    sl_vec4 c[3], poly[4];
    double xy[4][2], a = 0.0, lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, zn = v->znear;
    int i, k, n = 0;
    for (i = 0; i < 3; i++)
        c[i] = sl_mat4_mul_vec4(&v->mvp, sl_v4(p[i].x, p[i].y, p[i].z, 1.0f));
    for (i = 0; i < 3; i++) {
        sl_vec4 a0 = c[i], b0 = c[(i + 1) % 3];
        if (a0.w >= zn)
            poly[n++] = a0;
        if ((a0.w >= zn) != (b0.w >= zn)) {
            float t = (float)((zn - a0.w) / (b0.w - a0.w));
            poly[n++] = sl_v4(a0.x + t * (b0.x - a0.x), a0.y + t * (b0.y - a0.y),
                              a0.z + t * (b0.z - a0.z), (float)zn);
        }
    }
    *near = n != 3 || c[0].w < zn || c[1].w < zn || c[2].w < zn;
    *longest = 0.0;
    if (n < 3)
        return 0.0;
    for (i = 0; i < n; i++) {
        xy[i][0] = ((double)poly[i].x / poly[i].w + 1.0) * 0.5 * v->width;
        xy[i][1] = ((double)poly[i].y / poly[i].w + 1.0) * 0.5 * v->height;
        for (k = 0; k < 2; k++) {
            lo[k] = xy[i][k] < lo[k] ? xy[i][k] : lo[k];
            hi[k] = xy[i][k] > hi[k] ? xy[i][k] : hi[k];
        }
    }
    for (i = 0; i < n; i++) {
        const double *q = xy[i], *r = xy[(i + 1) % n];
        double d = hypot(r[0] - q[0], r[1] - q[1]);
        *longest = d > *longest ? d : *longest;
        a += q[0] * r[1] - r[0] * q[1];
    }
    if (hi[0] < 0.0 || hi[1] < 0.0 || lo[0] > v->width || lo[1] > v->height)
        return 0.0;
    a = 0.5 * fabs(a);
    return a < (double)v->width * v->height ? a : (double)v->width * v->height;
}

/* 1 when the exact normals at the corners do not all face the same way
 * as the face does, seen from the eye: the triangle holds a contour. */
static int holds_contour(const tess_view *v, const sl_vec3 p[3], const sl_vec3 n[3], int back)
{
    int i, k;
    for (i = 0; i < 3; i++) {
        double s = 0.0;
        for (k = 0; k < 3; k++)
            s += comp(n[i], k) * (v->eye[k] - comp(p[i], k));
        if ((s < 0.0) != back)
            return 1;
    }
    return 0;
}

void tess_estimate_tri(const tess_view *v, const sl_vec3 p[3], const sl_vec3 n[3],
                       tess_estimate *out)
{
    sl_vec3 f = sl_v3_cross(sl_v3_sub(p[1], p[0]), sl_v3_sub(p[2], p[0]));
    double toe = 0.0, longest = 0.0;
    int back, contour, culled, near, i, j, k;
    double area = screen_area(v, p, &longest, &near);
    sampling s;
    lit_tri t;
    memset(out, 0, sizeof *out);
    memset(&s, 0, sizeof s);
    for (k = 0; k < 3; k++)
        toe += comp(f, k) * (v->eye[k] - comp(p[0], k));
    back = toe < 0.0;
    culled = back && v->cull_back;
    contour = !near && holds_contour(v, p, n, back);
    if (area == 0.0 || (culled && !contour))
        return; /* off screen, or culled and nowhere near the outline */
    light_tri(v, p, n, back, &t);
    t.near = near;
    k = longest < 3.0 * SAMPLE_PX ? 3 : longest < MAX_K * SAMPLE_PX ? (int)ceil(longest / SAMPLE_PX)
                                                                  : MAX_K; /* NaN: 3 */
    for (i = 0; i <= k; i++) {
        for (j = 0; i + j <= k; j++) {
            float b[3];
            if ((i == 0 && j == 0) || i == k || j == k)
                continue;
            b[0] = (float)i / (float)k;
            b[1] = (float)j / (float)k;
            b[2] = 1.0f - b[0] - b[1];
            sample_point(v, &t, p, b, !culled, contour, &s);
        }
    }
    out->area = culled ? 0.0 : area;
    out->sq = s.count > 0 ? out->area * s.sq / s.count : 0.0;
    out->sag = contour || s.off > 0 ? s.sag : 0.0;
}
