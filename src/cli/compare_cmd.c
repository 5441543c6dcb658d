/* compare_cmd.c — `scanlit compare SCENE [render options] [--against
 * gl|truth|mesh] [--diff DIFF.png] [--amplify K] [--max-mismatch P]
 * [--min-within1 P] [--max-diff N]`: scanlit against a reference; and
 * `scanlit compare A.png B.png [the same but render options and
 * --against]`: the same figures for two image files (.png or .ppm, of one
 * size; every pixel counts as covered by both).
 *
 * Renders the scene with scanlit and with the reference — OpenGL (OSMesa,
 * llvmpipe), the analytic truth (the exact surfaces: the error of the
 * whole render, tessellation included) or the mesh truth (the same
 * triangles ray-cast and shaded in double: the shading error alone) —
 * prints one line of figures over the pixels both cover, writes an
 * amplified difference heat map, and exits 1 when a tolerance is
 * exceeded. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "scanlit/metrics.h"
#include "scanlit/reference.h"
#include "scanlit/truth.h"

static void compare_usage(FILE *f)
{
    fprintf(f, "usage: scanlit compare SCENE [options]\n"
               "       scanlit compare A.png B.png [--diff, --amplify and the limits]\n"
               "Renders SCENE with scanlit and with OpenGL (OSMesa) and prints\n"
               "  coverage_mismatch=<px> (<%%>) exact=<%%> within1=<%%> max=<LSB> rmse=<LSB>\n"
               "over the pixels both cover; or the same for two images (.png or .ppm) of\n"
               "one size, every pixel covered.  Options: the render options (SCENE only)\n%s"
               "  --against gl|truth|mesh     the reference: OpenGL (default), the analytic\n"
               "                              truth (exact surfaces; procedural objects only)\n"
               "                              or the mesh truth (the same triangles, in double)\n"
               "  --diff DIFF.png             write the difference heat map with a legend of\n"
               "                              its colours in LSB (magenta: covered by one\n"
               "                              renderer only)\n"
               "  --amplify K                 the heat map's scale: d LSB is d*K of 255 on\n"
               "                              the ramp (1..255; default %d: 1 LSB is blue)\n"
               "  --max-mismatch P            fail if more than P%% of pixels differ in coverage\n"
               "  --min-within1 P             fail if fewer than P%% of channels are within 1 LSB\n"
               "  --max-diff N                fail if any channel differs by more than N\n"
               "Exit status 1 when a tolerance is exceeded.\n",
            cli_render_opts_help, CLI_DEFAULT_AMPLIFY);
}

typedef enum against { AGAINST_GL, AGAINST_TRUTH, AGAINST_MESH } against;

typedef struct limits {
    const char *diff;
    double max_mismatch, min_within1;
    int max_diff, amplify;
    against ref;
    int ref_given;
} limits;

static int parse_number(const char *opt, const char *val, double *out)
{
    char *end;
    double v = strtod(val, &end);
    if (end == val || *end || !(v >= 0.0 && v <= 1e9)) {
        fprintf(stderr, "scanlit compare: %s: '%s' is not a number >= 0\n", opt, val);
        return 0;
    }
    *out = v;
    return 1;
}

/* Parses the compare-only options; 1 taken, 0 not ours, -1 bad. */
static int parse_limit(limits *l, int argc, char **argv, int *i)
{
    const char *opt = argv[*i];
    double v;
    if (strcmp(opt, "--diff") && strcmp(opt, "--max-mismatch") && strcmp(opt, "--min-within1") &&
        strcmp(opt, "--max-diff") && strcmp(opt, "--against") && strcmp(opt, "--amplify"))
        return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "scanlit compare: %s needs a value\n", opt);
        return -1;
    }
    *i += 1;
    if (!strcmp(opt, "--diff")) {
        l->diff = argv[*i];
        if (sl_path_has_ext(l->diff, ".png") || sl_path_has_ext(l->diff, ".ppm"))
            return 1;
        fprintf(stderr, "scanlit compare: --diff %s: the image must end in .png or .ppm\n", l->diff);
        return -1;
    }
    if (!strcmp(opt, "--against")) {
        static const char *const names[] = {"gl", "truth", "mesh"};
        int k;
        for (k = 0; k < 3; k++)
            if (!strcmp(argv[*i], names[k])) {
                l->ref = (against)k;
                l->ref_given = 1;
                return 1;
            }
        fprintf(stderr, "scanlit compare: --against: '%s' is not gl, truth or mesh\n", argv[*i]);
        return -1;
    }
    if (!parse_number(opt, argv[*i], &v))
        return -1;
    if (!strcmp(opt, "--amplify")) {
        if (v < 1.0 || v > 255.0 || v != (double)(int)v) {
            fprintf(stderr, "scanlit compare: --amplify: '%s' is not a whole number 1..255\n", argv[*i]);
            return -1;
        }
        l->amplify = (int)v;
        return 1;
    }
    if (strcmp(opt, "--max-diff") && v > 100.0) {
        fprintf(stderr, "scanlit compare: %s: '%s' is not a percentage 0..100\n", opt, argv[*i]);
        return -1;
    }
    if (!strcmp(opt, "--max-mismatch")) l->max_mismatch = v;
    else if (!strcmp(opt, "--min-within1")) l->min_within1 = v;
    else l->max_diff = (int)v;
    return 1;
}

