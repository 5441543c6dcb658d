/* scanlit/render.h — the render path: transform, clip, rasterize, shade.
 *
 * Conventions (the ones an OpenGL match depends on):
 *  - Eye space is right-handed, the camera looks down -z; lighting happens
 *    in eye space.  Clip space is OpenGL's: -w <= x,y,z <= w.
 *  - Window coordinates have y up and pixel centres at half-integers, as GL.
 *    Vertex positions are snapped to 1/256 pixel (round to nearest) before
 *    coverage is decided.
 *  - Fill rule: a pixel centre exactly on an edge belongs to the triangle
 *    when the edge is a left edge, or a horizontal bottom edge (y up); so
 *    each pixel of a closed mesh is written exactly once.
 *  - Attributes are interpolated perspective-correctly (or screen-linearly
 *    with SL_INTERP_AFFINE); depth linearly in screen space, in [0,1],
 *    tested with "less".
 *  - Textures (a mesh with uv and a material with a map, scanlit/texture.h)
 *    are sampled per fragment at the interpolated (u, v), perspective-
 *    correct or affine as the other attributes, trilinear's level from the
 *    exact screen-space derivatives of (u, v) at the pixel centre.  Flat
 *    and Gouraud multiply the lit colour by map_Kd's texel (OpenGL's
 *    GL_MODULATE; with separate specular, the specular colour is added
 *    after); Phong and the methods lit per fragment multiply Kd and Ka by
 *    it (Ks by map_Ks's) before lighting; the fast methods shade textured
 *    triangles as Phong.  Textured meshes take the per-triangle path, not
 *    the batched or banded one; meshes without maps are drawn as before.
 *  - Colour rows are stored top row first (row 0 = top of the image), the
 *    way image files store them; the rasterizer flips GL's y when it writes.
 *
 * Memory: the caller owns the framebuffer and, optionally, a scratch buffer
 * for transformed vertices.  Nothing in the render path allocates.  Without
 * scratch (or with too little) vertices are transformed per triangle: the
 * same pixels, more arithmetic.
 */
#ifndef SCANLIT_RENDER_H
#define SCANLIT_RENDER_H

#include <stddef.h>
#include <stdint.h>
#include "scanlit/math.h"
#include "scanlit/light.h"
#include "scanlit/mesh.h"
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* SL_FAST_METHODS 0 leaves phong-fast, bishop-weimer and adaptive out of
 * the build (about 10.6 KiB of Cortex-M4 code, docs/embedded.md); those modes then shade as
 * phong and sl_shading_count() lists only flat, gouraud and phong. */
#ifndef SL_FAST_METHODS
#define SL_FAST_METHODS 1
#endif
/* SL_JOBS 0 leaves drawing by jobs (threads) out of the core: a draw
 * with jobs is drawn on the caller's thread. */
#ifndef SL_JOBS
#define SL_JOBS 1
#endif
#ifndef SL_MAX_IMAGE_SIDE
#define SL_MAX_IMAGE_SIDE 16384
#endif
/* Guard band: window coordinates are kept within +-SL_GUARD_BAND pixels
 * (clipping in x and y beyond it), so 24.8 fixed-point edge functions fit
 * in 64-bit products with room to spare. */
#ifndef SL_GUARD_BAND
#define SL_GUARD_BAND 32768.0f
#endif

typedef enum sl_shading {
    SL_SHADE_FLAT = 0,     /* one colour per face, lit once */
    SL_SHADE_GOURAUD = 1,  /* lit per vertex, colour interpolated */
    SL_SHADE_PHONG = 2,    /* normal and position interpolated, lit per fragment */
    SL_SHADE_PHONG_FAST = 3,     /* phong with fast rsqrt and pow, negligible terms skipped */
    SL_SHADE_BISHOP_WEIMER = 4,  /* per-triangle quadratics of N.L and R.V, forward differenced */
    SL_SHADE_ADAPTIVE = 5        /* per triangle: gouraud where provably close, else phong-fast */
} sl_shading;

typedef enum sl_interp { SL_INTERP_PERSPECTIVE = 0, SL_INTERP_AFFINE = 1 } sl_interp;
typedef enum sl_lighting_model { SL_LIGHTING_TEXTBOOK = 0, SL_LIGHTING_GL = 1 } sl_lighting_model;
typedef enum sl_pixel_format { SL_RGB888 = 0, SL_RGB565 = 1, SL_GRAY8 = 2 } sl_pixel_format;

