/* flash_scene.c — writes scenes as C const arrays for a firmware's flash.
 *
 *     flash_scene --size WxH -o OUT.c NAME=SCENE...
 *
 * Each scene file is loaded and built on the host at W x H (so `tess auto`
 * follows the firmware's image size; OBJ meshes are loaded and their
 * normals generated here), then written as the fw_scene NAME of
 * examples/fw_scene.h: every mesh's positions, normals and indices, its
 * model matrix and materials, the camera, lights and options.  Floats are
 * written as C99 hexadecimal constants, so the firmware holds exactly the
 * host's bits.  OUT.c also defines the scratch memory (fw_scratch) that
 * lets the largest mesh transform each vertex once per pass.  Exit status
 * 0, 1 with "file:line: message" on stderr, 2 on a usage error.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/scanlit.h"

static void put_f(FILE *f, float v)
{
    fprintf(f, "%af", (double)v);
}

static void put_v3(FILE *f, sl_vec3 v)
{
    fputc('{', f);
    put_f(f, v.x);
    fputs(", ", f);
    put_f(f, v.y);
    fputs(", ", f);
    put_f(f, v.z);
    fputc('}', f);
}

static void put_vec3_array(FILE *f, const char *name, const sl_vec3 *v, int n)
{
    int i;
    fprintf(f, "static const sl_vec3 %s[%d] = {\n", name, n);
    for (i = 0; i < n; i++) {
        fputs("    ", f);
        put_v3(f, v[i]);
        fputs(",\n", f);
    }
    fputs("};\n", f);
}

static void put_index_array(FILE *f, const char *name, const uint32_t *t, int n)
{
    int i;
    fprintf(f, "static const uint32_t %s[%d] = {", name, n);
    for (i = 0; i < n; i++)
        fprintf(f, "%s%lu,", i % 12 ? " " : "\n    ", (unsigned long)t[i]);
    fputs("\n};\n", f);
}

static void put_material(FILE *f, const sl_material *m)
{
    fputs("    {.ka = ", f);
    put_v3(f, m->ka);
    fputs(", .kd = ", f);
    put_v3(f, m->kd);
    fputs(",\n     .ks = ", f);
    put_v3(f, m->ks);
    fputs(", .ke = ", f);
    put_v3(f, m->ke);
    fputs(", .n = ", f);
    put_f(f, m->n);
    fputs("},\n", f);
}

/* One mesh's arrays, named P_pos, P_nrm, P_tri (and P_tm, P_mat). */
static void put_mesh_arrays(FILE *f, const char *p, const sl_mesh *m)
{
    char name[96];
    int i;
    snprintf(name, sizeof name, "%s_pos", p);
    put_vec3_array(f, name, m->pos, m->nverts);
    snprintf(name, sizeof name, "%s_nrm", p);
    put_vec3_array(f, name, m->nrm, m->nverts);
    snprintf(name, sizeof name, "%s_tri", p);
    put_index_array(f, name, m->tri, 3 * m->ntris);
    if (m->tri_material) {
        fprintf(f, "static const uint16_t %s_tm[%d] = {", p, m->ntris);
        for (i = 0; i < m->ntris; i++)
            fprintf(f, "%s%u,", i % 16 ? " " : "\n    ", (unsigned)m->tri_material[i]);
        fputs("\n};\n", f);
    }
    if (m->nmaterials > 0) {
        fprintf(f, "static const sl_material %s_mat[%d] = {\n", p, m->nmaterials);
        for (i = 0; i < m->nmaterials; i++)
            put_material(f, &m->materials[i]);
        fputs("};\n", f);
    }
}

