/* objtext.h — the line reader the OBJ and MTL loaders share (internal).
 *
 * Reads a text file one statement at a time, counting lines from 1, and
 * splits each statement into whitespace-separated tokens (in place).  A '#'
 * at the start of a token starts a comment that runs to the end of the
 * line; a '#' inside a token is part of it (so `1.#QNAN` is a bad number,
 * not 1 and a comment).  "\r\n" endings are accepted, a UTF-8 byte order
 * mark at the start of the file is skipped, and a line ending in a
 * backslash continues on the next (the statement is named by its first
 * line).  A statement longer than SL_OBJTEXT_MAX_LINE bytes, a NUL byte or
 * a file ending in a continuation is an error.  Numbers are parsed with
 * strtod and must use the whole token and be finite in single precision.
 * Errors name the file and the line.
 *
 * Skipped statements are tallied by kind (sl_objtext_skip): the first line
 * and the count, reported as one warning a kind by sl_objtext_warn_skips.
 */
#ifndef SCANLIT_OBJTEXT_H
#define SCANLIT_OBJTEXT_H

#include <stdio.h>
#include "scanlit/error.h"
#include "scanlit/light.h"
#include "scanlit/obj.h"

#ifndef SL_OBJTEXT_MAX_LINE
#define SL_OBJTEXT_MAX_LINE 8192 /* bytes in a statement (continued lines joined), without its end */
#endif
#define SL_OBJTEXT_MAX_TOKENS (SL_OBJTEXT_MAX_LINE / 2 + 1)
#ifndef SL_OBJTEXT_MAX_MATERIALS
#define SL_OBJTEXT_MAX_MATERIALS 65535 /* tri_material is 16-bit */
#endif

#define SL_OBJTEXT_MAX_SKIPS 8 /* kinds of skipped statement a loader tallies */

typedef struct sl_objtext_tally {
    int first, count;         /* its first line, and how many lines */
    char word[24];            /* the keyword (or name) of its first line */
} sl_objtext_tally;

typedef struct sl_objtext {
    FILE *f;
    const char *path;
    int line;                 /* number of the current statement's first line, from 1 */
    int phys;                 /* lines read so far */
    sl_objtext_tally skip[SL_OBJTEXT_MAX_SKIPS];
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
/* Notes the current line as one skipped of kind (0..SL_OBJTEXT_MAX_SKIPS-1),
 * word naming it in the warning when it is the first. */
void sl_objtext_skip(sl_objtext *t, int kind, const char *word);
/* One warning a kind tallied: "FIRST: warning: 'WORD': WHAT[kind] (N lines
 * skipped, the first here)"; kinds whose what[] is NULL are not told. */
void sl_objtext_warn_skips(const sl_objtext *t, const char *const *what, int nkinds,
                           sl_warnings *w);
/* The words tok[1..] joined by single spaces (a name written with spaces)
 * into out[size]; an error when it does not fit. */
int sl_objtext_name(const sl_objtext *t, char *out, size_t size, sl_error *err);
/* Token tok[i] as a finite float. */
int sl_objtext_float(const sl_objtext *t, int i, float *out, sl_error *err);

#endif
