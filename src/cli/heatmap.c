/* heatmap.c — `compare --diff`: the difference heat map with its legend.
 *
 * The map is sl_metrics_heatmap's (per pixel the largest channel
 * difference d, times the amplification K, on the ramp black -> blue ->
 * green -> yellow -> white; magenta where one image only covers the
 * pixel).  Under it a strip of LEGEND_H rows: "LSB xK", then one swatch
 * per difference 0, 1, 2, 4, ... up to the first that saturates (labelled
 * "N+"), each swatch in the colour the map gives that difference, and a
 * magenta swatch "one only" when coverage is compared.  The image is as
 * wide as the map or the legend, whichever is wider; the rest is the
 * legend's background.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "scanlit/metrics.h"
#include "tools/font5x9.h"

#define SWATCH_W 16
#define SWATCH_H 12
#define PAD 4
#define LEGEND_H (PAD + SWATCH_H + 2 + FONT_HEIGHT + PAD)

static const uint8_t legend_bg[3] = {24, 24, 24};
static const uint8_t legend_fg[3] = {225, 225, 225};

typedef struct canvas {
    uint8_t *rgb;
    int width, height;
} canvas;

static void fill_rect(canvas *c, int x, int y, int w, int h, const uint8_t rgb[3])
{
    int i, j;
    for (j = y; j < y + h && j < c->height; j++)
        for (i = x; i < x + w && i < c->width; i++)
            memcpy(c->rgb + 3 * ((size_t)j * (size_t)c->width + (size_t)i), rgb, 3);
}

/* The legend's items: one swatch a difference in d[], then "one only". */
static int legend_items(int amplify, int *d, char labels[][16], int max)
{
    int n = 0, v;
    for (v = 0; n < max - 1; v = v ? 2 * v : 1) {
        d[n] = v;
        if ((long)v * amplify >= 255) {
            snprintf(labels[n++], 16, "%d+", (255 + amplify - 1) / amplify);
            break;
        }
        snprintf(labels[n++], 16, "%d", v);
    }
    return n;
}

/* Draws the legend (or, with c NULL, measures it); returns its width. */
static int draw_legend(canvas *c, int y0, int amplify, int coverage)
{
    int d[16], n, k, x = PAD;
    char labels[16][16], title[32];
    n = legend_items(amplify, d, labels, 16);
    snprintf(title, sizeof title, "LSB x%d", amplify);
    if (c)
        font_draw(c->rgb, c->width, c->height, x, y0 + PAD + 2, title, legend_fg, 1);
    x += font_width(title, 1) + 2 * PAD;
    for (k = 0; k <= n; k++) {
        const char *text = k < n ? labels[k] : "one only";
        int w = font_width(text, 1);
        if (k == n && !coverage)
            break;
        if (c) {
            uint8_t rgb[3] = {SL_HEAT_MISMATCH_R, SL_HEAT_MISMATCH_G, SL_HEAT_MISMATCH_B};
            if (k < n)
                sl_heat_color(d[k] * amplify > 255 ? 255 : d[k] * amplify, rgb);
            fill_rect(c, x, y0 + PAD, SWATCH_W, SWATCH_H, rgb);
            font_draw(c->rgb, c->width, c->height, x, y0 + PAD + SWATCH_H + 2, text, legend_fg, 1);
        }
        x += (w > SWATCH_W ? w : SWATCH_W) + PAD;
    }
    return x;
}

int cli_write_heatmap(const char *path, int width, int height, const uint8_t *a,
                      const uint8_t *mask_a, const uint8_t *b, const uint8_t *mask_b,
                      int amplify)
{
    size_t n = (size_t)width * (size_t)height;
    uint8_t *heat = malloc(n * 3);
    canvas c = {NULL, 0, 0};
    sl_error err;
    int rc = 0, y;
    c.width = draw_legend(NULL, 0, amplify, mask_a || mask_b);
    c.width = c.width > width ? c.width : width;
    c.height = height + LEGEND_H;
    c.rgb = heat ? malloc((size_t)c.width * (size_t)c.height * 3) : NULL;
    if (!c.rgb) {
        fprintf(stderr, "%s: out of memory for the heat map\n", path);
        free(heat);
        return EXIT_BAD_INPUT;
    }
    if (sl_metrics_heatmap(width, height, a, mask_a, b, mask_b, NULL, amplify, heat, &err) != SL_OK) {
        cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    }
    fill_rect(&c, 0, 0, c.width, c.height, legend_bg);
    for (y = 0; y < height && !rc; y++)
        memcpy(c.rgb + 3 * (size_t)y * (size_t)c.width, heat + 3 * (size_t)y * (size_t)width,
               3 * (size_t)width);
    draw_legend(&c, height, amplify, mask_a || mask_b);
    if (!rc && sl_image_write(path, c.width, c.height, c.rgb, &err) != SL_OK) {
        cli_print_error(&err);
        rc = EXIT_BAD_INPUT;
    }
    free(heat);
    free(c.rgb);
    return rc;
}
