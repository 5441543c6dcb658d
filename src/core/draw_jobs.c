/* draw_jobs.c — one mesh drawn by the caller's jobs (sl_jobs), in phases.
 *
 *  0. with the mesh's cones (AVX2, segments below), the groups of eight
 *     culled whole marked (sl_cones_mark_groups), the groups cut into one
 *     range a job, each job's vertex blocks in a need[] of its own, which
 *     the vertex jobs gather for their own blocks before they skip those
 *     not needed;
 *  1. the vertex stage, the vertices cut into one range a job;
 *  2. the cull, the triangles cut into one range a job, each job writing
 *     its segment of the list of the triangles left to draw, in draw
 *     order, with its counts; the segment is chained by band: band b's
 *     chain holds the triangles whose corners all lie in band b's rows
 *     (extended past the frame: the top band upwards, the bottom one
 *     downwards), a chain across holds the others (and those that cross a
 *     clip plane), so that a band walks only what it may draw;
 *  3. on the caller's thread: the counts summed; Gouraud, the corners of
 *     the triangles across bands lit, and a triangle that crosses a plane
 *     clipped to count its pieces (and light its corners; drawing nothing);
 *  4. the frame cut into one band of rows a job, each job drawing its
 *     chain and the chain across, merged in draw order, and lighting the
 *     corners of its own chain as the one thread does (at the batch's
 *     flush).  A vertex not lit in phase 3 is used only by the triangles
 *     of the one band its row is in, so it is lit by that band alone.
 * Every pixel is computed as on one thread (the row loops and the depth
 * test are functions of the pixel, the chains keep the order, a vertex's
 * colour does not depend on when it is lit), so the image is the same
 * bytes for any number of jobs.  A mesh with more than one material, or
 * drawn adaptively (both decide lighting per triangle as they go), is
 * drawn on the caller's thread.
 *
 * With AVX2, a mesh of one material and side with back faces culled (the
 * case of draw.c's batched_front) keeps the list as segments of fields
 * (sl_seg): the cull stores each group of eight lanes from its registers
 * with a band code a lane (sl_cull_seg), a band reads eight codes at a
 * time and puts its lanes onto its batch from registers (sl_seg_draw);
 * the other meshes keep the chains.
 *
 * Cost (canonical scene: models/sphere.scene with specular halfway and
 * viewer infinite; callgrind, all threads: valgrind --tool=callgrind
 * --separate-threads=yes --fair-sched=yes --toggle-collect=sl_scene_render
 * --toggle-collect=worker scanlit render SCENE --tess 128 --threads 2, as
 * tools/pipeline-counts.sh does): Gouraud 11.42 M instructions a frame
 * over both threads at 128 stacks (6.93 M the caller's, 4.49 M the
 * worker's) where one thread does 10.56 M; exact Phong 15.05 M against
 * 14.62 M.  The chains cost about 100 instructions a drawn triangle over
 * the one thread's path (entries written and read back one by one: 14.6 M
 * against 11.9 M then).  Time: scanlit bench SCENE --methods gouraud,phong
 * --tess 64,128 --no-gl --cores 1 --repeat 31 --threads 2 against
 * --threads 1 (README.md, "Threads"; docs/bench.md, "Two threads").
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

typedef sl_listed listed; /* (draw.h) */

