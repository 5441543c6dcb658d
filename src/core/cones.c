/* cones.c — a group of eight back faces culled whole (the AVX2 builds).
 *
 * sl_mesh.cones bounds each group of eight triangles (src/scene/cones.c).
 * A group is culled whole only when every one of its triangles would be
 * culled by the exact test anyway: its corners inside the clip volume
 * (outcode 0) and its snapped determinant below zero.  The group's sphere
 * lies inside the clip volume with a margin, and its cone of normals faces
 * away from the eye by more than a distance D that no rounding can undo.
 * With the model-view M (3x3 part M3), the window scale K = sx sy P00 P11
 * and w = -z_eye, a triangle's exact window determinant is
 *
 *     det = K det(M3) N.(E - p0) / (w0 w1 w2)
 *
 * (N = e1 x e2, twice the area along the unit normal n; E the eye in
 * object space), and snapping each corner to within delta of its exact
 * window position moves it by at most 2 sqrt 2 delta (|e1| + |e2|)_window
 * + 8 delta^2.  The window edges are at most sigma |e| (1 + tau) G / w_min
 * (sigma bounds |M3|, tau the corners' |x/w| and |y/w|, G the window scale
 * of a unit at w = 1), so n.(E - p0) < -D with
 *
 *     D = (2 sqrt 2 delta sigma (1 + tau) G q / w_min + 8 delta^2 q2) w_max^3 / (K |det M3|)
 *
 * (q, q2: the group's largest (|e1| + |e2|) / 2A and 1 / 2A) makes every
 * snapped determinant negative.  delta is the snap (1/512 pixel) and the
 * vertex stage's rounding, bounded from the mesh's sphere and the
 * matrices.  The largest n.(E - c) over the cone (axis a, half-angle
 * alpha) is |v| cos(theta - alpha) (v = E - c, theta its angle to a); the
 * corners lie within rho of c.  All of it in double precision, on the
 * stored floats, which the builder rounded outwards.
 *
 * The skipped groups' vertices need no transform when nothing else uses
 * them (sl_cones_mark), so a frame costs what its front faces need.
 */
#include <math.h>
#include <string.h>
#include "draw.h"

#if SL_AVX2

#define U (1.0 / 16777216.0) /* 2^-24: single precision's unit roundoff */
static inline double dmax(double a, double b) { return a > b ? a : b; }
static inline double dmin(double a, double b) { return a < b ? a : b; }

#define MARGIN (1.0 / 1024.0) /* of w: the clip volume's planes, no rounding near them */

static int sphere_in(const sl_cone_view *v, const double ce[3], double re);

/* 1 when d's projection and model-view have the shapes the bound is made
 * for (sl_mat4_perspective's zeros; an affine model-view), filling v. */
