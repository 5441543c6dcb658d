/* shade_fast.c — phong-fast: the Phong equation per fragment, cheaper.
 *
 * The same equation as span_phong (shade.c), evaluated with:
 *  - sl_rsqrt for every normalization (relative error < 5e-6);
 *  - R.V = 2(N.L)(N.V) - L.V, which needs no R vector;
 *  - sl_fast_pow for the exponent (relative error < 1.2e-5 on [1/2, 1));
 *  - only the terms the scene uses: constant ambient terms summed once per
 *    triangle, no attenuation or spot work for lights without them (or with
 *    a constant attenuation, which light.c folds into their colours), no
 *    specular work where Ks*Is = 0 (nor V, when no light has one), and no
 *    pow where the base is so small
 *    that Ks*Is*base^n < 1/16 of an 8-bit step (spec_min).
 * The result differs from exact Phong by less than 1/8 LSB before rounding,
 * so by at most 1 LSB after it (a value near a rounding boundary can fall
 * the other way): tests/test_methods.c measures the images against each
 * other, at most 1 LSB and at least 99.5% of the channels equal.
 */
#include <math.h>
#include "shade.h"
#include "fastmath.h"
#include "simd.h"
#include "simd_avx2.h"

#if SL_FAST_METHODS

/* The base below which Ks*Is*base^n stays under 1/16 LSB: (1/(16*255*KsIs))^(1/n). */
static float spec_threshold(float ksis, float n)
{
    if (!(n > 0.0f) || !(ksis > 0.0f))
        return -1.0f;
    return powf(1.0f / (16.0f * 255.0f * ksis), 1.0f / n);
}

void sl_fast_init(sl_tri *t, const sl_renderer *r)
{
    const sl_lighting *env = &r->env;
    const sl_material *m = t->mat;
    int i;
    t->n = env->gl_shininess ? sl_clampf(m->n, 0.0f, 128.0f) : m->n;
    t->amb = sl_v3_add(m->ke, sl_v3_mul(m->ka, env->global_ambient)); /* Ke + Ka*Ig */
    t->nfl = env->nlights;
    t->fast_spec = 0;
    for (i = 0; i < env->nlights; i++) {
        sl_fast_light *f = &t->fl[i];
        f->l = &env->light[i];
        f->varying_w = f->l->attenuated || f->l->spot;
        f->KaIa = sl_v3_mul(m->ka, f->l->Ia);
        f->KdIL = sl_v3_mul(m->kd, f->l->IL);
        f->KsIs = sl_v3_mul(m->ks, f->l->Is);
        f->spec = sl_v3_max(f->KsIs) > 0.0f;
        f->spec_min = spec_threshold(sl_v3_max(f->KsIs), t->n);
        t->fast_spec |= f->spec;
        if (!f->varying_w)
            t->amb = sl_v3_add(t->amb, f->KaIa); /* Ka*Ia, constant */
    }
    t->fast_sse2 = 0;
#if SL_SIMD
    t->fast_sse2 = t->simd && t->rgb888_zf32;
    for (i = 0; i < t->nfl; i++)
        if (t->fl[i].varying_w)
            t->fast_sse2 = 0;
#endif
}

/* att*spot at P for a light that has them (exact formulas, fast rsqrt). */
static float light_weight(const sl_eye_light *l, sl_vec3 L, float dist)
{
    float w = 1.0f;
    if (l->attenuated)
        w = sl_attenuation(l, dist);
    if (l->spot) { /* max(-L.S, 0)^e inside the cone, 0 outside */
        float c = -sl_v3_dot(L, l->S);
        if (!(c >= l->spot_cos_cutoff))
            return 0.0f;
        if (l->spot_exponent > 0.0f)
            w *= c <= 0.0f ? 0.0f : c >= 1.0f ? 1.0f : sl_fast_pow(c, l->spot_exponent);
    }
    return w;
}

