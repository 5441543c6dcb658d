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
#include "draw.h" /* SL_SIMD, cull_vert */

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

/* sl_v3_normalize lane by lane: 0 where the squared length is not a
 * positive finite number. */
static void normalize4(__m128 *x, __m128 *y, __m128 *z)
{
    __m128 len2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(*x, *x), _mm_mul_ps(*y, *y)), _mm_mul_ps(*z, *z));
    __m128 ok = _mm_and_ps(_mm_cmpgt_ps(len2, _mm_setzero_ps()), _mm_cmplt_ps(len2, _mm_set1_ps(INFINITY)));
    __m128 s = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(len2));
    *x = _mm_and_ps(ok, _mm_mul_ps(*x, s));
    *y = _mm_and_ps(ok, _mm_mul_ps(*y, s));
    *z = _mm_and_ps(ok, _mm_mul_ps(*z, s));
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

/* Vertex positions pos[0..3] (normals nrm) into o[0..3], and the cull's
 * packed copies cv[0..3]: the vectors transposed into the records. */
static void transform4(const sl_renderer *r, const mats *mt, const sl_vec3 *pos,
                       const sl_vec3 *nrm, float gx, float gy, sl_xvertex *o, cull_vert *cv)
{
    const sl_framebuffer *fb = r->fb;
    __m128 x, y, z, sx = _mm_set1_ps(0.5f * (float)fb->full_width), sy = _mm_set1_ps(0.5f * (float)fb->full_height);
    __m128 one = _mm_set1_ps(1.0f), half = _mm_set1_ps(0.5f), iw, wx, wy, wz, ok;
    __m128 t0, t1, t2, t3;
    __m128i code, X, Y, X01, X23, Y01, Y23;
    int32_t cd[4], okm, k, slow = 0;
    v4 e, n, c;
    load3(pos, &x, &y, &z);
    e = mul4(&mt->mv, x, y, z, one);
    load3(nrm, &x, &y, &z);
    n = mul4(&mt->nm, x, y, z, _mm_setzero_ps());
    normalize4(&n.x, &n.y, &n.z);
    c = mul4(&mt->proj, e.x, e.y, e.z, e.w);
    code = outcode4(&c, gx, gy);
    /* sl_project_vertex: iw = 1/w, wx = x iw sx + sx, ..., wz = z iw 0.5 + 0.5 */
    iw = _mm_div_ps(one, c.w);
    wx = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(c.x, iw), sx), sx);
    wy = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(c.y, iw), sy), sy);
    wz = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(c.z, iw), half), half);
    X = snap4(wx, &slow);
    Y = snap4(wy, &slow);
    ok = wvert_ok4(wx, wy, wz, iw);
    okm = _mm_movemask_ps(ok);
    _mm_storeu_si128((__m128i *)(void *)cd, code);
    /* clip: x y z w of each vertex */
    t0 = c.x; t1 = c.y; t2 = c.z; t3 = c.w;
    _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
    _mm_storeu_ps(&o[0].clip.x, t0); _mm_storeu_ps(&o[1].clip.x, t1);
    _mm_storeu_ps(&o[2].clip.x, t2); _mm_storeu_ps(&o[3].clip.x, t3);
    /* eye x y z and n x, then n y z */
    t0 = e.x; t1 = e.y; t2 = e.z; t3 = n.x;
    _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
    _mm_storeu_ps(&o[0].eye.x, t0); _mm_storeu_ps(&o[1].eye.x, t1);
    _mm_storeu_ps(&o[2].eye.x, t2); _mm_storeu_ps(&o[3].eye.x, t3);
    t0 = _mm_unpacklo_ps(n.y, n.z); /* y0 z0 y1 z1 */
    t1 = _mm_unpackhi_ps(n.y, n.z);
    _mm_storel_pi((__m64 *)(void *)&o[0].n.y, t0); _mm_storeh_pi((__m64 *)(void *)&o[1].n.y, t0);
    _mm_storel_pi((__m64 *)(void *)&o[2].n.y, t1); _mm_storeh_pi((__m64 *)(void *)&o[3].n.y, t1);
    /* the window position: wx wy wz iw, then X and Y widened */
    t0 = wx; t1 = wy; t2 = wz; t3 = iw;
    _MM_TRANSPOSE4_PS(t0, t1, t2, t3);
    _mm_storeu_ps(&o[0].win.wx, t0); _mm_storeu_ps(&o[1].win.wx, t1);
    _mm_storeu_ps(&o[2].win.wx, t2); _mm_storeu_ps(&o[3].win.wx, t3);
    X01 = widen_lo(X); X23 = widen_hi(X);
    Y01 = widen_lo(Y); Y23 = widen_hi(Y);
    _mm_storeu_si128((__m128i *)(void *)&o[0].win.X, _mm_unpacklo_epi64(X01, Y01));
    _mm_storeu_si128((__m128i *)(void *)&o[1].win.X, _mm_unpackhi_epi64(X01, Y01));
    _mm_storeu_si128((__m128i *)(void *)&o[2].win.X, _mm_unpacklo_epi64(X23, Y23));
    _mm_storeu_si128((__m128i *)(void *)&o[3].win.X, _mm_unpackhi_epi64(X23, Y23));
    for (k = 0; k < 4; k++) {
        o[k].code = (unsigned)cd[k];
        o[k].lit = NULL;
        o[k].win.ok = okm >> k & 1;
        if (!cd[k] && (slow >> k & 1)) { /* beyond the fast snap's range */
            float cl[4];
            cl[0] = o[k].clip.x; cl[1] = o[k].clip.y; cl[2] = o[k].clip.z; cl[3] = o[k].clip.w;
            sl_project_vertex(r, cl, &o[k].win);
        }
        cv[k].code = o[k].code;
        if (!o[k].code) {
            cv[k].X = (int32_t)o[k].win.X;
            cv[k].Y = (int32_t)o[k].win.Y;
            cv[k].code = o[k].win.ok ? 0u : NOT_OK;
        }
    }
}

int sl_transform_sse2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                      int first, int end, float gx, float gy, sl_xvertex *cache)
{
    int i, n = first + ((end - first) & ~3);
    cull_vert *cv = (cull_vert *)(void *)(cache + mesh->nverts);
    mats mt;
    broadcast(mv, &mt.mv);
    broadcast(nm, &mt.nm);
    broadcast(&r->proj, &mt.proj);
    for (i = first; i < n; i += 4)
        transform4(r, &mt, mesh->pos + i, mesh->nrm + i, gx, gy, cache + i, cv + i);
    return n;
}

#else

int sl_transform_sse2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                      int first, int end, float gx, float gy, sl_xvertex *cache)
{
    (void)r; (void)mv; (void)nm; (void)mesh; (void)end; (void)gx; (void)gy; (void)cache;
    return first;
}

#endif
