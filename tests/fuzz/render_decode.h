/* render_decode.h — the render fuzz target: bytes to a camera, lights, a
 * material, render options and triangles, drawn with every shading mode.
 * Included by harness.h (static functions only).
 *
 * Layout (missing bytes read as 0):
 *   byte 0      option bits: cull, two-sided, separate specular, affine,
 *               GL lighting, halfway, infinite viewer, scratch
 *   byte 1      bit 0-1 pixel format, 2-3 depth kind, 4 fuzzed camera,
 *               5 fuzzed model matrix
 *   byte 2-5    width, height (8..FZ_MAX_W), band start and rows
 *   byte 6      lights (0..SL_MAX_LIGHTS), vertices, triangles (bytes 7, 8)
 *   then        camera, model matrix, lights, material, vertices, normals,
 *               indices, each float as fz_float() reads it; the
 *               material's byte: bit 0 its colours fuzzed, bit 1 textured
 *               (a 4 x 4 RGB565 texture with its mip levels as map_Kd, and
 *               map_Ks with bit 2; bit 3 clamped; bits 4-5 the filter),
 *               then, last, the texture coordinates and -s/-o.
 * fz_float() reads a tag byte first so that special values are cheap to
 * reach: raw bits, NaN, +-Inf, +-1e30, +-1e-30, 0, a small integer or a
 * byte / 16 - 8.
 */
#ifndef SCANLIT_FUZZ_RENDER_DECODE_H
#define SCANLIT_FUZZ_RENDER_DECODE_H

#define FZ_MAX_TRIS 24
#define FZ_MAX_VERTS 32

typedef struct fz_reader {
    const uint8_t *p;
    size_t n, at;
} fz_reader;

static inline unsigned fz_byte(fz_reader *r)
{
    return r->at < r->n ? r->p[r->at++] : 0u;
}

static inline float fz_float(fz_reader *r)
{
    unsigned tag = fz_byte(r), b;
    uint32_t bits = 0;
    float f;
    int i;
    switch (tag % 10) {
    case 0:
        for (i = 0; i < 4; i++)
            bits = bits << 8 | fz_byte(r);
        memcpy(&f, &bits, sizeof f);
        return f;
    case 1: return NAN;
    case 2: return tag & 16 ? -INFINITY : INFINITY;
    case 3: return tag & 16 ? -1e30f : 1e30f;
    case 4: return tag & 16 ? -1e-30f : 1e-30f;
    case 5: return 0.0f;
    case 6: return (float)(int8_t)fz_byte(r);
    case 7: b = fz_byte(r); return (float)b / 16.0f - 8.0f;
    case 8: b = fz_byte(r); return ((float)b - 128.0f) * 1e5f;
    default: b = fz_byte(r); return ((float)b - 128.0f) * 1e-4f;
    }
}

static inline sl_vec3 fz_vec3(fz_reader *r)
{
    sl_vec3 v;
    v.x = fz_float(r);
    v.y = fz_float(r);
    v.z = fz_float(r);
    return v;
}

typedef struct fz_render_input {
    sl_render_opts opts;
    sl_camera cam;
    sl_mat4 model;
    sl_light lights[SL_MAX_LIGHTS];
    int nlights, w, h, y0, rows, depth, scratch;
    sl_pixel_format format;
    sl_material mat;
    sl_vec3 pos[FZ_MAX_VERTS], nrm[FZ_MAX_VERTS];
    uint32_t tri[3 * FZ_MAX_TRIS];
    float uv[2 * FZ_MAX_VERTS];
    uint16_t texels[16 + 4 + 1];  /* 4 x 4, 2 x 2, 1 x 1 */
    sl_texture tex;
    sl_mesh mesh;
} fz_render_input;

/* A textured material: the texels from bytes, the levels built, uv and the
 * maps' -s/-o from floats (any, NaN and huge included). */
static inline void fz_decode_texture(fz_reader *r, fz_render_input *in, unsigned bits, int nv)
{
    int i;
    for (i = 0; i < 16; i++)
        in->texels[i] = (uint16_t)(fz_byte(r) << 8 | fz_byte(r));
    sl_texture_init(&in->tex, SL_TEXEL_RGB565, 4, 4, in->texels);
    sl_texture_build_mips(&in->tex, in->texels + 16);
    for (i = 0; i < 2 * nv; i++)
        in->uv[i] = fz_float(r);
    in->mat.map_kd = sl_texmap_of(&in->tex);
    in->mat.map_kd.scale[0] = fz_float(r);
    in->mat.map_kd.offset[1] = fz_float(r);
    in->mat.map_kd.clamp = (bits >> 3) & 1;
    if ((bits >> 2) & 1)
        in->mat.map_ks = in->mat.map_kd;
    in->opts.filter = (int)((bits >> 4) & 3) % 3;
    in->mesh.uv = in->uv;
}

