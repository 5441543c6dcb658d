/* mtl.c — the Wavefront MTL loader.
 *
 * MTL statements read: newmtl NAME (words joined by single spaces),
 * Ka/Kd/Ks/Ke (three numbers r g b, or one number for a gray), Ns (one
 * number, not negative), map_Kd, map_Ka and map_Ks (mtl_map.c: the
 * options -s, -o, -clamp and a PNG or PPM file beside the MTL; read when
 * the loader keeps textures, as the OBJ loader does).  A new material
 * starts as sl_material_default() and takes the statements that follow it.
 * Skipped with one warning a kind: the other texture maps (map_d, map_Ns,
 * map_bump, bump, disp, decal, refl, norm), the map options not used, illum, transparency (d, Tr, Tf), Ni, sharpness, the PBR
 * extensions Pr Pm Ps Pc Pcr aniso anisor, and any unknown statement.
 * Errors: a colour given as `spectral` or `xyz`, a colour or Ns before the
 * first newmtl, a bad number, a name longer than 63 bytes, and an unknown
 * word at the first statement (the file is plainly not MTL).  When a name
 * appears twice the first one is found by usemtl.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/mesh.h"
#include "objtext.h"
#include "grow.h"
#include "quote.h"
#include "mtl_map.h"

/* What is read but not drawn, one warning a kind (sl_objtext_skip). */
enum { MK_MAP, MK_ILLUM, MK_TRANSP, MK_OPTICS, MK_UNKNOWN, MK_MAPOPT, MK_MAPS_OFF, MK_NKINDS };

static const char *const mtl_skip_what[MK_NKINDS] = {
    "texture maps other than map_Kd, map_Ka and map_Ks are not drawn",
    "illumination models are not used: the scene's lighting model applies",
    "transparency is not drawn (every surface is opaque)",
    "optical and physically-based parameters are not used by the illumination model",
    "unknown MTL statement, skipped",
    "texture map option read but not used (-s, -o and -clamp are)",
    "texture maps are read only with the OBJ that names this file (sl_mesh_load_obj)",
};

/* Where the maps' textures go (NULL: maps skipped), and the warnings. */
typedef struct mtl_ctx {
    sl_tex_list *texs;
    sl_warnings *warn;
} mtl_ctx;

/* Which of a material's maps statement k sets, or NULL. */
static sl_texmap *map_of(sl_material *m, const char *k)
{
    if (!strcmp(k, "map_Kd"))
        return &m->map_kd;
    if (!strcmp(k, "map_Ka"))
        return &m->map_ka;
    if (!strcmp(k, "map_Ks"))
        return &m->map_ks;
    return NULL;
}

/* The kind of a statement skipped, or -1 for one read. */
static int skip_kind(const char *k)
{
    static const char *const maps[] = {"bump", "disp", "decal", "refl", "norm"};
    static const char *const transp[] = {"d", "Tr", "Tf"};
    static const char *const optics[] = {
        "Ni", "sharpness", "Pr", "Pm", "Ps", "Pc", "Pcr", "aniso", "anisor",
    };
    size_t i;
    if (strncmp(k, "map_", 4) == 0)
        return MK_MAP;
    for (i = 0; i < sizeof maps / sizeof maps[0]; i++)
        if (strcmp(k, maps[i]) == 0)
            return MK_MAP;
    if (strcmp(k, "illum") == 0)
        return MK_ILLUM;
    for (i = 0; i < sizeof transp / sizeof transp[0]; i++)
        if (strcmp(k, transp[i]) == 0)
            return MK_TRANSP;
    for (i = 0; i < sizeof optics / sizeof optics[0]; i++)
        if (strcmp(k, optics[i]) == 0)
            return MK_OPTICS;
    return -1;
}

static int new_material(sl_objtext *t, sl_material **mats, int *n, int *cap, int first,
                        sl_error *err)
{
    sl_material m;
    char name[sizeof m.name];
    if (t->ntok < 2)
        return sl_objtext_fail(t, err, "newmtl takes a name");
    if (sl_objtext_name(t, name, sizeof name, err))
        return SL_FAIL;
    if (*n >= SL_OBJTEXT_MAX_MATERIALS && first > 0)
        return sl_objtext_fail(t, err, "more than %d materials in all, counting the %d before "
                               "this file%s", SL_OBJTEXT_MAX_MATERIALS, first,
                               first == 1 ? " (the OBJ's default)" : "");
    if (*n >= SL_OBJTEXT_MAX_MATERIALS)
        return sl_objtext_fail(t, err, "more than %d materials", SL_OBJTEXT_MAX_MATERIALS);
    {
        sl_material *p = sl_grow(*mats, cap, *n + 1, 16, SL_OBJTEXT_MAX_MATERIALS, sizeof *p);
        if (!p)
            return sl_objtext_fail(t, err, "out of memory");
        *mats = p;
    }
    m = sl_material_default();
    memset(m.name, 0, sizeof m.name);
    memcpy(m.name, name, strlen(name));
    (*mats)[(*n)++] = m;
    return SL_OK;
}

