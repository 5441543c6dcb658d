/* primitives.c — procedural meshes: UV sphere, torus, plane, cube; the
 * screen-space tessellation rule; releasing meshes.
 *
 * Every shape is centred at the origin in object space, y up, triangles
 * counter-clockwise seen from outside (the side the normals point to).
 * Normals are analytic: position / radius on the sphere, the tube's radial
 * direction on the torus, the face normal on the plane and the cube.  The
 * sphere and the torus share every vertex along their seams, so each edge
 * belongs to exactly two triangles, once in each direction.
 *
 * Each function fills *out with heap arrays (owned = 1, no materials) or
 * leaves it zeroed and reports the bad argument in *err.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "scanlit/mesh.h"

/* Arrays of a mesh under construction. */
typedef struct build {
    sl_vec3 *pos, *nrm;
    uint32_t *tri;
    int nverts, ntris;
} build;

static int size_ok(float s)
{
    return s > 0.0f && s <= 1e30f; /* false for NaN and Inf */
}

static int count_ok(const char *shape, long long nverts, long long ntris, sl_error *err)
{
    if (ntris > SL_MAX_MESH_TRIANGLES)
        return sl_error_set(err, "", 0, "%s: %lld triangles, more than the limit of %d",
                            shape, ntris, SL_MAX_MESH_TRIANGLES);
    if (nverts > SL_MAX_MESH_VERTICES)
        return sl_error_set(err, "", 0, "%s: %lld vertices, more than the limit of %d",
                            shape, nverts, SL_MAX_MESH_VERTICES);
    return SL_OK;
}

static int build_alloc(build *b, const char *shape, int nverts, int ntris, sl_error *err)
{
    b->pos = malloc((size_t)nverts * sizeof *b->pos);
    b->nrm = malloc((size_t)nverts * sizeof *b->nrm);
    b->tri = malloc((size_t)ntris * 3 * sizeof *b->tri);
    b->nverts = nverts;
    b->ntris = 0;
    if (b->pos && b->nrm && b->tri)
        return SL_OK;
    free(b->pos);
    free(b->nrm);
    free(b->tri);
    return sl_error_set(err, "", 0, "%s: out of memory (%d vertices, %d triangles)",
                        shape, nverts, ntris);
}

static void add_tri(build *b, int i0, int i1, int i2)
{
    uint32_t *t = b->tri + 3 * (size_t)b->ntris++;
    t[0] = (uint32_t)i0;
    t[1] = (uint32_t)i1;
    t[2] = (uint32_t)i2;
}

/* Two triangles of the quad a-b-d-c, where a b is one row and c d the next,
 * counter-clockwise when the row runs left to right and c lies below a. */
static void add_quad(build *b, int a, int bb, int c, int d)
{
    add_tri(b, a, c, d);
    add_tri(b, a, d, bb);
}

static void build_finish(build *b, sl_mesh *out)
{
    memset(out, 0, sizeof *out);
    out->pos = b->pos;
    out->nrm = b->nrm;
    out->nverts = b->nverts;
    out->tri = b->tri;
    out->ntris = b->ntris;
    out->owned = 1;
}

static int check_out(sl_mesh *out, const char *shape, sl_error *err)
{
    if (!out)
        return sl_error_set(err, "", 0, "%s: no mesh to fill", shape);
    memset(out, 0, sizeof *out);
    return SL_OK;
}

static int check_range(const char *shape, const char *what, int v, int lo, int hi, sl_error *err)
{
    if (v < lo || v > hi)
        return sl_error_set(err, "", 0, "%s: %s must be between %d and %d (got %d)",
                            shape, what, lo, hi, v);
    return SL_OK;
}

/* Vertex 0 is the north pole (+y), then stacks-1 rings of `slices` vertices
 * from north to south, then the south pole.  Ring i sits at polar angle
 * theta = pi i / stacks; slice j at azimuth phi = 2 pi j / slices, measured
 * from +z towards +x. */
static void sphere_fill(build *b, float radius, int stacks, int slices)
{
    int i, j, k = 1, south = 1 + (stacks - 1) * slices;
    b->nrm[0] = sl_v3(0.0f, 1.0f, 0.0f);
    b->nrm[south] = sl_v3(0.0f, -1.0f, 0.0f);
    for (i = 1; i < stacks; i++) {
        double theta = SL_PI * i / stacks, st = sin(theta), ct = cos(theta);
        for (j = 0; j < slices; j++, k++) {
            double phi = 2.0 * SL_PI * j / slices;
            b->nrm[k] = sl_v3((float)(st * sin(phi)), (float)ct, (float)(st * cos(phi)));
        }
    }
    for (k = 0; k <= south; k++)
        b->pos[k] = sl_v3_scale(b->nrm[k], radius);
    for (j = 0; j < slices; j++) {
        int j1 = (j + 1) % slices;
        add_tri(b, 0, 1 + j, 1 + j1);
        for (i = 1; i + 1 < stacks; i++) {
            int r0 = 1 + (i - 1) * slices, r1 = r0 + slices;
            add_quad(b, r0 + j, r0 + j1, r1 + j, r1 + j1);
        }
        add_tri(b, south - slices + j, south, south - slices + j1);
    }
}

