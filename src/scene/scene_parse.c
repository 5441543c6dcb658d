/* scene_parse.c — the scene file: lines, tokens, arguments.
 *
 * The format is in docs/scene-format.md.  A scene file is read line by
 * line; '#' starts a comment; tokens are separated by spaces or tabs; each
 * statement is a keyword and its arguments, and key/value options may come
 * in any order.  Every problem stops the parse with one error naming the
 * file and the line.  The parse fills a scene of its own and hands it over
 * only when the whole file is good, so a failed parse leaves *s empty (as
 * sl_scene_init makes it) and owning nothing.  The statements, each
 * keyword's arguments and options, are in scene_stmt.c; they read their
 * arguments with the readers here (scene_parse.h).
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_parse.h"
#include "io/grow.h"
#include "io/quote.h"

int sl_parser_fail(sl_parser *p, const char *fmt, ...)
{
    char msg[256], safe[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    sl_escape(safe, sizeof safe, msg); /* tokens quoted from the file */
    return sl_error_set(p->err, p->file, p->line, "%s", safe);
}

static const char *peek(const sl_parser *p)
{
    return p->pos < p->ntok ? p->tok[p->pos] : NULL;
}

const char *sl_parser_take(sl_parser *p)
{
    return p->pos < p->ntok ? p->tok[p->pos++] : NULL;
}

/* Past this a double no longer rounds to FLT_MAX: 2^128 - 2^103. */
#define FLT_ROUNDS_TO_MAX 3.4028235677973366e38

/* 1: a finite decimal number; 0: not a number; -1: not finite (inf, nan);
 * -2: finite but past single precision.  A number that rounds to FLT_MAX,
 * such as 3.4028235e38, is FLT_MAX. */
static int to_number(const char *t, float *out)
{
    char *end;
    double v;
    if (strpbrk(t, "xX"))
        return 0;
    v = strtod(t, &end);
    if (end == t || *end)
        return 0;
    if (!isfinite(v))
        return -1;
    if (fabs(v) >= FLT_ROUNDS_TO_MAX)
        return -2;
    *out = fabs(v) > FLT_MAX ? (v > 0 ? FLT_MAX : -FLT_MAX) : (float)v;
    return 1;
}

int sl_parser_num(sl_parser *p, const char *what, float *out)
{
    const char *t = peek(p);
    int k;
    if (!t)
        return sl_parser_fail(p, "'%s' needs a number", what);
    k = to_number(t, out);
    if (k == 0)
        return sl_parser_fail(p, "expected a number for '%s', got '%s'", what, t);
    if (k == -1)
        return sl_parser_fail(p, "'%s' is not a finite number (in '%s')", t, what);
    if (k < 0)
        return sl_parser_fail(p, "'%s' is out of range (in '%s': single precision holds at most "
                                 "3.4028235e38)", t, what);
    p->pos++;
    return SL_OK;
}

int sl_parser_nums(sl_parser *p, const char *what, float *v, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        if (!peek(p) && n == 1)
            return sl_parser_fail(p, "'%s' needs a number", what);
        if (!peek(p))
            return sl_parser_fail(p, "'%s' needs %d numbers, got %d", what, n, i);
        if (sl_parser_num(p, what, &v[i]) != SL_OK)
            return SL_FAIL;
    }
    return SL_OK;
}

int sl_parser_vec3(sl_parser *p, const char *what, sl_vec3 *out)
{
    float v[3];
    if (sl_parser_nums(p, what, v, 3) != SL_OK)
        return SL_FAIL;
    *out = sl_v3(v[0], v[1], v[2]);
    return SL_OK;
}

/* Colour numbers above SL_MAX_COLOR are refused: their products could
 * overflow in the illumination equation. */
static int color_bound(sl_parser *p, const char *what, sl_vec3 c)
{
    if (c.x > SL_MAX_COLOR || c.y > SL_MAX_COLOR || c.z > SL_MAX_COLOR)
        return sl_parser_fail(p, "'%s' values must be at most %g, so that products of colours "
                                 "stay finite", what, (double)SL_MAX_COLOR);
    return SL_OK;
}

/* A colour or coefficient: three numbers, each >= 0. */
int sl_parser_color(sl_parser *p, const char *what, sl_vec3 *out)
{
    if (sl_parser_vec3(p, what, out) != SL_OK)
        return SL_FAIL;
    if (out->x < 0.0f || out->y < 0.0f || out->z < 0.0f)
        return sl_parser_fail(p, "'%s' values must be >= 0", what);
    return color_bound(p, what, *out);
}

