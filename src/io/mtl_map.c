/* mtl_map.c — an MTL map statement: its options, its file, its texture.
 *
 * Options read: -s u [v [w]] (scale, v defaults to 1, w ignored), -o u [v
 * [w]] (offset, v defaults to 0), -clamp on|off.  Read and not used (one
 * warning a file): -blendu -blendv -cc on|off, -bm -boost -texres N, -mm
 * base gain, -t u [v [w]], -imfchan and -type WORD.  Any other word
 * starting with '-' before the file name is an error, as are an option
 * without its values and a statement without a file name.
 * The file: one that cannot be found is a warning (exporters for Windows
 * write `\` between folders: the name is tried with `/` as well, then its
 * last part alone beside the MTL, as for a path of the exporter's machine,
 * `C:\models\tex.png`), and so is
 * one in a format scanlit does not read (JPEG, TGA, BMP...: not PNG or
 * binary PPM by its first bytes); the material is drawn without the map.
 * A folder, FIFO or device, and a PNG or PPM that cannot be read (cut
 * short, too large), are errors.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "mtl_map.h"
#include "grow.h"

void sl_tex_list_free(sl_tex_list *l)
{
    int i;
    for (i = 0; i < l->n; i++) {
        free(l->tex[i]);
        free(l->name[i]);
    }
    free(l->tex);
    free(l->name);
    memset(l, 0, sizeof *l);
}

void sl_tex_list_keep(sl_tex_list *l)
{
    int i;
    for (i = 0; i < l->n; i++)
        free(l->name[i]);
    free(l->name);
    memset(l, 0, sizeof *l);
}

static int is_number(const char *s)
{
    char *end;
    (void)strtod(s, &end);
    return end != s && *end == 0 && !strpbrk(s, "xXnNiI");
}

/* Up to 3 numbers after option tok[*i] (the file name, the last token,
 * not among them) into v[]; their count, at least 1, else an error. */
static int option_numbers(sl_objtext *t, int *i, int max, float *v, int *count, sl_error *err)
{
    int k = 0, opt = *i;
    while (k < max && *i + 1 < t->ntok - 1 && is_number(t->tok[*i + 1])) {
        if (sl_objtext_float(t, *i + 1, &v[k++], err))
            return SL_FAIL;
        (*i)++;
    }
    if (k == 0)
        return sl_objtext_fail(t, err, "%s %s takes %s number%s", t->tok[0], t->tok[opt],
                               max == 1 ? "a" : max == 2 ? "2" : "1 to 3", max == 1 ? "" : "s");
    *count = k;
    return SL_OK;
}

/* on or off after option tok[*i]. */
static int option_switch(sl_objtext *t, int *i, int *on, sl_error *err)
{
    const char *w = *i + 1 < t->ntok - 1 ? t->tok[*i + 1] : "";
    if (strcmp(w, "on") && strcmp(w, "off"))
        return sl_objtext_fail(t, err, "%s %s takes on or off", t->tok[0], t->tok[*i]);
    *on = !strcmp(w, "on");
    (*i)++;
    return SL_OK;
}

static int in(const char *w, const char *const *list, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!strcmp(w, list[i]))
            return 1;
    return 0;
}

/* The options before the file name; the index of its first word. */
static int map_options(sl_objtext *t, sl_texmap *m, int opt_kind, int *first, sl_error *err)
{
    static const char *const switches[] = {"-blendu", "-blendv", "-cc"};
    static const char *const one[] = {"-bm", "-boost", "-texres"};
    static const char *const words[] = {"-imfchan", "-type"};
    int i;
    for (i = 1; i < t->ntok - 1 && t->tok[i][0] == '-'; i++) {
        const char *o = t->tok[i];
        float v[3];
        int n = 0, on = 0; /* (set by the calls; -O3 cannot tell) */
        if (!strcmp(o, "-s") || !strcmp(o, "-o")) {
            int s = o[1] == 's';
            if (option_numbers(t, &i, 3, v, &n, err))
                return SL_FAIL;
            m->scale[0] = s ? v[0] : m->scale[0];
            m->scale[1] = s ? (n > 1 ? v[1] : 1.0f) : m->scale[1];
            m->offset[0] = s ? m->offset[0] : v[0];
            m->offset[1] = s ? m->offset[1] : (n > 1 ? v[1] : 0.0f);
        } else if (!strcmp(o, "-clamp")) {
            if (option_switch(t, &i, &on, err))
                return SL_FAIL;
            m->clamp = on;
        } else if (in(o, switches, 3)) {
            if (option_switch(t, &i, &on, err))
                return SL_FAIL;
            sl_objtext_skip(t, opt_kind, o);
        } else if (in(o, one, 3) || !strcmp(o, "-mm") || !strcmp(o, "-t")) {
            if (option_numbers(t, &i, !strcmp(o, "-t") ? 3 : !strcmp(o, "-mm") ? 2 : 1, v, &n, err))
                return SL_FAIL;
            sl_objtext_skip(t, opt_kind, o);
        } else if (in(o, words, 2)) {
            if (i + 1 >= t->ntok - 1)
                return sl_objtext_fail(t, err, "%s %s takes a word", t->tok[0], o);
            i++;
            sl_objtext_skip(t, opt_kind, o);
        } else {
            return sl_objtext_fail(t, err, "%s: unknown option '%.40s' (-s, -o and -clamp are "
                                   "read; -blendu -blendv -cc -bm -boost -mm -t -texres "
                                   "-imfchan -type skipped)", t->tok[0], o);
        }
    }
    *first = i;
    return SL_OK;
}

