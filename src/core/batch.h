/* batch.h — a batch's four-triangle groups, as raster_batch.c (SSE2) sets
 * them up and draws them and raster_avx2.c draws their tiny triangles
 * eight lanes at a time (internal; SSE2 builds).
 */
#ifndef SCANLIT_BATCH_H
#define SCANLIT_BATCH_H

#include "draw.h"
#include "simd.h"

#if SL_SIMD

/* Four triangles of the batch, set up: lane l is triangle g + l. */
typedef struct group {
    int n;                        /* lanes in use */
    const sl_batch *b;
    int g;
    /* planes: depth as scalars; [1/w, r/w, g/w, b/w] of each lane */
    float za0[4], zdx[4], zdy[4];
    __m128 a0[4], dx[4], dy[4];
    /* tiny lanes: each edge's functions at the box's first row, columns
     * 0..3, and its steps a row (ey) and four columns (ex4) */
    __m128i e[3][4];
    int32_t ey[3][4], ex4[3][4];
    /* phong: the planes of 1/w and of P/w, N/w: [plane][a0, dx, dy][lane] */
    float pw[3][4], pv[6][3][4];
} group;

/* Triangle i of the batch by raster_rows.c's row loops, from its planes:
 * depth z (a0, dx, dy) and, Gouraud, pl = 1/w, r/w, g/w, b/w. */
void sl_batch_rows(sl_renderer *r, const sl_batch *b, int i, const float z[3], float pl[4][3],
                   int gouraud);

/* AVX2 (x86-64, gcc or clang): the batch eight triangles at a time, tiny
 * ones as 4x2 or 8x1 stamps (raster_avx2.c, shade_avx2.c). */
#if SL_AVX2
#include "simd_avx2.h"
/* The model-view and normal matrices' elements, each in all eight lanes. */
typedef struct sl_eye_mats {
    __m256 mv[16], nm[16];
} sl_eye_mats;
__attribute__((target("avx2,popcnt"))) void sl_eye_mats_init(const sl_draw *d, sl_eye_mats *m);
/* The eye-space positions P (when P is not NULL) and unit normals N (x,
 * y, z rows) of eight cached vertices v, computed again from the mesh
 * (m: sl_eye_mats_init's of d): the vertex stage's values, bit for bit,
 * whether or not it wrote them (sl_draw.hot; vertex_simd.c). */
__attribute__((target("avx2,popcnt"))) void sl_eye8_avx2(const sl_draw *d, const sl_eye_mats *m,
                                                        sl_xvertex *const v[8], __m256 *P, __m256 N[3]);
/* ... of the block of eight vertices from `first` on (a multiple of
 * eight; past the mesh's end, its last vertex repeated), read from the
 * mesh's rows as they lie. */
__attribute__((target("avx2,popcnt"))) void sl_eye8_block_avx2(const sl_draw *d, const sl_eye_mats *m, int first,
                                                              __m256 *P, __m256 N[3]);
/* Exact Phong's fragments that passed the depth test, waiting to be shaded
 * (shade_avx2.c): the tiny triangles' stamps hold a few fragments each,
 * the queue fills all eight lanes of the equation, and SL_FRAGQ_GROUPS
 * groups of eight are shaded together (their dependency chains overlap).
 * Their colours are written in the order the fragments passed, so a pixel
 * ends with its last passing fragment's colour, as if shaded at once.  A
 * stamp puts each fragment's centre there, and its triangle's fragments'
 * P and N are interpolated from them eight at a time (the triangle's
 * planes the same in every lane) when it is done or the queue full. */
typedef struct sl_light_k {
    __m256 pos[3];                /* point: eye-space position; directional: unit vector to it */
    __m256 kdIL[3], ksIs[3];      /* Kd*IL, Ks*Is */
    int directional, spec;        /* spec: Ks*Is is not 0 */
} sl_light_k;
typedef struct sl_phong_k {
    __m256 amb[3];                /* Ke + (Ka*Ig + sum Ka*Ia) */
    sl_light_k l[SL_MAX_LIGHTS];
    float n;
    int nlights, infinite, reflect, sep;
} sl_phong_k;
#define SL_FRAGQ_GROUPS 8
#define SL_FRAGQ_ROOM (8 * SL_FRAGQ_GROUPS + 16) /* up to 8 past the last group, 8 more read */
typedef struct sl_fragq {
    float v[6][SL_FRAGQ_ROOM];    /* P and N (not normalized) */
    float xc[SL_FRAGQ_ROOM], yc[SL_FRAGQ_ROOM]; /* the pixels' centres */
    int32_t off[SL_FRAGQ_ROOM];   /* the pixel's byte offset in the colour rows */
    int n;                        /* waiting: fewer than 8 SL_FRAGQ_GROUPS between calls */
    const sl_material *mat;       /* theirs */
    sl_phong_k k;                 /* the equation's constants with mat */
} sl_fragq;
/* Eight triangles of the batch, set up (raster_avx2.c): lane l is triangle
 * g + l; each plane a0, dx, dy as arrays over the lanes. */
