/* test_property.c — properties of the render path over thousands of seeded
 * random meshes and triangles, through the real camera and projection.
 *
 *  - Closed meshes (random ellipsoids, convex; random perturbed spheres,
 *    not), random orientations, sizes from under a pixel to hundreds of
 *    screens, culling and depth off, two-sided with red front and blue back
 *    materials: drawing each triangle alone and counting, every pixel is
 *    written by as many front faces as back faces (a ray enters a closed
 *    surface as often as it leaves it), by at most one of each for a convex
 *    mesh, and each triangle writes exactly the fragments it counts (no
 *    pixel twice, even when clipping turned it into a fan).  Half of the
 *    perturbed meshes have their vertices moved onto the half-pixel
 *    lattice, so that the fill rule's ties are exercised.
 *  - Random triangles (NaN-free but huge, sub-pixel, behind the camera,
 *    beyond the far plane, sharing edges), every shading mode, pixel format
 *    and depth kind, random options and lights: rendering into a band of a
 *    frame writes nothing outside the band's buffers (guard bytes), and the
 *    band equals the same rows of the whole frame.
 *  - Every render is repeated into fresh buffers and must give the same
 *    bytes; a hash of all output is printed to compare whole runs.
 * Seeds are fixed; a failure names its seed. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "scanlit/scanlit.h"

#define CONVEX_SEEDS 1000
#define PERTURBED_SEEDS 500
#define TRIANGLE_SEEDS 2000


static tu_rng seeded(uint32_t seed, uint32_t stream)
{
    tu_rng r;
    int i;
    r.s = ((uint64_t)seed << 32 | stream) * 0x9E3779B97F4A7C15ULL + 1;
    for (i = 0; i < 4; i++)
        tu_next_u32(&r);
    return r;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    size_t i;
    for (i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

static uint64_t run_hash = 1469598103934665603ULL;

/* ---- closed meshes ---- */

#define CW 48
#define CH 40

typedef struct closed {
    sl_mesh sphere;          /* the procedural mesh (owned) */
    sl_vec3 *pos;            /* its positions, moved to world space */
    sl_mesh mesh;            /* pos + the sphere's normals and triangles */
} closed;

/* A random rotation (unit quaternion) applied to p. */
static sl_vec3 rotate(const double q[4], sl_vec3 p)
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double px = p.x, py = p.y, pz = p.z;
    double tx = 2 * (y * pz - z * py), ty = 2 * (z * px - x * pz), tz = 2 * (x * py - y * px);
    return sl_v3((float)(px + w * tx + y * tz - z * ty), (float)(py + w * ty + z * tx - x * tz),
                 (float)(pz + w * tz + x * ty - y * tx));
}

/* Eye-space depth -z of every vertex within [lo, hi]?  (canonical camera:
 * eye at z = 3 looking down -z, so depth = 3 - z). */
static int depth_within(const closed *c, double lo, double hi)
{
    int i;
    for (i = 0; i < c->mesh.nverts; i++) {
        double d = 3.0 - c->pos[i].z;
        if (!(d > lo && d < hi))
            return 0;
    }
    return 1;
}

/* Builds a random closed mesh for seed: an ellipsoid (perturb = 0) or a
 * sphere with radius 1 + a*sin(k.dir + phase), scaled, rotated and placed
 * between the near and far planes.  Sizes are log-uniform from 0.05 pixel
 * to 1000 screens (past the guard band, where it is clipped); wide ones
 * are flattened and turned nearly face on so they fit in depth. */
