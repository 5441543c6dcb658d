/* draw.c — triangle assembly: a mesh's triangles from the vertex stage to
 * the rasterizer.
 *
 * Each triangle is first rejected when it lies wholly outside one clip
 * plane, then, when it lies inside the clip volume, culled on its snapped
 * window positions (zero area, or a back face) before anything is lit.
 * What survives gets its material and (Gouraud) its lit corners; a
 * triangle that crosses a plane is clipped and drawn as a fan.
 */
#include <string.h>
#include "draw.h"
#include "simd.h"

/* The triangle crosses a clip plane: clip, then draw the polygon as a fan. */
static SL_NOINLINE void draw_clipped(sl_draw *d, const sl_prim *p, const sl_cvert cv[3], unsigned outside_any)
{
    sl_cvert poly[SL_MAX_CLIP_VERTS];
    const sl_cvert *in[3];
    sl_setup s;
    int c, n;
    in[0] = &cv[0]; in[1] = &cv[1]; in[2] = &cv[2];
    n = sl_clip_triangle(in, outside_any, p->nvary, d->gx, d->gy, poly);
    d->r->stats.triangles_clipped++;
    for (c = 1; c + 1 < n; c++)
        if (sl_setup_triangle(d->r, poly[0].clip, poly[c].clip, poly[c + 1].clip, &s) &&
            sl_setup_has_pixels(d->r, &s))
            sl_raster_triangle(d->r, p, &poly[0], &poly[c], &poly[c + 1], &s);
}

#if SL_SIMD
/* Flat: the colours of triangles k .. k+3 of the batch; four of one
 * material in lanes, else one by one (sl_flat_color). */
static void flat_colours(const sl_draw *d, sl_batch *b, int k)
{
    int n = b->n - k < 4 ? b->n - k : 4, l, same = n == 4 && b->light4;
    for (l = 1; l < n; l++)
        same = same && b->mat[k + l] == b->mat[k];
    if (same) {
        sl_flat4(d, b, k, b->mat[k]);
        return;
    }
    for (l = 0; l < n; l++) {
        const sl_xvertex *xv[3];
        xv[0] = sl_batch_corner(b, k + l, 0); /* back in the order it came: 0 2 1 */
        xv[1] = sl_batch_corner(b, k + l, b->back_face[k + l] ? 2 : 1);
        xv[2] = sl_batch_corner(b, k + l, b->back_face[k + l] ? 1 : 2);
        b->flat[k + l] = sl_flat_color(d, xv, b->mat[k + l], b->side[k + l]);
    }
}

void sl_draw_flush(sl_draw *d)
{
    sl_batch *b = d->batch;
    sl_xvertex *v[4];
    int i, l;
    if (!b->n)
        return;
    i = 0;
#if SL_AVX2
    if (b->nlit_block) { /* (sl_draw.lit_blocks) */
        sl_light8_blocks(d, b->front, b->back, b->lit_block, b->nlit_block);
        b->nlit_block = 0;
    }
    if (d->r->simd >= SL_SIMD_AVX2 && !d->sep_spec) {
        /* eight at a time while more than four are left (all of them when
         * the records lack eye and n: sl_light4 reads them) */
        i = d->hot ? b->nlit : (b->nlit + 3) / 8 * 8;
        i = i < b->nlit ? i : b->nlit;
        sl_light8_list(d, b->front, b->back, b->lit, i);
    }
#endif
    for (; i < b->nlit; i += 4) { /* four at a time, the last repeated */
        for (l = 0; l < 4; l++)
            v[l] = b->lit[i + l < b->nlit ? i + l : b->nlit - 1];
        sl_light4(d, b->front, b->back, v);
    }
    b->nlit = 0;
    if (d->r->opts.shading == SL_SHADE_FLAT)
        for (i = 0; i < b->n && i < SL_BATCH; i += 4) /* flat: the colours, four at a time */
            flat_colours(d, b, i);
    sl_batch_flush(d->r, b);
}

