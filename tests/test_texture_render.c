/* test_texture_render.c — textured OBJ files (src/io/mtl_map.c,
 * texture_load.c) and their rendering (src/core/shade_tex.c): map
 * statements and their options, a missing map (a warning, drawn
 * untextured), malformed statements and hostile image files (one error
 * naming file and line, no image written); a white texture drawing the
 * same bytes as none in every method; GL_MODULATE's separate specular;
 * const RGB565 and gray texels as a firmware has them; scanlit probe on a
 * textured pixel.  (test_texture_truth.c holds the renders against the
 * truths.)  Every file is generated here, under out/test-tmp/texture_render/.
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
#include "scanlit/scanlit.h"
#define OBJ_FIXTURE_DIR "texture_render"
#include "obj_fixture.h"
#include "texture_fixture.h"

static void test_maps_read(void **state)
{
    sl_mesh m;
    sl_warnings w;
    sl_error err;
    const sl_material *mt;
    (void)state;
    write_checker("c.ppm", 16, 8, 4, ORANGE, BLUE);
    write_checker("s.ppm", 2, 2, 1, BLUE, ORANGE);
    write_text("maps.mtl", "newmtl m\nKd 1 1 1\n"
               "map_Kd -s 2 3 -o 0.5 0.25 -clamp on -bm 1 c.ppm\n"
               "map_Ka -s 4 c.ppm\nmap_Ks -o 0.5 -clamp off s.ppm\n");
    sl_warnings_clear(&w);
    if (sl_mesh_load_obj_warn(&m, write_text("maps.obj", PLANE_OBJ("maps.mtl")), 30.0f, &w, &err))
        fail_msg("%s", err.msg);
    assert_int_equal(m.ntextures, 2); /* c.ppm once, for two maps */
    assert_non_null(m.uv);
    assert_non_null(m.tri_material);
    mt = &m.materials[m.tri_material[0]];
    assert_true(mt->map_kd.tex == mt->map_ka.tex && mt->map_kd.tex != NULL);
    assert_true(mt->map_kd.scale[0] == 2.0f && mt->map_kd.scale[1] == 3.0f);
    assert_true(mt->map_kd.offset[0] == 0.5f && mt->map_kd.offset[1] == 0.25f);
    assert_int_equal(mt->map_kd.clamp, 1);
    assert_true(mt->map_ka.scale[0] == 4.0f && mt->map_ka.scale[1] == 1.0f); /* v defaults to 1 */
    assert_true(mt->map_ks.offset[0] == 0.5f && mt->map_ks.offset[1] == 0.0f);
    assert_int_equal(mt->map_ks.clamp, 0);
    assert_int_equal(mt->map_kd.tex->width[0], 16);
    assert_int_equal(mt->map_kd.tex->levels, 5); /* 16x8 8x4 4x2 2x1 1x1 */
    /* the file's top-left texel is the texture's (0, h-1): rows from the bottom */
    {
        sl_vec3 top_left = sl_texel(mt->map_kd.tex, 0, 0, 7), bottom_left = sl_texel(mt->map_kd.tex, 0, 0, 0);
        assert_true(top_left.x == 230.0f / 255.0f && top_left.z == 40.0f / 255.0f);
        /* the file's texel (0, 7): cells (0, 1), odd: blue */
        assert_true(bottom_left.x == 30.0f / 255.0f && bottom_left.z == 200.0f / 255.0f);
    }
    assert_int_equal(w.count, 1);
    expect_words("option warning", w.item[0].msg, "'-bm'|option read but not used");
    assert_int_equal(w.item[0].line, 3);
    sl_mesh_release(&m);
}

static void test_missing_map_is_a_warning(void **state)
{
    sl_scene a, b;
    sl_warnings w;
    sl_mesh m;
    sl_error err;
    uint8_t *ia, *ib;
    (void)state;
    write_text("gone.mtl", "newmtl m\nKd 0.5 0.7 0.9\n\nmap_Kd -s 2 2 no-such-file.png\n");
    write_text("bare.mtl", "newmtl m\nKd 0.5 0.7 0.9\n");
    sl_warnings_clear(&w);
    if (sl_mesh_load_obj_warn(&m, write_text("plane.obj", PLANE_OBJ("gone.mtl")), 30.0f, &w, &err))
        fail_msg("%s", err.msg);
    assert_int_equal(w.count, 1);
    assert_int_equal(w.item[0].line, 4);
    assert_non_null(strstr(w.item[0].file, "gone.mtl"));
    expect_words("missing map", w.item[0].msg, "warning: map_Kd: cannot open|no-such-file.png|"
                 "drawn without it");
    assert_null(m.materials[m.tri_material[0]].map_kd.tex);
    assert_int_equal(m.ntextures, 0);
    sl_mesh_release(&m);
    /* drawn as the material without the map */
    load_scene(&a, "gone.scene", PLANE_SCENE);
    write_text("plane.obj", PLANE_OBJ("bare.mtl"));
    load_scene(&b, "bare.scene", PLANE_SCENE);
    ia = render(&a, NULL, NULL);
    ib = render(&b, NULL, NULL);
    assert_memory_equal(ia, ib, 3 * (size_t)a.width * a.height);
    free(ia);
    free(ib);
    sl_scene_release(&a);
    sl_scene_release(&b);
}

