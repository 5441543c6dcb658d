/* cli.h — shared pieces of the scanlit command-line tool (internal).
 *
 * Exit status: 0 success, 1 bad input (a "FILE:LINE: message" line on
 * stderr), 2 usage error.
 */
#ifndef SCANLIT_CLI_H
#define SCANLIT_CLI_H

#include "scanlit/scanlit.h"

#define EXIT_BAD_INPUT 1
#define EXIT_USAGE 2

/* Render options every subcommand that renders accepts; each field is
 * "not given" until an option sets it, so the scene file's own settings
 * stand unless the command line overrides them. */
typedef struct cli_render_opts {
    int width, height;          /* 0: from the scene */
    int shading, specular, viewer, interp, lighting, cull, two_sided, sep_spec; /* -1: scene's */
    int filter;                   /* -1: scene's */
    int tess;                   /* -2: scene's; 0: auto; N */
    float tess_error;           /* auto:E: E; 0 for plain auto */
    int threads;                /* 0: the processors */
    int simd;                   /* -1: SCANLIT_SIMD, else the best; SL_SIMD_* */
    int view;                   /* --view for an OBJ file (sl_view); -1: front */
} cli_render_opts;
/* The names of SL_SIMD_SCALAR, _SSE2, _AVX2 (NULL-ended). */
extern const char *const cli_simd_names[];

void cli_render_opts_init(cli_render_opts *o);
/* Tries argv[*i] (and its value) as a render option.  Returns 1 if it was
 * one (advancing *i past its value), 0 if not, -1 on a bad value (after
 * printing a usage message). */
int cli_parse_render_opt(cli_render_opts *o, int argc, char **argv, int *i);
/* "scanlit CMD: unexpected argument 'ARG'" on stderr, naming the option
 * ARG stands for when it is a render option spelt with '_' for '-'. */
void cli_unexpected(const char *cmd, const char *arg);
/* *out = the index of val in the NULL-ended names: 1; or -1 after naming
 * the values on stderr. */
int cli_pick(const char *opt, const char *val, const char *const *names, int *out);
/* The name a scene read from standard input (SCENE "-") has in messages;
 * the files it names are found from the current folder. */
#define CLI_STDIN_NAME "<stdin>"
/* render_scene.c: reads SCENE into s: a scene file ("-": standard input),
 * or an OBJ file (by its extension) with the scene sl_scene_from_obj makes
 * around it, seen from `view` (sl_view; -1: front; a scene file ignores
 * it).  The OBJ's warnings go to *warn.  SL_OK, or SL_FAIL with *err set. */
int cli_read_scene(sl_scene *s, const char *path, int view, sl_warnings *warn, sl_error *err);
/* The vector loops: requested (--simd; -1: none), else SCANLIT_SIMD, else
 * -1 (the best there is); 0, with the message printed, when the value is
 * unknown or the build or processor lacks it (a usage error). */
int cli_pick_simd(int requested, int *level);
/* The warnings, each as one "FILE:LINE: warning: ..." line on stderr. */
void cli_print_warnings(const sl_warnings *w);
/* render_scene.c: loads ("-": from standard input), overrides and builds the scene;
 * prints the error and returns the exit status on failure, 0 on success. */
int cli_load_scene(sl_scene *s, const char *path, const cli_render_opts *o);
/* Renders a built scene with scanlit into a malloc'd RGB888 buffer, with
 * the threads cli_load_scene was given (--threads; default: the
 * processors). */
int cli_render_scanlit(const sl_scene *s, uint8_t **rgb, sl_render_stats *stats);
/* The same, and the coverage mask (1 where a fragment was written). */
int cli_render_scanlit_masked(const sl_scene *s, uint8_t **rgb, uint8_t *mask);
void cli_print_error(const sl_error *e);
/* staged.c: a run's images written all or none.  cli_stage_image writes
 * one under a pending name (removed on SIGINT, SIGTERM, SIGHUP);
 * cli_stage_commit renames them all to their names; cli_stage_abort
 * removes them.  Each prints its error and returns 0 or the exit status;
 * a failed cli_stage_image has aborted the others already. */
int cli_stage_image(const char *path, int width, int height, const uint8_t *rgb);
int cli_stage_commit(void);
void cli_stage_abort(void);
/* CLOCK_MONOTONIC in milliseconds. */
double cli_now_ms(void);
/* The file name of path without its folder and extension
 * ("models/sphere.scene" -> "sphere"), into buf. */
void cli_base_name(const char *path, char *buf, size_t size);
extern const char *cli_render_opts_help;
/* Usage messages begin "scanlit CMD: " ("scanlit: " before a command is
 * known); cli_command is that prefix, "scanlit render" etc., set by main. */
extern const char *cli_command;
/* heatmap.c: the difference heat map of a and b (masks may be NULL: every
 * pixel covered) amplified amplify times, with its legend strip under it,
 * written to path; prints its error and returns 0 or the exit status. */
int cli_write_heatmap(const char *path, int width, int height, const uint8_t *a,
                      const uint8_t *mask_a, const uint8_t *b, const uint8_t *mask_b,
                      int amplify);
/* The amplification `compare --diff` uses without --amplify: a 1-LSB
 * difference maps to 32 of 255 on the ramp, a mid blue; 8 LSB is white. */
#define CLI_DEFAULT_AMPLIFY 32

int cmd_render(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_bench(int argc, char **argv);

#endif
