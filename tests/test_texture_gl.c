/* test_texture_gl.c — textured scenes against the OpenGL reference
 * (src/reference/gl_texture.c): the same texture and mip levels uploaded
 * level by level, GL_MODULATE on fixed function, the maps sampled in the
 * GLSL programs, the same filter and wrap.  Three generated scenes: a
 * checkerboard plane at a grazing angle (perspective-correct and affine),
 * a textured cube, and a closed lumpy "cow" mesh with a seam, each in flat,
 * Gouraud and Phong, with both lighting models, with and without separate
 * specular, and with each filter.
 *
 * Each textured comparison is held against the same scene's untextured
 * one (the map lines commented out), so that what is measured is what
 * the texture adds.  Coverage must agree as the untextured one does
 * (texturing changes no coverage).  Over the pixels both cover:
 *   nearest    both read texel floor(s w) of the same coordinate; they
 *              part only where the interpolated s lies within float
 *              rounding of a texel boundary.  Held: exact >= untextured
 *              - 0.1%, max <= untextured + 1, RMSE <= untextured + 0.05.
 *              Measured: exact >= 99.98%, max 1, RMSE <= 0.014.
 *   bilinear   llvmpipe weights the texels in 8-bit fixed point, each
 *              of the three lerps off by up to 1/512 of the contrast:
 *              with this texture's contrasts (210 at most) under 1.5 LSB,
 *              2 after rounding.  Held: max <= untextured + 2, RMSE <=
 *              untextured + 0.6, within 1 >= untextured - 0.5%.  Measured:
 *              max 2, RMSE <= 0.46, within 1 >= 99.92%.
 *   trilinear  llvmpipe takes the level of detail once per 2x2 quad,
 *              from the differences of s and t across it (quantized, and
 *              its level blend in 8 bits); scanlit takes it per pixel
 *              from the exact derivatives at the centre.  Where lambda
 *              changes fast — the grazing plane's far half, where it
 *              grows by about a level every few rows, the cow's
 *              silhouette, where it jumps — the two blend two levels in
 *              other proportions: an error of |d lambda| x |level d -
 *              level d+1|, up to a sixteenth of a texel contrast (which
 *              on these textures reaches 210).  Held: max <= untextured
 *              + 20, RMSE <= untextured + 1.25, within 1 >= untextured -
 *              11%.  Measured: max 16 (cow), 11 (plane); RMSE <= 1.07;
 *              within 1 >= 91.2%; the untextured images agree exactly.
 * Every test skips when the library was built without OSMesa.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "scanlit/reference.h"
#include "scanlit/metrics.h"
#define OBJ_FIXTURE_DIR "texture_gl"
#include "obj_fixture.h"

static const uint8_t ORANGE[3] = {230, 120, 40}, DARK[3] = {20, 30, 90};

static void write_checker(const char *name, int w, int h, int cell)
{
    uint8_t *rgb = malloc(3 * (size_t)w * (size_t)h);
    sl_error err;
    int i, j;
    assert_non_null(rgb);
    for (j = 0; j < h; j++)
        for (i = 0; i < w; i++)
            memcpy(rgb + 3 * ((size_t)j * w + i), ((i / cell + j / cell) & 1) ? DARK : ORANGE, 3);
    assert_int_equal(sl_image_write_ppm(tmp_path(name), w, h, rgb, &err), SL_OK);
    free(rgb);
}

/* A 64 x 64 texture of smooth colour ramps and a grid: no level of it is
 * flat, so every mip level and every filter shows. */
static void write_ramps(const char *name)
{
    uint8_t rgb[64 * 64 * 3];
    sl_error err;
    int i, j;
    for (j = 0; j < 64; j++)
        for (i = 0; i < 64; i++) {
            uint8_t *p = rgb + 3 * (64 * j + i);
            int grid = i % 16 == 0 || j % 16 == 0;
            p[0] = (uint8_t)(grid ? 255 : 4 * i);
            p[1] = (uint8_t)(grid ? 255 : 4 * j);
            p[2] = (uint8_t)(grid ? 0 : 128 + 60 * ((i / 8 + j / 8) & 1));
        }
    assert_int_equal(sl_image_write_ppm(tmp_path(name), 64, 64, rgb, &err), SL_OK);
}

