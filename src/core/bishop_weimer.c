/* bishop_weimer.c — Bishop & Weimer's fast Phong shading.
 *
 * Per triangle and light, the two quantities the Phong equation needs,
 *     d(x,y) = N.L           (N the renormalized interpolated normal)
 *     s(x,y) = R.V  or  N.H  (the specular base)
 * and, for an attenuated light, w(x,y) = att, are replaced by second-order
 * polynomials in window coordinates, so that along a span each costs two
 * additions a pixel (forward differences: f += df; df += 2A), or, in the
 * one-light loop, three operations evaluated per column, which SSE2 does
 * four pixels at a time.  Bishop and
 * Weimer take the second-order Taylor series; here the six coefficients
 * are fixed by the exact values at the three vertices and the three edge
 * midpoints (so the polynomial is exact there and its error is spread over
 * the triangle instead of growing away from one point).  The exponent is
 * applied to the polynomial base per pixel (sl_fast_pow), as in the paper.
 *
 * Error: O(h^3) in the triangle size h for d and s.  Each fit is checked
 * at four more points (the centroid and the points between it and the
 * vertices), and on a large triangle at the quarter points of its edges
 * as well: where the colour the quadratics give there is off the exact one
 * by more than BW_MAX_ERR (a quarter of an 8-bit step), the triangle is too
 * large or too curved for one pair of quadratics.  Its long spans are then
 * fitted piece by piece along x (span fits, below), and what no piece
 * fits is shaded per pixel by phong-fast.  So are triangles under
 * BW_MIN_AREA pixels (where fitting costs more than per-pixel evaluation)
 * and triangles lit by a spotlight (whose cone edge no polynomial follows).
 * The checks are at sample points, not everywhere, so the bound stated and
 * measured is on the image: within 2 LSB of exact Phong at every pixel
 * (tests/test_methods.c, coarse and fine meshes; 1 LSB on every scene
 * tested so far).
 */
#include <math.h>
#include "shade.h"
#include "fastmath.h"
#include "simd.h"
#include "simd_avx2.h"

#if SL_FAST_METHODS

#define BW_MIN_AREA 12.0f
#define BW_MAX_ERR (0.25f / 255.0f)
#define BW_EDGE_AREA 64.0f

typedef struct lin { float a, b, c; } lin; /* a X + b Y + c */

static void quad_add(sl_quad *q, float k, lin u, lin v) /* q += k u v */
{
    q->A += k * u.a * v.a;
    q->B += k * (u.a * v.b + u.b * v.a);
    q->C += k * u.b * v.b;
    q->D += k * (u.a * v.c + u.c * v.a);
    q->E += k * (u.b * v.c + u.c * v.b);
    q->F += k * u.c * v.c;
}

static void quad_add_lin(sl_quad *q, float k, lin u)
{
    q->D += k * u.a;
    q->E += k * u.b;
    q->F += k * u.c;
}

/* The quadratic through f at the vertices (f[0..2]) and the midpoints of
 * edges 01, 12, 20 (f[3..5]), with screen barycentrics lam[3]:
 *   f = sum f_i lam_i (2 lam_i - 1) + 4 (f01 lam0 lam1 + f12 lam1 lam2 + f20 lam2 lam0) */
static sl_quad fit(const float *f, const lin *lam)
{
    sl_quad q = {0, 0, 0, 0, 0, 0};
    int i;
    for (i = 0; i < 3; i++) {
        quad_add(&q, 2.0f * f[i], lam[i], lam[i]);
        quad_add_lin(&q, -f[i], lam[i]);
        quad_add(&q, 4.0f * f[3 + i], lam[i], lam[(i + 1) % 3]);
    }
    return q;
}

/* Exact d, s, w of every light at one sample. */
static void sample(const sl_tri *t, const sl_lighting *env, sl_vec3 P, sl_vec3 N, int k,
                   float d[][6], float s[][6], float w[][6])
{
    sl_vec3 V = env->viewer == SL_VIEWER_LOCAL ? sl_v3_normalize(sl_v3_neg(P)) : sl_v3(0, 0, 1);
    int i;
    N = sl_v3_normalize(t->side ? sl_v3_neg(N) : N);
    for (i = 0; i < t->nfl; i++) {
        const sl_eye_light *l = t->fl[i].l;
        sl_vec3 toL = sl_v3_sub(l->pos, P);
        sl_vec3 L = l->directional ? l->pos : sl_v3_normalize(toL);
        float NdotL = sl_v3_dot(N, L);
        d[i][k] = NdotL;
        if (!t->fl[i].spec)
            s[i][k] = 0.0f; /* Ks*Is = 0: no highlight to fit */
        else if (env->form == SL_SPECULAR_REFLECT)
            s[i][k] = 2.0f * NdotL * sl_v3_dot(N, V) - sl_v3_dot(L, V); /* R.V */
        else
            s[i][k] = sl_v3_dot(N, sl_v3_normalize(sl_v3_add(L, V)));  /* N.H */
        w[i][k] = 1.0f;
        if (l->attenuated)
            w[i][k] = sl_attenuation(l, sl_v3_length(toL));
    }
}

