/* test_mtl.c — the MTL reader (src/io/mtl.c): colours as r g b or gray, Ns,
 * defaults for what a material leaves out, ignored statements, appending
 * to a caller's array, and every kind of bad input with its file, line and
 * message, the array left as it was.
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
#include "scanlit/mesh.h"
#define OBJ_FIXTURE_DIR "mtl"
#include "obj_fixture.h"

static void test_mtl_read(void **state)
{
    sl_material *mats = NULL, def = sl_material_default();
    sl_error err;
    int n = 0;
    const char *path = write_text("read.mtl",
        "# comment\r\n\n"
        "newmtl red\nKa 0.1\nKd 1 0 0  # inline comment\nKs 0.5 0.25 0.125\nNs 20\n"
        "illum 2\nd 0.5\nTr 0.5\nTf 1 1 1\nNi 1.45\nmap_Kd -s 1 1 1 red.png\nbump b.png\n"
        "Pr 0.5\nPm 0\n\n"
        "newmtl glow\r\n\tKe 0 1 0\r\nKd 0 0 1\r\nNs 0\r\n"
        "newmtl plain");
    (void)state;
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_OK);
    assert_int_equal(n, 3);
    assert_string_equal(mats[0].name, "red");
    assert_true(near3(mats[0].ka, sl_v3(0.1f, 0.1f, 0.1f), 1e-7f));
    assert_true(near3(mats[0].kd, sl_v3(1, 0, 0), 1e-7f));
    assert_true(near3(mats[0].ks, sl_v3(0.5f, 0.25f, 0.125f), 1e-7f));
    assert_true(mats[0].n == 20.0f);
    assert_true(near3(mats[0].ke, def.ke, 1e-9f));
    assert_string_equal(mats[1].name, "glow");
    assert_true(near3(mats[1].ke, sl_v3(0, 1, 0), 1e-7f));
    assert_true(near3(mats[1].kd, sl_v3(0, 0, 1), 1e-7f));
    assert_true(near3(mats[1].ka, def.ka, 1e-9f)); /* defaults where unset */
    assert_true(mats[1].n == 0.0f);
    assert_string_equal(mats[2].name, "plain");
    assert_true(near3(mats[2].kd, def.kd, 1e-9f) && near3(mats[2].ks, def.ks, 1e-9f));
    assert_true(mats[2].n == def.n);
    free(mats);
}

static void test_mtl_append(void **state)
{
    sl_material *mats = malloc(sizeof *mats);
    sl_error err;
    int n = 1;
    const char *good = write_text("append.mtl", "newmtl a\nKd 0.25\nnewmtl b\n");
    const char *bad = write_text("append_bad.mtl", "newmtl c\nnewmtl d\nKs 1 1\n");
    (void)state;
    assert_non_null(mats);
    mats[0] = sl_material_default();
    strcpy(mats[0].name, "keep");
    assert_int_equal(sl_material_load_mtl(&mats, &n, good, &err), SL_OK);
    assert_int_equal(n, 3);
    assert_string_equal(mats[0].name, "keep");
    assert_string_equal(mats[2].name, "b");
    assert_true(near3(mats[1].kd, sl_v3(0.25f, 0.25f, 0.25f), 1e-7f));
    assert_int_equal(sl_material_load_mtl(&mats, &n, bad, &err), SL_FAIL);
    assert_int_equal(n, 3); /* nothing appended on failure */
    assert_string_equal(err.file, bad);
    assert_int_equal(err.line, 3);
    assert_non_null(strstr(err.msg, "Ks takes 3 numbers"));
    assert_int_equal(sl_material_load_mtl(&mats, &n, tmp_path("none.mtl"), &err), SL_FAIL);
    assert_int_equal(err.line, 0);
    assert_non_null(strstr(err.msg, "cannot open"));
    assert_int_equal(sl_material_load_mtl(NULL, &n, good, &err), SL_FAIL);
    free(mats);
}


typedef struct mtl_case {
    const char *name, *text;
    int line;
    const char *want;
} mtl_case;

