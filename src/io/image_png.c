/* image_png.c — PNG files through libpng (when built with SL_HAVE_PNG).
 *
 * The writer makes 8-bit RGB, non-interlaced PNGs through the atomic
 * writer of image.c.  The reader accepts any PNG libpng reads and
 * converts it to 8-bit RGB: palettes and grey are expanded, 16-bit samples
 * are reduced, alpha is dropped (not composited).  Sides are limited to
 * SL_MAX_IMAGE_SIDE.  libpng reports errors by longjmp: its messages are
 * kept in a context struct and warnings are discarded, since the library
 * never prints.  Without libpng every call fails with a message saying so.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include "scanlit/image.h"
#include "scanlit/render.h"
#include "image_write.h"

#if defined(SL_HAVE_PNG) && SL_HAVE_PNG

#include <png.h>

typedef struct png_ctx {
    char msg[200];
} png_ctx;

static void on_error(png_structp png, png_const_charp msg)
{
    png_ctx *ctx = (png_ctx *)png_get_error_ptr(png);
    if (ctx)
        snprintf(ctx->msg, sizeof ctx->msg, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

int sl_png_available(void)
{
    return 1;
}

static int png_body(FILE *f, const char *path, int width, int height, const uint8_t *rgb,
                    sl_error *err)
{
    png_ctx ctx;
    png_structp png;
    png_infop info = NULL;
    int y;
    ctx.msg[0] = 0;
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
    if (!png)
        return sl_error_set(err, path, 0, "out of memory");
    info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return sl_error_set(err, path, 0, "out of memory");
    }
    /* Nothing set below is read after a longjmp but png and info, which are
     * not modified once setjmp has been called. */
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return sl_error_set(err, path, 0, "PNG write failed: %s", ctx.msg);
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; y++)
        png_write_row(png, (png_const_bytep)(rgb + (size_t)y * (size_t)width * 3));
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return SL_OK;
}

int sl_image_write_png(const char *path, int width, int height, const uint8_t *rgb, sl_error *err)
{
    return sl_image_write_atomic(path, width, height, rgb, png_body, err);
}

/* Asks libpng for 8-bit RGB whatever the file holds. */
static void want_rgb8(png_structp png, png_infop info)
{
    png_byte type = png_get_color_type(png, info);
    if (png_get_bit_depth(png, info) == 16)
        png_set_strip_16(png);
    if (type == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA)
        png_set_gray_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_tRNS_to_alpha(png);
    png_set_strip_alpha(png);
    png_set_packing(png);
}

/* Reads the whole image into *out (malloc'd). */
static int png_decode(FILE *f, const char *path, int *width, int *height, uint8_t **out,
                      sl_error *err)
{
    png_ctx ctx;
    png_structp png;
    png_infop info;
    uint8_t *volatile buf = NULL; /* set after setjmp, freed after a longjmp */
    png_uint_32 w, h, y;
    int passes, pass;
    ctx.msg[0] = 0;
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
    if (!png)
        return sl_error_set(err, path, 0, "out of memory");
    info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        return sl_error_set(err, path, 0, "out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        free(buf);
        png_destroy_read_struct(&png, &info, NULL);
        return sl_error_set(err, path, 0, "bad PNG: %s", ctx.msg);
    }
    png_set_user_limits(png, SL_MAX_IMAGE_SIDE, SL_MAX_IMAGE_SIDE);
    png_init_io(png, f);
    png_read_info(png, info);
    want_rgb8(png, info);
    passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    w = png_get_image_width(png, info);
    h = png_get_image_height(png, info);
    if (png_get_rowbytes(png, info) != (size_t)w * 3)
        png_error(png, "unexpected pixel layout");
    buf = calloc((size_t)w * (size_t)h, 3);
    if (!buf)
        png_error(png, "out of memory");
    for (pass = 0; pass < passes; pass++)
        for (y = 0; y < h; y++)
            png_read_row(png, buf + (size_t)y * (size_t)w * 3, NULL);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    *width = (int)w;
    *height = (int)h;
    *out = buf;
    return SL_OK;
}

int sl_image_read_png(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err)
{
    FILE *f;
    int rc;
    if (!path || !width || !height || !rgb)
        return sl_error_set(err, path ? path : "", 0, "invalid argument");
    *rgb = NULL;
    f = fopen(path, "rb");
    if (!f)
        return sl_error_set(err, path, 0, "cannot open: %s", strerror(errno));
    rc = png_decode(f, path, width, height, rgb, err);
    fclose(f);
    return rc;
}

#else /* no libpng */

#define NO_PNG "PNG support not built (rebuild with libpng)"

int sl_png_available(void)
{
    return 0;
}

int sl_image_write_png(const char *path, int width, int height, const uint8_t *rgb, sl_error *err)
{
    (void)width;
    (void)height;
    (void)rgb;
    return sl_error_set(err, path ? path : "", 0, NO_PNG);
}

int sl_image_read_png(const char *path, int *width, int *height, uint8_t **rgb, sl_error *err)
{
    (void)width;
    (void)height;
    if (rgb)
        *rgb = NULL;
    return sl_error_set(err, path ? path : "", 0, NO_PNG);
}

#endif
