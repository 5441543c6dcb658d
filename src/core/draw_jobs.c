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
#include "simd.h"

#if SL_JOBS

#define SL_MAX_JOBS 64
/* A flat or Gouraud mesh of fewer triangles is drawn on the caller's
 * thread: waking the pool's threads costs more than they would save
 * (canonical sphere, Gouraud: 224 triangles 20% slower by two threads,
 * 3 968 even); the per-pixel methods gain from two threads at any size. */
#ifndef SL_JOBS_MIN_TRIANGLES
#define SL_JOBS_MIN_TRIANGLES 4096
#endif

/* A triangle left to draw: t << 3 | tiny << 2 | crosses a plane << 1 |
 * back face, and (inside the clip volume) its pixel box in the frame, so
 * that a band passes over what it does not hold without touching the
 * vertices; tiny: under 64 px each way (the batch's). */
typedef struct listed {
    uint32_t e;
    int32_t box[4];
} listed;

typedef struct jobs_draw {
    sl_draw *d;
    const sl_material *front, *back;
    listed *list;                 /* segment k from first[k], count[k] long */
    uint8_t *need;                /* 1: a corner of a listed Gouraud triangle */
    int njobs;
    int first[SL_MAX_JOBS], count[SL_MAX_JOBS];
    sl_render_stats stats[SL_MAX_JOBS];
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

#if SL_SIMD
/* Lights the n (at most 8) vertices of v, the rest of the group repeating
 * the first: eight at a time with AVX2, else four. */
static void light_group(const sl_draw *d, const sl_material *front, const sl_material *back,
                        sl_xvertex **v, int n, int width)
{
    int i;
    for (i = n; i < width; i++)
        v[i] = v[0];
#if SL_AVX2
    if (width == 8) {
        sl_light8(d, front, back, v);
        return;
    }
#endif
    sl_light4(d, front, back, v);
}
#endif

static void light_job(void *arg, int k)
{
    const jobs_draw *j = arg;
    int first, end, i, n = 0;
#if SL_SIMD
    sl_xvertex *group[8];
    int vec = j->d->r->simd && sl_light4_usable(&j->d->r->env);
    int width = SL_AVX2 && j->d->r->simd >= SL_SIMD_AVX2 && !j->d->sep_spec ? 8 : 4;
#endif
    job_range(j->d->mesh->nverts, j->njobs, k, &first, &end);
    for (i = first; i < end; i++)
        if (j->need[i] && j->d->cache[i].lit != j->front) {
#if SL_SIMD
            if (vec) { /* a group at a time (sl_light4, sl_light8: the same colours) */
                group[n++] = &j->d->cache[i];
                j->d->cache[i].lit = j->front;
                if (n == width) {
                    light_group(j->d, j->front, j->back, group, n, width);
                    n = 0;
                }
                continue;
            }
#endif
            sl_vertex_light(j->d, j->front, j->back, &j->d->cache[i]);
        }
#if SL_SIMD
    if (n)
        light_group(j->d, j->front, j->back, group, n, width);
#endif
    (void)n;
}

/* A triangle inside the clip volume with pixels onto the list: its index,
 * tiny and back-face bits and its box. */
static listed *list_one(sl_render_stats *st, int t, int fate, unsigned tiny, const int64_t box[4],
                        listed *out)
{
    int c;
    st->triangles_drawn++;
    out->e = (uint32_t)t << 3 | (tiny ? 4u : 0u) | (fate == SL_TRI_BACK ? 1u : 0u);
    for (c = 0; c < 4; c++)
        out->box[c] = (int32_t)box[c];
    return out + 1;
}

/* Triangle t after sl_cull_triangle (fate): counted, listed or left. */
static listed *cull_one(jobs_draw *j, sl_render_stats *st, int t, const uint32_t *ix, int fate,
                        const int32_t band[3], listed *out)
{
    const cull_vert *cv = (const cull_vert *)(const void *)(j->d->cache + j->d->mesh->nverts);
    int64_t box[4];
    int boxed;
    if (fate == SL_TRI_DROPPED)
        return out;
    if (fate == SL_TRI_CULLED) {
        st->triangles_culled++;
        return out;
    }
    if (fate == SL_TRI_CLIPPED) { /* counted and lit on the caller's thread, after */
        out->e = (uint32_t)t << 3 | 2u;
        return out + 1;
    }
    boxed = sl_cull_box32(cv + ix[0], cv + ix[1], cv + ix[2], band, box);
    if (!boxed) {
        st->triangles_empty++;
        return out;
    }
    return list_one(st, t, fate, boxed == 2, box, out);
}

/* Phase 2, job k: the cull of draw.c's draw_cached over triangle range k,
 * into list segment k (which starts at the range's first triangle, so it
 * has room for all of them), with its counts. */
static void cull_job(void *arg, int k)
{
    jobs_draw *j = arg;
    const sl_draw *d = j->d;
    const sl_framebuffer *fb = d->r->fb;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    sl_render_stats *st = &j->stats[k];
    listed *out;
    int t, first, end, cull = d->r->opts.cull_back;
    int avx2 = SL_AVX2 && d->r->simd >= SL_SIMD_AVX2;
    int32_t band[3];
    sl_cull_band(fb, band); /* the frame's (the jobs' bands narrow it) */
    job_range(d->mesh->ntris, j->njobs, k, &first, &end);
    out = j->list + first;
    j->first[k] = first;
    for (t = first; t < end; t++) {
        const uint32_t *ix = d->mesh->tri + 3 * (size_t)t;
#if SL_AVX2
        if (avx2 && t + 8 <= end) { /* eight at a time (cull_avx2.c); only the lanes left on */
            unsigned fr, bk, coded, todo;
            sl_box8 boxes;
            int64_t box[4];
            sl_cull8_avx2(cv, ix, &fr, &bk, &coded, band, &boxes);
            bk &= ~coded;
            fr &= ~coded;
            if (cull) {
                st->triangles_culled += sl_bits8(bk);
                bk = 0;
            }
            st->triangles_empty += sl_bits8((fr | bk) & boxes.empty);
            for (todo = ((fr | bk) & ~boxes.empty) | coded; todo; todo &= todo - 1) {
                int l = __builtin_ctz(todo);
                if (coded >> l & 1) {
                    out = cull_one(j, st, t + l, ix + 3 * l, sl_cull_triangle(cv, ix + 3 * l, cull), band, out);
                    continue;
                }
                sl_box8_get(&boxes, l, box);
                out = list_one(st, t + l, fr >> l & 1 ? SL_TRI_FRONT : SL_TRI_BACK, boxes.tiny >> l & 1, box, out);
            }
            t += 7;
            continue;
        }
#endif
        (void)avx2;
        out = cull_one(j, st, t, ix, sl_cull_triangle(cv, ix, cull), band, out);
    }
    j->count[k] = (int)(out - (j->list + first));
}

/* On the caller's thread, in draw order: the counts summed, a clipped
 * triangle's pieces counted (and its corners lit), the corners of the
 * others marked for lighting. */
static void after_cull(jobs_draw *j)
{
    sl_draw *d = j->d;
    sl_renderer *r = d->r;
    sl_xvertex *xo[3];
    int k, i;
    for (k = 0; k < j->njobs; k++) {
        r->stats.triangles_culled += j->stats[k].triangles_culled;
        r->stats.triangles_empty += j->stats[k].triangles_empty;
        r->stats.triangles_drawn += j->stats[k].triangles_drawn;
        for (i = 0; i < j->count[k]; i++) {
            const listed *l = &j->list[j->first[k] + i];
            const uint32_t *ix = d->mesh->tri + 3 * (size_t)(l->e >> 3);
            if (l->e & 2) {
                xo[0] = d->cache + ix[0]; xo[1] = d->cache + ix[1]; xo[2] = d->cache + ix[2];
                r->count_only = 1;
                sl_draw_culled(d, (int)(l->e >> 3), xo, NULL);
                r->count_only = 0;
            } else if (d->gouraud) {
                j->need[ix[0]] = j->need[ix[1]] = j->need[ix[2]] = 1;
            }
        }
    }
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
    int64_t rlo, rhi;
    int i, c, seg;
    sl_framebuffer_band(j->d->r->fb, k, j->njobs, &fb);
    rlo = fb.full_height - fb.y0 - fb.height; /* its GL rows */
    rhi = fb.full_height - fb.y0 - 1;
    r.fb = &fb;
    r.jobs = NULL;
    memset(&r.stats, 0, sizeof r.stats);
    d.r = &r;
#if SL_SIMD
    sl_batch batch;
    batch.n = batch.nlit = 0;
    batch.light4 = sl_light4_usable(&r.env);
    batch.cache = d.cache;
    d.batch = (d.plain || r.opts.shading == SL_SHADE_PHONG) && sl_batch_usable(&r) ? &batch : NULL;
#endif
    for (seg = 0; seg < j->njobs; seg++)
    for (i = 0; i < j->count[seg]; i++) {
        const listed *l = &j->list[j->first[seg] + i];
        const uint32_t *ix = tri + 3 * (size_t)(l->e >> 3);
        sl_setup s;
        if (!(l->e & 2) && (l->box[3] < rlo || l->box[2] > rhi))
            continue; /* not in this band */
        xo[0] = cache + ix[0]; xo[1] = cache + ix[1]; xo[2] = cache + ix[2];
        if (l->e & 2) {
#if SL_SIMD
            if (d.batch) /* what waits is drawn first: the order stays */
                sl_draw_flush(&d);
#endif
            sl_draw_culled(&d, (int)(l->e >> 3), xo, NULL);
        } else if (d.plain || d.batch) { /* (phong: through the batch) */
            for (c = 0; c < 4; c++)
                s.box[c] = l->box[c];
            s.box[2] = s.box[2] < rlo ? rlo : s.box[2];
            s.box[3] = s.box[3] > rhi ? rhi : s.box[3];
#if SL_SIMD
            if (d.batch) /* the corners lit in phase 3 */
                sl_draw_listed_lit(&d, (int)(l->e >> 3), ix, (int)(l->e & 1), s.box, (int)(l->e >> 2 & 1));
            else
#endif
            sl_draw_plain(&d, (int)(l->e >> 3), xo, (int)(l->e & 1), s.box);
        } else {
            sl_setup_inside(&r, &xo[0]->win, &xo[1]->win, &xo[2]->win, (int)(l->e & 1), &s);
            sl_draw_culled(&d, (int)(l->e >> 3), xo, &s);
        }
    }
#if SL_SIMD
    if (d.batch)
        sl_draw_flush(&d);
#endif
    j->fragments[k] = r.stats.fragments_tested;
}

int sl_draw_by_jobs(sl_draw *d)
{
    sl_renderer *r = d->r;
    const sl_mesh *m = d->mesh;
    const sl_jobs *jobs = r->jobs;
    jobs_draw j;
    int k;
    if (!jobs || !jobs->run || jobs->threads <= 1 || r->opts.shading == SL_SHADE_ADAPTIVE || d->tex ||
        m->ntris >= (1 << 28) || /* the list's t << 3 */
        (d->plain && m->ntris < SL_JOBS_MIN_TRIANGLES) ||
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
    j.list = (listed *)(void *)(((uintptr_t)(j.need + m->nverts) + 3) & ~(uintptr_t)3);
    memset(j.need, 0, (size_t)m->nverts);
    jobs->run(jobs->ctx, j.njobs, transform_job, &j);
    jobs->run(jobs->ctx, j.njobs, cull_job, &j);
    after_cull(&j);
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
