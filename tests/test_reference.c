/* test_reference.c — the OpenGL reference renderer (src/reference/osmesa.c,
 * gl_*.c): the context, camera, coverage, orientation and timing.
 *
 * Oracles, none of them a stored image: the sphere's silhouette and its
 * highlight worked out from the camera in double precision, and an analytic
 * ray-cast of the equation.  test_reference_shading.c checks the shading
 * paths against each other.  Every test skips when the library was built
 * without OSMesa.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "reference_fixture.h"

/* Projects world point p to image coordinates (x right, y down from the
 * top row), pixel centres at half-integers. */
static void project(const sl_scene *s, const double p[3], double *x, double *y)
{
    sl_mat4 v = sl_camera_view(&s->camera), pr = sl_camera_projection(&s->camera, s->width, s->height);
    sl_mat4 m = sl_mat4_mul(&pr, &v);
    sl_vec4 c = sl_mat4_mul_vec4(&m, sl_v4((float)p[0], (float)p[1], (float)p[2], 1.0f));
    *x = (c.x / c.w * 0.5 + 0.5) * s->width;
    *y = (0.5 - c.y / c.w * 0.5) * s->height;
}

/* The point of the unit sphere where the highlight peaks: N bisects the
 * directions to the light and to the viewer (local: the eye; infinite:
 * +z).  Fixed-point iteration; it converges in a few steps. */
static void mirror_point(const double light[3], const double eye[3], int local, double P[3])
{
    int it, k;
    P[0] = 0.0; P[1] = 0.0; P[2] = 1.0;
    for (it = 0; it < 100; it++) {
        double L[3], V[3], N[3];
        for (k = 0; k < 3; k++) {
            L[k] = light[k] - P[k];
            V[k] = local ? eye[k] - P[k] : (k == 2);
        }
        normalize3(L);
        normalize3(V);
        for (k = 0; k < 3; k++)
            N[k] = L[k] + V[k];
        normalize3(N);
        memcpy(P, N, sizeof N);
    }
}

/* Centroid of the pixels whose red channel is the image's maximum. */
static void brightest(const image *im, double *x, double *y)
{
    long i, n = 0;
    int maxv = -1;
    double sx = 0.0, sy = 0.0;
    for (i = 0; i < (long)im->w * im->h; i++)
        if (im->mask[i] && im->rgb[3 * i] > maxv)
            maxv = im->rgb[3 * i];
    for (i = 0; i < (long)im->w * im->h; i++)
        if (im->mask[i] && im->rgb[3 * i] == maxv) {
            sx += (double)(i % im->w) + 0.5;
            sy += (double)(i / im->w) + 0.5;
            n++;
        }
    *x = sx / (double)n;
    *y = sy / (double)n;
}

static void test_renderer_is_llvmpipe(void **state)
{
    fixture f;
    sl_error err;
    char renderer[128] = "", msg[600];
    const char *want = getenv("GALLIUM_DRIVER");
    uint8_t *rgb;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 32, 32);
    add_sphere(&f, 8);
    rgb = malloc(32 * 32 * 3);
    if (sl_gl_render(&f.s, rgb, NULL, renderer, sizeof renderer, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, msg, sizeof msg));
    if (!strstr(renderer, want && want[0] ? want : "llvmpipe"))
        fail_msg("GL_RENDERER is \"%s\"", renderer);
    free(rgb);
    fixture_release(&f);
}

static void test_disc_has_the_silhouette_radius(void **state)
{
    fixture f;
    image im;
    long i, wrong = 0;
    /* unit sphere at distance 3: silhouette half-angle asin(1/3), so the
     * disc radius is tan(asin(1/3)) / tan(fovy/2) of half the height */
    double r = tan(asin(1.0 / 3.0)) / 0.5 * 256.0, area;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 512, 512);
    add_sphere(&f, 64);
    f.s.opts.shading = SL_SHADE_GOURAUD;
    f.s.opts.specular = SL_SPECULAR_HALFWAY;
    im = render(&f.s, SL_GL_AUTO);
    area = (double)covered(&im);
    for (i = 0; i < 512L * 512; i++) {
        double dx = (double)(i % 512) + 0.5 - 256.0, dy = (double)(i / 512) + 0.5 - 256.0;
        double d = sqrt(dx * dx + dy * dy);
        if ((d < r - 2.0 && !im.mask[i]) || (d > r + 1.0 && im.mask[i]))
            wrong++;
    }
    assert_int_equal(wrong, 0);
    assert_true(fabs(area / (SL_PI * r * r) - 1.0) < 0.01);
    image_free(&im);
    fixture_release(&f);
}

/* Highlight of a purely specular sphere against the analytic mirror point;
 * it must lie up and to the right (the light is at +x +y, row 0 is the top). */
