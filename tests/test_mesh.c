/* test_mesh.c — the procedural shapes of src/scene/primitives.c: counts, unit and
 * outward normals, counter-clockwise winding, closedness (each edge used
 * once in each direction), bounds, volume, argument checks, and the
 * screen-space tessellation rule. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/mesh.h"
#include "testutil.h"

static sl_vec3 vpos(const sl_mesh *m, int t, int k) { return m->pos[m->tri[3 * t + k]]; }
static sl_vec3 vnrm(const sl_mesh *m, int t, int k) { return m->nrm[m->tri[3 * t + k]]; }

/* (b - a) x (c - a): twice the area, along the front-facing normal. */
static sl_vec3 face_cross(const sl_mesh *m, int t)
{
    sl_vec3 a = vpos(m, t, 0);
    return sl_v3_cross(sl_v3_sub(vpos(m, t, 1), a), sl_v3_sub(vpos(m, t, 2), a));
}

static void check_indices_and_units(const sl_mesh *m)
{
    int i;
    assert_true(m->owned);
    assert_non_null(m->pos);
    assert_non_null(m->nrm);
    assert_non_null(m->tri);
    for (i = 0; i < 3 * m->ntris; i++)
        assert_true(m->tri[i] < (uint32_t)m->nverts);
    for (i = 0; i < m->nverts; i++)
        assert_true(fabsf(sl_v3_length(m->nrm[i]) - 1.0f) < 2e-6f);
}

/* Signed volume by the divergence theorem: sum a . (b x c) / 6. */
static double volume(const sl_mesh *m)
{
    double v = 0.0;
    int t;
    for (t = 0; t < m->ntris; t++) {
        sl_vec3 a = vpos(m, t, 0), b = vpos(m, t, 1), c = vpos(m, t, 2);
        v += (double)sl_v3_dot(a, sl_v3_cross(b, c)) / 6.0;
    }
    return v;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Vertex i's position class: the first vertex with the same position. */
static uint32_t weld_of(const sl_mesh *m, uint32_t i)
{
    uint32_t j;
    for (j = 0; j < i; j++)
        if (memcmp(&m->pos[j], &m->pos[i], sizeof m->pos[i]) == 0)
            return j;
    return i;
}

/* Number of directed edges (by welded position) that do not occur exactly
 * once while their reverse also occurs exactly once. */
static int closedness_defects(const sl_mesh *m, int weld)
{
    size_t n = 3 * (size_t)m->ntris, i;
    uint64_t *e = malloc(n * sizeof *e);
    uint32_t *w = malloc((size_t)m->nverts * sizeof *w);
    int bad = 0;
    assert_non_null(e);
    assert_non_null(w);
    for (i = 0; i < (size_t)m->nverts; i++)
        w[i] = weld ? weld_of(m, (uint32_t)i) : (uint32_t)i;
    for (i = 0; i < n; i++) {
        uint32_t a = w[m->tri[i]], b = w[m->tri[i - i % 3 + (i % 3 + 1) % 3]];
        e[i] = ((uint64_t)a << 32) | b;
    }
    qsort(e, n, sizeof *e, cmp_u64);
    for (i = 0; i < n; i++) {
        uint64_t rev = (e[i] << 32) | (e[i] >> 32);
        uint64_t *r = bsearch(&rev, e, n, sizeof *e, cmp_u64);
        int dup = (i > 0 && e[i - 1] == e[i]) || (i + 1 < n && e[i + 1] == e[i]);
        int rdup = r && ((r > e && r[-1] == rev) || (r + 1 < e + n && r[1] == rev));
        if (dup || !r || rdup || (e[i] >> 32) == (e[i] & 0xffffffffu))
            bad++;
    }
    free(e);
    free(w);
    return bad;
}

static void test_sphere_counts(void **state)
{
    static const int cases[][2] = {{2, 3}, {2, 8}, {3, 4}, {8, 16}, {16, 32}, {33, 7}};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sl_mesh m;
        sl_error err;
        int st = cases[i][0], sl = cases[i][1];
        assert_int_equal(sl_mesh_sphere(&m, 1.5f, st, sl, &err), SL_OK);
        assert_int_equal(m.ntris, 2 * sl * (st - 1));
        assert_int_equal(m.nverts, 2 + sl * (st - 1));
        assert_null(m.tri_material);
        assert_null(m.materials);
        check_indices_and_units(&m);
        sl_mesh_release(&m);
    }
}