/* One number (used for all three) or three, each > 0 (positive) or >= 0. */
int sl_parser_one_or_three(sl_parser *p, const char *what, int positive, sl_vec3 *out)
{
    float v[3];
    int k = 0;
    while (k < 3 && p->pos + k < p->ntok && to_number(p->tok[p->pos + k], &v[0]) != 0)
        k++;
    if (k == 2)
        return sl_parser_fail(p, "'%s' takes 1 or 3 numbers, got 2", what);
    if (sl_parser_nums(p, what, v, k == 3 ? 3 : 1) != SL_OK)
        return SL_FAIL;
    *out = k == 3 ? sl_v3(v[0], v[1], v[2]) : sl_v3(v[0], v[0], v[0]);
    if (positive ? !(out->x > 0.0f && out->y > 0.0f && out->z > 0.0f)
                 : (out->x < 0.0f || out->y < 0.0f || out->z < 0.0f))
        return sl_parser_fail(p, "'%s' values must be %s", what, positive ? "> 0" : ">= 0");
    return positive ? SL_OK : color_bound(p, what, *out);
}

int sl_parser_whole(sl_parser *p, const char *what, long lo, long hi, int *out)
{
    const char *t = peek(p);
    char *end;
    long v;
    if (!t)
        return sl_parser_fail(p, "'%s' needs a whole number", what);
    errno = 0;
    v = strtol(t, &end, 10);
    if (end == t || *end || errno == ERANGE)
        return sl_parser_fail(p, "expected a whole number for '%s', got '%s'", what, t);
    if (v < lo || v > hi)
        return sl_parser_fail(p, "'%s' must be %ld..%ld, got %ld", what, lo, hi, v);
    p->pos++;
    *out = (int)v;
    return SL_OK;
}

/* `N`, `auto` (0) or `auto:E` (0, E in p->tess_error). */
int sl_parser_tess(sl_parser *p, int *out)
{
    const char *t = peek(p);
    p->tess_error = 0.0f;
    if (t && strncmp(t, "auto", 4) == 0 && (t[4] == 0 || t[4] == ':')) {
        if (t[4] == ':' && !sl_tess_error_parse(t + 5, &p->tess_error))
            return sl_parser_fail(p, "'tess %s': the target error after 'auto:' must be a "
                                  "number above 0 and at most 255", t);
        p->pos++;
        *out = 0;
        return SL_OK;
    }
    return sl_parser_whole(p, "tess", 1, SL_MAX_TESS, out);
}

/* The index of names[] equal to the next word. */
int sl_parser_choice(sl_parser *p, const char *what, const char *const names[3], int *out)
{
    const char *t = sl_parser_take(p);
    int i;
    for (i = 0; t && i < 3 && names[i]; i++) {
        if (strcmp(t, names[i]) == 0) {
            *out = i;
            return SL_OK;
        }
    }
    if (names[2])
        return sl_parser_fail(p, "'%s' must be %s, %s or %s%s%s%s", what, names[0], names[1],
                              names[2], t ? ", got '" : "", t ? t : "", t ? "'" : "");
    return sl_parser_fail(p, "'%s' must be %s or %s%s%s%s", what, names[0], names[1],
                          t ? ", got '" : "", t ? t : "", t ? "'" : "");
}

static int find_material(const sl_scene *s, const char *name)
{
    int i;
    for (i = 0; i < s->nmaterials; i++)
        if (strcmp(s->materials[i].name, name) == 0)
            return i;
    return -1;
}

int sl_parser_add_material(sl_parser *p, const sl_material *m)
{
    sl_scene *s = p->s;
    if (find_material(s, m->name) >= 0)
        return sl_parser_fail(p, "material '%s' is already defined", m->name);
    if (s->nmaterials >= SL_MAX_MATERIALS)
        return sl_parser_fail(p, "too many materials (at most %d)", SL_MAX_MATERIALS);
    {
        sl_material *a = sl_grow(s->materials, &p->cap_materials, s->nmaterials + 1, 16,
                                 SL_MAX_MATERIALS, sizeof *a);
        if (!a)
            return sl_parser_fail(p, "out of memory");
        s->materials = a;
    }
    s->materials[s->nmaterials++] = *m;
    return SL_OK;
}

/* A file named in the scene, resolved against the scene's folder; it must
 * be readable.  `what` says what it is in the message. */
int sl_parser_file(sl_parser *p, const char *what, char *out, size_t size)
{
    const char *name = sl_parser_take(p);
    FILE *f;
    int n;
    if (!name)
        return sl_parser_fail(p, "'%s' needs a file name", what);
    n = snprintf(out, size, "%s%s", name[0] == '/' ? "" : p->dir, name);
    if (n < 0 || (size_t)n >= size)
        return sl_parser_fail(p, "path of '%s' is too long", name);
    f = fopen(out, "rb");
    if (!f)
        return sl_parser_fail(p, "cannot open %s '%s': %s", what, out, strerror(errno));
    fclose(f);
    return SL_OK;
}

