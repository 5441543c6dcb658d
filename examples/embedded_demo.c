/* embedded_demo.c — what a firmware does to draw with scanlit.
 *
 * A lit sphere (an icosahedron subdivided once: 42 vertices, 80 triangles,
 * in const arrays, so it can live in flash) is drawn at 320x240 in RGB565
 * with a 16-bit depth buffer, one horizontal band of BAND_ROWS rows at a
 * time; after each band a callback "sends" its rows, as a firmware would
 * push them to an SPI display.  Every buffer is a static array: nothing
 * here or in the render path calls malloc.
 *
 * On the host (the default build) the callback either writes the frame as a
 * binary PPM on stdout (--ppm) or folds it into a checksum that it prints;
 * --band K draws K rows at a time (1..BAND_ROWS) and must give the same
 * checksum for every K.  Built with -DSL_DEMO_FIRMWARE it has no stdio at
 * all: an entry point `_start` renders frames forever into a checksum, which
 * is the object `make embedded` links for Cortex-M4 to measure the code size.
 */
#include <stddef.h>
#include <stdint.h>
#include "scanlit/render.h"

#define WIDTH 320
#define HEIGHT 240
#ifndef BAND_ROWS
#define BAND_ROWS 16 /* RAM: WIDTH*BAND_ROWS*(2 colour + 2 depth) bytes = 20 KiB */
#endif

/* Unit sphere: the vertex positions are also the unit normals. */
static const sl_vec3 sphere_pos[42] = {
    {-0.5257311f, 0.8506508f, 0.0000000f}, {0.5257311f, 0.8506508f, 0.0000000f},
    {-0.5257311f, -0.8506508f, 0.0000000f}, {0.5257311f, -0.8506508f, 0.0000000f},
    {0.0000000f, -0.5257311f, 0.8506508f}, {0.0000000f, 0.5257311f, 0.8506508f},
    {0.0000000f, -0.5257311f, -0.8506508f}, {0.0000000f, 0.5257311f, -0.8506508f},
    {0.8506508f, 0.0000000f, -0.5257311f}, {0.8506508f, 0.0000000f, 0.5257311f},
    {-0.8506508f, 0.0000000f, -0.5257311f}, {-0.8506508f, 0.0000000f, 0.5257311f},
    {-0.8090170f, 0.5000000f, 0.3090170f}, {-0.5000000f, 0.3090170f, 0.8090170f},
    {-0.3090170f, 0.8090170f, 0.5000000f}, {0.3090170f, 0.8090170f, 0.5000000f},
    {0.0000000f, 1.0000000f, 0.0000000f}, {0.3090170f, 0.8090170f, -0.5000000f},
    {-0.3090170f, 0.8090170f, -0.5000000f}, {-0.5000000f, 0.3090170f, -0.8090170f},
    {-0.8090170f, 0.5000000f, -0.3090170f}, {-1.0000000f, 0.0000000f, 0.0000000f},
    {0.5000000f, 0.3090170f, 0.8090170f}, {0.8090170f, 0.5000000f, 0.3090170f},
    {-0.5000000f, -0.3090170f, 0.8090170f}, {0.0000000f, 0.0000000f, 1.0000000f},
    {-0.8090170f, -0.5000000f, -0.3090170f}, {-0.8090170f, -0.5000000f, 0.3090170f},
    {0.0000000f, 0.0000000f, -1.0000000f}, {-0.5000000f, -0.3090170f, -0.8090170f},
    {0.8090170f, 0.5000000f, -0.3090170f}, {0.5000000f, 0.3090170f, -0.8090170f},
    {0.8090170f, -0.5000000f, 0.3090170f}, {0.5000000f, -0.3090170f, 0.8090170f},
    {0.3090170f, -0.8090170f, 0.5000000f}, {-0.3090170f, -0.8090170f, 0.5000000f},
    {0.0000000f, -1.0000000f, 0.0000000f}, {-0.3090170f, -0.8090170f, -0.5000000f},
    {0.3090170f, -0.8090170f, -0.5000000f}, {0.5000000f, -0.3090170f, -0.8090170f},
    {0.8090170f, -0.5000000f, -0.3090170f}, {1.0000000f, 0.0000000f, 0.0000000f},
};