static void test_sphere_geometry(void **state)
{
    sl_mesh m;
    sl_error err;
    const float r = 2.5f;
    int i, t;
    double v, exact = 4.0 / 3.0 * SL_PI * r * r * r;
    (void)state;
    assert_int_equal(sl_mesh_sphere(&m, r, 12, 24, &err), SL_OK);
    for (i = 0; i < m.nverts; i++) {
        sl_vec3 d = sl_v3_sub(sl_v3_scale(m.pos[i], 1.0f / r), m.nrm[i]);
        assert_true(sl_v3_length(d) < 1e-6f);            /* normal = position / radius */
        assert_true(fabsf(sl_v3_length(m.pos[i]) - r) < 1e-5f);
    }
    for (t = 0; t < m.ntris; t++) {
        sl_vec3 n = face_cross(&m, t), c = sl_v3_add(sl_v3_add(vpos(&m, t, 0), vpos(&m, t, 1)),
                                                     vpos(&m, t, 2));
        assert_true(sl_v3_length(n) > 1e-4f);           /* no degenerate pole triangles */
        assert_true(sl_v3_dot(n, c) > 0.0f);             /* CCW seen from outside */
        for (i = 0; i < 3; i++)
            assert_true(sl_v3_dot(n, vnrm(&m, t, i)) > 0.0f);
    }
    assert_int_equal(closedness_defects(&m, 0), 0);
    assert_int_equal(closedness_defects(&m, 1), 0); /* no duplicated seam vertices */
    v = volume(&m);
    assert_true(v > 0.9 * exact && v < exact);        /* inscribed polyhedron */
    /* the poles and the equator are where a UV sphere puts them */
    assert_true(fabsf(m.pos[0].y - r) < 1e-6f);
    assert_true(fabsf(m.pos[m.nverts - 1].y + r) < 1e-6f);
    sl_mesh_release(&m);
}

static void test_sphere_volume_converges(void **state)
{
    sl_mesh a, b;
    sl_error err;
    double exact = 4.0 / 3.0 * SL_PI;
    (void)state;
    assert_int_equal(sl_mesh_sphere(&a, 1.0f, 8, 16, &err), SL_OK);
    assert_int_equal(sl_mesh_sphere(&b, 1.0f, 64, 128, &err), SL_OK);
    assert_true(exact - volume(&b) < 0.25 * (exact - volume(&a)));
    assert_true(exact - volume(&b) > 0.0);
    sl_mesh_release(&a);
    sl_mesh_release(&b);
}

static void test_torus(void **state)
{
    sl_mesh m;
    sl_error err;
    const float R = 1.0f, r = 0.25f;
    int i, t;
    double exact = 2.0 * SL_PI * SL_PI * R * r * r, v;
    (void)state;
    assert_int_equal(sl_mesh_torus(&m, R, r, 48, 24, &err), SL_OK);
    assert_int_equal(m.ntris, 2 * 48 * 24);
    assert_int_equal(m.nverts, 48 * 24);
    check_indices_and_units(&m);
    for (i = 0; i < m.nverts; i++) {
        sl_vec3 p = m.pos[i], ring = sl_v3_scale(sl_v3_normalize(sl_v3(p.x, 0, p.z)), R);
        sl_vec3 radial = sl_v3_sub(p, ring);
        assert_true(fabsf(sl_v3_length(radial) - r) < 1e-5f);
        assert_true(sl_v3_length(sl_v3_sub(sl_v3_scale(radial, 1.0f / r), m.nrm[i])) < 1e-5f);
        assert_true(fabsf(p.y) <= r + 1e-6f);
    }
    for (t = 0; t < m.ntris; t++) {
        sl_vec3 n = face_cross(&m, t);
        assert_true(sl_v3_length(n) > 0.0f);
        for (i = 0; i < 3; i++)
            assert_true(sl_v3_dot(n, vnrm(&m, t, i)) > 0.0f);
    }
    assert_int_equal(closedness_defects(&m, 1), 0);
    v = volume(&m);
    assert_true(v > 0.95 * exact && v < 1.0 * exact);
    sl_mesh_release(&m);
}