static void closed_make(closed *c, uint32_t seed, int perturb)
{
    tu_rng r = seeded(seed, perturb ? 2 : 1);
    int stacks = 2 + tu_below(&r, 7), slices = 3 + tu_below(&r, 12), i, tries;
    double depth = tu_uniform(&r, 2.0, 8.0);
    double px_per_unit = CH / depth;                      /* tan(fovy/2) = 0.5 */
    double size = exp(tu_uniform(&r, log(0.05), log(1000.0 * CW))) / px_per_unit;
    double ax = size, ay = size * tu_uniform(&r, 0.2, 1.0), az = size * tu_uniform(&r, 0.05, 1.0);
    double k[3], phase = tu_uniform(&r, 0, 6.28), amp = perturb ? tu_uniform(&r, 0.05, 0.4) : 0.0;
    double cx = tu_uniform(&r, -0.6, 0.6) * depth, cy = tu_uniform(&r, -0.5, 0.5) * depth;
    sl_error err;
    assert_int_equal(sl_mesh_sphere(&c->sphere, 1.0f, stacks, 2 * slices, &err), SL_OK);
    c->pos = malloc(sizeof *c->pos * (size_t)c->sphere.nverts);
    assert_non_null(c->pos);
    for (i = 0; i < 3; i++)
        k[i] = tu_uniform(&r, -4, 4);
    if (az > 0.4 * (depth - 1.0))
        az = 0.4 * (depth - 1.0);
    for (tries = 0;; tries++) {
        double q[4], len = 0, tilt = tries < 20 ? 1.0 : 0.0;
        for (i = 0; i < 4; i++) {
            q[i] = tu_uniform(&r, -1, 1) * (i == 1 || i == 2 ? tilt : 1.0);
            len += q[i] * q[i];
        }
        len = sqrt(len);
        for (i = 0; i < 4; i++)
            q[i] /= len;
        for (i = 0; i < c->sphere.nverts; i++) {
            sl_vec3 d = c->sphere.pos[i];
            double s = 1.0 + amp * sin(k[0] * d.x + k[1] * d.y + k[2] * d.z + phase);
            sl_vec3 p = rotate(q, sl_v3((float)(d.x * s * ax), (float)(d.y * s * ay),
                                        (float)(d.z * s * az)));
            c->pos[i] = sl_v3((float)(p.x + cx), (float)(p.y + cy), (float)(3.0 - depth + p.z));
        }
        c->mesh = c->sphere;
        c->mesh.pos = c->pos;
        c->mesh.owned = 0;
        if (depth_within(c, 1.001, 9.999))
            break;
        if (tries >= 20) { /* face on and still too deep: flatten further */
            ax *= 0.5;
            ay *= 0.5;
            az *= 0.5;
        }
    }
}

/* Moves every vertex, at its own depth, to where it projects onto the
 * half-pixel lattice, so edges and corners hit pixel centres exactly and
 * the fill rule's ties decide.  Shared vertices stay shared. */
/* Points p[0 .. n-1] moved so that the canonical camera puts them on the
 * half-pixel lattice of a w x h frame (pixel centres and edges: the fill
 * rule's ties); those at or behind the eye left where they are. */
static void snap_points(sl_vec3 *p, int n, int w, int h)
{
    int i;
    for (i = 0; i < n; i++) {
        double d = 3.0 - p[i].z, hx = 0.5 * d * w / h, hy = 0.5 * d;
        double wx, wy;
        if (!(d > 0.01))
            continue;
        wx = floor((p[i].x / hx + 1.0) * w + 0.5) / 2.0;
        wy = floor((p[i].y / hy + 1.0) * h + 0.5) / 2.0;
        p[i].x = (float)((wx * 2.0 / w - 1.0) * hx);
        p[i].y = (float)((wy * 2.0 / h - 1.0) * hy);
    }
}

static void snap_to_lattice(closed *c)
{
    snap_points(c->pos, c->mesh.nverts, CW, CH);
}

static void closed_free(closed *c)
{
    free(c->pos);
    sl_mesh_release(&c->sphere);
}

typedef struct counter {
    uint8_t rgb[3 * CW * CH];
    sl_framebuffer fb;
    sl_renderer r;
    sl_material front, back;
    int front_n[CW * CH], back_n[CW * CH];
} counter;

/* small_box: which rasterizer path draws the triangles (sl_renderer):
 * 0 edge-walks all, a huge value scans every box centre by centre, -1
 * keeps the default (narrow triangles scanned, the rest walked). */
