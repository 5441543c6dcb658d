/* test_cones.c — groups of eight back faces culled whole (sl_mesh.cones,
 * src/core/cones.c) change no byte and no count, and do cull.
 *
 *  - Soundness, over seeded random meshes (UV spheres and tori of random
 *    tessellation, spheres with perturbed vertices and slivers, clustered
 *    triangle soups with degenerate triangles) and random views (eyes from
 *    just off the surface to far away, the mesh across the near plane or
 *    the frame's edge, fields of view from 10 to 150 degrees, odd frame
 *    sizes, model matrices rotated, scaled unevenly and mirrored): every
 *    group the cones mark culled has all eight triangles culled by the
 *    exact test, on the scalar vertex stage's snapped positions.
 *  - Identity: the same draws with and without cones give the same bytes
 *    and the same counts, flat, Gouraud and Phong, on one thread and on
 *    two (the bands' cull skips the groups too; AVX2; elsewhere the cones
 *    are never used, and the test says so).
 *  - Effect: on the canonical sphere at 64 stacks most back-facing groups
 *    are culled whole, and their vertices are left out of the vertex stage.
 */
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
#include "draw.h"

#define SOUND_SEEDS 600
#define SAME_SEEDS 120


static sl_vec3 unit(tu_rng *r)
{
    for (;;) {
        double x = tu_uniform(r, -1, 1), y = tu_uniform(r, -1, 1), z = tu_uniform(r, -1, 1), l = x * x + y * y + z * z;
        if (l > 1e-4 && l <= 1.0)
            return sl_v3((float)(x / sqrt(l)), (float)(y / sqrt(l)), (float)(z / sqrt(l)));
    }
}

/* A random mesh (owned): a sphere, a torus, a perturbed sphere with
 * slivers, or a clustered soup. */
