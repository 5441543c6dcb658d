/* test_obj_errors.c — the OBJ loader (src/io/obj.c) on bad input: each kind
 * of mistake must give one error naming the file and the line, with a
 * message that says what is wrong, and leave the mesh empty.
 *
 * The loader is compiled into this test with small mesh limits, so the
 * "more than N vertices / triangles" errors are reached with files of a
 * few hundred kilobytes.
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

#define SL_MAX_MESH_VERTICES 20000
#define SL_MAX_MESH_TRIANGLES 20000
#include "../src/io/obj.c"
#include "../src/io/mtl.c"
#include "obj_fixture.h"

typedef struct bad_case {
    const char *name, *text;
    int line;
    const char *want;
} bad_case;

static void run_cases(const bad_case *c, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        expect_error(c[i].name, c[i].text, c[i].line, c[i].want);
}

static void test_bad_statements(void **state)
{
    static const bad_case cases[] = {
        {"unknown.obj", "v 0 0 0\nfoo 1 2\n", 2, "unknown keyword 'foo'"},
        {"upper.obj", "V 0 0 0\n", 1, "unknown keyword 'V'"},
        {"v2.obj", "v 1 2\n", 1, "v takes 3 numbers|got 2"},
        {"v5.obj", "# x\nv 1 2 3 4 5\n", 2, "v takes 3 numbers|got 5"},
        {"vn2.obj", "vn 1 0\n", 1, "vn takes 3 numbers|got 2"},
        {"vt0.obj", "vt\n", 1, "vt takes 1 to 3 numbers|got 0"},
        {"vt4.obj", "vt 1 2 3 4\n", 1, "vt takes 1 to 3 numbers|got 4"},
        {"nonnum.obj", "v 1 x 3\n", 1, "'x' is not a number"},
        {"trailing.obj", "v 1 2 3abc\n", 1, "'3abc' is not a number"},
        {"comma.obj", "v 1,5 2 3\n", 1, "'1,5' is not a number"},
        {"nan.obj", "v nan 0 0\n", 1, "'nan' is not a finite number"},
        {"inf.obj", "v 0 -inf 0\n", 1, "'-inf' is not a finite number"},
        {"vninf.obj", "vn 0 0 infinity\n", 1, "'infinity' is not a finite number"},
        {"vtnan.obj", "vt NAN\n", 1, "'NAN' is not a finite number"},
        {"big.obj", "v 1e39 0 0\n", 1, "'1e39' is out of range"},
        {"bigger.obj", "v 0 0 -1e999\n", 1, "'-1e999' is out of range"},
        {"s2arg.obj", "s 1 2\n", 1, "s takes one argument"},
        {"sx.obj", "s x\n", 1, "group number|'x'"},
        {"sneg.obj", "s -1\n", 1, "group number|'-1'"},
        {"shuge.obj", "s 99999999999\n", 1, "group number"},
        {"mtllib0.obj", "mtllib\n", 1, "mtllib takes at least one file"},
        /* a '#' inside a token is part of it: no comment, a bad number */
        {"hashnum.obj", "v 0 1 1.#QNAN\n", 1, "'1.#QNAN' is not a number"},
        {"hashinf.obj", "v 0 1 1.#INF\n", 1, "'1.#INF' is not a number"},
        {"hashidx.obj", V3 "f 1 2 3#x\n", 4, "bad face corner '3#x'"},
        {"bomhash.obj", "\xef\xbb\xbfv 0 0 0#\n", 1, "'0#' is not a number"},
        /* truncated files */
        {"cont_eof.obj", V3 "f 1 2 \\\n", 4, "ends inside a line continued|truncated"},
        {"cont_eof2.obj", V3 "f 1 2 3 \\", 4, "ends inside a line continued"},
        {"trunc_f.obj", V3 "f 1 2", 4, "face has 2 corners"},
        {"trunc_v.obj", V3 "f 1 2 3\nv 0 0", 5, "v takes 3 numbers|got 2"},
        /* a continued statement is named by its first line */
        {"cont_bad.obj", V3 "v 1 \\\n 2 x\n", 4, "'x' is not a number"},
    };
    (void)state;
    run_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_bad_faces(void **state)
{
    static const bad_case cases[] = {
        {"f_zero.obj", V3 "f 0 1 2\n", 4, "index 0|'0'|counts from 1"},
        {"f_range.obj", V3 "f 1 2 4\n", 4, "vertex index|'4'|out of range|3 defined"},
        {"f_neg.obj", V3 "f -4 1 2\n", 4, "vertex index|'-4'|out of range"},
        {"f_early.obj", "f 1 2 3\n" V3, 1, "vertex index|out of range|0 defined"},
        {"f_huge.obj", V3 "f 99999999999999999999 1 2\n", 4, "vertex index|out of range"},
        {"f_nrange.obj", V3 "vn 0 0 1\nf 1//1 2//1 3//2\n", 5, "normal index|'3//2'|out of range"},
        {"f_vtrange.obj", V3 "f 1/1 2/1 3/1\n", 4, "texture coordinate index|out of range|0 defined"},
        {"f_two.obj", V3 "f 1 2\n", 4, "face has 2 corners|at least 3"},
        {"f_none.obj", V3 "f\n", 4, "face has 0 corners"},
        {"f_slashes.obj", V3 "vt 0\nvn 0 0 1\nf 1/1/1/1 2 3\n", 6, "bad face corner '1/1/1/1'"},
        {"f_alpha.obj", V3 "f a b c\n", 4, "bad face corner 'a'"},
        {"f_dneg.obj", V3 "f --1 1 2\n", 4, "bad face corner '--1'"},
        {"f_float.obj", V3 "f 1.0 2 3\n", 4, "bad face corner '1.0'"},
        {"f_plusminus.obj", V3 "f +-1 2 3\n", 4, "bad face corner '+-1'"},
        {"f_vempty.obj", V3 "vn 0 0 1\nf //1 2 3\n", 5, "bad face corner '//1'"},
        {"f_mixed.obj", V3 "vn 0 0 1\nf 1//1 2 3//1\n", 5, "mixes corners with and without normals"},
    };
    (void)state;
    run_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_bad_materials(void **state)
{
    static const bad_case cases[] = {
        {"lib_bad.obj", "mtllib bad.mtl\n" V3 "f 1 2 3\n", 2, "'1.#QNAN' is not a number"},
    };
    const char *mpath, *opath;
    char mcopy[512];
    (void)state;
    /* a missing MTL or an unknown usemtl only warns (test_obj_tolerant.c);
     * a bad number in an MTL file is an error, at the MTL's line */
    mpath = write_text("bad.mtl", "newmtl a\nKd 1 1 1.#QNAN\n");
    snprintf(mcopy, sizeof mcopy, "%s", mpath);
    expect_error_at(write_text(cases[0].name, cases[0].text), 30.0f, mcopy, cases[0].line,
                    cases[0].want);
    /* an error inside an MTL file names the MTL file and its line */
    mpath = write_text("inner.mtl", "newmtl a\nKd 1 0 0\nKs 1 x 1\n");
    snprintf(mcopy, sizeof mcopy, "%s", mpath);
    opath = write_text("inner.obj", V3 "mtllib inner.mtl\nf 1 2 3\n");
    expect_error_at(opath, 30.0f, mcopy, 3, "'x' is not a number");
}

static void test_bad_files(void **state)
{
    char *text;
    size_t n;
    const char *path;
    (void)state;
    path = tmp_path("does_not_exist.obj");
    remove(path);
    expect_error_at(path, 30.0f, path, 0, "cannot open");
    path = tmp_path("");   /* the folder itself */
    expect_error_at(path, 30.0f, path, 0, "cannot open|Is a directory");
    expect_error("empty.obj", "", 0, "no faces");
    expect_error("verts_only.obj", V3 "# no faces\n", 0, "no faces");
    /* a line of 8192 bytes is read, one byte more is refused */
    text = malloc(20000);
    assert_non_null(text);
    n = (size_t)sprintf(text, V3 "f 1 2 3\n#");
    memset(text + n, 'x', 8191);
    strcpy(text + n + 8191, "\n");
    path = write_text("line8192.obj", text);
    {
        sl_mesh m;
        sl_error err;
        assert_int_equal(sl_mesh_load_obj(&m, path, 30.0f, &err), SL_OK);
        sl_mesh_release(&m);
    }
    strcpy(text + n + 8191, "y\nv 0 0 0\n");
    expect_error("line8193.obj", text, 5, "line longer than 8192");
    free(text);
    path = write_bytes("nul.obj", V3 "v 1\0 0 0\nf 1 2 3\n", sizeof(V3 "v 1\0 0 0\nf 1 2 3\n") - 1);
    expect_error_at(path, 30.0f, path, 4, "NUL byte");
}

static void test_bad_crease_and_args(void **state)
{
    const char *path = write_text("crease.obj", V3 "f 1 2 3\n");
    sl_mesh m;
    sl_error err;
    (void)state;
    expect_error_at(path, NAN, path, 0, "crease angle|between 0 and 180");
    expect_error_at(path, -1.0f, path, 0, "crease angle");
    expect_error_at(path, 180.5f, path, 0, "crease angle");
    expect_error_at(path, INFINITY, path, 0, "crease angle");
    assert_int_equal(sl_mesh_load_obj(NULL, path, 30.0f, &err), SL_FAIL);
    assert_int_equal(sl_mesh_load_obj(&m, NULL, 30.0f, &err), SL_FAIL);
    assert_int_equal(sl_mesh_load_obj(&m, path, 0.0f, NULL), SL_OK);
    sl_mesh_release(&m);
    assert_int_equal(sl_mesh_load_obj(&m, path, 180.0f, NULL), SL_OK);
    sl_mesh_release(&m);
}

/* Appends `count` copies of `line` after `head` into a new buffer. */
static char *repeat(const char *head, const char *line, int count)
{
    size_t hl = strlen(head), ll = strlen(line), i;
    char *t = malloc(hl + ll * (size_t)count + 1);
    assert_non_null(t);
    memcpy(t, head, hl);
    for (i = 0; i < (size_t)count; i++)
        memcpy(t + hl + i * ll, line, ll);
    t[hl + ll * (size_t)count] = 0;
    return t;
}

static void test_limits(void **state)
{
    char *t;
    size_t n = 0;
    int i;
    (void)state;
    t = repeat("", "v 0 0 0\n", SL_MAX_MESH_VERTICES + 1);
    expect_error("many_v.obj", t, SL_MAX_MESH_VERTICES + 1, "more than 20000 vertices");
    free(t);
    t = repeat(V3, "vn 0 0 1\n", SL_MAX_MESH_VERTICES + 1);
    expect_error("many_vn.obj", t, 3 + SL_MAX_MESH_VERTICES + 1, "more than 20000 normals");
    free(t);
    t = repeat(V3, "f 1 2 3\n", SL_MAX_MESH_TRIANGLES + 1);
    expect_error("many_f.obj", t, 3 + SL_MAX_MESH_TRIANGLES + 1, "more than 20000 triangles");
    free(t);
    t = repeat(V3, "f 1 2 3\n", SL_MAX_MESH_TRIANGLES); /* exactly at the limit: fine */
    {
        sl_mesh m;
        sl_error err;
        assert_int_equal(sl_mesh_load_obj(&m, write_text("limit_f.obj", t), 30.0f, &err), SL_OK);
        assert_int_equal(m.ntris, SL_MAX_MESH_TRIANGLES);
        assert_int_equal(m.nverts, 3);
        sl_mesh_release(&m);
    }
    free(t);
    /* 7000 positions on a helix, flat faces (i, i+1, i+2): every corner is
     * its own vertex, 20994 of them */
    t = malloc(7000 * 64 + 7000 * 32);
    assert_non_null(t);
    for (i = 0, n = 0; i < 7000; i++)
        n += (size_t)sprintf(t + n, "v %.6f %.6f %.6f\n", cos(i), sin(i), 0.1 * i);
    n += (size_t)sprintf(t + n, "s off\n");
    for (i = 1; i + 2 <= 7000; i++)
        n += (size_t)sprintf(t + n, "f %d %d %d\n", i, i + 1, i + 2);
    expect_error("many_distinct.obj", t, 0, "more than 20000 distinct vertices");
    free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_statements),
        cmocka_unit_test(test_bad_faces),
        cmocka_unit_test(test_bad_materials),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_bad_crease_and_args),
        cmocka_unit_test(test_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