static void write_plane(void)
{
    write_checker("check.ppm", 64, 64, 8);
    write_text("plane.mtl", "newmtl m\nKa 0.3 0.3 0.3\nKd 0.9 0.9 0.9\nKs 0.6 0.6 0.6\nNs 30\n"
               "map_Kd check.ppm\n");
    write_text("plane.obj", "mtllib plane.mtl\nv -4 0 3.5\nv 4 0 3.5\nv 4 0 -40\nv -4 0 -40\n"
               "vt 0 0\nvt 8 0\nvt 8 8\nvt 0 8\nvn 0 1 0\nusemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    write_text("plane.scene", "size 200 150\n"
               "camera eye 0 1 3 at 0 0 -4 up 0 1 0 fovy 60 near 0.5 far 100\n"
               "ambient 0.1 0.1 0.1\nlight point 0 3 -2\nmesh plane.obj\n");
    /* the same at a grazing angle with every vertex on screen: GL clips
     * none of its triangles (see test_grazing_checkerboard) */
    write_text("onscreen.obj", "mtllib plane.mtl\nv -0.6 0 1.5\nv 0.6 0 1.5\nv 1.5 0 -6\nv -1.5 0 -6\n"
               "vt 0 0\nvt 2 0\nvt 2 4\nvt 0 4\nvn 0 1 0\nusemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    write_text("onscreen.scene", "size 200 150\n"
               "camera eye 0 1 3 at 0 0 -4 up 0 1 0 fovy 60 near 0.5 far 100\n"
               "ambient 0.1 0.1 0.1\nlight point 0 3 -2\nmesh onscreen.obj\n");
    /* a procedural plane with the scene's own mtllib: the texture from
     * the scene's list, the plane's texture coordinates from the scene */
    write_text("procplane.scene", "size 200 150\n"
               "camera eye 0 1 3 at 0 0 -4 up 0 1 0 fovy 60 near 0.5 far 100\n"
               "ambient 0.1 0.1 0.1\nlight point 0 3 -2\nmtllib plane.mtl\n"
               "plane size 40 tess 4 material m\n");
}

/* A cube of side 2, four texels of the ramp image a face, each face its own
 * part of the texture; -s/-o and clamp on map_Kd, repeat on map_Ks. */
static void write_cube(void)
{
    static const int face[6][4][3] = {
        {{1, -1, 1}, {1, -1, -1}, {1, 1, -1}, {1, 1, 1}},     /* +x */
        {{-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}}, /* -x */
        {{-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}},     /* +y */
        {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}}, /* -y */
        {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},     /* +z */
        {{1, -1, -1}, {-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}}, /* -z */
    };
    char text[4096];
    size_t n = 0;
    int f, k;
    write_ramps("ramps.ppm");
    write_checker("spec.ppm", 16, 16, 4);
    write_text("cube.mtl", "newmtl m\nKa 0.2 0.2 0.2\nKd 1 1 1\nKs 0.8 0.8 0.8\nNs 20\n"
               "map_Kd -s 0.9 0.9 -o 0.05 0.05 -clamp on ramps.ppm\nmap_Ks -s 2 2 spec.ppm\n");
    n += (size_t)snprintf(text + n, sizeof text - n, "mtllib cube.mtl\nusemtl m\n");
    for (f = 0; f < 6; f++)
        for (k = 0; k < 4; k++)
            n += (size_t)snprintf(text + n, sizeof text - n, "v %d %d %d\n", face[f][k][0],
                                  face[f][k][1], face[f][k][2]);
    for (f = 0; f < 6; f++) { /* face f: the f-th sixth of the texture, across */
        n += (size_t)snprintf(text + n, sizeof text - n, "vt %.6f 0\nvt %.6f 0\nvt %.6f 1\nvt %.6f 1\n",
                              f / 6.0, (f + 1) / 6.0, (f + 1) / 6.0, f / 6.0);
        n += (size_t)snprintf(text + n, sizeof text - n, "f %d/%d %d/%d %d/%d %d/%d\n", 4 * f + 1,
                              4 * f + 1, 4 * f + 2, 4 * f + 2, 4 * f + 3, 4 * f + 3, 4 * f + 4, 4 * f + 4);
    }
    write_text("cube.obj", text);
    write_text("cube.scene", "size 160 160\ncamera eye 2.6 2.1 3.4 at 0 0 0 up 0 1 0 fovy 45\n"
               "ambient 0.2 0.2 0.2\nlight point 3 4 5\nmesh cube.obj\n");
}

/* A lumpy closed body: a sphere with r = 1 + 0.15 sin(3 phi) cos(2 theta),
 * stretched along x, uv from longitude and latitude (a seam at phi = 0,
 * where the vertices are split by vt), normals from the faces. */
