/* test_cli.c — the scanlit command line: exit statuses, messages, and no
 * partial or clobbered output on failure.  Runs the built binary. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"
#include "scanlit/image.h"
#include "scanlit/reference.h"

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif
#define CLI SL_BUILD_DIR "/scanlit"

static char err_text[8192];

/* Runs `scanlit ARGS`, stderr captured in err_text; returns the exit status. */
static int run(const char *args)
{
    char cmd[2048];
    char *e;
    int st;
    const char *errf = "out/test-tmp/cli_stderr.txt";
    tu_tmp_path("x");
    snprintf(cmd, sizeof cmd, "%s %s >out/test-tmp/cli_stdout.txt 2>%s", CLI, args, errf);
    st = system(cmd);
    e = tu_read_file(errf, NULL);
    snprintf(err_text, sizeof err_text, "%s", e ? e : "");
    free(e);
    if (st == -1 || !WIFEXITED(st))
        fail_msg("'%s' did not exit normally", cmd);
    return WEXITSTATUS(st);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_render_writes_image(void **state)
{
    int w, h;
    uint8_t *rgb = NULL;
    sl_error err;
    (void)state;
    remove("out/test-tmp/cli_ok.ppm");
    assert_int_equal(run("render models/sphere.scene --size 64x48 -o out/test-tmp/cli_ok.ppm"), 0);
    assert_int_equal(sl_image_read_ppm("out/test-tmp/cli_ok.ppm", &w, &h, &rgb, &err), SL_OK);
    assert_int_equal(w, 64);
    assert_int_equal(h, 48);
    /* lit sphere in the middle, black corner */
    assert_true(rgb[3 * (24 * 64 + 32)] > 100);
    assert_int_equal(rgb[0], 0);
    free(rgb);
}

static void test_options_override_scene(void **state)
{
    long n1, n2;
    char *a, *b;
    (void)state;
    assert_int_equal(run("render models/sphere.scene --size 64x64 -o out/test-tmp/cli_phong.ppm"), 0);
    assert_int_equal(run("render models/sphere.scene --size 64x64 --shading flat --tess 4 -o out/test-tmp/cli_flat.ppm"), 0);
    a = tu_read_file("out/test-tmp/cli_phong.ppm", &n1);
    b = tu_read_file("out/test-tmp/cli_flat.ppm", &n2);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(n1, n2);
    assert_true(memcmp(a, b, (size_t)n1) != 0);
    free(a);
    free(b);
}

/* `scanlit render ARGS -o OUT` is bad input: exit 1, `words` in the error,
 * and no OUT. */
static void fails_without_output(const char *args, const char *out, const char *words)
{
    char cmd[1024];
    remove(out);
    snprintf(cmd, sizeof cmd, "render %s -o %s", args, out);
    assert_int_equal(run(cmd), 1);
    if (!strstr(err_text, words))
        fail_msg("'%s': want '%s' in: %s", cmd, words, err_text);
    assert_false(tu_exists(out));
}

static void test_missing_scene(void **state)
{
    (void)state;
    fails_without_output("out/test-tmp/nosuch.scene", "out/test-tmp/cli_missing.ppm", "nosuch.scene");
}

/* A bad scene names file and line, exits 1, and leaves an existing output
 * file exactly as it was. */
static void test_bad_scene_keeps_old_output(void **state)
{
    char *kept;
    (void)state;
    write_text("out/test-tmp/cli_bad.scene", "size 32 32\nsphere radius 1\nspherre\n");
    write_text("out/test-tmp/cli_keep.ppm", "previous contents");
    assert_int_equal(run("render out/test-tmp/cli_bad.scene -o out/test-tmp/cli_keep.ppm"), 1);
    assert_non_null(strstr(err_text, "cli_bad.scene:3: "));
    assert_null(strchr(strchr(err_text, '\n') + 1, '\n')); /* one line */
    kept = tu_read_file("out/test-tmp/cli_keep.ppm", NULL);
    assert_non_null(kept);
    assert_string_equal(kept, "previous contents");
    free(kept);
    write_text("out/test-tmp/cli_nan.scene", "sphere radius nan\n");
    assert_int_equal(run("render out/test-tmp/cli_nan.scene -o out/test-tmp/cli_nan.ppm"), 1);
    assert_non_null(strstr(err_text, "cli_nan.scene:1: "));
    assert_false(tu_exists("out/test-tmp/cli_nan.ppm"));
}

static void test_unwritable_output(void **state)
{
    (void)state;
    assert_int_equal(run("render models/sphere.scene --size 8x8 -o out/test-tmp/no/such/dir/x.ppm"), 1);
    assert_non_null(strstr(err_text, "x.ppm"));
}

/* --tess takes what some shape takes (a plane, 1 quad); a shape that
 * takes less fails at its own line, naming the option. */
static void test_tess_from_the_command_line(void **state)
{
    (void)state;
    fails_without_output("models/sphere.scene --size 8x8 --tess 1", "out/test-tmp/tess1.ppm",
                         "models/sphere.scene:9: --tess 1 is outside 2..2048 for a sphere");
    assert_int_equal(run("render models/gl/spot-edge.scene --size 8x8 --tess 1 -o out/test-tmp/tess1.ppm"), 0);
    assert_true(tu_exists("out/test-tmp/tess1.ppm"));
    remove("out/test-tmp/tess1.ppm");
}

/* Files a and b hold the same bytes. */
static void assert_same_file(const char *a, const char *b)
{
    long na = 0, nb = 0;
    char *ta = tu_read_file(a, &na), *tb = tu_read_file(b, &nb);
    if (!ta || !tb)
        fail_msg("cannot read %s or %s", a, b);
    if (na != nb || memcmp(ta, tb, (size_t)na) != 0)
        fail_msg("%s (%ld bytes) and %s (%ld bytes) differ", a, na, b, nb);
    free(ta);
    free(tb);
}

/* -o -: the same bytes as -o FILE.ppm, on standard output; a stream that
 * cannot be written is an error, and the terms staged with it are removed. */
static void test_render_to_stdout(void **state)
{
    char *err;
    (void)state;
    assert_int_equal(run("render models/sphere.scene --size 24x16 -o out/test-tmp/cli_file.ppm"), 0);
    assert_int_equal(run("render models/sphere.scene --size 24x16 -o -"), 0);
    assert_same_file("out/test-tmp/cli_stdout.txt", "out/test-tmp/cli_file.ppm");
    /* the terms follow the image's format: PPM */
    remove("out/test-tmp/so_ambient.ppm");
    assert_int_equal(system(CLI " render models/sphere.scene --size 24x16 --terms out/test-tmp/so "
                            "-o - >out/test-tmp/so.ppm 2>out/test-tmp/so.txt"), 0);
    assert_true(tu_exists("out/test-tmp/so_ambient.ppm") && tu_exists("out/test-tmp/so_depth.ppm"));
    assert_int_equal(system("rm -f out/test-tmp/so_*"), 0);
    assert_int_equal(system(CLI " render models/sphere.scene --size 24x16 --terms out/test-tmp/so "
                            "-o - >&- 2>out/test-tmp/so.txt"), 256);
    err = tu_read_file("out/test-tmp/so.txt", NULL);
    assert_non_null(err);
    assert_non_null(strstr(err, "standard output: write failed"));
    free(err);
    assert_int_equal(system("ls out/test-tmp | grep -q '^so_'"), 256); /* no term, no pending file */
}

/* --stats: the counts of the render on stderr.  The sphere of N stacks has
 * 4N^2 - 4N triangles; a convex mesh with back faces culled tests each
 * covered pixel once, and every covered pixel is lit (ambient) while the
 * background is black, so the fragments are the image's non-black pixels. */
static void test_render_stats(void **state)
{
    long in, culled, clipped, drawn, empty, frags, lit = 0, i;
    int w, h;
    uint8_t *rgb = NULL;
    sl_error err;
    const char *at;
    (void)state;
    assert_int_equal(run("render models/sphere.scene --size 128x96 --tess 20 --shading gouraud "
                         "--stats -o out/test-tmp/stats.ppm"), 0);
    at = strstr(err_text, "models/sphere.scene: 128x96, gouraud: ");
    assert_non_null(at);
    assert_int_equal(sscanf(at + strlen("models/sphere.scene: 128x96, gouraud: "),
                            "%ld triangles in, %ld culled, %ld clipped, %ld drawn (%ld around no "
                            "pixel centre); %ld fragments tested", &in, &culled, &clipped, &drawn,
                            &empty, &frags), 6);
    assert_non_null(strstr(err_text, " ms\n"));
    assert_int_equal(in, 4 * 20 * 20 - 4 * 20);
    assert_int_equal(clipped, 0);
    assert_true(culled > in / 2 && drawn > 0 && culled + drawn + empty <= in);
    assert_int_equal(sl_image_read_ppm("out/test-tmp/stats.ppm", &w, &h, &rgb, &err), SL_OK);
    for (i = 0; i < (long)w * h; i++)
        lit += rgb[3 * i] || rgb[3 * i + 1] || rgb[3 * i + 2];
    free(rgb);
    assert_true(lit > 1000);
    assert_int_equal(frags, lit);
    /* the OpenGL reference counts nothing; only the time is told */
    if (sl_gl_available()) {
        assert_int_equal(run("render models/sphere.scene --size 16x16 --renderer gl --stats "
                             "-o out/test-tmp/stats_gl.ppm"), 0);
        assert_non_null(strstr(err_text, "models/sphere.scene: 16x16, OpenGL reference; "));
    }
    /* without --stats, nothing */
    assert_int_equal(run("render models/sphere.scene --size 16x16 -o out/test-tmp/stats.ppm"), 0);
    assert_string_equal(err_text, "");
}

/* SCENE "-": the scene read from standard input, the same image as from a
 * file; errors are named <stdin>; without -o there is no name to write to. */
static void test_scene_from_stdin(void **state)
{
    (void)state;
    /* a mesh named from standard input is found from the current folder;
     * from a file, from the file's folder */
    write_text("out/test-tmp/stdin.scene", "size 24 16\nlight point 2 2 5\nmesh models/cube.obj\n");
    assert_int_equal(run("render - -o out/test-tmp/from_stdin.ppm <out/test-tmp/stdin.scene"), 0);
    assert_int_equal(run("render out/test-tmp/stdin.scene -o out/test-tmp/from_file.ppm"), 1);
    assert_non_null(strstr(err_text, "out/test-tmp/models/cube.obj"));
    write_text("out/test-tmp/stdin.scene", "size 24 16\nlight point 2 2 5\nsphere tess 6\n");
    assert_int_equal(run("render out/test-tmp/stdin.scene -o out/test-tmp/from_file.ppm"), 0);
    assert_int_equal(run("render - -o out/test-tmp/from_stdin.ppm <out/test-tmp/stdin.scene"), 0);
    assert_same_file("out/test-tmp/from_stdin.ppm", "out/test-tmp/from_file.ppm");
    write_text("out/test-tmp/stdin.scene", "size 8 8\nspherre\n");
    assert_int_equal(run("render - -o out/test-tmp/from_stdin.ppm <out/test-tmp/stdin.scene"), 1);
    assert_non_null(strstr(err_text, "<stdin>:2: unknown keyword 'spherre'"));
    assert_int_equal(run("render - <out/test-tmp/stdin.scene"), 2);
    assert_non_null(strstr(err_text, "needs -o"));
    assert_int_equal(run("probe - 4 4 <out/test-tmp/stdin.scene"), 1);
    assert_non_null(strstr(err_text, "<stdin>:2:"));
}

/* With --terms the run writes six images; when one fails none is left
 * new: an image there before is kept as it was, and nothing pending stays. */
static void test_outputs_all_or_none(void **state)
{
    char *old;
    (void)state;
    write_text("out/test-tmp/keep.ppm", "old");
    assert_int_equal(run("render models/sphere.scene --size 16x16 --terms out/test-tmp/no/such/p "
                         "-o out/test-tmp/keep.ppm"), 1);
    assert_non_null(strstr(err_text, "out/test-tmp/no/such/p_ambient.ppm"));
    old = tu_read_file("out/test-tmp/keep.ppm", NULL);
    assert_non_null(old);
    assert_string_equal(old, "old");
    free(old);
    assert_int_equal(system("ls out/test-tmp | grep -q 'keep.ppm.'"), 256); /* no pending file */
    assert_int_equal(run("render models/sphere.scene --size 16x16 --terms out/test-tmp/t "
                         "-o out/test-tmp/keep.ppm"), 0);
    assert_true(tu_exists("out/test-tmp/t_ambient.ppm") && tu_exists("out/test-tmp/t_depth.ppm"));
    old = tu_read_file("out/test-tmp/keep.ppm", NULL);
    assert_non_null(old);
    assert_true(strncmp(old, "P6", 2) == 0);
    free(old);
    /* past a file-size limit: an error, not a kill, and no file */
    remove("out/test-tmp/fsz.ppm");
    assert_int_equal(system("ulimit -f 4 && " CLI " render models/sphere.scene --size 64x64 "
                            "-o out/test-tmp/fsz.ppm 2>out/test-tmp/fsz.txt"), 256);
    old = tu_read_file("out/test-tmp/fsz.txt", NULL);
    assert_non_null(old);
    assert_non_null(strstr(old, "out/test-tmp/fsz.ppm"));
    free(old);
    assert_int_equal(system("ls out/test-tmp | grep -q 'fsz.ppm'"), 256);
}

/* A destination that cannot be replaced (a folder) fails the run before
 * anything is renamed: every image there before is as it was, no pending
 * or kept-aside file stays, and the message gives the reason. */
static void test_outputs_kept_when_one_cannot_be_replaced(void **state)
{
    static const char *const names[] = {"m", "t_ambient", "t_diffuse", "t_depth", "t_normal"};
    char path[256], *old;
    size_t i;
    (void)state;
    assert_int_equal(system("rm -rf out/test-tmp/an && mkdir -p out/test-tmp/an/t_specular.ppm "
                            "out/test-tmp/an/o.ppm"), 0);
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "out/test-tmp/an/%s.ppm", names[i]);
        write_text(path, "old");
    }
    assert_int_equal(run("render models/sphere.scene --size 16x16 --terms out/test-tmp/an/t "
                         "-o out/test-tmp/an/m.ppm"), 1);
    assert_non_null(strstr(err_text, "out/test-tmp/an/t_specular.ppm"));
    assert_non_null(strstr(err_text, "Is a directory"));
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "out/test-tmp/an/%s.ppm", names[i]);
        old = tu_read_file(path, NULL);
        assert_non_null(old);
        assert_string_equal(old, "old");
        free(old);
    }
    assert_int_equal(run("render models/sphere.scene --size 16x16 -o out/test-tmp/an/o.ppm"), 1);
    assert_non_null(strstr(err_text, "Is a directory"));
    /* only the seven names of before: nothing pending, nothing kept aside */
    assert_int_equal(system("test $(ls -a out/test-tmp/an | wc -l) -eq 9"), 0);
}

