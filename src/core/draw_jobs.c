/* draw_jobs.c — one mesh drawn by the caller's jobs (sl_jobs), in phases.
 *
 *  1. the vertex stage, the vertices cut into one range a job;
 *  2. on the caller's thread: the cull, in draw order, into a list of the
 *     triangles left to draw, with the frame's counts (in, culled,
 *     clipped, drawn, empty: a triangle that crosses a plane is clipped
 *     here to count its pieces, and drawn nothing);
 *  3. Gouraud: the corners of those triangles lit, one vertex range a job;
 *  4. the frame cut into one band of rows a job, each job drawing the list
 *     into its band, in draw order.
 * Every pixel is computed as on one thread (the row loops and the depth
 * test are functions of the pixel, the list keeps the order), so the
 * image is the same bytes for any number of jobs.  A mesh with more than
 * one material, or drawn adaptively (both decide lighting per triangle as
 * they go), is drawn on the caller's thread.
 */
#include <string.h>
#include "draw.h"

#if SL_JOBS

#define SL_MAX_JOBS 64

typedef struct jobs_draw {
    sl_draw *d;
    const sl_material *front, *back;
    uint32_t *list;               /* t << 2 | crosses a plane << 1 | back face */
    uint8_t *need;                /* 1: a corner of a listed Gouraud triangle */
    int nlist, njobs;
    long fragments[SL_MAX_JOBS];
} jobs_draw;

/* [first, end) of n items cut into njobs ranges, each a multiple of 4 long. */
static void job_range(int n, int njobs, int k, int *first, int *end)
{
    int per = ((n + njobs - 1) / njobs + 3) & ~3;
    *first = per * k < n ? per * k : n;
    *end = per * (k + 1) < n ? per * (k + 1) : n;
}

static void transform_job(void *arg, int k)
{
    const jobs_draw *j = arg;
    int first, end;
    job_range(j->d->mesh->nverts, j->njobs, k, &first, &end);
    sl_transform_range(j->d, first, end);
}

static void light_job(void *arg, int k)
{
    const jobs_draw *j = arg;
    int first, end, i;
    job_range(j->d->mesh->nverts, j->njobs, k, &first, &end);
    for (i = first; i < end; i++)
        if (j->need[i] && j->d->cache[i].lit != j->front)
            sl_vertex_light(j->d, j->front, j->back, &j->d->cache[i]);
}

static void mark(jobs_draw *j, const uint32_t *ix)
{
    j->need[ix[0]] = j->need[ix[1]] = j->need[ix[2]] = 1;
}

/* Phase 2: the cull of draw.c's draw_cached, listing what it would draw. */
static void cull_into_list(jobs_draw *j)
{
    sl_draw *d = j->d;
    sl_renderer *r = d->r;
    const uint32_t *ix = d->mesh->tri;
    sl_xvertex *cache = d->cache, *xo[3];
    const cull_vert *cv = (const cull_vert *)(const void *)(cache + d->mesh->nverts);
    int t, cull = r->opts.cull_back;
    sl_cull_verts(d);
    for (t = 0; t < d->mesh->ntris; t++, ix += 3) {
        const cull_vert *a = cv + ix[0], *b = cv + ix[1], *c = cv + ix[2];
        unsigned any = a->code | b->code | c->code, clip = any & ~NOT_OK;
        int64_t det;
        sl_setup s;
        xo[0] = cache + ix[0]; xo[1] = cache + ix[1]; xo[2] = cache + ix[2];
        if (clip) {
            if ((a->code & b->code & c->code & ~NOT_OK) || (clip & SL_CLIP_NONFINITE))
                continue;
            r->count_only = 1; /* counts its pieces, and lights its corners */
            sl_draw_culled(d, t, xo, NULL);
            r->count_only = 0;
            j->list[j->nlist++] = (uint32_t)t << 2 | 2u;
            continue;
        }
        if (any)
            continue;
        det = (int64_t)(b->X - a->X) * (c->Y - a->Y) - (int64_t)(c->X - a->X) * (b->Y - a->Y);
        if (det == 0)
            continue;
        if (det < 0 && cull) {
            r->stats.triangles_culled++;
            continue;
        }
        sl_setup_inside(r, &xo[0]->win, &xo[1]->win, &xo[2]->win, det < 0, &s);
        if (!sl_setup_has_pixels(r, &s))
            continue;
        r->stats.triangles_drawn++;
        if (d->gouraud)
            mark(j, ix);
        j->list[j->nlist++] = (uint32_t)t << 2 | (det < 0 ? 1u : 0u);
    }
}

