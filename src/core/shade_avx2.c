/* shade_avx2.c — the illumination equation eight lanes at a time (AVX2,
 * chosen at run time: sl_renderer.simd = SL_SIMD_AVX2): exact Phong's
 * tiny triangles and spans, and Gouraud's vertices.
 *
 * raster_batch.c's phong_tiny draws a tiny triangle as four-column groups
 * and evaluates the equation in four lanes (sl_shade4).  Here a step is a
 * 4x2 stamp (boxes at most four columns wide) or 8x1 (up to eight), and
 * the passing fragments wait on a queue, whose groups of eight are
 * shaded SL_FRAGQ_GROUPS at a time by equation_groups, stage by stage (a
 * span's steps, and the vertices of a batch, likewise):
 * sl_illuminate's operations in the same order in each lane, IEEE single
 * precision, no fused multiply-add, the power in lanes (pow_simd.h, the
 * scalar power's bits).  The bytes are those of the scalar loops.
 */
#include <stddef.h>
#include <string.h>
#include "batch.h"
#include "pow_simd.h"

#if SL_SIMD && SL_AVX2
#define AVX2_FN SL_AVX2_FN

typedef struct v3x8 { __m256 x, y, z; } v3x8;

AVX2_FN __m256 dot8(v3x8 a, v3x8 b)
{
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a.x, b.x), _mm256_mul_ps(a.y, b.y)),
                         _mm256_mul_ps(a.z, b.z));
}

/* sl_v3_normalize: the zero vector where |a|^2 is 0, infinite or NaN. */
AVX2_FN v3x8 normalize8(v3x8 a)
{
    __m256 len2 = dot8(a, a);
    __m256 ok = _mm256_and_ps(_mm256_cmp_ps(len2, _mm256_setzero_ps(), _CMP_GT_OQ),
                              _mm256_cmp_ps(len2, _mm256_set1_ps(INFINITY), _CMP_LT_OQ));
    __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_sqrt_ps(len2));
    a.x = _mm256_and_ps(ok, _mm256_mul_ps(a.x, inv));
    a.y = _mm256_and_ps(ok, _mm256_mul_ps(a.y, inv));
    a.z = _mm256_and_ps(ok, _mm256_mul_ps(a.z, inv));
    return a;
}

AVX2_FN v3x8 set3_8(sl_vec3 v)
{
    v3x8 o;
    o.x = _mm256_set1_ps(v.x);
    o.y = _mm256_set1_ps(v.y);
    o.z = _mm256_set1_ps(v.z);
    return o;
}

/* What the equation takes of the lights and the material, in all lanes
 * (batch.h's sl_phong_k), made once a span, a material's fragments on the
 * queue or eight vertices (the loops' stores through byte pointers would
 * make the compiler read them again every step).  The ambient sum is the
 * same in every lane, so it is added up here, in equation_groups' order. */
typedef sl_light_k light_k;
typedef sl_phong_k phong_k;

AVX2_FN void phong_k_init(const sl_lighting *env, const sl_material *m, int sep, phong_k *k)
{
    float a[3];
    int i;
    a[0] = m->ka.x * env->global_ambient.x; /* Ka*Ig */
    a[1] = m->ka.y * env->global_ambient.y;
    a[2] = m->ka.z * env->global_ambient.z;
    k->n = env->gl_shininess ? sl_clampf(m->n, 0.0f, 128.0f) : m->n;
    k->nlights = env->nlights;
    k->infinite = env->viewer == SL_VIEWER_INFINITE;
    k->reflect = env->form == SL_SPECULAR_REFLECT;
    k->sep = sep;
    for (i = 0; i < env->nlights; i++) {
        const sl_eye_light *l = &env->light[i];
        light_k *o = &k->l[i];
        a[0] = a[0] + (m->ka.x * l->Ia.x) * 1.0f; /* + Ka*Ia */
        a[1] = a[1] + (m->ka.y * l->Ia.y) * 1.0f;
        a[2] = a[2] + (m->ka.z * l->Ia.z) * 1.0f;
        o->directional = l->directional;
        o->pos[0] = _mm256_set1_ps(l->pos.x);
        o->pos[1] = _mm256_set1_ps(l->pos.y);
        o->pos[2] = _mm256_set1_ps(l->pos.z);
        o->kdIL[0] = _mm256_set1_ps(m->kd.x * l->IL.x);
        o->kdIL[1] = _mm256_set1_ps(m->kd.y * l->IL.y);
        o->kdIL[2] = _mm256_set1_ps(m->kd.z * l->IL.z);
        o->ksIs[0] = _mm256_set1_ps(m->ks.x * l->Is.x);
        o->ksIs[1] = _mm256_set1_ps(m->ks.y * l->Is.y);
        o->ksIs[2] = _mm256_set1_ps(m->ks.z * l->Is.z);
        o->spec = (m->ks.x > 0.0f || m->ks.y > 0.0f || m->ks.z > 0.0f) &&
                  (l->Is.x > 0.0f || l->Is.y > 0.0f || l->Is.z > 0.0f);
    }
    k->amb[0] = _mm256_set1_ps(m->ke.x + a[0]); /* Ke + the ambient sum */
    k->amb[1] = _mm256_set1_ps(m->ke.y + a[1]);
    k->amb[2] = _mm256_set1_ps(m->ke.z + a[2]);
}

