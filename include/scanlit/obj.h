/* scanlit/obj.h — OBJ files as exporters write them: warnings, and a scene
 * made around a mesh.
 *
 * What an OBJ or MTL file may legally hold but scanlit cannot draw (line
 * elements, free-form geometry, texture coordinates, texture maps...) is
 * skipped; each kind of thing skipped in a file gives one warning, naming
 * the first line of that kind and how many lines were skipped.  Warnings
 * are sl_error records whose message begins with "warning: ", so that
 * sl_error_format() prints them as "FILE:LINE: warning: ...".  The library
 * never prints them: the caller passes an sl_warnings to fill (or NULL).
 *
 * sl_scene_from_obj() makes the scene `scanlit render FILE.obj` draws: the
 * camera frames the mesh's bounding sphere from one of four directions,
 * one directional light comes from over the viewer's left shoulder, and the
 * mesh keeps its own materials (sl_material_default() where it has none).
 */
#ifndef SCANLIT_OBJ_H
#define SCANLIT_OBJ_H

#include "scanlit/mesh.h"
#include "scanlit/scene.h"

#define SL_MAX_WARNINGS 32 /* kept per sl_warnings; later ones are counted in dropped */

typedef struct sl_warnings {
    int count;                /* records in item[] */
    int dropped;              /* warnings past SL_MAX_WARNINGS, not kept */
    sl_error item[SL_MAX_WARNINGS];
} sl_warnings;

void sl_warnings_clear(sl_warnings *w);
/* Adds "warning: " and the message, for file and line; w may be NULL. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
void sl_warnings_add(sl_warnings *w, const char *file, int line, const char *fmt, ...);

/* sl_mesh_load_obj(), and what it skipped into *warn (NULL: not told). */
int sl_mesh_load_obj_warn(sl_mesh *out, const char *path, float crease_degrees,
                          sl_warnings *warn, sl_error *err);
/* sl_material_load_mtl(), and what it skipped into *warn (NULL: not told). */
int sl_material_load_mtl_warn(sl_material **mats, int *nmats, const char *path,
                              sl_warnings *warn, sl_error *err);
/* sl_scene_build(), the OBJ meshes' warnings into *warn (NULL: not told). */
int sl_scene_build_warn(sl_scene *s, sl_warnings *warn, sl_error *err);

/* The direction the default scene's camera looks from, towards the centre
 * of the mesh's bounding sphere: front from +z, side from +x, top from +y
 * (with -z up on the image), iso from (1,1,1). */
typedef enum sl_view { SL_VIEW_FRONT = 0, SL_VIEW_SIDE, SL_VIEW_TOP, SL_VIEW_ISO } sl_view;

/* "front", "side", "top", "iso"; NULL outside the enum. */
const char *sl_view_name(sl_view v);
/* The view named s, or -1. */
int sl_view_parse(const char *s);

/* Fills *s with a scene around the OBJ file at path, which is read here
 * once to find its bounds (its warnings into *warn): 512x512, Phong
 * shading, the camera and the light as this header's first paragraph says
 * (README, "Rendering an OBJ file", gives the figures), the mesh with
 * crease 60 and its own materials.  sl_scene_build() then reads the mesh
 * again to draw it. */
int sl_scene_from_obj(sl_scene *s, const char *path, sl_view view, sl_warnings *warn,
                      sl_error *err);
/* 1 when path names an OBJ file by its extension (.obj, any case). */
int sl_path_is_obj(const char *path);

#endif
