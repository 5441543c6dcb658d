/* mtl.c — the Wavefront MTL loader and the line reader it shares with the
 * OBJ loader (objtext.h).
 *
 * MTL statements read: newmtl NAME, Ka/Kd/Ks/Ke (three numbers r g b, or one
 * number for a gray), Ns (one number, not negative).  A new material starts
 * as sl_material_default() and takes the statements that follow it.
 * Ignored: illum, d, Tr, Tf, Ni, sharpness, bump, disp, decal, refl, norm,
 * the PBR extensions Pr Pm Ps Pc Pcr aniso anisor, and every map_* option.
 * Any other keyword is an error ("unknown keyword"), as is a colour given
 * as `spectral` or `xyz`, a colour or Ns before the first newmtl, or a name
 * longer than 63 bytes.  When a name appears twice the first one is found
 * by usemtl.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "scanlit/mesh.h"
#include "objtext.h"
#include "grow.h"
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

static int ignored(const char *k)
{
    static const char *const list[] = {
        "illum", "d", "Tr", "Tf", "Ni", "sharpness", "bump", "disp", "decal", "refl",
        "norm", "Pr", "Pm", "Ps", "Pc", "Pcr", "aniso", "anisor",
    };
    size_t i;
    if (strncmp(k, "map_", 4) == 0)
        return 1;
    for (i = 0; i < sizeof list / sizeof list[0]; i++)
        if (strcmp(k, list[i]) == 0)
            return 1;
    return 0;
}

static int new_material(sl_objtext *t, sl_material **mats, int *n, int *cap, int first,
                        sl_error *err)
{
    sl_material m;
    if (t->ntok != 2)
        return sl_objtext_fail(t, err, "newmtl takes one name, got %d words", t->ntok - 1);
    if (strlen(t->tok[1]) >= sizeof m.name)
        return sl_objtext_fail(t, err, "material name longer than %d bytes",
                               (int)sizeof m.name - 1);
    if (*n >= SL_OBJTEXT_MAX_MATERIALS && first > 0)
        return sl_objtext_fail(t, err, "more than %d materials in all, counting the %d before "
                               "this file%s", SL_OBJTEXT_MAX_MATERIALS, first,
                               first == 1 ? " (the OBJ's default)" : "");
    if (*n >= SL_OBJTEXT_MAX_MATERIALS)
        return sl_objtext_fail(t, err, "more than %d materials", SL_OBJTEXT_MAX_MATERIALS);
    {
        sl_material *p = sl_grow(*mats, cap, *n + 1, 16, SL_OBJTEXT_MAX_MATERIALS, sizeof *p);
        if (!p)
            return sl_objtext_fail(t, err, "out of memory");
        *mats = p;
    }
    m = sl_material_default();
    memset(m.name, 0, sizeof m.name);
    memcpy(m.name, t->tok[1], strlen(t->tok[1]));
    (*mats)[(*n)++] = m;
    return SL_OK;
}

static int read_color(sl_objtext *t, sl_vec3 *out, sl_error *err)
{
    float c[3];
    int i, n = t->ntok - 1;
    if (n >= 1 && (strcmp(t->tok[1], "spectral") == 0 || strcmp(t->tok[1], "xyz") == 0))
        return sl_objtext_fail(t, err, "%s %s colours are not supported: give r g b",
                               t->tok[0], t->tok[1]);
    if (n != 1 && n != 3)
        return sl_objtext_fail(t, err, "%s takes 3 numbers (r g b) or 1 (gray), got %d",
                               t->tok[0], n);
    for (i = 0; i < n; i++) {
        if (sl_objtext_float(t, 1 + i, &c[i], err))
            return SL_FAIL;
        if (c[i] < 0.0f) /* as the scene file's material statement */
            return sl_objtext_fail(t, err, "%s must not be negative (got %g)", t->tok[0], (double)c[i]);
        if (c[i] > SL_MAX_COLOR)
            return sl_objtext_fail(t, err, "%s must be at most %g, so that products of colours "
                                   "stay finite (got %g)", t->tok[0], (double)SL_MAX_COLOR,
                                   (double)c[i]);
    }
    if (n == 1)
        c[1] = c[2] = c[0];
    *out = sl_v3(c[0], c[1], c[2]);
    return SL_OK;
}

static int mtl_statement(sl_objtext *t, sl_material **mats, int *n, int *cap, int first,
                     sl_error *err)
{
    const char *k = t->tok[0];
    sl_material *m = *n > first ? &(*mats)[*n - 1] : NULL;
    int color = !strcmp(k, "Ka") || !strcmp(k, "Kd") || !strcmp(k, "Ks") || !strcmp(k, "Ke");
    if (!strcmp(k, "newmtl"))
        return new_material(t, mats, n, cap, first, err);
    if (ignored(k))
        return SL_OK;
    if (!color && strcmp(k, "Ns") && !sl_objtext_quotable(t, k))
        return sl_objtext_fail(t, err, "unknown keyword at the first statement: not an MTL file");
    if (!color && strcmp(k, "Ns"))
        return sl_objtext_fail(t, err, "unknown keyword '%.40s'", k);
    if (!m)
        return sl_objtext_fail(t, err, "'%s' before any newmtl", k);
    if (color)
        return read_color(t, k[1] == 'a' ? &m->ka : k[1] == 'd' ? &m->kd
                             : k[1] == 's' ? &m->ks : &m->ke, err);
    if (t->ntok != 2)
        return sl_objtext_fail(t, err, "Ns takes 1 number, got %d", t->ntok - 1);
    if (sl_objtext_float(t, 1, &m->n, err))
        return SL_FAIL;
    if (m->n < 0.0f)
        return sl_objtext_fail(t, err, "Ns must not be negative (got %g)", (double)m->n);
    return SL_OK;
}

int sl_material_load_mtl(sl_material **mats, int *nmats, const char *path, sl_error *err)
{
    sl_objtext *t;
    int n, cap, first, r;
    if (!mats || !nmats || !path || *nmats < 0)
        return sl_error_set(err, path ? path : "", 0, "no material array to fill");
    t = sl_objtext_open(path);
    if (!t)
        return sl_objtext_open_fail(path, err);
    n = cap = first = *nmats;
    while ((r = sl_objtext_next(t, err)) == 1) {
        if (t->ntok == 0)
            continue;
        if (mtl_statement(t, mats, &n, &cap, first, err))
            break;
        t->statements++;
    }
    sl_objtext_close(t);
    if (r != 0)
        return SL_FAIL; /* *nmats unchanged: the materials read are dropped */
    *nmats = n;
    return SL_OK;
}
