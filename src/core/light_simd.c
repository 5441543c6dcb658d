/* light_simd.c — Gouraud's vertex lighting, four vertices at a time (SSE2
 * builds).
 *
 * The same equation as sl_illuminate (light.c) and light_vertex
 * (vertex.c), with the same operations in the same order in each lane:
 *
 *     I = Ke + Ka*Ig + sum_i ( Ka*Ia + Kd*IL*max(N.L,0) + f_i*Ks*Is*max(R.V,0)^n )
 *
 * (or (N.H)^n), then clamped.  Square roots and divisions are IEEE (the
 * vector instructions round as the scalar ones do) and the power is the
 * scalar sl_spec_pow of each lane that needs one, so the colours are the
 * scalar code's to the bit.  Lights with distance attenuation or a spot
 * cone are the scalar code's (sl_light4_usable).
 */
#include "draw.h"
#include "simd.h"
#include "pow_simd.h"

#if SL_SIMD

typedef struct v3x4 { __m128 x, y, z; } v3x4;

SL_SPAN_LOOP __m128 dot4(v3x4 a, v3x4 b)
{
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a.x, b.x), _mm_mul_ps(a.y, b.y)), _mm_mul_ps(a.z, b.z));
}

/* sl_v3_normalize: the zero vector where |a|^2 is 0, infinite or NaN. */
SL_SPAN_LOOP v3x4 normalize4(v3x4 a)
{
    sse_normalize3(&a.x, &a.y, &a.z);
    return a;
}

SL_SPAN_LOOP v3x4 set3(sl_vec3 v)
{
    v3x4 o;
    o.x = _mm_set1_ps(v.x);
    o.y = _mm_set1_ps(v.y);
    o.z = _mm_set1_ps(v.z);
    return o;
}

int sl_light4_usable(const sl_lighting *env)
{
    int i;
    for (i = 0; i < env->nlights; i++)
        if (env->light[i].attenuated || env->light[i].spot)
            return 0;
    return 1;
}

/* One light's terms added to the lanes' sums (light.c's light_terms with
 * w = 1: no attenuation, no spot). */
SL_SPAN_LOOP void light4(const sl_lighting *env, const sl_eye_light *l, const sl_material *m, v3x4 P,
                   v3x4 N, v3x4 V, int live, v3x4 *amb, v3x4 *dif, v3x4 *spe)
{
    float n = env->gl_shininess ? sl_clampf(m->n, 0.0f, 128.0f) : m->n;
    __m128 NdotL, lit, base, pw;
    v3x4 L;
    if (l->directional) {
        L = set3(l->pos);
    } else {
        v3x4 toL;
        toL.x = _mm_sub_ps(_mm_set1_ps(l->pos.x), P.x);
        toL.y = _mm_sub_ps(_mm_set1_ps(l->pos.y), P.y);
        toL.z = _mm_sub_ps(_mm_set1_ps(l->pos.z), P.z);
        L = normalize4(toL);
    }
    NdotL = dot4(N, L);
    /* Ka*Ia + Kd*IL*max(N.L,0), w = 1 */
    amb->x = _mm_add_ps(amb->x, _mm_set1_ps((m->ka.x * l->Ia.x) * 1.0f));
    amb->y = _mm_add_ps(amb->y, _mm_set1_ps((m->ka.y * l->Ia.y) * 1.0f));
    amb->z = _mm_add_ps(amb->z, _mm_set1_ps((m->ka.z * l->Ia.z) * 1.0f));
    lit = _mm_mul_ps(_mm_set1_ps(1.0f), _mm_max_ps(NdotL, _mm_setzero_ps())); /* NaN: 0 */
    dif->x = _mm_add_ps(dif->x, _mm_mul_ps(_mm_set1_ps(m->kd.x * l->IL.x), lit));
    dif->y = _mm_add_ps(dif->y, _mm_mul_ps(_mm_set1_ps(m->kd.y * l->IL.y), lit));
    dif->z = _mm_add_ps(dif->z, _mm_mul_ps(_mm_set1_ps(m->kd.z * l->IL.z), lit));
    {
        int front = _mm_movemask_ps(_mm_cmpgt_ps(NdotL, _mm_setzero_ps())) & live;
        if (!front || !((m->ks.x > 0.0f || m->ks.y > 0.0f || m->ks.z > 0.0f) &&
                        (l->Is.x > 0.0f || l->Is.y > 0.0f || l->Is.z > 0.0f)))
            return; /* f_i = 0, or Ks*Is = 0: nothing added */
        if (env->form == SL_SPECULAR_REFLECT) {
            __m128 two = _mm_mul_ps(_mm_set1_ps(2.0f), NdotL);
            v3x4 R; /* R = 2(N.L)N - L */
            R.x = _mm_sub_ps(_mm_mul_ps(N.x, two), L.x);
            R.y = _mm_sub_ps(_mm_mul_ps(N.y, two), L.y);
            R.z = _mm_sub_ps(_mm_mul_ps(N.z, two), L.z);
            base = dot4(R, V);
        } else {
            v3x4 H; /* H = (L+V)/|L+V| */
            H.x = _mm_add_ps(L.x, V.x);
            H.y = _mm_add_ps(L.y, V.y);
            H.z = _mm_add_ps(L.z, V.z);
            base = dot4(N, normalize4(H));
        }
        pw = sl_pow4(base, n, sl_mask4(front)); /* sl_spec_pow's bits */
        /* Ks*Is*max(R.V,0)^n: 0 in the lanes facing away (0 * ... is +0 there too) */
        spe->x = _mm_add_ps(spe->x, _mm_mul_ps(_mm_set1_ps(m->ks.x * l->Is.x), pw));
        spe->y = _mm_add_ps(spe->y, _mm_mul_ps(_mm_set1_ps(m->ks.y * l->Is.y), pw));
        spe->z = _mm_add_ps(spe->z, _mm_mul_ps(_mm_set1_ps(m->ks.z * l->Is.z), pw));
    }
}

