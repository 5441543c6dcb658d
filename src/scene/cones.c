/* cones.c — the bounds that let the renderer cull a group of eight
 * triangles whole (sl_mesh.cones; the test is src/core/cones.c).
 *
 * Group g holds triangles 8g .. 8g+7 in the mesh's order.  For each it
 * keeps, in object space: a cone that holds the triangles' unit normals
 * (axis a, cos and sin of its half-angle), a sphere that holds their
 * corners (centre c, radius rho), and two shape bounds, the largest
 * (|e1| + |e2|) / 2A and 1 / 2A over its triangles (e1, e2 the edges from
 * the first corner, A the area), which bound how far snapping can move a
 * triangle's determinant.  Every float is rounded outwards, so the bounds
 * hold for the mesh's own float positions.  A group with a degenerate
 * triangle, or whose normals span half a sphere, is marked never culled
 * (cos 0).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include "scanlit/mesh.h"

size_t sl_mesh_cone_floats(int ntris)
{
    return ntris >= 8 ? SL_CONE_HEADER + 4 * SL_CONE_FLOATS * (((size_t)(ntris / 8) + 3) / 4) : 0;
}

/* x rounded to a float no smaller (larger: up 1) than it. */
static float round_out(double x, int up)
{
    float f = (float)x;
    if (up && (double)f < x)
        f = nextafterf(f, FLT_MAX);
    if (!up && (double)f > x)
        f = nextafterf(f, -FLT_MAX);
    return f;
}

typedef struct dvec { double x, y, z; } dvec;