/* Loading fails at the MTL's line `line` with the words in want. */
static void expect_mtl_error(const char *mtl, int line, const char *want)
{
    sl_mesh m;
    sl_error err;
    char where[64];
    write_text("bad.mtl", mtl);
    sl_error_clear(&err);
    assert_int_equal(sl_mesh_load_obj(&m, write_text("bad.obj", PLANE_OBJ("bad.mtl")), 30.0f, &err),
                     SL_FAIL);
    snprintf(where, sizeof where, "%.40s", mtl);
    if (!strstr(err.file, "bad.mtl") || err.line != line)
        fail_msg("%s: error at %s:%d, want bad.mtl:%d (%s)", where, err.file, err.line, line, err.msg);
    expect_words(where, err.msg, want);
}

static void test_bad_map_statements(void **state)
{
    (void)state;
    write_checker("c.ppm", 4, 4, 2, ORANGE, BLUE);
    expect_mtl_error("newmtl m\nmap_Kd\n", 2, "map_Kd takes a file name");
    expect_mtl_error("newmtl m\nmap_Kd -s c.ppm\n", 2, "map_Kd -s takes 1 to 3 numbers");
    expect_mtl_error("newmtl m\nmap_Ka -o 1 2 3 -4 c.ppm\n", 2, "unknown option '-4'");
    expect_mtl_error("newmtl m\nKd 1 1 1\nmap_Kd -clamp maybe c.ppm\n", 3, "-clamp takes on or off");
    expect_mtl_error("newmtl m\nmap_Ks -zz 1 c.ppm\n", 2, "unknown option '-zz'");
    expect_mtl_error("newmtl m\nmap_Kd -clamp c.ppm\n", 2, "-clamp takes on or off");
    expect_mtl_error("newmtl m\nmap_Kd -s 1 -clamp\n", 2, "takes a file name after its options");
    expect_mtl_error("map_Kd c.ppm\nnewmtl m\n", 1, "'map_Kd' before any newmtl");
    expect_mtl_error("newmtl m\nmap_Kd -imfchan\n", 2, "takes a file name after its options");
}

static void test_hostile_map_files(void **state)
{
    static const unsigned char png_huge[33] = {
        0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
        0x7f, 0xff, 0xff, 0xff, 0x7f, 0xff, 0xff, 0xff, 8, 2, 0, 0, 0, 0, 0, 0, 0};
    static const struct {
        const char *name, *data;
        size_t len;
        const char *want;
    } cases[] = {
        {"trunc.ppm", "P6\n64 64\n255\n\1\2\3\4", 17, "trunc.ppm"},
        {"huge.ppm", "P6\n100000 100000\n255\n", 21, "100000 x 100000|at most"},
        {"wide.ppm", "P6\n9000 1\n255\n", 14, "9000 x 1|at most 8192"},
        {"zero.ppm", "P6\n0 5\n255\n", 11, "zero.ppm"},
        {"short.png", "\x89PNG\r\n\x1a\n\0\0", 10, "short.png"},
        {"huge.png", (const char *)png_huge, sizeof png_huge, "2147483647 x 2147483647"},
        {".", NULL, 0, "is not a regular file"},     /* the folder itself */
        {"fifo.ppm", NULL, 0, "is not a regular file"}, /* never opened: it would block */
    };
    size_t i;
    char mtl[200], args[600], *err_text;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (cases[i].data)
            write_bytes(cases[i].name, cases[i].data, cases[i].len);
        else if (strcmp(cases[i].name, "fifo.ppm") == 0 && !tu_exists(tmp_path("fifo.ppm")))
            assert_int_equal(mkfifo(tmp_path("fifo.ppm"), 0600), 0);
        snprintf(mtl, sizeof mtl, "newmtl m\nKd 1 1 1\nmap_Kd %s\n", cases[i].name);
        expect_mtl_error(mtl, 3, cases[i].want);
        /* the CLI: one line naming the MTL and its line, exit 1, no image */
        remove(tmp_path("hostile.ppm"));
        snprintf(args, sizeof args, "render %s -o %s", tmp_path("bad.obj"), tmp_path("hostile.ppm"));
        assert_int_equal(run_cli(args), 1);
        assert_false(tu_exists(tmp_path("hostile.ppm")));
        err_text = tu_read_file(tmp_path("cli_err.txt"), NULL);
        assert_non_null(err_text);
        expect_words(cases[i].name, err_text, "bad.mtl:3: map_Kd");
        assert_non_null(strchr(err_text, '\n'));
        assert_true(strchr(err_text, '\n')[1] == 0); /* one line */
        free(err_text);
    }
}