/* An output name of 244 bytes is valid, and so are --terms names of 249:
 * their side names stay within 255 bytes. */
static void test_long_output_name(void **state)
{
    char args[1024], name[300], prefix[300];
    (void)state;
    memset(name, 'a', 244);
    strcpy(name + 244, ".ppm");
    memset(prefix, 'a', 236);
    prefix[236] = 0;
    snprintf(args, sizeof args, "render models/sphere.scene --size 16x16 --terms out/test-tmp/%s "
             "-o out/test-tmp/%s", prefix, name);
    assert_int_equal(run(args), 0);
    snprintf(args, sizeof args, "out/test-tmp/%s", name);
    assert_true(tu_exists(args));
    snprintf(args, sizeof args, "out/test-tmp/%s_specular.ppm", prefix);
    assert_true(tu_exists(args));
    /* the image, its five terms, and nothing else */
    assert_int_equal(system("test $(ls out/test-tmp | grep -c '^a\\{236\\}') -eq 6"), 0);
    snprintf(args, sizeof args, "rm -f out/test-tmp/%s*", prefix);
    assert_int_equal(system(args), 0);
}

/* -o - past a file-size limit: exit 1 with a message, not death by SIGXFSZ. */
static void test_stdout_file_size_limit(void **state)
{
    char *msg;
    (void)state;
    assert_int_equal(system("ulimit -f 4 && " CLI " render models/sphere.scene --size 64x64 -o - "
                            ">out/test-tmp/fsz_out.ppm 2>out/test-tmp/fsz_out.txt"), 256);
    msg = tu_read_file("out/test-tmp/fsz_out.txt", NULL);
    assert_non_null(msg);
    assert_non_null(strstr(msg, "File too large"));
    free(msg);
}

