/* options.c — the render options every rendering subcommand takes (parsed
 * into a cli_render_opts, and their --help text), and the small helpers
 * the subcommands share: the clock, a file's base name, printing an error.
 * Loading and rendering the scene with these options: render_scene.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "cli.h"

/* The value of macro m as a string literal. */
#define STR_(m) #m
#define STR(m) STR_(m)

const char *cli_render_opts_help =
    "  --size WxH                  image size (1.." STR(SL_MAX_IMAGE_SIDE) " per side)\n"
    "  --shading METHOD            flat, gouraud, phong, phong-fast, bishop-weimer,\n"
    "                              adaptive (README: Shading methods)\n"
    "  --specular reflect|halfway  (R.V)^n or (N.H)^n\n"
    "  --viewer local|infinite     V = normalize(-P) or (0,0,1)\n"
    "  --tess N|auto|auto:E        procedural tessellation (sphere: N stacks x 2N\n"
    "                              slices; auto: refined to error E, 8-bit steps)\n"
    "  --interp perspective|affine attribute interpolation\n"
    "  --lighting textbook|gl      lecture-notes equation or OpenGL fixed function\n"
    "  --cull back|none            back-face culling\n"
    "  --two-sided on|off          light back faces with -N and the back material\n"
    "  --separate-specular on|off  GL_SEPARATE_SPECULAR_COLOR\n"
    "  --filter trilinear|bilinear|nearest\n"
    "                              texture filtering (default trilinear: mipmapped)\n"
    "  --threads N                 draw with N threads (default: the processors;\n"
    "                              the same image for every N)\n"
    "  --simd scalar|sse2|avx2|avx512\n"
    "                              the vector loops (default: SCANLIT_SIMD, else the\n"
    "                              best the processor has; the same image for each)\n"
    "  --view front|side|top|iso   for an OBJ file: the camera's direction\n"
    "                              (README: Rendering an OBJ file)\n";

const char *const cli_simd_names[] = {"scalar", "sse2", "avx2", "avx512", NULL};

void cli_render_opts_init(cli_render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->shading = o->specular = o->viewer = o->interp = o->lighting = -1;
    o->cull = o->two_sided = o->sep_spec = o->filter = -1;
    o->tess = -2;
    o->simd = -1;
    o->view = -1;
}

int cli_pick(const char *opt, const char *val, const char *const *names, int *out)
{
    int i;
    for (i = 0; names[i]; i++)
        if (strcmp(val, names[i]) == 0) {
            *out = i;
            return 1;
        }
    fprintf(stderr, "%s: %s: unknown value '%s' (one of:", cli_command, opt, val);
    for (i = 0; names[i]; i++)
        fprintf(stderr, " %s", names[i]);
    fprintf(stderr, ")\n");
    return -1;
}

static int parse_size(const char *val, int *w, int *h)
{
    char *end;
    long a = strtol(val, &end, 10), b;
    if (end == val || (*end != 'x' && *end != 'X'))
        return 0;
    val = end + 1;
    b = strtol(val, &end, 10);
    if (end == val || *end || a < 1 || b < 1 || a > SL_MAX_IMAGE_SIDE || b > SL_MAX_IMAGE_SIDE)
        return 0;
    *w = (int)a;
    *h = (int)b;
    return 1;
}

static int parse_tess(const char *val, int *tess, float *target)
{
    char *end;
    long n;
    *target = 0.0f;
    if (strcmp(val, "auto") == 0 || (!strncmp(val, "auto:", 5) && sl_tess_error_parse(val + 5, target))) {
        *tess = 0;
        return 1;
    }
    n = strtol(val, &end, 10);
    if (end == val || *end || n < 1 || n > SL_MAX_TESS) /* each shape checks its own least */
        return 0;
    *tess = (int)n;
    return 1;
}

static const char *const render_opt_names[] = {"--size", "--shading", "--specular", "--viewer",
    "--tess", "--interp", "--lighting", "--cull", "--two-sided", "--separate-specular",
    "--filter", "--threads", "--simd", "--view", NULL};

static int render_opt_known(const char *opt)
{
    int k;
    for (k = 0; render_opt_names[k]; k++)
        if (strcmp(opt, render_opt_names[k]) == 0)
            return 1;
    return 0;
}

void cli_unexpected(const char *cmd, const char *arg)
{
    /* a scene file spells two_sided and separate_specular with '_' */
    char alt[32];
    size_t i, n = strlen(arg);
    fprintf(stderr, "scanlit %s: unexpected argument '%s'", cmd, arg);
    if (n < sizeof alt && arg[0] == '-' && strchr(arg, '_')) {
        for (i = 0; i <= n; i++)
            alt[i] = arg[i] == '_' ? '-' : arg[i];
        if (render_opt_known(alt))
            fprintf(stderr, " (the option is spelt '%s')", alt);
    }
    fprintf(stderr, "\n");
}

