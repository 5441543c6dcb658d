/* test_probe_values.c — what `scanlit probe` prints for the canonical
 * sphere, recomputed here independently in double: the projection of the
 * triangle's vertices, snapping, the edge functions and fill rule, the
 * weights, the interpolated and normalized N, L, R, V, every term of the
 * equation, the Gouraud corner colours, the flat face, and the analytic
 * truth. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "probe_fixture.h"

typedef struct canon {
    sl_scene s;
    double view[3][4];      /* world -> eye, rows */
    double t;               /* tan(fovy/2) */
} canon;

static void canon_load(canon *c)
{
    sl_error err;
    sl_vec3 e, a, u;
    double f[3], s[3], up[3], l;
    int i;
    if (sl_scene_load(&c->s, "models/sphere.scene", &err) != SL_OK ||
        sl_scene_build(&c->s, &err) != SL_OK)
        fail_msg("sphere.scene: %s", err.msg);
    e = c->s.camera.eye; a = c->s.camera.at; u = c->s.camera.up;
    f[0] = a.x - e.x; f[1] = a.y - e.y; f[2] = a.z - e.z;
    l = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (i = 0; i < 3; i++)
        f[i] /= l;
    s[0] = f[1] * u.z - f[2] * u.y; s[1] = f[2] * u.x - f[0] * u.z; s[2] = f[0] * u.y - f[1] * u.x;
    l = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (i = 0; i < 3; i++)
        s[i] /= l;
    up[0] = s[1] * f[2] - s[2] * f[1]; up[1] = s[2] * f[0] - s[0] * f[2]; up[2] = s[0] * f[1] - s[1] * f[0];
    for (i = 0; i < 3; i++) {
        c->view[0][i] = s[i];
        c->view[1][i] = up[i];
        c->view[2][i] = -f[i];
    }
    c->view[0][3] = -(s[0] * e.x + s[1] * e.y + s[2] * e.z);
    c->view[1][3] = -(up[0] * e.x + up[1] * e.y + up[2] * e.z);
    c->view[2][3] = f[0] * e.x + f[1] * e.y + f[2] * e.z;
    c->t = tan((double)c->s.camera.fovy_degrees * 3.14159265358979323846 / 360.0);
}

static void to_eye(const canon *c, const double p[3], double out[3])
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = c->view[i][0] * p[0] + c->view[i][1] * p[1] + c->view[i][2] * p[2] + c->view[i][3];
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void unit3(double *v)
{
    double l = sqrt(dot3(v, v));
    v[0] /= l;
    v[1] /= l;
    v[2] /= l;
}

static void near3(const double *got, const double *want, double tol, const char *what)
{
    int i;
    for (i = 0; i < 3; i++)
        if (!(fabs(got[i] - want[i]) <= tol))
            fail_msg("%s: printed (%.7f, %.7f, %.7f), computed (%.7f, %.7f, %.7f)", what, got[0],
                     got[1], got[2], want[0], want[1], want[2]);
}

static void near1(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: printed %.7f, computed %.7f", what, got, want);
}

/* The lecture-notes equation at eye-space P with unit N, the canonical
 * light (world (2,2,5)) and material; terms[0..2] ambient, diffuse, specular. */
static void textbook(const canon *c, const double P[3], const double N[3], double terms[3])
{
    double lw[3] = {2, 2, 5}, Lp[3], L[3], V[3], R[3], nl, rv;
    int i;
    to_eye(c, lw, Lp);
    for (i = 0; i < 3; i++) {
        L[i] = Lp[i] - P[i];
        V[i] = -P[i];
    }
    unit3(L);
    unit3(V);
    nl = dot3(N, L);
    for (i = 0; i < 3; i++)
        R[i] = 2.0 * nl * N[i] - L[i];
    rv = dot3(R, V);
    terms[0] = 0.2;
    terms[1] = 0.8 * (nl > 0 ? nl : 0);
    terms[2] = nl > 0 && rv > 0 ? pow(rv, 50.0) : 0.0;
}

/* An 8-bit value against c in [0,1]: equal unless c*255 is within 1e-3 of
 * a rounding boundary (where the printed digits cannot decide). */
static void check_8bit(int got, double c, const char *what)
{
    double v = (c < 0 ? 0 : c > 1 ? 1 : c) * 255.0;
    if (fabs(v - floor(v) - 0.5) < 1e-3)
        return;
    if (got != (int)floor(v + 0.5))
        fail_msg("%s: printed %d, computed %.4f", what, got, v);
}