/* A file name with a terminal escape, quoted from the scene, is printed
 * with its control bytes as \xNN. */
static void test_messages_escape_control_bytes(void **state)
{
    (void)state;
    write_text("out/test-tmp/esc.scene", "light point 2 2 5\nmesh \x1b]0;owned\x07.obj\n");
    assert_int_equal(run("render out/test-tmp/esc.scene -o out/test-tmp/esc.ppm"), 1);
    assert_non_null(strstr(err_text, "\\x1b]0;owned\\x07.obj"));
    assert_null(strchr(err_text, 0x1b));
    assert_null(strchr(err_text, 0x07));
}

/* Killed (SIGTERM) while it writes, render leaves nothing behind: neither
 * the image nor its pending or temporary file. */
static void test_killed_while_writing(void **state)
{
    const char *ext = sl_png_available() ? "png" : "ppm";
    char cmd[2048], *status;
    (void)state;
    write_text("out/test-tmp/big.scene",
               "size 4096 4096\nbackground 0.3 0.2 0.1\nlight point 2 2 5\nsphere tess 16\n"
               "shading flat\n");
    snprintf(cmd, sizeof cmd,
             "f=out/test-tmp/killed.%s; rm -f $f*; %s render out/test-tmp/big.scene -o $f 2>/dev/null & "
             "pid=$!; i=0; seen=0; "
             "while [ $i -lt 60000 ] && kill -0 $pid 2>/dev/null; do "
             "  if [ -e $f.part.$pid.%s.tmp.$pid ]; then seen=1; break; fi; sleep 0.01; i=$((i+1)); "
             "done; kill -TERM $pid; wait $pid; echo \"$seen $?\" >out/test-tmp/killed.txt; "
             "ls out/test-tmp | grep -c '^killed\\.%s' >>out/test-tmp/killed.txt; true",
             ext, CLI, ext, ext);
    assert_int_equal(system(cmd), 0);
    status = tu_read_file("out/test-tmp/killed.txt", NULL);
    assert_non_null(status);
    /* seen writing, died of SIGTERM (143), and no killed.* file is left */
    assert_string_equal(status, "1 143\n0\n");
    free(status);
}