/* Gouraud: the corners of a triangle not yet lit with its material onto
 * the batch's list (a corner lit before with another one first has the
 * batch drawn: it must keep its colour for them); without the vector
 * lighting, lit here. */
static SL_NOINLINE void batch_light(sl_draw *d, sl_xvertex *const xo[3], const sl_material *front,
                                    const sl_material *back)
{
    sl_batch *b = d->batch;
    int c;
    if (!b->light4) {
        sl_vertex_light_corners(d, front, back, xo);
        return;
    }
    for (c = 0; c < 3; c++)
        if (xo[c]->lit != front && (xo[c]->lit || (b->nlit && b->front != front))) {
            sl_draw_flush(d);
            break;
        }
    for (c = 0; c < 3; c++)
        if (xo[c]->lit != front) {
            xo[c]->lit = front;
            b->lit[b->nlit++] = xo[c];
        }
    b->front = front;
    b->back = back;
}

/* A triangle into the batch (tiny: under 64 px each way), its corners
 * ix in the order they came, drawn when the batch is full. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void batch_put(sl_draw *d, const uint32_t ix[3], int back_face, int side,
                             const int64_t box[4], int tiny, const sl_material *mat)
{
    sl_batch *b = d->batch;
    int k = b->n;
    b->vi[0][k] = ix[0];
    b->vi[1][k] = back_face ? ix[2] : ix[1]; /* counter-clockwise */
    b->vi[2][k] = back_face ? ix[1] : ix[2];
    b->side[k] = side;
    b->back_face[k] = back_face;
    b->box[0][k] = (int32_t)box[0]; b->box[1][k] = (int32_t)box[1]; /* pixels: 32 bits */
    b->box[2][k] = (int32_t)box[2]; b->box[3][k] = (int32_t)box[3];
    b->tiny[k] = tiny;
    b->mat[k] = mat; /* flat: lit at the flush (flat_colours); phong: shaded with it */
    if ((b->n = k + 1) == SL_BATCH)
        sl_draw_flush(d);
}

#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void batch_add(sl_draw *d, sl_xvertex *const xo[3], const sl_material *front,
                             const sl_material *back, int back_face, const int64_t box[4], int tiny)
{
    sl_batch *b = d->batch;
    int side = back_face && d->two_sided;
    uint32_t ix[3];
    if (d->gouraud && (xo[0]->lit != front || xo[1]->lit != front || xo[2]->lit != front ||
                       !b->light4))
        batch_light(d, xo, front, back);
    ix[0] = (uint32_t)(xo[0] - b->cache);
    ix[1] = (uint32_t)(xo[1] - b->cache);
    ix[2] = (uint32_t)(xo[2] - b->cache);
    batch_put(d, ix, back_face, side, box, tiny, side ? back : front);
}
#endif

#if SL_AVX2
/* sl_draw.hot: the corners' clip, eye and n, for a triangle drawn
 * outside the batch (lit alone, or clipped): the vertex stage's values. */
static SL_NOINLINE void cold_corners(const sl_draw *d, sl_xvertex *const xo[3])
{
    int c;
    for (c = 0; c < 3; c++) {
        sl_xvertex x;
        sl_vertex_transform(d, (int)(xo[c] - d->cache), &x);
        xo[c]->clip = x.clip;
        xo[c]->eye = x.eye;
        xo[c]->n = x.n;
    }
}
#endif

void sl_draw_plain(sl_draw *d, int t, sl_xvertex *const xo[3], int back_face, const int64_t box[4])
{
    const sl_material *front = sl_tri_material(d, t), *back = d->back ? d->back : front;
    const sl_xvertex *xv[3];
    sl_vec3 flat[2];
#if SL_AVX2
    if (d->hot)
        cold_corners(d, xo);
#endif
    xv[0] = xo[0];
    xv[1] = xo[1];
    xv[2] = xo[2];
    if (!d->gouraud) {
        flat[0] = sl_flat_color(d, xv, front, 0);
        flat[1] = d->two_sided ? sl_flat_color(d, xv, back, 1) : flat[0];
    }
    if (d->gouraud)
        sl_vertex_light_corners(d, front, back, xo);
    sl_raster_cached(d->r, xv, back_face, box, flat);
}

