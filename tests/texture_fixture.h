/* texture_fixture.h — what the texture tests share (test_texture_render.c,
 * test_texture_truth.c): a checkerboard written as PPM, the tilted plane
 * as OBJ text and its scene, loading a scene, rendering one, and the CLI.
 * Include after <cmocka.h>, scanlit/scanlit.h and obj_fixture.h (whose
 * OBJ_FIXTURE_DIR names the folder the files go to). */
#ifndef SCANLIT_TEXTURE_FIXTURE_H
#define SCANLIT_TEXTURE_FIXTURE_H

#include <stdlib.h>
#include <sys/wait.h>

#define CLI SL_BUILD_DIR "/scanlit"

/* A w x h checkerboard of cells `cell` texels wide, colours a and b, the
 * top-left texel of the file a, written as PPM. */
static inline const char *write_checker(const char *name, int w, int h, int cell, const uint8_t a[3],
                                 const uint8_t b[3])
{
    uint8_t *rgb = malloc(3 * (size_t)w * (size_t)h);
    const char *p = tmp_path(name);
    sl_error err;
    int i, j;
    assert_non_null(rgb);
    for (j = 0; j < h; j++)
        for (i = 0; i < w; i++)
            memcpy(rgb + 3 * ((size_t)j * w + i), ((i / cell + j / cell) & 1) ? b : a, 3);
    assert_int_equal(sl_image_write_ppm(p, w, h, rgb, &err), SL_OK);
    free(rgb);
    return p;
}

static const uint8_t ORANGE[3] = {230, 120, 40}, BLUE[3] = {30, 60, 200};

/* The tilted plane: y = 0, x in [-4, 4], z from 3.5 (behind the eye:
 * clipped by the near plane) to -40, uv 0..8 across each way, normal up. */
#define PLANE_OBJ(mtl) \
    "mtllib " mtl "\nv -4 0 3.5\nv 4 0 3.5\nv 4 0 -40\nv -4 0 -40\n" \
    "vt 0 0\nvt 8 0\nvt 8 8\nvt 0 8\nvn 0 1 0\nusemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
#define PLANE_SCENE \
    "size 160 120\ncamera eye 0 1 3 at 0 0 -4 up 0 1 0 fovy 60 near 0.5 far 100\n" \
    "ambient 1 1 1\nmesh plane.obj\nshading phong\n"

static inline void load_scene(sl_scene *s, const char *name, const char *text)
{
    sl_error err;
    char buf[700];
    sl_scene_init(s);
    if (sl_scene_load(s, write_text(name, text), &err) != SL_OK ||
        sl_scene_build(s, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, buf, sizeof buf));
}


/* A render of a built scene: malloc'd RGB, coverage where depth < 1. */
static inline uint8_t *render(const sl_scene *s, uint8_t **mask, sl_render_stats *st)
{
    size_t n = (size_t)s->width * (size_t)s->height, i, sb = sl_scene_scratch_bytes(s);
    uint8_t *rgb = malloc(3 * n);
    float *z = malloc(n * sizeof *z);
    void *scratch = malloc(sb ? sb : 1);
    sl_framebuffer fb;
    sl_error err;
    assert_non_null(rgb);
    sl_framebuffer_init(&fb, s->width, s->height, rgb, z);
    assert_int_equal(sl_scene_render(s, &fb, scratch, sb, st, &err), SL_OK);
    if (mask) {
        *mask = malloc(n);
        for (i = 0; i < n; i++)
            (*mask)[i] = z[i] < 1.0f;
    }
    free(z);
    free(scratch);
    return rgb;
}

/* The CLI with args, its standard output into out (NULL: dropped). */
static inline int run_cli_to(const char *args, const char *out)
{
    char cmd[1024];
    int st;
    snprintf(cmd, sizeof cmd, "%s %s >%s 2>%s", CLI, args, out ? out : "/dev/null",
             tmp_path("cli_err.txt"));
    st = system(cmd);
    assert_true(st != -1 && WIFEXITED(st));
    return WEXITSTATUS(st);
}

static inline int run_cli(const char *args)
{
    return run_cli_to(args, NULL);
}


#endif
