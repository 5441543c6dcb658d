/* scanlit/reference.h — the OpenGL reference renderer.
 *
 * Draws a built scene (sl_scene_build has made every object's mesh) with
 * OpenGL, as the yardstick scanlit's own images are measured against.  The
 * driver is Mesa's llvmpipe through OSMesa: before the first context is made,
 * GALLIUM_DRIVER=llvmpipe and LP_NUM_THREADS=1 are set unless the
 * environment already sets them (GALLIUM_DRIVER=softpipe picks the plain-C
 * driver instead).  Nothing here exposes OSMesa or GL types, so another
 * off-screen GL (EGL surfaceless) can stand behind the same functions.
 *
 * Same camera (sl_camera_view, sl_camera_projection), viewport = the whole
 * image, depth test "less", counter-clockwise front faces, lights in world
 * space transformed by the view.  How each scanlit mode is drawn:
 *   Gouraud, halfway form        fixed function, GL_SMOOTH (exactly GL's
 *                                equation, any viewer)
 *   flat, GL lighting, halfway   fixed function, GL_FLAT (last vertex)
 *   Gouraud, reflect form        GLSL, lit per vertex
 *   flat, GL lighting, reflect   GLSL, lit per vertex, flat (last vertex)
 *   flat, textbook lighting      GLSL, lit once a face: face normal (cross
 *                                product of eye-space edges) at the centroid
 *   Phong                        GLSL, lit per fragment (eye-space normal and
 *                                position interpolated, N renormalized)
 *   --interp affine              GLSL 1.30 `noperspective` varyings
 * With textbook lighting the shininess n is used as it is; with GL lighting,
 * and on the fixed-function paths, it is clamped to [0,128] as GL does (a
 * textbook scene with n > 128 therefore goes through GLSL).
 *
 * Memory: rgb (3*width*height bytes, RGB888, row 0 at the top) and mask
 * (width*height bytes, 1 where a fragment was written, else 0) belong to the
 * caller.  The GL context and its framebuffer are kept between calls while
 * the image size stays the same; sl_gl_shutdown() frees them.  Not thread
 * safe: one caller at a time.
 */
#ifndef SCANLIT_REFERENCE_H
#define SCANLIT_REFERENCE_H

#include <stddef.h>
#include <stdint.h>
#include "scanlit/scene.h"
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Which GL implementation draws a mode.  AUTO: fixed function wherever it
 * computes the requested equation exactly, GLSL elsewhere.  SHADERS: GLSL
 * for every mode, to check the shaders against fixed function. */
typedef enum sl_gl_pipeline { SL_GL_AUTO = 0, SL_GL_SHADERS = 1 } sl_gl_pipeline;

/* 1 when built with OSMesa. */
int sl_gl_available(void);

/* Renders s at s->width x s->height.  mask and renderer may be NULL;
 * renderer receives GL_RENDERER (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"). */
int sl_gl_render(const sl_scene *s, uint8_t *rgb, uint8_t *mask,
                 char *renderer, size_t renderer_size, sl_error *err);
int sl_gl_render_pipeline(const sl_scene *s, sl_gl_pipeline pipeline, uint8_t *rgb,
                          uint8_t *mask, char *renderer, size_t renderer_size,
                          sl_error *err);

/* The untimed frames a renderer draws before a timed series (sl_gl_time,
 * `scanlit bench`'s scanlit points): the first frames after a build are
 * slower until the caches and branch predictors settle (scanlit's canonical
 * 64-stack Gouraud: about 6, 0.5, 0.36, 0.34, 0.35 ms, then 0.30), and
 * llvmpipe compiles its shader variants on first use. */
#define SL_WARMUP_FRAMES 5

/* Uploads the geometry once (a display list), draws SL_WARMUP_FRAMES frames
 * to warm up, then times `repeat` frames of clear + draw + glFinish;
 * *ms_median is the median in milliseconds.  Uses the AUTO pipeline. */
int sl_gl_time(const sl_scene *s, int repeat, double *ms_median, sl_error *err);

/* Draws s as sl_gl_time does (display list, two warm-up frames), then one
 * frame more in the function sl_gl_probe_frame, for counting one frame's
 * instructions: valgrind --tool=callgrind --toggle-collect=sl_gl_probe_frame,
 * with LP_NUM_THREADS=0 so that llvmpipe rasterizes in the calling thread,
 * the one callgrind counts. */
int sl_gl_probe(const sl_scene *s, sl_error *err);

/* Destroys the context and frees its framebuffer; the next call makes a new
 * one.  Safe to call at any time, also when nothing was made. */
void sl_gl_shutdown(void);
/* The reference pins llvmpipe to one rasterizer thread (LP_NUM_THREADS=1
 * unless the environment sets it); after this call it leaves the variable
 * as it is, unset included (Mesa's own default: a thread a processor). */
void sl_gl_keep_lp_threads(void);

/* How s would be drawn, in words ("fixed function, GL_SMOOTH", "GLSL
 * per-fragment", ...).  Static string; needs no GL. */
const char *sl_gl_method(const sl_scene *s, sl_gl_pipeline pipeline);

#ifdef __cplusplus
}
#endif

#endif
