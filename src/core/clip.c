/* clip.c — homogeneous clipping of triangles (Sutherland-Hodgman).
 *
 * Planes, in clip space, each written as d(v) >= 0 inside:
 *   near  z + w >= 0        far   w - z >= 0
 *   guard gx*w - x >= 0, gx*w + x >= 0, and the same for y with gy.
 * The guard band keeps window coordinates within +-SL_GUARD_BAND pixels so
 * the fixed-point edge functions of the rasterizer cannot overflow; it is
 * far outside the image, so the clip it makes is never seen.
 * A triangle crossing the near plane is cut, not dropped; w > 0 after the
 * near plane since the near distance is positive.  An intersection is
 * always computed from the inside vertex towards the outside one, so two
 * triangles sharing an edge produce the same new vertex on it.
 */
#include <string.h>
#include "pipeline.h"

static float plane_dist(const float *c, int plane, float gx, float gy)
{
    switch (plane) {
    case 0: return c[2] + c[3];
    case 1: return c[3] - c[2];
    case 2: return gx * c[3] - c[0];
    case 3: return gx * c[3] + c[0];
    case 4: return gy * c[3] - c[1];
    default: return gy * c[3] + c[1];
    }
}

static void lerp_vert(const sl_cvert *a, const sl_cvert *b, float t, int nvary, sl_cvert *o)
{
    int i;
    for (i = 0; i < 4; i++)
        o->clip[i] = a->clip[i] + t * (b->clip[i] - a->clip[i]);
    for (i = 0; i < nvary; i++)
        o->v[i] = a->v[i] + t * (b->v[i] - a->v[i]);
}

/* A vertex cut at the near or far plane lies on it exactly (the lerp can
 * miss by an ulp of a large coordinate). */
static void onto_plane(float *c, int plane)
{
    if (plane == 0)
        c[2] = -c[3];
    else if (plane == 1)
        c[2] = c[3];
}

/* One plane of Sutherland-Hodgman, kept to at most n + 1 vertices.
 *
 * A convex polygon meets a plane in one run of inside vertices, so the
 * textbook loop (keep each inside vertex, cut each edge whose ends differ)
 * adds at most one vertex.  In floats, a vertex cut on an earlier plane can
 * land a rounding error to the wrong side of this one: the polygon is then
 * non-convex by less than an ulp, it can cross the plane 4 or more times,
 * and the textbook loop's output can grow to 3n/2 vertices, which
 * SL_MAX_CLIP_VERTS is not sized for.  So the inside run is found from the
 * vertex deepest inside, walking both ways to the first outside vertex; only
 * that run is kept, and only the two edges at its ends are cut.  Inside
 * vertices off the run lie within rounding of the plane and are dropped.
 * For a polygon that meets the plane once, this is the textbook loop's
 * output, vertex for vertex and in the same order.  A NaN distance counts
 * as outside. */
static int clip_plane(const sl_cvert *in, int n, int plane, float gx, float gy, int nvary,
                      sl_cvert *out)
{
    float d[SL_MAX_CLIP_VERTS];
    int i, deep = -1, first, last, m = 0;
    for (i = 0; i < n; i++) {
        d[i] = plane_dist(in[i].clip, plane, gx, gy);
        if (d[i] >= 0.0f && (deep < 0 || d[i] > d[deep]))
            deep = i;
    }
    if (deep < 0)
        return 0;
    last = deep; /* the run is first, first + 1, ..., last (mod n) */
    while ((last + 1) % n != deep && d[(last + 1) % n] >= 0.0f)
        last = (last + 1) % n;
    if ((last + 1) % n == deep) { /* all inside */
        memcpy(out, in, (size_t)n * sizeof *out);
        return n;
    }
    first = deep;
    while (d[(first + n - 1) % n] >= 0.0f)
        first = (first + n - 1) % n;
    for (i = 0; i < n; i++) {
        int next = (i + 1) % n;
        int kept = first <= last ? (i >= first && i <= last) : (i >= first || i <= last);
        if (kept)
            out[m++] = in[i];
        if (i == last) /* leaving the run: from inside i towards next */
            lerp_vert(&in[i], &in[next], d[i] / (d[i] - d[next]), nvary, &out[m]);
        else if (next == first) /* entering it: from inside next towards i */
            lerp_vert(&in[next], &in[i], d[next] / (d[next] - d[i]), nvary, &out[m]);
        else
            continue;
        onto_plane(out[m++].clip, plane);
    }
    return m;
}

unsigned sl_clip_outcode(const float *c, float gx, float gy)
{
    float x = c[0], y = c[1], z = c[2], w = c[3];
    unsigned code = 0;
    if (!(x - x == 0.0f && y - y == 0.0f && z - z == 0.0f && w - w == 0.0f))
        return SL_CLIP_NONFINITE | 0x3f; /* NaN or infinite */
    code |= !(z + w >= 0.0f) ? 1u : 0u;
    code |= !(w - z >= 0.0f) ? 2u : 0u;
    code |= !(gx * w - x >= 0.0f) ? 4u : 0u;
    code |= !(gx * w + x >= 0.0f) ? 8u : 0u;
    code |= !(gy * w - y >= 0.0f) ? 16u : 0u;
    code |= !(gy * w + y >= 0.0f) ? 32u : 0u;
    return code;
}

int sl_clip_triangle(const sl_cvert *in[3], unsigned outside_any, int nvary, float gx, float gy,
                     sl_cvert out[SL_MAX_CLIP_VERTS])
{
    sl_cvert tmp[SL_MAX_CLIP_VERTS];
    int i, p, n = 3;
    for (i = 0; i < 3; i++)
        out[i] = *in[i];
    for (p = 0; p < 6 && n >= 3; p++) {
        if (!(outside_any & (1u << p)))
            continue;
        n = clip_plane(out, n, p, gx, gy, nvary, tmp);
        memcpy(out, tmp, (size_t)n * sizeof *out);
    }
    return n >= 3 ? n : 0;
}
