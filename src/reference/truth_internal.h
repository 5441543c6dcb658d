/* truth_internal.h — what the ground-truth files (truth.c, truth_shapes.c,
 * truth_shade.c, truth_mesh.c) share: the frame context in double
 * precision, a hit record, and small double-vector helpers.
 *
 * Matrices are column-major, m[col*4 + row], as sl_mat4, in double.
 * Everything is in eye space (camera at the origin looking down -z) unless
 * a name says object space.
 */
#ifndef SCANLIT_TRUTH_INTERNAL_H
#define SCANLIT_TRUTH_INTERNAL_H

#include <math.h>
#include "scanlit/truth.h"

/* A light in eye space, double. */
typedef struct sl_tr_light {
    int directional;
    double pos[3];      /* point: position; directional: unit vector to the light */
    double Ia[3], IL[3], Is[3];
    double k0, k1, k2;
    int spot;           /* 0: cutoff = 180 */
    double S[3];        /* unit spot direction */
    double spot_exponent, spot_cos_cutoff;
} sl_tr_light;

/* An object's transforms: mv object -> eye, inv eye -> object. */
typedef struct sl_tr_xform {
    int ok;             /* 0: singular model matrix, the object is invisible */
    double mv[16], inv[16];
} sl_tr_xform;

typedef struct sl_tr_ctx {
    const sl_scene *s;
    int w, h;
    double tan_half, aspect, znear, zfar;
    double view[16];
    sl_specular_form form;
    sl_viewer viewer;
    int gl;             /* SL_LIGHTING_GL: halfway form, n clamped to [0,128] */
    double Ig[3];
    int nlights;
    sl_tr_light light[SL_MAX_LIGHTS];
    uint8_t bg[3];
    double bgc[3];
} sl_tr_ctx;

/* A ray-surface hit, before lighting. */
typedef struct sl_tr_hit {
    int object, triangle;
    double t;
    double P[3], P_object[3];
    double N[3];        /* unit normal, the surface's own orientation (0 if degenerate) */
    double bary[3];
    int back;           /* the geometric normal points away from the eye */
    int has_uv;         /* mesh mode, a mesh with uv: */
    double uv[2];       /* the texture coordinates at the hit */
    double duv[4];      /* du/dx, dv/dx, du/dy, dv/dy across the pixel (x right, y down) */
} sl_tr_hit;

/* truth.c */
int sl_tr_ctx_init(sl_tr_ctx *c, const sl_scene *s, sl_truth_mode mode, sl_error *err);
void sl_tr_object_xform(const sl_tr_ctx *c, const sl_object *o, sl_tr_xform *x);
void sl_tr_pixel_ray(const sl_tr_ctx *c, int x, int y, double d[3]);
void sl_tr_mat_mul(const double *a, const double *b, double *out);
void sl_tr_xform_point(const double *m, const double p[3], double out[3]);
void sl_tr_xform_dir(const double *m, const double d[3], double out[3]);
/* Normal to eye space: transpose of inv's upper 3x3 times n, normalised. */
void sl_tr_xform_normal(const double *inv, const double n[3], double out[3]);

/* truth_shapes.c: nearest accepted hit of ray t*d (eye space) on an
 * analytic object, znear <= t <= zfar, back hits skipped when cull. */
int sl_tr_intersect_shape(const sl_tr_ctx *c, const sl_object *o, const sl_tr_xform *x,
                          const double d[3], int cull, sl_tr_hit *hit);

/* truth_shade.c: fills out from the hit (or the background when hit is NULL). */
void sl_tr_shade(const sl_tr_ctx *c, const sl_tr_hit *hit, const double ray[3],
                 sl_truth_sample *out);

/* truth_texture.c: map m at uv with filter (sl_tex_filter), derivatives duv. */
void sl_tr_texmap_sample(const sl_texmap *m, int filter, const double uv[2], const double duv[4],
                         double out[3]);

/* truth_mesh.c */
int sl_tr_mesh_render(const sl_tr_ctx *c, uint8_t *rgb, uint8_t *mask, sl_error *err);
int sl_tr_mesh_pixel(const sl_tr_ctx *c, int x, int y, sl_truth_sample *out);

static inline double tr_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void tr_set(double o[3], double x, double y, double z)
{
    o[0] = x; o[1] = y; o[2] = z;
}
static inline void tr_sub(const double a[3], const double b[3], double o[3])
{
    tr_set(o, a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}
static inline void tr_cross(const double a[3], const double b[3], double o[3])
{
    tr_set(o, a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}
/* Unit vector along a, in place; 0 (not NaN) when |a| is 0 or not finite.
 * Returns the length it had. */
static inline double tr_normalize(double a[3])
{
    double len = sqrt(tr_dot(a, a));
    if (!(len > 0.0) || !(len < INFINITY)) {
        tr_set(a, 0.0, 0.0, 0.0);
        return 0.0;
    }
    tr_set(a, a[0] / len, a[1] / len, a[2] / len);
    return len;
}

#endif