/* V = normalize(-P), or (0, 0, 1) for the infinite viewer. */
AVX2_FN v3x8 view8(const phong_k *k, v3x8 P)
{
    __m256 sign = _mm256_set1_ps(-0.0f);
    if (k->infinite)
        return set3_8(sl_v3(0.0f, 0.0f, 1.0f));
    P.x = _mm256_xor_ps(P.x, sign);
    P.y = _mm256_xor_ps(P.y, sign);
    P.z = _mm256_xor_ps(P.z, sign);
    return normalize8(P);
}

/* One light (light_simd.c's light4, w = 1): N.L and the diffuse sum in the
 * lanes; returns its lanes in front (of live), with the specular base
 * ((R.V) or (N.H)) there in *base (+0 in the lanes not in front, of live
 * or not: their power 0); 0 when no specular term is added (f_i = 0 in
 * every lane, or Ks*Is = 0). */
AVX2_FN int light_stage(const phong_k *k, const light_k *l, v3x8 P, v3x8 N, v3x8 V, int live,
                        v3x8 *dif, __m256 *base)
{
    __m256 NdotL, lit, fv;
    v3x8 L;
    int front;
    if (l->directional) {
        L.x = l->pos[0];
        L.y = l->pos[1];
        L.z = l->pos[2];
    } else {
        v3x8 toL;
        toL.x = _mm256_sub_ps(l->pos[0], P.x);
        toL.y = _mm256_sub_ps(l->pos[1], P.y);
        toL.z = _mm256_sub_ps(l->pos[2], P.z);
        L = normalize8(toL);
    }
    NdotL = dot8(N, L);
    /* Kd*IL*max(N.L,0) */
    lit = _mm256_mul_ps(_mm256_set1_ps(1.0f), _mm256_max_ps(NdotL, _mm256_setzero_ps()));
    dif->x = _mm256_add_ps(dif->x, _mm256_mul_ps(l->kdIL[0], lit));
    dif->y = _mm256_add_ps(dif->y, _mm256_mul_ps(l->kdIL[1], lit));
    dif->z = _mm256_add_ps(dif->z, _mm256_mul_ps(l->kdIL[2], lit));
    fv = _mm256_cmp_ps(NdotL, _mm256_setzero_ps(), _CMP_GT_OQ);
    front = _mm256_movemask_ps(fv) & live;
    if (!front || !l->spec)
        return 0;
    if (k->reflect) { /* R = 2(N.L)N - L, R.V */
        __m256 two = _mm256_mul_ps(_mm256_set1_ps(2.0f), NdotL);
        v3x8 R;
        R.x = _mm256_sub_ps(_mm256_mul_ps(N.x, two), L.x);
        R.y = _mm256_sub_ps(_mm256_mul_ps(N.y, two), L.y);
        R.z = _mm256_sub_ps(_mm256_mul_ps(N.z, two), L.z);
        *base = _mm256_and_ps(fv, dot8(R, V));
    } else { /* H = (L+V)/|L+V|, N.H */
        v3x8 H;
        H.x = _mm256_add_ps(L.x, V.x);
        H.y = _mm256_add_ps(L.y, V.y);
        H.z = _mm256_add_ps(L.z, V.z);
        *base = _mm256_and_ps(fv, dot8(N, normalize8(H)));
    }
    return front;
}

/* Ks*Is*max(base,0)^n of the lanes of front added to *spe (the lanes past
 * live are not written: what they add does not count). */
AVX2_FN void spec_stage(const phong_k *k, const light_k *l, __m256 base, int front, v3x8 *spe)
{
    __m256 pw = sl_pow8(base, k->n, sl_mask8(front)); /* sl_spec_pow's bits */
    spe->x = _mm256_add_ps(spe->x, _mm256_mul_ps(l->ksIs[0], pw));
    spe->y = _mm256_add_ps(spe->y, _mm256_mul_ps(l->ksIs[1], pw));
    spe->z = _mm256_add_ps(spe->z, _mm256_mul_ps(l->ksIs[2], pw));
}

