/* gl_shader.c — the GLSL programs of the OpenGL reference renderer.
 *
 * One lighting function, illuminate(), evaluates the textbook equation in
 * eye space; it reads lights, materials and the global ambient from GL's
 * built-in state (gl_LightSource[], gl_FrontMaterial, gl_BackMaterial,
 * gl_LightModel), which gl_state.c fills for fixed function as well, and only
 * the choices GL state cannot hold from uniforms (form, viewer, unclamped n).
 * Three programs use it:
 *   per vertex     lit in the vertex shader, colours clamped, interpolated
 *   per face       the same shader fed the face normal and the centroid
 *                  (eye space) at all three corners, interpolated flat
 *   per fragment   eye-space P and N interpolated, N renormalized, lit in
 *                  the fragment shader
 * Each comes in three interpolations: GLSL 1.20 varyings (perspective
 * correct), GLSL 1.30 `noperspective` (affine) and `flat` (last vertex).
 * gl_Position is ftransform(), so coverage is the fixed-function coverage,
 * and the side a fragment shows is decided as fixed function decides it.
 * Textures (gl_texture.c): the fragment shaders sample map_Kd, map_Ka and
 * map_Ks (units 0, 1, 2; uv from texture coordinate set 1, perspective-
 * correct or noperspective as --interp says, whatever the colours'
 * qualifier); per vertex and per face multiply the interpolated colour
 * by map_Kd's texel and add the separate specular after (GL_MODULATE),
 * per fragment multiplies Kd, Ka (map_Ka's texel, else map_Kd's) and Ks
 * before lighting.  Without maps every texel is 1: the same colours.
 * Programs are compiled on first use and kept with the context.
 */
#ifdef SL_HAVE_OSMESA
#include <string.h>
#include "gl_internal.h"

#include "gl_headers.h"

static struct {
    PFNGLCREATESHADERPROC CreateShader;
    PFNGLSHADERSOURCEPROC ShaderSource;
    PFNGLCOMPILESHADERPROC CompileShader;
    PFNGLGETSHADERIVPROC GetShaderiv;
    PFNGLGETSHADERINFOLOGPROC GetShaderInfoLog;
    PFNGLDELETESHADERPROC DeleteShader;
    PFNGLCREATEPROGRAMPROC CreateProgram;
    PFNGLATTACHSHADERPROC AttachShader;
    PFNGLLINKPROGRAMPROC LinkProgram;
    PFNGLGETPROGRAMIVPROC GetProgramiv;
    PFNGLGETPROGRAMINFOLOGPROC GetProgramInfoLog;
    PFNGLDELETEPROGRAMPROC DeleteProgram;
    PFNGLUSEPROGRAMPROC UseProgram;
    PFNGLGETUNIFORMLOCATIONPROC GetUniformLocation;
    PFNGLUNIFORM1IPROC Uniform1i;
    PFNGLUNIFORM2FPROC Uniform2f;
    PFNGLUNIFORM4FPROC Uniform4f;
} gl2;

typedef struct program {
    GLuint id;
    GLint nlights, halfway, local, two_sided, separate, n;
    GLint tex[3], map[3], st[3]; /* map_Kd, map_Ka, map_Ks */
} program;

static program programs[SL_GLREF_NPATHS][SL_GLREF_NINTERPS][2]; /* [2]: uv affine */
static const program *current;

#define LOAD(field, type, name)                                               \
    do {                                                                      \
        sl_glref_proc p_ = sl_glref_get_proc(name);                           \
        if (!p_)                                                              \
            return sl_error_set(err, "", 0, "OpenGL: %s not available", name); \
        gl2.field = (type)p_;                                                 \
    } while (0)

