/* testutil.h — helpers shared by the cmocka tests.
 * Include after <stdarg.h> <stddef.h> <setjmp.h> <stdint.h> and <cmocka.h>. */
#ifndef SCANLIT_TESTUTIL_H
#define SCANLIT_TESTUTIL_H

#include <stdint.h>

/* Writes out/test-failures/NAME_got.ppm, NAME_want.ppm and NAME_diff.ppm
 * (|got - want| amplified 16x, coverage mismatches magenta when a
 * background colour is given: pixels equal to bg in one image only),
 * and prints where they went.  Call it when an image assertion is about
 * to fail.  bg may be NULL. */
void tu_write_failure(const char *name, int w, int h, const uint8_t *got,
                      const uint8_t *want, const uint8_t *bg);

/* Path of a file written by a test, under out/test-tmp/ (created). */
const char *tu_tmp_path(const char *name);

/* Reads a whole file into a malloc'd NUL-terminated buffer (NULL on error). */
char *tu_read_file(const char *path, long *size);

/* 1 if path exists. */
int tu_exists(const char *path);

#endif
