/* test_threads.c — drawing by jobs (src/core/draw_jobs.c, src/scene/jobs.c):
 * every model and stress scene, every method, both lighting models, drawn
 * on the caller's thread and by 2, 3 and 7 threads of the pool and by a
 * hook that runs its jobs backwards: the same bytes, the same counts. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "testutil.h"

static void draw(sl_scene *s, const sl_jobs *jobs, tu_frame *f)
{
    s->jobs = jobs;
    assert_int_equal(tu_frame_render(s, f), SL_OK);
}

/* A caller's hook: the jobs one after another, the last first. */
static void run_backwards(void *ctx, int n, sl_job_fn job, void *arg)
{
    int k;
    *(long *)ctx += n;
    for (k = n - 1; k >= 0; k--)
        job(arg, k);
}

static int same(const sl_scene *s, const tu_frame *a, const tu_frame *b, const char *what)
{
    if (!tu_frame_same(s, a, b)) {
        print_message("%s, %s, %s: differs from one thread\n", s->path,
                      sl_shading_name(s->opts.shading), what);
        tu_write_failure("threads", s->width, s->height, b->rgb, a->rgb, NULL);
        return 0;
    }
    return 1;
}

static void test_same_bytes_for_every_thread_count(void **state)
{
    static const int counts[] = {2, 3, 7};
    sl_jobs pools[3], hook;
    sl_thread_pool *p[3];
    glob_t g;
    size_t i;
    int k, m, gl, bad = 0, drawn = 0;
    long hook_jobs = 0;
    (void)state;
    for (k = 0; k < 3; k++) {
        p[k] = sl_jobs_start(&pools[k], counts[k]);
        assert_non_null(p[k]);
        assert_int_equal(pools[k].threads, counts[k]);
    }
    hook.run = run_backwards;
    hook.ctx = &hook_jobs;
    hook.threads = 4;
    assert_int_equal(glob("models/*.scene", 0, NULL, &g), 0);
    assert_int_equal(glob("models/stress/*.scene", GLOB_APPEND, NULL, &g), 0);
    assert_int_equal(glob("models/gl/*.scene", GLOB_APPEND, NULL, &g), 0);
    for (i = 0; i < g.gl_pathc; i++)
        for (m = 0; m < sl_shading_count(); m++)
            for (gl = 0; gl < 2; gl++) {
                sl_scene s;
                sl_error err;
                tu_frame one, other;
                sl_scene_init(&s);
                assert_int_equal(sl_scene_load(&s, g.gl_pathv[i], &err), SL_OK);
                s.width = 97; /* odd sizes: bands of unequal heights */
                s.height = 61;
                s.opts.shading = (sl_shading)m;
                s.opts.lighting = gl ? SL_LIGHTING_GL : SL_LIGHTING_TEXTBOOK;
                assert_int_equal(sl_scene_build(&s, &err), SL_OK);
                draw(&s, NULL, &one);
                drawn += one.st.triangles_drawn > 0;
                for (k = 0; k < 3; k++) {
                    draw(&s, &pools[k], &other);
                    bad += !same(&s, &one, &other, counts[k] == 2 ? "2 threads" : counts[k] == 3 ? "3 threads" : "7 threads");
                    tu_frame_release(&other);
                }
                draw(&s, &hook, &other);
                bad += !same(&s, &one, &other, "jobs run backwards");
                tu_frame_release(&other);
                tu_frame_release(&one);
                sl_scene_release(&s);
            }
    globfree(&g);
    for (k = 0; k < 3; k++)
        sl_jobs_stop(p[k]);
    assert_int_equal(bad, 0);
    assert_true(drawn > 100);      /* the scenes drew something */
    assert_true(hook_jobs > 1000); /* ... and by jobs */
}

/* The pool runs every index exactly once, on its threads and the caller's. */
static void count_job(void *arg, int k)
{
    int *hits = arg;
    hits[k]++;
}

static void test_pool_runs_each_index_once(void **state)
{
    sl_jobs jobs;
    sl_thread_pool *p = sl_jobs_start(&jobs, 3);
    int hits[50], round, k;
    (void)state;
    assert_non_null(p);
    for (round = 0; round < 20; round++) {
        memset(hits, 0, sizeof hits);
        jobs.run(jobs.ctx, 50, count_job, hits);
        for (k = 0; k < 50; k++)
            assert_int_equal(hits[k], 1);
    }
    sl_jobs_stop(p);
    assert_null(sl_jobs_start(&jobs, 1)); /* one thread: no pool */
    assert_int_equal(jobs.threads, 1);
    assert_true(sl_cpu_count() >= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bytes_for_every_thread_count),
        cmocka_unit_test(test_pool_runs_each_index_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
