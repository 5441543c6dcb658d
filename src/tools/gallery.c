/* gallery.c — the failure gallery: every stress scene with every shading
 * method, on one labelled contact sheet.
 *
 *     gallery [--thumb N] [--per-row N] -o OUT.png SCENE...
 *
 * Each scene is loaded, resized to a thumbnail N pixels wide (default 96;
 * the scene's aspect is kept, and `tess auto` follows the new size), built
 * once and rendered with each shading mode the library knows
 * (sl_shading_count / sl_shading_name, so new methods join by themselves).
 * A case is one block: its name (the scene file's name without .scene)
 * and what it shows (the scene file's "# shows: ..." comment, else its
 * first comment line) above a row of thumbnails, one per method, each
 * with the method's name under it.  Blocks fill rows of --per-row (default: as many as fit in
 * about 1600 pixels).  The sheet is written with sl_image_write (PNG or
 * PPM by the extension).  Exit status 0, or 1 with "file:line: message"
 * on stderr when a scene cannot be loaded, built or rendered.
 *
 *     gallery --textures [--thumb N] -o OUT.png
 *
 * draws the texturing figure instead: a checkerboard plane seen at a
 * grazing angle, texture coordinates interpolated perspective-correctly
 * and affinely side by side, then the same plane with a texture whose mip
 * levels are each one colour (level 0 red, 1 orange, 2 yellow, 3 green,
 * 4 cyan, 5 blue, 6 violet), drawn trilinear: the level each pixel reads.
 * The texture and the plane are made here; the colour is the texel itself
 * (Ka = 1, Kd = Ks = 0 under a white global ambient).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "font5x9.h"

#define MARGIN 12      /* around the sheet and between blocks */
#define GAP 4          /* between the thumbnails of a block */
#define LABEL 13       /* height of a text line with its spacing (FONT_HEIGHT + 4) */
#define TITLE 2        /* font scale of the title */

typedef struct sheet {
    int width, height;
    uint8_t *rgb;
    int thumb_w, thumb_h, nmodes, per_row, block_w, block_h;
} sheet;

static const uint8_t text_color[3] = {225, 225, 225};
static const uint8_t dim_color[3] = {150, 150, 150};
static const uint8_t frame_color[3] = {80, 80, 80};

static int fail(const sl_error *err)
{
    char buf[600];
    fprintf(stderr, "%s\n", sl_error_format(err, buf, sizeof buf));
    return 1;
}

/* The scene file's name without folder and ".scene", at most n-1 chars. */
static void case_name(const char *path, char *out, size_t n)
{
    const char *base = strrchr(path, '/');
    size_t len;
    base = base ? base + 1 : path;
    len = strlen(base);
    if (len > 6 && strcmp(base + len - 6, ".scene") == 0)
        len -= 6;
    if (len >= n)
        len = n - 1;
    memcpy(out, base, len);
    out[len] = 0;
}

/* What the case shows: the text after "# shows:" in the scene file, else
 * its first comment line, else nothing; at most n-1 chars. */
static void case_caption(const char *path, char *out, size_t n)
{
    char line[256], first[256] = "";
    FILE *f = fopen(path, "r");
    out[0] = 0;
    while (f && fgets(line, sizeof line, f)) {
        const char *t = line;
        line[strcspn(line, "\r\n")] = 0;
        if (line[0] != '#')
            continue;
        t = line + 1 + strspn(line + 1, " ");
        if (!first[0])
            snprintf(first, sizeof first, "%s", t);
        if (strncmp(t, "shows:", 6) == 0) {
            snprintf(out, n, "%s", t + 6 + strspn(t + 6, " "));
            break;
        }
    }
    if (f)
        fclose(f);
    if (!out[0])
        snprintf(out, n, "%s", first);
}

/* Text clipped to max_w pixels (cut at a whole glyph). */
static void label(sheet *sh, int x, int y, const char *text, const uint8_t *color, int max_w)
{
    char buf[128];
    size_t fit = (size_t)(max_w / FONT_ADVANCE), len = strlen(text);
    if (fit >= sizeof buf)
        fit = sizeof buf - 1;
    if (len > fit)
        len = fit;
    memcpy(buf, text, len);
    buf[len] = 0;
    font_draw(sh->rgb, sh->width, sh->height, x, y, buf, color, 1);
}

