/* test_tess_auto.c — `tess auto` (src/scene/tess_auto.c, tess_error.c):
 * each method's auto mesh of the sphere, the torus and the plane against
 * the analytic truth, with the scene's light and with a grazing one; the
 * meshes closed (no T-junction: every edge once in each direction) and
 * watertight when drawn (no pixel missed inside the outline; each pixel
 * written by as many front as back faces, triangle by triangle); vertices on the surface with its exact normals;
 * more triangles for a smaller target; the same mesh every build; the
 * refinement capped; `auto:E` parsed and refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"
#include "scanlit/scanlit.h"
#include "scanlit/truth.h"
#include "scanlit/metrics.h"
#include "scanlit/reference.h"

#define MEM "mem.scene"
#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif

/* The canonical scene; the torus of models/torus.scene; a plane under a
 * near light; each also with a grazing light (the terminator across it). */
static const char *const canonical =
    "size 512 512\nlight point 2 2 5 ambient 1 1 1 diffuse 1 1 1 specular 1 1 1\n"
    "material gray color 1 1 1 ka 0.2 kd 0.8 ks 1.0 n 50\n"
    "sphere radius 1 tess auto material gray\ncull back\n";
static const char *const sphere_grazing =
    "size 256 256\nlight point 6 0.3 0.2 color 1 1 1\n"
    "material m color 1 1 1 ka 0.2 kd 0.8 ks 1.0 n 20\nsphere radius 1 tess auto material m\n";
static const char *const torus =
    "size 256 256\ncamera eye 0 0 4 at 0 0 0\nlight point 3 4 6 color 1 1 1\n"
    "material copper color 0.95 0.55 0.3 ka 0.2 kd 0.8 ks 0.9 n 40\n"
    "torus radius 1 tube 0.35 material copper rotate 60 1 0 0\n";
static const char *const torus_grazing =
    "size 256 256\ncamera eye 0 0 4 at 0 0 0\nlight point 5 0.2 0 color 1 1 1\n"
    "material copper color 0.95 0.55 0.3 ka 0.2 kd 0.8 ks 0.9 n 40\n"
    "torus radius 1 tube 0.35 material copper rotate 60 1 0 0\n";
static const char *const plane =
    "size 256 256\ncamera eye 0 1.5 2.5 at 0 0 0\nlight point 0.3 0.6 0.4 color 1 1 1\n"
    "material m color 1 1 1 ka 0.2 kd 0.8 ks 1.0 n 30\nplane size 3 tess auto material m\n";
static const char *const plane_grazing =
    "size 256 256\ncamera eye 0 1.5 2.5 at 0 0 0\nlight point 4 0.25 0 color 1 1 1\n"
    "material m color 1 1 1 ka 0.2 kd 0.8 ks 1.0 n 30\nplane size 3 tess auto material m\n";

static void load(sl_scene *s, const char *text, sl_shading mode, int tess, float target)
{
    sl_error err;
    sl_scene_init(s);
    if (sl_scene_parse(s, text, MEM, &err) != SL_OK)
        fail_msg("%s:%d: %s", err.file, err.line, err.msg);
    s->opts.shading = mode;
    s->tess_override = tess;
    s->tess_error = target;
    if (sl_scene_build(s, &err) != SL_OK)
        fail_msg("%s", err.msg);
}

typedef struct frame {
    int w, h;
    uint8_t *rgb, *mask;
} frame;

static frame frame_alloc(const sl_scene *s)
{
    frame f;
    f.w = s->width;
    f.h = s->height;
    f.rgb = malloc((size_t)f.w * f.h * 3);
    f.mask = malloc((size_t)f.w * f.h);
    assert_non_null(f.rgb);
    assert_non_null(f.mask);
    return f;
}

static void frame_free(frame *f)
{
    free(f->rgb);
    free(f->mask);
}

/* scanlit's image and coverage (depth < 1 where a fragment was written) */
static frame render(const sl_scene *s)
{
    frame f = frame_alloc(s);
    size_t n = (size_t)f.w * f.h, i, sb = sl_scene_scratch_bytes(s);
    float *z = malloc(n * sizeof *z);
    void *scratch = malloc(sb ? sb : 1);
    sl_framebuffer fb;
    sl_error err;
    sl_framebuffer_init(&fb, f.w, f.h, f.rgb, z);
    assert_int_equal(sl_scene_render(s, &fb, scratch, sb, NULL, &err), SL_OK);
    for (i = 0; i < n; i++)
        f.mask[i] = z[i] < 1.0f;
    free(z);
    free(scratch);
    return f;
}

