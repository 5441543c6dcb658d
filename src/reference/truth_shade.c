/* truth_shade.c — the illumination equation in double precision, for the
 * ground truth.  Written apart from src/core/light.c on purpose: the truth is
 * an independent oracle for it.  Per light i, in eye space:
 *
 *     I = Ke + Ka*Ig + sum_i att_i*spot_i*( Ka*Ia_i + Kd*IL_i*max(N.L,0)
 *                                          + f_i*Ks*Is_i*max(R.V,0)^n )
 *     R = 2(N.L)N - L,  f_i = 1 if N.L > 0 else 0
 *     halfway form: max(N.H,0)^n, H = (L+V)/|L+V|
 *     V = normalize(-P) (local viewer) or (0,0,1) (infinite viewer)
 *     att = 1/(k0 + k1 d + k2 d^2) (point lights), 1 (directional)
 *     spot = max(-L.S,0)^e inside the cone (-L.S >= cos cutoff), 0 outside,
 *            1 when the cutoff is 180
 *
 * then clamped to [0,1] and rounded to 8 bits.
 */
#include <string.h>
#include "truth_internal.h"

/* White, Ka = 0.2, Kd = 0.8, Ks = 1, n = 50: the canonical scene's material. */
static const sl_material default_material = {
    "default", {0.2f, 0.2f, 0.2f}, {0.8f, 0.8f, 0.8f}, {1.0f, 1.0f, 1.0f}, {0.0f, 0.0f, 0.0f}, 50.0f,
    {NULL, {1.0f, 1.0f}, {0.0f, 0.0f}, 0}, {NULL, {1.0f, 1.0f}, {0.0f, 0.0f}, 0},
    {NULL, {1.0f, 1.0f}, {0.0f, 0.0f}, 0}
};

/* max(x,0)^n, with 0^0 = 1 and n <= 0 giving 1 (as light.h defines it). */
static double spec_pow(double x, double n)
{
    if (!(n > 0.0))
        return 1.0;
    if (!(x > 0.0))
        return 0.0;
    if (x >= 1.0)
        return 1.0;
    return pow(x, n);
}

static const sl_material *front_material(const sl_tr_ctx *c, const sl_tr_hit *h)
{
    const sl_object *o = &c->s->objects[h->object];
    const sl_mesh *m = &o->mesh;
    if (o->material >= 0)
        return &c->s->materials[o->material];
    if (h->triangle >= 0 && m->tri_material && m->materials) {
        int k = m->tri_material[h->triangle];
        if (k < m->nmaterials)
            return &m->materials[k];
    }
    return &default_material;
}

static void vec_of(sl_vec3 v, double o[3])
{
    tr_set(o, v.x, v.y, v.z);
}

/* One light's share at P with unit normal N (or 0) and viewer V. */
static void light_share(const sl_tr_ctx *c, const sl_tr_light *l, const double Ka[3],
                        const double Kd[3], const double Ks[3], double n, const double P[3],
                        const double N[3], const double V[3], sl_truth_light *o)
{
    double w, base = 0.0;
    int k;
    o->att = 1.0;
    if (l->directional) {
        memcpy(o->L, l->pos, sizeof o->L);
    } else {
        double dist, denom;
        tr_sub(l->pos, P, o->L);
        dist = tr_normalize(o->L);
        /* att = 1/(k0 + k1 d + k2 d^2) */
        denom = l->k0 + l->k1 * dist + l->k2 * dist * dist;
        o->att = denom > 1e-20 ? 1.0 / denom : 1e20;
    }
    o->spot = 1.0;
    if (l->spot) { /* spot = max(-L.S,0)^e inside the cone */
        double cs = -tr_dot(o->L, l->S);
        o->spot = cs >= l->spot_cos_cutoff ? spec_pow(cs, l->spot_exponent) : 0.0;
    }
    w = o->att * o->spot;
    o->NdotL = tr_dot(N, o->L);
    /* R = 2(N.L)N - L;  H = (L+V)/|L+V| */
    for (k = 0; k < 3; k++) {
        o->R[k] = 2.0 * o->NdotL * N[k] - o->L[k];
        o->H[k] = o->L[k] + V[k];
    }
    tr_normalize(o->H);
    base = c->form == SL_SPECULAR_REFLECT ? tr_dot(o->R, V) : tr_dot(N, o->H);
    o->spec_base = base;
    for (k = 0; k < 3; k++) {
        /* Ka*Ia + Kd*IL*max(N.L,0) + f*Ks*Is*max(R.V,0)^n, times att*spot */
        o->ambient[k] = w * Ka[k] * l->Ia[k];
        o->diffuse[k] = w * Kd[k] * l->IL[k] * (o->NdotL > 0.0 ? o->NdotL : 0.0);
        o->specular[k] = o->NdotL > 0.0 ? w * Ks[k] * l->Is[k] * spec_pow(base, n) : 0.0;
    }
}