static inline __m128 load4(const sl_xvertex *const v[4], size_t off)
{
    return _mm_setr_ps(*(const float *)(const void *)((const char *)v[0] + off),
                       *(const float *)(const void *)((const char *)v[1] + off),
                       *(const float *)(const void *)((const char *)v[2] + off),
                       *(const float *)(const void *)((const char *)v[3] + off));
}

static void store_side(sl_xvertex *const v[4], int side, v3x4 c, v3x4 s)
{
    float cx[4], cy[4], cz[4], sx[4], sy[4], sz[4];
    int k;
    _mm_storeu_ps(cx, c.x); _mm_storeu_ps(cy, c.y); _mm_storeu_ps(cz, c.z);
    _mm_storeu_ps(sx, s.x); _mm_storeu_ps(sy, s.y); _mm_storeu_ps(sz, s.z);
    for (k = 0; k < 4; k++) {
        v[k]->color[side] = sl_v3(cx[k], cy[k], cz[k]);
        v[k]->spec[side] = sl_v3(sx[k], sy[k], sz[k]);
    }
}

void sl_shade4(const sl_lighting *env, const sl_material *m, int sep_spec, const __m128 p[3],
               const __m128 n[3], int live, __m128 col[3], __m128 sec[3])
{
    v3x4 P, N, V, amb, dif, spe, c;
    int i;
    P.x = p[0]; P.y = p[1]; P.z = p[2];
    N.x = n[0]; N.y = n[1]; N.z = n[2];
    if (env->viewer == SL_VIEWER_INFINITE) {
        V = set3(sl_v3(0.0f, 0.0f, 1.0f));
    } else { /* V = normalize(-P) */
        __m128 sign = _mm_set1_ps(-0.0f);
        V.x = _mm_xor_ps(P.x, sign);
        V.y = _mm_xor_ps(P.y, sign);
        V.z = _mm_xor_ps(P.z, sign);
        V = normalize4(V);
    }
    N = normalize4(N);
    amb = set3(sl_v3_mul(m->ka, env->global_ambient)); /* Ka*Ig */
    dif = spe = set3(sl_v3(0.0f, 0.0f, 0.0f));
    for (i = 0; i < env->nlights; i++)
        light4(env, &env->light[i], m, P, N, V, live, &amb, &dif, &spe);
    /* Ke + the sums, clamped: apart (primary, secondary) or together */
    c.x = _mm_add_ps(_mm_set1_ps(m->ke.x), amb.x);
    c.y = _mm_add_ps(_mm_set1_ps(m->ke.y), amb.y);
    c.z = _mm_add_ps(_mm_set1_ps(m->ke.z), amb.z);
    if (sep_spec) {
        col[0] = sse_clamp01(_mm_add_ps(c.x, dif.x));
        col[1] = sse_clamp01(_mm_add_ps(c.y, dif.y));
        col[2] = sse_clamp01(_mm_add_ps(c.z, dif.z));
        sec[0] = sse_clamp01(spe.x);
        sec[1] = sse_clamp01(spe.y);
        sec[2] = sse_clamp01(spe.z);
    } else {
        col[0] = sse_clamp01(_mm_add_ps(c.x, _mm_add_ps(dif.x, spe.x)));
        col[1] = sse_clamp01(_mm_add_ps(c.y, _mm_add_ps(dif.y, spe.y)));
        col[2] = sse_clamp01(_mm_add_ps(c.z, _mm_add_ps(dif.z, spe.z)));
        sec[0] = sec[1] = sec[2] = _mm_setzero_ps();
    }
}

/* The colour of one side of four vertices (v may repeat), lit with m:
 * what light_vertex stores. */