static void test_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(run(""), 2);
    assert_int_equal(run("frobnicate"), 2);
    assert_int_equal(run("render"), 2);
    assert_int_equal(run("render models/sphere.scene --shading fancy"), 2);
    assert_non_null(strstr(err_text, "fancy"));
    assert_int_equal(run("render models/sphere.scene --bogus"), 2);
    assert_null(strstr(err_text, "spelt"));
    /* the scene file's spelling of an option is pointed to the command line's */
    assert_int_equal(run("render models/sphere.scene --two_sided on"), 2);
    assert_non_null(strstr(err_text, "unexpected argument '--two_sided' (the option is spelt '--two-sided')"));
    assert_int_equal(run("probe models/sphere.scene 1 1 --separate_specular on"), 2);
    assert_non_null(strstr(err_text, "'--separate-specular'"));
    assert_int_equal(run("render models/sphere.scene --bogus_option"), 2);
    assert_null(strstr(err_text, "spelt"));
    assert_int_equal(run("render models/sphere.scene --size 0x5"), 2);
    assert_int_equal(run("render models/sphere.scene --size 20000x10"), 2);
    assert_int_equal(run("render models/sphere.scene --tess 0"), 2);
    assert_int_equal(run("render models/sphere.scene --tess"), 2);
    assert_int_equal(run("render models/sphere.scene -o out/test-tmp/x.jpg"), 2);
    assert_int_equal(run("render a.scene b.scene"), 2);
    /* compare and probe write no image and pick no renderer */
    assert_int_equal(run("compare models/sphere.scene -o out/test-tmp/x.png"), 2);
    assert_non_null(strstr(err_text, "'-o'"));
    assert_int_equal(run("probe models/sphere.scene 1 1 --renderer gl"), 2);
    assert_int_equal(run("compare models/sphere.scene --diff out/test-tmp/d.jpg"), 2);
    assert_non_null(strstr(err_text, "d.jpg"));
    assert_int_equal(run("compare models/sphere.scene --min-within1 100.1"), 2);
    assert_int_equal(run("compare models/sphere.scene --max-mismatch 101"), 2);
}

