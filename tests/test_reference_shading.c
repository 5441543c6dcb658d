/* test_reference_shading.c — the shading paths of the OpenGL reference
 * renderer (src/reference/gl_*.c).
 *
 * GL's own fixed function against the GLSL implementation of the same
 * equation (which proves the shaders compute GL's equation), flat shading
 * against colours worked out by hand for one triangle, culling, affine
 * interpolation, and what the reference refuses.  Every test skips when the
 * library was built without OSMesa.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "reference_fixture.h"

/* Extra lights and materials for the fixed-function cross-check. */
static void three_lights(fixture *f)
{
    sl_light *l = f->s.lights;
    l[0].diffuse = sl_v3(1.0f, 0.8f, 0.6f);
    l[0].k0 = 0.5f; l[0].k1 = 0.1f; l[0].k2 = 0.02f;
    l[1] = sl_light_default(); /* a spot from above, aimed at the sphere */
    l[1].position = sl_v3(0.0f, 3.0f, 2.0f);
    l[1].spot_direction = sl_v3(0.0f, -3.0f, -2.0f);
    l[1].spot_cutoff = 25.0f;
    l[1].spot_exponent = 8.0f;
    l[1].ambient = sl_v3(0.1f, 0.1f, 0.1f);
    l[2] = sl_light_default(); /* directional, with a cone it sits inside */
    l[2].kind = SL_LIGHT_DIRECTIONAL;
    l[2].position = sl_v3(-1.0f, 0.5f, 1.0f);
    l[2].diffuse = sl_v3(0.2f, 0.3f, 0.6f);
    l[2].spot_direction = sl_v3(1.0f, -0.5f, -1.0f);
    l[2].spot_cutoff = 60.0f;
    l[2].spot_exponent = 2.0f;
    f->s.nlights = 3;
    f->s.global_ambient = sl_v3(0.1f, 0.05f, 0.0f);
    f->mat[0].ke = sl_v3(0.05f, 0.0f, 0.1f);
    f->mat[0].kd = sl_v3(0.7f, 0.5f, 0.3f);
    f->mat[0].ks = sl_v3(0.6f, 0.6f, 0.9f);
    f->mat[0].n = 20.0f;
    f->s.opts.separate_specular = 1;
}

/* Fixed function and the GLSL version of the same equation, same scene. */
static void check_fixed_vs_glsl(fixture *f, const char *name)
{
    image a, b;
    int maxd;
    double share;
    long n;
    if (!strstr(sl_gl_method(&f->s, SL_GL_AUTO), "fixed function") ||
        !strstr(sl_gl_method(&f->s, SL_GL_SHADERS), "GLSL"))
        fail_msg("%s: drawn as %s / %s", name, sl_gl_method(&f->s, SL_GL_AUTO),
                 sl_gl_method(&f->s, SL_GL_SHADERS));
    a = render(&f->s, SL_GL_AUTO);
    b = render(&f->s, SL_GL_SHADERS);
    n = covered(&a);
    share = share_within(&a, &b, 1, &maxd);
    print_message("%s: %.4f%% of channels within 1 LSB, max %d\n", name, 100.0 * share, maxd);
    if (!masks_equal(&a, &b) || share < 0.999 || n < 1000) {
        tu_write_failure(name, a.w, a.h, b.rgb, a.rgb, NULL);
        fail_msg("%s: %.4f%% of channels within 1 LSB (max %d), %ld pixels, masks %s",
                 name, 100.0 * share, maxd, n, masks_equal(&a, &b) ? "equal" : "differ");
    }
    image_free(&a);
    image_free(&b);
}

/* Per-fragment two-sided lighting has no fixed-function twin; it must stay
 * close to Gouraud's (one side lit with the wrong material or normal is off
 * by tens of levels). */
static void check_phong_near_gouraud(fixture *f)
{
    image a, b;
    long i, n = 0;
    double sum = 0.0;
    f->s.opts.shading = SL_SHADE_GOURAUD;
    a = render(&f->s, SL_GL_AUTO);
    f->s.opts.shading = SL_SHADE_PHONG;
    b = render(&f->s, SL_GL_AUTO);
    for (i = 0; i < (long)a.w * a.h * 3; i++)
        if (a.mask[i / 3] && b.mask[i / 3]) {
            sum += abs((int)a.rgb[i] - (int)b.rgb[i]);
            n++;
        }
    print_message("two-sided Phong vs Gouraud: mean |difference| %.3f\n", sum / (double)n);
    if (!(sum / (double)n < 1.5)) {
        tu_write_failure("ref_phong_two_sided", a.w, a.h, b.rgb, a.rgb, NULL);
        fail_msg("two-sided Phong differs from Gouraud by %.2f on average", sum / (double)n);
    }
    f->s.opts.shading = SL_SHADE_GOURAUD;
    image_free(&a);
    image_free(&b);
}

