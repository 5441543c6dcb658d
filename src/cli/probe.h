/* probe.h — `scanlit probe`: one pixel's computation, step by step (internal).
 *
 * probe_find.c follows the render path for one pixel of a built scene, with
 * the scene's shading method: it draws the scene into a one-row band with
 * the library (which gives the pixel scanlit renders, and in the scratch
 * buffer every vertex as the vertex stage transformed it), then walks every
 * triangle itself — clipping, window coordinates snapped to 1/256 pixel,
 * the fill rule, the span and its stepped interpolants, the depth test
 * "less" — to find the fragment that is visible and its weights, and shades
 * that fragment with the span loop's own arithmetic.  probe_cmd.c does this
 * once per method (each built on its own: `tess auto` depends on the
 * method) and probe_print.c prints it.
 */
#ifndef SCANLIT_PROBE_H
#define SCANLIT_PROBE_H

#include "cli.h"
#include "scanlit/truth.h"
#include "core/pipeline.h"

#define PROBE_METHODS 3 /* flat, gouraud, phong: the methods retraced */

/* The visible fragment: which triangle, where it landed, its weights. */
typedef struct probe_frag {
    int object, triangle;
    int clipped;             /* 1: a fan piece of the clipped polygon */
    int piece, npoly;        /* fan piece (poly[0], poly[piece], poly[piece+1]) of npoly */
    int back;                /* clockwise on screen (drawn because culling is off) */
    int side;                /* 1: lit as the back side (two-sided) */
    int order[3];            /* counter-clockwise vertex k is fan vertex order[k] */
    sl_setup s;              /* window coordinates, counter-clockwise */
    int64_t E[3], bias[3];   /* edge v_k -> v_k+1 at the pixel centre, fill-rule bias */
    int64_t area2;           /* E[0] + E[1] + E[2]: twice the area, 1/256 px units squared */
    double bary[3];          /* screen-space weights of v_0..v_2 (unsnapped positions) */
    double persp[3];         /* perspective-correct weights */
    int xl;                  /* first column of the triangle's span in this row */
    float z;                 /* depth at the pixel, stepped as the span loop does */
} probe_frag;

/* One method's result at the pixel. */
typedef struct probe_shade {
    sl_shading mode;
    int nvary;               /* varyings of this side the span loop interpolates */
    float vert[3][6];        /* their values at the counter-clockwise vertices */
    float q[6], w;           /* stepped (q = a/w, w = 1/w) at the pixel */
    sl_vec3 P, N;            /* phong: interpolated position, normal before normalizing */
    sl_vec3 face_P, face_N;  /* flat: the point and normal the face is lit with */
    const sl_material *mat;  /* material of the side lit */
    int tex;                 /* 1: textured (shade_tex.c): the texel modulates */
    float uv[2], duv[4];     /* (u, v) at the pixel; du/dx dv/dx du/dy dv/dy */
    float lambda;            /* trilinear: log2 of the texels a pixel spans (map_Kd's) */
    sl_vec3 texel;           /* map_Kd's texel (1 1 1 without the map) */
    sl_vec3 color;           /* what the span loop hands the framebuffer */
    uint8_t rgb[3];          /* as stored in RGB888 */
} probe_shade;

typedef struct probe_ctx {
    const sl_scene *scene;
    int x, y;                /* the pixel, row 0 at the top */
    int row;                 /* GL window row (y up) */
    sl_framebuffer fb;       /* no memory: gives r the image size */
    sl_renderer r;           /* lighting, matrices, options of the scene */
    float gx, gy;            /* guard band, clip-space units of w */
    sl_xvertex **xv;         /* per object: its transformed vertices */
    long nfrags;             /* fragments at the pixel (before the depth test) */
    long npassed;            /* of those, how many passed it when drawn */
    int found;
    probe_frag hit;
    uint8_t rendered[3];     /* what scanlit renders there with the scene's method */
    probe_shade shade;       /* the method retraced (Phong for one not retraced) */
} probe_ctx;

/* One line of the side-by-side table. */
typedef struct probe_row {
    sl_shading mode;
    long triangles;          /* in the scene as built for this method */
    uint8_t probe[3];        /* the retraced value (the background if uncovered) */
    uint8_t render[3];       /* what scanlit renders */
    int retraced;            /* 0: a method probe does not retrace (probe[] unset) */
} probe_row;

/* Fills c for pixel (x, y) of built scene s, with s->opts.shading; prints
 * and returns the exit status on failure, 0 on success.  probe_release
 * frees what it holds. */
int probe_run(probe_ctx *c, const sl_scene *s, int x, int y);
void probe_release(probe_ctx *c);
/* The table row c gives. */
void probe_row_of(const probe_ctx *c, probe_row *row);

/* The Gouraud colour of a vertex lit with material m at P with normal N
 * (clamped as the vertex stage clamps it; separate specular: colour and
 * specular apart in c[0], c[1]). */
void probe_vertex_color(const probe_ctx *c, const sl_material *m, sl_vec3 P, sl_vec3 N,
                        sl_vec3 out[2]);
/* The material triangle t of object obj is lit with on side `side`. */
const sl_material *probe_material(const probe_ctx *c, int obj, int t, int side);

/* Prints c's computation step by step, then the table (rows per method). */
void probe_print(const probe_ctx *c, const probe_row *rows, int nrows);

int cmd_probe(int argc, char **argv);

#endif
