/* shade.c — the span loops, one per shading mode.
 *
 * Every loop tests depth first ("less", then writes depth) and shades only
 * the fragments that pass.  Depth and the interpolants are evaluated at the
 * first pixel centre of the span and then stepped by their x gradient.
 */
#include "shade.h"

void sl_tri_init(sl_tri *t, const sl_renderer *r, const sl_prim *p, int side)
{
    t->mode = r->opts.shading;
    t->side = side;
    t->sep_spec = p->sep_spec;
    t->nvary = t->mode == SL_SHADE_GOURAUD ? (p->sep_spec ? 6 : 3)
             : t->mode == SL_SHADE_PHONG ? 6 : 0;
    t->flat = p->flat[side];
    t->mat = p->mat[side];
}

static float plane_at(const sl_plane *p, float x, float y)
{
    return p->a0 + p->dx * x + p->dy * y;
}

typedef struct span {
    float *zb;          /* depth row, or NULL */
    uint16_t *zb16;     /* 16-bit depth row, or NULL */
    int row;            /* band row */
    float z, dz;
} span;

/* Depth test "less" at column x; writes depth when it passes. */
static int depth_pass(span *s, int x)
{
    if (s->zb) {
        if (!(s->z < s->zb[x]))
            return 0;
        s->zb[x] = s->z;
    } else if (s->zb16) {
        /* z in [0,1] after clipping; quantized to 16 bits, rounded */
        uint16_t q = (uint16_t)(sl_clampf(s->z, 0.0f, 1.0f) * 65535.0f + 0.5f);
        if (!(q < s->zb16[x]))
            return 0;
        s->zb16[x] = q;
    }
    return 1;
}

static void span_flat(sl_renderer *r, const sl_tri *t, span *s, int xl, int xr)
{
    int x;
    for (x = xl; x <= xr; x++, s->z += s->dz)
        if (depth_pass(s, x))
            sl_fb_store(r->fb, x, s->row, t->flat);
}

static void span_gouraud(sl_renderer *r, const sl_tri *t, span *s, int xl, int xr, float y)
{
    float q[6], dq[6], w, dw;
    float x0 = (float)xl + 0.5f;
    int k, x, n = t->nvary;
    for (k = 0; k < n; k++) {
        q[k] = plane_at(&t->vary[k], x0, y);
        dq[k] = t->vary[k].dx;
    }
    w = plane_at(&t->w, x0, y);
    dw = t->w.dx;
    for (x = xl; x <= xr; x++, s->z += s->dz, w += dw) {
        if (depth_pass(s, x)) {
            float inv = 1.0f / w;
            sl_vec3 c = sl_v3(q[0] * inv, q[1] * inv, q[2] * inv);
            if (t->sep_spec) /* clamp(primary) + clamp(secondary), as GL sums them */
                c = sl_v3_add(sl_v3_clamp01(c), sl_v3_clamp01(sl_v3(q[3] * inv, q[4] * inv, q[5] * inv)));
            sl_fb_store(r->fb, x, s->row, c);
        }
        for (k = 0; k < n; k++)
            q[k] += dq[k];
    }
}

/* Phong: P and N interpolated, N renormalized (sl_illuminate does it), the
 * illumination equation evaluated at every fragment. */
static void span_phong(sl_renderer *r, const sl_tri *t, span *s, int xl, int xr, float y)
{
    float q[6], dq[6], w, dw;
    float x0 = (float)xl + 0.5f, sign = t->side ? -1.0f : 1.0f;
    int k, x;
    for (k = 0; k < 6; k++) {
        q[k] = plane_at(&t->vary[k], x0, y);
        dq[k] = t->vary[k].dx;
    }
    w = plane_at(&t->w, x0, y);
    dw = t->w.dx;
    for (x = xl; x <= xr; x++, s->z += s->dz, w += dw) {
        if (depth_pass(s, x)) {
            float inv = 1.0f / w;
            sl_vec3 P = sl_v3(q[0] * inv, q[1] * inv, q[2] * inv);
            sl_vec3 N = sl_v3(q[3] * inv * sign, q[4] * inv * sign, q[5] * inv * sign);
            sl_terms terms;
            sl_vec3 c;
            sl_illuminate(&r->env, t->mat, P, N, &terms);
            if (t->sep_spec) {
                terms.specular = sl_v3_clamp01(terms.specular);
                c = sl_v3_add(sl_v3_clamp01(sl_v3_add(sl_v3_add(terms.emission, terms.ambient),
                                                      terms.diffuse)), terms.specular);
            } else {
                c = sl_terms_sum(&terms);
            }
            sl_fb_store(r->fb, x, s->row, c);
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
    s.z = plane_at(&t->z, (float)xl + 0.5f, y);
    s.dz = t->z.dx;
    r->stats.fragments_tested += xr - xl + 1;
    switch (t->mode) {
    case SL_SHADE_FLAT: span_flat(r, t, &s, xl, xr); break;
    case SL_SHADE_GOURAUD: span_gouraud(r, t, &s, xl, xr, y); break;
    default: span_phong(r, t, &s, xl, xr, y); break;
    }
}
