/* shade.c — the span loops, one per shading mode.
 *
 * Every loop tests depth first ("less", then writes depth) and shades only
 * the fragments that pass.  Depth and Gouraud's interpolants are evaluated
 * at each column as start + i * step (i pixels from the span's first
 * centre), as are phong-fast's (shade_fast.c); exact Phong's interpolants
 * are stepped by their x gradient.  Which loop shades a triangle's spans
 * is decided once, in sl_tri_init.
 */
#include "shade.h"

#include <string.h>
#include "simd.h"

typedef sl_span span;

SL_SPAN_LOOP void flat_loop(const sl_tri *t, span *s, int xl, int xr, int common)
{
    uint8_t c0 = t->flat_px[0], c1 = t->flat_px[1], c2 = t->flat_px[2];
    int x, n = common ? 3 : t->flat_bytes;
    for (x = xl; x <= xr; x++)
        if (sl_depth_pass_k(s, x, common)) {
            uint8_t *p = s->crow + (size_t)n * (size_t)x;
            p[0] = c0;
            if (n > 1)
                p[1] = c1;
            if (n > 2)
                p[2] = c2;
        }
}

/* The span functions sl_tri_init chooses from, one per mode and
 * framebuffer kind: "common" is RGB888 with float depth. */
static void span_flat_any(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0;
    (void)r; (void)y;
    flat_loop(t, &sp, xl, xr, 0);
}

#if SL_SPAN_SPECIALIZE
static void span_flat_common(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0;
    (void)r; (void)y;
    flat_loop(t, &sp, xl, xr, 1);
}
#endif

#if SL_SIMD
/* SSE2: four pixels a step, the same bytes as flat_loop (simd.h). */
static void span_flat_sse2(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    sl_span sp = *s0;
    uint32_t px[4];
    int x, k;
    (void)r; (void)y;
    for (k = 0; k < 4; k++)
        px[k] = (uint32_t)t->flat_px[0] | (uint32_t)t->flat_px[1] << 8 | (uint32_t)t->flat_px[2] << 16;
    for (x = xl; x + 3 <= xr; x += 4) {
        int m = sse_depth_pass(&sp, x, lanes);
        if (m)
            store3(sp.crow + 3 * (size_t)x, px, m);
    }
    flat_loop(t, &sp, x, xr, 1);
}
#endif

/* Gouraud's planes at the first pixel centre of a span: colour / w (and,
 * with separate specular, specular / w) and 1/w, and their x steps. */
typedef struct gouraud_row {
    int x0;                   /* the column they are at */
    float q[6], dq[6], w, dw;
} gouraud_row;

/* n: the varyings, 3 or (separate specular) 6 */
static inline void gouraud_start(const sl_tri *t, int xl, float y, gouraud_row *g, int n)
{
    float x0 = (float)xl + 0.5f;
    int k;
    g->x0 = xl;
    for (k = 0; k < n; k++) {
        g->q[k] = sl_plane_at(&t->vary[k], x0, y);
        g->dq[k] = t->vary[k].dx;
    }
    g->w = sl_plane_at(&t->w, x0, y);
    g->dw = t->w.dx;
}

/* Colour = (colour / w) / (1/w), each plane at i = x - x0 pixels from the
 * span's start as start + i * step: a function of the column, so the four
 * lanes of the SSE2 loop below compute exactly what this loop does. */
SL_SPAN_LOOP void gouraud_loop(const gouraud_row *g, span *s, int xl, int xr, int common)
{
    float qr = g->q[0], qg = g->q[1], qb = g->q[2], w = g->w;
    float dr = g->dq[0], dg = g->dq[1], db = g->dq[2], dw = g->dw;
    int x;
    for (x = xl; x <= xr; x++)
        if (sl_depth_pass_k(s, x, common)) {
            float i = (float)(x - g->x0), inv = 1.0f / (w + dw * i);
            sl_span_store_k(s, x, sl_v3((qr + dr * i) * inv, (qg + dg * i) * inv,
                                        (qb + db * i) * inv), common);
        }
}

/* Separate specular: the colour and the specular part apart, each
 * clamped, then summed (as GL sums them). */
