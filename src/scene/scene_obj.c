/* scene_obj.c — the scene made around an OBJ file (scanlit/obj.h), for
 * `scanlit render FILE.obj`.
 *
 * The mesh is read once to find its bounding sphere: centre c, the middle
 * of its bounding box, and radius r, the farthest vertex from c.  The
 * camera looks at c from the view's direction w (front +z, side +x, top +y,
 * iso (1,1,1)/sqrt 3) at the distance that fits the sphere in the canonical
 * field of view (tan(fovy/2) = 1/2) with a tenth to spare, d = 1.1 r / sin
 * (fovy/2); near and far hold the sphere, d -+ 1.05 r.  One directional
 * light shines from over the viewer's left shoulder, L = normalize(w +
 * 0.6 up - 0.5 right).  The camera, the light and the shading go through
 * the scene parser, so they are checked as a scene file's are; the mesh
 * object keeps its own materials (material -1: sl_material_default() where
 * the file has none) and crease 60, as a `mesh FILE` statement does.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "scanlit/obj.h"

static const char *const view_names[] = {"front", "side", "top", "iso"};

const char *sl_view_name(sl_view v)
{
    return (unsigned)v < 4u ? view_names[v] : NULL;
}

int sl_view_parse(const char *s)
{
    int i;
    for (i = 0; s && i < 4; i++)
        if (strcmp(s, view_names[i]) == 0)
            return i;
    return -1;
}

int sl_path_is_obj(const char *path)
{
    size_t n = path ? strlen(path) : 0;
    return n > 4 && strcasecmp(path + n - 4, ".obj") == 0;
}

/* The middle of the mesh's bounding box and the farthest vertex from it. */
static void bounds(const sl_mesh *m, double c[3], double *r)
{
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    int i, k;
    for (i = 0; i < m->nverts; i++) {
        const float p[3] = {m->pos[i].x, m->pos[i].y, m->pos[i].z};
        for (k = 0; k < 3; k++) {
            lo[k] = p[k] < lo[k] ? p[k] : lo[k];
            hi[k] = p[k] > hi[k] ? p[k] : hi[k];
        }
    }
    for (k = 0; k < 3; k++)
        c[k] = m->nverts ? 0.5 * lo[k] + 0.5 * hi[k] : 0.0;
    for (i = 0, *r = 0.0; i < m->nverts; i++) {
        double x = m->pos[i].x - c[0], y = m->pos[i].y - c[1], z = m->pos[i].z - c[2];
        double d = sqrt(x * x + y * y + z * z);
        *r = d > *r ? d : *r;
    }
}

static void unit(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= n, v[1] /= n, v[2] /= n;
}

/* The camera, the light and the shading as scene-file text. */
static int scene_text(char *buf, size_t size, sl_view view, const double c[3], double r)
{
    static const double dirs[4][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
    static const double ups[4][3] = {{0, 1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 1, 0}};
    double w[3], u[3], rt[3], l[3], d;
    int k, n;
    memcpy(w, dirs[view], sizeof w);
    memcpy(u, ups[view], sizeof u);
    unit(w);
    /* right = -w x up: the camera looks along -w */
    rt[0] = -(w[1] * u[2] - w[2] * u[1]);
    rt[1] = -(w[2] * u[0] - w[0] * u[2]);
    rt[2] = -(w[0] * u[1] - w[1] * u[0]);
    unit(rt);
    for (k = 0; k < 3; k++)
        l[k] = w[k] + 0.6 * u[k] - 0.5 * rt[k];
    unit(l);
    r = r > 0.0 ? r : 1.0; /* a single point: a unit sphere around it */
    d = 1.1 * r / sin(atan(0.5));
    n = snprintf(buf, size, "camera eye %.9g %.9g %.9g at %.9g %.9g %.9g up %.9g %.9g %.9g "
                 "near %.9g far %.9g\nlight directional %.9g %.9g %.9g\nshading phong\n",
                 c[0] + d * w[0], c[1] + d * w[1], c[2] + d * w[2], c[0], c[1], c[2], u[0],
                 u[1], u[2], d - 1.05 * r, d + 1.05 * r, l[0], l[1], l[2]);
    return n > 0 && (size_t)n < size ? SL_OK : SL_FAIL;
}

int sl_scene_from_obj(sl_scene *s, const char *path, sl_view view, sl_warnings *warn,
                      sl_error *err)
{
    char text[1024];
    double c[3], r;
    sl_mesh m;
    sl_object *o;
    sl_error e;
    sl_error_clear(&e);
    if (!s || !path)
        return sl_error_set(err, path ? path : "", 0, "no scene or no path");
    sl_scene_init(s);
    if ((unsigned)view > SL_VIEW_ISO)
        return sl_error_set(err, path, 0, "unknown view %d", (int)view);
    if (strlen(path) >= sizeof o->path)
        return sl_error_set(err, path, 0, "path is too long");
    if (sl_mesh_load_obj_warn(&m, path, 60.0f, warn, err) != SL_OK)
        return SL_FAIL;
    bounds(&m, c, &r);
    sl_mesh_release(&m);
    if (!(r < 1e30) || !(fabs(c[0]) + fabs(c[1]) + fabs(c[2]) < 1e30))
        return sl_error_set(err, path, 0, "the mesh reaches past 1e30: too large to frame");
    if (scene_text(text, sizeof text, view, c, r) != SL_OK ||
        sl_scene_parse(s, text, path, &e) != SL_OK)
        return sl_error_set(err, path, 0, "cannot frame the mesh (centre %g %g %g, radius %g): "
                            "%s", c[0], c[1], c[2], r, e.msg);
    if (!(o = calloc(1, sizeof *o))) {
        sl_scene_release(s);
        return sl_error_set(err, path, 0, "out of memory");
    }
    o->kind = SL_OBJ_MESH;
    snprintf(o->path, sizeof o->path, "%s", path);
    o->radius = 1.0f;
    o->minor_radius = 0.25f;
    o->size = 2.0f;
    o->crease_degrees = 60.0f;
    o->material = -1;
    o->back_material = -1;
    o->model = sl_mat4_identity();
    s->objects = o;
    s->nobjects = 1;
    return SL_OK;
}
