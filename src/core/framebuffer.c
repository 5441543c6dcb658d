/* framebuffer.c — caller-owned colour and depth memory. */
#include <string.h>
#include "shade.h" /* SL_AVX2 */

size_t sl_pixel_bytes(sl_pixel_format f)
{
    return f == SL_RGB888 ? 3 : f == SL_RGB565 ? 2 : 1;
}

void sl_framebuffer_init(sl_framebuffer *fb, int width, int height, uint8_t *rgb, float *depth)
{
    fb->full_width = width;
    fb->full_height = height;
    fb->y0 = 0;
    fb->height = height;
    fb->format = SL_RGB888;
    fb->color = rgb;
    fb->stride = 3 * (size_t)width;
    fb->depth = depth;
    fb->depth16 = NULL;
}

/* Stores the colour once, then copies that pixel's bytes along the first
 * row and the first row down the others; depth the same way. */
void sl_framebuffer_clear(sl_framebuffer *fb, sl_vec3 background)
{
    sl_framebuffer_clear_at(fb, background, sl_simd_best());
}

void sl_framebuffer_clear_at(sl_framebuffer *fb, sl_vec3 background, int simd)
{
    size_t n = (size_t)fb->full_width * (size_t)fb->height, i;
    size_t px = sl_pixel_bytes(fb->format), row = px * (size_t)fb->full_width;
    int y;
    if (fb->height <= 0 || fb->full_width <= 0)
        return;
    sl_fb_store(fb, 0, 0, background);
#if SL_AVX2
    if (simd >= SL_SIMD_AVX2 && sl_simd_best() >= SL_SIMD_AVX2) {
        sl_clear_avx2(fb, px);
        return;
    }
#endif
    (void)simd;
    for (i = px; i < row; i++)
        fb->color[i] = fb->color[i - px];
    for (y = 1; y < fb->height; y++)
        memcpy(fb->color + (size_t)y * fb->stride, fb->color, row);
    if (fb->depth) { /* one row, then copies of it */
        size_t w = (size_t)fb->full_width;
        for (i = 0; i < w; i++)
            fb->depth[i] = 1.0f;
        for (i = w; i < n; i += w)
            memcpy(fb->depth + i, fb->depth, w * sizeof *fb->depth);
    } else if (fb->depth16) {
        memset(fb->depth16, 0xff, n * sizeof *fb->depth16);
    }
}

void sl_framebuffer_band(const sl_framebuffer *fb, int k, int n, sl_framebuffer *o)
{
    int y0 = (int)((long)fb->height * k / n), y1 = (int)((long)fb->height * (k + 1) / n);
    size_t w = (size_t)fb->full_width;
    *o = *fb;
    o->y0 = fb->y0 + y0;
    o->height = y1 - y0;
    o->color = fb->color + (size_t)y0 * fb->stride;
    o->depth = fb->depth ? fb->depth + (size_t)y0 * w : NULL;
    o->depth16 = fb->depth16 ? fb->depth16 + (size_t)y0 * w : NULL;
}
