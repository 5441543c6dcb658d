/* test_bench.c — `scanlit bench` end to end: runs the built CLI on a tiny
 * sweep (64x64, one frame, tess 4 and 8, flat and phong) and checks the CSV
 * (header, one row a point, every number parses, the figures agree with
 * each other, Phong's error falls with tessellation) and the SVG chart
 * (well formed enough: one panel a scene, one series a method).  Times are
 * only checked to be positive numbers: speed belongs in `make bench`. */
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
#include "scanlit/render.h"
#include "scanlit/reference.h"

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif
#define CLI SL_BUILD_DIR "/scanlit"
#define SWEEP "bench --size 64x64 --repeat 1 --tess 4,8 --methods flat,phong --cores 2"
#define HEADER "scene,renderer,method,tess,triangles,width,height,ms_median,rmse,max,psnr," \
               "within1,coverage_mismatch,truth"
#define MAX_ROWS 256

typedef struct row {
    char scene[64], renderer[32], method[32], truth[16];
    long tess, triangles, width, height, max, mismatch;
    double ms, rmse, psnr, within1;
} row;

static char *csv_text, *svg_text, *err_text;
static row rows[MAX_ROWS];
static int nrows, nbad;

/* Runs `scanlit ARGS` with stdout and stderr to files; the exit status. */
static int run(const char *args, const char *out_name)
{
    char cmd[2048], out[512];
    int st;
    snprintf(out, sizeof out, "%s", tu_tmp_path(out_name));
    snprintf(cmd, sizeof cmd, "%s %s >%s 2>%s", CLI, args, out, tu_tmp_path("bench_stderr.txt"));
    st = system(cmd);
    if (st == -1 || !WIFEXITED(st))
        fail_msg("'%s' did not exit normally", cmd);
    return WEXITSTATUS(st);
}

static int parse_long(const char *s, long *out)
{
    char *end;
    *out = strtol(s, &end, 10);
    return end != s && *end == 0;
}

static int parse_double(const char *s, double *out)
{
    char *end;
    *out = strtod(s, &end);
    return end != s && *end == 0 && isfinite(*out);
}

/* One data line into r; 0 when a field is missing or does not parse. */
static int parse_row(char *line, row *r)
{
    char *f[14], *p = line;
    int n = 0, ok;
    while (n < 14) {
        f[n++] = p;
        p = strchr(p, ',');
        if (!p)
            break;
        *p++ = 0;
    }
    if (n != 14 || p)
        return 0;
    snprintf(r->truth, sizeof r->truth, "%s", f[13]);
    snprintf(r->scene, sizeof r->scene, "%s", f[0]);
    snprintf(r->renderer, sizeof r->renderer, "%s", f[1]);
    snprintf(r->method, sizeof r->method, "%s", f[2]);
    if (!strcmp(f[3], "-")) /* a mesh truth's row: the scene's own tessellation */
        r->tess = -1;
    else if (!parse_long(f[3], &r->tess))
        return 0;
    ok = parse_long(f[4], &r->triangles) &&
         parse_long(f[5], &r->width) && parse_long(f[6], &r->height) &&
         parse_double(f[7], &r->ms) && parse_double(f[8], &r->rmse) &&
         parse_long(f[9], &r->max) && parse_double(f[10], &r->psnr) &&
         parse_double(f[11], &r->within1) && parse_long(f[12], &r->mismatch);
    return ok;
}

static int setup(void **state)
{
    char *text, *line, *save = NULL;
    (void)state;
    remove("out/test-tmp/bench.csv");
    remove("out/test-tmp/bench.svg");
    if (run(SWEEP " --csv out/test-tmp/bench.csv --svg out/test-tmp/bench.svg", "bench_out.txt"))
        return -1;
    err_text = tu_read_file(tu_tmp_path("bench_stderr.txt"), NULL);
    csv_text = tu_read_file("out/test-tmp/bench.csv", NULL);
    svg_text = tu_read_file("out/test-tmp/bench.svg", NULL);
    text = tu_read_file("out/test-tmp/bench.csv", NULL);
    if (!csv_text || !svg_text || !text || !err_text)
        return -1;
    nrows = nbad = 0;
    line = strtok_r(text, "\n", &save); /* the header, checked by a test */
    while ((line = strtok_r(NULL, "\n", &save)) != NULL && nrows < MAX_ROWS)
        if (!parse_row(line, &rows[nrows++])) {
            print_error("row %d does not parse: %s\n", nrows, line);
            nbad++;
        }
    free(text);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(csv_text);
    free(svg_text);
    free(err_text);
    return 0;
}

