/* shade.c — the triangle's shading set-up and exact Phong's span loop.
 *
 * sl_tri_setup turns a set-up triangle into what the span loops read:
 * its constants and the planes of depth, 1/w and varyings.  Every loop
 * tests depth first ("less", then writes depth) and shades only the
 * fragments that pass; exact Phong steps its interpolants by their x
 * gradient from the span's first centre.  Flat and Gouraud are drawn row
 * by row (raster_rows.c), the fast methods in shade_fast.c and
 * bishop_weimer.c; the loop of a triangle is chosen once, by its method.
 */
#include "shade.h"

#include <string.h>
#include "simd.h"
#include "pow_simd.h"

#if SL_SIMD
/* span_phong four fragments at a time (RGB888 + float depth, lights
 * without attenuation or spot): the same operations in each lane, the
 * equation by sl_shade4.  Returns where it stopped: the rest of the span
 * (past the row's last four columns) is the scalar loop's. */
static int span_phong_sse2(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y)
{
    const __m128 lanes = _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f);
    __m128 qr[6], dq[6], wr = _mm_set1_ps(t->w.a0 + t->w.dy * y), dw = _mm_set1_ps(t->w.dx);
    __m128 sign = _mm_set1_ps(t->side ? -1.0f : 1.0f);
    int k, x, width = r->fb->full_width;
    for (k = 0; k < 6; k++) {
        qr[k] = _mm_set1_ps(t->vary[k].a0 + t->vary[k].dy * y);
        dq[k] = _mm_set1_ps(t->vary[k].dx);
    }
    for (x = xl; x <= xr; x += 4) {
        __m128 live, xc, inv, P[3], N[3], c[3], sec[3];
        int m;
        if (x + 3 <= xr && x + 3 < width)
            m = sse_depth_pass(s, x, lanes);
        else if (sse_tail_lanes(width, x, xr, lanes, &live))
            m = sse_depth_pass_live(s, x, lanes, live);
        else
            break;
        if (!m)
            continue;
        xc = _mm_add_ps(_mm_set1_ps((float)x + 0.5f), lanes);
        inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_add_ps(wr, _mm_mul_ps(dw, xc)));
        for (k = 0; k < 3; k++) { /* P = (P/w) w, N = ((N/w) w) sign */
            P[k] = _mm_mul_ps(_mm_add_ps(qr[k], _mm_mul_ps(dq[k], xc)), inv);
            N[k] = _mm_mul_ps(_mm_mul_ps(_mm_add_ps(qr[3 + k], _mm_mul_ps(dq[3 + k], xc)), inv), sign);
        }
        sl_shade4(&r->env, t->mat, t->sep_spec, P, N, m, c, sec);
        if (t->sep_spec)
            for (k = 0; k < 3; k++)
                c[k] = _mm_add_ps(c[k], sec[k]);
        sse_store_rgb(s, x, sse_unorm8(c[0]), sse_unorm8(c[1]), sse_unorm8(c[2]), m);
    }
    return x;
}
#endif

/* Phong: P and N interpolated, N renormalized (sl_illuminate does it), the
 * illumination equation evaluated at every fragment.  The interpolants
 * are planes taken at the fragment's centre, (a0 + dy*yc) + dx*xc, as
 * the row loops take theirs: a function of the pixel alone. */
static void span_phong(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y)
{
    float qr[6], wr = t->w.a0 + t->w.dy * y, sign = t->side ? -1.0f : 1.0f;
    int k, x;
#if SL_SIMD
    if (t->phong_sse2) {
#if SL_AVX2
        if (r->simd >= SL_SIMD_AVX2) /* eight lanes first, then four */
            xl = sl_span_phong_avx2(r, t, s, xl, xr, y);
#endif
        if (xl <= xr)
            xl = span_phong_sse2(r, t, s, xl, xr, y);
        if (xl > xr)
            return;
    }
#endif
    for (k = 0; k < 6; k++)
        qr[k] = t->vary[k].a0 + t->vary[k].dy * y;
    for (x = xl; x <= xr; x++) {
        if (sl_depth_pass(s, x)) {
            float xc = (float)x + 0.5f, q[6], inv = 1.0f / (wr + t->w.dx * xc);
            sl_vec3 P, N, c;
            sl_terms terms;
            for (k = 0; k < 6; k++)
                q[k] = qr[k] + t->vary[k].dx * xc;
            sl_phong_at(q, inv, sign, &P, &N);
            sl_illuminate(&r->env, t->mat, P, N, &terms);
            c = sl_terms_color(&terms, t->sep_spec);
            sl_span_store(s, x, c);
        }
    }
}

