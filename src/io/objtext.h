/* objtext.h — the line reader the OBJ and MTL loaders share (internal).
 *
 * Reads a text file one line at a time, counting lines from 1, and splits
 * each line into whitespace-separated tokens (in place).  A '#' starts a
 * comment that runs to the end of the line; "\r\n" endings are accepted.
 * A line longer than SL_OBJTEXT_MAX_LINE bytes or holding a NUL byte is an
 * error.  Numbers are parsed with strtod and must use the whole token and
 * be finite in single precision.  Errors name the file and the line.
 */
#ifndef SCANLIT_OBJTEXT_H
#define SCANLIT_OBJTEXT_H

#include <stdio.h>
#include "scanlit/error.h"
#include "scanlit/light.h"

#ifndef SL_OBJTEXT_MAX_LINE
#define SL_OBJTEXT_MAX_LINE 8192 /* bytes in a line, without its end */
#endif
#define SL_OBJTEXT_MAX_TOKENS (SL_OBJTEXT_MAX_LINE / 2 + 1)
#ifndef SL_OBJTEXT_MAX_MATERIALS
#define SL_OBJTEXT_MAX_MATERIALS 65535 /* tri_material is 16-bit */
#endif

typedef struct sl_objtext {
    FILE *f;
    const char *path;
    int line;                 /* number of the current line, from 1 */
    int statements;           /* statements accepted so far (the caller counts) */
    int ntok;
    char *tok[SL_OBJTEXT_MAX_TOKENS];
    char buf[SL_OBJTEXT_MAX_LINE + 1];
    unsigned char io[16384];
    size_t io_pos, io_len;
} sl_objtext;

/* NULL with errno set when the file cannot be opened, is not a regular
 * file (EISDIR, or EINVAL for a FIFO, a device, a socket: read once or
 * never, so refused) or memory is short. */
sl_objtext *sl_objtext_open(const char *path);
/* Whether the unknown keyword k may be quoted: always after a statement
 * was accepted; at the first, only a word of at most 16 letters, digits
 * and '_' (a file that is plainly something else is not quoted). */
int sl_objtext_quotable(const sl_objtext *t, const char *k);
/* The error of a failed sl_objtext_open, from errno. */
int sl_objtext_open_fail(const char *path, sl_error *err);
void sl_objtext_close(sl_objtext *t);
/* 1: a line is tokenized (ntok may be 0); 0: end of file; SL_FAIL: error. */
int sl_objtext_next(sl_objtext *t, sl_error *err);
/* sl_error_set with this file and the current line. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
int sl_objtext_fail(const sl_objtext *t, sl_error *err, const char *fmt, ...);
/* Token tok[i] as a finite float. */
int sl_objtext_float(const sl_objtext *t, int i, float *out, sl_error *err);

#endif