static const uint32_t sphere_tri[80 * 3] = {
    0, 12, 14, 11, 13, 12, 5, 14, 13, 12, 13, 14,
    0, 14, 16, 5, 15, 14, 1, 16, 15, 14, 15, 16,
    0, 16, 18, 1, 17, 16, 7, 18, 17, 16, 17, 18,
    0, 18, 20, 7, 19, 18, 10, 20, 19, 18, 19, 20,
    0, 20, 12, 10, 21, 20, 11, 12, 21, 20, 21, 12,
    1, 15, 23, 5, 22, 15, 9, 23, 22, 15, 22, 23,
    5, 13, 25, 11, 24, 13, 4, 25, 24, 13, 24, 25,
    11, 21, 27, 10, 26, 21, 2, 27, 26, 21, 26, 27,
    10, 19, 29, 7, 28, 19, 6, 29, 28, 19, 28, 29,
    7, 17, 31, 1, 30, 17, 8, 31, 30, 17, 30, 31,
    3, 32, 34, 9, 33, 32, 4, 34, 33, 32, 33, 34,
    3, 34, 36, 4, 35, 34, 2, 36, 35, 34, 35, 36,
    3, 36, 38, 2, 37, 36, 6, 38, 37, 36, 37, 38,
    3, 38, 40, 6, 39, 38, 8, 40, 39, 38, 39, 40,
    3, 40, 32, 8, 41, 40, 9, 32, 41, 40, 41, 32,
    4, 33, 25, 9, 22, 33, 5, 25, 22, 33, 22, 25,
    2, 35, 27, 4, 24, 35, 11, 27, 24, 35, 24, 27,
    6, 37, 29, 2, 26, 37, 10, 29, 26, 37, 26, 29,
    8, 39, 31, 6, 28, 39, 7, 31, 28, 39, 28, 31,
    9, 41, 23, 8, 30, 41, 1, 23, 30, 41, 30, 23,
};

/* The band memory: colour (RGB565, 2 bytes a pixel) and depth (16 bits). */
static uint8_t band_color[WIDTH * BAND_ROWS * 2];
static uint16_t band_depth[WIDTH * BAND_ROWS];

/* Called after each band: rows [y0, y0 + rows) of the image, top first. */
typedef void (*send_rows_fn)(void *user, int y0, int rows, const uint8_t *rgb565, size_t stride);

/* The scene, set up once: camera, light, material, options. */
typedef struct demo_scene {
    sl_mesh mesh;
    sl_mat4 model;
    sl_camera cam;
    sl_light light;
    sl_material mat;
    sl_render_opts opts;
} demo_scene;

static void demo_scene_init(demo_scene *d)
{
    d->mesh.pos = sphere_pos;
    d->mesh.nrm = sphere_pos;
    d->mesh.nverts = 42;
    d->mesh.tri = sphere_tri;
    d->mesh.ntris = 80;
    d->mesh.tri_material = NULL;
    d->mesh.materials = NULL;
    d->mesh.nmaterials = 0;
    d->mesh.owned = 0;
    d->model = sl_mat4_identity();
    d->cam.eye = sl_v3(0.0f, 0.0f, 3.0f);
    d->cam.at = sl_v3(0.0f, 0.0f, 0.0f);
    d->cam.up = sl_v3(0.0f, 1.0f, 0.0f);
    d->cam.fovy_degrees = 53.130102f; /* tan(fovy/2) = 0.5 */
    d->cam.znear = 1.0f;
    d->cam.zfar = 10.0f;
    d->light = sl_light_default();
    d->light.position = sl_v3(2.0f, 2.0f, 5.0f);
    d->mat = sl_material_default(); /* white, Ka 0.2 Kd 0.8 Ks 1 n 50 */
    d->opts = sl_render_opts_default(); /* Phong shading, textbook equation */
}

