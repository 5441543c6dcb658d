/* test_fuzz_regressions.c — replays every fuzz input kept in the tree
 * through the fuzz harnesses (tests/fuzz/harness.h): the seed corpus
 * tests/fuzz/corpus/<target>/ and the inputs that once made the library
 * crash, hang or misbehave, tests/fuzz/regressions/<target>/, for the
 * targets obj, mtl, scene and render.  Each input must come back clean;
 * run under SANITIZE=1 a crash input also fails on the undefined behaviour
 * or memory error it caused.  An input that runs for more than 10 seconds
 * (a hang) ends the program with its name. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <signal.h>
#include "testutil.h"
#include "fuzz/harness.h"

#define INPUT_SECONDS 10

typedef int (*harness_fn)(const uint8_t *data, size_t size, char *msg, size_t msize);

static char current[512];

static void on_alarm(int sig)
{
    static const char head[] = "fuzz input ran for more than 10 s (a hang): ";
    (void)sig;
    if (write(2, head, sizeof head - 1) < 0 || write(2, current, strlen(current)) < 0 ||
        write(2, "\n", 1) < 0)
        _exit(1);
    _exit(1);
}

/* Runs every file of folder dir through fn; returns how many failed. */
static int replay_dir(const char *dir, harness_fn fn, int *count)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int failed = 0;
    if (!d)
        return 0;
    while ((e = readdir(d)) != NULL) {
        char msg[256];
        long size = 0;
        char *data;
        if (e->d_name[0] == '.')
            continue;
        snprintf(current, sizeof current, "%s/%s", dir, e->d_name);
        data = tu_read_file(current, &size);
        assert_non_null(data);
        alarm(INPUT_SECONDS);
        if (fn((const uint8_t *)data, (size_t)size, msg, sizeof msg)) {
            printf("  %s: %s\n", current, msg);
            failed++;
        }
        alarm(0);
        (*count)++;
        free(data);
    }
    closedir(d);
    return failed;
}

static void replay(const char *target, harness_fn fn, int min_inputs)
{
    char dir[128];
    int count = 0, failed;
    signal(SIGALRM, on_alarm);
    snprintf(dir, sizeof dir, "tests/fuzz/corpus/%s", target);
    failed = replay_dir(dir, fn, &count);
    snprintf(dir, sizeof dir, "tests/fuzz/regressions/%s", target);
    failed += replay_dir(dir, fn, &count);
    printf("  %s: %d inputs, %d failed\n", target, count, failed);
    assert_true(count >= min_inputs);
    assert_int_equal(failed, 0);
}

static void test_obj_inputs(void **state)
{
    (void)state;
    replay("obj", fuzz_obj_one, 3);
}

static void test_mtl_inputs(void **state)
{
    (void)state;
    replay("mtl", fuzz_mtl_one, 2);
}

static void test_scene_inputs(void **state)
{
    (void)state;
    replay("scene", fuzz_scene_one, 3);
}

static void test_render_inputs(void **state)
{
    (void)state;
    replay("render", fuzz_render_one, 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_obj_inputs),
        cmocka_unit_test(test_mtl_inputs),
        cmocka_unit_test(test_render_inputs),
        cmocka_unit_test(test_scene_inputs), /* last: a hang ends the program */
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    fz_cleanup();
    return rc;
}
