/* test_truth_mesh.c — the mesh truth (src/reference/truth_mesh.c): a
 * two-triangle square against the analytic plane, UV spheres converging on
 * the analytic sphere, interpolated normals against barycentrics computed
 * here, per-pixel queries against the whole-image render, culling, clip
 * planes, two-sided lighting and per-triangle materials.  The meshes are
 * built here, so these tests do not depend on src/scene/primitives.c. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include "testutil.h"

#include "scanlit/metrics.h"
#include "truth_fixture.h"

/* A mesh made here; the arrays are heap memory freed by mesh_free. */
typedef struct test_mesh {
    sl_vec3 *pos, *nrm;
    uint32_t *tri;
    uint16_t *tmat;
    int nverts, ntris;
} test_mesh;

static void mesh_alloc(test_mesh *m, int nverts, int ntris)
{
    m->nverts = nverts;
    m->ntris = ntris;
    m->pos = calloc((size_t)nverts, sizeof *m->pos);
    m->nrm = calloc((size_t)nverts, sizeof *m->nrm);
    m->tri = calloc((size_t)ntris * 3, sizeof *m->tri);
    m->tmat = calloc((size_t)ntris, sizeof *m->tmat);
    assert_true(m->pos && m->nrm && m->tri && m->tmat);
}

static void mesh_free(test_mesh *m)
{
    free(m->pos);
    free(m->nrm);
    free(m->tri);
    free(m->tmat);
}

static void attach(sl_object *o, const test_mesh *m)
{
    memset(&o->mesh, 0, sizeof o->mesh);
    o->mesh.pos = m->pos;
    o->mesh.nrm = m->nrm;
    o->mesh.nverts = m->nverts;
    o->mesh.tri = m->tri;
    o->mesh.ntris = m->ntris;
}

/* Appends triangle (a,b,c), wound counter-clockwise seen from outside
 * (the side `out` points to). */
static void add_tri(test_mesh *m, int *k, uint32_t a, uint32_t b, uint32_t c, sl_vec3 out)
{
    sl_vec3 n = sl_v3_cross(sl_v3_sub(m->pos[b], m->pos[a]), sl_v3_sub(m->pos[c], m->pos[a]));
    uint32_t *t = m->tri + 3 * (*k)++;
    t[0] = a;
    t[1] = sl_v3_dot(n, out) >= 0.0f ? b : c;
    t[2] = sl_v3_dot(n, out) >= 0.0f ? c : b;
}

/* UV sphere, radius r: `stacks` rings pole to pole, 2*stacks slices. */
static void uv_sphere(test_mesh *m, float r, int stacks)
{
    int slices = 2 * stacks, i, j, k = 0, south = 1 + (stacks - 1) * slices;
    mesh_alloc(m, south + 1, 2 * slices * (stacks - 1));
    m->pos[0] = sl_v3(0, r, 0);
    m->pos[south] = sl_v3(0, -r, 0);
    for (i = 1; i < stacks; i++)
        for (j = 0; j < slices; j++) {
            double ph = PI * i / stacks, th = 2.0 * PI * j / slices;
            m->pos[1 + (i - 1) * slices + j] =
                sl_v3((float)(r * sin(ph) * cos(th)), (float)(r * cos(ph)), (float)(-r * sin(ph) * sin(th)));
        }
    for (i = 0; i < m->nverts; i++)
        m->nrm[i] = sl_v3_scale(m->pos[i], 1.0f / r);
    for (j = 0; j < slices; j++) {
        uint32_t j1 = (uint32_t)((j + 1) % slices), a = (uint32_t)j;
        add_tri(m, &k, 0, 1 + a, 1 + j1, m->pos[1 + a]);
        for (i = 1; i + 1 < stacks; i++) {
            uint32_t r0 = (uint32_t)(1 + (i - 1) * slices), r1 = r0 + (uint32_t)slices;
            add_tri(m, &k, r0 + a, r1 + a, r1 + j1, m->pos[r1 + a]);
            add_tri(m, &k, r0 + a, r1 + j1, r0 + j1, m->pos[r0 + a]);
        }
        add_tri(m, &k, (uint32_t)south, (uint32_t)(south - slices) + a,
                (uint32_t)(south - slices) + j1, m->pos[south - slices + (int)a]);
    }
    assert_int_equal(k, m->ntris);
}

