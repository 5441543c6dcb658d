/* test_install.c — `make install PREFIX=...` gives a usable library: the
 * CLI, libscanlit.a, the shared libscanlit.so.MAJOR.MINOR with its soname
 * and links, the headers under include/scanlit/, scanlit.pc and the man
 * page, with which C programs outside the tree link statically (the
 * archive and `pkg-config --static`) and dynamically (plain `pkg-config
 * --libs`), and a C++ program compiles, links and runs; the man page
 * renders without a warning; `make uninstall` leaves only empty folders.
 * And the build follows its flags, compiles with every build-time option
 * changed, and `make check-core` catches a core object that calls code
 * outside the core. */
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
#include "scanlit/scanlit.h"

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

#define PREFIX "out/test-tmp/prefix"

/* A program outside the tree: loads the canonical scene, prints its
 * triangles.  The same text compiles as C99 and as C++. */
static const char use_prog[] =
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

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* `make install` (or uninstall) into `dest` with PREFIX=prefix, quietly. */
static int make_install(const char *target, const char *dest, const char *prefix)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "make -s -j2 %s BUILD=%s SANITIZE=%s DESTDIR=\"%s\" PREFIX=\"%s\" "
             ">out/test-tmp/install.log 2>&1", target, SL_BUILD_DIR, SL_SANITIZE, dest, prefix);
    return sh(cmd);
}

/* Runs the program built at out/test-tmp/NAME; its count of triangles. */
static int run_use(const char *name)
{
    char cmd[512], *out;
    int n;
    snprintf(cmd, sizeof cmd, "out/test-tmp/%s >out/test-tmp/use.txt", name);
    assert_int_equal(sh(cmd), 0);
    out = tu_read_file("out/test-tmp/use.txt", NULL);
    assert_non_null(out);
    n = atoi(out);
    free(out);
    return n;
}

/* 1 when the ELF file's dynamic section names a NEEDED libscanlit. */
static int needs_shared_scanlit(const char *path)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "readelf -d %s | grep -q 'NEEDED.*libscanlit'", path);
    return sh(cmd) == 0;
}

#define PKG "PKG_CONFIG_PATH=\"$PWD/" PREFIX "/lib/pkgconfig\"; export PKG_CONFIG_PATH; "

static void test_install_and_use(void **state)
{
    char cmd[2048];
    (void)state;
    tu_tmp_path("x");
    assert_int_equal(sh("rm -rf " PREFIX), 0);
    snprintf(cmd, 1024, "%s/" PREFIX, getenv("PWD") ? getenv("PWD") : ".");
    assert_int_equal(make_install("install", "", cmd), 0);
    assert_true(tu_exists(PREFIX "/bin/scanlit"));
    assert_true(tu_exists(PREFIX "/lib/libscanlit.a"));
    assert_true(tu_exists(PREFIX "/include/scanlit/scanlit.h"));
    assert_true(tu_exists(PREFIX "/lib/pkgconfig/scanlit.pc"));
    assert_true(tu_exists(PREFIX "/share/man/man1/scanlit.1"));
    write_text("out/test-tmp/use_scanlit.c", use_prog);
    /* static: the archive itself, its dependencies from Libs.private */
    snprintf(cmd, sizeof cmd, PKG "cc -std=c99 %s out/test-tmp/use_scanlit.c $(pkg-config --cflags scanlit) "
             PREFIX "/lib/libscanlit.a $(pkg-config --static --libs-only-l scanlit | sed 's/-lscanlit//') "
             "-o out/test-tmp/use_static >out/test-tmp/install.log 2>&1", SL_SAN_FLAGS);
    assert_int_equal(sh(cmd), 0);
    assert_false(needs_shared_scanlit("out/test-tmp/use_static"));
    assert_true(run_use("use_static") > 100);
    assert_int_equal(sh(PREFIX "/bin/scanlit --version >/dev/null"), 0);
}

/* The shared library: libscanlit.so.MAJOR.MINOR with soname
 * libscanlit.so.MAJOR, the two links to it, only sl_ symbols exported,
 * and a C program linked with plain `pkg-config --libs` runs against it. */
