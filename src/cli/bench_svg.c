/* bench_svg.c — the chart of `scanlit bench`: time per frame against error.
 *
 * One panel of 800 x 500 a scene, stacked top to bottom.  x: median time
 * per frame in ms, log scale; y: RMSE against the analytic truth in 8-bit
 * levels, log scale (an RMSE under RMSE_FLOOR is drawn at the floor).
 * Each scanlit method is one series: a <polyline data-method="NAME"> through
 * its fixed tessellations in increasing order, a marker a point (colour and
 * shape from the method's index, so a method looks the same in every run),
 * and its `auto` points (`auto:E` for a ladder of targets E, coarse to
 * fine, then the default `auto`) as hollow markers (each in a <g
 * class="auto">) on a dotted <polyline class="auto-series"> of their
 * own, labelled "auto" or "auto:E"; each fixed point is labelled with its
 * stacks.  The
 * Pareto front over all scanlit points of the scene (no other point is
 * both faster and more accurate) is a wide grey step line beneath.  The
 * OpenGL points are hollow black (llvmpipe) or grey (softpipe) squares
 * (Gouraud) and diamonds (Phong) on dashed lines, each labelled with its
 * stacks; their `auto` points, drawn on scanlit's own auto meshes, filled
 * and labelled "auto mesh" (or "auto:E mesh").  Labels never
 * overlap one another or a marker (bench_labels.c places each beside its
 * point or drops it: the OpenGL points' first, then `auto`, then the
 * scanlit stacks, fewest stacks first).  Ticks at 1, 2, 5
 * times a power of ten (labels at the powers only when the range is wide),
 * a legend on the right.  Plain SVG 1.1 text; nothing but stdio.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bench.h"
#include "bench_labels.h"

#define PANEL_W 800
#define PANEL_H 500
#define PLOT_L 72.0
#define PLOT_R 572.0
#define PLOT_T 44.0
#define PLOT_B 440.0
#define LEGEND_X 592.0
#define RMSE_FLOOR 0.01
#define MS_FLOOR 1e-4
#define MAX_SERIES BENCH_MAX_TESS
#define MAX_SCENE_POINTS (BENCH_MAX_METHODS * BENCH_MAX_TESS)

enum { SHAPE_CIRCLE, SHAPE_SQUARE, SHAPE_TRIANGLE, SHAPE_DIAMOND, SHAPE_DOWN, SHAPE_CROSS,
       SHAPE_PLUS, SHAPE_STAR, NSHAPES };

static const char *const palette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                      "#e69f00", "#56b4e9", "#8c564b", "#999933"};

/* A log axis: decades lo..hi onto pixels p0..p1. */
typedef struct axis {
    double lo, hi, p0, p1;
} axis;

/* The OpenGL series, in legend order. */
typedef struct ref_style {
    const char *renderer, *method, *label, *colour;
    int shape;
} ref_style;

static const ref_style refs[] = {
    {"osmesa-llvmpipe", "gouraud", "llvmpipe Gouraud (fixed fn)", "#222222", SHAPE_SQUARE},
    {"osmesa-llvmpipe", "phong", "llvmpipe Phong (GLSL)", "#222222", SHAPE_DIAMOND},
    {"osmesa-softpipe", "gouraud", "softpipe Gouraud (fixed fn)", "#888888", SHAPE_SQUARE},
    {"osmesa-softpipe", "phong", "softpipe Phong (GLSL)", "#888888", SHAPE_DIAMOND},
};
#define NREFS ((int)(sizeof refs / sizeof refs[0]))

static void esc(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '<') fputs("&lt;", f);
        else if (*s == '>') fputs("&gt;", f);
        else if (*s == '&') fputs("&amp;", f);
        else if (*s == '"') fputs("&quot;", f);
        else fputc(*s, f);
    }
}

/* The method's place among sl_shading_name()s, else a hash of its name. */
static int method_slot(const char *method)
{
    int k = sl_shading_parse(method);
    unsigned h = 0;
    if (k >= 0)
        return k;
    while (*method)
        h = h * 31u + (unsigned char)*method++;
    return (int)(h % 64u);
}

static double map(const axis *a, double v)
{
    return a->p0 + (log10(v) - a->lo) / (a->hi - a->lo) * (a->p1 - a->p0);
}

static double xval(const bench_point *p)
{
    return p->ms > MS_FLOOR ? p->ms : MS_FLOOR;
}

static double yval(const bench_point *p)
{
    return p->rmse > RMSE_FLOOR ? p->rmse : RMSE_FLOOR;
}