static dvec dv(sl_vec3 v) { dvec o; o.x = v.x; o.y = v.y; o.z = v.z; return o; }
static dvec dsub(dvec a, dvec b) { dvec o; o.x = a.x - b.x; o.y = a.y - b.y; o.z = a.z - b.z; return o; }
static double ddot(dvec a, dvec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static dvec dcross(dvec a, dvec b)
{
    dvec o;
    o.x = a.y * b.z - a.z * b.y;
    o.y = a.z * b.x - a.x * b.z;
    o.z = a.x * b.y - a.y * b.x;
    return o;
}

/* Group g's SL_CONE_FLOATS floats at o (never culled: o[3] = 0). */
static void group(const sl_mesh *m, int g, float *o)
{
    const uint32_t *ix = m->tri + 24 * (size_t)g;
    dvec n[8], s = {0, 0, 0}, lo, hi, c, a;
    double q = 0.0, q2 = 0.0, len, cosa = 1.0, rho = 0.0, sina;
    int t, k;
    for (k = 0; k < 12; k++)
        o[k] = 0.0f;
    lo = hi = dv(m->pos[ix[0]]);
    for (t = 0; t < 8; t++) {
        dvec p0 = dv(m->pos[ix[3 * t]]), e1 = dsub(dv(m->pos[ix[3 * t + 1]]), p0);
        dvec e2 = dsub(dv(m->pos[ix[3 * t + 2]]), p0), N = dcross(e1, e2);
        double area2 = sqrt(ddot(N, N));
        if (!(area2 > 0.0) || !(area2 < HUGE_VAL))
            return; /* degenerate (or not finite): never culled */
        n[t].x = N.x / area2; n[t].y = N.y / area2; n[t].z = N.z / area2;
        s.x += n[t].x; s.y += n[t].y; s.z += n[t].z;
        q = fmax(q, (sqrt(ddot(e1, e1)) + sqrt(ddot(e2, e2))) / area2);
        q2 = fmax(q2, 1.0 / area2);
        for (k = 0; k < 3; k++) {
            dvec p = dv(m->pos[ix[3 * t + k]]);
            lo.x = fmin(lo.x, p.x); lo.y = fmin(lo.y, p.y); lo.z = fmin(lo.z, p.z);
            hi.x = fmax(hi.x, p.x); hi.y = fmax(hi.y, p.y); hi.z = fmax(hi.z, p.z);
        }
    }
    len = sqrt(ddot(s, s));
    if (!(len > 1e-3))
        return;
    /* the axis as it is stored, then the cone about its direction */
    o[0] = (float)(s.x / len); o[1] = (float)(s.y / len); o[2] = (float)(s.z / len);
    a.x = o[0]; a.y = o[1]; a.z = o[2];
    len = sqrt(ddot(a, a));
    a.x /= len; a.y /= len; a.z /= len;
    for (t = 0; t < 8; t++)
        cosa = fmin(cosa, ddot(n[t], a));
    cosa -= 1e-6; /* (the normals' own rounding, far below this) */
    if (!(cosa > 0.0))
        return;
    o[3] = round_out(cosa, 0);
    sina = sqrt(1.0 - (double)o[3] * (double)o[3]);
    o[4] = round_out(sina * (1.0 + 1e-6), 1);
    /* the sphere about the stored centre */
    o[5] = (float)(0.5 * (lo.x + hi.x)); o[6] = (float)(0.5 * (lo.y + hi.y)); o[7] = (float)(0.5 * (lo.z + hi.z));
    c.x = o[5]; c.y = o[6]; c.z = o[7];
    for (t = 0; t < 24; t++) {
        dvec d = dsub(dv(m->pos[ix[t]]), c);
        rho = fmax(rho, sqrt(ddot(d, d)));
    }
    o[8] = round_out(rho * (1.0 + 1e-6), 1);
    o[9] = round_out(q * (1.0 + 1e-6), 1);
    o[10] = round_out(q2 * (1.0 + 1e-6), 1);
    if (!(o[8] < FLT_MAX && o[9] < FLT_MAX && o[10] < FLT_MAX))
        o[3] = 0.0f;
}

int sl_mesh_cones_fill(const sl_mesh *m, float *out)
{
    dvec lo, hi, c;
    double R = 0.0;
    int i, g;
    if (!m || !out || m->ntris < 8 || m->nverts <= 0 || !m->pos || !m->tri)
        return SL_FAIL;
    for (i = 0; i < 24 * (m->ntris / 8); i++)
        if (m->tri[i] >= (uint32_t)m->nverts)
            return SL_FAIL;
    lo = hi = dv(m->pos[0]);
    for (i = 0; i < m->nverts; i++) {
        dvec p = dv(m->pos[i]);
        if (!(fabs(p.x) < FLT_MAX && fabs(p.y) < FLT_MAX && fabs(p.z) < FLT_MAX))
            return SL_FAIL;
        lo.x = fmin(lo.x, p.x); lo.y = fmin(lo.y, p.y); lo.z = fmin(lo.z, p.z);
        hi.x = fmax(hi.x, p.x); hi.y = fmax(hi.y, p.y); hi.z = fmax(hi.z, p.z);
    }
    /* the sphere that holds every vertex (the renderer's bound on the
     * vertex stage's rounding) */
    out[0] = (float)(0.5 * (lo.x + hi.x)); out[1] = (float)(0.5 * (lo.y + hi.y)); out[2] = (float)(0.5 * (lo.z + hi.z));
    c.x = out[0]; c.y = out[1]; c.z = out[2];
    for (i = 0; i < m->nverts; i++) {
        dvec d = dsub(dv(m->pos[i]), c);
        R = fmax(R, sqrt(ddot(d, d)));
    }
    out[3] = round_out(R * (1.0 + 1e-6), 1);
    if (!(out[3] < FLT_MAX))
        return SL_FAIL;
    /* four groups' fields side by side: field f of group g at
     * 4 SL_CONE_FLOATS (g / 4) + 4 f + g % 4 after the header */
    for (g = 0; g < (m->ntris / 8 + 3) / 4 * 4; g++) {
        float o[SL_CONE_FLOATS] = {0};
        int f;
        if (g < m->ntris / 8)
            group(m, g, o);
        for (f = 0; f < SL_CONE_FLOATS; f++)
            out[SL_CONE_HEADER + 4 * SL_CONE_FLOATS * (size_t)(g / 4) + 4 * f + g % 4] = o[f];
    }
    return SL_OK;
}

int sl_mesh_add_cones(sl_mesh *m)
{
    size_t n;
    float *c;
    if (!m || !m->owned || m->cones)
        return SL_FAIL;
    n = sl_mesh_cone_floats(m->ntris);
    if (!n || !(c = malloc(n * sizeof *c)))
        return SL_FAIL;
    if (sl_mesh_cones_fill(m, c) != SL_OK) {
        free(c);
        return SL_FAIL;
    }
    m->cones = c;
    return SL_OK;
}
