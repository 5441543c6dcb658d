/* test_crosscheck.c — scanlit against OpenGL (OSMesa llvmpipe), on every
 * scene in models/ and models/gl/ (attenuation, a spotlight cone edge,
 * two-sided lighting, separate specular, three coloured lights), in every
 * shading mode, with both specular forms and both lighting models.
 *
 * Targets (issue "OpenGL cross-check"): coverage mismatch <= 0.01% of the
 * image, >= 99.9% of covered channels within 1 LSB, max difference <= 2.
 *
 * One exception is measured, not waived: a vertex whose window coordinate
 * sits exactly on a 1/512-pixel tie snaps to either neighbour depending on
 * the last bit of its float transform, which llvmpipe computes in its own
 * JIT code.  Under flat shading that can move a pixel on the edge to the
 * triangle next door — a full colour step.  Such a pixel must be an
 * ownership flip (a 4-neighbour in the other image has exactly this
 * image's colour), and there may be at most 1 per 100 000 pixels. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "scanlit/reference.h"
#include "scanlit/metrics.h"

typedef struct run {
    int w, h;
    uint8_t *a, *ma, *b, *mb;
} run;

static void render_both(sl_scene *s, run *r)
{
    size_t n = (size_t)s->width * (size_t)s->height, i, sb = sl_scene_scratch_bytes(s);
    float *z = malloc(n * sizeof *z);
    void *scratch = malloc(sb + 1);
    sl_framebuffer fb;
    sl_error err;
    r->w = s->width;
    r->h = s->height;
    r->a = malloc(n * 3); r->ma = malloc(n); r->b = malloc(n * 3); r->mb = malloc(n);
    sl_framebuffer_init(&fb, r->w, r->h, r->a, z);
    assert_int_equal(sl_scene_render(s, &fb, scratch, sb, NULL, &err), SL_OK);
    for (i = 0; i < n; i++)
        r->ma[i] = z[i] < 1.0f;
    if (sl_gl_render(s, r->b, r->mb, NULL, 0, &err) != SL_OK)
        fail_msg("%s", err.msg);
    free(z);
    free(scratch);
}

static void run_free(run *r)
{
    free(r->a); free(r->ma); free(r->b); free(r->mb);
}

static int same_px(const uint8_t *p, const uint8_t *q)
{
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
}

/* Pixels off by more than 2 that are not edge-ownership flips; counts the
 * flips in *flips. */
static long unexplained(const run *r, long *flips)
{
    long bad = 0;
    int x, y, c, k;
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    *flips = 0;
    for (y = 0; y < r->h; y++)
        for (x = 0; x < r->w; x++) {
            size_t i = (size_t)y * (size_t)r->w + (size_t)x;
            int worst = 0, flip = 0;
            if (!r->ma[i] || !r->mb[i])
                continue;
            for (c = 0; c < 3; c++) {
                int d = abs((int)r->a[3 * i + c] - (int)r->b[3 * i + c]);
                worst = d > worst ? d : worst;
            }
            if (worst <= 2)
                continue;
            for (k = 0; k < 4; k++) {
                int nx = x + dx[k], ny = y + dy[k];
                if (nx >= 0 && ny >= 0 && nx < r->w && ny < r->h) {
                    size_t j = (size_t)ny * (size_t)r->w + (size_t)nx;
                    flip |= same_px(r->a + 3 * i, r->b + 3 * j) || same_px(r->b + 3 * i, r->a + 3 * j);
                }
            }
            if (flip)
                (*flips)++;
            else
                bad++;
        }
    return bad;
}

static void check(const char *path, sl_shading mode, sl_specular_form form, sl_lighting_model lm)
{
    sl_scene s;
    sl_error err;
    sl_metrics m;
    run r;
    char line[256], name[128];
    long flips, bad;
    sl_scene_init(&s);
    if (sl_scene_load(&s, path, &err) != SL_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.msg);
    s.opts.shading = mode;
    s.opts.specular = form;
    s.opts.lighting = lm;
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    render_both(&s, &r);
    assert_int_equal(sl_metrics_compute(r.w, r.h, r.a, r.ma, r.b, r.mb, NULL, &m, &err), SL_OK);
    bad = unexplained(&r, &flips);
    snprintf(name, sizeof name, "%s %s %s %s", path, sl_shading_name(mode),
             form == SL_SPECULAR_REFLECT ? "reflect" : "halfway", lm == SL_LIGHTING_GL ? "gl" : "textbook");
    printf("  %-52s %s%s\n", name, sl_metrics_format(&m, line, sizeof line), flips ? " (edge flips)" : "");
    if (m.coverage_mismatch_pct > 0.01 || m.within1_pct < 99.9 || bad > 0 ||
        (double)flips > 1e-5 * (double)m.pixels + 1e-9 || (mode != SL_SHADE_FLAT && m.max_abs > 2)) {
        tu_write_failure("crosscheck", r.w, r.h, r.a, r.b, NULL);
        fail_msg("%s: outside the targets (%ld unexplained, %ld flips)", name, bad, flips);
    }
    run_free(&r);
    sl_scene_release(&s);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The .scene files of a folder, sorted. */
static int list_scenes(const char *dir, char **out, int max)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    assert_non_null(d);
    while ((e = readdir(d)) && n < max) {
        size_t len = strlen(e->d_name);
        if (len > 6 && strcmp(e->d_name + len - 6, ".scene") == 0) {
            out[n] = malloc(strlen(dir) + len + 2);
            sprintf(out[n], "%s/%s", dir, e->d_name);
            n++;
        }
    }
    closedir(d);
    qsort(out, (size_t)n, sizeof *out, cmp_str);
    return n;
}

static void check_folder(const char *dir, int min_scenes)
{
    char *paths[64];
    int n = list_scenes(dir, paths, 64), i, mode, form;
    assert_true(n >= min_scenes);
    for (i = 0; i < n; i++) {
        for (mode = SL_SHADE_FLAT; mode <= SL_SHADE_PHONG; mode++) {
            for (form = 0; form < 2; form++)
                check(paths[i], (sl_shading)mode, (sl_specular_form)form, SL_LIGHTING_TEXTBOOK);
            check(paths[i], (sl_shading)mode, SL_SPECULAR_HALFWAY, SL_LIGHTING_GL);
        }
        free(paths[i]);
    }
}

static void test_models(void **state)
{
    (void)state;
    if (!sl_gl_available())
        skip();
    check_folder("models", 5);
}

static void test_gl_stress_set(void **state)
{
    (void)state;
    if (!sl_gl_available())
        skip();
    check_folder("models/gl", 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_models),
        cmocka_unit_test(test_gl_stress_set),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