static void write_cow(void)
{
    enum { ST = 24, SL = 48 };
    size_t cap = 200000, n = 0;
    char *text = malloc(cap);
    int i, j;
    assert_non_null(text);
    write_ramps("hide.ppm");
    write_text("cow.mtl", "newmtl hide\nKa 0.25 0.25 0.25\nKd 0.9 0.9 0.9\nKs 0.4 0.4 0.4\nNs 15\n"
               "map_Kd -s 2 1 hide.ppm\n");
    n += (size_t)snprintf(text + n, cap - n, "mtllib cow.mtl\nusemtl hide\n");
    for (i = 0; i <= ST; i++)
        for (j = 0; j <= SL; j++) {
            double th = 3.14159265358979 * i / ST, ph = 2.0 * 3.14159265358979 * j / SL;
            double r = 1.0 + 0.15 * sin(3.0 * ph) * cos(2.0 * th);
            n += (size_t)snprintf(text + n, cap - n, "v %.6f %.6f %.6f\nvt %.6f %.6f\n",
                                  1.5 * r * sin(th) * cos(ph), r * cos(th), -r * sin(th) * sin(ph),
                                  (double)j / SL, 1.0 - (double)i / ST);
        }
    for (i = 0; i < ST; i++)
        for (j = 0; j < SL; j++) {
            int a = i * (SL + 1) + j + 1, b = a + SL + 1;
            if (i > 0)
                n += (size_t)snprintf(text + n, cap - n, "f %d/%d %d/%d %d/%d\n", a, a, b, b, a + 1, a + 1);
            if (i < ST - 1)
                n += (size_t)snprintf(text + n, cap - n, "f %d/%d %d/%d %d/%d\n", a + 1, a + 1, b, b,
                                      b + 1, b + 1);
        }
    assert_true(n < cap);
    write_text("cow.obj", text);
    free(text);
    write_text("cow.scene", "size 200 150\ncamera eye 1 1.2 4.2 at 0 0 0 up 0 1 0 fovy 45\n"
               "ambient 0.15 0.15 0.15\nlight point 3 4 5\nlight directional -1 0.5 0.2 diffuse 0.4 0.4 0.4\n"
               "mesh cow.obj\n");
}

typedef struct compared {
    sl_metrics tex, plain; /* textured, and the same scene with the maps taken away */
} compared;

/* scanlit against GL on the scene file `name` with these options. */
static void compare_one(const char *name, sl_shading mode, sl_lighting_model lighting, int sep,
                        int filter, sl_interp interp, sl_metrics *out)
{
    sl_scene s;
    sl_error err;
    char buf[700];
    size_t n, i, sb;
    uint8_t *a, *b, *ma, *mb;
    float *z;
    void *scratch;
    sl_framebuffer fb;
    sl_scene_init(&s);
    if (sl_scene_load(&s, tmp_path(name), &err) != SL_OK || sl_scene_build(&s, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, buf, sizeof buf));
    s.opts.shading = mode;
    s.opts.lighting = lighting;
    s.opts.separate_specular = sep;
    s.opts.filter = filter;
    s.opts.interp = interp;
    n = (size_t)s.width * s.height;
    sb = sl_scene_scratch_bytes(&s);
    a = malloc(3 * n); b = malloc(3 * n); ma = malloc(n); mb = malloc(n);
    z = malloc(n * sizeof *z);
    scratch = malloc(sb ? sb : 1);
    assert_true(a && b && ma && mb && z && scratch);
    sl_framebuffer_init(&fb, s.width, s.height, a, z);
    assert_int_equal(sl_scene_render(&s, &fb, scratch, sb, NULL, &err), SL_OK);
    for (i = 0; i < n; i++)
        ma[i] = z[i] < 1.0f;
    if (sl_gl_render(&s, b, mb, NULL, 0, &err) != SL_OK)
        fail_msg("GL: %s", err.msg);
    assert_int_equal(sl_metrics_compute(s.width, s.height, a, ma, b, mb, NULL, out, &err), SL_OK);
    if (getenv("SL_TEST_KEEP")) { /* for looking at them: both images */
        snprintf(buf, sizeof buf, "%s-%d-%d-%d-%d-%d", name, mode, lighting, sep, filter, interp);
        tu_write_failure(buf, s.width, s.height, a, b, NULL);
    }
    free(a); free(b); free(ma); free(mb); free(z); free(scratch);
    sl_scene_release(&s);
}

/* With and without the maps: the OBJ is read again with its map lines
 * taken out of the MTL. */
static void compare_pair(const char *scene, const char *mtl, sl_shading mode, sl_lighting_model l,
                         int sep, int filter, sl_interp interp, compared *c)
{
    char *text = tu_read_file(tmp_path(mtl), NULL), *p;
    compare_one(scene, mode, l, sep, filter, interp, &c->tex);
    assert_non_null(text);
    while ((p = strstr(text, "map_")) != NULL) /* map_Kd -> #ap_Kd: a comment */
        *p = '#';
    write_text(mtl, text);
    compare_one(scene, mode, l, sep, filter, interp, &c->plain);
    for (p = text; (p = strstr(p, "#ap_")) != NULL; p++)
        *p = 'm';
    write_text(mtl, text);
    free(text);
}