static void test_plane(void **state)
{
    sl_mesh m;
    sl_error err;
    const float s = 3.0f;
    int i, t, d = 5;
    double area = 0.0;
    (void)state;
    assert_int_equal(sl_mesh_plane(&m, s, d, &err), SL_OK);
    assert_int_equal(m.nverts, (d + 1) * (d + 1));
    assert_int_equal(m.ntris, 2 * d * d);
    check_indices_and_units(&m);
    for (i = 0; i < m.nverts; i++) {
        assert_true(m.pos[i].y == 0.0f);
        assert_true(fabsf(m.pos[i].x) <= 0.5f * s + 1e-6f && fabsf(m.pos[i].z) <= 0.5f * s + 1e-6f);
        assert_true(m.nrm[i].x == 0.0f && m.nrm[i].y == 1.0f && m.nrm[i].z == 0.0f);
    }
    for (t = 0; t < m.ntris; t++) {
        sl_vec3 n = face_cross(&m, t);
        assert_true(n.y > 0.0f); /* CCW seen from +y */
        area += 0.5 * n.y;
    }
    assert_true(fabs(area - (double)s * s) < 1e-4);
    /* the corners are at +-s/2 */
    assert_true(m.pos[0].x == -0.5f * s && m.pos[0].z == -0.5f * s);
    assert_true(m.pos[m.nverts - 1].x == 0.5f * s && m.pos[m.nverts - 1].z == 0.5f * s);
    sl_mesh_release(&m);
}

static void test_cube(void **state)
{
    sl_mesh m;
    sl_error err;
    const float s = 2.0f;
    int i, t, axis_count[6] = {0};
    (void)state;
    assert_int_equal(sl_mesh_cube(&m, s, &err), SL_OK);
    assert_int_equal(m.nverts, 24);
    assert_int_equal(m.ntris, 12);
    check_indices_and_units(&m);
    for (i = 0; i < m.nverts; i++) {
        assert_true(fabsf(fabsf(m.pos[i].x) - 1.0f) < 1e-6f);
        assert_true(fabsf(fabsf(m.pos[i].y) - 1.0f) < 1e-6f);
        assert_true(fabsf(fabsf(m.pos[i].z) - 1.0f) < 1e-6f);
        /* the normal is the axis the vertex lies on the face of */
        assert_true(fabsf(sl_v3_dot(m.pos[i], m.nrm[i]) - 0.5f * s) < 1e-6f);
    }
    for (t = 0; t < m.ntris; t++) {
        sl_vec3 n = sl_v3_normalize(face_cross(&m, t));
        int k;
        for (k = 0; k < 3; k++)
            assert_true(sl_v3_length(sl_v3_sub(n, vnrm(&m, t, k))) < 1e-6f);
        k = fabsf(n.x) > 0.5f ? 0 : fabsf(n.y) > 0.5f ? 2 : 4;
        axis_count[k + (sl_v3_dot(n, sl_v3(1, 1, 1)) < 0.0f)]++;
    }
    for (i = 0; i < 6; i++)
        assert_int_equal(axis_count[i], 2); /* two triangles per face, all six faces */
    assert_int_equal(closedness_defects(&m, 1), 0);
    assert_true(fabs(volume(&m) - 8.0) < 1e-5);
    sl_mesh_release(&m);
}

static void expect_fail(int rc, const sl_mesh *m, const sl_error *err, const char *a, const char *b)
{
    assert_int_equal(rc, SL_FAIL);
    assert_int_equal(m->nverts, 0);
    assert_int_equal(m->ntris, 0);
    assert_null(m->pos);
    assert_string_equal(err->file, "");
    assert_int_equal(err->line, 0);
    if (!strstr(err->msg, a) || !strstr(err->msg, b))
        fail_msg("message '%s' lacks '%s' or '%s'", err->msg, a, b);
}

