/* shade_tex.c — the span loop of textured triangles, every method.
 *
 * At each fragment that passes the depth test, (u, v) = ((u/w), (v/w)) /
 * (1/w) at the pixel centre (with affine interpolation 1/w is 1: screen-
 * linear), and for trilinear filtering their exact derivatives along x and
 * y there, from the planes:
 *     du/dx = (d(u/w)/dx - u d(1/w)/dx) / (1/w),   and so on,
 * which give the mip level (scanlit/texture.h).  Then, with T the texel
 * of a map (1 where the material has none):
 *   flat, gouraud   c = C T            (GL_MODULATE on the lit colour C)
 *                   c = C T + S        (separate specular S: added after)
 *   phong           I = Ke + Ka T_a Ig + sum_i att spot (Ka T_a Ia
 *                       + Kd T_d IL max(N.L,0) + f Ks T_s Is max(R.V,0)^n)
 *                   with T_a the map_Ka texel, map_Kd's without map_Ka.
 * A scalar loop: the vector loops of the untextured methods are untouched.
 */
#include "shade.h"

#if SL_TEXTURES

static sl_vec3 mul3(sl_vec3 a, sl_vec3 b)
{
    return sl_v3(a.x * b.x, a.y * b.y, a.z * b.z);
}

/* The (u, v) derivatives at a fragment: d[0..3] = du/dx, dv/dx, du/dy, dv/dy. */
static void uv_derivs(const sl_tri *t, float u, float v, float inv, float d[4])
{
    d[0] = (t->uv[0].dx - u * t->w.dx) * inv;
    d[1] = (t->uv[1].dx - v * t->w.dx) * inv;
    d[2] = (t->uv[0].dy - u * t->w.dy) * inv;
    d[3] = (t->uv[1].dy - v * t->w.dy) * inv;
}

/* Map m's texel at (u, v), its level from the derivatives d; white
 * without a map. */
static sl_vec3 texel_at(const sl_texmap *m, sl_tex_filter f, float u, float v, const float *d)
{
    float lambda = 0.0f;
    if (!m->tex)
        return sl_v3(1.0f, 1.0f, 1.0f);
    if (f == SL_FILTER_TRILINEAR)
        lambda = sl_texmap_lod(m, d[0], d[1], d[2], d[3]);
    return sl_texmap_sample(m, f, u, v, lambda);
}

/* The colour of one fragment of a flat or Gouraud triangle: cr the row's
 * parts of the colour planes, inv = w. */
static sl_vec3 lit_colour(const sl_tri *t, const float *cr, float xc, float inv, sl_vec3 T)
{
    sl_vec3 c, sp;
    if (t->mode == SL_SHADE_FLAT)
        return t->sep_spec ? sl_v3_add(mul3(t->flat, T), t->flat_spec) : mul3(t->flat, T);
    c = sl_v3((cr[0] + t->vary[0].dx * xc) * inv, (cr[1] + t->vary[1].dx * xc) * inv,
              (cr[2] + t->vary[2].dx * xc) * inv);
    if (!t->sep_spec)
        return mul3(c, T);
    sp = sl_v3((cr[3] + t->vary[3].dx * xc) * inv, (cr[4] + t->vary[4].dx * xc) * inv,
               (cr[5] + t->vary[5].dx * xc) * inv);
    return sl_v3_add(mul3(sl_v3_clamp01(c), T), sl_v3_clamp01(sp));
}

void sl_span_tex(sl_renderer *r, const sl_tri *t, sl_span *s, int xl, int xr, float y)
{
    const sl_material *m = t->mat;
    const sl_texmap *ka_map = m->map_ka.tex ? &m->map_ka : &m->map_kd;
    float wr = t->w.a0 + t->w.dy * y, cr[6], sign = t->side ? -1.0f : 1.0f;
    float ur = t->uv[0].a0 + t->uv[0].dy * y, vr = t->uv[1].a0 + t->uv[1].dy * y;
    int k, x, n = t->mode == SL_SHADE_FLAT ? 0 : 6;
    sl_material mm = *m;
    for (k = 0; k < n; k++)
        cr[k] = t->vary[k].a0 + t->vary[k].dy * y;
    for (x = xl; x <= xr; x++) {
        float xc = (float)x + 0.5f, inv, u, v, d[4];
        sl_vec3 c;
        if (!sl_depth_pass(s, x))
            continue;
        inv = 1.0f / (wr + t->w.dx * xc);
        u = (ur + t->uv[0].dx * xc) * inv;
        v = (vr + t->uv[1].dx * xc) * inv;
        uv_derivs(t, u, v, inv, d);
        if (t->mode == SL_SHADE_FLAT || t->mode == SL_SHADE_GOURAUD) {
            c = lit_colour(t, cr, xc, inv, texel_at(&m->map_kd, t->filter, u, v, d));
        } else {
            float q[6];
            sl_vec3 P, N, Td = texel_at(&m->map_kd, t->filter, u, v, d);
            sl_terms terms;
            for (k = 0; k < 6; k++)
                q[k] = cr[k] + t->vary[k].dx * xc;
            sl_phong_at(q, inv, sign, &P, &N);
            mm.kd = mul3(m->kd, Td);
            mm.ka = mul3(m->ka, ka_map == &m->map_kd ? Td : texel_at(ka_map, t->filter, u, v, d));
            mm.ks = m->map_ks.tex ? mul3(m->ks, texel_at(&m->map_ks, t->filter, u, v, d)) : m->ks;
            sl_illuminate(&r->env, &mm, P, N, &terms);
            c = sl_terms_color(&terms, t->sep_spec);
        }
        sl_span_store(s, x, c);
    }
}

#endif

typedef int sl_shade_tex_unit; /* (a translation unit without SL_TEXTURES is not empty) */
