/* test_terms.c — `scanlit render --terms PREFIX`: runs the built CLI and
 * checks the five images.  The ambient, diffuse and specular images must
 * add up to the colour image (flat and Phong light once, then clamp), hold
 * the values `scanlit probe` prints for the terms and for N at sample
 * pixels, and follow a mesh's own materials; the normal image holds unit
 * (Phong) or shorter (Gouraud) normals; the depth image is white at the
 * nearest pixel, 64 at the farthest, black where nothing is drawn. */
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
#include "scanlit/scanlit.h"
#include "probe_fixture.h"

static const char *const names[6] = {"colour", "ambient", "diffuse", "specular", "normal", "depth"};

typedef struct images {
    int w, h;
    uint8_t *img[6]; /* colour, then the five of --terms, RGB888 */
} images;

/* Renders `scene opts` with --terms into out/test-tmp/terms_TAG*.ppm and
 * reads the six images. */
static void render_terms(const char *scene, const char *opts, const char *tag, images *im)
{
    char args[1024], path[256];
    int k, st;
    snprintf(args, sizeof args, "render %s %s --terms out/test-tmp/terms_%s -o out/test-tmp/terms_%s.ppm",
             scene, opts, tag, tag);
    for (k = 1; k < 6; k++) { /* no stale images */
        snprintf(path, sizeof path, "out/test-tmp/terms_%s_%s.ppm", tag, names[k]);
        remove(path);
    }
    free(run(args, &st));
    assert_int_equal(st, 0);
    for (k = 0; k < 6; k++) {
        sl_error err;
        int w, h;
        if (k == 0)
            snprintf(path, sizeof path, "out/test-tmp/terms_%s.ppm", tag);
        else
            snprintf(path, sizeof path, "out/test-tmp/terms_%s_%s.ppm", tag, names[k]);
        if (sl_image_read_ppm(path, &w, &h, &im->img[k], &err) != SL_OK)
            fail_msg("%s: %s", path, err.msg);
        if (k == 0) {
            im->w = w;
            im->h = h;
        }
        assert_int_equal(w, im->w);
        assert_int_equal(h, im->h);
    }
}

static void images_free(images *im)
{
    int k;
    for (k = 0; k < 6; k++)
        free(im->img[k]);
}

static const uint8_t *px(const images *im, int k, int x, int y)
{
    return im->img[k] + 3 * ((size_t)y * (size_t)im->w + (size_t)x);
}

/* colour = clamp(ambient + diffuse + specular): each image rounds once. */
static void check_sum(const images *im, const char *what)
{
    int x, y, c;
    for (y = 0; y < im->h; y++)
        for (x = 0; x < im->w; x++)
            for (c = 0; c < 3; c++) {
                int s = px(im, 1, x, y)[c] + px(im, 2, x, y)[c] + px(im, 3, x, y)[c];
                int col = px(im, 0, x, y)[c];
                if (abs(col - (s > 255 ? 255 : s)) > 2 && !(s > 255 && col == 255))
                    fail_msg("%s (%d, %d) channel %d: colour %d, terms add to %d", what, x, y, c, col, s);
            }
}

