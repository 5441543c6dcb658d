/* test_obj_scaling.c — loading an OBJ costs time near-linear in its size,
 * whatever its shape.
 *
 * Each shape is written at a scale k and at 4k (four times the bytes) and
 * loaded; the CPU time of the larger must stay under 8 times that of the
 * smaller (best of five loads each).  Linear is 4 and n log n a little
 * more; every shape here was quadratic once, which is 16.  The sizes make
 * the smaller load take milliseconds even when linear, so that the clock's
 * grain does not decide.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>
#include "scanlit/mesh.h"
#define OBJ_FIXTURE_DIR "obj-scaling"
#include "obj_fixture.h"

#define RATIO_BOUND 8.0

/* A growing text buffer. */
typedef struct text {
    char *s;
    size_t len, cap;
} text;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (t->cap - t->len < 256) {
        t->cap = t->cap ? 2 * t->cap : 1 << 16;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
    va_start(ap, fmt);
    n = vsnprintf(t->s + t->len, t->cap - t->len, fmt, ap);
    va_end(ap);
    assert_true(n >= 0 && (size_t)n < t->cap - t->len);
    t->len += (size_t)n;
}

static double seconds(struct timeval t)
{
    return (double)t.tv_sec + t.tv_usec * 1e-6;
}

/* CPU time (user and system) of one load of path in a child process, so
 * that each load starts from the same fresh heap; the load must succeed. */
static double load_once(const char *path)
{
    struct rusage r0, r1;
    int status;
    pid_t pid;
    assert_int_equal(getrusage(RUSAGE_CHILDREN, &r0), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        sl_mesh m;
        sl_error err;
        char buf[600];
        if (sl_mesh_load_obj(&m, path, 60.0f, &err) != SL_OK) {
            fprintf(stderr, "%s\n", sl_error_format(&err, buf, sizeof buf));
            _exit(1);
        }
        sl_mesh_release(&m);
        _exit(0);
    }
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_int_equal(getrusage(RUSAGE_CHILDREN, &r1), 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        fail_msg("%s did not load", path);
    return seconds(r1.ru_utime) - seconds(r0.ru_utime) + seconds(r1.ru_stime) -
           seconds(r0.ru_stime);
}

/* Best of five. */
static double load_seconds(const char *path)
{
    double best = 1e30;
    int i;
    for (i = 0; i < 5; i++) {
        double t = load_once(path);
        if (t < best)
            best = t;
    }
    return best;
}

typedef void (*shape_fn)(int k, text *obj, text *mtl);

/* Writes the shape at k and 4k and compares the load times. */
static void check_shape(const char *name, shape_fn shape, int k)
{
    double t[2];
    size_t bytes[2];
    int i;
    for (i = 0; i < 2; i++) {
        text obj = {NULL, 0, 0}, mtl = {NULL, 0, 0};
        char fname[64];
        shape(i ? 4 * k : k, &obj, &mtl);
        if (mtl.len)
            write_bytes("shape.mtl", mtl.s, mtl.len);
        snprintf(fname, sizeof fname, "%s-%d.obj", name, i);
        bytes[i] = obj.len + mtl.len;
        t[i] = load_seconds(write_bytes(fname, obj.s, obj.len));
        free(obj.s);
        free(mtl.s);
    }
    print_message("%-22s %8zu B %8.2f ms   %8zu B %8.2f ms   ratio %.2f\n", name, bytes[0],
                  t[0] * 1e3, bytes[1], t[1] * 1e3, t[1] / t[0]);
    if (!(t[1] < RATIO_BOUND * t[0] + 1e-3))
        fail_msg("%s: 4x the input took %.1fx the time (%.2f ms, %.2f ms)", name, t[1] / t[0],
                 t[0] * 1e3, t[1] * 1e3);
}

/* Zero-area faces all on one position. */
static void degenerate_one_position(int k, text *o, text *m)
{
    int i;
    (void)m;
    put(o, "%sf 1 2 3\n", V3);
    for (i = 0; i < k; i++)
        put(o, "f 1 1 1\n");
}

/* The same, flat (s off), and each in a smoothing group of its own. */
static void degenerate_flat_and_groups(int k, text *o, text *m)
{
    int i;
    (void)m;
    put(o, "%sf 1 2 3\ns off\n", V3);
    for (i = 0; i < k / 2; i++)
        put(o, "f 1 1 1\n");
    for (i = 0; i < k / 2; i++)
        put(o, "s %d\nf 1 1 1\n", i + 1);
}

/* Twenty triangles, each repeated k times (up to the smoothing cap of
 * 1024 corners a position). */
static void repeated_triangles(int k, text *o, text *m)
{
    int i, j;
    (void)m;
    for (j = 0; j < 20; j++)
        put(o, "v %d 0 0\nv %d 1 0\nv %d 0 1\n", j, j, j);
    for (j = 0; j < 20; j++)
        for (i = 0; i < k; i++)
            put(o, "f %d %d %d\n", 3 * j + 1, 3 * j + 2, 3 * j + 3);
}

/* An MTL of k materials, then k lines naming the last one. */
static void usemtl_last(int k, text *o, text *m)
{
    int i;
    for (i = 0; i < k; i++)
        put(m, "newmtl m%d\n", i);
    put(o, "mtllib shape.mtl\n%s", V3);
    for (i = 0; i < k; i++)
        put(o, "usemtl m%d\nf 1 2 3\n", k - 1);
}

/* An MTL of k materials named again on k/8 mtllib lines of 8 names each. */
static void mtllib_again(int k, text *o, text *m)
{
    int i;
    for (i = 0; i < k; i++)
        put(m, "newmtl m%d\nKd 0.5 0.5 0.5\n", i);
    for (i = 0; i < k / 8; i++)
        put(o, "mtllib shape.mtl shape.mtl ./shape.mtl shape.mtl shape.mtl shape.mtl "
               "shape.mtl shape.mtl\n");
    put(o, "%susemtl m0\nf 1 2 3\n", V3);
}

static void test_degenerate_one_position(void **state)
{
    (void)state;
    check_shape("degenerate", degenerate_one_position, 20000);
}

static void test_degenerate_flat_and_groups(void **state)
{
    (void)state;
    check_shape("degenerate-groups", degenerate_flat_and_groups, 20000);
}

static void test_repeated_triangles(void **state)
{
    (void)state;
    check_shape("repeated", repeated_triangles, 250);
}

static void test_usemtl_last(void **state)
{
    (void)state;
    check_shape("usemtl", usemtl_last, 8000);
}

static void test_mtllib_again(void **state)
{
    (void)state;
    check_shape("mtllib", mtllib_again, 2000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_degenerate_one_position),
        cmocka_unit_test(test_degenerate_flat_and_groups),
        cmocka_unit_test(test_repeated_triangles),
        cmocka_unit_test(test_usemtl_last),
        cmocka_unit_test(test_mtllib_again),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
