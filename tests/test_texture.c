/* test_texture.c — textures (src/core/texture.c): texel formats, mip
 * levels, and nearest, bilinear and trilinear sampling with repeat and
 * clamp, -s and -o, each value computed by hand from the definitions in
 * scanlit/texture.h (GL 2.1, section 3.8.8); and coordinates no texture
 * has (huge, infinite, NaN) reading only texels of the level.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>
#include "scanlit/texture.h"

static void expect_v3(sl_vec3 got, float r, float g, float b, float tol)
{
    if (!(fabsf(got.x - r) <= tol && fabsf(got.y - g) <= tol && fabsf(got.z - b) <= tol))
        fail_msg("got (%.7f %.7f %.7f), want (%.7f %.7f %.7f)", (double)got.x, (double)got.y,
                 (double)got.z, (double)r, (double)g, (double)b);
}

static void expect_gray(sl_vec3 got, float want, float tol)
{
    expect_v3(got, want, want, want, tol);
}

/* 4 x 4 gray texels, value 16 i + 64 j + 1 at column i, row j. */
static uint8_t g44[16];
static void fill_g44(sl_texture *t)
{
    int i, j;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++)
            g44[4 * j + i] = (uint8_t)(16 * i + 64 * j + 1);
    sl_texture_init(t, SL_TEXEL_GRAY8, 4, 4, g44);
}

static void test_texel_formats(void **state)
{
    static const uint16_t w565[4] = {0xF800, 0x07E0, 0x001F, (uint16_t)(16u << 11 | 32u << 5 | 8u)};
    static const uint8_t rgb[6] = {255, 0, 51, 1, 2, 3};
    sl_texture t;
    (void)state;
    sl_texture_init(&t, SL_TEXEL_RGB565, 2, 2, w565);
    expect_v3(sl_texel(&t, 0, 0, 0), 1.0f, 0.0f, 0.0f, 0.0f);
    expect_v3(sl_texel(&t, 0, 1, 0), 0.0f, 1.0f, 0.0f, 0.0f);
    expect_v3(sl_texel(&t, 0, 0, 1), 0.0f, 0.0f, 1.0f, 0.0f);
    expect_v3(sl_texel(&t, 0, 1, 1), 16.0f / 31.0f, 32.0f / 63.0f, 8.0f / 31.0f, 0.0f);
    sl_texture_init(&t, SL_TEXEL_RGB888, 2, 1, rgb);
    expect_v3(sl_texel(&t, 0, 0, 0), 1.0f, 0.0f, 0.2f, 0.0f);
    expect_v3(sl_texel(&t, 0, 1, 0), 1.0f / 255.0f, 2.0f / 255.0f, 3.0f / 255.0f, 0.0f);
}

static void test_mip_levels(void **state)
{
    static uint8_t mem[64];
    static const uint8_t odd[15] = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140};
    sl_texture t;
    (void)state;
    assert_int_equal(sl_texture_mip_bytes(SL_TEXEL_RGB888, 4, 4), 2 * 2 * 3 + 3);
    assert_int_equal(sl_texture_mip_bytes(SL_TEXEL_GRAY8, 5, 3), 2 * 1 + 1);
    assert_int_equal(sl_texture_mip_bytes(SL_TEXEL_RGB565, 1, 8), (4 + 2 + 1) * 2);
    assert_int_equal(sl_texture_mip_bytes(SL_TEXEL_RGB888, 0, 4), 0);
    assert_int_equal(sl_texture_mip_bytes(SL_TEXEL_RGB888, SL_MAX_TEXTURE_SIDE + 1, 4), 0);
    fill_g44(&t);
    sl_texture_build_mips(&t, mem);
    assert_int_equal(t.levels, 3);
    assert_int_equal(t.width[1], 2);
    assert_int_equal(t.height[2], 1);
    /* level 1 texel (0,0): (1 + 17 + 65 + 81 + 2) / 4 = 41 (integer division) */
    assert_int_equal(((const uint8_t *)t.texels[1])[0], 41);
    /* (1,1): (161 + 177 + 225 + 241 + 2) / 4 = 201 */
    assert_int_equal(((const uint8_t *)t.texels[1])[3], 201);
    /* level 2: (41 + 73 + 169 + 201 + 2) / 4 = 121 */
    assert_int_equal(((const uint8_t *)t.texels[2])[0], 121);
    /* 5 x 3 -> 2 x 1 -> 1 x 1: the last column and row are left out */
    sl_texture_init(&t, SL_TEXEL_GRAY8, 5, 3, odd);
    sl_texture_build_mips(&t, mem);
    assert_int_equal(t.levels, 3);
    assert_int_equal(((const uint8_t *)t.texels[1])[0], (0 + 10 + 50 + 60 + 2) / 4);
    assert_int_equal(((const uint8_t *)t.texels[1])[1], (20 + 30 + 70 + 80 + 2) / 4);
    /* 2 x 1 -> 1 x 1: the one row counts twice, (30 + 50 + 30 + 50 + 2) / 4 */
    assert_int_equal(((const uint8_t *)t.texels[2])[0], 40);
}