int sl_glref_load_functions(sl_error *err)
{
    LOAD(CreateShader, PFNGLCREATESHADERPROC, "glCreateShader");
    LOAD(ShaderSource, PFNGLSHADERSOURCEPROC, "glShaderSource");
    LOAD(CompileShader, PFNGLCOMPILESHADERPROC, "glCompileShader");
    LOAD(GetShaderiv, PFNGLGETSHADERIVPROC, "glGetShaderiv");
    LOAD(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC, "glGetShaderInfoLog");
    LOAD(DeleteShader, PFNGLDELETESHADERPROC, "glDeleteShader");
    LOAD(CreateProgram, PFNGLCREATEPROGRAMPROC, "glCreateProgram");
    LOAD(AttachShader, PFNGLATTACHSHADERPROC, "glAttachShader");
    LOAD(LinkProgram, PFNGLLINKPROGRAMPROC, "glLinkProgram");
    LOAD(GetProgramiv, PFNGLGETPROGRAMIVPROC, "glGetProgramiv");
    LOAD(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC, "glGetProgramInfoLog");
    LOAD(DeleteProgram, PFNGLDELETEPROGRAMPROC, "glDeleteProgram");
    LOAD(UseProgram, PFNGLUSEPROGRAMPROC, "glUseProgram");
    LOAD(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC, "glGetUniformLocation");
    LOAD(Uniform1i, PFNGLUNIFORM1IPROC, "glUniform1i");
    LOAD(Uniform2f, PFNGLUNIFORM2FPROC, "glUniform2f");
    LOAD(Uniform4f, PFNGLUNIFORM4FPROC, "glUniform4f");
    return SL_OK;
}

static const char *const prelude[SL_GLREF_NINTERPS] = {
    "#version 120\n#define SL_OUT varying\n#define SL_IN varying\n",
    "#version 130\n#define SL_OUT noperspective out\n#define SL_IN noperspective in\n",
    "#version 130\n#define SL_OUT flat out\n#define SL_IN flat in\n",
};

/* The qualifier of the texture coordinates: [version 130][affine]. */
static const char *const uv_prelude[2][2] = {
    {"#define SL_UV_OUT varying\n#define SL_UV_IN varying\n",
     "#define SL_UV_OUT varying\n#define SL_UV_IN varying\n"},
    {"#define SL_UV_OUT smooth out\n#define SL_UV_IN smooth in\n",
     "#define SL_UV_OUT noperspective out\n#define SL_UV_IN noperspective in\n"},
};

/* The maps, fragment shaders only: a texel of each, 1 without the map. */
static const char tex_src[] =
    "uniform sampler2D u_tex_kd, u_tex_ka, u_tex_ks;\n"
    "uniform bool u_map_kd, u_map_ka, u_map_ks;\n"
    "uniform vec4 u_st_kd, u_st_ka, u_st_ks; /* -s u v, -o u v */\n"
    "vec3 texel(sampler2D t, bool on, vec4 st, vec2 uv) {\n"
    "    return on ? texture2D(t, uv * st.xy + st.zw).rgb : vec3(1.0);\n"
    "}\n";

