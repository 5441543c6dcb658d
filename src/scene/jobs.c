/* jobs.c — sl_jobs run by a pool of POSIX threads.
 *
 * The pool's threads wait on a condition variable; run() hands them a job
 * and n indices, takes indices itself too, and returns when every index
 * has been done.  One run at a time (the draws of a frame are in order).
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "scanlit/scene.h"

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
        if (++p->finished == p->n)
            pthread_cond_broadcast(&p->done);
    }
}

static void *worker(void *arg)
{
    sl_thread_pool *p = arg;
    unsigned long seen = 0;
    pthread_mutex_lock(&p->lock);
    for (;;) {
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
    p->finished = 0;
    p->generation++;
    pthread_cond_broadcast(&p->wake);
    work(p);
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
    p->stop = 1;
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