int sl_parser_material(sl_parser *p, const char *what, int *out)
{
    const char *name = sl_parser_take(p);
    if (!name)
        return sl_parser_fail(p, "'%s' needs a material name", what);
    *out = find_material(p->s, name);
    if (*out < 0)
        return sl_parser_fail(p, "unknown material '%s' (define materials before using them)",
                              name);
    return SL_OK;
}

/* Splits p->buf into tokens, up to a '#'. */
static void tokenize(sl_parser *p)
{
    char *c = p->buf;
    p->ntok = 0;
    p->pos = 0;
    for (;;) {
        while (*c == ' ' || *c == '\t' || *c == '\r' || *c == '\v' || *c == '\f')
            c++;
        if (!*c || *c == '#')
            return;
        p->tok[p->ntok++] = c;
        while (*c && *c != ' ' && *c != '\t' && *c != '\r' && *c != '\v' && *c != '\f' &&
               *c != '#')
            c++;
        if (*c == '#') {
            *c = 0;
            return;
        }
        if (*c)
            *c++ = 0;
    }
}

static int statement(sl_parser *p)
{
    sl_statement_fn *parse;
    tokenize(p);
    if (p->ntok == 0)
        return SL_OK;
    parse = sl_statement_find(p->tok[0]);
    if (!parse) {
        /* the command line spells two_sided and separate_specular with '-' */
        char alt[32];
        size_t i, n = strlen(p->tok[0]);
        if (n < sizeof alt && strchr(p->tok[0], '-')) {
            for (i = 0; i <= n; i++)
                alt[i] = p->tok[0][i] == '-' ? '_' : p->tok[0][i];
            if (sl_statement_find(alt))
                return sl_parser_fail(p, "unknown keyword '%s' (a scene file spells it '%s')",
                                      p->tok[0], alt);
        }
        return sl_parser_fail(p, "unknown keyword '%s'", p->tok[0]);
    }
    p->pos = 1;
    if (parse(p) != SL_OK)
        return SL_FAIL;
    if (p->pos < p->ntok)
        return sl_parser_fail(p, "too many arguments for '%s': unexpected '%s'", p->tok[0],
                              p->tok[p->pos]);
    return SL_OK;
}

static int parse_lines(sl_parser *p, const char *text)
{
    const char *c = text;
    while (*c) {
        const char *nl = strchr(c, '\n');
        size_t n = nl ? (size_t)(nl - c) : strlen(c);
        const char *next = nl ? nl + 1 : c + n; /* before the CR is dropped */
        p->line++;
        if (n > 0 && c[n - 1] == '\r')
            n--;
        if (n > SL_SCENE_MAX_LINE)
            return sl_parser_fail(p, "line is too long (more than %d characters)",
                                  SL_SCENE_MAX_LINE);
        memcpy(p->buf, c, n);
        p->buf[n] = 0;
        if (statement(p) != SL_OK)
            return SL_FAIL;
        c = next;
    }
    return SL_OK;
}

/* Objects written without `material` get the one named "default": the
 * scene's own if it defines one, else sl_material_default(). */
static int resolve_default_material(sl_parser *p)
{
    int i, def = find_material(p->s, "default");
    for (i = 0; i < p->s->nobjects; i++) {
        sl_object *o = &p->s->objects[i];
        if (o->material != SL_SCENE_MATERIAL_UNSET)
            continue;
        if (def < 0) {
            sl_material m = sl_material_default();
            snprintf(m.name, sizeof m.name, "default");
            p->line = o->line;
            if (sl_parser_add_material(p, &m) != SL_OK)
                return SL_FAIL;
            def = p->s->nmaterials - 1;
        }
        o->material = def;
    }
    return SL_OK;
}

static int parse_into(sl_parser *p, const char *text, const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t dir = slash ? (size_t)(slash - path) + 1 : 0;
    if (strlen(path) >= sizeof p->s->path)
        return sl_error_set(p->err, path, 0, "scene path is too long");
    memcpy(p->dir, path, dir);
    p->dir[dir] = 0;
    snprintf(p->s->path, sizeof p->s->path, "%s", path);
    if (!text)
        return sl_error_set(p->err, path, 0, "no scene text");
    if (parse_lines(p, text) != SL_OK)
        return SL_FAIL;
    return resolve_default_material(p);
}

int sl_scene_parse(sl_scene *s, const char *text, const char *path, sl_error *err)
{
    sl_parser *p;
    sl_scene scene;
    int rc;
    if (!path)
        path = "";
    if (!s)
        return sl_error_set(err, path, 0, "no scene");
    sl_scene_init(s);
    p = calloc(1, sizeof *p);
    if (!p)
        return sl_error_set(err, path, 0, "out of memory");
    sl_scene_init(&scene);
    p->s = &scene;
    p->file = path;
    p->err = err;
    rc = parse_into(p, text, path);
    free(p);
    if (rc != SL_OK) {
        sl_scene_release(&scene);
        return SL_FAIL;
    }
    *s = scene;
    return SL_OK;
}