void sl_draw_culled(sl_draw *d, int t, sl_xvertex *const xo[3], sl_setup *s)
{
    const sl_material *front = sl_tri_material(d, t), *back = d->back ? d->back : front;
    const sl_xvertex *xv[3];
    sl_cvert cv[3];
    sl_prim p;
    int c, small = 0;
    xv[0] = xo[0];
    xv[1] = xo[1];
    xv[2] = xo[2];
#if SL_FAST_METHODS
    small = s && d->r->opts.shading == SL_SHADE_ADAPTIVE && sl_adaptive_too_small(s);
#endif
    if (s && d->plain) { /* flat or Gouraud, nothing to clip */
        sl_draw_plain(d, t, xo, s->back, s->box);
        return;
    }
#if SL_AVX2
    if (d->hot)
        cold_corners(d, xo);
#endif
    if (d->gouraud && !small)
        sl_vertex_light_corners(d, front, back, xo);
    for (c = 0; c < 3; c++) {
        cv[c].clip[0] = xv[c]->clip.x;
        cv[c].clip[1] = xv[c]->clip.y;
        cv[c].clip[2] = xv[c]->clip.z;
        cv[c].clip[3] = xv[c]->clip.w;
    }
    sl_prim_setup(d, xv, front, back, small, &p);
    for (c = 0; c < 3; c++)
        sl_corner_varyings(d, p.mode, xv[c], &cv[c]);
#if SL_TEXTURES
    if (p.tex)
        sl_corner_uvs(d, t, &p, cv);
#endif
    if (!s) {
        draw_clipped(d, &p, cv, xv[0]->code | xv[1]->code | xv[2]->code);
        return;
    }
    sl_raster_triangle(d->r, &p, &cv[0], &cv[1], &cv[2], s);
}

/* One triangle whose corners were transformed into local[]. */
static SL_NOINLINE void draw_triangle(sl_draw *d, int t)
{
    sl_xvertex local[3], *xo[3];
    sl_setup s;
    unsigned any;
    sl_vertex_corners(d, t, local, xo);
    any = xo[0]->code | xo[1]->code | xo[2]->code;
    if ((xo[0]->code & xo[1]->code & xo[2]->code) || (any & SL_CLIP_NONFINITE))
        return;                               /* wholly outside one plane, or NaN/Inf */
    if (!any) {                               /* inside: cull before any lighting */
        if (!sl_setup_from(d->r, &xo[0]->win, &xo[1]->win, &xo[2]->win, &s) ||
            !sl_setup_has_pixels(d->r, &s))
            return;
        sl_draw_culled(d, t, xo, &s);
        return;
    }
    sl_draw_culled(d, t, xo, NULL);
}

/* The cull's packed copy of cached vertices [first, end). */
static void cull_verts(const sl_draw *d, int first, int end)
{
    const sl_xvertex *cache = d->cache;
    cull_vert *cv = (cull_vert *)(void *)(cache + d->mesh->nverts);
    int i;
    for (i = first; i < end; i++)
        sl_cull_vert_of(&cv[i], &cache[i]);
}

/* A plain triangle from the cull: its pixel box, then sl_draw_plain (out
 * of line: the box is on the stack only while it is drawn). */
static SL_NOINLINE void draw_plain_boxed(sl_draw *d, int t, sl_xvertex *const xo[3],
                                         const cull_vert *cv, const uint32_t *ix, int back)
{
    int64_t box[4];
    sl_cull_box(d->r->fb, cv, ix, box);
    if (box[0] <= box[1] && box[2] <= box[3])
        sl_draw_plain(d, t, xo, back, box);
    else
        d->r->stats.triangles_empty++;
}

