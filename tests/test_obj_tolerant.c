/* test_obj_tolerant.c — the OBJ and MTL loaders (src/io/obj.c, mtl.c,
 * objtext.c, obj_tri.c) on what real exporters write: statements legal but
 * not drawable are skipped with one warning a kind, naming the first line
 * and counting the lines; exporters' spellings are read as they mean them;
 * concave and non-planar polygons are cut into triangles that cover the
 * polygon and nothing else.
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
#define OBJ_FIXTURE_DIR "obj_tolerant"
#include "obj_fixture.h"

/* Loads text as name, which must succeed, its warnings into *w. */
static void load_warn(sl_mesh *m, const char *name, const char *text, sl_warnings *w)
{
    sl_error err;
    char buf[600];
    const char *path = write_text(name, text);
    sl_warnings_clear(w);
    if (sl_mesh_load_obj_warn(m, path, 30.0f, w, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, buf, sizeof buf));
}

/* The one warning holding every '|'-separated word of want, at `line` of a
 * file whose name ends in `file`; fails when there is none or several. */
static void expect_warning(const sl_warnings *w, const char *file, int line, const char *want)
{
    char words[256], *tok, *save = NULL;
    int i, found = -1;
    for (i = 0; i < w->count; i++) {
        int all = 1;
        snprintf(words, sizeof words, "%s", want);
        for (tok = strtok_r(words, "|", &save); tok; tok = strtok_r(NULL, "|", &save))
            all &= strstr(w->item[i].msg, tok) != NULL;
        if (!all)
            continue;
        if (found >= 0)
            fail_msg("two warnings with '%s': '%s' and '%s'", want, w->item[found].msg,
                     w->item[i].msg);
        found = i;
    }
    if (found < 0)
        fail_msg("no warning with '%s' (%d warnings%s%s)", want, w->count,
                 w->count ? ", the first: " : "", w->count ? w->item[0].msg : "");
    assert_int_equal(strncmp(w->item[found].msg, "warning: ", 9), 0);
    assert_int_equal(w->item[found].line, line);
    {
        size_t n = strlen(w->item[found].file), k = strlen(file);
        assert_true(n >= k && strcmp(w->item[found].file + n - k, file) == 0);
    }
}

static void test_skipped_kinds_warn_once(void **state)
{
    sl_mesh m;
    sl_warnings w;
    (void)state;
    load_warn(&m, "skips.obj",
              "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0\nv 1 1 0 0 0 1\n" /* 1-4 */
              "vt 0 0\nvt 1 0\n"                                       /* 5-6 */
              "l 1 2\nl 2 3\np 1\n"                                    /* 7-9 */
              "cstype bezier\ndeg 3\ncurv 0 1 1 2 3 4\nparm u 0 1\nend\n" /* 10-14 */
              "bevel on\nf 1 2 3\nf 2 4 3\nl 3 4\n"                    /* 15-18 */
              "csh rm -rf /tmp/nothing\ncall other.obj\n",            /* 19-20 */
              &w);
    assert_int_equal(m.ntris, 2);
    assert_int_equal(w.count, 5); /* vt is read, not skipped */
    expect_warning(&w, "skips.obj", 19, "'csh'|not read or run|2 lines");
    expect_warning(&w, "skips.obj", 7, "'l'|line and point elements|4 lines skipped|first here");
    expect_warning(&w, "skips.obj", 10, "'cstype'|free-form|5 lines skipped");
    expect_warning(&w, "skips.obj", 1, "vertex colours|3 lines skipped");
    expect_warning(&w, "skips.obj", 15, "'bevel'|1 line skipped");
    sl_mesh_release(&m);
    /* the same file without them warns of nothing */
    load_warn(&m, "clean.obj", V3 "f 1 2 3\n", &w);
    assert_int_equal(w.count, 0);
    sl_mesh_release(&m);
}

