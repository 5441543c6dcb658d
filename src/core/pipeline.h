/* pipeline.h — what the render stages hand each other (internal).
 *
 * A triangle's way through the core, and what carries it at each step:
 *
 *   vertex        sl_xvertex  (render.h) a transformed vertex, in the scratch cache:
 *                             clip position, outcode, window position, eye P and N,
 *                             Gouraud's lit colours
 *                 sl_wvert    (render.h) its window position, snapped to 1/256 px
 *                 cull_vert   (draw.h)   the 12 bytes of it the cull reads
 *   assembly      sl_draw     (draw.h)   one mesh's draw: matrices, materials, cache
 *                 sl_cvert    (here)     a clip-space corner with its varyings, what
 *                                        clipping interpolates
 *                 sl_prim     (here)     a triangle's constants: method, varying
 *                                        layout, flat colours, materials
 *   set-up        sl_setup    (here)     window x, y, depth, 1/w of the corners,
 *                                        snapped positions, pixel box, facing
 *   shading       sl_tri      (shade.h)  what the loops read: planes of depth, 1/w
 *                                        and varyings, the side shown, the loop
 *                 sl_span     (shade.h)  one span: its depth and colour rows
 *
 * The varyings of a corner depend on the shading mode:
 *   flat     none (the colour is in sl_prim.flat)
 *   gouraud  front colour rgb [, front specular rgb] [, back ... when two-sided]
 *   phong    eye-space position xyz, eye-space normal xyz
 * and, for a textured triangle (SL_TEXTURES), the texture coordinates u v
 * after them (sl_prim.uv_at), for both sides.
 * Clipping may turn a triangle into a polygon of up to SL_MAX_CLIP_VERTS
 * vertices, which is drawn as a fan.
 */
#ifndef SCANLIT_PIPELINE_H
#define SCANLIT_PIPELINE_H

#include "scanlit/render.h"

/* SL_NOINLINE: a function kept out of its callers, so that its large
 * locals (a clipped polygon, transformed corners) are on the stack only
 * while it runs: the embedded build's stack budget. */
#if defined(__GNUC__) || defined(__clang__)
#define SL_NOINLINE __attribute__((noinline))
#else
#define SL_NOINLINE
#endif

#define SL_SUBPIXEL 256 /* vertices snap to 1/256 pixel: llvmpipe's FIXED_ORDER 8 */