typedef struct jobs_draw {
    sl_draw *d;
    const sl_material *front, *back;
    listed *list;                 /* segment k from first[k] */
    int njobs;                    /* and as many bands */
    int listed[SL_MAX_JOBS];      /* entries in segment k */
    int32_t lo[SL_MAX_JOBS];      /* band b's lowest GL row (band 0: the top) */
    int32_t head[SL_MAX_JOBS][SL_MAX_JOBS + 1]; /* job k's chains: each band's, then across */
    sl_render_stats stats[SL_MAX_JOBS];
    long fragments[SL_MAX_JOBS];
#if SL_AVX2
    int by_seg;                   /* 1: the list as segments (sl_seg), not chains */
    sl_seg seg[SL_MAX_JOBS];
    int cones;                    /* 1: the segments' cull skips the groups the mesh's
                                     cones cull whole (cones.c) */
    sl_cone_view cone_view;
    size_t seg_bytes;             /* the segments' bytes from list on */
    const uint8_t *culled;        /* NULL, or sl_cones_mark's marks of the groups culled
                                     whole, made before the vertex jobs (which then skip
                                     the vertices only those use: sl_draw.need) */
    uint8_t *marks;               /* where the marks go: the groups' bytes, then one
                                     need[] a job (NULL: no marks) */
    size_t nblocks;               /* the bytes of a need[] */
    int marked[SL_MAX_JOBS];      /* 1: job k's groups had one culled whole */
    int clipped[SL_MAX_JOBS];     /* 1: segment k has a triangle that crosses a plane */
#endif
    int bad[SL_MAX_JOBS];         /* job k's first index at least nverts (sl_first_bad_index
                                     on its triangles' part), or 3 ntris */
    int checked;                  /* 1: the indices checked (by the first run's jobs) */
} jobs_draw;

/* Vertices waiting to be lit together (the vector lighting), or lit one
 * by one. */
typedef struct light_queue {
    const sl_draw *d;
    const sl_material *front, *back;
    sl_xvertex *v[8];
    int n, width, vec;
} light_queue;

/* Job k's cull: where its next entry goes, where each chain's next link
 * goes (the head, then the last entry's next), its counts. */
typedef struct cull_state {
    const jobs_draw *j;
    listed *out;                  /* entry at */
    int32_t at;
    int32_t *link[SL_MAX_JOBS + 1];
    long culled, empty;
} cull_state;

/* [first, end) of n items cut into njobs ranges, each a multiple of
 * `align` (a power of two) long. */
static void job_range_of(int n, int njobs, int k, int align, int *first, int *end)
{
    int per = ((n + njobs - 1) / njobs + align - 1) & ~(align - 1);
    *first = per * k < n ? per * k : n;
    *end = per * (k + 1) < n ? per * (k + 1) : n;
}

/* ... a multiple of 4. */
static void job_range(int n, int njobs, int k, int *first, int *end)
{
    job_range_of(n, njobs, k, 4, first, end);
}

/* The mesh's indices of triangles [first, end) checked: the position of
 * the first at least nverts, or 3 ntris. */
static int check_range(const jobs_draw *j, int first, int end)
{
    const sl_mesh *m = j->d->mesh;
    int n = 3 * (end - first), i = sl_first_bad_index(j->d->r, m->tri + 3 * (size_t)first, n, m->nverts);
    return i < n ? 3 * first + i : 3 * m->ntris;
}

#if SL_AVX2
/* Job k's need[] in the marks: job 0's, which the vertex jobs gather
 * into, after the groups' bytes, the others' after it. */
static uint8_t *need_of(const jobs_draw *j, int k)
{
    return j->marks + j->d->mesh->ntris / 8 + (size_t)k * j->nblocks;
}
#endif

/* Vertices by ranges of whole blocks of eight (sl_draw.need's); with the
 * marks, the range's blocks' need[] first gathered from every job's.
 * Without them the first of the runs: triangle range k's indices checked
 * too (a vertex's transform reads none; nothing after it runs unless they
 * all pass). */
static void transform_job(void *arg, int k)
{
    jobs_draw *j = arg;
    int first, end;
    if (!j->checked) {
        job_range_of(j->d->mesh->ntris, j->njobs, k, 8, &first, &end);
        j->bad[k] = check_range(j, first, end);
    }
    job_range_of(j->d->mesh->nverts, j->njobs, k, 8, &first, &end);
#if SL_AVX2
    if (j->culled) { /* (the marks) */
        uint8_t *need = need_of(j, 0);
        size_t b, last = ((size_t)end + 7) / 8;
        int o;
        for (o = 1; o < j->njobs; o++)
            for (b = (size_t)first / 8; b < last; b++)
                need[b] |= need_of(j, o)[b];
    }
#endif
    sl_transform_range(j->d, first, end);
}