/* The equation, shared by all stages. */
static const char light_src[] =
    "uniform int u_nlights;\n"
    "uniform bool u_halfway, u_local, u_two_sided, u_separate;\n"
    "uniform vec2 u_n; /* specular exponent n: front, back */\n"
    "/* texels multiplying Ka, Kd, Ks (per-fragment textured), else 1 */\n"
    "vec3 g_Ta = vec3(1.0), g_Td = vec3(1.0), g_Ts = vec3(1.0);\n"
    "vec3 unit(vec3 v) { float l2 = dot(v, v); return l2 > 0.0 ? v * inversesqrt(l2) : vec3(0.0); }\n"
    "/* max(x,0)^n with 0^0 = 1, as Mesa */\n"
    "float spec_pow(float x, float n) { return n == 0.0 ? 1.0 : (x > 0.0 ? pow(x, n) : 0.0); }\n"
    "/* att = 1/(k0 + k1 d + k2 d^2), positional lights only */\n"
    "float att(int i, float d2) {\n"
    "    float k0 = gl_LightSource[i].constantAttenuation;\n"
    "    float k1 = gl_LightSource[i].linearAttenuation;\n"
    "    float k2 = gl_LightSource[i].quadraticAttenuation;\n"
    "    if (k0 == 1.0 && k1 == 0.0 && k2 == 0.0) return 1.0;\n"
    "    return 1.0 / (k0 + k1 * sqrt(d2) + k2 * d2);\n"
    "}\n"
    "/* spot = max(-L.S,0)^e inside the cone, 0 outside; 1 when cutoff = 180 */\n"
    "float spot(int i, vec3 L) {\n"
    "    if (gl_LightSource[i].spotCutoff == 180.0) return 1.0;\n"
    "    float c = dot(-L, unit(gl_LightSource[i].spotDirection));\n"
    "    return c > gl_LightSource[i].spotCosCutoff ? spec_pow(c, gl_LightSource[i].spotExponent) : 0.0;\n"
    "}\n"
    "/* I = Ke + Ka*Ig + sum_i att_i*spot_i*(Ka*Ia + Kd*IL*max(N.L,0) + f_i*Ks*Is*spec_i)\n"
    " * spec_i = max(R.V,0)^n, R = 2(N.L)N - L;  halfway: max(N.H,0)^n, H = (L+V)/|L+V|\n"
    " * f_i = 1 if N.L > 0 else 0;  V = normalize(-P) (local) or (0,0,1) (infinite) */\n"
    "void illuminate(vec3 P, vec3 N, bool back, out vec3 prim, out vec3 spec) {\n"
    "    vec3 Ke = back ? gl_BackMaterial.emission.rgb : gl_FrontMaterial.emission.rgb;\n"
    "    vec3 Ka = back ? gl_BackMaterial.ambient.rgb : gl_FrontMaterial.ambient.rgb;\n"
    "    vec3 Kd = back ? gl_BackMaterial.diffuse.rgb : gl_FrontMaterial.diffuse.rgb;\n"
    "    vec3 Ks = back ? gl_BackMaterial.specular.rgb : gl_FrontMaterial.specular.rgb;\n"
    "    float n = back ? u_n.y : u_n.x;\n"
    "    Ka *= g_Ta; Kd *= g_Td; Ks *= g_Ts;\n"
    "    vec3 V = u_local ? unit(-P) : vec3(0.0, 0.0, 1.0);\n"
    "    prim = Ke + Ka * gl_LightModel.ambient.rgb;\n"
    "    spec = vec3(0.0);\n"
    "    for (int i = 0; i < SL_MAX_LIGHTS; i++) {\n"
    "        if (i >= u_nlights) break;\n"
    "        vec4 lp = gl_LightSource[i].position;\n"
    "        vec3 L;\n"
    "        float w = 1.0;\n"
    "        if (lp.w != 0.0) {\n"
    "            vec3 Lv = lp.xyz / lp.w - P;\n"
    "            L = unit(Lv);\n"
    "            w = att(i, dot(Lv, Lv));\n"
    "        } else {\n"
    "            L = unit(lp.xyz); /* directional: not attenuated */\n"
    "        }\n"
    "        w *= spot(i, L);\n"
    "        float NdotL = dot(N, L);\n"
    "        vec3 c = Ka * gl_LightSource[i].ambient.rgb\n"
    "               + Kd * gl_LightSource[i].diffuse.rgb * max(NdotL, 0.0);\n"
    "        prim += w * c;\n"
    "        if (NdotL > 0.0) {\n"
    "            float base = u_halfway ? dot(N, unit(L + V)) : dot(2.0 * NdotL * N - L, V);\n"
    "            spec += w * Ks * gl_LightSource[i].specular.rgb * spec_pow(base, n);\n"
    "        }\n"
    "    }\n"
    "}\n";

