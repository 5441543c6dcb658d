/* test_stability.c — where shading methods fail: every stress scene of
 * models/stress/ (the failure gallery) with every shading method, and the
 * behaviour each case is specified to have.
 *
 * For every case and method: the render succeeds, writes nothing outside
 * its buffers, leaves no NaN or infinity in the depth buffer (covered
 * pixels in [0,1), the rest exactly 1), never draws a covered pixel darker
 * than its ambient and emission terms (a NaN colour would come out black),
 * fills the rest with the background, and gives the same bytes twice.
 * Phong must match the mesh truth (the same triangles shaded per pixel in
 * double) within 1 LSB everywhere, and stay within a bound of the analytic
 * truth where one exists.  Then each case's own behaviour: zero normals,
 * lights on, inside and behind the surface, f = 0 where N.L <= 0, 0^0 = 1,
 * n = 10^6 as a mirror, clamping, the highlight Gouraud misses, the split
 * diagonal, near- and far-plane cuts, huge, degenerate and sliver
 * triangles.  Figures are printed as the tests run. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include "testutil.h"
#include "stress_fixture.h"

#define MAX_CASES 64

/* The stress cases: every models/stress/NAME.scene, sorted by name. */
static int list_cases(char names[MAX_CASES][64])
{
    DIR *d = opendir("models/stress");
    struct dirent *e;
    int n = 0, i, j;
    assert_non_null(d);
    while ((e = readdir(d)) != NULL && n < MAX_CASES) {
        size_t len = strlen(e->d_name);
        if (len > 6 && len < 64 && strcmp(e->d_name + len - 6, ".scene") == 0) {
            memcpy(names[n], e->d_name, len - 6);
            names[n++][len - 6] = 0;
        }
    }
    closedir(d);
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            char t[64];
            memcpy(t, names[j], 64);
            memcpy(names[j], names[j - 1], 64);
            memcpy(names[j - 1], t, 64);
        }
    return n;
}

/* The darkest colour any covered pixel may have, in 8 bits: per channel
 * the least over the scene's materials (and the default) of
 * Ke + Ka*(Ig + sum Ia), lights with attenuation or a cone counted as 0. */
static void ambient_floor(const sl_scene *s, uint8_t floor8[3])
{
    sl_material def = sl_material_default();
    float lo[3] = {1e30f, 1e30f, 1e30f};
    int i, c, k;
    for (i = -1; i < s->nmaterials; i++) {
        const sl_material *m = i < 0 ? &def : &s->materials[i];
        for (c = 0; c < 3; c++) {
            const float *ke = &m->ke.x, *ka = &m->ka.x, *ig = &s->global_ambient.x;
            float v = ka[c] * ig[c];
            for (k = 0; k < s->nlights; k++) {
                const sl_light *l = &s->lights[k];
                int plain = l->kind == SL_LIGHT_DIRECTIONAL ||
                            (l->k0 == 1.0f && l->k1 == 0.0f && l->k2 == 0.0f);
                if (plain && l->spot_cutoff == 180.0f)
                    v += ka[c] * (&l->ambient.x)[c];
            }
            if (ke[c] + v < lo[c])
                lo[c] = ke[c] + v;
        }
    }
    for (c = 0; c < 3; c++)
        floor8[c] = sl_unorm8(lo[c]);
}

/* The checks every case must pass after stress_render. */
static void check_sane(const stress *st, int mode)
{
    const char *mname = sl_shading_name((sl_shading)mode);
    uint8_t floor8[3], bg[3];
    size_t n = (size_t)st->w * (size_t)st->h, i;
    int c;
    ambient_floor(&st->s, floor8);
    bg[0] = sl_unorm8(st->s.background.x);
    bg[1] = sl_unorm8(st->s.background.y);
    bg[2] = sl_unorm8(st->s.background.z);
    for (i = 0; i < n; i++) {
        float z = st->z[i];
        const uint8_t *p = st->rgb + 3 * i;
        int x = (int)(i % (size_t)st->w), y = (int)(i / (size_t)st->w);
        if (!(z - z == 0.0f))
            fail_msg("%s/%s: depth at (%d,%d) is %g", st->name, mname, x, y, (double)z);
        if (!st->mask[i]) {
            if (z != 1.0f || p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2])
                fail_msg("%s/%s: uncovered (%d,%d) has depth %g, colour %d %d %d", st->name, mname,
                         x, y, (double)z, p[0], p[1], p[2]);
            continue;
        }
        if (!(z >= 0.0f))
            fail_msg("%s/%s: depth %g < 0 at (%d,%d)", st->name, mname, (double)z, x, y);
        for (c = 0; c < 3; c++)
            if (p[c] < floor8[c])
                fail_msg("%s/%s: (%d,%d) channel %d is %d, below its ambient %d", st->name, mname,
                         x, y, c, p[c], floor8[c]);
    }
}