/* Ke + the sums, clamped together, or apart and then summed. */
AVX2_FN void colour8(const phong_k *k, v3x8 dif, v3x8 spe, __m256 c[3])
{
    if (k->sep) {
        c[0] = _mm256_add_ps(sl_clamp01_8(_mm256_add_ps(k->amb[0], dif.x)), sl_clamp01_8(spe.x));
        c[1] = _mm256_add_ps(sl_clamp01_8(_mm256_add_ps(k->amb[1], dif.y)), sl_clamp01_8(spe.y));
        c[2] = _mm256_add_ps(sl_clamp01_8(_mm256_add_ps(k->amb[2], dif.z)), sl_clamp01_8(spe.z));
    } else {
        c[0] = sl_clamp01_8(_mm256_add_ps(k->amb[0], _mm256_add_ps(dif.x, spe.x)));
        c[1] = sl_clamp01_8(_mm256_add_ps(k->amb[1], _mm256_add_ps(dif.y, spe.y)));
        c[2] = sl_clamp01_8(_mm256_add_ps(k->amb[2], _mm256_add_ps(dif.z, spe.z)));
    }
}

/* ---- the equation over groups of eight, stage by stage -----------------
 * The equation for one group of eight is one long dependency chain (three
 * normalizations, the power: a few hundred cycles), longer than the
 * processor's window holds of the next group, so one group at a time runs
 * at the chain's latency.  equation_groups takes up to SL_FRAGQ_GROUPS
 * groups and runs each stage over all of them before the next, so that
 * their chains overlap.  Each lane goes through sl_shade4's operations in
 * the same order (the ambient sum, the same in every lane, once for all),
 * so the bytes are the four-lane loops'. */

AVX2_FN v3x8 load3_8(const float *const v[6], int k, int g)
{
    v3x8 o;
    o.x = _mm256_loadu_ps(v[k] + 8 * g);
    o.y = _mm256_loadu_ps(v[k + 1] + 8 * g);
    o.z = _mm256_loadu_ps(v[k + 2] + 8 * g);
    return o;
}

/* The colours (sl_terms_color) of groups 0..G-1: P, N (not yet
 * normalized) of group g at v[k] + 8 g, live[g] its lanes; as pixels
 * (sl_rgb8_8) in px[g], or with px NULL as colours in c[g]. */
AVX2_FN void equation_groups(const phong_k *k, const float *const v[6], const int *live, int G,
                             __m256i *px, __m256 (*c)[3])
{
    const __m256 zero = _mm256_setzero_ps();
    const v3x8 V0 = set3_8(sl_v3(0.0f, 0.0f, 1.0f)); /* the infinite viewer's, every group's */
    v3x8 V[SL_FRAGQ_GROUPS], N[SL_FRAGQ_GROUPS], dif[SL_FRAGQ_GROUPS], spe[SL_FRAGQ_GROUPS];
    __m256 base[SL_FRAGQ_GROUPS];
    int front[SL_FRAGQ_GROUPS], g, i;
    for (g = 0; g < G; g++) { /* V, and N normalized; the sums 0 (member by member: gcc makes a
                                 struct's copy of 16-byte halves) */
        if (!k->infinite)
            V[g] = view8(k, load3_8(v, 0, g));
        N[g] = normalize8(load3_8(v, 3, g));
        dif[g].x = zero;
        dif[g].y = zero;
        dif[g].z = zero;
        spe[g].x = zero;
        spe[g].y = zero;
        spe[g].z = zero;
    }
    for (i = 0; i < k->nlights; i++) {
        for (g = 0; g < G; g++) {
            base[g] = _mm256_setzero_ps();
            front[g] = light_stage(k, &k->l[i], load3_8(v, 0, g), N[g], k->infinite ? V0 : V[g], live[g],
                                   &dif[g], &base[g]);
        }
        for (g = 0; g < G; g++)
            if (front[g])
                spec_stage(k, &k->l[i], base[g], front[g], &spe[g]);
    }
    for (g = 0; g < G; g++) {
        __m256 cg[3];
        colour8(k, dif[g], spe[g], px ? cg : c[g]);
        if (px)
            px[g] = sl_rgb8_8(cg[0], cg[1], cg[2]);
    }
}

/* The pixel r | g << 8 | b << 16 at p: two bytes, then one. */
static inline void store_px(uint8_t *p, uint32_t v)
{
    uint16_t lo = (uint16_t)v;
    memcpy(p, &lo, 2);
    p[2] = (uint8_t)(v >> 16);
}

/* The pixels of the eight lanes of rgb (r | g << 8 | b << 16) at color +
 * off[0..7], in order: two bytes and one of each lane. */
AVX2_FN void store8_px(uint8_t *color, const int32_t *off, __m256i rgb)
{
    const __m128i lo = _mm256_castsi256_si128(rgb), hi = _mm256_extracti128_si256(rgb, 1);
#define SL_PX(k, h, j) do { \
        uint8_t *p = color + off[k]; \
        uint16_t w = (uint16_t)_mm_extract_epi16(h, 2 * (j)); \
        memcpy(p, &w, 2); \
        p[2] = (uint8_t)_mm_extract_epi8(h, 4 * (j) + 2); \
    } while (0)
    SL_PX(0, lo, 0); SL_PX(1, lo, 1); SL_PX(2, lo, 2); SL_PX(3, lo, 3);
    SL_PX(4, hi, 0); SL_PX(5, hi, 1); SL_PX(6, hi, 2); SL_PX(7, hi, 3);