#if SL_SIMD
/* draw_cached for flat and Gouraud through a batch: the cull, the box and
 * the batch's list in one loop; a triangle to clip has what waits drawn
 * first, so that the order stays. */
/* A triangle inside the clip volume with its pixel box into the batch, or
 * (phong, not tiny) set up and drawn alone after what waits. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void batch_boxed(sl_draw *d, int t, sl_xvertex *const xo[3], const sl_material *front,
                               int back_face, const int64_t box[4], int tiny)
{
    if (sl_batch_takes(d->r, box, tiny)) {
        batch_add(d, xo, front, d->back ? d->back : front, back_face, box, tiny);
    } else {
        sl_setup s;
        sl_draw_flush(d);
        sl_setup_inside(d->r, &xo[0]->win, &xo[1]->win, &xo[2]->win, back_face, &s);
        sl_draw_culled(d, t, xo, &s);
    }
}

/* One triangle of draw_batched after its cull (fate). */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void batched_one(sl_draw *d, int t, const uint32_t *ix, int fate, const int32_t band[3],
                               const sl_box8 *boxes, int k)
{
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    sl_xvertex *xo[3];
    const sl_material *front;
    int64_t box[4];
    int boxed;
    if (fate == SL_TRI_DROPPED)
        return;
    if (fate == SL_TRI_CULLED) {
        d->r->stats.triangles_culled++;
        return;
    }
    sl_cache_corners(d->cache, ix, xo);
    if (fate == SL_TRI_CLIPPED) {
        sl_draw_flush(d);
        sl_draw_culled(d, t, xo, NULL);
        return;
    }
    boxed = boxes ? sl_box8_get(boxes, k, box) /* the AVX2 cull's */
                  : sl_cull_box32(cv + ix[0], cv + ix[1], cv + ix[2], band, box);
    if (!boxed) {
        d->r->stats.triangles_empty++;
        return;
    }
    front = d->front ? d->front : sl_tri_material(d, t);
    batch_boxed(d, t, xo, front, fate == SL_TRI_BACK, box, boxed == 2);
}

/* A culled triangle with its pixel box onto the batch, its Gouraud
 * corners already lit or on the batch's list: corners ix in the order they
 * came; a Phong one that is not tiny set up and drawn alone. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void batch_listed(sl_draw *d, int t, const uint32_t ix[3], const sl_material *front,
                                int back_face, const int64_t box[4], int tiny)
{
    int side = back_face && d->two_sided;
    if (!sl_batch_takes(d->r, box, tiny)) {
        sl_xvertex *xo[3];
        sl_cache_corners(d->cache, ix, xo);
        batch_boxed(d, t, xo, front, back_face, box, tiny);
        return;
    }
    batch_put(d, ix, back_face, side, box, tiny, side && d->back ? d->back : front);
}

/* One listed triangle onto the batch (sl_draw_chains): its Gouraud
 * corners not yet lit onto the batch's list (batched_front's), or lit now
 * without the vector lighting. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void listed_one(sl_draw *d, int t, const uint32_t ix[3], int back_face, const int64_t box[4],
                              int tiny)
{
    sl_batch *b = d->batch;
    sl_xvertex *cache = d->cache;
    int c;
    if (d->gouraud && !b->light4) {
        sl_xvertex *xo[3];
        sl_cache_corners(cache, ix, xo);
        sl_vertex_light_corners(d, d->front, d->back ? d->back : d->front, xo);
    } else if (d->gouraud) {
        for (c = 0; c < 3; c++)
            sl_batch_list_corner(b, cache + ix[c], d->front);
    }
    batch_listed(d, t, ix, d->front, back_face, box, tiny);
}

void sl_draw_listed(sl_draw *d, int t, const int64_t box[4], int tiny)
{
    listed_one(d, t, d->mesh->tri + 3 * (size_t)t, 0, box, tiny);
}

void sl_draw_clipped(sl_draw *d, int t)
{
    sl_xvertex *xo[3];
    sl_cache_corners(d->cache, d->mesh->tri + 3 * (size_t)t, xo);
    sl_draw_flush(d); /* what waits drawn first: the order stays */
    sl_draw_culled(d, t, xo, NULL);
}

