/* scanlit/metrics.h — how close one image is to another.
 *
 * Used by the tests, `scanlit compare` and `scanlit bench` to measure a
 * rendering against a reference (the analytic truth, the mesh truth or
 * OpenGL).  Images are RGB888, rows top first, 3*width bytes a row.
 *
 * Coverage: each image comes with a coverage mask (width*height bytes,
 * nonzero = the renderer covered the pixel).  A NULL mask means "derive it":
 * a pixel is covered when it differs from the background colour bg in any
 * channel; with bg NULL as well, every pixel counts as covered.
 *
 * Colour statistics are taken over the pixels both images cover, all three
 * channels of each; pixels covered by one image only are counted apart as
 * coverage mismatches.  Differences are in 8-bit units (LSB).
 *
 * Nothing here allocates: sl_metrics_compute reads its inputs only, and
 * sl_metrics_heatmap writes into a buffer the caller owns.
 */
#ifndef SCANLIT_METRICS_H
#define SCANLIT_METRICS_H

#include <stddef.h>
#include <stdint.h>
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* PSNR reported when the images agree exactly (RMSE = 0), in place of +inf. */
#define SL_PSNR_CAP 999.0

typedef struct sl_metrics {
    long pixels;                  /* width * height */
    long covered_both;            /* pixels both images cover */
    long coverage_mismatch;       /* pixels exactly one image covers */
    double coverage_mismatch_pct; /* 100 * coverage_mismatch / pixels */
    long channels;                /* 3 * covered_both */
    double exact_pct;             /* share of those channels equal, in % */
    double within1_pct;           /* share with |a - b| <= 1, in % */
    int max_abs;                  /* largest |a - b| over those channels */
    double rmse;                  /* sqrt(mean (a - b)^2) over those channels */
    double psnr;                  /* 20 log10(255 / rmse) dB; SL_PSNR_CAP if rmse = 0 */
} sl_metrics;

/* Compares a with b (width x height).  mask_a, mask_b and bg may be NULL
 * (see above).  With no pixel covered by both, the colour statistics are
 * those of a perfect match (exact = within1 = 100%, max = 0, rmse = 0,
 * psnr = SL_PSNR_CAP): read coverage_mismatch as well.  Fails on a NULL
 * image or a size outside 1..SL_MAX_IMAGE_SIDE (scanlit/render.h). */
int sl_metrics_compute(int width, int height, const uint8_t *a, const uint8_t *mask_a,
                       const uint8_t *b, const uint8_t *mask_b, const uint8_t bg[3],
                       sl_metrics *out, sl_error *err);

/* One line, no newline:
 *   coverage_mismatch=<pixels> (<pct>%) exact=<pct>% within1=<pct>% max=<LSB> rmse=<LSB>
 * percentages with 4 decimals, rmse with 3, e.g.
 *   coverage_mismatch=12 (0.0046%) exact=97.1234% within1=100.0000% max=1 rmse=0.170
 * Returns buf (truncated to size, always NUL-terminated when size > 0). */
const char *sl_metrics_format(const sl_metrics *m, char *buf, size_t size);

/* Heat-map colours. */
#define SL_HEAT_MISMATCH_R 255 /* covered by one image only: magenta */
#define SL_HEAT_MISMATCH_G 0
#define SL_HEAT_MISMATCH_B 255
#define SL_HEAT_EMPTY 48       /* covered by neither: dark gray (48,48,48) */

/* Error map into out (3*width*height bytes): per pixel d = max over the
 * channels of |a - b|, v = min(d * amplify, 255), mapped through the ramp
 * black (0) -> blue (64) -> green (128) -> yellow (192) -> white (255);
 * pixels one image covers in magenta, pixels neither covers dark gray.
 * amplify <= 0 picks 255 / (largest d over the pixels both cover), so the
 * worst pixel is white.  A pixel both cover is black exactly when d = 0
 * (any d >= 1 maps to v >= 1, which is not black). */
int sl_metrics_heatmap(int width, int height, const uint8_t *a, const uint8_t *mask_a,
                       const uint8_t *b, const uint8_t *mask_b, const uint8_t bg[3],
                       int amplify, uint8_t *out, sl_error *err);

/* The ramp itself: v in 0..255 to RGB. */
void sl_heat_color(int v, uint8_t rgb[3]);

#ifdef __cplusplus
}
#endif

#endif