static void test_glsl_equation_matches_fixed_function(void **state)
{
    fixture f;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 256, 256);
    add_sphere(&f, 32);
    f.s.opts.shading = SL_SHADE_GOURAUD;
    f.s.opts.specular = SL_SPECULAR_HALFWAY;
    f.s.opts.viewer = SL_VIEWER_INFINITE;
    check_fixed_vs_glsl(&f, "ref_gouraud_infinite");
    f.s.opts.viewer = SL_VIEWER_LOCAL;
    check_fixed_vs_glsl(&f, "ref_gouraud_local");
    three_lights(&f);
    check_fixed_vs_glsl(&f, "ref_gouraud_three_lights");
    f.s.opts.two_sided = 1;
    f.s.opts.cull_back = 0;
    f.mat[1].kd = sl_v3(0.2f, 0.9f, 0.3f);
    add_plane_back(&f, -60.0f, 8);
    check_fixed_vs_glsl(&f, "ref_gouraud_two_sided");
    check_phong_near_gouraud(&f);
    f.s.opts.shading = SL_SHADE_FLAT;
    f.s.opts.lighting = SL_LIGHTING_GL;
    check_fixed_vs_glsl(&f, "ref_flat_gl");
    fixture_release(&f);
}

/* One triangle, its vertex normals tilted apart, material 0. */
static const sl_vec3 tri_pos[3] = { { -1.0f, -1.0f, 0.0f }, { 1.0f, -0.8f, 0.2f }, { -0.2f, 1.0f, -0.3f } };
static const sl_vec3 tri_nrm[3] = { { -0.447214f, 0.0f, 0.894427f }, { 0.433555f, 0.260133f, 0.862738f },
                                    { 0.0f, 0.514496f, 0.857493f } };
static const uint32_t tri_idx[3] = { 0, 1, 2 };

static void add_triangle(fixture *f)
{
    sl_object *o = &f->obj[f->s.nobjects++];
    o->kind = SL_OBJ_MESH;
    o->material = 0;
    o->back_material = -1;
    o->model = sl_mat4_identity();
    o->mesh.pos = tri_pos;
    o->mesh.nrm = tri_nrm;
    o->mesh.nverts = 3;
    o->mesh.tri = tri_idx;
    o->mesh.ntris = 1;
    f->mat[0].ka = sl_v3(0.1f, 0.2f, 0.1f);
    f->mat[0].kd = sl_v3(0.5f, 0.3f, 0.6f);
    f->mat[0].ks = sl_v3(0.3f, 0.3f, 0.2f);
    f->mat[0].n = 10.0f;
}

/* Every covered pixel has the colour of the equation at P with normal N. */
static void check_uniform_colour(const fixture *f, const double P[3], const double N[3], const char *name)
{
    sl_render_opts eff = sl_render_opts_effective(&f->s.opts); /* GL lighting: halfway */
    const sl_render_opts *o = &eff;
    image im = render(&f->s, SL_GL_AUTO);
    long i, n = 0;
    int c;
    for (i = 0; i < (long)im.w * im.h; i++) {
        if (!im.mask[i])
            continue;
        n++;
        for (c = 0; c < 3; c++) {
            double want = equation8(P, N, &f->mat[0], c, o->specular == SL_SPECULAR_HALFWAY,
                                    o->viewer == SL_VIEWER_LOCAL);
            if (fabs(im.rgb[3 * i + c] - want) > 1.0)
                fail_msg("%s (%s): pixel %ld channel %d is %d, want %.0f", name,
                         sl_gl_method(&f->s, SL_GL_AUTO), i, c, im.rgb[3 * i + c], want);
        }
    }
    assert_true(n > 1000);
    image_free(&im);
}

static void test_flat_shading_lights_the_right_point(void **state)
{
    fixture f;
    double C[3], N[3], E1[3], E2[3], P2[3], N2[3];
    int k;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 128, 128);
    add_triangle(&f);
    for (k = 0; k < 3; k++) {
        double p0 = comp(tri_pos[0], k), p1 = comp(tri_pos[1], k), p2 = comp(tri_pos[2], k);
        C[k] = (p0 + p1 + p2) / 3.0;
        E1[k] = p1 - p0;
        E2[k] = p2 - p0;
        P2[k] = p2;
        N2[k] = comp(tri_nrm[2], k);
    }
    N[0] = E1[1] * E2[2] - E1[2] * E2[1];
    N[1] = E1[2] * E2[0] - E1[0] * E2[2];
    N[2] = E1[0] * E2[1] - E1[1] * E2[0];
    f.s.opts.shading = SL_SHADE_FLAT;
    f.s.opts.lighting = SL_LIGHTING_TEXTBOOK; /* once, at the centroid, face normal */
    f.s.opts.specular = SL_SPECULAR_REFLECT;
    f.s.opts.viewer = SL_VIEWER_LOCAL;
    check_uniform_colour(&f, C, N, "textbook flat");
    f.s.opts.lighting = SL_LIGHTING_GL; /* GL: the last vertex's colour, halfway form */
    check_uniform_colour(&f, P2, N2, "GL flat, reflect asked");
    f.s.opts.specular = SL_SPECULAR_HALFWAY;
    f.s.opts.viewer = SL_VIEWER_INFINITE;
    check_uniform_colour(&f, P2, N2, "GL flat, fixed function");
    fixture_release(&f);
}