static int count(const char *hay, const char *needle)
{
    int n = 0;
    const char *p = hay;
    while ((p = strstr(p, needle)) != NULL) {
        n++;
        p += strlen(needle);
    }
    return n;
}

static int rows_of(const char *renderer)
{
    int i, n = 0;
    for (i = 0; i < nrows; i++)
        n += !strcmp(rows[i].renderer, renderer);
    return n;
}

static void test_header_and_row_count(void **state)
{
    int lines = count(csv_text, "\n"), gl = sl_gl_available();
    (void)state;
    assert_memory_equal(csv_text, HEADER "\n", strlen(HEADER) + 1);
    assert_int_equal(lines - 1, nrows);
    /* 2 scenes x 2 methods x 2 tessellations, on one thread and on two (--cores 2) */
    assert_int_equal(rows_of("scanlit"), 8);
    assert_int_equal(rows_of("scanlit-mt"), 8);
    /* OpenGL: Gouraud and Phong at each tessellation, with LP_NUM_THREADS=1
     * and 0, the faster of the two, and with llvmpipe's default threads;
     * softpipe at 8 only */
    assert_int_equal(rows_of("osmesa-llvmpipe"), gl ? 8 : 0);
    assert_int_equal(rows_of("osmesa-llvmpipe-lp0"), gl ? 8 : 0);
    assert_int_equal(rows_of("osmesa-llvmpipe-faster"), gl ? 8 : 0);
    assert_int_equal(rows_of("osmesa-llvmpipe-mt"), gl ? 8 : 0);
    assert_int_equal(rows_of("osmesa-softpipe"), gl ? 4 : 0);
    assert_int_equal(nrows, 16 + (gl ? 36 : 0));
    assert_false(tu_exists("out/test-tmp/bench.csv.tmp"));
    {
        int i;
        for (i = 0; i < nrows; i++) /* the sphere and the torus have an analytic truth */
            assert_string_equal(rows[i].truth, "analytic");
    }
}

/* Every number parsed (setup), and the numbers agree with each other. */
static void test_numbers_are_consistent(void **state)
{
    int i;
    (void)state;
    assert_int_equal(nbad, 0);
    for (i = 0; i < nrows; i++) {
        const row *r = &rows[i];
        assert_true(!strcmp(r->scene, "sphere") || !strcmp(r->scene, "torus"));
        assert_true(!strcmp(r->method, "flat") || !strcmp(r->method, "phong") ||
                    (strcmp(r->renderer, "scanlit") && !strcmp(r->method, "gouraud")));
        assert_true(r->tess == 4 || r->tess == 8);
        assert_int_equal(r->width, 64);
        assert_int_equal(r->height, 64);
        assert_true(r->ms > 0.0);
        assert_true(r->rmse > 0.0 && r->rmse < 255.0);
        /* psnr = 20 log10(255 / rmse), both as printed */
        assert_true(fabs(r->psnr - 20.0 * log10(255.0 / r->rmse)) < 0.01);
        assert_true(r->max >= (long)floor(r->rmse) && r->max <= 255);
        assert_true(r->within1 >= 0.0 && r->within1 <= 100.0);
        assert_true(r->mismatch >= 0 && r->mismatch <= 64 * 64);
    }
}

static const row *find(const char *scene, const char *renderer, const char *method, long tess)
{
    int i;
    for (i = 0; i < nrows; i++)
        if (!strcmp(rows[i].scene, scene) && !strcmp(rows[i].renderer, renderer) &&
            !strcmp(rows[i].method, method) && rows[i].tess == tess)
            return &rows[i];
    return NULL;
}

/* The front lines on stderr: one per OpenGL point, naming a scanlit point
 * of the CSV at the same or lower RMSE with no faster one at a clearly
 * lower RMSE, the ratio of their times, and per OpenGL renderer the least
 * ratio.  (The CSV holds 4 decimals: ties within that rounding are let
 * through either way.) */
