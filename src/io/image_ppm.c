/* image_ppm.c — binary PPM (P6) files: the writer (to a file, through the
 * atomic writer of image.c, or to an open stream) and the reader.
 *
 * The P6 reader takes what netpbm writes: "P6", width, height and maxval
 * separated by whitespace, '#' comments anywhere whitespace may be, one
 * whitespace byte, then width*height*3 bytes.  Only maxval 255 is accepted,
 * sides from 1 to SL_MAX_IMAGE_SIDE, and the pixel data must be complete.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/image.h"
#include "scanlit/render.h"
#include "image_write.h"

static int ppm_body(FILE *f, const char *path, int width, int height, const uint8_t *rgb,
                    sl_error *err)
{
    size_t row = (size_t)width * 3;
    int y;
    if (fprintf(f, "P6\n%d %d\n255\n", width, height) < 0)
        return sl_error_set(err, path, 0, "write failed: %s", strerror(errno));
    for (y = 0; y < height; y++)
        if (fwrite(rgb + (size_t)y * row, 1, row, f) != row)
            return sl_error_set(err, path, 0, "write failed: %s", strerror(errno));
    return SL_OK;
}

int sl_image_write_ppm_stream(FILE *f, const char *name, int width, int height,
                              const uint8_t *rgb, sl_error *err)
{
    if (sl_image_check_args(name, width, height, rgb, err) != SL_OK)
        return SL_FAIL;
    if (!f)
        return sl_error_set(err, name, 0, "no stream to write to");
    if (ppm_body(f, name, width, height, rgb, err) != SL_OK)
        return SL_FAIL;
    return sl_image_flush(f, name, err);
}

int sl_image_write_ppm(const char *path, int width, int height, const uint8_t *rgb, sl_error *err)
{
    return sl_image_write_atomic(path, width, height, rgb, ppm_body, err);
}

/* Skips whitespace and '#' comments; returns the next byte (or EOF). */
static int skip_space(FILE *f)
{
    int c = getc(f);
    for (;;) {
        if (c == '#') {
            while (c != EOF && c != '\n' && c != '\r')
                c = getc(f);
        } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
            c = getc(f);
        } else {
            return c;
        }
    }
}

/* One header number; *last gets the byte that ended it. */
static int header_number(FILE *f, long *out, int *last)
{
    int c = skip_space(f);
    long v = 0;
    if (c < '0' || c > '9')
        return SL_FAIL;
    while (c >= '0' && c <= '9') {
        if (v > 1000000)
            return SL_FAIL;
        v = v * 10 + (c - '0');
        c = getc(f);
    }
    *out = v;
    *last = c;
    return SL_OK;
}

static int ppm_header(FILE *f, const char *path, int *width, int *height, sl_error *err)
{
    long w, h, maxval;
    int last;
    if (getc(f) != 'P' || getc(f) != '6')
        return sl_error_set(err, path, 0, "not a binary PPM (P6) file");
    if (header_number(f, &w, &last) != SL_OK)
        return sl_error_set(err, path, 0, "malformed PPM header");
    ungetc(last, f); /* may open a comment */
    if (header_number(f, &h, &last) != SL_OK)
        return sl_error_set(err, path, 0, "malformed PPM header");
    ungetc(last, f);
    if (header_number(f, &maxval, &last) != SL_OK)
        return sl_error_set(err, path, 0, "malformed PPM header");
    if (last != ' ' && last != '\t' && last != '\n' && last != '\r')
        return sl_error_set(err, path, 0, "malformed PPM header");
    if (maxval != 255)
        return sl_error_set(err, path, 0, "PPM maxval %ld is not supported (only 255)", maxval);
    if (w < 1 || h < 1 || w > SL_MAX_IMAGE_SIDE || h > SL_MAX_IMAGE_SIDE)
        return sl_error_set(err, path, 0, "PPM size %ldx%ld is outside 1..%d", w, h,
                            SL_MAX_IMAGE_SIDE);
    *width = (int)w;
    *height = (int)h;
    return SL_OK;
}

int sl_image_read_ppm(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err)
{
    FILE *f;
    uint8_t *buf;
    size_t bytes;
    int w = 0, h = 0;
    if (!path || !width || !height || !rgb)
        return sl_error_set(err, path ? path : "", 0, "invalid argument");
    *rgb = NULL;
    f = fopen(path, "rb");
    if (!f)
        return sl_error_set(err, path, 0, "cannot open: %s", strerror(errno));
    if (ppm_header(f, path, &w, &h, err) != SL_OK) {
        fclose(f);
        return SL_FAIL;
    }
    bytes = (size_t)w * (size_t)h * 3;
    buf = malloc(bytes);
    if (!buf) {
        fclose(f);
        return sl_error_set(err, path, 0, "out of memory");
    }
    if (fread(buf, 1, bytes, f) != bytes) {
        free(buf);
        fclose(f);
        return sl_error_set(err, path, 0, "PPM pixel data is truncated");
    }
    fclose(f);
    *width = w;
    *height = h;
    *rgb = buf;
    return SL_OK;
}