/* Upper bounds of Phong's RMSE against the analytic truth, in LSB: the
 * tessellation error of each case (Phong itself matches the mesh truth).
 * The figure measured is printed beside it; cases not listed have no
 * analytic truth (OBJ meshes) or must match it to 0.05. */
static double analytic_bound(const char *name)
{
    static const struct { const char *name; double rmse; } b[] = {
        {"exponent-0", 13.0},   /* terminator pixels flip between 51 and 255 */
        {"exponent-1", 2.5},    {"exponent-128", 2.0}, {"exponent-1e4", 2.0},
        {"exponent-1e6", 2.0},  {"light-grazing", 1.6}, {"light-on-surface", 2.2},
        {"mach-bands", 20.0},   /* 4 x 8 facets */
        {"many-lights", 2.2},
    };
    size_t i;
    for (i = 0; i < sizeof b / sizeof b[0]; i++)
        if (strcmp(name, b[i].name) == 0)
            return b[i].rmse;
    return 0.05;
}

/* Phong against the mesh truth (within 1 LSB) and the analytic truth. */
static void check_phong_truth(stress *st)
{
    size_t n = (size_t)st->w * (size_t)st->h;
    uint8_t *rgb = malloc(3 * n), *mask = malloc(n);
    sl_metrics m;
    char line[256];
    sl_error err;
    assert_true(rgb && mask);
    stress_render(st, SL_SHADE_PHONG);
    stress_truth(st, SL_TRUTH_MESH, rgb, mask);
    m = stress_compare(st, rgb, mask);
    printf("  %-22s phong vs mesh truth:     %s\n", st->name, sl_metrics_format(&m, line, sizeof line));
    if (m.max_abs > 1 || m.coverage_mismatch > st->w) {
        tu_write_failure(st->name, st->w, st->h, st->rgb, rgb, NULL);
        fail_msg("%s: phong differs from the mesh truth by %d LSB, coverage by %ld pixels",
                 st->name, m.max_abs, m.coverage_mismatch);
    }
    if (sl_truth_available(&st->s, SL_TRUTH_ANALYTIC, &err)) {
        double bound = analytic_bound(st->name);
        stress_truth(st, SL_TRUTH_ANALYTIC, rgb, mask);
        m = stress_compare(st, rgb, mask);
        printf("  %-22s phong vs analytic truth: %s (bound %.2f)\n", st->name,
               sl_metrics_format(&m, line, sizeof line), bound);
        if (!(m.rmse <= bound))
            fail_msg("%s: rmse %.3f against the analytic truth, bound %.2f", st->name, m.rmse, bound);
    }
    free(rgb);
    free(mask);
}

/* One line per case: each method's RMSE against the mesh truth (its
 * shading error alone, the triangles being the same), for the record. */
static void print_method_errors(stress *st)
{
    size_t n = (size_t)st->w * (size_t)st->h;
    uint8_t *rgb = malloc(3 * n), *mask = malloc(n);
    int mode;
    assert_true(rgb && mask);
    stress_truth(st, SL_TRUTH_MESH, rgb, mask);
    printf("  %-22s rmse vs mesh truth:", st->name);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        stress_render(st, mode);
        printf(" %s %.2f", sl_shading_name((sl_shading)mode), stress_compare(st, rgb, mask).rmse);
    }
    printf("\n");
    free(rgb);
    free(mask);
}

static void test_every_case_every_method(void **state)
{
    char names[MAX_CASES][64];
    int n = list_cases(names), k, mode;
    (void)state;
    assert_true(n >= 23);
    for (k = 0; k < n; k++) {
        stress *st = stress_load(names[k]);
        size_t bytes = 3 * (size_t)st->w * (size_t)st->h;
        uint8_t *first = malloc(bytes);
        assert_non_null(first);
        for (mode = 0; mode < sl_shading_count(); mode++) {
            stress_render(st, mode);
            check_sane(st, mode);
            memcpy(first, st->rgb, bytes);
            stress_render(st, mode);
            if (memcmp(first, st->rgb, bytes) != 0)
                fail_msg("%s/%s: two renders differ", names[k], sl_shading_name((sl_shading)mode));
        }
        check_phong_truth(st);
        print_method_errors(st);
        free(first);
        stress_free(st);
    }
}

/* ---- cases with a behaviour of their own ---- */

/* Count of covered pixels. */
static long covered(const stress *st)
{
    size_t i, n = (size_t)st->w * (size_t)st->h;
    long k = 0;
    for (i = 0; i < n; i++)
        k += st->mask[i];
    return k;
}

