/* bench_cmd.c — `scanlit bench [SCENE...] [--csv OUT.csv] [--svg OUT.svg]
 * [--size WxH] [--repeat N] [--methods a,b,c] [--tess 4,8,...,auto:E,auto]
 * [--no-gl]`: speed against accuracy.
 *
 * Sweeps every shading method (as sl_shading_count / sl_shading_name list
 * them, or those --methods names) times every tessellation over each scene
 * (default: models/sphere.scene and models/torus.scene), measures time per
 * frame and error against the analytic truth (bench_run.c), adds the OSMesa
 * points (llvmpipe fixed-function Gouraud and GLSL Phong at every
 * tessellation; softpipe at 8, 32 and 128 stacks, one frame), writes one
 * CSV row a point (stdout without --csv) and the chart (bench_svg.c).
 * Hidden modes for `make bench-callgrind`: --list-methods prints the method
 * names, --callgrind-probe METHOD [SCENE] [--size WxH] [--tess N] renders
 * once and prints the render statistics and the RMSE; METHOD gl-gouraud
 * or gl-phong draws the OpenGL point instead.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "bench.h"
#include "cli.h"
#include "scanlit/reference.h"

static const char *const default_scenes[] = {"models/sphere.scene", "models/torus.scene"};
/* Steps of about 1.5x, so that between two meshes of one method the
 * front has a point near any error level; and the error-driven meshes
 * for a ladder of target errors in steps of about the square root of 2,
 * from 16 8-bit steps to 0.05 with the default target (the 8-bit floor,
 * 0.28) among them, so that the model's share of the lead is there at
 * every error level, not only at the default one. */
#define AUTO_AT(e) {BENCH_TESS_AUTO, e}
static const bench_tess default_tess[] = {
    {4, 0}, {6, 0}, {8, 0}, {12, 0}, {16, 0}, {24, 0}, {32, 0}, {48, 0}, {64, 0}, {96, 0},
    {128, 0}, {192, 0}, {256, 0},
    AUTO_AT(16.0f), AUTO_AT(11.0f), AUTO_AT(8.0f), AUTO_AT(5.6f), AUTO_AT(4.0f), AUTO_AT(2.8f),
    AUTO_AT(2.0f), AUTO_AT(1.4f), AUTO_AT(1.0f), AUTO_AT(0.7f), AUTO_AT(0.5f), AUTO_AT(0.35f),
    AUTO_AT(0.0f), AUTO_AT(0.2f), AUTO_AT(0.14f), AUTO_AT(0.1f), AUTO_AT(0.07f), AUTO_AT(0.05f)};
static const int softpipe_tess[] = {8, 32, 128};

static void bench_usage(FILE *f)
{
    fprintf(f,
        "usage: scanlit bench [SCENE...] [options]\n"
        "Sweeps shading method x tessellation over each scene (default\n"
        "models/sphere.scene and models/torus.scene), timing each render (median of N\n"
        "frames after a warm-up, one thread) and measuring its error against the\n"
        "analytic truth; adds OpenGL (OSMesa llvmpipe and softpipe) points.  One CSV row\n"
        "a point:\n"
        "  scene,renderer,method,tess,triangles,width,height,ms_median,rmse,max,psnr,\n"
        "  within1,coverage_mismatch,truth\n"
        "A scene without an analytic truth (an OBJ mesh; SCENE may be an .obj file)\n"
        "is measured against its mesh truth (truth=mesh), once, as its file\n"
        "tessellates it (tess -): the tessellation sweep is skipped.\n"
        "  --csv OUT.csv       write the rows there (default: stdout)\n"
        "  --svg OUT.svg       write the chart: time (log) against RMSE (log)\n"
        "  --size WxH          image size (default: each scene's)\n"
        "  --repeat N          timed frames a point (default 9; softpipe: 1)\n"
        "  --rounds N          sweeps of the scanlit and llvmpipe points, alternating\n"
        "                      which goes first; ms_median is the median of the rounds'\n"
        "                      medians (default 1; softpipe: measured once)\n"
        "  --methods a,b,...   shading methods (default: all)\n"
        "  --tess 4,8,...,auto tessellations: stacks, auto:E (the error-driven mesh\n"
        "                      for target E) or auto (the default target); default\n"
        "                      4,6,8,12,...,192,256 (steps of about 1.5x), auto:16,\n"
        "                      auto:11, auto:8, ... auto:0.05 (steps of about 1.4x)\n"
        "                      and auto\n"
        "  --no-gl             leave out the OpenGL points\n"
        "  --threads N         time scanlit drawing with N threads (default 1); run\n"
        "                      once with 1 and once with N for the speed-up\n"
        "  --cores N           the second front: scanlit on N threads (scanlit-mt)\n"
        "                      beside llvmpipe with its default threads\n"
        "                      (osmesa-llvmpipe-mt); default: the processors, 1: none\n"
        "llvmpipe is measured with LP_NUM_THREADS=1 (osmesa-llvmpipe; 0 when the\n"
        "environment says 0) and, in a second process, with the other setting\n"
        "(osmesa-llvmpipe-lp0 or -lp1); the faster of the two at each point is\n"
        "osmesa-llvmpipe-faster, the one the speed front is read against.\n");
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi)
        return 0;
    *out = (int)v;
    return 1;
}

