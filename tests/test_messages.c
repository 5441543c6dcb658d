/* test_messages.c — the command line's messages have one form: a usage
 * error's first line on stderr begins "scanlit CMD: " (its subcommand's
 * name; "scanlit: " before there is one) and says what is wrong, exit
 * status 2; bad input is "FILE:LINE: message", exit status 1. */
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

static char first_line[1024];

/* Runs `scanlit ARGS`; the first line of its stderr in first_line. */
static int run(const char *args)
{
    char cmd[1024], *e;
    int st;
    tu_tmp_path("x");
    snprintf(cmd, sizeof cmd, "%s/scanlit %s >/dev/null 2>out/test-tmp/msg_err.txt", SL_BUILD_DIR, args);
    st = system(cmd);
    e = tu_read_file("out/test-tmp/msg_err.txt", NULL);
    assert_non_null(e);
    e[strcspn(e, "\n")] = '\0';
    snprintf(first_line, sizeof first_line, "%s", e);
    free(e);
    assert_true(st != -1 && WIFEXITED(st));
    return WEXITSTATUS(st);
}

static void test_usage_errors_name_their_command(void **state)
{
    static const struct { const char *args, *starts, *says; } cases[] = {
        {"frob", "scanlit: ", "unknown command 'frob'"},
        {"render", "scanlit render: ", "missing SCENE"},
        {"render models/sphere.scene --size 0x5", "scanlit render: ", "--size"},
        {"render models/sphere.scene --shading", "scanlit render: ", "--shading needs a value"},
        {"render models/sphere.scene --tess 0", "scanlit render: ", "--tess"},
        {"render models/sphere.scene --cull sideways", "scanlit render: ", "sideways"},
        {"render models/sphere.scene --terms", "scanlit render: ", "--terms needs a value"},
        {"render models/sphere.scene --frob", "scanlit render: ", "'--frob'"},
        {"compare", "scanlit compare: ", "missing SCENE"},
        {"compare models/sphere.scene --threads 0", "scanlit compare: ", "--threads"},
        {"compare models/sphere.scene --shading nope", "scanlit compare: ", "'nope'"},
        {"compare models/sphere.scene --amplify", "scanlit compare: ", "--amplify needs a value"},
        {"probe", "scanlit probe: ", "missing SCENE, X and Y"},
        {"probe models/sphere.scene 3", "scanlit probe: ", "missing Y"},
        {"probe models/sphere.scene x 3", "scanlit probe: ", "X: 'x' is not a whole number"},
        {"probe models/sphere.scene 3 y", "scanlit probe: ", "Y: 'y' is not a whole number"},
        {"probe models/sphere.scene 1 1 --size 9", "scanlit probe: ", "--size"},
        {"probe models/sphere.scene 9999 1", "scanlit probe: ", "outside"},
        {"bench --frob", "scanlit bench: ", "'--frob'"},
        {"bench --repeat", "scanlit bench: ", "--repeat needs a value"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run(cases[i].args);
        if (rc != 2 || strncmp(first_line, cases[i].starts, strlen(cases[i].starts)) ||
            !strstr(first_line, cases[i].says))
            fail_msg("scanlit %s: exit %d, first line '%s'; want 2 and '%s...%s'", cases[i].args,
                     rc, first_line, cases[i].starts, cases[i].says);
    }
}

/* Bad input names the file and line, not the command. */
static void test_bad_input_names_the_file(void **state)
{
    FILE *f;
    (void)state;
    tu_tmp_path("x");
    f = fopen("out/test-tmp/msg_bad.scene", "w");
    assert_non_null(f);
    fputs("size 32 32\nfrobnicate 1 2 3\n", f);
    fclose(f);
    assert_int_equal(run("render out/test-tmp/msg_bad.scene -o out/test-tmp/msg_bad.ppm"), 1);
    assert_true(strncmp(first_line, "out/test-tmp/msg_bad.scene:2: ", 30) == 0);
    assert_false(tu_exists("out/test-tmp/msg_bad.ppm"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage_errors_name_their_command),
        cmocka_unit_test(test_bad_input_names_the_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