static void random_mesh(tu_rng *r, sl_mesh *m)
{
    int kind = tu_below(r, 5);
    if (kind == 0) {
        assert_int_equal(sl_mesh_sphere(m, (float)tu_uniform(r, 0.2, 3), 3 + tu_below(r, 90), 4 + tu_below(r, 180), NULL), SL_OK);
    } else if (kind == 1) {
        assert_int_equal(sl_mesh_torus(m, 1.0f, (float)tu_uniform(r, 0.05, 0.8), 3 + tu_below(r, 120), 3 + tu_below(r, 60), NULL),
                         SL_OK);
    } else if (kind == 2) { /* vertices moved off the sphere, some pinched into slivers */
        sl_vec3 *p;
        int i;
        assert_int_equal(sl_mesh_sphere(m, 1.0f, 4 + tu_below(r, 60), 4 + tu_below(r, 120), NULL), SL_OK);
        p = (sl_vec3 *)(void *)m->pos;
        for (i = 0; i < m->nverts; i++) {
            float k = (float)tu_uniform(r, 0.97, 1.03);
            p[i] = sl_v3_scale(p[i], k);
            if (tu_below(r, 20) == 0 && i > 0) /* next to its neighbour: slivers */
                p[i] = sl_v3_add(p[i - 1], sl_v3_scale(sl_v3_sub(p[i], p[i - 1]), 1e-3f));
        }
    } else { /* groups of triangles spread over a thick patch, facing nearly
              * one way (the cone and the sphere both matter), some
              * degenerate; kind 4 of large triangles, where the margin
              * for snapping is small beside the patch's thickness */
        int n = 8 * (1 + tu_below(r, 200)), i, big = kind == 4;
        sl_vec3 *p = malloc(sizeof *p * (size_t)(3 * n)), *nr = malloc(sizeof *nr * (size_t)(3 * n));
        uint32_t *t = malloc(sizeof *t * (size_t)(3 * n));
        sl_vec3 c = sl_v3(0, 0, 0), N = sl_v3(0, 0, 1), u = N, w = N;
        float spread = 0.1f, tilt = 0.0f;
        assert_non_null(p);
        assert_non_null(nr);
        assert_non_null(t);
        for (i = 0; i < n; i++) {
            sl_vec3 nt, a, b, o;
            float sz = big ? (float)tu_uniform(r, 0.3, 1.0) : (float)tu_uniform(r, 1e-3, 0.2);
            int k;
            if (i % 8 == 0) { /* a new group: its centre, plane and spread */
                c = sl_v3_scale(unit(r), (float)tu_uniform(r, 0, 2));
                N = unit(r);
                u = sl_v3_normalize(sl_v3_cross(N, unit(r)));
                w = sl_v3_cross(N, u);
                spread = big ? (float)tu_uniform(r, 0.2, 1.0) : (float)tu_uniform(r, 0.001, 1.0);
                tilt = big ? (float)tu_uniform(r, 0.0, 0.05) : (float)tu_uniform(r, 0.0, 0.3);
            }
            nt = sl_v3_normalize(sl_v3_add(N, sl_v3_scale(unit(r), tilt * (float)tu_uniform(r, 0, 1))));
            a = sl_v3_normalize(sl_v3_cross(nt, unit(r)));
            b = sl_v3_cross(nt, a);
            o = sl_v3_add(sl_v3_scale(u, spread * (float)tu_uniform(r, -1, 1)), sl_v3_scale(w, spread * (float)tu_uniform(r, -1, 1)));
            if (big) /* a stack of near-parallel triangles, deep along N */
                o = sl_v3_scale(o, 0.05f);
            o = sl_v3_add(o, sl_v3_scale(N, spread * (float)tu_uniform(r, -1, 1))); /* a thick group */
            p[3 * i] = sl_v3_add(c, o);
            p[3 * i + 1] = sl_v3_add(p[3 * i], sl_v3_scale(a, sz));
            p[3 * i + 2] = !big && tu_below(r, 50) == 0 ? p[3 * i + 1]
                                             : sl_v3_add(p[3 * i], sl_v3_scale(sl_v3_add(sl_v3_scale(a, (float)tu_uniform(r, -1, 1)), b),
                                                                               sz * (float)tu_uniform(r, 0.001, 1)));
            for (k = 0; k < 3; k++) {
                nr[3 * i + k] = nt;
                t[3 * i + k] = (uint32_t)(3 * i + k);
            }
        }
        memset(m, 0, sizeof *m);
        m->pos = p;
        m->nrm = nr;
        m->tri = t;
        m->nverts = 3 * n;
        m->ntris = n;
        m->owned = 1;
    }
    assert_int_equal(sl_mesh_add_cones(m), SL_OK);
}

typedef struct view {
    sl_camera cam;
    sl_mat4 model;
    int w, h;
} view;

static void random_view(tu_rng *r, view *v)
{
    sl_vec3 axis = unit(r);
    double d;
    int kind = tu_below(r, 4);
    float sx = (float)tu_uniform(r, 0.3, 2.5), sy = tu_below(r, 3) ? sx : (float)tu_uniform(r, 0.3, 2.5);
    float sz = tu_below(r, 3) ? sx : (float)tu_uniform(r, 0.3, 2.5);
    sl_mat4 rot = sl_mat4_rotate((float)tu_uniform(r, 0, 360), axis), sc, tr;
    if (tu_below(r, 4) == 0)
        sx = -sx; /* mirrored: the triangles' winding flips */
    sc = sl_mat4_scale(sx, sy, sz);
    tr = sl_mat4_translate((float)tu_uniform(r, -0.5, 0.5), (float)tu_uniform(r, -0.5, 0.5), (float)tu_uniform(r, -0.5, 0.5));
    v->model = sl_mat4_mul(&tr, &rot);
    v->model = sl_mat4_mul(&v->model, &sc);
    /* the eye: near the surface, in the frame, far, or with the near plane through the mesh */
    d = kind == 0 ? tu_uniform(r, 1.02, 1.5) : kind == 1 ? tu_uniform(r, 1.5, 6) : kind == 2 ? tu_uniform(r, 6, 60) : tu_uniform(r, 2, 4);
    v->cam.eye = sl_v3_scale(unit(r), (float)(d * 2.6));
    v->cam.at = sl_v3_scale(unit(r), (float)tu_uniform(r, 0, kind == 2 ? 3 : 0.8));
    v->cam.up = unit(r);
    v->cam.fovy_degrees = (float)tu_uniform(r, 10, 150);
    v->cam.znear = kind == 3 ? (float)tu_uniform(r, 1.5, 6) : (float)tu_uniform(r, 0.01, 1);
    v->cam.zfar = kind == 3 ? v->cam.znear + (float)tu_uniform(r, 0.5, 4) : (float)tu_uniform(r, 50, 500);
    v->w = 16 + tu_below(r, 600);
    v->h = 16 + tu_below(r, 600);
}

