/* osmesa.c — the OpenGL reference renderer's context: Mesa OSMesa, llvmpipe.
 *
 * One OSMesa context (RGBA, 24-bit depth, compatibility profile) renders into
 * a caller-side RGBA buffer of unsigned char that this file owns; it is kept
 * while the image size stays the same and freed by sl_gl_shutdown().  The
 * driver is pinned before the first context: GALLIUM_DRIVER=llvmpipe and
 * LP_NUM_THREADS=1 unless already set (Mesa reads them once, when it makes
 * its screen).  OSMesa's buffer has row 0 at the bottom (OSMESA_Y_UP); the
 * copy out flips it so row 0 is the top.  Coverage comes from alpha: the
 * clear writes alpha 0 and every fragment alpha 1 (lit alpha = diffuse
 * alpha = 1; the shaders write 1), blending off.
 * This is the only file that knows OSMesa; an EGL-surfaceless context would
 * replace it and keep gl_*.c.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* setenv, clock_gettime */
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "gl_internal.h"

static int keep_lp_threads;

void sl_gl_keep_lp_threads(void)
{
    keep_lp_threads = 1;
}

#ifdef SL_HAVE_OSMESA

#define SL_GL_WANT_OSMESA
#include "gl_headers.h"

static struct {
    OSMesaContext ctx;
    unsigned char *buf; /* width x height RGBA, row 0 at the bottom */
    int width, height;
} gl;

int sl_gl_available(void)
{
    return 1;
}

sl_glref_proc sl_glref_get_proc(const char *name)
{
    return (sl_glref_proc)OSMesaGetProcAddress(name);
}

void sl_gl_shutdown(void)
{
    if (gl.ctx && OSMesaMakeCurrent(gl.ctx, gl.buf, GL_UNSIGNED_BYTE, gl.width, gl.height)) {
        sl_glref_release_programs(1);
        OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
    } else {
        sl_glref_release_programs(0);
    }
    if (gl.ctx)
        OSMesaDestroyContext(gl.ctx);
    free(gl.buf);
    memset(&gl, 0, sizeof gl);
}

static int make_context(int w, int h, sl_error *err)
{
    static const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
        OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0
    };
    const char *driver;
    sl_gl_shutdown();
    setenv("GALLIUM_DRIVER", "llvmpipe", 0); /* 0: the environment wins */
    if (!keep_lp_threads)
        setenv("LP_NUM_THREADS", "1", 0);
    driver = getenv("GALLIUM_DRIVER");
    gl.buf = malloc((size_t)w * (size_t)h * 4);
    if (!gl.buf)
        return sl_error_set(err, "", 0, "out of memory (%dx%d GL framebuffer)", w, h);
    gl.ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!gl.ctx) {
        sl_gl_shutdown();
        return sl_error_set(err, "", 0, "OSMesa: cannot create a context (GALLIUM_DRIVER=%s)",
                            driver ? driver : "");
    }
    gl.width = w;
    gl.height = h;
    if (!OSMesaMakeCurrent(gl.ctx, gl.buf, GL_UNSIGNED_BYTE, w, h)) {
        sl_gl_shutdown();
        return sl_error_set(err, "", 0, "OSMesa: cannot bind a %dx%d buffer", w, h);
    }
    OSMesaPixelStore(OSMESA_Y_UP, 1);
    if (sl_glref_load_functions(err) != SL_OK) {
        sl_gl_shutdown();
        return SL_FAIL;
    }
    return SL_OK;
}

static int use_context(int w, int h, sl_error *err)
{
    if (gl.ctx && gl.width == w && gl.height == h &&
        OSMesaMakeCurrent(gl.ctx, gl.buf, GL_UNSIGNED_BYTE, w, h))
        return SL_OK;
    return make_context(w, h, err);
}

/* Checks the scene, binds the context and loads the frame's state. */
static int prepare(const sl_scene *s, sl_gl_pipeline pipeline, sl_glref_plan *plan, sl_error *err)
{
    if (!s)
        return sl_error_set(err, "", 0, "no scene");
    if (sl_glref_check_scene(s, err) != SL_OK)
        return SL_FAIL;
    sl_glref_make_plan(s, pipeline, plan);
    if (use_context(s->width, s->height, err) != SL_OK)
        return SL_FAIL;
    while (glGetError() != GL_NO_ERROR)
        ;
    sl_glref_setup_frame(s, plan);
    if (sl_glref_textures_begin(s, err) != SL_OK)
        return SL_FAIL;
    return sl_glref_use_program(s, plan, err);
}

static int check_gl(sl_error *err)
{
    GLenum e = glGetError();
    if (e == GL_NO_ERROR)
        return SL_OK;
    while (glGetError() != GL_NO_ERROR)
        ;
    return sl_error_set(err, "", 0, "OpenGL error 0x%04x", (unsigned)e);
}

/* RGBA, row 0 at the bottom -> RGB (and mask), row 0 at the top. */
static void copy_out(uint8_t *rgb, uint8_t *mask)
{
    int x, y;
    for (y = 0; y < gl.height; y++) {
        const unsigned char *src = gl.buf + (size_t)(gl.height - 1 - y) * (size_t)gl.width * 4;
        uint8_t *dst = rgb + (size_t)y * (size_t)gl.width * 3;
        uint8_t *m = mask ? mask + (size_t)y * (size_t)gl.width : NULL;
        for (x = 0; x < gl.width; x++) {
            dst[3 * x] = src[4 * x];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
            if (m)
                m[x] = src[4 * x + 3] != 0;
        }
    }
}