/* The object's fw_object initializer; sp names the scene's materials. */
static void put_object(FILE *f, const char *p, const char *sp, const sl_object *o)
{
    const sl_mesh *m = &o->mesh;
    int i;
    fprintf(f, "    {{%s_pos, %s_nrm, %d, %s_tri, %d, ", p, p, m->nverts, p, m->ntris);
    if (m->tri_material)
        fprintf(f, "%s_tm, ", p);
    else
        fputs("NULL, ", f);
    if (m->nmaterials > 0)
        fprintf(f, "%s_mat, %d, 0, NULL, NULL, 0, NULL},\n     {{", p, m->nmaterials);
    else
        fputs("NULL, 0, 0, NULL, NULL, 0, NULL},\n     {{", f);
    for (i = 0; i < 16; i++) {
        put_f(f, o->model.m[i]);
        fputs(i < 15 ? ", " : "}},\n     ", f);
    }
    if (o->material >= 0)
        fprintf(f, "&%s_mat[%d], ", sp, o->material);
    else
        fputs("NULL, ", f);
    if (o->back_material >= 0)
        fprintf(f, "&%s_mat[%d]},\n", sp, o->back_material);
    else
        fputs("NULL},\n", f);
}

static void put_light(FILE *f, const sl_light *l)
{
    fprintf(f, "    {.kind = %s, .position = ", l->kind == SL_LIGHT_POINT ? "SL_LIGHT_POINT"
                                                                      : "SL_LIGHT_DIRECTIONAL");
    put_v3(f, l->position);
    fputs(",\n     .ambient = ", f);
    put_v3(f, l->ambient);
    fputs(", .diffuse = ", f);
    put_v3(f, l->diffuse);
    fputs(", .specular = ", f);
    put_v3(f, l->specular);
    fputs(",\n     .k0 = ", f);
    put_f(f, l->k0);
    fputs(", .k1 = ", f);
    put_f(f, l->k1);
    fputs(", .k2 = ", f);
    put_f(f, l->k2);
    fputs(", .spot_direction = ", f);
    put_v3(f, l->spot_direction);
    fputs(",\n     .spot_exponent = ", f);
    put_f(f, l->spot_exponent);
    fputs(", .spot_cutoff = ", f);
    put_f(f, l->spot_cutoff);
    fputs("},\n", f);
}

/* Every array of scene s, named after `name`. */
static void put_scene_arrays(FILE *f, const char *name, const sl_scene *s)
{
    char p[64];
    int i;
    for (i = 0; i < s->nobjects; i++) {
        snprintf(p, sizeof p, "%s_o%d", name, i);
        put_mesh_arrays(f, p, &s->objects[i].mesh);
    }
    if (s->nmaterials > 0) {
        fprintf(f, "static const sl_material %s_mat[%d] = {\n", name, s->nmaterials);
        for (i = 0; i < s->nmaterials; i++)
            put_material(f, &s->materials[i]);
        fputs("};\n", f);
    }
    fprintf(f, "static const sl_light %s_light[%d] = {\n", name, s->nlights > 0 ? s->nlights : 1);
    for (i = 0; i < s->nlights; i++)
        put_light(f, &s->lights[i]);
    fprintf(f, "};\nstatic const fw_object %s_obj[%d] = {\n", name, s->nobjects);
    for (i = 0; i < s->nobjects; i++) {
        snprintf(p, sizeof p, "%s_o%d", name, i);
        put_object(f, p, name, &s->objects[i]);
    }
    fputs("};\n\n", f);
}

static void put_opts(FILE *f, const sl_render_opts *o)
{
    fprintf(f, "     {(sl_shading)%d, (sl_specular_form)%d, (sl_viewer)%d, (sl_interp)%d, "
               "(sl_lighting_model)%d, %d, %d, %d, %d},\n",
            (int)o->shading, (int)o->specular, (int)o->viewer, (int)o->interp,
            (int)o->lighting, o->cull_back, o->two_sided, o->separate_specular, o->filter);
}

/* The fw_scene initializer of scene s. */
static void put_scene(FILE *f, const char *name, const sl_scene *s)
{
    const sl_camera *c = &s->camera;
    fprintf(f, "    {\"%s\", %d, %d, ", name, s->width, s->height);
    put_v3(f, s->background);
    fputs(",\n     {", f);
    put_v3(f, c->eye);
    fputs(", ", f);
    put_v3(f, c->at);
    fputs(", ", f);
    put_v3(f, c->up);
    fputs(", ", f);
    put_f(f, c->fovy_degrees);
    fputs(", ", f);
    put_f(f, c->znear);
    fputs(", ", f);
    put_f(f, c->zfar);
    fputs("},\n     ", f);
    put_v3(f, s->global_ambient);
    fprintf(f, ", %d, %s_light,\n", s->nlights, name);
    put_opts(f, &s->opts);
    fprintf(f, "     %d, %s_obj},\n", s->nobjects, name);
}