/* One light's diffuse and specular at P (N, V unit). */
static sl_vec3 light_fast(const sl_tri *t, const sl_fast_light *f, const sl_lighting *env,
                          sl_vec3 P, sl_vec3 N, sl_vec3 V, float NdotV)
{
    const sl_eye_light *l = f->l;
    sl_vec3 L, c = sl_v3(0.0f, 0.0f, 0.0f);
    float w = 1.0f, NdotL, dist = 0.0f;
    if (l->directional) {
        L = l->pos;
    } else {
        sl_vec3 toL = sl_v3_sub(l->pos, P);
        float d2 = sl_v3_dot(toL, toL), rl = d2 > 0.0f ? sl_rsqrt(d2) : 0.0f;
        L = sl_v3_scale(toL, rl);
        dist = d2 * rl;
    }
    if (f->varying_w) {
        w = light_weight(l, L, dist);
        c = sl_v3_scale(f->KaIa, w);
    }
    NdotL = sl_v3_dot(N, L);
    if (!(NdotL > 0.0f))
        return c;
    c = sl_v3_add(c, sl_v3_scale(f->KdIL, w * NdotL));
    if (f->spec) {
        float base;
        if (env->form == SL_SPECULAR_REFLECT) {
            base = 2.0f * NdotL * NdotV - sl_v3_dot(L, V); /* R.V, R = 2(N.L)N - L */
        } else {
            sl_vec3 H = sl_v3_add(L, V);
            float h2 = sl_v3_dot(H, H);
            base = h2 > 0.0f ? sl_v3_dot(N, H) * sl_rsqrt(h2) : 0.0f;
        }
        c = sl_v3_add(c, sl_v3_scale(f->KsIs, w * sl_fast_spec(base, t->n, f->spec_min)));
    }
    return c;
}

#if SL_SIMD
/* light_fast of four lanes (the light without attenuation or spot): its
 * diffuse and specular, 0 in the lanes the light does not reach. */
SL_SPAN_LOOP void light_fast4(const sl_tri *t, const sl_fast_light *f, const sl_lighting *env,
                              const __m128 P[3], const __m128 N[3], const __m128 V[3],
                              __m128 NdotV, __m128 c[3])
{
    const sl_eye_light *l = f->l;
    const __m128 zero = _mm_setzero_ps();
    __m128 L[3], NdotL, lit, cl[3];
    int k;
    if (l->directional) {
        L[0] = _mm_set1_ps(l->pos.x);
        L[1] = _mm_set1_ps(l->pos.y);
        L[2] = _mm_set1_ps(l->pos.z);
    } else {
        __m128 toL[3], rl;
        toL[0] = _mm_sub_ps(_mm_set1_ps(l->pos.x), P[0]);
        toL[1] = _mm_sub_ps(_mm_set1_ps(l->pos.y), P[1]);
        toL[2] = _mm_sub_ps(_mm_set1_ps(l->pos.z), P[2]);
        rl = sse_rsqrt_pos(sse_dot(toL, toL));
        for (k = 0; k < 3; k++)
            L[k] = _mm_mul_ps(toL[k], rl);
    }
    NdotL = sse_dot(N, L);
    lit = _mm_cmpgt_ps(NdotL, zero);
    if (!_mm_movemask_ps(lit))
        return; /* the scalar loop adds (0, 0, 0) */
    cl[0] = _mm_add_ps(zero, _mm_mul_ps(_mm_set1_ps(f->KdIL.x), NdotL));
    cl[1] = _mm_add_ps(zero, _mm_mul_ps(_mm_set1_ps(f->KdIL.y), NdotL));
    cl[2] = _mm_add_ps(zero, _mm_mul_ps(_mm_set1_ps(f->KdIL.z), NdotL));
    if (f->spec) {
        __m128 base, sp;
        if (env->form == SL_SPECULAR_REFLECT) {
            base = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(2.0f), NdotL), NdotV), sse_dot(L, V));
        } else {
            __m128 H[3], h2;
            for (k = 0; k < 3; k++)
                H[k] = _mm_add_ps(L[k], V[k]);
            h2 = sse_dot(H, H);
            base = _mm_and_ps(_mm_cmpgt_ps(h2, zero), _mm_mul_ps(sse_dot(N, H), sse_rsqrt(h2)));
        }
        sp = sse_fast_spec(_mm_and_ps(lit, base), t->n, f->spec_min);
        cl[0] = _mm_add_ps(cl[0], _mm_mul_ps(_mm_set1_ps(f->KsIs.x), sp));
        cl[1] = _mm_add_ps(cl[1], _mm_mul_ps(_mm_set1_ps(f->KsIs.y), sp));
        cl[2] = _mm_add_ps(cl[2], _mm_mul_ps(_mm_set1_ps(f->KsIs.z), sp));
    }
    for (k = 0; k < 3; k++)
        c[k] = _mm_add_ps(c[k], _mm_and_ps(lit, cl[k]));
}