/* A marker's half size, and the half size of the square labels keep clear
 * of (the diamonds and stars reach 1.3 r). */
#define MARKER_R 6.0

static void marker(FILE *f, int shape, double x, double y, const char *fill, const char *stroke)
{
    const double r = 4.5;
    fprintf(f, "<g fill=\"%s\" stroke=\"%s\" stroke-width=\"1.5\">", fill, stroke);
    switch (shape % NSHAPES) {
    case SHAPE_CIRCLE: fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\"/>", x, y, r); break;
    case SHAPE_SQUARE:
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/>", x - r, y - r,
                2 * r, 2 * r);
        break;
    case SHAPE_TRIANGLE:
        fprintf(f, "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fZ\"/>", x, y - 1.2 * r, x + 1.1 * r,
                y + 0.8 * r, x - 1.1 * r, y + 0.8 * r);
        break;
    case SHAPE_DIAMOND:
        fprintf(f, "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fL%.1f %.1fZ\"/>", x, y - 1.3 * r,
                x + 1.3 * r, y, x, y + 1.3 * r, x - 1.3 * r, y);
        break;
    case SHAPE_DOWN:
        fprintf(f, "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fZ\"/>", x, y + 1.2 * r, x + 1.1 * r,
                y - 0.8 * r, x - 1.1 * r, y - 0.8 * r);
        break;
    case SHAPE_CROSS:
        fprintf(f, "<path stroke-width=\"2.5\" d=\"M%.1f %.1fL%.1f %.1fM%.1f %.1fL%.1f %.1f\"/>",
                x - r, y - r, x + r, y + r, x - r, y + r, x + r, y - r);
        break;
    case SHAPE_PLUS:
        fprintf(f, "<path stroke-width=\"2.5\" d=\"M%.1f %.1fH%.1fM%.1f %.1fV%.1f\"/>", x - r, y,
                x + r, x, y - r, y + r);
        break;
    default:
        fprintf(f, "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fL%.1f %.1fL%.1f %.1fZ\"/>", x,
                y - 1.3 * r, x + 1.2 * r, y + 1.0 * r, x - 1.3 * r, y - 0.4 * r, x + 1.3 * r,
                y - 0.4 * r, x - 1.2 * r, y + 1.0 * r);
    }
    fprintf(f, "</g>\n");
}

/* Decades that hold [vmin, vmax] with a margin; at least one decade. */
static void fit_axis(axis *a, double vmin, double vmax, double p0, double p1)
{
    double lo = log10(vmin), hi = log10(vmax), pad;
    if (hi - lo < 1.0) {
        double mid = 0.5 * (lo + hi);
        lo = mid - 0.5;
        hi = mid + 0.5;
    }
    pad = 0.06 * (hi - lo);
    a->lo = lo - pad;
    a->hi = hi + pad;
    a->p0 = p0;
    a->p1 = p1;
}

/* Grid lines at 1, 2, 5 x 10^k; labels at all three, or only at 10^k when
 * the axis spans more than 3.5 decades. */
static void draw_ticks(FILE *f, const axis *a, int vertical)
{
    static const double steps[] = {1.0, 2.0, 5.0};
    int k, j, wide = a->hi - a->lo > 3.5;
    for (k = (int)floor(a->lo); k <= (int)ceil(a->hi); k++)
        for (j = 0; j < 3; j++) {
            double v = steps[j] * pow(10.0, k), q;
            const char *grid = j ? "#eeeeee" : "#d0d0d0";
            if (log10(v) < a->lo || log10(v) > a->hi)
                continue;
            q = map(a, v);
            if (vertical)
                fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
                        q, PLOT_T, q, PLOT_B, grid);
            else
                fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
                        PLOT_L, q, PLOT_R, q, grid);
            if (j && wide)
                continue;
            if (vertical)
                fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", q,
                        PLOT_B + 16, v);
            else
                fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                        PLOT_L - 6, q + 4, v);
        }
}