static void gouraud_sep_loop(const gouraud_row *g, span *s, int xl, int xr)
{
    const float *q = g->q, *d = g->dq;
    int x;
    for (x = xl; x <= xr; x++)
        if (sl_depth_pass(s, x)) {
            float i = (float)(x - g->x0), inv = 1.0f / (g->w + g->dw * i);
            sl_vec3 c = sl_v3((q[0] + d[0] * i) * inv, (q[1] + d[1] * i) * inv, (q[2] + d[2] * i) * inv);
            sl_vec3 sp = sl_v3((q[3] + d[3] * i) * inv, (q[4] + d[4] * i) * inv, (q[5] + d[5] * i) * inv);
            sl_span_store(s, x, sl_v3_add(sl_v3_clamp01(c), sl_v3_clamp01(sp)));
        }
}


static void span_gouraud_any(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0;
    gouraud_row g;
    (void)r;
    gouraud_start(t, xl, y, &g, 3);
    gouraud_loop(&g, &sp, xl, xr, 0);
}

static void span_gouraud_sep(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0;
    gouraud_row g;
    (void)r;
    gouraud_start(t, xl, y, &g, 6);
    gouraud_sep_loop(&g, &sp, xl, xr);
}

#if SL_SPAN_SPECIALIZE
static void span_gouraud_common(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0;
    gouraud_row g;
    (void)r;
    gouraud_start(t, xl, y, &g, 3);
    gouraud_loop(&g, &sp, xl, xr, 1);
}
#endif

#if SL_SIMD
/* SSE2: four pixels a step, the same bytes as gouraud_loop (simd.h). */
static void span_gouraud_sse2(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f), one = _mm_set1_ps(1.0f);
    sl_span sp = *s0;
    gouraud_row g;
    __m128 qr, qg, qb, dr, dg, db, w, dw;
    int x;
    (void)r;
    gouraud_start(t, xl, y, &g, 3);
    if (xr - xl < 3) { /* no four-pixel step: none of the lanes' set-up */
        gouraud_loop(&g, &sp, xl, xr, 1);
        return;
    }
    qr = _mm_set1_ps(g.q[0]);
    qg = _mm_set1_ps(g.q[1]);
    qb = _mm_set1_ps(g.q[2]);
    dr = _mm_set1_ps(g.dq[0]);
    dg = _mm_set1_ps(g.dq[1]);
    db = _mm_set1_ps(g.dq[2]);
    w = _mm_set1_ps(g.w);
    dw = _mm_set1_ps(g.dw);
    for (x = xl; x + 3 <= xr; x += 4) {
        int m = sse_depth_pass(&sp, x, lanes);
        if (m) {
            __m128 i = _mm_add_ps(_mm_set1_ps((float)(x - g.x0)), lanes);
            __m128 inv = _mm_div_ps(one, _mm_add_ps(w, _mm_mul_ps(dw, i)));
            sse_store_rgb(&sp, x, sse_unorm8(_mm_mul_ps(_mm_add_ps(qr, _mm_mul_ps(dr, i)), inv)),
                          sse_unorm8(_mm_mul_ps(_mm_add_ps(qg, _mm_mul_ps(dg, i)), inv)),
                          sse_unorm8(_mm_mul_ps(_mm_add_ps(qb, _mm_mul_ps(db, i)), inv)), m);
        }
    }
    gouraud_loop(&g, &sp, x, xr, 1);
}
#endif

void sl_phong_start(const sl_tri *t, int xl, float y, float q[6], float dq[6], float *w, float *dw)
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

/* Phong: P and N interpolated, N renormalized (sl_illuminate does it), the
 * illumination equation evaluated at every fragment. */
static void span_phong(sl_renderer *r, const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0, *s = &sp;
    float q[6], dq[6], w, dw, sign = t->side ? -1.0f : 1.0f;
    int k, x;
    sl_phong_start(t, xl, y, q, dq, &w, &dw);
    for (x = xl; x <= xr; x++, w += dw) {
        if (sl_depth_pass(s, x)) {
            float inv = 1.0f / w;
            sl_vec3 P, N, c;
            sl_terms terms;
            sl_phong_at(q, inv, sign, &P, &N);
            sl_illuminate(&r->env, t->mat, P, N, &terms);
            c = sl_terms_color(&terms, t->sep_spec);
            sl_span_store(s, x, c);
        }
        for (k = 0; k < 6; k++)
            q[k] += dq[k];
    }
}