/* Which side a fragment shows comes from GL's two-sided colour selection
 * (GL_VERTEX_PROGRAM_TWO_SIDE), not gl_FrontFacing: the vertex shader marks
 * the front colour 1 and the back colour 0, and the rasterizer picks one by
 * the same facing rule as fixed function.  (softpipe reports gl_FrontFacing
 * false for front faces of an OSMesa buffer; the colour path is right on
 * both drivers.) */
#define FACING_DEFS                                                 \
    "#define FACING_VS gl_FrontColor = vec4(1.0); gl_BackColor = vec4(0.0);\n" \
    "#define FACING_BACK (u_two_sided && gl_Color.r < 0.5)\n"

/* Per vertex (and, with SL_FACE, per face): colours clamped before they
 * are interpolated, as GL clamps vertex colours. */
static const char vertex_vs[] =
    "SL_OUT vec3 v_front, v_front2, v_back, v_back2;\n"
    "SL_UV_OUT vec2 v_uv;\n"
    "void store(vec3 prim, vec3 spec, out vec3 c, out vec3 c2) {\n"
    "    if (u_separate) { c = clamp(prim, 0.0, 1.0); c2 = clamp(spec, 0.0, 1.0); }\n"
    "    else { c = clamp(prim + spec, 0.0, 1.0); c2 = vec3(0.0); }\n"
    "}\n"
    "void main() {\n"
    "#ifdef SL_FACE\n"
    "    vec3 P = gl_MultiTexCoord0.xyz; /* centroid, eye space */\n"
    "    vec3 N = gl_Normal;             /* face normal, eye space */\n"
    "#else\n"
    "    vec3 P = (gl_ModelViewMatrix * gl_Vertex).xyz;\n"
    "    vec3 N = unit(gl_NormalMatrix * gl_Normal);\n"
    "#endif\n"
    "    vec3 prim, spec, c, c2;\n"
    "    illuminate(P, N, false, prim, spec);\n"
    "    store(prim, spec, c, c2);\n"
    "    v_front = c; v_front2 = c2;\n"
    "    if (u_two_sided) { illuminate(P, -N, true, prim, spec); store(prim, spec, c, c2); }\n"
    "    v_back = c; v_back2 = c2;\n"
    "    v_uv = gl_MultiTexCoord1.xy;\n"
    "    FACING_VS\n"
    "    gl_Position = ftransform();\n"
    "}\n";

static const char vertex_fs[] =
    "SL_IN vec3 v_front, v_front2, v_back, v_back2;\n"
    "SL_UV_IN vec2 v_uv;\n"
    "void main() {\n"
    "    bool back = FACING_BACK;\n"
    "    vec3 T = texel(u_tex_kd, u_map_kd, u_st_kd, v_uv); /* GL_MODULATE */\n"
    "    vec3 c = back ? v_back * T + v_back2 : v_front * T + v_front2;\n"
    "    gl_FragColor = vec4(clamp(c, 0.0, 1.0), 1.0);\n"
    "}\n";

static const char fragment_vs[] =
    "SL_OUT vec3 v_P, v_N;\n"
    "SL_UV_OUT vec2 v_uv;\n"
    "void main() {\n"
    "    v_uv = gl_MultiTexCoord1.xy;\n"
    "    v_P = (gl_ModelViewMatrix * gl_Vertex).xyz;\n"
    "    v_N = unit(gl_NormalMatrix * gl_Normal);\n"
    "    FACING_VS\n"
    "    gl_Position = ftransform();\n"
    "}\n";

