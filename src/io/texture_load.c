/* texture_load.c — a texture from a PNG or binary PPM file, with its mip
 * levels.
 *
 * The image's sides are read from its header first and refused above
 * SL_MAX_TEXTURE_SIDE before anything the size of the image is
 * allocated; then the image is read (image.c: the pixel data must be
 * complete), its rows flipped to OpenGL's order (row 0 at the bottom) and
 * its mip levels built, all in one block: the sl_texture, level 0, the
 * levels below.  free() it.
 */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/image.h"
#include "scanlit/texture.h"

/* A PPM header's next number, past white space and comments. */
static long ppm_number(FILE *f)
{
    long v = 0;
    int c = fgetc(f), digits = 0;
    for (;;) {
        while (c != EOF && isspace(c))
            c = fgetc(f);
        if (c != '#')
            break;
        while (c != EOF && c != '\n')
            c = fgetc(f);
    }
    while (c != EOF && isdigit(c) && digits < 9) {
        v = v * 10 + (c - '0');
        digits++;
        c = fgetc(f);
    }
    return digits ? v : -1;
}

/* The sides the file's header states (0 when it states none). */
static void header_sides(const char *path, long *w, long *h)
{
    static const unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char head[24];
    FILE *f = fopen(path, "rb");
    size_t n;
    *w = *h = 0;
    if (!f)
        return;
    n = fread(head, 1, 2, f);
    if (n == 2 && head[0] == 'P' && head[1] == '6') {
        *w = ppm_number(f);
        *h = ppm_number(f);
    } else if (n == 2 && fread(head + 2, 1, 22, f) == 22 && memcmp(head, png_sig, 8) == 0) {
        /* IHDR: width and height, big-endian, after the chunk's length and type */
        *w = (long)((unsigned long)head[16] << 24 | (unsigned long)head[17] << 16 |
                    (unsigned long)head[18] << 8 | head[19]);
        *h = (long)((unsigned long)head[20] << 24 | (unsigned long)head[21] << 16 |
                    (unsigned long)head[22] << 8 | head[23]);
    }
    fclose(f);
}

int sl_texture_load(const char *path, sl_texture **out, sl_error *err)
{
    long hw, hh;
    int w, h, j;
    uint8_t *rgb = NULL, *p;
    size_t row, mips;
    sl_texture *t;
    *out = NULL;
    header_sides(path, &hw, &hh);
    if (hw > SL_MAX_TEXTURE_SIDE || hh > SL_MAX_TEXTURE_SIDE)
        return sl_error_set(err, path, 0, "texture of %ld x %ld texels: the sides may be at most %d",
                            hw, hh, SL_MAX_TEXTURE_SIDE);
    if (sl_image_read(path, &w, &h, &rgb, err) != SL_OK)
        return SL_FAIL;
    if (w > SL_MAX_TEXTURE_SIDE || h > SL_MAX_TEXTURE_SIDE) { /* the header misread, or lied */
        free(rgb);
        return sl_error_set(err, path, 0, "texture of %d x %d texels: the sides may be at most %d",
                            w, h, SL_MAX_TEXTURE_SIDE);
    }
    row = 3 * (size_t)w;
    mips = sl_texture_mip_bytes(SL_TEXEL_RGB888, w, h);
    t = malloc(sizeof *t + row * (size_t)h + mips);
    if (!t) {
        free(rgb);
        return sl_error_set(err, path, 0, "out of memory for a texture of %d x %d texels", w, h);
    }
    p = (uint8_t *)(t + 1);
    for (j = 0; j < h; j++) /* file rows top first; texture rows t = 0 (the bottom) first */
        memcpy(p + (size_t)j * row, rgb + (size_t)(h - 1 - j) * row, row);
    free(rgb);
    sl_texture_init(t, SL_TEXEL_RGB888, w, h, p);
    sl_texture_build_mips(t, p + row * (size_t)h);
    *out = t;
    return SL_OK;
}
