/* gl_draw.c — the scene's geometry, submitted to OpenGL.
 *
 * Each object is drawn with its model-view matrix (view * model) from
 * client-side vertex arrays: positions and normals as the mesh holds them,
 * triangles in mesh order, one glDrawElements per run of triangles that
 * share a material (so depth ties resolve in the same order as scanlit's).
 * The per-face path (textbook flat) instead draws unindexed triangles whose
 * three corners all carry the face normal N = normalize((P1-P0) x (P2-P0))
 * and the centroid (P0+P1+P2)/3, both computed here in eye space, so the
 * vertex shader lights each corner identically.  A textured mesh's uv go
 * along (gl_texture.c), and each run binds its material's maps.  Inside glNewList the same
 * calls are compiled, copying the arrays; nothing is kept after the call.
 */
#ifdef SL_HAVE_OSMESA
#include <stdlib.h>
#include "gl_internal.h"

#include "gl_headers.h"

/* Triangles from `start` on that share the front and back material. */
static int run_length(const sl_scene *s, const sl_object *o, int start)
{
    const sl_material *front = sl_glref_front_material(s, o, start);
    const sl_material *back = sl_glref_back_material(s, o, start);
    int t = start + 1;
    if (!o->mesh.tri_material || o->material >= 0)
        return o->mesh.ntris - start;
    while (t < o->mesh.ntris && sl_glref_front_material(s, o, t) == front &&
           sl_glref_back_material(s, o, t) == back)
        t++;
    return t - start;
}

/* Draws triangles [0, ntris) in material runs; `indexed` picks elements
 * from the mesh, else the bound arrays hold three vertices a triangle. */
static void draw_runs(const sl_scene *s, const sl_glref_plan *plan, const sl_object *o, int indexed)
{
    int t = 0;
    while (t < o->mesh.ntris) {
        int n = run_length(s, o, t);
        sl_glref_set_material(s, plan, sl_glref_front_material(s, o, t),
                              sl_glref_back_material(s, o, t));
        sl_glref_bind_maps(s, plan, sl_glref_front_material(s, o, t));
        if (indexed)
            glDrawElements(GL_TRIANGLES, 3 * n, GL_UNSIGNED_INT, o->mesh.tri + 3 * (size_t)t);
        else
            glDrawArrays(GL_TRIANGLES, 3 * t, 3 * n);
        t += n;
    }
}

static void draw_indexed(const sl_scene *s, const sl_glref_plan *plan, const sl_object *o)
{
    glVertexPointer(3, GL_FLOAT, (GLsizei)sizeof(sl_vec3), o->mesh.pos);
    glNormalPointer(GL_FLOAT, (GLsizei)sizeof(sl_vec3), o->mesh.nrm);
    sl_glref_uv_array(plan, o->mesh.uv);
    draw_runs(s, plan, o, 1);
}

/* Fills pos, nrm, cen (3 entries a triangle) for the per-face path. */
static void face_arrays(const sl_scene *s, const sl_object *o, sl_vec3 *pos, sl_vec3 *nrm, sl_vec3 *cen,
                        float *uv)
{
    const sl_mesh *m = &o->mesh;
    sl_mat4 view = sl_camera_view(&s->camera);
    sl_mat4 mv = sl_mat4_mul(&view, &o->model);
    size_t t;
    int k;
    for (t = 0; t < (size_t)m->ntris; t++) {
        const uint32_t *v = m->tri + 3 * t;
        sl_vec3 p0 = sl_mat4_mul_point(&mv, m->pos[v[0]]);
        sl_vec3 p1 = sl_mat4_mul_point(&mv, m->pos[v[1]]);
        sl_vec3 p2 = sl_mat4_mul_point(&mv, m->pos[v[2]]);
        /* N = normalize((P1 - P0) x (P2 - P0)), C = (P0 + P1 + P2) / 3 */
        sl_vec3 N = sl_v3_normalize(sl_v3_cross(sl_v3_sub(p1, p0), sl_v3_sub(p2, p0)));
        sl_vec3 C = sl_v3_scale(sl_v3_add(sl_v3_add(p0, p1), p2), 1.0f / 3.0f);
        for (k = 0; k < 3; k++) {
            pos[3 * t + (size_t)k] = m->pos[v[k]];
            nrm[3 * t + (size_t)k] = N;
            cen[3 * t + (size_t)k] = C;
            if (m->uv) {
                uv[2 * (3 * t + (size_t)k)] = m->uv[2 * (size_t)v[k]];
                uv[2 * (3 * t + (size_t)k) + 1] = m->uv[2 * (size_t)v[k] + 1];
            }
        }
    }
}

static int draw_faces(const sl_scene *s, const sl_glref_plan *plan, const sl_object *o, sl_error *err)
{
    size_t nv = 3 * (size_t)o->mesh.ntris;
    sl_vec3 *buf = malloc(3 * nv * sizeof *buf + 2 * nv * sizeof(float));
    float *uv = (float *)(void *)(buf + 3 * nv);
    if (!buf)
        return sl_error_set(err, s->path, o->line, "out of memory (%lu triangles, per-face arrays)",
                            (unsigned long)o->mesh.ntris);
    face_arrays(s, o, buf, buf + nv, buf + 2 * nv, uv);
    sl_glref_uv_array(plan, o->mesh.uv ? uv : NULL);
    glVertexPointer(3, GL_FLOAT, 0, buf);
    glNormalPointer(GL_FLOAT, 0, buf + nv);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(3, GL_FLOAT, 0, buf + 2 * nv);
    draw_runs(s, plan, o, 0);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    free(buf);
    return SL_OK;
}

int sl_glref_draw_scene(const sl_scene *s, const sl_glref_plan *plan, sl_error *err)
{
    int i, rc = SL_OK;
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    for (i = 0; i < s->nobjects && rc == SL_OK; i++) {
        const sl_object *o = &s->objects[i];
        if (o->mesh.ntris <= 0)
            continue;
        sl_glref_load_object_matrix(s, o);
        if (plan->path == SL_GLREF_FACE)
            rc = draw_faces(s, plan, o, err);
        else
            draw_indexed(s, plan, o);
    }
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    sl_glref_textures_off();
    return rc;
}

#else
typedef int sl_glref_draw_unused; /* ISO C wants something in a file */
#endif
