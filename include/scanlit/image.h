/* scanlit/image.h — writing and reading images.
 *
 * Pixels are 8-bit RGB, rows top first, tightly packed (3*width bytes a
 * row).  Writers pick the format from the extension (.ppm: binary P6,
 * always there; .png: libpng, when built with it) and write to a
 * temporary file beside the target, renamed over it only when complete,
 * so a failed write never leaves a partial or clobbered file.
 * Readers allocate *rgb with malloc; free() it.
 */
#ifndef SCANLIT_IMAGE_H
#define SCANLIT_IMAGE_H

#include <stdint.h>
#include <stdio.h>
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

int sl_image_write(const char *path, int width, int height, const uint8_t *rgb, sl_error *err);
int sl_image_write_ppm(const char *path, int width, int height, const uint8_t *rgb, sl_error *err);
int sl_image_write_png(const char *path, int width, int height, const uint8_t *rgb, sl_error *err);
/* A binary PPM written to the open stream f (standard output, a pipe),
 * called `name` in errors, then flushed.  Not atomic: a stream cannot be
 * taken back, so the caller writes only a finished image. */
int sl_image_write_ppm_stream(FILE *f, const char *name, int width, int height,
                              const uint8_t *rgb, sl_error *err);
int sl_image_read(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err);
int sl_image_read_ppm(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err);
int sl_image_read_png(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err);
int sl_png_available(void); /* 1 when built with libpng */
/* The temporary a writer writes path's bytes to at its `attempt`-th try:
 * "<path>.tmp.<pid>", then ".<attempt>" added while that name is taken;
 * into buf, returning what snprintf does.  For a caller that removes it
 * when interrupted. */
int sl_image_temp_name(const char *path, int attempt, char *buf, size_t size);
/* 1 if path ends in ext (case-insensitive), e.g. ".png" */
int sl_path_has_ext(const char *path, const char *ext);

#ifdef __cplusplus
}
#endif

#endif
