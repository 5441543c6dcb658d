/* math.c — 4x4 matrices (column-major, m[col*4 + row], column vectors). */
#include "scanlit/math.h"

#define M(a, row, col) ((a)->m[(col) * 4 + (row)])

sl_mat4 sl_mat4_identity(void)
{
    sl_mat4 r = {{0}};
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1.0f;
    return r;
}

sl_mat4 sl_mat4_mul(const sl_mat4 *a, const sl_mat4 *b)
{
    sl_mat4 r;
    int i, j, k;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++) {
            float s = 0.0f;
            for (k = 0; k < 4; k++)
                s += M(a, i, k) * M(b, k, j);
            M(&r, i, j) = s;
        }
    return r;
}

sl_mat4 sl_mat4_translate(float x, float y, float z)
{
    sl_mat4 r = sl_mat4_identity();
    M(&r, 0, 3) = x;
    M(&r, 1, 3) = y;
    M(&r, 2, 3) = z;
    return r;
}

sl_mat4 sl_mat4_scale(float x, float y, float z)
{
    sl_mat4 r = sl_mat4_identity();
    M(&r, 0, 0) = x;
    M(&r, 1, 1) = y;
    M(&r, 2, 2) = z;
    return r;
}

/* Rotation by `degrees` about `axis` (glRotatef's matrix). */
sl_mat4 sl_mat4_rotate(float degrees, sl_vec3 axis)
{
    sl_mat4 r = sl_mat4_identity();
    sl_vec3 u = sl_v3_normalize(axis);
    float a = degrees * (float)(SL_PI / 180.0);
    float c = cosf(a), s = sinf(a), t = 1.0f - c;
    if (u.x == 0.0f && u.y == 0.0f && u.z == 0.0f)
        return r;
    M(&r, 0, 0) = t * u.x * u.x + c;
    M(&r, 0, 1) = t * u.x * u.y - s * u.z;
    M(&r, 0, 2) = t * u.x * u.z + s * u.y;
    M(&r, 1, 0) = t * u.x * u.y + s * u.z;
    M(&r, 1, 1) = t * u.y * u.y + c;
    M(&r, 1, 2) = t * u.y * u.z - s * u.x;
    M(&r, 2, 0) = t * u.x * u.z - s * u.y;
    M(&r, 2, 1) = t * u.y * u.z + s * u.x;
    M(&r, 2, 2) = t * u.z * u.z + c;
    return r;
}

/* gluLookAt: f = normalize(at - eye), s = f x up, u = s x f;
 * rows s, u, -f, then translate by -eye. */
sl_mat4 sl_mat4_look_at(sl_vec3 eye, sl_vec3 at, sl_vec3 up)
{
    sl_mat4 r = sl_mat4_identity();
    sl_vec3 f = sl_v3_normalize(sl_v3_sub(at, eye));
    sl_vec3 s = sl_v3_normalize(sl_v3_cross(f, up));
    sl_vec3 u = sl_v3_cross(s, f);
    M(&r, 0, 0) = s.x; M(&r, 0, 1) = s.y; M(&r, 0, 2) = s.z;
    M(&r, 1, 0) = u.x; M(&r, 1, 1) = u.y; M(&r, 1, 2) = u.z;
    M(&r, 2, 0) = -f.x; M(&r, 2, 1) = -f.y; M(&r, 2, 2) = -f.z;
    M(&r, 0, 3) = -sl_v3_dot(s, eye);
    M(&r, 1, 3) = -sl_v3_dot(u, eye);
    M(&r, 2, 3) = sl_v3_dot(f, eye);
    return r;
}

/* gluPerspective: f = 1/tan(fovy/2);
 * x' = f/aspect x, y' = f y, z' = (zf+zn)/(zn-zf) z + 2 zf zn/(zn-zf), w' = -z. */
sl_mat4 sl_mat4_perspective(float fovy_degrees, float aspect, float znear, float zfar)
{
    sl_mat4 r = {{0}};
    float f = 1.0f / tanf(fovy_degrees * (float)(SL_PI / 360.0));
    M(&r, 0, 0) = f / aspect;
    M(&r, 1, 1) = f;
    M(&r, 2, 2) = (zfar + znear) / (znear - zfar);
    M(&r, 2, 3) = 2.0f * zfar * znear / (znear - zfar);
    M(&r, 3, 2) = -1.0f;
    return r;
}

sl_mat4 sl_mat4_transpose(const sl_mat4 *a)
{
    sl_mat4 r;
    int i, j;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++)
            M(&r, i, j) = M(a, j, i);
    return r;
}

/* Gauss-Jordan elimination with partial pivoting. */
int sl_mat4_inverse(const sl_mat4 *a, sl_mat4 *out)
{
    float w[4][8];
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            w[i][j] = M(a, i, j);
            w[i][j + 4] = i == j ? 1.0f : 0.0f;
        }
    for (k = 0; k < 4; k++) {
        int p = k;
        float piv;
        for (i = k + 1; i < 4; i++)
            if (fabsf(w[i][k]) > fabsf(w[p][k]))
                p = i;
        if (!(fabsf(w[p][k]) > 1e-30f)) {
            *out = sl_mat4_identity();
            return 0;
        }
        for (j = 0; j < 8; j++) {
            float t = w[k][j];
            w[k][j] = w[p][j];
            w[p][j] = t;
        }
        piv = w[k][k];
        for (j = 0; j < 8; j++)
            w[k][j] /= piv;
        for (i = 0; i < 4; i++) {
            float f = w[i][k];
            if (i == k || f == 0.0f)
                continue;
            for (j = 0; j < 8; j++)
                w[i][j] -= f * w[k][j];
        }
    }
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            M(out, i, j) = w[i][j + 4];
    return 1;
}

/* Normals transform by (M^-1)^T of the upper 3x3 (so they stay
 * perpendicular to surfaces under non-uniform scale). */
sl_mat4 sl_mat4_normal_matrix(const sl_mat4 *a)
{
    sl_mat4 u = *a, inv;
    M(&u, 0, 3) = M(&u, 1, 3) = M(&u, 2, 3) = 0.0f;
    M(&u, 3, 0) = M(&u, 3, 1) = M(&u, 3, 2) = 0.0f;
    M(&u, 3, 3) = 1.0f;
    if (!sl_mat4_inverse(&u, &inv))
        return sl_mat4_identity();
    return sl_mat4_transpose(&inv);
}

sl_vec4 sl_mat4_mul_vec4(const sl_mat4 *a, sl_vec4 v)
{
    return sl_mat4_mul_xyzw(a, v.x, v.y, v.z, v.w);
}

sl_vec3 sl_mat4_mul_point(const sl_mat4 *a, sl_vec3 p)
{
    sl_vec4 r = sl_mat4_mul_vec4(a, sl_v4(p.x, p.y, p.z, 1.0f));
    return sl_v3(r.x, r.y, r.z);
}

sl_vec3 sl_mat4_mul_dir(const sl_mat4 *a, sl_vec3 d)
{
    sl_vec4 r = sl_mat4_mul_vec4(a, sl_v4(d.x, d.y, d.z, 0.0f));
    return sl_v3(r.x, r.y, r.z);
}
