/* shade.c — the span loops, one per shading mode.
 *
 * Every loop tests depth first ("less", then writes depth) and shades only
 * the fragments that pass.  Depth and the interpolants are evaluated at the
 * first pixel centre of the span and then stepped by their x gradient.
 */
#include "shade.h"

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
    t->bw = 0;
    t->nfl = 0;
#if SL_FAST_METHODS
    if (t->mode == SL_SHADE_PHONG_FAST || t->mode == SL_SHADE_BISHOP_WEIMER)
        sl_fast_init(t, r);
#else
    (void)r;
    if (t->mode > SL_SHADE_PHONG)
        t->mode = SL_SHADE_PHONG;
#endif
}

typedef sl_span span;

SL_SPAN_LOOP void flat_loop(const sl_tri *t, span *s, int xl, int xr, int common)
{
    uint8_t c0 = t->flat_px[0], c1 = t->flat_px[1], c2 = t->flat_px[2];
    int x, n = common ? 3 : t->flat_bytes;
    for (x = xl; x <= xr; x++, s->z += s->dz)
        if (sl_depth_pass_k(s, x, common)) {
            uint8_t *p = s->crow + (size_t)n * (size_t)x;
            p[0] = c0;
            if (n > 1)
                p[1] = c1;
            if (n > 2)
                p[2] = c2;
        }
}

static void span_flat(const sl_tri *t, span *s0, int xl, int xr)
{
    sl_span sp = *s0;
    if (sl_span_is_common(&sp))
        flat_loop(t, &sp, xl, xr, 1);
    else
        flat_loop(t, &sp, xl, xr, 0);
}

/* Colour / w and 1/w stepped along the span; colour = their quotient. */
SL_SPAN_LOOP void gouraud_loop(const sl_tri *t, span *s, int xl, int xr, float y, int common)
{
    float x0 = (float)xl + 0.5f;
    float qr = sl_plane_at(&t->vary[0], x0, y), qg = sl_plane_at(&t->vary[1], x0, y);
    float qb = sl_plane_at(&t->vary[2], x0, y), w = sl_plane_at(&t->w, x0, y);
    float dr = t->vary[0].dx, dg = t->vary[1].dx, db = t->vary[2].dx, dw = t->w.dx;
    int x;
    for (x = xl; x <= xr; x++, s->z += s->dz, w += dw, qr += dr, qg += dg, qb += db)
        if (sl_depth_pass_k(s, x, common)) {
            float inv = 1.0f / w;
            sl_span_store_k(s, x, sl_v3(qr * inv, qg * inv, qb * inv), common);
        }
}

/* Separate specular: the colour and the specular part apart, each
 * clamped, then summed (as GL sums them). */
static void gouraud_sep_loop(const sl_tri *t, span *s, int xl, int xr, float y)
{
    float x0 = (float)xl + 0.5f;
    float qr = sl_plane_at(&t->vary[0], x0, y), qg = sl_plane_at(&t->vary[1], x0, y);
    float qb = sl_plane_at(&t->vary[2], x0, y), w = sl_plane_at(&t->w, x0, y);
    float dr = t->vary[0].dx, dg = t->vary[1].dx, db = t->vary[2].dx, dw = t->w.dx;
    float sr = sl_plane_at(&t->vary[3], x0, y), dsr = t->vary[3].dx;
    float sg = sl_plane_at(&t->vary[4], x0, y), dsg = t->vary[4].dx;
    float sb = sl_plane_at(&t->vary[5], x0, y), dsb = t->vary[5].dx;
    int x;
    for (x = xl; x <= xr; x++, s->z += s->dz, w += dw, qr += dr, qg += dg, qb += db,
         sr += dsr, sg += dsg, sb += dsb)
        if (sl_depth_pass(s, x)) {
            float inv = 1.0f / w;
            sl_span_store(s, x, sl_v3_add(sl_v3_clamp01(sl_v3(qr * inv, qg * inv, qb * inv)),
                                          sl_v3_clamp01(sl_v3(sr * inv, sg * inv, sb * inv))));
        }
}

static void span_gouraud(const sl_tri *t, span *s0, int xl, int xr, float y)
{
    sl_span sp = *s0;
    if (t->sep_spec)
        gouraud_sep_loop(t, &sp, xl, xr, y);
    else if (sl_span_is_common(&sp))
        gouraud_loop(t, &sp, xl, xr, y, 1);
    else
        gouraud_loop(t, &sp, xl, xr, y, 0);
}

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
    for (x = xl; x <= xr; x++, s->z += s->dz, w += dw) {
        if (sl_depth_pass(s, x)) {
            float inv = 1.0f / w;
            sl_vec3 P, N, c;
            sl_terms terms;
            sl_phong_at(q, inv, sign, &P, &N);
            sl_illuminate(&r->env, t->mat, P, N, &terms);
            if (t->sep_spec) {
                terms.specular = sl_v3_clamp01(terms.specular);
                c = sl_v3_add(sl_v3_clamp01(sl_v3_add(sl_v3_add(terms.emission, terms.ambient),
                                                      terms.diffuse)), terms.specular);
            } else {
                c = sl_terms_sum(&terms);
            }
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
    s.z = sl_plane_at(&t->z, (float)xl + 0.5f, y);
    s.dz = t->z.dx;
    r->stats.fragments_tested += xr - xl + 1;
    switch (t->mode) {
    case SL_SHADE_FLAT: span_flat(t, &s, xl, xr); break;
    case SL_SHADE_GOURAUD: span_gouraud(t, &s, xl, xr, y); break;
#if SL_FAST_METHODS
    case SL_SHADE_PHONG_FAST: sl_span_phong_fast(r, t, &s, xl, xr, y); break;
    case SL_SHADE_BISHOP_WEIMER:
        if (t->bw)
            sl_span_bishop_weimer(r, t, &s, xl, xr, y);
        else if (sl_bw_span_fits(t, xl, xr))
            sl_span_bw_segments(r, t, &s, xl, xr, y);
        else
            sl_span_phong_fast(r, t, &s, xl, xr, y);
        break;
#endif
    default: span_phong(r, t, &s, xl, xr, y); break;
    }
}
