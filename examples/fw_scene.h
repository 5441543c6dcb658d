/* fw_scene.h — a scene as a firmware keeps it: const data in flash.
 *
 * src/tools/flash_scene.c loads scene files on the host (parser, OBJ loader,
 * procedural meshes: all of which allocate), builds them at the firmware's
 * image size and writes every number as a C99 hexadecimal float constant,
 * so the arrays hold exactly the host's bits.  The firmware draws a
 * fw_scene the way sl_scene_render does: clear, sl_renderer_init with the
 * scene's camera, lights and options, then sl_draw_mesh per object.
 * Nothing here is ever written or freed (every mesh has owned = 0).
 */
#ifndef SCANLIT_FW_SCENE_H
#define SCANLIT_FW_SCENE_H

#include "scanlit/render.h"

typedef struct fw_object {
    sl_mesh mesh;              /* positions, normals, indices in flash */
    sl_mat4 model;             /* object -> world */
    const sl_material *front;  /* NULL: the mesh's own materials */
    const sl_material *back;   /* NULL: same as front */
} fw_object;

typedef struct fw_scene {
    const char *name;
    int width, height;         /* the size the meshes were built for */
    sl_vec3 background;
    sl_camera camera;
    sl_vec3 global_ambient;
    int nlights;
    const sl_light *lights;
    sl_render_opts opts;       /* the scene's; a firmware may override shading, lighting */
    int nobjects;
    const fw_object *objects;
} fw_scene;

extern const fw_scene fw_scenes[];
extern const int fw_nscenes;
/* Scratch for the largest mesh's transformed vertices (RAM, not flash). */
extern sl_xvertex fw_scratch[];
extern const size_t fw_scratch_bytes;

#endif