#if SL_AVX2
/* Phase 0 with the marks, job k: sl_cones_mark over its groups (whole
 * quads), into the groups' bytes and its own need[]. */
static void marks_job(void *arg, int k)
{
    jobs_draw *j = arg;
    const sl_mesh *m = j->d->mesh;
    uint8_t *need = need_of(j, k);
    int first, end;
    job_range_of(m->ntris / 8, j->njobs, k, 4, &first, &end);
    /* (the groups' triangles checked first, and the last range's the
     * triangles after the groups too) */
    j->bad[k] = check_range(j, 8 * first, k + 1 == j->njobs ? m->ntris : 8 * end);
    j->marked[k] = 0;
    if (j->bad[k] < 3 * m->ntris)
        return;
    memset(need, 0, j->nblocks);
    j->marked[k] = sl_cones_mark_groups(&j->cone_view, m, first, end, j->marks, need);
}
#endif

static void queue_init(light_queue *q, const jobs_draw *j)
{
    const sl_draw *d = j->d;
    q->d = d;
    q->front = j->front;
    q->back = j->back;
    q->n = 0;
#if SL_SIMD
    q->vec = d->r->simd && sl_light4_usable(&d->r->env);
#else
    q->vec = 0;
#endif
    q->width = SL_AVX2 && d->r->simd >= SL_SIMD_AVX2 && !d->sep_spec ? 8 : 4;
}

/* Lights what waits, the rest of the group repeating the first: eight at
 * a time with AVX2, else four (sl_light4, sl_light8: the same colours). */
static void queue_flush(light_queue *q)
{
#if SL_SIMD
    int i;
    if (!q->n)
        return;
    for (i = q->n; i < q->width; i++)
        q->v[i] = q->v[0];
    q->n = 0;
#if SL_AVX2
    if (q->width == 8) {
        sl_light8(q->d, q->front, q->back, q->v);
        return;
    }
#endif
    sl_light4(q->d, q->front, q->back, q->v);
#else
    (void)q;
#endif
}

/* Vertex x lit with the front material, now or with its group. */
static void queue_light(light_queue *q, sl_xvertex *x)
{
    if (x->lit == q->front)
        return;
    if (!q->vec) {
        sl_vertex_light(q->d, q->front, q->back, x);
        return;
    }
    x->lit = q->front;
    q->v[q->n++] = x;
    if (q->n == q->width)
        queue_flush(q);
}

/* The band whose rows (extended past the frame) hold GL row y: lo[] ends
 * in INT32_MIN. */
static inline int band_of(const jobs_draw *j, int32_t y)
{
    int b = 0;
    while (y < j->lo[b])
        b++;
    return b;
}

/* A triangle inside the clip volume with pixels onto the list: e (its
 * index and bits) and its box (columns x0..x1, GL rows y0..y1), in the
 * chain of the band that holds its corners' rows, else across.  The box's
 * rows are those of the pixel centres between the corners: the lowest is
 * the lowest corner's row or the one above it, the highest the highest
 * corner's (or the frame's). */
static inline void put(cull_state *cs, uint32_t e, int32_t x0, int32_t x1, int32_t y0, int32_t y1)
{
    listed *l = cs->out++;
    int top = band_of(cs->j, y1), c = y0 - 1 >= cs->j->lo[top] ? top : cs->j->njobs;
    l->e = e;
    l->box[0] = x0; l->box[1] = x1; l->box[2] = y0; l->box[3] = y1;
    *cs->link[c] = cs->at++;
    cs->link[c] = &l->next;
}

