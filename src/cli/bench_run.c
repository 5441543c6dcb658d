/* bench_run.c — measuring the points of `scanlit bench`.
 *
 * For one scene: the analytic truth is ray-cast once (and once more in the
 * halfway form, for OpenGL's fixed-function Gouraud, which has no other);
 * then for each method x tessellation the scene is built with
 * s->tess_override, rendered SL_WARMUP_FRAMES times to warm up and `repeat`
 * times more into a framebuffer, depth buffer and scratch allocated
 * beforehand, each frame
 * (clear + sl_scene_render, which allocates nothing) timed apart with
 * CLOCK_MONOTONIC; the median is the point's time.  scanlit's coverage is
 * depth < 1 after the render; the error is sl_metrics_compute against the
 * truth with both coverage masks.  The OSMesa points are measured the same
 * way through the reference: sl_gl_time for the time (geometry uploaded
 * once, clear + draw + glFinish), sl_gl_render for the image and its mask.
 *
 * softpipe: Mesa reads GALLIUM_DRIVER once, when the process makes its first
 * GL context, and the reference keeps that context; one process cannot have
 * both drivers.  So the softpipe points are measured in a child forked
 * before this process has made any GL call: a fork of a single-threaded
 * process without GL state is a clean start for the child, and unlike a
 * re-exec it needs neither the path of our own executable nor the options
 * turned back into arguments.  The child sets GALLIUM_DRIVER=softpipe,
 * sends its points back through a pipe as bench_point structs (the same
 * program, so the same layout) and leaves with _exit.  The parent waits for
 * it before it times anything, so the two never compete for a core.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/types.h>
#include <sys/wait.h>
#include "bench.h"
#include "cli.h"
#include "scanlit/metrics.h"
#include "scanlit/reference.h"
#include "scanlit/truth.h"

/* One scene loaded for measuring, with its truths and buffers. */
typedef struct scene_ctx {
    sl_scene s;
    char name[64];
    int index;
    uint8_t *truth[2], *tmask[2]; /* [0] the scene's equation, [1] halfway form */
    uint8_t *rgb, *mask;
    float *depth;
    void *scratch;
    size_t scratch_bytes;
    double *t;                    /* per-frame times */
    sl_truth_mode truth_mode;     /* analytic, or mesh for a scene without that */
    bench_tess own_tess;          /* the scene's tess_override and tess_error as loaded */
} scene_ctx;

static void ctx_free(scene_ctx *c)
{
    free(c->truth[0]);
    free(c->tmask[0]);
    if (c->truth[1] != c->truth[0]) {
        free(c->truth[1]);
        free(c->tmask[1]);
    }
    free(c->rgb);
    free(c->mask);
    free(c->depth);
    free(c->scratch);
    free(c->t);
    sl_scene_release(&c->s);
    memset(c, 0, sizeof *c);
}

/* The analytic truth of s in its own equation, or in the halfway form. */
static int make_truth(scene_ctx *c, int halfway, sl_error *err)
{
    size_t n = (size_t)c->s.width * (size_t)c->s.height;
    sl_scene t = c->s;
    if (halfway && c->s.opts.specular == SL_SPECULAR_HALFWAY) {
        c->truth[1] = c->truth[0];
        c->tmask[1] = c->tmask[0];
        return SL_OK;
    }
    c->truth[halfway] = malloc(n * 3);
    c->tmask[halfway] = malloc(n);
    if (!c->truth[halfway] || !c->tmask[halfway])
        return sl_error_set(err, c->s.path, 0, "out of memory for the truth image");
    if (halfway)
        t.opts.specular = SL_SPECULAR_HALFWAY;
    return sl_truth_render(&t, c->truth_mode, c->truth[halfway], c->tmask[halfway], err);
}

static int build(scene_ctx *c, bench_tess tess, sl_error *err);

/* The truth to measure against: the analytic one where the scene has it,
 * else the mesh truth of the scene built as its file tessellates it. */
static int pick_truth(scene_ctx *c, sl_error *err)
{
    sl_error why;
    c->truth_mode = SL_TRUTH_ANALYTIC;
    if (sl_truth_available(&c->s, SL_TRUTH_ANALYTIC, &why))
        return SL_OK;
    c->truth_mode = SL_TRUTH_MESH;
    if (build(c, c->own_tess, err) != SL_OK)
        return SL_FAIL;
    return sl_truth_available(&c->s, SL_TRUTH_MESH, err) ? SL_OK : SL_FAIL;
}