static sl_vec3 load3(const float *v)
{
    return sl_v3(v[0], v[1], v[2]);
}

static float quad_at(const sl_quad *q, float X, float Y)
{
    return q->A * X * X + q->B * X * Y + q->C * Y * Y + q->D * X + q->E * Y + q->F;
}

/* Colour difference (largest channel) that one light makes between its
 * exact d, s, w and fitted dq, sq, wq at a point. */
static float light_error(const sl_tri *t, const sl_fast_light *f, float d, float s, float w,
                         float dq, float sq, float wq)
{
    float de = d > 0.0f ? d : 0.0f, dfit = dq > 0.0f ? dq : 0.0f;
    float we = f->varying_w ? w : 1.0f, wfit = f->varying_w ? wq : 1.0f;
    float err = sl_v3_max(f->KdIL) * fabsf(wfit * dfit - we * de) + sl_v3_max(f->KaIa) * fabsf(wfit - we);
    if (f->spec)
        err += sl_v3_max(f->KsIs) * fabsf(wfit * (dq > 0.0f ? sl_fast_spec(sq, t->n, -1.0f) : 0.0f) -
                                     we * (de > 0.0f ? sl_fast_spec(s, t->n, -1.0f) : 0.0f));
    return err;
}

/* Colour difference (largest channel) between the fitted and the exact
 * terms of every light at the point of screen barycentrics b. */
static float fit_error(const sl_tri *t, const sl_renderer *r, const float *wx, const float *wy,
                       const float *iw, const float *const vary[3], const float *b)
{
    float d[SL_MAX_LIGHTS][6], s[SL_MAX_LIGHTS][6], w[SL_MAX_LIGHTS][6];
    float sum = b[0] * iw[0] + b[1] * iw[1] + b[2] * iw[2], err = 0.0f;
    float X = b[1] * (wx[1] - wx[0]) + b[2] * (wx[2] - wx[0]);
    float Y = b[1] * (wy[1] - wy[0]) + b[2] * (wy[2] - wy[0]);
    sl_vec3 P = sl_v3(0, 0, 0), N = sl_v3(0, 0, 0);
    int i;
    for (i = 0; i < 3; i++) { /* perspective-correct attributes at that screen point */
        P = sl_v3_add(P, sl_v3_scale(load3(vary[i]), b[i] * iw[i] / sum));
        N = sl_v3_add(N, sl_v3_scale(load3(vary[i] + 3), b[i] * iw[i] / sum));
    }
    sample(t, &r->env, P, N, 0, d, s, w);
    for (i = 0; i < t->nfl; i++)
        err += light_error(t, &t->fl[i], d[i][0], s[i][0], w[i][0], quad_at(&t->fl[i].d, X, Y),
                           quad_at(&t->fl[i].s, X, Y), quad_at(&t->fl[i].w, X, Y));
    return err;
}

/* The fit checked at the centroid and at the three points between it and
 * the vertices (barycentrics 2/3, 1/6, 1/6): where the polynomials are
 * furthest from the six points they pass through inside the triangle.  On
 * a large triangle (over BW_EDGE_AREA pixels) also at the quarter points
 * of its edges: the fit's error grows as the cube of the triangle's size,
 * and there it can gather along an edge that the inner points do not see
 * (the 8-stack torus had a 3-step error so, in a triangle whose inner
 * points were within 1/32 of a step). */