static int parse_size(const char *val, int *w, int *h)
{
    char buf[64];
    char *x;
    snprintf(buf, sizeof buf, "%s", val);
    x = strchr(buf, 'x');
    if (!x)
        return 0;
    *x = 0;
    return parse_int(buf, 1, SL_MAX_IMAGE_SIDE, w) && parse_int(x + 1, 1, SL_MAX_IMAGE_SIDE, h);
}

/* Splits a comma list into items of at most 63 characters; calls `one` on
 * each, item k into out + k * size.  0 on a bad item or too many. */
static int parse_list(const char *val, void *out, size_t size, int *n, int max,
                      int (*one)(const char *, void *))
{
    char item[64];
    const char *p = val;
    *n = 0;
    while (*p) {
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof item || *n == max)
            return 0;
        memcpy(item, p, len);
        item[len] = 0;
        if (!one(item, (char *)out + (size_t)*n * size))
            return 0;
        (*n)++;
        p += len + (p[len] == ',');
    }
    return *n > 0;
}

static int one_method(const char *s, void *out)
{
    return (*(int *)out = sl_shading_parse(s)) >= 0;
}

/* "N" (2..SL_MAX_TESS), "auto" or "auto:E". */
static int one_tess(const char *s, void *out)
{
    bench_tess *t = out;
    t->stacks = BENCH_TESS_AUTO;
    t->error = 0.0f;
    if (!strcmp(s, "auto"))
        return 1;
    if (!strncmp(s, "auto:", 5))
        return sl_tess_error_parse(s + 5, &t->error);
    return parse_int(s, 2, SL_MAX_TESS, &t->stacks);
}

static void print_methods(FILE *f)
{
    int k;
    for (k = 0; k < sl_shading_count(); k++)
        fprintf(f, "%s%s", k ? "," : "", sl_shading_name((sl_shading)k));
}

/* The options that take a value.  1 taken, -1 bad (message printed). */
static int parse_valued(bench_config *c, const char **csv, const char **svg, const char *opt,
                        const char *val)
{
    int ok = 1;
    if (!strcmp(opt, "--csv")) *csv = val;
    else if (!strcmp(opt, "--svg")) *svg = val;
    else if (!strcmp(opt, "--size")) ok = parse_size(val, &c->width, &c->height);
    else if (!strcmp(opt, "--repeat")) ok = parse_int(val, 1, BENCH_MAX_REPEAT, &c->repeat);
    else if (!strcmp(opt, "--rounds")) ok = parse_int(val, 1, BENCH_MAX_ROUNDS, &c->rounds);
    else if (!strcmp(opt, "--threads")) ok = parse_int(val, 1, 256, &c->threads);
    else if (!strcmp(opt, "--cores")) ok = parse_int(val, 1, 256, &c->cores);
    else if (!strcmp(opt, "--methods"))
        ok = parse_list(val, c->methods, sizeof c->methods[0], &c->nmethods, BENCH_MAX_METHODS,
                        one_method);
    else ok = parse_list(val, c->tess, sizeof c->tess[0], &c->ntess, BENCH_MAX_TESS, one_tess);
    if (ok)
        return 1;
    fprintf(stderr, "scanlit bench: %s: bad value '%s'", opt, val);
    if (!strcmp(opt, "--methods")) {
        fprintf(stderr, " (methods: ");
        print_methods(stderr);
        fprintf(stderr, ")");
    }
    fprintf(stderr, "\n");
    return -1;
}