/* Loads scene `index` (a scene file, or an OBJ file framed as `scanlit
 * render` frames it), sets its size, allocates, and ray-casts the truths:
 * truths 0 none, 1 the scene's equation, 2 that and the halfway form. */
static int ctx_open(const bench_config *cfg, int index, int truths, scene_ctx *c)
{
    const char *path = cfg->scenes[index];
    size_t n;
    sl_error err;
    memset(c, 0, sizeof *c);
    c->index = index;
    cli_base_name(path, c->name, sizeof c->name);
    if (cli_read_scene(&c->s, path, -1, NULL, &err) != SL_OK)
        goto fail;
    if (!cli_pick_simd(-1, &c->s.simd)) { /* SCANLIT_SIMD: scanlit's vector loops */
        ctx_free(c);
        return EXIT_USAGE;
    }
    c->own_tess.stacks = c->s.tess_override;
    c->own_tess.error = c->s.tess_error;
    c->s.jobs = cfg->jobs;
    if (cfg->width) {
        c->s.width = cfg->width;
        c->s.height = cfg->height;
    }
    n = (size_t)c->s.width * (size_t)c->s.height;
    c->rgb = malloc(n * 3);
    c->mask = malloc(n);
    c->depth = malloc(n * sizeof *c->depth);
    c->t = malloc((size_t)cfg->repeat * sizeof *c->t);
    if (!c->rgb || !c->mask || !c->depth || !c->t) {
        sl_error_set(&err, path, 0, "out of memory for a %dx%d image", c->s.width, c->s.height);
        goto fail;
    }
    if (truths > 0 && (pick_truth(c, &err) != SL_OK || make_truth(c, 0, &err) != SL_OK ||
                       (truths > 1 && make_truth(c, 1, &err) != SL_OK)))
        goto fail;
    return 0;
fail:
    cli_print_error(&err);
    ctx_free(c);
    return EXIT_BAD_INPUT;
}

static long triangles_of(const sl_scene *s)
{
    long n = 0;
    int i;
    for (i = 0; i < s->nobjects; i++)
        n += s->objects[i].mesh.ntris;
    return n;
}

/* Builds at `tess` and makes room for the scratch the build needs. */
static int build(scene_ctx *c, bench_tess tess, sl_error *err)
{
    size_t need;
    c->s.tess_override = tess.stacks;
    c->s.tess_error = tess.error;
    if (sl_scene_build(&c->s, err) != SL_OK)
        return SL_FAIL;
    need = sl_scene_scratch_bytes(&c->s);
    if (need > c->scratch_bytes) {
        free(c->scratch);
        c->scratch = malloc(need);
        c->scratch_bytes = c->scratch ? need : 0;
        if (!c->scratch)
            return sl_error_set(err, c->s.path, 0, "out of memory for scratch");
    }
    return SL_OK;
}

static void fill_point(const scene_ctx *c, const char *renderer, const char *method, bench_tess tess,
                       double ms, const sl_metrics *m, bench_point *p)
{
    memset(p, 0, sizeof *p);
    p->scene = c->index;
    snprintf(p->scene_name, sizeof p->scene_name, "%s", c->name);
    snprintf(p->renderer, sizeof p->renderer, "%s", renderer);
    snprintf(p->method, sizeof p->method, "%s", method);
    p->tess = tess;
    p->triangles = triangles_of(&c->s);
    p->width = c->s.width;
    p->height = c->s.height;
    p->ms = ms;
    p->rmse = m->rmse;
    p->psnr = m->psnr;
    p->within1 = m->within1_pct;
    p->max_abs = m->max_abs;
    p->coverage_mismatch = m->coverage_mismatch;
    snprintf(p->truth, sizeof p->truth, "%s",
             c->truth_mode == SL_TRUTH_MESH ? "mesh" : "analytic");
}

/* The tessellations a scene is swept over: the run's, or for a scene
 * measured against its mesh truth only its own (that truth is of the
 * triangles drawn, so a sweep would measure nothing but itself). */
static int sweep_count(const scene_ctx *c, int n)
{
    return c->truth_mode == SL_TRUTH_MESH ? (n > 0) : n;
}