static inline void fz_decode_frame(fz_reader *r, fz_render_input *in)
{
    unsigned o = fz_byte(r), f = fz_byte(r);
    in->opts = sl_render_opts_default();
    in->opts.cull_back = o & 1;
    in->opts.two_sided = (o >> 1) & 1;
    in->opts.separate_specular = (o >> 2) & 1;
    in->opts.interp = (o >> 3) & 1 ? SL_INTERP_AFFINE : SL_INTERP_PERSPECTIVE;
    in->opts.lighting = (o >> 4) & 1 ? SL_LIGHTING_GL : SL_LIGHTING_TEXTBOOK;
    in->opts.specular = (o >> 5) & 1 ? SL_SPECULAR_HALFWAY : SL_SPECULAR_REFLECT;
    in->opts.viewer = (o >> 6) & 1 ? SL_VIEWER_INFINITE : SL_VIEWER_LOCAL;
    in->scratch = (o >> 7) & 1;
    in->format = (sl_pixel_format)((f & 3) % 3);
    in->depth = (int)((f >> 2) & 3) % 3;
    in->w = 8 + (int)(fz_byte(r) % (FZ_MAX_W - 7));
    in->h = 8 + (int)(fz_byte(r) % (FZ_MAX_W - 7));
    in->y0 = (int)(fz_byte(r) % (unsigned)in->h);
    in->rows = 1 + (int)(fz_byte(r) % (unsigned)(in->h - in->y0));
    in->cam = sl_camera_canonical();
    if ((f >> 4) & 1) {
        in->cam.eye = fz_vec3(r);
        in->cam.at = fz_vec3(r);
        in->cam.up = fz_vec3(r);
        in->cam.fovy_degrees = fz_float(r);
        in->cam.znear = fz_float(r);
        in->cam.zfar = fz_float(r);
    }
    in->model = sl_mat4_identity();
    if ((f >> 5) & 1) {
        int i;
        for (i = 0; i < 16; i++)
            in->model.m[i] = fz_float(r);
    }
}

static inline void fz_decode_scene(fz_reader *r, fz_render_input *in)
{
    int i, nv, nt;
    unsigned tex_bits;
    in->nlights = (int)(fz_byte(r) % (SL_MAX_LIGHTS + 1));
    nv = 1 + (int)(fz_byte(r) % FZ_MAX_VERTS);
    nt = (int)(fz_byte(r) % (FZ_MAX_TRIS + 1));
    for (i = 0; i < in->nlights; i++) {
        sl_light *l = &in->lights[i];
        unsigned k = fz_byte(r);
        *l = sl_light_default();
        l->kind = k & 1 ? SL_LIGHT_DIRECTIONAL : SL_LIGHT_POINT;
        l->position = fz_vec3(r);
        if (k & 2) {
            l->ambient = fz_vec3(r);
            l->diffuse = fz_vec3(r);
            l->specular = fz_vec3(r);
        }
        if (k & 4) {
            l->k0 = fz_float(r);
            l->k1 = fz_float(r);
            l->k2 = fz_float(r);
        }
        if (k & 8) {
            l->spot_direction = fz_vec3(r);
            l->spot_cutoff = fz_float(r);
            l->spot_exponent = fz_float(r);
        }
    }
    in->mat = sl_material_default();
    tex_bits = fz_byte(r);
    if (tex_bits & 1) {
        in->mat.ka = fz_vec3(r);
        in->mat.kd = fz_vec3(r);
        in->mat.ks = fz_vec3(r);
        in->mat.ke = fz_vec3(r);
        in->mat.n = fz_float(r);
    }
    for (i = 0; i < nv; i++) {
        in->pos[i] = fz_vec3(r);
        in->nrm[i] = fz_vec3(r);
    }
    for (i = 0; i < 3 * nt; i++)
        in->tri[i] = fz_byte(r) % (unsigned)nv;
    memset(&in->mesh, 0, sizeof in->mesh);
    in->mesh.pos = in->pos;
    in->mesh.nrm = in->nrm;
    in->mesh.nverts = nv;
    in->mesh.tri = in->tri;
    in->mesh.ntris = nt;
    if (tex_bits & 2)
        fz_decode_texture(r, in, tex_bits, nv);
}

static inline int fuzz_render_one(const uint8_t *data, size_t size, char *msg, size_t msize)
{
    static fz_fb g;
    static fz_render_input in;
    static sl_xvertex scratch[FZ_MAX_VERTS];
    fz_reader r;
    sl_error err;
    int mode;
    r.p = data;
    r.n = size;
    r.at = 0;
    fz_decode_frame(&r, &in);
    fz_decode_scene(&r, &in);
    for (mode = 0; mode < sl_shading_count(); mode++) {
        sl_renderer ren;
        in.opts.shading = (sl_shading)mode;
        fz_fb_init(&g, in.w, in.h, in.y0, in.rows, in.format, in.depth);
        sl_framebuffer_clear(&g.fb, sl_v3(0.5f, 0.25f, 0.125f));
        sl_renderer_init(&ren, &g.fb, &in.cam, in.lights, in.nlights, sl_v3(0.1f, 0.1f, 0.1f),
                         &in.opts);
        if (in.scratch)
            sl_renderer_set_scratch(&ren, scratch, sizeof scratch);
        if (sl_draw_mesh(&ren, &in.mesh, &in.model, &in.mat, NULL, &err) != SL_OK)
            return fz_fail(msg, msize, "%s: draw failed: %s", sl_shading_name((sl_shading)mode),
                           err.msg);
        if (fz_fb_check(&g, msg, msize))
            return 1;
    }
    return 0;
}

#endif
