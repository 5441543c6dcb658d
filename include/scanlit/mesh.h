/* scanlit/mesh.h — indexed triangle meshes, procedural shapes, OBJ/MTL.
 *
 * A mesh is an array of vertices (position + unit normal, object space,
 * optionally texture coordinates) and
 * an array of triangles, three vertex indices each, counter-clockwise when
 * seen from the front.  The render path only reads a mesh, so a firmware can
 * point the arrays at const data.  Meshes made by the functions below own
 * their arrays (owned = 1) and are released with sl_mesh_release().
 *
 * Triangles may carry a material index (tri_material, into materials[]);
 * with tri_material NULL every triangle uses the draw call's material.
 */
#ifndef SCANLIT_MESH_H
#define SCANLIT_MESH_H

#include <stddef.h>
#include <stdint.h>
#include "scanlit/math.h"
#include "scanlit/light.h"
#include "scanlit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SL_MAX_MESH_VERTICES
#define SL_MAX_MESH_VERTICES (1 << 24) /* loaders refuse more, with an error */
#endif
#ifndef SL_MAX_MESH_TRIANGLES
#define SL_MAX_MESH_TRIANGLES (1 << 24)
#endif
#ifndef SL_MAX_TESS
#define SL_MAX_TESS 2048 /* --tess N: N stacks x 2N slices; 16.7 M triangles at most */
#endif

typedef struct sl_mesh {
    const sl_vec3 *pos;       /* nverts positions */
    const sl_vec3 *nrm;       /* nverts unit normals */
    int nverts;
    const uint32_t *tri;      /* 3 * ntris vertex indices */
    int ntris;
    const uint16_t *tri_material; /* ntris indices into materials, or NULL */
    const sl_material *materials;
    int nmaterials;
    int owned;                /* 1: the arrays are heap memory this mesh frees */
    const float *uv;          /* 2 * nverts texture coordinates u v, or NULL */
    sl_texture *const *textures; /* owned: the materials' textures, freed with it */
    int ntextures;
    const float *cones;       /* NULL, or the bounds of each group of eight triangles
                                 (sl_mesh_cones_fill) that let the renderer cull a group
                                 of back faces whole: the same pixels and counts, less
                                 work; made from pos and tri, so made again when they change */
} sl_mesh;

void sl_mesh_release(sl_mesh *m);

/* The cones (sl_mesh.cones): SL_CONE_HEADER floats (a sphere holding every
 * vertex), then SL_CONE_FLOATS for each whole group of eight triangles (a
 * cone holding their normals, a sphere holding their corners, two shape
 * bounds), four groups' side by side (field f of group g at 4 *
 * SL_CONE_FLOATS * (g / 4) + 4 f + g % 4 after the header; the groups
 * padded to a multiple of four).  sl_mesh_cone_floats: how many floats a
 * mesh of ntris takes (0 under eight triangles); sl_mesh_cones_fill writes them for m's pos and
 * tri into out (SL_FAIL: no groups, an index out of range, or a position
 * beyond float range); sl_mesh_add_cones allocates them for an owned mesh
 * (freed with it). */
#define SL_CONE_HEADER 4
#define SL_CONE_FLOATS 12
size_t sl_mesh_cone_floats(int ntris);
int sl_mesh_cones_fill(const sl_mesh *m, float *out);
int sl_mesh_add_cones(sl_mesh *m);

/* Procedural shapes (object space, centred at the origin).  They allocate. */
/* UV sphere: stacks rings from pole to pole, slices around; poles are fans.
 * Triangles: 2*slices*(stacks-1). */
int sl_mesh_sphere(sl_mesh *out, float radius, int stacks, int slices, sl_error *err);
/* Torus around the y axis: major radius R, tube radius r; rings around the
 * axis, sides around the tube.  Triangles: 2*rings*sides. */
int sl_mesh_torus(sl_mesh *out, float R, float r, int rings, int sides, sl_error *err);
/* Square in the xz plane facing +y, side `size`, divisions x divisions quads. */
int sl_mesh_plane(sl_mesh *out, float size, int divisions, sl_error *err);
/* Axis-aligned cube of side `size`, faces flat (24 vertices, 12 triangles). */
int sl_mesh_cube(sl_mesh *out, float size, sl_error *err);

/* Two uniform rules for callers that choose N themselves (the scene's `tess
 * auto` refines by error instead, scene.h).
 * Slices a sphere of `radius_px` pixels needs for a silhouette within half a
 * pixel: pi / acos(1 - 0.5/r), at least 8, rounded up to an even count. */
int sl_tess_slices_for_radius(float radius_px);

/* Slices (around a full circle) a smooth-shaded curved surface needs for
 * its shading to stay within half an 8-bit step: set by the material's
 * exponent n and the largest Ks*Is and Kd*IL of the lights, capped at a
 * slice every two pixels of a silhouette of radius_px.  At least 8, even. */
int sl_tess_slices_for_shading(float n, float ksis, float kdil, float radius_px);

/* Wavefront OBJ: v, vn, vt (into uv when a material has a texture map:
 * vertices split by vt, corners without one get 0 0; else uv is NULL and
 * the vertices are as without vt), f with any number of corners
 * (convex: fanned; concave: ear-clipped in the best-fit plane), v, v/vt,
 * v//vn, v/vt/vn, negative indices, s, o, g,
 * usemtl, mtllib (resolved beside the OBJ).  Where normals are missing
 * they are generated: within one smoothing group, faces meeting at less than
 * crease_degrees (0..180) share a smoothed normal; faces with `s off` are
 * flat, and faces before any `s` form one group.  materials[0] is
 * sl_material_default(); tri_material is NULL when the file has no usemtl
 * (the draw call's material then applies).  Problems are reported with the
 * OBJ's (or MTL's) name and line.  The MTL files' map_Kd, map_Ka and map_Ks
 * are loaded (PNG or PPM beside the MTL, with their mip levels) into
 * textures the mesh owns (textures, ntextures; freed by sl_mesh_release),
 * which the materials' maps point at. */
int sl_mesh_load_obj(sl_mesh *out, const char *path, float crease_degrees, sl_error *err);

/* What is legal but not drawable is skipped (sl_mesh_load_obj_warn in
 * scanlit/obj.h tells what).  Wavefront MTL: newmtl, Ka, Kd, Ks, Ke, Ns
 * (others skipped; the texture maps too: only sl_mesh_load_obj loads
 * them, for the mesh owns their textures).  Appends to a
 * heap array *mats of *nmats entries (realloc'd); free() it when done. */
int sl_material_load_mtl(sl_material **mats, int *nmats, const char *path, sl_error *err);

#ifdef __cplusplus
}
#endif

#endif