static void test_mtl_skipped_kinds(void **state)
{
    sl_mesh m;
    sl_warnings w;
    (void)state;
    write_text("maps.mtl", "newmtl red paint\nKd 1 0 0\nillum 2\nmap_Kd red.png\n"
                           "map_Ks -s 1 1 1 s.png\nd 0.5\nfoo 1\nbar\nNi 1.5\n"
                           "newmtl b\nKd 0 0 1\nillum 1\n");
    load_warn(&m, "maps.obj", "mtllib maps.mtl\n" V3 "usemtl red paint\nf 1 2 3\n", &w);
    assert_int_equal(w.count, 6);
    /* maps are read; their files are missing: one warning each, drawn untextured */
    expect_warning(&w, "maps.mtl", 4, "map_Kd: cannot open|red.png|drawn without it");
    expect_warning(&w, "maps.mtl", 5, "map_Ks: cannot open|s.png");
    expect_warning(&w, "maps.mtl", 3, "'illum'|illumination models|2 lines");
    expect_warning(&w, "maps.mtl", 6, "'d'|transparency is not drawn|1 line");
    expect_warning(&w, "maps.mtl", 7, "'foo'|unknown MTL statement|2 lines");
    expect_warning(&w, "maps.mtl", 9, "'Ni'|1 line");
    /* a name written with a space is one name */
    assert_non_null(m.tri_material);
    assert_true(m.materials[m.tri_material[0]].kd.x == 1.0f);
    assert_string_equal(m.materials[m.tri_material[0]].name, "red paint");
    sl_mesh_release(&m);
}

static void test_missing_library_and_unknown_material(void **state)
{
    sl_mesh m;
    sl_warnings w;
    sl_material def = sl_material_default();
    (void)state;
    load_warn(&m, "nolib.obj", V3 "mtllib gone.mtl\nusemtl red\nf 1 2 3\nusemtl red\n"
              "usemtl blue\nf 1 3 2\n", &w);
    assert_int_equal(m.ntris, 2);
    assert_int_equal(w.count, 2);
    expect_warning(&w, "nolib.obj", 4, "mtllib|cannot open|gone.mtl|default material");
    expect_warning(&w, "nolib.obj", 5, "'red'|no such material|default material|3 lines");
    /* no material was found: the draw call's (or the default) applies */
    assert_true(m.tri_material == NULL || m.materials[m.tri_material[1]].kd.x == def.kd.x);
    sl_mesh_release(&m);
    /* an unknown name among known ones: those triangles take materials[0] */
    write_text("one.mtl", "newmtl blue\nKd 0 0 1\n");
    load_warn(&m, "mixed.obj", "mtllib one.mtl\n" V3 "usemtl blue\nf 1 2 3\nusemtl red\n"
              "f 1 3 2\nusemtl\nf 2 3 1\n", &w);
    assert_int_equal(w.count, 1);
    expect_warning(&w, "mixed.obj", 7, "'red'|1 line");
    assert_non_null(m.tri_material);
    assert_string_equal(m.materials[m.tri_material[0]].name, "blue");
    assert_int_equal(m.tri_material[1], 0);
    assert_int_equal(m.tri_material[2], 0); /* `usemtl` alone: the default */
    assert_true(m.materials[0].kd.x == def.kd.x && m.materials[0].n == def.n);
    sl_mesh_release(&m);
}

static void test_exporter_spellings(void **state)
{
    sl_mesh m;
    sl_warnings w;
    (void)state;
    load_warn(&m, "spell.obj",
              "\xef\xbb\xbfv 0 0 0\n"          /* a byte order mark */
              "o Cube.001\ng group one\n"
              "v 1 0 0\nv 0 1 \\\n 0\n"        /* a continued line */
              "v 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
              "s\nusemtl\n"
              "f +1 +2 +3\n"
              "f 2/2/ 4/1/ 3/3/\n"
              "f 1/1/1 2/2/1 \\\r\n 4/3/1\n",
              &w);
    assert_int_equal(m.ntris, 3);
    assert_true(near3(tpos(&m, 0, 0), sl_v3(0, 0, 0), 1e-9f));
    assert_true(near3(tpos(&m, 0, 2), sl_v3(0, 1, 0), 1e-9f));
    assert_true(near3(tpos(&m, 1, 1), sl_v3(1, 1, 0), 1e-9f));
    assert_true(near3(tpos(&m, 2, 2), sl_v3(1, 1, 0), 1e-9f));
    /* `s` alone is `s off`: flat, the face's own normal */
    assert_true(near3(tnrm(&m, 0, 0), sl_v3(0, 0, 1), 1e-6f));
    assert_int_equal(w.count, 0); /* the vt lines are read */
    sl_mesh_release(&m);
}