static int fit_is_close(const sl_tri *t, const sl_renderer *r, const float *wx, const float *wy,
                        const float *iw, const float *const vary[3], int large)
{
    static const float pts[10][3] = {
        {1.0f / 3, 1.0f / 3, 1.0f / 3}, {2.0f / 3, 1.0f / 6, 1.0f / 6},
        {1.0f / 6, 2.0f / 3, 1.0f / 6}, {1.0f / 6, 1.0f / 6, 2.0f / 3},
        {0.75f, 0.25f, 0.0f}, {0.25f, 0.75f, 0.0f}, {0.0f, 0.75f, 0.25f},
        {0.0f, 0.25f, 0.75f}, {0.25f, 0.0f, 0.75f}, {0.75f, 0.0f, 0.25f}};
    int k;
    for (k = 0; k < 10; k++) {
        if (k == 4 && !large)
            return 1;
        if (!(fit_error(t, r, wx, wy, iw, vary, pts[k]) <= BW_MAX_ERR))
            return 0;
    }
    return 1;
}

int sl_bw_setup(sl_tri *t, const sl_renderer *r, const float *wx, const float *wy,
                const float *iw, const float *const vary[3])
{
    float X1 = wx[1] - wx[0], Y1 = wy[1] - wy[0], X2 = wx[2] - wx[0], Y2 = wy[2] - wy[0];
    float area2 = X1 * Y2 - X2 * Y1, d[SL_MAX_LIGHTS][6], s[SL_MAX_LIGHTS][6], w[SL_MAX_LIGHTS][6];
    lin lam[3];
    int i, k;
    if (!(area2 > 2.0f * BW_MIN_AREA))
        return 0;
    for (i = 0; i < t->nfl; i++)
        if (t->fl[i].l->spot)
            return 0;
    for (k = 0; k < 6; k++) { /* vertices, then midpoints (perspective-correct) */
        int a = k < 3 ? k : k - 3, b = k < 3 ? k : (k - 2) % 3;
        float ta = iw[a] / (iw[a] + iw[b]), tb = 1.0f - ta;
        sl_vec3 P = sl_v3_add(sl_v3_scale(load3(vary[a]), ta), sl_v3_scale(load3(vary[b]), tb));
        sl_vec3 N = sl_v3_add(sl_v3_scale(load3(vary[a] + 3), ta), sl_v3_scale(load3(vary[b] + 3), tb));
        sample(t, &r->env, P, N, k, d, s, w);
    }
    lam[1].a = Y2 / area2; lam[1].b = -X2 / area2; lam[1].c = 0.0f;
    lam[2].a = -Y1 / area2; lam[2].b = X1 / area2; lam[2].c = 0.0f;
    lam[0].a = -lam[1].a - lam[2].a; lam[0].b = -lam[1].b - lam[2].b; lam[0].c = 1.0f;
    for (i = 0; i < t->nfl; i++) {
        t->fl[i].d = fit(d[i], lam);
        t->fl[i].s = fit(s[i], lam);
        t->fl[i].w = fit(w[i], lam);
    }
    t->x0 = wx[0];
    t->y0 = wy[0];
    return fit_is_close(t, r, wx, wy, iw, vary, area2 > 2.0f * BW_EDGE_AREA);
}

typedef struct fd { float f, df, ddf; } fd; /* forward differences along x */

static fd fd_start(const sl_quad *q, float X, float Y)
{
    fd r;
    r.f = ((q->A * X + q->B * Y + q->D) * X) + (q->C * Y + q->E) * Y + q->F;
    r.df = q->A * (2.0f * X + 1.0f) + q->B * Y + q->D;
    r.ddf = 2.0f * q->A;
    return r;
}

static void fd_step(fd *v)
{
    v->f += v->df;
    v->df += v->ddf;
}

/* One light without attenuation or spot (the usual case): w = 1, so
 * its polynomial is not evaluated and the products by it are left out
 * (exact: 1 * v = v).  Here d and s are evaluated at each column, not
 * forward-differenced: on a row, f(X) = (A X + k1) X + k0 with
 * k1 = B Y + D and k0 = (C Y + E) Y + F, X = X0 + i, i = x - xl, so that
 * the SSE2 loop's lanes compute what the scalar loop does. */
typedef struct bw_row { float k1, k0; } bw_row;

static bw_row bw_row_of(const sl_quad *q, float Y)
{
    bw_row r;
    r.k1 = q->B * Y + q->D;
    r.k0 = (q->C * Y + q->E) * Y + q->F;
    return r;
}

#if SL_SIMD
/* Columns xl.. four at a time (the RGB888 + float depth framebuffer); returns the
 * first column left to the scalar loop. */
