/* embedded_check.c — the test firmware: every case the embedded build can
 * draw, band by band, its pixels sent out as text.
 *
 * The scenes are fw_scenes[] (the canonical sphere and the teapot OBJ,
 * generated into const arrays by src/tools/flash_scene.c).  Each is drawn
 * with every shading method the build has (flat, Gouraud, Phong; with
 * SL_FAST_METHODS also phong-fast, bishop-weimer and adaptive), with both
 * lighting models, into RGB565 and into 8-bit gray with 16-bit depth, in
 * bands of 1 row, 7 rows and the whole frame.  The output is lines of text:
 *
 *     case ID SCENE METHOD LIGHTING FORMAT ROWS
 *     band Y0 ROWS HEX...          one per band, its bytes in hex, rows top first
 *     cost ID INSTRUCTIONS FRAGMENTS STACK          (target only)
 *     end CASES
 *
 * Built for Cortex-M4 (with examples/cm4/) it writes them through
 * semihosting and measures each frame: instructions (SysTick under QEMU's
 * -icount shift=0, scaled by the calibration), pixel centres shaded
 * (sl_render_stats.fragments_tested, summed over the bands) and the stack's
 * high-water mark in bytes.  Built for the host (the default) it writes the
 * same case and band lines on stdout, from the host's build of the same
 * core sources: tests/test_firmware.c compares the two byte for byte.
 * Exit status 0, 1 when a draw fails, 2 when a case's stack went past
 * FW_STACK_MAX bytes (the run still finishes).
 */
#include <stddef.h>
#include <stdint.h>
#include "fw_scene.h"

#ifndef FW_STACK_MAX
#define FW_STACK_MAX 2048 /* bytes of stack a case may use (exit status 2 past it) */
#endif
#ifndef FW_SIDE
#define FW_SIDE 64 /* the largest image side the band memory holds */
#endif

#ifdef SL_DEMO_FIRMWARE
#include "cm4/cm4.h"
#define out_str cm4_write0
#else
#include <stdio.h>
static void out_str(const char *s)
{
    fputs(s, stdout);
}
#endif

/* The band memory (the whole frame at most) and the renderer: static, off
 * the stack. */
static uint8_t band_color[FW_SIDE * FW_SIDE * 2];
static uint16_t band_depth[FW_SIDE * FW_SIDE];
static sl_renderer renderer;
static sl_error error;

static const sl_shading methods[] = {
    SL_SHADE_FLAT, SL_SHADE_GOURAUD, SL_SHADE_PHONG,
#if SL_FAST_METHODS
    SL_SHADE_PHONG_FAST, SL_SHADE_BISHOP_WEIMER, SL_SHADE_ADAPTIVE,
#endif
};
static const sl_lighting_model models[] = {SL_LIGHTING_TEXTBOOK, SL_LIGHTING_GL};
static const sl_pixel_format formats[] = {SL_RGB565, SL_GRAY8};
static const int bands[] = {1, 7, 0}; /* 0: the whole frame */

#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* Output buffered in lines of at most LINE characters. */
#define LINE 512
static char line[LINE + 1];
static int line_len;

static void flush(void)
{
    line[line_len] = '\0';
    out_str(line);
    line_len = 0;
}

static void put_char(char c)
{
    if (line_len == LINE)
        flush();
    line[line_len++] = c;
}

static void put_str(const char *s)
{
    while (*s)
        put_char(*s++);
}

