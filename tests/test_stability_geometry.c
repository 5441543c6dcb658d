/* test_stability_geometry.c — where shading methods fail, the cases of
 * geometry: the highlight inside one big triangle, the split diagonal, the
 * coarse sphere, zero-length normals, a light on the surface, near- and
 * far-plane cuts, huge, degenerate and sliver triangles.  Scenes come from
 * models/stress/ (stress_fixture.h); the exact cases are built here in
 * window coordinates (view and projection set to identity, so a position is
 * already in clip space with w = 1 and eye space is clip space). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "stress_fixture.h"

/* ---- scenes ---- */

/* The highlight of highlight-in-triangle.scene is centred in one triangle:
 * at the analytic truth's brightest pixel Phong (and `adaptive`, when the
 * library has it) is within 1 LSB of the truth, Gouraud (lit at the
 * corners only) misses at least 90% of the specular term there.  The
 * other methods' values are printed. */
static void test_gouraud_misses_highlight_phong_finds_it(void **state)
{
    stress *st = stress_load("highlight-in-triangle");
    size_t n = (size_t)st->w * (size_t)st->h, i, peak = 0;
    uint8_t *rgb = malloc(3 * n), *mask = malloc(n);
    sl_truth_sample sm;
    int x, y, mode, want, adaptive = sl_shading_parse("adaptive");
    double spec;
    (void)state;
    assert_true(rgb && mask);
    stress_truth(st, SL_TRUTH_ANALYTIC, rgb, mask);
    for (i = 0; i < n; i++)
        if (rgb[3 * i] > rgb[3 * peak])
            peak = i;
    x = (int)(peak % (size_t)st->w);
    y = (int)(peak / (size_t)st->w);
    want = rgb[3 * peak];
    assert_int_equal(sl_truth_pixel(&st->s, SL_TRUTH_ANALYTIC, x, y, &sm, NULL), SL_OK);
    spec = 255.0 * sm.specular[0];
    printf("  peak at (%d,%d): truth %d (specular %.1f);", x, y, want, spec);
    assert_true(spec > 80.0);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        int got;
        stress_render(st, mode);
        got = st->rgb[3 * peak];
        printf(" %s %d", sl_shading_name((sl_shading)mode), got);
        if (mode == SL_SHADE_GOURAUD && !(got <= want - 0.9 * spec))
            fail_msg("gouraud has %d at the highlight, truth %d", got, want);
        if ((mode == SL_SHADE_PHONG || mode == adaptive) && abs(got - want) > 1)
            fail_msg("%s has %d at the highlight, truth %d", sl_shading_name((sl_shading)mode),
                     got, want);
    }
    printf("\n");
    free(rgb);
    free(mask);
    stress_free(st);
}

static int max_diff(const uint8_t *a, const uint8_t *b, size_t n)
{
    size_t i;
    int d = 0;
    for (i = 0; i < n; i++)
        if (abs((int)a[i] - (int)b[i]) > d)
            d = abs((int)a[i] - (int)b[i]);
    return d;
}

/* The same square, lit the same, split along either diagonal: the truth
 * and Phong do not change (within 1 LSB); Gouraud and flat do. */
static void test_split_diagonal_changes_gouraud(void **state)
{
    stress *a = stress_load("quad-split-a"), *b = stress_load("quad-split-b");
    size_t n = 3 * (size_t)a->w * (size_t)a->h;
    uint8_t *ta = malloc(n), *tb = malloc(n), *ma = malloc(n), *mb = malloc(n);
    int mode, d[3];
    (void)state;
    assert_true(ta && tb && ma && mb);
    stress_truth(a, SL_TRUTH_ANALYTIC, ta, ma);
    stress_truth(b, SL_TRUTH_ANALYTIC, tb, mb);
    assert_true(max_diff(ta, tb, n) <= 1);
    for (mode = SL_SHADE_FLAT; mode <= SL_SHADE_PHONG; mode++) {
        stress_render(a, mode);
        stress_render(b, mode);
        assert_memory_equal(a->mask, b->mask, (size_t)a->w * (size_t)a->h);
        d[mode] = max_diff(a->rgb, b->rgb, n);
    }
    printf("  largest change from the other diagonal: flat %d, gouraud %d, phong %d LSB\n",
           d[0], d[1], d[2]);
    assert_true(d[SL_SHADE_PHONG] <= 1);
    assert_true(d[SL_SHADE_GOURAUD] >= 20 && d[SL_SHADE_FLAT] >= 20);
    free(ta);
    free(tb);
    free(ma);
    free(mb);
    stress_free(a);
    stress_free(b);
}

/* 4 x 8 facets: against the mesh truth Phong is exact and Gouraud's error
 * (the Mach bands) is below flat's. */
