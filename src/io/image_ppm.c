/* image_ppm.c — binary PPM (P6) files, format dispatch and atomic writes.
 *
 * Every image writer goes through sl_image_write_atomic(): the bytes go to
 * "<path>.tmp.<pid>" beside the target, which is flushed, closed and only
 * then renamed over the target.  Any failure removes the temporary and
 * leaves an existing target as it was.
 *
 * The P6 reader takes what netpbm writes: "P6", width, height and maxval
 * separated by whitespace, '#' comments anywhere whitespace may be, one
 * whitespace byte, then width*height*3 bytes.  Only maxval 255 is accepted,
 * sides from 1 to SL_IMAGE_MAX_SIDE, and the pixel data must be complete.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "scanlit/image.h"

#define SL_IMAGE_MAX_SIDE 16384

/* Shared with image_png.c: writes the body of one image file. */
typedef int (*sl_image_body_fn)(FILE *f, const char *path, int width, int height,
                                const uint8_t *rgb, sl_error *err);
int sl_image_write_atomic(const char *path, int width, int height, const uint8_t *rgb,
                          sl_image_body_fn body, sl_error *err);

int sl_path_has_ext(const char *path, const char *ext)
{
    size_t n, e, i;
    if (!path || !ext)
        return 0;
    n = strlen(path);
    e = strlen(ext);
    if (e == 0 || n < e)
        return 0;
    for (i = 0; i < e; i++)
        if (tolower((unsigned char)path[n - e + i]) != tolower((unsigned char)ext[i]))
            return 0;
    return 1;
}

static int check_args(const char *path, int width, int height, const uint8_t *rgb, sl_error *err)
{
    if (!path || !path[0])
        return sl_error_set(err, "", 0, "no image path given");
    if (width < 1 || height < 1 || width > SL_IMAGE_MAX_SIDE || height > SL_IMAGE_MAX_SIDE)
        return sl_error_set(err, path, 0, "image size %dx%d is outside 1..%d", width, height,
                            SL_IMAGE_MAX_SIDE);
    if (!rgb)
        return sl_error_set(err, path, 0, "no pixels to write");
    return SL_OK;
}

int sl_image_temp_name(const char *path, int attempt, char *buf, size_t size)
{
    if (attempt == 0)
        return snprintf(buf, size, "%s.tmp.%ld", path, (long)getpid());
    return snprintf(buf, size, "%s.tmp.%ld.%d", path, (long)getpid(), attempt);
}

/* Opens a fresh temporary file beside path (never an existing one). */
static FILE *open_temp(const char *path, char *tmp, size_t size, sl_error *err)
{
    int attempt;
    for (attempt = 0; attempt < 100; attempt++) {
        int fd, n = sl_image_temp_name(path, attempt, tmp, size);
        if (n < 0 || (size_t)n >= size) {
            sl_error_set(err, path, 0, "path too long");
            return NULL;
        }
        fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd >= 0) {
            FILE *f = fdopen(fd, "wb");
            if (!f) {
                sl_error_set(err, path, 0, "cannot write: %s", strerror(errno));
                close(fd);
                remove(tmp);
            }
            return f;
        }
        if (errno != EEXIST) {
            sl_error_set(err, path, 0, "cannot write: %s", strerror(errno));
            return NULL;
        }
    }
    sl_error_set(err, path, 0, "cannot write: no free temporary name");
    return NULL;
}

/* Flushes what a writer put in f: a failed or earlier-failed write is an error. */
static int flush(FILE *f, const char *path, sl_error *err)
{
    if (fflush(f) != 0 || ferror(f))
        return sl_error_set(err, path, 0, "write failed: %s", strerror(errno));
    return SL_OK;
}

int sl_image_write_atomic(const char *path, int width, int height, const uint8_t *rgb,
                          sl_image_body_fn body, sl_error *err)
{
    char tmp[4096 + 64];
    FILE *f;
    int rc, closed;
    if (check_args(path, width, height, rgb, err) != SL_OK)
        return SL_FAIL;
    f = open_temp(path, tmp, sizeof tmp, err);
    if (!f)
        return SL_FAIL;
    rc = body(f, path, width, height, rgb, err);
    if (rc == SL_OK)
        rc = flush(f, path, err);
    closed = fclose(f);
    if (rc == SL_OK && closed != 0)
        rc = sl_error_set(err, path, 0, "write failed: %s", strerror(errno));
    if (rc == SL_OK && rename(tmp, path) != 0)
        rc = sl_error_set(err, path, 0, "cannot replace file: %s", strerror(errno));
    if (rc != SL_OK)
        remove(tmp);
    return rc;
}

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
    if (check_args(name, width, height, rgb, err) != SL_OK)
        return SL_FAIL;
    if (!f)
        return sl_error_set(err, name, 0, "no stream to write to");
    if (ppm_body(f, name, width, height, rgb, err) != SL_OK)
        return SL_FAIL;
    return flush(f, name, err);
}

int sl_image_write_ppm(const char *path, int width, int height, const uint8_t *rgb, sl_error *err)
{
    return sl_image_write_atomic(path, width, height, rgb, ppm_body, err);
}

int sl_image_write(const char *path, int width, int height, const uint8_t *rgb, sl_error *err)
{
    if (sl_path_has_ext(path, ".png"))
        return sl_image_write_png(path, width, height, rgb, err);
    if (sl_path_has_ext(path, ".ppm"))
        return sl_image_write_ppm(path, width, height, rgb, err);
    return sl_error_set(err, path ? path : "", 0,
                        "unknown image format (the name must end in .png or .ppm)");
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
    if (w < 1 || h < 1 || w > SL_IMAGE_MAX_SIDE || h > SL_IMAGE_MAX_SIDE)
        return sl_error_set(err, path, 0, "PPM size %ldx%ld is outside 1..%d", w, h,
                            SL_IMAGE_MAX_SIDE);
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

int sl_image_read(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err)
{
    static const unsigned char png_sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    unsigned char head[8];
    size_t n;
    FILE *f;
    if (!path || !width || !height || !rgb)
        return sl_error_set(err, path ? path : "", 0, "invalid argument");
    *rgb = NULL;
    f = fopen(path, "rb");
    if (!f)
        return sl_error_set(err, path, 0, "cannot open: %s", strerror(errno));
    n = fread(head, 1, sizeof head, f);
    fclose(f);
    if (n == sizeof head && memcmp(head, png_sig, sizeof head) == 0)
        return sl_image_read_png(path, width, height, rgb, err);
    if (n >= 2 && head[0] == 'P' && head[1] == '6')
        return sl_image_read_ppm(path, width, height, rgb, err);
    return sl_error_set(err, path, 0, "not a PNG or binary PPM (P6) file");
}
