/* objtext.c — the line reader the OBJ and MTL loaders share (objtext.h):
 * buffered reading of one line at a time, numbered from 1, split into
 * whitespace-separated tokens in place, and number tokens parsed with the
 * file and line in every error.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "objtext.h"

sl_objtext *sl_objtext_open(const char *path)
{
    sl_objtext *t;
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    t = malloc(sizeof *t);
    if (!t) {
        fclose(f);
        errno = ENOMEM;
        return NULL;
    }
    t->f = f;
    t->path = path;
    t->line = 0;
    t->ntok = 0;
    t->io_pos = t->io_len = 0;
    return t;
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
    char msg[sizeof err->msg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return sl_error_set(err, t->path, t->line, "%s", msg);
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

/* Reads one line into buf; 1 when a line was read, 0 at the end. */
static int read_line(sl_objtext *t, size_t *len, sl_error *err)
{
    size_t n = 0;
    int c = next_byte(t);
    if (c == -1)
        return 0;
    if (c == -2) /* a folder, for one */
        return sl_objtext_fail(t, err, "read error: %s", strerror(errno));
    t->line++;
    for (; c >= 0 && c != '\n'; c = next_byte(t)) {
        if (c == 0)
            return sl_objtext_fail(t, err, "NUL byte in the line (binary file?)");
        if (n == SL_OBJTEXT_MAX_LINE)
            return sl_objtext_fail(t, err, "line longer than %d bytes", SL_OBJTEXT_MAX_LINE);
        t->buf[n++] = (char)c;
    }
    if (c == -2)
        return sl_objtext_fail(t, err, "read error: %s", strerror(errno));
    t->buf[n] = 0;
    *len = n;
    return 1;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

int sl_objtext_next(sl_objtext *t, sl_error *err)
{
    size_t len = 0, i = 0;
    int r = read_line(t, &len, err);
    t->ntok = 0;
    if (r != 1)
        return r;
    for (;;) {
        while (i < len && is_space(t->buf[i]))
            i++;
        if (i == len || t->buf[i] == '#')
            break;
        t->tok[t->ntok++] = t->buf + i;
        while (i < len && !is_space(t->buf[i]) && t->buf[i] != '#')
            i++;
        if (i == len || t->buf[i] == '#') {
            t->buf[i] = 0;
            break;
        }
        t->buf[i++] = 0;
    }
    return 1;
}

int sl_objtext_float(const sl_objtext *t, int i, float *out, sl_error *err)
{
    const char *s = t->tok[i];
    char *end;
    double d;
    errno = 0;
    d = strtod(s, &end);
    if (end == s || *end)
        return sl_objtext_fail(t, err, "'%.40s' is not a number", s);
    if (d != d)
        return sl_objtext_fail(t, err, "'%.40s' is not a finite number", s);
    if (errno == ERANGE && fabs(d) > 1.0)
        return sl_objtext_fail(t, err, "'%.40s' is out of range", s);
    if (fabs(d) > FLT_MAX)
        return sl_objtext_fail(t, err, "'%.40s' is %s", s,
                               fabs(d) > DBL_MAX ? "not a finite number" : "out of range");
    *out = (float)d;
    return SL_OK;
}