static void blit(sheet *sh, int x, int y, const uint8_t *img)
{
    int r, c;
    for (r = -1; r <= sh->thumb_h; r++)
        for (c = -1; c <= sh->thumb_w; c++) {
            uint8_t *p = sh->rgb + 3 * ((size_t)(y + r) * (size_t)sh->width + (size_t)(x + c));
            const uint8_t *q = frame_color;
            if (r >= 0 && r < sh->thumb_h && c >= 0 && c < sh->thumb_w)
                q = img + 3 * ((size_t)r * (size_t)sh->thumb_w + (size_t)c);
            p[0] = q[0];
            p[1] = q[1];
            p[2] = q[2];
        }
}

/* Renders one built scene with mode `mode` into rgb (thumbnail size). */
static int render_mode(sl_scene *s, int mode, uint8_t *rgb, float *depth, void *scratch,
                       size_t scratch_bytes, sl_error *err)
{
    sl_framebuffer fb;
    s->opts.shading = (sl_shading)mode;
    sl_framebuffer_init(&fb, s->width, s->height, rgb, depth);
    return sl_scene_render(s, &fb, scratch, scratch_bytes, NULL, err);
}

/* Draws case k (scene file path) into its block of the sheet. */
static int draw_case(sheet *sh, int k, const char *path, uint8_t *img, float *depth)
{
    int bx = MARGIN + (k % sh->per_row) * (sh->block_w + MARGIN);
    int by = MARGIN + TITLE * LABEL + LABEL + (k / sh->per_row) * (sh->block_h + MARGIN);
    char name[128], caption[160];
    sl_scene s;
    sl_error err;
    size_t sb;
    void *scratch;
    int m, rc = 0;
    if (sl_scene_load(&s, path, &err) != SL_OK)
        return fail(&err);
    s.width = sh->thumb_w;
    s.height = sh->thumb_h;
    if (sl_scene_build(&s, &err) != SL_OK) {
        sl_scene_release(&s);
        return fail(&err);
    }
    sb = sl_scene_scratch_bytes(&s);
    scratch = malloc(sb ? sb : 1);
    if (!scratch) {
        sl_scene_release(&s);
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    case_name(path, name, sizeof name);
    case_caption(path, caption, sizeof caption);
    label(sh, bx, by, name, text_color, sh->block_w);
    label(sh, bx, by + LABEL, caption, dim_color, sh->block_w);
    for (m = 0; m < sh->nmodes && !rc; m++) {
        int x = bx + m * (sh->thumb_w + GAP), y = by + 2 * LABEL;
        if (render_mode(&s, m, img, depth, scratch, sb, &err) != SL_OK) {
            rc = fail(&err);
            break;
        }
        blit(sh, x, y, img);
        label(sh, x, y + sh->thumb_h + 3, sl_shading_name((sl_shading)m), dim_color, sh->thumb_w);
    }
    free(scratch);
    sl_scene_release(&s);
    return rc;
}

/* Sizes the sheet for n cases; thumbnails thumb pixels wide, aspect of the first scene. */
static int sheet_init(sheet *sh, int n, int thumb, int per_row, const char *first)
{
    sl_scene s;
    sl_error err;
    int rows;
    if (sl_scene_load(&s, first, &err) != SL_OK)
        return fail(&err);
    sh->thumb_w = thumb;
    sh->thumb_h = thumb * s.height / s.width > 0 ? thumb * s.height / s.width : 1;
    sl_scene_release(&s);
    sh->nmodes = sl_shading_count();
    sh->block_w = sh->nmodes * thumb + (sh->nmodes - 1) * GAP;
    sh->block_h = 2 * LABEL + sh->thumb_h + LABEL + 2;
    sh->per_row = per_row > 0 ? per_row : (1600 - MARGIN) / (sh->block_w + MARGIN);
    if (sh->per_row < 1)
        sh->per_row = 1;
    if (sh->per_row > n)
        sh->per_row = n;
    rows = (n + sh->per_row - 1) / sh->per_row;
    sh->width = MARGIN + sh->per_row * (sh->block_w + MARGIN);
    sh->height = MARGIN + TITLE * LABEL + LABEL + rows * (sh->block_h + MARGIN);
    sh->rgb = malloc(3 * (size_t)sh->width * (size_t)sh->height);
    if (!sh->rgb) {
        fprintf(stderr, "out of memory for a %dx%d sheet\n", sh->width, sh->height);
        return 1;
    }
    memset(sh->rgb, 24, 3 * (size_t)sh->width * (size_t)sh->height);
    return 0;
}

static int usage(void)
{
    fprintf(stderr, "usage: gallery [--thumb N] [--per-row N] -o OUT.png SCENE...\n"
                    "       gallery --textures [--thumb N] -o OUT.png\n");
    return 2;
}

#define TEX 64 /* the figure's textures: 64 x 64, seven levels */

/* The checkerboard (8-texel cells) and its mip levels, in mem. */
static void checker_texture(sl_texture *t, uint8_t *mem)
{
    int i, j;
    for (j = 0; j < TEX; j++)
        for (i = 0; i < TEX; i++) {
            uint8_t *p = mem + 3 * (j * TEX + i);
            int on = (i / 8 + j / 8) & 1;
            p[0] = on ? 240 : 20;
            p[1] = on ? 240 : 40;
            p[2] = on ? 230 : 90;
        }
    sl_texture_init(t, SL_TEXEL_RGB888, TEX, TEX, mem);
    sl_texture_build_mips(t, mem + 3 * TEX * TEX);
}

/* The same chain with each level one colour (mem: level 0 and the mips). */
static void level_texture(sl_texture *t, uint8_t *mem)
{
    static const uint8_t colour[7][3] = {{230, 40, 40}, {240, 140, 30}, {235, 220, 40},
        {60, 200, 70}, {40, 200, 220}, {50, 80, 230}, {170, 70, 220}};
    uint8_t *p;
    int k;
    size_t i;
    checker_texture(t, mem); /* the sizes and pointers of the chain */
    for (k = 0; k < t->levels; k++)
        for (i = 0, p = (uint8_t *)(void *)(uintptr_t)t->texels[k];
             i < (size_t)t->width[k] * (size_t)t->height[k]; i++)
            memcpy(p + 3 * i, colour[k < 7 ? k : 6], 3);
}

/* The plane y = 0 from z = 3.5 (behind the eye) to -40, uv 0..8 each way,
 * seen from (0, 1, 3) towards (0, 0, -4): w x h pixels into rgb. */
static int draw_plane(const sl_texture *t, sl_interp interp, int w, int h, uint8_t *rgb,
                      float *depth, sl_error *err)
{
    static const sl_vec3 pos[4] = {{-4, 0, 3.5f}, {4, 0, 3.5f}, {4, 0, -40}, {-4, 0, -40}};
    static const sl_vec3 nrm[4] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    static const float uv[8] = {0, 0, 8, 0, 8, 8, 0, 8};
    static const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    sl_camera cam;
    sl_framebuffer fb;
    sl_render_opts o = sl_render_opts_default();
    sl_material m = sl_material_default();
    sl_renderer r;
    sl_mesh mesh;
    sl_mat4 id = sl_mat4_identity();
    memset(&mesh, 0, sizeof mesh);
    mesh.pos = pos;
    mesh.nrm = nrm;
    mesh.nverts = 4;
    mesh.tri = tri;
    mesh.ntris = 2;
    mesh.uv = uv;
    m.ka = sl_v3(1, 1, 1);
    m.kd = m.ks = sl_v3(0, 0, 0);
    m.map_kd = sl_texmap_of(t);
    cam.eye = sl_v3(0, 1, 3);
    cam.at = sl_v3(0, 0, -4);
    cam.up = sl_v3(0, 1, 0);
    cam.fovy_degrees = 60.0f;
    cam.znear = 0.5f;
    cam.zfar = 100.0f;
    o.interp = interp;
    o.filter = SL_FILTER_TRILINEAR;
    sl_framebuffer_init(&fb, w, h, rgb, depth);
    sl_framebuffer_clear(&fb, sl_v3(0.09f, 0.09f, 0.09f));
    sl_renderer_init(&r, &fb, &cam, NULL, 0, sl_v3(1, 1, 1), &o);
    return sl_draw_mesh(&r, &mesh, &id, &m, NULL, err);
}

static int textures_figure(const char *out, int thumb)
{
    static const char *const names[3] = {"perspective-correct", "affine",
                                         "mip level read (trilinear)"};
    static const char *const notes[3] = {"u/w, v/w and 1/w interpolated", "u, v screen-linear",
                                         "level 0 red, 2 yellow, 4 cyan, 6 violet"};
    uint8_t *mem = malloc(2 * 3 * (TEX * TEX + TEX * TEX / 2)), *img;
    int w = thumb * 5 / 2, h = w * 3 / 4, k, rc = 0;
    float *depth;
    sheet sh;
    sl_texture check, levels;
    sl_error err;
    memset(&sh, 0, sizeof sh);
    sh.thumb_w = w;
    sh.thumb_h = h;
    sh.width = MARGIN + 3 * (w + MARGIN);
    sh.height = MARGIN + TITLE * LABEL + LABEL + h + 3 * LABEL + MARGIN;
    sh.rgb = malloc(3 * (size_t)sh.width * (size_t)sh.height);
    img = malloc(3 * (size_t)w * (size_t)h);
    depth = malloc(sizeof *depth * (size_t)w * (size_t)h);
    if (!mem || !sh.rgb || !img || !depth) {
        fprintf(stderr, "out of memory\n");
        rc = 1;
    } else {
        memset(sh.rgb, 24, 3 * (size_t)sh.width * (size_t)sh.height);
        checker_texture(&check, mem);
        level_texture(&levels, mem + 3 * (TEX * TEX + TEX * TEX / 2));
        font_draw(sh.rgb, sh.width, sh.height, MARGIN, MARGIN, "texture coordinates and mip levels",
                  text_color, TITLE);
    }
    for (k = 0; k < 3 && !rc; k++) {
        int x = MARGIN + k * (w + MARGIN), y = MARGIN + TITLE * LABEL + LABEL;
        if (draw_plane(k == 2 ? &levels : &check, k == 1 ? SL_INTERP_AFFINE : SL_INTERP_PERSPECTIVE,
                       w, h, img, depth, &err) != SL_OK) {
            rc = fail(&err);
            break;
        }
        blit(&sh, x, y, img);
        label(&sh, x, y + h + 3, names[k], text_color, w);
        label(&sh, x, y + h + 3 + LABEL, notes[k], dim_color, w);
    }
    if (!rc && sl_image_write(out, sh.width, sh.height, sh.rgb, &err) != SL_OK)
        rc = fail(&err);
    if (!rc)
        printf("wrote %s: %dx%d\n", out, sh.width, sh.height);
    free(mem);
    free(img);
    free(depth);
    free(sh.rgb);
    return rc;
}

static int run(const char *out, char **scenes, int n, int thumb, int per_row)
{
    char title[160];
    sheet sh;
    sl_error err;
    uint8_t *img;
    float *depth;
    int k, rc = 0;
    if (sheet_init(&sh, n, thumb, per_row, scenes[0]))
        return 1;
    img = malloc(3 * (size_t)sh.thumb_w * (size_t)sh.thumb_h);
    depth = malloc(sizeof *depth * (size_t)sh.thumb_w * (size_t)sh.thumb_h);
    snprintf(title, sizeof title, "where methods fail: %d cases x %d methods", n, sh.nmodes);
    font_draw(sh.rgb, sh.width, sh.height, MARGIN, MARGIN, title, text_color, TITLE);
    if (!img || !depth) {
        fprintf(stderr, "out of memory\n");
        rc = 1;
    }
    for (k = 0; k < n && !rc; k++)
        rc = draw_case(&sh, k, scenes[k], img, depth);
    if (!rc && sl_image_write(out, sh.width, sh.height, sh.rgb, &err) != SL_OK)
        rc = fail(&err);
    if (!rc)
        printf("wrote %s: %d cases x %d methods, %dx%d\n", out, n, sh.nmodes, sh.width, sh.height);
    free(img);
    free(depth);
    free(sh.rgb);
    return rc;
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    int thumb = 96, per_row = 0, i = 1, textures = 0;
    for (; i < argc && argv[i][0] == '-'; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            out = argv[++i];
        else if (strcmp(argv[i], "--textures") == 0)
            textures = 1;
        else if (strcmp(argv[i], "--thumb") == 0 && i + 1 < argc)
            thumb = atoi(argv[++i]);
        else if (strcmp(argv[i], "--per-row") == 0 && i + 1 < argc)
            per_row = atoi(argv[++i]);
        else
            return usage();
    }
    if (textures && out && i == argc && thumb >= 8 && thumb <= 1024)
        return textures_figure(out, thumb);
    if (!out || i >= argc || thumb < 8 || thumb > 1024 || per_row < 0 || textures)
        return usage();
    return run(out, argv + i, argc - i, thumb, per_row);
}
