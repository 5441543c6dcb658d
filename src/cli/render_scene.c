/* render_scene.c — the scene a subcommand works on: loaded from a scene
 * file or standard input, or made around an OBJ file, the command line's options laid over the file's
 * settings, built, and rendered with scanlit into a malloc'd image (with
 * its depth buffer and per-vertex scratch allocated for the one frame).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

/* The threads renders draw with: --threads, else the processors; the
 * pool is made at the first render and kept to the end. */
static int threads_wanted;
static sl_jobs pool_jobs;
static sl_thread_pool *pool;
static int pool_made;

static void stop_pool(void)
{
    sl_jobs_stop(pool);
}

static const sl_jobs *render_jobs(void)
{
    if (!pool_made) {
        pool = sl_jobs_start(&pool_jobs, threads_wanted > 0 ? threads_wanted : sl_cpu_count());
        pool_made = 1;
        if (pool)
            atexit(stop_pool);
    }
    return pool ? &pool_jobs : NULL;
}

static void apply(const cli_render_opts *o, sl_scene *s)
{
    if (o->threads) threads_wanted = o->threads;
    if (o->width) { s->width = o->width; s->height = o->height; }
    if (o->shading >= 0) s->opts.shading = (sl_shading)o->shading;
    if (o->specular >= 0) s->opts.specular = (sl_specular_form)o->specular;
    if (o->viewer >= 0) s->opts.viewer = (sl_viewer)o->viewer;
    if (o->interp >= 0) s->opts.interp = (sl_interp)o->interp;
    if (o->filter >= 0) s->opts.filter = o->filter;
    if (o->lighting >= 0) s->opts.lighting = (sl_lighting_model)o->lighting;
    if (o->cull >= 0) s->opts.cull_back = o->cull;
    if (o->two_sided >= 0) s->opts.two_sided = o->two_sided;
    if (o->sep_spec >= 0) s->opts.separate_specular = o->sep_spec;
    if (o->tess >= -1) s->tess_override = o->tess;
    if (o->tess == 0) s->tess_error = o->tess_error;
}

int cli_pick_simd(int requested, int *level)
{
    const char *env = getenv("SCANLIT_SIMD"), *what = "--simd";
    int best = sl_simd_best(), k;
    *level = requested;
    if (*level < 0 && env && *env) {
        what = "SCANLIT_SIMD";
        for (k = 0; cli_simd_names[k] && strcmp(cli_simd_names[k], env); k++)
            ;
        if (!cli_simd_names[k]) {
            fprintf(stderr, "%s: SCANLIT_SIMD: unknown value '%s' (one of: scalar sse2 avx2 avx512)\n",
                    cli_command, env);
            return 0;
        }
        *level = k;
    }
    if (*level > best) {
        fprintf(stderr, "%s: %s %s: this build or processor has no %s (the best here: %s)\n",
                cli_command, what, cli_simd_names[*level], cli_simd_names[*level], cli_simd_names[best]);
        return 0;
    }
    return 1;
}

int cli_read_scene(sl_scene *s, const char *path, int view, sl_warnings *warn, sl_error *err)
{
    const char *cones = getenv("SCANLIT_CONES");
    int rc;
    if (sl_path_is_obj(path)) {
        rc = sl_scene_from_obj(s, path, view < 0 ? SL_VIEW_FRONT : (sl_view)view, warn, err);
    } else {
        sl_scene_init(s);
        rc = !strcmp(path, "-") ? sl_scene_load_stream(s, stdin, CLI_STDIN_NAME, err) : sl_scene_load(s, path, err);
    }
    /* SCANLIT_CONES=off: meshes built from here on without their groups'
     * cones (the same bytes, for timing them against each other) */
    if (cones && !strcmp(cones, "off"))
        s->cones = 0;
    return rc;
}

void cli_print_warnings(const sl_warnings *w)
{
    int i;
    for (i = 0; i < w->count; i++)
        cli_print_error(&w->item[i]);
    if (w->dropped > 0)
        fprintf(stderr, "%s: warning: %d more warning%s not shown\n", cli_command, w->dropped,
                w->dropped == 1 ? "" : "s");
}

int cli_load_scene(sl_scene *s, const char *path, const cli_render_opts *o)
{
    sl_error err;
    sl_warnings warn;
    int obj = sl_path_is_obj(path), simd;
    if (!cli_pick_simd(o->simd, &simd))
        return EXIT_USAGE;
    sl_warnings_clear(&warn);
    if (o->view >= 0 && !obj) {
        sl_scene_init(s);
        fprintf(stderr, "%s: --view is for an OBJ file; %s has a camera of its own\n", cli_command, path);
        return EXIT_USAGE;
    }
    if (cli_read_scene(s, path, o->view, &warn, &err) != SL_OK) {
        cli_print_warnings(&warn);
        cli_print_error(&err);
        return EXIT_BAD_INPUT;
    }
    apply(o, s);
    s->simd = simd;
    s->jobs = render_jobs();
    /* an OBJ's warnings were told as it was framed; its second reading is silent */
    if (sl_scene_build_warn(s, obj ? NULL : &warn, &err) != SL_OK) {
        cli_print_warnings(&warn);
        cli_print_error(&err);
        return EXIT_BAD_INPUT;
    }
    cli_print_warnings(&warn);
    if (sl_scene_precision_warning(s, &err))
        cli_print_error(&err);
    return 0;
}

static int render_into(const sl_scene *s, uint8_t **rgb, uint8_t *mask, sl_render_stats *stats);

int cli_render_scanlit(const sl_scene *s, uint8_t **rgb, sl_render_stats *stats)
{
    return render_into(s, rgb, NULL, stats);
}

int cli_render_scanlit_masked(const sl_scene *s, uint8_t **rgb, uint8_t *mask)
{
    return render_into(s, rgb, mask, NULL);
}

/* Coverage: depth starts at 1 and every written fragment has z < 1. */
static int render_into(const sl_scene *s, uint8_t **rgb, uint8_t *mask, sl_render_stats *stats)
{
    size_t n = (size_t)s->width * (size_t)s->height, i;
    size_t scratch_bytes = sl_scene_scratch_bytes(s);
    float *depth = malloc(n * sizeof *depth);
    void *scratch = scratch_bytes ? malloc(scratch_bytes) : NULL;
    sl_framebuffer fb;
    sl_error err;
    int rc = 0;
    *rgb = malloc(n * 3);
    if (!*rgb || !depth || (scratch_bytes && !scratch)) {
        fprintf(stderr, "%s: out of memory for a %dx%d frame (image, depth and %lu bytes of "
                "per-vertex scratch)\n", s->path, s->width, s->height, (unsigned long)scratch_bytes);
        rc = EXIT_BAD_INPUT;
    } else {
        sl_framebuffer_init(&fb, s->width, s->height, *rgb, depth);
        if (sl_scene_render(s, &fb, scratch, scratch_bytes, stats, &err) != SL_OK) {
            cli_print_error(&err);
            rc = EXIT_BAD_INPUT;
        }
        for (i = 0; mask && i < n; i++)
            mask[i] = depth[i] < 1.0f;
    }
    free(depth);
    free(scratch);
    if (rc) {
        free(*rgb);
        *rgb = NULL;
    }
    return rc;
}
