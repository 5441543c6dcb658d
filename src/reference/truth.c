/* truth.c — ground truth: the frame set up in double precision (camera,
 * lights, object transforms), the analytic ray-cast and the public API.
 * See scanlit/truth.h.  The shapes are in truth_shapes.c, the equation in
 * truth_shade.c, the mesh ray-cast in truth_mesh.c.
 *
 * The camera is rebuilt here in double from the scene's eye, at, up and
 * fovy (the same numbers sl_camera_view and sl_camera_projection take),
 * so no single-precision matrix stands between the truth and the scene.
 */
#include <stdlib.h>
#include <string.h>
#include "truth_internal.h"

static const char *kind_name(sl_object_kind k)
{
    const char *name = sl_object_kind_name(k);
    return name ? name : "unknown object";
}

void sl_tr_mat_mul(const double *a, const double *b, double *out)
{
    int r, c, k;
    for (c = 0; c < 4; c++)
        for (r = 0; r < 4; r++) {
            double sum = 0.0;
            for (k = 0; k < 4; k++)
                sum += a[k * 4 + r] * b[c * 4 + k];
            out[c * 4 + r] = sum;
        }
}

void sl_tr_xform_point(const double *m, const double p[3], double out[3])
{
    double x = p[0], y = p[1], z = p[2];
    tr_set(out, m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13],
           m[2] * x + m[6] * y + m[10] * z + m[14]);
}

void sl_tr_xform_dir(const double *m, const double d[3], double out[3])
{
    double x = d[0], y = d[1], z = d[2];
    tr_set(out, m[0] * x + m[4] * y + m[8] * z, m[1] * x + m[5] * y + m[9] * z,
           m[2] * x + m[6] * y + m[10] * z);
}

void sl_tr_xform_normal(const double *inv, const double n[3], double out[3])
{
    /* (M^-1)^T n: row i of the transpose is column i of inv */
    tr_set(out, inv[0] * n[0] + inv[1] * n[1] + inv[2] * n[2],
           inv[4] * n[0] + inv[5] * n[1] + inv[6] * n[2],
           inv[8] * n[0] + inv[9] * n[1] + inv[10] * n[2]);
    tr_normalize(out);
}

/* gluLookAt in double; 0 when eye = at or up is parallel to the view. */
static int look_at(const sl_camera *cam, double m[16])
{
    double f[3], up[3], s[3], u[3], eye[3];
    tr_set(eye, cam->eye.x, cam->eye.y, cam->eye.z);
    tr_set(f, (double)cam->at.x - eye[0], (double)cam->at.y - eye[1], (double)cam->at.z - eye[2]);
    tr_set(up, cam->up.x, cam->up.y, cam->up.z);
    if (tr_normalize(f) == 0.0)
        return 0;
    tr_cross(f, up, s);
    if (tr_normalize(s) == 0.0)
        return 0;
    tr_cross(s, f, u);
    memset(m, 0, 16 * sizeof *m);
    m[0] = s[0]; m[4] = s[1]; m[8] = s[2];
    m[1] = u[0]; m[5] = u[1]; m[9] = u[2];
    m[2] = -f[0]; m[6] = -f[1]; m[10] = -f[2];
    m[12] = -tr_dot(s, eye);
    m[13] = -tr_dot(u, eye);
    m[14] = tr_dot(f, eye);
    m[15] = 1.0;
    return 1;
}

static void prepare_light(const sl_tr_ctx *c, const sl_light *l, sl_tr_light *e)
{
    double p[3], S[3];
    tr_set(p, l->position.x, l->position.y, l->position.z);
    tr_set(S, l->spot_direction.x, l->spot_direction.y, l->spot_direction.z);
    e->directional = l->kind == SL_LIGHT_DIRECTIONAL;
    if (e->directional) {
        sl_tr_xform_dir(c->view, p, e->pos);
        tr_normalize(e->pos);
    } else {
        sl_tr_xform_point(c->view, p, e->pos);
    }
    tr_set(e->Ia, l->ambient.x, l->ambient.y, l->ambient.z);
    tr_set(e->IL, l->diffuse.x, l->diffuse.y, l->diffuse.z);
    tr_set(e->Is, l->specular.x, l->specular.y, l->specular.z);
    e->k0 = l->k0;
    e->k1 = l->k1;
    e->k2 = l->k2;
    e->spot = l->spot_cutoff != 180.0f;
    sl_tr_xform_dir(c->view, S, e->S);
    tr_normalize(e->S);
    e->spot_exponent = l->spot_exponent;
    e->spot_cos_cutoff = cos((double)l->spot_cutoff * (SL_PI / 180.0));
}

static uint8_t unorm8(double v)
{
    v = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
    return (uint8_t)(v * 255.0 + 0.5);
}

