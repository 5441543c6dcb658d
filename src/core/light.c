/* light.c — the illumination equation, evaluated in eye space.
 *
 * Per light i (textbook names; see include/scanlit/light.h):
 *
 *     I_i = att_i * spot_i * ( Ka*Ia + Kd*IL*max(N.L,0) + f_i*Ks*Is*max(R.V,0)^n )
 *     I   = Ke + Ka*Ig + sum_i I_i,   clamped to [0,1] by sl_terms_sum()
 *
 * Defined cases that would otherwise make NaN:
 *  - N = 0 (e.g. opposite normals interpolated to nothing): N.L = 0, so only
 *    the ambient and emission terms remain;
 *  - a point light exactly at P (|L| = 0): L is undefined, the light adds
 *    its ambient term only;
 *  - max(x,0)^0 = 1 (Mesa's 0^0 = 1), and x^n = 0 for x <= 0 when n > 0;
 *  - attenuation with a zero denominator saturates at 1e20, not infinity.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "scanlit/light.h"
#include "spec_pow.h"

sl_material sl_material_default(void)
{
    sl_material m;
    memset(&m, 0, sizeof m);
    strcpy(m.name, "default");
    m.ka = sl_v3(0.2f, 0.2f, 0.2f);
    m.kd = sl_v3(0.8f, 0.8f, 0.8f);
    m.ks = sl_v3(1.0f, 1.0f, 1.0f);
    m.ke = sl_v3(0.0f, 0.0f, 0.0f);
    m.n = 50.0f;
    return m;
}

sl_light sl_light_default(void)
{
    sl_light l;
    l.kind = SL_LIGHT_POINT;
    l.position = sl_v3(0.0f, 0.0f, 0.0f);
    l.ambient = l.diffuse = l.specular = sl_v3(1.0f, 1.0f, 1.0f);
    l.k0 = 1.0f;
    l.k1 = l.k2 = 0.0f;
    l.spot_direction = sl_v3(0.0f, 0.0f, -1.0f);
    l.spot_exponent = 0.0f;
    l.spot_cutoff = 180.0f;
    return l;
}

/* max(x,0)^n as 2^(n log2 x) in single precision (spec_pow.h: the steps
 * and their error; the vector lanes of pow_simd.h repeat them). */
float sl_spec_pow(float x, float n)
{
    float m, s, s2, t, k, f, q, scale;
    int32_t e = 0;
    uint32_t b;
    if (!(n > 0.0f))
        return 1.0f;            /* max(x,0)^0 = 1, including 0^0 */
    if (!(x > 0.0f))
        return 0.0f;            /* negative, zero or NaN base */
    if (x >= 1.0f)
        return 1.0f;            /* rounding can push a unit dot product past 1 */
    if (x < SL_POW_TINY) {      /* subnormal: made normal */
        x *= SL_POW_TWO24;
        e = -24;
    }
    memcpy(&b, &x, sizeof b);
    e += (int32_t)(b >> 23) - 127;
    b = (b & 0x7fffffu) | 0x3f800000u;
    memcpy(&m, &b, sizeof m);   /* x = m 2^e, m in [1, 2) */
    if (m > SL_POW_SQRT2) {
        m *= 0.5f;
        e += 1;
    }
    s = (m - 1.0f) / (m + 1.0f);
    s2 = s * s;
    t = n * ((float)e + s * (SL_POW_L1 + s2 * (SL_POW_L3 + s2 * (SL_POW_L5 + s2 * (SL_POW_L7 + s2 * SL_POW_L9)))));
    if (!(t >= SL_POW_LOW))
        return 0.0f;            /* under the least normal float */
    k = (t + SL_POW_ROUND) - SL_POW_ROUND;
    f = t - k;
    q = 1.0f + f * (SL_POW_E1 + f * (SL_POW_E2 + f * (SL_POW_E3 + f * (SL_POW_E4 + f * (SL_POW_E5 +
                    f * (SL_POW_E6 + f * SL_POW_E7))))));
    b = (uint32_t)((int32_t)k + 127) << 23; /* 2^k */
    memcpy(&scale, &b, sizeof scale);
    return q * scale;
}

