/* test_probe.c — `scanlit probe` against `scanlit render`: runs the built
 * CLI and checks that the 8-bit values it gives for flat, Gouraud and Phong
 * are the pixels the render writes, for several scenes and options, a
 * clipped triangle, a pixel centre on a shared edge (the fill rule), a depth
 * tie, a two-sided back face and the background; and its usage errors.
 * test_probe_values.c recomputes the printed working values. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "probe_fixture.h"

static void rendered_pixel(const char *scene, const char *opts, int m, int x, int y, int rgb[3])
{
    char args[1024];
    uint8_t *img = NULL;
    int w, h, st, k;
    sl_error err;
    snprintf(args, sizeof args, "render %s %s --shading %s -o out/test-tmp/probe_render.ppm", scene,
             opts, methods[m]);
    free(run(args, &st));
    assert_int_equal(st, 0);
    assert_int_equal(sl_image_read_ppm("out/test-tmp/probe_render.ppm", &w, &h, &img, &err), SL_OK);
    assert_true(x < w && y < h);
    for (k = 0; k < 3; k++)
        rgb[k] = img[3 * ((size_t)y * (size_t)w + (size_t)x) + k];
    free(img);
}

/* probe's flat, Gouraud and Phong values equal the rendered pixels. */
static void check_against_render(const char *scene, const char *opts, int x, int y,
                                 const char *must_contain)
{
    char args[1024];
    char *out;
    int m, k;
    snprintf(args, sizeof args, "probe %s %d %d %s", scene, x, y, opts);
    out = probe(args);
    if (must_contain && !strstr(out, must_contain))
        fail_msg("probe %s %d %d %s: no '%s' in the output", scene, x, y, opts, must_contain);
    for (m = 0; m < 3; m++) {
        int p[3], r[3], img[3];
        table_row(out, m, p, r);
        rendered_pixel(scene, opts, m, x, y, img);
        for (k = 0; k < 3; k++) {
            if (p[k] != img[k] || r[k] != img[k])
                fail_msg("%s (%d, %d) %s, %s: probe %d %d %d, its render column %d %d %d, "
                         "scanlit render %d %d %d", scene, x, y, opts, methods[m], p[0], p[1], p[2],
                         r[0], r[1], r[2], img[0], img[1], img[2]);
        }
    }
    free(out);
}

static void test_matches_render(void **state)
{
    (void)state;
    check_against_render("models/sphere.scene", "", 150, 330, "hit: object 0");
    check_against_render("models/sphere.scene", "", 300, 200, NULL);
    check_against_render("models/sphere.scene", "", 256, 52, NULL); /* near the silhouette */
    check_against_render("models/sphere.scene", "--size 96x64 --tess 6", 40, 30, NULL);
    check_against_render("models/three-lights.scene", "--size 200x200", 80, 100, NULL);
    check_against_render("models/teapot.scene", "--size 160x160", 80, 80, NULL);
    check_against_render("models/cube.scene", "--size 128x128 --lighting gl", 64, 50, NULL);
    check_against_render("models/torus.scene", "--size 128x128 --cull none --two-sided on", 64, 64,
                         NULL);
    check_against_render("models/torus.scene", "--size 128x128 --separate-specular on --interp affine "
                         "--specular halfway --viewer infinite", 40, 70, NULL);
}

/* A ground plane running under the camera: the triangles near the camera
 * cross the near plane and are drawn clipped. */
static void test_clipped_matches_render(void **state)
{
    (void)state;
    write_text("out/test-tmp/probe_ground.scene",
               "size 64 64\ncamera eye 0 0 3 at 0 0 0\nlight point 1 2 4 color 1 1 1\n"
               "material m color 0.8 0.7 0.6 ka 0.2 kd 0.8 ks 0.5 n 20\n"
               "plane size 40 tess 2 material m translate 0 -1 0\nshading phong\n");
    check_against_render("out/test-tmp/probe_ground.scene", "", 32, 62, "clipped: fan piece");
    check_against_render("out/test-tmp/probe_ground.scene", "", 5, 60, "clipped: fan piece");
}