/* softpipe: the sweep's tessellations among 8, 32, 128; else its first. */
static void pick_softpipe_tess(bench_config *c)
{
    int k, j;
    c->nsoft_tess = 0;
    for (k = 0; k < c->ntess; k++)
        for (j = 0; j < (int)(sizeof softpipe_tess / sizeof softpipe_tess[0]); j++)
            if (c->tess[k].stacks == softpipe_tess[j])
                c->soft_tess[c->nsoft_tess++] = c->tess[k];
    if (c->nsoft_tess == 0 && c->ntess > 0)
        c->soft_tess[c->nsoft_tess++] = c->tess[0];
}

static void config_defaults(bench_config *c)
{
    int k;
    memset(c, 0, sizeof *c);
    c->repeat = 9;
    c->rounds = 1;
    c->gl = 1;
    c->threads = 1;
    c->cores = sl_cpu_count();
    for (k = 0; k < sl_shading_count() && k < BENCH_MAX_METHODS; k++)
        c->methods[c->nmethods++] = k;
    for (k = 0; k < (int)(sizeof default_tess / sizeof default_tess[0]); k++)
        c->tess[c->ntess++] = default_tess[k];
}

/* Renderer order of the rows within a scene. */
static int renderer_rank(const char *r)
{
    if (!strcmp(r, "scanlit")) return 0;
    if (!strcmp(r, "osmesa-llvmpipe")) return 1;
    return 2;
}

static void write_rows(FILE *f, const bench_points *l, int nscenes)
{
    int sc, rank, i;
    char t[24];
    fprintf(f, "scene,renderer,method,tess,triangles,width,height,ms_median,rmse,max,psnr,"
               "within1,coverage_mismatch,truth\n");
    for (sc = 0; sc < nscenes; sc++)
        for (rank = 0; rank < 3; rank++)
            for (i = 0; i < l->n; i++) {
                const bench_point *p = &l->v[i];
                if (p->scene != sc || renderer_rank(p->renderer) != rank)
                    continue;
                fprintf(f, "%s,%s,%s,%s,%ld,%d,%d,%.4f,%.4f,%d,%.3f,%.4f,%ld,%s\n",
                        p->scene_name, p->renderer, p->method,
                        bench_tess_name(p->tess, t, sizeof t), p->triangles, p->width,
                        p->height, p->ms, p->rmse, p->max_abs, p->psnr, p->within1,
                        p->coverage_mismatch, p->truth);
            }
}

static int write_outputs(const bench_config *c, const bench_points *l, const char *csv,
                         const char *svg)
{
    char tmp[1100];
    sl_error err;
    FILE *f;
    if (!csv) {
        write_rows(stdout, l, c->nscenes);
        fflush(stdout);
    } else {
        if (!(f = bench_open_tmp(csv, tmp, sizeof tmp, &err)))
            goto fail;
        write_rows(f, l, c->nscenes);
        if (bench_close_tmp(f, tmp, csv, &err) != SL_OK)
            goto fail;
    }
    if (svg && bench_svg_write(svg, l->v, l->n, &err) != SL_OK)
        goto fail;
    return 0;
fail:
    cli_print_error(&err);
    return EXIT_BAD_INPUT;
}

static int same_point(const bench_point *a, const bench_point *b)
{
    return a->scene == b->scene && bench_tess_same(a->tess, b->tess) && !strcmp(a->renderer, b->renderer) &&
           !strcmp(a->method, b->method);
}

/* One point per configuration: its time the median over the rounds of
 * the per-round medians (the errors are the same in every round). */
static void merge_rounds(bench_points *l)
{
    int i, j, n = 0;
    for (i = 0; i < l->n; i++) {
        double t[BENCH_MAX_ROUNDS];
        int k = 0, seen = 0;
        for (j = 0; j < n && !seen; j++)
            seen = same_point(&l->v[j], &l->v[i]);
        if (seen)
            continue;
        for (j = i; j < l->n; j++)
            if (same_point(&l->v[j], &l->v[i]) && k < BENCH_MAX_ROUNDS)
                t[k++] = l->v[j].ms;
        l->v[n] = l->v[i];
        l->v[n].ms = bench_median(t, k);
        n++;
    }
    l->n = n;
}