/* Square of side `size` in xz facing +y, two triangles. */
static void quad(test_mesh *m, float size)
{
    float h = 0.5f * size;
    int i, k = 0;
    mesh_alloc(m, 4, 2);
    m->pos[0] = sl_v3(-h, 0, -h);
    m->pos[1] = sl_v3(-h, 0, h);
    m->pos[2] = sl_v3(h, 0, h);
    m->pos[3] = sl_v3(h, 0, -h);
    for (i = 0; i < 4; i++)
        m->nrm[i] = sl_v3(0, 1, 0);
    add_tri(m, &k, 0, 1, 2, sl_v3(0, 1, 0));
    add_tri(m, &k, 0, 2, 3, sl_v3(0, 1, 0));
}

static void compare(fixture *f, sl_metrics *m)
{
    assert_int_equal(sl_metrics_compute(IMG_W, IMG_W, f->rgb, f->mask, f->rgb2, f->mask2, NULL, m, NULL),
                     SL_OK);
}

/* A tilted square: the two-triangle mesh truth is the analytic plane. */
static void test_quad_equals_plane(void **state)
{
    fixture *f = canonical();
    test_mesh q;
    sl_metrics m;
    int i;
    (void)state;
    f->obj[0].kind = SL_OBJ_PLANE;
    f->obj[0].size = 3.0f;
    f->obj[0].model = rot_x(30.0);
    f->obj[0].model.m[13] = -0.5f;
    quad(&q, 3.0f);
    attach(&f->obj[0], &q);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb2, f->mask2, NULL), SL_OK);
    compare(f, &m);
    assert_true(m.covered_both > 50000);
    assert_true(m.coverage_mismatch <= 2);
    assert_true(m.max_abs <= 1);
    assert_true(m.exact_pct > 99.99);
    for (i = 0; i < 50; i++) {
        sl_truth_sample sa, sm;
        int x = 40 + 9 * i, y = 200 + 6 * i;
        assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_ANALYTIC, x, y, &sa, NULL), SL_OK);
        assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, x, y, &sm, NULL), SL_OK);
        assert_int_equal(sa.hit, sm.hit);
        if (!sa.hit)
            continue;
        assert_near(sm.depth, sa.depth, 1e-12);
        assert_near(sm.color[0], sa.color[0], 1e-9);
        assert_near(sm.N[1], sa.N[1], 1e-12);
        assert_near(sm.bary[0] + sm.bary[1] + sm.bary[2], 1.0, 1e-12);
        assert_true(sm.triangle == 0 || sm.triangle == 1);
    }
    mesh_free(&q);
    free(f);
}

/* Finer UV spheres come closer to the analytic sphere, in colour and in
 * coverage. */
static void test_sphere_convergence(void **state)
{
    fixture *f = canonical();
    double last_rmse = 1e9;
    long last_mis = 1L << 30;
    int stacks;
    (void)state;
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    for (stacks = 8; stacks <= 64; stacks *= 2) {
        test_mesh s;
        sl_metrics m;
        sl_truth_sample sm;
        uv_sphere(&s, 1.0f, stacks);
        attach(&f->obj[0], &s);
        assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb2, f->mask2, NULL), SL_OK);
        compare(f, &m);
        assert_true(m.rmse < last_rmse);
        assert_true(m.coverage_mismatch <= last_mis);
        /* the centre hit lies inside the sphere, by at most the sag 1 - cos(pi/stacks) */
        assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 256, 256, &sm, NULL), SL_OK);
        assert_true(sm.depth >= 2.0 - 1e-12 && sm.depth <= 2.0 + (1.0 - cos(PI / stacks)) + 1e-6);
        last_rmse = m.rmse;
        last_mis = m.coverage_mismatch;
        mesh_free(&s);
    }
    assert_true(last_rmse < 0.5);
    assert_true(last_mis < 600);
    free(f);
}

/* One triangle with three different normals: the hit is the ray's point
 * on the triangle's plane, its barycentrics the sub-triangle areas, and N
 * the normalised blend of the (normalised) vertex normals. */