static frame truth(const sl_scene *s)
{
    frame f = frame_alloc(s);
    sl_error err;
    if (sl_truth_render(s, SL_TRUTH_ANALYTIC, f.rgb, f.mask, &err) != SL_OK)
        fail_msg("truth: %s", err.msg);
    return f;
}

/* The metrics against the analytic truth; the images written when the
 * RMSE passes `limit` (the caller fails then). */
static sl_metrics against_truth(const sl_scene *s, const char *name, double limit)
{
    frame got = render(s), want = truth(s);
    sl_metrics m;
    sl_error err;
    char line[256];
    assert_int_equal(sl_metrics_compute(got.w, got.h, got.rgb, got.mask, want.rgb, want.mask,
                                        NULL, &m, &err), SL_OK);
    printf("  %-34s %7d triangles  %s\n", name, s->objects[0].mesh.ntris,
           sl_metrics_format(&m, line, sizeof line));
    if (!(m.rmse <= limit))
        tu_write_failure(name, got.w, got.h, got.rgb, want.rgb, NULL);
    frame_free(&got);
    frame_free(&want);
    return m;
}

/* The least uniform tessellation with at least n triangles for the
 * scene's shape (sphere 4N(N - 1), torus 4N^2, plane 2N^2). */
static int uniform_tess(const char *text, int n)
{
    int N;
    for (N = 3; N < SL_MAX_TESS; N++) {
        long long t = strstr(text, "sphere") ? 4LL * N * (N - 1)
                    : strstr(text, "torus") ? 4LL * N * N : 2LL * N * N;
        if (t >= n)
            break;
    }
    return N;
}

/* Gouraud and Phong within 0.30 of the truth for the default target (0.28)
 * on every scene, the canonical one within the triangle budgets;
 * flat better than a uniform mesh of as many triangles or more. */
static void test_error_bound(void **state)
{
    static const struct { const char *name; const char *const *text; } scenes[] = {
        { "sphere", &canonical },  { "sphere, grazing light", &sphere_grazing },
        { "torus", &torus },       { "torus, grazing light", &torus_grazing },
        { "plane", &plane },       { "plane, grazing light", &plane_grazing },
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof scenes / sizeof scenes[0]; i++) {
        sl_scene s;
        sl_metrics m, u;
        int n, k;
        for (k = 0; k < 2; k++) {
            char name[64];
            sl_shading mode = k ? SL_SHADE_PHONG : SL_SHADE_GOURAUD;
            load(&s, *scenes[i].text, mode, 0, 0.0f);
            snprintf(name, sizeof name, "%s, %s", scenes[i].name, sl_shading_name(mode));
            m = against_truth(&s, name, 0.30);
            if (!(m.rmse <= 0.30))
                fail_msg("%s: rmse %.3f over 0.30", name, m.rmse);
            sl_scene_release(&s);
        }
        load(&s, *scenes[i].text, SL_SHADE_FLAT, 0, 0.0f);
        m = against_truth(&s, "flat, auto", HUGE_VAL);
        n = s.objects[0].mesh.ntris;
        sl_scene_release(&s);
        load(&s, *scenes[i].text, SL_SHADE_FLAT, uniform_tess(*scenes[i].text, n), 0.0f);
        u = against_truth(&s, "flat, uniform", HUGE_VAL);
        if (!(m.rmse < u.rmse) || !(s.objects[0].mesh.ntris >= n))
            fail_msg("%s: flat auto %d triangles rmse %.3f, uniform %d rmse %.3f", scenes[i].name,
                     n, m.rmse, s.objects[0].mesh.ntris, u.rmse);
        sl_scene_release(&s);
    }
}

/* The targets on the canonical scene: Gouraud (halfway, infinite
 * viewer) <= 0.30 with at most 8 000 triangles, Phong (reflect, local)
 * <= 0.30 with at most 5 000. */