/* Each llvmpipe point with its match of the other LP_NUM_THREADS setting
 * (same scene, method and mesh) as one "osmesa-llvmpipe-faster" point: the
 * faster of the two. */
static int add_faster(bench_points *l)
{
    int i, j, n = l->n;
    for (i = 0; i < n; i++) {
        if (strcmp(l->v[i].renderer, "osmesa-llvmpipe"))
            continue;
        for (j = 0; j < n; j++) {
            bench_point p;
            if (strncmp(l->v[j].renderer, "osmesa-llvmpipe-lp", 18) || l->v[j].scene != l->v[i].scene ||
                !bench_tess_same(l->v[j].tess, l->v[i].tess) || strcmp(l->v[j].method, l->v[i].method))
                continue;
            p = l->v[j].ms < l->v[i].ms ? l->v[j] : l->v[i];
            snprintf(p.renderer, sizeof p.renderer, "osmesa-llvmpipe-faster");
            if (bench_points_add(l, &p) != 0) {
                fprintf(stderr, "bench: out of memory\n");
                return EXIT_BAD_INPUT;
            }
            break;
        }
    }
    return 0;
}

/* The second front: each point of llvmpipe on its default threads against
 * the fastest scanlit point on every core as accurate ("front (threads)"). */
static void print_mt_front(FILE *f, const bench_point *v, int n)
{
    double least = 0.0;
    int i, j, pairs = 0;
    for (i = 0; i < n; i++) {
        int best = -1;
        if (strcmp(v[i].renderer, "osmesa-llvmpipe-mt") || bench_tess_auto(v[i].tess))
            continue;
        for (j = 0; j < n; j++)
            if (!strcmp(v[j].renderer, "scanlit-mt") && v[j].scene == v[i].scene &&
                v[j].rmse <= v[i].rmse && (best < 0 || v[j].ms < v[best].ms))
                best = j;
        if (best >= 0 && (pairs++ == 0 || v[i].ms / v[best].ms < least))
            least = v[i].ms / v[best].ms;
    }
    if (pairs)
        fprintf(f, "front (threads): scanlit on every core is at least %.2fx as fast as llvmpipe "
                   "on its default threads at the same or lower RMSE (%d points)\n", least, pairs);
}

static int run(bench_config *c, const char *csv, const char *svg)
{
    bench_points l = {NULL, 0, 0};
    int i, rc = 0;
    const char *lp = getenv("LP_NUM_THREADS");
    sl_thread_pool *pool, *mt_pool;
    sl_jobs jobs, mt_jobs;
    snprintf(c->lp, sizeof c->lp, "%s", lp && !strcmp(lp, "0") ? "0" : "1");
    if (c->gl && !sl_gl_available()) {
        fprintf(stderr, "bench: OpenGL reference not built (OSMesa); OpenGL points skipped\n");
        c->gl = 0;
    }
    if (c->gl && lp && strcmp(lp, "0") == 0)
        fprintf(stderr, "bench: note: LP_NUM_THREADS=0: llvmpipe rasterizes in the drawing thread "
                "(with 1, the default here, in one worker thread; docs/bench.md)\n");
    else if (c->gl && lp && strcmp(lp, "1") != 0)
        fprintf(stderr, "bench: note: LP_NUM_THREADS=%s: llvmpipe is not single-threaded\n", lp);
    pick_softpipe_tess(c);
    c->total = c->nscenes * (c->rounds * (c->nmethods * c->ntess * (c->cores > 1 ? 2 : 1) +
                                          (c->gl ? 2 * c->ntess : 0)) +
                             (c->gl ? 2 * c->nsoft_tess + 2 * c->ntess * (c->cores > 1 ? 2 : 1) : 0));
    c->progress = isatty(STDERR_FILENO);
    rc = bench_run_softpipe(c, &l); /* first: before this process makes a GL context */
    if (!rc)
        rc = bench_run_llvmpipe_children(c, &l);
    pool = c->threads > 1 ? sl_jobs_start(&jobs, c->threads) : NULL; /* after the forks */
    c->jobs = pool ? &jobs : NULL;
    mt_pool = c->cores > 1 ? sl_jobs_start(&mt_jobs, c->cores) : NULL;
    c->mt_jobs = mt_pool ? &mt_jobs : NULL;
    for (c->round = 0; c->round < c->rounds && !rc; c->round++)
        for (i = 0; i < c->nscenes && !rc; i++)
            rc = bench_run_scene(c, i, &l);
    bench_progress_end(c);
    sl_jobs_stop(pool);
    sl_jobs_stop(mt_pool);
    c->jobs = c->mt_jobs = NULL;
    merge_rounds(&l);
    if (!rc)
        rc = add_faster(&l);
    sl_gl_shutdown();
    if (!rc)
        rc = write_outputs(c, &l, csv, svg);
    if (!rc) {
        bench_front_print(stderr, l.v, l.n);
        print_mt_front(stderr, l.v, l.n);
    }
    bench_points_free(&l);
    return rc;
}