/* Every help text names its options and fits an 80-column terminal. */
static void test_help(void **state)
{
    static const struct { const char *args, *names; } helps[] = {
        {"--help", "render"}, {"render --help", "--shading"}, {"compare --help", "--against"},
        {"probe --help", "X Y"}, {"bench --help", "--csv"},
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof helps / sizeof helps[0]; k++) {
        char *out, *line, *save = NULL;
        assert_int_equal(run(helps[k].args), 0);
        out = tu_read_file("out/test-tmp/cli_stdout.txt", NULL);
        assert_non_null(out);
        if (!strstr(out, helps[k].names))
            fail_msg("'scanlit %s' does not name %s", helps[k].args, helps[k].names);
        for (line = strtok_r(out, "\n", &save); line; line = strtok_r(NULL, "\n", &save))
            if (strlen(line) > 80)
                fail_msg("'scanlit %s': a line of %lu columns: %s", helps[k].args,
                         (unsigned long)strlen(line), line);
        free(out);
    }
}

/* The rmse= figure of the line `scanlit compare` printed. */
static double compare_rmse(void)
{
    char *out = tu_read_file("out/test-tmp/cli_stdout.txt", NULL), *at;
    double v;
    assert_non_null(out);
    at = strstr(out, "rmse=");
    assert_non_null(at);
    v = strtod(at + 5, NULL);
    free(out);
    return v;
}

