/* obj_build.h — an OBJ file as read, and the steps that make it a mesh (internal).
 *
 * obj.c reads the file into an sl_obj_data: positions, normals, faces as
 * runs of corners, each face with its smoothing group and material.
 * obj_build.c gives every corner its final normal, welds corners into
 * output vertices; obj_tri.c cuts the faces into triangles; obj.c allocates the
 * arrays, checks the mesh limits and hands the result over.  Indices here
 * count from 0 and are known to be in range.
 */
#ifndef SCANLIT_OBJ_BUILD_H
#define SCANLIT_OBJ_BUILD_H

#include <stdint.h>
#include "scanlit/mesh.h"
#include "scanlit/obj.h"
#include "mtl_map.h"

typedef struct sl_obj_corner {
    int p, n;                 /* position index; normal index or -1 */
    int t;                    /* texture coordinate index or -1 */
} sl_obj_corner;

typedef struct sl_obj_face {
    int first, count;         /* its corners */
    int group;                /* smoothing group; 0: flat */
    int material;
    int line;                 /* its line in the file */
} sl_obj_face;

struct sl_obj_lib;

typedef struct sl_obj_data {
    sl_vec3 *v, *vn;
    int nv, cap_v, nvn, cap_vn, nvt, cap_vt;
    float *vt;                /* 2 * nvt: u v */
    int corners_vt;           /* corners that name a vt */
    sl_tex_list texs;         /* the textures the materials' maps loaded */
    sl_obj_corner *c;
    int nc, cap_c;
    sl_obj_face *f;
    int nf, cap_f, ntris;
    sl_material *mats;        /* [0] is the default material */
    int nmats;
    int *names, cap_names;    /* hash table of mats[1..]'s names: index or -1 */
    struct sl_obj_lib *libs;  /* the MTL files read, each read once */
    int nlibs, cap_libs;
    int group, material, used_mtl;
    sl_warnings *warn;        /* what is skipped, or NULL */
} sl_obj_data;

/* Output vertices, one per distinct (position index, normal bits,
 * texture coordinate index). */
typedef struct sl_obj_verts {
    sl_vec3 *pos, *nrm;
    int *vp, *vt, n;
} sl_obj_verts;

/* cn[i], the normal of corner i: its vn, or one generated.  SL_FAIL when
 * memory is short. */
int sl_obj_corner_normals(const sl_obj_data *d, sl_vec3 *cn, float crease_degrees);
/* Fills cv[i], the output vertex of corner i, adding vertices to *o (room
 * for d->nc).  SL_FAIL when memory is short. */
int sl_obj_weld(const sl_obj_data *d, const sl_vec3 *cn, sl_obj_verts *o, uint32_t *cv);
/* Triangulates each face (a convex one as a fan from its first corner, any
 * other by ear clipping in the plane of its Newell normal): d->ntris
 * triangles of output vertices into tri, and their materials into tm
 * unless it is NULL.  Returns how many faces ear clipping failed on (too
 * degenerate, or self-crossing) and were fanned instead, *first_line the
 * line of the first; -1 when memory is short. */
int sl_obj_triangles(const sl_obj_data *d, const uint32_t *cv, uint32_t *tri, uint16_t *tm,
                     int *first_line);

#endif