/* P and unit N of four lanes from the interpolants at i = x - xl, and V
 * (for the specular term only). */
SL_SPAN_LOOP void fragment4(const sl_tri *t, const sl_lighting *env, __m128 fi, const float q0[6],
                            const float dq[6], float w0, float dw, __m128 P[3], __m128 N[3],
                            __m128 V[3])
{
    const __m128 zero = _mm_setzero_ps(), sign = _mm_set1_ps(t->side ? -1.0f : 1.0f);
    __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_add_ps(_mm_set1_ps(w0), _mm_mul_ps(_mm_set1_ps(dw), fi)));
    __m128 n2;
    int k;
    for (k = 0; k < 3; k++) {
        P[k] = _mm_mul_ps(_mm_add_ps(_mm_set1_ps(q0[k]), _mm_mul_ps(_mm_set1_ps(dq[k]), fi)), inv);
        N[k] = _mm_mul_ps(_mm_mul_ps(_mm_add_ps(_mm_set1_ps(q0[3 + k]),
                                                _mm_mul_ps(_mm_set1_ps(dq[3 + k]), fi)), inv), sign);
    }
    n2 = sse_rsqrt_pos(sse_dot(N, N));
    for (k = 0; k < 3; k++)
        N[k] = _mm_mul_ps(N[k], n2);
    if (t->fast_spec && env->viewer == SL_VIEWER_LOCAL) {
        __m128 p2 = sse_dot(P, P);
        __m128 vs = _mm_and_ps(_mm_cmpgt_ps(p2, zero), _mm_sub_ps(zero, sse_rsqrt(p2)));
        for (k = 0; k < 3; k++)
            V[k] = _mm_mul_ps(P[k], vs);
    } else {
        V[0] = zero;
        V[1] = zero;
        V[2] = _mm_set1_ps(1.0f);
    }
}

/* Columns x .. x+3, the lanes of `live` (for the RGB888 + float depth framebuffer and
 * lights without attenuation or spot, t->fast_sse2): lane by lane the
 * operations of the scalar loop below, in its order. */
SL_SPAN_LOOP void phong_fast_step(const sl_renderer *r, const sl_tri *t, sl_span *s, int x,
                                  int xl, const float q0[6], const float dq[6], float w0,
                                  float dw, __m128 live)
{
    const sl_lighting *env = &r->env;
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    __m128 P[3], N[3], V[3], c[3], NdotV;
    int i, m = sse_depth_pass_live(s, x, lanes, live);
    if (!m)
        return;
    fragment4(t, env, _mm_add_ps(_mm_set1_ps((float)(x - xl)), lanes), q0, dq, w0, dw, P, N, V);
    NdotV = t->fast_spec ? sse_dot(N, V) : _mm_setzero_ps();
    c[0] = _mm_set1_ps(t->amb.x);
    c[1] = _mm_set1_ps(t->amb.y);
    c[2] = _mm_set1_ps(t->amb.z);
    for (i = 0; i < t->nfl; i++)
        light_fast4(t, &t->fl[i], env, P, N, V, NdotV, c);
    sse_store_rgb(s, x, sse_unorm8(c[0]), sse_unorm8(c[1]), sse_unorm8(c[2]), m);
}

/* Four pixels a step, then the span's last one to three columns as one
 * masked step (a phong-fast pixel costs enough that this beats the scalar
 * loop; the cheap loops of shade.c leave their tails to it).  Returns the
 * first column left to the scalar loop: past xr, except at the row's
 * right end. */
static int phong_fast_sse2(const sl_renderer *r, const sl_tri *t, sl_span *s, int from, int xl, int xr,
                           const float q0[6], const float dq[6], float w0, float dw)
{
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    __m128 live = _mm_castsi128_ps(_mm_set1_epi32(-1));
    int x;
    for (x = from; x + 3 <= xr; x += 4)
        phong_fast_step(r, t, s, x, xl, q0, dq, w0, dw, live);
    if (sse_tail_lanes(r->fb->full_width, x, xr, lanes, &live)) {
        phong_fast_step(r, t, s, x, xl, q0, dq, w0, dw, live);
        x = xr + 1;
    }
    return x;
}