static void test_shared_library(void **state)
{
    char cmd[2048];
    int major, minor;
    (void)state;
    assert_int_equal(sscanf(SL_VERSION, "%d.%d", &major, &minor), 2);
    snprintf(cmd, sizeof cmd, "test -f " PREFIX "/lib/libscanlit.so.%d.%d && test ! -L "
             PREFIX "/lib/libscanlit.so.%d.%d && test \"$(readlink " PREFIX "/lib/libscanlit.so.%d)\" = "
             "libscanlit.so.%d.%d && test \"$(readlink " PREFIX "/lib/libscanlit.so)\" = libscanlit.so.%d",
             major, minor, major, minor, major, major, minor, major);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd, "readelf -d " PREFIX "/lib/libscanlit.so.%d.%d | "
             "grep -q 'SONAME.*\\[libscanlit\\.so\\.%d\\]'", major, minor, major);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd, "nm -D --defined-only " PREFIX "/lib/libscanlit.so.%d.%d | "
             "awk 'NF == 3 && $2 ~ /[TDBR]/ { print $3 }' >out/test-tmp/exports.txt", major, minor);
    assert_int_equal(sh(cmd), 0);
    assert_int_equal(sh("grep -q '^sl_scene_load$' out/test-tmp/exports.txt"), 0);
    assert_int_not_equal(sh("grep -v '^sl_' out/test-tmp/exports.txt"), 0);
    snprintf(cmd, sizeof cmd, PKG "cc -std=c99 %s out/test-tmp/use_scanlit.c $(pkg-config --cflags --libs scanlit) "
             "-Wl,-rpath,\"$PWD/" PREFIX "/lib\" -o out/test-tmp/use_shared >out/test-tmp/install.log 2>&1",
             SL_SAN_FLAGS);
    assert_int_equal(sh(cmd), 0);
    assert_true(needs_shared_scanlit("out/test-tmp/use_shared"));
    assert_true(run_use("use_shared") > 100);
}

/* The installed headers in a C++ program, linked against the installed
 * shared library. */
static void test_cxx_program(void **state)
{
    char cmd[2048];
    (void)state;
    if (sh("command -v g++ >/dev/null 2>&1") != 0) {
        fprintf(stderr, "test_cxx_program: skipped: no g++ (apt-get install g++)\n");
        skip();
    }
    write_text("out/test-tmp/use_scanlit.cpp", use_prog);
    snprintf(cmd, sizeof cmd, PKG "g++ -std=c++11 -Wall -Wextra -pedantic -Werror %s "
             "out/test-tmp/use_scanlit.cpp $(pkg-config --cflags --libs scanlit) "
             "-Wl,-rpath,\"$PWD/" PREFIX "/lib\" -o out/test-tmp/use_cxx >out/test-tmp/install.log 2>&1",
             SL_SAN_FLAGS);
    assert_int_equal(sh(cmd), 0);
    assert_true(needs_shared_scanlit("out/test-tmp/use_cxx"));
    assert_true(run_use("use_cxx") > 100);
}

/* `make uninstall` with the DESTDIR and PREFIX of `make install` leaves
 * folders only, and empty ones. */
static void test_uninstall_removes_everything(void **state)
{
    const char *dest = "out/test-tmp/dest";
    char cmd[512];
    (void)state;
    tu_tmp_path("x");
    assert_int_equal(sh("rm -rf out/test-tmp/dest"), 0);
    assert_int_equal(make_install("install", dest, "/opt/sl"), 0);
    assert_true(tu_exists("out/test-tmp/dest/opt/sl/bin/scanlit"));
    assert_true(tu_exists("out/test-tmp/dest/opt/sl/share/man/man1/scanlit.1"));
    assert_int_equal(make_install("uninstall", dest, "/opt/sl"), 0);
    snprintf(cmd, sizeof cmd, "test -z \"$(find %s ! -type d)\" && test -d %s/opt/sl/lib", dest, dest);
    assert_int_equal(sh(cmd), 0);
    assert_int_equal(sh("rm -rf out/test-tmp/dest"), 0);
}

/* The installed man page renders without a warning. */
static void test_man_page_renders(void **state)
{
    char *log;
    long size;
    (void)state;
    if (sh("command -v groff >/dev/null 2>&1") != 0) {
        fprintf(stderr, "test_man_page_renders: skipped: no groff (apt-get install groff-base)\n");
        skip();
    }
    assert_int_equal(sh("groff -man -Tutf8 -ww " PREFIX "/share/man/man1/scanlit.1 "
                        ">out/test-tmp/man.txt 2>out/test-tmp/man.err"), 0);
    log = tu_read_file("out/test-tmp/man.err", &size);
    assert_non_null(log);
    if (size)
        fprintf(stderr, "%s", log);
    assert_int_equal(size, 0);
    free(log);
    log = tu_read_file("out/test-tmp/man.txt", &size);
    assert_non_null(log);
    assert_true(size > 2000);
    free(log);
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
        cmocka_unit_test(test_shared_library),
        cmocka_unit_test(test_cxx_program),
        cmocka_unit_test(test_man_page_renders),
        cmocka_unit_test(test_uninstall_removes_everything),
        cmocka_unit_test(test_objects_follow_the_flags),
        cmocka_unit_test(test_every_build_option_compiles),
        cmocka_unit_test(test_check_core_catches_a_call_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