static int one_light_sse2(const sl_tri *t, sl_span *s, int from, int xl, int xr, float X0, bw_row rd, bw_row rs)
{
    const sl_fast_light *f = &t->fl[0];
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f), zero = _mm_setzero_ps();
    const __m128 Ad = _mm_set1_ps(f->d.A), As = _mm_set1_ps(f->s.A);
    int x, k;
    for (x = from; x + 3 <= xr; x += 4) {
        __m128 X, d, lit, c[3];
        int m = sse_depth_pass(s, x, lanes);
        if (!m)
            continue;
        X = _mm_add_ps(_mm_set1_ps(X0), _mm_add_ps(_mm_set1_ps((float)(x - xl)), lanes));
        d = _mm_add_ps(_mm_mul_ps(_mm_add_ps(_mm_mul_ps(Ad, X), _mm_set1_ps(rd.k1)), X), _mm_set1_ps(rd.k0));
        lit = _mm_cmpgt_ps(d, zero);
        c[0] = _mm_set1_ps(t->amb.x);
        c[1] = _mm_set1_ps(t->amb.y);
        c[2] = _mm_set1_ps(t->amb.z);
        if (_mm_movemask_ps(lit)) {
            __m128 cl[3];
            cl[0] = _mm_add_ps(c[0], _mm_mul_ps(_mm_set1_ps(f->KdIL.x), d));
            cl[1] = _mm_add_ps(c[1], _mm_mul_ps(_mm_set1_ps(f->KdIL.y), d));
            cl[2] = _mm_add_ps(c[2], _mm_mul_ps(_mm_set1_ps(f->KdIL.z), d));
            if (f->spec) {
                __m128 sv = _mm_add_ps(_mm_mul_ps(_mm_add_ps(_mm_mul_ps(As, X), _mm_set1_ps(rs.k1)), X),
                                       _mm_set1_ps(rs.k0));
                __m128 sp = sse_fast_spec(_mm_and_ps(lit, sv), t->n, f->spec_min);
                cl[0] = _mm_add_ps(cl[0], _mm_mul_ps(_mm_set1_ps(f->KsIs.x), sp));
                cl[1] = _mm_add_ps(cl[1], _mm_mul_ps(_mm_set1_ps(f->KsIs.y), sp));
                cl[2] = _mm_add_ps(cl[2], _mm_mul_ps(_mm_set1_ps(f->KsIs.z), sp));
            }
            for (k = 0; k < 3; k++)
                c[k] = sse_select(lit, cl[k], c[k]);
        }
        sse_store_rgb(s, x, sse_unorm8(c[0]), sse_unorm8(c[1]), sse_unorm8(c[2]), m);
    }
    return x;
}
#endif

#if SL_AVX2
/* one_light_sse2 eight columns a step, while the row holds eight from x
 * (the span's last step only in its columns); returns the first column
 * left. */
__attribute__((target("avx2,popcnt"))) static int one_light_avx2(const sl_tri *t, sl_span *s, int xl, int xr,
                                                                  int width, float X0, bw_row rd, bw_row rs)
{
    const sl_fast_light *f = &t->fl[0];
    const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), zero = _mm256_setzero_ps();
    const __m256 Ad = _mm256_set1_ps(f->d.A), As = _mm256_set1_ps(f->s.A);
    const __m256 zr = _mm256_set1_ps(s->zr), dz = _mm256_set1_ps(s->dz);
    const __m256 amb[3] = {_mm256_set1_ps(t->amb.x), _mm256_set1_ps(t->amb.y), _mm256_set1_ps(t->amb.z)};
    const __m256 kd[3] = {_mm256_set1_ps(f->KdIL.x), _mm256_set1_ps(f->KdIL.y), _mm256_set1_ps(f->KdIL.z)};
    const __m256 ks[3] = {_mm256_set1_ps(f->KsIs.x), _mm256_set1_ps(f->KsIs.y), _mm256_set1_ps(f->KsIs.z)};
    const __m256 eight = _mm256_set1_ps(8.0f), X0v = _mm256_set1_ps(X0);
    /* the centres' x and x - xl, whole numbers (plus a half) stepped exactly */
    __m256 xc = _mm256_add_ps(_mm256_set1_ps((float)xl + 0.5f), lanes), xi = lanes;
    int x, k;
    for (x = xl; x <= xr && x + 7 < width; x += 8, xc = _mm256_add_ps(xc, eight), xi = _mm256_add_ps(xi, eight)) {
        __m256 pass, X, d, lit, c[3];
        int m = sl_depth_step8(s->zb, x, xr, xc, zr, dz, &pass);
        if (!m)
            continue;
        X = _mm256_add_ps(X0v, xi);
        d = _mm256_add_ps(_mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(Ad, X), _mm256_set1_ps(rd.k1)), X),
                          _mm256_set1_ps(rd.k0));
        lit = _mm256_cmp_ps(d, zero, _CMP_GT_OQ);
        for (k = 0; k < 3; k++)
            c[k] = amb[k];
        if (_mm256_movemask_ps(lit)) {
            __m256 cl[3];
            for (k = 0; k < 3; k++)
                cl[k] = _mm256_add_ps(amb[k], _mm256_mul_ps(kd[k], d));
            if (f->spec) {
                __m256 sv = _mm256_add_ps(_mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(As, X), _mm256_set1_ps(rs.k1)), X),
                                          _mm256_set1_ps(rs.k0));
                __m256 sp = sl_fast_spec8(_mm256_and_ps(lit, sv), t->n, f->spec_min);
                for (k = 0; k < 3; k++)
                    cl[k] = _mm256_add_ps(cl[k], _mm256_mul_ps(ks[k], sp));
            }
            for (k = 0; k < 3; k++)
                c[k] = _mm256_blendv_ps(c[k], cl[k], lit);
        }
        sl_store_step8(s->crow + 3 * (size_t)x, sl_rgb12_8(c[0], c[1], c[2]), pass, m, x, width);
    }
    return x;
}
#endif