#undef SL_PX
}

/* Shades the queue's first `count` fragments (at most 8 SL_FRAGQ_GROUPS)
 * and writes their pixels, in the queue's order.  Not inlined: in the
 * stamps' loop its registers would be theirs (their counters spilled). */
__attribute__((target("avx2,popcnt"), noinline)) static void shade_queued(const sl_renderer *r, sl_fragq *fq, int count)
{
    const float *const v[6] = {fq->v[0], fq->v[1], fq->v[2], fq->v[3], fq->v[4], fq->v[5]};
    uint8_t *color = r->fb->color;
    uint32_t px[8];
    __m256i pg[SL_FRAGQ_GROUPS];
    int live[SL_FRAGQ_GROUPS], G = (count + 7) / 8, g, k;
    for (g = 0; g < G; g++)
        live[g] = count - 8 * g >= 8 ? 255 : (1 << (count - 8 * g)) - 1;
    equation_groups(&fq->k, v, live, G, pg, NULL);
    for (g = 0; g < count / 8; g++) /* a whole group's straight from the lanes */
        store8_px(color, fq->off + 8 * g, pg[g]);
    if (count & 7) {
        _mm256_storeu_si256((__m256i *)(void *)px, pg[g]);
        for (k = 0; k < (count & 7); k++)
            store_px(color + fq->off[8 * g + k], px[k]);
    }
}

__attribute__((target("avx2,popcnt"))) void sl_phong_drain8(const sl_renderer *r, sl_fragq *fq)
{
    if (fq->n)
        shade_queued(r, fq, fq->n);
    fq->n = 0;
}

/* P and N of the queue's fragments from..n-1, lane l's (the lanes past
 * n too: numbers, overwritten before they count), from their centres as
 * the stamps had them: each plane (a0 + dy*yc) + dx*xc; P = (P/w) w, N =
 * ((N/w) w) side (1, or -1 for the back). */
AVX2_FN void interp8(const group8 *q, int l, sl_fragq *fq, int from, int n, float side)
{
    const __m256 sign = _mm256_set1_ps(side);
    int i;
    for (i = from; i < n; i += 8) {
        __m256 xc = _mm256_loadu_ps(fq->xc + i), yc = _mm256_loadu_ps(fq->yc + i), inv;
#define SL_PL(p) _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps((p)[0][l]), _mm256_mul_ps(_mm256_set1_ps((p)[2][l]), yc)), \
                               _mm256_mul_ps(_mm256_set1_ps((p)[1][l]), xc))
        inv = _mm256_div_ps(_mm256_set1_ps(1.0f), SL_PL(q->pl[0]));
        _mm256_storeu_ps(fq->v[0] + i, _mm256_mul_ps(SL_PL(q->pv[0]), inv)); /* unrolled: -O2 keeps loops */
        _mm256_storeu_ps(fq->v[1] + i, _mm256_mul_ps(SL_PL(q->pv[1]), inv));
        _mm256_storeu_ps(fq->v[2] + i, _mm256_mul_ps(SL_PL(q->pv[2]), inv));
        _mm256_storeu_ps(fq->v[3] + i, _mm256_mul_ps(_mm256_mul_ps(SL_PL(q->pv[3]), inv), sign));
        _mm256_storeu_ps(fq->v[4] + i, _mm256_mul_ps(_mm256_mul_ps(SL_PL(q->pv[4]), inv), sign));
        _mm256_storeu_ps(fq->v[5] + i, _mm256_mul_ps(_mm256_mul_ps(SL_PL(q->pv[5]), inv), sign));
#undef SL_PL
    }
}

/* The queue's fragments shaded, then its material m. */
__attribute__((target("avx2,popcnt"), noinline)) static void queue_material(const sl_renderer *r, sl_fragq *fq,
                                                                           const sl_material *m)
{
    sl_phong_drain8(r, fq);
    fq->mat = m;
    phong_k_init(&r->env, m, r->opts.separate_specular != 0, &fq->k);
}

/* The fragments of lanes pm (xc, yc: their centres, the same yc in every
 * lane when wide; off: their pixels) onto lane l's queue, fq, *np of them
 * there (fq->n is the caller's to set: kept in a register, not read again
 * after each store), eight groups shaded once there are that many; *from:
 * its first fragment not yet interpolated. */
