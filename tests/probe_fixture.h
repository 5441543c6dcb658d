/* probe_fixture.h — running `scanlit probe` and reading what it prints,
 * for test_probe.c and test_probe_values.c.  Include after the cmocka
 * headers and testutil.h. */
#ifndef SCANLIT_PROBE_FIXTURE_H
#define SCANLIT_PROBE_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif
#define CLI SL_BUILD_DIR "/scanlit"

static const char *const methods[3] = {"flat", "gouraud", "phong"};

/* Runs `scanlit ARGS`; returns its stdout (malloc'd), *status the exit status. */
static inline char *run(const char *args, int *status)
{
    char cmd[2048];
    char *out;
    int st;
    tu_tmp_path("x");
    snprintf(cmd, sizeof cmd, "%s %s >out/test-tmp/probe_stdout.txt 2>out/test-tmp/probe_stderr.txt",
             CLI, args);
    st = system(cmd);
    if (st == -1 || !WIFEXITED(st))
        fail_msg("'%s' did not exit normally", cmd);
    *status = WEXITSTATUS(st);
    out = tu_read_file("out/test-tmp/probe_stdout.txt", NULL);
    assert_non_null(out);
    return out;
}

static inline char *probe(const char *args)
{
    int st;
    char *out = run(args, &st);
    if (st != 0)
        fail_msg("scanlit %s: exit status %d", args, st);
    return out;
}

/* Text after `key` in `from` (NULL-safe); fails when missing. */
static inline const char *after(const char *from, const char *key)
{
    const char *p = from ? strstr(from, key) : NULL;
    if (!p)
        fail_msg("'%s' not found in the probe's output", key);
    return p + strlen(key);
}

static inline void vec_after(const char *from, const char *key, double v[3])
{
    if (sscanf(after(from, key), " (%lf, %lf, %lf)", &v[0], &v[1], &v[2]) != 3)
        fail_msg("no vector after '%s'", key);
}

/* The row of method m in the side-by-side table: probe and render values. */
static inline void table_row(const char *out, int m, int probe_rgb[3], int render_rgb[3])
{
    char key[32];
    const char *t = after(out, "== the pixel under each method");
    snprintf(key, sizeof key, "\n  %s ", methods[m]);
    if (sscanf(after(t, key), "%d %d %d %d %d %d", &probe_rgb[0], &probe_rgb[1], &probe_rgb[2],
               &render_rgb[0], &render_rgb[1], &render_rgb[2]) != 6)
        fail_msg("no table row for %s", methods[m]);
}

/* Renders with `opts` and the method's --shading; returns pixel (x, y). */static inline void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

#endif