static sl_eye_light prepare_light(const sl_light *l, const sl_mat4 *view)
{
    sl_eye_light e;
    int constant;
    e.directional = l->kind == SL_LIGHT_DIRECTIONAL;
    if (e.directional)
        e.pos = sl_v3_normalize(sl_mat4_mul_dir(view, l->position));
    else
        e.pos = sl_mat4_mul_point(view, l->position);
    e.k0 = l->k0;
    e.k1 = l->k1;
    e.k2 = l->k2;
    /* attenuation that does not depend on the distance is a constant of the
     * light's colours: folded into them once, not evaluated per pixel */
    constant = l->k1 == 0.0f && l->k2 == 0.0f;
    e.w0 = !e.directional && constant ? sl_attenuation(&e, 0.0f) : 1.0f;
    e.attenuated = !e.directional && !constant;
    e.Ia = sl_v3_scale(l->ambient, e.w0);
    e.IL = sl_v3_scale(l->diffuse, e.w0);
    e.Is = sl_v3_scale(l->specular, e.w0);
    e.spot = l->spot_cutoff != 180.0f;
    e.S = sl_v3_normalize(sl_mat4_mul_dir(view, l->spot_direction));
    e.spot_exponent = l->spot_exponent;
    e.spot_cos_cutoff = cosf(l->spot_cutoff * (float)(SL_PI / 180.0));
    return e;
}

void sl_lighting_prepare(sl_lighting *out, const sl_light *lights, int nlights,
                         const sl_mat4 *view, sl_vec3 global_ambient,
                         sl_specular_form form, sl_viewer viewer)
{
    int i;
    out->form = form;
    out->viewer = viewer;
    out->gl_shininess = 0;
    out->global_ambient = global_ambient;
    if (nlights > SL_MAX_LIGHTS)
        nlights = SL_MAX_LIGHTS;
    out->nlights = nlights < 0 ? 0 : nlights;
    for (i = 0; i < out->nlights; i++)
        out->light[i] = prepare_light(&lights[i], view);
}

/* spot = max(-L.S, 0)^e inside the cone, 0 outside */
static float spot_factor(const sl_eye_light *l, sl_vec3 L)
{
    float c = -sl_v3_dot(L, l->S);
    if (!(c >= l->spot_cos_cutoff))
        return 0.0f;
    return sl_spec_pow(c, l->spot_exponent);
}

/* V: towards the eye.  Local viewer: normalize(-P); infinite: (0,0,1). */
static sl_vec3 view_vector(const sl_lighting *env, sl_vec3 P)
{
    if (env->viewer == SL_VIEWER_INFINITE)
        return sl_v3(0.0f, 0.0f, 1.0f);
    return sl_v3_normalize(sl_v3_neg(P));
}

/* Ks and Is each above 0 in some channel; compares only, as this runs per
 * light and fragment. */
static int has_specular(const sl_material *m, const sl_eye_light *l)
{
    return (m->ks.x > 0.0f || m->ks.y > 0.0f || m->ks.z > 0.0f) &&
           (l->Is.x > 0.0f || l->Is.y > 0.0f || l->Is.z > 0.0f);
}