static void test_canonical_budget(void **state)
{
    sl_scene s;
    sl_metrics m;
    (void)state;
    sl_scene_init(&s);
    load(&s, canonical, SL_SHADE_PHONG, 0, 0.0f);
    m = against_truth(&s, "canonical phong reflect/local", 0.30);
    assert_true(m.rmse <= 0.30);
    assert_true(s.objects[0].mesh.ntris <= 5000);
    sl_scene_release(&s);
    sl_scene_init(&s);
    if (sl_scene_parse(&s, canonical, MEM, NULL) != SL_OK)
        fail();
    s.opts.shading = SL_SHADE_GOURAUD;
    s.opts.specular = SL_SPECULAR_HALFWAY;
    s.opts.viewer = SL_VIEWER_INFINITE;
    s.tess_override = 0;
    assert_int_equal(sl_scene_build(&s, NULL), SL_OK);
    m = against_truth(&s, "canonical gouraud halfway/infinite", 0.30);
    assert_true(m.rmse <= 0.30);
    assert_true(s.objects[0].mesh.ntris <= 8000);
    sl_scene_release(&s);
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Directed edges without their reverse, or used twice; for an open mesh
 * (the plane) edges on its border of half-side h are allowed once. */
static int edge_defects(const sl_mesh *m, double h)
{
    size_t n = 3 * (size_t)m->ntris, i;
    uint64_t *e = malloc(n * sizeof *e);
    int bad = 0, t, k;
    assert_non_null(e);
    for (t = 0; t < m->ntris; t++)
        for (k = 0; k < 3; k++)
            e[3 * t + k] = (uint64_t)m->tri[3 * t + k] << 32 | m->tri[3 * t + (k + 1) % 3];
    qsort(e, n, sizeof *e, cmp_u64);
    for (i = 0; i < n; i++) {
        uint64_t rev = (e[i] & 0xffffffffu) << 32 | e[i] >> 32;
        if (i + 1 < n && e[i + 1] == e[i])
            bad++;
        if (!bsearch(&rev, e, n, sizeof *e, cmp_u64)) {
            sl_vec3 a = m->pos[e[i] >> 32], b = m->pos[e[i] & 0xffffffffu];
            int border = h > 0.0 && ((fabs(fabs(a.x) - h) < 1e-6 && a.x == b.x) ||
                                     (fabs(fabs(a.z) - h) < 1e-6 && a.z == b.z));
            bad += !border;
        }
    }
    free(e);
    return bad;
}

/* Every vertex on the exact surface, with the surface's normal there. */
static void check_on_surface(const sl_object *o)
{
    const sl_mesh *m = &o->mesh;
    int i;
    for (i = 0; i < m->nverts; i++) {
        sl_vec3 p = m->pos[i], n = m->nrm[i], c = sl_v3(0, 0, 0), d;
        float r = o->radius;
        if (o->kind == SL_OBJ_PLANE) {
            assert_true(p.y == 0.0f && n.x == 0.0f && n.y == 1.0f && n.z == 0.0f);
            continue;
        }
        if (o->kind == SL_OBJ_TORUS) {
            float l = sqrtf(p.x * p.x + p.z * p.z);
            c = sl_v3(o->radius * p.x / l, 0, o->radius * p.z / l);
            r = o->minor_radius;
        }
        d = sl_v3_sub(p, c);
        if (!(fabsf(sl_v3_length(d) - r) < 2e-6f * o->radius) ||
            !(sl_v3_length(sl_v3_sub(n, sl_v3_scale(d, 1.0f / r))) < 2e-6f))
            fail_msg("vertex %d (%g %g %g) normal (%g %g %g) off the surface", i, p.x, p.y, p.z,
                     n.x, n.y, n.z);
    }
}

/* Pixels the truth covers with a 2-pixel margin that the render leaves
 * empty: a crack between triangles would be such a pixel. */
static long holes(const sl_scene *s)
{
    frame got = render(s), want = truth(s);
    long n = 0;
    int x, y, dx, dy;
    for (y = 2; y < got.h - 2; y++)
        for (x = 2; x < got.w - 2; x++) {
            int inside = 1;
            for (dy = -2; dy <= 2; dy++)
                for (dx = -2; dx <= 2; dx++)
                    inside &= want.mask[(y + dy) * got.w + x + dx];
            n += inside && !got.mask[y * got.w + x];
        }
    frame_free(&got);
    frame_free(&want);
    return n;
}

static void test_closed_and_exact(void **state)
{
    static const char *const *texts[] = {&canonical, &sphere_grazing, &torus, &torus_grazing,
                                         &plane, &plane_grazing};
    size_t i;
    int mode;
    (void)state;
    for (i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        for (mode = 0; mode < 3; mode++) {
            sl_scene s;
            const sl_object *o;
            load(&s, *texts[i], (sl_shading)mode, 0, 0.0f);
            o = &s.objects[0];
            assert_true(o->mesh.ntris >= 2);
            assert_int_equal(edge_defects(&o->mesh, o->kind == SL_OBJ_PLANE ? 0.5 * o->size : 0.0),
                             0);
            check_on_surface(o);
            assert_int_equal(holes(&s), 0);
            sl_scene_release(&s);
        }
    }
}

/* The fill rule on the auto meshes: each triangle drawn alone (no depth
 * test, no culling, front faces red, back faces blue), every pixel is
 * written by as many front faces as back faces (a ray enters the closed
 * surface as often as it leaves it), at most once each for the convex
 * sphere: no crack lets a ray through, no pixel is written twice. */
static void check_fill_rule(const sl_scene *s, const sl_object *o, int convex)
{
    int w = s->width, h = s->height, t, i;
    uint8_t *rgb = calloc((size_t)w * h * 3, 1);
    int *nf = calloc((size_t)w * h, sizeof *nf), *nb = calloc((size_t)w * h, sizeof *nb);
    sl_render_opts opts = sl_render_opts_default();
    sl_material front, back;
    sl_framebuffer fb;
    sl_renderer r;
    sl_error err;
    long covered = 0;
    assert_true(rgb && nf && nb);
    memset(&front, 0, sizeof front);
    back = front;
    front.ke = sl_v3(1, 0, 0);
    back.ke = sl_v3(0, 0, 1);
    opts.shading = SL_SHADE_FLAT;
    opts.cull_back = 0;
    opts.two_sided = 1;
    sl_framebuffer_init(&fb, w, h, rgb, NULL);
    sl_renderer_init(&r, &fb, &s->camera, NULL, 0, sl_v3(0, 0, 0), &opts);
    for (t = 0; t < o->mesh.ntris; t++) {
        sl_mesh one = o->mesh;
        one.tri = o->mesh.tri + 3 * t;
        one.ntris = 1;
        assert_int_equal(sl_draw_mesh(&r, &one, &o->model, &front, &back, &err), SL_OK);
        for (i = 0; i < w * h; i++) {
            uint8_t *q = rgb + 3 * i;
            nf[i] += q[0] == 255;
            nb[i] += q[2] == 255;
            q[0] = q[1] = q[2] = 0;
        }
    }
    for (i = 0; i < w * h; i++) {
        if (nf[i] != nb[i] || (convex && nf[i] > 1))
            fail_msg("pixel (%d,%d) written by %d front and %d back faces", i % w, i / w, nf[i],
                     nb[i]);
        covered += nf[i] > 0;
    }
    assert_true(covered > w * h / 10);
    free(rgb);
    free(nf);
    free(nb);
}

static void test_fill_rule(void **state)
{
    static const char *const sphere96 =
        "size 96 96\nlight point 2 2 5 color 1 1 1\nmaterial gray color 1 1 1 ka 0.2 kd 0.8 ks 1 n 50\n"
        "sphere radius 1 tess auto material gray\n";
    static const char *const torus96 =
        "size 96 96\ncamera eye 0 0 4 at 0 0 0\nlight point 5 0.2 0 color 1 1 1\n"
        "material copper color 0.95 0.55 0.3 ka 0.2 kd 0.8 ks 0.9 n 40\n"
        "torus radius 1 tube 0.35 material copper rotate 60 1 0 0\n";
    int mode;
    (void)state;
    for (mode = 0; mode < 3; mode++) {
        sl_scene s;
        load(&s, sphere96, (sl_shading)mode, 0, 0.0f);
        check_fill_rule(&s, &s.objects[0], 1);
        sl_scene_release(&s);
        load(&s, torus96, (sl_shading)mode, 0, 0.0f);
        check_fill_rule(&s, &s.objects[0], 0);
        sl_scene_release(&s);
    }
}

/* A smaller target, more triangles and a smaller error. */
static void test_count_grows(void **state)
{
    static const float targets[] = {2.0f, 1.0f, 0.5f, 0.28f, 0.2f};
    static const char *const *texts[] = {&canonical, &torus};
    size_t i, k;
    (void)state;
    for (i = 0; i < 2; i++) {
        int last = 0;
        double first_rmse = 0.0;
        for (k = 0; k < sizeof targets / sizeof targets[0]; k++) {
            sl_scene s;
            sl_metrics m;
            load(&s, *texts[i], i ? SL_SHADE_GOURAUD : SL_SHADE_PHONG, 0, targets[k]);
            m = against_truth(&s, "target", HUGE_VAL);
            if (!(s.objects[0].mesh.ntris > last))
                fail_msg("target %g: %d triangles, no more than %d", (double)targets[k],
                         s.objects[0].mesh.ntris, last);
            last = s.objects[0].mesh.ntris;
            if (k == 0)
                first_rmse = m.rmse;
            else if (k + 1 == sizeof targets / sizeof targets[0])
                assert_true(m.rmse < 0.5 * first_rmse);
            sl_scene_release(&s);
        }
    }
}

/* A coarse target: the mesh reaches it (RMSE at most E) and spends its
 * triangles better than a uniform mesh, which with as many triangles or
 * more is further from the truth; the outline, allowed to sag in
 * proportion to E, no longer holds most of them. */
static void test_coarse_target(void **state)
{
    static const float targets[] = {8.0f, 2.0f};
    static const char *const *texts[] = {&canonical, &torus};
    size_t i, k;
    (void)state;
    for (i = 0; i < 2; i++)
        for (k = 0; k < sizeof targets / sizeof targets[0]; k++) {
            sl_scene s;
            sl_metrics m, u;
            char name[64];
            int n;
            snprintf(name, sizeof name, "%s gouraud auto:%g", i ? "torus" : "sphere",
                     (double)targets[k]);
            load(&s, *texts[i], SL_SHADE_GOURAUD, 0, targets[k]);
            m = against_truth(&s, name, targets[k]);
            n = s.objects[0].mesh.ntris;
            sl_scene_release(&s);
            if (!(m.rmse <= targets[k]))
                fail_msg("%s: rmse %.3f", name, m.rmse);
            load(&s, *texts[i], SL_SHADE_GOURAUD, uniform_tess(*texts[i], n), 0.0f);
            u = against_truth(&s, "gouraud, uniform", HUGE_VAL);
            if (!(m.rmse < u.rmse))
                fail_msg("%s: %d triangles rmse %.3f; uniform %d rmse %.3f", name, n, m.rmse,
                         s.objects[0].mesh.ntris, u.rmse);
            sl_scene_release(&s);
        }
}

/* The same scene, the same mesh, bit for bit. */
static void test_deterministic(void **state)
{
    sl_scene a, b;
    const sl_mesh *x, *y;
    (void)state;
    load(&a, torus_grazing, SL_SHADE_GOURAUD, 0, 0.0f);
    load(&b, torus_grazing, SL_SHADE_GOURAUD, 0, 0.0f);
    x = &a.objects[0].mesh;
    y = &b.objects[0].mesh;
    assert_int_equal(x->ntris, y->ntris);
    assert_int_equal(x->nverts, y->nverts);
    assert_memory_equal(x->pos, y->pos, (size_t)x->nverts * sizeof *x->pos);
    assert_memory_equal(x->nrm, y->nrm, (size_t)x->nverts * sizeof *x->nrm);
    assert_memory_equal(x->tri, y->tri, (size_t)x->ntris * 3 * sizeof *x->tri);
    sl_scene_release(&a);
    sl_scene_release(&b);
}

/* A plane through the near plane, flat, an unreachable target: capped. */
static void test_capped(void **state)
{
    sl_scene s;
    (void)state;
    load(&s, "size 256 256\ncamera eye 0 0.2 0 at 0 0 -1 near 0.1 far 1000\n"
             "light point 0 1 -2 color 1 1 1\nplane size 1000 tess auto\n",
         SL_SHADE_FLAT, 0, 0.01f);
    assert_true(s.objects[0].mesh.ntris > 2);
    assert_true(s.objects[0].mesh.ntris <= SL_TESS_AUTO_MAX_TRIANGLES);
    assert_int_equal(edge_defects(&s.objects[0].mesh, 500.0), 0);
    sl_scene_release(&s);
}

static void test_parse(void **state)
{
    static const char *const bad[] = {"sphere tess auto:0\n", "sphere tess auto:x\n",
                                      "sphere tess auto:\n", "tess auto:300\n",
                                      "torus tess auto:-1\n", "sphere tess auto:nan\n"};
    sl_scene s;
    sl_error err;
    float e = 0.0f;
    size_t i;
    (void)state;
    sl_scene_init(&s);
    assert_int_equal(sl_scene_parse(&s, "sphere tess auto:0.5\ntorus tess auto\n", MEM, &err),
                     SL_OK);
    assert_int_equal(s.objects[0].tess, 0);
    assert_true(s.objects[0].tess_error == 0.5f);
    assert_true(s.objects[1].tess_error == 0.0f);
    sl_scene_release(&s);
    sl_scene_init(&s);
    assert_int_equal(sl_scene_parse(&s, "tess auto:0.2\nsphere\n", MEM, &err), SL_OK);
    assert_int_equal(s.tess_override, 0);
    assert_true(s.tess_error == 0.2f);
    sl_scene_release(&s);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sl_scene_init(&s);
        assert_int_equal(sl_scene_parse(&s, bad[i], MEM, &err), SL_FAIL);
        assert_int_equal(err.line, 1);
        if (!strstr(err.msg, "target error"))
            fail_msg("%s: %s", bad[i], err.msg);
        sl_scene_release(&s);
    }
    assert_true(sl_tess_error_parse("255", &e) && e == 255.0f);
    assert_false(sl_tess_error_parse("1e300", &e));
    assert_false(sl_tess_error_parse("0.5x", &e));
}