typedef struct sl_render_opts {
    sl_shading shading;
    sl_specular_form specular;
    sl_viewer viewer;
    sl_interp interp;
    sl_lighting_model lighting;
    int cull_back;          /* 1: drop back faces */
    int two_sided;          /* 1: back faces lit with -N and the back material */
    int separate_specular;  /* 1: GL_SEPARATE_SPECULAR_COLOR */
    int filter;             /* sl_tex_filter of texture maps: 0, trilinear, the default */
} sl_render_opts;

sl_render_opts sl_render_opts_default(void);
/* The options as the renderer applies them: under SL_LIGHTING_GL the
 * specular form is always halfway (GL has no other).  Other renderers (the
 * OpenGL reference) use this to draw the same thing. */
sl_render_opts sl_render_opts_effective(const sl_render_opts *o);

/* Shading modes by name ("flat", "gouraud", "phong", ...): the name of mode
 * i for i in [0, sl_shading_count()), and the mode a name stands for
 * (-1 if none). */
int sl_shading_count(void);
const char *sl_shading_name(sl_shading mode);
int sl_shading_parse(const char *name);

/* A framebuffer, or one horizontal band of one.  The band holds image rows
 * [y0, y0 + height) of an image full_width x full_height (row 0 at top).
 * For a whole frame: y0 = 0, height = full_height. */
typedef struct sl_framebuffer {
    int full_width, full_height;
    int y0, height;         /* band; width is full_width */
    sl_pixel_format format;
    uint8_t *color;         /* rows of full_width pixels, `stride` bytes apart */
    size_t stride;
    float *depth;           /* full_width * height floats, or NULL ... */
    uint16_t *depth16;      /* ... 16-bit depth (z * 65535, rounded) in its place, or
                               both NULL: no depth test */
} sl_framebuffer;

/* Points fb at caller memory for a whole RGB888 frame with float depth. */
void sl_framebuffer_init(sl_framebuffer *fb, int width, int height, uint8_t *rgb, float *depth);
void sl_framebuffer_clear(sl_framebuffer *fb, sl_vec3 background);
/* ... with the loops of SIMD level simd (SL_SIMD_*, below; the best there
 * is at or under it): the same bytes at every level.  sl_framebuffer_clear
 * uses the best. */
void sl_framebuffer_clear_at(sl_framebuffer *fb, sl_vec3 background, int simd);
/* Band k of n equal bands of fb's rows (the last ones one row taller when
 * the height does not divide), as a framebuffer of its own in *out. */
void sl_framebuffer_band(const sl_framebuffer *fb, int k, int n, sl_framebuffer *out);
size_t sl_pixel_bytes(sl_pixel_format f);

typedef struct sl_camera {
    sl_vec3 eye, at, up;
    float fovy_degrees, znear, zfar;
} sl_camera;

typedef struct sl_render_stats {
    long triangles_in, triangles_culled, triangles_clipped, triangles_drawn;
    long triangles_empty;   /* front-facing (or clipped pieces), but around no pixel centre */
    long fragments_tested;  /* pixel centres inside drawn triangles, before the depth test */
} sl_render_stats;

/* A vertex in window coordinates: x, y (GL, y up), depth, 1/w, and x, y
 * snapped to 1/256 pixel relative to the pixel centres; ok is 1 when it is
 * usable (finite, inside the guard band, 1/w > 0). */
typedef struct sl_wvert {
    float wx, wy, wz, iw;
    int64_t X, Y;
    int ok;
} sl_wvert;

/* A transformed vertex, what the scratch buffer holds. */
typedef struct sl_xvertex {
    /* in the order triangles read them: culling reads the first 64 bytes,
     * a drawn Gouraud triangle the next 56 as well */
    sl_vec4 clip;           /* clip-space position */
    unsigned code;          /* clip outcode (pipeline.h) */
    sl_wvert win;           /* window position, when code is 0 */
    const sl_material *lit; /* material color[] was lit with, NULL: not yet */
    sl_vec3 eye;            /* eye-space position */
    sl_vec3 n;              /* eye-space unit normal */
    sl_vec3 color[2];       /* Gouraud: lit colour, front and back (clamped) */
    sl_vec3 spec[2];        /* Gouraud + separate specular: specular part */
} sl_xvertex;

#define SL_SMALL_BOX 4

/* Jobs: how the caller lets a draw run in parallel.  run(ctx, n, job, arg)
 * calls job(arg, k) once for every k in [0, n), in any order and on any
 * of its threads, and returns when all have returned.  threads: how many
 * can run at once; a frame is cut into that many bands.  The library
 * makes no thread itself (sl_jobs_start in scanlit/scene.h makes POSIX
 * ones); the images are the same bytes for every thread count. */