static int load(sl_scene *s, const char *path, int w, int h)
{
    sl_error err;
    char msg[600];
    if (sl_scene_load(s, path, &err) == SL_OK) {
        s->width = w;
        s->height = h;
        if (sl_scene_build(s, &err) == SL_OK)
            return 0;
    }
    fprintf(stderr, "%s\n", sl_error_format(&err, msg, sizeof msg));
    return -1;
}

/* 1 if "NAME=PATH" has a NAME that can name C arrays. */
static int good_name(const char *arg)
{
    const char *p = arg;
    if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || *p == '_'))
        return 0;
    while (*p && *p != '=' && ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                               (*p >= '0' && *p <= '9') || *p == '_') && p - arg < 32)
        p++;
    return *p == '=' && p[1] != '\0';
}

/* Writes the scenes args[0..n) ("NAME=PATH") to f; -1 on a failure. */
static int write_scenes(FILE *f, char **args, int n, int w, int h)
{
    static sl_scene s[8];
    int i, j, max_verts = 1;
    fputs("/* Generated by src/tools/flash_scene.c: do not edit. */\n"
          "#include <stddef.h>\n#include \"fw_scene.h\"\n\n", f);
    for (i = 0; i < n; i++) {
        char *eq = strchr(args[i], '=');
        *eq = '\0';
        if (load(&s[i], eq + 1, w, h) != 0)
            return -1;
        put_scene_arrays(f, args[i], &s[i]);
        for (j = 0; j < s[i].nobjects; j++)
            if (s[i].objects[j].mesh.nverts > max_verts)
                max_verts = s[i].objects[j].mesh.nverts;
    }
    fprintf(f, "const fw_scene fw_scenes[%d] = {\n", n);
    for (i = 0; i < n; i++) {
        put_scene(f, args[i], &s[i]);
        sl_scene_release(&s[i]);
    }
    fprintf(f, "};\nconst int fw_nscenes = %d;\n\n", n);
    fprintf(f, "/* The largest mesh has %d vertices: sl_scratch_bytes_for's bytes,\n"
               " * in sl_xvertex for their alignment. */\n"
               "sl_xvertex fw_scratch[(%d * SL_SCRATCH_VERTEX_BYTES + sizeof(sl_xvertex) - 1) /\n"
               "                      sizeof(sl_xvertex)];\n"
               "const size_t fw_scratch_bytes = sizeof fw_scratch;\n", max_verts, max_verts);
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    int w = 64, h = 64, i, first = 0, rc;
    FILE *f;
    for (i = 1; i < argc && !first; i++) {
        if (!strcmp(argv[i], "--size") && i + 1 < argc) {
            if (sscanf(argv[++i], "%dx%d", &w, &h) != 2 || w < 1 || h < 1)
                first = -1;
        } else if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = argv[++i];
        } else if (good_name(argv[i])) {
            first = i;
        } else {
            first = -1;
        }
    }
    for (i = first > 0 ? first : argc; i < argc; i++)
        if (!good_name(argv[i]))
            first = -1;
    if (first <= 0 || !out || argc - first > 8) {
        fprintf(stderr, "usage: flash_scene --size WxH -o OUT.c NAME=SCENE... (at most 8; each "
                        "NAME a C identifier of at most 31 characters)\n");
        return 2;
    }
    if (!(f = fopen(out, "w"))) {
        perror(out);
        return 1;
    }
    rc = write_scenes(f, argv + first, argc - first, w, h);
    if (fclose(f) != 0 || rc != 0) {
        remove(out);
        return 1;
    }
    return 0;
}