static void test_front_lines(void **state)
{
    static const char *const scenes[] = {"sphere", "torus"};
    double least[2] = {1e30, 1e30};
    int i, k, lines = 0;
    (void)state;
    for (i = 0; i < nrows; i++) {
        const row *g = &rows[i], *m;
        char want[256], method[32], *at;
        long tess;
        double ms, rmse, ratio;
        int j;
        if (!strcmp(g->renderer, "scanlit") || !strcmp(g->renderer, "scanlit-mt") ||
            !strcmp(g->renderer, "osmesa-llvmpipe-mt")) /* the second front: one line */
            continue;
        snprintf(want, sizeof want, "front: %s %s %s tess %ld: ", g->scene, g->renderer, g->method,
                 g->tess);
        at = strstr(err_text, want);
        if (!at)
            fail_msg("no front line for %s", want);
        lines++;
        at += strlen(want);
        if (sscanf(at, "%*f ms, rmse %*f; scanlit %31s tess %ld: %lf ms, rmse %lf; %lfx", method,
                   &tess, &ms, &rmse, &ratio) != 5)
            fail_msg("front line does not parse: %.120s", at);
        m = find(g->scene, "scanlit", method, tess);
        assert_non_null(m);
        assert_true(m->rmse <= g->rmse + 5e-5);
        assert_true(fabs(m->ms - ms) <= 6e-4 && fabs(m->rmse - rmse) <= 6e-5);
        assert_true(fabs(ratio - g->ms / m->ms) <= 0.02 * ratio + 0.01);
        for (k = 0; k < 2; k++)
            if (!strcmp(g->renderer, "osmesa-llvmpipe") && !strcmp(g->scene, scenes[k]) &&
                ratio < least[k])
                least[k] = ratio;
        for (j = 0; j < nrows; j++)
            if (!strcmp(rows[j].renderer, "scanlit") && !strcmp(rows[j].scene, g->scene) &&
                rows[j].rmse < g->rmse - 5e-5 && rows[j].ms < m->ms - 1e-4)
                fail_msg("%s: scanlit %s tess %ld is faster and as accurate", want,
                         rows[j].method, rows[j].tess);
    }
    assert_int_equal(lines, rows_of("osmesa-llvmpipe") + rows_of("osmesa-llvmpipe-lp0") +
                                rows_of("osmesa-llvmpipe-faster") + rows_of("osmesa-softpipe"));
    if (rows_of("osmesa-llvmpipe") == 0)
        return;
    /* the faster llvmpipe point is the faster of the two settings' */
    for (i = 0; i < nrows; i++) {
        const row *g = &rows[i], *a, *b;
        if (strcmp(g->renderer, "osmesa-llvmpipe-faster"))
            continue;
        a = find(g->scene, "osmesa-llvmpipe", g->method, g->tess);
        b = find(g->scene, "osmesa-llvmpipe-lp0", g->method, g->tess);
        assert_non_null(a);
        assert_non_null(b);
        assert_true(fabs(g->ms - (a->ms < b->ms ? a->ms : b->ms)) < 1e-9);
    }
    assert_non_null(strstr(err_text, "front: against osmesa-llvmpipe-faster, the least speed-up"));
    assert_non_null(strstr(err_text, "front (threads): scanlit on every core is at least "));
    assert_non_null(strstr(err_text, "front: against osmesa-llvmpipe, the least speed-up"));
    /* per scene, the least of that scene's ratios */
    for (k = 0; k < 2; k++) {
        char want[128];
        double r;
        const char *at;
        snprintf(want, sizeof want, "front: %s against osmesa-llvmpipe, the least speed-up at the "
                 "same or lower RMSE is ", scenes[k]);
        at = strstr(err_text, want);
        if (!at)
            fail_msg("no line '%s'", want);
        assert_int_equal(sscanf(at + strlen(want), "%lfx", &r), 1);
        assert_true(least[k] < 1e30);
        assert_true(fabs(r - least[k]) <= 0.005);
    }
}

