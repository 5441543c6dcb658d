/* test_probe.c — `scanlit probe`: runs the built CLI and checks what it
 * prints.  The 8-bit values it gives for flat, Gouraud and Phong must be
 * the pixels `scanlit render` writes (for several scenes and options, a
 * clipped triangle among them); on the canonical sphere the printed
 * working values are recomputed here independently, in double: the
 * projection of the triangle's vertices, the edge functions and fill rule,
 * the weights, the interpolated and normalized N, L, R, V, every term of
 * the equation, the Gouraud corner colours, the flat face, the truth. */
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

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif
#define CLI SL_BUILD_DIR "/scanlit"

static const char *const methods[3] = {"flat", "gouraud", "phong"};

/* Runs `scanlit ARGS`; returns its stdout (malloc'd), *status the exit status. */
static char *run(const char *args, int *status)
{
    char cmd[2048];
    char *out;
    int st;
    tu_tmp_path("x");
    snprintf(cmd, sizeof cmd, "%s %s >out/test-tmp/probe_stdout.txt 2>out/test-tmp/probe_stderr.txt",
             CLI, args);
    st = system(cmd);
    if (st == -1 || !WIFEXITED(st))
        fail_msg("'%s' did not exit normally", cmd);
    *status = WEXITSTATUS(st);
    out = tu_read_file("out/test-tmp/probe_stdout.txt", NULL);
    assert_non_null(out);
    return out;
}

static char *probe(const char *args)
{
    int st;
    char *out = run(args, &st);
    if (st != 0)
        fail_msg("scanlit %s: exit status %d", args, st);
    return out;
}

/* Text after `key` in `from` (NULL-safe); fails when missing. */
static const char *after(const char *from, const char *key)
{
    const char *p = from ? strstr(from, key) : NULL;
    if (!p)
        fail_msg("'%s' not found in the probe's output", key);
    return p + strlen(key);
}

static void vec_after(const char *from, const char *key, double v[3])
{
    if (sscanf(after(from, key), " (%lf, %lf, %lf)", &v[0], &v[1], &v[2]) != 3)
        fail_msg("no vector after '%s'", key);
}

/* The row of method m in the side-by-side table: probe and render values. */
static void table_row(const char *out, int m, int probe_rgb[3], int render_rgb[3])
{
    char key[32];
    const char *t = after(out, "== the pixel under each method");
    snprintf(key, sizeof key, "\n  %s ", methods[m]);
    if (sscanf(after(t, key), "%d %d %d %d %d %d", &probe_rgb[0], &probe_rgb[1], &probe_rgb[2],
               &render_rgb[0], &render_rgb[1], &render_rgb[2]) != 6)
        fail_msg("no table row for %s", methods[m]);
}

/* Renders with `opts` and the method's --shading; returns pixel (x, y). */
static void rendered_pixel(const char *scene, const char *opts, int m, int x, int y, int rgb[3])
{
    char args[1024];
    uint8_t *img = NULL;
    int w, h, st, k;
    sl_error err;
    snprintf(args, sizeof args, "render %s %s --shading %s -o out/test-tmp/probe_render.ppm", scene,
             opts, methods[m]);
    free(run(args, &st));
    assert_int_equal(st, 0);
    assert_int_equal(sl_image_read_ppm("out/test-tmp/probe_render.ppm", &w, &h, &img, &err), SL_OK);
    assert_true(x < w && y < h);
    for (k = 0; k < 3; k++)
        rgb[k] = img[3 * ((size_t)y * (size_t)w + (size_t)x) + k];
    free(img);
}

