/* probe_cmd.c — `scanlit probe SCENE X Y [render options]`.
 *
 * Prints, for pixel (X, Y) (row 0 at the top), every step of the
 * computation for the scene's method (or --shading's): the triangle hit, its
 * window coordinates and weights, the interpolated normal before and after
 * normalization, L, V, R or H, each term of the illumination equation per
 * light, the clamped sum and the 8-bit value; then the pixel under flat,
 * Gouraud and Phong beside what `scanlit render` writes there, and the
 * ground truth.  Exit status as every subcommand (cli.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "probe.h"

static void probe_usage(FILE *f)
{
    fprintf(f, "usage: scanlit probe SCENE X Y [options]\n"
               "Explains how pixel (X, Y) (row 0 at the top) of SCENE is computed.\n%s",
            cli_render_opts_help);
}

static int parse_coord(const char *s, long *v)
{
    char *end;
    *v = strtol(s, &end, 10);
    return end != s && !*end;
}

/* SCENE X Y all there and X, Y whole numbers; else says what is wrong. */
static int positionals_ok(const char *const *pos, int npos, long *x, long *y)
{
    static const char *const missing[] = {"SCENE, X and Y", "X and Y", "Y"};
    if (npos < 3) {
        fprintf(stderr, "scanlit probe: missing %s (the pixel is SCENE X Y)\n", missing[npos]);
        return 0;
    }
    if (!parse_coord(pos[1], x)) {
        fprintf(stderr, "scanlit probe: X: '%s' is not a whole number\n", pos[1]);
        return 0;
    }
    if (!parse_coord(pos[2], y)) {
        fprintf(stderr, "scanlit probe: Y: '%s' is not a whole number\n", pos[2]);
        return 0;
    }
    return 1;
}

/* The scene rebuilt for `mode` and probed. */
static int probe_mode(sl_scene *s, sl_shading mode, int x, int y, probe_ctx *c)
{
    sl_error err;
    s->opts.shading = mode;
    if (sl_scene_build(s, &err) != SL_OK) {
        cli_print_error(&err);
        return EXIT_BAD_INPUT;
    }
    return probe_run(c, s, x, y);
}

/* Probes each method, then the scene's own with every step printed. */
static int probe_all(sl_scene *s, int x, int y)
{
    sl_shading chosen = s->opts.shading;
    probe_row rows[PROBE_METHODS + 1];
    int m, n = 0, rc = 0;
    probe_ctx *c = malloc(sizeof *c);
    if (!c) {
        fprintf(stderr, "%s: out of memory\n", s->path);
        return EXIT_BAD_INPUT;
    }
    for (m = 0; m <= PROBE_METHODS && !rc; m++) {
        sl_shading mode = m < PROBE_METHODS ? (sl_shading)m : chosen;
        if (m == PROBE_METHODS && (int)chosen < PROBE_METHODS)
            break;
        rc = probe_mode(s, mode, x, y, c);
        if (!rc)
            probe_row_of(c, &rows[n++]);
        probe_release(c);
    }
    if (!rc)
        rc = probe_mode(s, chosen, x, y, c);
    if (!rc)
        probe_print(c, rows, n);
    probe_release(c);
    free(c);
    return rc;
}

int cmd_probe(int argc, char **argv)
{
    cli_render_opts o;
    const char *pos[3];
    long x = 0, y = 0;
    int i, npos = 0, rc;
    sl_scene s;
    cli_render_opts_init(&o);
    for (i = 1; i < argc; i++) {
        int r;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            probe_usage(stdout);
            return 0;
        }
        r = cli_parse_render_opt(&o, argc, argv, &i);
        if (r < 0)
            return EXIT_USAGE;
        if (r == 1)
            continue;
        if ((argv[i][0] == '-' && argv[i][1] && npos == 0) || npos == 3) {
            cli_unexpected("probe", argv[i]);
            probe_usage(stderr);
            return EXIT_USAGE;
        }
        pos[npos++] = argv[i];
    }
    if (!positionals_ok(pos, npos, &x, &y)) {
        fprintf(stderr, "usage: scanlit probe SCENE X Y [options] (scanlit probe --help)\n");
        return EXIT_USAGE;
    }
    if ((rc = cli_load_scene(&s, pos[0], &o)) != 0) {
        sl_scene_release(&s);
        return rc;
    }
    if (x < 0 || y < 0 || x >= s.width || y >= s.height) {
        fprintf(stderr, "scanlit probe: pixel (%ld, %ld) is outside the %dx%d image\n", x, y,
                s.width, s.height);
        rc = EXIT_USAGE;
    } else {
        rc = probe_all(&s, (int)x, (int)y);
    }
    sl_scene_release(&s);
    return rc;
}