static void test_phong_error_falls_with_tess(void **state)
{
    static const char *const scenes[] = {"sphere", "torus"};
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        const row *a = find(scenes[k], "scanlit", "phong", 4);
        const row *b = find(scenes[k], "scanlit", "phong", 8);
        assert_non_null(a);
        assert_non_null(b);
        assert_true(b->triangles > a->triangles);
        assert_true(b->rmse < a->rmse);
        assert_true(b->mismatch <= a->mismatch);
    }
    /* the same mesh and equation through GLSL per-fragment Phong */
    if (sl_gl_available()) {
        const row *s = find("sphere", "scanlit", "phong", 8);
        const row *g = find("sphere", "osmesa-llvmpipe", "phong", 8);
        assert_non_null(g);
        assert_int_equal(g->triangles, s->triangles);
        assert_true(fabs(g->rmse - s->rmse) < 0.5);
    }
}

static void test_svg_structure(void **state)
{
    size_t n = strlen(svg_text);
    (void)state;
    assert_memory_equal(svg_text, "<svg ", 5);
    assert_true(n > 7 && strcmp(svg_text + n - 7, "</svg>\n") == 0);
    assert_int_equal(count(svg_text, "<svg"), 1);
    assert_int_equal(count(svg_text, "class=\"panel\""), 2);
    assert_int_equal(count(svg_text, "<g"), count(svg_text, "</g>"));
    /* one series a method a panel, nothing else */
    assert_int_equal(count(svg_text, "<polyline class=\"series\""), 4);
    assert_int_equal(count(svg_text, "data-method=\"flat\""), 2);
    assert_int_equal(count(svg_text, "data-method=\"phong\""), 2);
    assert_int_equal(count(svg_text, "class=\"pareto\""), 2);
    assert_int_equal(count(svg_text, "<polyline class=\"reference\""), sl_gl_available() ? 8 : 0);
}

static void test_methods_listed_by_the_library(void **state)
{
    char *out, want[1024] = "";
    int k;
    (void)state;
    for (k = 0; k < sl_shading_count(); k++) {
        strcat(want, sl_shading_name((sl_shading)k));
        strcat(want, "\n");
    }
    assert_int_equal(run("bench --list-methods", "bench_methods.txt"), 0);
    out = tu_read_file("out/test-tmp/bench_methods.txt", NULL);
    assert_non_null(out);
    assert_string_equal(out, want);
    free(out);
}

static void test_probe_counts_fragments(void **state)
{
    char *out, *p;
    long frags;
    (void)state;
    assert_int_equal(run("bench --callgrind-probe phong models/sphere.scene --size 64x64 --tess 8",
                         "bench_probe.txt"), 0);
    out = tu_read_file("out/test-tmp/bench_probe.txt", NULL);
    assert_non_null(out);
    p = strstr(out, "fragments_tested=");
    assert_non_null(p);
    frags = strtol(p + strlen("fragments_tested="), NULL, 10);
    /* a culled convex sphere covers each pixel once: 0 < n <= 64*64 */
    assert_true(frags > 0 && frags <= 64 * 64);
    assert_non_null(strstr(out, "triangles=224\n")); /* 2 * 16 * (8 - 1) */
    free(out);
}

/* The value of `key=` in text, or -1 when missing. */
static double probe_value(const char *text, const char *key)
{
    const char *p = strstr(text, key);
    return p ? strtod(p + strlen(key), NULL) : -1.0;
}

/* The probe behind `make bench-callgrind-front` draws what the sweep draws:
 * its RMSE, scanlit's and both OpenGL methods', is the CSV row's to the
 * printed digit (a probe in the other specular form would miss it). */
