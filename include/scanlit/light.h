/* scanlit/light.h — the local illumination model.
 *
 * Textbook form, per light, summed over lights, then clamped to [0,1]:
 *
 *     I = Ke + Ka*Ig + sum_i att_i*spot_i*( Ka*Ia + Kd*IL*max(N.L,0)
 *                                           + f_i*Ks*Is*max(R.V,0)^n )
 *     R = 2(N.L)N - L,  f_i = 1 if N.L > 0 else 0
 *     halfway form: (R.V)^n becomes max(N.H,0)^n, H = (L+V)/|L+V|
 *
 * Ig is the global ambient, att the attenuation 1/(k0 + k1 d + k2 d^2)
 * (1 for directional lights), spot the spotlight factor max(-L.S,0)^e
 * inside the cone and 0 outside.  With att = spot = 1 and Ig = Ke = 0 this is
 * exactly the lecture-notes equation; with the halfway form it is also the
 * OpenGL 2.1 fixed-function equation (GL spec 2.14.1).
 *
 * Everything here works in eye space (camera at the origin looking down -z).
 * sl_lighting_prepare() turns world-space lights into eye-space lights once a
 * frame; sl_illuminate() evaluates the equation at one point.  No input makes
 * a NaN: zero-length vectors, 0^0 and negative bases are all defined below.
 * Nothing here allocates.
 */
#ifndef SCANLIT_LIGHT_H
#define SCANLIT_LIGHT_H

#include "scanlit/math.h"
#include "scanlit/texture.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The largest colour number the scene and MTL parsers take (a material's
 * Ka Kd Ks Ke and colour, a light's Ia IL Is, the global ambient): with
 * it, no product of the equation, Ka*Ia*att with the saturated att of
 * 1e20 included, passes 1e35, so no term overflows to infinity and none
 * makes a NaN (infinity * 0).  A caller filling sl_material and sl_light
 * itself keeps to the same bound. */
#define SL_MAX_COLOR 1e5f

#ifndef SL_MAX_LIGHTS
#define SL_MAX_LIGHTS 8 /* as OpenGL's GL_MAX_LIGHTS minimum */
#endif

typedef enum sl_light_kind { SL_LIGHT_POINT = 0, SL_LIGHT_DIRECTIONAL = 1 } sl_light_kind;
typedef enum sl_specular_form { SL_SPECULAR_REFLECT = 0, SL_SPECULAR_HALFWAY = 1 } sl_specular_form;
typedef enum sl_viewer { SL_VIEWER_LOCAL = 0, SL_VIEWER_INFINITE = 1 } sl_viewer;

/* A light as a scene describes it (world space). */
typedef struct sl_light {
    sl_light_kind kind;
    sl_vec3 position;       /* point: position; directional: direction towards the light */
    sl_vec3 ambient;        /* Ia */
    sl_vec3 diffuse;        /* IL */
    sl_vec3 specular;       /* Is */
    float k0, k1, k2;       /* attenuation 1/(k0 + k1 d + k2 d^2); 1 0 0 is none */
    sl_vec3 spot_direction; /* world space */
    float spot_exponent;    /* e in max(-L.S,0)^e */
    float spot_cutoff;      /* degrees, 0..90; 180 means not a spotlight */
} sl_light;

/* Reflectances, RGB.  MTL's Ka Kd Ks Ke Ns map onto these one to one,
 * and map_Kd, map_Ka, map_Ks onto the maps (tex NULL: none).  A map's
 * texel multiplies its reflectance per fragment (Phong and the methods
 * shaded per fragment; map_Ka absent, map_Kd's texel multiplies Ka too);
 * flat and Gouraud modulate the lit colour by map_Kd's texel as OpenGL's
 * GL_MODULATE does (render.h). */
typedef struct sl_material {
    char name[64];
    sl_vec3 ka, kd, ks, ke; /* ambient, diffuse, specular, emission */
    float n;                /* specular exponent (shininess) */
    sl_texmap map_kd, map_ka, map_ks;
} sl_material;

