/* scanlit/truth.h — ground truth: the scene ray-cast and lit in double.
 *
 * Two oracles to measure a rendering against:
 *  - SL_TRUTH_ANALYTIC: the exact surfaces of the procedural objects
 *    (spheres, tori, planes), exact hit points and normals.  A cube or an
 *    OBJ mesh has no analytic form here: such a scene is refused with the
 *    error "no analytic truth for cube" (or "mesh") at the object's line.
 *  - SL_TRUTH_MESH: the very triangles the rasterizer draws (each object's
 *    built sl_mesh: call sl_scene_build first), ray-cast in double with the
 *    vertex normals interpolated at the true hit and normalised.  Against
 *    the analytic truth it measures tessellation error; against a
 *    rendering of the same mesh it measures shading error alone.
 *
 * One ray a pixel, through the pixel centre: pixel (x, y), row 0 at the
 * top, is window point (x + 0.5, height - (y + 0.5)) with GL's y up; the
 * ray leaves the eye of the scene camera (look-at + perspective, as
 * sl_camera_view / sl_camera_projection) through that point.  In eye space
 * the ray is t * (xn * aspect * tan(fovy/2), yn * tan(fovy/2), -1), so the
 * parameter t is the eye-space depth -z; hits count when znear <= t <= zfar,
 * the nearest wins (the first object, or triangle, on a tie).
 *
 * The colour is the equation of scanlit/light.h, evaluated here apart from
 * src/light.c (an independent oracle) in double precision:
 *     I = Ke + Ka*Ig + sum_i att_i*spot_i*( Ka*Ia_i + Kd*IL_i*max(N.L,0)
 *                                          + f_i*Ks*Is_i*max(R.V,0)^n )
 * with the specular form and viewer of s->opts; SL_LIGHTING_GL forces the
 * halfway form and clamps n to [0,128]; separate_specular clamps the
 * specular sum apart before adding it.  Clamped to [0,1], then 8 bits as
 * (uint8_t)(c*255 + 0.5).  The defined cases follow light.h: N = 0 lights
 * ambient and emission only, 0^0 = 1, a zero attenuation denominator
 * saturates at 1e20, spot applies to every light whose cutoff is not 180.
 *
 * Faces: a hit is on the back when the surface's geometric normal (the
 * exact normal; for a triangle, its counter-clockwise face normal) points
 * away from the eye.  opts.cull_back drops back hits (the ray goes on to
 * the next surface), in both modes; opts.two_sided lights a back hit with
 * -N and the object's back material.
 *
 * Materials: the object's material, else (mesh mode) the mesh's own
 * per-triangle material, else the default (white, Ka 0.2 Kd 0.8 Ks 1 n 50).
 *
 * Textures (mesh mode, a mesh with uv): the texture coordinates are the
 * vertices' weighted by the hit's barycentrics, their derivatives across
 * the pixel exact (the barycentrics' along the ray's one-pixel steps), and
 * the material's maps are sampled there in double with the scene's
 * filter (scanlit/texture.h's definitions, written again apart from the
 * core): Kd and Ka times map_Kd's texel (Ka by map_Ka's when there is
 * one), Ks times map_Ks's, as per-fragment shading takes them.  Of the
 * analytic shapes the plane carries texture coordinates (u = x/size + 1/2,
 * v = 1/2 - z/size, as a scene gives a plane whose material has a map),
 * their derivatives from the exact ray differentials; the others none.
 *
 * Memory: the caller owns rgb (3*width*height) and mask (width*height).
 * sl_truth_render allocates working memory and frees it before it returns;
 * sl_truth_pixel allocates nothing (in mesh mode it tests every triangle,
 * fine for one pixel, slow for a whole image).  Neither prints.
 */
#ifndef SCANLIT_TRUTH_H
#define SCANLIT_TRUTH_H

#include <stdint.h>
#include "scanlit/scene.h"
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum sl_truth_mode { SL_TRUTH_ANALYTIC = 0, SL_TRUTH_MESH = 1 } sl_truth_mode;

/* One light's share at a sample, eye space. */
typedef struct sl_truth_light {
    double L[3];               /* unit vector to the light (0 if the light is at P) */
    double R[3], H[3];         /* R = 2(N.L)N - L;  H = normalize(L + V) */
    double NdotL;
    double spec_base;          /* R.V or N.H, whichever form is in use, unclamped */
    double att, spot;          /* attenuation and spotlight factors */
    double ambient[3], diffuse[3], specular[3]; /* att*spot applied */
} sl_truth_light;

typedef struct sl_truth_sample {
    int hit;                   /* 0: background */
    int object;                /* index into s->objects, -1 on a miss */
    int triangle;              /* mesh mode: triangle of that object's mesh; else -1 */
    int back;                  /* 1: the ray hit the back of the surface */
    int two_sided_back;        /* 1: lit with -N and the back material */
    double ray[3];             /* eye-space ray direction (z = -1) */
    double depth;              /* t: eye-space -z of the hit */
    double P[3];               /* eye-space hit point, t * ray */
    double P_object[3];        /* the hit point in object space */
    double N[3];               /* unit normal as lit (flipped when two_sided_back) */
    double V[3];               /* unit vector to the viewer (local or infinite) */
    double bary[3];            /* mesh mode: weights of the triangle's 3 vertices */
    double n;                  /* specular exponent used */
    const sl_material *material; /* as lit (back material when two_sided_back) */
    double emission[3];        /* Ke */
    double ambient[3];         /* Ka*Ig + sum att*spot*Ka*Ia */
    double diffuse[3], specular[3]; /* sums over lights */
    double color[3];           /* the clamped sum, [0,1] (background on a miss) */
    uint8_t rgb[3];
    int nlights;
    sl_truth_light light[SL_MAX_LIGHTS];
} sl_truth_sample;

/* 1 when the scene can be ray-cast in this mode; 0 with the reason in err
 * (an object without analytic form, an unbuilt mesh, a bad camera, ...). */
int sl_truth_available(const sl_scene *s, sl_truth_mode mode, sl_error *err);

/* Renders the truth image, s->width x s->height, into rgb (RGB888, rows
 * top first) and, unless mask is NULL, the coverage mask (1 hit, 0 miss). */
int sl_truth_render(const sl_scene *s, sl_truth_mode mode, uint8_t *rgb, uint8_t *mask,
                    sl_error *err);

/* The truth at one pixel (x, y), row 0 at the top, with every working
 * value of the equation in *out (for `scanlit probe`). */
int sl_truth_pixel(const sl_scene *s, sl_truth_mode mode, int x, int y, sl_truth_sample *out,
                   sl_error *err);

#ifdef __cplusplus
}
#endif

#endif
