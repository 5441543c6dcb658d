/* vertex_simd.c — the vertex stage, four vertices at a time (SSE2).
 *
 * The same values as vertex.c's sl_vertex_transform, lane by lane: model ->
 * eye by the model-view matrix, the normal by its inverse transpose and
 * renormalized, eye -> clip, the clip outcode, and for vertices inside the
 * clip volume the window position, snapped to 1/256 pixel.  Every lane
 * does the scalar code's operations in its order (IEEE single precision,
 * no fused multiply-add, correctly rounded square root and division), so
 * the cache it fills is bit for bit the scalar one.
 */
#include <stddef.h>
#include "draw.h" /* SL_SIMD, cull_vert */
#include "batch.h" /* sl_eye_mats */
#include "simd_avx2.h"

#if SL_SIMD
#include <emmintrin.h>

typedef struct v4 { __m128 x, y, z, w; } v4;

/* Four sl_vec3 from p (12 floats) as x, y and z vectors. */
static void load3(const sl_vec3 *p, __m128 *x, __m128 *y, __m128 *z)
{
    const float *f = &p->x;
    __m128 a = _mm_loadu_ps(f), b = _mm_loadu_ps(f + 4), c = _mm_loadu_ps(f + 8);
    /* a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3 */
    *x = _mm_shuffle_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(0, 0, 3, 0)),
                        _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2)), _MM_SHUFFLE(2, 0, 1, 0));
    *y = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)),
                        _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
    *z = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                        _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
}

/* A matrix with each element in all four lanes, column-major as sl_mat4. */
typedef struct m4 { __m128 m[16]; } m4;

static void broadcast(const sl_mat4 *a, m4 *o)
{
    int i;
    for (i = 0; i < 16; i++)
        o->m[i] = _mm_set1_ps(a->m[i]);
}

/* sl_mat4_mul_xyzw lane by lane: ((m0 x + m4 y) + m8 z) + m12 w per row. */
static inline __m128 row4(const m4 *a, int r, __m128 x, __m128 y, __m128 z, __m128 w)
{
    return _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(a->m[r], x), _mm_mul_ps(a->m[4 + r], y)),
                                 _mm_mul_ps(a->m[8 + r], z)),
                      _mm_mul_ps(a->m[12 + r], w));
}

static inline v4 mul4(const m4 *a, __m128 x, __m128 y, __m128 z, __m128 w)
{
    v4 o;
    o.x = row4(a, 0, x, y, z, w);
    o.y = row4(a, 1, x, y, z, w);
    o.z = row4(a, 2, x, y, z, w);
    o.w = row4(a, 3, x, y, z, w);
    return o;
}

static __m128i bit_if_not_ge0(__m128 v, int bit) /* !(v >= 0) ? bit : 0 */
{
    return _mm_andnot_si128(_mm_castps_si128(_mm_cmpge_ps(v, _mm_setzero_ps())), _mm_set1_epi32(bit));
}

/* sl_clip_outcode lane by lane. */
static __m128i outcode4(const v4 *c, float gx, float gy)
{
    __m128 gxw = _mm_mul_ps(_mm_set1_ps(gx), c->w), gyw = _mm_mul_ps(_mm_set1_ps(gy), c->w);
    __m128 fin = _mm_and_ps(_mm_and_ps(_mm_cmpeq_ps(_mm_sub_ps(c->x, c->x), _mm_setzero_ps()),
                                       _mm_cmpeq_ps(_mm_sub_ps(c->y, c->y), _mm_setzero_ps())),
                            _mm_and_ps(_mm_cmpeq_ps(_mm_sub_ps(c->z, c->z), _mm_setzero_ps()),
                                       _mm_cmpeq_ps(_mm_sub_ps(c->w, c->w), _mm_setzero_ps())));
    __m128i code = _mm_or_si128(bit_if_not_ge0(_mm_add_ps(c->z, c->w), 1),
                                bit_if_not_ge0(_mm_sub_ps(c->w, c->z), 2));
    code = _mm_or_si128(code, bit_if_not_ge0(_mm_sub_ps(gxw, c->x), 4));
    code = _mm_or_si128(code, bit_if_not_ge0(_mm_add_ps(gxw, c->x), 8));
    code = _mm_or_si128(code, bit_if_not_ge0(_mm_sub_ps(gyw, c->y), 16));
    code = _mm_or_si128(code, bit_if_not_ge0(_mm_add_ps(gyw, c->y), 32));
    return _mm_or_si128(_mm_and_si128(_mm_castps_si128(fin), code),
                        _mm_andnot_si128(_mm_castps_si128(fin), _mm_set1_epi32(SL_CLIP_NONFINITE | 0x3f)));
}

/* raster.c's snap for |t| < 2^22, lane by lane; *slow: the lanes it does
 * not cover (NaN, or beyond 16384 px), left to sl_project_vertex. */