/* The seed-th random mesh and view of a test (key: the test's own). */
static void random_case(uint64_t key, uint32_t seed, int shift, sl_mesh *m, view *v)
{
    tu_rng r;
    r.s = key ^ ((uint64_t)seed << shift);
    random_mesh(&r, m);
    random_view(&r, v);
}

typedef struct target {
    uint8_t *rgb;
    float *depth;
    void *scratch;
    size_t scratch_bytes;
    sl_framebuffer fb;
} target;

static void target_make(target *t, const view *v, const sl_mesh *m)
{
    t->rgb = calloc((size_t)v->w * (size_t)v->h, 3);
    t->depth = calloc((size_t)v->w * (size_t)v->h, sizeof *t->depth);
    t->scratch_bytes = sl_scratch_bytes_for_mesh(m->nverts, m->ntris);
    t->scratch = malloc(t->scratch_bytes);
    assert_non_null(t->rgb);
    assert_non_null(t->depth);
    assert_non_null(t->scratch);
    sl_framebuffer_init(&t->fb, v->w, v->h, t->rgb, t->depth);
}

/* The canonical scene's camera on the unit sphere, size x size pixels. */
static void canonical_view(view *v, int size)
{
    memset(v, 0, sizeof *v);
    v->cam.eye = sl_v3(0, 0, 3);
    v->cam.at = sl_v3(0, 0, 0);
    v->cam.up = sl_v3(0, 1, 0);
    v->cam.fovy_degrees = 53.13010235415598f;
    v->cam.znear = 1.0f;
    v->cam.zfar = 10.0f;
    v->model = sl_mat4_identity();
    v->w = v->h = size;
}

static void target_free(target *t)
{
    free(t->rgb);
    free(t->depth);
    free(t->scratch);
}

static void renderer(sl_renderer *r, target *t, const view *v, sl_shading shading, const sl_light *light)
{
    sl_render_opts o = sl_render_opts_default();
    o.shading = shading;
    o.cull_back = 1;
    sl_renderer_init(r, &t->fb, &v->cam, light, 1, sl_v3(0.1f, 0.1f, 0.1f), &o);
    sl_renderer_set_scratch(r, t->scratch, t->scratch_bytes);
}

static sl_light the_light(void)
{
    sl_light l;
    memset(&l, 0, sizeof l);
    l.kind = SL_LIGHT_POINT;
    l.position = sl_v3(2.0f, 2.0f, 5.0f);
    l.ambient = sl_v3(1, 1, 1);
    l.diffuse = sl_v3(1, 1, 1);
    l.specular = sl_v3(1, 1, 1);
    l.k0 = 1.0f;
    l.spot_cutoff = 180.0f;
    return l;
}

#if SL_AVX2
/* d as sl_draw_mesh fills it for r, m and model. */
static void draw_of(sl_renderer *r, const sl_mesh *m, const sl_mat4 *model, sl_draw *d)
{
    memset(d, 0, sizeof *d);
    d->r = r;
    d->mesh = m;
    d->mv = sl_mat4_mul(&r->view, model);
    d->nm = sl_mat4_normal_matrix(&d->mv);
    d->gx = SL_GUARD_BAND / (0.5f * (float)r->fb->full_width);
    d->gy = SL_GUARD_BAND / (0.5f * (float)r->fb->full_height);
}

/* The groups the cones cull, checked against the exact cull of each of
 * their triangles; returns how many groups were culled whole, and counts
 * the groups whose eight triangles are all culled (*back). */