void sl_draw_chains(sl_draw *d, const sl_listed *list, int32_t p, int32_t q, int64_t rlo, int64_t rhi)
{
    while (p >= 0 || q >= 0) {
        const sl_listed *l;
        const uint32_t *ix;
        int64_t box[4];
        if (q < 0 || (p >= 0 && p < q)) {
            l = list + p;
            p = l->next;
        } else {
            l = list + q;
            q = l->next;
            if (l->box[3] < rlo || l->box[2] > rhi)
                continue; /* not in these rows */
        }
        ix = d->mesh->tri + 3 * (size_t)(l->e >> 3);
        if (l->e & 2) {
            sl_draw_clipped(d, (int)(l->e >> 3));
            continue;
        }
        box[0] = l->box[0];
        box[1] = l->box[1];
        box[2] = l->box[2] < rlo ? rlo : l->box[2];
        box[3] = l->box[3] > rhi ? rhi : l->box[3];
        listed_one(d, (int)(l->e >> 3), ix, (int)(l->e & 1), box, (int)(l->e >> 2 & 1));
    }
}

/* batched_one for a front face inside the clip volume with pixels (k:
 * its lane in boxes), when the mesh has one material, one side shown and
 * back faces culled: its Gouraud corners not yet lit onto the batch's
 * list (what batch_light does in that case; a Gouraud triangle always
 * goes into the batch), then onto the batch. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void batched_front(sl_draw *d, int t, const uint32_t *ix, const sl_box8 *boxes, int k)
{
    sl_batch *b = d->batch;
    sl_xvertex *cache = d->cache;
    int64_t box[4];
    int c;
    sl_box8_get(boxes, k, box);
    if (d->gouraud) /* its first triangle's corners: lit at the flush */
        for (c = 0; c < 3; c++)
            sl_batch_list_corner(b, cache + ix[c], d->front);
    batch_listed(d, t, ix, d->front, 0, box, (int)(boxes->tiny >> k & 1));
}

int sl_draw_fronts_only(const sl_draw *d)
{
    const sl_renderer *r = d->r;
    return d->front && !d->two_sided && r->opts.cull_back && sl_light4_usable(&r->env) &&
           (d->gouraud || r->opts.shading == SL_SHADE_FLAT || r->opts.shading == SL_SHADE_PHONG);
}