/* probe's flat, Gouraud and Phong values equal the rendered pixels. */
static void check_against_render(const char *scene, const char *opts, int x, int y,
                                 const char *must_contain)
{
    char args[1024];
    char *out;
    int m, k;
    snprintf(args, sizeof args, "probe %s %d %d %s", scene, x, y, opts);
    out = probe(args);
    if (must_contain && !strstr(out, must_contain))
        fail_msg("probe %s %d %d %s: no '%s' in the output", scene, x, y, opts, must_contain);
    for (m = 0; m < 3; m++) {
        int p[3], r[3], img[3];
        table_row(out, m, p, r);
        rendered_pixel(scene, opts, m, x, y, img);
        for (k = 0; k < 3; k++) {
            if (p[k] != img[k] || r[k] != img[k])
                fail_msg("%s (%d, %d) %s, %s: probe %d %d %d, its render column %d %d %d, "
                         "scanlit render %d %d %d", scene, x, y, opts, methods[m], p[0], p[1], p[2],
                         r[0], r[1], r[2], img[0], img[1], img[2]);
        }
    }
    free(out);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_matches_render(void **state)
{
    (void)state;
    check_against_render("models/sphere.scene", "", 150, 330, "hit: object 0");
    check_against_render("models/sphere.scene", "", 300, 200, NULL);
    check_against_render("models/sphere.scene", "", 256, 52, NULL); /* near the silhouette */
    check_against_render("models/sphere.scene", "--size 96x64 --tess 6", 40, 30, NULL);
    check_against_render("models/three-lights.scene", "--size 200x200", 80, 100, NULL);
    check_against_render("models/teapot.scene", "--size 160x160", 80, 80, NULL);
    check_against_render("models/cube.scene", "--size 128x128 --lighting gl", 64, 50, NULL);
    check_against_render("models/torus.scene", "--size 128x128 --cull none --two-sided on", 64, 64,
                         NULL);
    check_against_render("models/torus.scene", "--size 128x128 --separate-specular on --interp affine "
                         "--specular halfway --viewer infinite", 40, 70, NULL);
}

/* A ground plane running under the camera: the triangles near the camera
 * cross the near plane and are drawn clipped. */
static void test_clipped_matches_render(void **state)
{
    (void)state;
    write_text("out/test-tmp/probe_ground.scene",
               "size 64 64\ncamera eye 0 0 3 at 0 0 0\nlight point 1 2 4 color 1 1 1\n"
               "material m color 0.8 0.7 0.6 ka 0.2 kd 0.8 ks 0.5 n 20\n"
               "plane size 40 tess 2 material m translate 0 -1 0\nshading phong\n");
    check_against_render("out/test-tmp/probe_ground.scene", "", 32, 62, "clipped: fan piece");
    check_against_render("out/test-tmp/probe_ground.scene", "", 5, 60, "clipped: fan piece");
}

/* A square facing the camera whose shared diagonal runs exactly through
 * pixel centres (image (k, k)): there E = 0 on that edge, and the fill rule
 * gives the pixel to one triangle only. */
static void test_fill_rule_on_shared_edge(void **state)
{
    static const int ks[] = {12, 20, 31};
    size_t i;
    (void)state;
    write_text("out/test-tmp/probe_edge.scene",
               "size 48 48\ncamera eye 0 0 3 at 0 0 0 up 0 1 0 fovy 53.13010235415598 near 1 far 10\n"
               "light point 2 2 5 color 1 1 1\nplane size 2 tess 1 rotate 90 1 0 0\nshading flat\n");
    for (i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        char args[128];
        char *out;
        snprintf(args, sizeof args, "probe out/test-tmp/probe_edge.scene %d %d", ks[i], ks[i]);
        out = probe(args);
        assert_non_null(strstr(out, "fragments at this pixel: 1;"));
        assert_non_null(strstr(out, ") = 0   bias 0")); /* on the owning edge */
        free(out);
        check_against_render("out/test-tmp/probe_edge.scene", "", ks[i], ks[i], NULL);
    }
}

/* A plane seen from below, two-sided: the back side, its material and -N. */
static void test_back_side(void **state)
{
    (void)state;
    write_text("out/test-tmp/probe_under.scene",
               "size 48 48\ncamera eye 0 -3 1 at 0 0 0 up 0 1 0\nlight point 1 -3 2 color 1 1 1\n"
               "material top color 1 0 0\nmaterial under color 0 0.5 1\n"
               "plane size 3 tess 2 material top back under\nshading phong\ncull none\n"
               "two_sided on\n");
    check_against_render("out/test-tmp/probe_under.scene", "", 24, 24, "lit as the back side");
    check_against_render("out/test-tmp/probe_under.scene", "--shading gouraud", 30, 20,
                         "material under");
}

/* Two coincident squares: equal depths, and "less" keeps the first drawn. */
static void test_depth_tie(void **state)
{
    char *out;
    (void)state;
    write_text("out/test-tmp/probe_tie.scene",
               "size 32 32\ncamera eye 0 0 3 at 0 0 0\nlight point 1 1 4 color 1 1 1\n"
               "material red color 1 0 0\nmaterial blue color 0 0 1\n"
               "plane size 2 tess 1 material red rotate 90 1 0 0\n"
               "plane size 2 tess 1 material blue rotate 90 1 0 0\nshading phong\n");
    out = probe("probe out/test-tmp/probe_tie.scene 13 17");
    assert_non_null(strstr(out, "fragments at this pixel: 2; 1 passed"));
    assert_non_null(strstr(out, "hit: object 0 "));
    free(out);
    check_against_render("out/test-tmp/probe_tie.scene", "", 13, 17, "material red");
}

static void test_background(void **state)
{
    char *out;
    int m, p[3], r[3];
    (void)state;
    out = probe("probe models/sphere.scene 3 4");
    assert_non_null(strstr(out, "no triangle covers this pixel"));
    assert_non_null(strstr(out, "truth (analytic): background 0 0 0"));
    for (m = 0; m < 3; m++) {
        table_row(out, m, p, r);
        assert_true(p[0] == 0 && p[1] == 0 && p[2] == 0 && r[0] == 0 && r[1] == 0 && r[2] == 0);
    }
    free(out);
}

static void test_usage(void **state)
{
    int st;
    (void)state;
    free(run("probe models/sphere.scene 1", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene 512 0", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene -1 0", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene x 0", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene 1 1 --shading nosuch", &st));
    assert_int_equal(st, 2);
    free(run("probe out/test-tmp/no-such.scene 1 1", &st));
    assert_int_equal(st, 1);
}

/* ---- the canonical sphere, recomputed in double ---- */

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
    check_lighting(c, fl, cen, N, "flat V");
    textbook(c, cen, N, t);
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
        cmocka_unit_test(test_matches_render),
        cmocka_unit_test(test_clipped_matches_render),
        cmocka_unit_test(test_fill_rule_on_shared_edge),
        cmocka_unit_test(test_back_side),
        cmocka_unit_test(test_depth_tie),
        cmocka_unit_test(test_background),
        cmocka_unit_test(test_usage),
        cmocka_unit_test(test_canonical_recomputed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
