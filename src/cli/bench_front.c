/* bench_front.c — how far ahead of OpenGL scanlit's front is.
 *
 * For every OpenGL point of a run (a renderer other than scanlit, one
 * method at one tessellation), the fastest scanlit point of the same scene
 * whose RMSE is the same or lower, and the ratio of the two times: how
 * many times faster scanlit reaches that error level.  The smallest ratio
 * against each OpenGL renderer is the figure a speed target is read from:
 * per scene (a target names its scene) when the run has several, then
 * over the whole run.
 * OpenGL's points on scanlit's own `auto` meshes are not on the front (an
 * error level llvmpipe reaches is one it reaches on its uniform meshes);
 * the "lead:" lines read them.
 * Printed on stderr after the sweep, so that the CSV on stdout stays
 * clean.
 *
 * Where the lead comes from ("lead: ..." lines): llvmpipe's `auto` or
 * `auto:E` point draws the very triangles of scanlit's point of the same
 * method and target,
 * so their ratio is the renderers' alone; llvmpipe's fastest uniform mesh
 * as accurate as its own drawing of the auto mesh, against that drawing,
 * is the model's share; the product is the lead at that error.
 */
#include <stdio.h>
#include <string.h>
#include "bench.h"

int bench_front_match(const bench_point *v, int n, int gl)
{
    int i, best = -1;
    for (i = 0; i < n; i++) {
        if (strcmp(v[i].renderer, "scanlit") != 0 || v[i].scene != v[gl].scene)
            continue;
        if (!(v[i].rmse <= v[gl].rmse))
            continue;
        if (best < 0 || v[i].ms < v[best].ms)
            best = i;
    }
    return best;
}

/* The least ratio against renderer `name` over the OpenGL points of scene
 * `scene` (-1: every scene); -1 when none has a match.  *none counts the
 * points no scanlit point reaches. */
static int least_ratio(const bench_point *v, int n, const char *name, int scene, double *ratio,
                       int *none)
{
    int i, at = -1;
    *none = 0;
    for (i = 0; i < n; i++) {
        int m;
        if (strcmp(v[i].renderer, name) != 0 || (scene >= 0 && v[i].scene != scene) ||
            bench_tess_auto(v[i].tess))
            continue;
        m = bench_front_match(v, n, i);
        if (m < 0) {
            (*none)++;
            continue;
        }
        if (at < 0 || v[i].ms / v[m].ms < *ratio) {
            *ratio = v[i].ms / v[m].ms;
            at = i;
        }
    }
    return at;
}

static void print_least(FILE *f, const bench_point *v, const char *name, const char *scope,
                        int at, double ratio, int none)
{
    char t[24];
    fprintf(f, "front: %sagainst %s, the least speed-up at the same or lower RMSE is %.2fx (%s %s "
               "tess %s)%s\n", scope, name, ratio, v[at].scene_name, v[at].method,
            bench_tess_name(v[at].tess, t, sizeof t),
            none ? "; some of its points no scanlit point reaches" : "");
}

/* The point of renderer/method at tessellation `tess` of scene sc, or -1. */
static int same_mesh_point(const bench_point *v, int n, int sc, const char *renderer,
                           const char *method, bench_tess tess)
{
    int i;
    for (i = 0; i < n; i++)
        if (v[i].scene == sc && bench_tess_same(v[i].tess, tess) && !strcmp(v[i].renderer, renderer) &&
            !strcmp(v[i].method, method))
            return i;
    return -1;
}

/* The fastest uniform point of renderer/method in scene sc with RMSE at
 * most rmse, or -1. */
static int uniform_match(const bench_point *v, int n, int sc, const char *renderer,
                         const char *method, double rmse)
{
    int i, best = -1;
    for (i = 0; i < n; i++)
        if (v[i].scene == sc && !bench_tess_auto(v[i].tess) && !strcmp(v[i].renderer, renderer) &&
            !strcmp(v[i].method, method) && v[i].rmse <= rmse && (best < 0 || v[i].ms < v[best].ms))
            best = i;
    return best;
}