static __m128i snap4(__m128 v, int *slow)
{
    __m128 t = _mm_mul_ps(_mm_sub_ps(v, _mm_set1_ps(0.5f)), _mm_set1_ps((float)SL_SUBPIXEL));
    __m128 fast = _mm_and_ps(_mm_cmpgt_ps(t, _mm_set1_ps(-4194304.0f)), _mm_cmplt_ps(t, _mm_set1_ps(4194304.0f)));
    __m128 u = _mm_add_ps(t, _mm_set1_ps(12582912.0f));
    *slow |= ~_mm_movemask_ps(fast) & 15;
    return _mm_cvttps_epi32(_mm_and_ps(fast, _mm_sub_ps(u, _mm_set1_ps(12582912.0f))));
}

/* The model-view, normal and projection matrices, broadcast. */
typedef struct mats { m4 mv, nm, proj; } mats;

/* sl_wvert_ok lane by lane: inside the guard band, depth finite, 0 < 1/w < inf. */
static __m128 wvert_ok4(__m128 wx, __m128 wy, __m128 wz, __m128 iw)
{
    __m128 lim = _mm_set1_ps(2.0f * SL_GUARD_BAND + (float)SL_MAX_IMAGE_SIDE), nlim = _mm_sub_ps(_mm_setzero_ps(), lim);
    __m128 ok = _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(wx, nlim), _mm_cmplt_ps(wx, lim)),
                           _mm_and_ps(_mm_cmpgt_ps(wy, nlim), _mm_cmplt_ps(wy, lim)));
    ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_sub_ps(wz, wz), _mm_setzero_ps()));
    return _mm_and_ps(ok, _mm_and_ps(_mm_cmpgt_ps(iw, _mm_setzero_ps()), _mm_cmplt_ps(iw, _mm_set1_ps(INFINITY))));
}

/* Two 64-bit lanes of the sign-extended 32-bit lanes 0-1 (hi: 2-3) of v. */
static inline __m128i widen_lo(__m128i v) { return _mm_unpacklo_epi32(v, _mm_srai_epi32(v, 31)); }
static inline __m128i widen_hi(__m128i v) { return _mm_unpackhi_epi32(v, _mm_srai_epi32(v, 31)); }

/* A four-lane result of the vertex stage. */
typedef struct out4 {
    v4 e, n, c;                 /* eye position (w unused), normal, clip position */
    __m128 wx, wy, wz, iw;      /* window position */
    __m128i code, X, Y;         /* outcode, snapped position */
    int ok, slow;               /* lanes usable (sl_wvert_ok); beyond the fast snap */
} out4;

/* Lanes of o into the records x[0..3], and the cull's packed copies
 * cv[0..3]: the vectors transposed. */
static void store4(const sl_renderer *r, const out4 *o, sl_xvertex *x, cull_vert *cv)
{
    __m128 t0, t1, t2, t3;
    __m128i X01, X23, Y01, Y23;
    int32_t cd[4];
    int k;
    _mm_storeu_si128((__m128i *)(void *)cd, o->code);
    /* clip: x y z w of each vertex */
    t0 = o->c.x; t1 = o->c.y; t2 = o->c.z; t3 = o->c.w;
    _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
    _mm_storeu_ps(&x[0].clip.x, t0); _mm_storeu_ps(&x[1].clip.x, t1);
    _mm_storeu_ps(&x[2].clip.x, t2); _mm_storeu_ps(&x[3].clip.x, t3);
    /* eye x y z and n x, then n y z */
    t0 = o->e.x; t1 = o->e.y; t2 = o->e.z; t3 = o->n.x;
    _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
    _mm_storeu_ps(&x[0].eye.x, t0); _mm_storeu_ps(&x[1].eye.x, t1);
    _mm_storeu_ps(&x[2].eye.x, t2); _mm_storeu_ps(&x[3].eye.x, t3);
    t0 = _mm_unpacklo_ps(o->n.y, o->n.z); /* y0 z0 y1 z1 */
    t1 = _mm_unpackhi_ps(o->n.y, o->n.z);
    _mm_storel_pi((__m64 *)(void *)&x[0].n.y, t0); _mm_storeh_pi((__m64 *)(void *)&x[1].n.y, t0);
    _mm_storel_pi((__m64 *)(void *)&x[2].n.y, t1); _mm_storeh_pi((__m64 *)(void *)&x[3].n.y, t1);
    /* the window position: wx wy wz iw, then X and Y widened */
    t0 = o->wx; t1 = o->wy; t2 = o->wz; t3 = o->iw;
    _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
    _mm_storeu_ps(&x[0].win.wx, t0); _mm_storeu_ps(&x[1].win.wx, t1);
    _mm_storeu_ps(&x[2].win.wx, t2); _mm_storeu_ps(&x[3].win.wx, t3);
    X01 = widen_lo(o->X); X23 = widen_hi(o->X);
    Y01 = widen_lo(o->Y); Y23 = widen_hi(o->Y);
    _mm_storeu_si128((__m128i *)(void *)&x[0].win.X, _mm_unpacklo_epi64(X01, Y01));
    _mm_storeu_si128((__m128i *)(void *)&x[1].win.X, _mm_unpackhi_epi64(X01, Y01));
    _mm_storeu_si128((__m128i *)(void *)&x[2].win.X, _mm_unpacklo_epi64(X23, Y23));
    _mm_storeu_si128((__m128i *)(void *)&x[3].win.X, _mm_unpackhi_epi64(X23, Y23));
    for (k = 0; k < 4; k++) {
        x[k].code = (unsigned)cd[k];
        x[k].lit = NULL;
        x[k].win.ok = o->ok >> k & 1;
        if (!cd[k] && (o->slow >> k & 1)) { /* beyond the fast snap's range */
            float cl[4];
            cl[0] = x[k].clip.x; cl[1] = x[k].clip.y; cl[2] = x[k].clip.z; cl[3] = x[k].clip.w;
            sl_project_vertex(r, cl, &x[k].win);
        }
        sl_cull_vert_of(&cv[k], &x[k]);
    }
}

