/* testutil.c — see testutil.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "testutil.h"
#include "scanlit/image.h"

static void mkdirs(void)
{
    mkdir("out", 0777);
    mkdir("out/test-failures", 0777);
    mkdir("out/test-tmp", 0777);
}

void tu_write_failure(const char *name, int w, int h, const uint8_t *got,
                      const uint8_t *want, const uint8_t *bg)
{
    char path[512];
    sl_error err;
    size_t n = (size_t)w * (size_t)h, i;
    uint8_t *diff = malloc(n * 3);
    if (!diff)
        return;
    mkdirs();
    for (i = 0; i < n; i++) {
        const uint8_t *a = got + 3 * i, *b = want + 3 * i;
        int c;
        if (bg) {
            int abg = a[0] == bg[0] && a[1] == bg[1] && a[2] == bg[2];
            int bbg = b[0] == bg[0] && b[1] == bg[1] && b[2] == bg[2];
            if (abg != bbg) {
                diff[3 * i] = 255; diff[3 * i + 1] = 0; diff[3 * i + 2] = 255;
                continue;
            }
        }
        for (c = 0; c < 3; c++) {
            int d = abs((int)a[c] - (int)b[c]) * 16;
            diff[3 * i + c] = (uint8_t)(d > 255 ? 255 : d);
        }
    }
    snprintf(path, sizeof path, "out/test-failures/%s_got.ppm", name);
    sl_image_write_ppm(path, w, h, got, &err);
    snprintf(path, sizeof path, "out/test-failures/%s_want.ppm", name);
    sl_image_write_ppm(path, w, h, want, &err);
    snprintf(path, sizeof path, "out/test-failures/%s_diff.ppm", name);
    sl_image_write_ppm(path, w, h, diff, &err);
    fprintf(stderr, "image test %s failed: see out/test-failures/%s_{got,want,diff}.ppm\n", name, name);
    free(diff);
}

const char *tu_simd_name(int level)
{
    return level >= SL_SIMD_AVX512 ? "AVX-512" : level == SL_SIMD_AVX2 ? "AVX2" : "SSE2";
}

const char *tu_tmp_path(const char *name)
{
    static char path[512];
    mkdirs();
    snprintf(path, sizeof path, "out/test-tmp/%s", name);
    return path;
}

char *tu_read_file(const char *path, long *size)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf) {
        buf[n] = 0;
        if (size)
            *size = n;
    }
    return buf;
}

int tu_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

int tu_frame_render(sl_scene *s, tu_frame *f)
{
    size_t n = (size_t)s->width * (size_t)s->height, sb = sl_scene_scratch_bytes(s);
    void *scratch = sb ? malloc(sb) : NULL;
    sl_framebuffer fb;
    sl_error err;
    int rc = SL_FAIL;
    f->rgb = malloc(n * 3);
    f->depth = malloc(n * sizeof *f->depth);
    if (f->rgb && f->depth && (!sb || scratch)) {
        sl_framebuffer_init(&fb, s->width, s->height, f->rgb, f->depth);
        rc = sl_scene_render(s, &fb, scratch, sb, &f->st, &err);
    }
    free(scratch);
    return rc;
}

void tu_frame_release(tu_frame *f)
{
    free(f->rgb);
    free(f->depth);
}

int tu_frame_same(const sl_scene *s, const tu_frame *a, const tu_frame *b)
{
    size_t n = (size_t)s->width * (size_t)s->height;
    return !memcmp(a->rgb, b->rgb, n * 3) && !memcmp(a->depth, b->depth, n * sizeof *a->depth) &&
           !memcmp(&a->st, &b->st, sizeof a->st);
}