/* Triangle t after sl_cull_triangle (fate): counted, listed or left. */
static void cull_one(cull_state *cs, int t, const uint32_t *ix, int fate, const int32_t band[3])
{
    const sl_draw *d = cs->j->d;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    int64_t box[4];
    int boxed;
    if (fate == SL_TRI_DROPPED)
        return;
    if (fate == SL_TRI_CULLED) {
        cs->culled++;
        return;
    }
    if (fate == SL_TRI_CLIPPED) { /* across every band; counted and lit by the caller, after */
        listed *l = cs->out++;
        l->e = (uint32_t)t << 3 | 2u;
        l->box[0] = l->box[1] = 0;
        l->box[2] = INT32_MIN;
        l->box[3] = INT32_MAX;
        *cs->link[cs->j->njobs] = cs->at++;
        cs->link[cs->j->njobs] = &l->next;
        return;
    }
    boxed = sl_cull_box32(cv + ix[0], cv + ix[1], cv + ix[2], band, box);
    if (!boxed) {
        cs->empty++;
        return;
    }
    put(cs, (uint32_t)t << 3 | (boxed == 2 ? 4u : 0u) | (fate == SL_TRI_BACK ? 1u : 0u),
        (int32_t)box[0], (int32_t)box[1], (int32_t)box[2], (int32_t)box[3]);
}

#if SL_AVX2
/* Triangles t .. t+7 (ix) culled eight at a time (cull_avx2.c); only the
 * lanes left on go on. */
static void cull8(cull_state *cs, int t, const uint32_t *ix, const int32_t band[3], int cull)
{
    const sl_draw *d = cs->j->d;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    unsigned fr, bk, coded, todo;
    sl_box8 boxes;
    sl_cull8_avx2(cv, ix, &fr, &bk, &coded, band, &boxes);
    bk &= ~coded;
    fr &= ~coded;
    if (cull) {
        cs->culled += sl_bits8(bk);
        bk = 0;
    }
    cs->empty += sl_bits8((fr | bk) & boxes.empty);
    for (todo = ((fr | bk) & ~boxes.empty) | coded; todo; todo &= todo - 1) {
        int l = __builtin_ctz(todo);
        if (coded >> l & 1) {
            cull_one(cs, t + l, ix + 3 * l, sl_cull_triangle(cv, ix + 3 * l, cull), band);
            continue;
        }
        put(cs, (uint32_t)(t + l) << 3 | (boxes.tiny >> l & 1) << 2 | (bk >> l & 1), boxes.b[0][l],
            boxes.b[1][l], boxes.b[2][l], boxes.b[3][l]);
    }
}
#endif

/* Job k's counts into the frame's: culled, around no pixel centre, listed
 * (phase 3; a clipped triangle is counted by its pieces, after_one). */
static void add_counts(jobs_draw *j, int k)
{
    sl_renderer *r = j->d->r;
    r->stats.triangles_culled += j->stats[k].triangles_culled;
    r->stats.triangles_empty += j->stats[k].triangles_empty;
    r->stats.triangles_drawn += j->listed[k];
}

/* Phase 3 for listed triangle t across bands: clipped, its pieces
 * counted (and its corners lit), drawing nothing; else, Gouraud, its
 * corners lit. */
static void after_one(jobs_draw *j, light_queue *q, int t, int clipped)
{
    sl_draw *d = j->d;
    sl_renderer *r = d->r;
    const uint32_t *ix = d->mesh->tri + 3 * (size_t)t;
    sl_xvertex *xo[3];
    int c;
    sl_cache_corners(d->cache, ix, xo);
    if (clipped) { /* (listed, not drawn) */
        r->stats.triangles_drawn--;
        r->count_only = 1;
        sl_draw_culled(d, t, xo, NULL);
        r->count_only = 0;
    } else if (d->gouraud) {
        for (c = 0; c < 3; c++)
            queue_light(q, xo[c]);
    }
}

#if SL_AVX2
/* The segments' list (j->by_seg): a mesh drawn as by draw.c's
 * batched_front, one material and side, back faces culled.  A segment
 * holds fields, not entries with links, so that the cull writes a group's
 * front faces and a band reads its own eight at a time (sl_cull_seg,
 * sl_seg_draw): the chains' entries cost about 100 instructions a drawn
 * triangle written and read back one by one. */