/* Vertex positions pos[0..3] (normals nrm) into o[0..3], and the cull's
 * packed copies cv[0..3]. */
static void transform4(const sl_renderer *r, const mats *mt, const sl_vec3 *pos,
                       const sl_vec3 *nrm, float gx, float gy, sl_xvertex *o, cull_vert *cv)
{
    const sl_framebuffer *fb = r->fb;
    __m128 x, y, z, sx = _mm_set1_ps(0.5f * (float)fb->full_width), sy = _mm_set1_ps(0.5f * (float)fb->full_height);
    __m128 one = _mm_set1_ps(1.0f), half = _mm_set1_ps(0.5f);
    out4 q;
    q.slow = 0;
    load3(pos, &x, &y, &z);
    q.e = mul4(&mt->mv, x, y, z, one);
    load3(nrm, &x, &y, &z);
    q.n = mul4(&mt->nm, x, y, z, _mm_setzero_ps());
    sse_normalize3(&q.n.x, &q.n.y, &q.n.z);
    q.c = mul4(&mt->proj, q.e.x, q.e.y, q.e.z, q.e.w);
    q.code = outcode4(&q.c, gx, gy);
    /* sl_project_vertex: iw = 1/w, wx = x iw sx + sx, ..., wz = z iw 0.5 + 0.5 */
    q.iw = _mm_div_ps(one, q.c.w);
    q.wx = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(q.c.x, q.iw), sx), sx);
    q.wy = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(q.c.y, q.iw), sy), sy);
    q.wz = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(q.c.z, q.iw), half), half);
    q.X = snap4(q.wx, &q.slow);
    q.Y = snap4(q.wy, &q.slow);
    q.ok = _mm_movemask_ps(wvert_ok4(q.wx, q.wy, q.wz, q.iw));
    store4(r, &q, o, cv);
}

#if SL_AVX2
#define AVX2_FN SL_AVX2_FN

typedef struct v8 { __m256 x, y, z, w; } v8;

/* row4, mul4 in eight lanes (m: each element broadcast). */
AVX2_FN __m256 row8(const __m256 *m, int r, __m256 x, __m256 y, __m256 z, __m256 w)
{
    return _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(m[r], x), _mm256_mul_ps(m[4 + r], y)),
                                       _mm256_mul_ps(m[8 + r], z)),
                         _mm256_mul_ps(m[12 + r], w));
}

AVX2_FN v8 mul8(const __m256 *m, __m256 x, __m256 y, __m256 z, __m256 w)
{
    v8 o;
    o.x = row8(m, 0, x, y, z, w);
    o.y = row8(m, 1, x, y, z, w);
    o.z = row8(m, 2, x, y, z, w);
    o.w = row8(m, 3, x, y, z, w);
    return o;
}

AVX2_FN __m256i not_ge0_8(__m256 v, int bit) /* !(v >= 0) ? bit : 0 */
{
    return _mm256_andnot_si256(_mm256_castps_si256(_mm256_cmp_ps(v, _mm256_setzero_ps(), _CMP_GE_OQ)),
                               _mm256_set1_epi32(bit));
}

AVX2_FN __m256 finite8(__m256 v) /* v - v == 0 */
{
    return _mm256_cmp_ps(_mm256_sub_ps(v, v), _mm256_setzero_ps(), _CMP_EQ_OQ);
}

