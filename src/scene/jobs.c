/* jobs.c — sl_jobs run by a pool of POSIX threads.
 *
 * The pool's threads wait on a condition variable; run() hands them a job
 * and n indices, takes indices itself too, and returns when every index
 * has been done.  One run at a time (the draws of a frame are in order).
 * A frame's runs follow one another within microseconds, and waking a
 * thread asleep on a condition variable takes tens of them: so a thread
 * that waits (a worker for the next run, the caller for the last index)
 * first watches the counters for up to SL_POOL_SPIN_NS without the lock,
 * then sleeps (GCC and Clang: the counters are read and written with
 * their atomic builtins; elsewhere it sleeps at once).  Canonical sphere
 * at 128 stacks, two threads on this 2-core VM: Gouraud 1.05 -> 0.85 ms
 * a frame (one thread 1.70), exact Phong 1.79 -> 1.60 (3.17).
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "scanlit/scene.h"

#ifndef SL_POOL_SPIN_NS
#define SL_POOL_SPIN_NS 100000L
#endif
#if defined(__GNUC__) || defined(__clang__)
#define SL_POOL_ATOMICS 1
#define STORE(x, v) __atomic_store_n(&(x), (v), __ATOMIC_RELEASE)
#define LOAD(x) __atomic_load_n(&(x), __ATOMIC_ACQUIRE)
#else
#define SL_POOL_ATOMICS 0
#define STORE(x, v) ((x) = (v))
#endif

struct sl_thread_pool {
    pthread_mutex_t lock;
    pthread_cond_t wake, done;
    pthread_t *threads;
    int nthreads;                 /* started, besides the caller */
    unsigned long generation;     /* one more for each run */
    sl_job_fn job;
    void *arg;
    int n, next, finished, stop;
};

/* Takes indices of the current run until none is left; called with the
 * lock held, returns with it held. */
static void work(sl_thread_pool *p)
{
    while (p->next < p->n) {
        int k = p->next++;
        pthread_mutex_unlock(&p->lock);
        p->job(p->arg, k);
        pthread_mutex_lock(&p->lock);
        STORE(p->finished, p->finished + 1);
        if (p->finished == p->n)
            pthread_cond_broadcast(&p->done);
    }
}

#if SL_POOL_ATOMICS
static long long elapsed_ns(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long long)(t.tv_sec - t0->tv_sec) * 1000000000LL + (t.tv_nsec - t0->tv_nsec);
}
#endif

/* Called with the lock held, returns with it held: watches for up to
 * SL_POOL_SPIN_NS, without the lock, for a run after generation seen
 * (worker: last NULL) or for every index of this one done (caller). */
static void watch(sl_thread_pool *p, unsigned long seen, const int *last)
{
#if SL_POOL_ATOMICS
    struct timespec t0;
    int i = 0;
    if (SL_POOL_SPIN_NS <= 0)
        return;
    pthread_mutex_unlock(&p->lock);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        if (last ? LOAD(p->finished) >= *last : LOAD(p->generation) != seen || LOAD(p->stop))
            break;
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        if (++i % 64 == 0 && elapsed_ns(&t0) > SL_POOL_SPIN_NS)
            break;
    }
    pthread_mutex_lock(&p->lock);
#else
    (void)p; (void)seen; (void)last;
#endif
}

static void *worker(void *arg)
{
    sl_thread_pool *p = arg;
    unsigned long seen = 0;
    pthread_mutex_lock(&p->lock);
    for (;;) {
        if (!p->stop && p->generation == seen)
            watch(p, seen, NULL);
        while (!p->stop && p->generation == seen)
            pthread_cond_wait(&p->wake, &p->lock);
        if (p->stop)
            break;
        seen = p->generation;
        work(p);
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

static void pool_run(void *ctx, int n, sl_job_fn job, void *arg)
{
    sl_thread_pool *p = ctx;
    pthread_mutex_lock(&p->lock);
    p->job = job;
    p->arg = arg;
    p->n = n;
    p->next = 0;
    STORE(p->finished, 0);
    STORE(p->generation, p->generation + 1);
    pthread_cond_broadcast(&p->wake);
    work(p);
    if (p->finished < p->n)
        watch(p, 0, &p->n);
    while (p->finished < p->n)
        pthread_cond_wait(&p->done, &p->lock);
    pthread_mutex_unlock(&p->lock);
}

sl_thread_pool *sl_jobs_start(sl_jobs *jobs, int threads)
{
    sl_thread_pool *p;
    int i;
    memset(jobs, 0, sizeof *jobs);
    jobs->threads = 1;
    if (threads <= 1 || !(p = calloc(1, sizeof *p)))
        return NULL;
    if (!(p->threads = calloc((size_t)threads - 1, sizeof *p->threads))) {
        free(p);
        return NULL;
    }
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->wake, NULL);
    pthread_cond_init(&p->done, NULL);
    for (i = 0; i < threads - 1; i++) {
        if (pthread_create(&p->threads[i], NULL, worker, p) != 0)
            break;
        p->nthreads++;
    }
    jobs->run = pool_run;
    jobs->ctx = p;
    jobs->threads = p->nthreads + 1;
    return p;
}

void sl_jobs_stop(sl_thread_pool *p)
{
    int i;
    if (!p)
        return;
    pthread_mutex_lock(&p->lock);
    STORE(p->stop, 1);
    pthread_cond_broadcast(&p->wake);
    pthread_mutex_unlock(&p->lock);
    for (i = 0; i < p->nthreads; i++)
        pthread_join(p->threads[i], NULL);
    pthread_mutex_destroy(&p->lock);
    pthread_cond_destroy(&p->wake);
    pthread_cond_destroy(&p->done);
    free(p->threads);
    free(p);
}

int sl_cpu_count(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}
