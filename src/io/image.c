/* image.c — image files by format, and the atomic writer every format uses.
 *
 * sl_image_write() picks the format from the extension and sl_image_read()
 * from the file's first bytes; the formats are image_ppm.c and image_png.c.
 * sl_image_write_atomic() (image_write.h) writes a format's bytes to a
 * fresh "<path>.tmp.<pid>" beside the target, flushes and closes it, and
 * only then renames it over the target; any failure removes the temporary
 * and leaves an existing target as it was.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include "scanlit/image.h"
#include "scanlit/render.h"
#include "image_write.h"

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

int sl_image_check_args(const char *path, int width, int height, const uint8_t *rgb,
                        sl_error *err)
{
    if (!path || !path[0])
        return sl_error_set(err, "", 0, "no image path given");
    if (width < 1 || height < 1 || width > SL_MAX_IMAGE_SIDE || height > SL_MAX_IMAGE_SIDE)
        return sl_error_set(err, path, 0, "image size %dx%d is outside 1..%d", width, height,
                            SL_MAX_IMAGE_SIDE);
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

int sl_image_flush(FILE *f, const char *path, sl_error *err)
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
    if (sl_image_check_args(path, width, height, rgb, err) != SL_OK)
        return SL_FAIL;
    f = open_temp(path, tmp, sizeof tmp, err);
    if (!f)
        return SL_FAIL;
    rc = body(f, path, width, height, rgb, err);
    if (rc == SL_OK)
        rc = sl_image_flush(f, path, err);
    closed = fclose(f);
    if (rc == SL_OK && closed != 0)
        rc = sl_error_set(err, path, 0, "write failed: %s", strerror(errno));
    if (rc == SL_OK && rename(tmp, path) != 0)
        rc = sl_error_set(err, path, 0, "cannot replace file: %s", strerror(errno));
    if (rc != SL_OK)
        remove(tmp);
    return rc;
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