AVX2_FN __m256i snap8(__m256 v, int *slow)
{
    __m256 t = _mm256_mul_ps(_mm256_sub_ps(v, _mm256_set1_ps(0.5f)), _mm256_set1_ps((float)SL_SUBPIXEL));
    __m256 fast = _mm256_and_ps(_mm256_cmp_ps(t, _mm256_set1_ps(-4194304.0f), _CMP_GT_OQ),
                                _mm256_cmp_ps(t, _mm256_set1_ps(4194304.0f), _CMP_LT_OQ));
    __m256 u = _mm256_add_ps(t, _mm256_set1_ps(12582912.0f));
    *slow |= ~_mm256_movemask_ps(fast) & 255;
    return _mm256_cvttps_epi32(_mm256_and_ps(fast, _mm256_sub_ps(u, _mm256_set1_ps(12582912.0f))));
}

/* Four 8-lane vectors a, b, c, d as the quads (a b c d) of lanes 0..7,
 * stored at p + 0, step, ..., 7 step (floats). */
AVX2_FN void quads8(float *p, size_t step, __m256 a, __m256 b, __m256 c, __m256 d)
{
    __m256 t0 = _mm256_unpacklo_ps(a, b), t1 = _mm256_unpackhi_ps(a, b); /* a0 b0 a1 b1 | a4 ..; a2 b2 a3 b3 | a6 .. */
    __m256 t2 = _mm256_unpacklo_ps(c, d), t3 = _mm256_unpackhi_ps(c, d);
    __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0)); /* lanes 0 | 4 */
    __m256 u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2)); /* 1 | 5 */
    __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0)); /* 2 | 6 */
    __m256 u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2)); /* 3 | 7 */
    _mm_storeu_ps(p, _mm256_castps256_ps128(u0));
    _mm_storeu_ps(p + step, _mm256_castps256_ps128(u1));
    _mm_storeu_ps(p + 2 * step, _mm256_castps256_ps128(u2));
    _mm_storeu_ps(p + 3 * step, _mm256_castps256_ps128(u3));
    _mm_storeu_ps(p + 4 * step, _mm256_extractf128_ps(u0, 1));
    _mm_storeu_ps(p + 5 * step, _mm256_extractf128_ps(u1, 1));
    _mm_storeu_ps(p + 6 * step, _mm256_extractf128_ps(u2, 1));
    _mm_storeu_ps(p + 7 * step, _mm256_extractf128_ps(u3, 1));
}

/* The snapped X, Y of four lanes (v: X | Y of lanes 0-3 widened) as
 * int64 pairs at x[0..3].win.X. */
AVX2_FN void pairs4(sl_xvertex *x, __m128i X, __m128i Y)
{
    __m256i X64 = _mm256_cvtepi32_epi64(X), Y64 = _mm256_cvtepi32_epi64(Y);
    __m256i lo = _mm256_unpacklo_epi64(X64, Y64), hi = _mm256_unpackhi_epi64(X64, Y64); /* 0 | 2, 1 | 3 */
    _mm_storeu_si128((__m128i *)(void *)&x[0].win.X, _mm256_castsi256_si128(lo));
    _mm_storeu_si128((__m128i *)(void *)&x[1].win.X, _mm256_castsi256_si128(hi));
    _mm_storeu_si128((__m128i *)(void *)&x[2].win.X, _mm256_extracti128_si256(lo, 1));
    _mm_storeu_si128((__m128i *)(void *)&x[3].win.X, _mm256_extracti128_si256(hi, 1));
}

/* store8's wide stores: code and the padding before win; win.ok, the
 * padding after it and lit (x86-64: a null pointer is zero bits) */
typedef char sl_code_pad_before_win[offsetof(sl_xvertex, code) + 8 == offsetof(sl_xvertex, win) ? 1 : -1];
typedef char sl_ok_pad_then_lit[offsetof(sl_xvertex, win) + offsetof(sl_wvert, ok) + 8 == offsetof(sl_xvertex, lit) &&
                                        sizeof(const sl_material *) == 8 ? 1 : -1];

/* store4 in eight lanes: the records x[0..7] and the cull's copies
 * cv[0..7] (okm: the usable lanes; slow: lanes beyond the fast snap). */