/* compare --against: the analytic truth sees the tessellation's error, the
 * mesh truth (the same triangles) only the shading's, which for Phong is
 * rounding; a scene without analytic form is refused at its line. */
static void test_compare_against_truth(void **state)
{
    double truth, mesh;
    (void)state;
    remove("out/test-tmp/cli_err.ppm");
    assert_int_equal(run("compare models/sphere.scene --size 128x128 --tess 16 --against truth "
                         "--diff out/test-tmp/cli_err.ppm"), 0);
    assert_non_null(strstr(err_text, "analytic truth"));
    assert_true(tu_exists("out/test-tmp/cli_err.ppm"));
    truth = compare_rmse();
    assert_int_equal(run("compare models/sphere.scene --size 128x128 --tess 16 --against mesh"), 0);
    assert_non_null(strstr(err_text, "mesh truth"));
    mesh = compare_rmse();
    assert_true(truth > 0.5);
    assert_true(mesh < 0.05);
    assert_int_equal(run("compare models/sphere.scene --size 128x128 --tess 16 --against truth "
                         "--max-diff 1"), 1);
    assert_int_equal(run("compare models/cube.scene --size 32x32 --against truth"), 1);
    assert_non_null(strstr(err_text, "cube.scene:"));
    assert_non_null(strstr(err_text, "no analytic truth for cube"));
    assert_int_equal(run("compare models/sphere.scene --against raytracer"), 2);
    assert_non_null(strstr(err_text, "raytracer"));
    assert_int_equal(run("compare models/sphere.scene --against"), 2);
}

