/* error.c — filling and formatting sl_error.
 *
 * Built with SL_NO_STDIO (a freestanding build, e.g. `make embedded`) the
 * message is the format text itself, its arguments left out, so that no
 * printf machinery (and the heap it brings) is linked.
 */
#include <stdarg.h>
#include <string.h>
#include "scanlit/error.h"
#ifndef SL_NO_STDIO
#include <stdio.h>
#endif

#ifdef SL_NO_STDIO
/* Copies src into dst of `size` bytes, truncating, always terminated. */
static size_t copy_text(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (size == 0)
        return 0;
    if (n >= size)
        n = size - 1;
    memcpy(dst, src, n);
    dst[n] = 0;
    return n;
}
#endif

int sl_error_set(sl_error *e, const char *file, int line, const char *fmt, ...)
{
#ifndef SL_NO_STDIO
    va_list ap;
#endif
    if (!e)
        return SL_FAIL;
#ifdef SL_NO_STDIO
    copy_text(e->file, sizeof e->file, file ? file : "");
    e->line = line;
    copy_text(e->msg, sizeof e->msg, fmt);
#else
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    e->line = line;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
#endif
    return SL_FAIL;
}

void sl_error_clear(sl_error *e)
{
    if (e)
        memset(e, 0, sizeof *e);
}

#ifdef SL_NO_STDIO
/* "file: message" or "message" (the line number is left out). */
const char *sl_error_format(const sl_error *e, char *buf, size_t size)
{
    size_t n = 0;
    if (e->file[0]) {
        n = copy_text(buf, size, e->file);
        n += copy_text(buf + n, size - n, ": ");
    }
    copy_text(buf + n, size - n, e->msg);
    return buf;
}
#else
const char *sl_error_format(const sl_error *e, char *buf, size_t size)
{
    if (!e->file[0])
        snprintf(buf, size, "%s", e->msg);
    else if (e->line > 0)
        snprintf(buf, size, "%s:%d: %s", e->file, e->line, e->msg);
    else
        snprintf(buf, size, "%s: %s", e->file, e->msg);
    return buf;
}
#endif
