/* terms.h — `scanlit render --terms PREFIX` (internal to the CLI).
 *
 * Beside the rendered image, five images of the same view and method:
 *   PREFIX_ambient   Ke + Ka*Ig + sum Ka*Ia   (the constant part)
 *   PREFIX_diffuse   sum Kd*IL*max(N.L,0)
 *   PREFIX_specular  sum Ks*Is*max(R.V,0)^n  (or (N.H)^n)
 *   PREFIX_normal    N*0.5 + 0.5, N the eye-space normal as lit
 *   PREFIX_depth     the depth buffer: nearest covered pixel white, the
 *                    farthest dark gray (64), linear in window z between;
 *                    uncovered pixels black
 * each term clamped to [0,1] and lit the way the method lights the colour
 * (per face, per vertex then interpolated, or per fragment).  The extension
 * is the output image's (.png or .ppm).
 */
#ifndef SCANLIT_TERMS_H
#define SCANLIT_TERMS_H

#include "cli.h"

/* Tries argv[*i] as `--terms PREFIX`: 1 if it was (advancing *i and setting
 * *prefix), 0 if not, -1 when the prefix is missing (after a message). */
int cli_parse_terms_opt(int argc, char **argv, int *i, const char **prefix);

/* Renders built scene s five times and writes the images; `output` is the
 * main image's path (it picks the extension).  Returns 0 or the exit
 * status, after printing the error. */
int cli_write_terms(const sl_scene *s, const char *prefix, const char *output);

extern const char *cli_terms_help;

#endif
