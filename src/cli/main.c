/* main.c — `scanlit`: subcommand dispatch. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "probe.h"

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
        printf("ppm%s%s%s\n", sl_png_available() ? " png" : "",
               sl_simd_best() >= SL_SIMD_SSE2 ? " sse2" : "", sl_simd_best() >= SL_SIMD_AVX2 ? " avx2" : "");
        return 0;
    }
    if (!strcmp(argv[1], "render"))
        return cmd_render(argc - 1, argv + 1);
    if (!strcmp(argv[1], "compare"))
        return cmd_compare(argc - 1, argv + 1);
    if (!strcmp(argv[1], "bench"))
        return cmd_bench(argc - 1, argv + 1);
    if (!strcmp(argv[1], "probe"))
        return cmd_probe(argc - 1, argv + 1);
    fprintf(stderr, "scanlit: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return EXIT_USAGE;
}