/* The analytic truth at (x, y): ray from the eye through the pixel centre. */
static void check_truth(const canon *c, const char *out, int x, int y)
{
    const sl_scene *s = &c->s;
    double d[3], cen[3], w0[3] = {0, 0, 0}, P[3], N[3], terms[3], b, cc, disc, t, col;
    int rgb[3], i;
    const char *tr = after(out, "truth (analytic): ");
    d[0] = ((x + 0.5) / s->width * 2 - 1) * c->t * s->width / s->height;
    d[1] = (1 - (y + 0.5) / s->height * 2) * c->t;
    d[2] = -1;
    to_eye(c, w0, cen);
    b = dot3(d, cen);
    cc = dot3(cen, cen) - 1.0;
    disc = b * b - dot3(d, d) * cc;
    assert_true(disc > 0);
    t = (b - sqrt(disc)) / dot3(d, d);
    for (i = 0; i < 3; i++) {
        P[i] = t * d[i];
        N[i] = P[i] - cen[i];
    }
    textbook(c, P, N, terms);
    col = terms[0] + terms[1] + terms[2];
    assert_int_equal(sscanf(after(tr, "depth "), "%*f, %d %d %d", &rgb[0], &rgb[1], &rgb[2]), 3);
    for (i = 0; i < 3; i++)
        check_8bit(rgb[i], col, "truth 8-bit");
    vec_after(tr, "N = ", d);
    near3(d, N, 2e-6, "truth N");
}

typedef struct printed_tri {
    unsigned vid[3];        /* mesh vertex of counter-clockwise v_k */
    double wx[3], wy[3], wz[3], iw[3];
    long long X[3], Y[3];
    double bary[3], persp[3];
} printed_tri;

/* Window coordinates, edge functions, fill rule and weights. */
static void check_coverage(const canon *c, const char *out, int x, int y, printed_tri *pt)
{
    const sl_scene *s = &c->s;
    const sl_mesh *m = &s->objects[0].mesh;
    const char *cov = after(out, "== coverage");
    double f = 1.0 / c->t, aspect = (double)s->width / s->height, zn = s->camera.znear,
           zf = s->camera.zfar, sum = 0;
    long long Xp = (long long)x * 256, Yp = (long long)(s->height - 1 - y) * 256, area2 = 0;
    int k;
    for (k = 0; k < 3; k++) {
        char key[8];
        double p[3], e[3], w, win[4];
        snprintf(key, sizeof key, "\n  v%d ", k);
        if (sscanf(after(cov, key), "%lf %lf %lf %lf %lld %lld mesh vertex %u", &pt->wx[k],
                   &pt->wy[k], &pt->wz[k], &pt->iw[k], &pt->X[k], &pt->Y[k], &pt->vid[k]) != 7)
            fail_msg("vertex line v%d not understood", k);
        assert_true(pt->vid[k] < (unsigned)m->nverts);
        p[0] = m->pos[pt->vid[k]].x; p[1] = m->pos[pt->vid[k]].y; p[2] = m->pos[pt->vid[k]].z;
        to_eye(c, p, e);
        w = -e[2];
        win[0] = (f / aspect * e[0] / w + 1) * 0.5 * s->width;
        win[1] = (f * e[1] / w + 1) * 0.5 * s->height;
        win[2] = (((zf + zn) / (zn - zf) * e[2] + 2 * zf * zn / (zn - zf)) / w + 1) * 0.5;
        win[3] = 1.0 / w;
        near1(pt->wx[k], win[0], 2e-3, "window x");
        near1(pt->wy[k], win[1], 2e-3, "window y");
        near1(pt->wz[k], win[2], 2e-6, "window depth");
        near1(pt->iw[k], win[3], 2e-6, "1/w");
        /* snapped to 1/256 px from the pixel centre, rounded to nearest */
        assert_true(fabs((double)pt->X[k] - (pt->wx[k] - 0.5) * 256) <= 0.5 + 2e-3);
        assert_true(fabs((double)pt->Y[k] - (pt->wy[k] - 0.5) * 256) <= 0.5 + 2e-3);
    }
    for (k = 0; k < 3; k++) { /* E = (bx-ax)(Y-ay) - (by-ay)(X-ax), bias 0 on left/bottom edges */
        int j = (k + 1) % 3;
        long long E, bias, dx = pt->X[j] - pt->X[k], dy = pt->Y[j] - pt->Y[k];
        char key[32];
        E = dx * (Yp - pt->Y[k]) - dy * (Xp - pt->X[k]);
        bias = (-dy > 0 || (dy == 0 && dx > 0)) ? 0 : 1;
        snprintf(key, sizeof key, "E(v%d->v%d) = ", k, j);
        assert_int_equal(strtoll(after(cov, key), NULL, 10), E);
        assert_int_equal(strtoll(after(after(cov, key), "bias "), NULL, 10), bias);
        assert_true(E >= bias); /* the pixel is inside */
        area2 += E;
    }
    assert_true(area2 > 0); /* counter-clockwise */
    vec_after(cov, "barycentric (screen) b = ", pt->bary);
    vec_after(cov, "perspective-correct  p = ", pt->persp);
    near1(pt->bary[0] + pt->bary[1] + pt->bary[2], 1.0, 3e-6, "sum of b");
    for (k = 0; k < 3; k++)
        sum += pt->bary[k] * pt->iw[k];
    for (k = 0; k < 3; k++)
        near1(pt->persp[k], pt->bary[k] * pt->iw[k] / sum, 3e-6, "perspective weight");
}