static void light_side(const sl_draw *d, const sl_material *m, sl_xvertex *const v[4], int side)
{
    const size_t pe = offsetof(sl_xvertex, eye), pn = offsetof(sl_xvertex, n);
    __m128 P[3], N[3], col[3], sec[3];
    v3x4 c, s;
    int k;
    for (k = 0; k < 3; k++) {
        P[k] = load4((const sl_xvertex *const *)v, pe + 4 * (size_t)k);
        N[k] = load4((const sl_xvertex *const *)v, pn + 4 * (size_t)k);
        if (side) /* the back: -N */
            N[k] = _mm_xor_ps(N[k], _mm_set1_ps(-0.0f));
    }
    sl_shade4(&d->r->env, m, d->sep_spec, P, N, 15, col, sec);
    c.x = col[0]; c.y = col[1]; c.z = col[2];
    s.x = sec[0]; s.y = sec[1]; s.z = sec[2];
    store_side(v, side, c, s);
}

void sl_light4(const sl_draw *d, const sl_material *front, const sl_material *back,
               sl_xvertex *const v[4])
{
    light_side(d, front, v, 0);
    if (d->two_sided)
        light_side(d, back, v, 1);
}

/* sl_flat_color of four triangles of the batch: textbook, the face at its
 * centroid with its geometric normal; GL, the last corner's colour. */
void sl_flat4(const sl_draw *d, sl_batch *b, int k, const sl_material *m)
{
    const sl_xvertex *v[3][4];
    __m128 P[3], N[3], col[3], sec[3], side;
    float out[3][4];
    int l, c;
    for (l = 0; l < 4; l++) { /* the corners in the order they came */
        int back = b->back_face[k + l];
        v[0][l] = sl_batch_corner(b, k + l, 0);
        v[1][l] = sl_batch_corner(b, k + l, back ? 2 : 1);
        v[2][l] = sl_batch_corner(b, k + l, back ? 1 : 2);
    }
    if (d->r->opts.lighting == SL_LIGHTING_GL) {
        for (c = 0; c < 3; c++) {
            P[c] = load4(v[2], offsetof(sl_xvertex, eye) + 4 * (size_t)c);
            N[c] = load4(v[2], offsetof(sl_xvertex, n) + 4 * (size_t)c);
        }
    } else {
        v3x4 e[3], a, bb, n;
        for (l = 0; l < 3; l++) {
            e[l].x = load4(v[l], offsetof(sl_xvertex, eye));
            e[l].y = load4(v[l], offsetof(sl_xvertex, eye) + 4);
            e[l].z = load4(v[l], offsetof(sl_xvertex, eye) + 8);
        }
        a.x = _mm_sub_ps(e[1].x, e[0].x); a.y = _mm_sub_ps(e[1].y, e[0].y); a.z = _mm_sub_ps(e[1].z, e[0].z);
        bb.x = _mm_sub_ps(e[2].x, e[0].x); bb.y = _mm_sub_ps(e[2].y, e[0].y); bb.z = _mm_sub_ps(e[2].z, e[0].z);
        /* sl_v3_cross, then sl_v3_normalize */
        n.x = _mm_sub_ps(_mm_mul_ps(a.y, bb.z), _mm_mul_ps(a.z, bb.y));
        n.y = _mm_sub_ps(_mm_mul_ps(a.z, bb.x), _mm_mul_ps(a.x, bb.z));
        n.z = _mm_sub_ps(_mm_mul_ps(a.x, bb.y), _mm_mul_ps(a.y, bb.x));
        n = normalize4(n);
        N[0] = n.x; N[1] = n.y; N[2] = n.z;
        /* the centroid: ((a + b) + c) * (1/3) */
        P[0] = _mm_mul_ps(_mm_add_ps(_mm_add_ps(e[0].x, e[1].x), e[2].x), _mm_set1_ps(1.0f / 3.0f));
        P[1] = _mm_mul_ps(_mm_add_ps(_mm_add_ps(e[0].y, e[1].y), e[2].y), _mm_set1_ps(1.0f / 3.0f));
        P[2] = _mm_mul_ps(_mm_add_ps(_mm_add_ps(e[0].z, e[1].z), e[2].z), _mm_set1_ps(1.0f / 3.0f));
    }
    side = _mm_castsi128_ps(_mm_slli_epi32(_mm_setr_epi32(b->side[k], b->side[k + 1], b->side[k + 2],
                                                          b->side[k + 3]), 31));
    for (c = 0; c < 3; c++) /* the back: -N */
        N[c] = _mm_xor_ps(N[c], side);
    sl_shade4(&d->r->env, m, d->sep_spec, P, N, 15, col, sec);
    for (c = 0; c < 3; c++)
        _mm_storeu_ps(out[c], d->sep_spec ? _mm_add_ps(col[c], sec[c]) : col[c]);
    for (l = 0; l < 4; l++)
        b->flat[k + l] = sl_v3(out[0][l], out[1][l], out[2][l]);
}

#endif