static void test_bad_arguments(void **state)
{
    sl_mesh m;
    sl_error err;
    (void)state;
    expect_fail(sl_mesh_sphere(&m, 0.0f, 8, 16, &err), &m, &err, "sphere", "radius");
    expect_fail(sl_mesh_sphere(&m, -1.0f, 8, 16, &err), &m, &err, "sphere", "radius");
    expect_fail(sl_mesh_sphere(&m, NAN, 8, 16, &err), &m, &err, "sphere", "radius");
    expect_fail(sl_mesh_sphere(&m, INFINITY, 8, 16, &err), &m, &err, "sphere", "radius");
    expect_fail(sl_mesh_sphere(&m, 1.0f, 1, 16, &err), &m, &err, "sphere", "stacks");
    expect_fail(sl_mesh_sphere(&m, 1.0f, -2147483647 - 1, 16, &err), &m, &err, "sphere", "stacks");
    expect_fail(sl_mesh_sphere(&m, 1.0f, SL_MAX_TESS + 1, 16, &err), &m, &err, "sphere", "stacks");
    expect_fail(sl_mesh_sphere(&m, 1.0f, 8, 2, &err), &m, &err, "sphere", "slices");
    expect_fail(sl_mesh_sphere(&m, 1.0f, 8, 2 * SL_MAX_TESS + 1, &err), &m, &err, "sphere", "slices");
    expect_fail(sl_mesh_torus(&m, 1.0f, 0.0f, 8, 8, &err), &m, &err, "torus", "radi");
    expect_fail(sl_mesh_torus(&m, NAN, 0.5f, 8, 8, &err), &m, &err, "torus", "radi");
    expect_fail(sl_mesh_torus(&m, 1.0f, 1.0f, 8, 8, &err), &m, &err, "torus", "smaller");
    expect_fail(sl_mesh_torus(&m, 1.0f, 0.5f, 2, 8, &err), &m, &err, "torus", "rings");
    expect_fail(sl_mesh_torus(&m, 1.0f, 0.5f, 8, 2, &err), &m, &err, "torus", "sides");
    expect_fail(sl_mesh_torus(&m, 1.0f, 0.5f, 2 * SL_MAX_TESS, 2 * SL_MAX_TESS, &err), &m, &err,
                "torus", "triangles");
    expect_fail(sl_mesh_plane(&m, 1.0f, 0, &err), &m, &err, "plane", "divisions");
    expect_fail(sl_mesh_plane(&m, 1.0f, 2147483647, &err), &m, &err, "plane", "divisions");
    expect_fail(sl_mesh_plane(&m, -INFINITY, 4, &err), &m, &err, "plane", "size");
    expect_fail(sl_mesh_cube(&m, NAN, &err), &m, &err, "cube", "size");
    expect_fail(sl_mesh_cube(&m, 0.0f, &err), &m, &err, "cube", "size");
    assert_int_equal(sl_mesh_cube(NULL, 1.0f, &err), SL_FAIL);
    assert_int_equal(sl_mesh_cube(&m, 1.0f, NULL), SL_OK); /* err may be NULL */
    sl_mesh_release(&m);
    assert_int_equal(sl_mesh_sphere(&m, 1.0f, 0, 0, NULL), SL_FAIL);
}

static void test_tess_canonical(void **state)
{
    (void)state;
    /* The canonical unit sphere seen from distance 3 with tan(fovy/2) = 0.5
     * in a 512-pixel-high image: its silhouette subtends asin(1/3), so its
     * radius on screen is tan(asin(1/3)) / 0.5 * 256 = 512 / sqrt(8)
     * = 181.02 px.  acos(1 - 0.5/181.02) = 0.074342, pi / 0.074342 = 42.26,
     * up to 43, up to even: 44 slices. */
    assert_int_equal(sl_tess_slices_for_radius(181.02f), 44);
    assert_int_equal(sl_tess_slices_for_radius(181.0f), 44);
}

static void test_tess_rule(void **state)
{
    float r;
    int prev = 0;
    (void)state;
    for (r = 0.6f; r < 1e8f; r *= 1.01f) {
        int n = sl_tess_slices_for_radius(r);
        assert_true(n >= 8 && n <= 2 * SL_MAX_TESS && n % 2 == 0 && n >= prev);
        prev = n;
        if (n < 2 * SL_MAX_TESS) /* within half a pixel */
            assert_true((double)r * (1.0 - cos(SL_PI / n)) <= 0.5 + 1e-9);
        if (n > 8 && n < 2 * SL_MAX_TESS) /* and the smallest even count that is */
            assert_true((double)r * (1.0 - cos(SL_PI / (n - 2))) > 0.5);
    }
}