AVX2_FN void enqueue(const sl_renderer *r, const group8 *q, int l, float side, sl_fragq *fq, int *np, int pm,
                     __m256 xc, __m256 yc, __m256i off, int wide, int *from)
{
    __m256i perm = sl_compress_perm8(pm);
    int n = *np;
    _mm256_storeu_ps(fq->xc + n, _mm256_permutevar8x32_ps(xc, perm));
    _mm256_storeu_ps(fq->yc + n, wide ? yc : _mm256_permutevar8x32_ps(yc, perm));
    _mm256_storeu_si256((__m256i *)(void *)(fq->off + n), _mm256_permutevar8x32_epi32(off, perm));
    n += __builtin_popcount((unsigned)pm);
    if (n >= 8 * SL_FRAGQ_GROUPS) {
        const int full = 8 * SL_FRAGQ_GROUPS;
        interp8(q, l, fq, *from, n, side);
        shade_queued(r, fq, full);
        n -= full;
        *from = n;
#define SL_FRONT(k) _mm256_storeu_ps(fq->v[k], _mm256_loadu_ps(fq->v[k] + full))
        SL_FRONT(0); SL_FRONT(1); SL_FRONT(2); SL_FRONT(3); SL_FRONT(4); SL_FRONT(5); /* the rest to the front */
#undef SL_FRONT
        _mm256_storeu_si256((__m256i *)(void *)fq->off,
                            _mm256_loadu_si256((const __m256i *)(const void *)(fq->off + full)));
    }
    *np = n;
}

/* What the stamps take of the frame, the same for all of a group's lanes
 * (made once a group: the loops' stores through vector pointers would
 * make the compiler read the frame's fields again each lane). */
typedef struct stamp_env {
    __m256i loff[2];              /* each lane's pixel from the step's first, 3 bytes a column: 4x2
                                     (the upper four the row above), 8x1 */
    float side[8];                /* the lanes' N sign: 1, or -1 for the back */
    float *depth;
    ptrdiff_t width, stride;
} stamp_env;

/* Lane l of the group, columns x0..x1 (at most eight, xoff on from its
 * box's first) and rows row..last: 4x2 stamps (wide 0) or 8x1 (wide 1);
 * the passing fragments onto the queue fq. */
AVX2_FN long phong8(const sl_renderer *r, const group8 *q, sl_fragq *fq, const stamp_env *env, int l, int x0,
                    int x1, int row, const int last, const int wide, int xoff)
{
    const sl_material *m = q->b->mat[q->g + l];
    const int rows = wide ? 1 : 2;
    int from, n;
    /* each lane's pixel's offset in the colour rows (32 bits, as the queue has it), stepped a row */
    __m256i co = _mm256_add_epi32(_mm256_set1_epi32((int)(q->co[l] + 3 * xoff)), env->loff[wide]);
    const ptrdiff_t hz = wide ? 4 : -env->width;
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m128 xc4 = _mm_add_ps(_mm_set1_ps((float)x0 + 0.5f), _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f));
    const __m256 xc = wide ? _mm256_set_m128(_mm_add_ps(xc4, _mm_set1_ps(4.0f)), xc4) : _mm256_set_m128(xc4, xc4);
    const __m256 up = wide ? _mm256_setzero_ps() : _mm256_setr_ps(0, 0, 0, 0, 1, 1, 1, 1);
    /* the lanes past the columns: the sign bit, as if outside an edge */
    const __m256i past = _mm256_cmpgt_epi32(wide ? lanes : _mm256_and_si256(lanes, _mm256_set1_epi32(3)),
                                            _mm256_set1_epi32(x1 - x0));
    const __m256 cz = _mm256_mul_ps(_mm256_set1_ps(q->zdx[l]), xc);
    __m256i e[3], st[3];
    long fragments = 0;
    if (fq->mat != m) /* the queue holds one material's fragments */
        queue_material(r, fq, m);
    from = n = fq->n;
    sl_edges8(q, l, 0, wide, xoff, &e[0], &st[0]);
    sl_edges8(q, l, 1, wide, xoff, &e[1], &st[1]);
    sl_edges8(q, l, 2, wide, xoff, &e[2], &st[2]);
    float *zb = env->depth + q->zo[l] + xoff;
    const ptrdiff_t zstep = rows * env->width;
    const __m256i cstep = _mm256_set1_epi32((int)(rows * env->stride));
    /* each lane's row centre, (float)row + 0.5f: exact, so stepped */
    __m256 yc = _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps((float)row), up), _mm256_set1_ps(0.5f));
    const __m256 ystep = _mm256_set1_ps((float)rows);
    for (; row <= last; row += rows, zb -= zstep, co = _mm256_sub_epi32(co, cstep), yc = _mm256_add_ps(yc, ystep)) {
        /* a lane is in when no edge function (nor past) has its sign bit */
        const __m256i out = _mm256_or_si256(_mm256_or_si256(e[0], e[1]), _mm256_or_si256(e[2], past));
        int cm = _mm256_movemask_ps(_mm256_castsi256_ps(out)) ^ 255, upper = wide || row < last, pm;
        __m256 z, old, pass;
        e[0] = _mm256_add_epi32(e[0], st[0]);
        e[1] = _mm256_add_epi32(e[1], st[1]);
        e[2] = _mm256_add_epi32(e[2], st[2]);
        if (!upper)
            cm &= 15; /* the box's last row: the upper lanes are past it */
        if (!cm)
            continue;
        fragments += __builtin_popcount((unsigned)cm);
        z = sl_clamp01_8(_mm256_add_ps(_mm256_add_ps(_mm256_set1_ps(q->za0[l]),
                                                  _mm256_mul_ps(_mm256_set1_ps(q->zdy[l]), yc)), cz));
        /* (8x1: the eight depths at once, all in the row: sl_batch_takes) */
        old = wide ? _mm256_loadu_ps(zb)
                   : _mm256_set_m128(upper ? _mm_loadu_ps(zb + hz) : _mm_loadu_ps(zb), _mm_loadu_ps(zb));
        /* (blendv takes the sign bit: nearer, and in) */
        pass = _mm256_andnot_ps(_mm256_castsi256_ps(out), _mm256_cmp_ps(z, old, _CMP_LT_OQ));
        if (!(pm = _mm256_movemask_ps(pass) & cm))
            continue;
        sl_stamp_depths(zb, hz, _mm256_blendv_ps(old, z, pass), pm, wide);
        enqueue(r, q, l, env->side[l], fq, &n, pm, xc, yc, co, wide, &from);
    }
    interp8(q, l, fq, from, n, env->side[l]);
    fq->n = n;
    return fragments;
}

