/* test_hostile.c — input written to hurt: colours whose products would
 * overflow, numbers at the edge of single precision, cameras that leave no
 * precision, files that are not regular files, and messages that quote
 * what they were given.  Each is refused with a message that says why (or,
 * at the bound, drawn without a NaN by every method).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>
#include "scanlit/scanlit.h"
#define OBJ_FIXTURE_DIR "hostile"
#include "obj_fixture.h"

#define MEM "mem/hostile.scene"

static void scene_bad(const char *text, int line, const char *words)
{
    sl_scene s;
    sl_error err;
    sl_error_clear(&err);
    if (sl_scene_parse(&s, text, MEM, &err) != SL_FAIL)
        fail_msg("parse accepted:\n%s", text);
    if (err.line != line)
        fail_msg("for:\n%s\nwant line %d, got %d: %s", text, line, err.line, err.msg);
    expect_words(text, err.msg, words);
    sl_scene_release(&s);
}

/* Colours above SL_MAX_COLOR are refused in scenes and MTL files: their
 * products overflow (3e38 * 2 is infinity, and infinity * 0 a NaN). */
static void test_colour_bound(void **state)
{
    sl_material *mats = NULL;
    sl_error err;
    int n = 0;
    const char *path;
    (void)state;
    scene_bad("light point 2 2 5 diffuse 3e38 3e38 3e38\n", 1, "'diffuse'|at most 100000");
    scene_bad("material m kd 2e5\n", 1, "'kd'|at most 100000");
    scene_bad("\nmaterial m color 1 100001 1\n", 2, "'color'|at most 100000");
    scene_bad("ambient 0 0 1e6\n", 1, "'ambient'|at most 100000");
    /* FLT_MAX as printed is a number (out of the colour bound), not "not finite" */
    scene_bad("material m color 3.4028235e38 1 1\n", 1, "'color'|at most 100000");
    scene_bad("material m color 3.5e38 1 1\n", 1, "out of range|3.4028235e38");
    path = write_text("huge.mtl", "newmtl a\nKd 1 2e5 1\n");
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_FAIL);
    assert_int_equal(err.line, 2);
    expect_words(path, err.msg, "Kd|at most 100000");
    free(mats);
}

/* At the bound, with the saturated attenuation (1e20), every term is
 * finite: the lit sphere is white to the bit with every method. */
static void test_colour_bound_saturates(void **state)
{
    const int w = 48, h = 48;
    uint8_t *rgb = malloc((size_t)w * h * 3);
    float *z = malloc((size_t)w * h * sizeof *z);
    int mode, i, covered;
    (void)state;
    assert_non_null(rgb);
    assert_non_null(z);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        char text[512];
        sl_scene s;
        sl_framebuffer fb;
        sl_error err;
        snprintf(text, sizeof text,
                 "size %d %d\nlight point 2 2 5 ambient 1e-5 1e-5 1e-5 diffuse 1e5 1e5 1e5 "
                 "specular 1e5 1e5 1e5 attenuation 1e-30 0 0\n"
                 "material m color 1e5 1e5 1e5 ka 1e5 kd 1e5 ks 1e5 ke 1e5 1e5 1e5 n 1e5\n"
                 "sphere tess 8 material m\nshading %s\n", w, h, sl_shading_name(mode));
        if (sl_scene_parse(&s, text, MEM, &err) != SL_OK || sl_scene_build(&s, &err) != SL_OK)
            fail_msg("%s", err.msg);
        sl_framebuffer_init(&fb, w, h, rgb, z);
        assert_int_equal(sl_scene_render(&s, &fb, NULL, 0, NULL, &err), SL_OK);
        for (i = 0, covered = 0; i < w * h; i++) {
            if (!(z[i] < 1.0f))
                continue;
            covered++;
            if (rgb[3 * i] != 255 || rgb[3 * i + 1] != 255 || rgb[3 * i + 2] != 255)
                fail_msg("%s: pixel %d is %d %d %d, want white", sl_shading_name(mode), i,
                         rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
        }
        assert_true(covered > w * h / 4);
        sl_scene_release(&s);
    }
    free(rgb);
    free(z);
}

/* The camera's refusals name the actual trouble. */
static void test_camera_words(void **state)
{
    (void)state;
    scene_bad("camera eye 1e-45 0 0 at 0 0 0\n", 1, "too close together|1e-19");
    scene_bad("camera eye -1e30 0 0 at 1e30 0 0\n", 1, "too far apart|1e19");
    scene_bad("camera up 0 1e-30 0\n", 1, "'up' is too short");
    scene_bad("camera up 0 1e30 0\n", 1, "'up' is too long");
    /* depth 1 - near/z rounds to 1 past near x 2^24: a blank image */
    scene_bad("camera near 1e-8 far 10\n", 1, "far/near|at most 1e+07");
    {
        sl_scene s;
        sl_error err;
        assert_int_equal(sl_scene_parse(&s, "camera near 1e-6 far 10\n", MEM, &err), SL_OK);
        sl_scene_release(&s);
    }
}

/* Too narrow a view is refused; an object so large that the near plane's
 * cut through it loses single precision is drawn with a warning naming
 * the bound (a plane of 3e8 at near 1 drew nothing, silently). */