int sl_cone_view_init(const sl_draw *d, sl_cone_view *v)
{
    const float *P = d->r->proj.m, *m = d->mv.m;
    const sl_framebuffer *fb = d->r->fb;
    const float *h = d->mesh->cones;
    double det, inv[3][3], sx = 0.5 * fb->full_width, sy = 0.5 * fb->full_height, X[3], S[3], f = 0.0;
    int i, j;
    static const int zero[] = {1, 2, 3, 4, 6, 7, 8, 9, 12, 13, 15};
    for (i = 0; i < (int)(sizeof zero / sizeof zero[0]); i++)
        if (P[zero[i]] != 0.0f)
            return 0;
    if (!(P[0] > 0.0f && P[5] > 0.0f && P[11] == -1.0f) || m[3] != 0.0f || m[7] != 0.0f || m[11] != 0.0f ||
        m[15] != 1.0f)
        return 0;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            v->M[i][j] = m[4 * j + i];
            f += v->M[i][j] * v->M[i][j];
        }
        v->t[i] = m[12 + i];
    }
    det = v->M[0][0] * (v->M[1][1] * v->M[2][2] - v->M[1][2] * v->M[2][1]) -
          v->M[0][1] * (v->M[1][0] * v->M[2][2] - v->M[1][2] * v->M[2][0]) +
          v->M[0][2] * (v->M[1][0] * v->M[2][1] - v->M[1][1] * v->M[2][0]);
    if (!(fabs(det) > 1e-30) || !(fabs(det) < 1e30))
        return 0;
    /* the eye in object space: M3^-1 (-t) */
    inv[0][0] = v->M[1][1] * v->M[2][2] - v->M[1][2] * v->M[2][1];
    inv[0][1] = v->M[0][2] * v->M[2][1] - v->M[0][1] * v->M[2][2];
    inv[0][2] = v->M[0][1] * v->M[1][2] - v->M[0][2] * v->M[1][1];
    inv[1][0] = v->M[1][2] * v->M[2][0] - v->M[1][0] * v->M[2][2];
    inv[1][1] = v->M[0][0] * v->M[2][2] - v->M[0][2] * v->M[2][0];
    inv[1][2] = v->M[0][2] * v->M[1][0] - v->M[0][0] * v->M[1][2];
    inv[2][0] = v->M[1][0] * v->M[2][1] - v->M[1][1] * v->M[2][0];
    inv[2][1] = v->M[0][1] * v->M[2][0] - v->M[0][0] * v->M[2][1];
    inv[2][2] = v->M[0][0] * v->M[1][1] - v->M[0][1] * v->M[1][0];
    for (i = 0; i < 3; i++)
        v->E[i] = -(inv[i][0] * v->t[0] + inv[i][1] * v->t[1] + inv[i][2] * v->t[2]) / det;
    v->sgn = det > 0.0 ? 1.0 : -1.0;
    {
        /* the largest stretch: at most the Frobenius norm, and at most
         * sqrt(largest column sum x largest row sum) */
        double c1 = 0.0, r1 = 0.0;
        for (i = 0; i < 3; i++) {
            c1 = dmax(c1, fabs(v->M[0][i]) + fabs(v->M[1][i]) + fabs(v->M[2][i]));
            r1 = dmax(r1, fabs(v->M[i][0]) + fabs(v->M[i][1]) + fabs(v->M[i][2]));
        }
        v->sigma = dmin(sqrt(f), sqrt(c1 * r1)) * (1.0 + 1e-12);
    }
    v->sx = sx;
    v->sy = sy;
    v->P0 = P[0]; v->P5 = P[5]; v->P10 = P[10]; v->P14 = P[14];
    v->gx = d->gx; v->gy = d->gy;
    v->kdet = sx * sy * v->P0 * v->P5 * fabs(det);
    v->rkdet = (1.0 + 1e-15) / v->kdet;
    v->rP0 = (1.0 + 1e-15) / v->P0;
    v->rP5 = (1.0 + 1e-15) / v->P5;
    v->G = sqrt(sx * v->P0 * sx * v->P0 + sy * v->P5 * sy * v->P5);
    /* the eye-space rounding: a four-term sum of products in single
     * precision errs by at most 4u times the sum of the terms' sizes
     * (taken 5u), for any vertex within the mesh's sphere */
    for (j = 0; j < 3; j++)
        X[j] = fabs((double)h[j]) + (double)h[3];
    for (i = 0; i < 3; i++)
        S[i] = fabs(v->M[i][0]) * X[0] + fabs(v->M[i][1]) * X[1] + fabs(v->M[i][2]) * X[2] + fabs(v->t[i]);
    v->err[0] = 5.0 * U * S[0];
    v->err[1] = 5.0 * U * S[1];
    v->err[2] = 5.0 * U * S[2];
    {
        /* the whole mesh inside the clip volume: no group's test needed */
        double ce[3];
        for (i = 0; i < 3; i++)
            ce[i] = v->M[i][0] * h[0] + v->M[i][1] * h[1] + v->M[i][2] * h[2] + v->t[i];
        v->inside = sphere_in(v, ce, v->sigma * h[3] + v->err[0] + v->err[1] + v->err[2]);
    }
    return isfinite(v->kdet + v->G + v->E[0] + v->E[1] + v->E[2] + v->err[0] + v->err[1] + v->err[2]);
}

/* z_clip + w (near) and w - z_clip (far) at eye depth z, less the margin. */
static int depth_in(const sl_cone_view *v, double z)
{
    double mag = (fabs(v->P10) + 1.0) * fabs(z) + fabs(v->P14);
    return (v->P10 - 1.0) * z + v->P14 >= MARGIN * mag && -(1.0 + v->P10) * z - v->P14 >= MARGIN * mag;
}