/* Lane l's box wider than eight columns, in pieces of eight. */
__attribute__((target("avx2,popcnt"), noinline)) static long phong8_pieces(const sl_renderer *r, const group8 *q,
                                                                          sl_fragq *fq, const stamp_env *env,
                                                                          int l, int x0, int x1, int y0, int y1)
{
    long fragments = 0;
    int xoff;
    for (xoff = 0; x0 + xoff <= x1; xoff += 8) {
        int p0 = x0 + xoff, p1 = p0 + 7 < x1 ? p0 + 7 : x1;
        fragments += p1 - p0 < 4 ? phong8(r, q, fq, env, l, p0, p1, y0, y1, 0, xoff)
                                 : phong8(r, q, fq, env, l, p0, p1, y0, y1, 1, xoff);
    }
    return fragments;
}

__attribute__((target("avx2,popcnt"))) long sl_phong_group8(const sl_renderer *r, const group8 *q)
{
    const sl_framebuffer *fb = r->fb;
    const sl_batch *b = q->b;
    const __m256i col3 = _mm256_setr_epi32(0, 3, 6, 9, 0, 3, 6, 9);
    sl_fragq *fq = q->fq;
    stamp_env env;
    long fragments = 0;
    int l;
    env.depth = fb->depth;
    env.width = fb->full_width;
    env.stride = (ptrdiff_t)fb->stride;
    env.loff[0] = _mm256_add_epi32(col3, _mm256_setr_epi32(0, 0, 0, 0, (int)-env.stride, (int)-env.stride,
                                                          (int)-env.stride, (int)-env.stride));
    env.loff[1] = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21);
    _mm256_storeu_ps(env.side, _mm256_blendv_ps(_mm256_set1_ps(-1.0f), _mm256_set1_ps(1.0f),
                                                _mm256_castsi256_ps(_mm256_cmpeq_epi32(
                                                    _mm256_loadu_si256((const __m256i *)(const void *)&b->side[q->g]),
                                                    _mm256_setzero_si256()))));
    for (l = 0; l < q->n; l++) {
        const int k = q->g + l, x0 = b->box[0][k], x1 = b->box[1][k], y0 = b->box[2][k], y1 = b->box[3][k];
        if (x1 - x0 >= 8)
            fragments += phong8_pieces(r, q, fq, &env, l, x0, x1, y0, y1);
        else if (x1 - x0 < 4)
            fragments += phong8(r, q, fq, &env, l, x0, x1, y0, y1, 0, 0);
        else
            fragments += phong8(r, q, fq, &env, l, x0, x1, y0, y1, 1, 0);
    }
    return fragments;
}

/* 1 when the equation reads P: a light at a point, or the local viewer. */
AVX2_FN int reads_p(const phong_k *k)
{
    int i;
    if (!k->infinite)
        return 1;
    for (i = 0; i < k->nlights; i++)
        if (!k->l[i].directional)
            return 1;
    return 0;
}

/* Gouraud's vertices (no separate specular): light_vertex's colours c of
 * groups 0..G-1 for one side (the back: -N), their eye-space P in
 * buf[0..2] and unit N in N[g]. */
AVX2_FN void side_colours(const phong_k *k, int side, int G, const __m256 (*N)[3], float (*buf)[8 * SL_FRAGQ_GROUPS],
                          __m256 (*c)[3])
{
    const __m256 sign = _mm256_set1_ps(-0.0f);
    const float *const pn[6] = {buf[0], buf[1], buf[2], buf[3], buf[4], buf[5]};
    const int live[SL_FRAGQ_GROUPS] = {255, 255, 255, 255, 255, 255, 255, 255};
    int g, j;
    for (g = 0; g < G; g++)
        for (j = 0; j < 3; j++)
            _mm256_storeu_ps(buf[3 + j] + 8 * g, side ? _mm256_xor_ps(N[g][j], sign) : N[g][j]);
    equation_groups(k, pn, live, G, NULL, c);
}