int sl_mesh_sphere(sl_mesh *out, float radius, int stacks, int slices, sl_error *err)
{
    build b;
    long long nv = 2 + ((long long)stacks - 1) * slices, nt = 2LL * slices * ((long long)stacks - 1);
    if (check_out(out, "sphere", err))
        return SL_FAIL;
    if (!size_ok(radius))
        return sl_error_set(err, "", 0, "sphere: radius must be positive and at most 1e30 (got %g)",
                            (double)radius);
    if (check_range("sphere", "stacks", stacks, 2, SL_MAX_TESS, err) ||
        check_range("sphere", "slices", slices, 3, 2 * SL_MAX_TESS, err) ||
        count_ok("sphere", nv, nt, err) ||
        build_alloc(&b, "sphere", (int)nv, (int)nt, err))
        return SL_FAIL;
    sphere_fill(&b, radius, stacks, slices);
    build_finish(&b, out);
    return SL_OK;
}

/* Vertex (i, k) = i * sides + k: ring angle u = 2 pi i / rings around y
 * (from +z towards +x), tube angle v = 2 pi k / sides (0 at the outer
 * equator, rising towards +y). */
static void torus_fill(build *b, float R, float r, int rings, int sides)
{
    int i, k;
    for (i = 0; i < rings; i++) {
        double u = 2.0 * SL_PI * i / rings, su = sin(u), cu = cos(u);
        for (k = 0; k < sides; k++) {
            double v = 2.0 * SL_PI * k / sides, sv = sin(v), cv = cos(v);
            double d = (double)R + (double)r * cv;
            int n = i * sides + k;
            b->nrm[n] = sl_v3((float)(cv * su), (float)sv, (float)(cv * cu));
            b->pos[n] = sl_v3((float)(d * su), (float)(r * sv), (float)(d * cu));
        }
    }
    for (i = 0; i < rings; i++) {
        int i1 = (i + 1) % rings;
        for (k = 0; k < sides; k++) {
            int k1 = (k + 1) % sides;
            /* rows run along u (left to right seen from outside), v rises */
            add_quad(b, i * sides + k1, i1 * sides + k1, i * sides + k, i1 * sides + k);
        }
    }
}

int sl_mesh_torus(sl_mesh *out, float R, float r, int rings, int sides, sl_error *err)
{
    build b;
    long long nv = (long long)rings * sides, nt = 2LL * rings * sides;
    if (check_out(out, "torus", err))
        return SL_FAIL;
    if (!size_ok(R) || !size_ok(r))
        return sl_error_set(err, "", 0, "torus: radii must be positive and at most 1e30 (got R %g, r %g)",
                            (double)R, (double)r);
    if (!(r < R))
        return sl_error_set(err, "", 0,
                            "torus: tube radius %g must be smaller than the major radius %g",
                            (double)r, (double)R);
    if (check_range("torus", "rings", rings, 3, 2 * SL_MAX_TESS, err) ||
        check_range("torus", "sides", sides, 3, 2 * SL_MAX_TESS, err) ||
        count_ok("torus", nv, nt, err) ||
        build_alloc(&b, "torus", (int)nv, (int)nt, err))
        return SL_FAIL;
    torus_fill(&b, R, r, rings, sides);
    build_finish(&b, out);
    return SL_OK;
}

int sl_mesh_plane(sl_mesh *out, float size, int divisions, sl_error *err)
{
    build b;
    int i, k, n;
    long long nv = ((long long)divisions + 1) * ((long long)divisions + 1);
    long long nt = 2LL * divisions * divisions;
    if (check_out(out, "plane", err))
        return SL_FAIL;
    if (!size_ok(size))
        return sl_error_set(err, "", 0, "plane: size must be positive and at most 1e30 (got %g)",
                            (double)size);
    if (check_range("plane", "divisions", divisions, 1, 2 * SL_MAX_TESS, err) ||
        count_ok("plane", nv, nt, err) ||
        build_alloc(&b, "plane", (int)nv, (int)nt, err))
        return SL_FAIL;
    n = divisions + 1;
    /* vertex (i, k) = k * n + i at x = -size/2 + size i / d, z likewise */
    for (k = 0; k < n; k++) {
        for (i = 0; i < n; i++) {
            double x = size * ((double)i / divisions - 0.5), z = size * ((double)k / divisions - 0.5);
            b.pos[k * n + i] = sl_v3((float)x, 0.0f, (float)z);
            b.nrm[k * n + i] = sl_v3(0.0f, 1.0f, 0.0f);
        }
    }
    /* seen from +y with x to the right, +z points down the screen */
    for (k = 0; k < divisions; k++)
        for (i = 0; i < divisions; i++)
            add_quad(&b, k * n + i, k * n + i + 1, (k + 1) * n + i, (k + 1) * n + i + 1);
    build_finish(&b, out);
    return SL_OK;
}