static void test_zero_normal_is_computed(void **state)
{
    sl_mesh m;
    sl_warnings w;
    (void)state;
    load_warn(&m, "vn0.obj", "v 0 0 0\nv 0 0 1\nv 0 1 0\nvn 0 0 0\nvn 1 0 0\nvn 0 0 0\n"
              "f 1//1 2//1 3//1\nf 1//2 3//2 2//2\n", &w);
    assert_int_equal(m.ntris, 2);
    /* the face x = 0 wound 1 2 3 faces -x: its computed normal */
    assert_true(near3(tnrm(&m, 0, 0), sl_v3(-1, 0, 0), 1e-6f));
    assert_true(near3(tnrm(&m, 1, 0), sl_v3(1, 0, 0), 1e-6f)); /* the vn given */
    assert_int_equal(w.count, 1);
    expect_warning(&w, "vn0.obj", 4, "zero-length normal|computed|2 lines");
    sl_mesh_release(&m);
}

/* ---- polygons: triangles that cover the polygon, and only it ---------- */

/* Whether (x, y) is inside the simple polygon px, py (n corners). */
static int inside(const double *px, const double *py, int n, double x, double y)
{
    int i, j, in = 0;
    for (i = 0, j = n - 1; i < n; j = i++)
        if ((py[i] > y) != (py[j] > y) &&
            x < (px[j] - px[i]) * (y - py[i]) / (py[j] - py[i]) + px[i])
            in = !in;
    return in;
}

static double poly_area(const double *px, const double *py, int n)
{
    double a = 0.0;
    int i;
    for (i = 0; i < n; i++)
        a += px[i] * py[(i + 1) % n] - px[(i + 1) % n] * py[i];
    return 0.5 * a;
}

/* The polygon (z = 0 plane, counter-clockwise) as one face, corner 0 first. */
static void polygon_file(char *buf, size_t size, const double *px, const double *py, int n,
                         const double *pz)
{
    size_t k = 0;
    int i;
    for (i = 0; i < n; i++)
        k += (size_t)snprintf(buf + k, size - k, "v %.9g %.9g %.9g\n", px[i], py[i],
                              pz ? pz[i] : 0.0);
    k += (size_t)snprintf(buf + k, size - k, "f");
    for (i = 0; i < n; i++)
        k += (size_t)snprintf(buf + k, size - k, " %d", i + 1);
    snprintf(buf + k, size - k, "\n");
}

/* The triangles of m cover the polygon exactly: n - 2 of them, each wound
 * counter-clockwise (seen from +z) with its centroid inside, their areas
 * adding up to the polygon's.  A fan from corner 0 fails each shape below. */
static void expect_cover(const sl_mesh *m, const double *px, const double *py, int n)
{
    double sum = 0.0;
    int t;
    assert_int_equal(m->ntris, n - 2);
    for (t = 0; t < m->ntris; t++) {
        sl_vec3 a = tpos(m, t, 0), b = tpos(m, t, 1), c = tpos(m, t, 2);
        double area = 0.5 * (((double)b.x - a.x) * ((double)c.y - a.y) -
                             ((double)b.y - a.y) * ((double)c.x - a.x));
        double cx = ((double)a.x + b.x + c.x) / 3.0, cy = ((double)a.y + b.y + c.y) / 3.0;
        if (area < -1e-9)
            fail_msg("triangle %d is wound clockwise (area %g)", t, area);
        if (area > 1e-9 && !inside(px, py, n, cx, cy))
            fail_msg("triangle %d's centroid (%g, %g) is outside the polygon", t, cx, cy);
        sum += area;
    }
    if (fabs(sum - poly_area(px, py, n)) > 1e-5)
        fail_msg("triangles cover %g, the polygon %g", sum, poly_area(px, py, n));
}