/* One front face onto segment s (its box cut to the frame). */
static void seg_put1(const jobs_draw *j, sl_seg *s, int t, const int64_t box[4], int tiny)
{
    int top = band_of(j, (int32_t)box[3]), n = s->n++, c;
    s->t[n] = (uint32_t)t;
    for (c = 0; c < 4; c++)
        s->box[c][n] = (int32_t)box[c];
    s->code[n] = (uint8_t)((band_of(j, (int32_t)box[2] - 1) == top ? top : j->njobs) | (tiny ? SL_SEG_TINY : 0));
}

/* Triangle t one at a time (it has an outcode, or is of the range's last
 * few): counted, onto s, or left. */
static void seg_one(const jobs_draw *j, sl_seg *s, int t, const uint32_t *ix, const int32_t band[3], long *culled,
                    long *empty, long *clipped)
{
    const sl_draw *d = j->d;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    int fate = sl_cull_triangle(cv, ix, 1), boxed, c;
    int64_t box[4];
    if (fate == SL_TRI_DROPPED)
        return;
    if (fate == SL_TRI_CULLED) {
        ++*culled;
        return;
    }
    if (fate == SL_TRI_CLIPPED) { /* drawn by every band; counted by the caller, after */
        int n = s->n++;
        s->t[n] = (uint32_t)t;
        for (c = 0; c < 4; c++)
            s->box[c][n] = 0;
        s->code[n] = SL_SEG_CLIP;
        ++*clipped;
        return;
    }
    boxed = sl_cull_box32(cv + ix[0], cv + ix[1], cv + ix[2], band, box);
    if (!boxed) {
        ++*empty;
        return;
    }
    seg_put1(j, s, t, box, boxed == 2);
}

/* Phase 2 with segments, job k: draw_batched's cull of one material's
 * front faces over triangle range k, into segment k. */
static void cull_job_seg(void *arg, int k)
{
    jobs_draw *j = arg;
    const sl_draw *d = j->d;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    /* (a copy: the segments' records share cache lines, and sl_cull_seg
     * counts into s->n group by group, so that two jobs on the array would
     * bounce the line between their cores; 0.115 -> 0.066 ms a job,
     * canonical sphere at 128 stacks on two threads) */
    sl_seg own = j->seg[k], *s = &own;
    long counts[3] = {0, 0, 0}, clipped = 0; /* culled, empty, listed */
    int t, first, end, n;
    int32_t band[3];
    sl_cull_band(d->r->fb, band);
    job_range_of(d->mesh->ntris, j->njobs, k, 8, &first, &end); /* (whole groups: sl_cull_seg's) */
    s->n = 0;
    for (t = first; (t = sl_cull_seg(cv, d->mesh->tri, t, end, band, s, j->lo, j->njobs, counts, j->culled,
                                      j->cones ? &j->cone_view : NULL, d->mesh->cones + SL_CONE_HEADER)) + 8 <= end;
         t += 8) {
        const uint32_t *ix = d->mesh->tri + 3 * (size_t)t;
        int l;
        for (l = 0; l < 8; l++) { /* a corner with an outcode: the group one at a time, in order */
            n = s->n;
            seg_one(j, s, t + l, ix + 3 * l, band, &counts[0], &counts[1], &clipped);
            counts[2] += s->n - n;
        }
    }
    for (; t < end; t++) {
        n = s->n;
        seg_one(j, s, t, d->mesh->tri + 3 * (size_t)t, band, &counts[0], &counts[1], &clipped);
        counts[2] += s->n - n;
    }
    j->seg[k] = own;
    j->clipped[k] = clipped != 0;
    j->stats[k].triangles_culled = counts[0];
    j->stats[k].triangles_empty = counts[1];
    j->listed[k] = (int)counts[2];
}

/* Phase 3 with segments: after_cull's work, the entries across bands and
 * the clipped ones found 32 codes a step. */