#if SL_AVX2
/* light_fast4 in eight lanes. */
SL_AVX2_FN void light_fast8(const sl_tri *t, const sl_fast_light *f, const sl_lighting *env, const __m256 P[3],
                            const __m256 N[3], const __m256 V[3], __m256 NdotV, __m256 c[3])
{
    const sl_eye_light *l = f->l;
    const __m256 zero = _mm256_setzero_ps();
    __m256 L[3], NdotL, lit, cl[3];
    int k;
    if (l->directional) {
        L[0] = _mm256_set1_ps(l->pos.x);
        L[1] = _mm256_set1_ps(l->pos.y);
        L[2] = _mm256_set1_ps(l->pos.z);
    } else {
        __m256 toL[3], rl;
        toL[0] = _mm256_sub_ps(_mm256_set1_ps(l->pos.x), P[0]);
        toL[1] = _mm256_sub_ps(_mm256_set1_ps(l->pos.y), P[1]);
        toL[2] = _mm256_sub_ps(_mm256_set1_ps(l->pos.z), P[2]);
        rl = sl_rsqrt_pos8(sl_dot8(toL, toL));
        for (k = 0; k < 3; k++)
            L[k] = _mm256_mul_ps(toL[k], rl);
    }
    NdotL = sl_dot8(N, L);
    lit = _mm256_cmp_ps(NdotL, zero, _CMP_GT_OQ);
    if (!_mm256_movemask_ps(lit))
        return;
    cl[0] = _mm256_add_ps(zero, _mm256_mul_ps(_mm256_set1_ps(f->KdIL.x), NdotL));
    cl[1] = _mm256_add_ps(zero, _mm256_mul_ps(_mm256_set1_ps(f->KdIL.y), NdotL));
    cl[2] = _mm256_add_ps(zero, _mm256_mul_ps(_mm256_set1_ps(f->KdIL.z), NdotL));
    if (f->spec) {
        __m256 base, sp;
        if (env->form == SL_SPECULAR_REFLECT) {
            base = _mm256_sub_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(2.0f), NdotL), NdotV), sl_dot8(L, V));
        } else {
            __m256 H[3], h2;
            for (k = 0; k < 3; k++)
                H[k] = _mm256_add_ps(L[k], V[k]);
            h2 = sl_dot8(H, H);
            base = _mm256_and_ps(_mm256_cmp_ps(h2, zero, _CMP_GT_OQ), _mm256_mul_ps(sl_dot8(N, H), sl_rsqrt8(h2)));
        }
        sp = sl_fast_spec8(_mm256_and_ps(lit, base), t->n, f->spec_min);
        cl[0] = _mm256_add_ps(cl[0], _mm256_mul_ps(_mm256_set1_ps(f->KsIs.x), sp));
        cl[1] = _mm256_add_ps(cl[1], _mm256_mul_ps(_mm256_set1_ps(f->KsIs.y), sp));
        cl[2] = _mm256_add_ps(cl[2], _mm256_mul_ps(_mm256_set1_ps(f->KsIs.z), sp));
    }
    for (k = 0; k < 3; k++)
        c[k] = _mm256_add_ps(c[k], _mm256_and_ps(lit, cl[k]));
}

/* phong_fast_sse2 eight columns a step while the row holds eight from x
 * (the span's last step only in its columns): fragment4 and
 * phong_fast_step in eight lanes.  Returns the first column left. */
