/* test_firmware.c — the test firmware (examples/embedded_check.c) on an
 * emulated Cortex-M4F: booted on QEMU's mps2-an386 by tools/qemu-run.sh,
 * it must finish (no fault, every case's stack within its budget), send
 * bands byte-identical to the host build of the same source (every scene,
 * shading method, lighting model, pixel format and band height), and
 * report an instruction count for every case.
 *
 * `make test` builds the firmware when arm-none-eabi-gcc and
 * qemu-system-arm are installed; without them these tests are skipped,
 * and say so. */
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

#define FW_ELF SL_BUILD_DIR "/embedded/embedded_check.elf"
#define FW_HOST SL_BUILD_DIR "/examples/embedded_check"
#define FW_OUT SL_BUILD_DIR "/embedded/embedded_check.test.out"
#define MAX_LINES 20000

/* A run's output split into lines (the text is modified in place). */
typedef struct run {
    char *text;
    char *line[MAX_LINES];
    int nlines;
} run;

typedef struct fixture {
    const char *skipped;  /* why the tests are skipped, or NULL */
    int status;           /* QEMU's exit status: the firmware's */
    run target, host;
} fixture;

static fixture fx;

static void split(run *r)
{
    char *p = r->text;
    r->nlines = 0;
    while (p && *p && r->nlines < MAX_LINES) {
        char *nl = strchr(p, '\n');
        r->line[r->nlines++] = p;
        if (!nl)
            break;
        *nl = '\0';
        p = nl + 1;
    }
}

