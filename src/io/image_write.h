/* image_write.h — what the image writers share (internal to src/io).
 *
 * image.c holds the atomic writer; image_ppm.c and image_png.c each give
 * it a body function that writes one format's bytes to an open stream.
 * The writer checks the arguments (a path, sides 1..SL_MAX_IMAGE_SIDE,
 * pixels), writes to "<path>.tmp.<pid>" beside the target, flushes,
 * closes and renames it over the target; any failure removes the
 * temporary and leaves an existing target as it was.
 */
#ifndef SCANLIT_IMAGE_WRITE_H
#define SCANLIT_IMAGE_WRITE_H

#include <stdint.h>
#include <stdio.h>
#include "scanlit/error.h"

/* Writes the body of one image file to f; path names it in errors. */
typedef int (*sl_image_body_fn)(FILE *f, const char *path, int width, int height,
                                const uint8_t *rgb, sl_error *err);

/* body's bytes into path, all or nothing. */
int sl_image_write_atomic(const char *path, int width, int height, const uint8_t *rgb,
                          sl_image_body_fn body, sl_error *err);
/* SL_OK when there is a path, sides in 1..SL_MAX_IMAGE_SIDE and pixels. */
int sl_image_check_args(const char *path, int width, int height, const uint8_t *rgb,
                        sl_error *err);
/* Flushes what a writer put in f: a failed or earlier-failed write is an error. */
int sl_image_flush(FILE *f, const char *path, sl_error *err);

#endif
