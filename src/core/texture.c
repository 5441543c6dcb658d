/* texture.c — mip levels and sampling (scanlit/texture.h states the rules).
 *
 * Nothing here allocates.  Every index is wrapped (repeat) or clamped
 * before it reads a texel, and coordinates are bounded before they
 * become integers, so no (u, v) — huge, infinite or NaN — reads outside
 * the level.
 */
#include <math.h>
#include <string.h>
#include "scanlit/texture.h"

static size_t texel_bytes(sl_texel_format f)
{
    return f == SL_TEXEL_RGB888 ? 3 : f == SL_TEXEL_RGB565 ? 2 : 1;
}

void sl_texture_init(sl_texture *t, sl_texel_format f, int width, int height, const void *texels)
{
    memset(t, 0, sizeof *t);
    t->format = f;
    t->levels = 1;
    t->width[0] = width;
    t->height[0] = height;
    t->texels[0] = texels;
}

sl_texmap sl_texmap_of(const sl_texture *t)
{
    sl_texmap m;
    m.tex = t;
    m.scale[0] = m.scale[1] = 1.0f;
    m.offset[0] = m.offset[1] = 0.0f;
    m.clamp = 0;
    return m;
}

static int half(int n)
{
    return n / 2 > 1 ? n / 2 : 1;
}

size_t sl_texture_mip_bytes(sl_texel_format f, int w, int h)
{
    size_t n = 0;
    int k;
    if (w < 1 || h < 1 || w > SL_MAX_TEXTURE_SIDE || h > SL_MAX_TEXTURE_SIDE)
        return 0;
    for (k = 1; k < SL_TEX_MAX_LEVELS && (w > 1 || h > 1); k++) {
        w = half(w);
        h = half(h);
        n += (size_t)w * (size_t)h * texel_bytes(f);
    }
    return n;
}

/* Channel c (0 r, 1 g, 2 b) of texel (i, j) of level k, in the format's
 * own units (0..255, 0..31 or 0..63). */
static unsigned channel(const sl_texture *t, int k, int i, int j, int c)
{
    size_t at = (size_t)j * (size_t)t->width[k] + (size_t)i;
    if (t->format == SL_TEXEL_RGB888)
        return ((const uint8_t *)t->texels[k])[3 * at + (size_t)c];
    if (t->format == SL_TEXEL_RGB565) {
        unsigned v = ((const uint16_t *)t->texels[k])[at];
        return c == 0 ? v >> 11 : c == 1 ? (v >> 5) & 63u : v & 31u;
    }
    return ((const uint8_t *)t->texels[k])[at];
}

void sl_texture_build_mips(sl_texture *t, void *mem)
{
    uint8_t *out = (uint8_t *)mem;
    int k, c, channels = t->format == SL_TEXEL_GRAY8 ? 1 : 3;
    for (k = 1; k < SL_TEX_MAX_LEVELS && (t->width[k - 1] > 1 || t->height[k - 1] > 1); k++) {
        int w = half(t->width[k - 1]), h = half(t->height[k - 1]), i, j;
        int pw = t->width[k - 1], ph = t->height[k - 1];
        t->width[k] = w;
        t->height[k] = h;
        t->texels[k] = out;
        for (j = 0; j < h; j++)
            for (i = 0; i < w; i++) {
                /* the 2 x 2 below, or 2 x 1 where the level above is one wide */
                int i0 = 2 * i < pw ? 2 * i : pw - 1, i1 = 2 * i + 1 < pw ? 2 * i + 1 : i0;
                int j0 = 2 * j < ph ? 2 * j : ph - 1, j1 = 2 * j + 1 < ph ? 2 * j + 1 : j0;
                unsigned v[3];
                for (c = 0; c < channels; c++)
                    v[c] = (channel(t, k - 1, i0, j0, c) + channel(t, k - 1, i1, j0, c) +
                            channel(t, k - 1, i0, j1, c) + channel(t, k - 1, i1, j1, c) + 2u) / 4u;
                if (t->format == SL_TEXEL_RGB565) {
                    uint16_t p = (uint16_t)(v[0] << 11 | v[1] << 5 | v[2]);
                    memcpy(out, &p, 2);
                    out += 2;
                } else {
                    for (c = 0; c < channels; c++)
                        *out++ = (uint8_t)v[c];
                }
            }
        t->levels = k + 1;
    }
}

sl_vec3 sl_texel(const sl_texture *t, int k, int i, int j)
{
    if (t->format == SL_TEXEL_RGB565)
        return sl_v3((float)channel(t, k, i, j, 0) / 31.0f, (float)channel(t, k, i, j, 1) / 63.0f,
                     (float)channel(t, k, i, j, 2) / 31.0f);
    if (t->format == SL_TEXEL_GRAY8) {
        float g = (float)channel(t, k, i, j, 0) / 255.0f;
        return sl_v3(g, g, g);
    }
    return sl_v3((float)channel(t, k, i, j, 0) / 255.0f, (float)channel(t, k, i, j, 1) / 255.0f,
                 (float)channel(t, k, i, j, 2) / 255.0f);
}