static void test_coarse_sphere_error_order(void **state)
{
    stress *st = stress_load("mach-bands");
    size_t n = (size_t)st->w * (size_t)st->h;
    uint8_t *rgb = malloc(3 * n), *mask = malloc(n);
    double e[3];
    int mode;
    (void)state;
    assert_true(rgb && mask);
    stress_truth(st, SL_TRUTH_MESH, rgb, mask);
    for (mode = SL_SHADE_FLAT; mode <= SL_SHADE_PHONG; mode++) {
        stress_render(st, mode);
        e[mode] = stress_compare(st, rgb, mask).rmse;
    }
    printf("  rmse against the mesh truth: flat %.2f, gouraud %.2f, phong %.2f\n", e[0], e[1], e[2]);
    assert_true(e[SL_SHADE_PHONG] < 0.1 && e[SL_SHADE_PHONG] < e[SL_SHADE_GOURAUD]);
    assert_true(e[SL_SHADE_GOURAUD] < e[SL_SHADE_FLAT]);
    free(rgb);
    free(mask);
    stress_free(st);
}

/* Covered pixels, and covered pixels whose truth coverage differs. */
static long coverage_mismatch(const stress *st, const uint8_t *mask, long *count)
{
    size_t i, n = (size_t)st->w * (size_t)st->h;
    long bad = 0;
    *count = 0;
    for (i = 0; i < n; i++) {
        *count += st->mask[i];
        bad += (st->mask[i] != 0) != (mask[i] != 0);
    }
    return bad;
}

/* Triangles crossing the near plane (vertices at w = 0, w < 0, w = +-1e-6)
 * and the far plane are cut there and drawn: each method covers what the
 * truth covers, but for at most one row of pixels along the cut edges. */
static void check_cut(const char *name, sl_truth_mode truth, float far)
{
    stress *st = stress_load(name);
    size_t n = (size_t)st->w * (size_t)st->h;
    uint8_t *rgb = malloc(3 * n), *mask = malloc(n);
    long count = 0, bad, uncut;
    int mode;
    assert_true(rgb && mask);
    stress_truth(st, truth, rgb, mask);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        stress_render(st, mode);
        bad = coverage_mismatch(st, mask, &count);
        printf("  %s/%s: %ld covered, %ld differ from the truth, %ld triangles clipped\n", name,
               sl_shading_name((sl_shading)mode), count, bad, st->stats.triangles_clipped);
        assert_true(st->stats.triangles_clipped >= 1);
        assert_true(count > (long)(n / 4) && bad <= st->w);
    }
    if (far > 0.0f) { /* the cut removed something: a farther far plane shows more */
        st->s.camera.zfar = far;
        stress_render(st, SL_SHADE_PHONG);
        coverage_mismatch(st, mask, &uncut);
        assert_true(uncut > count + st->w);
    }
    free(rgb);
    free(mask);
    stress_free(st);
}

static void test_near_and_far_plane_cuts(void **state)
{
    (void)state;
    check_cut("near-plane", SL_TRUTH_ANALYTIC, 0.0f);
    check_cut("near-w-tiny", SL_TRUTH_MESH, 0.0f);
    check_cut("far-plane", SL_TRUTH_ANALYTIC, 100.0f);
}

/* Two triangles 2*10^7 units across: every pixel is covered by every method. */
static void test_huge_triangles_cover_every_pixel(void **state)
{
    stress *st = stress_load("huge-triangles");
    long count;
    int mode;
    (void)state;
    for (mode = 0; mode < sl_shading_count(); mode++) {
        stress_render(st, mode);
        assert_int_equal(coverage_mismatch(st, st->mask, &count), 0);
        assert_int_equal(count, st->w * st->h);
    }
    stress_free(st);
}

/* Zero-area, collinear and duplicate-vertex triangles draw nothing: the
 * image equals the one without them, bit for bit, depth included.  (The
 * collinear one, collinear in decimal but not quite in float, may keep a
 * snapped area of a few 1/256-pixel units and reach the rasterizer; it
 * must still cover no pixel centre.) */
static void test_degenerate_triangles_draw_nothing(void **state)
{
    stress *st = stress_load("degenerate");
    size_t n = (size_t)st->w * (size_t)st->h;
    uint8_t *rgb = malloc(3 * n);
    float *z = malloc(n * sizeof *z);
    sl_object *obj = &st->s.objects[0];
    int mode, ntris = obj->mesh.ntris;
    (void)state;
    assert_true(rgb && z);
    assert_int_equal(obj->kind, SL_OBJ_MESH);
    assert_true(ntris >= 5);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        obj->mesh.ntris = ntris;
        stress_render(st, mode);
        memcpy(rgb, st->rgb, 3 * n);
        memcpy(z, st->z, n * sizeof *z);
        obj->mesh.ntris = 0;
        stress_render(st, mode);
        assert_memory_equal(rgb, st->rgb, 3 * n);
        assert_memory_equal(z, st->z, n * sizeof *z);
    }
    obj->mesh.ntris = ntris;
    free(rgb);
    free(z);
    stress_free(st);
}

