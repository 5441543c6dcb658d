/* test_raster.c — src/core/raster.c, src/core/clip.c, src/core/vertex.c: coverage, the
 * fill rule, snapping, culling, depth, clipping, bands.
 *
 * Most tests place vertices directly in window coordinates: the renderer's
 * view and projection are set to identity, so a mesh position is already
 * in clip space with w = 1, and window x = (x + 1) * W/2. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "pipeline.h"

#define MAXW 128

typedef struct ctx {
    int W, H;
    uint8_t rgb[MAXW * MAXW * 3];
    float z[MAXW * MAXW];
    sl_framebuffer fb;
    sl_renderer r;
    sl_material white; /* emission 1, nothing else: every covered pixel is 255 */
} ctx;

static ctx *ctx_new(int W, int H, int cull)
{
    ctx *c = calloc(1, sizeof *c);
    sl_camera cam = {{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 53.13f, 1, 10};
    sl_render_opts o = sl_render_opts_default();
    o.shading = SL_SHADE_FLAT;
    o.cull_back = cull;
    c->W = W;
    c->H = H;
    sl_framebuffer_init(&c->fb, W, H, c->rgb, c->z);
    sl_renderer_init(&c->r, &c->fb, &cam, NULL, 0, sl_v3(0, 0, 0), &o);
    c->r.view = c->r.proj = sl_mat4_identity();
    memset(&c->white, 0, sizeof c->white);
    c->white.ke = sl_v3(1, 1, 1);
    sl_framebuffer_clear(&c->fb, sl_v3(0, 0, 0));
    return c;
}

/* Draws one triangle given in window coordinates (y up), depth z. */
static void tri_win(ctx *c, const float *xy, float z, const sl_material *m)
{
    sl_vec3 pos[3], nrm[3];
    uint32_t idx[3] = {0, 1, 2};
    sl_mesh mesh;
    sl_mat4 id = sl_mat4_identity();
    sl_error err;
    int i;
    for (i = 0; i < 3; i++) {
        pos[i] = sl_v3(xy[2 * i] * 2.0f / (float)c->W - 1.0f, xy[2 * i + 1] * 2.0f / (float)c->H - 1.0f, z);
        nrm[i] = sl_v3(0, 0, 1);
    }
    memset(&mesh, 0, sizeof mesh);
    mesh.pos = pos;
    mesh.nrm = nrm;
    mesh.nverts = 3;
    mesh.tri = idx;
    mesh.ntris = 1;
    assert_int_equal(sl_draw_mesh(&c->r, &mesh, &id, m ? m : &c->white, NULL, &err), SL_OK);
}

/* Is GL window pixel (col, row) (row 0 at the bottom) lit? */
static int lit(const ctx *c, int col, int row)
{
    return c->rgb[3 * ((size_t)(c->H - 1 - row) * (size_t)c->W + (size_t)col)] != 0;
}

/* Draws each triangle alone and counts, per pixel, how many covered it. */
static void count_coverage(ctx *c, const float *tris, int ntris, int *count)
{
    int t, x, y;
    memset(count, 0, sizeof(int) * (size_t)(c->W * c->H));
    for (t = 0; t < ntris; t++) {
        sl_framebuffer_clear(&c->fb, sl_v3(0, 0, 0));
        tri_win(c, tris + 6 * t, 0.0f, NULL);
        for (y = 0; y < c->H; y++)
            for (x = 0; x < c->W; x++)
                count[y * c->W + x] += lit(c, x, y);
    }
}

/* A square whose edges run through pixel centres: the left and bottom
 * edges own their centres, the right and top ones do not; the shared
 * diagonal gives each of its centres to exactly one triangle. */
static void test_fill_rule_on_pixel_centres(void **state)
{
    ctx *c = ctx_new(10, 10, 1);
    float tris[12] = {2.5f, 2.5f, 6.5f, 2.5f, 6.5f, 6.5f, 2.5f, 2.5f, 6.5f, 6.5f, 2.5f, 6.5f};
    int count[100], x, y;
    (void)state;
    count_coverage(c, tris, 2, count);
    for (y = 0; y < 10; y++)
        for (x = 0; x < 10; x++) {
            int want = x >= 2 && x <= 5 && y >= 2 && y <= 5;
            if (count[y * 10 + x] != want)
                fail_msg("pixel (%d,%d) covered %d times, want %d", x, y, count[y * 10 + x], want);
        }
    free(c);
}

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* A square [4,60]^2 cut into a jittered grid of triangles, vertices on the
 * half-pixel lattice (so edges and vertices often hit pixel centres exactly)
 * or anywhere on the 1/256 lattice; random diagonals.  Every pixel centre
 * inside is covered exactly once, none outside. */
static void grid_once(uint32_t seed, int half_pixel_lattice, sl_shading shading)
{
    enum { N = 7, W = 64 };
    ctx *c = ctx_new(W, W, 1);
    float vx[(N + 1) * (N + 1)], vy[(N + 1) * (N + 1)], tris[N * N * 2 * 6];
    int count[W * W], i, j, t = 0, x, y;
    c->r.opts.shading = shading; /* (white by its emission either way) */
    for (j = 0; j <= N; j++)
        for (i = 0; i <= N; i++) {
            float px = 4.0f + 8.0f * (float)i, py = 4.0f + 8.0f * (float)j;
            if (i > 0 && i < N && j > 0 && j < N) {
                float step = half_pixel_lattice ? 0.5f : 1.0f / 256.0f;
                int range = half_pixel_lattice ? 3 : 384; /* +-1.5 px: no fold-over */
                px += step * (float)((int)(lcg(&seed) % (unsigned)(2 * range + 1)) - range);
                py += step * (float)((int)(lcg(&seed) % (unsigned)(2 * range + 1)) - range);
            }
            vx[j * (N + 1) + i] = px;
            vy[j * (N + 1) + i] = py;
        }
    for (j = 0; j < N; j++)
        for (i = 0; i < N; i++) {
            int a = j * (N + 1) + i, b = a + 1, d = a + N + 1, e = d + 1;
            int q[6] = {a, b, e, a, e, d}, q2[6] = {a, b, d, b, e, d}, k;
            int *use = (lcg(&seed) & 1) ? q : q2;
            for (k = 0; k < 6; k++) {
                tris[t * 6 + 2 * (k % 3)] = vx[use[k]];
                tris[t * 6 + 2 * (k % 3) + 1] = vy[use[k]];
                if (k % 3 == 2)
                    t++;
            }
        }
    for (i = 0; i < t; i++) { /* the jitter must leave every triangle counter-clockwise */
        const float *q = tris + 6 * i;
        assert_true((q[2] - q[0]) * (q[5] - q[1]) - (q[4] - q[0]) * (q[3] - q[1]) > 0.0f);
    }
    count_coverage(c, tris, t, count);
    for (y = 0; y < W; y++)
        for (x = 0; x < W; x++) {
            int want = x >= 4 && x <= 59 && y >= 4 && y <= 59;
            if (count[y * W + x] != want)
                fail_msg("seed %u: pixel (%d,%d) covered %d times, want %d", seed, x, y,
                         count[y * W + x], want);
        }
    free(c);
}

static void test_shared_edges_cover_once(void **state)
{
    uint32_t seed;
    (void)state;
    for (seed = 1; seed <= 40; seed++) { /* flat, and Gouraud (AVX-512 has loops of its own for it) */
        grid_once(seed, 1, SL_SHADE_FLAT);
        grid_once(seed * 7919u, 0, SL_SHADE_FLAT);
        grid_once(seed, 1, SL_SHADE_GOURAUD);
        grid_once(seed * 7919u, 0, SL_SHADE_GOURAUD);
    }
}

/* A fan of 8 triangles around a vertex exactly on a pixel centre. */
static void test_fan_vertex_on_pixel_centre(void **state)
{
    ctx *c = ctx_new(16, 16, 1);
    float tris[8 * 6];
    int count[256], k, x, y, total = 0;
    (void)state;
    for (k = 0; k < 8; k++) {
        double a0 = k * SL_PI / 4, a1 = (k + 1) * SL_PI / 4;
        tris[6 * k + 0] = 8.5f;
        tris[6 * k + 1] = 8.5f;
        tris[6 * k + 2] = (float)(8.5 + 5 * cos(a0));
        tris[6 * k + 3] = (float)(8.5 + 5 * sin(a0));
        tris[6 * k + 4] = (float)(8.5 + 5 * cos(a1));
        tris[6 * k + 5] = (float)(8.5 + 5 * sin(a1));
    }
    count_coverage(c, tris, 8, count);
    for (y = 0; y < 16; y++)
        for (x = 0; x < 16; x++) {
            assert_true(count[y * 16 + x] <= 1);
            total += count[y * 16 + x];
        }
    assert_int_equal(count[8 * 16 + 8], 1);
    assert_true(total > 50 && total < 80); /* an octagon of circumradius 5: area 70.7 */
    free(c);
}

static int lit_count(const ctx *c)
{
    int x, y, n = 0;
    for (y = 0; y < c->H; y++)
        for (x = 0; x < c->W; x++)
            n += lit(c, x, y);
    return n;
}

static void test_slivers_and_tiny_triangles(void **state)
{
    ctx *c = ctx_new(16, 16, 0);
    float sliver[6] = {1.0f, 3.0f, 15.0f, 3.0f + 1e-4f, 1.0f, 3.0f + 2e-4f}; /* between centres */
    float thin[6] = {1.0f, 3.5f - 1e-3f, 15.0f, 3.5f, 1.0f, 3.5f + 1e-3f};  /* through a row of centres */
    float tiny[6] = {5.4f, 5.4f, 5.6f, 5.45f, 5.5f, 5.6f};                   /* around centre (5,5) */
    float zero[6] = {2.5f, 2.5f, 8.5f, 8.5f, 4.5f, 4.5f};                    /* collinear */
    float dup[6] = {7.5f, 7.5f, 7.5f, 7.5f, 9.0f, 3.0f};                     /* duplicate vertex */
    (void)state;
    tri_win(c, sliver, 0, NULL);
    assert_int_equal(lit_count(c), 0);
    tri_win(c, zero, 0, NULL);
    tri_win(c, dup, 0, NULL);
    assert_int_equal(lit_count(c), 0);
    tri_win(c, tiny, 0, NULL);
    assert_int_equal(lit_count(c), 1);
    assert_true(lit(c, 5, 5));
    sl_framebuffer_clear(&c->fb, sl_v3(0, 0, 0));
    tri_win(c, thin, 0, NULL);
    assert_true(lit_count(c) <= 14);
    free(c);
}

/* Positions snap to 1/256 pixel: a nudge of less than half a step
 * changes nothing, a full step can. */
static void test_subpixel_snap(void **state)
{
    ctx *a = ctx_new(16, 16, 1), *b = ctx_new(16, 16, 1);
    float t0[6] = {2.5f, 2.5f, 12.5f, 4.5f, 4.5f, 12.5f};
    float t1[6] = {2.5f + 1.0f / 1024, 2.5f, 12.5f, 4.5f - 1.0f / 1024, 4.5f, 12.5f};
    (void)state;
    tri_win(a, t0, 0, NULL);
    tri_win(b, t1, 0, NULL);
    assert_memory_equal(a->rgb, b->rgb, 16 * 16 * 3);
    free(a);
    free(b);
}

static void test_back_face_culling(void **state)
{
    ctx *c = ctx_new(16, 16, 1);
    float ccw[6] = {2, 2, 12, 2, 2, 12}, cw[6] = {2, 2, 2, 12, 12, 2};
    (void)state;
    tri_win(c, cw, 0, NULL);
    assert_int_equal(lit_count(c), 0);
    assert_int_equal(c->r.stats.triangles_culled, 1);
    tri_win(c, ccw, 0, NULL);
    /* centres (2+i+.5, 2+j+.5) with i+j+1 < 10 (the hypotenuse owns no ties): 45 */
    assert_int_equal(lit_count(c), 45);
    c->r.opts.cull_back = 0;
    sl_framebuffer_clear(&c->fb, sl_v3(0, 0, 0));
    tri_win(c, cw, 0, NULL);
    assert_int_equal(lit_count(c), 45);
    free(c);
}

static void test_depth_order_independent(void **state)
{
    ctx *a = ctx_new(16, 16, 1), *b = ctx_new(16, 16, 1);
    float t[6] = {1, 1, 15, 1, 1, 15};
    sl_material red = a->white, blue = a->white;
    (void)state;
    red.ke = sl_v3(1, 0, 0);
    blue.ke = sl_v3(0, 0, 1);
    tri_win(a, t, 0.2f, &red);
    tri_win(a, t, -0.3f, &blue);  /* nearer */
    tri_win(b, t, -0.3f, &blue);
    tri_win(b, t, 0.2f, &red);
    assert_memory_equal(a->rgb, b->rgb, 16 * 16 * 3);
    assert_int_equal(a->rgb[3 * (14 * 16 + 2) + 2], 255);
    assert_int_equal(a->rgb[3 * (14 * 16 + 2)], 0);
    free(a);
    free(b);
}

static void test_non_finite_vertices_draw_nothing(void **state)
{
    ctx *c = ctx_new(16, 16, 0);
    float bad[3][6] = {{NAN, 2, 12, 2, 2, 12}, {2, 2, INFINITY, 2, 2, 12}, {2, 2, 12, -INFINITY, 2, 12}};
    int k;
    (void)state;
    for (k = 0; k < 3; k++)
        tri_win(c, bad[k], 0, NULL);
    assert_int_equal(lit_count(c), 0);
    free(c);
}

/* A clipped polygon stays on its triangle and inside every plane. */
static void test_clip_near_plane_cuts(void **state)
{
    sl_cvert a, b, d, out[9];
    const sl_cvert *in[3] = {&a, &b, &d};
    int n, i;
    (void)state;
    memset(&a, 0, sizeof a); memset(&b, 0, sizeof b); memset(&d, 0, sizeof d);
    /* one vertex behind the near plane (z < -w) */
    a.clip[0] = 0; a.clip[1] = 0; a.clip[2] = -3; a.clip[3] = 1; a.v[0] = 1;
    b.clip[0] = 0.5f; b.clip[1] = 0; b.clip[2] = 0; b.clip[3] = 1; b.v[0] = 2;
    d.clip[0] = 0; d.clip[1] = 0.5f; d.clip[2] = 0; d.clip[3] = 1; d.v[0] = 3;
    n = sl_clip_triangle(in, 1u, 1, 4, 4, out);
    assert_int_equal(n, 4);
    for (i = 0; i < n; i++)
        assert_true(out[i].clip[2] + out[i].clip[3] >= -1e-6f);
    /* the new vertices lie on the plane, a third of the way from the inside
     * vertex (z + w = 1) to the outside one (z + w = -2), varyings with them */
    assert_true(fabsf(out[0].clip[2] + out[0].clip[3]) < 1e-6f);
    assert_true(fabsf(out[3].clip[2] + out[3].clip[3]) < 1e-6f);
    assert_true(fabsf(out[0].v[0] - 5.0f / 3.0f) < 1e-6f);
    assert_true(fabsf(out[3].v[0] - 7.0f / 3.0f) < 1e-6f);
    assert_true(out[1].v[0] == 2.0f && out[2].v[0] == 3.0f);
    /* two behind: a triangle remains */
    b.clip[2] = -3;
    assert_int_equal(sl_clip_triangle(in, 1u, 1, 4, 4, out), 3);
    /* all behind: nothing */
    d.clip[2] = -3;
    assert_int_equal(sl_clip_triangle(in, 1u, 1, 4, 4, out), 0);
    /* outcodes: inside, behind near, beyond far, past the guard band, NaN */
    {
        float in_[4] = {0, 0, 0, 1}, nr[4] = {0, 0, -2, 1}, fr[4] = {0, 0, 2, 1};
        float gb[4] = {5, 0, 0, 1}, nn[4] = {0, NAN, 0, 1};
        assert_int_equal(sl_clip_outcode(in_, 4, 4), 0);
        assert_int_equal(sl_clip_outcode(nr, 4, 4), 1);
        assert_int_equal(sl_clip_outcode(fr, 4, 4), 2);
        assert_int_equal(sl_clip_outcode(gb, 4, 4), 4);
        assert_int_equal(sl_clip_outcode(nn, 4, 4), SL_CLIP_NONFINITE | 0x3f);
    }
}

/* Rounding can leave a vertex cut on one plane a hair to the wrong side of
 * the next, so that the polygon crosses that plane four times.  The clip
 * must still return at most SL_MAX_CLIP_VERTS vertices, inside every plane
 * to within rounding: the first triangle did not (10 vertices, written past
 * the clipper's buffer); the rest are random triangles of any scale, with
 * w near 0 and of either sign. */
static void test_clip_rounding_stays_bounded(void **state)
{
    static const float found[3][4] = {
        {0x1.482c2cp-21f, -0x1.d197a2p-11f, -0x1.709b3p-24f, -0x1.af241p-37f},
        {0x1p-6f, 0x1.1936a4p+13f, 0x0p+0f, 0x1.5779eap+8f},
        {0x1.80a138p+15f, -0x1.3cc708p+24f, 0x1.b6e696p+4f, 0x1.05857ap-10f}};
    const float g = 8.0f;
    uint64_t rng = 88172645463325252ull;
    int t, i, j, p, big = 0;
    (void)state;
    for (t = 0; t < 200000; t++) {
        sl_cvert v[3], out[SL_MAX_CLIP_VERTS];
        const sl_cvert *in[3] = {&v[0], &v[1], &v[2]};
        unsigned any = 0;
        float scale = 0.0f;
        int n;
        memset(v, 0, sizeof v);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 4; j++) {
                float c;
                if (t == 0) {
                    c = found[i][j];
                } else {
                    int kind, e;
                    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
                    kind = (int)(rng % 6u);
                    e = (int)((rng >> 8) % 80u) - 40;
                    c = kind == 0 ? 0.0f
                        : ldexpf(kind == 1 ? 1.0f
                                 : (float)((double)((rng >> 16) % 2000001u) / 1e6 - 1.0), e);
                }
                v[i].clip[j] = c;
                v[i].v[0] = (float)i;
                if (fabsf(c) > scale)
                    scale = fabsf(c);
            }
        for (i = 0; i < 3; i++)
            any |= sl_clip_outcode(v[i].clip, g, g);
        if (any & SL_CLIP_NONFINITE)
            continue;
        n = sl_clip_triangle(in, any, 1, g, g, out);
        assert_true(n == 0 || (n >= 3 && n <= SL_MAX_CLIP_VERTS));
        big += n > 6;
        for (i = 0; i < n; i++) {
            const float *c = out[i].clip;
            float d[6], tol = 1e-5f * scale * (1.0f + g);
            d[0] = c[2] + c[3]; d[1] = c[3] - c[2];
            d[2] = g * c[3] - c[0]; d[3] = g * c[3] + c[0];
            d[4] = g * c[3] - c[1]; d[5] = g * c[3] + c[1];
            for (p = 0; p < 6; p++)
                assert_true(d[p] >= -tol);
            assert_true(out[i].v[0] >= 0.0f && out[i].v[0] <= 2.0f);
        }
    }
    assert_true(big > 0); /* the sweep reaches the many-plane cases */
}

