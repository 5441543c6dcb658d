/* bench.h — `scanlit bench` internals (CLI only): the sweep, the measured
 * points, the CSV and the SVG chart.
 *
 * A point is one configuration measured once: a scene, a renderer
 * ("scanlit", "osmesa-llvmpipe" or "osmesa-softpipe"), a shading method and
 * a tessellation (stacks, or `auto` / `auto:E`: bench_tess), with its time
 * per frame (median, milliseconds) and its error against the analytic truth
 * of the same equation, or, for a scene that has none (an OBJ mesh), the
 * mesh truth: its very triangles shaded per pixel in double.  Points are plain data with fixed-size strings, so
 * a child process can send them through a pipe as they are.
 */
#ifndef SCANLIT_BENCH_H
#define SCANLIT_BENCH_H

#include <stdio.h>
#include "scanlit/scanlit.h"

#define BENCH_TESS_AUTO 0
#define BENCH_TESS_OWN (-1)   /* the scene as its file tessellates it (mesh truth: no sweep) */
#define BENCH_MAX_TESS 32     /* tessellations in one sweep */
#define BENCH_MAX_METHODS 64  /* shading methods in one sweep */
#define BENCH_MAX_SCENES 16
#define BENCH_MAX_REPEAT 1000
#define BENCH_MAX_ROUNDS 15

/* A tessellation of the sweep: `stacks` stacks, or stacks BENCH_TESS_AUTO
 * (`auto`, error 0: the default target; `auto:E`, error E: refined to
 * that target) or BENCH_TESS_OWN. */
typedef struct bench_tess {
    int stacks;
    float error;
} bench_tess;

typedef struct bench_point {
    int scene;                /* index of the scene in the run */
    char scene_name[64];      /* file name without folder and extension */
    char renderer[24];
    char method[32];
    bench_tess tess;
    long triangles;
    int width, height;
    double ms;                /* median time per frame */
    double rmse, psnr, within1; /* within1 in % of channels */
    int max_abs;
    long coverage_mismatch;   /* pixels covered by one image only */
    char truth[12];           /* what the error is measured against: "analytic" or "mesh" */
} bench_point;

typedef struct bench_points {
    bench_point *v;
    int n, cap;
} bench_points;

typedef struct bench_config {
    const char *scenes[BENCH_MAX_SCENES];
    int nscenes;
    int width, height;        /* 0: each scene's own size */
    int repeat;               /* timed frames per scanlit / llvmpipe point */
    int rounds;               /* sweeps of the scanlit and llvmpipe points */
    int round;                /* the sweep being measured, from 0 */
    int methods[BENCH_MAX_METHODS];
    int nmethods;
    bench_tess tess[BENCH_MAX_TESS];
    int ntess;
    bench_tess soft_tess[BENCH_MAX_TESS]; /* the softpipe subset of tess[] */
    int nsoft_tess;
    int gl;                   /* 1: add the OSMesa points */
    int threads;              /* scanlit's threads (--threads; 1: the caller's alone) */
    const sl_jobs *jobs;      /* ... their pool, NULL for one */
    int cores;                /* > 1: the second front, scanlit on this many threads
                                 ("scanlit-mt") beside llvmpipe on its own default
                                 ("osmesa-llvmpipe-mt") */
    const sl_jobs *mt_jobs;   /* ... scanlit's pool of them */
    char lp[8];               /* the LP_NUM_THREADS of this process's llvmpipe points:
                                 "1" (the default) or "0"; the other is measured too,
                                 in a child ("osmesa-llvmpipe-lp0" / "-lp1") */
    int progress;             /* 1: progress line on stderr */
    int done, total;          /* progress counter */
} bench_config;

/* bench_util.c: the helpers the other bench files share.
 * bench_points_add: 0 on success, -1 out of memory. */
int bench_points_add(bench_points *l, const bench_point *p);
void bench_points_free(bench_points *l);

/* Shows "[done/total] what" on stderr when cfg->progress is set. */
void bench_progress(bench_config *cfg, const char *scene, const char *what, const char *method,
                    bench_tess tess);
void bench_progress_end(const bench_config *cfg);

/* The median of t[0..n-1] (sorts t). */
double bench_median(double *t, int n);

/* Writes text through a temporary file renamed over path when complete. */
FILE *bench_open_tmp(const char *path, char *tmp, size_t size, sl_error *err);
int bench_close_tmp(FILE *f, const char *tmp, const char *path, sl_error *err);
/* "auto", "auto:E", "-" (the scene's own) or the number. */
const char *bench_tess_name(bench_tess tess, char *buf, size_t size);
int bench_tess_same(bench_tess a, bench_tess b);
/* 1 for `auto` and `auto:E`. */
int bench_tess_auto(bench_tess t);

/* bench_run.c: measures every point of one scene (scanlit methods x
 * tessellations, then the llvmpipe points when cfg->gl; in odd rounds the
 * llvmpipe points first), appending to out.
 * Prints its own errors; returns 0 or an exit status. */
int bench_run_scene(bench_config *cfg, int index, bench_points *out);
/* The softpipe points of every scene, measured in a child process; must run
 * before this process makes any GL context.  Returns 0 or an exit status. */
int bench_run_softpipe(bench_config *cfg, bench_points *out);
/* The same for llvmpipe's other LP_NUM_THREADS setting and, when
 * cfg->cores > 1, its default threads: each in a child of its own. */
int bench_run_llvmpipe_children(bench_config *cfg, bench_points *out);
/* Renders one scene once with `method` at `tess` (BENCH_TESS_OWN: the scene's own),
 * with scanlit or (gl) through OpenGL, and prints the render statistics and
 * the RMSE against the analytic truth: the hidden --callgrind-probe mode. */
int bench_probe(const char *scene, int method, int gl, bench_tess tess, int width, int height);

/* bench_svg.c: the chart, one panel per scene.  0 on success, else fills err. */
int bench_svg_write(const char *path, const bench_point *p, int n, sl_error *err);

/* bench_front.c: for OpenGL point gl, the fastest scanlit point of the
 * same scene with the same or lower RMSE (-1: none); and every such pair
 * with its speed ratio, then the least ratio per OpenGL renderer, one line
 * each ("front: ..."). */
int bench_front_match(const bench_point *v, int n, int gl);
void bench_front_print(FILE *f, const bench_point *v, int n);
/* For each llvmpipe `auto` point (scanlit's auto mesh of that method): its
 * time against scanlit's on the same triangles (the renderer's ratio) and
 * against llvmpipe's fastest uniform mesh as accurate (the model's), one
 * line each ("lead: ..."); bench_front_print ends with them. */
void bench_lead_print(FILE *f, const bench_point *v, int n);

int cmd_bench(int argc, char **argv);

#endif
