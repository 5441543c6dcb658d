/* shade.h — per-triangle shading state and the span loops (internal).
 *
 * A triangle reaches the span loops as planes: a(x,y) = a0 + dx*x + dy*y in
 * window coordinates, for depth, for 1/w and for each varying divided by w.
 * At a pixel, varying = (a/w)(x,y) / (1/w)(x,y): perspective-correct.  With
 * affine interpolation 1/w is set to 1 at every vertex and the same loops
 * interpolate screen-linearly.
 */
#ifndef SCANLIT_SHADE_H
#define SCANLIT_SHADE_H

#include "pipeline.h"

typedef struct sl_plane { float a0, dx, dy; } sl_plane;

static inline float sl_plane_at(const sl_plane *p, float x, float y)
{
    return p->a0 + p->dx * x + p->dy * y;
}

/* The plane at pixel centre (xc, yc) as every row loop and the depth test
 * take it: the row's part first, then the column's.  A function of the
 * pixel alone, so a row shaded in pieces, four columns at a time or in
 * bands gets the same values. */
static inline float sl_plane_at_centre(const sl_plane *p, float xc, float yc)
{
    return (p->a0 + p->dy * yc) + p->dx * xc;
}

/* A triangle's shape in window coordinates, shared by all its planes. */
typedef struct sl_tri_shape {
    float x0, y0, dx1, dy1, dx2, dy2, inv_area;
} sl_tri_shape;

static inline void sl_tri_shape_init(sl_tri_shape *g, const float *wx, const float *wy)
{
    float area = (wx[1] - wx[0]) * (wy[2] - wy[0]) - (wx[2] - wx[0]) * (wy[1] - wy[0]);
    g->x0 = wx[0];
    g->y0 = wy[0];
    g->dx1 = wx[1] - wx[0];
    g->dy1 = wy[1] - wy[0];
    g->dx2 = wx[2] - wx[0];
    g->dy2 = wy[2] - wy[0];
    /* A sliver whose float area vanishes although its snapped one does not
     * gets constant attributes (those of vertex 0) instead of NaN gradients. */
    g->inv_area = (area > 1e-30f || area < -1e-30f) && area - area == 0.0f ? 1.0f / area : 0.0f;
}

/* The plane a(x,y) = a0 + dadx x + dady y through the values a0, a1, a2
 * at the shape's three vertices. */
static inline void sl_plane_setup(sl_plane *pl, const sl_tri_shape *g, float a0, float a1, float a2)
{
    float da1 = a1 - a0, da2 = a2 - a0;
    pl->dx = (da1 * g->dy2 - da2 * g->dy1) * g->inv_area;
    pl->dy = (da2 * g->dx1 - da1 * g->dx2) * g->inv_area;
    pl->a0 = a0 - pl->dx * g->x0 - pl->dy * g->y0;
}

/* f(X,Y) = A X^2 + B XY + C Y^2 + D X + E Y + F, X and Y measured from the
 * triangle's first vertex (bishop-weimer). */
typedef struct sl_quad { float A, B, C, D, E, F; } sl_quad;

/* One light's constants for a triangle (fast methods). */
typedef struct sl_fast_light {
    const sl_eye_light *l;
    int varying_w;            /* attenuation or spot: att*spot per pixel */
    sl_vec3 KaIa, KdIL, KsIs;
    int spec;                 /* KsIs > 0 and Ks > 0 */
    float spec_min;           /* bases below give under 1/16 LSB: skipped */
    sl_quad d, s, w;          /* bishop-weimer: N.L, R.V or N.H, att*spot */
} sl_fast_light;

/* Per-fragment state of a span: its depth and colour rows, depth. */
typedef struct sl_span {
    float *zb;                /* depth row, or NULL */
    uint16_t *zb16;           /* 16-bit depth row, or NULL */
    uint8_t *crow;            /* colour row */
    sl_pixel_format format;
    int row;                  /* band row */
    float zr, dz;             /* depth plane: the row's part, and its x step */
} sl_span;

struct sl_tri;
/* Shades columns xl..xr of a span at y (window y of the row's centres). */
typedef void (*sl_span_fn)(sl_renderer *r, const struct sl_tri *t, sl_span *s, int xl, int xr,
                           float y);