/* The lighting's constants of a batch's materials: pk[0] front, pk[1] the
 * back (two-sided); the number of sides; *p: whether P is read (else its
 * rows in buf are zeros; the lights and viewer are both sides'). */
AVX2_FN int light_k_init(const sl_draw *d, const sl_material *front, const sl_material *back, phong_k pk[2],
                         float (*buf)[8 * SL_FRAGQ_GROUPS], int *p)
{
    int sides = d->two_sided ? 2 : 1;
    phong_k_init(&d->r->env, front, 0, &pk[0]);
    if (sides > 1)
        phong_k_init(&d->r->env, back, 0, &pk[1]);
    if (!(*p = reads_p(&pk[0])))
        memset(buf, 0, 3 * sizeof buf[0]); /* (P: read, not used) */
    return sides;
}

/* Gouraud (the batch has no separate specular): light_vertex's colours,
 * lane by lane, at the eye-space positions and normals computed again
 * from the mesh (the records may not hold them), eight vertices a group
 * and up to SL_FRAGQ_GROUPS groups at once (equation_groups). */
__attribute__((target("avx2,popcnt"))) void sl_light8_list(const sl_draw *d, const sl_material *front,
                                                          const sl_material *back, sl_xvertex *const *v, int n)
{
    float buf[6][8 * SL_FRAGQ_GROUPS]; /* P, N of the groups */
    phong_k pk[2];
    sl_eye_mats m;
    int i, sides, p;
    if (n <= 0)
        return;
    sides = light_k_init(d, front, back, pk, buf, &p);
    sl_eye_mats_init(d, &m);
    for (i = 0; i < n; i += 8 * SL_FRAGQ_GROUPS) {
        sl_xvertex *vg[SL_FRAGQ_GROUPS][8];
        __m256 N[SL_FRAGQ_GROUPS][3], c[SL_FRAGQ_GROUPS][3];
        int G = (n - i + 7) / 8, g, l, k, side;
        G = G < SL_FRAGQ_GROUPS ? G : SL_FRAGQ_GROUPS;
        for (g = 0; g < G; g++) {
            __m256 P[3];
            for (l = 0; l < 8; l++)
                vg[g][l] = v[i + 8 * g + l < n ? i + 8 * g + l : n - 1];
            sl_eye8_avx2(d, &m, vg[g], p ? P : NULL, N[g]);
            for (k = 0; p && k < 3; k++)
                _mm256_storeu_ps(buf[k] + 8 * g, P[k]);
        }
        for (side = 0; side < sides; side++) {
            side_colours(&pk[side], side, G, (const __m256(*)[3])N, buf, c);
            for (g = 0; g < G; g++) {
                float out[3][8];
                for (k = 0; k < 3; k++)
                    _mm256_storeu_ps(out[k], c[g][k]);
                for (l = 0; l < 8; l++) /* (spec[] is read only with separate specular, never here) */
                    vg[g][l]->color[side] = sl_v3(out[0][l], out[1][l], out[2][l]);
            }
        }
    }
}

/* A side's colours c of eight records from rec on into the first n (x y
 * as 8 bytes, z as 4: nothing else written), by a 4x4 transpose in each
 * half: record j's r g b in the low half of o[j & 3] or the high. */
AVX2_FN void store_block(sl_xvertex *rec, int n, const __m256 c[3], int side)
{
    __m256 r[4], o[4];
    int j;
    r[0] = c[0];
    r[1] = c[1];
    r[2] = c[2];
    r[3] = _mm256_setzero_ps();
    sl_transpose4_8(r, o);
    for (j = 0; j < n; j++) {
        __m128 v = j < 4 ? _mm256_castps256_ps128(o[j]) : _mm256_extractf128_ps(o[j - 4], 1);
        _mm_storel_pi((__m64 *)(void *)&rec[j].color[side].x, v);
        _mm_store_ss(&rec[j].color[side].z, _mm_movehl_ps(v, v));
    }
}

