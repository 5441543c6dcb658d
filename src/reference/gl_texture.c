/* gl_texture.c — the scene's textures as OpenGL texture objects.
 *
 * Every texture the scene or an object's mesh owns is uploaded once a frame, level by
 * level with glTexImage2D: scanlit's own mip levels, so that both sample
 * the same texels (GL_TEXTURE_MAX_LEVEL = its last level).  A material's
 * maps are bound when its run of triangles is drawn, with the map's wrap
 * (GL_REPEAT or GL_CLAMP_TO_EDGE) and the scene's filter:
 *   nearest    GL_NEAREST, GL_NEAREST
 *   bilinear   GL_LINEAR, GL_LINEAR
 *   trilinear  GL_LINEAR_MIPMAP_LINEAR (minified), GL_LINEAR (magnified)
 * Fixed function (flat and Gouraud with GL's equation) gets map_Kd on unit
 * 0 with GL_MODULATE and -s/-o as the texture matrix; the GLSL programs
 * get map_Kd, map_Ka, map_Ks on units 0, 1, 2 and -s/-o as uniforms
 * (gl_shader.c).  The uv array: texture coordinate set 0 for fixed
 * function, set 1 for GLSL (set 0 carries the per-face path's centroid).
 */
#ifdef SL_HAVE_OSMESA
#include <string.h>
#include "gl_internal.h"

#include "gl_headers.h"

#define MAX_GL_TEXTURES 256

static struct {
    const sl_texture *tex[MAX_GL_TEXTURES];
    GLuint id[MAX_GL_TEXTURES];
    int n;
    PFNGLACTIVETEXTUREPROC ActiveTexture;
    PFNGLCLIENTACTIVETEXTUREARBPROC ClientActiveTexture;
} tx;

static void upload(const sl_texture *t)
{
    int k;
    GLenum format = t->format == SL_TEXEL_GRAY8 ? GL_LUMINANCE : GL_RGB;
    GLenum type = t->format == SL_TEXEL_RGB565 ? GL_UNSIGNED_SHORT_5_6_5 : GL_UNSIGNED_BYTE;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (k = 0; k < t->levels; k++)
        glTexImage2D(GL_TEXTURE_2D, k, t->format == SL_TEXEL_GRAY8 ? GL_LUMINANCE8 : GL_RGB8,
                     t->width[k], t->height[k], 0, format, type, t->texels[k]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, t->levels - 1);
}

/* Uploads t as the next texture object. */
static int add_texture(const sl_scene *s, const sl_texture *t, sl_error *err)
{
    if (tx.n >= MAX_GL_TEXTURES)
        return sl_error_set(err, s->path, 0, "more than %d textures", MAX_GL_TEXTURES);
    tx.tex[tx.n] = t;
    glGenTextures(1, &tx.id[tx.n]);
    glBindTexture(GL_TEXTURE_2D, tx.id[tx.n]);
    upload(t);
    tx.n++;
    return SL_OK;
}

int sl_glref_textures_begin(const sl_scene *s, sl_error *err)
{
    int i, k;
    sl_glref_textures_end();
    if (!sl_glref_scene_textured(s))
        return SL_OK;
    tx.ActiveTexture = (PFNGLACTIVETEXTUREPROC)sl_glref_get_proc("glActiveTexture");
    tx.ClientActiveTexture = (PFNGLCLIENTACTIVETEXTUREARBPROC)sl_glref_get_proc("glClientActiveTexture");
    if (!tx.ActiveTexture || !tx.ClientActiveTexture)
        return sl_error_set(err, "", 0, "OpenGL: glActiveTexture not available");
    for (k = 0; k < s->ntextures; k++) /* the scene's own mtllib's */
        if (add_texture(s, s->textures[k], err) != SL_OK)
            return SL_FAIL;
    for (i = 0; i < s->nobjects; i++) /* each OBJ's */
        for (k = 0; k < s->objects[i].mesh.ntextures; k++)
            if (add_texture(s, s->objects[i].mesh.textures[k], err) != SL_OK)
                return SL_FAIL;
    glBindTexture(GL_TEXTURE_2D, 0);
    return SL_OK;
}

void sl_glref_textures_end(void)
{
    if (tx.n)
        glDeleteTextures(tx.n, tx.id);
    tx.n = 0;
}

static GLuint id_of(const sl_texture *t)
{
    int i;
    for (i = 0; i < tx.n; i++)
        if (tx.tex[i] == t)
            return tx.id[i];
    return 0;
}

/* Binds map m (or no texture) on the active unit, with its wrap and the
 * scene's filter. */
static int bind(const sl_scene *s, const sl_texmap *m)
{
    static const GLint min_f[3] = {GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_NEAREST};
    static const GLint mag_f[3] = {GL_LINEAR, GL_LINEAR, GL_NEAREST};
    GLuint id = m->tex ? id_of(m->tex) : 0;
    int f = s->opts.filter >= 0 && s->opts.filter <= 2 ? s->opts.filter : 0;
    GLint wrap = m->clamp ? GL_CLAMP_TO_EDGE : GL_REPEAT;
    glBindTexture(GL_TEXTURE_2D, id);
    if (!id)
        return 0;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_f[f]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, mag_f[f]);
    return 1;
}

void sl_glref_bind_maps(const sl_scene *s, const sl_glref_plan *plan, const sl_material *m)
{
    const sl_texmap *maps[3];
    int k, on[3];
    if (!tx.n)
        return;
    maps[0] = &m->map_kd;
    maps[1] = &m->map_ka;
    maps[2] = &m->map_ks;
    if (plan->path == SL_GLREF_FIXED) { /* map_Kd alone, GL_MODULATE */
        tx.ActiveTexture(GL_TEXTURE0);
        if (bind(s, maps[0])) {
            glEnable(GL_TEXTURE_2D);
            glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
            glMatrixMode(GL_TEXTURE);
            glLoadIdentity(); /* s' = s * scale + offset */
            glTranslatef(maps[0]->offset[0], maps[0]->offset[1], 0.0f);
            glScalef(maps[0]->scale[0], maps[0]->scale[1], 1.0f);
            glMatrixMode(GL_MODELVIEW);
        } else {
            glDisable(GL_TEXTURE_2D);
        }
        return;
    }
    for (k = 0; k < 3; k++) {
        tx.ActiveTexture((GLenum)(GL_TEXTURE0 + k));
        on[k] = bind(s, maps[k]);
    }
    tx.ActiveTexture(GL_TEXTURE0);
    sl_glref_set_maps(on, maps);
}

/* The uv array of a mesh, on set 0 (fixed function) or 1 (GLSL). */
void sl_glref_uv_array(const sl_glref_plan *plan, const float *uv)
{
    if (!tx.n)
        return;
    tx.ClientActiveTexture(plan->path == SL_GLREF_FIXED ? GL_TEXTURE0 : GL_TEXTURE1);
    if (uv) {
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, uv);
    } else {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    tx.ClientActiveTexture(GL_TEXTURE0);
}

void sl_glref_textures_off(void)
{
    int k;
    if (!tx.n)
        return;
    for (k = 2; k >= 0; k--) {
        tx.ActiveTexture((GLenum)(GL_TEXTURE0 + k));
        glBindTexture(GL_TEXTURE_2D, 0);
        glDisable(GL_TEXTURE_2D);
    }
    tx.ClientActiveTexture(GL_TEXTURE1);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    tx.ClientActiveTexture(GL_TEXTURE0);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
}

#else
typedef int sl_glref_texture_unused; /* ISO C wants something in a file */
#endif