static void test_cull_back_drops_back_faces(void **state)
{
    fixture f;
    image a, b;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 96, 96);
    add_plane_back(&f, -60.0f, 2);
    f.s.opts.shading = SL_SHADE_GOURAUD;
    f.s.opts.cull_back = 1;
    a = render(&f.s, SL_GL_AUTO);
    f.s.opts.cull_back = 0;
    b = render(&f.s, SL_GL_AUTO);
    assert_int_equal(covered(&a), 0);
    assert_true(covered(&b) > 1000);
    image_free(&a);
    image_free(&b);
    fixture_release(&f);
}

/* Screen-linear interpolation of a receding plane differs from GL's
 * perspective-correct one (or is refused with the documented message). */
static void check_affine(fixture *f, sl_shading shading)
{
    image a, b;
    long i, differ = 0;
    sl_error err;
    uint8_t *rgb = malloc((size_t)f->s.width * (size_t)f->s.height * 3);
    f->s.opts.shading = shading;
    f->s.opts.interp = SL_INTERP_AFFINE;
    if (sl_gl_render(&f->s, rgb, NULL, NULL, 0, &err) != SL_OK) {
        if (!strstr(err.msg, "no GL equivalent for --interp affine"))
            fail_msg("affine: %s", err.msg);
        free(rgb);
        return;
    }
    free(rgb);
    a = render(&f->s, SL_GL_AUTO);
    f->s.opts.interp = SL_INTERP_PERSPECTIVE;
    b = render(&f->s, SL_GL_AUTO);
    assert_true(masks_equal(&a, &b));
    for (i = 0; i < (long)a.w * a.h * 3; i++)
        differ += abs((int)a.rgb[i] - (int)b.rgb[i]) > 2;
    if (differ < 100)
        fail_msg("%s: affine and perspective differ in only %ld channels",
                 sl_gl_method(&f->s, SL_GL_AUTO), differ);
    image_free(&a);
    image_free(&b);
}

static void test_affine_interpolation(void **state)
{
    fixture f;
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 128, 128);
    add_plane_back(&f, 70.0f, 1);
    f.s.lights[0].position = sl_v3(0.0f, 1.0f, 1.5f);
    f.s.opts.specular = SL_SPECULAR_HALFWAY;
    check_affine(&f, SL_SHADE_GOURAUD);
    check_affine(&f, SL_SHADE_PHONG);
    fixture_release(&f);
}

static void expect_error(const fixture *f, const char *words)
{
    sl_error err;
    uint8_t rgb[3 * 16 * 16];
    sl_error_clear(&err);
    assert_int_equal(sl_gl_render(&f->s, rgb, NULL, NULL, 0, &err), SL_FAIL);
    if (!strstr(err.msg, words))
        fail_msg("error \"%s\" does not say \"%s\"", err.msg, words);
}

static void test_refuses_what_gl_cannot_draw(void **state)
{
    fixture f;
    static const uint32_t bad_idx[3] = { 0, 1, 3 };
    (void)state;
    REQUIRE_GL();
    fixture_init(&f, 16, 16);
    add_triangle(&f);
    f.s.lights[0].spot_cutoff = 120.0f;
    expect_error(&f, "spot cutoff");
    f.s.lights[0].spot_cutoff = 180.0f;
    f.obj[0].mesh.tri = bad_idx;
    expect_error(&f, "out of range");
    f.obj[0].mesh.tri = tri_idx;
    f.obj[0].mesh.pos = NULL;
    expect_error(&f, "not built");
    f.obj[0].mesh.pos = tri_pos;
    f.s.width = 0;
    expect_error(&f, "image size");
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
        cmocka_unit_test(test_glsl_equation_matches_fixed_function),
        cmocka_unit_test(test_flat_shading_lights_the_right_point),
        cmocka_unit_test(test_cull_back_drops_back_faces),
        cmocka_unit_test(test_affine_interpolation),
        cmocka_unit_test(test_refuses_what_gl_cannot_draw),
    };
    return cmocka_run_group_tests(tests, NULL, teardown);
}