__attribute__((target("avx2,popcnt"))) void sl_light8_blocks(const sl_draw *d, const sl_material *front,
                                                            const sl_material *back, const uint32_t *blocks, int n)
{
    float buf[6][8 * SL_FRAGQ_GROUPS]; /* P, N of the groups */
    phong_k pk[2];
    sl_eye_mats m;
    int i, sides, p, nverts = d->mesh->nverts;
    if (n <= 0)
        return;
    sides = light_k_init(d, front, back, pk, buf, &p);
    sl_eye_mats_init(d, &m);
    for (i = 0; i < n; i += SL_FRAGQ_GROUPS) {
        __m256 N[SL_FRAGQ_GROUPS][3], c[SL_FRAGQ_GROUPS][3];
        int G = n - i < SL_FRAGQ_GROUPS ? n - i : SL_FRAGQ_GROUPS, g, k, side;
        int first[SL_FRAGQ_GROUPS], count[SL_FRAGQ_GROUPS];
        for (g = 0; g < G; g++) {
            __m256 P[3];
            first[g] = 8 * (int)blocks[i + g];
            count[g] = nverts - first[g] < 8 ? nverts - first[g] : 8; /* (the mesh's last block: fewer) */
            sl_eye8_block_avx2(d, &m, first[g], p ? P : NULL, N[g]);
            for (k = 0; p && k < 3; k++)
                _mm256_storeu_ps(buf[k] + 8 * g, P[k]);
        }
        for (side = 0; side < sides; side++) {
            side_colours(&pk[side], side, G, (const __m256(*)[3])N, buf, c);
            for (g = 0; g < G; g++)
                store_block(d->cache + first[g], count[g], c[g], side);
        }
        for (g = 0; g < G; g++) { /* lit with front, as sl_batch_list_corner marks them */
            for (k = 0; k < count[g]; k++)
                d->cache[first[g] + k].lit = front;
        }
    }
}

__attribute__((target("avx2,popcnt"))) void sl_light8(const sl_draw *d, const sl_material *front,
                                                     const sl_material *back, sl_xvertex *const v[8])
{
    sl_light8_list(d, front, back, v, 8);
}

/* Steps 0..G-1 of a span shaded (P, N at v[k] + 8 g, live[g] their
 * lanes) and their pixels written at columns at[g] of crow. */
AVX2_FN void span_groups(const phong_k *k, const float *const v[6], const int *live, const int *at, int G,
                         uint8_t *crow)
{
    __m256i px[SL_FRAGQ_GROUPS];
    int g;
    equation_groups(k, v, live, G, px, NULL);
    for (g = 0; g < G; g++)
        sl_store24_avx2(crow + 3 * (size_t)at[g], crow + 3 * (size_t)at[g] + 12, px[g], live[g]);
}

/* shade.c's span_phong_sse2 eight fragments a step: the same operations
 * in each lane, the equation for up to SL_FRAGQ_GROUPS steps at once,
 * stage by stage, so that their dependency chains overlap (span_groups;
 * the depth of a step is written when it is tested, its pixels after).
 * Returns where it stopped (the row's last seven columns are the
 * four-lane and scalar loops'). */
__attribute__((target("avx2,popcnt"))) int sl_span_phong_avx2(sl_renderer *r, const sl_tri *t, sl_span *s,
                                                             int xl, int xr, float y)
{
    const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
    __m256 qr[6], dq[6], wr = _mm256_set1_ps(t->w.a0 + t->w.dy * y), dw = _mm256_set1_ps(t->w.dx);
    __m256 sign = _mm256_set1_ps(t->side ? -1.0f : 1.0f), zr = _mm256_set1_ps(s->zr), dz = _mm256_set1_ps(s->dz);
    float buf[6][8 * SL_FRAGQ_GROUPS]; /* P, N of the steps waiting */
    const float *const v[6] = {buf[0], buf[1], buf[2], buf[3], buf[4], buf[5]};
    int live[SL_FRAGQ_GROUPS], at[SL_FRAGQ_GROUPS], G = 0;
    int k, x, width = r->fb->full_width;
    phong_k pk;
    phong_k_init(&r->env, t->mat, t->sep_spec, &pk);
    for (k = 0; k < 6; k++) {
        qr[k] = _mm256_set1_ps(t->vary[k].a0 + t->vary[k].dy * y);
        dq[k] = _mm256_set1_ps(t->vary[k].dx);
    }
    for (x = xl; x <= xr && x + 7 < width; x += 8) {
        __m256 xc = _mm256_add_ps(_mm256_set1_ps((float)x + 0.5f), lanes), inv, pass;
        int m = sl_depth_step8(s->zb, x, xr, xc, zr, dz, &pass);
        if (!m)
            continue;
        inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_add_ps(wr, _mm256_mul_ps(dw, xc)));
        /* P = (P/w) w, N = ((N/w) w) sign */
        for (k = 0; k < 3; k++)
            _mm256_storeu_ps(buf[k] + 8 * G, _mm256_mul_ps(_mm256_add_ps(qr[k], _mm256_mul_ps(dq[k], xc)), inv));
        for (k = 3; k < 6; k++)
            _mm256_storeu_ps(buf[k] + 8 * G,
                             _mm256_mul_ps(_mm256_mul_ps(_mm256_add_ps(qr[k], _mm256_mul_ps(dq[k], xc)), inv), sign));
        live[G] = m;
        at[G] = x;
        if (++G == SL_FRAGQ_GROUPS) {
            span_groups(&pk, v, live, at, G, s->crow);
            G = 0;
        }
    }
    if (G)
        span_groups(&pk, v, live, at, G, s->crow);
    return x;
}

#endif