typedef struct group8 {
    const sl_batch *b;
    int g, n;
    float za0[8], zdx[8], zdy[8];  /* depth */
    float pl[4][3][8];             /* gouraud: 1/w, r/w, g/w, b/w (phong: 1/w) */
    float a4[32], dy4[32];         /* gouraud: the lanes' [1/w r/w g/w b/w] a0 and dy,
                                      lane l's at sl_lane4(l) */
    float pv[6][3][8];             /* phong: P/w, N/w */
    int32_t F[3][8], ex[3][8], ey[3][8]; /* tiny lanes: each edge at the box's first
                                            centre (minus its bias), its steps a column
                                            and a row */
    int32_t Fu[3][8], ey2[3][8];   /* ... at the centre above (F + ey), and two rows' step */
    ptrdiff_t zo[8], co[8];        /* the boxes' first pixel's depth and colour offsets */
    unsigned rows, narrow, one8;   /* lanes drawn by rows (not tiny, or too wide for the
                                      stamps), at most four columns wide, at most eight */
    sl_fragq *fq;                  /* phong: the fragments waiting */
} group8;
/* Where lane l's four floats are in group8's a4 and dy4 (the transpose
 * of four 8-lane vectors: lanes l and l + 4 share a 256-bit row). */
static inline int sl_lane4(int l) { return (l & 3) * 8 + (l >> 2) * 4; }
/* A stamp's new depths nz where pm passed: 8x1 (wide) as one 32-byte
 * store; 4x2 as the row's four and, when an upper lane passed, the row
 * above's (hz floats on). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
sl_stamp_depths(float *zb, ptrdiff_t hz, __m256 nz, int pm, int wide)
{
    if (wide) {
        _mm256_storeu_ps(zb, nz);
    } else {
        _mm_storeu_ps(zb, _mm256_castps256_ps128(nz));
        if (pm >> 4)
            _mm_storeu_ps(zb + hz, _mm256_extractf128_ps(nz, 1));
    }
}
/* Lane l: edge i's functions at the first step's eight centres, xoff
 * columns on from the box's first, and its step a step (4x2: two rows;
 * 8x1: one). */
static inline __attribute__((target("avx2,popcnt"), always_inline)) void
sl_edges8(const group8 *q, int l, int i, int wide, int xoff, __m256i *e, __m256i *st)
{
    const __m256i cols = _mm256_add_epi32(_mm256_set1_epi32(xoff), wide ? _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)
                                                                         : _mm256_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3));
    __m256i f0 = _mm256_set1_epi32(q->F[i][l]);
    if (!wide) /* the upper four lanes: the row above */
        f0 = _mm256_blend_epi32(f0, _mm256_set1_epi32(q->Fu[i][l]), 0xf0);
    *e = _mm256_add_epi32(f0, _mm256_mullo_epi32(_mm256_set1_epi32(q->ex[i][l]), cols));
    *st = _mm256_set1_epi32(wide ? q->ey[i][l] : q->ey2[i][l]);
}

/* The batch eight triangles at a time (sl_batch_flush with AVX2). */
void sl_batch_flush_avx2(sl_renderer *r, sl_batch *b);
/* Exact Phong's tiny triangles, the group's lanes (shade_avx2.c), a box
 * wider than eight columns in pieces of eight; returns the fragments
 * tested. */
long sl_phong_group8(const sl_renderer *r, const group8 *q);
/* Gouraud: lane l's box, a piece five to eight columns wide xoff on from
 * its box's first, by 8x2 stamps (raster_avx512.c; sl_renderer.simd
 * SL_SIMD_AVX512): the 8x1 stamps' bytes.  Returns the fragments tested. */
long sl_stamps8x2_gouraud(const sl_renderer *r, const group8 *q, int l, const int64_t *box, int xoff);
/* Shades and writes the fragments waiting in fq (the batch's end). */
void sl_phong_drain8(const sl_renderer *r, sl_fragq *fq);
/* 1 when a tiny triangle's box is drawn by stamps: at most SL_STAMP_COLS
 * columns, and the pieces' eight columns within the row. */
static inline int sl_stamps_fit(const int64_t *box, int width)
{
    return box[1] - box[0] < SL_STAMP_COLS && box[0] + ((box[1] - box[0]) | 7) < width;
}
#endif

#endif
#endif