static void check_highlight(sl_shading shading, sl_specular_form form, sl_viewer viewer, double tol)
{
    fixture f;
    image im;
    double light[3] = { 2.0, 2.0, 5.0 }, eye[3] = { 0.0, 0.0, 3.0 }, P[3], hx, hy, bx, by;
    fixture_init(&f, 512, 512);
    add_sphere(&f, 64);
    f.mat[0].ka = f.mat[0].kd = sl_v3(0.0f, 0.0f, 0.0f);
    f.s.opts.shading = shading;
    f.s.opts.specular = form;
    f.s.opts.viewer = viewer;
    im = render(&f.s, SL_GL_AUTO);
    mirror_point(light, eye, viewer == SL_VIEWER_LOCAL, P);
    project(&f.s, P, &hx, &hy);
    brightest(&im, &bx, &by);
    if (hypot(bx - hx, by - hy) > tol)
        fail_msg("%s: brightest at (%.1f, %.1f), highlight expected at (%.1f, %.1f)",
                 sl_gl_method(&f.s, SL_GL_AUTO), bx, by, hx, hy);
    assert_true(bx > 256.0 && by < 256.0);
    image_free(&im);
    fixture_release(&f);
}

static void test_highlight_where_the_analysis_puts_it(void **state)
{
    (void)state;
    REQUIRE_GL();
    check_highlight(SL_SHADE_PHONG, SL_SPECULAR_REFLECT, SL_VIEWER_LOCAL, 1.5);
    check_highlight(SL_SHADE_PHONG, SL_SPECULAR_HALFWAY, SL_VIEWER_INFINITE, 1.5);
    /* Gouraud peaks at the vertex nearest the highlight: within a triangle */
    check_highlight(SL_SHADE_GOURAUD, SL_SPECULAR_HALFWAY, SL_VIEWER_LOCAL, 7.0);
}

/* The unit sphere seen through pixel centre (x+0.5, y+0.5) of a square
 * canonical image: the nearer hit in P, 0 when the ray misses. */
static int ray_sphere(int x, int y, int size, double P[3])
{
    double d[3], b, disc, t;
    d[0] = ((x + 0.5) / size * 2.0 - 1.0) * 0.5; /* tan(fovy/2) = 0.5 */
    d[1] = (1.0 - (y + 0.5) / size * 2.0) * 0.5;
    d[2] = -1.0;
    normalize3(d);
    b = 3.0 * d[2]; /* eye (0,0,3): |e + t d|^2 = 1 */
    disc = b * b - 8.0;
    if (disc < 0.0)
        return 0;
    t = -b - sqrt(disc);
    P[0] = t * d[0]; P[1] = t * d[1]; P[2] = 3.0 + t * d[2];
    return 1;
}

/* RMSE of the GL image against a ray-cast of the canonical sphere, over
 * the pixels both cover. */
static double rmse_against_truth(const image *im, const sl_material *m, int halfway, int local)
{
    double sum = 0.0, P[3], e;
    long n = 0, i;
    int c;
    for (i = 0; i < (long)im->w * im->h; i++) {
        if (!im->mask[i] || !ray_sphere((int)(i % im->w), (int)(i / im->w), im->w, P))
            continue;
        for (c = 0; c < 3; c++) {
            e = equation8(P, P, m, c, halfway, local) - im->rgb[3 * i + c];
            sum += e * e;
            n++;
        }
    }
    assert_true(n > 3 * 100000);
    return sqrt(sum / (double)n);
}

static void test_phong_matches_the_ray_cast(void **state)
{
    fixture f;
    image a, b;
    double ra, rb;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 512, 512);
    add_sphere(&f, 64);
    f.s.opts.shading = SL_SHADE_PHONG;
    f.s.opts.specular = SL_SPECULAR_HALFWAY;
    f.s.opts.viewer = SL_VIEWER_INFINITE;
    a = render(&f.s, SL_GL_AUTO);
    f.s.opts.specular = SL_SPECULAR_REFLECT;
    f.s.opts.viewer = SL_VIEWER_LOCAL;
    b = render(&f.s, SL_GL_AUTO);
    ra = rmse_against_truth(&a, &f.mat[0], 1, 0);
    rb = rmse_against_truth(&b, &f.mat[0], 0, 1);
    print_message("RMSE against the ray-cast (8-bit units): halfway/infinite %.3f, reflect/local %.3f\n", ra, rb);
    if (ra > 1.0 || rb > 1.0)
        fail_msg("RMSE against the ray-cast: halfway/infinite %.3f, reflect/local %.3f", ra, rb);
    image_free(&a);
    image_free(&b);
    fixture_release(&f);
}

