/* gl_state.c — scanlit's camera, lights and materials as OpenGL state.
 *
 * The matrices are scanlit's own (sl_camera_view, sl_camera_projection),
 * column-major like GL, loaded with glLoadMatrixf.  Light positions and spot
 * directions are given while MODELVIEW holds the view matrix, so GL carries
 * them into eye space exactly as sl_lighting_prepare() does.  The mapping of
 * the textbook equation onto GL's (GL 2.1 spec 2.14.1):
 *     Ka*Ia  -> a_cm*a_cli    Kd*IL -> d_cm*d_cli    Ks*Is -> s_cm*s_cli
 *     Ke     -> e_cm          Ka*Ig -> a_cm*a_cs (GL_LIGHT_MODEL_AMBIENT)
 *     n      -> s_rm (GL_SHININESS, clamped to [0,128])
 * GL's default global ambient (0.2) is always overridden.  The GLSL paths
 * read this same state through gl_LightSource[], gl_FrontMaterial, ...
 */
#ifdef SL_HAVE_OSMESA
#include "gl_internal.h"

#include "gl_headers.h"

static void rgba(float out[4], sl_vec3 c, float a)
{
    out[0] = c.x; out[1] = c.y; out[2] = c.z; out[3] = a;
}

float sl_glref_shininess(const sl_glref_plan *plan, float n)
{
    if (!(n > 0.0f))
        return 0.0f;
    return plan->clamp_shininess && n > 128.0f ? 128.0f : n;
}

/* Light i from the scene's world-space description; MODELVIEW = view. */
static void setup_light(const sl_light *l, int i)
{
    GLenum id = (GLenum)(GL_LIGHT0 + i);
    float v[4];
    glEnable(id);
    /* point: w = 1; directional: w = 0, the direction towards the light */
    rgba(v, l->position, l->kind == SL_LIGHT_DIRECTIONAL ? 0.0f : 1.0f);
    glLightfv(id, GL_POSITION, v);
    rgba(v, l->ambient, 1.0f);
    glLightfv(id, GL_AMBIENT, v);
    rgba(v, l->diffuse, 1.0f);
    glLightfv(id, GL_DIFFUSE, v);
    rgba(v, l->specular, 1.0f);
    glLightfv(id, GL_SPECULAR, v);
    glLightf(id, GL_CONSTANT_ATTENUATION, l->k0);
    glLightf(id, GL_LINEAR_ATTENUATION, l->k1);
    glLightf(id, GL_QUADRATIC_ATTENUATION, l->k2);
    rgba(v, l->spot_direction, 0.0f);
    glLightfv(id, GL_SPOT_DIRECTION, v);
    glLightf(id, GL_SPOT_EXPONENT, l->spot_exponent);
    glLightf(id, GL_SPOT_CUTOFF, l->spot_cutoff);
}

static void setup_lights(const sl_scene *s)
{
    const sl_render_opts *o = &s->opts;
    float v[4];
    int i;
    glEnable(GL_LIGHTING);
    rgba(v, s->global_ambient, 1.0f);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, v);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, o->two_sided ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, o->viewer == SL_VIEWER_LOCAL ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                  o->separate_specular ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
    for (i = 0; i < s->nlights; i++)
        setup_light(&s->lights[i], i);
    for (; i < SL_GLREF_MAX_LIGHTS; i++)
        glDisable((GLenum)(GL_LIGHT0 + i));
}

void sl_glref_setup_frame(const sl_scene *s, const sl_glref_plan *plan)
{
    sl_mat4 view = sl_camera_view(&s->camera);
    sl_mat4 proj = sl_camera_projection(&s->camera, s->width, s->height);

    glViewport(0, 0, s->width, s->height);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_COLOR_MATERIAL);
    glClearColor(s->background.x, s->background.y, s->background.z, 0.0f); /* alpha 0: not covered */
    glClearDepth(1.0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glFrontFace(GL_CCW);
    if (s->opts.cull_back) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
    } else {
        glDisable(GL_CULL_FACE);
    }
    glShadeModel(plan->flat_model ? GL_FLAT : GL_SMOOTH);
    /* GLSL: the rasterizer picks gl_BackColor on back faces (gl_shader.c) */
    if (s->opts.two_sided && plan->path != SL_GLREF_FIXED)
        glEnable(GL_VERTEX_PROGRAM_TWO_SIDE);
    else
        glDisable(GL_VERTEX_PROGRAM_TWO_SIDE);
    glEnable(GL_NORMALIZE); /* scanlit renormalizes after the normal matrix too */

    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(proj.m);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(view.m);
    setup_lights(s);
}

void sl_glref_load_object_matrix(const sl_scene *s, const sl_object *o)
{
    sl_mat4 view = sl_camera_view(&s->camera);
    sl_mat4 mv = sl_mat4_mul(&view, &o->model);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(mv.m);
}

static void material_side(GLenum face, const sl_glref_plan *plan, const sl_material *m)
{
    float v[4], n = sl_glref_shininess(plan, m->n);
    rgba(v, m->ka, 1.0f);
    glMaterialfv(face, GL_AMBIENT, v);
    rgba(v, m->kd, 1.0f); /* the lit alpha is the diffuse alpha: 1 marks coverage */
    glMaterialfv(face, GL_DIFFUSE, v);
    rgba(v, m->ks, 1.0f);
    glMaterialfv(face, GL_SPECULAR, v);
    rgba(v, m->ke, 1.0f);
    glMaterialfv(face, GL_EMISSION, v);
    glMaterialf(face, GL_SHININESS, n < 128.0f ? n : 128.0f); /* GL refuses more */
}

void sl_glref_set_material(const sl_scene *s, const sl_glref_plan *plan,
                           const sl_material *front, const sl_material *back)
{
    if (s->opts.two_sided) {
        material_side(GL_FRONT, plan, front);
        material_side(GL_BACK, plan, back);
    } else {
        material_side(GL_FRONT_AND_BACK, plan, front);
    }
    if (plan->path != SL_GLREF_FIXED)
        sl_glref_set_shininess(plan, sl_glref_shininess(plan, front->n),
                               sl_glref_shininess(plan, s->opts.two_sided ? back->n : front->n));
}

#else
typedef int sl_glref_state_unused; /* ISO C wants something in a file */
#endif