/* The triangles of the CSV row of renderer/method at tess `tess` (auto or
 * auto:E), -1 if none. */
static long auto_triangles(const char *csv, const char *renderer, const char *method,
                           const char *tess)
{
    char want[128];
    const char *at;
    long n;
    snprintf(want, sizeof want, "\nsphere,%s,%s,%s,", renderer, method, tess);
    if (!(at = strstr(csv, want)) || sscanf(at + strlen(want), "%ld", &n) != 1)
        return -1;
    return n;
}

static int count(const char *s, const char *what)
{
    int n = 0;
    for (; (s = strstr(s, what)) != NULL; s++)
        n++;
    return n;
}

/* The bench: llvmpipe's auto and auto:E points draw the triangles of
 * scanlit's point of its method and target, and a "lead:" line each
 * splits the lead; the coarser target has fewer triangles; the front
 * leaves out llvmpipe's points on scanlit's meshes; the chart marks the
 * auto points and joins each method's. */
static void test_bench_lead(void **state)
{
    static const char *const methods[] = {"gouraud", "phong"};
    char cmd[2048], want[128], *csv, *err, *svg, pcsv[512], perr[512], psvg[512];
    int st, k, gl = sl_gl_available();
    (void)state;
    snprintf(pcsv, sizeof pcsv, "%s", tu_tmp_path("tess_bench.csv"));
    snprintf(perr, sizeof perr, "%s", tu_tmp_path("tess_bench.err"));
    snprintf(psvg, sizeof psvg, "%s", tu_tmp_path("tess_bench.svg"));
    snprintf(cmd, sizeof cmd, "%s/scanlit bench models/sphere.scene --size 96x96 --repeat 1 "
             "--tess 8,auto:4,auto --methods gouraud,phong --csv %s --svg %s 2>%s", SL_BUILD_DIR, pcsv,
             psvg, perr);
    st = system(cmd);
    assert_true(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0);
    csv = tu_read_file(pcsv, NULL);
    err = tu_read_file(perr, NULL);
    svg = tu_read_file(psvg, NULL);
    assert_true(csv && err && svg);
    for (k = 0; k < 2; k++) {
        static const char *const tess[] = {"auto:4", "auto"};
        long n = auto_triangles(csv, "scanlit", methods[k], "auto"), j;
        long coarse = auto_triangles(csv, "scanlit", methods[k], "auto:4");
        assert_true(n > 12);
        if (!(coarse > 0 && coarse < n))
            fail_msg("%s: auto:4 %ld triangles, auto %ld", methods[k], coarse, n);
        for (j = 0; j < 2 && gl; j++) {
            long t = auto_triangles(csv, "scanlit", methods[k], tess[j]);
            assert_int_equal(auto_triangles(csv, "osmesa-llvmpipe", methods[k], tess[j]), t);
            snprintf(want, sizeof want, "lead: sphere %s: %s mesh, %ld triangles: llvmpipe ",
                     methods[k], tess[j], t);
            if (!strstr(err, want))
                fail_msg("no '%s' in:\n%s", want, err);
        }
    }
    assert_int_equal(count(err, "osmesa-llvmpipe gouraud tess auto"), 0);
    assert_true(!gl || count(err, "osmesa-llvmpipe gouraud tess 8:") == 1);
    assert_int_equal(count(svg, "<g class=\"auto\">"), gl ? 8 : 4);
    assert_int_equal(count(svg, "<polyline class=\"auto-series\""), 2);
    free(csv);
    free(err);
    free(svg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_canonical_budget),
        cmocka_unit_test(test_error_bound),
        cmocka_unit_test(test_closed_and_exact),
        cmocka_unit_test(test_fill_rule),
        cmocka_unit_test(test_count_grows),
        cmocka_unit_test(test_coarse_target),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_capped),
        cmocka_unit_test(test_bench_lead),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