typedef struct sl_tri {
    sl_shading mode;
    int side;                 /* 1: the back face of a two-sided triangle */
    int nvary;                /* varyings set up in vary[] */
    int sep_spec;             /* gouraud: vary holds colour then specular */
    sl_plane z, w, vary[6];
    sl_vec3 flat;             /* flat colour of this side */
    uint8_t flat_px[3];       /* ... as the framebuffer stores it, flat_bytes of them */
    int flat_bytes;
    int rgb888_zf32;          /* 1: the framebuffer is RGB888 with float depth, and the
                                 loops specialized for it are built (SL_SPAN_SPECIALIZE) */
    int simd;                 /* the vector loops where they apply (SL_SIMD): the
                                 renderer's level, SL_SIMD_SSE2 or SL_SIMD_AVX2; 0 none */
    int phong_sse2;           /* 1: exact Phong's SSE2 loop (simd, RGB888 + float depth,
                                 and no attenuated or spot light) */
    sl_span_fn span;          /* the loop for this mode and framebuffer */
    const sl_material *mat;   /* phong: material of this side; textured: every method's */
#if SL_TEXTURES
    int tex;                  /* 1: textured (shade_tex.c); SL_TRI_TEXTURED reads it */
    sl_plane uv[2];           /* u/w, v/w */
    sl_vec3 flat_spec;        /* flat, separate specular: the secondary colour */
    sl_tex_filter filter;
#endif
#if SL_FAST_METHODS           /* (a small stack for the embedded build) */
    float n;                  /* exponent in use (GL: clamped to 128) */
    sl_vec3 amb;              /* Ke + Ka*Ig + the constant ambient terms */
    int nfl;
    int fast_spec;            /* phong-fast: some light has Ks*Is > 0 (V is needed) */
    int fast_sse2;            /* 1: phong-fast's SSE2 loop (simd, RGB888 + float depth, and no
                                 attenuated or spot light) */
    sl_fast_light fl[SL_MAX_LIGHTS];
    int bw;                   /* 1: bishop-weimer quadratics set up */
    float x0, y0;             /* their origin (window coordinates) */
#endif
} sl_tri;


/* Depth at the centre of column x (sl_plane_at_centre). */
static inline float sl_span_z(const sl_span *s, int x)
{
    return s->zr + s->dz * ((float)x + 0.5f);
}

/* Depth test "less" of depth z (in [0,1]) at column x of a band row's depth
 * (float zb or 16-bit zb16; neither: no test); writes depth when it
 * passes.  Every loop's test, the row loops' included. */
static inline int sl_depth_test(float *zb, uint16_t *zb16, int x, float z)
{
    if (zb) {
        if (!(z < zb[x]))
            return 0;
        zb[x] = z;
    } else if (zb16) {
        /* z in [0,1] after clipping; quantized to 16 bits, rounded */
        uint16_t q = (uint16_t)(z * 65535.0f + 0.5f);
        if (!(q < zb16[x]))
            return 0;
        zb16[x] = q;
    }
    return 1;
}

/* The span's test at column x.  Depth is clamped to [0,1] (GL's depth
 * range): the plane, evaluated at a pixel centre beyond a vertex, can
 * overshoot by an ulp or two. */
static inline int sl_depth_pass(sl_span *s, int x)
{
    return sl_depth_test(s->zb, s->zb16, x, sl_clampf(sl_span_z(s, x), 0.0f, 1.0f));
}

/* Stores colour c at column x of the span's row. */
static inline void sl_span_store(const sl_span *s, int x, sl_vec3 c)
{
    sl_row_store(s->crow, s->format, x, c);
}

/* The hot span loops are written once, as functions of a flag rgb888_zf32
 * that is 1 for the framebuffer sl_framebuffer_init makes (RGB888, float
 * depth) and 0 for any other, and compiled for both values: with it
 * known to be 1 the compiler drops the per-pixel tests of the pixel format
 * and the depth buffer's kind.  The pixels are the same either way.
 * SL_SPAN_SPECIALIZE 0 (the default without the fast methods, for small
 * code) keeps the one general copy. */
#ifndef SL_SPAN_SPECIALIZE
#define SL_SPAN_SPECIALIZE SL_FAST_METHODS
#endif
#if defined(__GNUC__) || defined(__clang__)
#define SL_SPAN_LOOP static inline __attribute__((always_inline))
#else
#define SL_SPAN_LOOP static inline
#endif

/* SL_SIMD 1: the flat, Gouraud, phong-fast and one-light bishop-weimer
 * loops for the RGB888 + float depth framebuffer also exist as SSE2 loops (simd.h), four
 * pixels a step, chosen at run time by sl_renderer.simd.  They give the
 * same bytes as the scalar loops: every lane does the scalar loop's
 * operations in its order (no FMA: the build has -ffp-contract=off), and
 * min/max clamp as the scalar code does, NaN included.  On by default
 * where SSE2 is (every x86-64) and the loops are specialized; -DSL_SIMD=0
 * leaves it out. */
#ifndef SL_SIMD
#if SL_SPAN_SPECIALIZE && defined(__SSE2__)
#define SL_SIMD 1
#else
#define SL_SIMD 0
#endif
#endif
/* SL_AVX2 1: the AVX2 loops are built too (x86-64, gcc or clang: function
 * attributes, no -march), chosen at run time when the processor has AVX2. */