void bench_lead_print(FILE *f, const bench_point *v, int n)
{
    static const char gl[] = "osmesa-llvmpipe";
    int i;
    for (i = 0; i < n; i++) {
        int s, u;
        char t[24], a[24];
        if (strcmp(v[i].renderer, gl) || !bench_tess_auto(v[i].tess))
            continue;
        if ((s = same_mesh_point(v, n, v[i].scene, "scanlit", v[i].method, v[i].tess)) < 0)
            continue;
        fprintf(f, "lead: %s %s: %s mesh, %ld triangles: llvmpipe %.3f ms (rmse %.4f), scanlit "
                   "%.3f ms (rmse %.4f): renderer %.2fx", v[i].scene_name, v[i].method,
                bench_tess_name(v[i].tess, a, sizeof a), v[i].triangles, v[i].ms, v[i].rmse, v[s].ms, v[s].rmse, v[i].ms / v[s].ms);
        u = uniform_match(v, n, v[i].scene, gl, v[i].method, v[i].rmse);
        if (u < 0)
            fprintf(f, "; no uniform llvmpipe mesh is as accurate\n");
        else
            fprintf(f, "; llvmpipe's fastest uniform mesh as accurate: tess %s, %ld triangles, "
                       "%.3f ms (rmse %.4f): model %.2fx; together %.2fx\n",
                    bench_tess_name(v[u].tess, t, sizeof t), v[u].triangles, v[u].ms, v[u].rmse,
                    v[u].ms / v[i].ms, v[u].ms / v[s].ms);
    }
}

void bench_front_print(FILE *f, const bench_point *v, int n)
{
    static const char *const gl_renderers[] = {"osmesa-llvmpipe", "osmesa-llvmpipe-lp0",
                                               "osmesa-llvmpipe-lp1", "osmesa-llvmpipe-faster",
                                               "osmesa-softpipe"};
    int r, i, nscenes = 0;
    for (i = 0; i < n; i++)
        if (v[i].scene + 1 > nscenes)
            nscenes = v[i].scene + 1;
    for (r = 0; r < (int)(sizeof gl_renderers / sizeof gl_renderers[0]); r++) {
        const char *name = gl_renderers[r];
        double worst = 0.0;
        int worst_at, none = 0, points = 0, sc;
        for (i = 0; i < n; i++) {
            char t1[24], t2[24];
            int m;
            if (strcmp(v[i].renderer, name) != 0 || bench_tess_auto(v[i].tess))
                continue;
            points++;
            m = bench_front_match(v, n, i);
            bench_tess_name(v[i].tess, t1, sizeof t1);
            if (m < 0) {
                fprintf(f, "front: %s %s %s tess %s: %.3f ms, rmse %.4f; no scanlit point is as "
                           "accurate\n", v[i].scene_name, name, v[i].method, t1, v[i].ms, v[i].rmse);
                continue;
            }
            bench_tess_name(v[m].tess, t2, sizeof t2);
            fprintf(f, "front: %s %s %s tess %s: %.3f ms, rmse %.4f; scanlit %s tess %s: %.3f ms, "
                       "rmse %.4f; %.2fx\n", v[i].scene_name, name, v[i].method, t1, v[i].ms,
                    v[i].rmse, v[m].method, t2, v[m].ms, v[m].rmse, v[i].ms / v[m].ms);
        }
        for (sc = 0; nscenes > 1 && sc < nscenes; sc++) {
            char scope[80];
            int at = least_ratio(v, n, name, sc, &worst, &none);
            if (at < 0)
                continue;
            snprintf(scope, sizeof scope, "%s ", v[at].scene_name);
            print_least(f, v, name, scope, at, worst, none);
        }
        worst_at = least_ratio(v, n, name, -1, &worst, &none);
        if (worst_at >= 0)
            print_least(f, v, name, "", worst_at, worst, none);
        else if (points > 0)
            fprintf(f, "front: no scanlit point is as accurate as any %s point\n", name);
    }
    bench_lead_print(f, v, n);
}