/* 1 when a sphere of centre ce (eye space) and radius re lies inside the
 * clip volume, away from its planes: x, y within the guard band, z
 * between near and far. */
static int sphere_in(const sl_cone_view *v, const double ce[3], double re)
{
    double wmin = -ce[2] - re;
    return wmin > 0.0 && v->P0 * (fabs(ce[0]) + re) <= v->gx * (1.0 - MARGIN) * wmin &&
           v->P5 * (fabs(ce[1]) + re) <= v->gy * (1.0 - MARGIN) * wmin && depth_in(v, ce[2] - re) &&
           depth_in(v, ce[2] + re);
}

/* D = A q + B q2 for the corners of a group within the sphere (ce, re)
 * of eye space; 0 when the sphere is not inside the clip volume (in:
 * known to be, or known to hold corners that are) or reaches w = 0. */
static int margins(const sl_cone_view *v, const double ce[3], double re, int in, double *A, double *B)
{
    double wmin = -ce[2] - re, wmax = -ce[2] + re, nx, ny, delta, w3;
    if (!(wmin > 0.0) || (!in && !sphere_in(v, ce, re)))
        return 0;
    /* the corners' |x / w| and |y / w| (times P0, P5); a corner's window
     * error: the snap, the window arithmetic's rounding, the eye-space
     * error carried through x / w */
    nx = v->P0 * (fabs(ce[0]) + re) / wmin;
    ny = v->P5 * (fabs(ce[1]) + re) / wmin;
    delta = 1.0 / 512.0 + 8.0 * U * (v->sx * (1.0 + nx) + v->sy * (1.0 + ny)) +
            dmax(v->sx * (v->P0 * v->err[0] + nx * v->err[2]), v->sy * (v->P5 * v->err[1] + ny * v->err[2])) / wmin +
            1e-9;
    w3 = wmax * wmax * wmax / v->kdet;
    *A = 2.0 * sqrt(2.0) * delta * v->sigma * (1.0 + dmax(nx / v->P0, ny / v->P5)) * v->G / wmin * w3;
    *B = 8.0 * delta * delta * w3;
    return isfinite(*A + *B);
}

/* Field f of the group in lane l of the four at q. */
#define F(f) ((double)q[4 * (f) + l])

/* The test of the group in lane l of the four at q. */
static int culls(const sl_cone_view *v, const float *q, int l)
{
    double ce[3], vv[3], s, l1, r2, X, A, B;
    int i;
    if (!(F(3) > 0.0))
        return 0;
    /* the cone: every n.(E - p0) <= |v| cos(theta - alpha) + rho, which
     * must be below -D (v = E - c; s = a.v, raised by what the stored
     * axis's length, 1 within 2^-23, may hide: the bound grows with s
     * where it can cull, s < 0) */
    for (i = 0; i < 3; i++)
        vv[i] = v->E[i] - F(5 + i);
    l1 = fabs(vv[0]) + fabs(vv[1]) + fabs(vv[2]);
    s = v->sgn * (F(0) * vv[0] + F(1) * vv[1] + F(2) * vv[2]) + 2.5e-7 * l1;
    X = -s * F(3) - F(8) - 1e-12 * (l1 + 1.0);
    r2 = vv[0] * vv[0] + vv[1] * vv[1] + vv[2] * vv[2] - s * s;
    r2 = (r2 > 0.0 ? r2 : 0.0) * (F(4) * F(4)) * (1.0 + 1e-12);
    if (!(s < 0.0) || !(X > 0.0) || !(X * X > r2))
        return 0;
    /* the group's margins, from its sphere in eye space (rounding added);
     * inside the clip volume when the whole mesh is */
    for (i = 0; i < 3; i++)
        ce[i] = v->M[i][0] * F(5) + v->M[i][1] * F(6) + v->M[i][2] * F(7) + v->t[i];
    if (!margins(v, ce, v->sigma * F(8) + v->err[0] + v->err[1] + v->err[2], v->inside, &A, &B))
        return 0;
    X -= A * F(9) + B * F(10);
    return X > 0.0 && X * X > r2;
}
#undef F

int sl_cone_culls(const sl_cone_view *v, const float *q, int lane)
{
    return culls(v, q, lane);
}