/* A square facing the camera whose shared diagonal runs exactly through
 * pixel centres (image (k, k)): there E = 0 on that edge, and the fill rule
 * gives the pixel to one triangle only. */
static void test_fill_rule_on_shared_edge(void **state)
{
    static const int ks[] = {12, 20, 31};
    size_t i;
    (void)state;
    write_text("out/test-tmp/probe_edge.scene",
               "size 48 48\ncamera eye 0 0 3 at 0 0 0 up 0 1 0 fovy 53.13010235415598 near 1 far 10\n"
               "light point 2 2 5 color 1 1 1\nplane size 2 tess 1 rotate 90 1 0 0\nshading flat\n");
    for (i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        char args[128];
        char *out;
        snprintf(args, sizeof args, "probe out/test-tmp/probe_edge.scene %d %d", ks[i], ks[i]);
        out = probe(args);
        assert_non_null(strstr(out, "fragments at this pixel: 1;"));
        assert_non_null(strstr(out, ") = 0   bias 0")); /* on the owning edge */
        free(out);
        check_against_render("out/test-tmp/probe_edge.scene", "", ks[i], ks[i], NULL);
    }
}

/* A plane seen from below, two-sided: the back side, its material and -N. */
static void test_back_side(void **state)
{
    (void)state;
    write_text("out/test-tmp/probe_under.scene",
               "size 48 48\ncamera eye 0 -3 1 at 0 0 0 up 0 1 0\nlight point 1 -3 2 color 1 1 1\n"
               "material top color 1 0 0\nmaterial under color 0 0.5 1\n"
               "plane size 3 tess 2 material top back under\nshading phong\ncull none\n"
               "two_sided on\n");
    check_against_render("out/test-tmp/probe_under.scene", "", 24, 24, "lit as the back side");
    check_against_render("out/test-tmp/probe_under.scene", "--shading gouraud", 30, 20,
                         "material under");
}

/* Two coincident squares: equal depths, and "less" keeps the first drawn. */
static void test_depth_tie(void **state)
{
    char *out;
    (void)state;
    write_text("out/test-tmp/probe_tie.scene",
               "size 32 32\ncamera eye 0 0 3 at 0 0 0\nlight point 1 1 4 color 1 1 1\n"
               "material red color 1 0 0\nmaterial blue color 0 0 1\n"
               "plane size 2 tess 1 material red rotate 90 1 0 0\n"
               "plane size 2 tess 1 material blue rotate 90 1 0 0\nshading phong\n");
    out = probe("probe out/test-tmp/probe_tie.scene 13 17");
    assert_non_null(strstr(out, "fragments at this pixel: 2; 1 passed"));
    assert_non_null(strstr(out, "hit: object 0 "));
    free(out);
    check_against_render("out/test-tmp/probe_tie.scene", "", 13, 17, "material red");
}

static void test_background(void **state)
{
    char *out;
    int m, p[3], r[3];
    (void)state;
    out = probe("probe models/sphere.scene 3 4");
    assert_non_null(strstr(out, "no triangle covers this pixel"));
    assert_non_null(strstr(out, "truth (analytic): background 0 0 0"));
    for (m = 0; m < 3; m++) {
        table_row(out, m, p, r);
        assert_true(p[0] == 0 && p[1] == 0 && p[2] == 0 && r[0] == 0 && r[1] == 0 && r[2] == 0);
    }
    free(out);
}

static void test_usage(void **state)
{
    int st;
    (void)state;
    free(run("probe models/sphere.scene 1", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene 512 0", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene -1 0", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene x 0", &st));
    assert_int_equal(st, 2);
    free(run("probe models/sphere.scene 1 1 --shading nosuch", &st));
    assert_int_equal(st, 2);
    free(run("probe out/test-tmp/no-such.scene 1 1", &st));
    assert_int_equal(st, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_render),
        cmocka_unit_test(test_clipped_matches_render),
        cmocka_unit_test(test_fill_rule_on_shared_edge),
        cmocka_unit_test(test_back_side),
        cmocka_unit_test(test_depth_tie),
        cmocka_unit_test(test_background),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