static void draw_batched(sl_draw *d)
{
    const uint32_t *ix = d->mesh->tri;
    const cull_vert *cv = (const cull_vert *)(const void *)(d->cache + d->mesh->nverts);
    sl_renderer *r = d->r;
    const sl_framebuffer *fb = r->fb;
    int32_t band[3];
    int t = 0, cull = r->opts.cull_back, n = d->mesh->ntris;
    sl_batch batch;
    batch.n = batch.nlit = 0;
#if SL_AVX2
    batch.nlit_block = 0;
#endif
    batch.light4 = sl_light4_usable(&r->env);
    batch.cache = d->cache;
    d->batch = &batch;
    sl_cull_band(fb, band);
#if SL_AVX2
    /* one material, one side, back faces culled: the front faces straight
     * onto the list (batched_front) */
    int one = sl_draw_fronts_only(d);
    if (one) {
        batch.front = d->front;
        batch.back = d->back ? d->back : d->front;
    }
    if (r->simd >= SL_SIMD_AVX2)
        for (; t + 8 <= n; t += 8, ix += 24) { /* eight at a time; then only the ones left */
            unsigned fr, bk, coded, todo;
            sl_box8 boxes;
            if (one) { /* the groups the cull puts onto the batch itself; then this one */
                int to = sl_cull_batch(d, cv, t, n, band);
                ix += 3 * (size_t)(to - t);
                if ((t = to) + 8 > n)
                    break;
                /* (a group the cones cull whole is never where it stops:
                 * it skips those itself) */
            }
            (one ? sl_cull8_front_avx2 : sl_cull8_avx2)(cv, ix, &fr, &bk, &coded, band, &boxes);
            bk &= ~coded;
            if (cull) {
                r->stats.triangles_culled += boxes.nback;
                bk = 0;
            }
            if (one) {
                unsigned live = fr & ~coded & ~boxes.empty;
                r->stats.triangles_empty += boxes.nempty;
                if (!coded && !live)
                    continue;
                if (!coded && sl_batch_put8(d, &boxes, live)) { /* the lanes onto the batch at once */
                    if (batch.n >= SL_BATCH)
                        sl_draw_flush(d);
                    continue;
                }
                for (todo = live | coded; todo; todo &= todo - 1) {
                    int k = __builtin_ctz(todo);
                    if (coded >> k & 1)
                        batched_one(d, t + k, ix + 3 * k, sl_cull_triangle(cv, ix + 3 * k, cull), band, NULL, 0);
                    else
                        batched_front(d, t + k, ix + 3 * k, &boxes, k);
                }
                continue;
            }
            for (todo = (fr & ~coded) | bk | coded; todo; todo &= todo - 1) {
                int k = __builtin_ctz(todo);
                if (coded >> k & 1) {
                    batched_one(d, t + k, ix + 3 * k, sl_cull_triangle(cv, ix + 3 * k, cull), band, NULL, 0);
                } else { /* the box from the lanes */
                    batched_one(d, t + k, ix + 3 * k, fr >> k & 1 ? SL_TRI_FRONT : SL_TRI_BACK, band,
                                &boxes, k);
                }
            }
        }
#endif
    for (; t < n; t++, ix += 3)
        batched_one(d, t, ix, sl_cull_triangle(cv, ix, cull), band, NULL, 0);
    sl_draw_flush(d);
    d->batch = NULL;
}
#endif

#if SL_SIMD
/* 1 when draw_cached draws d's triangles through a batch (draw_batched). */
static int draws_batched(const sl_draw *d)
{
    return (d->plain || d->r->opts.shading == SL_SHADE_PHONG) && !d->tex && sl_batch_usable(d->r);
}
#endif

#if SL_AVX2
int sl_draw_hot_ok(const sl_draw *d)
{
    const sl_renderer *r = d->r;
    return r->simd >= SL_SIMD_AVX2 && !r->full_records && d->gouraud && d->plain && !d->sep_spec &&
           sl_light4_usable(&r->env) && draws_batched(d);
}
#endif

/* The triangles of a mesh whose vertices are all in the cache: the trivial
 * reject and the back-face cull on the packed positions first, in one
 * tight loop, and only what survives goes on. */
static void draw_cached(sl_draw *d)
{
    const uint32_t *ix = d->mesh->tri;
    sl_xvertex *cache = d->cache, *xo[3];
    const cull_vert *cv = (const cull_vert *)(const void *)(cache + d->mesh->nverts);
    sl_renderer *r = d->r;
    int t, cull = r->opts.cull_back;
#if SL_SIMD
    if (draws_batched(d)) {
        draw_batched(d);
        return;
    }
#endif
    for (t = 0; t < d->mesh->ntris; t++, ix += 3) {
        int fate = sl_cull_triangle(cv, ix, cull);
        sl_setup s;
        if (fate == SL_TRI_DROPPED)
            continue;
        if (fate == SL_TRI_CULLED) {
            r->stats.triangles_culled++;
            continue;
        }
        sl_cache_corners(cache, ix, xo);
        if (fate == SL_TRI_CLIPPED) {
            sl_draw_culled(d, t, xo, NULL);
        } else if (d->plain) {
            draw_plain_boxed(d, t, xo, cv, ix, fate == SL_TRI_BACK);
        } else {
            sl_setup_inside(r, &xo[0]->win, &xo[1]->win, &xo[2]->win, fate == SL_TRI_BACK, &s);
            if (sl_setup_has_pixels(r, &s))
                sl_draw_culled(d, t, xo, &s);
        }
    }
}