static int init_camera(sl_tr_ctx *c, const sl_scene *s, sl_error *err)
{
    const sl_camera *cam = &s->camera;
    double fovy = cam->fovy_degrees;
    if (s->width < 1 || s->height < 1 || s->width > SL_MAX_IMAGE_SIDE || s->height > SL_MAX_IMAGE_SIDE)
        return sl_error_set(err, s->path, 0, "truth: bad image size %dx%d", s->width, s->height);
    if (!(fovy > 0.0 && fovy < 180.0))
        return sl_error_set(err, s->path, 0, "truth: field of view %g is not in (0,180)", fovy);
    if (!(cam->znear > 0.0f && cam->zfar > cam->znear))
        return sl_error_set(err, s->path, 0, "truth: need 0 < near < far (near %g, far %g)",
                            (double)cam->znear, (double)cam->zfar);
    if (!look_at(cam, c->view))
        return sl_error_set(err, s->path, 0, "truth: degenerate camera (eye = at, or up along the view)");
    c->w = s->width;
    c->h = s->height;
    c->tan_half = tan(fovy * (SL_PI / 360.0));
    c->aspect = (double)s->width / (double)s->height;
    c->znear = cam->znear;
    c->zfar = cam->zfar;
    return SL_OK;
}

static int check_mesh(const sl_object *o)
{
    const sl_mesh *m = &o->mesh;
    int i;
    if (!m->pos || !m->nrm || !m->tri || m->nverts < 0 || m->ntris < 0)
        return 0;
    for (i = 0; i < 3 * m->ntris; i++)
        if (m->tri[i] >= (uint32_t)m->nverts)
            return 0;
    return 1;
}

static int check_object(const sl_scene *s, const sl_object *o, sl_truth_mode mode, sl_error *err)
{
    const float *m = o->model.m;
    if (o->material >= s->nmaterials || o->back_material >= s->nmaterials)
        return sl_error_set(err, s->path, o->line, "truth: material index out of range");
    if (m[3] != 0.0f || m[7] != 0.0f || m[11] != 0.0f || m[15] != 1.0f)
        return sl_error_set(err, s->path, o->line, "truth: the model matrix is not affine");
    if (mode == SL_TRUTH_ANALYTIC && o->kind != SL_OBJ_SPHERE && o->kind != SL_OBJ_TORUS &&
        o->kind != SL_OBJ_PLANE)
        return sl_error_set(err, s->path, o->line, "no analytic truth for %s", kind_name(o->kind));
    if (mode == SL_TRUTH_MESH && !check_mesh(o))
        return sl_error_set(err, s->path, o->line,
                            "truth: %s has no valid mesh (call sl_scene_build)", kind_name(o->kind));
    return SL_OK;
}

int sl_tr_ctx_init(sl_tr_ctx *c, const sl_scene *s, sl_truth_mode mode, sl_error *err)
{
    int i;
    memset(c, 0, sizeof *c);
    c->s = s;
    if (mode != SL_TRUTH_ANALYTIC && mode != SL_TRUTH_MESH)
        return sl_error_set(err, s->path, 0, "truth: unknown mode %d", (int)mode);
    if (init_camera(c, s, err) != SL_OK)
        return SL_FAIL;
    if (s->nlights < 0 || s->nlights > SL_MAX_LIGHTS)
        return sl_error_set(err, s->path, 0, "truth: %d lights (at most %d)", s->nlights, SL_MAX_LIGHTS);
    if (s->nobjects < 0 || (s->nobjects > 0 && !s->objects))
        return sl_error_set(err, s->path, 0, "truth: bad object list");
    for (i = 0; i < s->nobjects; i++)
        if (check_object(s, &s->objects[i], mode, err) != SL_OK)
            return SL_FAIL;
    c->gl = s->opts.lighting == SL_LIGHTING_GL;
    c->form = c->gl ? SL_SPECULAR_HALFWAY : s->opts.specular;
    c->viewer = s->opts.viewer;
    tr_set(c->Ig, s->global_ambient.x, s->global_ambient.y, s->global_ambient.z);
    c->nlights = s->nlights;
    for (i = 0; i < s->nlights; i++)
        prepare_light(c, &s->lights[i], &c->light[i]);
    tr_set(c->bgc, s->background.x, s->background.y, s->background.z);
    for (i = 0; i < 3; i++)
        c->bg[i] = unorm8(c->bgc[i]);
    return SL_OK;
}

/* mv = view * model, and its inverse.  mv is affine: with c0 c1 c2 the
 * columns of its 3x3, the rows of the inverse 3x3 are c1 x c2, c2 x c0,
 * c0 x c1 over det = c0 . (c1 x c2); the translation is -A^-1 t. */