static void after_cull_seg(jobs_draw *j)
{
    light_queue q;
    int k, i;
    queue_init(&q, j);
    for (k = 0; k < j->njobs; k++) {
        const sl_seg *s = &j->seg[k];
        add_counts(j, k);
        for (i = sl_seg_next_across(s, 0, j->njobs); i < s->n; i = sl_seg_next_across(s, i + 1, j->njobs))
            after_one(j, &q, (int)s->t[i], s->code[i] == SL_SEG_CLIP);
    }
    queue_flush(&q);
}

/* Segments in the scratch from list on (avail bytes): 1 when they fit.
 * Segment k has room for its range and eight more (sl_cull_seg stores
 * eight lanes). */
static int seg_layout(jobs_draw *j, size_t avail)
{
    char *p = (char *)(void *)j->list;
    size_t used = 0;
    int k, c;
    for (k = 0; k < j->njobs; k++) {
        int first, end;
        size_t room, bytes;
        job_range_of(j->d->mesh->ntris, j->njobs, k, 8, &first, &end); /* (cull_job_seg's ranges) */
        room = (size_t)(end - first) + 8;
        bytes = 5 * 4 * room + ((room + 3) & ~(size_t)3);
        if (bytes > avail - used)
            return 0;
        j->seg_bytes = used + bytes;
        j->seg[k].t = (uint32_t *)(void *)(p + used);
        for (c = 0; c < 4; c++)
            j->seg[k].box[c] = (int32_t *)(void *)(p + used + 4 * room * (size_t)(c + 1));
        j->seg[k].code = (uint8_t *)(p + used + 20 * room);
        used += bytes;
    }
    return 1;
}
#endif

/* Phase 2, job k: the cull of draw.c's draw_cached over triangle range k,
 * into list segment k (which starts at the range's first triangle, so it
 * has room for all of them), with its counts. */
static void cull_job(void *arg, int k)
{
    jobs_draw *j = arg;
    const sl_draw *d = j->d;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    cull_state cs;
    int t, c, first, end, cull = d->r->opts.cull_back;
    int avx2 = SL_AVX2 && d->r->simd >= SL_SIMD_AVX2;
    int32_t band[3];
    sl_cull_band(d->r->fb, band); /* the frame's (the jobs' bands narrow it) */
    job_range(d->mesh->ntris, j->njobs, k, &first, &end);
    cs.j = j;
    cs.out = j->list + first;
    cs.at = first;
    cs.culled = cs.empty = 0;
    for (c = 0; c <= j->njobs; c++)
        cs.link[c] = &j->head[k][c];
    for (t = first; t < end; t++) {
        const uint32_t *ix = d->mesh->tri + 3 * (size_t)t;
#if SL_AVX2
        if (avx2 && t + 8 <= end) {
            cull8(&cs, t, ix, band, cull);
            t += 7;
            continue;
        }
#endif
        (void)avx2;
        cull_one(&cs, t, ix, sl_cull_triangle(cv, ix, cull), band);
    }
    for (c = 0; c <= j->njobs; c++)
        *cs.link[c] = -1;
    j->stats[k].triangles_culled = cs.culled;
    j->stats[k].triangles_empty = cs.empty;
    j->listed[k] = (int)(cs.out - (j->list + first)); /* (the clipped ones counted after) */
}

/* Phase 3, on the caller's thread: the counts summed; the corners of the
 * triangles across bands lit (Gouraud), a clipped triangle's pieces
 * counted (and its corners lit). */
static void after_cull(jobs_draw *j)
{
    light_queue q;
    int k;
    queue_init(&q, j);
    for (k = 0; k < j->njobs; k++) {
        int32_t at;
        add_counts(j, k);
        for (at = j->head[k][j->njobs]; at >= 0; at = j->list[at].next)
            after_one(j, &q, (int)(j->list[at].e >> 3), (int)(j->list[at].e >> 1 & 1));
    }
    queue_flush(&q);
}

