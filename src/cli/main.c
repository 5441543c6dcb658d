/* main.c — `scanlit`: subcommand dispatch. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "probe.h"

const char *cli_command = "scanlit";

/* The commands, with the prefix of their messages. */
static const struct command {
    const char *name, *prefix;
    int (*run)(int argc, char **argv);
} commands[] = {
    {"render", "scanlit render", cmd_render},
    {"compare", "scanlit compare", cmd_compare},
    {"bench", "scanlit bench", cmd_bench},
    {"probe", "scanlit probe", cmd_probe},
};

static void usage(FILE *f)
{
    fprintf(f,
            "usage: scanlit COMMAND [options]\n"
            "commands:\n"
            "  render SCENE [options]   render a scene to an image\n"
            "  compare SCENE [options]  render with scanlit and OpenGL (OSMesa), compare\n"
            "  bench [SCENE...]         time against accuracy, per method and tessellation\n"
            "  probe SCENE X Y [opts]   every step of the computation at one pixel\n"
            "run 'scanlit COMMAND --help' for a command's options.\n"
            "  scanlit --version | --features\n");
}

int main(int argc, char **argv)
{
    size_t i;
    /* past a file-size limit (ulimit -f) a write then fails with EFBIG,
     * an error like any other write's (exit 1), instead of killing us */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("scanlit %s\n", SL_VERSION);
        return 0;
    }
    if (!strcmp(argv[1], "--features")) {
        printf("ppm%s%s%s%s\n", sl_png_available() ? " png" : "",
               sl_simd_best() >= SL_SIMD_SSE2 ? " sse2" : "", sl_simd_best() >= SL_SIMD_AVX2 ? " avx2" : "",
               sl_simd_best() >= SL_SIMD_AVX512 ? " avx512" : "");
        return 0;
    }
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name)) {
            cli_command = commands[i].prefix;
            return commands[i].run(argc - 1, argv + 1);
        }
    fprintf(stderr, "scanlit: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return EXIT_USAGE;
}
