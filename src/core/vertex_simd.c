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
#include "shade.h" /* SL_SIMD */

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

typedef struct lanes {
    float eye[3][4], n[3][4], clip[4][4], win[4][4];
    int32_t code[4], X[4], Y[4];
} lanes;

/* The model-view, normal and projection matrices, broadcast. */
typedef struct mats { m4 mv, nm, proj; } mats;

/* Vertex positions pos[0..3] (normals nrm) into l. */
static int transform4(const sl_renderer *r, const mats *mt, const sl_vec3 *pos,
                      const sl_vec3 *nrm, float gx, float gy, lanes *l)
{
    const sl_framebuffer *fb = r->fb;
    __m128 x, y, z, sx = _mm_set1_ps(0.5f * (float)fb->full_width), sy = _mm_set1_ps(0.5f * (float)fb->full_height);
    __m128 one = _mm_set1_ps(1.0f), half = _mm_set1_ps(0.5f), iw, wx, wy;
    v4 e, n, c;
    int slow = 0;
    load3(pos, &x, &y, &z);
    e = mul4(&mt->mv, x, y, z, one);
    load3(nrm, &x, &y, &z);
    n = mul4(&mt->nm, x, y, z, _mm_setzero_ps());
    normalize4(&n.x, &n.y, &n.z);
    c = mul4(&mt->proj, e.x, e.y, e.z, e.w);
    _mm_storeu_ps(l->eye[0], e.x); _mm_storeu_ps(l->eye[1], e.y); _mm_storeu_ps(l->eye[2], e.z);
    _mm_storeu_ps(l->n[0], n.x); _mm_storeu_ps(l->n[1], n.y); _mm_storeu_ps(l->n[2], n.z);
    _mm_storeu_ps(l->clip[0], c.x); _mm_storeu_ps(l->clip[1], c.y);
    _mm_storeu_ps(l->clip[2], c.z); _mm_storeu_ps(l->clip[3], c.w);
    _mm_storeu_si128((__m128i *)(void *)l->code, outcode4(&c, gx, gy));
    /* sl_project_vertex: iw = 1/w, wx = x iw sx + sx, ..., wz = z iw 0.5 + 0.5 */
    iw = _mm_div_ps(one, c.w);
    wx = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(c.x, iw), sx), sx);
    wy = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(c.y, iw), sy), sy);
    _mm_storeu_ps(l->win[0], wx);
    _mm_storeu_ps(l->win[1], wy);
    _mm_storeu_ps(l->win[2], _mm_add_ps(_mm_mul_ps(_mm_mul_ps(c.z, iw), half), half));
    _mm_storeu_ps(l->win[3], iw);
    _mm_storeu_si128((__m128i *)(void *)l->X, snap4(wx, &slow));
    _mm_storeu_si128((__m128i *)(void *)l->Y, snap4(wy, &slow));
    return slow;
}

static void store_lane(const sl_renderer *r, const lanes *l, int k, int slow, sl_xvertex *o)
{
    o->clip = sl_v4(l->clip[0][k], l->clip[1][k], l->clip[2][k], l->clip[3][k]);
    o->code = (unsigned)l->code[k];
    o->eye = sl_v3(l->eye[0][k], l->eye[1][k], l->eye[2][k]);
    o->n = sl_v3(l->n[0][k], l->n[1][k], l->n[2][k]);
    o->lit = NULL;
    if (o->code)
        return;
    if (slow >> k & 1) {
        float c[4];
        c[0] = o->clip.x; c[1] = o->clip.y; c[2] = o->clip.z; c[3] = o->clip.w;
        sl_project_vertex(r, c, &o->win);
        return;
    }
    o->win.wx = l->win[0][k];
    o->win.wy = l->win[1][k];
    o->win.wz = l->win[2][k];
    o->win.iw = l->win[3][k];
    o->win.X = l->X[k];
    o->win.Y = l->Y[k];
    o->win.ok = sl_wvert_ok(&o->win);
}

int sl_transform_sse2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                      int first, int end, float gx, float gy, sl_xvertex *cache)
{
    int i, k, n = first + ((end - first) & ~3);
    lanes l;
    mats mt;
    broadcast(mv, &mt.mv);
    broadcast(nm, &mt.nm);
    broadcast(&r->proj, &mt.proj);
    for (i = first; i < n; i += 4) {
        int slow = transform4(r, &mt, mesh->pos + i, mesh->nrm + i, gx, gy, &l);
        for (k = 0; k < 4; k++)
            store_lane(r, &l, k, slow, &cache[i + k]);
    }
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