void sl_tr_object_xform(const sl_tr_ctx *c, const sl_object *o, sl_tr_xform *x)
{
    double model[16], col[3][3], row[3][3], det, t[3];
    int i, k;
    for (i = 0; i < 16; i++)
        model[i] = o->model.m[i];
    sl_tr_mat_mul(c->view, model, x->mv);
    for (k = 0; k < 3; k++)
        tr_set(col[k], x->mv[4 * k], x->mv[4 * k + 1], x->mv[4 * k + 2]);
    tr_cross(col[1], col[2], row[0]);
    tr_cross(col[2], col[0], row[1]);
    tr_cross(col[0], col[1], row[2]);
    det = tr_dot(col[0], row[0]);
    memset(x->inv, 0, sizeof x->inv);
    x->ok = det != 0.0 && isfinite(det);
    if (!x->ok)
        return;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            x->inv[4 * k + i] = row[i][k] / det;
    tr_set(t, x->mv[12], x->mv[13], x->mv[14]);
    sl_tr_xform_dir(x->inv, t, t);
    x->inv[12] = -t[0];
    x->inv[13] = -t[1];
    x->inv[14] = -t[2];
    x->inv[15] = 1.0;
}

void sl_tr_pixel_ray(const sl_tr_ctx *c, int x, int y, double d[3])
{
    double xw = x + 0.5, yw = c->h - (y + 0.5);
    double xn = 2.0 * xw / c->w - 1.0, yn = 2.0 * yw / c->h - 1.0;
    tr_set(d, xn * c->aspect * c->tan_half, yn * c->tan_half, -1.0);
}

/* Nearest analytic hit over all objects; xf may be NULL (computed here). */
static int analytic_hit(const sl_tr_ctx *c, const sl_tr_xform *xf, const double d[3], sl_tr_hit *best)
{
    const sl_scene *s = c->s;
    int i, found = 0;
    for (i = 0; i < s->nobjects; i++) {
        sl_tr_xform local;
        sl_tr_hit h;
        const sl_tr_xform *x = xf ? &xf[i] : &local;
        if (!xf)
            sl_tr_object_xform(c, &s->objects[i], &local);
        if (!x->ok || !sl_tr_intersect_shape(c, &s->objects[i], x, d, s->opts.cull_back, &h))
            continue;
        if (!found || h.t < best->t) {
            *best = h;
            best->object = i;
            found = 1;
        }
    }
    return found;
}

static int analytic_render(const sl_tr_ctx *c, uint8_t *rgb, uint8_t *mask, sl_error *err)
{
    const sl_scene *s = c->s;
    sl_tr_xform *xf = NULL;
    sl_truth_sample *sm = malloc(sizeof *sm);
    int x, y, i;
    if (s->nobjects > 0)
        xf = malloc((size_t)s->nobjects * sizeof *xf);
    if (!sm || (s->nobjects > 0 && !xf)) {
        free(sm);
        free(xf);
        return sl_error_set(err, s->path, 0, "truth: out of memory");
    }
    for (i = 0; i < s->nobjects; i++)
        sl_tr_object_xform(c, &s->objects[i], &xf[i]);
    for (y = 0; y < c->h; y++)
        for (x = 0; x < c->w; x++) {
            size_t p = (size_t)y * (size_t)c->w + (size_t)x;
            double d[3];
            sl_tr_hit h;
            sl_tr_pixel_ray(c, x, y, d);
            sl_tr_shade(c, analytic_hit(c, xf, d, &h) ? &h : NULL, d, sm);
            memcpy(rgb + 3 * p, sm->rgb, 3);
            if (mask)
                mask[p] = (uint8_t)sm->hit;
        }
    free(xf);
    free(sm);
    return SL_OK;
}

int sl_truth_available(const sl_scene *s, sl_truth_mode mode, sl_error *err)
{
    sl_tr_ctx c;
    if (!s) {
        sl_error_set(err, "", 0, "truth: no scene");
        return 0;
    }
    return sl_tr_ctx_init(&c, s, mode, err) == SL_OK;
}

int sl_truth_render(const sl_scene *s, sl_truth_mode mode, uint8_t *rgb, uint8_t *mask,
                    sl_error *err)
{
    sl_tr_ctx c;
    if (!s || !rgb)
        return sl_error_set(err, "", 0, "truth: missing scene or image");
    if (sl_tr_ctx_init(&c, s, mode, err) != SL_OK)
        return SL_FAIL;
    if (mode == SL_TRUTH_MESH)
        return sl_tr_mesh_render(&c, rgb, mask, err);
    return analytic_render(&c, rgb, mask, err);
}

int sl_truth_pixel(const sl_scene *s, sl_truth_mode mode, int x, int y, sl_truth_sample *out,
                   sl_error *err)
{
    sl_tr_ctx c;
    double d[3];
    sl_tr_hit h;
    if (!s || !out)
        return sl_error_set(err, "", 0, "truth: missing scene or sample");
    if (sl_tr_ctx_init(&c, s, mode, err) != SL_OK)
        return SL_FAIL;
    if (x < 0 || y < 0 || x >= c.w || y >= c.h)
        return sl_error_set(err, s->path, 0, "truth: pixel (%d,%d) outside the %dx%d image", x, y,
                            c.w, c.h);
    if (mode == SL_TRUTH_MESH)
        return sl_tr_mesh_pixel(&c, x, y, out);
    sl_tr_pixel_ray(&c, x, y, d);
    sl_tr_shade(&c, analytic_hit(&c, NULL, d, &h) ? &h : NULL, d, out);
    return SL_OK;
}
