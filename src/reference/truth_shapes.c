/* truth_shapes.c — exact ray intersections with the procedural shapes, in
 * object space and double precision.
 *
 * The eye-space ray t*d becomes o + s*u in object space (o the eye in object
 * space, u the unit direction, s = t*|inv*d|), shifted to start at the
 * point closest to the object's centre, which keeps every quantity of the
 * order of the object's size:
 *  - sphere |p| = r: a quadratic, solved in that shifted form;
 *  - torus about y, (|p|^2 + R^2 - r^2)^2 = 4 R^2 (x^2 + z^2): a quartic
 *    whose real roots are isolated between the roots of its derivatives
 *    (recursively: cubic, quadratic, linear) and bisected to the last bit,
 *    then polished by Newton steps on the distance to the tube;
 *  - plane: y = 0 inside the square |x|, |z| <= size/2.
 * Shapes are those of mesh.h: centred at the origin, torus around y, plane
 * facing +y.
 */
#include "truth_internal.h"

#define MAX_ROOTS 4

static double poly_eval(const double *p, int deg, double s)
{
    double v = p[deg];
    int k;
    for (k = deg - 1; k >= 0; k--)
        v = v * s + p[k];
    return v;
}

/* A root of p in [a, b] where p(a) and p(b) have opposite signs. */
static double bisect(const double *p, int deg, double a, double b)
{
    double fa = poly_eval(p, deg, a);
    int i;
    for (i = 0; i < 200; i++) {
        double m = 0.5 * (a + b), fm;
        if (!(m > a && m < b))
            break;
        fm = poly_eval(p, deg, m);
        if (fm == 0.0)
            return m;
        if ((fm < 0.0) == (fa < 0.0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

/* Real roots of p (degree deg, p[deg] != 0) in [lo, hi], ascending: between
 * consecutive roots of p' the polynomial is monotonic, so each such piece
 * holds at most one root, found by bisection when its ends differ in sign. */
static int poly_roots(const double *p, int deg, double lo, double hi, double *roots)
{
    double dp[MAX_ROOTS], ends[MAX_ROOTS + 2];
    int k, nends, n = 0;
    if (deg == 1) {
        double s = -p[0] / p[1];
        if (s >= lo && s <= hi)
            roots[n++] = s;
        return n;
    }
    for (k = 1; k <= deg; k++)
        dp[k - 1] = k * p[k];
    ends[0] = lo;
    nends = 1 + poly_roots(dp, deg - 1, lo, hi, ends + 1);
    ends[nends++] = hi;
    for (k = 0; k + 1 < nends; k++) {
        double fa = poly_eval(p, deg, ends[k]), fb = poly_eval(p, deg, ends[k + 1]);
        if (fa == 0.0) {
            if (n == 0 || roots[n - 1] != ends[k])
                roots[n++] = ends[k];
        } else if ((fa < 0.0) != (fb < 0.0) && fb != 0.0) {
            roots[n++] = bisect(p, deg, ends[k], ends[k + 1]);
        }
    }
    if (poly_eval(p, deg, hi) == 0.0 && (n == 0 || roots[n - 1] != hi))
        roots[n++] = hi;
    return n;
}

/* Signed distance to the tube surface and its derivative along u. */
static double torus_distance(const double p[3], const double u[3], double R, double r, double *dg)
{
    double rho = sqrt(p[0] * p[0] + p[2] * p[2]), q = rho - R;
    double len = sqrt(q * q + p[1] * p[1]);
    double drho = rho > 0.0 ? (p[0] * u[0] + p[2] * u[2]) / rho : 0.0;
    *dg = len > 0.0 ? (q * drho + p[1] * u[1]) / len : 0.0;
    return len - r;
}

static void torus_polish(const double o[3], const double u[3], double R, double r, double *s)
{
    int i;
    for (i = 0; i < 4; i++) {
        double p[3], dg, g, step;
        tr_set(p, o[0] + *s * u[0], o[1] + *s * u[1], o[2] + *s * u[2]);
        g = torus_distance(p, u, R, r, &dg);
        if (!(dg != 0.0))
            return;
        step = g / dg;
        if (!(fabs(step) < 1e-6 * (R + r)))
            return; /* far from the root: keep the bisected value */
        *s -= step;
    }
}

/* Roots s along o + s u (o closest to the centre, |u| = 1). */
static int torus_roots(const double o[3], const double u[3], double R, double r, double *roots)
{
    double A = tr_dot(u, u), B = 2.0 * tr_dot(o, u), C = tr_dot(o, o) + R * R - r * r;
    double a = u[0] * u[0] + u[2] * u[2], b = 2.0 * (o[0] * u[0] + o[2] * u[2]);
    double c = o[0] * o[0] + o[2] * o[2], k = 4.0 * R * R, p[5], ext = R + r;
    int i, n;
    /* (A s^2 + B s + C)^2 - 4 R^2 (a s^2 + b s + c) */
    p[4] = A * A;
    p[3] = 2.0 * A * B;
    p[2] = B * B + 2.0 * A * C - k * a;
    p[1] = 2.0 * B * C - k * b;
    p[0] = C * C - k * c;
    n = poly_roots(p, 4, -1.01 * ext, 1.01 * ext, roots);
    for (i = 0; i < n; i++)
        torus_polish(o, u, R, r, &roots[i]);
    return n;
}

static int sphere_roots(const double o[3], double r, double *roots)
{
    double h = r * r - tr_dot(o, o), q;
    if (!(h >= 0.0))
        return 0;
    q = sqrt(h);
    roots[0] = -q;
    roots[1] = q;
    return 2;
}

static int plane_roots(const double o[3], const double u[3], double size, double *roots)
{
    double s, x, z, half = 0.5 * size;
    if (u[1] == 0.0)
        return 0;
    s = -o[1] / u[1];
    x = o[0] + s * u[0];
    z = o[2] + s * u[2];
    if (!(fabs(x) <= half && fabs(z) <= half))
        return 0;
    roots[0] = s;
    return 1;
}

static void shape_normal(const sl_object *o, const double p[3], double n[3])
{
    if (o->kind == SL_OBJ_SPHERE) {
        tr_set(n, p[0], p[1], p[2]);
    } else if (o->kind == SL_OBJ_TORUS) {
        double rho = sqrt(p[0] * p[0] + p[2] * p[2]), R = o->radius;
        if (rho > 0.0)
            tr_set(n, p[0] - R * p[0] / rho, p[1], p[2] - R * p[2] / rho);
        else
            tr_set(n, 0.0, p[1], 0.0);
    } else {
        tr_set(n, 0.0, 1.0, 0.0);
    }
    tr_normalize(n);
}

static int shape_roots(const sl_object *o, const double oc[3], const double u[3], double *roots)
{
    double R = o->radius, r = o->minor_radius;
    switch (o->kind) {
    case SL_OBJ_SPHERE:
        return R > 0.0 ? sphere_roots(oc, R, roots) : 0;
    case SL_OBJ_TORUS:
        if (!(R > 0.0 && r > 0.0) || tr_dot(oc, oc) > (R + r) * (R + r))
            return 0;
        return torus_roots(oc, u, R, r, roots);
    case SL_OBJ_PLANE:
        return o->size > 0.0f ? plane_roots(oc, u, o->size, roots) : 0;
    default:
        return 0;
    }
}

/* The plane's texture coordinates at the hit (u = x/size + 1/2, v = 1/2 -
 * z/size, as the scene gives a textured plane's vertices) and their exact
 * derivatives across the pixel: along the object-space ray E + t D with t
 * = -E.y / D.y, a step dD of the direction (the eye-space ray's one-pixel
 * steps in x and in y) moves the hit by dt D + t dD, dt = -t dD.y / D.y.
 * The other shapes carry no texture coordinates. */
static void plane_uv(const sl_tr_ctx *c, const sl_object *o, const sl_tr_xform *x,
                     const double d[3], sl_tr_hit *hit)
{
    double E[3], D[3], dd[2][3], t;
    int k, j;
    hit->has_uv = 0;
    if (o->kind != SL_OBJ_PLANE)
        return;
    tr_set(E, x->inv[12], x->inv[13], x->inv[14]);
    sl_tr_xform_dir(x->inv, d, D);
    if (D[1] == 0.0)
        return;
    t = -E[1] / D[1];
    hit->has_uv = 1;
    hit->uv[0] = hit->P_object[0] / o->size + 0.5;
    hit->uv[1] = 0.5 - hit->P_object[2] / o->size;
    tr_set(dd[0], 2.0 / c->w * c->aspect * c->tan_half, 0.0, 0.0);
    tr_set(dd[1], 0.0, -2.0 / c->h * c->tan_half, 0.0);
    for (k = 0; k < 2; k++) {
        double dD[3], dP[3], dt;
        sl_tr_xform_dir(x->inv, dd[k], dD);
        dt = -t * dD[1] / D[1];
        for (j = 0; j < 3; j++)
            dP[j] = dt * D[j] + t * dD[j];
        hit->duv[2 * k] = dP[0] / o->size;
        hit->duv[2 * k + 1] = -dP[2] / o->size;
    }
}

/* Fills hit from object-space parameter s (measured from oc along u). */
static void make_hit(const sl_tr_ctx *c, const sl_object *o, const sl_tr_xform *x,
                     const double oc[3], const double u[3], double s, double t, const double d[3],
                     sl_tr_hit *hit)
{
    double n[3];
    hit->triangle = -1;
    hit->t = t;
    tr_set(hit->P, t * d[0], t * d[1], t * d[2]);
    tr_set(hit->P_object, oc[0] + s * u[0], oc[1] + s * u[1], oc[2] + s * u[2]);
    shape_normal(o, hit->P_object, n);
    sl_tr_xform_normal(x->inv, n, hit->N);
    tr_set(hit->bary, 0.0, 0.0, 0.0);
    plane_uv(c, o, x, d, hit);
    hit->back = tr_dot(hit->N, d) > 0.0;
}

int sl_tr_intersect_shape(const sl_tr_ctx *c, const sl_object *o, const sl_tr_xform *x,
                          const double d[3], int cull, sl_tr_hit *hit)
{
    double eo[3], u[3], oc[3], roots[MAX_ROOTS], len, s0;
    int i, n;
    tr_set(eo, x->inv[12], x->inv[13], x->inv[14]); /* the eye in object space */
    sl_tr_xform_dir(x->inv, d, u);
    len = tr_normalize(u);
    if (len == 0.0)
        return 0;
    s0 = -tr_dot(eo, u); /* closest approach to the object's origin */
    tr_set(oc, eo[0] + s0 * u[0], eo[1] + s0 * u[1], eo[2] + s0 * u[2]);
    n = shape_roots(o, oc, u, roots);
    for (i = 0; i < n; i++) {
        double t = (s0 + roots[i]) / len;
        if (t < c->znear)
            continue;
        if (t > c->zfar)
            break;
        make_hit(c, o, x, oc, u, roots[i], t, d, hit);
        if (cull && hit->back)
            continue;
        return 1;
    }
    return 0;
}