static void test_phong_reflect_and_halfway_differ(void **state)
{
    fixture f;
    image a, b;
    long i, big = 0;
    int maxd = 0;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 256, 256);
    add_sphere(&f, 32);
    f.s.opts.shading = SL_SHADE_PHONG;
    f.s.opts.specular = SL_SPECULAR_REFLECT;
    a = render(&f.s, SL_GL_AUTO);
    f.s.opts.specular = SL_SPECULAR_HALFWAY;
    b = render(&f.s, SL_GL_AUTO);
    assert_true(masks_equal(&a, &b));
    for (i = 0; i < 256L * 256 * 3; i++) {
        int d = abs((int)a.rgb[i] - (int)b.rgb[i]);
        big += d > 8;
        maxd = d > maxd ? d : maxd;
    }
    /* same n: the halfway highlight is wider (N.H varies half as fast) */
    assert_true(maxd >= 20);
    assert_true(big > covered(&a) * 3 / 200);
    image_free(&a);
    image_free(&b);
    fixture_release(&f);
}

static void test_mask_is_what_was_drawn(void **state)
{
    fixture f;
    image im;
    long i, n = 0;
    const uint8_t *bg;
    int c;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 200, 120);
    add_sphere(&f, 16);
    f.s.background = sl_v3(0.1f, 0.2f, 0.3f);
    im = render(&f.s, SL_GL_AUTO);
    /* the corner is background; GL rounds float(c*255) half to even, so
     * 0.3 may become 76 where sl_unorm8 gives 77 */
    bg = im.rgb;
    for (c = 0; c < 3; c++)
        assert_true(abs((int)bg[c] - (int)sl_unorm8(comp(f.s.background, c))) <= 1);
    for (i = 0; i < 200L * 120; i++) {
        int is_bg = memcmp(im.rgb + 3 * i, bg, 3) == 0;
        n += im.mask[i];
        if (im.mask[i] > 1 || is_bg == (im.mask[i] == 1))
            fail_msg("pixel %ld: mask %d, colour %d %d %d", i, im.mask[i],
                     im.rgb[3 * i], im.rgb[3 * i + 1], im.rgb[3 * i + 2]);
    }
    assert_true(n > 2000 && im.mask[0] == 0);
    image_free(&im);
    fixture_release(&f);
}

static void test_context_survives_resizing_and_shutdown(void **state)
{
    fixture f;
    image a, b, c, d;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 64, 48);
    add_sphere(&f, 12);
    a = render(&f.s, SL_GL_AUTO);
    f.s.width = f.s.height = 96;
    b = render(&f.s, SL_GL_AUTO);
    f.s.width = 64;
    f.s.height = 48;
    c = render(&f.s, SL_GL_AUTO);
    sl_gl_shutdown();
    sl_gl_shutdown();
    d = render(&f.s, SL_GL_AUTO);
    assert_true(covered(&b) > covered(&a));
    assert_memory_equal(a.rgb, c.rgb, 64 * 48 * 3);
    assert_memory_equal(a.rgb, d.rgb, 64 * 48 * 3);
    assert_memory_equal(a.mask, d.mask, 64 * 48);
    image_free(&a);
    image_free(&b);
    image_free(&c);
    image_free(&d);
    fixture_release(&f);
}

static void test_timing(void **state)
{
    fixture f;
    sl_error err;
    double ms = -1.0;
    char msg[600];
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 128, 128);
    add_sphere(&f, 16);
    if (sl_gl_time(&f.s, 3, &ms, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, msg, sizeof msg));
    assert_true(ms > 0.0 && ms < 10000.0);
    assert_int_equal(sl_gl_time(&f.s, 0, &ms, &err), SL_FAIL);
    fixture_release(&f);
}

/* The scene file of the canonical scene, when it is there. */
static void test_canonical_scene_file(void **state)
{
    sl_scene s;
    sl_error err;
    image im;
    double bx, by;
    char msg[600];
    (void)state;
    REQUIRE_GL();
    if (!tu_exists("models/sphere.scene"))
        skip();
    sl_scene_init(&s);
    if (sl_scene_load(&s, "models/sphere.scene", &err) != SL_OK || sl_scene_build(&s, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, msg, sizeof msg));
    im = render(&s, SL_GL_AUTO);
    brightest(&im, &bx, &by);
    assert_true(covered(&im) > 1000);
    assert_true(bx > s.width / 2.0 && by < s.height / 2.0);
    image_free(&im);
    sl_scene_release(&s);
}

static int teardown(void **state)
{
    (void)state;
    sl_gl_shutdown();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_renderer_is_llvmpipe),
        cmocka_unit_test(test_disc_has_the_silhouette_radius),
        cmocka_unit_test(test_highlight_where_the_analysis_puts_it),
        cmocka_unit_test(test_phong_matches_the_ray_cast),
        cmocka_unit_test(test_phong_reflect_and_halfway_differ),
        cmocka_unit_test(test_mask_is_what_was_drawn),
        cmocka_unit_test(test_context_survives_resizing_and_shutdown),
        cmocka_unit_test(test_timing),
        cmocka_unit_test(test_canonical_scene_file),
    };
    return cmocka_run_group_tests(tests, NULL, teardown);
}