int cli_parse_render_opt(cli_render_opts *o, int argc, char **argv, int *i)
{
    static const char *const specular[] = {"reflect", "halfway", NULL};
    static const char *const viewer[] = {"local", "infinite", NULL};
    static const char *const interp[] = {"perspective", "affine", NULL};
    static const char *const lighting[] = {"textbook", "gl", NULL};
    static const char *const cull[] = {"none", "back", NULL};
    static const char *const onoff[] = {"off", "on", NULL};
    static const char *const views[] = {"front", "side", "top", "iso", NULL};
    static const char *const filters[] = {"trilinear", "bilinear", "nearest", NULL};
    const char *opt = argv[*i], *val;
    int k;
    if (!render_opt_known(opt))
        return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: %s needs a value\n", cli_command, opt);
        return -1;
    }
    val = argv[*i + 1];
    if (!strcmp(opt, "--size")) {
        if (!parse_size(val, &o->width, &o->height)) {
            fprintf(stderr, "%s: --size: '%s' is not WxH with sides 1..%d\n", cli_command, val, SL_MAX_IMAGE_SIDE);
            return -1;
        }
    } else if (!strcmp(opt, "--tess")) {
        if (!parse_tess(val, &o->tess, &o->tess_error)) {
            fprintf(stderr, "%s: --tess: '%s' is not auto, auto:E (0 < E <= 255) or a whole "
                    "number 1..%d\n", cli_command, val, SL_MAX_TESS);
            return -1;
        }
    } else if (!strcmp(opt, "--threads")) {
        char *end;
        long n = strtol(val, &end, 10);
        if (end == val || *end || n < 1 || n > 256) {
            fprintf(stderr, "%s: --threads: '%s' is not a whole number 1..256\n", cli_command, val);
            return -1;
        }
        o->threads = (int)n;
    } else if (!strcmp(opt, "--shading")) {
        if ((o->shading = sl_shading_parse(val)) < 0) {
            fprintf(stderr, "%s: --shading: unknown method '%s' (one of:", cli_command, val);
            for (k = 0; k < sl_shading_count(); k++)
                fprintf(stderr, " %s", sl_shading_name((sl_shading)k));
            fprintf(stderr, ")\n");
            return -1;
        }
    }
    else if (!strcmp(opt, "--simd")) { if (cli_pick(opt, val, cli_simd_names, &o->simd) < 0) return -1; }
    else if (!strcmp(opt, "--view")) { if (cli_pick(opt, val, views, &o->view) < 0) return -1; }
    else if (!strcmp(opt, "--specular")) { if (cli_pick(opt, val, specular, &o->specular) < 0) return -1; }
    else if (!strcmp(opt, "--viewer")) { if (cli_pick(opt, val, viewer, &o->viewer) < 0) return -1; }
    else if (!strcmp(opt, "--interp")) { if (cli_pick(opt, val, interp, &o->interp) < 0) return -1; }
    else if (!strcmp(opt, "--lighting")) { if (cli_pick(opt, val, lighting, &o->lighting) < 0) return -1; }
    else if (!strcmp(opt, "--cull")) { if (cli_pick(opt, val, cull, &o->cull) < 0) return -1; }
    else if (!strcmp(opt, "--two-sided")) { if (cli_pick(opt, val, onoff, &o->two_sided) < 0) return -1; }
    else if (!strcmp(opt, "--separate-specular")) { if (cli_pick(opt, val, onoff, &o->sep_spec) < 0) return -1; }
    else if (!strcmp(opt, "--filter")) { if (cli_pick(opt, val, filters, &o->filter) < 0) return -1; }
    *i += 1;
    return 1;
}

double cli_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

void cli_base_name(const char *path, char *buf, size_t size)
{
    const char *base = strrchr(path, '/');
    const char *dot;
    size_t n;
    base = base ? base + 1 : path;
    dot = strrchr(base, '.');
    n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    snprintf(buf, size, "%.*s", (int)n, base);
}

/* The error line with control bytes (a terminal's escapes among them) as
 * \xNN: file names come from scene files too. */
void cli_print_error(const sl_error *e)
{
    char buf[600];
    const char *c;
    sl_error_format(e, buf, sizeof buf);
    for (c = buf; *c; c++) {
        unsigned char b = (unsigned char)*c;
        if (b < 0x20 || b == 0x7f)
            fprintf(stderr, "\\x%02x", b);
        else
            fputc(b, stderr);
    }
    fputc('\n', stderr);
}
