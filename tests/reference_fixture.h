/* reference_fixture.h — scenes, images and the equation in double, shared by
 * the OpenGL reference tests (test_reference.c, test_reference_shading.c).
 * Include after the cmocka headers and testutil.h.  Everything is static
 * inline, so a test that uses only part of it compiles without warnings.
 */
#ifndef SCANLIT_REFERENCE_FIXTURE_H
#define SCANLIT_REFERENCE_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"
#include "scanlit/reference.h"

#define REQUIRE_GL()            \
    do {                        \
        if (!sl_gl_available()) \
            skip();             \
    } while (0)

/* A scene built in code: the canonical one by default. */
typedef struct fixture {
    sl_scene s;
    sl_material mat[2];
    sl_object obj[2];
} fixture;

static inline void fixture_init(fixture *f, int w, int h)
{
    sl_scene_init(&f->s);
    f->s.width = w;
    f->s.height = h;
    f->s.nlights = 1;
    f->s.lights[0] = sl_light_default();
    f->s.lights[0].position = sl_v3(2.0f, 2.0f, 5.0f);
    f->mat[0] = sl_material_default();
    f->mat[0].ka = sl_v3(0.2f, 0.2f, 0.2f);
    f->mat[0].kd = sl_v3(0.8f, 0.8f, 0.8f);
    f->mat[0].ks = sl_v3(1.0f, 1.0f, 1.0f);
    f->mat[0].n = 50.0f;
    f->mat[1] = f->mat[0];
    f->s.materials = f->mat;
    f->s.nmaterials = 2;
    memset(f->obj, 0, sizeof f->obj);
    f->s.objects = f->obj;
    f->s.nobjects = 0;
    f->s.opts = sl_render_opts_default();
    f->s.opts.cull_back = 1;
}

/* Adds a unit sphere, stacks x 2*stacks, material 0. */
static inline void add_sphere(fixture *f, int stacks)
{
    sl_object *o = &f->obj[f->s.nobjects++];
    sl_error err;
    o->kind = SL_OBJ_SPHERE;
    o->radius = 1.0f;
    o->material = 0;
    o->back_material = -1;
    o->model = sl_mat4_identity();
    assert_int_equal(sl_mesh_sphere(&o->mesh, 1.0f, stacks, 2 * stacks, &err), SL_OK);
}

static inline void fixture_release(fixture *f)
{
    int i;
    for (i = 0; i < f->s.nobjects; i++)
        if (f->obj[i].mesh.owned)
            sl_mesh_release(&f->obj[i].mesh);
}

typedef struct image {
    int w, h;
    uint8_t *rgb, *mask;
} image;

static inline image render(const sl_scene *s, sl_gl_pipeline p)
{
    image im;
    sl_error err;
    char msg[600];
    im.w = s->width;
    im.h = s->height;
    im.rgb = malloc((size_t)im.w * (size_t)im.h * 3);
    im.mask = malloc((size_t)im.w * (size_t)im.h);
    assert_non_null(im.rgb);
    assert_non_null(im.mask);
    if (sl_gl_render_pipeline(s, p, im.rgb, im.mask, NULL, 0, &err) != SL_OK)
        fail_msg("sl_gl_render: %s", sl_error_format(&err, msg, sizeof msg));
    return im;
}

static inline void image_free(image *im)
{
    free(im->rgb);
    free(im->mask);
}

static inline long covered(const image *im)
{
    long n = 0, i;
    for (i = 0; i < (long)im->w * im->h; i++)
        n += im->mask[i];
    return n;
}

/* Share of channels over pixels covered in both that differ by <= lsb. */
static inline double share_within(const image *a, const image *b, int lsb, int *max_diff)
{
    long i, n = 0, ok = 0;
    int c;
    *max_diff = 0;
    for (i = 0; i < (long)a->w * a->h; i++) {
        if (!a->mask[i] || !b->mask[i])
            continue;
        for (c = 0; c < 3; c++) {
            int d = abs((int)a->rgb[3 * i + c] - (int)b->rgb[3 * i + c]);
            ok += d <= lsb;
            n++;
            *max_diff = d > *max_diff ? d : *max_diff;
        }
    }
    return n ? (double)ok / (double)n : 0.0;
}

static inline int masks_equal(const image *a, const image *b)
{
    return memcmp(a->mask, b->mask, (size_t)a->w * (size_t)a->h) == 0;
}

static inline double comp(sl_vec3 v, int c)
{
    return c == 0 ? v.x : c == 1 ? v.y : v.z;
}

static inline void normalize3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= l; v[1] /= l; v[2] /= l;
}

/* The textbook equation in double for channel c at world-space point P with
 * normal N, one white point light at (2,2,5), the canonical eye (0,0,3):
 *   I = Ka*Ia + Kd*IL*max(N.L,0) + f*Ks*Is*spec,  f = N.L > 0
 *   spec = max(R.V,0)^n, R = 2(N.L)N - L;  halfway: max(N.H,0)^n
 * then clamped and rounded to 8 bits. */
static inline double equation8(const double P[3], const double Nin[3], const sl_material *m, int c,
                        int halfway, int local)
{
    double N[3], L[3], V[3], NdotL, base, I;
    int k;
    for (k = 0; k < 3; k++) {
        N[k] = Nin[k];
        L[k] = (k == 2 ? 5.0 : 2.0) - P[k];
        V[k] = local ? (k == 2 ? 3.0 : 0.0) - P[k] : (k == 2);
    }
    normalize3(N);
    normalize3(L);
    normalize3(V);
    NdotL = N[0] * L[0] + N[1] * L[1] + N[2] * L[2];
    I = comp(m->ka, c) + comp(m->kd, c) * (NdotL > 0.0 ? NdotL : 0.0);
    if (NdotL > 0.0) {
        double H[3] = { L[0] + V[0], L[1] + V[1], L[2] + V[2] }, R[3];
        normalize3(H);
        for (k = 0; k < 3; k++)
            R[k] = 2.0 * NdotL * N[k] - L[k];
        base = halfway ? N[0] * H[0] + N[1] * H[1] + N[2] * H[2]
                       : R[0] * V[0] + R[1] * V[1] + R[2] * V[2];
        I += comp(m->ks, c) * (base > 0.0 ? pow(base, (double)m->n) : 0.0);
    }
    I = I < 1.0 ? I : 1.0;
    return floor(I * 255.0 + 0.5);
}

/* An open plane turned so the camera sees its back, material 0 in front
 * and material 1 behind. */
static inline void add_plane_back(fixture *f, float degrees, int divisions)
{
    sl_object *o = &f->obj[f->s.nobjects++];
    sl_error err;
    o->kind = SL_OBJ_PLANE;
    o->size = 3.0f;
    o->material = 0;
    o->back_material = 1;
    o->model = sl_mat4_rotate(degrees, sl_v3(1.0f, 0.0f, 0.0f));
    assert_int_equal(sl_mesh_plane(&o->mesh, 3.0f, divisions, &err), SL_OK);
}

#endif
