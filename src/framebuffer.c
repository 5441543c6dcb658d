/* framebuffer.c — caller-owned colour and depth memory. */
#include "pipeline.h"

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
}

void sl_framebuffer_clear(sl_framebuffer *fb, sl_vec3 background)
{
    int x, y;
    size_t n = (size_t)fb->full_width * (size_t)fb->height, i;
    for (y = 0; y < fb->height; y++)
        for (x = 0; x < fb->full_width; x++)
            sl_fb_store(fb, x, y, background);
    if (fb->depth)
        for (i = 0; i < n; i++)
            fb->depth[i] = 1.0f;
}