/* --callgrind-probe METHOD|gl-gouraud|gl-phong [SCENE] [--size WxH] [--tess N|auto|auto:E] */
static int probe_main(int argc, char **argv)
{
    const char *scene = default_scenes[0];
    int gl = !strncmp(argv[2], "gl-", 3);
    int method = sl_shading_parse(argv[2] + 3 * gl), w = 0, h = 0, i;
    bench_tess tess = {BENCH_TESS_OWN, 0.0f};
    if (method < 0 || (gl && method != SL_SHADE_GOURAUD && method != SL_SHADE_PHONG)) {
        fprintf(stderr, "scanlit bench: --callgrind-probe: unknown method '%s'\n", argv[2]);
        return EXIT_USAGE;
    }
    for (i = 3; i < argc; i++) {
        int ok = i + 1 < argc;
        if (!strcmp(argv[i], "--size"))
            ok = ok && parse_size(argv[++i], &w, &h);
        else if (!strcmp(argv[i], "--tess"))
            ok = ok && one_tess(argv[++i], &tess);
        else {
            scene = argv[i];
            ok = argv[i][0] != '-';
        }
        if (!ok) {
            fprintf(stderr, "scanlit bench: --callgrind-probe: bad argument '%s'\n", argv[i]);
            return EXIT_USAGE;
        }
    }
    return bench_probe(scene, method, gl, tess, w, h);
}

int cmd_bench(int argc, char **argv)
{
    static const char *const valued[] = {"--csv", "--svg", "--size", "--repeat", "--rounds",
                                         "--methods", "--tess", "--threads", "--cores", NULL};
    bench_config c;
    const char *csv = NULL, *svg = NULL;
    int i, k;
    config_defaults(&c);
    if (argc >= 2 && !strcmp(argv[1], "--list-methods")) {
        for (k = 0; k < sl_shading_count(); k++)
            printf("%s\n", sl_shading_name((sl_shading)k));
        return 0;
    }
    if (argc >= 3 && !strcmp(argv[1], "--callgrind-probe"))
        return probe_main(argc, argv);
    for (i = 1; i < argc; i++) {
        int known = 0;
        for (k = 0; valued[k]; k++)
            known |= !strcmp(argv[i], valued[k]);
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            bench_usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--no-gl")) {
            c.gl = 0;
        } else if (known && i + 1 >= argc) {
            fprintf(stderr, "scanlit bench: %s needs a value\n", argv[i]);
            return EXIT_USAGE;
        } else if (known) {
            if (parse_valued(&c, &csv, &svg, argv[i], argv[i + 1]) < 0)
                return EXIT_USAGE;
            i++;
        } else if (argv[i][0] == '-' || c.nscenes == BENCH_MAX_SCENES) {
            fprintf(stderr, "scanlit bench: unexpected argument '%s'\n", argv[i]);
            bench_usage(stderr);
            return EXIT_USAGE;
        } else {
            c.scenes[c.nscenes++] = argv[i];
        }
    }
    if (c.nscenes == 0) {
        c.scenes[0] = default_scenes[0];
        c.scenes[1] = default_scenes[1];
        c.nscenes = 2;
    }
    return run(&c, csv, svg);
}