int sl_gl_render_pipeline(const sl_scene *s, sl_gl_pipeline pipeline, uint8_t *rgb,
                          uint8_t *mask, char *renderer, size_t renderer_size,
                          sl_error *err)
{
    sl_glref_plan plan;
    int rc;
    if (!rgb)
        return sl_error_set(err, "", 0, "no image buffer");
    if (prepare(s, pipeline, &plan, err) != SL_OK)
        return SL_FAIL;
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    rc = sl_glref_draw_scene(s, &plan, err);
    sl_glref_unuse_program();
    glFinish();
    sl_glref_textures_end();
    if (rc != SL_OK || check_gl(err) != SL_OK)
        return SL_FAIL;
    copy_out(rgb, mask);
    if (renderer && renderer_size > 0) {
        const GLubyte *name = glGetString(GL_RENDERER);
        snprintf(renderer, renderer_size, "%s", name ? (const char *)name : "");
    }
    return SL_OK;
}

int sl_gl_render(const sl_scene *s, uint8_t *rgb, uint8_t *mask,
                 char *renderer, size_t renderer_size, sl_error *err)
{
    return sl_gl_render_pipeline(s, SL_GL_AUTO, rgb, mask, renderer, renderer_size, err);
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void frame(GLuint list)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glCallList(list);
    glFinish();
}

/* Times `repeat` frames of the compiled list into t[] (ms). */
static void time_frames(GLuint list, int repeat, double *t)
{
    int i;
    for (i = 0; i < SL_WARMUP_FRAMES; i++) /* llvmpipe compiles its shader variants in the first */
        frame(list);
    for (i = 0; i < repeat; i++) {
        double t0 = now_ms();
        frame(list);
        t[i] = now_ms() - t0;
    }
}

/* The frame `make bench-callgrind-front` counts (--toggle-collect names it).  It
 * is called through a volatile pointer, so no compiler inlines it away. */
static void sl_gl_probe_frame(GLuint list)
{
    frame(list);
}

/* s drawn into a display list with the AUTO pipeline; then either
 * `repeat` timed frames into t[], or (t NULL) two warm-up frames and one
 * in sl_gl_probe_frame. */
static int with_list(const sl_scene *s, int repeat, double *t, sl_error *err)
{
    void (*volatile counted)(GLuint) = sl_gl_probe_frame;
    sl_glref_plan plan;
    GLuint list;
    int rc = prepare(s, SL_GL_AUTO, &plan, err);
    if (rc != SL_OK)
        return rc;
    list = glGenLists(1);
    glNewList(list, GL_COMPILE);
    rc = sl_glref_draw_scene(s, &plan, err);
    glEndList();
    if (rc == SL_OK && t) {
        time_frames(list, repeat, t);
    } else if (rc == SL_OK) {
        frame(list);
        frame(list);
        counted(list);
    }
    glDeleteLists(list, 1);
    sl_glref_unuse_program();
    sl_glref_textures_end();
    return rc == SL_OK ? check_gl(err) : rc;
}

int sl_gl_time(const sl_scene *s, int repeat, double *ms_median, sl_error *err)
{
    double *t;
    int rc;
    if (repeat < 1 || !ms_median)
        return sl_error_set(err, "", 0, "sl_gl_time: repeat must be >= 1");
    t = malloc((size_t)repeat * sizeof *t);
    if (!t)
        return sl_error_set(err, "", 0, "out of memory");
    rc = with_list(s, repeat, t, err);
    if (rc == SL_OK) {
        qsort(t, (size_t)repeat, sizeof *t, cmp_double);
        *ms_median = repeat % 2 ? t[repeat / 2] : 0.5 * (t[repeat / 2 - 1] + t[repeat / 2]);
    }
    free(t);
    return rc;
}

int sl_gl_probe(const sl_scene *s, sl_error *err)
{
    return with_list(s, 0, NULL, err);
}

#else /* built without OSMesa */

static int not_built(sl_error *err)
{
    return sl_error_set(err, "", 0, "OpenGL reference not built (install libosmesa6-dev and rebuild)");
}

int sl_gl_available(void)
{
    return 0;
}

int sl_gl_render_pipeline(const sl_scene *s, sl_gl_pipeline pipeline, uint8_t *rgb,
                          uint8_t *mask, char *renderer, size_t renderer_size,
                          sl_error *err)
{
    (void)s; (void)pipeline; (void)rgb; (void)mask;
    if (renderer && renderer_size > 0)
        renderer[0] = 0;
    return not_built(err);
}

int sl_gl_render(const sl_scene *s, uint8_t *rgb, uint8_t *mask,
                 char *renderer, size_t renderer_size, sl_error *err)
{
    return sl_gl_render_pipeline(s, SL_GL_AUTO, rgb, mask, renderer, renderer_size, err);
}

int sl_gl_time(const sl_scene *s, int repeat, double *ms_median, sl_error *err)
{
    (void)s; (void)repeat; (void)ms_median;
    return not_built(err);
}

int sl_gl_probe(const sl_scene *s, sl_error *err)
{
    (void)s;
    return not_built(err);
}

void sl_gl_shutdown(void)
{
}

#endif