static void counter_init(counter *k, int small_box)
{
    sl_camera cam = sl_camera_canonical();
    sl_render_opts o = sl_render_opts_default();
    o.shading = SL_SHADE_FLAT;
    o.cull_back = 0;
    o.two_sided = 1;
    memset(&k->front, 0, sizeof k->front);
    k->back = k->front;
    k->front.ke = sl_v3(1, 0, 0);
    k->back.ke = sl_v3(0, 0, 1);
    sl_framebuffer_init(&k->fb, CW, CH, k->rgb, NULL); /* no depth test */
    sl_framebuffer_clear(&k->fb, sl_v3(0, 0, 0));
    sl_renderer_init(&k->r, &k->fb, &cam, NULL, 0, sl_v3(0, 0, 0), &o);
    if (small_box >= 0)
        k->r.small_box = small_box;
    memset(k->front_n, 0, sizeof k->front_n);
    memset(k->back_n, 0, sizeof k->back_n);
}

/* Draws triangle t of m alone, counts its pixels and clears them again;
 * the fragments it tested must be the pixels it wrote. */
static long count_triangle(counter *k, const sl_mesh *m, int t, uint32_t seed)
{
    sl_mesh one = *m;
    sl_mat4 id = sl_mat4_identity();
    sl_error err;
    long before = k->r.stats.fragments_tested, written = 0;
    int i;
    one.tri = m->tri + 3 * t;
    one.ntris = 1;
    assert_int_equal(sl_draw_mesh(&k->r, &one, &id, &k->front, &k->back, &err), SL_OK);
    for (i = 0; i < CW * CH; i++) {
        uint8_t *p = k->rgb + 3 * i;
        if (!(p[0] | p[1] | p[2]))
            continue;
        if (p[0] == 255 && !p[1] && !p[2])
            k->front_n[i]++;
        else if (!p[0] && !p[1] && p[2] == 255)
            k->back_n[i]++;
        else
            fail_msg("seed %u: triangle %d wrote colour %d %d %d", seed, t, p[0], p[1], p[2]);
        p[0] = p[1] = p[2] = 0;
        written++;
    }
    if (k->r.stats.fragments_tested - before != written)
        fail_msg("seed %u: triangle %d tested %ld fragments but wrote %ld pixels", seed, t,
                 k->r.stats.fragments_tested - before, written);
    return written;
}

/* The whole mesh drawn twice into fresh buffers (Phong, depth on, with and
 * without scratch) must agree bit for bit. */
static void check_repeatable(const sl_mesh *m, uint32_t seed)
{
    static uint8_t a[3 * CW * CH], b[3 * CW * CH];
    static float za[CW * CH], zb[CW * CH];
    sl_camera cam = sl_camera_canonical();
    sl_render_opts o = sl_render_opts_default();
    sl_light l = sl_light_default();
    sl_material mat = sl_material_default();
    sl_mat4 id = sl_mat4_identity();
    void *scratch = malloc(sl_scratch_bytes_for(m->nverts));
    int pass;
    assert_non_null(scratch);
    l.position = sl_v3(2, 2, 5);
    for (pass = 0; pass < 2; pass++) {
        sl_framebuffer fb;
        sl_renderer r;
        sl_error err;
        sl_framebuffer_init(&fb, CW, CH, pass ? b : a, pass ? zb : za);
        sl_framebuffer_clear(&fb, sl_v3(0.1f, 0.2f, 0.3f));
        sl_renderer_init(&r, &fb, &cam, &l, 1, sl_v3(0, 0, 0), &o);
        if (pass)
            sl_renderer_set_scratch(&r, scratch, sl_scratch_bytes_for(m->nverts));
        assert_int_equal(sl_draw_mesh(&r, m, &id, &mat, NULL, &err), SL_OK);
    }
    free(scratch);
    if (memcmp(a, b, sizeof a) != 0 || memcmp(za, zb, sizeof za) != 0)
        fail_msg("seed %u: two renders of the same mesh differ", seed);
    run_hash = fnv(run_hash, a, sizeof a);
}

typedef struct tally {
    long pixels;           /* covered pixels, over all meshes */
    int tiny, full, clipped; /* meshes covering < 3 pixels, every pixel, clipped at the guard band */
} tally;

