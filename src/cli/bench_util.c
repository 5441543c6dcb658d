/* bench_util.c — the small helpers every part of `scanlit bench` uses: the
 * list of measured points, the progress line, the median of the frame
 * times, a tessellation's name, and text files written through a
 * temporary renamed over the target (the CSV and the chart).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bench.h"

int bench_points_add(bench_points *l, const bench_point *p)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 64;
        bench_point *v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v)
            return -1;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n++] = *p;
    return 0;
}

void bench_points_free(bench_points *l)
{
    free(l->v);
    memset(l, 0, sizeof *l);
}

const char *bench_tess_name(bench_tess tess, char *buf, size_t size)
{
    if (tess.stacks == BENCH_TESS_AUTO && tess.error > 0.0f)
        snprintf(buf, size, "auto:%g", (double)tess.error);
    else if (tess.stacks == BENCH_TESS_AUTO)
        snprintf(buf, size, "auto");
    else if (tess.stacks == BENCH_TESS_OWN)
        snprintf(buf, size, "-");
    else
        snprintf(buf, size, "%d", tess.stacks);
    return buf;
}

int bench_tess_same(bench_tess a, bench_tess b)
{
    return a.stacks == b.stacks && a.error == b.error;
}

int bench_tess_auto(bench_tess t)
{
    return t.stacks == BENCH_TESS_AUTO;
}

void bench_progress(bench_config *cfg, const char *scene, const char *what, const char *method,
                    bench_tess tess)
{
    char t[24];
    cfg->done++;
    if (cfg->progress)
        fprintf(stderr, "\rbench [%3d/%3d] %-8s %-16s %-14s tess %-8s", cfg->done, cfg->total,
                scene, what, method, bench_tess_name(tess, t, sizeof t));
}

void bench_progress_end(const bench_config *cfg)
{
    if (cfg->progress)
        fprintf(stderr, "\r%81s\r", "");
}

FILE *bench_open_tmp(const char *path, char *tmp, size_t size, sl_error *err)
{
    FILE *f;
    snprintf(tmp, size, "%s.tmp", path);
    f = fopen(tmp, "w");
    if (!f)
        sl_error_set(err, path, 0, "cannot write");
    return f;
}

int bench_close_tmp(FILE *f, const char *tmp, const char *path, sl_error *err)
{
    int bad = ferror(f);
    if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
        remove(tmp);
        return sl_error_set(err, path, 0, "cannot write");
    }
    return SL_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}