static const char fragment_fs[] =
    "SL_IN vec3 v_P, v_N;\n"
    "SL_UV_IN vec2 v_uv;\n"
    "void main() {\n"
    "    g_Td = texel(u_tex_kd, u_map_kd, u_st_kd, v_uv);\n"
    "    g_Ta = u_map_ka ? texel(u_tex_ka, true, u_st_ka, v_uv) : g_Td;\n"
    "    g_Ts = texel(u_tex_ks, u_map_ks, u_st_ks, v_uv);\n"
    "    bool back = FACING_BACK;\n"
    "    vec3 N = unit(v_N); /* interpolated normals are shorter than 1 */\n"
    "    if (back) N = -N;\n"
    "    vec3 prim, spec;\n"
    "    illuminate(v_P, N, back, prim, spec);\n"
    "    vec3 c = u_separate ? clamp(prim, 0.0, 1.0) + clamp(spec, 0.0, 1.0) : prim + spec;\n"
    "    gl_FragColor = vec4(clamp(c, 0.0, 1.0), 1.0);\n"
    "}\n";

#define STR_(x) #x
#define STR(x) STR_(x)

/* The first line of a GL info log, for an error message. */
static void first_line(char *log)
{
    char *nl = strchr(log, '\n');
    if (nl)
        *nl = 0;
}