static int check_groups(sl_renderer *r, const sl_mesh *m, const sl_mat4 *model, uint32_t seed, int *back)
{
    sl_draw d;
    int ng = m->ntris / 8, g, k, culled = 0;
    uint8_t *marks = malloc((size_t)ng + (size_t)m->nverts / 8 + 1);
    cull_vert *cv = malloc(sizeof *cv * (size_t)m->nverts);
    assert_non_null(marks);
    assert_non_null(cv);
    draw_of(r, m, model, &d);
    for (k = 0; k < m->nverts; k++) {
        sl_xvertex x;
        sl_vertex_transform(&d, k, &x);
        sl_cull_vert_of(&cv[k], &x);
    }
    if (!sl_cones_mark(&d, marks, marks + ng))
        memset(marks, 0, (size_t)ng);
    *back = 0;
    for (g = 0; g < ng; g++) {
        int all = 1;
        for (k = 0; k < 8; k++)
            all = all && sl_cull_triangle(cv, m->tri + 24 * (size_t)g + 3 * k, 1) == SL_TRI_CULLED;
        *back += all;
        if (marks[g] && !all) {
            for (k = 0; k < 8; k++)
                fprintf(stderr, "seed %u: group %d culled whole, its triangle %d: fate %d\n", seed, g, k,
                        sl_cull_triangle(cv, m->tri + 24 * (size_t)g + 3 * k, 1));
            fail();
        }
        culled += marks[g];
    }
    /* the scalar test of each lane is sound too (it is the one used when
     * the mesh is not wholly inside the clip volume) */
    {
        sl_cone_view v;
        if (sl_cone_view_init(&d, &v))
            for (g = 0; g < ng; g++) {
                const float *q = m->cones + SL_CONE_HEADER + 4 * SL_CONE_FLOATS * (size_t)(g / 4);
                int all = 1;
                if (!sl_cone_culls(&v, q, g % 4))
                    continue;
                for (k = 0; k < 8; k++)
                    all = all && sl_cull_triangle(cv, m->tri + 24 * (size_t)g + 3 * k, 1) == SL_TRI_CULLED;
                if (!all)
                    fprintf(stderr, "seed %u: group %d culled by the scalar test, not every triangle culled\n", seed, g);
                assert_true(all);
            }
    }
    free(marks);
    free(cv);
    return culled;
}

static void test_cones_sound(void **state)
{
    long groups = 0, culled = 0, back = 0;
    uint32_t seed;
    (void)state;
    for (seed = 1; seed <= SOUND_SEEDS; seed++) {
        tu_rng r;
        sl_mesh m;
        view v;
        target t;
        sl_renderer ren;
        sl_light l = the_light();
        int b;
        r.s = 0x9e3779b97f4a7c15ULL ^ ((uint64_t)seed << 17);
        random_mesh(&r, &m);
        random_view(&r, &v);
        target_make(&t, &v, &m);
        renderer(&ren, &t, &v, SL_SHADE_GOURAUD, &l);
        culled += check_groups(&ren, &m, &v.model, seed, &b);
        back += b;
        groups += m.ntris / 8;
        target_free(&t);
        sl_mesh_release(&m);
    }
    printf("cones: %ld groups, %ld wholly culled by the exact test, %ld of them culled whole by the cones\n",
           groups, back, culled);
    /* (the bound is loose at grazing angles and near the planes, not useless) */
    assert_true(culled > back / 4);
}

#endif