/* Band k of the frame: its rows, colour and depth. */
static void band_of(const sl_framebuffer *fb, int k, int n, sl_framebuffer *o)
{
    int y0 = (int)((long)fb->height * k / n), y1 = (int)((long)fb->height * (k + 1) / n);
    size_t w = (size_t)fb->full_width;
    *o = *fb;
    o->y0 = fb->y0 + y0;
    o->height = y1 - y0;
    o->color = fb->color + (size_t)y0 * fb->stride;
    o->depth = fb->depth ? fb->depth + (size_t)y0 * w : NULL;
    o->depth16 = fb->depth16 ? fb->depth16 + (size_t)y0 * w : NULL;
}

/* Phase 4: the list drawn into band k, by a renderer of its own. */
static void band_job(void *arg, int k)
{
    jobs_draw *j = arg;
    const uint32_t *tri = j->d->mesh->tri;
    sl_xvertex *cache = j->d->cache, *xo[3];
    sl_framebuffer fb;
    sl_renderer r = *j->d->r;
    sl_draw d = *j->d;
    int i;
    band_of(j->d->r->fb, k, j->njobs, &fb);
    r.fb = &fb;
    r.jobs = NULL;
    memset(&r.stats, 0, sizeof r.stats);
    d.r = &r;
    for (i = 0; i < j->nlist; i++) {
        uint32_t e = j->list[i];
        const uint32_t *ix = tri + 3 * (size_t)(e >> 2);
        sl_setup s;
        xo[0] = cache + ix[0]; xo[1] = cache + ix[1]; xo[2] = cache + ix[2];
        if (e & 2) {
            sl_draw_culled(&d, (int)(e >> 2), xo, NULL);
            continue;
        }
        sl_setup_inside(&r, &xo[0]->win, &xo[1]->win, &xo[2]->win, (int)(e & 1), &s);
        if (s.box[0] <= s.box[1] && s.box[2] <= s.box[3])
            sl_draw_culled(&d, (int)(e >> 2), xo, &s);
    }
    j->fragments[k] = r.stats.fragments_tested;
}

int sl_draw_by_jobs(sl_draw *d)
{
    sl_renderer *r = d->r;
    const sl_mesh *m = d->mesh;
    const sl_jobs *jobs = r->jobs;
    jobs_draw j;
    int k;
    if (!jobs || !jobs->run || jobs->threads <= 1 || r->opts.shading == SL_SHADE_ADAPTIVE ||
        r->scratch_bytes < sl_scratch_bytes_for_mesh(m->nverts, m->ntris) ||
        (!d->front && m->materials && m->nmaterials > 1 && m->tri_material))
        return 0;
    memset(&j, 0, sizeof j);
    j.d = d;
    j.njobs = jobs->threads < SL_MAX_JOBS ? jobs->threads : SL_MAX_JOBS;
    if (j.njobs > r->fb->height)
        j.njobs = r->fb->height > 0 ? r->fb->height : 1;
    j.front = sl_tri_material(d, 0);
    j.back = d->back ? d->back : j.front;
    j.need = (uint8_t *)(void *)((cull_vert *)(void *)(d->cache + m->nverts) + m->nverts);
    j.list = (uint32_t *)(void *)(((uintptr_t)(j.need + m->nverts) + 3) & ~(uintptr_t)3);
    memset(j.need, 0, (size_t)m->nverts);
    jobs->run(jobs->ctx, j.njobs, transform_job, &j);
    cull_into_list(&j);
    if (d->gouraud)
        jobs->run(jobs->ctx, j.njobs, light_job, &j);
    jobs->run(jobs->ctx, j.njobs, band_job, &j);
    for (k = 0; k < j.njobs; k++)
        r->stats.fragments_tested += j.fragments[k];
    return 1;
}

#else

int sl_draw_by_jobs(sl_draw *d)
{
    (void)d;
    return 0;
}

#endif