/* One listed triangle drawn into the band of rows [rlo, rhi], without a
 * batch. */
static void band_one(sl_draw *d, const listed *l, int64_t rlo, int64_t rhi)
{
    const uint32_t *ix = d->mesh->tri + 3 * (size_t)(l->e >> 3);
    sl_xvertex *xo[3];
    sl_setup s;
    int c;
    sl_cache_corners(d->cache, ix, xo);
    if (l->e & 2) {
        sl_draw_culled(d, (int)(l->e >> 3), xo, NULL);
    } else if (d->plain) {
        for (c = 0; c < 4; c++)
            s.box[c] = l->box[c];
        s.box[2] = s.box[2] < rlo ? rlo : s.box[2];
        s.box[3] = s.box[3] > rhi ? rhi : s.box[3];
        sl_draw_plain(d, (int)(l->e >> 3), xo, (int)(l->e & 1), s.box);
    } else {
        sl_setup_inside(d->r, &xo[0]->win, &xo[1]->win, &xo[2]->win, (int)(l->e & 1), &s);
        sl_draw_culled(d, (int)(l->e >> 3), xo, &s);
    }
}

/* Phase 4: band k's chain and the chain across bands of every segment,
 * merged in draw order, drawn into band k by a renderer of its own. */
static void band_job(void *arg, int k)
{
    jobs_draw *j = arg;
    sl_framebuffer fb;
    sl_renderer r = *j->d->r;
    sl_draw d = *j->d;
    int64_t rlo, rhi;
    int seg;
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
#if SL_AVX2
    batch.nlit_block = 0; /* (d.lit_blocks is NULL here: sl_draw_mesh sets it after the jobs) */
#endif
    batch.light4 = sl_light4_usable(&r.env);
    batch.cache = d.cache;
    batch.front = j->front;
    batch.back = j->back;
    d.batch = (d.plain || r.opts.shading == SL_SHADE_PHONG) && sl_batch_usable(&r) ? &batch : NULL;
#endif
#if SL_AVX2
    if (j->by_seg && d.batch) {
        for (seg = 0; seg < j->njobs; seg++)
            sl_seg_draw(&d, &j->seg[seg], k, j->njobs, (int32_t)rlo, (int32_t)rhi);
        sl_draw_flush(&d);
        j->fragments[k] = r.stats.fragments_tested;
        return;
    }
#endif
    for (seg = 0; seg < j->njobs; seg++) {
        int32_t p = j->head[seg][k], q = j->head[seg][j->njobs];
#if SL_SIMD
        if (d.batch) { /* (draw.c, the batch's calls inline) */
            sl_draw_chains(&d, j->list, p, q, rlo, rhi);
            continue;
        }
#endif
        while (p >= 0 || q >= 0) {
            const listed *l;
            if (q < 0 || (p >= 0 && p < q)) {
                l = &j->list[p];
                p = l->next;
            } else {
                l = &j->list[q];
                q = l->next;
                if (l->box[3] < rlo || l->box[2] > rhi)
                    continue; /* not in this band */
            }
            band_one(&d, l, rlo, rhi);
        }
    }
#if SL_SIMD
    if (d.batch)
        sl_draw_flush(&d);
#endif
    j->fragments[k] = r.stats.fragments_tested;
}

