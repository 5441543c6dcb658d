/* scanlit/scanlit.h — the whole public API.
 *
 * scanlit is a plain-C99 scanline rasterizer that shades triangles with the
 * local illumination model (ambient, Lambert diffuse, Phong specular):
 * flat, Gouraud or Phong, with a z-buffer, into a caller-owned framebuffer.
 *   math.h    vectors, matrices
 *   light.h   the illumination equation
 *   mesh.h    meshes, procedural shapes, OBJ/MTL
 *   render.h  framebuffer and the render path
 *   scene.h   scenes and the scene file
 *   image.h   PPM/PNG output
 *   obj.h     OBJ warnings, the default scene around a mesh
 */
#ifndef SCANLIT_SCANLIT_H
#define SCANLIT_SCANLIT_H

#include "scanlit/error.h"
#include "scanlit/math.h"
#include "scanlit/texture.h"
#include "scanlit/light.h"
#include "scanlit/mesh.h"
#include "scanlit/render.h"
#include "scanlit/scene.h"
#include "scanlit/image.h"
#include "scanlit/obj.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SL_VERSION "0.1.0"

#ifdef __cplusplus
}
#endif

#endif
