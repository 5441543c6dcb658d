/* test_scene.c — the scene file and scenes (src/scene/scene.c, src/scene/scene_parse.c,
 * src/scene/scene_stmt.c).
 *
 * Every statement lands in the right fields, transforms compose in the
 * order written, tessellation overrides and `auto` resolve as documented,
 * the defaults and models/sphere.scene are exactly the canonical scene
 * (README, "Scene files"), and every malformed input gives one error naming the
 * file, the line and the problem.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scene.h"

#define MEM "mem/test.scene" /* name of scenes parsed from strings */

static void parse_ok(sl_scene *s, const char *text)
{
    sl_error err;
    char buf[600];
    sl_error_clear(&err);
    if (sl_scene_parse(s, text, MEM, &err) != SL_OK)
        fail_msg("parse failed: %s\n--- scene:\n%s", sl_error_format(&err, buf, sizeof buf), text);
}

static void parse_bad(const char *text, int line, const char *words)
{
    sl_scene s;
    sl_error err;
    sl_error_clear(&err);
    if (sl_scene_parse(&s, text, MEM, &err) != SL_FAIL)
        fail_msg("parse accepted:\n%s", text);
    assert_string_equal(err.file, MEM);
    if (err.line != line || !strstr(err.msg, words))
        fail_msg("for:\n%s\nwant line %d with '%s', got line %d: %s", text, line, words, err.line,
                 err.msg);
    /* nothing kept, nothing leaked; releasing twice is harmless */
    assert_int_equal(s.nobjects, 0);
    assert_int_equal(s.nmaterials, 0);
    assert_null(s.objects);
    assert_null(s.materials);
    sl_scene_release(&s);
    sl_scene_release(&s);
}

static void assert_v3(sl_vec3 v, double x, double y, double z)
{
    if (fabs(v.x - x) > 1e-6 || fabs(v.y - y) > 1e-6 || fabs(v.z - z) > 1e-6)
        fail_msg("got (%g %g %g), want (%g %g %g)", (double)v.x, (double)v.y, (double)v.z, x, y, z);
}

static void assert_near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("got %.9g, want %.9g (tolerance %g)", got, want, tol);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    assert_int_equal(fclose(f), 0);
}

static void assert_canonical_camera(const sl_camera *c)
{
    assert_v3(c->eye, 0, 0, 3);
    assert_v3(c->at, 0, 0, 0);
    assert_v3(c->up, 0, 1, 0);
    assert_near(tan(c->fovy_degrees * SL_PI / 360.0), 0.5, 1e-7);
    assert_near(c->fovy_degrees, 53.13010235415598, 1e-5);
    assert_near(c->znear, 1.0, 0.0);
    assert_near(c->zfar, 10.0, 0.0);
}

static void test_defaults(void **state)
{
    sl_render_opts d = sl_render_opts_default();
    sl_scene a, b;
    (void)state;
    sl_scene_init(&a);
    parse_ok(&b, "");
    assert_int_equal(b.width, 512);
    assert_int_equal(b.height, 512);
    assert_v3(b.background, 0, 0, 0);
    assert_v3(b.global_ambient, 0, 0, 0);
    assert_canonical_camera(&b.camera);
    assert_canonical_camera(&a.camera);
    assert_int_equal(b.nlights, 0);
    assert_int_equal(b.nobjects, 0);
    assert_int_equal(b.nmaterials, 0);
    assert_int_equal(b.tess_override, -1);
    assert_int_equal(a.tess_override, -1);
    assert_memory_equal(&b.opts, &d, sizeof d);
    assert_memory_equal(&a.opts, &d, sizeof d);
    assert_string_equal(b.path, MEM);
    sl_scene_release(&b);
    sl_scene_release(&a);
}

/* The canonical scene, value by value. */
static void test_canonical_file(void **state)
{
    sl_scene s;
    sl_error err;
    const sl_material *m;
    const sl_light *l;
    const sl_object *o;
    sl_mat4 id = sl_mat4_identity();
    int slices;
    (void)state;
    assert_int_equal(sl_scene_load(&s, "models/sphere.scene", &err), SL_OK);
    assert_int_equal(s.width, 512);
    assert_int_equal(s.height, 512);
    assert_v3(s.background, 0, 0, 0);
    assert_canonical_camera(&s.camera);
    assert_v3(s.global_ambient, 0, 0, 0);
    assert_int_equal(s.nlights, 1);
    l = &s.lights[0];
    assert_int_equal(l->kind, SL_LIGHT_POINT);
    assert_v3(l->position, 2, 2, 5);
    assert_v3(l->ambient, 1, 1, 1);
    assert_v3(l->diffuse, 1, 1, 1);
    assert_v3(l->specular, 1, 1, 1);
    assert_true(l->k0 == 1.0f && l->k1 == 0.0f && l->k2 == 0.0f);
    assert_true(l->spot_cutoff == 180.0f);
    assert_int_equal(s.nobjects, 1);
    o = &s.objects[0];
    assert_int_equal(o->kind, SL_OBJ_SPHERE);
    assert_true(o->radius == 1.0f);
    assert_int_equal(o->tess, 0);
    assert_int_equal(o->back_material, -1);
    assert_memory_equal(&o->model, &id, sizeof id);
    assert_true(o->material >= 0 && o->material < s.nmaterials);
    m = &s.materials[o->material];
    assert_string_equal(m->name, "gray");
    assert_v3(m->ka, 0.2, 0.2, 0.2);
    assert_v3(m->kd, 0.8, 0.8, 0.8);
    assert_v3(m->ks, 1, 1, 1);
    assert_v3(m->ke, 0, 0, 0);
    assert_true(m->n == 50.0f);
    assert_int_equal(s.opts.shading, SL_SHADE_PHONG);
    assert_int_equal(s.opts.specular, SL_SPECULAR_REFLECT);
    assert_int_equal(s.opts.viewer, SL_VIEWER_LOCAL);
    assert_int_equal(s.opts.cull_back, 1);
    assert_int_equal(s.tess_override, -1);
    /* auto: r_px = 256 * 1 / (sqrt(3^2 - 1) * 0.5) */
    assert_near(sl_object_screen_radius(&s, o, 1.0f), 256.0 / (sqrt(8.0) * 0.5), 1e-3);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    /* auto: refined from the cube's 12 triangles (tests/test_tess_auto.c
     * measures its error), the same mesh when built again */
    slices = s.objects[0].mesh.ntris;
    assert_true(slices > 12 && slices <= SL_TESS_AUTO_MAX_TRIANGLES);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(s.objects[0].mesh.ntris, slices);
    sl_scene_release(&s);
}