/* Draws one frame band by band, k rows a band (1 <= k <= BAND_ROWS). */
static int demo_frame(const demo_scene *d, int k, send_rows_fn send, void *user)
{
    int y0;
    for (y0 = 0; y0 < HEIGHT; y0 += k) {
        sl_framebuffer fb;
        sl_renderer r;
        sl_error err;
        fb.full_width = WIDTH;
        fb.full_height = HEIGHT;
        fb.y0 = y0;
        fb.height = y0 + k <= HEIGHT ? k : HEIGHT - y0;
        fb.format = SL_RGB565;
        fb.color = band_color;
        fb.stride = 2 * WIDTH;
        fb.depth = NULL;
        fb.depth16 = band_depth;
        sl_framebuffer_clear(&fb, sl_v3(0.0f, 0.0f, 0.1f));
        sl_renderer_init(&r, &fb, &d->cam, &d->light, 1, sl_v3(0.0f, 0.0f, 0.0f), &d->opts);
        if (sl_draw_mesh(&r, &d->mesh, &d->model, &d->mat, NULL, &err) != SL_OK)
            return -1;
        send(user, fb.y0, fb.height, fb.color, fb.stride);
    }
    return 0;
}

/* FNV-1a over the bytes of each row. */
static void send_checksum(void *user, int y0, int rows, const uint8_t *px, size_t stride)
{
    uint32_t *h = (uint32_t *)user;
    int y;
    size_t i;
    (void)y0;
    for (y = 0; y < rows; y++)
        for (i = 0; i < 2 * (size_t)WIDTH; i++)
            *h = (*h ^ px[(size_t)y * stride + i]) * 16777619u;
}

#ifdef SL_DEMO_FIRMWARE

volatile uint32_t demo_checksum;
void _start(void);

void _start(void)
{
    static demo_scene d;
    demo_scene_init(&d);
    for (;;) {
        uint32_t h = 2166136261u;
        demo_frame(&d, BAND_ROWS, send_checksum, &h);
        demo_checksum = h;
    }
}

#else /* the host */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Expands RGB565 to 8 bits a channel (v * 255 / 31, rounded) and writes
 * the rows to stdout. */
static void send_ppm(void *user, int y0, int rows, const uint8_t *px, size_t stride)
{
    uint8_t line[3 * WIDTH];
    int x, y;
    (void)user;
    if (y0 == 0)
        printf("P6\n%d %d\n255\n", WIDTH, HEIGHT);
    for (y = 0; y < rows; y++) {
        const uint8_t *p = px + (size_t)y * stride;
        for (x = 0; x < WIDTH; x++) {
            unsigned v = (unsigned)p[2 * x] | (unsigned)p[2 * x + 1] << 8;
            line[3 * x] = (uint8_t)(((v >> 11) * 255 + 15) / 31);
            line[3 * x + 1] = (uint8_t)((((v >> 5) & 63) * 255 + 31) / 63);
            line[3 * x + 2] = (uint8_t)(((v & 31) * 255 + 15) / 31);
        }
        fwrite(line, 1, sizeof line, stdout);
    }
}

int main(int argc, char **argv)
{
    demo_scene d;
    uint32_t h = 2166136261u;
    int i, k = BAND_ROWS, ppm = 0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--ppm")) {
            ppm = 1;
        } else if (!strcmp(argv[i], "--band") && i + 1 < argc) {
            k = atoi(argv[++i]);
        } else {
            fprintf(stderr, "usage: embedded_demo [--band K] [--ppm > out.ppm]\n");
            return 2;
        }
    }
    if (k < 1 || k > BAND_ROWS) {
        fprintf(stderr, "embedded_demo: --band must be 1..%d\n", BAND_ROWS);
        return 2;
    }
    demo_scene_init(&d);
    if (demo_frame(&d, k, ppm ? send_ppm : send_checksum, &h) != 0) {
        fprintf(stderr, "embedded_demo: the mesh is invalid\n");
        return 1;
    }
    if (!ppm)
        printf("%dx%d RGB565, %d-row bands, %lu bytes of band memory, checksum %08lx\n", WIDTH,
               HEIGHT, k, (unsigned long)(sizeof band_color + sizeof band_depth),
               (unsigned long)h);
    return 0;
}

#endif