SL_SPAN_LOOP void one_light_loop(const sl_tri *t, sl_span *s, int xl, int xr, int width, float X0, float Y,
                                 int rgb888_zf32)
{
    const sl_fast_light *f = &t->fl[0];
    bw_row rd = bw_row_of(&f->d, Y), rs = bw_row_of(&f->s, Y);
    sl_vec3 amb = t->amb, kd = f->KdIL, ks = f->KsIs;
    float n = t->n, spec_min = f->spec_min, Ad = f->d.A, As = f->s.A;
    int x = xl, spec = f->spec;
    (void)width; /* (the AVX2 loop's) */
#if SL_SIMD
#if SL_AVX2
    if (rgb888_zf32 && t->simd >= SL_SIMD_AVX2)
        x = one_light_avx2(t, s, xl, xr, width, X0, rd, rs);
#endif
    if (rgb888_zf32 && t->simd)
        x = one_light_sse2(t, s, x, xl, xr, X0, rd, rs);
#endif
    for (; x <= xr; x++) {
        if (sl_depth_pass_k(s, x, rgb888_zf32)) {
            float X = X0 + (float)(x - xl), d = (Ad * X + rd.k1) * X + rd.k0;
            sl_vec3 c = amb;
            if (d > 0.0f) {
                c = sl_v3_add(c, sl_v3_scale(kd, d));
                if (spec)
                    c = sl_v3_add(c, sl_v3_scale(ks, sl_fast_spec((As * X + rs.k1) * X + rs.k0, n, spec_min)));
            }
            sl_span_store_k(s, x, c, rgb888_zf32);
        }
    }
}

static void span_one_light(const sl_tri *t, sl_span *s0, int xl, int xr, int width, float X, float Y)
{
    sl_span sp = *s0;
    if (t->rgb888_zf32)
        one_light_loop(t, &sp, xl, xr, width, X, Y, 1);
    else
        one_light_loop(t, &sp, xl, xr, width, X, Y, 0);
}

void sl_span_bishop_weimer(sl_renderer *r, const sl_tri *t, sl_span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0, *s = &sp;
    fd dv[SL_MAX_LIGHTS], sv[SL_MAX_LIGHTS], wv[SL_MAX_LIGHTS];
    float X = (float)xl + 0.5f - t->x0, Y = y - t->y0;
    int i, x;
    if (t->nfl == 1 && !t->fl[0].varying_w) {
        span_one_light(t, s, xl, xr, r->fb->full_width, X, Y);
        return;
    }
    for (i = 0; i < t->nfl; i++) {
        dv[i] = fd_start(&t->fl[i].d, X, Y);
        sv[i] = fd_start(&t->fl[i].s, X, Y);
        wv[i] = fd_start(&t->fl[i].w, X, Y);
    }
    for (x = xl; x <= xr; x++) {
        if (sl_depth_pass(s, x)) {
            sl_vec3 c = t->amb;
            for (i = 0; i < t->nfl; i++) {
                const sl_fast_light *f = &t->fl[i];
                float wl = f->varying_w ? wv[i].f : 1.0f, dl = dv[i].f;
                if (f->varying_w)
                    c = sl_v3_add(c, sl_v3_scale(f->KaIa, wl));
                if (dl > 0.0f) {
                    c = sl_v3_add(c, sl_v3_scale(f->KdIL, wl * dl));
                    if (f->spec)
                        c = sl_v3_add(c, sl_v3_scale(f->KsIs, wl * sl_fast_spec(sv[i].f, t->n, f->spec_min)));
                }
            }
            sl_span_store(s, x, c);
        }
        for (i = 0; i < t->nfl; i++) {
            fd_step(&dv[i]);
            if (t->fl[i].spec)
                fd_step(&sv[i]);
            if (t->fl[i].varying_w)
                fd_step(&wv[i]);
        }
    }
}