static void closed_property(uint32_t seed, int perturb, tally *tl)
{
    static counter k, scan;
    closed c;
    long total = 0, tested_before, covered = 0;
    int t, i;
    closed_make(&c, seed, perturb);
    if (perturb && seed % 2 == 0)
        snap_to_lattice(&c);
    counter_init(&k, seed % 2 ? -1 : 0);
    counter_init(&scan, 1 << 20);
    tested_before = k.r.stats.fragments_tested;
    for (t = 0; t < c.mesh.ntris; t++) {
        total += count_triangle(&k, &c.mesh, t, seed);
        count_triangle(&scan, &c.mesh, t, seed);
    }
    /* the centre scan covers exactly what the edge walk covers, ties included */
    if (memcmp(k.front_n, scan.front_n, sizeof k.front_n) != 0 ||
        memcmp(k.back_n, scan.back_n, sizeof k.back_n) != 0)
        fail_msg("seed %u (%s): the centre scan and the edge walk cover different pixels", seed,
                 perturb ? "perturbed" : "convex");
    for (i = 0; i < CW * CH; i++) {
        if (k.front_n[i] != k.back_n[i] || (!perturb && k.front_n[i] > 1))
            fail_msg("seed %u (%s): pixel (%d,%d) written by %d front and %d back faces", seed,
                     perturb ? "perturbed" : "convex", i % CW, i / CW, k.front_n[i], k.back_n[i]);
        covered += k.front_n[i] > 0;
    }
    tl->pixels += covered;
    tl->tiny += covered < 3;
    tl->full += covered == CW * CH;
    tl->clipped += k.r.stats.triangles_clipped > 0;
    /* drawn all at once, depth off: the same number of fragments */
    {
        sl_mat4 id = sl_mat4_identity();
        sl_error err;
        long before = k.r.stats.fragments_tested;
        assert_int_equal(sl_draw_mesh(&k.r, &c.mesh, &id, &k.front, &k.back, &err), SL_OK);
        assert_int_equal(k.r.stats.fragments_tested - before, total);
        assert_int_equal(before - tested_before, total);
    }
    check_repeatable(&c.mesh, seed);
    closed_free(&c);
}

/* The sizes must really span sub-pixel to beyond the guard band. */
static void closed_run(int perturb, uint32_t seeds)
{
    tally tl;
    uint32_t seed;
    memset(&tl, 0, sizeof tl);
    for (seed = 1; seed <= seeds; seed++)
        closed_property(seed, perturb, &tl);
    printf("  %u %s meshes: %ld covered pixels in all; %d under 3 pixels, %d cover the whole\n"
           "  image, %d clipped at the guard band\n", seeds, perturb ? "perturbed" : "convex",
           tl.pixels, tl.tiny, tl.full, tl.clipped);
    assert_true(tl.tiny > 0 && tl.full > 0 && tl.clipped > 0);
    assert_true(tl.pixels > (long)seeds * 10);
}

static void test_closed_convex_meshes(void **state)
{
    (void)state;
    closed_run(0, CONVEX_SEEDS);
}

static void test_closed_perturbed_meshes(void **state)
{
    (void)state;
    closed_run(1, PERTURBED_SEEDS);
}

/* ---- random triangles into guarded bands ---- */

#define TW 64
#define TH 48
#define TGUARD 32          /* guard bytes before and after, and floats for depth */
#define TPAD 7             /* guard bytes at the end of each row */
#define TMAXTRI 8

typedef struct soup {
    sl_vec3 pos[3 * TMAXTRI], nrm[3 * TMAXTRI];
    uint32_t tri[3 * TMAXTRI];
    sl_mesh mesh;
    sl_render_opts opts;
    sl_light lights[3];
    int nlights;
    sl_material mat;
    sl_pixel_format format;
    int depth;             /* 0 none, 1 float, 2 16-bit */
    int scratch;
} soup;

static sl_vec3 random_unit(tu_rng *r)
{
    for (;;) {
        double x = tu_uniform(r, -1, 1), y = tu_uniform(r, -1, 1), z = tu_uniform(r, -1, 1);
        double l = x * x + y * y + z * z;
        if (l > 1e-4 && l <= 1)
            return sl_v3((float)(x / sqrt(l)), (float)(y / sqrt(l)), (float)(z / sqrt(l)));
    }
}