static void test_nearest_wrap_and_clamp(void **state)
{
    sl_texture t;
    sl_texmap m;
    (void)state;
    fill_g44(&t);
    m = sl_texmap_of(&t);
    /* u = 0.3: floor(1.2) = 1; v = 0.6: floor(2.4) = 2 -> 16 + 128 + 1 */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_NEAREST, 0.3f, 0.6f, 0.0f), 145.0f / 255.0f, 0.0f);
    /* repeat: u = 1.3 is 0.3 again; u = -0.1: floor(-0.4) = -1 -> column 3 */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_NEAREST, 1.3f, 0.6f, 0.0f), 145.0f / 255.0f, 0.0f);
    expect_gray(sl_texmap_sample(&m, SL_FILTER_NEAREST, -0.1f, 0.0f, 0.0f), 49.0f / 255.0f, 0.0f);
    m.clamp = 1; /* -clamp on: column 0 below, column 3 above */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_NEAREST, -0.1f, 0.0f, 0.0f), 1.0f / 255.0f, 0.0f);
    expect_gray(sl_texmap_sample(&m, SL_FILTER_NEAREST, 7.0f, 9.0f, 0.0f), 241.0f / 255.0f, 0.0f);
    /* -s 2 1 -o 0.25 0: u = 0.3 -> 0.85 -> column 3; v = 0.6 -> row 2 */
    m.clamp = 0;
    m.scale[0] = 2.0f;
    m.offset[0] = 0.25f;
    expect_gray(sl_texmap_sample(&m, SL_FILTER_NEAREST, 0.3f, 0.6f, 0.0f), 177.0f / 255.0f, 0.0f);
}

static void test_bilinear_by_hand(void **state)
{
    /* 2 x 2: T00 = 0, T10 = 255, T01 = 51, T11 = 153 (row j = 1 is v above 1/2) */
    static const uint8_t g[4] = {0, 255, 51, 153};
    sl_texture t;
    sl_texmap m;
    (void)state;
    sl_texture_init(&t, SL_TEXEL_GRAY8, 2, 2, g);
    m = sl_texmap_of(&t);
    /* (0.375, 0.625): x = 0.25, y = 0.75, so a = 0.25, b = 0.75:
     * 0.75*0.25*0 + 0.25*0.25*1 + 0.75*0.75*0.2 + 0.25*0.75*0.6 = 0.2875 */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_BILINEAR, 0.375f, 0.625f, 0.0f), 0.2875f, 1e-6f);
    /* at a texel's centre, that texel alone */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_BILINEAR, 0.75f, 0.25f, 0.0f), 1.0f, 1e-6f);
    /* (0, 0.25): x = -0.5: columns -1 (wrapped to 1) and 0, half each */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_BILINEAR, 0.0f, 0.25f, 0.0f), 0.5f, 1e-6f);
    m.clamp = 1; /* ... clamped: column 0 twice */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_BILINEAR, 0.0f, 0.25f, 0.0f), 0.0f, 1e-6f);
    /* -o 0.25 0.25 moves (0.125, 0.375) onto the centre of texel (1,1): 0.6 */
    m.clamp = 0;
    m.offset[0] = m.offset[1] = 0.25f;
    expect_gray(sl_texmap_sample(&m, SL_FILTER_BILINEAR, 0.5f, 0.5f, 0.0f), 0.6f, 1e-6f);
}