static void test_mtl_errors(void **state)
{
    static const mtl_case cases[] = {
        {"before.mtl", "Kd 1 1 1\n", 1, "'Kd' before any newmtl"},
        {"nsbefore.mtl", "\nNs 10\n", 2, "'Ns' before any newmtl"},
        {"noname.mtl", "newmtl\n", 1, "newmtl takes a name"},
        {"long.mtl", "newmtl abcdefghijklmnopqrstuvwxyzabcdefghijklmnopqrstuvwxyzabcdefghijklmn\n",
         1, "name longer than 63"},
        {"spectral.mtl", "newmtl a\nKd spectral x.rfl\n", 2, "Kd spectral|not supported"},
        {"xyz.mtl", "newmtl a\nKa xyz 1 1 1\n", 2, "Ka xyz|not supported"},
        {"kd2.mtl", "newmtl a\nKd 1 1\n", 2, "Kd takes 3 numbers|got 2"},
        {"ke4.mtl", "newmtl a\nKe 1 1 1 1\n", 2, "Ke takes 3 numbers|got 4"},
        {"ka0.mtl", "newmtl a\nKa\n", 2, "Ka takes 3 numbers|got 0"},
        {"ksx.mtl", "newmtl a\r\nKs 1 x 1\r\n", 2, "'x' is not a number"},
        {"kdnan.mtl", "newmtl a\nKd nan 1 1\n", 2, "'nan' is not a finite number"},
        {"kdbig.mtl", "newmtl a\nKd 1 1 1e40\n", 2, "'1e40' is out of range"},
        {"nsneg.mtl", "newmtl a\nNs -1\n", 2, "Ns must not be negative"},
        {"kdneg.mtl", "newmtl a\nKd 0.5 -0.1 0.5\n", 2, "Kd must not be negative"},
        {"keneg.mtl", "newmtl a\nKe -1\n", 2, "Ke must not be negative"},
        {"ns0.mtl", "newmtl a\nNs\n", 2, "Ns takes 1 number|got 0"},
        {"ns2.mtl", "newmtl a\nNs 1 2\n", 2, "Ns takes 1 number|got 2"},
        {"nsinf.mtl", "newmtl a\nNs inf\n", 2, "'inf' is not a finite number"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sl_material *mats = NULL;
        sl_error err;
        int n = 0;
        const char *path = write_text(cases[i].name, cases[i].text);
        memset(&err, 0, sizeof err);
        if (sl_material_load_mtl(&mats, &n, path, &err) != SL_FAIL)
            fail_msg("%s loaded, want '%s'", path, cases[i].want);
        if (strcmp(err.file, path) != 0 || err.line != cases[i].line)
            fail_msg("%s: error at %s:%d (%s), want line %d", path, err.file, err.line,
                     err.msg, cases[i].line);
        expect_words(path, err.msg, cases[i].want);
        assert_int_equal(n, 0);
        free(mats);
    }
}

static void test_mtl_bad_files(void **state)
{
    sl_material *mats = NULL;
    sl_error err;
    int n = 0;
    char *text = malloc(9000);
    const char *path;
    (void)state;
    assert_non_null(text);
    path = write_bytes("nul.mtl", "newmtl a\nKd 1 1\0 1\n", 19);
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_FAIL);
    assert_int_equal(err.line, 2);
    assert_non_null(strstr(err.msg, "NUL byte"));
    strcpy(text, "newmtl a\n\n#");
    memset(text + 11, 'x', 8200);
    strcpy(text + 8211, "\n");
    path = write_text("longline.mtl", text);
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_FAIL);
    assert_int_equal(err.line, 3);
    assert_non_null(strstr(err.msg, "line longer than 8192"));
    assert_int_equal(n, 0);
    free(text);
    free(mats);
}

/* tri_material is 16-bit: 65535 materials at most, counting the array's. */
static void test_mtl_limit(void **state)
{
    const int max = 65535;
    char *text = malloc((size_t)(max + 1) * 16);
    sl_material *mats = NULL;
    sl_error err;
    size_t len = 0;
    int i, n = 0;
    const char *path;
    (void)state;
    assert_non_null(text);
    for (i = 0; i < max; i++)
        len += (size_t)sprintf(text + len, "newmtl m%d\n", i);
    path = write_text("max.mtl", text);
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_OK);
    assert_int_equal(n, max);
    assert_string_equal(mats[max - 1].name, "m65534");
    free(mats);
    mats = NULL;
    n = 0;
    sprintf(text + len, "newmtl one_more\n");
    path = write_text("over.mtl", text);
    assert_int_equal(sl_material_load_mtl(&mats, &n, path, &err), SL_FAIL);
    assert_int_equal(err.line, max + 1);
    assert_non_null(strstr(err.msg, "more than 65535 materials"));
    assert_int_equal(n, 0);
    free(mats);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mtl_read),
        cmocka_unit_test(test_mtl_append),
        cmocka_unit_test(test_mtl_errors),
        cmocka_unit_test(test_mtl_bad_files),
        cmocka_unit_test(test_mtl_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