static double clamp01(double v)
{
    return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; /* NaN -> 0 */
}

static void sum_terms(const sl_tr_ctx *c, sl_truth_sample *out)
{
    int k;
    for (k = 0; k < 3; k++) {
        double primary = out->emission[k] + out->ambient[k] + out->diffuse[k];
        if (c->s->opts.separate_specular)
            out->color[k] = clamp01(clamp01(primary) + clamp01(out->specular[k]));
        else
            out->color[k] = clamp01(primary + out->specular[k]);
        out->rgb[k] = (uint8_t)(out->color[k] * 255.0 + 0.5);
    }
}

static void shade_miss(const sl_tr_ctx *c, sl_truth_sample *out)
{
    int k;
    out->object = out->triangle = -1;
    for (k = 0; k < 3; k++) {
        out->color[k] = c->bgc[k];
        out->rgb[k] = c->bg[k];
    }
}

/* A textured hit: Kd and Ka times map_Kd's texel (Ka by map_Ka's when
 * there is one), Ks times map_Ks's, as scanlit's per-fragment shading
 * takes them (light.h). */
static void modulate(const sl_tr_ctx *c, const sl_tr_hit *hit, const sl_material *mat, double Ka[3],
                     double Kd[3], double Ks[3])
{
    double Td[3] = {1.0, 1.0, 1.0}, T[3];
    int k, f = c->s->opts.filter;
    if (!hit->has_uv)
        return;
    if (mat->map_kd.tex) {
        sl_tr_texmap_sample(&mat->map_kd, f, hit->uv, hit->duv, Td);
        for (k = 0; k < 3; k++)
            Kd[k] *= Td[k];
    }
    if (mat->map_ka.tex)
        sl_tr_texmap_sample(&mat->map_ka, f, hit->uv, hit->duv, T);
    for (k = 0; k < 3; k++)
        Ka[k] *= mat->map_ka.tex ? T[k] : Td[k];
    if (mat->map_ks.tex) {
        sl_tr_texmap_sample(&mat->map_ks, f, hit->uv, hit->duv, T);
        for (k = 0; k < 3; k++)
            Ks[k] *= T[k];
    }
}

void sl_tr_shade(const sl_tr_ctx *c, const sl_tr_hit *hit, const double ray[3],
                 sl_truth_sample *out)
{
    const sl_material *mat;
    const sl_object *o;
    double Ka[3], Kd[3], Ks[3];
    int i, k;
    memset(out, 0, sizeof *out);
    memcpy(out->ray, ray, sizeof out->ray);
    if (!hit) {
        shade_miss(c, out);
        return;
    }
    o = &c->s->objects[hit->object];
    out->hit = 1;
    out->object = hit->object;
    out->triangle = hit->triangle;
    out->back = hit->back;
    out->depth = hit->t;
    memcpy(out->P, hit->P, sizeof out->P);
    memcpy(out->P_object, hit->P_object, sizeof out->P_object);
    memcpy(out->N, hit->N, sizeof out->N);
    memcpy(out->bary, hit->bary, sizeof out->bary);
    mat = front_material(c, hit);
    if (hit->back && c->s->opts.two_sided) { /* back face: -N, back material */
        out->two_sided_back = 1;
        for (k = 0; k < 3; k++)
            out->N[k] = -out->N[k];
        if (o->back_material >= 0)
            mat = &c->s->materials[o->back_material];
    }
    out->material = mat;
    out->n = c->gl ? (mat->n < 0.0f ? 0.0 : (mat->n > 128.0f ? 128.0 : mat->n)) : mat->n;
    if (c->viewer == SL_VIEWER_INFINITE) {
        tr_set(out->V, 0.0, 0.0, 1.0);
    } else {
        tr_set(out->V, -hit->P[0], -hit->P[1], -hit->P[2]);
        tr_normalize(out->V);
    }
    /* Ke + Ka*Ig, then the lights */
    vec_of(mat->ke, out->emission);
    vec_of(mat->ka, Ka);
    vec_of(mat->kd, Kd);
    vec_of(mat->ks, Ks);
    modulate(c, hit, mat, Ka, Kd, Ks);
    for (k = 0; k < 3; k++)
        out->ambient[k] = Ka[k] * c->Ig[k];
    out->nlights = c->nlights;
    for (i = 0; i < c->nlights; i++) {
        sl_truth_light *l = &out->light[i];
        light_share(c, &c->light[i], Ka, Kd, Ks, out->n, out->P, out->N, out->V, l);
        for (k = 0; k < 3; k++) {
            out->ambient[k] += l->ambient[k];
            out->diffuse[k] += l->diffuse[k];
            out->specular[k] += l->specular[k];
        }
    }
    sum_terms(c, out);
}