/* All of the host build's standard output. */
static char *read_host(void)
{
    FILE *f = popen(FW_HOST, "r");
    size_t n = 0, cap = 1 << 20;
    char *buf = malloc(cap + 1);
    if (!f || !buf) {
        free(buf);
        return NULL;
    }
    while ((n += fread(buf + n, 1, cap - n, f)) == cap) {
        char *more = realloc(buf, 2 * cap + 1);
        if (!more)
            break;
        buf = more;
        cap *= 2;
    }
    buf[n] = '\0';
    if (pclose(f) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

static int setup(void **state)
{
    int rc;
    (void)state;
    memset(&fx, 0, sizeof fx);
    if (!tu_exists(FW_ELF) || !tu_exists(FW_HOST))
        fx.skipped = "the firmware is not built (no arm-none-eabi-gcc or qemu-system-arm)";
    else if (system("command -v qemu-system-arm >/dev/null 2>&1") != 0)
        fx.skipped = "qemu-system-arm is not installed";
    if (fx.skipped) {
        print_message("embedded check skipped: %s\n", fx.skipped);
        return 0;
    }
    rc = system("sh tools/qemu-run.sh " FW_ELF " " FW_OUT);
    fx.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    fx.target.text = tu_read_file(FW_OUT, NULL);
    fx.host.text = read_host();
    split(&fx.target);
    split(&fx.host);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(fx.target.text);
    free(fx.host.text);
    return 0;
}

#define NEED_RUN()                                                                 \
    do {                                                                           \
        if (fx.skipped)                                                            \
            skip();                                                                \
        if (!fx.target.text || !fx.host.text)                                      \
            fail_msg("no output from %s", fx.target.text ? FW_HOST : "qemu-system-arm"); \
    } while (0)

static int starts(const char *line, const char *word)
{
    return strncmp(line, word, strlen(word)) == 0;
}

/* The firmware runs every case to its end: exit status 0 (2: a case's
 * stack went past the budget; 3: a fault; 124: QEMU timed out). */
static void test_firmware_finishes(void **state)
{
    int i, ended = 0;
    (void)state;
    NEED_RUN();
    for (i = 0; i < fx.target.nlines; i++) {
        if (starts(fx.target.line[i], "fault"))
            fail_msg("the firmware stopped: %s", fx.target.line[i]);
        ended |= starts(fx.target.line[i], "end ");
    }
    assert_true(ended);
    assert_int_equal(fx.status, 0);
}

static int pixel_line(const char *l)
{
    return starts(l, "case ") || starts(l, "band ") || starts(l, "end ");
}

/* The index of the next pixel line at or after *i, or -1. */
static int next_pixel_line(const run *r, int i)
{
    while (i < r->nlines && !pixel_line(r->line[i]))
        i++;
    return i < r->nlines ? i : -1;
}

static int hex_digit(char c)
{
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
}

/* The bytes of a band line "band Y0 ROWS HEX" into out (at most cap);
 * returns how many, or -1 when the line is malformed. */
static long band_bytes(const char *l, int *y0, int *rows, uint8_t *out, long cap)
{
    int used = 0;
    long n = 0;
    const char *p;
    if (sscanf(l, "band %d %d %n", y0, rows, &used) != 2 || used == 0)
        return -1;
    for (p = l + used; p[0] && p[1] && n < cap; p += 2) {
        int hi = hex_digit(p[0]), lo = hex_digit(p[1]);
        if (hi < 0 || lo < 0)
            return -1;
        out[n++] = (uint8_t)(hi << 4 | lo);
    }
    return n;
}

/* One case's frame, rebuilt from its band lines (after line `c`) as RGB888
 * (RGB565 expanded, gray repeated); *w, *h its size.  Malloc'd. */
static uint8_t *case_frame(const run *r, int c, int *w, int *h)
{
    static uint8_t band[1 << 16];
    int gray = strstr(r->line[c], " gray ") != NULL, bpp = gray ? 1 : 2;
    uint8_t *rgb = calloc(3 * 256 * 256, 1);
    int i, x, y0, rows;
    *w = *h = 0;
    for (i = c + 1; rgb && i < r->nlines && starts(r->line[i], "band "); i++) {
        long n = band_bytes(r->line[i], &y0, &rows, band, sizeof band);
        if (n <= 0 || rows <= 0 || y0 + rows > 256 || n / rows / bpp > 256)
            break;
        *w = (int)(n / rows / bpp);
        *h = y0 + rows;
        for (x = 0; x < *w * rows; x++) {
            uint8_t *o = rgb + 3 * ((size_t)y0 * (size_t)*w + (size_t)x);
            unsigned v = gray ? band[x] : (unsigned)band[2 * x] | (unsigned)band[2 * x + 1] << 8;
            o[0] = (uint8_t)(gray ? v : ((v >> 11) * 255 + 15) / 31);
            o[1] = (uint8_t)(gray ? v : (((v >> 5) & 63) * 255 + 31) / 63);
            o[2] = (uint8_t)(gray ? v : ((v & 31) * 255 + 15) / 31);
        }
    }
    return rgb;
}

/* Reports the first difference between the target's line t and the host's
 * line h of the case whose line is c (in both runs: tc, hc), writes both
 * frames and their difference, and fails. */
static void report_difference(int tc, int hc, int t, int h)
{
    static uint8_t a[1 << 16], b[1 << 16];
    int y0 = 0, rows = 1, w, hh, w2, h2;
    long na = band_bytes(fx.target.line[t], &y0, &rows, a, sizeof a);
    long nb = band_bytes(fx.host.line[h], &y0, &rows, b, sizeof b);
    long k = 0, stride = nb > 0 ? nb / rows : 1;
    uint8_t *got = case_frame(&fx.target, tc, &w, &hh), *want = case_frame(&fx.host, hc, &w2, &h2);
    while (k < na && k < nb && a[k] == b[k])
        k++;
    if (got && want && w == w2 && hh == h2 && w > 0)
        tu_write_failure("firmware", w, hh, got, want, NULL);
    free(got);
    free(want);
    fail_msg("%s: the firmware's band differs from the host's at row %ld, byte %ld of the row "
             "(target line %d: %.60s...; host: %.60s...)", fx.host.line[hc], y0 + k / stride,
             k % stride, t + 1, fx.target.line[t], fx.host.line[h]);
}

/* Every case and band line of the target equals the host's, byte for byte. */
static void test_bands_identical(void **state)
{
    int t = 0, h = 0, tc = -1, hc = -1, bands = 0;
    (void)state;
    NEED_RUN();
    for (;;) {
        t = next_pixel_line(&fx.target, t);
        h = next_pixel_line(&fx.host, h);
        if (t < 0 || h < 0)
            break;
        if (starts(fx.host.line[h], "case ")) {
            tc = t;
            hc = h;
        }
        if (strcmp(fx.target.line[t], fx.host.line[h]) != 0) {
            if (tc < 0 || !starts(fx.host.line[h], "band "))
                fail_msg("target line %d \"%.80s\" where the host has \"%.80s\"", t + 1,
                         fx.target.line[t], fx.host.line[h]);
            report_difference(tc, hc, t, h);
        }
        bands += starts(fx.host.line[h], "band ");
        t++;
        h++;
    }
    if (t >= 0 || h >= 0)
        fail_msg("the %s sent more lines than the %s", t >= 0 ? "target" : "host",
                 t >= 0 ? "host" : "target");
    print_message("firmware: %d bands byte-identical to the host's\n", bands);
    assert_true(bands > 0);
}

typedef struct fw_case {
    int id, rows, line;
    char scene[32], method[32], lighting[16], format[16];
} fw_case;

#define MAX_CASES 512

/* The case lines of run r, in order; returns how many. */
static int list_cases(const run *r, fw_case *c, int max)
{
    int i, n = 0;
    for (i = 0; i < r->nlines && n < max; i++)
        if (sscanf(r->line[i], "case %d %31s %31s %15s %15s %d", &c[n].id, c[n].scene,
                   c[n].method, c[n].lighting, c[n].format, &c[n].rows) == 6)
            c[n++].line = i;
    return n;
}

/* The case drawing what c draws in bands of `rows` rows, or -1. */
static int find_case(const fw_case *c, int n, const fw_case *like, const char *method,
                     const char *lighting, int rows)
{
    int i;
    for (i = 0; i < n; i++)
        if (!strcmp(c[i].scene, like->scene) && !strcmp(c[i].format, like->format) &&
            !strcmp(c[i].method, method ? method : like->method) &&
            !strcmp(c[i].lighting, lighting ? lighting : like->lighting) && c[i].rows == rows)
            return i;
    return -1;
}

static int same_frame(const run *r, int line_a, int line_b)
{
    int wa, ha, wb, hb, same;
    uint8_t *a = case_frame(r, line_a, &wa, &ha), *b = case_frame(r, line_b, &wb, &hb);
    same = a && b && wa == wb && ha == hb && !memcmp(a, b, 3 * (size_t)wa * (size_t)ha);
    free(a);
    free(b);
    return same;
}

/* The cases are the whole cross product (2 scenes x 3 methods x 2
 * lighting models x 2 formats x bands of 1, 7 and all rows), each frame
 * shows its object, and the band height does not change the frame. */
static void test_every_case(void **state)
{
    static const char *scenes[] = {"sphere", "teapot"}, *methods[] = {"flat", "gouraud", "phong"};
    static const char *lightings[] = {"textbook", "gl"}, *formats[] = {"rgb565", "gray"};
    static fw_case c[MAX_CASES];
    int n, i, w, h, full = 0, s, m, l, f;
    (void)state;
    NEED_RUN();
    n = list_cases(&fx.target, c, MAX_CASES);
    assert_int_equal(n, 72);
    for (i = 0; i < n; i++) {
        uint8_t *rgb = case_frame(&fx.target, c[i].line, &w, &h);
        full = h;
        long lit = 0, k;
        for (k = 0; rgb && k < 3L * w * h; k++)
            lit += rgb[k] != 0;
        free(rgb);
        if (lit < 3L * w * h / 100)
            fail_msg("case %d (%s %s): %ld lit bytes of %ld", c[i].id, c[i].scene, c[i].method,
                     lit, 3L * w * h);
        if (find_case(c, n, &c[i], NULL, NULL, h) < 0 ||
            !same_frame(&fx.target, c[i].line, c[find_case(c, n, &c[i], NULL, NULL, h)].line))
            fail_msg("case %d: bands of %d rows differ from the whole frame", c[i].id, c[i].rows);
    }
    for (s = 0; s < 2; s++)
        for (m = 0; m < 3; m++)
            for (l = 0; l < 2; l++)
                for (f = 0; f < 2; f++) {
                    fw_case like;
                    strcpy(like.scene, scenes[s]);
                    strcpy(like.format, formats[f]);
                    if (find_case(c, n, &like, methods[m], lightings[l], 1) < 0 ||
                        find_case(c, n, &like, methods[m], lightings[l], 7) < 0 ||
                        find_case(c, n, &like, methods[m], lightings[l], full) < 0)
                        fail_msg("no case %s %s %s %s", scenes[s], methods[m], lightings[l],
                                 formats[f]);
                }
}

/* The shading method and the lighting model reach the target: flat, Phong
 * and Phong lit by GL's equation are three different spheres. */
static void test_methods_differ(void **state)
{
    static fw_case c[MAX_CASES];
    int n, flat, phong, gl;
    (void)state;
    NEED_RUN();
    n = list_cases(&fx.target, c, MAX_CASES);
    assert_true(n > 0);
    flat = find_case(c, n, &c[0], "flat", "textbook", c[0].rows);
    phong = find_case(c, n, &c[0], "phong", "textbook", c[0].rows);
    gl = find_case(c, n, &c[0], "phong", "gl", c[0].rows);
    assert_true(flat >= 0 && phong >= 0 && gl >= 0);
    assert_false(same_frame(&fx.target, c[flat].line, c[phong].line));
    assert_false(same_frame(&fx.target, c[phong].line, c[gl].line));
}

/* Every case reports its instructions and shaded pixels; fewer, taller
 * bands cost fewer instructions; the clock is one tick per 40
 * instructions (mps2-an386's 25 MHz under -icount shift=0). */
static void test_costs_measured(void **state)
{
    static fw_case c[MAX_CASES];
    static unsigned long long instr[MAX_CASES];
    int n, i, id, calib = 0, w, full;
    unsigned long long in, frags, stack;
    uint8_t *rgb;
    (void)state;
    NEED_RUN();
    n = list_cases(&fx.target, c, MAX_CASES);
    assert_true(n > 0);
    rgb = case_frame(&fx.target, c[0].line, &w, &full);
    free(rgb);
    for (i = 0; i < fx.target.nlines; i++) {
        sscanf(fx.target.line[i], "calib %d", &calib);
        if (sscanf(fx.target.line[i], "cost %d %llu %llu %llu", &id, &in, &frags, &stack) == 4 &&
            id >= 0 && id < MAX_CASES) {
            assert_true(in > 0 && frags > 0 && stack > 0);
            instr[id] = in;
        }
    }
    assert_true(calib >= 39000 && calib <= 41000);
    for (i = 0; i < n; i++) {
        int taller = find_case(c, n, &c[i], NULL, NULL, c[i].rows == 1 ? 7 : full);
        if (instr[c[i].id] == 0)
            fail_msg("case %d has no cost line", c[i].id);
        if (c[i].rows < full && taller >= 0 && instr[c[taller].id] >= instr[c[i].id])
            fail_msg("case %d: %llu instructions in bands of %d rows, %llu in bands of %d",
                     c[i].id, instr[c[i].id], c[i].rows, instr[c[taller].id], c[taller].rows);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_firmware_finishes),
        cmocka_unit_test(test_bands_identical),
        cmocka_unit_test(test_every_case),
        cmocka_unit_test(test_methods_differ),
        cmocka_unit_test(test_costs_measured),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
