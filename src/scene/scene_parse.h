/* scene_parse.h — the scene parser's state and argument readers (internal).
 *
 * scene_parse.c reads the scene file line by line, splits each line into
 * tokens and hands the statement to its handler in scene_stmt.c.  A handler
 * reads its arguments from tok[pos] on with the readers below; each reader
 * advances pos past what it read and returns SL_OK, or SL_FAIL with the
 * error set (naming the file and the line) through sl_parser_fail.  The
 * parser fills a scene of its own (s), which owns what is added to it.
 */
#ifndef SCANLIT_SCENE_PARSE_H
#define SCANLIT_SCENE_PARSE_H

#include <stddef.h>
#include "scanlit/scene.h"

#define SL_SCENE_MAX_LINE 4096              /* characters, without the line break */
#define SL_SCENE_MAX_TOKENS (SL_SCENE_MAX_LINE / 2 + 1)
#define SL_SCENE_MATERIAL_UNSET (-2)        /* object without `material`: "default" */

typedef struct sl_parser {
    sl_scene *s;
    const char *file;                 /* names the scene in messages */
    char dir[512];                    /* folder of the scene file, with its '/' */
    int line;
    char buf[SL_SCENE_MAX_LINE + 1];
    char *tok[SL_SCENE_MAX_TOKENS];
    int ntok, pos;
    int cap_materials, cap_objects;
    float tess_error;                 /* E of the last `auto:E` sl_parser_tess read, 0 for `auto` */
    sl_error *err;
} sl_parser;

/* sl_error_set with the scene file and the current line; returns SL_FAIL. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int sl_parser_fail(sl_parser *p, const char *fmt, ...);

/* The next word (advancing past it), or NULL at the end of the line. */
const char *sl_parser_take(sl_parser *p);

/* `what` names the statement or option in messages. */
int sl_parser_num(sl_parser *p, const char *what, float *out);
int sl_parser_nums(sl_parser *p, const char *what, float *v, int n);
int sl_parser_vec3(sl_parser *p, const char *what, sl_vec3 *out);
/* A colour or coefficient: three numbers, each >= 0. */
int sl_parser_color(sl_parser *p, const char *what, sl_vec3 *out);
/* One number (used for all three) or three, each > 0 (positive) or >= 0. */
int sl_parser_one_or_three(sl_parser *p, const char *what, int positive, sl_vec3 *out);
/* A whole number in lo..hi. */
int sl_parser_whole(sl_parser *p, const char *what, long lo, long hi, int *out);
/* `N` (1..SL_MAX_TESS), `auto` (0) or `auto:E` (0, with E, a positive
 * number up to 255, in p->tess_error). */
int sl_parser_tess(sl_parser *p, int *out);
/* The index of names[] (two or three words; names[2] may be NULL) equal
 * to the next word. */
int sl_parser_choice(sl_parser *p, const char *what, const char *const names[3], int *out);
/* The index of the scene's material named by the next word. */
int sl_parser_material(sl_parser *p, const char *what, int *out);
/* A file named in the scene, resolved against the scene's folder into
 * out[size]; it must be readable.  `what` says what it is in the message. */
int sl_parser_file(sl_parser *p, const char *what, char *out, size_t size);
/* Adds a copy of *m to the scene; its name must be new. */
int sl_parser_add_material(sl_parser *p, const sl_material *m);

/* scene_stmt.c: the handler of the statement `keyword`, or NULL when there
 * is none.  A handler reads the statement's arguments from tok[1] on. */
typedef int sl_statement_fn(sl_parser *p);
sl_statement_fn *sl_statement_find(const char *keyword);

#endif