static void test_probe_matches_the_sweep(void **state)
{
    static const char *const what[][3] = {
        {"phong", "scanlit", "phong"},
        {"gl-gouraud", "osmesa-llvmpipe", "gouraud"},
        {"gl-phong", "osmesa-llvmpipe", "phong"},
    };
    char args[256], want[32], got[32];
    int k, i, found;
    (void)state;
    for (k = 0; k < 3; k++) {
        char *out;
        if (k > 0 && !sl_gl_available())
            skip();
        snprintf(args, sizeof args, "bench --callgrind-probe %s models/sphere.scene --size 64x64 --tess 8",
                 what[k][0]);
        assert_int_equal(run(args, "bench_probe.txt"), 0);
        out = tu_read_file("out/test-tmp/bench_probe.txt", NULL);
        assert_non_null(out);
        snprintf(want, sizeof want, "renderer=%s\n", what[k][1]);
        assert_non_null(strstr(out, want));
        assert_non_null(strstr(out, "triangles=224\n"));
        assert_true(probe_value(out, "rmse=") > 0.0);
        for (i = found = 0; i < nrows; i++) {
            if (strcmp(rows[i].scene, "sphere") || strcmp(rows[i].renderer, what[k][1]) ||
                strcmp(rows[i].method, what[k][2]) || rows[i].tess != 8)
                continue;
            snprintf(want, sizeof want, "%.4f", rows[i].rmse);
            snprintf(got, sizeof got, "%.4f", probe_value(out, "rmse="));
            assert_string_equal(got, want);
            found = 1;
        }
        assert_true(found);
        free(out);
    }
    assert_int_equal(run("bench --callgrind-probe gl-flat models/sphere.scene", "bench_x.txt"), 2);
}

/* The instruction front of `make bench-callgrind-front` from a points
 * file: per llvmpipe point the cheapest scanlit point as accurate, or none,
 * and the least ratio. */
static void test_callgrind_front(void **state)
{
    char *out;
    (void)state;
    tu_tmp_path("x");
    {
        FILE *f = fopen("out/test-tmp/points.txt", "w");
        assert_non_null(f);
        fputs("8 scanlit flat 1000000 10.0\n8 scanlit gouraud 3000000 5.0\n"
              "16 scanlit gouraud 5000000 2.0\n8 osmesa-llvmpipe gouraud 6000000 6.0\n"
              "16 osmesa-llvmpipe gouraud 4000000 1.0\n8 osmesa-llvmpipe phong 20000000 2.0\n", f);
        fclose(f);
    }
    assert_int_equal(system("sh tools/callgrind-front.sh --front out/test-tmp/points.txt "
                            ">out/test-tmp/front.txt"), 0);
    out = tu_read_file("out/test-tmp/front.txt", NULL);
    assert_non_null(out);
    assert_string_equal(out,
        "front: llvmpipe gouraud tess 8: 6.00 M instructions, rmse 6.0; scanlit gouraud tess 8: "
        "3.00 M, rmse 5.0; 2.00x\n"
        "front: llvmpipe gouraud tess 16: rmse 1.0; no scanlit point is as accurate\n"
        "front: llvmpipe phong tess 8: 20.00 M instructions, rmse 2.0; scanlit gouraud tess 16: "
        "5.00 M, rmse 2.0; 4.00x\n"
        "front: the least instruction ratio at the same or lower RMSE is 2.00x (llvmpipe gouraud "
        "tess 8)\n");
    free(out);
}

static void test_usage_errors(void **state)
{
    char *err;
    (void)state;
    assert_int_equal(run("bench --methods flat,fancy", "bench_x.txt"), 2);
    err = tu_read_file("out/test-tmp/bench_stderr.txt", NULL);
    assert_non_null(err);
    assert_non_null(strstr(err, "fancy"));
    assert_non_null(strstr(err, "phong"));
    free(err);
    assert_int_equal(run("bench --tess 4,1", "bench_x.txt"), 2);
    assert_int_equal(run("bench --tess 4,,8", "bench_x.txt"), 2);
    assert_int_equal(run("bench --tess 4,auto:0", "bench_x.txt"), 2);
    assert_int_equal(run("bench --tess auto:x", "bench_x.txt"), 2);
    assert_int_equal(run("bench --tess auto:", "bench_x.txt"), 2);
    assert_int_equal(run("bench --repeat 0", "bench_x.txt"), 2);
    assert_int_equal(run("bench --rounds 0", "bench_x.txt"), 2);
    assert_int_equal(run("bench --rounds 16", "bench_x.txt"), 2);
    assert_int_equal(run("bench --size 64", "bench_x.txt"), 2);
    assert_int_equal(run("bench --csv", "bench_x.txt"), 2);
    assert_int_equal(run("bench --bogus", "bench_x.txt"), 2);
    assert_int_equal(run("bench out/test-tmp/nosuch.scene --no-gl", "bench_x.txt"), 1);
}