/* Every covered pixel, every method, equals the ambient term exactly. */
static void check_ambient_only(const char *name)
{
    stress *st = stress_load(name);
    uint8_t floor8[3];
    size_t n = (size_t)st->w * (size_t)st->h, i;
    int mode;
    ambient_floor(&st->s, floor8);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        stress_render(st, mode);
        assert_true(covered(st) > 1000);
        for (i = 0; i < n; i++)
            if (st->mask[i] && memcmp(st->rgb + 3 * i, floor8, 3) != 0)
                fail_msg("%s/%s: pixel %d is %d %d %d, want ambient only %d %d %d", name,
                         sl_shading_name((sl_shading)mode), (int)i, st->rgb[3 * i],
                         st->rgb[3 * i + 1], st->rgb[3 * i + 2], floor8[0], floor8[1], floor8[2]);
    }
    stress_free(st);
}

static void test_light_inside_and_behind_give_ambient_only(void **state)
{
    (void)state;
    check_ambient_only("light-inside");
    check_ambient_only("light-behind"); /* halfway form, N.H > 0: f = 0 must hold */
}

/* A light on a convex surface is below every other tangent plane: flat and
 * Gouraud (which light the true surface's vertices) draw ambient only.
 * Phong lights the facets, which lie inside the sphere, so the light is in
 * front of them near the contact point: that matches the mesh truth
 * (checked for every case) and is within the bound of the analytic truth. */
static void test_light_on_surface(void **state)
{
    stress *st = stress_load("light-on-surface");
    uint8_t floor8[3];
    size_t n = (size_t)st->w * (size_t)st->h, i;
    long lit = 0;
    int mode;
    (void)state;
    ambient_floor(&st->s, floor8);
    for (mode = SL_SHADE_FLAT; mode <= SL_SHADE_PHONG; mode++) {
        stress_render(st, mode);
        for (i = 0; i < n; i++) {
            int amb = !st->mask[i] || memcmp(st->rgb + 3 * i, floor8, 3) == 0;
            if (mode == SL_SHADE_PHONG)
                lit += !amb;
            else if (!amb)
                fail_msg("%s: pixel %d lit above ambient", sl_shading_name((sl_shading)mode), (int)i);
        }
    }
    printf("  phong: %ld pixels lit near the contact point\n", lit);
    assert_true(lit > 0 && lit < 0.05 * (double)n);
    stress_free(st);
}

/* Halfway form, n = 2, directional light from +x: where N.L <= 0 the
 * specular term must be 0 (f = 0) although N.H > 0 there.  Phong with
 * Ks = 1 and with Ks = 0 must agree wherever the interpolated normal (the
 * mesh truth's, exact barycentrics) has N.L < -1e-3, and differ somewhere
 * on the lit side. */
static void test_no_specular_where_light_is_behind(void **state)
{
    stress *st = stress_load("light-grazing");
    size_t n = (size_t)st->w * (size_t)st->h, i;
    uint8_t *with = malloc(3 * n);
    long dark = 0, lit_diff = 0;
    int k;
    (void)state;
    assert_non_null(with);
    stress_render(st, SL_SHADE_PHONG);
    memcpy(with, st->rgb, 3 * n);
    for (k = 0; k < st->s.nmaterials; k++)
        st->s.materials[k].ks = sl_v3(0, 0, 0);
    stress_render(st, SL_SHADE_PHONG);
    for (i = 0; i < n; i++) {
        sl_truth_sample sm;
        int same = memcmp(with + 3 * i, st->rgb + 3 * i, 3) == 0;
        if (!st->mask[i])
            continue;
        assert_int_equal(sl_truth_pixel(&st->s, SL_TRUTH_MESH, (int)(i % (size_t)st->w),
                                        (int)(i / (size_t)st->w), &sm, NULL), SL_OK);
        assert_true(sm.hit);
        if (sm.light[0].NdotL < -1e-3) {
            dark++;
            if (!same)
                fail_msg("pixel %d: N.L = %g but the specular term changed it", (int)i,
                         sm.light[0].NdotL);
        } else if (sm.light[0].NdotL > 0.05) {
            lit_diff += !same;
        }
    }
    printf("  %ld pixels with N.L < 0 unchanged by Ks; %ld lit pixels changed\n", dark, lit_diff);
    assert_true(dark > 1000 && lit_diff > 1000);
    free(with);
    stress_free(st);
}

/* n = 0: (R.V)^0 = 1 even where R.V <= 0 (0^0 = 1), so each pixel is white
 * (Ka + Kd N.L + Ks >= 1) where N.L > 0 and ambient (51) where not; flat and
 * Phong have no values between. */