/* A light prepared in eye space. */
typedef struct sl_eye_light {
    int directional;
    sl_vec3 pos;            /* point: eye-space position; directional: unit vector to light */
    sl_vec3 Ia, IL, Is;     /* times w0 */
    int attenuated;         /* 0 when k1 = k2 = 0 (skip the work) */
    float k0, k1, k2;
    float w0;               /* constant attenuation 1/k0 (k1 = k2 = 0), folded into
                               Ia, IL, Is; 1 otherwise */
    int spot;               /* 0 when cutoff = 180 */
    sl_vec3 S;              /* unit spot direction, eye space */
    float spot_exponent, spot_cos_cutoff;
} sl_eye_light;

typedef struct sl_lighting {
    sl_specular_form form;
    sl_viewer viewer;
    int gl_shininess;       /* 1: clamp n to [0,128] as GL does */
    sl_vec3 global_ambient; /* Ig */
    int nlights;
    sl_eye_light light[SL_MAX_LIGHTS];
} sl_lighting;

/* The terms of the equation at one point, summed over lights, unclamped. */
typedef struct sl_terms {
    sl_vec3 emission, ambient, diffuse, specular;
} sl_terms;

/* Per-light working values, for teaching tools (scanlit probe). */
typedef struct sl_light_detail {
    sl_vec3 L, V, R, H;
    float NdotL, spec_base; /* spec_base is R.V or N.H, unclamped */
    float att, spot;
    sl_vec3 ambient, diffuse, specular;
} sl_light_detail;

/* att = 1/(k0 + k1 d + k2 d^2) of a light at distance d; a zero
 * denominator saturates at 1e20 instead of dividing by zero. */
static inline float sl_attenuation(const sl_eye_light *l, float d)
{
    float denom = l->k0 + l->k1 * d + l->k2 * d * d;
    return denom > 1e-20f ? 1.0f / denom : 1e20f;
}

sl_material sl_material_default(void); /* white, Ka=0.2 Kd=0.8 Ks=1.0 n=50 */
sl_light sl_light_default(void);       /* white point light at the origin, Ia=IL=Is=1 */

/* Builds eye-space lights from world-space ones.  view is the world->eye matrix. */
void sl_lighting_prepare(sl_lighting *out, const sl_light *lights, int nlights,
                         const sl_mat4 *view, sl_vec3 global_ambient,
                         sl_specular_form form, sl_viewer viewer);

/* The equation at eye-space point P with normal N (need not be unit length;
 * a zero normal lights as ambient and emission only). */
void sl_illuminate(const sl_lighting *env, const sl_material *m, sl_vec3 P, sl_vec3 N, sl_terms *out);
/* One light's share, with its working values in *detail (may be NULL). */
void sl_illuminate_light(const sl_lighting *env, int i, const sl_material *m, sl_vec3 P,
                         sl_vec3 N, sl_light_detail *detail, sl_terms *acc);
/* emission + ambient + diffuse + specular, clamped to [0,1]. */
sl_vec3 sl_terms_sum(const sl_terms *t);
/* GL_SEPARATE_SPECULAR_COLOR keeps two colours apart: the primary
 * clamp(Ke + ambient + diffuse) and the secondary clamp(specular), summed
 * only after interpolation (GL 2.1, section 2.14.1). */
sl_vec3 sl_terms_primary(const sl_terms *t);
sl_vec3 sl_terms_secondary(const sl_terms *t);
/* The colour of the terms at one point: sl_terms_sum, or with separate
 * specular primary + secondary (each clamped, the sum clamped when stored). */
sl_vec3 sl_terms_color(const sl_terms *t, int separate_specular);
/* Shorthand: sl_illuminate then sl_terms_sum. */
sl_vec3 sl_shade_point(const sl_lighting *env, const sl_material *m, sl_vec3 P, sl_vec3 N);

/* max(x,0)^n with 0^0 = 1 (Mesa's choice), any negative or NaN x -> 0 (n > 0),
 * and finite for every n >= 0. */
float sl_spec_pow(float x, float n);

#ifdef __cplusplus
}
#endif

#endif
