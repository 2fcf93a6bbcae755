/* The strict TOML reader (see toml.h): a hand-written recursive-descent parser over the
 * whole text in memory, tracking line, column and byte offset, building a tree of
 * toml_value. */
#include "util/outfile.h"
#include "case/toml.h"
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct parser {
    const char *name;
    const char *s;      /* the text */
    size_t pos, len;
    int line, col;
    fh_error *err;
    int failed;
    const char *key;    /* full name of the key whose value is being read, for messages */
} parser;

static int perr(parser *p, int line, int col, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int perr(parser *p, int line, int col, const char *fmt, ...)
{
    char msg[1500];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (!p->failed) fh_fail(p->err, FH_EXIT_BADINPUT, "%s:%d:%d: %s", p->name, line, col, msg);
    p->failed = 1;
    return -1;
}

static int peek(const parser *p) { return p->pos < p->len ? (unsigned char)p->s[p->pos] : -1; }
static int peek2(const parser *p) { return p->pos + 1 < p->len ? (unsigned char)p->s[p->pos + 1] : -1; }

static void advance(parser *p)
{
    if (p->pos >= p->len) return;
    if (p->s[p->pos] == '\n') { p->line++; p->col = 1; }
    else p->col++;
    p->pos++;
}

static void skip_ws(parser *p)
{
    while (peek(p) == ' ' || peek(p) == '\t') advance(p);
}

static void skip_comment(parser *p)
{
    if (peek(p) == '#')
        while (peek(p) != -1 && peek(p) != '\n') advance(p);
}

/* Whitespace, comments and newlines (inside arrays). */
static void skip_ws_nl(parser *p)
{
    for (;;) {
        skip_ws(p);
        skip_comment(p);
        if (peek(p) == '\n' || peek(p) == '\r') advance(p);
        else break;
    }
}

/* After a key/value or a [header]: only a comment may follow on the line. */
static int end_of_line(parser *p)
{
    skip_ws(p);
    skip_comment(p);
    if (peek(p) == '\r' && peek2(p) == '\n') advance(p);
    if (peek(p) == -1) return 0;
    if (peek(p) != '\n') return perr(p, p->line, p->col, "expected the end of the line, found '%c'", peek(p));
    advance(p);
    return 0;
}

/* ---- the tree ---- */

static toml_value *new_value(toml_type t, int line, int col)
{
    toml_value *v = calloc(1, sizeof *v);
    if (v) { v->type = t; v->line = line; v->col = col; }
    return v;
}

static void free_value(toml_value *v)
{
    if (!v) return;
    for (int i = 0; i < v->n; i++) free_value(v->items[i]);
    free(v->items);
    free(v->key);
    free(v->s);
    free(v);
}

static int add_item(toml_value *parent, toml_value *v)
{
    if (parent->n == parent->cap) {
        int cap = parent->cap ? 2 * parent->cap : 8;
        toml_value **n = realloc(parent->items, (size_t)cap * sizeof *n);
        if (!n) return -1;
        parent->items = n;
        parent->cap = cap;
    }
    parent->items[parent->n++] = v;
    return 0;
}

const toml_value *toml_get(const toml_value *table, const char *key)
{
    if (!table || table->type != TOML_TABLE) return NULL;
    for (int i = 0; i < table->n; i++)
        if (table->items[i]->key && !strcmp(table->items[i]->key, key)) return table->items[i];
    return NULL;
}

const char *toml_type_name(toml_type t)
{
    switch (t) {
    case TOML_TABLE: return "a table";
    case TOML_ARRAY: return "an array";
    case TOML_STRING: return "a string";
    case TOML_INT: return "an integer";
    case TOML_FLOAT: return "a float";
    case TOML_BOOL: return "a boolean";
    }
    return "?";
}

int toml_key_is_bare(const char *key)
{
    if (!key[0]) return 0;
    for (const char *c = key; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '_' && *c != '-') return 0;
    return 1;
}

/* Appends one key part to buf (quoted when it is not bare). */
static void append_part(char *buf, size_t n, const char *key)
{
    size_t l = strlen(buf);
    if (l && l + 1 < n) { buf[l++] = '.'; buf[l] = '\0'; }
    if (toml_key_is_bare(key)) { snprintf(buf + l, n - l, "%s", key); return; }
    if (l + 1 < n) buf[l++] = '"';
    for (const char *c = key; *c && l + 2 < n; c++) {
        if (*c == '"' || *c == '\\') buf[l++] = '\\';
        buf[l++] = *c;
    }
    if (l + 1 < n) buf[l++] = '"';
    buf[l < n ? l : n - 1] = '\0';
}

const char *toml_full_name(const toml_value *v, char *buf, size_t n)
{
    const toml_value *chain[64];
    int depth = 0;
    for (const toml_value *x = v; x && x->key && depth < 64; x = x->parent) chain[depth++] = x;
    buf[0] = '\0';
    while (depth > 0) append_part(buf, n, chain[--depth]->key);
    return buf;
}

/* The full name key would have in table t. */
static const char *name_in(const toml_value *t, const char *key, char *buf, size_t n)
{
    toml_full_name(t, buf, n);
    append_part(buf, n, key);
    return buf;
}

int toml_is_number(const toml_value *v) { return v && (v->type == TOML_INT || v->type == TOML_FLOAT); }
double toml_number(const toml_value *v)
{
    if (!v) return 0;
    return v->type == TOML_INT ? (double)v->i : v->type == TOML_FLOAT ? v->f : 0;
}

/* ---- keys ---- */

static int is_bare(int c) { return c != -1 && (isalnum(c) || c == '_' || c == '-'); }

static int parse_string_body(parser *p, char **out);

/* One key part (bare or quoted) into a malloc'd string. */
static int parse_key_part(parser *p, char **out)
{
    int c = peek(p);
    if (c == '"' || c == '\'') return parse_string_body(p, out);
    if (!is_bare(c)) {
        if (c == -1 || c == '\n') return perr(p, p->line, p->col, "expected a key");
        return perr(p, p->line, p->col, "expected a key, found '%c'", c);
    }
    size_t start = p->pos;
    while (is_bare(peek(p))) advance(p);
    size_t n = p->pos - start;
    *out = malloc(n + 1);
    if (!*out) return perr(p, p->line, p->col, "out of memory");
    memcpy(*out, p->s + start, n);
    (*out)[n] = '\0';
    return 0;
}

/* ---- values ---- */

static int hexval(int c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

static int put_utf8(char *buf, size_t *n, unsigned long cp)
{
    if (cp < 0x80) buf[(*n)++] = (char)cp;
    else if (cp < 0x800) { buf[(*n)++] = (char)(0xC0 | (cp >> 6)); buf[(*n)++] = (char)(0x80 | (cp & 0x3F)); }
    else if (cp < 0x10000) {
        buf[(*n)++] = (char)(0xE0 | (cp >> 12)); buf[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        buf[(*n)++] = (char)(0x80 | (cp & 0x3F));
    } else if (cp < 0x110000) {
        buf[(*n)++] = (char)(0xF0 | (cp >> 18)); buf[(*n)++] = (char)(0x80 | ((cp >> 12) & 0x3F));
        buf[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F)); buf[(*n)++] = (char)(0x80 | (cp & 0x3F));
    } else return -1;
    return 0;
}

/* A basic "..." (with escapes) or literal '...' string, on one line. */
static int parse_string_body(parser *p, char **out)
{
    int q = peek(p), line = p->line, col = p->col;
    if (peek2(p) == q && p->pos + 2 < p->len && p->s[p->pos + 2] == q)
        return perr(p, line, col, "multi-line strings are not supported in case files");
    advance(p);
    size_t cap = 64, n = 0;
    char *buf = malloc(cap);
    if (!buf) return perr(p, line, col, "out of memory");
    for (;;) {
        int c = peek(p);
        if (n + 8 >= cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) { free(buf); return perr(p, line, col, "out of memory"); }
            buf = nb;
        }
        if (c == -1 || c == '\n') { free(buf); return perr(p, line, col, "unterminated string"); }
        if (c == q) { advance(p); break; }
        if (c < 0x20 && c != '\t') { free(buf); return perr(p, p->line, p->col, "control character in a string"); }
        if (c == '\\' && q == '"') {
            int el = p->line, ec = p->col;
            advance(p);
            int e = peek(p);
            advance(p);
            switch (e) {
            case 'b': buf[n++] = '\b'; break;
            case 't': buf[n++] = '\t'; break;
            case 'n': buf[n++] = '\n'; break;
            case 'f': buf[n++] = '\f'; break;
            case 'r': buf[n++] = '\r'; break;
            case '"': buf[n++] = '"'; break;
            case '\\': buf[n++] = '\\'; break;
            case 'u': case 'U': {
                int digits = e == 'u' ? 4 : 8;
                unsigned long cp = 0;
                for (int k = 0; k < digits; k++) {
                    int h = hexval(peek(p));
                    if (h < 0) { free(buf); return perr(p, el, ec, "bad \\%c escape", e); }
                    cp = cp * 16 + (unsigned long)h;
                    advance(p);
                }
                if ((cp >= 0xD800 && cp <= 0xDFFF) || put_utf8(buf, &n, cp)) {
                    free(buf);
                    return perr(p, el, ec, "bad unicode escape");
                }
                break;
            }
            default: free(buf); return perr(p, el, ec, "unknown escape sequence '\\%c'", e > 0 ? e : '?');
            }
            continue;
        }
        buf[n++] = (char)c;
        advance(p);
    }
    buf[n] = '\0';
    *out = buf;
    return 0;
}

/* Copies the number's text as written: signs, letters, digits, '.', '_'. */
static int number_text(parser *p, char *buf, size_t cap, int line, int col)
{
    size_t n = 0;
    while (peek(p) != -1 && (isalnum(peek(p)) || strchr("+-._", peek(p)))) {
        if (n + 1 >= cap) return perr(p, line, col, "number too long");
        buf[n++] = (char)peek(p);
        advance(p);
    }
    buf[n] = '\0';
    return 0;
}

static int is_digit_of(int c, int base)
{
    if (base == 16) return isxdigit(c);
    return c >= '0' && c < '0' + (base < 10 ? base : 10);
}

/* Copies text into out without the '_' separators, each of which must sit between two
 * digits of base. Returns the offset of the first fault (a misplaced '_' or, unless
 * keep_others, a character that is no digit of base), or -1 when all is well. */
static long strip_separators(const char *text, int base, char *out, size_t cap, int keep_others)
{
    size_t n = 0;
    for (size_t k = 0; text[k]; k++) {
        int c = (unsigned char)text[k];
        if (c == '_') {
            if (k == 0 || !is_digit_of((unsigned char)text[k - 1], base) || !is_digit_of((unsigned char)text[k + 1], base))
                return (long)k;
            continue;
        }
        if (!is_digit_of(c, base) && !keep_others) return (long)k;
        if (n + 1 < cap) out[n++] = (char)c;
    }
    out[n] = '\0';
    return -1;
}

/* 0x, 0o, 0b integers (TOML 1.0): no sign, at least one digit of the base after the
 * prefix, '_' only between two digits; they must fit a signed 64-bit integer. */
static int parse_based(parser *p, toml_value *v, const char *buf, int line, int col)
{
    int base = buf[1] == 'x' ? 16 : buf[1] == 'o' ? 8 : 2;
    const char *what = base == 16 ? "hexadecimal" : base == 8 ? "octal" : "binary";
    char clean[128];
    if (!buf[2]) return perr(p, line, col, "'%s': no digits after the prefix", buf);
    long bad = strip_separators(buf + 2, base, clean, sizeof clean, 0);
    if (bad >= 0 && buf[2 + bad] == '_') return perr(p, line, col + 2 + (int)bad, "misplaced '_' in a number");
    if (bad >= 0) return perr(p, line, col, "'%s' is not a valid %s integer ('%c' is not one of its digits)", buf, what, buf[2 + bad]);
    errno = 0;
    long long x = strtoll(clean, NULL, base);
    if (errno == ERANGE) return perr(p, line, col, "'%s' does not fit a 64-bit integer", buf);
    v->type = TOML_INT; v->i = x;
    return 0;
}

/* Integers: [+-]digits, no leading zeros; 0x/0o/0b (parse_based). Floats: need digits
 * both sides of '.', an optional exponent; inf and nan. '_' only between two digits. */
static int parse_number(parser *p, toml_value *v)
{
    char raw[128], buf[128];
    int line = p->line, col = p->col;
    if (number_text(p, raw, sizeof raw, line, col)) return -1;
    const char *b = raw + (raw[0] == '+' || raw[0] == '-');
    if (!strcmp(b, "inf") || !strcmp(b, "nan")) {
        v->type = TOML_FLOAT;
        v->f = b[0] == 'i' ? (raw[0] == '-' ? -INFINITY : INFINITY) : NAN;
        return 0;
    }
    if (b[0] == '0' && (b[1] == 'x' || b[1] == 'o' || b[1] == 'b')) {
        if (b != raw) return perr(p, line, col, "a sign is not allowed on '%s'", raw);
        return parse_based(p, v, raw, line, col);
    }
    long bad = strip_separators(raw, 10, buf, sizeof buf, 1);
    if (bad >= 0) return perr(p, line, col + (int)bad, "misplaced '_' in a number");
    b = buf + (buf[0] == '+' || buf[0] == '-');
    int is_float = strpbrk(b, ".eE") != NULL;
    const char *q = b;
    if (!isdigit((unsigned char)*q)) return perr(p, line, col, "'%s' is not a valid number", raw);
    if (q[0] == '0' && isdigit((unsigned char)q[1])) return perr(p, line, col, "leading zeros are not allowed in '%s'", raw);
    while (isdigit((unsigned char)*q)) q++;
    if (*q == '.') {
        q++;
        if (!isdigit((unsigned char)*q)) return perr(p, line, col, "'%s': a '.' needs digits on both sides", raw);
        while (isdigit((unsigned char)*q)) q++;
    }
    if (*q == 'e' || *q == 'E') {
        q++;
        if (*q == '+' || *q == '-') q++;
        if (!isdigit((unsigned char)*q)) return perr(p, line, col, "'%s': the exponent has no digits", raw);
        while (isdigit((unsigned char)*q)) q++;
    }
    if (*q) return perr(p, line, col, "'%s' is not a valid number", raw);
    errno = 0;
    if (is_float) {
        v->type = TOML_FLOAT;
        v->f = strtod(buf, NULL);
        if (errno == ERANGE && isinf(v->f)) return perr(p, line, col, "'%s' is out of range", raw);
    } else {
        v->type = TOML_INT;
        v->i = strtoll(buf, NULL, 10);
        if (errno == ERANGE) return perr(p, line, col, "'%s' does not fit a 64-bit integer", raw);
    }
    return 0;
}

/* Offset of the first byte after n digits at pos, or 0 if they are not all digits. */
static size_t digits_at(const parser *p, size_t pos, int n)
{
    for (int k = 0; k < n; k++, pos++)
        if (pos >= p->len || !isdigit((unsigned char)p->s[pos])) return 0;
    return pos;
}

/* A date (1979-05-27, also with a time) or a time of day (07:32:00) starts here. */
static int date_ahead(const parser *p)
{
    size_t q = digits_at(p, p->pos, 4);
    if (q && q < p->len && p->s[q] == '-' && (q = digits_at(p, q + 1, 2)) && q < p->len && p->s[q] == '-'
        && digits_at(p, q + 1, 2))
        return 1;
    q = digits_at(p, p->pos, 2);
    return q && q < p->len && p->s[q] == ':' && digits_at(p, q + 1, 2);
}

/* TOML dates and times are not part of the case-file subset: say so, naming the key. */
static int reject_date(parser *p, int line, int col)
{
    size_t q = p->pos;
    while (q < p->len && q - p->pos < 40 && (isalnum((unsigned char)p->s[q]) || strchr(":.+-", p->s[q]))) q++;
    return perr(p, line, col, "%s%s%.*s: dates and times are not supported in case files (write a number or a string)",
                p->key ? p->key : "", p->key ? " = " : "", (int)(q - p->pos), p->s + p->pos);
}

static int parse_value(parser *p, toml_value **out, int depth);

static int parse_array(parser *p, toml_value *v, int depth)
{
    advance(p);   /* [ */
    for (;;) {
        skip_ws_nl(p);
        if (peek(p) == ']') { advance(p); return 0; }
        if (peek(p) == -1) return perr(p, v->line, v->col, "unterminated array");
        toml_value *item;
        if (parse_value(p, &item, depth + 1)) return -1;
        if (add_item(v, item)) { free_value(item); return perr(p, p->line, p->col, "out of memory"); }
        item->parent = v;
        skip_ws_nl(p);
        if (peek(p) == ',') { advance(p); continue; }
        if (peek(p) == ']') { advance(p); return 0; }
        if (peek(p) == -1) return perr(p, v->line, v->col, "unterminated array");
        return perr(p, p->line, p->col, "expected ',' or ']' in the array, found '%c'", peek(p));
    }
}

static int parse_value(parser *p, toml_value **out, int depth)
{
    int line = p->line, col = p->col, c = peek(p);
    *out = NULL;
    if (depth > 32) return perr(p, line, col, "arrays nested too deeply");
    toml_value *v = new_value(TOML_STRING, line, col);
    if (!v) return perr(p, line, col, "out of memory");
    v->start = p->pos;
    int rc = 0;
    if (c == -1 || c == '\n' || c == '\r' || c == '#') {
        rc = perr(p, line, col, "missing value");
    } else if (c == '"' || c == '\'') {
        rc = parse_string_body(p, &v->s);
    } else if (c == '[') {
        v->type = TOML_ARRAY;
        rc = parse_array(p, v, depth);
    } else if (c == '{') {
        rc = perr(p, line, col, "inline tables are not supported in case files; use a [table]");
    } else if (!strncmp(p->s + p->pos, "true", 4) && !is_bare(p->pos + 4 < p->len ? (unsigned char)p->s[p->pos + 4] : -1)) {
        v->type = TOML_BOOL; v->i = 1;
        for (int k = 0; k < 4; k++) advance(p);
    } else if (!strncmp(p->s + p->pos, "false", 5) && !is_bare(p->pos + 5 < p->len ? (unsigned char)p->s[p->pos + 5] : -1)) {
        v->type = TOML_BOOL; v->i = 0;
        for (int k = 0; k < 5; k++) advance(p);
    } else if (isdigit(c) && date_ahead(p)) {
        rc = reject_date(p, line, col);
    } else if (isdigit(c) || c == '+' || c == '-' || c == 'i' || c == 'n') {
        rc = parse_number(p, v);
    } else {
        rc = perr(p, line, col, "expected a value (string, number, boolean or array), found '%c'", c);
    }
    if (rc) { free_value(v); return -1; }
    v->end = p->pos;
    *out = v;
    return 0;
}

/* ---- tables and key/value lines ---- */

/* Finds or creates the sub-table name in t (a new one is TOML_IMPLICIT). */
static toml_value *subtable(parser *p, toml_value *t, const char *name, int line, int col)
{
    const toml_value *found = toml_get(t, name);
    if (found) {
        if (found->type != TOML_TABLE) {
            char full[512];
            perr(p, line, col, "'%s' is already a value (line %d), not a table", name_in(t, name, full, sizeof full),
                 found->key_line);
            return NULL;
        }
        return (toml_value *)found;
    }
    toml_value *n = new_value(TOML_TABLE, line, col);
    if (!n || !(n->key = strdup(name)) || add_item(t, n)) {
        free_value(n);
        perr(p, line, col, "out of memory");
        return NULL;
    }
    n->key_line = line; n->key_col = col;
    n->parent = t;
    return n;
}

static int parse_header(parser *p, toml_value *root, toml_value **cur)
{
    int line = p->line, col = p->col;
    size_t start = p->pos;
    advance(p);   /* [ */
    if (peek(p) == '[') return perr(p, line, col, "arrays of tables ([[...]]) are not supported in case files");
    toml_value *t = root;
    for (;;) {
        skip_ws(p);
        int kl = p->line, kc = p->col;
        char *part;
        if (parse_key_part(p, &part)) return -1;
        t = subtable(p, t, part, kl, kc);
        free(part);
        if (!t) return -1;
        skip_ws(p);
        if (peek(p) == '.') { advance(p); continue; }
        if (peek(p) == ']') { advance(p); break; }
        return perr(p, p->line, p->col, "expected ']' to close the table header");
    }
    char full[512];
    if (t->defined == TOML_BY_HEADER)
        return perr(p, line, col, "table [%s] is defined twice (first at line %d)", toml_full_name(t, full, sizeof full), t->line);
    if (t->defined == TOML_BY_DOTTED)
        return perr(p, line, col, "table [%s] is already defined by dotted keys (line %d); a [header] cannot reopen it",
                    toml_full_name(t, full, sizeof full), t->key_line);
    t->defined = TOML_BY_HEADER;
    t->line = line; t->col = col;
    t->start = start; t->end = p->pos;
    *cur = t;
    return end_of_line(p);
}

/* One part of a dotted key a.b.c = 1 before the last: the table it names defined by
 * dotted keys (TOML 1.0: never one that a [header] defined). */
static toml_value *dotted_table(parser *p, toml_value *t, const char *name, int line, int col)
{
    toml_value *d = subtable(p, t, name, line, col);
    if (!d) return NULL;
    if (d->defined == TOML_BY_HEADER) {
        char full[512];
        perr(p, line, col, "table [%s] is defined by its header (line %d); a dotted key cannot add to it",
             toml_full_name(d, full, sizeof full), d->line);
        return NULL;
    }
    d->defined = TOML_BY_DOTTED;
    return d;
}

static int parse_keyval(parser *p, toml_value *cur)
{
    int kl = p->line, kc = p->col;
    char *key, full[512];
    if (parse_key_part(p, &key)) return -1;
    skip_ws(p);
    toml_value *t = cur;
    while (peek(p) == '.') {          /* dotted key: a.b = 1 */
        advance(p);
        skip_ws(p);
        t = dotted_table(p, t, key, kl, kc);
        free(key);
        if (!t) return -1;
        kl = p->line; kc = p->col;
        if (parse_key_part(p, &key)) return -1;
        skip_ws(p);
    }
    name_in(t, key, full, sizeof full);
    const toml_value *old = toml_get(t, key);
    if (old) {
        int r = perr(p, kl, kc, "duplicate key '%s' (first at line %d)", full, old->key_line);
        free(key);
        return r;
    }
    if (peek(p) != '=') {
        int r = perr(p, p->line, p->col, "expected '=' after the key '%s'", key);
        free(key);
        return r;
    }
    advance(p);
    skip_ws(p);
    if (peek(p) == -1 || peek(p) == '\n' || peek(p) == '\r' || peek(p) == '#') {
        int r = perr(p, p->line, p->col, "missing value for the key '%s'", key);
        free(key);
        return r;
    }
    toml_value *v;
    p->key = full;
    int rc = parse_value(p, &v, 0);
    p->key = NULL;
    if (rc) { free(key); return -1; }
    v->key = key;
    v->key_line = kl; v->key_col = kc;
    v->parent = t;
    if (add_item(t, v)) { free_value(v); return perr(p, kl, kc, "out of memory"); }
    return end_of_line(p);
}

/* TOML is UTF-8 by definition. A case saved by an editor in Latin-1 or Windows-1252 (a
 * "\xe9" in a title or comment) would otherwise pass as bytes and reach a report or a
 * JSON file as invalid text; say where the first bad byte is instead. Overlong forms,
 * surrogates and code points above U+10FFFF are refused as the standard asks. */
static int check_utf8(const char *name, const char *text, fh_error *err)
{
    const unsigned char *s = (const unsigned char *)text;
    int line = 1, col = 1;
    for (size_t i = 0; s[i];) {
        unsigned c = s[i];
        int len = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
        unsigned cp = len == 1 ? c : len == 2 ? c & 0x1F : len == 3 ? c & 0x0F : c & 0x07;
        for (int k = 1; k < len; k++) {
            if ((s[i + k] & 0xC0) != 0x80) { len = 0; break; }
            cp = cp << 6 | (s[i + k] & 0x3F);
        }
        static const unsigned min_cp[5] = { 0, 0, 0x80, 0x800, 0x10000 };
        if (!len || cp < min_cp[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
            return fh_fail(err, FH_EXIT_BADINPUT, "%s:%d:%d: the file is not valid UTF-8 (byte 0x%02X); TOML files "
                           "are UTF-8: save it in that encoding", name, line, col, c);
        if (c == '\n') { line++; col = 1; } else col++;
        i += (size_t)len;
    }
    return 0;
}

int toml_parse_string(const char *name, const char *text, toml_doc **out, fh_error *err)
{
    *out = NULL;
    if (check_utf8(name, text, err)) return FH_EXIT_BADINPUT;
    parser p = { name, text, 0, strlen(text), 1, 1, err, 0, NULL };
    toml_doc *d = calloc(1, sizeof *d);
    *out = NULL;
    if (!d || !(d->root = new_value(TOML_TABLE, 1, 1))) {
        free(d);
        return fh_fail(err, FH_EXIT_FAILED, "%s: out of memory", name);
    }
    snprintf(d->name, sizeof d->name, "%s", name);
    toml_value *cur = d->root;
    int rc = 0;
    if (p.len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) p.pos = 3;   /* UTF-8 byte order mark */
    while (!rc) {
        skip_ws_nl(&p);
        int c = peek(&p);
        if (c == -1) break;
        rc = c == '[' ? parse_header(&p, d->root, &cur) : parse_keyval(&p, cur);
    }
    if (rc) { toml_free(d); return FH_EXIT_BADINPUT; }
    *out = d;
    return 0;
}

int toml_read_file(const char *path, char **text, size_t *len, fh_error *err)
{
    *text = NULL;
    fh_input_note(path);   /* no output may be written over it (util/outfile.h) */
    FILE *f = fopen(path, "rb");
    if (!f) return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    int bad = 0;
    errno = 0;
    while (buf) {
        if (n + 1 >= cap) {
            if (cap > (64u << 20)) { free(buf); fclose(f); return fh_fail(err, FH_EXIT_BADINPUT, "%s: file too large", path); }
            char *nb = realloc(buf, cap *= 2);
            if (!nb) { free(buf); buf = NULL; break; }
            buf = nb;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) break;
    }
    if (ferror(f)) bad = errno ? errno : EIO;
    fclose(f);
    if (!buf) return fh_fail(err, FH_EXIT_FAILED, "%s: out of memory", path);
    if (bad) { free(buf); return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot read: %s", path, strerror(bad)); }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        int line = 1;
        for (size_t k = 0; k < n && buf[k]; k++) line += buf[k] == '\n';
        free(buf);
        return fh_fail(err, FH_EXIT_BADINPUT, "%s:%d: a NUL byte in the file", path, line);
    }
    *text = buf;
    *len = n;
    return 0;
}

int toml_parse_file(const char *path, toml_doc **out, fh_error *err)
{
    char *buf;
    size_t n;
    *out = NULL;
    int rc = toml_read_file(path, &buf, &n, err);
    if (rc) return rc;
    rc = toml_parse_string(path, buf, out, err);
    free(buf);
    return rc;
}

void toml_free(toml_doc *doc)
{
    if (!doc) return;
    free_value(doc->root);
    free(doc);
}