static void draw_frame(FILE *f, const axis *ax, const axis *ay, const bench_point *p)
{
    fprintf(f, "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", PANEL_W, PANEL_H);
    fprintf(f, "<text x=\"%.1f\" y=\"26\" font-size=\"15\" font-weight=\"bold\">", PLOT_L);
    esc(f, p->scene_name);
    fprintf(f, ", %dx%d: time per frame against error</text>\n", p->width, p->height);
    fprintf(f, "<g font-size=\"11\" fill=\"#333333\">\n");
    draw_ticks(f, ax, 1);
    draw_ticks(f, ay, 0);
    fprintf(f, "</g>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
               "stroke=\"#555555\"/>\n", PLOT_L, PLOT_T, PLOT_R - PLOT_L, PLOT_B - PLOT_T);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"12\">time per "
               "frame, ms (median, one thread; log scale)</text>\n",
            0.5 * (PLOT_L + PLOT_R), PLOT_B + 38);
    fprintf(f, "<text transform=\"translate(%.1f %.1f) rotate(-90)\" text-anchor=\"middle\" "
               "font-size=\"12\">RMSE against the analytic truth, 8-bit levels (log scale)"
               "</text>\n", PLOT_L - 50, 0.5 * (PLOT_T + PLOT_B));
}

/* Fixed tessellations by stacks; `auto` ones coarse to fine: the larger
 * target error first, the default (0) last. */
static int by_tess(const void *a, const void *b)
{
    const bench_point *x = *(const bench_point *const *)a, *y = *(const bench_point *const *)b;
    if (x->tess.stacks != y->tess.stacks)
        return (x->tess.stacks > y->tess.stacks) - (x->tess.stacks < y->tess.stacks);
    return (x->tess.error < y->tess.error) - (x->tess.error > y->tess.error);
}

/* The points of one series: the fixed tessellations sorted into v (the
 * count returned), the `auto` ones into a (*na of them), coarse to fine. */
static int gather(const bench_point *p, int n, int scene, const char *renderer,
                  const char *method, const bench_point **v, const bench_point **a, int *na)
{
    int i, m = 0;
    *na = 0;
    for (i = 0; i < n; i++) {
        if (p[i].scene != scene || strcmp(p[i].renderer, renderer) || strcmp(p[i].method, method))
            continue;
        if (bench_tess_auto(p[i].tess)) {
            if (*na < MAX_SERIES)
                a[(*na)++] = &p[i];
        } else if (m < MAX_SERIES) {
            v[m++] = &p[i];
        }
    }
    qsort(v, (size_t)m, sizeof *v, by_tess);
    qsort(a, (size_t)*na, sizeof *a, by_tess);
    return m;
}

static void polyline(FILE *f, const axis *ax, const axis *ay, const bench_point **v, int m)
{
    int i;
    fprintf(f, " points=\"");
    for (i = 0; i < m; i++)
        fprintf(f, "%s%.1f,%.1f", i ? " " : "", map(ax, xval(v[i])), map(ay, yval(v[i])));
    fprintf(f, "\"/>\n");
}

/* Label priorities: lower is placed first. */
enum { PRI_REF, PRI_AUTO, PRI_AUTO_E, PRI_STACKS };

static void scanlit_series(FILE *f, const axis *ax, const axis *ay, const bench_point *p, int n,
                           int scene, const char *method, bench_labels *lab)
{
    const bench_point *v[MAX_SERIES], *a[MAX_SERIES];
    int na, m = gather(p, n, scene, "scanlit", method, v, a, &na), i, slot = method_slot(method);
    const char *colour = palette[slot % 8];
    char t[24];
    fprintf(f, "<polyline class=\"series\" data-method=\"");
    esc(f, method);
    fprintf(f, "\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.8\"", colour);
    polyline(f, ax, ay, v, m);
    for (i = 0; i < m; i++) {
        double x = map(ax, xval(v[i])), y = map(ay, yval(v[i]));
        marker(f, slot, x, y, colour, colour);
        bench_labels_marker(lab, x, y, MARKER_R);
        bench_labels_want(lab, x, y, bench_tess_name(v[i]->tess, t, sizeof t), colour,
                          PRI_STACKS + i);
    }
    if (na > 1) {
        fprintf(f, "<polyline class=\"auto-series\" fill=\"none\" stroke=\"%s\" "
                   "stroke-width=\"1.2\" stroke-dasharray=\"1.5 2.5\"", colour);
        polyline(f, ax, ay, a, na);
    }
    for (i = 0; i < na; i++) {
        double x = map(ax, xval(a[i])), y = map(ay, yval(a[i]));
        fprintf(f, "<g class=\"auto\">");
        marker(f, slot, x, y, "white", colour);
        fprintf(f, "</g>\n");
        bench_labels_marker(lab, x, y, MARKER_R);
        bench_labels_want(lab, x, y, bench_tess_name(a[i]->tess, t, sizeof t), colour,
                          a[i]->tess.error > 0.0f ? PRI_AUTO_E : PRI_AUTO);
    }
}