/* floor(x) as an integer, x bounded first (NaN reads as 0): far enough
 * for any wrap, never beyond an int. */
static int ifloor(float x)
{
    if (!(x > -1e9f))
        x = x < 0.0f ? -1e9f : 0.0f;
    else if (x > 1e9f)
        x = 1e9f;
    return (int)floorf(x);
}

/* Index i into a side of n texels: repeat, or clamp to edge. */
static int wrap(int i, int n, int clamp)
{
    if (clamp)
        return i < 0 ? 0 : i >= n ? n - 1 : i;
    i %= n;
    return i < 0 ? i + n : i;
}

static sl_vec3 nearest(const sl_texmap *m, int k, float s, float t)
{
    const sl_texture *tx = m->tex;
    int w = tx->width[k], h = tx->height[k];
    return sl_texel(tx, k, wrap(ifloor(s * (float)w), w, m->clamp),
                    wrap(ifloor(t * (float)h), h, m->clamp));
}

/* The four texels around (s w - 1/2, t h - 1/2), weighted by the fractions
 * a, b: (1-a)(1-b) T00 + a(1-b) T10 + (1-a)b T01 + ab T11, evaluated as
 * lerps, T0 = T00 + a (T10 - T00), T1 likewise, T0 + b (T1 - T0): equal
 * texels give that texel exactly. */
static float lerp(float x, float y, float a)
{
    return x + a * (y - x);
}

static sl_vec3 lerp3(sl_vec3 x, sl_vec3 y, float a)
{
    return sl_v3(lerp(x.x, y.x, a), lerp(x.y, y.y, a), lerp(x.z, y.z, a));
}

static sl_vec3 bilinear(const sl_texmap *m, int k, float s, float t)
{
    const sl_texture *tx = m->tex;
    int w = tx->width[k], h = tx->height[k];
    float x = s * (float)w - 0.5f, y = t * (float)h - 0.5f;
    int i = ifloor(x), j = ifloor(y);
    float a = x - floorf(x), b = y - floorf(y);
    int i0 = wrap(i, w, m->clamp), i1 = wrap(i + 1, w, m->clamp);
    int j0 = wrap(j, h, m->clamp), j1 = wrap(j + 1, h, m->clamp);
    sl_vec3 t00 = sl_texel(tx, k, i0, j0), t10 = sl_texel(tx, k, i1, j0);
    sl_vec3 t01 = sl_texel(tx, k, i0, j1), t11 = sl_texel(tx, k, i1, j1);
    if (!(a >= 0.0f && a <= 1.0f)) /* x beyond the bound of ifloor */
        a = 0.0f;
    if (!(b >= 0.0f && b <= 1.0f))
        b = 0.0f;
    return lerp3(lerp3(t00, t10, a), lerp3(t01, t11, a), b);
}

float sl_texmap_lod(const sl_texmap *m, float dudx, float dvdx, float dudy, float dvdy)
{
    float sw = m->scale[0] * (float)m->tex->width[0], th = m->scale[1] * (float)m->tex->height[0];
    float ax = dudx * sw, bx = dvdx * th, ay = dudy * sw, by = dvdy * th;
    float rx = ax * ax + bx * bx, ry = ay * ay + by * by, r2 = rx > ry ? rx : ry;
    if (!(r2 > 0.0f))
        return -INFINITY;
    if (!(r2 < 1e30f))
        return 64.0f;
    return 0.5f * log2f(r2); /* log2 of rho = sqrt(r2) */
}

int sl_texmap_level(const sl_texmap *m, float lambda)
{
    int q = m->tex->levels - 1;
    if (!(lambda > 0.5f))
        return 0;
    return lambda + 0.5f >= (float)q ? q : (int)(lambda + 0.5f);
}

sl_vec3 sl_texmap_sample(const sl_texmap *m, sl_tex_filter f, float u, float v, float lambda)
{
    float s = u * m->scale[0] + m->offset[0], t = v * m->scale[1] + m->offset[1];
    int q = m->tex->levels - 1, d;
    sl_vec3 a, b;
    float fr;
    if (f == SL_FILTER_NEAREST)
        return nearest(m, 0, s, t);
    if (f == SL_FILTER_BILINEAR || !(lambda > 0.0f) || q == 0)
        return bilinear(m, 0, s, t);
    if (lambda >= (float)q)
        return bilinear(m, q, s, t);
    d = (int)lambda; /* 0 <= d < q */
    fr = lambda - (float)d;
    a = bilinear(m, d, s, t);
    b = bilinear(m, d + 1, s, t);
    return lerp3(a, b, fr); /* (1 - fr) a + fr b */
}