AVX2_FN void store8(const sl_renderer *r, const v8 *c, const v8 *e, const v8 *n, __m256 wx, __m256 wy,
                    __m256 wz, __m256 iw, __m256i code, __m256i X, __m256i Y, int okm, int slow,
                    int hot, sl_xvertex *x, cull_vert *cv)
{
    const size_t step = sizeof(sl_xvertex) / sizeof(float);
    __m256i inside = _mm256_cmpeq_epi32(code, _mm256_setzero_si256()), okv, cvc;
    int k, coded;
    quads8(&x[0].win.wx, step, wx, wy, wz, iw);
    if (!hot) { /* (sl_draw.hot: the lighting makes its own eye and n, clip is not read) */
        __m256 ny = _mm256_unpacklo_ps(n->y, n->z), nz = _mm256_unpackhi_ps(n->y, n->z); /* y0 z0 y1 z1 | y4 ..; y2 z2 .. */
        quads8(&x[0].clip.x, step, c->x, c->y, c->z, c->w);
        quads8(&x[0].eye.x, step, e->x, e->y, e->z, n->x);
        _mm_storel_pi((__m64 *)(void *)&x[0].n.y, _mm256_castps256_ps128(ny));
        _mm_storeh_pi((__m64 *)(void *)&x[1].n.y, _mm256_castps256_ps128(ny));
        _mm_storel_pi((__m64 *)(void *)&x[2].n.y, _mm256_castps256_ps128(nz));
        _mm_storeh_pi((__m64 *)(void *)&x[3].n.y, _mm256_castps256_ps128(nz));
        _mm_storel_pi((__m64 *)(void *)&x[4].n.y, _mm256_extractf128_ps(ny, 1));
        _mm_storeh_pi((__m64 *)(void *)&x[5].n.y, _mm256_extractf128_ps(ny, 1));
        _mm_storel_pi((__m64 *)(void *)&x[6].n.y, _mm256_extractf128_ps(nz, 1));
        _mm_storeh_pi((__m64 *)(void *)&x[7].n.y, _mm256_extractf128_ps(nz, 1));
    }
    pairs4(x, _mm256_castsi256_si128(X), _mm256_castsi256_si128(Y));
    pairs4(x + 4, _mm256_extracti128_si256(X, 1), _mm256_extracti128_si256(Y, 1));
    /* the cull's copy: the outcode, or for a vertex inside, NOT_OK when unusable */
    okv = sl_mask8(okm); /* lanes usable */
    cvc = _mm256_or_si256(code, _mm256_andnot_si256(okv, _mm256_and_si256(inside, _mm256_set1_epi32((int)NOT_OK))));
    coded = ~_mm256_movemask_ps(_mm256_castsi256_ps(inside)) & 255;
    {
        /* each record's code with the 4 bytes after it, and its win.ok
         * with the 4 bytes after it and lit (NULL): lane k's 8 and 16 bytes */
        const __m256i zero = _mm256_setzero_si256();
        __m256i c01 = _mm256_unpacklo_epi32(code, zero), c23 = _mm256_unpackhi_epi32(code, zero); /* 0 1 | 4 5; 2 3 | 6 7 */
        __m256i ov = _mm256_and_si256(okv, _mm256_set1_epi32(1));
        __m256i o01 = _mm256_unpacklo_epi32(ov, zero), o23 = _mm256_unpackhi_epi32(ov, zero);
        __m256i o[4];
        __m256i p, xs, ys, cs;
        o[0] = _mm256_unpacklo_epi64(o01, zero); /* 0 | 4 */
        o[1] = _mm256_unpackhi_epi64(o01, zero); /* 1 | 5 */
        o[2] = _mm256_unpacklo_epi64(o23, zero); /* 2 | 6 */
        o[3] = _mm256_unpackhi_epi64(o23, zero); /* 3 | 7 */
        for (k = 0; k < 4; k++) {
            __m128i cl = _mm256_castsi256_si128(k < 2 ? c01 : c23), ch = _mm256_extracti128_si256(k < 2 ? c01 : c23, 1);
            if (k & 1) {
                _mm_storeh_pd((double *)(void *)&x[k].code, _mm_castsi128_pd(cl));
                _mm_storeh_pd((double *)(void *)&x[k + 4].code, _mm_castsi128_pd(ch));
            } else {
                _mm_storel_epi64((__m128i *)(void *)&x[k].code, cl);
                _mm_storel_epi64((__m128i *)(void *)&x[k + 4].code, ch);
            }
            _mm_storeu_si128((__m128i *)(void *)&x[k].win.ok, _mm256_castsi256_si128(o[k]));
            _mm_storeu_si128((__m128i *)(void *)&x[k + 4].win.ok, _mm256_extracti128_si256(o[k], 1));
        }
        /* the cull's copies X Y code of eight vertices: three 8-lane rows;
         * X is SL_CV_CODED where the code is not 0 */
        __m256i plain = _mm256_cmpeq_epi32(cvc, zero);
        X = _mm256_or_si256(_mm256_and_si256(plain, X), _mm256_andnot_si256(plain, _mm256_set1_epi32(SL_CV_CODED)));
        for (k = 0; k < 3; k++) { /* int k of row r: vertex (8r + k) / 3's field (8r + k) % 3 */
            static const int32_t vert[3][8] = {{0, 0, 0, 1, 1, 1, 2, 2}, {2, 3, 3, 3, 4, 4, 4, 5}, {5, 5, 6, 6, 6, 7, 7, 7}};
            static const int32_t field[3][8] = {{0, 1, 2, 0, 1, 2, 0, 1}, {2, 0, 1, 2, 0, 1, 2, 0}, {1, 2, 0, 1, 2, 0, 1, 2}};
            __m256i f = _mm256_loadu_si256((const __m256i *)(const void *)field[k]);
            p = _mm256_loadu_si256((const __m256i *)(const void *)vert[k]);
            xs = _mm256_permutevar8x32_epi32(X, p);
            ys = _mm256_permutevar8x32_epi32(Y, p);
            cs = _mm256_permutevar8x32_epi32(cvc, p);
            xs = _mm256_blendv_epi8(xs, ys, _mm256_cmpeq_epi32(f, _mm256_set1_epi32(1)));
            _mm256_storeu_si256((__m256i *)(void *)((int32_t *)(void *)cv + 8 * k),
                                _mm256_blendv_epi8(xs, cs, _mm256_cmpeq_epi32(f, _mm256_set1_epi32(2))));
        }
    }
    if ((slow &= ~coded)) { /* inside, beyond the fast snap's range */
        float cx[8], cy[8], cz[8], cw[8];
        _mm256_storeu_ps(cx, c->x);
        _mm256_storeu_ps(cy, c->y);
        _mm256_storeu_ps(cz, c->z);
        _mm256_storeu_ps(cw, c->w);
        for (; slow; slow &= slow - 1) {
            float cl[4];
            k = __builtin_ctz((unsigned)slow);
            cl[0] = cx[k]; cl[1] = cy[k]; cl[2] = cz[k]; cl[3] = cw[k];
            sl_project_vertex(r, cl, &x[k].win);
            sl_cull_vert_of(&cv[k], &x[k]);
        }
    }
}

