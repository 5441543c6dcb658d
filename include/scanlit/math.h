/* scanlit/math.h — vectors and 4x4 matrices in single precision.
 *
 * Conventions: right-handed coordinates; the camera looks down -z in eye
 * space.  Matrices are column-major, m[col*4 + row], the layout OpenGL's
 * glLoadMatrixf takes, and they multiply column vectors: p' = M p.
 * Nothing here allocates.  Vector helpers are static inline so the span
 * loops can use them without a call.
 */
#ifndef SCANLIT_MATH_H
#define SCANLIT_MATH_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sl_vec3 { float x, y, z; } sl_vec3;
typedef struct sl_vec4 { float x, y, z, w; } sl_vec4;
typedef struct sl_mat4 { float m[16]; } sl_mat4;

#define SL_PI 3.14159265358979323846

static inline sl_vec3 sl_v3(float x, float y, float z)
{
    sl_vec3 v;
    v.x = x; v.y = y; v.z = z;
    return v;
}
static inline sl_vec4 sl_v4(float x, float y, float z, float w)
{
    sl_vec4 v;
    v.x = x; v.y = y; v.z = z; v.w = w;
    return v;
}
static inline sl_vec3 sl_v3_add(sl_vec3 a, sl_vec3 b) { return sl_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline sl_vec3 sl_v3_sub(sl_vec3 a, sl_vec3 b) { return sl_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline sl_vec3 sl_v3_mul(sl_vec3 a, sl_vec3 b) { return sl_v3(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline sl_vec3 sl_v3_scale(sl_vec3 a, float s) { return sl_v3(a.x * s, a.y * s, a.z * s); }
static inline sl_vec3 sl_v3_neg(sl_vec3 a) { return sl_v3(-a.x, -a.y, -a.z); }
static inline float sl_v3_dot(sl_vec3 a, sl_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline sl_vec3 sl_v3_cross(sl_vec3 a, sl_vec3 b)
{
    return sl_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float sl_v3_length(sl_vec3 a) { return sqrtf(sl_v3_dot(a, a)); }
/* a + t (b - a) */
static inline sl_vec3 sl_v3_lerp(sl_vec3 a, sl_vec3 b, float t)
{
    return sl_v3(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z));
}
/* Unit vector along a; the zero vector (not NaN) when |a| is 0 or not finite. */
static inline sl_vec3 sl_v3_normalize(sl_vec3 a)
{
    float len2 = sl_v3_dot(a, a);
    if (!(len2 > 0.0f) || !(len2 < INFINITY))
        return sl_v3(0.0f, 0.0f, 0.0f);
    return sl_v3_scale(a, 1.0f / sqrtf(len2));
}
/* The largest of v's three components. */
static inline float sl_v3_max(sl_vec3 v)
{
    return v.x > v.y ? (v.x > v.z ? v.x : v.z) : (v.y > v.z ? v.y : v.z);
}
static inline float sl_clampf(float x, float lo, float hi)
{
    /* written so that NaN maps to lo */
    return x > lo ? (x < hi ? x : hi) : lo;
}
static inline sl_vec3 sl_v3_clamp01(sl_vec3 c)
{
    return sl_v3(sl_clampf(c.x, 0.0f, 1.0f), sl_clampf(c.y, 0.0f, 1.0f), sl_clampf(c.z, 0.0f, 1.0f));
}

sl_mat4 sl_mat4_identity(void);
sl_mat4 sl_mat4_mul(const sl_mat4 *a, const sl_mat4 *b);           /* a * b */
sl_mat4 sl_mat4_translate(float x, float y, float z);
sl_mat4 sl_mat4_scale(float x, float y, float z);
sl_mat4 sl_mat4_rotate(float degrees, sl_vec3 axis);                /* right-handed */
sl_mat4 sl_mat4_look_at(sl_vec3 eye, sl_vec3 at, sl_vec3 up);       /* gluLookAt */
sl_mat4 sl_mat4_perspective(float fovy_degrees, float aspect, float znear, float zfar); /* gluPerspective */
sl_mat4 sl_mat4_transpose(const sl_mat4 *a);
/* Inverse of a; returns 0 and leaves *out as identity when a is singular. */
int sl_mat4_inverse(const sl_mat4 *a, sl_mat4 *out);
/* Inverse transpose of the upper 3x3 of a (for normals); identity if singular. */
sl_mat4 sl_mat4_normal_matrix(const sl_mat4 *a);
sl_vec4 sl_mat4_mul_vec4(const sl_mat4 *a, sl_vec4 v);
/* a * (x, y, z, w), the same products as sl_mat4_mul_vec4, inline: the
 * vertex stage's transforms, with the operand in registers (a vector
 * passed by value to a function can come back through memory in two
 * halves, which stalls the load of the whole). */
static inline sl_vec4 sl_mat4_mul_xyzw(const sl_mat4 *a, float x, float y, float z, float w)
{
    const float *m = a->m; /* column-major: row r, column c at m[4c + r] */
    return sl_v4(m[0] * x + m[4] * y + m[8] * z + m[12] * w,
                 m[1] * x + m[5] * y + m[9] * z + m[13] * w,
                 m[2] * x + m[6] * y + m[10] * z + m[14] * w,
                 m[3] * x + m[7] * y + m[11] * z + m[15] * w);
}
sl_vec3 sl_mat4_mul_point(const sl_mat4 *a, sl_vec3 p);            /* w = 1, no divide */
sl_vec3 sl_mat4_mul_dir(const sl_mat4 *a, sl_vec3 d);              /* w = 0 */

#ifdef __cplusplus
}
#endif

#endif