/* Every scene shipped in models/ loads and builds. */
static void test_models(void **state)
{
    static const char *const files[] = { "models/sphere.scene", "models/torus.scene",
                                         "models/cube.scene", "models/three-lights.scene",
                                         "models/teapot.scene" };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof files / sizeof files[0]; i++) {
        sl_scene s;
        sl_error err;
        char buf[600];
        if (sl_scene_load(&s, files[i], &err) != SL_OK || sl_scene_build(&s, &err) != SL_OK)
            fail_msg("%s", sl_error_format(&err, buf, sizeof buf));
        assert_true(s.nobjects > 0 && s.nlights > 0);
        sl_scene_release(&s);
    }
}

static void test_statements(void **state)
{
    sl_scene s;
    const sl_camera *c = &s.camera;
    (void)state;
    parse_ok(&s, "size 640 480\nbackground 0.1 0.2 0.3\nambient 0.05 0.1 0.15\n"
                 "camera far 50 up 0 0 1 near 0.5 fovy 40 at 1 2 3 eye 4 5 6\n");
    assert_int_equal(s.width, 640);
    assert_int_equal(s.height, 480);
    assert_v3(s.background, 0.1, 0.2, 0.3);
    assert_v3(s.global_ambient, 0.05, 0.1, 0.15);
    assert_v3(c->eye, 4, 5, 6);
    assert_v3(c->at, 1, 2, 3);
    assert_v3(c->up, 0, 0, 1);
    assert_true(c->fovy_degrees == 40.0f && c->znear == 0.5f && c->zfar == 50.0f);
    sl_scene_release(&s);
    /* a partial camera keeps the canonical values it does not name */
    parse_ok(&s, "camera eye 0 0 7");
    assert_v3(c->eye, 0, 0, 7);
    assert_v3(c->up, 0, 1, 0);
    assert_near(c->fovy_degrees, 53.13010235415598, 1e-5);
    sl_scene_release(&s);
}

static void test_lights(void **state)
{
    sl_scene s;
    const sl_light *l = s.lights;
    (void)state;
    parse_ok(&s, "light point 1 2 3 ambient 0.1 0.2 0.3 diffuse 0.4 0.5 0.6 specular 0.7 0.8 0.9"
                 " attenuation 1 0.5 0.25 spot 0 0 -1 exponent 12 cutoff 30\n"
                 "light directional 0 1 1 color 0.5 0.6 0.7\n"
                 "light point 0 0 0 specular 0 0 1 color 1 0 0\n");
    assert_int_equal(s.nlights, 3);
    assert_int_equal(l[0].kind, SL_LIGHT_POINT);
    assert_v3(l[0].position, 1, 2, 3);
    assert_v3(l[0].ambient, 0.1, 0.2, 0.3);
    assert_v3(l[0].diffuse, 0.4, 0.5, 0.6);
    assert_v3(l[0].specular, 0.7, 0.8, 0.9);
    assert_true(l[0].k0 == 1.0f && l[0].k1 == 0.5f && l[0].k2 == 0.25f);
    assert_v3(l[0].spot_direction, 0, 0, -1);
    assert_true(l[0].spot_exponent == 12.0f && l[0].spot_cutoff == 30.0f);
    assert_int_equal(l[1].kind, SL_LIGHT_DIRECTIONAL);
    assert_v3(l[1].position, 0, 1, 1);
    assert_v3(l[1].ambient, 0.5, 0.6, 0.7);
    assert_v3(l[1].diffuse, 0.5, 0.6, 0.7);
    assert_v3(l[1].specular, 0.5, 0.6, 0.7);
    assert_true(l[1].spot_cutoff == 180.0f && l[1].k0 == 1.0f);
    /* an explicit term wins over `color`, whatever the order */
    assert_v3(l[2].ambient, 1, 0, 0);
    assert_v3(l[2].specular, 0, 0, 1);
    sl_scene_release(&s);
}