static void test_clip_precision(void **state)
{
    sl_scene s;
    sl_error err;
    (void)state;
    scene_bad("camera fovy 1e-20\n", 1, "'fovy'|at least 1e-05");
    assert_int_equal(sl_scene_parse(&s, "size 16 16\ncamera eye 0 3 3 at 0 0 0\nsphere\n"
                                        "plane size 3e8\n", MEM, &err), SL_OK);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(sl_scene_precision_warning(&s, &err), 1);
    assert_int_equal(err.line, 4);
    expect_words("plane", err.msg, "warning:|near x 2^24 = 1.67772e+07");
    sl_scene_release(&s);
    assert_int_equal(sl_scene_parse(&s, "size 16 16\ncamera eye 0 3 3 at 0 0 0 near 100 far 1e4\n"
                                        "plane size 3e8\n", MEM, &err), SL_OK);
    assert_int_equal(sl_scene_build(&s, &err), SL_OK);
    assert_int_equal(sl_scene_precision_warning(&s, &err), 0);
    sl_scene_release(&s);
}

/* One rule for numbers: hexadecimal floats are refused by the OBJ and MTL
 * readers as by the scene format. */
static void test_hex_floats(void **state)
{
    (void)state;
    scene_bad("camera fovy 0x1p5\n", 1, "expected a number");
    expect_error("hex.obj", "v 0x1p-1 0 0\n", 1, "0x1p-1|not a (decimal) number");
    write_text("hex.mtl", "newmtl a\nKd 0X1P0\n");
    write_text("hexmtl.obj", "mtllib hex.mtl\n" V3 "f 1 2 3\n");
    expect_error_at(tmp_path("hexmtl.obj"), 30.0f, tmp_path("hex.mtl"), 2, "0X1P0");
}

/* Exactly 65535 materials in an OBJ's MTL (65536 with the default) is
 * refused in words that count the default. */
static void test_material_count_words(void **state)
{
    const int max = 65535;
    char *text = malloc((size_t)max * 16 + 64);
    size_t len = 0;
    int i;
    (void)state;
    assert_non_null(text);
    for (i = 0; i < max; i++)
        len += (size_t)sprintf(text + len, "newmtl m%d\n", i);
    write_bytes("max.mtl", text, len);
    write_text("max.obj", "mtllib max.mtl\n" V3 "f 1 2 3\n");
    expect_error_at(tmp_path("max.obj"), 30.0f, tmp_path("max.mtl"), max,
                    "more than 65535 materials in all|the OBJ's default");
    free(text);
}

/* A FIFO as a mesh or an MTL file is refused at once, not waited on. */
static void test_fifo_refused(void **state)
{
    const char *fifo = tmp_path("fifo.obj");
    (void)state;
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    expect_error_at(fifo, 30.0f, fifo, 0, "not a regular file");
    unlink(tmp_path("fifo.mtl"));
    assert_int_equal(mkfifo(tmp_path("fifo.mtl"), 0600), 0);
    write_text("usefifo.obj", "mtllib fifo.mtl\n" V3 "f 1 2 3\n");
    expect_error_at(tmp_path("usefifo.obj"), 30.0f, tmp_path("fifo.mtl"), 0,
                    "not a regular file");
    unlink(fifo);
    unlink(tmp_path("fifo.mtl"));
}

/* Control bytes quoted from a file come out escaped; a file that is
 * plainly not OBJ or MTL (its first keyword unknown) is not quoted. */
static void test_messages_quote_safely(void **state)
{
    sl_material *mats = NULL;
    sl_error err;
    int n = 0;
    const char *path;
    (void)state;
    expect_error("esc.obj", V3 "f 1 2 3\n\x1b[2J\x7f\xc3\xa9 1 2\n", 5, "'\\x1b[2J\\x7f\\xc3\\xa9'");
    expect_error("escf.obj", V3 "f 1 2 \x1b]0;x\x07\n", 4, "\\x1b]0;x\\x07");
    scene_bad("shading \x1b[31mred\n", 1, "\\x1b[31mred");
    path = write_text("passwd.obj", "root:x:0:0:root:/root:/bin/bash\nv 0 0 0\n");
    expect_error_at(path, 30.0f, path, 1, "not an OBJ file");
    {
        sl_mesh m;
        assert_int_equal(sl_mesh_load_obj(&m, path, 30.0f, &err), SL_FAIL);
        assert_null(strstr(err.msg, "root"));
    }
    path = write_text("passwd.mtl", "\n# x\nroot:x:0:0:root:/root:/bin/bash\n");
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_FAIL);
    assert_int_equal(err.line, 3);
    expect_words(path, err.msg, "not an MTL file");
    assert_null(strstr(err.msg, "root"));
    free(mats);
    /* once the file has shown itself to be OBJ, an unknown keyword is quoted */
    expect_error("unknown.obj", V3 "frob 1\n", 4, "unknown keyword 'frob'");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_colour_bound),
        cmocka_unit_test(test_colour_bound_saturates),
        cmocka_unit_test(test_camera_words),
        cmocka_unit_test(test_clip_precision),
        cmocka_unit_test(test_hex_floats),
        cmocka_unit_test(test_material_count_words),
        cmocka_unit_test(test_fifo_refused),
        cmocka_unit_test(test_messages_quote_safely),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
