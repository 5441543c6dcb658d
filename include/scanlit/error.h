/* scanlit/error.h — how the library reports failure.
 *
 * The library never prints and never exits.  A function that can fail
 * returns SL_OK (0) or SL_FAIL (-1) and, when it fails, fills an sl_error:
 * the file and line the problem is in (line 0 when there is no line, file ""
 * when there is no file) and a one-line message.  Callers print it as
 * "file:line: message" with sl_error_format().
 */
#ifndef SCANLIT_ERROR_H
#define SCANLIT_ERROR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SL_OK 0
#define SL_FAIL (-1)

typedef struct sl_error {
    char file[256];
    int line;
    char msg[256];
} sl_error;

/* Fills *e (if not NULL) and returns SL_FAIL.  printf-style message. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
int sl_error_set(sl_error *e, const char *file, int line, const char *fmt, ...);
void sl_error_clear(sl_error *e);
/* "file:line: message", "file: message" or "message" into buf. */
const char *sl_error_format(const sl_error *e, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