#if SL_SIMD && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SL_AVX2 1
#else
#define SL_AVX2 0
#endif
#if SL_AVX2
/* sl_framebuffer_clear_at's AVX2 stores (raster_avx2.c): pixel (0, 0) of
 * fb already stored, px bytes; the rest of the colour rows and the depth
 * filled with 32-byte stores, no loads. */
void sl_clear_avx2(sl_framebuffer *fb, size_t px);
#endif

static inline int sl_depth_pass_k(sl_span *s, int x, int rgb888_zf32)
{
    if (rgb888_zf32) {
        float z = sl_clampf(sl_span_z(s, x), 0.0f, 1.0f);
        if (!(z < s->zb[x]))
            return 0;
        s->zb[x] = z;
        return 1;
    }
    return sl_depth_pass(s, x);
}

static inline void sl_span_store_k(const sl_span *s, int x, sl_vec3 c, int rgb888_zf32)
{
    if (rgb888_zf32) {
        uint8_t *p = s->crow + 3 * (size_t)x;
        p[0] = sl_unorm8(c.x);
        p[1] = sl_unorm8(c.y);
        p[2] = sl_unorm8(c.z);
    } else {
        sl_span_store(s, x, c);
    }
}

/* The triangle's shading set-up, in one call: its constants for the side
 * it shows, the planes of depth, 1/w and its varyings through the
 * counter-clockwise vertices v (window x, y, depth, 1/w of each in wx ...
 * iw), and for bishop-weimer its quadratics. */
void sl_tri_setup(sl_tri *t, const sl_renderer *r, const sl_prim *p, const sl_cvert *const v[3],
                  const float *wx, const float *wy, const float *wz, const float *iw, int side);
/* Shades columns xl..xr of GL window row `row` (y up). */
void sl_shade_span(sl_renderer *r, const sl_tri *t, int row, int xl, int xr);

/* Flat and Gouraud (raster_rows.c): the span loop of any framebuffer,
 * and the SSE2 raster of the RGB888 + float depth one, which finds and
 * shades the triangle's rows itself (X, Y: the counter-clockwise snapped
 * vertices, box: their pixel box); 0 when it does not apply. */
void sl_span_rows(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y);
int sl_raster_rows_sse2(sl_renderer *r, const sl_tri *t, const int64_t *X, const int64_t *Y,
                        const int64_t *box);

/* The six Phong interpolants (P/w, N/w) and 1/w at the first pixel
 * centre (xl + 1/2, y) of a span, and their steps along x. */
static inline void sl_phong_start(const sl_tri *t, int xl, float y, float q[6], float dq[6],
                                  float *w, float *dw)
{
    float x0 = (float)xl + 0.5f;
    int k;
    for (k = 0; k < 6; k++) {
        q[k] = sl_plane_at(&t->vary[k], x0, y);
        dq[k] = t->vary[k].dx;
    }
    *w = sl_plane_at(&t->w, x0, y);
    *dw = t->w.dx;
}
/* P and N at a fragment from the interpolants q (P/w, N/w) and inv = w,
 * N negated (sign -1) on a back face. */
static inline void sl_phong_at(const float q[6], float inv, float sign, sl_vec3 *P, sl_vec3 *N)
{
    *P = sl_v3(q[0] * inv, q[1] * inv, q[2] * inv);
    *N = sl_v3(q[3] * inv * sign, q[4] * inv * sign, q[5] * inv * sign);
}


/* 1 when triangle t is textured (never without SL_TEXTURES). */
#if SL_TEXTURES
#define SL_TRI_TEXTURED(t) ((t)->tex)
#else
#define SL_TRI_TEXTURED(t) 0
#endif

#if SL_TEXTURES
/* Textured triangles of every method (shade_tex.c): flat and Gouraud as
 * GL_MODULATE (the lit colour times the texel, the separate specular
 * added after), Phong per fragment with Kd and Ka (and Ks, given map_Ks)
 * multiplied by the texels. */
void sl_span_tex(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y);
#endif

/* Fast methods (shade_fast.c, bishop_weimer.c). */
void sl_fast_init(sl_tri *t, const sl_renderer *r);
void sl_span_phong_fast(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y);
/* Fits the quadratics from the triangle's vertices (window x, y, 1/w and
 * varyings P, N, already oriented counter-clockwise); 0 when the triangle
 * is better shaded per pixel (too small, a spotlight, degenerate). */
int sl_bw_setup(sl_tri *t, const sl_renderer *r, const float *wx, const float *wy,
                const float *iw, const float *const vary[3]);
void sl_span_bishop_weimer(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y);
/* For a triangle its quadratics do not fit: 1 when span xl..xr is long
 * enough (and not spotlit) to be fitted piece by piece along x by
 * sl_span_bw_segments, which falls back to phong-fast where a piece
 * fails. */
int sl_bw_span_fits(const sl_tri *t, int xl, int xr);
void sl_span_bw_segments(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y);

#endif