__attribute__((target("avx2,popcnt"))) static int phong_fast_avx2(const sl_renderer *r, const sl_tri *t,
                                                                  sl_span *s, int xl, int xr, const float q0[6],
                                                                  const float dq[6], float w0, float dw)
{
    const sl_lighting *env = &r->env;
    const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), zero = _mm256_setzero_ps();
    const __m256 eight = _mm256_set1_ps(8.0f), sign = _mm256_set1_ps(t->side ? -1.0f : 1.0f);
    const __m256 zr = _mm256_set1_ps(s->zr), dz = _mm256_set1_ps(s->dz);
    const int width = r->fb->full_width, local = t->fast_spec && env->viewer == SL_VIEWER_LOCAL;
    /* the centres' x, and i = x - xl, whole numbers (plus a half) stepped exactly */
    __m256 xc = _mm256_add_ps(_mm256_set1_ps((float)xl + 0.5f), lanes), fi = lanes;
    int x, k, i;
    for (x = xl; x <= xr && x + 7 < width; x += 8, xc = _mm256_add_ps(xc, eight), fi = _mm256_add_ps(fi, eight)) {
        __m256 pass, inv, n2, P[3], N[3], V[3], c[3], NdotV;
        int m = sl_depth_step8(s->zb, x, xr, xc, zr, dz, &pass);
        if (!m)
            continue;
        inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_add_ps(_mm256_set1_ps(w0), _mm256_mul_ps(_mm256_set1_ps(dw), fi)));
        for (k = 0; k < 3; k++) {
            P[k] = _mm256_mul_ps(_mm256_add_ps(_mm256_set1_ps(q0[k]), _mm256_mul_ps(_mm256_set1_ps(dq[k]), fi)), inv);
            N[k] = _mm256_mul_ps(_mm256_mul_ps(_mm256_add_ps(_mm256_set1_ps(q0[3 + k]),
                                                             _mm256_mul_ps(_mm256_set1_ps(dq[3 + k]), fi)), inv), sign);
        }
        n2 = sl_rsqrt_pos8(sl_dot8(N, N));
        for (k = 0; k < 3; k++)
            N[k] = _mm256_mul_ps(N[k], n2);
        if (local) {
            __m256 p2 = sl_dot8(P, P);
            __m256 vs = _mm256_and_ps(_mm256_cmp_ps(p2, zero, _CMP_GT_OQ), _mm256_sub_ps(zero, sl_rsqrt8(p2)));
            for (k = 0; k < 3; k++)
                V[k] = _mm256_mul_ps(P[k], vs);
        } else {
            V[0] = zero;
            V[1] = zero;
            V[2] = _mm256_set1_ps(1.0f);
        }
        NdotV = t->fast_spec ? sl_dot8(N, V) : zero;
        c[0] = _mm256_set1_ps(t->amb.x);
        c[1] = _mm256_set1_ps(t->amb.y);
        c[2] = _mm256_set1_ps(t->amb.z);
        for (i = 0; i < t->nfl; i++)
            light_fast8(t, &t->fl[i], env, P, N, V, NdotV, c);
        sl_store_step8(s->crow + 3 * (size_t)x, sl_rgb12_8(c[0], c[1], c[2]), pass, m, x, width);
    }
    return x;
}
#endif
#endif

/* The interpolants P/w, N/w and 1/w at column x are start + i * step,
 * i = x - xl: a function of the column, as the SSE2 loop computes them. */
void sl_span_phong_fast(sl_renderer *r, const sl_tri *t, sl_span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0, *s = &sp;
    const sl_lighting *env = &r->env;
    float q0[6], dq[6], w0, dw, sign = t->side ? -1.0f : 1.0f;
    int k, x = xl, i;
    sl_phong_start(t, xl, y, q0, dq, &w0, &dw);
#if SL_SIMD
#if SL_AVX2
    if (t->fast_sse2 && t->simd >= SL_SIMD_AVX2)
        x = phong_fast_avx2(r, t, s, xl, xr, q0, dq, w0, dw);
#endif
    if (t->fast_sse2)
        x = phong_fast_sse2(r, t, s, x, xl, xr, q0, dq, w0, dw);
#endif
    for (; x <= xr; x++) {
        if (sl_depth_pass(s, x)) {
            float fi = (float)(x - xl), inv = 1.0f / (w0 + dw * fi), q[6];
            sl_vec3 P, N, V = sl_v3(0.0f, 0.0f, 1.0f), c = t->amb;
            float n2, NdotV;
            for (k = 0; k < 6; k++)
                q[k] = q0[k] + dq[k] * fi;
            sl_phong_at(q, inv, sign, &P, &N);
            n2 = sl_v3_dot(N, N);
            N = sl_v3_scale(N, n2 > 0.0f ? sl_rsqrt(n2) : 0.0f);
            if (t->fast_spec && env->viewer == SL_VIEWER_LOCAL) { /* for the specular only */
                float p2 = sl_v3_dot(P, P);
                V = sl_v3_scale(P, p2 > 0.0f ? -sl_rsqrt(p2) : 0.0f);
            }
            NdotV = t->fast_spec ? sl_v3_dot(N, V) : 0.0f;
            for (i = 0; i < t->nfl; i++)
                c = sl_v3_add(c, light_fast(t, &t->fl[i], env, P, N, V, NdotV));
            sl_span_store(s, x, c);
        }
    }
}

#else
typedef int sl_no_fast_methods; /* ISO C wants something in a file */
#endif