/* Eight vec3 at p (24 floats) as x, y, z rows: six 16-byte loads and five
 * shuffles, not gathers (lanes 0-3 from the low halves, 4-7 the high). */
AVX2_FN void soa8(const float *p, v8 *o)
{
    __m256 m03 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p)), _mm_loadu_ps(p + 12), 1);
    __m256 m14 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p + 4)), _mm_loadu_ps(p + 16), 1);
    __m256 m25 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p + 8)), _mm_loadu_ps(p + 20), 1);
    /* m03: x0 y0 z0 x1, m14: y1 z1 x2 y2, m25: z2 x3 y3 z3 (and 4..7 above) */
    __m256 xy = _mm256_shuffle_ps(m14, m25, _MM_SHUFFLE(2, 1, 3, 2)); /* x2 y2 x3 y3 */
    __m256 yz = _mm256_shuffle_ps(m03, m14, _MM_SHUFFLE(1, 0, 2, 1)); /* y0 z0 y1 z1 */
    o->x = _mm256_shuffle_ps(m03, xy, _MM_SHUFFLE(2, 0, 3, 0));
    o->y = _mm256_shuffle_ps(yz, xy, _MM_SHUFFLE(3, 1, 2, 0));
    o->z = _mm256_shuffle_ps(yz, m25, _MM_SHUFFLE(3, 0, 3, 1));
    o->w = _mm256_setzero_ps();
}

/* sl_v3_normalize in eight lanes: 0 where the squared length is not a
 * positive finite number. */
AVX2_FN void normalize8(v8 *n)
{
    const __m256 zero = _mm256_setzero_ps();
    __m256 len2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(n->x, n->x), _mm256_mul_ps(n->y, n->y)),
                                _mm256_mul_ps(n->z, n->z));
    __m256 ok = _mm256_and_ps(_mm256_cmp_ps(len2, zero, _CMP_GT_OQ),
                              _mm256_cmp_ps(len2, _mm256_set1_ps(INFINITY), _CMP_LT_OQ));
    __m256 s = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_sqrt_ps(len2));
    n->x = _mm256_and_ps(ok, _mm256_mul_ps(n->x, s));
    n->y = _mm256_and_ps(ok, _mm256_mul_ps(n->y, s));
    n->z = _mm256_and_ps(ok, _mm256_mul_ps(n->z, s));
}

/* transform4 in eight lanes: vertices i .. i+7, the positions and normals
 * loaded as rows by soa8; the results stored by store8.  Inlined into
 * both of transform_avx2's loops (called, it cost 0.12 M instructions a
 * 128-stack frame). */