static bench_tess sweep_tess(const scene_ctx *c, const bench_tess *tess, int k)
{
    return c->truth_mode == SL_TRUTH_MESH ? c->own_tess : tess[k];
}

/* SL_WARMUP_FRAMES untimed frames (as OpenGL's, sl_gl_time), then
 * `repeat` timed frames; the last one stays in fb. */
static int time_frames(scene_ctx *c, sl_framebuffer *fb, int repeat, double *ms, sl_error *err)
{
    int i;
    for (i = 0; i < SL_WARMUP_FRAMES; i++)
        if (sl_scene_render(&c->s, fb, c->scratch, c->scratch_bytes, NULL, err) != SL_OK)
            return SL_FAIL;
    for (i = 0; i < repeat; i++) {
        double t0 = cli_now_ms();
        int rc = sl_scene_render(&c->s, fb, c->scratch, c->scratch_bytes, NULL, err);
        c->t[i] = cli_now_ms() - t0;
        if (rc != SL_OK)
            return SL_FAIL;
    }
    *ms = bench_median(c->t, repeat);
    return SL_OK;
}

static int scanlit_point(bench_config *cfg, scene_ctx *c, int method, bench_tess tess, const char *label,
                         bench_point *p)
{
    size_t n = (size_t)c->s.width * (size_t)c->s.height, i;
    const char *name = sl_shading_name((sl_shading)method);
    sl_framebuffer fb;
    sl_metrics m;
    sl_error err;
    double ms;
    bench_progress(cfg, c->name, label, name, tess);
    c->s.opts.shading = (sl_shading)method;
    if (build(c, tess, &err) != SL_OK)
        goto fail;
    sl_framebuffer_init(&fb, c->s.width, c->s.height, c->rgb, c->depth);
    if (time_frames(c, &fb, cfg->repeat, &ms, &err) != SL_OK)
        goto fail;
    for (i = 0; i < n; i++)
        c->mask[i] = c->depth[i] < 1.0f;
    if (sl_metrics_compute(c->s.width, c->s.height, c->rgb, c->mask, c->truth[0], c->tmask[0],
                           NULL, &m, &err) != SL_OK)
        goto fail;
    fill_point(c, label, name, tess, ms, &m, p);
    return 0;
fail:
    cli_print_error(&err);
    return EXIT_BAD_INPUT;
}

/* What an OpenGL point draws: Gouraud in the halfway form (fixed function
 * has no other), or the scene's own equation per fragment. */
static void gl_opts(sl_scene *s, int gouraud)
{
    s->opts.shading = gouraud ? SL_SHADE_GOURAUD : SL_SHADE_PHONG;
    if (gouraud)
        s->opts.specular = SL_SPECULAR_HALFWAY;
}

/* 1 when GL draws s's Gouraud with fixed function (not a shader). */
static int gl_fixed_function(const sl_scene *s)
{
    return strncmp(sl_gl_method(s, SL_GL_AUTO), "fixed function", 14) == 0;
}

/* An OSMesa point: fixed-function Gouraud (halfway form, against the
 * halfway truth) or GLSL per-fragment Phong (the scene's own equation).
 * At `auto` it draws scanlit's auto mesh of the same method, built for the
 * scene's equation: the same triangles as scanlit's auto point, so that
 * the two times compare the renderers alone.
 * driver: "llvmpipe" or "softpipe", checked against GL_RENDERER.
 * Returns 0 with *got = 1 on a point, 0 with *got = 0 when skipped. */
