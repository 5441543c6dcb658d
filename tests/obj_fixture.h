/* obj_fixture.h — helpers the OBJ and MTL tests share: files written under
 * out/test-tmp/OBJ_FIXTURE_DIR/, loading that must succeed, loading that
 * must fail at a given file and line with given words in the message, and
 * a few triangle accessors.  Include after <cmocka.h> and scanlit/mesh.h. */
#ifndef SCANLIT_OBJ_FIXTURE_H
#define SCANLIT_OBJ_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include "testutil.h"

#ifndef OBJ_FIXTURE_DIR
#define OBJ_FIXTURE_DIR "obj"
#endif

/* Three vertices, enough for "f 1 2 3". */
#define V3 "v 0 0 0\nv 1 0 0\nv 0 1 0\n"

/* Words separated by '|' that must all be in msg. */
static inline void expect_words(const char *where, const char *msg, const char *want)
{
    char w[256], *tok, *save = NULL;
    snprintf(w, sizeof w, "%s", want);
    for (tok = strtok_r(w, "|", &save); tok; tok = strtok_r(NULL, "|", &save))
        if (!strstr(msg, tok))
            fail_msg("%s: message '%s' lacks '%s'", where, msg, tok);
}

/* Path of `name` in the folder out/test-tmp/OBJ_FIXTURE_DIR/ (static). */
static inline const char *tmp_path(const char *name)
{
    static char path[4][512];
    static int next;
    char *p = path[next++ % 4];
    snprintf(p, sizeof path[0], "%s", tu_tmp_path(OBJ_FIXTURE_DIR));
    mkdir(p, 0777);
    snprintf(p + strlen(p), sizeof path[0] - strlen(p), "/%s", name);
    return p;
}

/* Writes len bytes to tmp_path(name) and returns that path. */
static inline const char *write_bytes(const char *name, const char *data, size_t len)
{
    const char *p = tmp_path(name);
    FILE *f;
    f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
    return p;
}

static inline const char *write_text(const char *name, const char *text)
{
    return write_bytes(name, text, strlen(text));
}

static inline void load_ok(sl_mesh *m, const char *name, const char *text, float crease)
{
    sl_error err;
    char buf[600];
    const char *path = write_text(name, text);
    if (sl_mesh_load_obj(m, path, crease, &err) != SL_OK)
        fail_msg("%s", sl_error_format(&err, buf, sizeof buf));
}

/* Loading must fail naming `path` and `line`, with every word of `want`
 * ('|'-separated) in the message, and leave the mesh empty. */
static inline void expect_error_at(const char *path, float crease, const char *errfile, int line,
                            const char *want)
{
    sl_mesh m;
    sl_error err;
    memset(&m, 0x5a, sizeof m);
    memset(&err, 0, sizeof err);
    if (sl_mesh_load_obj(&m, path, crease, &err) != SL_FAIL)
        fail_msg("%s loaded, want an error '%s'", path, want);
    if (strcmp(err.file, errfile) != 0 || err.line != line)
        fail_msg("%s: error at %s:%d (%s), want %s:%d", path, err.file, err.line, err.msg,
                 errfile, line);
    expect_words(path, err.msg, want);
    assert_int_equal(m.nverts, 0);
    assert_int_equal(m.ntris, 0);
    assert_null(m.pos);
    assert_null(m.materials);
}

static inline void expect_error(const char *name, const char *text, int line, const char *want)
{
    const char *path = write_text(name, text);
    expect_error_at(path, 30.0f, path, line, want);
}

static inline sl_vec3 tpos(const sl_mesh *m, int t, int k) { return m->pos[m->tri[3 * t + k]]; }
static inline sl_vec3 tnrm(const sl_mesh *m, int t, int k) { return m->nrm[m->tri[3 * t + k]]; }
static inline int near3(sl_vec3 a, sl_vec3 b, float eps) { return sl_v3_length(sl_v3_sub(a, b)) < eps; }

static inline sl_vec3 face_normal(const sl_mesh *m, int t)
{
    sl_vec3 a = tpos(m, t, 0);
    return sl_v3_normalize(sl_v3_cross(sl_v3_sub(tpos(m, t, 1), a), sl_v3_sub(tpos(m, t, 2), a)));
}

/* The same in double precision, for slivers. */
static inline sl_vec3 face_normal_d(const sl_mesh *m, int t)
{
    sl_vec3 a = tpos(m, t, 0), b = tpos(m, t, 1), c = tpos(m, t, 2);
    double u[3] = {(double)b.x - a.x, (double)b.y - a.y, (double)b.z - a.z};
    double v[3] = {(double)c.x - a.x, (double)c.y - a.y, (double)c.z - a.z};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    return sl_v3((float)(n[0] / len), (float)(n[1] / len), (float)(n[2] / len));
}

#endif