__attribute__((target("avx2,popcnt"), always_inline)) static inline void transform8(const sl_renderer *r, const __m256 *mv,
                                                       const __m256 *nm, const __m256 *pj,
                                                       const sl_vec3 *pos, const sl_vec3 *nrm, float gx,
                                                       float gy, int hot, sl_xvertex *o, cull_vert *cv)
{
    const sl_framebuffer *fb = r->fb;
    const __m256 one = _mm256_set1_ps(1.0f), half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps();
    const __m256 sx = _mm256_set1_ps(0.5f * (float)fb->full_width), sy = _mm256_set1_ps(0.5f * (float)fb->full_height);
    const float *p = &pos->x, *n = &nrm->x;
    __m256 ok, gxw, gyw, fin, iw, wx, wy, wz, lim, nlim;
    __m256i code;
    v8 e, nn, c;
    int slow = 0, okm;
    v8 in;
    soa8(p, &in);
    e = mul8(mv, in.x, in.y, in.z, one);
    if (!hot) { /* (left out of the records: the lighting makes its own) */
        soa8(n, &in);
        nn = mul8(nm, in.x, in.y, in.z, zero);
        normalize8(&nn);
    } else {
        nn.x = nn.y = nn.z = nn.w = zero;
    }
    c = mul8(pj, e.x, e.y, e.z, e.w);
    /* sl_clip_outcode */
    gxw = _mm256_mul_ps(_mm256_set1_ps(gx), c.w);
    gyw = _mm256_mul_ps(_mm256_set1_ps(gy), c.w);
    fin = _mm256_and_ps(_mm256_and_ps(finite8(c.x), finite8(c.y)), _mm256_and_ps(finite8(c.z), finite8(c.w)));
    code = _mm256_or_si256(not_ge0_8(_mm256_add_ps(c.z, c.w), 1), not_ge0_8(_mm256_sub_ps(c.w, c.z), 2));
    code = _mm256_or_si256(code, not_ge0_8(_mm256_sub_ps(gxw, c.x), 4));
    code = _mm256_or_si256(code, not_ge0_8(_mm256_add_ps(gxw, c.x), 8));
    code = _mm256_or_si256(code, not_ge0_8(_mm256_sub_ps(gyw, c.y), 16));
    code = _mm256_or_si256(code, not_ge0_8(_mm256_add_ps(gyw, c.y), 32));
    code = _mm256_or_si256(_mm256_and_si256(_mm256_castps_si256(fin), code),
                           _mm256_andnot_si256(_mm256_castps_si256(fin), _mm256_set1_epi32(SL_CLIP_NONFINITE | 0x3f)));
    /* sl_project_vertex */
    iw = _mm256_div_ps(one, c.w);
    wx = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(c.x, iw), sx), sx);
    wy = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(c.y, iw), sy), sy);
    wz = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(c.z, iw), half), half);
    /* sl_wvert_ok */
    lim = _mm256_set1_ps(2.0f * SL_GUARD_BAND + (float)SL_MAX_IMAGE_SIDE);
    nlim = _mm256_sub_ps(zero, lim);
    ok = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(wx, nlim, _CMP_GT_OQ), _mm256_cmp_ps(wx, lim, _CMP_LT_OQ)),
                       _mm256_and_ps(_mm256_cmp_ps(wy, nlim, _CMP_GT_OQ), _mm256_cmp_ps(wy, lim, _CMP_LT_OQ)));
    ok = _mm256_and_ps(ok, finite8(wz));
    ok = _mm256_and_ps(ok, _mm256_and_ps(_mm256_cmp_ps(iw, zero, _CMP_GT_OQ),
                                         _mm256_cmp_ps(iw, _mm256_set1_ps(INFINITY), _CMP_LT_OQ)));
    okm = _mm256_movemask_ps(ok);
    {
        __m256i X = snap8(wx, &slow), Y = snap8(wy, &slow);
        store8(r, &c, &e, &nn, wx, wy, wz, iw, code, X, Y, okm, slow, hot, o, cv);
    }
}

/* Vertices [first, end) eight at a time; returns where it stopped. */
__attribute__((target("avx2,popcnt"))) static int transform_avx2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                          int first, int end, float gx, float gy, int hot, const uint8_t *need,
                          sl_xvertex *cache)
{
    cull_vert *cv = (cull_vert *)(void *)(cache + mesh->nverts);
    __m256 m[3][16];
    int i, k, n = first + ((end - first) & ~7);
    for (k = 0; k < 16; k++) {
        m[0][k] = _mm256_set1_ps(mv->m[k]);
        m[1][k] = _mm256_set1_ps(nm->m[k]);
        m[2][k] = _mm256_set1_ps(r->proj.m[k]);
    }
    if (need) { /* (first is a multiple of eight: need's blocks) */
        for (i = first; i < n; i += 8)
            if (need[i >> 3])
                transform8(r, m[0], m[1], m[2], mesh->pos + i, mesh->nrm + i, gx, gy, hot, cache + i, cv + i);
        return n;
    }
    for (i = first; i < n; i += 8)
        transform8(r, m[0], m[1], m[2], mesh->pos + i, mesh->nrm + i, gx, gy, hot, cache + i, cv + i);
    return n;
}