/* The same draws with and without the cones: the same bytes and counts. */
static void test_cones_same_pixels(void **state)
{
    uint32_t seed;
    long with = 0;
    sl_jobs jobs;
    sl_thread_pool *pool = sl_jobs_start(&jobs, 2);
    (void)state;
    assert_non_null(pool);
    if (!SL_AVX2 || sl_simd_best() < SL_SIMD_AVX2)
        printf("cones: no AVX2 here, the cones are never used (compared all the same)\n");
    for (seed = 1; seed <= SAME_SEEDS; seed++) {
        static const sl_shading modes[] = {SL_SHADE_FLAT, SL_SHADE_GOURAUD, SL_SHADE_PHONG};
        sl_mesh m, bare;
        view v;
        target t[3];
        sl_light l = the_light();
        sl_renderer rr[3];
        sl_shading mode = modes[seed % 3];
        size_t n;
        int k;
        random_case(0x51ed270b27f3c8a1ULL, seed, 21, &m, &v);
        bare = m;
        bare.cones = NULL;
        /* with the cones on one thread and on two (the bands' cull), and
         * without them on one */
        for (k = 0; k < 3; k++) {
            target_make(&t[k], &v, &m);
            renderer(&rr[k], &t[k], &v, mode, &l);
            if (k == 1)
                sl_renderer_set_jobs(&rr[k], &jobs);
            sl_framebuffer_clear(&t[k].fb, sl_v3(0, 0, 0));
            assert_int_equal(sl_draw_mesh(&rr[k], k == 2 ? &bare : &m, &v.model, NULL, NULL, NULL), SL_OK);
        }
        n = (size_t)v.w * (size_t)v.h;
        for (k = 0; k < 2; k++) {
            if (memcmp(t[k].rgb, t[2].rgb, 3 * n) || memcmp(t[k].depth, t[2].depth, n * sizeof *t[k].depth))
                fprintf(stderr, "seed %u: the cones changed the image (%s)\n", seed, k ? "two threads" : "one thread");
            assert_memory_equal(t[k].rgb, t[2].rgb, 3 * n);
            assert_memory_equal(t[k].depth, t[2].depth, n * sizeof *t[k].depth);
            assert_memory_equal(&rr[k].stats, &rr[2].stats, sizeof rr[k].stats);
        }
        with += rr[0].stats.triangles_culled;
        for (k = 0; k < 3; k++)
            target_free(&t[k]);
        sl_mesh_release(&m);
    }
    sl_jobs_stop(pool);
    assert_true(with > 0);
}

/* Gouraud through the AVX2 batch lights whole blocks of eight vertices
 * from the mesh's rows (sl_draw.lit_blocks, with the scratch's room for
 * them): the same bytes and counts as the corner by corner lists (a
 * scratch without that room) and as SSE2, with point and directional
 * lights, local and infinite viewers, both specular forms. */
static void test_lit_blocks_same_pixels(void **state)
{
    uint32_t seed;
    (void)state;
    for (seed = 1; seed <= SAME_SEEDS; seed++) {
        sl_render_opts o;
        sl_light l = the_light();
        sl_mesh m;
        view v;
        sl_renderer rr[3];
        target t[3];
        int k;
        size_t n;
        random_case(0x9b1f4e0d5a37c2e5ULL, seed, 17, &m, &v);
        if (seed & 1) { /* directional: the equation reads no eye position with the infinite viewer */
            l.kind = SL_LIGHT_DIRECTIONAL;
            l.position = sl_v3(-1.0f, 1.5f, 2.0f);
        }
        for (k = 0; k < 3; k++) {
            target_make(&t[k], &v, &m);
            if (k == 1)
                t[k].scratch_bytes = sl_scratch_bytes_for(m.nverts); /* no room for the blocks' bytes */
            o = sl_render_opts_default();
            o.shading = SL_SHADE_GOURAUD;
            o.cull_back = 1;
            o.viewer = seed & 2 ? SL_VIEWER_INFINITE : SL_VIEWER_LOCAL;
            o.specular = seed & 4 ? SL_SPECULAR_HALFWAY : SL_SPECULAR_REFLECT;
            sl_renderer_init(&rr[k], &t[k].fb, &v.cam, &l, 1, sl_v3(0.1f, 0.1f, 0.1f), &o);
            sl_renderer_set_scratch(&rr[k], t[k].scratch, t[k].scratch_bytes);
            if (k == 2)
                sl_renderer_set_simd(&rr[k], SL_SIMD_SSE2);
            sl_framebuffer_clear(&t[k].fb, sl_v3(0, 0, 0));
            assert_int_equal(sl_draw_mesh(&rr[k], &m, &v.model, NULL, NULL, NULL), SL_OK);
        }
        n = (size_t)v.w * (size_t)v.h;
        for (k = 1; k < 3; k++) {
            if (memcmp(t[0].rgb, t[k].rgb, 3 * n))
                fprintf(stderr, "seed %u: the blocks' lighting changed the image (against %s)\n", seed,
                        k == 1 ? "the corners' lists" : "SSE2");
            assert_memory_equal(t[0].rgb, t[k].rgb, 3 * n);
            assert_memory_equal(t[0].depth, t[k].depth, n * sizeof *t[k].depth);
            assert_memory_equal(&rr[0].stats, &rr[k].stats, sizeof rr[k].stats);
        }
        for (k = 0; k < 3; k++)
            target_free(&t[k]);
        sl_mesh_release(&m);
    }
}

