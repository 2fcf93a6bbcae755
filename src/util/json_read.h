/* A small JSON reader (RFC 8259) for the documents fehybrid writes itself: `fehybrid
 * report DIR_A DIR_B` reads two summary.json back. The whole document becomes a tree of
 * jv values; a syntax error names file:line:column. Numbers are doubles; strings are
 * UTF-8 (\uXXXX escapes, surrogate pairs included, are decoded); objects keep their keys
 * in file order. Depth is limited (256) so a hostile file cannot exhaust the stack. */
#ifndef FH_JSON_READ_H
#define FH_JSON_READ_H
#include <stddef.h>
#include "util/fh_error.h"

typedef enum { JV_NULL, JV_BOOL, JV_NUM, JV_STR, JV_ARR, JV_OBJ } jv_type;

typedef struct jv {
    jv_type type;
    double num;                 /* JV_NUM; JV_BOOL: 0 or 1 */
    char *str;                  /* JV_STR */
    int n;                      /* JV_ARR, JV_OBJ: number of items */
    struct jv **items;          /* the values */
    char **keys;                /* JV_OBJ: the keys, n of them */
} jv;

/* Parses text (len bytes; need not be NUL-terminated); name is used in messages. */
int jv_parse(const char *text, size_t len, const char *name, jv **out, fh_error *err);
int jv_parse_file(const char *path, jv **out, fh_error *err);
void jv_free(jv *v);
/* The member key of an object (NULL when v is no object or has no such key). */
const jv *jv_get(const jv *v, const char *key);
/* A member by a dotted path, "lumped.en13001.phi2" (NULL when any step is missing). */
const jv *jv_path(const jv *v, const char *path);
/* v's number, or dflt when v is NULL or no number. */
double jv_number(const jv *v, double dflt);
/* v's string, or dflt. */
const char *jv_string(const jv *v, const char *dflt);
/* Item i of an array (NULL out of range or no array). */
const jv *jv_at(const jv *v, int i);
#endif