/* ---- Span fits: for triangles the quadratics do not fit ----
 *
 * A triangle too large or too curved for one pair of quadratics is not
 * shaded per pixel outright: each of its long spans is cut into segments,
 * and in each segment d, s and w are fitted by quadratics in x through
 * their exact values at u = 0, L/2 and L (u measured in pixels from the
 * segment's first pixel centre, L its length), checked (the colour within
 * SPAN_MAX_ERR, an eighth of a step) at L/4 and 3L/4.  A segment that
 * fails is halved, which reuses three of its five samples (the new fit
 * points are the old 0, L/4, L/2); under SPAN_MIN_SEG pixels it is shaded
 * per pixel by phong-fast, as is a segment whose error is so far over
 * that even an eighth of its length would fail; after such a failure the
 * next try waits for a stretch of pixels that doubles with each failure in
 * a row.  The next segment starts from the last one's u = L sample.  So
 * the per-pixel cost stays a few additions wherever the shading is smooth
 * along a row, and the method's error bound holds. */

#define SPAN_MIN_SEG 8
#define SPAN_MAX_ERR (0.125f / 255.0f)
#define SPAN_MAX_SEG 64

/* Exact d, s, w of every light at the samples of a segment: slot 0 at
 * u = 0, 1 at L/2, 2 at L, 3 at L/4, 4 at 3L/4. */
typedef struct seg_samples {
    float d[SL_MAX_LIGHTS][6], s[SL_MAX_LIGHTS][6], w[SL_MAX_LIGHTS][6];
} seg_samples;

/* Slot k of q: the exact values at the centre of column x (fractional x
 * allowed) of row y. */
static void sample_at(const sl_tri *t, const sl_lighting *env, float x, float y, int k,
                      seg_samples *q)
{
    float X = x + 0.5f, iw = sl_plane_at(&t->w, X, y), v[6];
    int i;
    for (i = 0; i < 6; i++)
        v[i] = sl_plane_at(&t->vary[i], X, y) / iw;
    sample(t, env, sl_v3(v[0], v[1], v[2]), sl_v3(v[3], v[4], v[5]), k, q->d, q->s, q->w);
}

#if SL_SIMD
/* sample_at of up to four columns x[0 .. n-1] of row y into slots
 * slot[0 .. n-1], in lanes: the same operations in each (IEEE single
 * precision, correctly rounded square roots and divisions), so the same
 * floats; an attenuated light's weight lane by lane. */
static void samples_at_sse2(const sl_tri *t, const sl_lighting *env, const float *x, int n, float y,
                            const int *slot, seg_samples *q)
{
    const __m128 neg = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps(), Y = _mm_set1_ps(y);
    float xs[4], d[4], sv[4], w[4];
    __m128 X, iw, P[3], N[3], V[3];
    int i, k;
    for (k = 0; k < 4; k++)
        xs[k] = x[k < n ? k : 0] + 0.5f;
    X = _mm_loadu_ps(xs);
    /* sl_plane_at: (a0 + dx X) + dy Y */
#define PLANE_AT(pl) _mm_add_ps(_mm_add_ps(_mm_set1_ps((pl)->a0), _mm_mul_ps(_mm_set1_ps((pl)->dx), X)), \
                                _mm_mul_ps(_mm_set1_ps((pl)->dy), Y))
    iw = PLANE_AT(&t->w);
    for (k = 0; k < 3; k++) {
        P[k] = _mm_div_ps(PLANE_AT(&t->vary[k]), iw);
        N[k] = _mm_div_ps(PLANE_AT(&t->vary[3 + k]), iw);
    }