static const char *const filter_names[3] = {"trilinear", "bilinear", "nearest"};

/* Holds the textured comparison to the tolerances of the header. */
static void check(const char *what, const compared *c, int filter)
{
    const sl_metrics *t = &c->tex, *u = &c->plain;
    double min_exact = filter == SL_FILTER_NEAREST ? u->exact_pct - 0.1 : 0.0;
    double max_rmse = filter == SL_FILTER_NEAREST ? u->rmse + 0.05
                    : filter == SL_FILTER_BILINEAR ? u->rmse + 0.6 : u->rmse + 1.25;
    int max_abs = filter == SL_FILTER_NEAREST ? u->max_abs + 1
                : filter == SL_FILTER_BILINEAR ? u->max_abs + 2 : u->max_abs + 20;
    double min_within1 = filter == SL_FILTER_TRILINEAR ? u->within1_pct - 11.0
                       : filter == SL_FILTER_BILINEAR ? u->within1_pct - 0.5 : u->within1_pct - 0.1;
    print_message("%-44s %-9s tex: exact %7.3f%% within1 %7.3f%% max %2d rmse %.3f | plain: "
                  "exact %7.3f%% max %2d rmse %.3f\n", what, filter_names[filter], t->exact_pct,
                  t->within1_pct, t->max_abs, t->rmse, u->exact_pct, u->max_abs, u->rmse);
    assert_true(t->covered_both > 1000);
    if (getenv("SL_TEXTURE_GL_MEASURE")) /* print them all, hold none */
        return;
    if (t->coverage_mismatch != u->coverage_mismatch || t->exact_pct < min_exact ||
        t->rmse > max_rmse || t->max_abs > max_abs || t->within1_pct < min_within1)
        fail_msg("%s, %s: coverage mismatch %ld (untextured %ld), exact %.3f%% (>= %.3f), "
                 "rmse %.3f (<= %.3f), max %d (<= %d), within 1 %.3f%% (>= %.3f)", what,
                 filter_names[filter], t->coverage_mismatch, u->coverage_mismatch, t->exact_pct,
                 min_exact, t->rmse, max_rmse, t->max_abs, max_abs, t->within1_pct, min_within1);
}

static void run_scene(const char *scene, const char *mtl, int interps)
{
    static const sl_shading modes[3] = {SL_SHADE_FLAT, SL_SHADE_GOURAUD, SL_SHADE_PHONG};
    int m, l, sep, f, k;
    char what[128];
    for (m = 0; m < 3; m++)
        for (l = 0; l < 2; l++)
            for (sep = 0; sep < 2; sep++)
                for (f = 0; f < 3; f++)
                    for (k = 0; k < interps; k++) {
                        compared c;
                        if (sep && f != SL_FILTER_TRILINEAR)
                            continue; /* separate specular once, with the default filter */
                        compare_pair(scene, mtl, modes[m], (sl_lighting_model)l, sep, f,
                                     (sl_interp)k, &c);
                        snprintf(what, sizeof what, "%s %s %s%s%s", scene,
                                 sl_shading_name(modes[m]), l ? "gl" : "textbook",
                                 sep ? " sep-spec" : "", k ? " affine" : "");
                        check(what, &c, f);
                    }
}

static void test_grazing_checkerboard(void **state)
{
    (void)state;
    if (!sl_gl_available())
        skip();
    write_plane();
    /* perspective-correct on the plane that crosses the near plane and
     * leaves the screen; affine on the one on screen: llvmpipe clips a
     * triangle at the viewport when its vertices lie off screen, and its
     * noperspective coordinates are then screen-linear between the
     * clipper's new vertices, not across the whole triangle as scanlit's
     * (which clips only beyond its guard band of 32768 pixels) are.
     * Measured on the plane: the two part by whole texels on half the
     * pixels with --interp affine, and agree to the last bit on screen. */
    run_scene("plane.scene", "plane.mtl", 1);
    run_scene("onscreen.scene", "plane.mtl", 2);
    run_scene("procplane.scene", "plane.mtl", 1);
}

static void test_cube(void **state)
{
    (void)state;
    if (!sl_gl_available())
        skip();
    write_cube();
    run_scene("cube.scene", "cube.mtl", 1);
}

static void test_cow(void **state)
{
    (void)state;
    if (!sl_gl_available())
        skip();
    write_cow();
    run_scene("cow.scene", "cow.mtl", 1);
}

static int teardown(void **state)
{
    (void)state;
    sl_gl_shutdown();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grazing_checkerboard),
        cmocka_unit_test(test_cube),
        cmocka_unit_test(test_cow),
    };
    return cmocka_run_group_tests(tests, NULL, teardown);
}