static void test_interpolated_normal(void **state)
{
    fixture *f = canonical();
    test_mesh t;
    sl_truth_sample sm;
    double th = tan((double)f->s.camera.fovy_degrees * PI / 360.0);
    double d[3], P[3], A[3][3], Nv[3][3], n[3], e1[3], e2[3], w[3], N[3], len;
    int k, j;
    (void)state;
    mesh_alloc(&t, 3, 1);
    t.pos[0] = sl_v3(-1.0f, -1.0f, 0.0f);
    t.pos[1] = sl_v3(1.0f, -0.5f, 0.25f);
    t.pos[2] = sl_v3(0.0f, 1.0f, -0.5f);
    t.nrm[0] = sl_v3(0.6f, 0.0f, 0.8f);
    t.nrm[1] = sl_v3(0.0f, 0.0f, 1.0f);
    t.nrm[2] = sl_v3(-0.48f, 0.6f, 0.64f);
    t.tri[0] = 0; t.tri[1] = 1; t.tri[2] = 2;
    f->obj[0].kind = SL_OBJ_MESH;
    attach(&f->obj[0], &t);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 240, 270, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_int_equal(sm.back, 0);
    assert_int_equal(sm.triangle, 0);
    d[0] = (2.0 * 240.5 / IMG_W - 1.0) * th;
    d[1] = (2.0 * (IMG_W - 270.5) / IMG_W - 1.0) * th;
    d[2] = -1.0;
    for (j = 0; j < 3; j++) {
        v3d(t.pos[j], A[j]);
        v3d(t.nrm[j], Nv[j]);
        len = sqrt(dot3(Nv[j], Nv[j]));
        for (k = 0; k < 3; k++)
            Nv[j][k] /= len;
    }
    for (k = 0; k < 3; k++) {
        assert_near(sm.P[k], sm.depth * d[k], 1e-12);
        P[k] = sm.P[k] + (k == 2 ? 3.0 : 0.0); /* world = eye + (0,0,3) */
        e1[k] = A[1][k] - A[0][k];
        e2[k] = A[2][k] - A[0][k];
    }
    cross3(e1, e2, n);
    assert_near(dot3(n, P) - dot3(n, A[0]), 0.0, 1e-12); /* on the plane */
    for (j = 0; j < 3; j++) {
        double u[3], v[3], c[3];
        for (k = 0; k < 3; k++) {
            u[k] = A[(j + 1) % 3][k] - P[k];
            v[k] = A[(j + 2) % 3][k] - P[k];
        }
        cross3(u, v, c);
        w[j] = dot3(c, n) / dot3(n, n);
        assert_true(w[j] > 0.05); /* well inside */
        assert_near(sm.bary[j], w[j], 1e-12);
    }
    for (k = 0; k < 3; k++)
        N[k] = w[0] * Nv[0][k] + w[1] * Nv[1][k] + w[2] * Nv[2][k];
    len = sqrt(dot3(N, N));
    assert_true(len < 0.99); /* the blend is shorter than unit: normalising matters */
    for (k = 0; k < 3; k++)
        assert_near(sm.N[k], N[k] / len, 1e-12);
    mesh_free(&t);
    free(f);
}

/* sl_truth_pixel (every triangle) and sl_truth_render (tile lists) agree,
 * with culling on and off (off: the far side is hidden by depth alone). */
static void test_pixel_matches_render(void **state)
{
    fixture *f = canonical();
    test_mesh s;
    int x, y, pass, checked = 0;
    (void)state;
    uv_sphere(&s, 1.0f, 12);
    attach(&f->obj[0], &s);
    f->obj[0].model.m[0] = 1.3f; /* squashed and turned, off centre */
    f->obj[0].model.m[1] = 0.4f;
    f->obj[0].model.m[12] = 0.3f;
    for (pass = 0; pass < 2; pass++) {
        f->s.opts.cull_back = !pass;
        assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb, f->mask, NULL), SL_OK);
        for (y = 3; y < IMG_W; y += 11)
            for (x = 5; x < IMG_W; x += 7) {
                sl_truth_sample sm;
                assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, x, y, &sm, NULL), SL_OK);
                assert_int_equal(sm.hit, f->mask[y * IMG_W + x]);
                assert_memory_equal(sm.rgb, f->rgb + 3 * (y * IMG_W + x), 3);
                assert_int_equal(sm.back, 0);
                checked += sm.hit;
            }
    }
    assert_true(checked > 1000);
    mesh_free(&s);
    free(f);
}

/* A sphere cut by the near plane: its inside shows only without culling;
 * one past the far plane does not show. */