/* A random point in eye space at depth d (which may be behind the camera),
 * within `spread` screens of the view axis; returned in world space. */
static sl_vec3 random_point(tu_rng *r, double d, double spread)
{
    double half = 0.5 * (fabs(d) > 0.5 ? fabs(d) : 0.5);
    double x = tu_uniform(r, -1, 1) * half * spread, y = tu_uniform(r, -1, 1) * half * spread;
    return sl_v3((float)x, (float)y, (float)(3.0 - d));
}

static void soup_triangles(soup *s, tu_rng *r, int n)
{
    int t, c, v = 0;
    for (t = 0; t < n; t++) {
        double d = tu_uniform(r, -3.0, 14.0);
        double size = exp(tu_uniform(r, log(0.01 / TH), log(100.0))) * (fabs(d) + 0.5);
        sl_vec3 centre = random_point(r, d, tu_below(r, 4) ? 1.5 : 50.0);
        int share = t > 0 && tu_below(r, 2); /* reuse an edge of the previous triangle */
        for (c = 0; c < 3; c++) {
            if (share && c < 2) {
                s->tri[3 * t + c] = s->tri[3 * (t - 1) + (c == 0 ? 2 : 1)];
                continue;
            }
            s->pos[v] = sl_v3_add(centre, sl_v3_scale(random_unit(r), (float)size));
            s->nrm[v] = tu_below(r, 8) ? random_unit(r) : sl_v3(0, 0, 0);
            s->tri[3 * t + c] = (uint32_t)v++;
        }
    }
    memset(&s->mesh, 0, sizeof s->mesh);
    s->mesh.pos = s->pos;
    s->mesh.nrm = s->nrm;
    s->mesh.nverts = v;
    s->mesh.tri = s->tri;
    s->mesh.ntris = n;
}

static void soup_make(soup *s, uint32_t seed)
{
    tu_rng r = seeded(seed, 3);
    int i;
    memset(s, 0, sizeof *s);
    soup_triangles(s, &r, 1 + tu_below(&r, TMAXTRI));
    s->opts = sl_render_opts_default();
    s->opts.shading = (sl_shading)tu_below(&r, sl_shading_count());
    s->opts.specular = (sl_specular_form)tu_below(&r, 2);
    s->opts.viewer = (sl_viewer)tu_below(&r, 2);
    s->opts.interp = (sl_interp)tu_below(&r, 2);
    s->opts.lighting = (sl_lighting_model)tu_below(&r, 2);
    s->opts.cull_back = tu_below(&r, 2);
    s->opts.two_sided = tu_below(&r, 2);
    s->opts.separate_specular = tu_below(&r, 2);
    s->nlights = tu_below(&r, 4);
    for (i = 0; i < s->nlights; i++) {
        s->lights[i] = sl_light_default();
        s->lights[i].kind = tu_below(&r, 3) ? SL_LIGHT_POINT : SL_LIGHT_DIRECTIONAL;
        s->lights[i].position = random_point(&r, tu_uniform(&r, -2, 12), 2.0);
    }
    s->mat = sl_material_default();
    s->mat.n = (float)exp(tu_uniform(&r, log(0.5), log(1e6)));
    s->mat.ke = sl_v3(0.05f, 0.0f, 0.02f);
    s->format = (sl_pixel_format)tu_below(&r, 3);
    s->depth = tu_below(&r, 3);
    s->scratch = tu_below(&r, 2);
}

typedef struct guarded {
    uint8_t *block;        /* guard, rows stride apart, guard */
    float *zblock;         /* guard, depth, guard */
    uint16_t *z16block;
    size_t stride;
    int rows;
} guarded;

static void guarded_alloc(guarded *g, int rows, size_t px)
{
    size_t n = (size_t)TW * (size_t)rows;
    g->rows = rows;
    g->stride = px * TW + TPAD;
    g->block = malloc(2 * TGUARD + g->stride * (size_t)rows);
    g->zblock = malloc(sizeof(float) * (n + 2 * TGUARD));
    g->z16block = malloc(sizeof(uint16_t) * (n + 2 * TGUARD));
    assert_true(g->block && g->zblock && g->z16block);
    memset(g->block, 0x5A, 2 * TGUARD + g->stride * (size_t)rows);
    memset(g->zblock, 0x5A, sizeof(float) * (n + 2 * TGUARD));
    memset(g->z16block, 0x5A, sizeof(uint16_t) * (n + 2 * TGUARD));
}