/* Legal maps scanlit cannot use, one warning each and drawn without them:
 * a JPEG (or any file not PNG or binary PPM by its first bytes); and a
 * Windows exporter's `\` between folders, read as `/`. */
static void test_unsupported_format_and_windows_folders(void **state)
{
    sl_mesh m;
    sl_warnings w;
    sl_error err;
    (void)state;
    write_bytes("photo.jpg", "\xff\xd8\xff\xe0\0\x10JFIF", 10);
    mkdir(tmp_path("maps"), 0777);
    write_checker("maps/c.ppm", 4, 4, 2, ORANGE, BLUE);
    write_checker("c.ppm", 4, 4, 1, ORANGE, BLUE);
    write_text("odd.mtl", "newmtl m\nKd 1 1 1\nmap_Kd photo.jpg\nmap_Ks maps\\c.ppm\n"
               "map_Ka C:\\Users\\artist\\textures\\c.ppm\n");
    sl_warnings_clear(&w);
    if (sl_mesh_load_obj_warn(&m, write_text("odd.obj", PLANE_OBJ("odd.mtl")), 30.0f, &w, &err))
        fail_msg("%s", err.msg);
    assert_int_equal(w.count, 1);
    assert_int_equal(w.item[0].line, 3);
    expect_words("jpeg", w.item[0].msg, "warning: map_Kd|photo.jpg|not a PNG or binary PPM|"
                 "drawn without it");
    assert_null(m.materials[m.tri_material[0]].map_kd.tex);
    assert_non_null(m.materials[m.tri_material[0]].map_ks.tex); /* maps\c.ppm as maps/c.ppm */
    /* another machine's path: its last part beside the MTL (a c.ppm there) */
    assert_non_null(m.materials[m.tri_material[0]].map_ka.tex);
    assert_int_equal(m.ntextures, 2);
    sl_mesh_release(&m);
}

/* The plane with material text mtl, drawn with method mode and separate
 * specular sep, lit by one point light: its RGB. */
static uint8_t *plane_render(const char *mtl, sl_shading mode, int sep, int two_sided, int filter)
{
    sl_scene s;
    uint8_t *rgb;
    write_text("mod.mtl", mtl);
    write_text("plane.obj", PLANE_OBJ("mod.mtl"));
    load_scene(&s, "mod.scene", "size 96 72\ncamera eye 0 1 3 at 0 0 -4 up 0 1 0 fovy 60 near 0.5 far 100\n"
               "light point 1 3 1\nambient 0.1 0.1 0.1\nmesh plane.obj\n");
    s.opts.shading = mode;
    s.opts.separate_specular = sep;
    s.opts.two_sided = two_sided;
    s.opts.cull_back = !two_sided;
    s.opts.filter = filter;
    rgb = render(&s, NULL, NULL);
    sl_scene_release(&s);
    return rgb;
}

static void test_white_texture_draws_as_none(void **state)
{
    static const uint8_t WHITE[3] = {255, 255, 255};
    const size_t n = 3 * 96 * 72;
    int mode, sep;
    (void)state;
    write_checker("white.ppm", 8, 8, 4, WHITE, WHITE);
    for (mode = 0; mode < sl_shading_count(); mode++) /* (all six, or three without the fast ones) */
        for (sep = 0; sep < 2; sep++) {
            /* the fast methods shade textured triangles as Phong */
            sl_shading plain = mode > SL_SHADE_PHONG ? SL_SHADE_PHONG : (sl_shading)mode;
            uint8_t *t = plane_render("newmtl m\nKd 0.6 0.5 0.4\nKs 0.5 0.5 0.5\nNs 20\n"
                                      "map_Kd white.ppm\n", (sl_shading)mode, sep, sep, mode % 3);
            uint8_t *u = plane_render("newmtl m\nKd 0.6 0.5 0.4\nKs 0.5 0.5 0.5\nNs 20\n",
                                      plain, sep, sep, 0);
            if (memcmp(t, u, n) != 0) {
                tu_write_failure("white_texture", 96, 72, t, u, NULL);
                fail_msg("%s, separate specular %d: a white texture changed the image",
                         sl_shading_name((sl_shading)mode), sep);
            }
            free(t);
            free(u);
        }
}