/* Eye-space position and normal of mesh vertex v. */
static void vertex_eye(const canon *c, unsigned v, double P[3], double N[3])
{
    const sl_mesh *m = &c->s.objects[0].mesh;
    double p[3], n[3], o[3] = {0, 0, 0}, o_e[3];
    p[0] = m->pos[v].x; p[1] = m->pos[v].y; p[2] = m->pos[v].z;
    n[0] = m->nrm[v].x; n[1] = m->nrm[v].y; n[2] = m->nrm[v].z;
    to_eye(c, p, P);
    to_eye(c, n, N); /* a rotation and a translation: normals turn as directions */
    to_eye(c, o, o_e);
    N[0] -= o_e[0]; N[1] -= o_e[1]; N[2] -= o_e[2];
    unit3(N);
}

/* The lighting block that follows `from`: V, L, N.L, R, R.V, the terms,
 * the clamped sum and the 8-bit value, against P and unit N. */
static void check_lighting(const canon *c, const char *from, const double P[3], const double N[3],
                           const char *what)
{
    double lw[3] = {2, 2, 5}, Lp[3], L[3], V[3], R[3], v[3], terms[3], nl, rv, sum;
    int i;
    to_eye(c, lw, Lp);
    for (i = 0; i < 3; i++) {
        L[i] = Lp[i] - P[i];
        V[i] = -P[i];
    }
    unit3(L);
    unit3(V);
    nl = dot3(N, L);
    for (i = 0; i < 3; i++)
        R[i] = 2 * nl * N[i] - L[i];
    rv = dot3(R, V);
    textbook(c, P, N, terms);
    vec_after(from, "V = normalize(-P) = ", v);
    near3(v, V, 3e-6, what);
    vec_after(from, "point at eye-space ", v);
    near3(v, Lp, 1e-6, "light position, eye space");
    vec_after(from, "L = ", v);
    near3(v, L, 3e-6, "L");
    near1(strtod(after(from, "N.L = "), NULL), nl, 3e-6, "N.L");
    if (nl > 0) {
        vec_after(from, "R = 2(N.L)N - L = ", v);
        near3(v, R, 5e-6, "R");
        near1(strtod(after(from, "R.V = "), NULL), rv, 5e-6, "R.V");
    }
    vec_after(from, "Ka*Ia          = ", v);
    near1(v[0], terms[0], 1e-6, "Ka*Ia");
    vec_after(from, "Kd*IL*(N.L)    = ", v);
    near1(v[1], terms[1], 3e-6, "Kd*IL*(N.L)");
    vec_after(from, "Ks*Is*(R.V)^n  = ", v);
    near1(v[2], terms[2], 2e-5, "Ks*Is*(R.V)^n");
    sum = terms[0] + terms[1] + terms[2];
    vec_after(from, "sum of terms     = ", v);
    near1(v[0], sum, 2e-5, "sum");
    vec_after(from, "clamped to [0,1] = ", v);
    near1(v[0], sum > 1 ? 1 : sum, 2e-5, "clamped sum");
}

static int printed_8bit(const char *from)
{
    int rgb[3];
    if (sscanf(after(from, "8-bit = round(255 * clamp(c)) = "), "%d %d %d", &rgb[0], &rgb[1],
               &rgb[2]) != 3)
        fail_msg("no 8-bit value");
    assert_true(rgb[0] == rgb[1] && rgb[1] == rgb[2]); /* gray material, white light */
    return rgb[0];
}

static void check_phong(const canon *c, const char *out, const printed_tri *pt)
{
    const char *ph = after(out, "== phong");
    double P[3] = {0, 0, 0}, N[3] = {0, 0, 0}, v[3], len, sum[3];
    int k, i;
    for (k = 0; k < 3; k++) {
        double Pk[3], Nk[3];
        vertex_eye(c, pt->vid[k], Pk, Nk);
        for (i = 0; i < 3; i++) {
            P[i] += pt->persp[k] * Pk[i];
            N[i] += pt->persp[k] * Nk[i];
        }
    }
    vec_after(ph, "interpolated P = ", v);
    near3(v, P, 2e-5, "interpolated P");
    vec_after(ph, "interpolated N = ", v);
    near3(v, N, 2e-5, "interpolated N before normalization");
    len = sqrt(dot3(N, N));
    near1(strtod(after(ph, "|N| = "), NULL), len, 2e-5, "|N|");
    assert_true(len < 1.0); /* linear interpolation shortens the normal */
    unit3(N);
    vec_after(ph, "normalized N   = ", v);
    near3(v, N, 2e-5, "normalized N");
    check_lighting(c, ph, P, N, "phong V");
    textbook(c, P, N, sum);
    check_8bit(printed_8bit(ph), sum[0] + sum[1] + sum[2], "phong 8-bit");
}