#include <immintrin.h>

/* culls for the four groups at q when the whole mesh is inside the clip
 * volume (v->inside), in four double lanes (1 / wmin taken once); bit l of
 * the result for lane l. */
__attribute__((target("avx2,popcnt"))) static int culls4(const sl_cone_view *v, const float *q)
{
    const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
#define F(f) _mm256_cvtps_pd(_mm_loadu_ps(q + 4 * (f)))
    __m256d vx = _mm256_sub_pd(_mm256_set1_pd(v->E[0]), F(5)), vy = _mm256_sub_pd(_mm256_set1_pd(v->E[1]), F(6));
    __m256d vz = _mm256_sub_pd(_mm256_set1_pd(v->E[2]), F(7)), cs = F(3), sn = F(4), l1, s, X, r2, ok;
    l1 = _mm256_add_pd(_mm256_add_pd(_mm256_andnot_pd(sign, vx), _mm256_andnot_pd(sign, vy)), _mm256_andnot_pd(sign, vz));
    s = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(F(0), vx), _mm256_mul_pd(F(1), vy)), _mm256_mul_pd(F(2), vz));
    s = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(v->sgn), s), _mm256_mul_pd(_mm256_set1_pd(2.5e-7), l1));
    X = _mm256_sub_pd(_mm256_sub_pd(_mm256_mul_pd(_mm256_xor_pd(s, sign), cs), F(8)),
                      _mm256_mul_pd(_mm256_set1_pd(1e-12), _mm256_add_pd(l1, _mm256_set1_pd(1.0))));
    r2 = _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(vx, vx), _mm256_mul_pd(vy, vy)), _mm256_mul_pd(vz, vz)),
                       _mm256_mul_pd(s, s));
    r2 = _mm256_mul_pd(_mm256_mul_pd(_mm256_max_pd(r2, zero), _mm256_mul_pd(sn, sn)), _mm256_set1_pd(1.0 + 1e-12));
    ok = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(cs, zero, _CMP_GT_OQ), _mm256_cmp_pd(s, zero, _CMP_LT_OQ)),
                       _mm256_and_pd(_mm256_cmp_pd(X, zero, _CMP_GT_OQ), _mm256_cmp_pd(_mm256_mul_pd(X, X), r2, _CMP_GT_OQ)));
    if (!_mm256_movemask_pd(ok)) /* no lane's cone faces away enough */
        return 0;
    {
        /* margins() in the lanes (the mesh inside the clip volume) */
        const __m256d cx = F(5), cy = F(6), cz = F(7), one = _mm256_set1_pd(1.0);
        __m256d ce[3], re, wmin, wmax, rw, nx, ny, delta, w3, A, B;
        int i;
        for (i = 0; i < 3; i++)
            ce[i] = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(v->M[i][0]), cx),
                                                              _mm256_mul_pd(_mm256_set1_pd(v->M[i][1]), cy)),
                                                _mm256_mul_pd(_mm256_set1_pd(v->M[i][2]), cz)),
                                  _mm256_set1_pd(v->t[i]));
        re = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(v->sigma), F(8)), _mm256_set1_pd(v->err[0] + v->err[1] + v->err[2]));
        wmin = _mm256_sub_pd(_mm256_xor_pd(ce[2], sign), re);
        wmax = _mm256_add_pd(_mm256_xor_pd(ce[2], sign), re);
        ok = _mm256_and_pd(ok, _mm256_cmp_pd(wmin, zero, _CMP_GT_OQ));
        rw = _mm256_mul_pd(_mm256_div_pd(one, _mm256_max_pd(wmin, _mm256_set1_pd(1e-300))), _mm256_set1_pd(1.0 + 1e-15));
        nx = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(v->P0), _mm256_add_pd(_mm256_andnot_pd(sign, ce[0]), re)), rw);
        ny = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(v->P5), _mm256_add_pd(_mm256_andnot_pd(sign, ce[1]), re)), rw);
        delta = _mm256_add_pd(_mm256_set1_pd(1.0 / 512.0),
                              _mm256_mul_pd(_mm256_set1_pd(8.0 * U),
                                            _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(v->sx), _mm256_add_pd(one, nx)),
                                                          _mm256_mul_pd(_mm256_set1_pd(v->sy), _mm256_add_pd(one, ny)))));
        delta = _mm256_add_pd(delta, _mm256_add_pd(_mm256_mul_pd(_mm256_max_pd(
            _mm256_mul_pd(_mm256_set1_pd(v->sx), _mm256_add_pd(_mm256_set1_pd(v->P0 * v->err[0]), _mm256_mul_pd(nx, _mm256_set1_pd(v->err[2])))),
            _mm256_mul_pd(_mm256_set1_pd(v->sy), _mm256_add_pd(_mm256_set1_pd(v->P5 * v->err[1]), _mm256_mul_pd(ny, _mm256_set1_pd(v->err[2]))))), rw),
            _mm256_set1_pd(1e-9)));
        /* (the reciprocals rounded up a little: bounds, not values) */
        w3 = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(wmax, wmax), wmax), _mm256_set1_pd(v->rkdet));
        A = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(2.0 * sqrt(2.0)), delta), _mm256_set1_pd(v->sigma)),
                          _mm256_add_pd(one, _mm256_max_pd(_mm256_mul_pd(nx, _mm256_set1_pd(v->rP0)),
                                                           _mm256_mul_pd(ny, _mm256_set1_pd(v->rP5)))));
        A = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(A, _mm256_set1_pd(v->G)), rw), w3);
        B = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(8.0), delta), delta), w3);
        X = _mm256_sub_pd(X, _mm256_add_pd(_mm256_mul_pd(A, F(9)), _mm256_mul_pd(B, F(10))));
    }
    ok = _mm256_and_pd(ok, _mm256_and_pd(_mm256_cmp_pd(X, zero, _CMP_GT_OQ), _mm256_cmp_pd(_mm256_mul_pd(X, X), r2, _CMP_GT_OQ)));
