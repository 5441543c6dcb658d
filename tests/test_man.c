/* test_man.c — man/scanlit.1 cannot drift from the CLI: every subcommand
 * the top-level usage lists and every long option any --help text prints
 * is named in the page (as roff spells it, each '-' as "\-"). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include "testutil.h"

#ifndef SL_BUILD_DIR
#define SL_BUILD_DIR "build"
#endif

#define MAX_NAMES 128

typedef struct names {
    char v[MAX_NAMES][40];
    int n;
} names;

static void add(names *l, const char *s, size_t len)
{
    int i;
    assert_true(len > 0 && len < sizeof l->v[0]);
    for (i = 0; i < l->n; i++)
        if (strlen(l->v[i]) == len && !strncmp(l->v[i], s, len))
            return;
    assert_true(l->n < MAX_NAMES);
    memcpy(l->v[l->n], s, len);
    l->v[l->n++][len] = '\0';
}

/* The output of `scanlit ARGS` (exit status 0), malloc'd. */
static char *help_of(const char *args)
{
    char cmd[512];
    int st;
    snprintf(cmd, sizeof cmd, "%s/scanlit %s >out/test-tmp/help.txt 2>&1", SL_BUILD_DIR, args);
    tu_tmp_path("x");
    st = system(cmd);
    assert_true(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0);
    return tu_read_file("out/test-tmp/help.txt", NULL);
}

/* Every "--word-word" in text, the trailing '-' of "--tess N|auto-" aside. */
static void long_options(const char *text, names *l)
{
    const char *p = text;
    while ((p = strstr(p, "--")) != NULL) {
        const char *q = p + 2;
        if ((p == text || isspace((unsigned char)p[-1]) || p[-1] == '[' || p[-1] == '(') &&
            islower((unsigned char)*q)) {
            while (islower((unsigned char)*q) || isdigit((unsigned char)*q) || *q == '-')
                q++;
            while (q[-1] == '-')
                q--;
            add(l, p, (size_t)(q - p));
        }
        p += 2;
    }
}

/* The commands of the top-level usage: the first word of each line
 * between "commands:" and the next line that does not start with two
 * spaces and a small letter. */
static void subcommands(const char *usage, names *l)
{
    const char *p = strstr(usage, "commands:\n");
    assert_non_null(p);
    p = strchr(p, '\n') + 1;
    while (p[0] == ' ' && p[1] == ' ' && islower((unsigned char)p[2])) {
        const char *q = p + 2;
        while (islower((unsigned char)*q))
            q++;
        add(l, p + 2, (size_t)(q - p - 2));
        p = strchr(p, '\n');
        if (!p)
            break;
        p++;
    }
}

/* name as roff writes it: each '-' as "\-". */
static void roff_spelling(const char *name, char *buf, size_t size)
{
    size_t k = 0;
    for (; *name && k + 3 < size; name++) {
        if (*name == '-')
            buf[k++] = '\\';
        buf[k++] = *name;
    }
    buf[k] = '\0';
}

static void test_page_names_every_command_and_option(void **state)
{
    names cmds = {{{0}}, 0}, opts = {{{0}}, 0};
    char *page = tu_read_file("man/scanlit.1", NULL), *text, want[96];
    int i, missing = 0;
    (void)state;
    assert_non_null(page);
    text = help_of("--help");
    subcommands(text, &cmds);
    long_options(text, &opts);
    free(text);
    for (i = 0; i < cmds.n; i++) {
        char args[64];
        snprintf(args, sizeof args, "%s --help", cmds.v[i]);
        text = help_of(args);
        long_options(text, &opts);
        free(text);
        snprintf(want, sizeof want, "\n.B scanlit %s", cmds.v[i]);
        if (!strstr(page, want)) {
            fprintf(stderr, "man/scanlit.1: no synopsis line for 'scanlit %s'\n", cmds.v[i]);
            missing++;
        }
    }
    for (i = 0; i < opts.n; i++) {
        roff_spelling(opts.v[i], want, sizeof want);
        if (!strstr(page, want)) {
            fprintf(stderr, "man/scanlit.1: option %s (%s) is not in the page\n", opts.v[i], want);
            missing++;
        }
    }
    /* the parsing found what the help texts are known to hold */
    assert_int_equal(cmds.n, 4);
    fprintf(stderr, "%d commands, %d long options\n", cmds.n, opts.n);
    assert_true(opts.n >= 28);
    assert_int_equal(missing, 0);
    free(page);
}

/* The scan itself: it finds the options of a text and nothing else, so
 * an option missing from the page cannot hide behind it. */
static void test_scan_finds_the_options(void **state)
{
    names l = {{{0}}, 0};
    char buf[64];
    (void)state;
    long_options("  --tess N|auto  x--no (--max-diff N) [--two-sided on] --- --9", &l);
    assert_int_equal(l.n, 3);
    assert_string_equal(l.v[0], "--tess");
    assert_string_equal(l.v[1], "--max-diff");
    assert_string_equal(l.v[2], "--two-sided");
    roff_spelling("--max-diff", buf, sizeof buf);
    assert_string_equal(buf, "\\-\\-max\\-diff");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scan_finds_the_options),
        cmocka_unit_test(test_page_names_every_command_and_option),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