static void test_clip_and_cull(void **state)
{
    fixture *f = canonical();
    test_mesh s;
    sl_truth_sample sm;
    (void)state;
    uv_sphere(&s, 0.5f, 16);
    attach(&f->obj[0], &s);
    f->obj[0].model.m[14] = 2.0f;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb, f->mask, NULL), SL_OK);
    assert_int_equal(f->mask[256 * IMG_W + 256], 0);
    f->s.opts.cull_back = 0;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 1);
    assert_int_equal(sm.back, 1);
    assert_true(sm.depth > 1.49 && sm.depth < 1.5 + 1e-3);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb, f->mask, NULL), SL_OK);
    assert_int_equal(f->mask[256 * IMG_W + 256], 1);
    assert_memory_equal(f->rgb + 3 * (256 * IMG_W + 256), sm.rgb, 3);
    f->obj[0].model.m[14] = -7.7f;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 256, 256, &sm, NULL), SL_OK);
    assert_int_equal(sm.hit, 0);
    mesh_free(&s);
    free(f);
}

/* The square seen from below: the mesh truth treats its back exactly as
 * the analytic truth does. */
static void test_two_sided(void **state)
{
    fixture *f = canonical();
    test_mesh q;
    int mode, two;
    (void)state;
    quad(&q, 2.0f);
    f->obj[0].kind = SL_OBJ_PLANE;
    f->obj[0].size = 2.0f;
    f->obj[0].back_material = 1;
    attach(&f->obj[0], &q);
    f->mat[1] = f->mat[0];
    f->mat[1].kd = sl_v3(0.8f, 0.0f, 0.0f);
    f->s.nmaterials = 2;
    f->s.camera.eye = sl_v3(0.0f, -2.0f, 2.0f);
    f->s.lights[0].position = sl_v3(0.0f, -2.0f, 0.0f);
    f->s.opts.cull_back = 0;
    for (two = 0; two < 2; two++) {
        sl_truth_sample s[2];
        f->s.opts.two_sided = two;
        for (mode = 0; mode < 2; mode++) {
            assert_int_equal(sl_truth_pixel(&f->s, mode ? SL_TRUTH_MESH : SL_TRUTH_ANALYTIC, 300, 240,
                                            &s[mode], NULL), SL_OK);
            assert_int_equal(s[mode].hit, 1);
            assert_int_equal(s[mode].back, 1);
            assert_int_equal(s[mode].two_sided_back, two);
            assert_ptr_equal(s[mode].material, &f->mat[two]);
        }
        assert_near(s[1].color[0], s[0].color[0], 1e-9);
        assert_near(s[1].color[1], s[0].color[1], 1e-9);
        assert_near(s[1].N[1], s[0].N[1], 1e-12);
    }
    mesh_free(&q);
    free(f);
}

/* Object material -1: each triangle's own; an object material overrides. */
static void test_triangle_materials(void **state)
{
    fixture *f = canonical();
    test_mesh q;
    sl_material own[2];
    sl_truth_sample a, b;
    (void)state;
    quad(&q, 2.0f);
    f->obj[0].kind = SL_OBJ_MESH;
    attach(&f->obj[0], &q);
    memset(own, 0, sizeof own);
    own[0].ke = sl_v3(1.0f, 0.0f, 0.0f);
    own[1].ke = sl_v3(0.0f, 0.0f, 1.0f);
    q.tmat[0] = 0;
    q.tmat[1] = 1;
    f->obj[0].mesh.tri_material = q.tmat;
    f->obj[0].mesh.materials = own;
    f->obj[0].mesh.nmaterials = 2;
    f->obj[0].material = -1;
    f->obj[0].model.m[13] = -0.5f;
    /* triangle 0 (x < z side) is left of the diagonal, seen from +z */
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 150, 370, &a, NULL), SL_OK);
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 360, 330, &b, NULL), SL_OK);
    assert_true(a.hit && b.hit && a.triangle != b.triangle);
    assert_ptr_equal(a.material, &own[a.triangle]);
    assert_ptr_equal(b.material, &own[b.triangle]);
    assert_true(a.rgb[a.triangle ? 2 : 0] == 255 && a.rgb[1] == 0);
    f->obj[0].material = 0;
    assert_int_equal(sl_truth_pixel(&f->s, SL_TRUTH_MESH, 150, 370, &a, NULL), SL_OK);
    assert_ptr_equal(a.material, &f->mat[0]);
    mesh_free(&q);
    free(f);
}