/* An L: a fan from corner 0, (2, 0), covers the notch (a pentagon). */
static const double L_x[] = {2, 2, 1, 1, 0, 0}, L_y[] = {0, 1, 1, 2, 2, 0};

/* A five-pointed star from a tip, 10 corners. */
static void star(double *x, double *y)
{
    int i;
    for (i = 0; i < 10; i++) {
        double r = i % 2 ? 0.4 : 1.0, a = SL_PI / 2 + i * SL_PI / 5;
        x[i] = r * cos(a);
        y[i] = r * sin(a);
    }
}

static void test_concave_faces_ear_clipped(void **state)
{
    char text[2048];
    double sx[10], sy[10];
    double cx[] = {0, 3, 3, 2, 2, 1, 1, 0}, cy[] = {0, 0, 2, 2, 1, 1, 2, 2}; /* a U */
    sl_mesh m;
    sl_warnings w;
    (void)state;
    polygon_file(text, sizeof text, L_x, L_y, 6, NULL);
    load_warn(&m, "L.obj", text, &w);
    expect_cover(&m, L_x, L_y, 6);
    assert_int_equal(w.count, 0);
    sl_mesh_release(&m);
    star(sx, sy);
    polygon_file(text, sizeof text, sx, sy, 10, NULL);
    load_warn(&m, "star.obj", text, &w);
    expect_cover(&m, sx, sy, 10);
    sl_mesh_release(&m);
    polygon_file(text, sizeof text, cx, cy, 8, NULL);
    load_warn(&m, "U.obj", text, &w);
    expect_cover(&m, cx, cy, 8);
    sl_mesh_release(&m);
}

/* A non-planar L (corners lifted in z) is cut in its best-fit plane: its
 * shadow on z = 0 is still covered exactly; and a polygon in the plane
 * x = 0 is cut as well as one in z = 0. */
static void test_non_planar_faces(void **state)
{
    char text[2048];
    double z[] = {0.1, -0.1, 0.1, -0.1, 0.1, -0.1};
    sl_mesh m, turned;
    sl_warnings w;
    int t, k;
    (void)state;
    polygon_file(text, sizeof text, L_x, L_y, 6, z);
    load_warn(&m, "L_bent.obj", text, &w);
    expect_cover(&m, L_x, L_y, 6);
    /* the same L in the plane x = 0 (x -> y, y -> z): the same corners */
    {
        size_t n = 0;
        int i;
        for (i = 0; i < 6; i++)
            n += (size_t)snprintf(text + n, sizeof text - n, "v 0 %g %g\n", L_x[i], L_y[i]);
        snprintf(text + n, sizeof text - n, "f 1 2 3 4 5 6\n");
    }
    load_warn(&turned, "L_x0.obj", text, &w);
    assert_int_equal(turned.ntris, 4);
    for (t = 0; t < 4; t++)
        for (k = 0; k < 3; k++) {
            assert_true(tpos(&turned, t, k).y == tpos(&m, t, k).x);
            assert_true(tpos(&turned, t, k).z == tpos(&m, t, k).y);
        }
    sl_mesh_release(&m);
    sl_mesh_release(&turned);
}

/* A convex polygon is still the fan every reader makes, and so is a
 * pentagram, which turns left everywhere but twice around, is not (it is
 * cut as ear clipping finds it, silently); a bow tie, whose lobes cancel
 * to no plane, is fanned with one warning. */
static void test_convex_fan_and_crossing_fallback(void **state)
{
    sl_mesh m;
    sl_warnings w;
    (void)state;
    load_warn(&m, "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", &w);
    assert_true(near3(tpos(&m, 0, 0), sl_v3(0, 0, 0), 1e-9f));
    assert_true(near3(tpos(&m, 1, 0), sl_v3(0, 0, 0), 1e-9f));
    assert_true(near3(tpos(&m, 1, 2), sl_v3(0, 1, 0), 1e-9f));
    assert_int_equal(w.count, 0);
    sl_mesh_release(&m);
    /* a pentagram: every turn to the left, but twice around */
    {
        char text[1024];
        double x[5], y[5];
        int i;
        for (i = 0; i < 5; i++) {
            x[i] = cos(SL_PI / 2 + i * 4 * SL_PI / 5);
            y[i] = sin(SL_PI / 2 + i * 4 * SL_PI / 5);
        }
        polygon_file(text, sizeof text, x, y, 5, NULL);
        strcat(text, "f 1 2 3\nv 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nf 6 7 9 8\n");
        load_warn(&m, "cross.obj", text, &w);
    }
    assert_int_equal(m.ntris, 3 + 1 + 2);
    assert_int_equal(w.count, 1);
    expect_warning(&w, "cross.obj", 12, "ear clipping|fanned|1 face,");
    sl_mesh_release(&m);
}