static void test_materials(void **state)
{
    sl_material d = sl_material_default();
    sl_scene s;
    const sl_material *m = NULL;
    (void)state;
    parse_ok(&s, "material a color 0.5 0.25 1 ka 0.2 kd 0.8 ks 1.0 n 7\n"
                 "material b ks 0.1 0.2 0.3 ka 0.4 0.5 0.6 kd 0.3 ke 0.01 0.02 0.03\n"
                 "material c\n"
                 "material d kd 0.5 color 0 1 0.5\n");
    assert_int_equal(s.nmaterials, 4);
    m = s.materials;
    assert_string_equal(m[0].name, "a");
    assert_v3(m[0].ka, 0.1, 0.05, 0.2);
    assert_v3(m[0].kd, 0.4, 0.2, 0.8);
    assert_v3(m[0].ks, 1, 1, 1); /* specular is not tinted by the colour */
    assert_true(m[0].n == 7.0f);
    assert_v3(m[1].ka, 0.4, 0.5, 0.6);
    assert_v3(m[1].kd, 0.3, 0.3, 0.3);
    assert_v3(m[1].ks, 0.1, 0.2, 0.3);
    assert_v3(m[1].ke, 0.01, 0.02, 0.03);
    assert_v3(m[2].ka, d.ka.x, d.ka.y, d.ka.z);
    assert_v3(m[2].kd, d.kd.x, d.kd.y, d.kd.z);
    assert_v3(m[2].ks, d.ks.x, d.ks.y, d.ks.z);
    assert_true(m[2].n == d.n);
    assert_v3(m[3].kd, 0, 0.5, 0.25); /* colour after kd still multiplies it */
    assert_v3(m[3].ka, 0, d.ka.y, d.ka.z * 0.5);
    sl_scene_release(&s);
}

static void test_default_material(void **state)
{
    sl_material d = sl_material_default();
    sl_scene s;
    (void)state;
    parse_ok(&s, "material red color 1 0 0\nsphere\ncube material red back red\nplane\n");
    assert_int_equal(s.nmaterials, 2);
    assert_string_equal(s.materials[1].name, "default");
    assert_v3(s.materials[1].kd, d.kd.x, d.kd.y, d.kd.z);
    assert_int_equal(s.objects[0].material, 1);
    assert_int_equal(s.objects[1].material, 0);
    assert_int_equal(s.objects[1].back_material, 0);
    assert_int_equal(s.objects[2].material, 1);
    assert_int_equal(s.objects[2].back_material, -1);
    sl_scene_release(&s);
    /* a scene's own "default", even defined after use, is the one used */
    parse_ok(&s, "sphere\nmaterial default color 0 0 1\n");
    assert_int_equal(s.nmaterials, 1);
    assert_int_equal(s.objects[0].material, 0);
    assert_v3(s.materials[0].kd, 0, 0, d.kd.z);
    sl_scene_release(&s);
    /* no object without a material: no implicit entry */
    parse_ok(&s, "material m\nsphere material m\n");
    assert_int_equal(s.nmaterials, 1);
    sl_scene_release(&s);
}

static void test_objects(void **state)
{
    sl_scene s;
    const sl_object *o = NULL;
    (void)state;
    parse_ok(&s, "sphere radius 2.5 tess 7\ntorus tube 0.3 radius 1.5 tess auto\n"
                 "plane size 4 tess 3\ncube size 0.5\nsphere\ntorus\nplane\ncube\n");
    assert_int_equal(s.nobjects, 8);
    o = s.objects;
    assert_int_equal(o[0].kind, SL_OBJ_SPHERE);
    assert_true(o[0].radius == 2.5f && o[0].tess == 7);
    assert_int_equal(o[1].kind, SL_OBJ_TORUS);
    assert_true(o[1].radius == 1.5f && o[1].minor_radius == 0.3f && o[1].tess == 0);
    assert_int_equal(o[2].kind, SL_OBJ_PLANE);
    assert_true(o[2].size == 4.0f && o[2].tess == 3);
    assert_int_equal(o[3].kind, SL_OBJ_CUBE);
    assert_true(o[3].size == 0.5f);
    assert_true(o[4].radius == 1.0f && o[4].tess == 0);
    assert_true(o[5].radius == 1.0f && o[5].minor_radius == 0.25f);
    assert_true(o[6].size == 2.0f && o[7].size == 2.0f);
    assert_int_equal(o[5].line, 6);
    sl_scene_release(&s);
}

