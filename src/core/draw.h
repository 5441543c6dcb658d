/* draw.h — one mesh's draw, as the vertex stage (vertex.c) and triangle
 * assembly (draw.c) share it (internal).
 *
 * The scratch the caller gives the renderer holds, for a mesh of n
 * vertices: n sl_xvertex (the transformed vertices: what scanlit probe
 * reads back) and n cull_vert (what the cull reads of them, packed).
 */
#ifndef SCANLIT_DRAW_H
#define SCANLIT_DRAW_H

#include "pipeline.h"
#include "shade.h"

/* What the cull reads of a cached vertex, packed: the snapped window
 * position and the outcode, with NOT_OK set for a vertex inside the clip
 * volume whose window position is unusable. */
typedef struct cull_vert {
    int32_t X, Y;
    uint32_t code;
} cull_vert;
#define NOT_OK 0x100u
/* X of a vertex whose code is not 0 (no snapped position is this low): the
 * AVX2 cull finds such corners in the minimum it takes for the box, and
 * loads no code. */
#define SL_CV_CODED INT32_MIN
/* SL_SCRATCH_VERTEX_BYTES (render.h) counts it as 12 bytes */
typedef char sl_cull_vert_is_12_bytes[sizeof(cull_vert) == 3 * sizeof(int32_t) ? 1 : -1];
/* The cull's copy of cached vertex x. */
static inline void sl_cull_vert_of(cull_vert *cv, const sl_xvertex *x)
{
    cv->code = x->code ? x->code : x->win.ok ? 0u : NOT_OK;
    cv->X = cv->code ? SL_CV_CODED : (int32_t)x->win.X;
    cv->Y = cv->code ? 0 : (int32_t)x->win.Y;
}

/* The bits set in an 8-bit mask (no popcount instruction in the baseline
 * x86-64: __builtin_popcount would be a call). */
