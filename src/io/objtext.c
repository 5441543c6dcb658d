/* objtext.c — the line reader the OBJ and MTL loaders share (objtext.h):
 * buffered reading of one line at a time, numbered from 1, split into
 * whitespace-separated tokens in place, and number tokens parsed with the
 * file and line in every error.  Only regular files are read: a FIFO or a
 * device is refused, not waited on.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "objtext.h"
#include "quote.h"

sl_objtext *sl_objtext_open(const char *path)
{
    sl_objtext *t;
    struct stat st;
    FILE *f;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer */
    int fd = open(path, O_RDONLY | O_NONBLOCK), e = 0;
    if (fd < 0)
        return NULL;
    memset(&st, 0, sizeof st);
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
        fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0 || !(f = fdopen(fd, "rb"))) {
        e = errno;
        close(fd);
        errno = e;
        if (e == 0 || !S_ISREG(st.st_mode))
            errno = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
        return NULL;
    }
    t = malloc(sizeof *t);
    if (!t) {
        fclose(f);
        errno = ENOMEM;
        return NULL;
    }
    t->f = f;
    t->path = path;
    t->line = 0;
    t->phys = 0;
    memset(t->skip, 0, sizeof t->skip);
    t->ntok = 0;
    t->statements = 0;
    t->io_pos = t->io_len = 0;
    return t;
}

int sl_objtext_quotable(const sl_objtext *t, const char *k)
{
    size_t i;
    if (t->statements > 0)
        return 1;
    for (i = 0; k[i]; i++)
        if (i == 16 || !(isalnum((unsigned char)k[i]) || k[i] == '_'))
            return 0;
    return 1;
}

int sl_objtext_open_fail(const char *path, sl_error *err)
{
    if (errno == EINVAL)
        return sl_error_set(err, path, 0, "cannot open: not a regular file (a FIFO or a device?)");
    return sl_error_set(err, path, 0, "cannot open: %s", strerror(errno));
}

void sl_objtext_close(sl_objtext *t)
{
    if (t) {
        fclose(t->f);
        free(t);
    }
}