void sl_transform_range(const sl_draw *d, int first, int end)
{
    sl_renderer *r = d->r;
    int i = first, k;
    /* in pieces, so that the cull's copy is made while they are in cache */
    while (i < end) {
        int piece = end - i < 256 ? end - i : 256;
        /* (the SSE2 stage writes the cull's copies as it goes) */
        int k0 = k = r->simd ? sl_transform_sse2(r, &d->mv, &d->nm, d->mesh, i, i + piece, d->gx,
                                                 d->gy, d->hot, d->need, d->cache) : i;
        for (; k < i + piece; k++)
            sl_vertex_transform(d, k, &d->cache[k]);
        cull_verts(d, k0, i + piece);
        i += piece;
    }
}

#if SL_SIMD
/* Where the first block of sixteen indices with one at least nverts (> 0)
 * starts, or the end of the whole blocks. */
static int first_bad_block(const uint32_t *idx, int n, int nverts)
{
    const __m128i flip = _mm_set1_epi32((int)0x80000000u);
    const __m128i last = _mm_xor_si128(_mm_set1_epi32(nverts - 1), flip);
    int i;
    for (i = 0; i + 16 <= n; i += 16) {
        const __m128i *p = (const __m128i *)(const void *)(idx + i);
        __m128i a = _mm_cmpgt_epi32(_mm_xor_si128(_mm_loadu_si128(p), flip), last);
        __m128i b = _mm_cmpgt_epi32(_mm_xor_si128(_mm_loadu_si128(p + 1), flip), last);
        __m128i c = _mm_cmpgt_epi32(_mm_xor_si128(_mm_loadu_si128(p + 2), flip), last);
        __m128i e = _mm_cmpgt_epi32(_mm_xor_si128(_mm_loadu_si128(p + 3), flip), last);
        if (_mm_movemask_epi8(_mm_or_si128(_mm_or_si128(a, b), _mm_or_si128(c, e))))
            break;
    }
    return i;
}
#endif

int sl_first_bad_index(const sl_renderer *r, const uint32_t *idx, int n, int nverts)
{
    int i = 0;
    if (nverts <= 0)
        return 0;
#if SL_SIMD
#if SL_AVX2
    if (r->simd >= SL_SIMD_AVX2)
        i = sl_first_bad_block_avx2(idx, n, nverts);
#endif
    i += first_bad_block(idx + i, n - i, nverts);
#endif
    (void)r;
    for (; i < n; i++)
        if (idx[i] >= (uint32_t)nverts)
            return i;
    return n;
}

#if SL_AVX2
/* The one-thread draw's bytes in the scratch after the cull's copies,
 * where the jobs' list would be (nothing else is there on this thread):
 * part 0 the groups' culled[] (ntris / 8), 1 the vertex blocks' need[]
 * (nverts / 8 + 1), 2 the blocks' lit_blocks (as many and 3 more); NULL
 * when the scratch ends before the part does. */
static uint8_t *one_thread_bytes(const sl_draw *d, int part)
{
    const sl_mesh *m = d->mesh;
    const size_t size[3] = {(size_t)(m->ntris / 8), (size_t)m->nverts / 8 + 1, (size_t)m->nverts / 8 + 4};
    size_t at = sl_scratch_bytes_for(m->nverts);
    int k;
    for (k = 0; k < part; k++)
        at += size[k];
    return d->r->scratch_bytes < at + size[part] ? NULL : (uint8_t *)d->r->scratch + at;
}

/* The groups of eight back faces the mesh's cones cull whole (cones.c),
 * when d is drawn by draw_batched's one-material AVX2 cull on this thread
 * and nothing reads the records of the vertices they skip. */