#undef PLANE_AT
    /* sample */
    if (env->viewer == SL_VIEWER_LOCAL) {
        for (k = 0; k < 3; k++)
            V[k] = _mm_xor_ps(P[k], neg);
        sse_normalize3(&V[0], &V[1], &V[2]);
    } else {
        V[0] = zero;
        V[1] = zero;
        V[2] = _mm_set1_ps(1.0f);
    }
    if (t->side)
        for (k = 0; k < 3; k++)
            N[k] = _mm_xor_ps(N[k], neg);
    sse_normalize3(&N[0], &N[1], &N[2]);
    for (i = 0; i < t->nfl; i++) {
        const sl_eye_light *l = t->fl[i].l;
        __m128 toL[3], L[3], NdotL, sp;
        for (k = 0; k < 3; k++)
            toL[k] = _mm_sub_ps(_mm_set1_ps((&l->pos.x)[k]), P[k]);
        for (k = 0; k < 3; k++)
            L[k] = l->directional ? _mm_set1_ps((&l->pos.x)[k]) : toL[k];
        if (!l->directional)
            sse_normalize3(&L[0], &L[1], &L[2]);
        NdotL = sse_dot(N, L);
        if (!t->fl[i].spec) {
            sp = zero;
        } else if (env->form == SL_SPECULAR_REFLECT) {
            sp = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(2.0f), NdotL), sse_dot(N, V)), sse_dot(L, V));
        } else {
            __m128 H[3];
            for (k = 0; k < 3; k++)
                H[k] = _mm_add_ps(L[k], V[k]);
            sse_normalize3(&H[0], &H[1], &H[2]);
            sp = sse_dot(N, H);
        }
        _mm_storeu_ps(d, NdotL);
        _mm_storeu_ps(sv, sp);
        for (k = 0; k < 4; k++)
            w[k] = 1.0f;
        if (l->attenuated) {
            float tl[3][4];
            for (k = 0; k < 3; k++)
                _mm_storeu_ps(tl[k], toL[k]);
            for (k = 0; k < n; k++)
                w[k] = sl_attenuation(l, sl_v3_length(sl_v3(tl[0][k], tl[1][k], tl[2][k])));
        }
        for (k = 0; k < n; k++) {
            q->d[i][slot[k]] = d[k];
            q->s[i][slot[k]] = sv[k];
            q->w[i][slot[k]] = w[k];
        }
    }
}
#endif

/* sample_at of columns x[0 .. n-1] (n <= 4) of row y into slots slot[]. */
static void samples_at(const sl_tri *t, const sl_lighting *env, const float *x, int n, float y,
                       const int *slot, seg_samples *q)
{
    int k;
#if SL_SIMD
    if (t->simd) {
        samples_at_sse2(t, env, x, n, y, slot, q);
        return;
    }
#endif
    for (k = 0; k < n; k++)
        sample_at(t, env, x[k], y, slot[k], q);
}

static void move_slot(seg_samples *q, int nfl, int from, int to)
{
    int i;
    for (i = 0; i < nfl; i++) {
        q->d[i][to] = q->d[i][from];
        q->s[i][to] = q->s[i][from];
        q->w[i][to] = q->w[i][from];
    }
}

/* f(u) = F + D u + A u^2 through f(0) = a, f(L/2) = m, f(L) = b. */
static sl_quad fit_1d(float a, float m, float b, float L)
{
    sl_quad q = {0, 0, 0, 0, 0, 0};
    q.F = a;
    q.A = 2.0f * (a - 2.0f * m + b) / (L * L);
    q.D = (b - a) / L - q.A * L;
    return q;
}

/* Fits seg's quadratics (measured from column a of row y) to the samples
 * in q, 1 when both check points pass; *worst: the larger check error. */
static int fit_segment(sl_tri *seg, const sl_tri *t, const seg_samples *q, int a, float L, float y,
                       float *worst)
{
    int i, k;
    *worst = 0.0f;
    for (i = 0; i < t->nfl; i++) {
        seg->fl[i].d = fit_1d(q->d[i][0], q->d[i][1], q->d[i][2], L);
        seg->fl[i].s = fit_1d(q->s[i][0], q->s[i][1], q->s[i][2], L);
        seg->fl[i].w = fit_1d(q->w[i][0], q->w[i][1], q->w[i][2], L);
    }
    for (k = 3; k <= 4; k++) {
        float u = (k == 3 ? 0.25f : 0.75f) * L, err = 0.0f;
        for (i = 0; i < t->nfl; i++)
            err += light_error(t, &seg->fl[i], q->d[i][k], q->s[i][k], q->w[i][k],
                               quad_at(&seg->fl[i].d, u, 0.0f), quad_at(&seg->fl[i].s, u, 0.0f),
                               quad_at(&seg->fl[i].w, u, 0.0f));
        if (!(err <= SPAN_MAX_ERR)) {
            *worst = err;
            return 0;
        }
        *worst = err > *worst ? err : *worst;
    }
    seg->x0 = (float)a + 0.5f;
    seg->y0 = y;
    return 1;
}

