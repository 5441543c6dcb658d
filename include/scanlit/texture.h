/* scanlit/texture.h — textures: texels, mip levels, sampling.
 *
 * A texture is one image and its mip levels, as OpenGL's glTexImage2D
 * takes them: level 0 is width x height texels, level k+1 is
 * max(1, floor(w/2)) x max(1, floor(h/2)) of level k, down to 1 x 1 (or
 * fewer levels: `levels`).  Rows run from t = 0 upwards, the way OpenGL
 * stores them (row 0 is the bottom of the picture; an image file's rows,
 * top first, are flipped when it is loaded).  A texture coordinate (u, v)
 * of 0..1 spans the picture once, u to the right, v upwards: OBJ's vt.
 *
 * Memory: the caller owns the texels (a firmware points them at const
 * arrays in flash, RGB565 or 8-bit gray); nothing here allocates, and the
 * mip levels are built once, by sl_texture_build_mips into memory the
 * caller gives, not per frame.
 *
 * Sampling (GL 2.1, section 3.8.8) of a map, with (s, t) = (u, v) * scale
 * + offset (MTL's -s and -o), wrapped by repeat or clamp to edge:
 *   nearest    the texel floor(s*w), floor(t*h)
 *   bilinear   the four texels around (s*w - 1/2, t*h - 1/2), weighted by
 *              the fractions (GL_LINEAR)
 *   trilinear  lambda = log2(rho), rho = max(|(ds/dx, dt/dy)|, |(ds/dy,
 *              dt/dy)|) in texels of level 0 from the screen-space
 *              derivatives; lambda <= 0: bilinear on level 0 (the
 *              magnification filter); else bilinear on levels floor(lambda)
 *              and the next, blended by the fraction
 *              (GL_LINEAR_MIPMAP_LINEAR), the last level beyond the chain.
 * Texels become colours as OpenGL converts them: c / 255 (RGB888, gray),
 * r / 31, g / 63, b / 31 (RGB565).
 */
#ifndef SCANLIT_TEXTURE_H
#define SCANLIT_TEXTURE_H

#include <stddef.h>
#include <stdint.h>
#include "scanlit/math.h"
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* SL_TEXTURES 0 leaves texturing out of the render path (the embedded
 * core's default, docs/embedded.md): materials keep their maps, which
 * are not drawn.  1 (the default) draws them. */
#ifndef SL_TEXTURES
#define SL_TEXTURES 1
#endif
#define SL_TEX_MAX_LEVELS 15 /* 16384 x 16384 down to 1 x 1 */
#ifndef SL_MAX_TEXTURE_SIDE
#define SL_MAX_TEXTURE_SIDE 8192 /* loaders refuse larger images, with an error */
#endif

typedef enum sl_texel_format {
    SL_TEXEL_RGB888 = 0, /* 3 bytes r g b */
    SL_TEXEL_RGB565 = 1, /* 16-bit words r5 g6 b5 (r in the high bits), native byte order */
    SL_TEXEL_GRAY8 = 2   /* 1 byte, the same value in r g b */
} sl_texel_format;

/* The filters, GL's names in brackets.  0 is the default. */
typedef enum sl_tex_filter {
    SL_FILTER_TRILINEAR = 0, /* GL_LINEAR_MIPMAP_LINEAR, magnified GL_LINEAR */
    SL_FILTER_BILINEAR = 1,  /* GL_LINEAR, level 0 only */
    SL_FILTER_NEAREST = 2    /* GL_NEAREST, level 0 only */
} sl_tex_filter;

typedef struct sl_texture {
    sl_texel_format format;
    int levels;                       /* 1 .. SL_TEX_MAX_LEVELS */
    int width[SL_TEX_MAX_LEVELS];     /* of each level */
    int height[SL_TEX_MAX_LEVELS];
    const void *texels[SL_TEX_MAX_LEVELS]; /* rows t = 0 first, tightly packed */
} sl_texture;

/* A texture as a material uses it: MTL's map_Kd with its options. */
typedef struct sl_texmap {
    const sl_texture *tex;  /* NULL: no map */
    float scale[2];         /* -s u v (1 1) */
    float offset[2];        /* -o u v (0 0) */
    int clamp;              /* -clamp on: clamp to edge; off (0): repeat */
} sl_texmap;

/* A texture of one level over caller texels. */
void sl_texture_init(sl_texture *t, sl_texel_format f, int width, int height, const void *texels);
/* The bytes that the mip levels below level 0 of a w x h texture of
 * format f take (0 when a side is not in 1 .. SL_MAX_TEXTURE_SIDE). */
size_t sl_texture_mip_bytes(sl_texel_format f, int width, int height);
/* Builds levels 1.. of t into mem (sl_texture_mip_bytes of it): each
 * texel the rounded mean of the 2 x 2 below it (of an odd side, the last
 * row or column is left out, as floor(w/2) drops it). */
void sl_texture_build_mips(sl_texture *t, void *mem);
/* A map of t with the default options. */
sl_texmap sl_texmap_of(const sl_texture *t);

/* Texel (i, j) of level k as a colour, i and j wrapped already. */
sl_vec3 sl_texel(const sl_texture *t, int k, int i, int j);
/* lambda, log2 of the texels of level 0 a pixel spans, from the
 * derivatives of (u, v) along x and along y (in uv units); -inf for 0. */
float sl_texmap_lod(const sl_texmap *m, float dudx, float dvdx, float dudy, float dvdy);
/* The map's colour at (u, v) (the map's scale and offset applied here),
 * with lambda from sl_texmap_lod (used by trilinear only). */
sl_vec3 sl_texmap_sample(const sl_texmap *m, sl_tex_filter f, float u, float v, float lambda);
/* The mip level trilinear reads most (floor(lambda + 1/2), clamped to the
 * chain): what the gallery colours. */
int sl_texmap_level(const sl_texmap *m, float lambda);

/* Reads a PNG or binary PPM file into *out, RGB888 with every mip level,
 * in one heap block (free() it); sides above SL_MAX_TEXTURE_SIDE are
 * refused from the header, before the image is read.  A loader (src/io):
 * not in the embedded core. */
int sl_texture_load(const char *path, sl_texture **out, sl_error *err);

#ifdef __cplusplus
}
#endif

#endif