/* Pixels the polygon (z = 0, centred on (cx, cy)) covers when drawn from
 * 10 units away with a 20 degree field of view, 256 x 256; *scale: pixels
 * a unit there. */
static long drawn_coverage(const char *name, const double *px, const double *py, int n,
                           double cx, double cy, double *scale)
{
    char text[2048], obj[64], scn[64];
    sl_scene s;
    sl_error err;
    sl_framebuffer fb;
    static uint8_t rgb[256 * 256 * 3];
    static float depth[256 * 256];
    long covered = 0, i;
    snprintf(obj, sizeof obj, "%s.obj", name);
    snprintf(scn, sizeof scn, "%s.scene", name);
    polygon_file(text, sizeof text, px, py, n, NULL);
    write_text(obj, text);
    snprintf(text, sizeof text, "size 256 256\ncamera eye %g %g 10 at %g %g 0 fovy 20 near 1 "
             "far 100\nlight directional 0 0 1\nmesh %s\nshading flat\n", cx, cy, cx, cy, obj);
    write_text(scn, text);
    assert_int_equal(sl_scene_load(&s, tmp_path(scn), &err), SL_OK);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    sl_framebuffer_init(&fb, 256, 256, rgb, depth);
    assert_int_equal(sl_scene_render(&s, &fb, NULL, 0, NULL, &err), SL_OK);
    for (i = 0; i < 256 * 256; i++)
        covered += depth[i] < 1.0f;
    sl_scene_release(&s);
    /* the plane z = 0 at distance 10: 256 pixels span 2 * 10 * tan(10 deg) */
    *scale = 256.0 / (20.0 * tan(10.0 * SL_PI / 180.0));
    return covered;
}

/* The covered pixels are the polygon's area within a pixel-wide band
 * along its outline.  A fan from corner 0 covers the L's notch too (a
 * pentagon: 17 319 pixels for 15 809), and a fan from a
 * star's tip covers some of what lies between its points (8 732 for 6 195). */
static void expect_drawn_area(const char *name, const double *px, const double *py, int n,
                              double cx, double cy)
{
    double scale, want, band = 0.0;
    long covered = drawn_coverage(name, px, py, n, cx, cy, &scale);
    int i;
    for (i = 0; i < n; i++)
        band += hypot(px[(i + 1) % n] - px[i], py[(i + 1) % n] - py[i]);
    band *= scale;
    want = poly_area(px, py, n) * scale * scale;
    if (fabs((double)covered - want) > band)
        fail_msg("%s: %ld pixels covered, the polygon has %.0f (within %.0f)", name, covered,
                 want, band);
}

static void test_concave_face_coverage(void **state)
{
    double sx[10], sy[10];
    (void)state;
    expect_drawn_area("L_draw", L_x, L_y, 6, 1.0, 1.0);
    star(sx, sy);
    expect_drawn_area("star_draw", sx, sy, 10, 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_skipped_kinds_warn_once),
        cmocka_unit_test(test_mtl_skipped_kinds),
        cmocka_unit_test(test_missing_library_and_unknown_material),
        cmocka_unit_test(test_exporter_spellings),
        cmocka_unit_test(test_zero_normal_is_computed),
        cmocka_unit_test(test_concave_faces_ear_clipped),
        cmocka_unit_test(test_non_planar_faces),
        cmocka_unit_test(test_convex_fan_and_crossing_fallback),
        cmocka_unit_test(test_concave_face_coverage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
