/* truth_texture.c — the truth's texture sampling, in double precision.
 *
 * The definitions of scanlit/texture.h (GL 2.1, section 3.8.8) written
 * again, apart from src/core/texture.c, in double: (s, t) = (u, v) *
 * scale + offset; nearest the texel floor(s w), floor(t h); bilinear the
 * four around (s w - 1/2, t h - 1/2) weighted by the fractions;
 * trilinear lambda = log2 rho, rho = max(|(ds/dx, dt/dx)|, |(ds/dy,
 * dt/dy)|) in texels of level 0, lambda <= 0 bilinear on level 0, else
 * levels floor(lambda) and the next blended by the fraction, the last
 * level past the chain.  Repeat wraps an index modulo the side, clamp
 * holds it in [0, side - 1].  Texels read as GL converts them (c/255,
 * r/31 g/63 b/31).  The derivatives come from the hit (truth_mesh.c: the
 * exact derivatives of the ray's barycentrics across the pixel).
 */
#include <math.h>
#include "truth_internal.h"

static void texel(const sl_texture *t, int k, long i, long j, double o[3])
{
    size_t at = (size_t)j * (size_t)t->width[k] + (size_t)i;
    if (t->format == SL_TEXEL_RGB565) {
        unsigned v = ((const uint16_t *)t->texels[k])[at];
        tr_set(o, (v >> 11) / 31.0, ((v >> 5) & 63u) / 63.0, (v & 31u) / 31.0);
    } else if (t->format == SL_TEXEL_GRAY8) {
        double g = ((const uint8_t *)t->texels[k])[at] / 255.0;
        tr_set(o, g, g, g);
    } else {
        const uint8_t *p = (const uint8_t *)t->texels[k] + 3 * at;
        tr_set(o, p[0] / 255.0, p[1] / 255.0, p[2] / 255.0);
    }
}

static long wrap(double f, int n, int clamp)
{
    long i;
    if (!(f > -1e15 && f < 1e15)) /* NaN or far away: an edge texel */
        f = f < 0.0 ? -1e15 : 0.0;
    i = (long)floor(f);
    if (clamp)
        return i < 0 ? 0 : i >= n ? n - 1 : i;
    i %= n;
    return i < 0 ? i + n : i;
}

static void level_sample(const sl_texmap *m, int k, int linear, double s, double t, double o[3])
{
    const sl_texture *tx = m->tex;
    int w = tx->width[k], h = tx->height[k], c;
    double x = s * w, y = t * h, a, b, t00[3], t10[3], t01[3], t11[3];
    if (!linear) {
        texel(tx, k, wrap(x, w, m->clamp), wrap(y, h, m->clamp), o);
        return;
    }
    x -= 0.5;
    y -= 0.5;
    a = x - floor(x);
    b = y - floor(y);
    texel(tx, k, wrap(x, w, m->clamp), wrap(y, h, m->clamp), t00);
    texel(tx, k, wrap(x + 1.0, w, m->clamp), wrap(y, h, m->clamp), t10);
    texel(tx, k, wrap(x, w, m->clamp), wrap(y + 1.0, h, m->clamp), t01);
    texel(tx, k, wrap(x + 1.0, w, m->clamp), wrap(y + 1.0, h, m->clamp), t11);
    if (!(a >= 0.0 && a <= 1.0))
        a = 0.0;
    if (!(b >= 0.0 && b <= 1.0))
        b = 0.0;
    for (c = 0; c < 3; c++)
        o[c] = (1 - a) * (1 - b) * t00[c] + a * (1 - b) * t10[c] + (1 - a) * b * t01[c] +
               a * b * t11[c];
}

void sl_tr_texmap_sample(const sl_texmap *m, int filter, const double uv[2], const double duv[4],
                         double o[3])
{
    double s = uv[0] * m->scale[0] + m->offset[0], t = uv[1] * m->scale[1] + m->offset[1];
    double sw = m->scale[0] * m->tex->width[0], th = m->scale[1] * m->tex->height[0];
    double rx, ry, lambda, a[3], b[3], f;
    int q = m->tex->levels - 1, d, c;
    if (filter == SL_FILTER_NEAREST || filter == SL_FILTER_BILINEAR) {
        level_sample(m, 0, filter == SL_FILTER_BILINEAR, s, t, o);
        return;
    }
    rx = pow(duv[0] * sw, 2) + pow(duv[1] * th, 2);
    ry = pow(duv[2] * sw, 2) + pow(duv[3] * th, 2);
    lambda = 0.5 * log2(rx > ry ? rx : ry);
    if (!(lambda > 0.0) || q == 0) { /* magnified (or no derivative) */
        level_sample(m, 0, 1, s, t, o);
        return;
    }
    if (lambda >= q) {
        level_sample(m, q, 1, s, t, o);
        return;
    }
    d = (int)floor(lambda);
    f = lambda - d;
    level_sample(m, d, 1, s, t, a);
    level_sample(m, d + 1, 1, s, t, b);
    for (c = 0; c < 3; c++)
        o[c] = (1.0 - f) * a[c] + f * b[c];
}
