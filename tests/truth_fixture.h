/* truth_fixture.h — the scene the truth tests start from (the canonical scene, built
 * in code: textbook equation, reflect form, local viewer, back faces
 * culled) and small double-precision helpers, shared by test_truth.c,
 * test_truth_shapes.c and test_truth_mesh.c.  Include after testutil.h. */
#ifndef SCANLIT_TRUTH_FIXTURE_H
#define SCANLIT_TRUTH_FIXTURE_H

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scene.h"
#include "scanlit/truth.h"

#define PI 3.14159265358979323846

/* |a - b| <= eps, in double (cmocka 1.1 compares floats only). */
#define assert_near(a, b, eps)                                                            \
    do {                                                                                  \
        double a_ = (a), b_ = (b);                                                        \
        if (!(fabs(a_ - b_) <= (eps))) {                                                  \
            print_error("%s = %.17g, want %.17g (within %g)\n", #a, a_, b_, (double)(eps)); \
            fail();                                                                       \
        }                                                                                 \
    } while (0)

#define IMG_W 512
#define IMG_H 512

/* The scene points into its fixture: materials, objects; two images. */
typedef struct fixture {
    sl_scene s;
    sl_material mat[2];
    sl_object obj[2];
    uint8_t rgb[3 * IMG_W * IMG_H], mask[IMG_W * IMG_H];
    uint8_t rgb2[3 * IMG_W * IMG_H], mask2[IMG_W * IMG_H];
} fixture;

static inline sl_mat4 identity(void)
{
    sl_mat4 m;
    int i;
    for (i = 0; i < 16; i++)
        m.m[i] = i % 5 == 0 ? 1.0f : 0.0f;
    return m;
}

/* The canonical scene: unit sphere, eye (0,0,3), light (2,2,5), gray Ka .2 Kd .8 Ks 1 n 50,
 * textbook equation, reflect form, local viewer. */
static inline fixture *canonical(void)
{
    fixture *f = calloc(1, sizeof *f);
    sl_light *l;
    assert_non_null(f);
    sl_scene_init(&f->s);
    f->s.opts.specular = SL_SPECULAR_REFLECT;
    f->s.opts.viewer = SL_VIEWER_LOCAL;
    f->s.opts.lighting = SL_LIGHTING_TEXTBOOK;
    f->s.opts.cull_back = 1;
    f->s.opts.two_sided = 0;
    f->s.opts.separate_specular = 0;
    l = &f->s.lights[0];
    l->kind = SL_LIGHT_POINT;
    l->position = sl_v3(2, 2, 5);
    l->ambient = l->diffuse = l->specular = sl_v3(1, 1, 1);
    l->k0 = 1.0f;
    l->spot_direction = sl_v3(0, 0, -1);
    l->spot_cutoff = 180.0f;
    f->s.nlights = 1;
    strcpy(f->mat[0].name, "gray");
    f->mat[0].ka = sl_v3(0.2f, 0.2f, 0.2f);
    f->mat[0].kd = sl_v3(0.8f, 0.8f, 0.8f);
    f->mat[0].ks = sl_v3(1, 1, 1);
    f->mat[0].n = 50.0f;
    f->s.materials = f->mat;
    f->s.nmaterials = 1;
    f->obj[0].kind = SL_OBJ_SPHERE;
    f->obj[0].radius = 1.0f;
    f->obj[0].material = 0;
    f->obj[0].back_material = -1;
    f->obj[0].model = identity();
    f->obj[0].line = 7;
    f->s.objects = f->obj;
    f->s.nobjects = 1;
    return f;
}

static inline double tan_half(const sl_scene *s)
{
    return tan((double)s->camera.fovy_degrees * PI / 360.0);
}

/* World-space ray of pixel (x, y) for a camera on +z looking at the origin. */
static inline void world_ray(const sl_scene *s, int x, int y, double d[3])
{
    double th = tan_half(s);
    d[0] = (2.0 * (x + 0.5) / s->width - 1.0) * th * s->width / s->height;
    d[1] = (2.0 * (s->height - (y + 0.5)) / s->height - 1.0) * th;
    d[2] = -1.0;
}

static inline double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
static inline void v3d(sl_vec3 v, double o[3])
{
    o[0] = v.x; o[1] = v.y; o[2] = v.z;
}
static inline void unit3(double *a)
{
    double l = sqrt(dot3(a, a));
    a[0] /= l; a[1] /= l; a[2] /= l;
}

static inline sl_mat4 rot_x(double deg)
{
    sl_mat4 m = identity();
    double a = deg * PI / 180.0;
    m.m[5] = (float)cos(a); m.m[6] = (float)sin(a);
    m.m[9] = -(float)sin(a); m.m[10] = (float)cos(a);
    return m;
}

#endif