static void ref_series(FILE *f, const axis *ax, const axis *ay, const bench_point *p, int n,
                       int scene, const ref_style *r, bench_labels *lab)
{
    const bench_point *v[2 * MAX_SERIES];
    int na, m = gather(p, n, scene, r->renderer, r->method, v, v + MAX_SERIES, &na), i;
    char t[24], label[24];
    if (m + na == 0)
        return;
    memmove(v + m, v + MAX_SERIES, (size_t)na * sizeof *v);
    fprintf(f, "<polyline class=\"reference\" fill=\"none\" stroke=\"%s\" stroke-width=\"1\" "
               "stroke-dasharray=\"4 3\"", r->colour);
    polyline(f, ax, ay, v, m);
    for (i = 0; i < m + na; i++) {
        double x = map(ax, xval(v[i])), y = map(ay, yval(v[i]));
        int a = i >= m; /* on scanlit's auto mesh: filled */
        fputs(a ? "<g class=\"auto\">" : "", f);
        marker(f, r->shape, x, y, a ? r->colour : "white", r->colour);
        fputs(a ? "</g>\n" : "", f);
        bench_labels_marker(lab, x, y, MARKER_R);
        snprintf(label, sizeof label, "%s%s", bench_tess_name(v[i]->tess, t, sizeof t),
                 a ? " mesh" : "");
        bench_labels_want(lab, x, y, label, r->colour, PRI_REF);
    }
}

static int by_time(const void *a, const void *b)
{
    const bench_point *x = *(const bench_point *const *)a, *y = *(const bench_point *const *)b;
    if (x->ms != y->ms)
        return (x->ms > y->ms) - (x->ms < y->ms);
    return (x->rmse > y->rmse) - (x->rmse < y->rmse);
}

/* Step line through the scanlit points no other scanlit point beats on
 * both time and error, continued to the right edge. */
static void pareto(FILE *f, const axis *ax, const axis *ay, const bench_point *p, int n, int scene)
{
    const bench_point *v[MAX_SCENE_POINTS];
    double best = HUGE_VAL;
    int i, m = 0, first = 1;
    for (i = 0; i < n && m < MAX_SCENE_POINTS; i++)
        if (p[i].scene == scene && !strcmp(p[i].renderer, "scanlit"))
            v[m++] = &p[i];
    if (m == 0)
        return;
    qsort(v, (size_t)m, sizeof *v, by_time);
    fprintf(f, "<path class=\"pareto\" fill=\"none\" stroke=\"#000000\" stroke-opacity=\"0.16\" "
               "stroke-width=\"7\" stroke-linejoin=\"round\" d=\"");
    for (i = 0; i < m; i++) {
        if (!(v[i]->rmse < best))
            continue;
        best = v[i]->rmse;
        if (first)
            fprintf(f, "M%.1f %.1f", map(ax, xval(v[i])), map(ay, yval(v[i])));
        else
            fprintf(f, "H%.1fV%.1f", map(ax, xval(v[i])), map(ay, yval(v[i])));
        first = 0;
    }
    fprintf(f, "H%.1f\"/>\n", PLOT_R);
}

static void legend_row(FILE *f, int row, int shape, const char *fill, const char *colour,
                       const char *dash, const char *text)
{
    double y = PLOT_T + 14 + 19.0 * row;
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
               "stroke-width=\"1.8\"%s/>\n", LEGEND_X, y, LEGEND_X + 26, y, colour, dash);
    if (shape >= 0)
        marker(f, shape, LEGEND_X + 13, y, fill, colour);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"12\">", LEGEND_X + 34, y + 4);
    esc(f, text);
    fprintf(f, "</text>\n");
}

static int has_series(const bench_point *p, int n, int scene, const char *renderer,
                      const char *method)
{
    int i;
    for (i = 0; i < n; i++)
        if (p[i].scene == scene && !strcmp(p[i].renderer, renderer) &&
            (!method || !strcmp(p[i].method, method)))
            return 1;
    return 0;
}

/* Distinct scanlit methods of the scene, in order of first appearance. */
static int scene_methods(const bench_point *p, int n, int scene, const char **names)
{
    int i, k, m = 0;
    for (i = 0; i < n; i++) {
        if (p[i].scene != scene || strcmp(p[i].renderer, "scanlit"))
            continue;
        for (k = 0; k < m && strcmp(names[k], p[i].method); k++)
            ;
        if (k == m && m < BENCH_MAX_METHODS)
            names[m++] = p[i].method;
    }
    return m;
}