int sl_objtext_fail(const sl_objtext *t, sl_error *err, const char *fmt, ...)
{
    char msg[sizeof err->msg], safe[sizeof err->msg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    sl_escape(safe, sizeof safe, msg);
    return sl_error_set(err, t->path, t->line, "%s", safe);
}

/* Next byte of the file, or -1 at the end, or -2 on a read error. */
static int next_byte(sl_objtext *t)
{
    if (t->io_pos == t->io_len) {
        t->io_len = fread(t->io, 1, sizeof t->io, t->f);
        t->io_pos = 0;
        if (t->io_len == 0)
            return ferror(t->f) ? -2 : -1;
    }
    return t->io[t->io_pos++];
}

/* Appends one line of the file to buf[*len..]; 1 when a line was read, 0
 * at the end.  The first line loses a UTF-8 byte order mark. */
static int read_line(sl_objtext *t, size_t *len, sl_error *err)
{
    size_t n = *len, start = *len;
    int c = next_byte(t);
    if (c == -1)
        return 0;
    if (c == -2) /* a folder, for one */
        return sl_objtext_fail(t, err, "read error: %s", strerror(errno));
    t->phys++;
    for (; c >= 0 && c != '\n'; c = next_byte(t)) {
        if (c == 0)
            return sl_objtext_fail(t, err, "NUL byte in the line (binary file?)");
        if (n == SL_OBJTEXT_MAX_LINE)
            return sl_objtext_fail(t, err, "line longer than %d bytes", SL_OBJTEXT_MAX_LINE);
        t->buf[n++] = (char)c;
    }
    if (c == -2)
        return sl_objtext_fail(t, err, "read error: %s", strerror(errno));
    if (t->phys == 1 && n - start >= 3 && memcmp(t->buf + start, "\xef\xbb\xbf", 3) == 0) {
        memmove(t->buf + start, t->buf + start + 3, n - start - 3);
        n -= 3;
    }
    t->buf[n] = 0;
    *len = n;
    return 1;
}

/* Reads a statement: a line, and the lines it continues on with a final
 * backslash (replaced by a space). */
static int read_statement(sl_objtext *t, size_t *len, sl_error *err)
{
    int r;
    *len = 0;
    t->line = t->phys + 1;
    r = read_line(t, len, err);
    while (r == 1) {
        size_t n = *len;
        while (n > 0 && t->buf[n - 1] == '\r')
            n--;
        if (n == 0 || t->buf[n - 1] != '\\')
            return 1;
        t->buf[n - 1] = ' ';
        *len = n;
        r = read_line(t, len, err);
        if (r == 0)
            return sl_objtext_fail(t, err, "the file ends inside a line continued with '\\' "
                                   "(truncated?)");
    }
    return r;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

int sl_objtext_next(sl_objtext *t, sl_error *err)
{
    size_t len = 0, i = 0;
    int r = read_statement(t, &len, err);
    t->ntok = 0;
    if (r != 1)
        return r;
    for (;;) {
        while (i < len && is_space(t->buf[i]))
            i++;
        if (i == len || t->buf[i] == '#') /* a comment begins a token */
            break;
        t->tok[t->ntok++] = t->buf + i;
        while (i < len && !is_space(t->buf[i]))
            i++;
        if (i == len)
            break;
        t->buf[i++] = 0;
    }
    return 1;
}

int sl_objtext_name(const sl_objtext *t, char *out, size_t size, sl_error *err)
{
    size_t n = 0, len;
    int i;
    for (i = 1; i < t->ntok; i++) {
        len = strlen(t->tok[i]);
        if (n + len + (i > 1) >= size)
            return sl_objtext_fail(t, err, "material name longer than %d bytes", (int)size - 1);
        if (i > 1)
            out[n++] = ' ';
        memcpy(out + n, t->tok[i], len);
        n += len;
    }
    out[n] = 0;
    return SL_OK;
}

void sl_objtext_skip(sl_objtext *t, int kind, const char *word)
{
    sl_objtext_tally *k = &t->skip[kind];
    if (k->count++ == 0) {
        k->first = t->line;
        snprintf(k->word, sizeof k->word, "%s", word);
    }
}

void sl_objtext_warn_skips(const sl_objtext *t, const char *const *what, int nkinds,
                           sl_warnings *w)
{
    int i;
    for (i = 0; i < nkinds; i++) {
        const sl_objtext_tally *k = &t->skip[i];
        if (k->count > 0 && what[i])
            sl_warnings_add(w, t->path, k->first, "'%s': %s (%d line%s skipped, the first here)",
                            k->word, what[i], k->count, k->count == 1 ? "" : "s");
    }
}

/* Past this a double no longer rounds to FLT_MAX: 2^128 - 2^103. */
#define FLT_ROUNDS_TO_MAX 3.4028235677973366e38

int sl_objtext_float(const sl_objtext *t, int i, float *out, sl_error *err)
{
    const char *s = t->tok[i];
    char *end;
    double d;
    errno = 0;
    d = strtod(s, &end);
    if (end == s || *end)
        return sl_objtext_fail(t, err, "'%.40s' is not a number", s);
    if (strpbrk(s, "xX")) /* hexadecimal: refused, as by the scene format */
        return sl_objtext_fail(t, err, "'%.40s' is not a (decimal) number", s);
    if (d != d || (fabs(d) > DBL_MAX && errno != ERANGE)) /* nan, inf */
        return sl_objtext_fail(t, err, "'%.40s' is not a finite number", s);
    if ((errno == ERANGE && fabs(d) > 1.0) || fabs(d) >= FLT_ROUNDS_TO_MAX)
        return sl_objtext_fail(t, err, "'%.40s' is out of range (single precision holds at "
                               "most 3.4028235e38)", s);
    *out = fabs(d) > FLT_MAX ? (d > 0 ? FLT_MAX : -FLT_MAX) : (float)d;
    return SL_OK;
}