static int read_color(sl_objtext *t, sl_vec3 *out, sl_error *err)
{
    float c[3];
    int i, n = t->ntok - 1;
    if (n >= 1 && (strcmp(t->tok[1], "spectral") == 0 || strcmp(t->tok[1], "xyz") == 0))
        return sl_objtext_fail(t, err, "%s %s colours are not supported: give r g b",
                               t->tok[0], t->tok[1]);
    if (n != 1 && n != 3)
        return sl_objtext_fail(t, err, "%s takes 3 numbers (r g b) or 1 (gray), got %d",
                               t->tok[0], n);
    for (i = 0; i < n; i++) {
        if (sl_objtext_float(t, 1 + i, &c[i], err))
            return SL_FAIL;
        if (c[i] < 0.0f) /* as the scene file's material statement */
            return sl_objtext_fail(t, err, "%s must not be negative (got %g)", t->tok[0], (double)c[i]);
        if (c[i] > SL_MAX_COLOR)
            return sl_objtext_fail(t, err, "%s must be at most %g, so that products of colours "
                                   "stay finite (got %g)", t->tok[0], (double)SL_MAX_COLOR,
                                   (double)c[i]);
    }
    if (n == 1)
        c[1] = c[2] = c[0];
    *out = sl_v3(c[0], c[1], c[2]);
    return SL_OK;
}

static int mtl_statement(sl_objtext *t, sl_material **mats, int *n, int *cap, int first,
                         const mtl_ctx *ctx, sl_error *err)
{
    const char *k = t->tok[0];
    sl_material *m = *n > first ? &(*mats)[*n - 1] : NULL;
    int color = !strcmp(k, "Ka") || !strcmp(k, "Kd") || !strcmp(k, "Ks") || !strcmp(k, "Ke");
    if (!strcmp(k, "newmtl"))
        return new_material(t, mats, n, cap, first, err);
    if (!strcmp(k, "map_Kd") || !strcmp(k, "map_Ka") || !strcmp(k, "map_Ks")) {
        if (!ctx->texs) {
            sl_objtext_skip(t, MK_MAPS_OFF, k);
            return SL_OK;
        }
        if (!m)
            return sl_objtext_fail(t, err, "'%s' before any newmtl", k);
        return sl_mtl_map(t, map_of(m, k), ctx->texs, ctx->warn, MK_MAPOPT, err);
    }
    if (!color && strcmp(k, "Ns") && !sl_objtext_quotable(t, k))
        return sl_objtext_fail(t, err, "unknown keyword at the first statement: not an MTL file");
    if (!color && strcmp(k, "Ns")) {
        int kind = skip_kind(k);
        sl_objtext_skip(t, kind >= 0 ? kind : MK_UNKNOWN, k);
        return SL_OK;
    }
    if (!m)
        return sl_objtext_fail(t, err, "'%s' before any newmtl", k);
    if (color)
        return read_color(t, k[1] == 'a' ? &m->ka : k[1] == 'd' ? &m->kd
                             : k[1] == 's' ? &m->ks : &m->ke, err);
    if (t->ntok != 2)
        return sl_objtext_fail(t, err, "Ns takes 1 number, got %d", t->ntok - 1);
    if (sl_objtext_float(t, 1, &m->n, err))
        return SL_FAIL;
    if (m->n < 0.0f)
        return sl_objtext_fail(t, err, "Ns must not be negative (got %g)", (double)m->n);
    return SL_OK;
}

int sl_material_load_mtl(sl_material **mats, int *nmats, const char *path, sl_error *err)
{
    return sl_material_load_mtl_warn(mats, nmats, path, NULL, err);
}

int sl_material_load_mtl_warn(sl_material **mats, int *nmats, const char *path,
                              sl_warnings *warn, sl_error *err)
{
    return sl_mtl_load(mats, nmats, path, NULL, warn, err);
}

int sl_mtl_load(sl_material **mats, int *nmats, const char *path, sl_tex_list *texs,
                sl_warnings *warn, sl_error *err)
{
    sl_objtext *t;
    int n, cap, first, r;
    mtl_ctx ctx;
    ctx.texs = texs;
    ctx.warn = warn;
    if (!mats || !nmats || !path || *nmats < 0)
        return sl_error_set(err, path ? path : "", 0, "no material array to fill");
    t = sl_objtext_open(path);
    if (!t)
        return sl_objtext_open_fail(path, err);
    n = cap = first = *nmats;
    while ((r = sl_objtext_next(t, err)) == 1) {
        if (t->ntok == 0)
            continue;
        if (mtl_statement(t, mats, &n, &cap, first, &ctx, err))
            break;
        t->statements++;
    }
    if (r == 0)
        sl_objtext_warn_skips(t, mtl_skip_what, MK_NKINDS, warn);
    sl_objtext_close(t);
    if (r != 0)
        return SL_FAIL; /* *nmats unchanged: the materials read are dropped */
    *nmats = n;
    return SL_OK;
}