static void legend(FILE *f, const bench_point *p, int n, int scene, const char **names, int nm)
{
    int k, row = 0;
    for (k = 0; k < nm; k++) {
        int slot = method_slot(names[k]);
        legend_row(f, row++, slot, palette[slot % 8], palette[slot % 8], "", names[k]);
    }
    for (k = 0; k < NREFS; k++)
        if (has_series(p, n, scene, refs[k].renderer, refs[k].method))
            legend_row(f, row++, refs[k].shape, "white", refs[k].colour,
                       " stroke-dasharray=\"4 3\"", refs[k].label);
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#000000\" "
               "stroke-opacity=\"0.16\" stroke-width=\"7\"/>\n", LEGEND_X, PLOT_T + 14 + 19.0 * row,
            LEGEND_X + 26, PLOT_T + 14 + 19.0 * row);
    legend_row(f, row++, -1, "none", "none", "", "Pareto front (scanlit)");
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"#555555\">hollow, dotted: auto, auto:E;"
               "</text>\n", LEGEND_X, PLOT_T + 20 + 19.0 * row);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"#555555\">numbers: stacks"
               "</text>\n", LEGEND_X, PLOT_T + 34 + 19.0 * row);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"#555555\">filled OpenGL: "
               "scanlit's auto mesh</text>\n", LEGEND_X, PLOT_T + 48 + 19.0 * row);
}

static void panel(FILE *f, const bench_point *p, int n, int scene, int row, bench_labels *lab)
{
    const char *names[BENCH_MAX_METHODS];
    const bench_point *first = NULL;
    double x0 = HUGE_VAL, x1 = 0.0, y0 = HUGE_VAL, y1 = 0.0;
    axis ax, ay;
    int i, k, nm;
    for (i = 0; i < n; i++) {
        if (p[i].scene != scene)
            continue;
        first = first ? first : &p[i];
        x0 = fmin(x0, xval(&p[i]));
        x1 = fmax(x1, xval(&p[i]));
        y0 = fmin(y0, yval(&p[i]));
        y1 = fmax(y1, yval(&p[i]));
    }
    if (!first)
        return;
    fit_axis(&ax, x0, x1, PLOT_L, PLOT_R);
    fit_axis(&ay, y0, y1, PLOT_B, PLOT_T);
    fprintf(f, "<g class=\"panel\" transform=\"translate(0 %d)\">\n", row * PANEL_H);
    draw_frame(f, &ax, &ay, first);
    pareto(f, &ax, &ay, p, n, scene);
    bench_labels_init(lab, PLOT_L, PLOT_T, PLOT_R, PLOT_B);
    for (k = 0; k < NREFS; k++)
        ref_series(f, &ax, &ay, p, n, scene, &refs[k], lab);
    nm = scene_methods(p, n, scene, names);
    for (k = 0; k < nm; k++)
        scanlit_series(f, &ax, &ay, p, n, scene, names[k], lab);
    fprintf(f, "<g class=\"labels\">\n");
    bench_labels_write(lab, f);
    fprintf(f, "</g>\n");
    legend(f, p, n, scene, names, nm);
    fprintf(f, "</g>\n");
}

int bench_svg_write(const char *path, const bench_point *p, int n, sl_error *err)
{
    char tmp[1100];
    int scene, nscenes = 0, rows = 0, i, row = 0;
    FILE *f;
    for (i = 0; i < n; i++)
        nscenes = p[i].scene + 1 > nscenes ? p[i].scene + 1 : nscenes;
    for (scene = 0; scene < nscenes; scene++)
        rows += has_series(p, n, scene, "scanlit", NULL);
    bench_labels *lab = malloc(sizeof *lab);
    if (!lab)
        return sl_error_set(err, path, 0, "out of memory");
    if (!(f = bench_open_tmp(path, tmp, sizeof tmp, err))) {
        free(lab);
        return SL_FAIL;
    }
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
               "viewBox=\"0 0 %d %d\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n",
            PANEL_W, PANEL_H * (rows ? rows : 1), PANEL_W, PANEL_H * (rows ? rows : 1));
    for (scene = 0; scene < nscenes; scene++)
        if (has_series(p, n, scene, "scanlit", NULL))
            panel(f, p, n, scene, row++, lab);
    fprintf(f, "</svg>\n");
    free(lab);
    return bench_close_tmp(f, tmp, path, err);
}