static int all_5a(const void *p, size_t n)
{
    const uint8_t *b = p;
    size_t i;
    for (i = 0; i < n; i++)
        if (b[i] != 0x5A)
            return 0;
    return 1;
}

static void guarded_check(const guarded *g, size_t px, uint32_t seed)
{
    size_t n = (size_t)TW * (size_t)g->rows;
    int y;
    if (!all_5a(g->block, TGUARD) || !all_5a(g->block + TGUARD + g->stride * (size_t)g->rows, TGUARD))
        fail_msg("seed %u: written outside the colour rows", seed);
    for (y = 0; y < g->rows; y++)
        if (!all_5a(g->block + TGUARD + g->stride * (size_t)y + px * TW, TPAD))
            fail_msg("seed %u: written past the end of band row %d", seed, y);
    if (!all_5a(g->zblock, sizeof(float) * TGUARD) ||
        !all_5a(g->zblock + TGUARD + n, sizeof(float) * TGUARD) ||
        !all_5a(g->z16block, sizeof(uint16_t) * TGUARD) ||
        !all_5a(g->z16block + TGUARD + n, sizeof(uint16_t) * TGUARD))
        fail_msg("seed %u: written outside the depth buffer", seed);
}

static void guarded_free(guarded *g)
{
    free(g->block);
    free(g->zblock);
    free(g->z16block);
}

/* Renders the soup into rows [y0, y0 + rows) of a TW x TH frame; returns
 * the fragments tested. */
static long soup_render(const soup *s, guarded *g, int y0, int small_box, int simd, uint32_t seed)
{
    sl_camera cam = sl_camera_canonical();
    sl_framebuffer fb;
    sl_renderer r;
    sl_mat4 id = sl_mat4_identity();
    sl_error err;
    static sl_xvertex scratch[3 * TMAXTRI];
    size_t px = sl_pixel_bytes(s->format);
    memset(&fb, 0, sizeof fb);
    fb.full_width = TW;
    fb.full_height = TH;
    fb.y0 = y0;
    fb.height = g->rows;
    fb.format = s->format;
    fb.color = g->block + TGUARD;
    fb.stride = g->stride;
    fb.depth = s->depth == 1 ? g->zblock + TGUARD : NULL;
    fb.depth16 = s->depth == 2 ? g->z16block + TGUARD : NULL;
    sl_framebuffer_clear(&fb, sl_v3(0.25f, 0.5f, 0.75f));
    sl_renderer_init(&r, &fb, &cam, s->lights, s->nlights, sl_v3(0.1f, 0.1f, 0.1f), &s->opts);
    if (s->scratch)
        sl_renderer_set_scratch(&r, scratch, sizeof scratch);
    if (small_box >= 0)
        r.small_box = small_box;
    if (simd >= 0)
        assert_int_equal(sl_renderer_set_simd(&r, simd), simd);
    assert_int_equal(sl_draw_mesh(&r, &s->mesh, &id, &s->mat, NULL, &err), SL_OK);
    guarded_check(g, px, seed);
    return r.stats.fragments_tested;
}