/* `scanlit render FILE.obj`: a scene made around the mesh, the mesh in
 * the middle of the image and inside it; --view turns the camera. */
static void test_render_obj(void **state)
{
    static const char *const views[] = {"front", "side", "top", "iso"};
    char cmd[256], *img[4];
    long size[4];
    int v, k, w, h;
    uint8_t *rgb = NULL;
    sl_error err;
    (void)state;
    for (v = 0; v < 4; v++) {
        snprintf(cmd, sizeof cmd, "render models/teapot.obj --size 64x64 --view %s "
                 "-o out/test-tmp/cli_obj_%s.ppm", views[v], views[v]);
        assert_int_equal(run(cmd), 0);
        assert_string_equal(err_text, "");
        snprintf(cmd, sizeof cmd, "out/test-tmp/cli_obj_%s.ppm", views[v]);
        img[v] = tu_read_file(cmd, &size[v]);
        assert_non_null(img[v]);
        assert_int_equal(sl_image_read_ppm(cmd, &w, &h, &rgb, &err), SL_OK);
        /* lit in the middle, background on the border: framed, not cut */
        assert_true(rgb[3 * (32 * 64 + 32) + 1] > 40);
        for (k = 0; k < 64; k++)
            assert_true(rgb[3 * k] == 0 && rgb[3 * (63 * 64 + k)] == 0 &&
                        rgb[3 * (k * 64)] == 0 && rgb[3 * (k * 64 + 63)] == 0);
        free(rgb);
        rgb = NULL;
    }
    for (v = 1; v < 4; v++) /* every view a different picture */
        assert_true(size[v] == size[0] && memcmp(img[v], img[0], (size_t)size[0]) != 0);
    for (v = 0; v < 4; v++)
        free(img[v]);
    /* the default view is front */
    assert_int_equal(run("render models/teapot.obj --size 64x64 -o out/test-tmp/cli_obj_def.ppm"), 0);
    img[0] = tu_read_file("out/test-tmp/cli_obj_def.ppm", &size[0]);
    img[1] = tu_read_file("out/test-tmp/cli_obj_front.ppm", &size[1]);
    assert_true(img[0] && img[1] && size[0] == size[1] && !memcmp(img[0], img[1], (size_t)size[0]));
    free(img[0]);
    free(img[1]);
    assert_int_equal(run("render models/teapot.obj --view back"), 2);
    assert_int_equal(run("render models/sphere.scene --view top -o out/test-tmp/cli_v.ppm"), 2);
    assert_non_null(strstr(err_text, "--view is for an OBJ file"));
    assert_int_equal(run("probe models/cube.obj 32 32 --size 64x64 --view iso"), 0);
    assert_int_equal(run("compare models/cube.obj --against mesh --size 64x64"), 0);
}

