/* stress_fixture.h — loading, rendering and checking the stress scenes of
 * models/stress/ (the failure gallery), shared by test_stability.c.
 * Include after testutil.h.
 *
 * Every render goes into a framebuffer with guard bytes around it: a
 * canary block before and after the colour rows, padding at the end of
 * each row (the stride is wider than the image) and canary floats before
 * and after the depth buffer.  stress_render() fails the test when a guard
 * byte changed, then copies the image out compactly (rgb, rows top first)
 * with a coverage mask (depth < 1, i.e. a fragment was written).
 */
#ifndef SCANLIT_STRESS_FIXTURE_H
#define SCANLIT_STRESS_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "scanlit/truth.h"
#include "scanlit/metrics.h"

#define STRESS_GUARD 64         /* canary bytes before and after the colour rows */
#define STRESS_PAD 5            /* canary bytes at the end of every row */
#define STRESS_ZGUARD 16        /* canary floats before and after the depth buffer */
#define STRESS_CANARY 0xA5

typedef struct stress {
    char name[64];
    sl_scene s;
    int w, h;
    size_t stride;
    uint8_t *block;             /* guard, rows (stride apart), guard */
    float *zblock;              /* guard, w*h depth values, guard */
    uint8_t *rgb, *mask;        /* the last render, compact */
    float *z;                   /* points into zblock */
    sl_render_stats stats;
} stress;

static inline void stress_fail_err(const char *what, const sl_error *err)
{
    char buf[600];
    fail_msg("%s: %s", what, sl_error_format(err, buf, sizeof buf));
}

/* Loads models/stress/NAME.scene and builds it. */
static inline stress *stress_load(const char *name)
{
    stress *st = calloc(1, sizeof *st);
    char path[256];
    sl_error err;
    size_t n;
    assert_non_null(st);
    if (snprintf(st->name, sizeof st->name, "%s", name) >= (int)sizeof st->name ||
        snprintf(path, sizeof path, "models/stress/%s.scene", name) >= (int)sizeof path)
        fail_msg("stress scene name too long: %s", name);
    if (sl_scene_load(&st->s, path, &err) != SL_OK)
        stress_fail_err(path, &err);
    if (sl_scene_build(&st->s, &err) != SL_OK)
        stress_fail_err(path, &err);
    st->w = st->s.width;
    st->h = st->s.height;
    n = (size_t)st->w * (size_t)st->h;
    st->stride = 3 * (size_t)st->w + STRESS_PAD;
    st->block = malloc(2 * STRESS_GUARD + st->stride * (size_t)st->h);
    st->zblock = malloc(sizeof(float) * (n + 2 * STRESS_ZGUARD));
    st->rgb = malloc(3 * n);
    st->mask = malloc(n);
    assert_true(st->block && st->zblock && st->rgb && st->mask);
    st->z = st->zblock + STRESS_ZGUARD;
    return st;
}

static inline void stress_free(stress *st)
{
    sl_scene_release(&st->s);
    free(st->block);
    free(st->zblock);
    free(st->rgb);
    free(st->mask);
    free(st);
}

static inline int stress_canary_ok(const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (p[i] != STRESS_CANARY)
            return 0;
    return 1;
}

/* Checks every guard byte of the colour and depth blocks. */
static inline void stress_check_guards(const stress *st, const char *what)
{
    const uint8_t *rows = st->block + STRESS_GUARD;
    size_t zbytes = sizeof(float) * STRESS_ZGUARD;
    const uint8_t *zb = (const uint8_t *)st->zblock;
    size_t n = (size_t)st->w * (size_t)st->h;
    int y;
    if (!stress_canary_ok(st->block, STRESS_GUARD) ||
        !stress_canary_ok(rows + st->stride * (size_t)st->h, STRESS_GUARD))
        fail_msg("%s: written outside the colour buffer", what);
    for (y = 0; y < st->h; y++)
        if (!stress_canary_ok(rows + st->stride * (size_t)y + 3 * (size_t)st->w, STRESS_PAD))
            fail_msg("%s: written past the end of row %d", what, y);
    if (!stress_canary_ok(zb, zbytes) ||
        !stress_canary_ok(zb + zbytes + sizeof(float) * n, zbytes))
        fail_msg("%s: written outside the depth buffer", what);
}

/* Renders the scene with shading `mode` into the guarded buffers, checks
 * the guards, and copies the image and its coverage out. */
static inline void stress_render(stress *st, int mode)
{
    sl_framebuffer fb;
    sl_error err;
    char what[96];
    size_t sb = sl_scene_scratch_bytes(&st->s), n = (size_t)st->w * (size_t)st->h, i;
    void *scratch = malloc(sb ? sb : 1);
    int y;
    assert_non_null(scratch);
    snprintf(what, sizeof what, "%s/%s", st->name, sl_shading_name((sl_shading)mode));
    memset(st->block, STRESS_CANARY, 2 * STRESS_GUARD + st->stride * (size_t)st->h);
    memset(st->zblock, STRESS_CANARY, sizeof(float) * (n + 2 * STRESS_ZGUARD));
    st->s.opts.shading = (sl_shading)mode;
    sl_framebuffer_init(&fb, st->w, st->h, st->block + STRESS_GUARD, st->z);
    fb.stride = st->stride;
    if (sl_scene_render(&st->s, &fb, scratch, sb, &st->stats, &err) != SL_OK)
        stress_fail_err(what, &err);
    free(scratch);
    stress_check_guards(st, what);
    for (y = 0; y < st->h; y++)
        memcpy(st->rgb + 3 * (size_t)st->w * (size_t)y,
               st->block + STRESS_GUARD + st->stride * (size_t)y, 3 * (size_t)st->w);
    for (i = 0; i < n; i++)
        st->mask[i] = st->z[i] < 1.0f;
}

/* The truth image of the scene (rgb 3*w*h, mask w*h, caller's memory). */
static inline void stress_truth(stress *st, sl_truth_mode mode, uint8_t *rgb, uint8_t *mask)
{
    sl_error err;
    if (sl_truth_render(&st->s, mode, rgb, mask, &err) != SL_OK)
        stress_fail_err(st->name, &err);
}

/* The last render against rgb/mask over the pixels both cover. */
static inline sl_metrics stress_compare(const stress *st, const uint8_t *rgb, const uint8_t *mask)
{
    sl_metrics m;
    sl_error err;
    if (sl_metrics_compute(st->w, st->h, st->rgb, st->mask, rgb, mask, NULL, &m, &err) != SL_OK)
        stress_fail_err(st->name, &err);
    return m;
}

#endif
