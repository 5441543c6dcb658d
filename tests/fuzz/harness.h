/* harness.h — what the fuzz targets do with one input, shared by the
 * libFuzzer harnesses (tests/fuzz/fuzz_*.c) and the regression test that
 * replays the corpus and every crash input (tests/test_fuzz_regressions.c).
 *
 * Each fuzz_*_one() takes arbitrary bytes and returns 0, or 1 with a
 * one-line reason in msg when the library misbehaved without crashing: a
 * write outside a framebuffer, a NaN or out-of-range value in a depth
 * buffer, a loaded mesh with an index out of range or a non-finite normal.
 * A crash, a leak or undefined behaviour is caught by the sanitizers.
 *
 *   obj     the bytes as an OBJ file (written under a private temporary
 *           folder), loaded; a mesh that loads is checked and drawn
 *   mtl     the bytes as an MTL file, loaded and checked
 *   scene   the bytes as scene text, parsed; a scene that parses is built
 *           (image at most FZ_MAX_W a side, tessellation capped) and rendered
 *   render  the bytes decode to a camera, lights, a material, options and
 *           up to 24 triangles with any float values at all (NaN, Inf,
 *           huge, tiny, degenerate), drawn with every shading mode into a
 *           guarded band of a small framebuffer of a random pixel format
 *           and depth kind
 * Static functions only: the header is included once per program.
 */
#ifndef SCANLIT_FUZZ_HARNESS_H
#define SCANLIT_FUZZ_HARNESS_H

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "scanlit/scanlit.h"

#define FZ_MAX_W 48              /* largest framebuffer side */
#define FZ_GUARD 32                 /* guard bytes / floats around each buffer */
#define FZ_PAD 5                    /* guard bytes at the end of each row */
#define FZ_CANARY 0xC3

static inline int fz_fail(char *msg, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, size, fmt, ap);
    va_end(ap);
    return 1;
}

/* ---- temporary files ---- */

static char fz_dir[256];