/* The reference image and its coverage; its name in `renderer`. */
static int render_reference(const sl_scene *s, against ref, uint8_t *rgb, uint8_t *mask,
                            char *renderer, size_t size, sl_error *err)
{
    sl_truth_mode mode = ref == AGAINST_MESH ? SL_TRUTH_MESH : SL_TRUTH_ANALYTIC;
    if (ref == AGAINST_GL)
        return sl_gl_render(s, rgb, mask, renderer, size, err);
    snprintf(renderer, size, "%s truth (double precision, one ray a pixel)",
             ref == AGAINST_MESH ? "mesh" : "analytic");
    if (!sl_truth_available(s, mode, err))
        return SL_FAIL;
    return sl_truth_render(s, mode, rgb, mask, err);
}

/* 0 within the limits, else a line on stderr and EXIT_BAD_INPUT. */
static int verdict(const char *name, const sl_metrics *m, const limits *l)
{
    if (m->coverage_mismatch_pct > l->max_mismatch || m->within1_pct < l->min_within1 ||
        m->max_abs > l->max_diff) {
        fprintf(stderr, "%s: outside tolerance (max-mismatch %g%%, min-within1 %g%%, max-diff %d)\n",
                name, l->max_mismatch, l->min_within1, l->max_diff);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* Both renders, the figures, the verdict. */
static int run_compare(const sl_scene *s, const limits *l)
{
    size_t n = (size_t)s->width * (size_t)s->height;
    uint8_t *a = NULL, *ma = malloc(n), *b = malloc(n * 3), *mb = malloc(n);
    char renderer[128] = "", line[256];
    sl_metrics m;
    sl_error err;
    int rc = cli_render_scanlit_masked(s, &a, ma);
    if (!rc && (!b || !mb)) {
        fprintf(stderr, "%s: out of memory\n", s->path);
        rc = EXIT_BAD_INPUT;
    }
    if (!rc && render_reference(s, l->ref, b, mb, renderer, sizeof renderer, &err) != SL_OK) {
        cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    }
    if (!rc && sl_metrics_compute(s->width, s->height, a, ma, b, mb, NULL, &m, &err) != SL_OK) {
        cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    }
    if (!rc) {
        printf("%s\n", sl_metrics_format(&m, line, sizeof line));
        fprintf(stderr, "reference: %s\n", renderer);
        if (l->diff)
            rc = cli_write_heatmap(l->diff, s->width, s->height, a, ma, b, mb, l->amplify);
    }
    if (!rc)
        rc = verdict(s->path, &m, l);
    free(a); free(ma); free(b); free(mb);
    return rc;
}

/* `compare A B`: two image files of one size, every pixel covered. */
static int compare_images(const char *pa, const char *pb, const limits *l)
{
    int wa = 0, ha = 0, wb = 0, hb = 0, rc = 0;
    uint8_t *a = NULL, *b = NULL;
    char line[256];
    sl_metrics m;
    sl_error err;
    if (sl_image_read(pa, &wa, &ha, &a, &err) != SL_OK ||
        sl_image_read(pb, &wb, &hb, &b, &err) != SL_OK) {
        cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    } else if (wa != wb || ha != hb) {
        fprintf(stderr, "%s: %dx%d pixels, but %s is %dx%d: the sizes must match\n", pb, wb, hb,
                pa, wa, ha);
        rc = EXIT_BAD_INPUT;
    } else if (sl_metrics_compute(wa, ha, a, NULL, b, NULL, NULL, &m, &err) != SL_OK) {
        cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    } else {
        printf("%s\n", sl_metrics_format(&m, line, sizeof line));
        if (l->diff)
            rc = cli_write_heatmap(l->diff, wa, ha, a, NULL, b, NULL, l->amplify);
        if (!rc)
            rc = verdict(pb, &m, l);
    }
    free(a);
    free(b);
    return rc;
}

static int is_image_path(const char *p)
{
    return sl_path_has_ext(p, ".png") || sl_path_has_ext(p, ".ppm");
}

/* The arguments into o, l and pos[0..1]; 0, or the exit status. */
static int parse_args(int argc, char **argv, cli_render_opts *o, limits *l, const char **pos,
                      int *npos, int *render_opts)
{
    int i;
    for (i = 1; i < argc; i++) {
        int r;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            compare_usage(stdout);
            return -1;
        }
        r = cli_parse_render_opt(o, argc, argv, &i);
        if (r == 1)
            *render_opts = 1;
        if (r == 0)
            r = parse_limit(l, argc, argv, &i);
        if (r < 0)
            return EXIT_USAGE;
        if (r == 1)
            continue;
        if ((argv[i][0] == '-' && argv[i][1]) || *npos == 2) {
            cli_unexpected("compare", argv[i]);
            compare_usage(stderr);
            return EXIT_USAGE;
        }
        pos[(*npos)++] = argv[i];
    }
    return 0;
}

int cmd_compare(int argc, char **argv)
{
    cli_render_opts o;
    limits l = {NULL, 100.0, 0.0, 255, CLI_DEFAULT_AMPLIFY, AGAINST_GL, 0};
    const char *pos[2] = {NULL, NULL};
    sl_scene s;
    int npos = 0, render_opts = 0, rc;
    cli_render_opts_init(&o);
    rc = parse_args(argc, argv, &o, &l, pos, &npos, &render_opts);
    if (rc)
        return rc < 0 ? 0 : rc;
    if (npos == 2 && is_image_path(pos[0]) && is_image_path(pos[1])) {
        if (!render_opts && !l.ref_given)
            return compare_images(pos[0], pos[1], &l);
        fprintf(stderr, "scanlit compare: two images take no render options and no --against\n");
        return EXIT_USAGE;
    }
    if (npos != 1) {
        if (npos == 2)
            fprintf(stderr, "scanlit compare: two arguments must be two images, .png or .ppm\n");
        else
            fprintf(stderr, "scanlit compare: missing SCENE (or two images A B)\n");
        compare_usage(stderr);
        return EXIT_USAGE;
    }
    if (l.ref == AGAINST_GL && !sl_gl_available()) {
        fprintf(stderr, "scanlit compare: OpenGL reference not built (install libosmesa6-dev and rebuild)\n");
        return EXIT_BAD_INPUT;
    }
    if ((rc = cli_load_scene(&s, pos[0], &o)) == 0)
        rc = run_compare(&s, &l);
    sl_scene_release(&s);
    return rc;
}