static GLuint compile(GLenum stage, sl_glref_interp interp, int uv_affine, int face,
                      const char *body, sl_error *err)
{
    const char *src[7];
    char log[512];
    GLint ok = 0;
    GLuint sh = gl2.CreateShader(stage);
    src[0] = prelude[interp];
    src[1] = face ? "#define SL_MAX_LIGHTS " STR(SL_GLREF_MAX_LIGHTS) "\n#define SL_FACE 1\n"
                  : "#define SL_MAX_LIGHTS " STR(SL_GLREF_MAX_LIGHTS) "\n";
    src[2] = FACING_DEFS;
    src[3] = light_src;
    src[4] = uv_prelude[interp != SL_GLREF_SMOOTH][uv_affine != 0];
    src[5] = stage == GL_FRAGMENT_SHADER ? tex_src : "";
    src[6] = body;
    gl2.ShaderSource(sh, 7, src, NULL);
    gl2.CompileShader(sh);
    gl2.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (ok)
        return sh;
    log[0] = 0;
    gl2.GetShaderInfoLog(sh, (GLsizei)sizeof log, NULL, log);
    first_line(log);
    gl2.DeleteShader(sh);
    if (interp == SL_GLREF_AFFINE)
        sl_error_set(err, "", 0, "no GL equivalent for --interp affine (GLSL 1.30: %s)", log);
    else
        sl_error_set(err, "", 0, "GLSL %s shader: %s",
                     stage == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
    return 0;
}

static int link(program *pr, GLuint vs, GLuint fs, sl_error *err)
{
    char log[512];
    GLint ok = 0;
    GLuint id = gl2.CreateProgram();
    gl2.AttachShader(id, vs);
    gl2.AttachShader(id, fs);
    gl2.LinkProgram(id);
    gl2.DeleteShader(vs); /* freed with the program */
    gl2.DeleteShader(fs);
    gl2.GetProgramiv(id, GL_LINK_STATUS, &ok);
    if (!ok) {
        log[0] = 0;
        gl2.GetProgramInfoLog(id, (GLsizei)sizeof log, NULL, log);
        first_line(log);
        gl2.DeleteProgram(id);
        return sl_error_set(err, "", 0, "GLSL link: %s", log);
    }
    pr->id = id;
    pr->nlights = gl2.GetUniformLocation(id, "u_nlights");
    pr->halfway = gl2.GetUniformLocation(id, "u_halfway");
    pr->local = gl2.GetUniformLocation(id, "u_local");
    pr->two_sided = gl2.GetUniformLocation(id, "u_two_sided");
    pr->separate = gl2.GetUniformLocation(id, "u_separate");
    pr->n = gl2.GetUniformLocation(id, "u_n");
    pr->tex[0] = gl2.GetUniformLocation(id, "u_tex_kd");
    pr->tex[1] = gl2.GetUniformLocation(id, "u_tex_ka");
    pr->tex[2] = gl2.GetUniformLocation(id, "u_tex_ks");
    pr->map[0] = gl2.GetUniformLocation(id, "u_map_kd");
    pr->map[1] = gl2.GetUniformLocation(id, "u_map_ka");
    pr->map[2] = gl2.GetUniformLocation(id, "u_map_ks");
    pr->st[0] = gl2.GetUniformLocation(id, "u_st_kd");
    pr->st[1] = gl2.GetUniformLocation(id, "u_st_ka");
    pr->st[2] = gl2.GetUniformLocation(id, "u_st_ks");
    return SL_OK;
}

static int build(program *pr, sl_glref_path path, sl_glref_interp interp, int uv_affine,
                 sl_error *err)
{
    int per_fragment = path == SL_GLREF_FRAGMENT, face = path == SL_GLREF_FACE;
    GLuint vs, fs;
    vs = compile(GL_VERTEX_SHADER, interp, uv_affine, face, per_fragment ? fragment_vs : vertex_vs,
                 err);
    if (!vs)
        return SL_FAIL;
    fs = compile(GL_FRAGMENT_SHADER, interp, uv_affine, face,
                 per_fragment ? fragment_fs : vertex_fs, err);
    if (!fs) {
        gl2.DeleteShader(vs);
        return SL_FAIL;
    }
    return link(pr, vs, fs, err);
}

int sl_glref_use_program(const sl_scene *s, const sl_glref_plan *plan, sl_error *err)
{
    program *pr;
    int k;
    if (plan->path == SL_GLREF_FIXED) {
        sl_glref_unuse_program();
        return SL_OK;
    }
    pr = &programs[plan->path][plan->interp][plan->uv_affine != 0];
    if (!pr->id && build(pr, plan->path, plan->interp, plan->uv_affine, err) != SL_OK)
        return SL_FAIL;
    gl2.UseProgram(pr->id);
    current = pr;
    gl2.Uniform1i(pr->nlights, s->nlights);
    gl2.Uniform1i(pr->halfway, sl_render_opts_effective(&s->opts).specular == SL_SPECULAR_HALFWAY);
    gl2.Uniform1i(pr->local, s->opts.viewer == SL_VIEWER_LOCAL);
    gl2.Uniform1i(pr->two_sided, s->opts.two_sided != 0);
    gl2.Uniform1i(pr->separate, s->opts.separate_specular != 0);
    gl2.Uniform2f(pr->n, 0.0f, 0.0f);
    for (k = 0; k < 3; k++) {
        gl2.Uniform1i(pr->tex[k], k); /* texture unit k */
        gl2.Uniform1i(pr->map[k], 0);
    }
    return SL_OK;
}

void sl_glref_set_maps(const int on[3], const sl_texmap *const maps[3])
{
    int k;
    if (!current)
        return;
    for (k = 0; k < 3; k++) {
        gl2.Uniform1i(current->map[k], on[k] != 0);
        gl2.Uniform4f(current->st[k], maps[k]->scale[0], maps[k]->scale[1], maps[k]->offset[0],
                      maps[k]->offset[1]);
    }
}

void sl_glref_set_shininess(const sl_glref_plan *plan, float front_n, float back_n)
{
    if (current && plan->path != SL_GLREF_FIXED)
        gl2.Uniform2f(current->n, front_n, back_n);
}

void sl_glref_unuse_program(void)
{
    if (gl2.UseProgram)
        gl2.UseProgram(0);
    current = NULL;
}

void sl_glref_release_programs(int context_alive)
{
    int i, k, a;
    for (i = 0; i < SL_GLREF_NPATHS; i++)
        for (k = 0; k < SL_GLREF_NINTERPS; k++)
            for (a = 0; a < 2; a++) {
                if (context_alive && programs[i][k][a].id)
                    gl2.DeleteProgram(programs[i][k][a].id);
                memset(&programs[i][k][a], 0, sizeof programs[i][k][a]);
            }
    current = NULL;
}

#else
typedef int sl_glref_shader_unused; /* ISO C wants something in a file */
#endif
