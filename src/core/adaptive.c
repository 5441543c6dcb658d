/* adaptive.c — when is Gouraud as good as Phong on a triangle?
 *
 * The adaptive method shades a triangle by Gouraud (cheap) when its error
 * against Phong is bounded under half an 8-bit step, and by phong-fast
 * otherwise.  With the vertex normals N_i inside a cone of half-angle a
 * around their mean, and likewise the light directions L_i (half-angle b)
 * and halfway vectors H_i (half-angle g):
 *  - diffuse: Gouraud interpolates N_i.L, Phong renormalizes the
 *    interpolated normal, whose length is at least cos a, so the two differ
 *    by at most Kd*IL*(1/cos a - 1) for a directional light; a point light
 *    adds the curvature of L across the triangle, taken as 2(1 - cos b)
 *    (second order in b, as the linear part is interpolated exactly);
 *  - specular: every normal of the triangle is at least phi = theta - a - g
 *    from H (theta: the angle between the cone axes), so N.H <= cos phi and
 *    R.V <= 1 - (1 + L.V) sin^2 phi; when Ks*Is*base^n stays under a quarter
 *    step there, neither method shows a highlight on the triangle.
 * For a directional light and an infinite viewer (L, H constant) the bound
 * is a proof; for point lights and a local viewer the cones are those of
 * the vertices, which contain L and V over the triangle (they are positive
 * combinations of the vertex vectors), with H approximated by its vertex
 * cone.  Triangles whose lit colour clamps, whose N.L changes sign, or that
 * are two-sided never pass: they are shaded by phong-fast (as are those
 * too small for the test to repay, vertex.c).
 */
#include <math.h>
#include "pipeline.h"

#if SL_FAST_METHODS

#define TAU (0.5f / 255.0f) /* the error allowed: half an 8-bit step */

/* The mean direction of v[0..2] and the cosine of the widest angle to it. */
static float cone(const sl_vec3 *v, sl_vec3 *axis)
{
    float c = 1.0f;
    int i;
    *axis = sl_v3_normalize(sl_v3_add(sl_v3_add(v[0], v[1]), v[2]));
    for (i = 0; i < 3; i++) {
        float d = sl_v3_dot(v[i], *axis);
        c = d < c ? d : c;
    }
    return c;
}

static float sine(float c)
{
    return sqrtf(sl_clampf(1.0f - c * c, 0.0f, 1.0f));
}

/* Bound on the specular base over the triangle, or 2 when H may be reached. */
static float spec_base_bound(const sl_lighting *env, float cosA, sl_vec3 axN,
                             const sl_vec3 *L, const sl_vec3 *V)
{
    sl_vec3 H[3], axH;
    float cosG, cosD, cosT, cphi, cLV = 1.0f;
    int i;
    for (i = 0; i < 3; i++) {
        H[i] = sl_v3_normalize(sl_v3_add(L[i], V[i]));
        cLV = sl_v3_dot(L[i], V[i]) < cLV ? sl_v3_dot(L[i], V[i]) : cLV;
    }
    cosG = cone(H, &axH);
    cosD = cosA * cosG - sine(cosA) * sine(cosG); /* cos(a + g) */
    cosT = sl_v3_dot(axN, axH);
    if (!(cosT < cosD) || cosD <= 0.0f)
        return 2.0f;                               /* the peak may be inside */
    cphi = cosT * cosD + sine(cosT) * sine(cosD);  /* cos(theta - a - g) */
    if (env->form == SL_SPECULAR_HALFWAY)
        return cphi;
    return 1.0f - (1.0f + cLV) * (1.0f - cphi * cphi);
}

static int light_ok(const sl_lighting *env, const sl_eye_light *l, const sl_material *m,
                    const sl_xvertex *const xv[3], float cosA, sl_vec3 axN, float *err)
{
    sl_vec3 L[3], V[3], axL;
    float cosB, n = env->gl_shininess ? sl_clampf(m->n, 0.0f, 128.0f) : m->n;
    float ksis = sl_v3_max(sl_v3_mul(m->ks, l->Is));
    int i, pos = 0;
    if (l->attenuated || l->spot)
        return 0;
    for (i = 0; i < 3; i++) {
        L[i] = l->directional ? l->pos : sl_v3_normalize(sl_v3_sub(l->pos, xv[i]->eye));
        V[i] = env->viewer == SL_VIEWER_INFINITE ? sl_v3(0, 0, 1) : sl_v3_normalize(sl_v3_neg(xv[i]->eye));
        pos += sl_v3_dot(xv[i]->n, L[i]) > 0.0f;
    }
    if (pos != 0 && pos != 3)
        return 0;                                  /* the terminator crosses it */
    cosB = cone(L, &axL);
    *err += sl_v3_max(sl_v3_mul(m->kd, l->IL)) * ((1.0f / cosA - 1.0f) + 2.0f * (1.0f - cosB));
    if (pos == 0 || !(ksis > 0.0f))
        return 1;
    if (!(n > 0.0f))
        return 0;
    return ksis * sl_spec_pow(spec_base_bound(env, cosA, axN, L, V), n) < 0.5f * TAU;
}

int sl_gouraud_suffices(const sl_lighting *env, const sl_xvertex *const xv[3],
                        const sl_material *m, int refuse)
{
    sl_vec3 N[3], axN;
    float cosA, err = 0.0f;
    int i;
    if (refuse)
        return 0;
    for (i = 0; i < 3; i++) {
        if (sl_v3_max(xv[i]->color[0]) >= 1.0f - 1.0f / 255.0f)
            return 0;                              /* clamped somewhere */
        N[i] = xv[i]->n;
    }
    cosA = cone(N, &axN);
    if (!(cosA > 0.9f))
        return 0;
    for (i = 0; i < env->nlights; i++)
        if (!light_ok(env, &env->light[i], m, xv, cosA, axN, &err))
            return 0;
    return err < TAU;
}

#else
typedef int sl_no_fast_methods; /* ISO C wants something in a file */
#endif