/* The canonical camera over a ground plane y = -1 that runs from far in
 * front to behind the camera: the part behind is clipped away, the rest
 * drawn.  Pixels whose centre ray hits the plane (with a margin) must be
 * covered, those that miss it must not. */
static void test_near_plane_crossing_ground(void **state)
{
    enum { W = 64 };
    static uint8_t rgb[W * W * 3];
    static float z[W * W];
    sl_vec3 pos[4] = {{-50, -1, 20}, {50, -1, 20}, {50, -1, -50}, {-50, -1, -50}};
    sl_vec3 nrm[4] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    sl_camera cam = {{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 53.13010235415598f, 1, 10};
    sl_render_opts o = sl_render_opts_default();
    sl_material m = sl_material_default();
    sl_framebuffer fb;
    sl_renderer r;
    sl_mesh mesh;
    sl_mat4 id = sl_mat4_identity();
    sl_error err;
    int x, y, checked = 0;
    (void)state;
    memset(&mesh, 0, sizeof mesh);
    mesh.pos = pos; mesh.nrm = nrm; mesh.nverts = 4; mesh.tri = idx; mesh.ntris = 2;
    m.ke = sl_v3(1, 1, 1);
    o.shading = SL_SHADE_GOURAUD;
    sl_framebuffer_init(&fb, W, W, rgb, z);
    sl_framebuffer_clear(&fb, sl_v3(0, 0, 0));
    sl_renderer_init(&r, &fb, &cam, NULL, 0, sl_v3(0, 0, 0), &o);
    assert_int_equal(sl_draw_mesh(&r, &mesh, &id, &m, NULL, &err), SL_OK);
    assert_true(r.stats.triangles_clipped >= 1);
    for (y = 0; y < W; y++)
        for (x = 0; x < W; x++) {
            /* eye-space ray through the pixel centre (row 0 at top) */
            double dx = ((x + 0.5) / W * 2 - 1) * 0.5, dy = (1 - (y + 0.5) / W * 2) * 0.5;
            double t = dy < 0 ? -1.0 / dy : 1e9; /* eye y = -1 plane; depth along -z = t */
            int covered = rgb[3 * (y * W + x)] != 0;
            if (t > 1.05 && t < 9.5) {
                assert_true(covered);
                checked++;
            } else if (t < 0.95 || t > 10.5) {
                if (covered)
                    fail_msg("pixel (%d,%d) covered, its ray meets the plane at depth %g", x, y, t);
            }
            (void)dx;
        }
    assert_true(checked > 500);
}

/* Renders a lit sphere in one go, or in bands of k rows, with or without
 * scratch; all must agree bit for bit. */
static void render_sphere(uint8_t *rgb, int W, int band, int use_scratch, sl_shading mode)
{
    float *z = malloc(sizeof(float) * (size_t)(W * W));
    sl_camera cam = {{0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 53.13010235415598f, 1, 10};
    sl_light l = sl_light_default();
    sl_render_opts o = sl_render_opts_default();
    sl_material m = sl_material_default();
    sl_mat4 id = sl_mat4_identity();
    sl_mesh sphere;
    sl_error err;
    void *scratch;
    int y0;
    l.position = sl_v3(2, 2, 5);
    o.shading = mode;
    assert_int_equal(sl_mesh_sphere(&sphere, 1.0f, 12, 24, &err), SL_OK);
    scratch = malloc(sl_scratch_bytes_for(sphere.nverts));
    for (y0 = 0; y0 < W; y0 += band) {
        sl_framebuffer fb;
        sl_renderer r;
        sl_framebuffer_init(&fb, W, W, rgb, z);
        fb.y0 = y0;
        fb.height = y0 + band > W ? W - y0 : band;
        fb.color = rgb + (size_t)y0 * fb.stride;
        sl_framebuffer_clear(&fb, sl_v3(0.1f, 0.2f, 0.3f));
        sl_renderer_init(&r, &fb, &cam, &l, 1, sl_v3(0, 0, 0), &o);
        if (use_scratch)
            sl_renderer_set_scratch(&r, scratch, sl_scratch_bytes_for(sphere.nverts));
        assert_int_equal(sl_draw_mesh(&r, &sphere, &id, &m, NULL, &err), SL_OK);
    }
    free(scratch);
    free(z);
    sl_mesh_release(&sphere);
}

static void test_bands_and_scratch_match_full_frame(void **state)
{
    enum { W = 96 };
    static uint8_t full[W * W * 3], other[W * W * 3];
    int mode, k;
    const int bands[3] = {1, 7, 40};
    (void)state;
    for (mode = 0; mode < 3; mode++) {
        render_sphere(full, W, W, 1, (sl_shading)mode);
        for (k = 0; k < 3; k++) {
            memset(other, 0, sizeof other);
            render_sphere(other, W, bands[k], k != 1, (sl_shading)mode);
            if (memcmp(full, other, sizeof full) != 0) {
                tu_write_failure("bands", W, W, other, full, NULL);
                fail_msg("mode %d, band %d rows: differs from the full frame", mode, bands[k]);
            }
        }
    }
}

/* A quad receding in depth, colour ramp along it: perspective-correct
 * interpolation puts the midpoint colour where the 3-D midpoint projects;
 * affine puts it at the screen midpoint. */
static void test_perspective_vs_affine(void **state)
{
    enum { W = 64 };
    static uint8_t rgb[W * W * 3];
    static float z[W * W];
    sl_vec3 pos[4] = {{-1, -1, 0}, {1, -1, 0}, {1, -1, -8}, {-1, -1, -8}};
    sl_vec3 nrm[4] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    sl_camera cam = {{0, 0, 3}, {0, -1, 0}, {0, 1, 0}, 53.13010235415598f, 1, 20};
    sl_render_opts o = sl_render_opts_default();
    sl_material m;
    sl_mat4 id = sl_mat4_identity();
    sl_light l = sl_light_default();
    sl_framebuffer fb;
    sl_renderer r;
    sl_mesh mesh;
    sl_error err;
    int pass, col = W / 2, row, first = -1, last = -1;
    double mid_persp = 0, mid_affine = 0;
    (void)state;
    memset(&mesh, 0, sizeof mesh);
    memset(&m, 0, sizeof m);
    mesh.pos = pos; mesh.nrm = nrm; mesh.nverts = 4; mesh.tri = idx; mesh.ntris = 2;
    /* Phong with a directional light along the normal and a position-free
     * equation: colour = Kd * (N.L) = const; instead drive colour by depth
     * through emission-free Gouraud of per-vertex light: use a point light
     * far along +z so intensity varies along the quad. */
    l.kind = SL_LIGHT_POINT;
    l.position = sl_v3(0, 3, 3);
    l.ambient = l.specular = sl_v3(0, 0, 0);
    m.kd = sl_v3(1, 1, 1);
    for (pass = 0; pass < 2; pass++) {
        double sum_dev = 0;
        o.shading = SL_SHADE_GOURAUD;
        o.interp = pass ? SL_INTERP_AFFINE : SL_INTERP_PERSPECTIVE;
        sl_framebuffer_init(&fb, W, W, rgb, z);
        sl_framebuffer_clear(&fb, sl_v3(0, 0, 0));
        sl_renderer_init(&r, &fb, &cam, &l, 1, sl_v3(0, 0, 0), &o);
        assert_int_equal(sl_draw_mesh(&r, &mesh, &id, &m, NULL, &err), SL_OK);
        for (row = 0; row < W; row++)
            if (rgb[3 * (row * W + col)]) {
                if (first < 0) first = row;
                last = row;
                sum_dev += rgb[3 * (row * W + col)];
            }
        if (pass)
            mid_affine = sum_dev;
        else
            mid_persp = sum_dev;
    }
    assert_true(first >= 0 && last > first + 8);
    /* the two interpolations must give visibly different images */
    assert_true(fabs(mid_persp - mid_affine) > 20.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fill_rule_on_pixel_centres),
        cmocka_unit_test(test_shared_edges_cover_once),
        cmocka_unit_test(test_fan_vertex_on_pixel_centre),
        cmocka_unit_test(test_slivers_and_tiny_triangles),
        cmocka_unit_test(test_subpixel_snap),
        cmocka_unit_test(test_back_face_culling),
        cmocka_unit_test(test_depth_order_independent),
        cmocka_unit_test(test_non_finite_vertices_draw_nothing),
        cmocka_unit_test(test_clip_near_plane_cuts),
        cmocka_unit_test(test_clip_rounding_stays_bounded),
        cmocka_unit_test(test_near_plane_crossing_ground),
        cmocka_unit_test(test_bands_and_scratch_match_full_frame),
        cmocka_unit_test(test_perspective_vs_affine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
