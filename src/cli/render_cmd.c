/* render_cmd.c — `scanlit render SCENE|FILE.obj [options]`. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "scanlit/reference.h"
#include "terms.h"

static void render_usage(FILE *f)
{
    fprintf(f, "usage: scanlit render SCENE|FILE.obj [options]\n"
               "Renders SCENE (- : read from standard input) to an image; options override\n"
               "the scene file.  FILE.obj is drawn in a scene made around it (--view).\n"
               "  -o OUT                      output image (.png or .ppm; - : PPM on standard\n"
               "                              output)\n%s"
               "  --renderer scanlit|gl       gl: render through the OpenGL reference\n"
               "  --stats                     print what the render did (triangles, fragments,\n"
               "                              time) on stderr\n%s"
               "Without -o the image is SCENE's name with .png (.ppm without libpng).\n",
            cli_render_opts_help, cli_terms_help);
}

/* "models/sphere.scene" -> "sphere.png" */
static void default_output(const char *scene, char *buf, size_t size)
{
    char base[256];
    cli_base_name(scene, base, sizeof base);
    snprintf(buf, size, "%s.%s", base, sl_png_available() ? "png" : "ppm");
}

/* The same scene through the OpenGL reference renderer. */
static int render_gl(const sl_scene *s, uint8_t **rgb)
{
    sl_error err;
    *rgb = malloc((size_t)s->width * (size_t)s->height * 3);
    if (!*rgb) {
        fprintf(stderr, "%s: out of memory for a %dx%d image\n", s->path, s->width, s->height);
        return EXIT_BAD_INPUT;
    }
    if (sl_gl_render(s, *rgb, NULL, NULL, 0, &err) != SL_OK) {
        cli_print_error(&err);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* The options only render has: -o OUT, --stats and --renderer scanlit|gl (compare
 * and probe write no image and have their own reference).  1 taken, 0 not
 * ours, -1 bad. */
static int parse_render_only(int argc, char **argv, int *i, const char **output, int *gl,
                             int *stats)
{
    static const char *const renderers[] = {"scanlit", "gl", NULL};
    const char *opt = argv[*i];
    if (!strcmp(opt, "--stats")) {
        *stats = 1;
        return 1;
    }
    if (strcmp(opt, "-o") && strcmp(opt, "--renderer"))
        return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "scanlit render: %s needs a value\n", opt);
        return -1;
    }
    *i += 1;
    if (!strcmp(opt, "-o")) {
        *output = argv[*i];
        return 1;
    }
    return cli_pick(opt, argv[*i], renderers, gl);
}

/* --stats: one line on stderr.  The time is the render's, its
 * framebuffer's allocation and first touch included. */
static void print_stats(const sl_scene *s, const sl_render_stats *st, double ms)
{
    fprintf(stderr, "%s: %dx%d, %s", s->path, s->width, s->height,
            st ? sl_shading_name(s->opts.shading) : "OpenGL reference");
    if (st)
        fprintf(stderr, ": %ld triangles in, %ld culled, %ld clipped, %ld drawn (%ld around no "
                "pixel centre); %ld fragments tested", st->triangles_in, st->triangles_culled,
                st->triangles_clipped, st->triangles_drawn, st->triangles_empty,
                st->fragments_tested);
    fprintf(stderr, "; %.3f ms\n", ms);
}

/* -o -: the image as a binary PPM on standard output.  SIGPIPE is
 * ignored, so a reader that goes away is a write error (and the staged
 * terms are removed), not a death. */
static int write_stdout(int width, int height, const uint8_t *rgb)
{
    sl_error err;
    signal(SIGPIPE, SIG_IGN);
    if (sl_image_write_ppm_stream(stdout, "standard output", width, height, rgb, &err) != SL_OK) {
        cli_print_error(&err);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

int cmd_render(int argc, char **argv)
{
    cli_render_opts o;
    const char *scene_path = NULL, *terms = NULL, *output = NULL;
    char outbuf[1024];
    sl_scene s;
    sl_render_stats stats;
    uint8_t *rgb = NULL;
    int i, rc, gl = 0, to_stdout, want_stats = 0;
    double t0;

    cli_render_opts_init(&o);
    for (i = 1; i < argc; i++) {
        int r;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            render_usage(stdout);
            return 0;
        }
        r = cli_parse_render_opt(&o, argc, argv, &i);
        if (r == 0)
            r = parse_render_only(argc, argv, &i, &output, &gl, &want_stats);
        if (r == 0)
            r = cli_parse_terms_opt(argc, argv, &i, &terms);
        if (r < 0)
            return EXIT_USAGE;
        if (r == 1)
            continue;
        if ((argv[i][0] == '-' && argv[i][1]) || scene_path) {
            cli_unexpected("render", argv[i]);
            render_usage(stderr);
            return EXIT_USAGE;
        }
        scene_path = argv[i];
    }
    if (!scene_path) {
        fprintf(stderr, "scanlit render: missing SCENE\n");
        render_usage(stderr);
        return EXIT_USAGE;
    }
    if (!output && !strcmp(scene_path, "-")) {
        fprintf(stderr, "scanlit render: a scene read from standard input needs -o OUT\n");
        return EXIT_USAGE;
    }
    if (!output) {
        default_output(scene_path, outbuf, sizeof outbuf);
        output = outbuf;
    }
    to_stdout = !strcmp(output, "-");
    if (to_stdout) {
        if (isatty(STDOUT_FILENO)) {
            fprintf(stderr, "scanlit render: -o -: standard output is a terminal; "
                            "redirect it, or give a file name\n");
            return EXIT_USAGE;
        }
    } else if (!sl_path_has_ext(output, ".png") && !sl_path_has_ext(output, ".ppm")) {
        fprintf(stderr, "scanlit render: %s: the output must end in .png or .ppm\n", output);
        return EXIT_USAGE;
    }
    if ((rc = cli_load_scene(&s, scene_path, &o)) != 0) {
        sl_scene_release(&s);
        return rc;
    }
    t0 = cli_now_ms();
    if (gl)
        rc = render_gl(&s, &rgb);
    else
        rc = cli_render_scanlit(&s, &rgb, &stats);
    if (!rc && want_stats)
        print_stats(&s, gl ? NULL : &stats, cli_now_ms() - t0);
    /* the image and its terms: all written, or none (standard output,
     * which cannot be taken back, is written last, once the terms are) */
    if (!rc && !to_stdout)
        rc = cli_stage_image(output, s.width, s.height, rgb);
    if (!rc && terms)
        rc = cli_write_terms(&s, terms, output);
    if (!rc && to_stdout)
        rc = write_stdout(s.width, s.height, rgb);
    if (!rc)
        rc = cli_stage_commit();
    else
        cli_stage_abort();
    free(rgb);
    sl_scene_release(&s);
    return rc;
}