static void test_settings(void **state)
{
    sl_scene s;
    (void)state;
    parse_ok(&s, "shading flat\nspecular halfway\nviewer infinite\ninterp affine\n"
                 "lighting gl\ncull none\ntwo_sided on\nseparate_specular on\ntess 9\n");
    assert_int_equal(s.opts.shading, SL_SHADE_FLAT);
    assert_int_equal(s.opts.specular, SL_SPECULAR_HALFWAY);
    assert_int_equal(s.opts.viewer, SL_VIEWER_INFINITE);
    assert_int_equal(s.opts.interp, SL_INTERP_AFFINE);
    assert_int_equal(s.opts.lighting, SL_LIGHTING_GL);
    assert_int_equal(s.opts.cull_back, 0);
    assert_int_equal(s.opts.two_sided, 1);
    assert_int_equal(s.opts.separate_specular, 1);
    assert_int_equal(s.tess_override, 9);
    sl_scene_release(&s);
    parse_ok(&s, "shading gouraud\nshading phong\nspecular reflect\nviewer local\n"
                 "interp perspective\nlighting textbook\ncull back\ntwo_sided off\n"
                 "separate_specular off\ntess auto\n");
    assert_int_equal(s.opts.shading, SL_SHADE_PHONG);
    assert_int_equal(s.opts.specular, SL_SPECULAR_REFLECT);
    assert_int_equal(s.opts.viewer, SL_VIEWER_LOCAL);
    assert_int_equal(s.opts.interp, SL_INTERP_PERSPECTIVE);
    assert_int_equal(s.opts.lighting, SL_LIGHTING_TEXTBOOK);
    assert_int_equal(s.opts.cull_back, 1);
    assert_int_equal(s.opts.two_sided, 0);
    assert_int_equal(s.opts.separate_specular, 0);
    assert_int_equal(s.tess_override, 0);
    sl_scene_release(&s);
    parse_ok(&s, "shading gouraud\n");
    assert_int_equal(s.opts.shading, SL_SHADE_GOURAUD);
    sl_scene_release(&s);
    parse_ok(&s, "shading bishop-weimer\n");
    assert_int_equal(s.opts.shading, SL_SHADE_BISHOP_WEIMER);
    sl_scene_release(&s);
}

static sl_vec3 moved(const sl_object *o, float x, float y, float z)
{
    return sl_mat4_mul_point(&o->model, sl_v3(x, y, z));
}

static void test_transform_order(void **state)
{
    sl_scene s;
    (void)state;
    parse_ok(&s, "sphere translate 1 0 0 scale 2\nsphere scale 2 translate 1 0 0\n"
                 "cube rotate 90 0 0 1 translate 1 0 0\ncube translate 1 0 0 rotate 90 0 0 1\n"
                 "plane scale 1 2 3 translate 0 0 1 translate 0 1 0\n");
    assert_v3(moved(&s.objects[0], 0, 0, 0), 2, 0, 0); /* translated, then scaled */
    assert_v3(moved(&s.objects[1], 0, 0, 0), 1, 0, 0);
    assert_v3(moved(&s.objects[2], 1, 0, 0), 1, 1, 0); /* rotated, then translated */
    assert_v3(moved(&s.objects[3], 1, 0, 0), 0, 2, 0);
    assert_v3(moved(&s.objects[4], 1, 1, 1), 1, 3, 4);
    sl_scene_release(&s);
}