static int gl_point(bench_config *cfg, scene_ctx *c, int gouraud, bench_tess tess, int repeat,
                    const char *driver, const char *name, bench_point *p, int *got)
{
    sl_render_opts keep = c->s.opts;
    char renderer[128] = "", label[sizeof p->renderer];
    sl_metrics m;
    sl_error err;
    double ms = 0.0;
    int rc = SL_OK;
    *got = 0;
    snprintf(label, sizeof label, "%s", name);
    bench_progress(cfg, c->name, label, gouraud ? "gouraud" : "phong", tess);
    if (bench_tess_auto(tess)) {
        /* scanlit's own auto mesh of the method, the triangles scanlit's
         * auto point draws (refined for the scene's equation) */
        c->s.opts.shading = gouraud ? SL_SHADE_GOURAUD : SL_SHADE_PHONG;
        rc = build(c, tess, &err);
    }
    gl_opts(&c->s, gouraud);
    if (rc != SL_OK) {
        /* reported below */
    } else if (gouraud && !gl_fixed_function(&c->s)) {
        fprintf(stderr, "bench: %s: OpenGL would draw Gouraud with %s, not fixed function; "
                "point skipped\n", c->name, sl_gl_method(&c->s, SL_GL_AUTO));
    } else if ((bench_tess_auto(tess) || (rc = build(c, tess, &err)) == SL_OK) &&
               (rc = sl_gl_render(&c->s, c->rgb, c->mask, renderer, sizeof renderer, &err)) == SL_OK) {
        if (!strstr(renderer, driver)) {
            fprintf(stderr, "bench: the GL renderer is '%s', not %s; %s points skipped\n", renderer,
                    driver, label);
            cfg->gl = 0;
        } else if ((rc = sl_gl_time(&c->s, repeat, &ms, &err)) == SL_OK &&
                   (rc = sl_metrics_compute(c->s.width, c->s.height, c->rgb, c->mask,
                                            c->truth[gouraud], c->tmask[gouraud], NULL, &m,
                                            &err)) == SL_OK) {
            fill_point(c, label, gouraud ? "gouraud" : "phong", tess, ms, &m, p);
            *got = 1;
        }
    }
    c->s.opts = keep;
    if (rc != SL_OK) {
        cli_print_error(&err);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

static int add(bench_points *out, const bench_point *p)
{
    if (bench_points_add(out, p) == 0)
        return 0;
    fprintf(stderr, "bench: out of memory\n");
    return EXIT_BAD_INPUT;
}

/* The llvmpipe points of one scene at every tessellation of the sweep. */
static int llvmpipe_points(bench_config *cfg, scene_ctx *c, bench_points *out)
{
    bench_point p;
    int k, g, got, rc;
    for (k = 0; k < sweep_count(c, cfg->ntess) && cfg->gl; k++)
        for (g = 1; g >= 0 && cfg->gl; g--) {
            if ((rc = gl_point(cfg, c, g, sweep_tess(c, cfg->tess, k), cfg->repeat, "llvmpipe",
                               "osmesa-llvmpipe", &p, &got)) != 0)
                return rc;
            if (got && (rc = add(out, &p)) != 0)
                return rc;
        }
    return 0;
}

int bench_run_scene(bench_config *cfg, int index, bench_points *out)
{
    scene_ctx c;
    bench_point p;
    int k, j, rc;
    if ((rc = ctx_open(cfg, index, cfg->gl ? 2 : 1, &c)) != 0)
        return rc;
    if (cfg->round % 2 && cfg->gl) /* odd rounds: OpenGL first, so drift falls on both sides */
        rc = llvmpipe_points(cfg, &c, out);
    for (j = 0; j < cfg->nmethods && !rc; j++)
        for (k = 0; k < sweep_count(&c, cfg->ntess) && !rc; k++)
            if ((rc = scanlit_point(cfg, &c, cfg->methods[j], sweep_tess(&c, cfg->tess, k),
                                    "scanlit", &p)) == 0)
                rc = add(out, &p);
    if (cfg->mt_jobs) { /* the second front: scanlit on every core */
        c.s.jobs = cfg->mt_jobs;
        for (j = 0; j < cfg->nmethods && !rc; j++)
            for (k = 0; k < sweep_count(&c, cfg->ntess) && !rc; k++)
                if ((rc = scanlit_point(cfg, &c, cfg->methods[j], sweep_tess(&c, cfg->tess, k),
                                        "scanlit-mt", &p)) == 0)
                    rc = add(out, &p);
        c.s.jobs = cfg->jobs;
    }
    if (!rc && cfg->gl && cfg->round % 2 == 0)
        rc = llvmpipe_points(cfg, &c, out);
    ctx_free(&c);
    return rc;
}

static int write_full(int fd, const void *buf, size_t n)
{
    const char *b = buf;
    while (n > 0) {
        ssize_t w = write(fd, b, n);
        if (w <= 0)
            return -1;
        b += w;
        n -= (size_t)w;
    }
    return 0;
}

/* 1: a whole point read; 0: end of the pipe. */
static int read_point(int fd, bench_point *p)
{
    char *b = (char *)p;
    size_t got = 0;
    while (got < sizeof *p) {
        ssize_t r = read(fd, b + got, sizeof *p - got);
        if (r <= 0)
            return 0;
        got += (size_t)r;
    }
    return 1;
}

/* In the child: every softpipe point, written to fd.  The exit status. */
static int softpipe_child(bench_config *cfg, int fd)
{
    scene_ctx c;
    bench_point p;
    int i, k, g, got, rc = 0;
    setenv("GALLIUM_DRIVER", "softpipe", 1);
    for (i = 0; i < cfg->nscenes && !rc && cfg->gl; i++) {
        if ((rc = ctx_open(cfg, i, 2, &c)) != 0)
            break;
        for (k = 0; k < sweep_count(&c, cfg->nsoft_tess) && !rc && cfg->gl; k++)
            for (g = 1; g >= 0 && !rc && cfg->gl; g--) {
                rc = gl_point(cfg, &c, g, sweep_tess(&c, cfg->soft_tess, k), 1, "softpipe",
                              "osmesa-softpipe", &p, &got);
                if (!rc && got && write_full(fd, &p, sizeof p) != 0)
                    rc = EXIT_BAD_INPUT;
            }
        ctx_free(&c);
    }
    sl_gl_shutdown();
    return rc;
}

/* In a child: llvmpipe's points of every scene with LP_NUM_THREADS lp
 * (NULL: unset, Mesa's own default), labelled name, written to fd. */
static int llvmpipe_child(bench_config *cfg, int fd, const char *lp, const char *name)
{
    scene_ctx c;
    bench_point p;
    int i, k, g, got, rc = 0;
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    if (lp)
        setenv("LP_NUM_THREADS", lp, 1);
    else
        unsetenv("LP_NUM_THREADS");
    sl_gl_keep_lp_threads(); /* the reference would set 1 otherwise */
    for (i = 0; i < cfg->nscenes && !rc && cfg->gl; i++) {
        if ((rc = ctx_open(cfg, i, 2, &c)) != 0)
            break;
        for (k = 0; k < sweep_count(&c, cfg->ntess) && !rc && cfg->gl; k++)
            for (g = 1; g >= 0 && !rc && cfg->gl; g--) {
                rc = gl_point(cfg, &c, g, sweep_tess(&c, cfg->tess, k), cfg->repeat, "llvmpipe", name,
                              &p, &got);
                if (!rc && got && write_full(fd, &p, sizeof p) != 0)
                    rc = EXIT_BAD_INPUT;
            }
        ctx_free(&c);
    }
    sl_gl_shutdown();
    return rc;
}

/* Runs child k (0: softpipe; 1: llvmpipe with the other LP_NUM_THREADS;
 * 2: llvmpipe with its default threads) and takes its points. */
static int run_child(bench_config *cfg, bench_points *out, int k)
{
    static const char *const what[] = {"softpipe", "llvmpipe (the other LP_NUM_THREADS)",
                                       "llvmpipe (its default threads)"};
    char name[24];
    bench_point p;
    int fd[2], st, rc = 0;
    pid_t pid;
    fflush(stdout);
    fflush(stderr);
    if (pipe(fd) != 0 || (pid = fork()) < 0) {
        fprintf(stderr, "bench: cannot start the %s process; its points are skipped\n", what[k]);
        return 0;
    }
    if (pid == 0) {
        close(fd[0]);
        if (k == 0) {
            st = softpipe_child(cfg, fd[1]);
        } else if (k == 1) {
            const char *other = strcmp(cfg->lp, "0") ? "0" : "1";
            snprintf(name, sizeof name, "osmesa-llvmpipe-lp%s", other);
            st = llvmpipe_child(cfg, fd[1], other, name);
        } else {
            st = llvmpipe_child(cfg, fd[1], NULL, "osmesa-llvmpipe-mt");
        }
        close(fd[1]);
        _exit(st);
    }
    close(fd[1]);
    while (!rc && read_point(fd[0], &p)) {
        rc = add(out, &p);
        cfg->done++;
    }
    close(fd[0]);
    if (waitpid(pid, &st, 0) < 0)
        fprintf(stderr, "bench: cannot wait for the softpipe process: %s; its remaining points "
                "are missing\n", strerror(errno));
    else if (WIFSIGNALED(st))
        fprintf(stderr, "bench: the %s process (OSMesa) was killed by signal %d (%s); its "
                "remaining points are missing\n", what[k], WTERMSIG(st), strsignal(WTERMSIG(st)));
    else if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        fprintf(stderr, "bench: the %s points stopped at the error above (the process "
                "measuring them exited with status %d); the rest are missing\n", what[k],
                WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    return rc;
}

int bench_run_softpipe(bench_config *cfg, bench_points *out)
{
    if (!cfg->gl || cfg->nsoft_tess == 0)
        return 0;
    return run_child(cfg, out, 0);
}

int bench_run_llvmpipe_children(bench_config *cfg, bench_points *out)
{
    int rc = 0;
    if (!cfg->gl)
        return 0;
    rc = run_child(cfg, out, 1);
    if (!rc && cfg->cores > 1)
        rc = run_child(cfg, out, 2);
    return rc;
}

/* One frame of the probe: scanlit's whole frame (clear and draws, in
 * sl_scene_render) or OpenGL's (in sl_gl_probe_frame, after its warm-up),
 * the image left in c->rgb and c->mask. */
static int probe_frame(scene_ctx *c, int gl, char *renderer, size_t size, sl_render_stats *st,
                       sl_error *err)
{
    size_t n = (size_t)c->s.width * (size_t)c->s.height, i;
    sl_framebuffer fb;
    memset(st, 0, sizeof *st);
    snprintf(renderer, size, "scanlit");
    if (gl) {
        char name[128] = "";
        if (sl_gl_render(&c->s, c->rgb, c->mask, name, sizeof name, err) != SL_OK)
            return SL_FAIL;
        snprintf(renderer, size, "osmesa-%s", strstr(name, "softpipe") ? "softpipe" : "llvmpipe");
        return sl_gl_probe(&c->s, err);
    }
    sl_framebuffer_init(&fb, c->s.width, c->s.height, c->rgb, c->depth);
    if (sl_scene_render(&c->s, &fb, c->scratch, c->scratch_bytes, st, err) != SL_OK)
        return SL_FAIL;
    for (i = 0; i < n; i++)
        c->mask[i] = c->depth[i] < 1.0f;
    return SL_OK;
}

int bench_probe(const char *scene, int method, int gl, bench_tess tess, int width, int height)
{
    bench_config cfg;
    scene_ctx c;
    sl_render_stats st;
    sl_metrics m;
    sl_error err;
    char renderer[32];
    int rc, truth, halfway = gl && method == SL_SHADE_GOURAUD;
    memset(&cfg, 0, sizeof cfg);
    cfg.scenes[0] = scene;
    cfg.nscenes = 1;
    cfg.width = width;
    cfg.height = height;
    cfg.repeat = 1;
    if ((rc = ctx_open(&cfg, 0, 0, &c)) != 0)
        return rc;
    /* the error too, where the scene has an analytic truth (ray-cast before
     * anything callgrind counts) */
    truth = sl_truth_available(&c.s, SL_TRUTH_ANALYTIC, &err);
    if (truth && (make_truth(&c, 0, &err) != SL_OK || (halfway && make_truth(&c, 1, &err) != SL_OK)))
        goto fail;
    if (gl)
        gl_opts(&c.s, method == SL_SHADE_GOURAUD);
    else
        c.s.opts.shading = (sl_shading)method;
    if (halfway && !gl_fixed_function(&c.s)) {
        sl_error_set(&err, c.s.path, 0, "OpenGL would draw Gouraud with %s, not fixed function",
                     sl_gl_method(&c.s, SL_GL_AUTO));
        goto fail;
    }
    if (build(&c, tess.stacks != BENCH_TESS_OWN ? tess : c.own_tess, &err) != SL_OK ||
        probe_frame(&c, gl, renderer, sizeof renderer, &st, &err) != SL_OK)
        goto fail;
    printf("renderer=%s\nmethod=%s\ntriangles=%ld\n", renderer, sl_shading_name(c.s.opts.shading),
           triangles_of(&c.s));
    if (!gl)
        printf("triangles_drawn=%ld\nfragments_tested=%ld\n", st.triangles_drawn,
               st.fragments_tested);
    if (truth) {
        if (sl_metrics_compute(c.s.width, c.s.height, c.rgb, c.mask, c.truth[halfway],
                               c.tmask[halfway], NULL, &m, &err) != SL_OK)
            goto fail;
        printf("rmse=%.4f\n", m.rmse);
    }
    ctx_free(&c);
    return 0;
fail:
    cli_print_error(&err);
    ctx_free(&c);
    return EXIT_BAD_INPUT;
}
