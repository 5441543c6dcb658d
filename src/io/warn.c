/* warn.c — warnings: what a loader read but cannot draw (scanlit/obj.h). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "scanlit/obj.h"
#include "quote.h"

void sl_warnings_clear(sl_warnings *w)
{
    if (w) {
        w->count = 0;
        w->dropped = 0;
    }
}

void sl_warnings_add(sl_warnings *w, const char *file, int line, const char *fmt, ...)
{
    char msg[sizeof w->item[0].msg], safe[sizeof w->item[0].msg];
    va_list ap;
    if (!w)
        return;
    if (w->count >= SL_MAX_WARNINGS) {
        w->dropped++;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    sl_escape(safe, sizeof safe, msg);
    sl_error_set(&w->item[w->count++], file ? file : "", line, "warning: %s", safe);
}
