/* test_bench_labels.c — the bench chart's labels (src/cli/bench_svg.c and
 * bench_labels.c, compiled in here): no two label boxes in the SVG
 * intersect, each lies inside the plot and is as wide as its text, and
 * scanlit's points carry their tessellation labels — all of them when the
 * points are far apart, as many as fit when they crowd. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "cli/bench_svg.c"
#include "cli/bench_labels.c"
#include "cli/bench_util.c"

#define MAXP 256
#define MAXL 1024

typedef struct parsed {
    label_box box[MAXL];
    char text[MAXL][24], colour[MAXL][16];
    int n;
} parsed;

static bench_point pts[MAXP];
static int npts;
static parsed got;

static void add_point(const char *renderer, const char *method, int stacks, double ms, double rmse)
{
    bench_point *p = &pts[npts++];
    assert_true(npts <= MAXP);
    memset(p, 0, sizeof *p);
    snprintf(p->scene_name, sizeof p->scene_name, "synthetic");
    snprintf(p->renderer, sizeof p->renderer, "%s", renderer);
    snprintf(p->method, sizeof p->method, "%s", method);
    p->tess.stacks = stacks;
    p->width = p->height = 256;
    p->ms = ms;
    p->rmse = rmse;
}

/* Writes the chart of pts[] and reads its labels back into got. */
static void chart(void)
{
    sl_error err;
    char *svg, *at;
    tu_tmp_path("x");
    assert_int_equal(bench_svg_write("out/test-tmp/labels.svg", pts, npts, &err), SL_OK);
    svg = tu_read_file("out/test-tmp/labels.svg", NULL);
    assert_non_null(svg);
    got.n = 0;
    for (at = svg; (at = strstr(at, "<text class=\"label\"")) != NULL; at++) {
        label_box *b = &got.box[got.n];
        const char *fill = strstr(at, "fill=\""), *gt = strchr(at, '>');
        size_t len;
        assert_true(got.n < MAXL);
        assert_int_equal(sscanf(at, "<text class=\"label\" data-box=\"%lf %lf %lf %lf\"", &b->x0,
                                &b->y0, &b->x1, &b->y1), 4);
        assert_non_null(fill);
        assert_non_null(gt);
        sscanf(fill, "fill=\"%15[^\"]", got.colour[got.n]);
        len = strcspn(gt + 1, "<");
        assert_true(len > 0 && len < 24);
        memcpy(got.text[got.n], gt + 1, len);
        got.text[got.n][len] = '\0';
        got.n++;
    }
    free(svg);
}

static void check_boxes(void)
{
    int i, j;
    for (i = 0; i < got.n; i++) {
        const label_box *a = &got.box[i];
        assert_true(a->x0 >= PLOT_L && a->x1 <= PLOT_R && a->y0 >= PLOT_T && a->y1 <= PLOT_B);
        assert_true(a->x1 - a->x0 >= 6.0 * (double)strlen(got.text[i]));
        assert_true(a->y1 - a->y0 >= 10.0);
        for (j = 0; j < i; j++)
            if (bench_labels_overlap(a, &got.box[j]))
                fail_msg("labels '%s' and '%s' overlap", got.text[i], got.text[j]);
    }
}

static int has_label(const char *text, const char *colour)
{
    int i;
    for (i = 0; i < got.n; i++)
        if (!strcmp(got.text[i], text) && !strcmp(got.colour[i], colour))
            return 1;
    return 0;
}

/* Two methods, three tessellations each, a decade apart: every point is
 * labelled, in its series' colour. */
static void test_sparse_points_all_labelled(void **state)
{
    static const int tess[3] = {4, 16, 64};
    int i;
    (void)state;
    npts = 0;
    for (i = 0; i < 3; i++) {
        add_point("scanlit", "flat", tess[i], pow(10.0, i), 10.0 / pow(10.0, i));
        add_point("scanlit", "phong", tess[i], 3.0 * pow(10.0, i), 3.0 / pow(10.0, i));
    }
    add_point("scanlit", "phong", BENCH_TESS_AUTO, 60.0, 0.2);
    chart();
    check_boxes();
    assert_int_equal(got.n, 7);
    for (i = 0; i < 3; i++) {
        char t[16];
        snprintf(t, sizeof t, "%d", tess[i]);
        assert_true(has_label(t, palette[method_slot("flat") % 8]));
        assert_true(has_label(t, palette[method_slot("phong") % 8]));
    }
    assert_true(has_label("auto", palette[method_slot("phong") % 8]));
}

/* Six methods of fifteen tessellations on nearly the same curve, and the
 * OpenGL points among them: far more labels than room.  None overlaps,
 * every series keeps some, and some are dropped. */
static void test_crowded_points_never_overlap(void **state)
{
    static const char *const methods[] = {"flat", "gouraud", "phong", "phong-fast",
                                          "bishop-weimer", "adaptive"};
    int m, k, asked = 0;
    (void)state;
    npts = 0;
    for (m = 0; m < 6; m++)
        for (k = 0; k < 15; k++, asked++)
            add_point("scanlit", methods[m], 4 + 12 * k, 0.5 * (1.0 + 0.3 * k) * (1.0 + 0.05 * m),
                      4.0 / (1.0 + 0.4 * k) * (1.0 + 0.03 * m));
    for (k = 0; k < 15; k++, asked += 2) {
        add_point("osmesa-llvmpipe", "gouraud", 4 + 12 * k, 0.6 * (1.0 + 0.3 * k), 4.0 / (1.0 + 0.4 * k));
        add_point("osmesa-llvmpipe", "phong", 4 + 12 * k, 0.7 * (1.0 + 0.3 * k), 3.9 / (1.0 + 0.4 * k));
    }
    chart();
    check_boxes();
    assert_true(got.n > 0 && got.n < asked);
    for (m = 0; m < 6; m++) {
        const char *colour = palette[method_slot(methods[m]) % 8];
        int i, mine = 0;
        for (i = 0; i < got.n; i++)
            mine += !strcmp(got.colour[i], colour);
        if (mine == 0)
            fail_msg("no label left for %s", methods[m]);
    }
}

/* The placer itself: a second label at the very place of the first goes
 * elsewhere, and one with no room left is dropped, not drawn over. */
static void test_placer_moves_or_drops(void **state)
{
    static bench_labels l;
    FILE *f = fopen(tu_tmp_path("labels.txt"), "w");
    (void)state;
    assert_non_null(f);
    bench_labels_init(&l, 0, 0, 40, 40);
    bench_labels_want(&l, 20, 20, "aa", "#000", 0);
    bench_labels_want(&l, 20, 20, "bb", "#000", 0);
    bench_labels_want(&l, 20, 20, "a-very-long-one", "#000", 1);
    bench_labels_write(&l, f);
    fclose(f);
    assert_int_equal(l.placed, 2);
    assert_int_equal(l.dropped, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sparse_points_all_labelled),
        cmocka_unit_test(test_crowded_points_never_overlap),
        cmocka_unit_test(test_placer_moves_or_drops),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