int sl_bw_span_fits(const sl_tri *t, int xl, int xr)
{
    int i;
    if (xr - xl + 1 < 2 * SPAN_MIN_SEG)
        return 0;
    for (i = 0; i < t->nfl; i++)
        if (t->fl[i].l->spot)
            return 0;
    return 1;
}

/* What one row's pieces pass to the next: whether q's slot 0 already holds
 * the next piece's start, the longest piece to try, and the back-off. */
typedef struct seg_state {
    int have_start, cap, skip, backoff;
} seg_state;

/* Shades the piece of row y that starts at column a (at most len pixels):
 * fitted, halved until a fit passes, or per pixel.  Returns the pixels
 * shaded. */
static int shade_piece(sl_renderer *r, const sl_tri *t, sl_tri *seg, sl_span *sp, seg_samples *q,
                       seg_state *st, int a, int len, float y)
{
    const sl_lighting *env = &r->env;
    float fa = (float)a, L = (float)len, worst;
    {
        static const int first[4] = {0, 1, 2, 3}, rest[4] = {1, 2, 3, 4};
        float at[5];
        int from = st->have_start; /* slot 0 there already */
        at[0] = fa;
        at[1] = fa + 0.5f * L;
        at[2] = fa + L;
        at[3] = fa + 0.25f * L;
        at[4] = fa + 0.75f * L;
        samples_at(t, env, at + from, 4, y, from ? rest : first, q);
        if (!from)
            sample_at(t, env, at[4], y, 4, q);
    }
    for (;;) {
        if (fit_segment(seg, t, q, a, L, y, &worst)) {
            sl_span_bishop_weimer(r, seg, sp, a, a + len - 1, y);
            move_slot(q, t->nfl, 2, 0); /* u = L is the next piece's u = 0 ... */
            st->have_start = L == (float)len; /* ... unless halving left L half a pixel over */
            st->cap = 2 * len < SPAN_MAX_SEG ? 2 * len : SPAN_MAX_SEG;
            st->backoff = 2 * SPAN_MIN_SEG;
            return len;
        }
        /* the error falls as the cube of the length: hopeless when even an
         * eighth of the length would still fail, or too short */
        if (len < 2 * SPAN_MIN_SEG || !(worst <= 512.0f * SPAN_MAX_ERR)) {
            sl_span_phong_fast(r, t, sp, a, a + len - 1, y);
            st->have_start = 0;
            st->cap = 2 * SPAN_MIN_SEG;
            st->skip = st->backoff; /* the next try waits longer after each failure */
            st->backoff = st->backoff < 16 * SPAN_MAX_SEG ? 2 * st->backoff : st->backoff;
            return len;
        }
        len /= 2; /* halve: 0 stays, L/2 <- L/4, L <- L/2, new quarter points */
        L *= 0.5f;
        move_slot(q, t->nfl, 1, 2);
        move_slot(q, t->nfl, 3, 1);
        {
            static const int quarters[2] = {3, 4};
            float at[2];
            at[0] = fa + 0.25f * L;
            at[1] = fa + 0.75f * L;
            samples_at(t, env, at, 2, y, quarters, q);
        }
    }
}

void sl_span_bw_segments(sl_renderer *r, const sl_tri *t, sl_span *s0, int xl, int xr, float y)
{
    seg_samples q;
    seg_state st = {0, SPAN_MAX_SEG, 0, 2 * SPAN_MIN_SEG};
    sl_tri seg = *t;
    sl_span sp = *s0;
    int a = xl;
    while (a <= xr) {
        int left = xr - a + 1, done;
        if (st.skip > 0) { /* after a piece that no fit came near: per pixel for a while */
            done = left < st.skip ? left : st.skip;
            sl_span_phong_fast(r, t, &sp, a, a + done - 1, y);
            st.skip -= done;
        } else {
            done = shade_piece(r, t, &seg, &sp, &q, &st, a, left < st.cap ? left : st.cap, y);
        }
        a += done;
    }
}

#else
typedef int sl_no_fast_methods; /* ISO C wants something in a file */
#endif