static int jobs_setup(jobs_draw *j, sl_draw *d)
{
    sl_renderer *r = d->r;
    const sl_mesh *m = d->mesh;
    sl_framebuffer fb;
    int b;
    j->d = d;
    j->njobs = r->jobs->threads < SL_MAX_JOBS ? r->jobs->threads : SL_MAX_JOBS;
    if (j->njobs > r->fb->height)
        j->njobs = r->fb->height > 0 ? r->fb->height : 1;
    for (b = 0; b < j->njobs; b++) {
        sl_framebuffer_band(r->fb, b, j->njobs, &fb);
        j->lo[b] = b + 1 < j->njobs ? fb.full_height - fb.y0 - fb.height : INT32_MIN;
    }
    j->front = sl_tri_material(d, 0);
    j->back = d->back ? d->back : j->front;
    j->list = (listed *)(void *)(((uintptr_t)((cull_vert *)(void *)(d->cache + m->nverts) + m->nverts) + 3) &
                                 ~(uintptr_t)3);
#if SL_AVX2
    /* draw_batched's batched_front case, the bands drawing through batches */
    j->by_seg = r->simd >= SL_SIMD_AVX2 && sl_draw_fronts_only(d) &&
                (d->plain || r->opts.shading == SL_SHADE_PHONG) && sl_batch_usable(r) &&
                seg_layout(j, r->scratch_bytes - (size_t)((char *)(void *)j->list - (char *)r->scratch));
    j->cones = j->by_seg && m->cones && m->ntris >= 8 && !r->full_records && !r->count_only &&
               sl_cone_view_init(d, &j->cone_view) && j->cone_view.inside;
    j->culled = NULL;
    j->marks = NULL;
    if (j->cones) { /* the groups' marks after the segments, when they fit (marks_job) */
        size_t ng = (size_t)(m->ntris / 8);
        uint8_t *at = (uint8_t *)(void *)j->list + j->seg_bytes;
        j->nblocks = (size_t)m->nverts / 8 + 1;
        if ((size_t)(at - (uint8_t *)r->scratch) + ng + (size_t)j->njobs * j->nblocks <= r->scratch_bytes)
            j->marks = at;
        /* the mesh inside the clip volume: no triangle should cross a
         * plane, so none reads its records' clip, eye and n (cold_corners,
         * which two bands must not both write); sl_draw.hot, as on one
         * thread */
        d->hot = sl_draw_hot_ok(d);
    }
#endif
    return j->njobs;
}

/* After the run that checked the indices (the first): *bad their first
 * at least nverts, and 1 when there is one. */
static int first_bad(jobs_draw *j, int *bad)
{
    int k;
    if (j->checked)
        return 0;
    j->checked = 1;
    *bad = 3 * j->d->mesh->ntris;
    for (k = 0; k < j->njobs; k++)
        *bad = j->bad[k] < *bad ? j->bad[k] : *bad;
    return *bad < 3 * j->d->mesh->ntris;
}

int sl_draw_by_jobs(sl_draw *d, int *bad)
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
    jobs_setup(&j, d);
    j.checked = 0;
#if SL_AVX2
    if (j.marks) { /* the marks by the jobs, groups in ranges */
        jobs->run(jobs->ctx, j.njobs, marks_job, &j);
        if (first_bad(&j, bad))
            return 1;
        for (k = 0; k < j.njobs && !j.marked[k]; k++)
            ;
        if (k < j.njobs) {
            j.culled = j.marks;
            d->need = need_of(&j, 0);
        } else {
            j.cones = 0; /* no group goes whole: the cull need not test them again */
        }
    }
#endif
    jobs->run(jobs->ctx, j.njobs, transform_job, &j);
    if (first_bad(&j, bad))
        return 1;
    r->stats.triangles_in += m->ntris;
#if SL_AVX2
    if (j.by_seg) {
        jobs->run(jobs->ctx, j.njobs, cull_job_seg, &j);
        for (k = 0; d->hot && k < j.njobs; k++)
            if (j.clipped[k]) { /* (a clipped triangle after all: the records made whole first) */
                d->hot = 0;
                jobs->run(jobs->ctx, j.njobs, transform_job, &j);
            }
        after_cull_seg(&j);
    } else
#endif
    {
        jobs->run(jobs->ctx, j.njobs, cull_job, &j);
        after_cull(&j);
    }
    jobs->run(jobs->ctx, j.njobs, band_job, &j);
    for (k = 0; k < j.njobs; k++)
        r->stats.fragments_tested += j.fragments[k];
    return 1;
}

#else

int sl_draw_by_jobs(sl_draw *d, int *bad)
{
    (void)d;
    (void)bad;
    return 0;
}

#endif