/* GL_MODULATE: a black texture leaves flat and Gouraud black, but with
 * separate specular their specular colour, added after, stays: the image
 * of a material with no ambient or diffuse reflectance. */
static void test_modulate_separate_specular(void **state)
{
    static const uint8_t BLACK[3] = {0, 0, 0};
    const size_t n = 3 * 96 * 72;
    int mode;
    size_t i, lit = 0;
    (void)state;
    write_checker("black.ppm", 4, 4, 2, BLACK, BLACK);
    for (mode = SL_SHADE_FLAT; mode <= SL_SHADE_GOURAUD; mode++) {
        uint8_t *t = plane_render("newmtl m\nKa 0.5 0.5 0.5\nKd 0.8 0.8 0.8\nKs 0.5 0.5 0.5\nNs 0\n"
                                  "map_Kd black.ppm\n", (sl_shading)mode, 1, 0, 0);
        uint8_t *u = plane_render("newmtl m\nKa 0 0 0\nKd 0 0 0\nKs 0.5 0.5 0.5\nNs 0\n",
                                  (sl_shading)mode, 1, 0, 0);
        uint8_t *k = plane_render("newmtl m\nKa 0.5 0.5 0.5\nKd 0.8 0.8 0.8\nKs 0.5 0.5 0.5\nNs 0\n"
                                  "map_Kd black.ppm\n", (sl_shading)mode, 0, 0, 0);
        if (memcmp(t, u, n) != 0) {
            tu_write_failure("modulate_sep", 96, 72, t, u, NULL);
            fail_msg("%s: the separate specular is not what stays", sl_shading_name((sl_shading)mode));
        }
        for (i = 0; i < n; i++) {
            lit += t[i] > 0;
            assert_int_equal(k[i], 0); /* without it, the specular is modulated too */
        }
        free(t);
        free(u);
        free(k);
    }
    assert_true(lit > 100); /* a highlight was there to keep */
}

/* A firmware's texture: const texels (RGB565 or gray, no mip levels), a
 * mesh and material filled in code, an RGB565 framebuffer with 16-bit
 * depth drawn in bands of 7 rows.  The same bytes as the RGB888 texture of
 * the same colours drawn whole, for each filter (without mip levels
 * trilinear reads level 0 bilinearly). */
static void draw_code_plane(const sl_texture *t, int filter, sl_pixel_format f, int band_rows,
                            uint8_t *px)
{
    static const sl_vec3 pos[4] = {{-4, 0, 3.5f}, {4, 0, 3.5f}, {4, 0, -40}, {-4, 0, -40}};
    static const sl_vec3 nrm[4] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    static const float uv[8] = {0, 0, 8, 0, 8, 8, 0, 8};
    static const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    static uint16_t depth[64 * 48];
    const sl_mesh mesh = {pos, nrm, 4, tri, 2, NULL, NULL, 0, 0, uv, NULL, 0, NULL};
    sl_camera cam = {{0, 1, 3}, {0, 0, -4}, {0, 1, 0}, 60.0f, 0.5f, 100.0f};
    sl_render_opts o = sl_render_opts_default();
    sl_material m = sl_material_default();
    sl_light l = sl_light_default();
    sl_mat4 id = sl_mat4_identity();
    sl_framebuffer fb, band;
    sl_renderer r;
    sl_error err;
    int k, n = (48 + band_rows - 1) / band_rows;
    l.position = sl_v3(0, 3, -2);
    m.map_kd = sl_texmap_of(t);
    o.filter = filter;
    memset(&fb, 0, sizeof fb);
    fb.full_width = 64;
    fb.full_height = 48;
    fb.height = 48;
    fb.format = f;
    fb.color = px;
    fb.stride = sl_pixel_bytes(f) * 64;
    for (k = 0; k < n; k++) {
        sl_framebuffer_band(&fb, k, n, &band);
        band.depth = NULL;
        band.depth16 = depth;
        for (int i = 0; i < 64 * band.height; i++)
            depth[i] = 0xffff;
        sl_framebuffer_clear(&band, sl_v3(0, 0, 0));
        sl_renderer_init(&r, &band, &cam, &l, 1, sl_v3(0.1f, 0.1f, 0.1f), &o);
        assert_int_equal(sl_draw_mesh(&r, &mesh, &id, &m, NULL, &err), SL_OK);
    }
}