static void cone_groups(sl_draw *d)
{
    const sl_renderer *r = d->r;
    const sl_mesh *m = d->mesh;
    uint8_t *culled = one_thread_bytes(d, 0), *need = one_thread_bytes(d, 1);
    if (!m->cones || m->ntris < 8 || r->simd < SL_SIMD_AVX2 || r->full_records || r->count_only ||
        !r->opts.cull_back || !draws_batched(d) || !sl_draw_fronts_only(d) || !need)
        return;
    if (sl_cones_mark(d, culled, need)) {
        d->cone_culled = culled;
        d->need = need;
    }
}

/* Gouraud through the AVX2 batch with one material: the corners' vertices
 * listed to light by blocks of eight (sl_draw.lit_blocks). */
static void lit_blocks(sl_draw *d)
{
    uint8_t *at = one_thread_bytes(d, 2);
    if (!d->hot || !sl_draw_fronts_only(d) || !at)
        return;
    d->lit_blocks = at;
    memset(at, 0, (size_t)d->mesh->nverts / 8 + 4);
}
#endif

static int bad_index(const sl_mesh *mesh, int t, sl_error *err)
{
    return sl_error_set(err, "", 0, "triangle %d uses vertex %lu of %d", t / 3, (unsigned long)mesh->tri[t],
                        mesh->nverts);
}

int sl_draw_mesh(sl_renderer *r, const sl_mesh *mesh, const sl_mat4 *model,
                 const sl_material *front, const sl_material *back, sl_error *err)
{
    sl_draw d;
    int t = 3 * mesh->ntris;
    memset(&d, 0, sizeof d);
    d.r = r;
    d.mesh = mesh;
    d.mv = sl_mat4_mul(&r->view, model);
    d.nm = sl_mat4_normal_matrix(&d.mv);
    d.front = front;
    d.back = back;
    if (!front && !(mesh->materials && mesh->nmaterials > 1 && mesh->tri_material))
        d.front = sl_tri_material(&d, 0); /* one material for every triangle */
    d.gouraud = r->opts.shading == SL_SHADE_GOURAUD ||
                (SL_FAST_METHODS && r->opts.shading == SL_SHADE_ADAPTIVE);
    d.plain = r->opts.shading == SL_SHADE_FLAT || r->opts.shading == SL_SHADE_GOURAUD;
#if SL_TEXTURES
    d.tex = mesh->uv && sl_draw_textured(mesh, front, back);
    d.plain = d.plain && !d.tex;
#endif
    d.two_sided = r->opts.two_sided != 0;
    d.sep_spec = r->opts.separate_specular != 0;
    d.gx = SL_GUARD_BAND / (0.5f * (float)r->fb->full_width);
    d.gy = SL_GUARD_BAND / (0.5f * (float)r->fb->full_height);
    if (r->scratch && r->scratch_bytes >= sl_scratch_bytes_for(mesh->nverts)) {
        d.cache = (sl_xvertex *)r->scratch;
        if (sl_draw_by_jobs(&d, &t)) /* (the jobs check the indices before they use one) */
            return t < 3 * mesh->ntris ? bad_index(mesh, t, err) : SL_OK;
    }
    if (mesh->ntris > 0)
        t = sl_first_bad_index(r, mesh->tri, 3 * mesh->ntris, mesh->nverts);
    if (t < 3 * mesh->ntris)
        return bad_index(mesh, t, err);
    r->stats.triangles_in += mesh->ntris;
    if (d.cache) {
#if SL_AVX2
        /* Gouraud through the batch: the lighting reads eye and n from the
         * mesh (sl_light8 only), the set-up only the window position and
         * colour; the vertex stage writes no more */
        d.hot = sl_draw_hot_ok(&d);
        cone_groups(&d);
        lit_blocks(&d);
#endif
        sl_transform_range(&d, 0, mesh->nverts);
        draw_cached(&d);
        return SL_OK;
    }
    for (t = 0; t < mesh->ntris; t++)
        draw_triangle(&d, t);
    return SL_OK;
}
