/* tess_auto.h — error-driven tessellation of the procedural shapes
 * (internal to src/scene).
 *
 * tess_auto.c refines a coarse base mesh of a sphere (a cube's faces
 * projected), a torus (an 8 x 4 grid) or a plane (one quad) by conforming
 * newest-vertex bisection; tess_error.c estimates, for one triangle, how far
 * the picture the renderer makes of it strays from the exact surface lit
 * exactly, for the scene's camera, lights, method and lighting equation.
 * Object space is the shape's own (centred at the origin, y up); the view
 * holds the object's matrices.  Nothing here prints.
 */
#ifndef SCANLIT_TESS_AUTO_H
#define SCANLIT_TESS_AUTO_H

#include "scanlit/scene.h"

/* What the estimator needs of the render, gathered once per object. */
typedef struct tess_view {
    sl_object_kind kind;
    double R, r;              /* sphere radius / torus radii */
    sl_mat4 mv, nm, mvp;      /* object -> eye, its normal matrix, object -> clip */
    double eye[3];            /* the eye in object space */
    sl_lighting env;
    sl_material front, back;
    sl_shading mode;
    int gl, sep, cull_back, two_sided, local_viewer;
    int width, height;
    float znear;
} tess_view;

/* One triangle's estimate. */
typedef struct tess_estimate {
    double sq;      /* squared error (8-bit steps) summed over the pixels it covers */
    double area;    /* the pixels it covers where it is shaded (0: culled, off screen) */
    double sag;     /* silhouette: pixels between its outline and the true one, else 0 */
} tess_estimate;

void tess_view_init(tess_view *v, const sl_scene *s, const sl_object *o);
/* The point of the exact surface nearest p (object space) and its unit
 * normal; q and n may not alias p. */
void tess_surface_project(const tess_view *v, const double p[3], double q[3], double n[3]);
void tess_estimate_tri(const tess_view *v, const sl_vec3 p[3], const sl_vec3 n[3],
                       tess_estimate *out);

/* The default target of `auto` (tessellation RMSE, 8-bit steps, over the
 * object's pixels) and the outline's allowed sag in pixels at that target
 * (a coarser target allows proportionally more: tess_auto.c). */
#define TESS_DEFAULT_ERROR 0.28
#define TESS_SAG_PX 0.1

/* Builds the object's `auto` mesh into *out for target error `target`
 * (0: the default).  Fails only for memory. */
int sl_tess_auto_mesh(const sl_scene *s, const sl_object *o, double target, sl_mesh *out,
                      sl_error *err);

#endif