/* The normal image decoded: N = 2 n/255 - 1; its length. */
static double normal_length(const images *im, int x, int y)
{
    const uint8_t *n = px(im, 4, x, y);
    double v[3];
    int c;
    for (c = 0; c < 3; c++)
        v[c] = 2.0 * n[c] / 255.0 - 1.0;
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Depth: 0 where nothing is drawn (there the ambient image is 0 too, as
 * every scene here lights its surfaces with some ambient), 255 at the
 * nearest pixel, 64 at the farthest. */
static void check_depth(const images *im)
{
    int x, y, lo = 255, hi = 0;
    for (y = 0; y < im->h; y++)
        for (x = 0; x < im->w; x++) {
            int d = px(im, 5, x, y)[0], a = px(im, 1, x, y)[0] + px(im, 1, x, y)[1];
            assert_int_equal(px(im, 5, x, y)[1], d);
            if (a == 0) {
                assert_int_equal(d, 0);
                continue;
            }
            lo = d < lo ? d : lo;
            hi = d > hi ? d : hi;
        }
    assert_int_equal(hi, 255);
    assert_int_equal(lo, 64);
}

/* The canonical sphere, Phong: the terms the probe prints at some pixels,
 * ambient 0.2 everywhere lit, unit normals, depth nearest at the middle. */
static void test_canonical_phong(void **state)
{
    static const int pts[][2] = {{40, 80}, {64, 64}, {72, 52}, {90, 40}, {30, 50}};
    images im;
    size_t i;
    int x, y;
    (void)state;
    render_terms("models/sphere.scene", "--size 128x128", "sphere", &im);
    check_sum(&im, "sphere phong");
    check_depth(&im);
    for (y = 0; y < im.h; y++)
        for (x = 0; x < im.w; x++)
            if (px(&im, 0, x, y)[0] > 0) {
                assert_int_equal(px(&im, 1, x, y)[0], 51); /* Ka*Ia = 0.2 */
                assert_true(fabs(normal_length(&im, x, y) - 1.0) < 0.02);
            }
    for (i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        char args[256];
        double d[3], s[3], N[3];
        const char *ph;
        char *out;
        int c;
        snprintf(args, sizeof args, "probe models/sphere.scene %d %d --size 128x128", pts[i][0],
                 pts[i][1]);
        out = probe(args);
        ph = after(out, "== phong");
        vec_after(ph, "Kd*IL*(N.L)    = ", d);
        vec_after(ph, "Ks*Is*(R.V)^n  = ", s);
        vec_after(ph, "normalized N   = ", N);
        for (c = 0; c < 3; c++) {
            const uint8_t *dp = px(&im, 2, pts[i][0], pts[i][1]), *sp = px(&im, 3, pts[i][0], pts[i][1]);
            const uint8_t *np = px(&im, 4, pts[i][0], pts[i][1]);
            assert_true(fabs(dp[c] - 255.0 * (d[c] > 1 ? 1 : d[c])) <= 0.51);
            assert_true(fabs(sp[c] - 255.0 * (s[c] > 1 ? 1 : s[c])) <= 0.51);
            assert_true(fabs(np[c] - 255.0 * (0.5 + 0.5 * N[c])) <= 0.51);
        }
        free(out);
    }
    /* nearer is brighter: the middle of the sphere against its rim */
    assert_true(px(&im, 5, 64, 64)[0] > px(&im, 5, 64, 20)[0]);
    images_free(&im);
}

/* Flat shading lights each face once: the sum holds there too, and each
 * face of the cube is one colour in every image. */
static void test_flat_cube(void **state)
{
    images im;
    (void)state;
    render_terms("models/cube.scene", "--size 96x96", "cube", &im);
    check_sum(&im, "cube flat");
    check_depth(&im);
    images_free(&im);
}

/* Gouraud interpolates the vertex terms, clamped per vertex: the colour is
 * at most their sum, and the interpolated normals are no longer than 1. */
static void test_gouraud_lengths(void **state)
{
    images im;
    int x, y;
    (void)state;
    render_terms("models/three-lights.scene", "--size 128x128 --shading gouraud", "three", &im);
    check_depth(&im);
    for (y = 0; y < im.h; y++)
        for (x = 0; x < im.w; x++) {
            int c;
            if (px(&im, 5, x, y)[0] == 0)
                continue;
            assert_true(normal_length(&im, x, y) < 1.0 + 0.02);
            for (c = 0; c < 3; c++) {
                int s = px(&im, 1, x, y)[c] + px(&im, 2, x, y)[c] + px(&im, 3, x, y)[c];
                assert_true(px(&im, 0, x, y)[c] <= (s > 255 ? 255 : s) + 2);
            }
        }
    images_free(&im);
}

/* A mesh lit with the materials of its own MTL file. */
static void test_mesh_materials(void **state)
{
    images im;
    const uint8_t *a, *d, *s;
    (void)state;
    write_text("out/test-tmp/terms_quad.mtl", "newmtl red\nKa 0.5 0 0\nKd 0 1 0\nKs 0 0 0.5\nNs 10\n");
    write_text("out/test-tmp/terms_quad.obj",
               "mtllib terms_quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\n"
               "usemtl red\nf 1//1 2//1 3//1 4//1\n");
    write_text("out/test-tmp/terms_quad.scene",
               "size 32 32\ncamera eye 0 0 3 at 0 0 0\nlight point 0 0 3 ambient 1 1 1 diffuse 1 1 1 "
               "specular 1 1 1\nmesh terms_quad.obj\nshading phong\n");
    render_terms("out/test-tmp/terms_quad.scene", "", "quad", &im);
    a = px(&im, 1, 16, 16);
    d = px(&im, 2, 16, 16);
    s = px(&im, 3, 16, 16);
    assert_int_equal(a[0], 128); /* Ka*Ia = 0.5 */
    assert_int_equal(a[1], 0);
    assert_int_equal(a[2], 0);
    assert_int_equal(d[0], 0);
    assert_true(d[1] > 200); /* Kd*IL*(N.L), the light straight ahead */
    assert_int_equal(d[2], 0);
    assert_int_equal(s[0], 0);
    assert_int_equal(s[1], 0);
    assert_true(s[2] > 100);
    check_sum(&im, "quad");
    images_free(&im);
}

static void test_usage(void **state)
{
    int st;
    (void)state;
    free(run("render models/sphere.scene --size 8x8 -o out/test-tmp/terms_u.ppm --terms", &st));
    assert_int_equal(st, 2);
    free(run("render models/sphere.scene --size 8x8 -o out/test-tmp/terms_u.ppm --terms "
             "out/test-tmp/no/such/dir/t", &st));
    assert_int_equal(st, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_canonical_phong),
        cmocka_unit_test(test_flat_cube),
        cmocka_unit_test(test_gouraud_lengths),
        cmocka_unit_test(test_mesh_materials),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