/* 1 when the file starts as a PNG or a binary PPM does (an empty or
 * unreadable file too: the loader then says what is wrong with it). */
static int readable_format(const char *path)
{
    static const unsigned char png_sig[4] = {0x89, 'P', 'N', 'G'};
    unsigned char head[4];
    FILE *f = fopen(path, "rb");
    size_t n;
    if (!f)
        return 1;
    n = fread(head, 1, sizeof head, f);
    fclose(f);
    if (n < 2)
        return 1;
    return (head[0] == 'P' && head[1] == '6') || (n == 4 && memcmp(head, png_sig, 4) == 0);
}

/* The texture of the file at path, from the list or loaded into it. */
static int texture_for(sl_objtext *t, const char *path, sl_tex_list *l, const sl_texture **out,
                       sl_error *err)
{
    sl_texture *tex;
    sl_error e;
    int i;
    for (i = 0; i < l->n; i++)
        if (!strcmp(l->name[i], path)) {
            *out = l->tex[i];
            return SL_OK;
        }
    if (l->n >= SL_MAX_TEXTURES)
        return sl_objtext_fail(t, err, "more than %d texture files", SL_MAX_TEXTURES);
    {
        int cap = l->cap, cap2 = l->cap;
        sl_texture **p = sl_grow(l->tex, &cap, l->n + 1, 8, SL_MAX_TEXTURES, sizeof *p);
        char **q;
        if (p)
            l->tex = p;
        q = p ? sl_grow(l->name, &cap2, l->n + 1, 8, SL_MAX_TEXTURES, sizeof *q) : NULL;
        if (!q)
            return sl_objtext_fail(t, err, "out of memory");
        l->name = q;
        l->cap = cap < cap2 ? cap : cap2;
    }
    sl_error_clear(&e);
    if (sl_texture_load(path, &tex, &e) != SL_OK)
        return sl_objtext_fail(t, err, "%s: %s: %s", t->tok[0], path, e.msg);
    l->name[l->n] = malloc(strlen(path) + 1);
    if (!l->name[l->n]) {
        free(tex);
        return sl_objtext_fail(t, err, "out of memory");
    }
    strcpy(l->name[l->n], path);
    l->tex[l->n++] = tex;
    *out = tex;
    return SL_OK;
}

int sl_mtl_map(sl_objtext *t, sl_texmap *map, sl_tex_list *l, sl_warnings *warn, int opt_kind,
               sl_error *err)
{
    char path[4096];
    const char *slash = strrchr(t->path, '/');
    size_t dir = slash ? (size_t)(slash - t->path + 1) : 0, n;
    sl_texmap m = sl_texmap_of(NULL);
    struct stat st;
    int first = 1, i;
    if (t->ntok < 2)
        return sl_objtext_fail(t, err, "%s takes a file name", t->tok[0]);
    if (map_options(t, &m, opt_kind, &first, err))
        return SL_FAIL;
    if (first >= t->ntok || t->tok[first][0] == '-')
        return sl_objtext_fail(t, err, "%s takes a file name after its options", t->tok[0]);
    n = t->tok[first][0] == '/' ? 0 : dir;
    memcpy(path, t->path, n);
    for (i = first; i < t->ntok; i++) { /* the words joined by single spaces */
        size_t len = strlen(t->tok[i]);
        if (n + len + 2 > sizeof path)
            return sl_objtext_fail(t, err, "%s: path too long", t->tok[0]);
        if (i > first)
            path[n++] = ' ';
        memcpy(path + n, t->tok[i], len);
        n += len;
    }
    path[n] = 0;
    if (stat(path, &st) != 0 && strchr(path + (t->tok[first][0] == '/' ? 0 : dir), '\\')) {
        char *c; /* a Windows exporter's folders */
        for (c = path + (t->tok[first][0] == '/' ? 0 : dir); *c; c++)
            *c = *c == '\\' ? '/' : *c;
    }
    if (stat(path, &st) != 0 && strrchr(path, '/') && strrchr(path, '/') + 1 != path + dir) {
        char tried[4096]; /* the last part of the name, beside the MTL */
        const char *base = strrchr(path, '/') + 1;
        if (dir + strlen(base) + 1 <= sizeof tried) {
            memcpy(tried, t->path, dir);
            strcpy(tried + dir, base);
            if (stat(tried, &st) == 0)
                strcpy(path, tried);
        }
    }
    if (stat(path, &st) != 0) { /* legal, and common: drawn untextured */
        sl_warnings_add(warn, t->path, t->line, "%s: cannot open '%.200s': %s; the material is "
                        "drawn without it", t->tok[0], path, strerror(errno));
        *map = m;
        return SL_OK;
    }
    if (!S_ISREG(st.st_mode)) /* a folder, a FIFO, a device: read once or never */
        return sl_objtext_fail(t, err, "%s: '%.200s' is not a regular file", t->tok[0], path);
    if (!readable_format(path)) {
        sl_warnings_add(warn, t->path, t->line, "%s: '%.200s' is not a PNG or binary PPM image "
                        "(the formats scanlit reads); the material is drawn without it",
                        t->tok[0], path);
        *map = m;
        return SL_OK;
    }
    if (texture_for(t, path, l, &m.tex, err))
        return SL_FAIL;
    *map = m;
    return SL_OK;
}