static void band_property(uint32_t seed)
{
    soup s;
    guarded full, band, again;
    tu_rng r = seeded(seed, 4);
    int y0 = tu_below(&r, TH), rows = 1 + tu_below(&r, TH - y0), y;
    size_t px, zb;
    soup_make(&s, seed);
    px = sl_pixel_bytes(s.format);
    zb = s.depth == 2 ? sizeof(uint16_t) : sizeof(float);
    guarded_alloc(&full, TH, px);
    guarded_alloc(&band, rows, px);
    guarded_alloc(&again, rows, px);
    soup_render(&s, &full, 0, -1, -1, seed);
    soup_render(&s, &band, y0, -1, -1, seed);
    soup_render(&s, &again, y0, -1, -1, seed);
    for (y = 0; y < rows; y++) {
        const uint8_t *a = full.block + TGUARD + full.stride * (size_t)(y0 + y);
        const uint8_t *b = band.block + TGUARD + band.stride * (size_t)y;
        const uint8_t *za = s.depth == 2 ? (const uint8_t *)(full.z16block + TGUARD)
                                         : (const uint8_t *)(full.zblock + TGUARD);
        const uint8_t *zbnd = s.depth == 2 ? (const uint8_t *)(band.z16block + TGUARD)
                                           : (const uint8_t *)(band.zblock + TGUARD);
        if (memcmp(a, b, px * TW) != 0)
            fail_msg("seed %u: band row %d (frame row %d) differs from the whole frame", seed, y,
                     y0 + y);
        if (s.depth && memcmp(za + zb * TW * (size_t)(y0 + y), zbnd + zb * TW * (size_t)y, zb * TW))
            fail_msg("seed %u: depth of band row %d differs from the whole frame", seed, y);
    }
    if (memcmp(band.block, again.block, 2 * TGUARD + band.stride * (size_t)rows) != 0)
        fail_msg("seed %u: two renders of the same band differ", seed);
    run_hash = fnv(run_hash, full.block, 2 * TGUARD + full.stride * TH);
    guarded_free(&full);
    guarded_free(&band);
    guarded_free(&again);
}

static void test_random_triangles_stay_in_their_band(void **state)
{
    uint32_t seed;
    (void)state;
    for (seed = 1; seed <= TRIANGLE_SEEDS; seed++)
        band_property(seed);
    printf("  %d random triangle sets; hash of all output %016llx\n", TRIANGLE_SEEDS,
           (unsigned long long)run_hash);
}

/* The rasterizer paths (edge walk, centre scan, the default mix) give the
 * same bytes for every random triangle set and band, shading included. */
static void scan_walk_property(uint32_t seed)
{
    soup s;
    guarded walk, scan, mix;
    tu_rng r = seeded(seed, 5);
    int y0 = tu_below(&r, TH), rows = 1 + tu_below(&r, TH - y0);
    size_t px, n = (size_t)TW * (size_t)rows;
    soup_make(&s, seed);
    px = sl_pixel_bytes(s.format);
    guarded_alloc(&walk, rows, px);
    guarded_alloc(&scan, rows, px);
    guarded_alloc(&mix, rows, px);
    soup_render(&s, &walk, y0, 0, -1, seed);
    soup_render(&s, &scan, y0, 1 << 20, -1, seed);
    soup_render(&s, &mix, y0, -1, -1, seed);
    if (memcmp(walk.block, scan.block, 2 * TGUARD + walk.stride * (size_t)rows) != 0 ||
        memcmp(walk.block, mix.block, 2 * TGUARD + walk.stride * (size_t)rows) != 0)
        fail_msg("seed %u: the edge walk and the centre scan wrote different colours", seed);
    if (memcmp(walk.zblock, scan.zblock, sizeof(float) * (n + 2 * TGUARD)) != 0 ||
        memcmp(walk.z16block, scan.z16block, sizeof(uint16_t) * (n + 2 * TGUARD)) != 0 ||
        memcmp(walk.zblock, mix.zblock, sizeof(float) * (n + 2 * TGUARD)) != 0 ||
        memcmp(walk.z16block, mix.z16block, sizeof(uint16_t) * (n + 2 * TGUARD)) != 0)
        fail_msg("seed %u: the edge walk and the centre scan wrote different depths", seed);
    guarded_free(&walk);
    guarded_free(&scan);
    guarded_free(&mix);
}

static void test_scan_and_walk_agree(void **state)
{
    uint32_t seed;
    (void)state;
    for (seed = 1; seed <= TRIANGLE_SEEDS; seed++)
        scan_walk_property(seed);
    printf("  %d random triangle sets drawn both ways\n", TRIANGLE_SEEDS);
}