/* Vector p[i] as x y z 0 (twelve bytes read: the last of an array too). */
AVX2_FN __m128 load3_xyz0(const sl_vec3 *p)
{
    __m128 xy = _mm_castsi128_ps(_mm_loadl_epi64((const __m128i *)(const void *)p));
    return _mm_movelh_ps(xy, _mm_load_ss(&p->z));
}

/* Eight vec3 p[i[0..7]] as x, y, z rows: loaded and transposed (cheaper
 * than gathers). */
AVX2_FN void rows3_8(const sl_vec3 *p, const int *i, v8 *o)
{
    __m256 r[4], c[4];
    int k;
    for (k = 0; k < 4; k++) /* vector k low, k + 4 high */
        r[k] = _mm256_set_m128(load3_xyz0(p + i[k + 4]), load3_xyz0(p + i[k]));
    sl_transpose4_8(r, c);
    o->x = c[0];
    o->y = c[1];
    o->z = c[2];
    o->w = _mm256_setzero_ps();
}

__attribute__((target("avx2,popcnt"))) void sl_eye_mats_init(const sl_draw *d, sl_eye_mats *m)
{
    int k;
    for (k = 0; k < 16; k++) {
        m->mv[k] = _mm256_set1_ps(d->mv.m[k]);
        m->nm[k] = _mm256_set1_ps(d->nm.m[k]);
    }
}

/* sl_eye8_avx2's P (when P is not NULL) and N from the mesh's rows:
 * vertices idx[0..7], or with idx NULL the eight from `first` on. */
AVX2_FN void eye8(const sl_draw *d, const sl_eye_mats *m, const int *idx, int first, __m256 *P, __m256 N[3])
{
    const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
    v8 in, nn;
    if (P) {
        if (idx) /* transform8's eye position */
            rows3_8(d->mesh->pos, idx, &in);
        else
            soa8(&d->mesh->pos[first].x, &in);
        P[0] = row8(m->mv, 0, in.x, in.y, in.z, one);
        P[1] = row8(m->mv, 1, in.x, in.y, in.z, one);
        P[2] = row8(m->mv, 2, in.x, in.y, in.z, one);
    }
    if (idx) /* and its normal */
        rows3_8(d->mesh->nrm, idx, &in);
    else
        soa8(&d->mesh->nrm[first].x, &in);
    nn.x = row8(m->nm, 0, in.x, in.y, in.z, zero);
    nn.y = row8(m->nm, 1, in.x, in.y, in.z, zero);
    nn.z = row8(m->nm, 2, in.x, in.y, in.z, zero);
    normalize8(&nn);
    N[0] = nn.x;
    N[1] = nn.y;
    N[2] = nn.z;
}

__attribute__((target("avx2,popcnt"))) void sl_eye8_avx2(const sl_draw *d, const sl_eye_mats *m,
                                                        sl_xvertex *const v[8], __m256 *P, __m256 N[3])
{
    int k, idx[8];
    for (k = 0; k < 8; k++)
        idx[k] = (int)(v[k] - d->cache);
    eye8(d, m, idx, 0, P, N);
}

__attribute__((target("avx2,popcnt"))) void sl_eye8_block_avx2(const sl_draw *d, const sl_eye_mats *m, int first,
                                                              __m256 *P, __m256 N[3])
{
    int k, idx[8], last = d->mesh->nverts - 1;
    if (first + 8 <= d->mesh->nverts) { /* the mesh's rows as they lie */
        eye8(d, m, NULL, first, P, N);
        return;
    }
    for (k = 0; k < 8; k++) /* the mesh's last block: its last vertex repeated */
        idx[k] = first + k < last ? first + k : last;
    eye8(d, m, idx, 0, P, N);
}
#endif

int sl_transform_sse2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                      int first, int end, float gx, float gy, int hot, const uint8_t *need,
                      sl_xvertex *cache)
{
    int i, n = first + ((end - first) & ~3);
    cull_vert *cv = (cull_vert *)(void *)(cache + mesh->nverts);
    mats mt;
#if SL_AVX2
    if (r->simd >= SL_SIMD_AVX2) /* eight at a time, then four */
        first = transform_avx2(r, mv, nm, mesh, first, end, gx, gy, hot, need, cache);
#else
    (void)hot;
    (void)need;
#endif
    broadcast(mv, &mt.mv);
    broadcast(nm, &mt.nm);
    broadcast(&r->proj, &mt.proj);
    for (i = first; i < n; i += 4)
        transform4(r, &mt, mesh->pos + i, mesh->nrm + i, gx, gy, cache + i, cv + i);
    return n;
}

#else

int sl_transform_sse2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                      int first, int end, float gx, float gy, int hot, const uint8_t *need,
                      sl_xvertex *cache)
{
    (void)r; (void)mv; (void)nm; (void)mesh; (void)end; (void)gx; (void)gy; (void)hot; (void)need; (void)cache;
    return first;
}

#endif
