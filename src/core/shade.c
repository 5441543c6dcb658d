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
    s.zr = t->z.a0 + t->z.dy * y;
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
    case SL_SHADE_GOURAUD:
        return NULL; /* raster_rows.c draws them */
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