static void test_tess_edges(void **state)
{
    (void)state;
    assert_int_equal(sl_tess_slices_for_radius(0.5f), 8);
    assert_int_equal(sl_tess_slices_for_radius(0.1f), 8);
    assert_int_equal(sl_tess_slices_for_radius(0.0f), 8);
    assert_int_equal(sl_tess_slices_for_radius(-5.0f), 8);
    assert_int_equal(sl_tess_slices_for_radius(NAN), 8);
    assert_int_equal(sl_tess_slices_for_radius(-INFINITY), 8);
    assert_int_equal(sl_tess_slices_for_radius(INFINITY), 2 * SL_MAX_TESS);
    assert_int_equal(sl_tess_slices_for_radius(3e38f), 2 * SL_MAX_TESS);
    assert_int_equal(sl_tess_slices_for_radius(1e7f), 2 * SL_MAX_TESS);
    assert_int_equal(sl_tess_slices_for_radius(2.5e6f), 2 * SL_MAX_TESS);
    assert_int_equal(sl_tess_slices_for_radius(2.0f), 8);
    /* r = 1000: pi / acos(0.9995) = 99.34 -> 100 */
    assert_int_equal(sl_tess_slices_for_radius(1000.0f), 100);
}

static void test_release(void **state)
{
    static const sl_vec3 p[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    static const uint32_t tri[3] = {0, 1, 2};
    sl_mesh m;
    sl_error err;
    (void)state;
    sl_mesh_release(NULL);
    memset(&m, 0, sizeof m);
    m.pos = p;
    m.nrm = p;
    m.tri = tri;
    m.nverts = 3;
    m.ntris = 1;
    sl_mesh_release(&m); /* not owned: nothing freed, the struct cleared */
    assert_null(m.pos);
    assert_int_equal(m.ntris, 0);
    assert_int_equal(sl_mesh_sphere(&m, 1.0f, 4, 8, &err), SL_OK);
    sl_mesh_release(&m);
    assert_null(m.pos);
    assert_int_equal(m.owned, 0);
    sl_mesh_release(&m); /* twice is harmless */
}

/* The shading rule, worked out here: S = Kd*IL + Ks*Is*sqrt(n)((n-1)/n)^((n-1)/2),
 * theta = sqrt(8 * (0.5/255) / S), slices = ceil(2 pi / theta), made even. */
static void test_tess_for_shading(void **state)
{
    double S = 0.8 + sqrt(50.0) * pow(49.0 / 50.0, 24.5), theta = sqrt(8.0 * (0.5 / 255.0) / S);
    int want = (int)ceil(2.0 * SL_PI / theta);
    (void)state;
    want += want & 1;
    assert_int_equal(sl_tess_slices_for_shading(50.0f, 1.0f, 0.8f, 181.0f), want);
    assert_true(want > 100 && want < 130);
    /* sharper highlights need more, dimmer ones fewer */
    assert_true(sl_tess_slices_for_shading(128.0f, 1.0f, 0.8f, 181.0f) > want);
    assert_true(sl_tess_slices_for_shading(50.0f, 0.1f, 0.8f, 181.0f) < want);
    /* no light, no need; never finer than a slice every two silhouette pixels */
    assert_int_equal(sl_tess_slices_for_shading(50.0f, 0.0f, 0.0f, 181.0f), 8);
    assert_true(sl_tess_slices_for_shading(1e6f, 1.0f, 0.8f, 50.0f) <= (int)ceil(SL_PI * 50.0) + 1);
    assert_int_equal(sl_tess_slices_for_shading(NAN, 1.0f, 0.8f, 181.0f) % 2, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_counts),
        cmocka_unit_test(test_sphere_geometry),
        cmocka_unit_test(test_sphere_volume_converges),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_plane),
        cmocka_unit_test(test_cube),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_tess_canonical),
        cmocka_unit_test(test_tess_rule),
        cmocka_unit_test(test_tess_edges),
        cmocka_unit_test(test_release),
        cmocka_unit_test(test_tess_for_shading),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
