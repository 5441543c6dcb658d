/* compare_cmd.c — `scanlit compare SCENE [render options] [--against
 * gl|truth|mesh] [--diff DIFF.png] [--max-mismatch P] [--min-within1 P]
 * [--max-diff N]`: scanlit against a reference.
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
               "Renders SCENE with scanlit and with OpenGL (OSMesa) and prints\n"
               "  coverage_mismatch=<px> (<%%>) exact=<%%> within1=<%%> max=<LSB> rmse=<LSB>\n"
               "over the pixels both cover.  Options: the render options\n%s"
               "  --against gl|truth|mesh     the reference: OpenGL (default), the analytic\n"
               "                              truth (exact surfaces; procedural objects only)\n"
               "                              or the mesh truth (the same triangles, in double)\n"
               "  --diff DIFF.png             write the difference heat map (x16; magenta:\n"
               "                              covered by one renderer only)\n"
               "  --max-mismatch P            fail if more than P%% of pixels differ in coverage\n"
               "  --min-within1 P             fail if fewer than P%% of channels are within 1 LSB\n"
               "  --max-diff N                fail if any channel differs by more than N\n"
               "Exit status 1 when a tolerance is exceeded.\n",
            cli_render_opts_help);
}

typedef enum against { AGAINST_GL, AGAINST_TRUTH, AGAINST_MESH } against;

typedef struct limits {
    const char *diff;
    double max_mismatch, min_within1;
    int max_diff;
    against ref;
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
        strcmp(opt, "--max-diff") && strcmp(opt, "--against"))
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
                return 1;
            }
        fprintf(stderr, "scanlit compare: --against: '%s' is not gl, truth or mesh\n", argv[*i]);
        return -1;
    }
    if (!parse_number(opt, argv[*i], &v))
        return -1;
    if (strcmp(opt, "--max-diff") && v > 100.0) {
        fprintf(stderr, "scanlit compare: %s: '%s' is not a percentage 0..100\n", opt, argv[*i]);
        return -1;
    }
    if (!strcmp(opt, "--max-mismatch")) l->max_mismatch = v;
    else if (!strcmp(opt, "--min-within1")) l->min_within1 = v;
    else l->max_diff = (int)v;
    return 1;
}

static int write_diff(const char *path, const sl_scene *s, const uint8_t *a, const uint8_t *ma,
                      const uint8_t *b, const uint8_t *mb)
{
    size_t n = (size_t)s->width * (size_t)s->height;
    uint8_t *heat = malloc(n * 3);
    sl_error err;
    int rc = 0;
    if (!heat ||
        sl_metrics_heatmap(s->width, s->height, a, ma, b, mb, NULL, 16, heat, &err) != SL_OK ||
        sl_image_write(path, s->width, s->height, heat, &err) != SL_OK) {
        if (heat)
            cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    }
    free(heat);
    return rc;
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
            rc = write_diff(l->diff, s, a, ma, b, mb);
    }
    if (!rc && (m.coverage_mismatch_pct > l->max_mismatch || m.within1_pct < l->min_within1 ||
                m.max_abs > l->max_diff)) {
        fprintf(stderr, "%s: outside tolerance (max-mismatch %g%%, min-within1 %g%%, max-diff %d)\n",
                s->path, l->max_mismatch, l->min_within1, l->max_diff);
        rc = EXIT_BAD_INPUT;
    }
    free(a); free(ma); free(b); free(mb);
    return rc;
}

int cmd_compare(int argc, char **argv)
{
    cli_render_opts o;
    limits l = {NULL, 100.0, 0.0, 255, AGAINST_GL};
    const char *scene_path = NULL;
    sl_scene s;
    int i, rc;
    cli_render_opts_init(&o);
    for (i = 1; i < argc; i++) {
        int r;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            compare_usage(stdout);
            return 0;
        }
        r = cli_parse_render_opt(&o, argc, argv, &i);
        if (r == 0)
            r = parse_limit(&l, argc, argv, &i);
        if (r < 0)
            return EXIT_USAGE;
        if (r == 1)
            continue;
        if ((argv[i][0] == '-' && argv[i][1]) || scene_path) {
            cli_unexpected("compare", argv[i]);
            compare_usage(stderr);
            return EXIT_USAGE;
        }
        scene_path = argv[i];
    }
    if (!scene_path) {
        compare_usage(stderr);
        return EXIT_USAGE;
    }
    if (l.ref == AGAINST_GL && !sl_gl_available()) {
        fprintf(stderr, "scanlit compare: OpenGL reference not built (install libosmesa6-dev and rebuild)\n");
        return EXIT_BAD_INPUT;
    }
    if ((rc = cli_load_scene(&s, scene_path, &o)) == 0)
        rc = run_compare(&s, &l);
    sl_scene_release(&s);
    return rc;
}