/* Without the OpenGL points only scanlit rows, and the CSV on stdout. */
static void test_no_gl_to_stdout(void **state)
{
    char *out;
    (void)state;
    assert_int_equal(run("bench models/sphere.scene --no-gl --size 32x32 --repeat 1 --tess 4 "
                         "--methods gouraud --cores 1", "bench_stdout.csv"), 0);
    out = tu_read_file("out/test-tmp/bench_stdout.csv", NULL);
    assert_non_null(out);
    assert_int_equal(count(out, "\n"), 2);
    assert_non_null(strstr(out, "\nsphere,scanlit,gouraud,4,48,32,32,"));
    free(out);
}

/* --rounds 3: one row per configuration, as without it, with the same
 * errors (only the times are medians over the rounds). */
static void test_rounds_merge(void **state)
{
    char *text, *line, *save = NULL;
    int n = 0, i, j;
    (void)state;
    assert_int_equal(run(SWEEP " --rounds 3 --csv out/test-tmp/bench_rounds.csv", "bench_r.txt"), 0);
    text = tu_read_file("out/test-tmp/bench_rounds.csv", NULL);
    assert_non_null(text);
    line = strtok_r(text, "\n", &save);
    assert_string_equal(line, HEADER);
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        row r;
        int match = 0;
        assert_true(parse_row(line, &r));
        for (i = 0; i < nrows; i++)
            if (!strcmp(rows[i].scene, r.scene) && !strcmp(rows[i].renderer, r.renderer) &&
                !strcmp(rows[i].method, r.method) && rows[i].tess == r.tess) {
                match++;
                assert_true(rows[i].rmse == r.rmse && rows[i].max == r.max &&
                            rows[i].mismatch == r.mismatch && rows[i].triangles == r.triangles);
            }
        assert_int_equal(match, 1);
        assert_true(r.ms > 0.0);
        n++;
    }
    assert_int_equal(n, nrows);
    for (i = 0; i < nrows; i++) /* and the single sweep's rows are distinct too */
        for (j = i + 1; j < nrows; j++)
            assert_false(!strcmp(rows[i].scene, rows[j].scene) &&
                         !strcmp(rows[i].renderer, rows[j].renderer) &&
                         !strcmp(rows[i].method, rows[j].method) && rows[i].tess == rows[j].tess);
    free(text);
}

/* The note on llvmpipe's threads: LP_NUM_THREADS=0 rasterizes in the
 * drawing thread (one thread, not "not single-threaded"); more than 1 is
 * not single-threaded. */
static void test_llvmpipe_threads_note(void **state)
{
    static const struct { const char *value, *want, *not_want; } cases[] = {
        {"0", "LP_NUM_THREADS=0: llvmpipe rasterizes in the drawing thread", "not single-threaded"},
        {"3", "LP_NUM_THREADS=3: llvmpipe is not single-threaded", "drawing thread"},
        {"1", NULL, "LP_NUM_THREADS="},
    };
    const char *old = getenv("LP_NUM_THREADS");
    char *saved = old ? strdup(old) : NULL;
    size_t i;
    (void)state;
    if (!sl_gl_available())
        skip();
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *err;
        setenv("LP_NUM_THREADS", cases[i].value, 1);
        assert_int_equal(run("bench models/sphere.scene --size 16x16 --repeat 1 --tess 4 "
                             "--methods flat", "bench_lp.csv"), 0);
        err = tu_read_file(tu_tmp_path("bench_stderr.txt"), NULL);
        assert_non_null(err);
        if (cases[i].want && !strstr(err, cases[i].want))
            fail_msg("LP_NUM_THREADS=%s: no '%s' in: %.300s", cases[i].value, cases[i].want, err);
        if (strstr(err, cases[i].not_want))
            fail_msg("LP_NUM_THREADS=%s: '%s' in: %.300s", cases[i].value, cases[i].not_want, err);
        free(err);
    }
    if (saved)
        setenv("LP_NUM_THREADS", saved, 1);
    else
        unsetenv("LP_NUM_THREADS");
    free(saved);
}