static void test_trilinear_levels(void **state)
{
    static uint8_t mem[64];
    sl_texture t;
    sl_texmap m;
    float lambda;
    (void)state;
    fill_g44(&t);
    sl_texture_build_mips(&t, mem);
    m = sl_texmap_of(&t);
    /* du/dx = 1/4: one texel a pixel, lambda = 0: magnified, bilinear of level 0 */
    lambda = sl_texmap_lod(&m, 0.25f, 0.0f, 0.0f, 0.25f);
    assert_true(fabsf(lambda) < 1e-6f);
    expect_gray(sl_texmap_sample(&m, SL_FILTER_TRILINEAR, 0.375f, 0.375f, lambda), 
                sl_texmap_sample(&m, SL_FILTER_BILINEAR, 0.375f, 0.375f, 0.0f).x, 0.0f);
    /* rho = max(|(du/dx, dv/dx)|, |(du/dy, dv/dy)|) in texels: (3, 4) is 5 */
    lambda = sl_texmap_lod(&m, 0.75f, 1.0f, 0.25f, 0.0f);
    assert_true(fabsf(lambda - log2f(5.0f)) < 1e-6f);
    /* -s 2: twice the texels a pixel, one level more */
    m.scale[0] = m.scale[1] = 2.0f;
    assert_true(fabsf(sl_texmap_lod(&m, 0.25f, 0.0f, 0.0f, 0.0f) - 1.0f) < 1e-6f);
    m.scale[0] = m.scale[1] = 1.0f;
    /* lambda = 1: level 1 alone; at (0.25, 0.25), the centre of its texel (0,0): 41 */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_TRILINEAR, 0.25f, 0.25f, 1.0f), 41.0f / 255.0f, 1e-6f);
    /* lambda = 1.25: 0.75 level 1 + 0.25 level 2 (121, one texel) */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_TRILINEAR, 0.25f, 0.25f, 1.25f),
                (0.75f * 41.0f + 0.25f * 121.0f) / 255.0f, 1e-6f);
    /* beyond the chain: the last level */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_TRILINEAR, 0.9f, 0.1f, 9.0f), 121.0f / 255.0f, 1e-6f);
    /* lambda = 0.5 between level 0 and 1 at (0.25, 0.25): level 0 there is the
     * mean of texels (0,0) (1,0) (0,1) (1,1) = (1 + 17 + 65 + 81) / 4 = 41 also */
    expect_gray(sl_texmap_sample(&m, SL_FILTER_TRILINEAR, 0.25f, 0.25f, 0.5f), 41.0f / 255.0f, 1e-6f);
    assert_int_equal(sl_texmap_level(&m, 0.4f), 0);
    assert_int_equal(sl_texmap_level(&m, 0.6f), 1);
    assert_int_equal(sl_texmap_level(&m, 30.0f), 2);
    /* no derivative: -inf, magnified */
    assert_true(sl_texmap_lod(&m, 0.0f, 0.0f, 0.0f, 0.0f) < -1e30f);
}

static void test_hostile_coordinates(void **state)
{
    static uint8_t mem[64];
    const float bad[] = {1e30f, -1e30f, INFINITY, -INFINITY, NAN, 3e9f, -2.5e9f};
    sl_texture t;
    sl_texmap m;
    size_t i, j;
    int f;
    (void)state;
    fill_g44(&t);
    sl_texture_build_mips(&t, mem);
    m = sl_texmap_of(&t);
    for (f = 0; f < 3; f++)
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
            for (j = 0; j < sizeof bad / sizeof bad[0]; j++)
                for (m.clamp = 0; m.clamp < 2; m.clamp++) {
                    sl_vec3 c = sl_texmap_sample(&m, (sl_tex_filter)f, bad[i], bad[j], bad[j]);
                    /* a texel's value or a mean of some: within 0..1, not NaN */
                    assert_true(c.x >= 0.0f && c.x <= 1.0f);
                }
    assert_true(sl_texmap_lod(&m, INFINITY, 0.0f, 0.0f, 0.0f) == 64.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_texel_formats),
        cmocka_unit_test(test_mip_levels),
        cmocka_unit_test(test_nearest_wrap_and_clamp),
        cmocka_unit_test(test_bilinear_by_hand),
        cmocka_unit_test(test_trilinear_levels),
        cmocka_unit_test(test_hostile_coordinates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