static inline int sl_bits8(unsigned m)
{
    static const unsigned char n4[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    return n4[m & 15] + n4[m >> 4 & 15];
}

/* What the cull makes of a triangle (its corners' indices ix, their packed
 * copies cv; cull: back faces dropped). */
enum { SL_TRI_DROPPED, SL_TRI_CLIPPED, SL_TRI_CULLED, SL_TRI_FRONT, SL_TRI_BACK };
static inline int sl_cull_triangle(const cull_vert *cv, const uint32_t *ix, int cull)
{
    const cull_vert *a = cv + ix[0], *b = cv + ix[1], *c = cv + ix[2];
    unsigned any = a->code | b->code | c->code, clip = any & ~NOT_OK;
    int64_t det;
    if (clip) /* crosses a plane, unless wholly outside one, or NaN/Inf */
        return (a->code & b->code & c->code & ~NOT_OK) || (clip & SL_CLIP_NONFINITE)
             ? SL_TRI_DROPPED : SL_TRI_CLIPPED;
    if (any) /* a vertex whose window position is unusable */
        return SL_TRI_DROPPED;
    det = (int64_t)(b->X - a->X) * (c->Y - a->Y) - (int64_t)(c->X - a->X) * (b->Y - a->Y);
    if (det == 0)
        return SL_TRI_DROPPED;
    return det > 0 ? SL_TRI_FRONT : cull ? SL_TRI_CULLED : SL_TRI_BACK;
}

/* The pixel box of a triangle inside the clip volume, from its packed
 * corners (sl_pixel_box). */
static inline void sl_cull_box(const sl_framebuffer *fb, const cull_vert *cv, const uint32_t *ix,
                               int64_t box[4])
{
    int64_t X[3], Y[3];
    int i;
    for (i = 0; i < 3; i++) {
        X[i] = cv[ix[i]].X;
        Y[i] = cv[ix[i]].Y;
    }
    sl_pixel_box(fb, X, Y, box);
}

/* sl_cull_box32's band for framebuffer fb: its last column, and the first
 * and last GL rows it holds. */
static inline void sl_cull_band(const sl_framebuffer *fb, int32_t band[3])
{
    band[0] = fb->full_width - 1;
    band[1] = fb->full_height - fb->y0 - fb->height;
    band[2] = fb->full_height - fb->y0 - 1;
}

/* The pixel boxes of eight triangles (sl_cull_box32): columns b[0..1],
 * GL rows b[2..3] of each; bit k of tiny: under 64 px each way, of empty:
 * no pixel centre of the band. */
typedef struct sl_box8 {
    int32_t b[4][8];
    unsigned tiny, empty;
    uint32_t v[3][8];       /* the corners' indices (AVX2 cull) */
    int nback, nempty;      /* back faces, and front faces around no pixel centre,
                               without an outcode (AVX2 cull) */
} sl_box8;
/* Triangle k's box of boxes, returned as sl_cull_box32 returns it (0: no
 * pixel centre, 2: tiny, else 1). */
static inline int sl_box8_get(const sl_box8 *boxes, int k, int64_t box[4])
{
    box[0] = boxes->b[0][k]; box[1] = boxes->b[1][k]; box[2] = boxes->b[2][k]; box[3] = boxes->b[3][k];
    return boxes->empty >> k & 1 ? 0 : 1 + (int)(boxes->tiny >> k & 1);
}

#if SL_AVX2
/* Triangles ix[0..23] (cull_avx2.c): bit k of *front set when triangle k
 * is inside the clip volume and faces the viewer, of *back when it faces
 * away, of *coded when a corner has an outcode (sl_cull_triangle's); with
 * boxes, their pixel boxes in the band (band as for sl_cull_box32). */
void sl_cull8_avx2(const cull_vert *cv, const uint32_t *ix, unsigned *front, unsigned *back,
                   unsigned *coded, const int32_t band[3], sl_box8 *boxes);
/* Where the first block of 32 of the n indices with one at least nverts
 * (> 0) starts, or the end of the whole blocks. */
int sl_first_bad_block_avx2(const uint32_t *idx, int n, int nverts);
/* ... with boxes (not NULL) that hold only the front faces': every lane
 * empty when none of them is a front face without an outcode. */
void sl_cull8_front_avx2(const cull_vert *cv, const uint32_t *ix, unsigned *front, unsigned *back,
                         unsigned *coded, const int32_t band[3], sl_box8 *boxes);
#endif

/* Flat, Gouraud and exact-Phong triangles inside the clip volume, culled
 * and boxed, waiting to be lit and set up together (SSE2 builds): their
 * corners counter-clockwise (as indices in the vertex cache), the side
 * shown, its flat colour or material; the corners still to light, all
 * with one material pair.  They are drawn in the order they came, so the
 * bytes are those of one at a time. */
#define SL_BATCH 128
/* Room for eight more: sl_batch_put8 stores a cull's eight lanes at once
 * while fewer than SL_BATCH wait; the flush takes SL_BATCH and carries the
 * rest over (sl_batch_carry). */
#define SL_BATCH_ROOM (SL_BATCH + 8)
typedef struct sl_batch {
    int n, nlit;
    const sl_xvertex *cache; /* the cache the corners are in */
    uint32_t vi[3][SL_BATCH_ROOM]; /* their indices, corner by corner (AVX2: gathered) */
    int side[SL_BATCH_ROOM];
    int32_t box[4][SL_BATCH_ROOM]; /* pixel boxes (sl_cull_box32's), field by field */
    int tiny[SL_BATCH_ROOM]; /* nonzero: under 64 px each way (raster_batch.c) */
    sl_vec3 flat[SL_BATCH_ROOM];
    const sl_material *mat[SL_BATCH_ROOM]; /* flat, lit at the flush: the side's material */
    int back_face[SL_BATCH_ROOM];
    sl_xvertex *lit[3 * SL_BATCH_ROOM];
#if SL_AVX2
    uint32_t lit_block[3 * SL_BATCH_ROOM]; /* blocks of eight vertices to light (sl_draw.lit_blocks) */
    int nlit_block;
#endif
    const sl_material *front, *back;
    int light4;             /* 1: sl_light4 lights them (sl_light4_usable) */
} sl_batch;
/* Corner c (counter-clockwise) of the batch's triangle k. */
static inline const sl_xvertex *sl_batch_corner(const sl_batch *b, int k, int c)
{
    return b->cache + b->vi[c][k];
}
/* The box of the batch's triangle k. */
static inline void sl_batch_box(const sl_batch *b, int k, int64_t box[4])
{
    box[0] = b->box[0][k]; box[1] = b->box[1][k]; box[2] = b->box[2][k]; box[3] = b->box[3][k];
}
/* Gouraud: corner x, when not yet lit with mat, onto the batch's list of
 * corners to light (lit at the flush), once. */
static inline void sl_batch_list_corner(sl_batch *b, sl_xvertex *x, const sl_material *mat)
{
    if (x->lit != mat) {
        x->lit = mat;
        b->lit[b->nlit++] = x;
    }
}
/* 1 when the renderer's flat, Gouraud or Phong triangles inside the clip
 * volume can go through a batch. */
int sl_batch_usable(const sl_renderer *r);
/* The widest box the AVX2 stamps draw, in eight-column pieces (a wider
 * tiny triangle is walked row by row). */
#define SL_STAMP_COLS 32
/* ... and this one (Phong: the tiny ones at most eight columns wide,
 * SL_STAMP_COLS with AVX2). */
static inline int sl_batch_takes(const sl_renderer *r, const int64_t box[4], int tiny)
{
    if (r->opts.shading != SL_SHADE_PHONG)
        return 1;
    if (SL_AVX2 && r->simd >= SL_SIMD_AVX2) /* AVX2: stamps in pieces of eight columns */
        return tiny && box[1] - box[0] < SL_STAMP_COLS &&
               box[0] + ((box[1] - box[0]) | 7) < r->fb->full_width;
    return tiny && box[1] - box[0] < 8 && box[0] + 7 < r->fb->full_width;
}
/* Sets up and draws the batch's first SL_BATCH triangles, their corners
 * lit; the rest (sl_batch_put8's) are left, moved to the front. */
void sl_batch_flush(sl_renderer *r, sl_batch *b);
#if SL_AVX2
/* The front faces of the lanes of live (a mask) of a cull's boxes onto
 * d->batch at once, in lane order, all of material d->front (cull_avx2.c):
 * their corners, boxes and tiny bits; Gouraud: the corners not yet lit
 * with it onto the batch's list.  Needs d->batch->n < SL_BATCH.  Phong: 0,
 * and nothing put, unless the batch takes every lane (sl_batch_takes);
 * else 1. */
struct sl_draw;
int sl_batch_put8(const struct sl_draw *d, const sl_box8 *boxes, unsigned live);
#endif
#if SL_AVX2
/* draw.c's draw_batched for one material, one side shown and back faces
 * culled: the whole groups of eight of triangles [t, n) culled, counted
 * and their front faces with pixels put onto d->batch (flushed when
 * full) straight from the cull's registers, up to the first group that
 * has a corner's outcode or a front face the batch does not take (Phong),
 * which is left whole, uncounted: its first triangle returned, or where
 * the whole groups end (cull_avx2.c). */
int sl_cull_batch(struct sl_draw *d, const cull_vert *cv, int t, int n, const int32_t band[3]);
#endif
/* Gouraud: lights four vertices (light_simd.c; the same colours as
 * sl_vertex_light). */
struct sl_draw;
void sl_light4(const struct sl_draw *d, const sl_material *front, const sl_material *back,
               sl_xvertex *const v[4]);
#if SL_AVX2
/* sl_light4 for eight vertices (shade_avx2.c; no separate specular). */
void sl_light8(const struct sl_draw *d, const sl_material *front, const sl_material *back,
               sl_xvertex *const v[8]);
/* sl_light8 of v[0 .. n-1] (the last repeated to fill a group of eight),
 * several groups at once, stage by stage. */
void sl_light8_list(const struct sl_draw *d, const sl_material *front, const sl_material *back,
                    sl_xvertex *const *v, int n);
/* ... of the blocks of eight vertices blocks[0 .. n-1] (the vertices
 * 8 b .. 8 b + 7 of the cache, lit with front), read from the mesh's rows
 * as they lie. */
void sl_light8_blocks(const struct sl_draw *d, const sl_material *front, const sl_material *back,
                      const uint32_t *blocks, int n);
#endif
/* Flat: the colours of the batch's triangles k .. k+3, all of material m
 * (light_simd.c; the same colours as sl_flat_color). */
void sl_flat4(const struct sl_draw *d, sl_batch *b, int k, const sl_material *m);

/* sl_cull_box in 32 bits (|X|, |Y| < 2^24): the pixel centres of the
 * band that corners a, b, c hold, band: the last column, the first and the
 * last GL row; 0 when there are none, else 2 when the triangle is under
 * 64 px each way (a batch's tiny one), 1 when it is not. */
static inline int32_t sl_px_floor(int32_t a) { return ((a + (1 << 30)) >> 8) - (1 << 22); }
static inline int sl_cull_box32(const cull_vert *a, const cull_vert *b, const cull_vert *c,
                                const int32_t band[3], int64_t box[4])
{
    int32_t xl = a->X < b->X ? a->X : b->X, xh = a->X < b->X ? b->X : a->X;
    int32_t yl = a->Y < b->Y ? a->Y : b->Y, yh = a->Y < b->Y ? b->Y : a->Y;
    xl = c->X < xl ? c->X : xl;
    xh = c->X > xh ? c->X : xh;
    yl = c->Y < yl ? c->Y : yl;
    yh = c->Y > yh ? c->Y : yh;
    int tiny = xh - xl < 64 * SL_SUBPIXEL && yh - yl < 64 * SL_SUBPIXEL;
    xl = sl_px_floor(xl + SL_SUBPIXEL - 1); /* ceil */
    yl = sl_px_floor(yl + SL_SUBPIXEL - 1);
    xh = sl_px_floor(xh);
    yh = sl_px_floor(yh);
    xl = xl < 0 ? 0 : xl;
    xh = xh > band[0] ? band[0] : xh;
    yl = yl < band[1] ? band[1] : yl;
    yh = yh > band[2] ? band[2] : yh;
    box[0] = xl; box[1] = xh; box[2] = yl; box[3] = yh;
    return xl <= xh && yl <= yh ? 1 + tiny : 0;
}

typedef struct sl_draw {
    sl_renderer *r;
    const sl_mesh *mesh;
    sl_mat4 mv, nm;
    const sl_material *front, *back;
    sl_xvertex *cache;      /* NULL: transform per corner */
    float gx, gy;           /* guard band in clip-space units of w */
    int gouraud, two_sided, sep_spec;
    int plain;              /* flat or Gouraud: sl_raster_cached draws them */
    int tex;                /* the mesh has uv and a material a map (SL_TEXTURES): every
                               triangle through sl_draw_culled, one at a time */
    sl_batch *batch;        /* NULL, or where plain triangles wait (sl_batch_usable) */
    int hot;                /* 1: the cache's records lack clip, eye and n (Gouraud
                               through the AVX2 batch: its lighting takes them from the
                               mesh, sl_eye8_avx2); a triangle that leaves the batch's
                               way has them filled in (draw.c's cold_corners) */
    const uint8_t *cone_culled; /* NULL, or 1 for each group of eight triangles culled
                               whole (cones.c): the cull skips it, its vertices are
                               transformed only where another group needs them */
    const uint8_t *need;    /* with cone_culled: 1 for each block of eight vertices
                               a group not culled whole uses */
    uint8_t *lit_blocks;    /* NULL, or (Gouraud through the AVX2 batch, one material)
                               1 for each block of eight vertices listed to light whole
                               (sl_batch.lit_block), then 3 bytes more */
} sl_draw;

#if SL_AVX2
/* cones.c: what the bound of a group's cull needs of a draw. */
typedef struct sl_cone_view {
    double M[3][3], t[3];   /* the model-view */
    double E[3];            /* the eye in object space */
    double sgn, sigma;      /* the sign of det M3, a bound on its stretch */
    double P0, P5, P10, P14, gx, gy;
    double kdet, G;         /* sx sy P0 P5 |det M3|; the window scale at w = 1 */
    double rkdet, rP0, rP5; /* 1 / kdet, 1 / P0, 1 / P5, rounded up */
    double err[3];          /* the vertex stage's eye-space rounding */
    double sx, sy;          /* the window's half sizes */
    int inside;             /* 1: the mesh's sphere lies inside the clip volume */
} sl_cone_view;
int sl_cone_view_init(const sl_draw *d, sl_cone_view *v);
/* 1 when every triangle of the group in lane `lane` of the four at q (see
 * sl_mesh.cones) is a back face inside the clip volume whose snapped
 * determinant is negative. */
int sl_cone_culls(const sl_cone_view *v, const float *q, int lane);
/* Each group's culled[] and the vertex blocks' need[] (nverts / 8 + 1
 * bytes); 0 when no group is culled (or the view is not one the bound is
 * made for). */
int sl_cones_mark(const sl_draw *d, uint8_t *culled, uint8_t *need);
/* 1 when d may be drawn with sl_draw.hot (draw.c): Gouraud through the
 * AVX2 batch, its lighting from the mesh. */
int sl_draw_hot_ok(const sl_draw *d);
/* sl_cones_mark's work for groups [g, end) (g a multiple of four, a
 * quad's first), need[] set, not cleared; the last range (end at the
 * groups' end) marks the blocks of the triangles after them too. */
int sl_cones_mark_groups(const sl_cone_view *v, const sl_mesh *m, int g, int end, uint8_t *culled,
                         uint8_t *need);
/* The groups of quad q (four, bit l for group 4 q + l) that are culled
 * whole: four lanes at once when the mesh is inside the clip volume
 * (v->inside), else group by group with its own clip-volume test. */
int sl_cones_quad(const sl_cone_view *v, const float *quads, int q);
#endif

/* The corners in cache of the triangle of indices ix. */
static inline void sl_cache_corners(sl_xvertex *cache, const uint32_t ix[3], sl_xvertex *xo[3])
{
    xo[0] = cache + ix[0];
    xo[1] = cache + ix[1];
    xo[2] = cache + ix[2];
}

/* The vertex stage (vertex.c). */
void sl_vertex_transform(const sl_draw *d, int i, sl_xvertex *o);
/* The three corners of triangle t: from the cache, or transformed into
 * local[]. */
void sl_vertex_corners(const sl_draw *d, int t, sl_xvertex local[3], sl_xvertex *xv[3]);
/* Gouraud: lights one vertex with the front (and, two-sided, the back)
 * material. */
void sl_vertex_light(const sl_draw *d, const sl_material *front, const sl_material *back,
                     sl_xvertex *o);
/* Gouraud: lights the corners not yet lit with material front. */
void sl_vertex_light_corners(const sl_draw *d, const sl_material *front, const sl_material *back,
                             sl_xvertex *const xv[3]);
const sl_material *sl_tri_material(const sl_draw *d, int t);
sl_vec3 sl_flat_color(const sl_draw *d, const sl_xvertex *const xv[3], const sl_material *m, int side);
void sl_corner_varyings(const sl_draw *d, sl_shading mode, const sl_xvertex *x, sl_cvert *o);
void sl_prim_setup(const sl_draw *d, const sl_xvertex *const xv[3], const sl_material *front,
                   const sl_material *back, int small, sl_prim *p);
#if SL_TEXTURES
/* 1 when the mesh has uv and a material it is drawn with has a map. */
int sl_draw_textured(const sl_mesh *m, const sl_material *front, const sl_material *back);
/* A textured triangle t's corners' u v into cv[c].v[p->uv_at ..]. */
void sl_corner_uvs(const sl_draw *d, int t, const sl_prim *p, sl_cvert cv[3]);
#endif
#if SL_FAST_METHODS
int sl_adaptive_too_small(const sl_setup *s);
#endif

/* Triangle assembly (draw.c). */
/* Vertices [first, end) into the cache, and the cull's packed copy. */
void sl_transform_range(const sl_draw *d, int first, int end);
/* What follows the cull: the triangle's material and lighting, its
 * varyings, then clipping or the rasterizer.  s: its set-up when it lies
 * inside the clip volume (NULL: it crosses a plane), which the rasterizer
 * reorders. */
void sl_draw_culled(sl_draw *d, int t, sl_xvertex *const xo[3], sl_setup *s);
/* A flat or Gouraud triangle inside the clip volume, culled, with its
 * pixel box: lit and drawn straight from its corners. */
void sl_draw_plain(sl_draw *d, int t, sl_xvertex *const xo[3], int back_face, const int64_t box[4]);
/* Lights and draws what waits in d->batch (SSE2 builds). */
void sl_draw_flush(sl_draw *d);
/* A triangle the jobs left to draw (draw_jobs.c): t << 3 | tiny << 2 |
 * crosses a clip plane << 1 | back face (tiny: under 64 px each way), the
 * next of its chain (an index into the list, -1 at the end) and (inside
 * the clip volume) its pixel box: columns, GL rows. */
typedef struct sl_listed {
    uint32_t e;
    int32_t next;
    int32_t box[4];
} sl_listed;
/* The triangles of chains p and q of list, merged in draw order, drawn
 * through d->batch (SSE2 builds, sl_batch_usable) into GL rows [rlo, rhi],
 * for a mesh of one material (d->front; the batch's front and back set to
 * it): chain p's boxes lie in those rows, chain q's are cut to them (and
 * skipped outside); Gouraud, the corners not yet lit onto the batch's list. */
void sl_draw_chains(sl_draw *d, const sl_listed *list, int32_t p, int32_t q, int64_t rlo, int64_t rhi);
/* 1 when d's front faces go straight from the cull onto the batch (SSE2
 * builds): one material, one side shown, back faces culled, lights the
 * vector lighting takes, and flat, Gouraud or exact Phong (draw.c's
 * batched_front and sl_cull_batch; the jobs' segments). */
int sl_draw_fronts_only(const sl_draw *d);
/* One triangle the jobs left to draw through d->batch (as sl_draw_chains
 * draws it): a front face inside the clip volume with its box (cut to the
 * band's rows) and tiny bit; or one that crosses a clip plane, what waits
 * drawn first. */
void sl_draw_listed(sl_draw *d, int t, const int64_t box[4], int tiny);
void sl_draw_clipped(sl_draw *d, int t);
#if SL_AVX2
/* The jobs' list when the mesh is drawn as by batched_front (one material,
 * one side, back faces culled; AVX2): job k's segment, field by field, in
 * draw order.  code: the band whose rows hold all of the box's (as
 * draw_jobs.c's put decides), the band count njobs for across,
 * SL_SEG_CLIP for a triangle that crosses a clip plane; bit 7 the tiny
 * bit. */
#define SL_SEG_CLIP 0x7f
#define SL_SEG_NONE 0x7e /* a lane of a group stored whole, not to draw */
#define SL_SEG_TINY 0x80
typedef struct sl_seg {
    uint32_t *t;
    int32_t *box[4];
    uint8_t *code;
    int n;
} sl_seg;
/* sl_cull8_front_avx2 for the whole groups of eight of triangles [t, end)
 * (tri: the mesh's indices) onto segment s, up to the first group with a
 * corner's outcode: its first triangle returned (or where the whole groups
 * end).  A group without an outcode has its back faces counted
 * (counts[0]), its front faces around no pixel centre (counts[1]) and the
 * others (counts[2]); when there are those, all eight lanes are stored,
 * each front face with pixels coded by the bands lo[0 .. njobs-1] (band
 * b's lowest GL row; band 0 the top, lo[njobs - 1] INT32_MIN), the other
 * lanes SL_SEG_NONE (cull_avx2.c).  whole (not NULL): 1 for each group of
 * eight the mesh's cones cull whole (sl_cones_mark's); else cones (not
 * NULL): the view of the mesh's groups' bounds quads (sl_mesh.cones after
 * its header), tested as met.  Either way a group culled whole is counted
 * eight back faces without its triangles read. */
int sl_cull_seg(const cull_vert *cv, const uint32_t *tri, int t, int end, const int32_t band[3], sl_seg *s,
                const int32_t *lo, int njobs, long counts[3], const uint8_t *whole, const sl_cone_view *cones,
                const float *quads);
/* Segment s's triangles of band `band` and those across that meet its GL
 * rows [rlo, rhi], cut to them, drawn through d->batch in draw order. */
void sl_seg_draw(sl_draw *d, const sl_seg *s, int band, int njobs, int32_t rlo, int32_t rhi);
/* The first of s's entries from i on that is across bands or clipped, or
 * s->n. */
int sl_seg_next_across(const sl_seg *s, int i, int njobs);
#endif
/* Draws the mesh by the renderer's jobs (draw_jobs.c); 0 when it cannot
 * (no jobs, too little scratch, ...): then the caller draws it.  The jobs
 * check the mesh's indices first (sl_first_bad_index, in ranges): *bad
 * gets the first at least nverts, and then nothing is drawn nor counted,
 * or 3 ntris. */
int sl_draw_by_jobs(sl_draw *d, int *bad);
/* The first of the n indices at least nverts, or n when there is none
 * (0 when nverts is not positive). */
int sl_first_bad_index(const sl_renderer *r, const uint32_t *idx, int n, int nverts);

#endif