typedef void (*sl_job_fn)(void *arg, int k);
typedef struct sl_jobs {
    void (*run)(void *ctx, int n, sl_job_fn job, void *arg);
    void *ctx;
    int threads;
} sl_jobs;

/* Per-frame state.  Fill with sl_renderer_init; no heap. */
typedef struct sl_renderer {
    sl_framebuffer *fb;
    sl_render_opts opts;
    sl_mat4 view, proj;
    sl_lighting env;
    sl_material default_material; /* for meshes without materials */
    void *scratch;
    size_t scratch_bytes;
    int small_box;          /* triangles at most this many pixel columns wide are
                               scanned centre by centre, not edge-walked (same
                               pixels; sl_renderer_init sets SL_SMALL_BOX, 0 = never) */
    int simd;               /* the vector loops in use, SL_SIMD_*: the best the build
                               and the processor have (sl_renderer_init); the same
                               pixels for each (sl_renderer_set_simd) */
    const sl_jobs *jobs;    /* NULL (sl_renderer_init): one thread */
    int count_only;         /* internal: count the triangles, draw nothing */
    int full_records;       /* internal: 1 keeps every field of each vertex's record in
                               the scratch (what the probe reads after a render); 0 lets
                               the AVX2 Gouraud batch leave clip, eye and n out */
    sl_render_stats stats;
} sl_renderer;

/* The vector loops a renderer can use: none (the portable C), SSE2 (the
 * x86-64 baseline) or AVX2 (chosen at run time on processors that have
 * it).  Each gives the same bytes as the portable loops for flat, Gouraud
 * and the fast methods. */
enum { SL_SIMD_SCALAR = 0, SL_SIMD_SSE2 = 1, SL_SIMD_AVX2 = 2, SL_SIMD_AVX512 = 3 };
/* The best this build and processor have. */
int sl_simd_best(void);
/* Uses level (SL_SIMD_*) or the best below it that there is; returns the
 * level in use. */
int sl_renderer_set_simd(sl_renderer *r, int level);

void sl_renderer_init(sl_renderer *r, sl_framebuffer *fb, const sl_camera *cam,
                      const sl_light *lights, int nlights, sl_vec3 global_ambient,
                      const sl_render_opts *opts);
/* Optional: memory for nverts transformed vertices of the largest mesh. */
void sl_renderer_set_scratch(sl_renderer *r, void *scratch, size_t bytes);
/* Scratch bytes a vertex takes (sl_scratch_bytes_for is nverts times it):
 * its sl_xvertex and the 12 bytes of it the cull reads, packed.  A
 * constant, for scratch memory sized at compile time. */
#define SL_SCRATCH_VERTEX_BYTES (sizeof(sl_xvertex) + 3 * sizeof(int32_t))
size_t sl_scratch_bytes_for(int nverts);
/* The scratch that also lets a mesh of ntris triangles be drawn by jobs
 * (sl_renderer_set_jobs); with less, it is drawn on the caller's thread. */
size_t sl_scratch_bytes_for_mesh(int nverts, int ntris);
/* Draws in parallel through jobs (NULL or threads <= 1: on the caller's
 * thread).  The render path still allocates nothing. */
void sl_renderer_set_jobs(sl_renderer *r, const sl_jobs *jobs);

/* Draws a mesh with model matrix `model`.  front: material for the whole
 * mesh (NULL: the mesh's own per-triangle materials, else the default).
 * back: back-face material for two-sided lighting (NULL: same as front).
 * Fails only on an invalid argument (a vertex index out of range). */
int sl_draw_mesh(sl_renderer *r, const sl_mesh *mesh, const sl_mat4 *model,
                 const sl_material *front, const sl_material *back, sl_error *err);

/* Converts [0,1] to 8 bits: clamp, then round c*255 to nearest, ties to
 * even (as llvmpipe does: 0.3 -> 76, 0.7 -> 178).  Adding 1.5 * 2^23
 * leaves the rounded integer in the low mantissa bits (exact for
 * 0 <= c*255 < 2^22, in the default rounding mode), without a call. */
static inline uint8_t sl_unorm8(float c)
{
    union { float f; uint32_t u; } v;
    float t;
    c = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
    t = c * 255.0f; /* a statement of its own: never fused into one FMA with the add */
    v.f = t + 12582912.0f;
    return (uint8_t)(v.u & 0xffu);
}

#ifdef __cplusplus
}
#endif

#endif