/* A small mesh scene (an octahedron from an OBJ file, which has no
 * analytic truth) is measured against its mesh truth: one row a method and
 * renderer at the scene's own tessellation (tess -), whatever --tess says,
 * OpenGL on the same triangles; and an .obj argument is framed and
 * measured the same way. */
static void test_mesh_scene(void **state)
{
    static const char *const obj =
        "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
        "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
    char *text, *line, *save = NULL, *err;
    int n = 0, scanlit = 0, llvm = 0, soft = 0, gl = sl_gl_available();
    double flat = -1.0, phong = -1.0;
    FILE *f;
    (void)state;
    f = fopen(tu_tmp_path("oct.obj"), "wb");
    assert_non_null(f);
    fputs(obj, f);
    fclose(f);
    f = fopen(tu_tmp_path("oct.scene"), "wb");
    assert_non_null(f);
    fputs("camera eye 0.5 0.8 3 at 0 0 0\nlight point 2 3 4\nmesh oct.obj crease 90\n", f);
    fclose(f);
    assert_int_equal(run("bench out/test-tmp/oct.scene --size 48x48 --repeat 1 --tess 4,8 "
                         "--methods flat,phong --cores 1 --csv out/test-tmp/bench_mesh.csv",
                         "bench_m.txt"), 0);
    err = tu_read_file(tu_tmp_path("bench_stderr.txt"), NULL);
    assert_non_null(err);
    assert_null(strstr(err, "no analytic truth"));
    assert_null(strstr(err, "softpipe process"));
    free(err);
    text = tu_read_file("out/test-tmp/bench_mesh.csv", NULL);
    assert_non_null(text);
    line = strtok_r(text, "\n", &save);
    assert_string_equal(line, HEADER);
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        row r;
        assert_true(parse_row(line, &r));
        assert_string_equal(r.scene, "oct");
        assert_string_equal(r.truth, "mesh");
        assert_int_equal(r.tess, -1);
        assert_int_equal(r.triangles, 8);
        assert_true(r.rmse >= 0.0 && r.ms > 0.0);
        scanlit += !strcmp(r.renderer, "scanlit");
        llvm += !strcmp(r.renderer, "osmesa-llvmpipe");
        soft += !strcmp(r.renderer, "osmesa-softpipe");
        if (!strcmp(r.renderer, "scanlit"))
            *(!strcmp(r.method, "flat") ? &flat : &phong) = r.rmse;
        n++;
    }
    free(text);
    assert_int_equal(scanlit, 2);
    assert_int_equal(llvm, gl ? 2 : 0);
    assert_int_equal(soft, gl ? 2 : 0);
    /* (llvmpipe also with LP_NUM_THREADS=0, and the faster of the two) */
    assert_int_equal(n, 2 + (gl ? 8 : 0));
    /* Phong is the mesh truth's own method, flat is not */
    assert_true(phong >= 0.0 && flat > phong);
    assert_true(phong < 1.0);
    /* an .obj argument: the scene `scanlit render` makes around it */
    assert_int_equal(run("bench out/test-tmp/oct.obj --no-gl --size 32x32 --repeat 1 "
                         "--methods phong", "bench_obj.csv"), 0);
    text = tu_read_file("out/test-tmp/bench_obj.csv", NULL);
    assert_non_null(text);
    assert_non_null(strstr(text, "\noct,scanlit,phong,-,8,32,32,"));
    assert_non_null(strstr(text, ",mesh\n"));
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_header_and_row_count),
        cmocka_unit_test(test_numbers_are_consistent),
        cmocka_unit_test(test_phong_error_falls_with_tess),
        cmocka_unit_test(test_front_lines),
        cmocka_unit_test(test_svg_structure),
        cmocka_unit_test(test_methods_listed_by_the_library),
        cmocka_unit_test(test_probe_counts_fragments),
        cmocka_unit_test(test_probe_matches_the_sweep),
        cmocka_unit_test(test_callgrind_front),
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_no_gl_to_stdout),
        cmocka_unit_test(test_rounds_merge),
        cmocka_unit_test(test_mesh_scene),
        cmocka_unit_test(test_llvmpipe_threads_note),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
