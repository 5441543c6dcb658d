/* quote.h — messages that quote input, made safe to print (internal).
 *
 * A token quoted in an error message comes from a file the caller may not
 * trust: its bytes outside printable ASCII (control bytes such as a
 * terminal's ESC, DEL, and every byte >= 0x80) are written as \xNN, and a
 * backslash as \\, so that printing the message cannot drive a terminal.
 */
#ifndef SCANLIT_QUOTE_H
#define SCANLIT_QUOTE_H

#include <stddef.h>

/* src escaped into dst (size bytes, NUL-terminated, cut at a whole escape). */
static inline void sl_escape(char *dst, size_t size, const char *src)
{
    static const char hex[] = "0123456789abcdef";
    size_t n = 0;
    if (size == 0)
        return;
    for (; *src; src++) {
        unsigned char c = (unsigned char)*src;
        int plain = c >= 0x20 && c < 0x7f && c != '\\';
        size_t need = plain ? 1 : c == '\\' ? 2 : 4;
        if (n + need >= size)
            break;
        if (plain) {
            dst[n++] = (char)c;
        } else if (c == '\\') {
            dst[n++] = '\\';
            dst[n++] = '\\';
        } else {
            dst[n++] = '\\';
            dst[n++] = 'x';
            dst[n++] = hex[c >> 4];
            dst[n++] = hex[c & 15];
        }
    }
    dst[n] = 0;
}

#endif