#if SL_AVX2
/* The canonical view of the 64-stack sphere: most back-facing groups go
 * whole, and the vertices only they use are not transformed. */
static void test_cones_cull_the_canonical_sphere(void **state)
{
    sl_mesh m;
    view v;
    target t;
    sl_renderer ren;
    sl_light l = the_light();
    sl_draw d;
    uint8_t *marks;
    int back, culled, ng, k, needed = 0;
    (void)state;
    assert_int_equal(sl_mesh_sphere(&m, 1.0f, 64, 128, NULL), SL_OK);
    assert_int_equal(sl_mesh_add_cones(&m), SL_OK);
    canonical_view(&v, 512);
    target_make(&t, &v, &m);
    renderer(&ren, &t, &v, SL_SHADE_GOURAUD, &l);
    culled = check_groups(&ren, &m, &v.model, 0, &back);
    printf("cones: canonical sphere, 64 stacks: %d of %d groups wholly back-facing culled whole\n", culled, back);
    assert_true(culled >= back * 3 / 4);
    ng = m.ntris / 8;
    marks = malloc((size_t)ng + (size_t)m.nverts / 8 + 1);
    assert_non_null(marks);
    draw_of(&ren, &m, &v.model, &d);
    assert_true(sl_cones_mark(&d, marks, marks + ng));
    for (k = 0; k <= m.nverts / 8; k++)
        needed += marks[ng + k];
    printf("cones: %d of %d blocks of eight vertices transformed\n", needed, m.nverts / 8 + 1);
    assert_true(needed < (m.nverts / 8 + 1) * 3 / 4);
    free(marks);
    target_free(&t);
    sl_mesh_release(&m);
}

#endif

/* A mesh with an index out of range is refused before anything is drawn
 * or counted, the first such index named: on one thread, and by two
 * threads' jobs, which check the indices in ranges (in the cones' marks,
 * or in the vertex jobs when there are no marks). */