static void test_mesh_errors(void **state)
{
    fixture *f = canonical();
    test_mesh q;
    sl_error err;
    (void)state;
    quad(&q, 2.0f);
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_MESH, &err), 0); /* not built */
    attach(&f->obj[0], &q);
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_MESH, &err), 1);
    q.tri[4] = 4; /* out of range */
    assert_int_equal(sl_truth_available(&f->s, SL_TRUTH_MESH, &err), 0);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb, NULL, &err), SL_FAIL);
    assert_non_null(strstr(err.msg, "mesh"));
    q.tri[4] = 2;
    f->obj[0].mesh.ntris = 0; /* an empty mesh draws nothing */
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb, f->mask, &err), SL_OK);
    assert_int_equal(f->mask[256 * IMG_W + 256], 0);
    mesh_free(&q);
    free(f);
}

/* Where the tessellation error is: on the canonical sphere at 64 stacks
 * (the mesh `scanlit bench --tess 64` draws), the mesh truth against the
 * analytic truth, pixel by pixel, binned by the pixel's distance from the
 * disc's centre.  The flat triangles lie inside the sphere by the sag, and
 * the ray meets them short of the surface by the sag over the cosine of
 * its angle to the normal: the normal error grows without bound towards
 * the silhouette.  The outer rim (beyond 0.85 of the radius) holds under a
 * third of the pixels and over half of the squared error; an inner pixel
 * (within half the radius) is off by a fraction of a rim pixel's error. */
static void test_error_is_at_the_rim(void **state)
{
    fixture *f = canonical();
    sl_error err;
    double R = 0.5 * IMG_W * tan(asin(1.0 / 3.0)) / tan_half(&f->s); /* silhouette, px */
    double se_all = 0.0, se_rim = 0.0, se_inner = 0.0;
    long n_all = 0, n_rim = 0, n_inner = 0;
    int i;
    (void)state;
    f->s.width = IMG_W;
    f->s.height = IMG_H;
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_ANALYTIC, f->rgb, f->mask, NULL), SL_OK);
    assert_int_equal(sl_mesh_sphere(&f->obj[0].mesh, 1.0f, 64, 128, &err), SL_OK);
    assert_int_equal(sl_truth_render(&f->s, SL_TRUTH_MESH, f->rgb2, f->mask2, NULL), SL_OK);
    for (i = 0; i < IMG_W * IMG_H; i++) {
        double dx = i % IMG_W + 0.5 - 0.5 * IMG_W, dy = i / IMG_W + 0.5 - 0.5 * IMG_H;
        double r = sqrt(dx * dx + dy * dy) / R, se = 0.0;
        int c;
        if (!f->mask[i] || !f->mask2[i])
            continue;
        for (c = 0; c < 3; c++) {
            double d = (double)f->rgb[3 * i + c] - (double)f->rgb2[3 * i + c];
            se += d * d;
        }
        se_all += se;
        n_all++;
        if (r > 0.85) {
            se_rim += se;
            n_rim++;
        } else if (r < 0.5) {
            se_inner += se;
            n_inner++;
        }
    }
    printf("  stacks 64: rmse %.4f; rim (r > 0.85 R) %.1f%% of the pixels, %.1f%% of the squared "
           "error; mean squared error rim %.4f, inner (r < 0.5 R) %.4f\n",
           sqrt(se_all / (3.0 * (double)n_all)), 100.0 * (double)n_rim / (double)n_all,
           100.0 * se_rim / se_all, se_rim / (3.0 * (double)n_rim),
           se_inner / (3.0 * (double)n_inner));
    assert_true(n_all > 90000 && n_inner > 20000);
    assert_true(se_all > 0.0);
    assert_true((double)n_rim < 0.30 * (double)n_all);
    assert_true(se_rim > 0.5 * se_all);
    assert_true(se_inner / (double)n_inner < 0.2 * se_rim / (double)n_rim);
    sl_mesh_release(&f->obj[0].mesh);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quad_equals_plane),
        cmocka_unit_test(test_sphere_convergence),
        cmocka_unit_test(test_interpolated_normal),
        cmocka_unit_test(test_pixel_matches_render),
        cmocka_unit_test(test_clip_and_cull),
        cmocka_unit_test(test_two_sided),
        cmocka_unit_test(test_triangle_materials),
        cmocka_unit_test(test_mesh_errors),
        cmocka_unit_test(test_error_is_at_the_rim),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
