/* testutil.h — helpers shared by the cmocka tests.
 * Include after <stdarg.h> <stddef.h> <setjmp.h> <stdint.h> and <cmocka.h>. */
#ifndef SCANLIT_TESTUTIL_H
#define SCANLIT_TESTUTIL_H

#include <stdint.h>
#include "scanlit/scanlit.h"

/* Writes out/test-failures/NAME_got.ppm, NAME_want.ppm and NAME_diff.ppm
 * (|got - want| amplified 16x, coverage mismatches magenta when a
 * background colour is given: pixels equal to bg in one image only),
 * and prints where they went.  Call it when an image assertion is about
 * to fail.  bg may be NULL. */
void tu_write_failure(const char *name, int w, int h, const uint8_t *got,
                      const uint8_t *want, const uint8_t *bg);

/* A vector level's name (SL_SIMD_SSE2 and up), for messages. */
const char *tu_simd_name(int level);

/* Path of a file written by a test, under out/test-tmp/ (created). */
const char *tu_tmp_path(const char *name);

/* Reads a whole file into a malloc'd NUL-terminated buffer (NULL on error). */
char *tu_read_file(const char *path, long *size);

/* 1 if path exists. */
int tu_exists(const char *path);

/* A built scene's frame: malloc'd colour (RGB888) and float depth at the
 * scene's size, and the render's counts. */
typedef struct tu_frame {
    uint8_t *rgb;
    float *depth;
    sl_render_stats st;
} tu_frame;
/* Renders s into f (its scratch allocated for the frame): SL_OK, or
 * SL_FAIL when the render fails or memory runs out.  Release f after. */
int tu_frame_render(sl_scene *s, tu_frame *f);
void tu_frame_release(tu_frame *f);
/* 1 when a and b (frames of s) hold the same colours, depths and counts. */
int tu_frame_same(const sl_scene *s, const tu_frame *a, const tu_frame *b);

/* A seeded generator for the property tests: xorshift64*, its next 32
 * bits, a double in [lo, hi), an int in [0, n). */
typedef struct tu_rng { uint64_t s; } tu_rng;

static inline uint32_t tu_next_u32(tu_rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (uint32_t)((r->s * 2685821657736338717ULL) >> 32);
}

static inline double tu_uniform(tu_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * (tu_next_u32(r) / 4294967296.0);
}

static inline int tu_below(tu_rng *r, int n)
{
    return (int)(tu_next_u32(r) % (uint32_t)n);
}

#endif