static inline void fz_cleanup(void)
{
    char path[300];
    if (!fz_dir[0])
        return;
    snprintf(path, sizeof path, "%s/in.obj", fz_dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/in.mtl", fz_dir);
    unlink(path);
    rmdir(fz_dir);
    fz_dir[0] = 0;
}

/* Writes data to fz_dir/name; path out.  The folder is made on first use
 * under $TMPDIR (default /tmp) and removed at exit. */
static inline int fz_write(const char *name, const uint8_t *data, size_t size, char *path, size_t psize)
{
    FILE *f;
    if (!fz_dir[0]) {
        const char *tmp = getenv("TMPDIR");
        if (!tmp || !tmp[0] || strlen(tmp) > sizeof fz_dir - 32)
            tmp = "/tmp";
        snprintf(fz_dir, sizeof fz_dir, "%s/scanlit-fuzz-XXXXXX", tmp);
        if (!mkdtemp(fz_dir)) {
            fz_dir[0] = 0;
            return -1;
        }
        atexit(fz_cleanup);
    }
    snprintf(path, psize, "%s/%s", fz_dir, name);
    f = fopen(path, "wb");
    if (!f)
        return -1;
    if (size && fwrite(data, 1, size, f) != size) {
        fclose(f);
        return -1;
    }
    return fclose(f) == 0 ? 0 : -1;
}

/* ---- guarded framebuffers ---- */

typedef struct fz_fb {
    uint8_t color[2 * FZ_GUARD + FZ_MAX_W * (3 * FZ_MAX_W + FZ_PAD)];
    float depth[2 * FZ_GUARD + FZ_MAX_W * FZ_MAX_W];
    uint16_t depth16[2 * FZ_GUARD + FZ_MAX_W * FZ_MAX_W];
    sl_framebuffer fb;
} fz_fb;

/* A band [y0, y0 + rows) of a w x h frame (w, h <= FZ_MAX_W); depth kind
 * 0 none, 1 float, 2 16-bit.  Every byte is a canary until drawn. */
static inline void fz_fb_init(fz_fb *g, int w, int h, int y0, int rows, sl_pixel_format format,
                       int depth)
{
    memset(g->color, FZ_CANARY, sizeof g->color);
    memset(g->depth, FZ_CANARY, sizeof g->depth);
    memset(g->depth16, FZ_CANARY, sizeof g->depth16);
    memset(&g->fb, 0, sizeof g->fb);
    g->fb.full_width = w;
    g->fb.full_height = h;
    g->fb.y0 = y0;
    g->fb.height = rows;
    g->fb.format = format;
    g->fb.stride = sl_pixel_bytes(format) * (size_t)w + FZ_PAD;
    g->fb.color = g->color + FZ_GUARD;
    g->fb.depth = depth == 1 ? g->depth + FZ_GUARD : NULL;
    g->fb.depth16 = depth == 2 ? g->depth16 + FZ_GUARD : NULL;
}

static inline int fz_all(const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (p[i] != FZ_CANARY)
            return 0;
    return 1;
}

/* Guards intact; float depth values 1 (cleared) or within [0,1]. */
static inline int fz_fb_check(const fz_fb *g, char *msg, size_t msize)
{
    const sl_framebuffer *fb = &g->fb;
    size_t n = (size_t)fb->full_width * (size_t)fb->height, row = sl_pixel_bytes(fb->format) *
               (size_t)fb->full_width, i;
    const uint8_t *rows = g->color + FZ_GUARD;
    int y;
    if (!fz_all(g->color, FZ_GUARD) || !fz_all(rows + fb->stride * (size_t)fb->height, FZ_GUARD))
        return fz_fail(msg, msize, "colour written outside the band");
    for (y = 0; y < fb->height; y++)
        if (!fz_all(rows + fb->stride * (size_t)y + row, FZ_PAD))
            return fz_fail(msg, msize, "colour written past the end of row %d", y);
    if (!fz_all((const uint8_t *)g->depth, FZ_GUARD * sizeof(float)) ||
        !fz_all((const uint8_t *)(g->depth + FZ_GUARD + n), FZ_GUARD * sizeof(float)) ||
        !fz_all((const uint8_t *)g->depth16, FZ_GUARD * sizeof(uint16_t)) ||
        !fz_all((const uint8_t *)(g->depth16 + FZ_GUARD + n), FZ_GUARD * sizeof(uint16_t)))
        return fz_fail(msg, msize, "depth written outside the band");
    if (fb->depth)
        for (i = 0; i < n; i++)
            if (!(fb->depth[i] >= 0.0f && fb->depth[i] <= 1.0f))
                return fz_fail(msg, msize, "depth %g at pixel %d of the band",
                               (double)fb->depth[i], (int)i);
    return 0;
}

/* ---- meshes ---- */

static inline int fz_mesh_check(const sl_mesh *m, char *msg, size_t msize)
{
    int i;
    for (i = 0; i < 3 * m->ntris; i++)
        if (m->tri[i] >= (uint32_t)m->nverts)
            return fz_fail(msg, msize, "triangle %d uses vertex %u of %d", i / 3,
                           (unsigned)m->tri[i], m->nverts);
    for (i = 0; i < m->nverts; i++) {
        float l = sl_v3_length(m->nrm[i]);
        if (!(l > 0.999f && l < 1.001f))
            return fz_fail(msg, msize, "vertex %d: normal of length %g", i, (double)l);
    }
    if (m->tri_material)
        for (i = 0; i < m->ntris; i++)
            if (m->tri_material[i] >= m->nmaterials)
                return fz_fail(msg, msize, "triangle %d: material %d of %d", i,
                               m->tri_material[i], m->nmaterials);
    return 0;
}

/* Draws m with every shading mode into a 24 x 16 frame (canonical camera). */
static inline int fz_draw(const sl_mesh *m, const sl_mat4 *model, char *msg, size_t msize)
{
    static fz_fb g;
    sl_camera cam = sl_camera_canonical();
    sl_light l = sl_light_default();
    sl_render_opts o = sl_render_opts_default();
    sl_error err;
    int mode;
    l.position = sl_v3(2, 2, 5);
    o.cull_back = 0;
    for (mode = 0; mode < sl_shading_count(); mode++) {
        sl_renderer r;
        o.shading = (sl_shading)mode;
        fz_fb_init(&g, 24, 16, 0, 16, SL_RGB888, 1);
        sl_framebuffer_clear(&g.fb, sl_v3(0, 0, 0));
        sl_renderer_init(&r, &g.fb, &cam, &l, 1, sl_v3(0, 0, 0), &o);
        if (sl_draw_mesh(&r, m, model, NULL, NULL, &err) != SL_OK)
            return fz_fail(msg, msize, "draw: %s", err.msg);
        if (fz_fb_check(&g, msg, msize))
            return 1;
    }
    return 0;
}

static inline int fuzz_obj_one(const uint8_t *data, size_t size, char *msg, size_t msize)
{
    char path[300];
    sl_mesh m;
    sl_error err;
    sl_mat4 id = sl_mat4_identity();
    int rc;
    if (fz_write("in.obj", data, size, path, sizeof path))
        return 0; /* nothing to test without a file */
    if (sl_mesh_load_obj(&m, path, 60.0f, &err) != SL_OK)
        return 0;
    rc = fz_mesh_check(&m, msg, msize);
    if (!rc && m.ntris <= 4096)
        rc = fz_draw(&m, &id, msg, msize);
    sl_mesh_release(&m);
    return rc;
}

/* Every colour finite, n finite and >= 0, the name terminated.  (MTL
 * colours may be negative: mtl.c refuses only a negative Ns.) */
static inline int fz_material_check(const sl_material *m, int i, char *msg, size_t msize)
{
    const sl_vec3 *c[4];
    int k, j;
    c[0] = &m->ka; c[1] = &m->kd; c[2] = &m->ks; c[3] = &m->ke;
    for (k = 0; k < 4; k++)
        for (j = 0; j < 3; j++) {
            float v = (&c[k]->x)[j];
            if (!(v - v == 0.0f))
                return fz_fail(msg, msize, "material %d: colour value %g", i, (double)v);
        }
    if (!(m->n >= 0.0f && m->n - m->n == 0.0f))
        return fz_fail(msg, msize, "material %d: n = %g", i, (double)m->n);
    if (!memchr(m->name, 0, sizeof m->name))
        return fz_fail(msg, msize, "material %d: name not terminated", i);
    return 0;
}

static inline int fuzz_mtl_one(const uint8_t *data, size_t size, char *msg, size_t msize)
{
    char path[300];
    sl_material *mats = NULL;
    sl_error err;
    int n = 0, i, rc = 0;
    if (fz_write("in.mtl", data, size, path, sizeof path))
        return 0;
    if (sl_material_load_mtl(&mats, &n, path, &err) == SL_OK)
        for (i = 0; i < n && !rc; i++)
            rc = fz_material_check(&mats[i], i, msg, msize);
    free(mats);
    return rc;
}

/* Keeps a parsed scene small: the image at most FZ_MAX_W a side, and
 * procedural tessellation capped when an object asks for more or for auto. */
static inline void fz_scene_shrink(sl_scene *s)
{
    int i;
    if (s->width > FZ_MAX_W)
        s->width = FZ_MAX_W;
    if (s->height > FZ_MAX_W)
        s->height = FZ_MAX_W;
    for (i = 0; i < s->nobjects; i++)
        if (s->objects[i].kind != SL_OBJ_MESH && s->objects[i].kind != SL_OBJ_CUBE &&
            (s->objects[i].tess == 0 || s->objects[i].tess > 16))
            s->tess_override = 8;
    if (s->tess_override == 0 || s->tess_override > 16)
        s->tess_override = 8;
}

static inline int fuzz_scene_one(const uint8_t *data, size_t size, char *msg, size_t msize)
{
    static fz_fb g;
    char *text = malloc(size + 1), path[300];
    sl_scene s;
    sl_error err;
    int rc = 0;
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = 0;
    snprintf(path, sizeof path, "%s/in.scene", fz_dir[0] ? fz_dir : "/tmp");
    if (sl_scene_parse(&s, text, path, &err) == SL_OK) {
        fz_scene_shrink(&s);
        if (sl_scene_build(&s, &err) == SL_OK) {
            fz_fb_init(&g, s.width, s.height, 0, s.height, SL_RGB888, 1);
            if (sl_scene_render(&s, &g.fb, NULL, 0, NULL, &err) == SL_OK)
                rc = fz_fb_check(&g, msg, msize);
        }
        sl_scene_release(&s);
    }
    free(text);
    return rc;
}

#include "render_decode.h"

#endif