static void light_terms(const sl_lighting *env, const sl_eye_light *l, const sl_material *m,
                        sl_vec3 P, sl_vec3 N, sl_vec3 V, sl_light_detail *d, sl_terms *acc)
{
    sl_vec3 L, R = sl_v3(0, 0, 0), H = sl_v3(0, 0, 0), amb, dif, spe = sl_v3(0, 0, 0);
    float NdotL, base = 0.0f, w = 1.0f, spot = 1.0f;
    float n = env->gl_shininess ? sl_clampf(m->n, 0.0f, 128.0f) : m->n;

    if (l->directional) {
        L = l->pos;
    } else {
        sl_vec3 toL = sl_v3_sub(l->pos, P);
        L = sl_v3_normalize(toL);
        if (l->attenuated)
            w = sl_attenuation(l, sl_v3_length(toL));
    }
    if (l->spot)
        spot = spot_factor(l, L);
    w *= spot;
    NdotL = sl_v3_dot(N, L);
    /* Ka*Ia + Kd*IL*max(N.L,0) */
    amb = sl_v3_scale(sl_v3_mul(m->ka, l->Ia), w);
    dif = sl_v3_scale(sl_v3_mul(m->kd, l->IL), w * (NdotL > 0.0f ? NdotL : 0.0f));
    /* f_i: no highlight on a face turned from the light; none to compute
     * where Ks*Is = 0 (but the probe, d, shows R and R.V all the same) */
    if (NdotL > 0.0f && (d || has_specular(m, l))) {
        if (env->form == SL_SPECULAR_REFLECT) {
            R = sl_v3_sub(sl_v3_scale(N, 2.0f * NdotL), L); /* R = 2(N.L)N - L */
            base = sl_v3_dot(R, V);
        } else {
            H = sl_v3_normalize(sl_v3_add(L, V));            /* H = (L+V)/|L+V| */
            base = sl_v3_dot(N, H);
        }
        /* Ks*Is*max(R.V,0)^n  or  Ks*Is*max(N.H,0)^n */
        spe = sl_v3_scale(sl_v3_mul(m->ks, l->Is), w * sl_spec_pow(base, n));
    }
    acc->ambient = sl_v3_add(acc->ambient, amb);
    acc->diffuse = sl_v3_add(acc->diffuse, dif);
    acc->specular = sl_v3_add(acc->specular, spe);
    if (d) {
        d->L = L; d->V = V; d->R = R; d->H = H;
        d->NdotL = NdotL; d->spec_base = base;
        d->att = (spot > 0.0f ? w / spot : w) * l->w0; d->spot = spot;
        d->ambient = amb; d->diffuse = dif; d->specular = spe;
    }
}

void sl_illuminate_light(const sl_lighting *env, int i, const sl_material *m, sl_vec3 P,
                         sl_vec3 N, sl_light_detail *detail, sl_terms *acc)
{
    light_terms(env, &env->light[i], m, P, sl_v3_normalize(N), view_vector(env, P), detail, acc);
}

void sl_illuminate(const sl_lighting *env, const sl_material *m, sl_vec3 P, sl_vec3 N, sl_terms *out)
{
    sl_vec3 V = view_vector(env, P);
    int i;
    N = sl_v3_normalize(N);
    out->emission = m->ke;                              /* Ke */
    out->ambient = sl_v3_mul(m->ka, env->global_ambient); /* Ka*Ig */
    out->diffuse = out->specular = sl_v3(0.0f, 0.0f, 0.0f);
    for (i = 0; i < env->nlights; i++)
        light_terms(env, &env->light[i], m, P, N, V, NULL, out);
}

sl_vec3 sl_terms_sum(const sl_terms *t)
{
    sl_vec3 s = sl_v3_add(sl_v3_add(t->emission, t->ambient), sl_v3_add(t->diffuse, t->specular));
    return sl_v3_clamp01(s);
}

sl_vec3 sl_terms_primary(const sl_terms *t)
{
    return sl_v3_clamp01(sl_v3_add(sl_v3_add(t->emission, t->ambient), t->diffuse));
}

sl_vec3 sl_terms_secondary(const sl_terms *t)
{
    return sl_v3_clamp01(t->specular);
}

sl_vec3 sl_terms_color(const sl_terms *t, int separate_specular)
{
    return separate_specular ? sl_v3_add(sl_terms_primary(t), sl_terms_secondary(t))
                             : sl_terms_sum(t);
}

sl_vec3 sl_shade_point(const sl_lighting *env, const sl_material *m, sl_vec3 P, sl_vec3 N)
{
    sl_terms t;
    sl_illuminate(env, m, P, N, &t);
    return sl_terms_sum(&t);
}