#undef F
    return _mm256_movemask_pd(ok);
}

__attribute__((target("avx2,popcnt"))) int sl_cones_quad(const sl_cone_view *v, const float *quads, int q)
{
    const float *g = quads + 4 * SL_CONE_FLOATS * (size_t)q;
    int bits = 0, l;
    if (v->inside)
        return culls4(v, g);
    for (l = 0; l < 4; l++) /* each group's own clip-volume test */
        bits |= culls(v, g, l) << l;
    return bits;
}

/* need[] set for the vertex blocks of the 24 corners at ix: their block
 * numbers in three vector shifts, then 24 byte stores. */
__attribute__((target("avx2,popcnt"))) static void mark24(const uint32_t *ix, uint8_t *need)
{
    uint32_t b[24];
    int k;
    for (k = 0; k < 3; k++)
        _mm256_storeu_si256((__m256i *)(void *)(b + 8 * k),
                            _mm256_srli_epi32(_mm256_loadu_si256((const __m256i *)(const void *)(ix + 8 * k)), 3));
    for (k = 0; k < 24; k++)
        need[b[k]] = 1;
}

int sl_cones_mark_groups(const sl_cone_view *v, const sl_mesh *m, int g, int end, uint8_t *culled,
                         uint8_t *need)
{
    const float *quads = m->cones + SL_CONE_HEADER;
    int n = m->ntris / 8, k, any = 0;
    end = end < n ? end : n;
    for (; g < end; g += 4) {
        int bits = sl_cones_quad(v, quads, g / 4), l;
        for (l = 0; l < 4 && g + l < end; l++) {
            const uint32_t *ix = m->tri + 24 * (size_t)(g + l);
            culled[g + l] = (uint8_t)(bits >> l & 1);
            if (!(bits >> l & 1))
                mark24(ix, need);
        }
        any |= bits & ((1 << l) - 1); /* (the quad's groups before end) */
    }
    if (end == n)
        for (k = 24 * n; k < 3 * m->ntris; k++) /* the triangles after the last group */
            need[m->tri[k] >> 3] = 1;
    return any;
}

int sl_cones_mark(const sl_draw *d, uint8_t *culled, uint8_t *need)
{
    sl_cone_view v;
    if (!sl_cone_view_init(d, &v))
        return 0;
    memset(need, 0, (size_t)d->mesh->nverts / 8 + 1);
    return sl_cones_mark_groups(&v, d->mesh, 0, d->mesh->ntris / 8, culled, need);
}

#endif
