/* A strict reader for the TOML subset case files use: [tables] (dotted names allowed),
 * bare, quoted and dotted keys, basic and literal strings, integers (decimal with sign
 * and _ separators; 0x, 0o, 0b without sign), floats (fraction and/or exponent, inf,
 * nan), booleans, arrays (nested, multi-line, trailing comma), comments. Inline tables,
 * arrays of tables, multi-line strings and dates/times (1979-05-27, 07:32:00,
 * 1979-05-27T07:32:00Z) are rejected with a message saying they are not supported in
 * case files. Tables follow TOML 1.0: none is defined twice, and one defined by dotted
 * keys (a.b = 1 defines [a]) cannot be reopened by a [header], nor a header's table
 * extended by dotted keys from another table. Every value keeps its line:column and its
 * byte span in the text, so the layer above can name the place of every error and an
 * editor can splice a value in place (case_edit.h). Generic: knows nothing of cranes. */
#ifndef FH_TOML_H
#define FH_TOML_H
#include <stddef.h>
#include "util/fh_error.h"

typedef enum { TOML_TABLE, TOML_ARRAY, TOML_STRING, TOML_INT, TOML_FLOAT, TOML_BOOL } toml_type;

/* How a table came to be (TOML 1.0 section "Table"). */
typedef enum {
    TOML_IMPLICIT = 0,          /* only as a part of a longer [a.b] header: may be defined later */
    TOML_BY_HEADER,             /* by its own [header] */
    TOML_BY_DOTTED              /* by a dotted key (a.b = 1 defines a) */
} toml_defined;

typedef struct toml_value toml_value;
struct toml_value {
    toml_type type;
    int line, col;              /* where the value starts (tables: their [header] or first key) */
    char *key;                  /* name within the parent table; NULL for array items and root */
    int key_line, key_col;      /* where the key was written */
    size_t start, end;          /* byte span [start, end) of the value in the text (header
                                 * tables: from '[' to after ']'; other tables: 0, 0) */
    toml_value *parent;         /* the table or array holding it; NULL for the root */
    char *s;                    /* TOML_STRING */
    long long i;                /* TOML_INT, TOML_BOOL (0/1) */
    double f;                   /* TOML_FLOAT */
    toml_value **items;         /* TOML_TABLE members, TOML_ARRAY items, in file order */
    int n, cap;
    toml_defined defined;       /* tables */
};

typedef struct toml_doc {
    char name[4096];            /* file name used in messages */
    toml_value *root;
} toml_doc;

/* Parses text; name is used in messages ("name:line:col: ..."). */
int toml_parse_string(const char *name, const char *text, toml_doc **out, fh_error *err);
int toml_parse_file(const char *path, toml_doc **out, fh_error *err);
/* The whole file into a malloc'd, NUL-terminated buffer (a NUL byte inside, a read
 * error or a file over 64 MiB is FH_EXIT_BADINPUT naming the path). */
int toml_read_file(const char *path, char **text, size_t *len, fh_error *err);
void toml_free(toml_doc *doc);

/* A member of a table, or NULL. */
const toml_value *toml_get(const toml_value *table, const char *key);
/* The number as a double (TOML_INT or TOML_FLOAT); 0 if it is not a number. */
int toml_is_number(const toml_value *v);
double toml_number(const toml_value *v);
const char *toml_type_name(toml_type t);
/* The full dotted name of a table or keyed value ("hoist.m1", "a.\"b c\""); "" for the
 * root. Returns buf. */
const char *toml_full_name(const toml_value *v, char *buf, size_t n);
/* 1 if key can be written without quotes (A-Za-z0-9_-, not empty). */
int toml_key_is_bare(const char *key);
#endif
