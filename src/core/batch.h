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

/* The four 3-byte pixels of rgb's lanes (r | g << 8 | b << 16), stored at
 * p where mask m is set: packed into 12 bytes, merged with what is there. */
static const uint64_t sl_keep_lo[16] = {
    0, 0xffffffull, 0xffffff000000ull, 0xffffffffffffull, 0xffff000000000000ull,
    0xffff000000ffffffull, 0xffffffffff000000ull, 0xffffffffffffffffull,
    0, 0xffffffull, 0xffffff000000ull, 0xffffffffffffull, 0xffff000000000000ull,
    0xffff000000ffffffull, 0xffffffffff000000ull, 0xffffffffffffffffull};
static const uint32_t sl_keep_hi[16] = {0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 0xffffff00u, 0xffffff00u,
                                     0xffffff00u, 0xffffff00u, 0xffffffffu, 0xffffffffu,
                                     0xffffffffu, 0xffffffffu};
static inline void sl_store12(uint8_t *p, __m128i rgb, int m)
{
    uint64_t a = (uint64_t)_mm_cvtsi128_si64(rgb), b = (uint64_t)_mm_cvtsi128_si64(_mm_srli_si128(rgb, 8));
    uint64_t lo = (a & 0xffffffu) | (a >> 32) << 24 | b << 48;
    uint32_t hi = (uint32_t)((b >> 16) & 0xffu) | (uint32_t)(b >> 32) << 8;
    if (m != 15) {
        uint64_t olo;
        uint32_t ohi;
        memcpy(&olo, p, 8);
        memcpy(&ohi, p + 8, 4);
        lo = (lo & sl_keep_lo[m]) | (olo & ~sl_keep_lo[m]);
        hi = (hi & sl_keep_hi[m]) | (ohi & ~sl_keep_hi[m]);
    }
    memcpy(p, &lo, 8);
    memcpy(p + 8, &hi, 4);
}

/* AVX2 (x86-64, gcc or clang): tiny triangles as 4x2 (at most four
 * columns wide) or 8x1 stamps, the same operations as raster_batch.c's
 * four-column groups; returns the fragments tested. */
#if SL_AVX2
long sl_draw_tiny_avx2(const sl_renderer *r, const group *q, int l, const int64_t *box, int gouraud);
/* ... and exact Phong's (shade_avx2.c). */
long sl_phong_tiny_avx2(const sl_renderer *r, const group *q, int l, const int64_t *box);
#endif

#endif
#endif
