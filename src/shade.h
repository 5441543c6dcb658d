/* shade.h — per-triangle shading state and the span loops (internal).
 *
 * A triangle reaches the span loops as planes: a(x,y) = a0 + dx*x + dy*y in
 * window coordinates, for depth, for 1/w and for each varying divided by w.
 * At a pixel, varying = (a/w)(x,y) / (1/w)(x,y): perspective-correct.  With
 * affine interpolation 1/w is set to 1 at every vertex and the same loops
 * interpolate screen-linearly.
 */
#ifndef SCANLIT_SHADE_H
#define SCANLIT_SHADE_H

#include "pipeline.h"

typedef struct sl_plane { float a0, dx, dy; } sl_plane;

typedef struct sl_tri {
    sl_shading mode;
    int side;                 /* 1: the back face of a two-sided triangle */
    int nvary;                /* varyings set up in vary[] */
    int sep_spec;             /* gouraud: vary holds colour then specular */
    sl_plane z, w, vary[6];
    sl_vec3 flat;             /* flat colour of this side */
    const sl_material *mat;   /* phong: material of this side */
} sl_tri;

void sl_tri_init(sl_tri *t, const sl_renderer *r, const sl_prim *p, int side);
/* Shades columns xl..xr of GL window row `row` (y up). */
void sl_shade_span(sl_renderer *r, const sl_tri *t, int row, int xl, int xr);

#endif