static void test_files(void **state)
{
    char scene_path[512], obj_path[512];
    sl_scene s;
    sl_error err;
    const char *dir;
    (void)state;
    write_text(tu_tmp_path("lib.mtl"), "newmtl shiny\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\n"
                                       "Ks 0.7 0.8 0.9\nNs 33\n");
    write_text(tu_tmp_path("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    snprintf(scene_path, sizeof scene_path, "%s", tu_tmp_path("files.scene"));
    write_text(scene_path, "mtllib lib.mtl\nmesh tri.obj crease 30 material shiny\n"
                           "mesh tri.obj\nsphere material shiny\n");
    assert_int_equal(sl_scene_load(&s, scene_path, &err), SL_OK);
    assert_string_equal(s.path, scene_path);
    assert_int_equal(s.nmaterials, 1);
    assert_string_equal(s.materials[0].name, "shiny");
    assert_v3(s.materials[0].kd, 0.4, 0.5, 0.6);
    assert_true(s.materials[0].n == 33.0f);
    dir = "out/test-tmp/";
    snprintf(obj_path, sizeof obj_path, "%stri.obj", dir);
    assert_string_equal(s.objects[0].path, obj_path);
    assert_true(s.objects[0].crease_degrees == 30.0f);
    assert_int_equal(s.objects[0].material, 0);
    assert_int_equal(s.objects[1].material, -1); /* the mesh's own */
    assert_true(s.objects[1].crease_degrees == 60.0f);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(s.objects[0].mesh.ntris, 1);
    /* rebuilding releases the old meshes first */
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    /* a mesh gone by build time: an error at the line naming it, which
     * names the file too, and nothing half built */
    remove(obj_path);
    assert_int_equal(sl_scene_build(&s, &err), SL_FAIL);
    assert_string_equal(err.file, scene_path);
    assert_int_equal(err.line, 2);
    assert_non_null(strstr(err.msg, "tri.obj"));
    assert_null(s.objects[2].mesh.tri);
    sl_scene_release(&s);
    sl_scene_release(&s);
    /* missing scene file */
    assert_int_equal(sl_scene_load(&s, obj_path, &err), SL_FAIL);
    assert_string_equal(err.file, obj_path);
    assert_int_equal(err.line, 0);
    /* a folder opens but does not read: the reason is told */
    assert_int_equal(sl_scene_load(&s, "models", &err), SL_FAIL);
    assert_string_equal(err.file, "models");
    assert_non_null(strstr(err.msg, "read error: "));
    assert_true(strlen(err.msg) > strlen("read error: "));
}

/* sl_scene_load_stream: the same scene as from the file, named as the
 * caller says, relative paths from the current folder when the name has
 * no folder; errors and NUL bytes as for a file. */
static void test_load_stream(void **state)
{
    static const char text[] = "size 20 10\nmaterial m color 1 0 0\nmesh models/cube.obj material m\n";
    sl_scene s, t;
    sl_error err;
    FILE *f = tmpfile();
    (void)state;
    assert_non_null(f);
    fputs(text, f);
    rewind(f);
    assert_int_equal(sl_scene_load_stream(&s, f, "<stdin>", &err), SL_OK);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    sl_scene_init(&t);
    assert_int_equal(sl_scene_parse(&t, text, "t.scene", &err), SL_OK); /* the same folder */
    assert_int_equal(sl_scene_build(&t, &err), SL_OK);
    assert_int_equal(s.width, 20);
    assert_int_equal(s.nobjects, 1);
    assert_int_equal(s.objects[0].mesh.ntris, t.objects[0].mesh.ntris);
    assert_true(s.objects[0].mesh.ntris == 12);
    assert_string_equal(s.path, "<stdin>");
    sl_scene_release(&s);
    sl_scene_release(&t);
    fclose(f);
    f = tmpfile();
    assert_non_null(f);
    fputs("size 8 8\n\nspherre\n", f);
    rewind(f);
    assert_int_equal(sl_scene_load_stream(&s, f, "<stdin>", &err), SL_FAIL);
    assert_string_equal(err.file, "<stdin>");
    assert_int_equal(err.line, 3);
    fclose(f);
    f = tmpfile();
    assert_non_null(f);
    fwrite("size 8 8\nsph\0ere\n", 1, 18, f);
    rewind(f);
    assert_int_equal(sl_scene_load_stream(&s, f, "<stdin>", &err), SL_FAIL);
    assert_int_equal(err.line, 2);
    assert_non_null(strstr(err.msg, "NUL"));
    fclose(f);
}

static void test_load_bytes(void **state)
{
    char path[512], *text;
    sl_scene s;
    sl_error err;
    size_t i, start;
    (void)state;
    snprintf(path, sizeof path, "%s", tu_tmp_path("nul.scene"));
    {
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        fwrite("size 8 8\r\nsph\0ere\n", 1, 18, f);
        fclose(f);
    }
    assert_int_equal(sl_scene_load(&s, path, &err), SL_FAIL);
    assert_string_equal(err.file, path);
    assert_int_equal(err.line, 2);
    assert_non_null(strstr(err.msg, "NUL"));
    assert_null(s.objects);
    /* CRLF, tabs and trailing comments; a line of exactly 4096 characters */
    text = malloc(8192);
    assert_non_null(text);
    strcpy(text, "size\t8 8\r\nsphere#radius 9\r\n\t cube size 3 # note\n#");
    start = strlen(text) - 1;
    for (i = start + 1; i < start + 4096; i++)
        text[i] = 'x';
    text[i] = 0;
    parse_ok(&s, text);
    assert_int_equal(s.width, 8);
    assert_int_equal(s.nobjects, 2);
    assert_true(s.objects[0].radius == 1.0f && s.objects[1].size == 3.0f);
    sl_scene_release(&s);
    strcat(text, "x\nsphere\n");
    parse_bad(text, 4, "too long");
    free(text);
}

static void test_errors(void **state)
{
    static const struct { const char *text; int line; const char *words; } bad[] = {
        { "spherre", 1, "unknown keyword 'spherre'" },
        { "two-sided on", 1, "unknown keyword 'two-sided' (a scene file spells it 'two_sided')" },
        { "separate-specular on", 1, "spells it 'separate_specular'" },
        { "# c\n\n  size 1 1 1", 3, "too many arguments for 'size'" },
        { "size 512", 1, "needs 2 numbers" },
        { "size 0 512", 1, "1..16384" },
        { "size 512 16385", 1, "1..16384" },
        { "size 512.5 512", 1, "whole number" },
        { "background 1 x 0", 1, "expected a number for 'background', got 'x'" },
        { "background nan 0 0", 1, "not a finite number" },
        { "ambient 0 inf 0", 1, "not a finite number" },
        { "ambient 0 0 1e999", 1, "not a finite number" },
        { "ambient 0 0 0x1p1", 1, "expected a number" },
        { "background 0 0", 1, "needs 3 numbers, got 2" },
        { "background 2 0 0", 1, "0..1" },
        { "ambient -1 0 0", 1, ">= 0" },
        { "camera fovy 180", 1, "fovy" },
        { "camera fovy 0", 1, "fovy" },
        { "camera near 0", 1, "near" },
        { "camera near 5 far 5", 1, "near" },
        { "camera eye 0 0 0 at 0 0 0", 1, "must differ" },
        { "camera eye 0 0 3e38", 1, "too far apart" },
        { "camera eye 3e38 3e38 3e38 at -3e38 0 0", 1, "too far apart" },
        { "camera up 0 3e38 0", 1, "'up' is too long" },
        { "camera up 0 0 2", 1, "parallel" },
        { "camera up 0 0 0", 1, "parallel" },
        { "camera bogus 1", 1, "unknown option 'bogus' for 'camera'" },
        { "camera eye 0 0 1 eye 0 0 2", 1, "given twice" },
        { "light point 1 2", 1, "needs 3 numbers" },
        { "light", 1, "'point' or 'directional'" },
        { "light spot 1 2 3", 1, "got 'spot'" },
        { "light directional 0 0 0", 1, "non-zero" },
        { "light point 0 0 0 attenuation 0 0 0", 1, "not all zero" },
        { "light point 0 0 0 attenuation 1 -1 0", 1, "not all zero" },
        { "light point 0 0 0 spot 0 0 -1", 1, "needs 'cutoff" },
        { "light point 0 0 0 spot 0 0 -1 cutoff 95", 1, "cutoff" },
        { "light point 0 0 0 spot 0 0 0 cutoff 45", 1, "direction" },
        { "light point 0 0 0 cutoff 30", 1, "need 'spot'" },
        { "light point 0 0 0 spot 0 0 -1 cutoff 30 exponent 129", 1, "exponent" },
        { "light directional 0 0 1 spot 0 0 -1 cutoff 30", 1, "directional" },
        { "light point 0 0 0 glow 1", 1, "unknown option 'glow' for 'light'" },
        { "light point 0 0 0 diffuse 1 1 -1", 1, ">= 0" },
        { "material", 1, "needs a name" },
        { "material m ka 0.1 0.2", 1, "1 or 3" },
        { "material m kd", 1, "needs a number" },
        { "material m n -1", 1, "'n' must be >= 0" },
        { "material m ka -0.1", 1, ">= 0" },
        { "material m shiny 1", 1, "unknown option 'shiny' for 'material'" },
        { "material m ka 1 ka 1", 1, "given twice" },
        { "material m\nmaterial m", 2, "already defined" },
        { "material abcdefghijabcdefghijabcdefghijabcdefghijabcdefghijabcdefghijabcd", 1,
          "too long" },
        { "sphere material nosuch", 1, "unknown material 'nosuch'" },
        { "sphere back m\nmaterial m", 1, "unknown material 'm'" },
        { "sphere material", 1, "needs a material name" },
        { "sphere radius -1", 1, "'radius' must be > 0" },
        { "sphere radius 0", 1, "'radius' must be > 0" },
        { "sphere radius", 1, "needs a number" },
        { "sphere tess 1", 1, "too coarse" },
        { "sphere tess 3000", 1, "1..2048" },
        { "sphere tess fine", 1, "whole number" },
        { "sphere tess 0", 1, "1..2048" },
        { "sphere tube 1", 1, "unknown option 'tube' for 'sphere'" },
        { "torus tess 2", 1, "too coarse" },
        { "torus tube 1", 1, "smaller" },
        { "torus tube -0.1", 1, "'tube' must be > 0" },
        { "plane size 0", 1, "'size' must be > 0" },
        { "cube tess 4", 1, "unknown option 'tess' for 'cube'" },
        { "sphere scale 0", 1, "> 0" },
        { "sphere scale -1 1 1", 1, "> 0" },
        { "sphere scale 1 2", 1, "1 or 3" },
        { "sphere rotate 90 0 0 0", 1, "axis" },
        { "sphere rotate 90", 1, "needs 3 numbers" },
        { "sphere translate 1 2 3 4", 1, "unknown option '4' for 'sphere'" },
        { "mesh", 1, "needs a file name" },
        { "mesh nosuch.obj", 1, "cannot open mesh file 'mem/nosuch.obj'" },
        { "mtllib nosuch.mtl", 1, "cannot open material library 'mem/nosuch.mtl'" },
        { "shading smooth", 1, "must be one of flat, gouraud, phong, phong-fast, bishop-weimer, adaptive; got 'smooth'" },
        { "shading", 1, "'shading' must be one of flat, gouraud, phong" },
        { "shading flat phong", 1, "too many arguments" },
        { "specular mirror", 1, "reflect or halfway" },
        { "viewer far", 1, "local or infinite" },
        { "interp linear", 1, "perspective or affine" },
        { "lighting pbr", 1, "textbook or gl" },
        { "cull front", 1, "none or back" },
        { "two_sided yes", 1, "off or on" },
        { "separate_specular 1", 1, "off or on" },
        { "tess 0", 1, "1..2048" },
        { "tess", 1, "needs a whole number" },
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
        parse_bad(bad[i].text, bad[i].line, bad[i].words);
}

/* Error cases that need a file on disk or many lines. */
/* Errors found when the meshes are built: at the object's line, each
 * message once (the shape's name not repeated). */
static void test_build_errors(void **state)
{
    static const struct { const char *text; int line; const char *msg; } cases[] = {
        { "size 8 8\nsphere radius 1e38\n", 2, "sphere: radius must be positive and at most 1e30 (got 1e+38)" },
        { "size 8 8\ncube\ntorus radius 3e38 tube 1e38\n", 3, "torus: radii must be positive and at most 1e30" },
        { "plane size 2e30\n", 1, "plane: size must be positive and at most 1e30" },
        /* refused before any of the 50 M triangles is allocated */
        { "tess 2048\nsphere\ncube\nsphere\nsphere\n", 5,
          "the objects up to this one make 50307084 triangles, more than the limit of 33554432" },
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sl_scene s;
        sl_error err;
        parse_ok(&s, cases[i].text);
        assert_int_equal(sl_scene_build(&s, &err), SL_FAIL);
        assert_string_equal(err.file, MEM);
        assert_int_equal(err.line, cases[i].line);
        if (strncmp(err.msg, cases[i].msg, strlen(cases[i].msg)) != 0)
            fail_msg("for:\n%s\nwant '%s...', got '%s'", cases[i].text, cases[i].msg, err.msg);
        sl_scene_release(&s);
    }
}

static void test_error_limits(void **state)
{
    char *text = malloc(64 * (SL_MAX_OBJECTS + 2)), scene_path[512];
    sl_scene s;
    sl_error err;
    int i;
    (void)state;
    assert_non_null(text);
    text[0] = 0;
    for (i = 0; i <= SL_MAX_LIGHTS; i++)
        strcat(text, "light point 0 0 1\n");
    parse_bad(text, SL_MAX_LIGHTS + 1, "too many lights");
    text[0] = 0;
    for (i = 0; i <= SL_MAX_OBJECTS; i++)
        strcat(text, "cube\n");
    parse_bad(text, SL_MAX_OBJECTS + 1, "too many objects");
    for (i = 0, text[0] = 0; i <= SL_MAX_MATERIALS; i++)
        sprintf(text + strlen(text), "material m%d\n", i);
    parse_bad(text, SL_MAX_MATERIALS + 1, "too many materials");
    free(text);
    /* mesh options, and a material library with a problem inside */
    write_text(tu_tmp_path("one.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write_text(tu_tmp_path("bad.mtl"), "newmtl x\nKd 1 oops 1\n");
    write_text(tu_tmp_path("dup.mtl"), "newmtl m\n");
    snprintf(scene_path, sizeof scene_path, "%s", tu_tmp_path("limits.scene"));
    write_text(scene_path, "\nmesh one.obj crease 200\n");
    assert_int_equal(sl_scene_load(&s, scene_path, &err), SL_FAIL);
    assert_string_equal(err.file, scene_path);
    assert_int_equal(err.line, 2);
    assert_non_null(strstr(err.msg, "'crease' must be 0..180"));
    write_text(scene_path, "mtllib bad.mtl\n");
    assert_int_equal(sl_scene_load(&s, scene_path, &err), SL_FAIL);
    assert_string_equal(err.file, scene_path);
    assert_int_equal(err.line, 1);
    assert_non_null(strstr(err.msg, "bad.mtl"));
    write_text(scene_path, "material m\nmtllib dup.mtl\n");
    assert_int_equal(sl_scene_load(&s, scene_path, &err), SL_FAIL);
    assert_int_equal(err.line, 2);
    assert_non_null(strstr(err.msg, "'m' is already defined"));
    assert_null(s.materials);
}

static int ntris(const sl_scene *s, int i)
{
    return s->objects[i].mesh.ntris;
}

/* Each kind's keyword and least tessellation, from the one table the
 * parser and sl_scene_build both read. */
static void test_object_kinds(void **state)
{
    static const struct { sl_object_kind k; const char *name; int least; } kinds[] = {
        { SL_OBJ_SPHERE, "sphere", 2 }, { SL_OBJ_TORUS, "torus", 3 }, { SL_OBJ_PLANE, "plane", 1 },
        { SL_OBJ_CUBE, "cube", 0 },     { SL_OBJ_MESH, "mesh", 0 },
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        assert_string_equal(sl_object_kind_name(kinds[i].k), kinds[i].name);
        assert_int_equal(sl_object_min_tess(kinds[i].k), kinds[i].least);
    }
    assert_null(sl_object_kind_name((sl_object_kind)5));
    assert_null(sl_object_kind_name((sl_object_kind)-1));
    assert_int_equal(sl_object_min_tess((sl_object_kind)5), 0);
}

static void test_tessellation(void **state)
{
    sl_scene s;
    sl_error err;
    int n;
    (void)state;
    parse_ok(&s, "sphere tess 8\ntorus tess 5\nplane tess 3\ncube\nplane\n"
                 "torus radius 1 tube 0.25 translate 0 0 -2\nsphere translate 0 0 5\n");
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(ntris(&s, 0), 2 * 16 * 7);  /* 8 stacks x 16 slices */
    assert_int_equal(ntris(&s, 1), 2 * 10 * 5);  /* 10 rings x 5 sides */
    assert_int_equal(ntris(&s, 2), 2 * 3 * 3);
    assert_int_equal(ntris(&s, 3), 12);
    /* auto, no light: the plane keeps its quad, nothing to shade wrong */
    assert_int_equal(ntris(&s, 4), 2);
    /* auto torus: its 8 x 4 base refined for its outline on screen */
    assert_true(ntris(&s, 5) > 2 * 8 * 4);
    /* behind the camera: nothing of it is seen, the cube's 12 triangles */
    assert_near(sl_object_screen_radius(&s, &s.objects[6], 1.0f), 0.0, 0.0);
    n = 12;
    assert_int_equal(ntris(&s, 6), n);
    /* the override wins over each object's own tess, auto or not */
    s.tess_override = 4;
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(ntris(&s, 0), 2 * 8 * 3);
    assert_int_equal(ntris(&s, 1), 2 * 8 * 4);
    assert_int_equal(ntris(&s, 2), 2 * 4 * 4);
    assert_int_equal(ntris(&s, 3), 12);
    assert_int_equal(ntris(&s, 6), 2 * 8 * 3);
    s.tess_override = 2; /* too coarse for the torus */
    assert_int_equal(sl_scene_build(&s, &err), SL_FAIL);
    assert_string_equal(err.file, MEM);
    assert_int_equal(err.line, 2);
    assert_null(s.objects[0].mesh.tri);
    sl_scene_release(&s);
}

static void test_screen_radius(void **state)
{
    sl_scene s;
    (void)state;
    parse_ok(&s, "size 300 200\nsphere scale 2\nsphere translate 0 0 -3\nsphere radius 5\n"
                 "sphere scale 1 3 1 translate 1 0 0\n");
    /* r_px = (height/2) R / (sqrt(d^2 - R^2) tan(fovy/2)) */
    assert_near(sl_object_screen_radius(&s, &s.objects[0], 1.0f), 100 * 2 / (sqrt(5.0) * 0.5),
                1e-3);
    assert_near(sl_object_screen_radius(&s, &s.objects[1], 0.5f),
                100 * 0.5 / (sqrt(36 - 0.25) * 0.5), 1e-3);
    assert_near(sl_object_screen_radius(&s, &s.objects[2], 5.0f), 0.0, 0.0); /* eye inside */
    assert_near(sl_object_screen_radius(&s, &s.objects[3], 1.0f),
                100 * 3 / (sqrt(10.0 - 9.0) * 0.5), 1e-2);
    sl_scene_release(&s);
}

static void test_camera_matrices(void **state)
{
    sl_camera c = sl_camera_canonical();
    sl_mat4 v = sl_camera_view(&c), p = sl_camera_projection(&c, 640, 480);
    sl_vec3 e = sl_mat4_mul_point(&v, sl_v3(0, 0, 0));
    (void)state;
    assert_v3(e, 0, 0, -3);                      /* the origin is 3 in front */
    assert_v3(sl_mat4_mul_point(&v, c.eye), 0, 0, 0);
    assert_near(p.m[5], 2.0, 1e-6);              /* 1 / tan(fovy/2) */
    assert_near(p.m[0], 2.0 / (640.0 / 480.0), 1e-6);
    assert_near(p.m[10], -(10.0 + 1.0) / (10.0 - 1.0), 1e-6);
    assert_near(p.m[11], -1.0, 0.0);
}

static void test_render(void **state)
{
    enum { W = 64, H = 48 };
    static uint8_t rgb[W * H * 3], rgb2[W * H * 3];
    static float depth[W * H];
    sl_framebuffer fb;
    sl_render_stats st;
    sl_scene s;
    sl_error err;
    void *scratch;
    size_t bytes;
    int i;
    (void)state;
    parse_ok(&s, "size 64 48\nbackground 0.2 0.4 0.6\n");
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    sl_framebuffer_init(&fb, W, H, rgb, depth);
    memset(rgb, 7, sizeof rgb);
    assert_int_equal(sl_scene_render(&s, &fb, NULL, 0, &st, &err), SL_OK);
    for (i = 0; i < W * H; i++)
        if (rgb[3 * i] != sl_unorm8(0.2f) || rgb[3 * i + 1] != sl_unorm8(0.4f) ||
            rgb[3 * i + 2] != sl_unorm8(0.6f))
            fail_msg("pixel %d is not the background", i);
    assert_int_equal(st.triangles_in, 0);
    sl_scene_release(&s);
    parse_ok(&s, "size 64 48\nlight point 2 2 5\nsphere tess 6\ncube size 0.5 translate 0 0 1.5\n");
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(sl_scene_render(&s, &fb, NULL, 0, &st, &err), SL_OK);
    assert_int_equal(st.triangles_in, ntris(&s, 0) + ntris(&s, 1));
    assert_true(st.triangles_drawn > 0 && st.fragments_tested > 0);
    assert_int_equal(rgb[0], 0); /* a corner stays black */
    assert_true(rgb[3 * (W * H / 2 + W / 2)] > 0);
    /* with scratch: the same pixels */
    bytes = sl_scene_scratch_bytes(&s);
    assert_true(bytes >= sl_scratch_bytes_for(s.objects[0].mesh.nverts));
    scratch = malloc(bytes);
    assert_non_null(scratch);
    sl_framebuffer_init(&fb, W, H, rgb2, depth);
    assert_int_equal(sl_scene_render(&s, &fb, scratch, bytes, &st, &err), SL_OK);
    if (memcmp(rgb, rgb2, sizeof rgb) != 0) {
        tu_write_failure("scene_scratch", W, H, rgb2, rgb, NULL);
        fail_msg("rendering with scratch changed pixels");
    }
    free(scratch);
    sl_scene_release(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_canonical_file),
        cmocka_unit_test(test_models),
        cmocka_unit_test(test_statements),
        cmocka_unit_test(test_lights),
        cmocka_unit_test(test_materials),
        cmocka_unit_test(test_default_material),
        cmocka_unit_test(test_objects),
        cmocka_unit_test(test_settings),
        cmocka_unit_test(test_transform_order),
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_load_bytes),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_load_stream),
        cmocka_unit_test(test_build_errors),
        cmocka_unit_test(test_error_limits),
        cmocka_unit_test(test_object_kinds),
        cmocka_unit_test(test_tessellation),
        cmocka_unit_test(test_screen_radius),
        cmocka_unit_test(test_camera_matrices),
        cmocka_unit_test(test_render),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