static void put_u64(uint64_t v)
{
    char d[21];
    int n = 0;
    do {
        d[n++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    while (n)
        put_char(d[--n]);
}

/* One space, then v. */
static void put_num(uint64_t v)
{
    put_char(' ');
    put_u64(v);
}

static void put_hex(const uint8_t *p, size_t n)
{
    static const char hex[] = "0123456789abcdef";
    size_t i;
    for (i = 0; i < n; i++) {
        put_char(hex[p[i] >> 4]);
        put_char(hex[p[i] & 15]);
    }
}

#ifdef SL_DEMO_FIRMWARE
#define clock_ticks() cm4_ticks()
#else
#define clock_ticks() ((uint64_t)0)
#endif

typedef struct fw_case {
    const fw_scene *scene;
    sl_shading method;
    sl_lighting_model lighting;
    sl_pixel_format format;
    int rows;               /* band height */
} fw_case;

typedef struct fw_cost {
    uint64_t ticks;         /* clearing, setting up and drawing, every band */
    long fragments;         /* pixel centres inside drawn triangles */
} fw_cost;

/* Clears and draws the band [y0, y0 + fb->height) of case c. */
/* The band's options and framebuffer are static, as the renderer is: the
 * stack measured is the render path's, not the test's. */
static sl_render_opts opts;
static sl_framebuffer band_fb;

static int draw_band(const fw_case *c, sl_framebuffer *fb, fw_cost *cost)
{
    const fw_scene *s = c->scene;
    uint64_t t0 = clock_ticks();
    int i;
    opts = s->opts;
    opts.shading = c->method;
    opts.lighting = c->lighting;
    sl_framebuffer_clear(fb, s->background);
    sl_renderer_init(&renderer, fb, &s->camera, s->lights, s->nlights, s->global_ambient, &opts);
    sl_renderer_set_scratch(&renderer, fw_scratch, fw_scratch_bytes);
    for (i = 0; i < s->nobjects; i++) {
        const fw_object *o = &s->objects[i];
        if (sl_draw_mesh(&renderer, &o->mesh, &o->model, o->front, o->back, &error) != SL_OK)
            return -1;
    }
    cost->ticks += clock_ticks() - t0;
    cost->fragments += renderer.stats.fragments_tested;
    return 0;
}

/* Draws case c band by band, sending each band as it is done. */
static int draw_case(const fw_case *c, fw_cost *cost)
{
    const fw_scene *s = c->scene;
    size_t px = sl_pixel_bytes(c->format), stride = px * (size_t)s->width;
    int rows = c->rows ? c->rows : s->height, y0;
    for (y0 = 0; y0 < s->height; y0 += rows) {
        sl_framebuffer *fb = &band_fb;
        fb->full_width = s->width;
        fb->full_height = s->height;
        fb->y0 = y0;
        fb->height = y0 + rows <= s->height ? rows : s->height - y0;
        fb->format = c->format;
        fb->color = band_color;
        fb->stride = stride;
        fb->depth = NULL;
        fb->depth16 = band_depth;
        if (draw_band(c, fb, cost) != 0)
            return -1;
        put_str("band");
        put_num((uint64_t)y0);
        put_num((uint64_t)fb->height);
        put_char(' ');
        put_hex(band_color, stride * (size_t)fb->height);
        put_char('\n');
        flush();
    }
    return 0;
}

static void put_case(int id, const fw_case *c)
{
    put_str("case");
    put_num((uint64_t)id);
    put_char(' ');
    put_str(c->scene->name);
    put_char(' ');
    put_str(sl_shading_name(c->method));
    put_str(c->lighting == SL_LIGHTING_GL ? " gl" : " textbook");
    put_str(c->format == SL_RGB565 ? " rgb565" : " gray");
    put_num((uint64_t)(c->rows ? c->rows : c->scene->height));
    put_char('\n');
}

#ifdef SL_DEMO_FIRMWARE
/* Instructions, fragments and the stack's high-water mark of case id;
 * 0, or -1 when the stack went past FW_STACK_MAX. */
static int put_cost(int id, const fw_cost *cost, uint32_t calib)
{
    uint32_t stack = cm4_stack_used();
    put_str("cost");
    put_num((uint64_t)id);
    put_num(cost->ticks * calib / 1000u);
    put_num((uint64_t)cost->fragments);
    put_num(stack);
    put_char('\n');
    flush();
    return stack > FW_STACK_MAX ? -1 : 0;
}
#endif

/* Case number id of the cross product scenes x methods x lighting x
 * formats x bands (bands vary fastest). */
static fw_case case_at(int id)
{
    fw_case c;
    c.rows = bands[id % COUNT(bands)];
    id /= COUNT(bands);
    c.format = formats[id % COUNT(formats)];
    id /= COUNT(formats);
    c.lighting = models[id % COUNT(models)];
    id /= COUNT(models);
    c.method = methods[id % COUNT(methods)];
    id /= COUNT(methods);
    c.scene = &fw_scenes[id];
    return c;
}

int main(void)
{
    int id, status = 0, n = fw_nscenes * COUNT(methods) * COUNT(models) * COUNT(formats) * COUNT(bands);
#ifdef SL_DEMO_FIRMWARE
    uint32_t calib = cm4_calibrate();
    put_str("calib");
    put_num(calib);
    put_num(cm4_stack_size());
    put_char('\n');
#endif
    for (id = 0; id < n; id++) {
        fw_case c = case_at(id);
        fw_cost cost = {0, 0};
        if (c.scene->width > FW_SIDE || c.scene->height > FW_SIDE)
            return 1;
        put_case(id, &c);
#ifdef SL_DEMO_FIRMWARE
        cm4_stack_paint();
#endif
        if (draw_case(&c, &cost) != 0)
            return 1;
#ifdef SL_DEMO_FIRMWARE
        if (put_cost(id, &cost, calib) != 0)
            status = 2;
#endif
    }
    put_str("end");
    put_num((uint64_t)n);
    put_char('\n');
    flush();
    return status;
}