/* floor(a / b) for b > 0 (C's division truncates towards zero). */
static inline int64_t sl_floor_div(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* Gouraud's 12 (two sides, separate specular), and u v when textured */
#define SL_MAX_VARY (12 + 2 * SL_TEXTURES)
/* 3 + one per clip plane (near, far, 4 guard band): clip.c adds at most one
 * vertex a plane, even when rounding makes the polygon non-convex. */
#define SL_MAX_CLIP_VERTS 9

typedef struct sl_cvert {
    float clip[4];
    float v[SL_MAX_VARY];
} sl_cvert;

/* Per-triangle constants. */
typedef struct sl_prim {
    sl_shading mode;             /* how this triangle is shaded (adaptive picks) */
    int nvary;                   /* varyings per vertex (both sides) */
    int side_offset;             /* where the back-side varyings start, 0 if none */
    int sep_spec;                /* gouraud: varyings hold colour and specular apart */
    sl_vec3 flat[2];             /* flat: colour of front and back face */
    const sl_material *mat[2];   /* phong: front and back material */
#if SL_TEXTURES
    int tex;                     /* 1: a side's material has a map: u v at uv_at */
    int uv_at;
    sl_vec3 flat_spec[2];        /* flat, textured, separate specular: the secondary
                                    colour of each face (flat[] is then the primary) */
#endif
} sl_prim;

/* adaptive: 1 when Gouraud shading of the triangle with these lit
 * vertices is provably within half an 8-bit step of Phong (adaptive.c). */
int sl_gouraud_suffices(const sl_lighting *env, const sl_xvertex *const xv[3],
                        const sl_material *m, int refuse);

/* Bit p set when clip-space c is outside plane p (near, far, then the
 * guard band -x, +x, -y, +y); SL_CLIP_NONFINITE and all six bits for NaN or
 * infinite input (a triangle with such a vertex is dropped). */
#define SL_CLIP_NONFINITE 0x40u
unsigned sl_clip_outcode(const float *c, float guard_x, float guard_y);

/* Clips a triangle against the planes its vertices' outcodes name.
 * Writes the polygon to out (at most SL_MAX_CLIP_VERTS) and returns its
 * vertex count: 0 when nothing is left. */
int sl_clip_triangle(const sl_cvert *in[3], unsigned outside_any, int nvary, float guard_x,
                     float guard_y, sl_cvert out[SL_MAX_CLIP_VERTS]);

/* Window-space setup of one triangle inside the clip volume. */
typedef struct sl_setup {
    float wx[3], wy[3], wz[3], iw[3];  /* window x, y (GL, y up), depth, 1/w */
    int64_t X[3], Y[3];                /* snapped to 1/256 pixel, relative to pixel centres */
    int64_t box[4];                    /* pixel centres of the bounding box in the band:
                                          columns box[0..1], GL rows box[2..3] */
    int back;                          /* clockwise on screen */
} sl_setup;

/* 1 when a projected vertex is usable: finite, inside the guard band,
 * 1/w > 0 (sl_wvert.ok). */
static inline int sl_wvert_ok(const sl_wvert *v)
{
    float lim = 2.0f * SL_GUARD_BAND + (float)SL_MAX_IMAGE_SIDE;
    return v->wx > -lim && v->wx < lim && v->wy > -lim && v->wy < lim &&
           v->wz - v->wz == 0.0f && v->iw > 0.0f && v->iw < INFINITY;
}

/* Divides by w, maps to the viewport, snaps; returns 0 when the triangle
 * has no area or is a back face being culled (counted in the stats). */
int sl_setup_triangle(sl_renderer *r, const float *c0, const float *c1, const float *c2,
                      sl_setup *s);
/* The same from vertices already projected (sl_project_vertex). */
void sl_project_vertex(const sl_renderer *r, const float *clip, sl_wvert *out);
int sl_setup_from(sl_renderer *r, const sl_wvert *a, const sl_wvert *b, const sl_wvert *c,
                  sl_setup *s);
/* The set-up of a triangle that survived the cull (back: clockwise),
 * with its pixel box. */
void sl_setup_inside(const sl_renderer *r, const sl_wvert *a, const sl_wvert *b, const sl_wvert *c,
                     int back, sl_setup *s);
/* 0 when the set-up triangle's bounding box holds no pixel centre of the
 * band (it can cover none: nothing to light or set up; counted in the
 * stats as empty), else 1. */
int sl_setup_has_pixels(sl_renderer *r, const sl_setup *s);

/* The vertex stage of vertices [first, end) into the scratch cache, four
 * at a time (vertex_simd.c, SSE2): the same values as the scalar stage.
 * hot: with AVX2, eight at a time, the records' clip, eye and n left
 * unwritten (sl_draw.hot), and (need not NULL) only the blocks of eight
 * vertices [8k, 8k + 8) with need[k] set (sl_draw.need).  Returns where it
 * stopped (first without SSE2): the rest, fewer than four, are the
 * caller's. */
int sl_transform_sse2(const sl_renderer *r, const sl_mat4 *mv, const sl_mat4 *nm, const sl_mesh *mesh,
                      int first, int end, float gx, float gy, int hot, const uint8_t *need,
                      sl_xvertex *cache);

/* Scan-converts a set-up triangle, vertices v (their varyings used). */
void sl_raster_triangle(sl_renderer *r, const sl_prim *p, const sl_cvert *v0,
                        const sl_cvert *v1, const sl_cvert *v2, sl_setup *s);

/* A flat or Gouraud triangle inside the clip volume, straight from its
 * transformed (and, for Gouraud, lit) corners; back: clockwise; box: its
 * pixel box; flat: the colours of its front and back face.  The same
 * pixels as sl_raster_triangle. */
void sl_raster_cached(sl_renderer *r, const sl_xvertex *const xv[3], int back, const int64_t box[4],
                      const sl_vec3 flat[2]);
/* The pixel centres of the band that the box of snapped vertices X, Y
 * holds: columns box[0..1], GL rows box[2..3] (empty when one is reversed). */
void sl_pixel_box(const sl_framebuffer *fb, const int64_t *X, const int64_t *Y, int64_t box[4]);

/* Stores one colour at column x of the row of pixels that starts at p. */
static inline void sl_row_store(uint8_t *p, sl_pixel_format format, int x, sl_vec3 c)
{
    switch (format) {
    case SL_RGB888:
        p += 3 * (size_t)x;
        p[0] = sl_unorm8(c.x);
        p[1] = sl_unorm8(c.y);
        p[2] = sl_unorm8(c.z);
        break;
    case SL_RGB565: {
        unsigned r5 = (unsigned)(sl_clampf(c.x, 0.0f, 1.0f) * 31.0f + 0.5f);
        unsigned g6 = (unsigned)(sl_clampf(c.y, 0.0f, 1.0f) * 63.0f + 0.5f);
        unsigned b5 = (unsigned)(sl_clampf(c.z, 0.0f, 1.0f) * 31.0f + 0.5f);
        unsigned v = (r5 << 11) | (g6 << 5) | b5;
        p += 2 * (size_t)x;
        p[0] = (uint8_t)(v & 0xff); /* little-endian, as most display controllers take it */
        p[1] = (uint8_t)(v >> 8);
        break;
    }
    default: /* SL_GRAY8: Rec. 601 luma */
        p[x] = sl_unorm8(0.299f * c.x + 0.587f * c.y + 0.114f * c.z);
        break;
    }
}

/* A flat or Gouraud triangle inside the clip volume, straight from its
 * transformed (and, for Gouraud, lit) corners; back: clockwise; box: its
 * pixel box; flat: the colours of its front and back face.  The same
 * pixels as sl_raster_triangle. */
void sl_raster_cached(sl_renderer *r, const sl_xvertex *const xv[3], int back, const int64_t box[4],
                      const sl_vec3 flat[2]);
/* The pixel centres of the band that the box of snapped vertices X, Y
 * holds: columns box[0..1], GL rows box[2..3] (empty when one is reversed). */
void sl_pixel_box(const sl_framebuffer *fb, const int64_t *X, const int64_t *Y, int64_t box[4]);

/* Stores one colour at column x of band row `row` (0 = the band's top). */
static inline void sl_fb_store(sl_framebuffer *fb, int x, int row, sl_vec3 c)
{
    sl_row_store(fb->color + (size_t)row * fb->stride, fb->format, x, c);
}

#endif