/* An OBJ with what is legal but not drawn: one warning line a kind, the
 * image written, exit 0.  An OBJ with an error: one line, exit 1, no image
 * (an old one kept). */
static void test_render_obj_warnings_and_errors(void **state)
{
    char *kept, *second;
    (void)state;
    write_text("out/test-tmp/cli_w.obj", "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
               "vt 0 0\nvt 1 1\nl 1 2\nl 2 3\nusemtl red\nf 1 2 3\nusemtl red\n");
    remove("out/test-tmp/cli_w.ppm");
    assert_int_equal(run("render out/test-tmp/cli_w.obj --size 32x32 -o out/test-tmp/cli_w.ppm"), 0);
    assert_true(tu_exists("out/test-tmp/cli_w.ppm"));
    assert_non_null(strstr(err_text, "cli_w.obj:1: warning: mtllib: cannot open"));
    assert_null(strstr(err_text, "'vt'")); /* texture coordinates are read */
    assert_non_null(strstr(err_text, "(2 lines skipped, the first here)"));
    assert_non_null(strstr(err_text, "cli_w.obj:7: warning: 'l': line and point elements"));
    assert_non_null(strstr(err_text, "cli_w.obj:9: warning: 'red': no such material"));
    assert_null(strstr(err_text, "cli_w.obj:8:"));
    /* three lines, each told once (the OBJ is read twice: to frame it, then to draw it) */
    second = strchr(err_text, '\n');
    assert_non_null(second);
    {
        int lines = 0;
        const char *c;
        for (c = err_text; *c; c++)
            lines += *c == '\n';
        assert_int_equal(lines, 3);
    }
    /* the same mesh named in a scene file warns the same, once */
    write_text("out/test-tmp/cli_w.scene", "mesh cli_w.obj\n");
    assert_int_equal(run("render out/test-tmp/cli_w.scene --size 32x32 -o out/test-tmp/cli_ws.ppm"), 0);
    assert_non_null(strstr(err_text, "cli_w.obj:7: warning: 'l'"));
    assert_null(strstr(strstr(err_text, "cli_w.obj:7:") + 1, "cli_w.obj:7:"));
    /* '#' in a number: an error, one line, the old image kept */
    write_text("out/test-tmp/cli_e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 1.#QNAN\nf 1 2 3\n");
    write_text("out/test-tmp/cli_e.ppm", "previous contents");
    assert_int_equal(run("render out/test-tmp/cli_e.obj -o out/test-tmp/cli_e.ppm"), 1);
    assert_string_equal(err_text, "out/test-tmp/cli_e.obj:3: '1.#QNAN' is not a number\n");
    kept = tu_read_file("out/test-tmp/cli_e.ppm", NULL);
    assert_non_null(kept);
    assert_string_equal(kept, "previous contents");
    free(kept);
    fails_without_output("out/test-tmp/nosuch.obj", "out/test-tmp/cli_nosuch.ppm", "nosuch.obj");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_render_writes_image),
        cmocka_unit_test(test_options_override_scene),
        cmocka_unit_test(test_missing_scene),
        cmocka_unit_test(test_bad_scene_keeps_old_output),
        cmocka_unit_test(test_unwritable_output),
        cmocka_unit_test(test_tess_from_the_command_line),
        cmocka_unit_test(test_render_to_stdout),
        cmocka_unit_test(test_scene_from_stdin),
        cmocka_unit_test(test_render_stats),
        cmocka_unit_test(test_outputs_all_or_none),
        cmocka_unit_test(test_outputs_kept_when_one_cannot_be_replaced),
        cmocka_unit_test(test_long_output_name),
        cmocka_unit_test(test_stdout_file_size_limit),
        cmocka_unit_test(test_messages_escape_control_bytes),
        cmocka_unit_test(test_killed_while_writing),
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_render_obj),
        cmocka_unit_test(test_render_obj_warnings_and_errors),
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_compare_against_truth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