/* Pixel centres within d pixels of segment a-b (window coordinates). */
static long centres_near(const double *a, const double *b, double d, int w, int h)
{
    double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
    long k = 0;
    int x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double px = x + 0.5 - a[0], py = y + 0.5 - a[1];
            double t = len2 > 0 ? (px * ex + py * ey) / len2 : 0;
            double qx, qy;
            t = t < 0 ? 0 : t > 1 ? 1 : t;
            qx = px - t * ex;
            qy = py - t * ey;
            k += qx * qx + qy * qy <= d * d;
        }
    return k;
}

/* Slivers 1e-4 pixel wide: snapping moves a corner by at most 1/512 pixel
 * in x and y, so a sliver can cover only pixel centres within 0.01 pixel
 * of its long edge.  The count drawn must not exceed that bound. */
static void test_slivers_cover_at_most_their_line(void **state)
{
    stress *st = stress_load("slivers");
    const sl_mesh *m = &st->s.objects[0].mesh;
    sl_mat4 view = sl_camera_view(&st->s.camera);
    sl_mat4 proj = sl_camera_projection(&st->s.camera, st->w, st->h);
    sl_mat4 vp = sl_mat4_mul(&proj, &view);
    long bound = 0, count;
    int t, c, mode;
    (void)state;
    for (t = 0; t < m->ntris; t++) {
        double win[3][2];
        for (c = 0; c < 3; c++) {
            sl_vec3 p = m->pos[m->tri[3 * t + c]];
            sl_vec4 q = sl_mat4_mul_vec4(&vp, sl_v4(p.x, p.y, p.z, 1.0f));
            win[c][0] = (q.x / q.w + 1.0) * 0.5 * st->w;
            win[c][1] = (1.0 - q.y / q.w) * 0.5 * st->h; /* row 0 at the top */
        }
        bound += centres_near(win[0], win[1], 0.01, st->w, st->h);
    }
    for (mode = 0; mode < sl_shading_count(); mode++) {
        stress_render(st, mode);
        coverage_mismatch(st, st->mask, &count);
        printf("  %s: %ld pixels drawn, bound %ld\n", sl_shading_name((sl_shading)mode), count, bound);
        assert_true(count <= bound);
    }
    stress_free(st);
}

/* ---- exact cases built in window coordinates ---- */

#define WW 16

typedef struct wctx {
    uint8_t rgb[3 * WW * WW];
    float z[WW * WW];
    sl_framebuffer fb;
    sl_renderer r;
} wctx;

static void wctx_init(wctx *c, sl_shading mode, sl_lighting_model model, const sl_light *l,
                      sl_vec3 ambient)
{
    sl_camera cam = sl_camera_canonical();
    sl_render_opts o = sl_render_opts_default();
    o.shading = mode;
    o.lighting = model;
    o.cull_back = 0;
    sl_framebuffer_init(&c->fb, WW, WW, c->rgb, c->z);
    sl_framebuffer_clear(&c->fb, sl_v3(0, 0, 0));
    sl_renderer_init(&c->r, &c->fb, &cam, l, 1, ambient, &o);
    c->r.view = c->r.proj = sl_mat4_identity();
    sl_lighting_prepare(&c->r.env, l, 1, &c->r.view, ambient, c->r.env.form, o.viewer);
    c->r.env.gl_shininess = model == SL_LIGHTING_GL;
}

/* Window (x, y up) to clip space; exact for WW a power of two. */
static sl_vec3 win(float x, float y)
{
    return sl_v3(x * 2.0f / WW - 1.0f, y * 2.0f / WW - 1.0f, 0.0f);
}

static void draw(wctx *c, const sl_vec3 *pos, const sl_vec3 *nrm, int nverts, const uint32_t *tri,
                 int ntris, const sl_material *m)
{
    sl_mesh mesh;
    sl_mat4 id = sl_mat4_identity();
    sl_error err;
    memset(&mesh, 0, sizeof mesh);
    mesh.pos = pos;
    mesh.nrm = nrm;
    mesh.nverts = nverts;
    mesh.tri = tri;
    mesh.ntris = ntris;
    assert_int_equal(sl_draw_mesh(&c->r, &mesh, &id, m, NULL, &err), SL_OK);
}

static const uint8_t *px(const wctx *c, int x, int y) /* y up */
{
    return c->rgb + 3 * ((size_t)(WW - 1 - y) * WW + (size_t)x);
}

