/* test_install.c — `make install PREFIX=...` gives a usable library: the
 * CLI, libscanlit.a, the headers under include/scanlit/ and scanlit.pc,
 * with which a program outside the tree compiles, links and runs (plain
 * `pkg-config --libs`: the library is static only, so scanlit.pc's Libs
 * name its dependencies).  And the build follows its flags, compiles with
 * every build-time option changed, and `make check-core` catches a core
 * object that calls code outside the core. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif
#ifndef SL_SANITIZE
#define SL_SANITIZE ""
#endif
#ifndef SL_SAN_FLAGS
#define SL_SAN_FLAGS "" /* a sanitizer build's library needs its runtime */
#endif

static int sh(const char *cmd)
{
    int st = system(cmd);
    return st == -1 || !WIFEXITED(st) ? -1 : WEXITSTATUS(st);
}

static void test_install_and_use(void **state)
{
    char cmd[2048];
    const char *prog =
        "#include <scanlit/scanlit.h>\n"
        "#include <stdio.h>\n"
        "int main(void) {\n"
        "    sl_scene s; sl_error e;\n"
        "    sl_scene_init(&s);\n"
        "    if (sl_scene_load(&s, \"models/sphere.scene\", &e) || sl_scene_build(&s, &e)) return 1;\n"
        "    printf(\"%d\\n\", s.objects[0].mesh.ntris);\n"
        "    sl_scene_release(&s);\n"
        "    return 0;\n"
        "}\n";
    FILE *f;
    char *out;
    (void)state;
    tu_tmp_path("x");
    assert_int_equal(sh("rm -rf out/test-tmp/prefix"), 0);
    snprintf(cmd, sizeof cmd, "make -s install BUILD=%s SANITIZE=%s PREFIX=\"$PWD/out/test-tmp/prefix\" "
             ">out/test-tmp/install.log 2>&1", SL_BUILD_DIR, SL_SANITIZE);
    assert_int_equal(sh(cmd), 0);
    assert_true(tu_exists("out/test-tmp/prefix/bin/scanlit"));
    assert_true(tu_exists("out/test-tmp/prefix/lib/libscanlit.a"));
    assert_true(tu_exists("out/test-tmp/prefix/include/scanlit/scanlit.h"));
    assert_true(tu_exists("out/test-tmp/prefix/lib/pkgconfig/scanlit.pc"));
    f = fopen("out/test-tmp/use_scanlit.c", "w");
    assert_non_null(f);
    fputs(prog, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "PKG_CONFIG_PATH=\"$PWD/out/test-tmp/prefix/lib/pkgconfig\"; export PKG_CONFIG_PATH; "
             "cc -std=c99 %s out/test-tmp/use_scanlit.c $(pkg-config --cflags --libs scanlit) "
             "-o out/test-tmp/use_scanlit >out/test-tmp/install.log 2>&1", SL_SAN_FLAGS);
    assert_int_equal(sh(cmd), 0);
    assert_int_equal(sh("out/test-tmp/use_scanlit >out/test-tmp/use.txt"), 0);
    out = tu_read_file("out/test-tmp/use.txt", NULL);
    assert_non_null(out);
    assert_true(atoi(out) > 100);
    free(out);
    assert_int_equal(sh("out/test-tmp/prefix/bin/scanlit --version >/dev/null"), 0);
}

/* Builds one object in a build folder of its own with `make CFLAGS=flags
 * TARGET`; 1 when make compiled it, 0 when it found it up to date. */
static int compiled(const char *flags)
{
    char cmd[1024], *log;
    int yes;
    snprintf(cmd, sizeof cmd, "make --no-print-directory BUILD=out/test-tmp/flags-build "
             "CFLAGS='%s' out/test-tmp/flags-build/src/core/error.o >out/test-tmp/flags.log 2>&1", flags);
    assert_int_equal(sh(cmd), 0);
    log = tu_read_file("out/test-tmp/flags.log", NULL);
    assert_non_null(log);
    yes = strstr(log, "-c src/core/error.c") != NULL;
    free(log);
    return yes;
}

/* An object built with other flags is built again (the quick start's
 * `make run` before `make test` has installed libpng is such a case), and
 * an object built with the same flags is not. */
static void test_objects_follow_the_flags(void **state)
{
    (void)state;
    tu_tmp_path("x");
    assert_int_equal(sh("rm -rf out/test-tmp/flags-build"), 0);
    assert_true(compiled("-O0"));
    assert_false(compiled("-O0"));
    assert_true(compiled("-O1"));
    assert_false(compiled("-O1"));
    assert_int_equal(sh("rm -rf out/test-tmp/flags-build"), 0);
}

/* Each build-time option of README.md's table, and only those, is tested
 * in the sources, and the library compiles with each changed from its
 * default (tools/check-options.sh; the log is out/test-tmp/options.log). */
static void test_every_build_option_compiles(void **state)
{
    char *log;
    int rc;
    (void)state;
    tu_tmp_path("x");
    rc = sh("sh tools/check-options.sh out/test-tmp/options >out/test-tmp/options.log 2>&1");
    log = tu_read_file("out/test-tmp/options.log", NULL);
    assert_non_null(log);
    if (rc != 0)
        fprintf(stderr, "%s", log);
    assert_int_equal(rc, 0);
    assert_non_null(strstr(log, "SL_MAX_OBJECTS: -DSL_MAX_OBJECTS=64: the library builds"));
    assert_null(strstr(log, "does not build"));
    free(log);
}

/* tools/check-core.sh passes the core's own objects and fails, naming the
 * symbol, when one more object calls the scene loader. */
static void test_check_core_catches_a_call_out(void **state)
{
    char cmd[1024], *log;
    FILE *f;
    (void)state;
    tu_tmp_path("x");
    f = fopen("out/test-tmp/calls_out.c", "w");
    assert_non_null(f);
    fputs("#include \"scanlit/scene.h\"\n"
          "int calls_out(sl_scene *s, sl_error *e);\n"
          "int calls_out(sl_scene *s, sl_error *e) { return sl_scene_load(s, \"x\", e); }\n", f);
    fclose(f);
    assert_int_equal(sh("cc -std=c99 -Iinclude -c out/test-tmp/calls_out.c "
                        "-o out/test-tmp/calls_out.o"), 0);
    snprintf(cmd, sizeof cmd, "sh tools/check-core.sh nm %s/src/core/*.o >out/test-tmp/core.log 2>&1",
             SL_BUILD_DIR);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd, "sh tools/check-core.sh nm %s/src/core/*.o out/test-tmp/calls_out.o "
             ">out/test-tmp/core.log 2>&1", SL_BUILD_DIR);
    assert_int_not_equal(sh(cmd), 0);
    log = tu_read_file("out/test-tmp/core.log", NULL);
    assert_non_null(log);
    assert_non_null(strstr(log, "sl_scene_load"));
    free(log);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_install_and_use),
        cmocka_unit_test(test_objects_follow_the_flags),
        cmocka_unit_test(test_every_build_option_compiles),
        cmocka_unit_test(test_check_core_catches_a_call_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
