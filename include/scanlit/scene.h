/* scanlit/scene.h — scenes: camera, lights, materials, objects; the scene file.
 *
 * A scene is what a scene file describes (format in README.md, "Scene
 * files").  Parsing allocates (materials, objects); sl_scene_build() then
 * makes each object's mesh — procedural shapes at their tessellation; at
 * `auto`, a mesh refined for this camera, these lights and this shading
 * method until its estimated error is within the target (tess_error) —
 * and sl_scene_render() draws the built scene into a caller-owned
 * framebuffer.  An `auto` mesh holds for the view and lights it was built
 * for: a caller that changes them calls sl_scene_build again.  sl_scene_release()
 * frees everything.  Coordinates in the file are world space.
 */
#ifndef SCANLIT_SCENE_H
#define SCANLIT_SCENE_H

#include <stdio.h>
#include "scanlit/render.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SL_MAX_MATERIALS
#define SL_MAX_MATERIALS 1024
#endif
#ifndef SL_MAX_OBJECTS
#define SL_MAX_OBJECTS 1024
#endif
/* All the objects' triangles together (two meshes of the largest size):
 * sl_scene_build refuses more, with an error, before it allocates the
 * procedural ones. */
#ifndef SL_MAX_SCENE_TRIANGLES
#define SL_MAX_SCENE_TRIANGLES (1 << 25)
#endif

/* `auto` tessellation refines each procedural object until its estimated
 * error is within the target or its mesh has this many triangles (about:
 * the last refinement pass may pass it by its closure). */
#ifndef SL_TESS_AUTO_MAX_TRIANGLES
#define SL_TESS_AUTO_MAX_TRIANGLES (1 << 18)
#endif

typedef enum sl_object_kind {
    SL_OBJ_SPHERE = 0, SL_OBJ_TORUS, SL_OBJ_PLANE, SL_OBJ_CUBE, SL_OBJ_MESH
} sl_object_kind;

/* The kind's keyword in a scene file ("sphere", "torus", "plane", "cube",
 * "mesh"); NULL for a value outside the enum. */
const char *sl_object_kind_name(sl_object_kind k);
/* The least tessellation the kind takes: sphere 2, torus 3, plane 1; 0 for
 * the cube and meshes, which take none. */
int sl_object_min_tess(sl_object_kind k);

typedef struct sl_object {
    sl_object_kind kind;
    char path[512];       /* SL_OBJ_MESH: OBJ file, resolved against the scene's folder */
    float radius;         /* sphere radius; torus major radius */
    float minor_radius;   /* torus tube radius */
    float size;           /* plane and cube side */
    int tess;             /* stacks (sphere: N stacks x 2N slices; torus: 2N x N;
                             plane: N divisions); 0 = auto */
    float tess_error;     /* auto: the target error (`tess auto:E`), 0 = the default */
    float crease_degrees; /* OBJ normal generation */
    int material;         /* index into scene materials, -1: the mesh's own */
    int back_material;    /* -1: same as front */
    sl_mat4 model;        /* object -> world */
    int line;             /* line in the scene file, for messages */
    sl_mesh mesh;         /* filled by sl_scene_build */
} sl_object;

typedef struct sl_scene {
    char path[512];       /* the file it came from ("" if built in code) */
    int width, height;
    sl_vec3 background;
    sl_camera camera;
    sl_vec3 global_ambient;
    int nlights;
    sl_light lights[SL_MAX_LIGHTS];
    int nmaterials;
    sl_material *materials;
    int nobjects;
    sl_object *objects;
    sl_render_opts opts;
    int tess_override;    /* -1: none; 0: auto; N: stacks for every procedural object */
    float tess_error;     /* with tess_override 0: auto's target error, 0 = the default */
    const sl_jobs *jobs;  /* how sl_scene_render draws: NULL (sl_scene_init) on the caller's
                             thread, else by these jobs (the same bytes for any count) */
    int simd;             /* the vector loops: -1 (sl_scene_init) the best there is, else
                             SL_SIMD_* (sl_renderer_set_simd; the same bytes for each) */
    int cones;            /* 1 (sl_scene_init): sl_scene_build gives each mesh its groups'
                             cones (sl_mesh_add_cones; the same bytes and counts), 0: none */
    sl_texture **textures; /* what the scene's own mtllib maps loaded (the materials point
                             at them); freed by sl_scene_release */
    int ntextures;
} sl_scene;

/* Everything at its default: 512x512, black, the canonical camera, no lights. */
void sl_scene_init(sl_scene *s);
int sl_scene_load(sl_scene *s, const char *path, sl_error *err);
/* The same from an open stream (standard input, a pipe), read to its end;
 * `path` names it in messages and, as for a file, resolves the relative
 * paths it names (no '/' in it: the current folder). */
int sl_scene_load_stream(sl_scene *s, FILE *f, const char *path, sl_error *err);
/* Parses scene text; `path` names it in messages and resolves relative paths. */
int sl_scene_parse(sl_scene *s, const char *text, const char *path, sl_error *err);
int sl_scene_build(sl_scene *s, sl_error *err);
/* Renders a built scene into fb (which sets the size); no allocation.
 * scratch may be NULL. */
int sl_scene_render(const sl_scene *s, sl_framebuffer *fb, void *scratch, size_t scratch_bytes,
                    sl_render_stats *stats, sl_error *err);
/* Bytes of scratch that let sl_scene_render transform each vertex once,
 * and draw by jobs. */
size_t sl_scene_scratch_bytes(const sl_scene *s);

/* A pool of POSIX threads that runs sl_jobs (jobs.c): `threads` in all,
 * the caller's included.  Fills *jobs; returns NULL (and sets *jobs to
 * one thread) when threads <= 1 or no thread could be made.  Stop it with
 * sl_jobs_stop. */
typedef struct sl_thread_pool sl_thread_pool;
sl_thread_pool *sl_jobs_start(sl_jobs *jobs, int threads);
void sl_jobs_stop(sl_thread_pool *pool);
/* The processors online (at least 1). */
int sl_cpu_count(void);
void sl_scene_release(sl_scene *s);
/* 1, with warn set ("warning: ...", the object's line), when a built
 * object reaches farther from the eye than near x 2^24 in any coordinate:
 * the near plane's cut through it loses single precision and parts may not
 * be drawn.  0 otherwise. */
int sl_scene_precision_warning(const sl_scene *s, sl_error *warn);

/* Pixels the object's bounding sphere covers in radius on screen (with
 * sl_tess_slices_for_radius, a uniform N for its size); 0 when it is
 * behind the camera. */
float sl_object_screen_radius(const sl_scene *s, const sl_object *o, float object_radius);

/* E of `auto:E`, the text after the colon: a number above 0 and at most
 * 255 (the tessellation's RMS error, in 8-bit steps, over the object's
 * pixels).  1 and *out set, or 0. */
int sl_tess_error_parse(const char *text, float *out);

/* The canonical camera: eye (0,0,3), at origin, up y,
 * tan(fovy/2) = 0.5, near 1, far 10. */
sl_camera sl_camera_canonical(void);
sl_mat4 sl_camera_view(const sl_camera *c);
sl_mat4 sl_camera_projection(const sl_camera *c, int width, int height);

#ifdef __cplusplus
}
#endif

#endif