void sl_shade_span(sl_renderer *r, const sl_tri *t, int row, int xl, int xr)
{
    sl_framebuffer *fb = r->fb;
    float y = (float)row + 0.5f;
    sl_span s;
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
 * after tri_init), else span fits along x, else phong-fast. */
static void span_bw(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y)
{
    if (t->bw)
        sl_span_bishop_weimer(r, t, s, xl, xr, y);
    else if (sl_bw_span_fits(t, xl, xr))
        sl_span_bw_segments(r, t, s, xl, xr, y);
    else
        sl_span_phong_fast(r, t, s, xl, xr, y);
}
#endif

/* The span loop of each method (adaptive has chosen one of the others per
 * triangle). */
static const sl_span_fn span_loops[] = {
    sl_span_rows, sl_span_rows, span_phong,
#if SL_FAST_METHODS
    sl_span_phong_fast, span_bw, NULL
#endif
};
static void tri_init(sl_tri *t, const sl_renderer *r, const sl_prim *p, int side)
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
    t->rgb888_zf32 = SL_SPAN_SPECIALIZE && r->fb->depth && r->fb->format == SL_RGB888;
    t->simd = SL_SIMD ? r->simd : SL_SIMD_SCALAR;
    t->phong_sse2 = 0;
#if SL_SIMD
    t->phong_sse2 = t->simd && t->rgb888_zf32 && sl_light4_usable(&r->env);
#endif
#if SL_FAST_METHODS
    t->bw = 0;
    t->nfl = 0;
    if (t->mode == SL_SHADE_PHONG_FAST || t->mode == SL_SHADE_BISHOP_WEIMER)
        sl_fast_init(t, r);
#else
    if (t->mode > SL_SHADE_PHONG)
        t->mode = SL_SHADE_PHONG;
#endif
    t->span = span_loops[t->mode];
#if SL_TEXTURES
    t->tex = 0;
    if (p->tex) {
        t->tex = 1;
        t->span = sl_span_tex;
        t->flat_spec = p->flat_spec[side];
        t->filter = (sl_tex_filter)r->opts.filter;
    }
#endif
}


/* a(x,y) through the vertices' values (a/w for varyings). */
static void setup_planes(sl_tri *t, const sl_renderer *r, const sl_prim *p,
                         const sl_cvert *const v[3], const float *wx, const float *wy,
                         const float *wz, const float *iw)
{
    int affine = r->opts.interp == SL_INTERP_AFFINE;
    int k, first = t->side ? p->side_offset : 0;
    float q0 = affine ? 1.0f : iw[0], q1 = affine ? 1.0f : iw[1], q2 = affine ? 1.0f : iw[2];
    const float *v0 = v[0]->v + first, *v1 = v[1]->v + first, *v2 = v[2]->v + first;
    sl_tri_shape g;
    sl_tri_shape_init(&g, wx, wy);
    sl_plane_setup(&t->z, &g, wz[0], wz[1], wz[2]);
    sl_plane_setup(&t->w, &g, q0, q1, q2);
    for (k = 0; k < t->nvary; k++) /* a/w */
        sl_plane_setup(&t->vary[k], &g, v0[k] * q0, v1[k] * q1, v2[k] * q2);
#if SL_TEXTURES
    if (t->tex) /* u/w, v/w: the same for both sides */
        for (k = 0; k < 2; k++)
            sl_plane_setup(&t->uv[k], &g, v[0]->v[p->uv_at + k] * q0, v[1]->v[p->uv_at + k] * q1,
                           v[2]->v[p->uv_at + k] * q2);
#endif
}

void sl_tri_setup(sl_tri *t, const sl_renderer *r, const sl_prim *p, const sl_cvert *const v[3],
                  const float *wx, const float *wy, const float *wz, const float *iw, int side)
{
    tri_init(t, r, p, side);
    setup_planes(t, r, p, v, wx, wy, wz, iw);
#if SL_FAST_METHODS
    if (t->mode == SL_SHADE_BISHOP_WEIMER) {
        const float *vary[3];
        vary[0] = v[0]->v; vary[1] = v[1]->v; vary[2] = v[2]->v;
        t->bw = sl_bw_setup(t, r, wx, wy, iw, vary);
    }
#endif
}
