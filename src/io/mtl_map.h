/* mtl_map.h — MTL texture maps and the textures they load (internal).
 *
 * The OBJ loader keeps the textures its materials' maps load in one
 * list, which the mesh then owns (sl_mesh.textures): a file named by
 * several maps (the same path) is loaded once.
 */
#ifndef SCANLIT_MTL_MAP_H
#define SCANLIT_MTL_MAP_H

#include "scanlit/texture.h"
#include "scanlit/light.h"
#include "objtext.h"

#ifndef SL_MAX_TEXTURES
#define SL_MAX_TEXTURES 256 /* textures a mesh's MTL files may load */
#endif

typedef struct sl_tex_list {
    sl_texture **tex;
    char **name;              /* the path each was loaded from */
    int n, cap;
} sl_tex_list;

void sl_tex_list_free(sl_tex_list *l);
/* The names freed and the list emptied, its textures and their array left
 * to whoever took l->tex (a mesh). */
void sl_tex_list_keep(sl_tex_list *l);

/* map_Kd, map_Ka or map_Ks [-s u [v [w]]] [-o u [v [w]]] [-clamp on|off]
 * [other options, skipped with a warning] FILE (words joined by single
 * spaces, resolved beside the MTL) into *map, its texture loaded into
 * the list.  A file that cannot be opened is one warning in warn and
 * leaves the map empty (the material drawn untextured); a bad option, a
 * missing file name or a bad image is an error.  opt_kind: the skip kind for
 * options read but not used. */
int sl_mtl_map(sl_objtext *t, sl_texmap *map, sl_tex_list *l, sl_warnings *warn, int opt_kind,
               sl_error *err);

/* MTL loading with its maps (l NULL: maps skipped, as sl_material_load_mtl_warn). */
int sl_mtl_load(sl_material **mats, int *nmats, const char *path, sl_tex_list *l,
                sl_warnings *warn, sl_error *err);

#endif
