/* gl_internal.h — what the files of the OpenGL reference renderer share.
 *
 * gl_plan.c decides how a scene is drawn (fixed function or which GLSL
 * program); gl_state.c loads camera, lights and materials into GL state;
 * gl_shader.c builds and binds the GLSL programs; gl_draw.c submits the
 * geometry; osmesa.c owns the context and the public functions of
 * scanlit/reference.h.  The GL parts need a current context; only the plan
 * is compiled without OSMesa.  Nothing here is public API.
 */
#ifndef SCANLIT_GL_INTERNAL_H
#define SCANLIT_GL_INTERNAL_H

#include "scanlit/reference.h"

#define SL_GLREF_MAX_LIGHTS 8 /* GL_MAX_LIGHTS: fixed function has 8 */

typedef enum sl_glref_path {
    SL_GLREF_FIXED = 0,    /* fixed-function lighting */
    SL_GLREF_VERTEX = 1,   /* GLSL, lit per vertex */
    SL_GLREF_FRAGMENT = 2, /* GLSL, lit per fragment */
    SL_GLREF_FACE = 3      /* GLSL, lit once a face at its centroid */
} sl_glref_path;
#define SL_GLREF_NPATHS 4

typedef enum sl_glref_interp {
    SL_GLREF_SMOOTH = 0,   /* perspective-correct (GLSL 1.20 varying) */
    SL_GLREF_AFFINE = 1,   /* screen-linear (GLSL 1.30 noperspective) */
    SL_GLREF_FLAT = 2      /* provoking (last) vertex (GLSL 1.30 flat) */
} sl_glref_interp;
#define SL_GLREF_NINTERPS 3

typedef struct sl_glref_plan {
    sl_glref_path path;
    sl_glref_interp interp;
    int flat_model;        /* fixed function: glShadeModel(GL_FLAT) */
    int clamp_shininess;   /* 1: n clamped to [0,128] (GL); 0: n >= 0 as given */
    int uv_affine;         /* textured, --interp affine: uv noperspective */
} sl_glref_plan;

/* gl_plan.c */
void sl_glref_make_plan(const sl_scene *s, sl_gl_pipeline pipeline, sl_glref_plan *out);
/* The material triangle t of object o is drawn with (front, then back). */
const sl_material *sl_glref_front_material(const sl_scene *s, const sl_object *o, int t);
const sl_material *sl_glref_back_material(const sl_scene *s, const sl_object *o, int t);
/* 1 when an object's mesh has uv and a material of its own with a map. */
int sl_glref_scene_textured(const sl_scene *s);
/* Checks what GL cannot take: sizes, indices, light parameters. */
int sl_glref_check_scene(const sl_scene *s, sl_error *err);

#ifdef SL_HAVE_OSMESA
/* osmesa.c: a GL entry point by name (NULL when missing). */
typedef void (*sl_glref_proc)(void);
sl_glref_proc sl_glref_get_proc(const char *name);

/* gl_shader.c */
int sl_glref_load_functions(sl_error *err);
/* Compiles (once a context) and binds the program for plan; sets the
 * per-frame uniforms.  Fixed-function plans unbind any program. */
int sl_glref_use_program(const sl_scene *s, const sl_glref_plan *plan, sl_error *err);
/* Per-material uniform (the unclamped shininess) for the bound program. */
void sl_glref_set_shininess(const sl_glref_plan *plan, float front_n, float back_n);
void sl_glref_unuse_program(void);
/* Deletes the programs (context current) or forgets them (context gone). */
void sl_glref_release_programs(int context_alive);

/* gl_state.c */
/* Viewport, clear values, depth, culling, camera, lights, light model. */
void sl_glref_setup_frame(const sl_scene *s, const sl_glref_plan *plan);
/* Loads the model-view matrix view * model for an object. */
void sl_glref_load_object_matrix(const sl_scene *s, const sl_object *o);
/* Front and back material (two-sided: back on GL_BACK). */
void sl_glref_set_material(const sl_scene *s, const sl_glref_plan *plan,
                           const sl_material *front, const sl_material *back);
float sl_glref_shininess(const sl_glref_plan *plan, float n);

/* gl_texture.c */
/* Uploads the scene's textures with their mip levels (nothing without any). */
int sl_glref_textures_begin(const sl_scene *s, sl_error *err);
void sl_glref_textures_end(void);
/* Binds material m's maps for the plan's path. */
void sl_glref_bind_maps(const sl_scene *s, const sl_glref_plan *plan, const sl_material *m);
/* The mesh's uv (NULL: none) as the texture coordinate array of the plan. */
void sl_glref_uv_array(const sl_glref_plan *plan, const float *uv);
/* Every unit unbound and disabled, the arrays off, the texture matrix reset. */
void sl_glref_textures_off(void);
/* gl_shader.c: which maps the bound program samples (on[k]: kd, ka, ks) and
 * their -s/-o. */
void sl_glref_set_maps(const int on[3], const sl_texmap *const maps[3]);

/* gl_draw.c */
/* Draws every object (also when compiling a display list). */
int sl_glref_draw_scene(const sl_scene *s, const sl_glref_plan *plan, sl_error *err);
#endif

#endif