static sl_material test_material(void)
{
    sl_material m = sl_material_default();
    m.ke = sl_v3(0.1f, 0.05f, 0.0f);
    m.n = 10.0f;
    return m;
}

/* Ke + Ka*Ig + Ka*Ia in 8 bits, computed here. */
static void ambient8(const sl_material *m, sl_vec3 ig, const sl_light *l, uint8_t out[3])
{
    out[0] = sl_unorm8(m->ke.x + m->ka.x * ig.x + m->ka.x * l->ambient.x);
    out[1] = sl_unorm8(m->ke.y + m->ka.y * ig.y + m->ka.y * l->ambient.y);
    out[2] = sl_unorm8(m->ke.z + m->ka.z * ig.z + m->ka.z * l->ambient.z);
}

/* Vertex normals +x, -x and 0: the interpolated normal is exactly zero on
 * the median x = 4.5, where Phong must give ambient + emission only; GL
 * flat shading takes the last vertex's (zero) normal for the whole face. */
static void test_zero_normal_lights_ambient_and_emission(void **state)
{
    sl_vec3 pos[3], nrm[3] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 0}};
    uint32_t tri[3] = {0, 1, 2};
    sl_light l = sl_light_default();
    sl_material m = test_material();
    sl_vec3 ig = sl_v3(0.1f, 0.1f, 0.1f);
    uint8_t want[3];
    wctx *c = calloc(1, sizeof *c);
    int y, x, on_median = 0;
    (void)state;
    assert_non_null(c);
    pos[0] = win(0.5f, 0.5f);
    pos[1] = win(8.5f, 0.5f);
    pos[2] = win(4.5f, 8.5f);
    l.position = sl_v3(0.5f, -0.5f, 2.0f);
    ambient8(&m, ig, &l, want);
    wctx_init(c, SL_SHADE_PHONG, SL_LIGHTING_TEXTBOOK, &l, ig);
    draw(c, pos, nrm, 3, tri, 1, &m);
    for (y = 0; y < WW; y++)
        if (c->z[(WW - 1 - y) * WW + 4] < 1.0f) {
            assert_memory_equal(px(c, 4, y), want, 3);
            on_median++;
        }
    assert_true(on_median >= 6);
    assert_memory_not_equal(px(c, 3, 2), want, 3); /* N = +x there, lit */
    wctx_init(c, SL_SHADE_FLAT, SL_LIGHTING_GL, &l, ig);
    draw(c, pos, nrm, 3, tri, 1, &m);
    for (y = 0; y < WW; y++)
        for (x = 0; x < WW; x++)
            if (c->z[(WW - 1 - y) * WW + x] < 1.0f)
                assert_memory_equal(px(c, x, y), want, 3);
    free(c);
}

/* A point light exactly at a vertex of a square in the plane z = 0: at
 * that vertex |L| = 0, everywhere else L lies in the plane (N.L = 0), so
 * every method draws ambient + emission only, to the bit. */
static void test_light_at_the_surface_point(void **state)
{
    sl_vec3 pos[4], nrm[4] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    sl_light l = sl_light_default();
    sl_material m = test_material();
    sl_vec3 ig = sl_v3(0.05f, 0.1f, 0.15f);
    uint8_t want[3];
    wctx *c = calloc(1, sizeof *c);
    int mode, x, y, drawn;
    (void)state;
    assert_non_null(c);
    pos[0] = win(2.5f, 2.5f);
    pos[1] = win(13.5f, 2.5f);
    pos[2] = win(13.5f, 13.5f);
    pos[3] = win(2.5f, 13.5f);
    l.position = pos[0];
    ambient8(&m, ig, &l, want);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        wctx_init(c, (sl_shading)mode, SL_LIGHTING_TEXTBOOK, &l, ig);
        draw(c, pos, nrm, 4, tri, 2, &m);
        drawn = 0;
        for (y = 0; y < WW; y++)
            for (x = 0; x < WW; x++)
                if (c->z[(WW - 1 - y) * WW + x] < 1.0f) {
                    assert_memory_equal(px(c, x, y), want, 3);
                    drawn++;
                }
        assert_int_equal(drawn, 11 * 11);
    }
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gouraud_misses_highlight_phong_finds_it),
        cmocka_unit_test(test_split_diagonal_changes_gouraud),
        cmocka_unit_test(test_coarse_sphere_error_order),
        cmocka_unit_test(test_near_and_far_plane_cuts),
        cmocka_unit_test(test_huge_triangles_cover_every_pixel),
        cmocka_unit_test(test_degenerate_triangles_draw_nothing),
        cmocka_unit_test(test_slivers_cover_at_most_their_line),
        cmocka_unit_test(test_zero_normal_lights_ambient_and_emission),
        cmocka_unit_test(test_light_at_the_surface_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