/* The SSE2 span loops (where built in) and the scalar loops give the same
 * bytes.  The framebuffer is the one they apply to (RGB888, float depth),
 * and half the sets are drawn in the modes they cover: flat, Gouraud,
 * phong-fast, and bishop-weimer (whose small triangles and failed pieces
 * go to phong-fast).  Half the sets have their corners on the half-pixel
 * lattice, some edges level on screen: the fill rule's ties, where the
 * vector loops' row bounds must be the walk's. */
static void simd_property(uint32_t seed, int level, long *fragments)
{
    soup s;
    guarded vec, scalar;
    tu_rng r = seeded(seed, 6);
    int y0 = tu_below(&r, TH), rows = 1 + tu_below(&r, TH - y0);
    size_t n = (size_t)TW * (size_t)rows;
    long f;
    soup_make(&s, seed);
    s.format = SL_RGB888;
    s.depth = 1;
    if (tu_below(&r, 2)) {
        static const sl_shading covered[4] = {SL_SHADE_FLAT, SL_SHADE_GOURAUD, SL_SHADE_PHONG_FAST,
                                              SL_SHADE_BISHOP_WEIMER};
        s.opts.shading = covered[tu_below(&r, 4)];
    }
    if (tu_below(&r, 4) == 0 && s.mesh.nverts > 0) { /* a normal the lanes must clamp alike */
        static const float odd[4] = {(float)NAN, (float)INFINITY, -1e30f, 1e30f};
        int v = tu_below(&r, s.mesh.nverts);
        s.nrm[v].x = odd[tu_below(&r, 4)];
    }
    if (tu_below(&r, 2)) { /* ties: edges level on screen, corners on pixel centres and edges */
        int v;
        for (v = 1; v < s.mesh.nverts; v++)
            if (tu_below(&r, 3) == 0) { /* the same height and depth as the one before */
                s.pos[v].y = s.pos[v - 1].y;
                s.pos[v].z = s.pos[v - 1].z;
            }
        snap_points(s.pos, s.mesh.nverts, TW, TH);
    }
    guarded_alloc(&vec, rows, 3);
    guarded_alloc(&scalar, rows, 3);
    f = soup_render(&s, &vec, y0, -1, level, seed);
    soup_render(&s, &scalar, y0, -1, SL_SIMD_SCALAR, seed);
    if (memcmp(vec.block, scalar.block, 2 * TGUARD + vec.stride * (size_t)rows) != 0)
        fail_msg("seed %u: the %s and the scalar loops wrote different colours", seed,
                 tu_simd_name(level));
    if (memcmp(vec.zblock, scalar.zblock, sizeof(float) * (n + 2 * TGUARD)) != 0)
        fail_msg("seed %u: the %s and the scalar loops wrote different depths", seed,
                 tu_simd_name(level));
    if (s.opts.shading == SL_SHADE_FLAT || s.opts.shading == SL_SHADE_PHONG_FAST ||
        s.opts.shading == SL_SHADE_BISHOP_WEIMER ||
        (s.opts.shading == SL_SHADE_GOURAUD && !s.opts.separate_specular))
        *fragments += f;
    guarded_free(&vec);
    guarded_free(&scalar);
}

static void test_simd_and_scalar_agree(void **state)
{
    uint32_t seed;
    int level;
    (void)state;
    if (sl_simd_best() == SL_SIMD_SCALAR)
        skip(); /* a build without vector loops: nothing to compare */
    /* each vector level the build and processor have, against the scalar loops */
    for (level = SL_SIMD_SSE2; level <= sl_simd_best(); level++) {
        long drawn = 0;
        for (seed = 1; seed <= TRIANGLE_SEEDS; seed++)
            simd_property(seed, level, &drawn);
        /* the sets gave the flat and Gouraud loops pixels to compare */
        assert_true(drawn > 10L * TRIANGLE_SEEDS);
        printf("  %d random triangle sets drawn with %s and with the scalar loops (%ld fragments in the modes covered)\n",
               TRIANGLE_SEEDS, tu_simd_name(level), drawn);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_convex_meshes),
        cmocka_unit_test(test_closed_perturbed_meshes),
        cmocka_unit_test(test_random_triangles_stay_in_their_band),
        cmocka_unit_test(test_scan_and_walk_agree),
        cmocka_unit_test(test_simd_and_scalar_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