static void test_draw_refuses_bad_index(void **state)
{
    static const sl_shading modes[] = {SL_SHADE_GOURAUD, SL_SHADE_PHONG, SL_SHADE_FLAT};
    sl_jobs jobs;
    sl_thread_pool *pool = sl_jobs_start(&jobs, 2);
    sl_light l = the_light();
    sl_mesh m;
    view v;
    target t;
    uint32_t *tri;
    size_t n;
    int at[5], a, mode, cones, threads, tried = 0;
    (void)state;
    assert_non_null(pool);
    /* 16 002 triangles: two after the last group of eight, enough for the
     * jobs to take every method */
    assert_int_equal(sl_mesh_sphere(&m, 1.0f, 64, 127, NULL), SL_OK);
    assert_int_equal(m.ntris % 8, 2);
    assert_int_equal(sl_mesh_add_cones(&m), SL_OK);
    tri = (uint32_t *)(void *)m.tri;
    at[0] = 0;                        /* the first index */
    at[1] = 3 * (m.ntris / 2) + 1;    /* about where the second job's part starts */
    at[2] = 3 * (m.ntris / 2) - 1;    /* and the first's ends */
    at[3] = 24 * (m.ntris / 8) - 2;   /* in the last group */
    at[4] = 3 * m.ntris - 1;          /* in the triangles after the groups */
    canonical_view(&v, 256);
    n = (size_t)v.w * (size_t)v.h;
    target_make(&t, &v, &m);
    for (a = 0; a < 5; a++)
        for (mode = 0; mode < 3; mode++)
            for (cones = 0; cones < 2; cones++)
                for (threads = 1; threads <= 2; threads++) {
                    sl_mesh draw = m;
                    sl_renderer r;
                    sl_error err;
                    char want[128];
                    uint32_t keep = tri[at[a]], later = tri[3 * m.ntris - 1];
                    sl_render_stats none;
                    size_t i;
                    memset(&none, 0, sizeof none);
                    if (!cones)
                        draw.cones = NULL;
                    renderer(&r, &t, &v, modes[mode], &l);
                    if (threads == 2)
                        sl_renderer_set_jobs(&r, &jobs);
                    memset(t.rgb, 0x5a, 3 * n);
                    for (i = 0; i < n; i++)
                        t.depth[i] = 0.25f;
                    tri[at[a]] = (uint32_t)m.nverts + 7;
                    if (at[a] != 3 * m.ntris - 1)
                        tri[3 * m.ntris - 1] = (uint32_t)m.nverts; /* a second, later one */
                    memset(&err, 0, sizeof err);
                    assert_int_equal(sl_draw_mesh(&r, &draw, &v.model, NULL, NULL, &err), SL_FAIL);
                    tri[at[a]] = keep;
                    tri[3 * m.ntris - 1] = later;
                    snprintf(want, sizeof want, "triangle %d uses vertex %d of %d", at[a] / 3, m.nverts + 7,
                             m.nverts);
                    if (strcmp(err.msg, want))
                        fprintf(stderr, "index %d, %s, cones %d, %d thread(s): \"%s\"\n", at[a],
                                sl_shading_name(modes[mode]), cones, threads, err.msg);
                    assert_string_equal(err.msg, want);
                    for (i = 0; i < 3 * n; i++)
                        assert_int_equal(t.rgb[i], 0x5a);
                    for (i = 0; i < n; i++)
                        assert_true(t.depth[i] == 0.25f);
                    assert_memory_equal(&r.stats, &none, sizeof none);
                    tried++;
                }
    /* and the mesh as it is draws, on both */
    {
        sl_renderer r;
        renderer(&r, &t, &v, SL_SHADE_GOURAUD, &l);
        sl_renderer_set_jobs(&r, &jobs);
        assert_int_equal(sl_draw_mesh(&r, &m, &v.model, NULL, NULL, NULL), SL_OK);
        assert_true(r.stats.triangles_in == m.ntris && r.stats.triangles_drawn > 0);
    }
    assert_int_equal(tried, 60);
    target_free(&t);
    sl_mesh_release(&m);
    sl_jobs_stop(pool);
}

static void test_cones_refuse_bad_meshes(void **state)
{
    sl_mesh m;
    float out[64];
    uint32_t *t;
    (void)state;
    assert_int_equal(sl_mesh_sphere(&m, 1.0f, 8, 16, NULL), SL_OK);
    assert_true(sl_mesh_cone_floats(m.ntris) >= SL_CONE_HEADER + SL_CONE_FLOATS * (size_t)(m.ntris / 8));
    assert_int_equal(sl_mesh_cone_floats(7), 0);
    t = (uint32_t *)(void *)m.tri;
    t[5] = (uint32_t)m.nverts; /* out of range */
    assert_int_equal(sl_mesh_cones_fill(&m, out), SL_FAIL);
    assert_int_equal(sl_mesh_add_cones(&m), SL_FAIL);
    assert_null(m.cones);
    sl_mesh_release(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
#if SL_AVX2
        cmocka_unit_test(test_cones_sound),
        cmocka_unit_test(test_cones_cull_the_canonical_sphere),
#endif
        cmocka_unit_test(test_cones_same_pixels),
        cmocka_unit_test(test_lit_blocks_same_pixels),
        cmocka_unit_test(test_cones_refuse_bad_meshes),
        cmocka_unit_test(test_draw_refuses_bad_index),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