void sl_shade_span(sl_renderer *r, const sl_tri *t, int row, int xl, int xr)
{
    sl_framebuffer *fb = r->fb;
    float y = (float)row + 0.5f;
    span s;
    s.row = fb->full_height - 1 - row - fb->y0;
    s.zb = fb->depth ? fb->depth + (size_t)s.row * (size_t)fb->full_width : NULL;
    s.zb16 = fb->depth16 ? fb->depth16 + (size_t)s.row * (size_t)fb->full_width : NULL;
    s.crow = fb->color + (size_t)s.row * fb->stride;
    s.format = fb->format;
    s.x0 = xl;
    s.z = sl_plane_at(&t->z, (float)xl + 0.5f, y);
    s.dz = t->z.dx;
    r->stats.fragments_tested += xr - xl + 1;
    t->span(r, t, &s, xl, xr, y);
}

#if SL_FAST_METHODS
/* bishop-weimer: the triangle's quadratics where they fit (t->bw, set up
 * after sl_tri_init), else span fits along x, else phong-fast. */
static void span_bw(sl_renderer *r, const sl_tri *t, span *s, int xl, int xr, float y)
{
    if (t->bw)
        sl_span_bishop_weimer(r, t, s, xl, xr, y);
    else if (sl_bw_span_fits(t, xl, xr))
        sl_span_bw_segments(r, t, s, xl, xr, y);
    else
        sl_span_phong_fast(r, t, s, xl, xr, y);
}
#endif

static sl_span_fn choose_span(const sl_tri *t)
{
    int common = t->common;
    (void)common; /* unused when the loops are not specialized */
    switch (t->mode) {
    case SL_SHADE_FLAT:
#if SL_SIMD
        if (common && t->simd)
            return span_flat_sse2;
#endif
#if SL_SPAN_SPECIALIZE
        if (common)
            return span_flat_common;
#endif
        return span_flat_any;
    case SL_SHADE_GOURAUD:
        if (t->sep_spec)
            return span_gouraud_sep;
#if SL_SIMD
        if (common && t->simd)
            return span_gouraud_sse2;
#endif
#if SL_SPAN_SPECIALIZE
        if (common)
            return span_gouraud_common;
#endif
        return span_gouraud_any;
#if SL_FAST_METHODS
    case SL_SHADE_PHONG_FAST: return sl_span_phong_fast;
    case SL_SHADE_BISHOP_WEIMER: return span_bw;
#endif
    default: return span_phong;
    }
}

void sl_tri_init(sl_tri *t, const sl_renderer *r, const sl_prim *p, int side)
{
    t->mode = p->mode;
    t->side = side;
    t->sep_spec = p->sep_spec;
    t->nvary = t->mode == SL_SHADE_GOURAUD ? (p->sep_spec ? 6 : 3)
             : t->mode == SL_SHADE_FLAT ? 0 : 6;
    t->flat = p->flat[side];
    t->flat_bytes = 0;
    if (t->mode == SL_SHADE_FLAT) { /* converted once, not per pixel */
        t->flat_bytes = (int)sl_pixel_bytes(r->fb->format);
        sl_row_store(t->flat_px, r->fb->format, 0, t->flat);
    }
    t->mat = p->mat[side];
    t->common = SL_SPAN_SPECIALIZE && r->fb->depth && r->fb->format == SL_RGB888;
    t->simd = SL_SIMD && r->simd;
    t->bw = 0;
    t->nfl = 0;
#if SL_FAST_METHODS
    if (t->mode == SL_SHADE_PHONG_FAST || t->mode == SL_SHADE_BISHOP_WEIMER)
        sl_fast_init(t, r);
#else
    if (t->mode > SL_SHADE_PHONG)
        t->mode = SL_SHADE_PHONG;
#endif
    t->span = choose_span(t);
}

