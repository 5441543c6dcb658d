/* error.c — filling and formatting sl_error. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "scanlit/error.h"

int sl_error_set(sl_error *e, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    if (!e)
        return SL_FAIL;
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    e->line = line;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return SL_FAIL;
}

void sl_error_clear(sl_error *e)
{
    if (e)
        memset(e, 0, sizeof *e);
}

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