static void test_const_texels_for_a_firmware(void **state)
{
    static const uint16_t t565[16] = {0xF800, 0x001F, 0xF800, 0x001F, 0x001F, 0xF800, 0x001F,
        0xF800, 0xF800, 0x001F, 0xF800, 0x001F, 0x001F, 0xF800, 0x001F, 0xF800};
    static const uint8_t tgray[16] = {255, 0, 255, 0, 0, 255, 0, 255, 255, 0, 255, 0, 0, 255, 0, 255};
    uint8_t rgb[48], grgb[48], a[64 * 48 * 2], b[64 * 48 * 2];
    sl_texture t, u;
    int i, f;
    size_t lit = 0;
    (void)state;
    for (i = 0; i < 16; i++) { /* the same colours as RGB888 */
        rgb[3 * i] = t565[i] == 0xF800 ? 255 : 0;
        rgb[3 * i + 1] = 0;
        rgb[3 * i + 2] = t565[i] == 0x001F ? 255 : 0;
        memset(grgb + 3 * i, tgray[i], 3);
    }
    for (f = 0; f < 3; f++) {
        sl_texture_init(&t, SL_TEXEL_RGB565, 4, 4, t565);
        sl_texture_init(&u, SL_TEXEL_RGB888, 4, 4, rgb);
        draw_code_plane(&t, f, SL_RGB565, 7, a);
        draw_code_plane(&u, f, SL_RGB565, 48, b);
        assert_memory_equal(a, b, sizeof a);
        sl_texture_init(&t, SL_TEXEL_GRAY8, 4, 4, tgray);
        sl_texture_init(&u, SL_TEXEL_RGB888, 4, 4, grgb);
        draw_code_plane(&t, f, SL_GRAY8, 5, a);
        draw_code_plane(&u, f, SL_GRAY8, 48, b);
        assert_memory_equal(a, b, 64 * 48);
        for (i = 0; i < 64 * 48; i++)
            lit += a[i] > 0;
    }
    assert_true(lit > 64 * 48); /* the plane was drawn */
}

/* scanlit probe retraces a textured pixel (the coordinates, the level,
 * the texel and how it modulates) to the byte the render stores, in
 * each method it retraces, with the options that change the path. */
static void test_probe_retraces_textured_pixels(void **state)
{
    static const char *const opts[] = {"", "--separate-specular on", "--interp affine",
                                       "--filter bilinear --two-sided on --cull none",
                                       "--lighting gl --filter nearest"};
    static const int px[][2] = {{80, 100}, {40, 70}, {120, 110}, {10, 64}, {150, 90}};
    char args[700], *out;
    size_t i, j;
    int textured = 0;
    (void)state;
    write_checker("check.ppm", 64, 64, 8, ORANGE, BLUE);
    write_text("lit.mtl", "newmtl m\nKa 0.3 0.3 0.3\nKd 0.9 0.9 0.9\nKs 0.5 0.5 0.5\nNs 30\n"
               "map_Kd -s 1 1 -o 0.25 0 check.ppm\nmap_Ks -s 3 3 check.ppm\n");
    write_text("plane.obj", PLANE_OBJ("lit.mtl"));
    write_text("probe.scene", PLANE_SCENE "light point 0 3 -2\n");
    for (i = 0; i < sizeof opts / sizeof opts[0]; i++)
        for (j = 0; j < sizeof px / sizeof px[0]; j++) {
            snprintf(args, sizeof args, "probe %s %d %d %s", tmp_path("probe.scene"), px[j][0],
                     px[j][1], opts[i]);
            assert_int_equal(run_cli_to(args, tmp_path("probe.txt")), 0);
            out = tu_read_file(tmp_path("probe.txt"), NULL);
            assert_non_null(out);
            if (strstr(out, "DIFFERENT"))
                fail_msg("probe %d %d %s: the retrace differs from the render:\n%s", px[j][0],
                         px[j][1], opts[i], strstr(out, "== the pixel"));
            textured += strstr(out, "== texture") != NULL;
            free(out);
        }
    assert_true(textured >= 15); /* the pixels are on the plane */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_maps_read),
        cmocka_unit_test(test_missing_map_is_a_warning),
        cmocka_unit_test(test_bad_map_statements),
        cmocka_unit_test(test_hostile_map_files),
        cmocka_unit_test(test_unsupported_format_and_windows_folders),
        cmocka_unit_test(test_white_texture_draws_as_none),
        cmocka_unit_test(test_modulate_separate_specular),
        cmocka_unit_test(test_const_texels_for_a_firmware),
        cmocka_unit_test(test_probe_retraces_textured_pixels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