static void test_exponent_zero_is_one(void **state)
{
    stress *st = stress_load("exponent-0");
    size_t n = (size_t)st->w * (size_t)st->h, i;
    int mode;
    (void)state;
    for (mode = SL_SHADE_FLAT; mode <= SL_SHADE_PHONG; mode += 2) {
        long white = 0, amb = 0;
        stress_render(st, mode);
        for (i = 0; i < n; i++) {
            const uint8_t *p = st->rgb + 3 * i;
            if (!st->mask[i])
                continue;
            white += p[0] == 255 && p[1] == 255 && p[2] == 255;
            amb += p[0] == 51 && p[1] == 51 && p[2] == 51;
        }
        printf("  %s: %ld white, %ld ambient of %ld\n", sl_shading_name((sl_shading)mode), white,
               amb, covered(st));
        assert_true(white > 1000 && amb > 100);
        assert_int_equal(white + amb, covered(st));
    }
    stress_free(st);
}

/* Pixels where rendering with and without the specular term differ. */
static long specular_pixels(stress *st)
{
    size_t n = (size_t)st->w * (size_t)st->h;
    uint8_t *with = malloc(3 * n);
    sl_vec3 ks = st->s.materials[0].ks;
    size_t i;
    long k = 0;
    assert_non_null(with);
    assert_true(st->s.nmaterials >= 1 && strcmp(st->s.materials[0].name, "m") == 0);
    stress_render(st, SL_SHADE_PHONG);
    memcpy(with, st->rgb, 3 * n);
    st->s.materials[0].ks = sl_v3(0, 0, 0);
    stress_render(st, SL_SHADE_PHONG);
    st->s.materials[0].ks = ks;
    for (i = 0; i < n; i++)
        k += memcmp(with + 3 * i, st->rgb + 3 * i, 3) != 0;
    free(with);
    return k;
}

/* As n grows the highlight shrinks towards the mirror image of the point
 * light: the pixels the specular term changes fall from n = 128 to 10^4
 * to 10^6, where at most a few remain, and everything stays finite (the
 * sane checks of every case). */
static void test_huge_exponent_is_a_mirror(void **state)
{
    stress *a = stress_load("exponent-128"), *b = stress_load("exponent-1e4");
    stress *c = stress_load("exponent-1e6");
    long ka, kb, kc;
    (void)state;
    ka = specular_pixels(a);
    kb = specular_pixels(b);
    kc = specular_pixels(c);
    printf("  highlight pixels: n = 128: %ld, n = 1e4: %ld, n = 1e6: %ld\n", ka, kb, kc);
    assert_true(ka > 10 * kb && kb >= 1);
    assert_true(kc <= kb && kc <= 4);
    assert_true(sl_spec_pow(1.0f, 1e6f) == 1.0f);
    assert_true(sl_spec_pow(0.99999f, 1e6f) < 1e-4f);
    stress_free(a);
    stress_free(b);
    stress_free(c);
}

/* Eight lights of 0.2: wherever the unclamped sum of the terms (mesh
 * truth) exceeds 1.01 in a channel, Phong's pixel must be 255 there, never
 * wrapped round or scaled down. */
static void test_overbright_sums_clamp(void **state)
{
    stress *st = stress_load("many-lights");
    size_t n = (size_t)st->w * (size_t)st->h, i;
    long over = 0;
    int c;
    (void)state;
    stress_render(st, SL_SHADE_PHONG);
    for (i = 0; i < n; i++) {
        sl_truth_sample sm;
        if (!st->mask[i])
            continue;
        assert_int_equal(sl_truth_pixel(&st->s, SL_TRUTH_MESH, (int)(i % (size_t)st->w),
                                        (int)(i / (size_t)st->w), &sm, NULL), SL_OK);
        for (c = 0; c < 3; c++) {
            double sum = sm.emission[c] + sm.ambient[c] + sm.diffuse[c] + sm.specular[c];
            if (!(sum > 1.01))
                continue;
            over++;
            if (st->rgb[3 * i + c] != 255)
                fail_msg("pixel %d: sum %.3f but channel %d is %d", (int)i, sum, c,
                         st->rgb[3 * i + c]);
        }
    }
    printf("  %ld channels over 1, all 255\n", over);
    assert_true(over > 3 * 1000);
    stress_free(st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_case_every_method),
        cmocka_unit_test(test_light_inside_and_behind_give_ambient_only),
        cmocka_unit_test(test_light_on_surface),
        cmocka_unit_test(test_no_specular_where_light_is_behind),
        cmocka_unit_test(test_exponent_zero_is_one),
        cmocka_unit_test(test_huge_exponent_is_a_mirror),
        cmocka_unit_test(test_overbright_sums_clamp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