int sl_mesh_cube(sl_mesh *out, float size, sl_error *err)
{
    /* per face: normal N and axes S, T with S x T = N */
    static const float face[6][3][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    static const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    build b;
    int f, c;
    float h = 0.5f * size;
    if (check_out(out, "cube", err))
        return SL_FAIL;
    if (!size_ok(size))
        return sl_error_set(err, "", 0, "cube: size must be positive and at most 1e30 (got %g)",
                            (double)size);
    if (build_alloc(&b, "cube", 24, 12, err))
        return SL_FAIL;
    for (f = 0; f < 6; f++) {
        const float *N = face[f][0], *S = face[f][1], *T = face[f][2];
        for (c = 0; c < 4; c++) {
            float s = corner[c][0], t = corner[c][1];
            b.pos[4 * f + c] = sl_v3(h * (N[0] + s * S[0] + t * T[0]),
                                     h * (N[1] + s * S[1] + t * T[1]),
                                     h * (N[2] + s * S[2] + t * T[2]));
            b.nrm[4 * f + c] = sl_v3(N[0], N[1], N[2]);
        }
        add_tri(&b, 4 * f, 4 * f + 1, 4 * f + 2);
        add_tri(&b, 4 * f, 4 * f + 2, 4 * f + 3);
    }
    build_finish(&b, out);
    return SL_OK;
}

/* A polygon of n sides inscribed in a circle of radius r strays from it by
 * the sagitta r (1 - cos(pi/n)); keeping that within half a pixel gives
 * n >= pi / acos(1 - 0.5/r).  acos(1 - x) is evaluated as 2 asin(sqrt(x/2)),
 * which keeps its precision when x is tiny (huge r). */
int sl_tess_slices_for_radius(float radius_px)
{
    const int cap = 2 * SL_MAX_TESS;
    double a, n;
    if (!(radius_px > 0.5f)) /* also NaN: the minimum */
        return 8;
    a = 2.0 * asin(sqrt(0.25 / radius_px)); /* 0 for +Inf */
    if (!(a > 0.0))
        return cap;
    n = ceil(SL_PI / a);
    if (n >= cap)
        return cap;
    if (n < 8)
        return 8;
    return (int)n + ((int)n & 1);
}

/* Slices that keep smooth shading within half an 8-bit step.  A facet of
 * angular size theta sags theta^2/8 below the surface, and the point a
 * pixel sees there carries the normal of a point that far away; the shading
 * changes at most S = Kd*IL + Ks*Is*max d/dphi cos^n(phi) per radian, with
 * max d/dphi cos^n = n sin(phi) cos^(n-1)(phi) at tan^2(phi) = 1/(n-1),
 * that is sqrt(n) ((n-1)/n)^((n-1)/2) (n itself for n <= 1).  So
 * theta = sqrt(8 eps / S) with eps = 0.5/255; no finer than a slice every
 * two pixels of the silhouette (radius_px), which no image can resolve. */
int sl_tess_slices_for_shading(float n, float ksis, float kdil, float radius_px)
{
    const int cap = 2 * SL_MAX_TESS;
    double S = kdil > 0.0f ? kdil : 0.0, theta, k, limit;
    if (n > 1.0f)
        S += (ksis > 0.0f ? ksis : 0.0) * sqrt((double)n) * pow((n - 1.0) / n, (n - 1.0) / 2.0);
    else if (n > 0.0f)
        S += (ksis > 0.0f ? ksis : 0.0) * n;
    if (!(S > 0.0) || !(radius_px > 0.5f))
        return 8;
    theta = sqrt(8.0 * (0.5 / 255.0) / S);
    k = ceil(2.0 * SL_PI / theta);
    limit = SL_PI * (double)radius_px;
    if (k > limit)
        k = ceil(limit);
    if (!(k < cap))
        return cap;
    if (k < 8)
        return 8;
    return (int)k + ((int)k & 1);
}

void sl_mesh_release(sl_mesh *m)
{
    if (!m)
        return;
    if (m->owned) {
        free((void *)m->pos);
        free((void *)m->nrm);
        free((void *)m->tri);
        free((void *)m->tri_material);
        free((void *)m->materials);
        free((void *)m->uv);
        for (int i = 0; i < m->ntextures; i++)
            free(m->textures[i]);
        free((void *)m->textures);
        free((void *)m->cones);
    }
    memset(m, 0, sizeof *m);
}