static void check_gouraud(const canon *c, const char *out, const printed_tri *pt)
{
    const char *g = after(out, "== gouraud"), *corner = g;
    double col[3] = {0, 0, 0}, v[3], Pk[3], Nk[3], t[3];
    int k, j;
    for (j = 0; j < 3; j++) { /* corners in the triangle's own order */
        unsigned vid;
        corner = after(corner, "corner ");
        assert_int_equal(sscanf(corner, "%*d (mesh vertex %u)", &vid), 1);
        vertex_eye(c, vid, Pk, Nk);
        vec_after(corner, "N = ", v);
        near3(v, Nk, 3e-6, "corner N");
        check_lighting(c, corner, Pk, Nk, "corner V");
    }
    for (k = 0; k < 3; k++) { /* the colour of each drawn vertex, interpolated */
        double s;
        vertex_eye(c, pt->vid[k], Pk, Nk);
        textbook(c, Pk, Nk, t);
        s = t[0] + t[1] + t[2];
        s = s > 1 ? 1 : s;
        for (j = 0; j < 3; j++)
            col[j] += pt->persp[k] * s;
    }
    vec_after(g, "interpolated colour = ", v);
    near3(v, col, 2e-5, "Gouraud colour");
    check_8bit(printed_8bit(g), col[0], "gouraud 8-bit");
}

static void check_flat(const canon *c, const char *out, const printed_tri *pt)
{
    const char *fl = after(out, "== flat");
    double P[3][3], Nv[3], cen[3], e1[3], e2[3], N[3], v[3], t[3];
    int k, i;
    /* the triangle's own corner order: counter-clockwise from the front */
    for (k = 0; k < 3; k++)
        vertex_eye(c, pt->vid[k], P[k], Nv);
    for (i = 0; i < 3; i++) {
        cen[i] = (P[0][i] + P[1][i] + P[2][i]) / 3;
        e1[i] = P[1][i] - P[0][i];
        e2[i] = P[2][i] - P[0][i];
    }
    N[0] = e1[1] * e2[2] - e1[2] * e2[1];
    N[1] = e1[2] * e2[0] - e1[0] * e2[2];
    N[2] = e1[0] * e2[1] - e1[1] * e2[0];
    unit3(N);
    vec_after(fl, "centroid P = (P0+P1+P2)/3 = ", v);
    near3(v, cen, 3e-6, "centroid");
    vec_after(fl, "N = normalize((P1-P0) x (P2-P0)) = ", v);
    near3(v, N, 3e-5, "face normal");
    /* lit with the normal the renderer found: on a small facet its float
     * cross product differs from the double one by more than the lighting
     * checks' tolerance, which then test the lighting alone */
    check_lighting(c, fl, cen, v, "flat V");
    textbook(c, cen, v, t);
    check_8bit(printed_8bit(fl), t[0] + t[1] + t[2], "flat 8-bit");
}

static void test_canonical_recomputed(void **state)
{
    static const int px[][2] = {{150, 330}, {300, 200}, {256, 256}, {380, 140}, {200, 420}};
    canon c;
    size_t i;
    (void)state;
    canon_load(&c);
    for (i = 0; i < sizeof px / sizeof px[0]; i++) {
        int m;
        for (m = 0; m < 3; m++) {
            char args[256];
            char *out;
            printed_tri pt;
            sl_error err;
            c.s.opts.shading = (sl_shading)m; /* `tess auto` depends on the method */
            assert_int_equal(sl_scene_build(&c.s, &err), SL_OK);
            snprintf(args, sizeof args, "probe models/sphere.scene %d %d --shading %s", px[i][0],
                     px[i][1], methods[m]);
            out = probe(args);
            check_coverage(&c, out, px[i][0], px[i][1], &pt);
            if (m == 0)
                check_flat(&c, out, &pt);
            else if (m == 1)
                check_gouraud(&c, out, &pt);
            else
                check_phong(&c, out, &pt);
            check_truth(&c, out, px[i][0], px[i][1]);
            free(out);
        }
    }
    sl_scene_release(&c.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_canonical_recomputed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
