/* See json_read.h: a recursive-descent parser over the text, a cursor with line and column. */
#include "util/json_read.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define JV_MAX_DEPTH 256

typedef struct cursor {
    const char *s, *end, *name;
    int line;
    const char *line_start;
    fh_error *err;
} cursor;

static int fail(cursor *c, const char *what)
{
    return fh_fail(c->err, FH_EXIT_BADINPUT, "%s:%d:%d: %s", c->name, c->line, (int)(c->s - c->line_start) + 1, what);
}

static void skip_ws(cursor *c)
{
    while (c->s < c->end && (*c->s == ' ' || *c->s == '\t' || *c->s == '\n' || *c->s == '\r')) {
        if (*c->s == '\n') { c->line++; c->line_start = c->s + 1; }
        c->s++;
    }
}

static jv *jv_new(jv_type t)
{
    jv *v = calloc(1, sizeof *v);
    if (v) v->type = t;
    return v;
}

static int push(jv *v, jv *item, char *key)
{
    if ((v->n & (v->n - 1)) == 0) {     /* grow at powers of two */
        int cap = v->n ? 2 * v->n : 4;
        jv **it = realloc(v->items, sizeof *it * cap);
        if (!it) return -1;
        v->items = it;
        if (v->type == JV_OBJ) {
            char **k = realloc(v->keys, sizeof *k * cap);
            if (!k) return -1;
            v->keys = k;
        }
    }
    v->items[v->n] = item;
    if (v->type == JV_OBJ) v->keys[v->n] = key;
    v->n++;
    return 0;
}

/* Appends the UTF-8 of code point u to buf at *len. */
static void put_utf8(char *buf, size_t *len, unsigned u)
{
    if (u < 0x80) buf[(*len)++] = (char)u;
    else if (u < 0x800) { buf[(*len)++] = (char)(0xC0 | u >> 6); buf[(*len)++] = (char)(0x80 | (u & 63)); }
    else if (u < 0x10000) {
        buf[(*len)++] = (char)(0xE0 | u >> 12); buf[(*len)++] = (char)(0x80 | (u >> 6 & 63));
        buf[(*len)++] = (char)(0x80 | (u & 63));
    } else {
        buf[(*len)++] = (char)(0xF0 | u >> 18); buf[(*len)++] = (char)(0x80 | (u >> 12 & 63));
        buf[(*len)++] = (char)(0x80 | (u >> 6 & 63)); buf[(*len)++] = (char)(0x80 | (u & 63));
    }
}

static int hex4(cursor *c, unsigned *u)
{
    *u = 0;
    for (int i = 0; i < 4; i++, c->s++) {
        if (c->s >= c->end) return fail(c, "unfinished \\u escape");
        char h = *c->s;
        int d = h >= '0' && h <= '9' ? h - '0' : h >= 'a' && h <= 'f' ? h - 'a' + 10 : h >= 'A' && h <= 'F' ? h - 'A' + 10 : -1;
        if (d < 0) return fail(c, "bad hex digit in a \\u escape");
        *u = *u * 16 + (unsigned)d;
    }
    return 0;
}

static int escape_char(cursor *c, char *buf, size_t *len)
{
    static const char from[] = "\"\\/bfnrt", to[] = "\"\\/\b\f\n\r\t";
    char e = *c->s;
    const char *p = e ? strchr(from, e) : NULL;
    if (p) { buf[(*len)++] = to[p - from]; c->s++; return 0; }
    if (e != 'u') return fail(c, "unknown escape in a string");
    c->s++;
    unsigned u, lo;
    if (hex4(c, &u)) return -1;
    if (u >= 0xD800 && u < 0xDC00) {           /* a surrogate pair */
        if (c->end - c->s < 6 || c->s[0] != '\\' || c->s[1] != 'u') return fail(c, "lone high surrogate");
        c->s += 2;
        if (hex4(c, &lo)) return -1;
        if (lo < 0xDC00 || lo > 0xDFFF) return fail(c, "bad low surrogate");
        u = 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00);
    } else if (u >= 0xDC00 && u <= 0xDFFF) return fail(c, "lone low surrogate");
    put_utf8(buf, len, u);
    return 0;
}

/* c->s at the opening quote; *out a new NUL-terminated string. */
static int parse_string(cursor *c, char **out)
{
    c->s++;
    const char *q = c->s;
    while (q < c->end && *q != '"') q += (*q == '\\' && q + 1 < c->end) ? 2 : 1;
    if (q >= c->end) return fail(c, "unterminated string");
    char *buf = malloc((size_t)(q - c->s) + 1);   /* escapes never lengthen the text */
    if (!buf) return fh_fail(c->err, FH_EXIT_FAILED, "out of memory");
    size_t len = 0;
    while (*c->s != '"') {
        unsigned char ch = (unsigned char)*c->s;
        if (ch < 0x20) { free(buf); return fail(c, "control character in a string"); }
        if (ch == '\\') {
            c->s++;
            if (escape_char(c, buf, &len)) { free(buf); return -1; }
        } else { buf[len++] = (char)ch; c->s++; }
    }
    c->s++;
    buf[len] = '\0';
    *out = buf;
    return 0;
}

static int parse_number(cursor *c, jv **out)
{
    const char *p = c->s;
    if (p < c->end && *p == '-') p++;
    if (p >= c->end || !(*p >= '0' && *p <= '9')) return fail(c, "expected a value");
    if (*p == '0' && p + 1 < c->end && p[1] >= '0' && p[1] <= '9') return fail(c, "a number with a leading zero");
    while (p < c->end && ((*p >= '0' && *p <= '9') || *p == '.' || *p == 'e' || *p == 'E' || *p == '+' || *p == '-')) p++;
    char tmp[64];
    if (p - c->s >= (long)sizeof tmp) return fail(c, "number too long");
    memcpy(tmp, c->s, (size_t)(p - c->s));
    tmp[p - c->s] = '\0';
    char *e;
    errno = 0;
    double d = strtod(tmp, &e);
    if (*e || (errno == ERANGE && isinf(d))) return fail(c, "bad number");
    if (!(*out = jv_new(JV_NUM))) return fh_fail(c->err, FH_EXIT_FAILED, "out of memory");
    (*out)->num = d;
    c->s = p;
    return 0;
}

static int parse_value(cursor *c, int depth, jv **out);

static int parse_container(cursor *c, int depth, jv **out)
{
    int obj = *c->s == '{';
    char close = obj ? '}' : ']';
    jv *v = jv_new(obj ? JV_OBJ : JV_ARR);
    if (!v) return fh_fail(c->err, FH_EXIT_FAILED, "out of memory");
    c->s++;
    skip_ws(c);
    if (c->s < c->end && *c->s == close) { c->s++; *out = v; return 0; }
    for (;;) {
        char *key = NULL;
        jv *item = NULL;
        skip_ws(c);
        if (obj) {
            if (c->s >= c->end || *c->s != '"') { jv_free(v); return fail(c, "expected a key in quotes"); }
            if (parse_string(c, &key)) { jv_free(v); return -1; }
            skip_ws(c);
            if (c->s >= c->end || *c->s != ':') { free(key); jv_free(v); return fail(c, "expected ':'"); }
            c->s++;
        }
        if (parse_value(c, depth + 1, &item)) { free(key); jv_free(v); return -1; }
        if (push(v, item, key)) { free(key); jv_free(item); jv_free(v); return fh_fail(c->err, FH_EXIT_FAILED, "out of memory"); }
        skip_ws(c);
        if (c->s < c->end && *c->s == ',') { c->s++; continue; }
        if (c->s < c->end && *c->s == close) { c->s++; *out = v; return 0; }
        jv_free(v);
        return fail(c, obj ? "expected ',' or '}'" : "expected ',' or ']'");
    }
}

static int literal(cursor *c, const char *word, jv_type t, double num, jv **out)
{
    size_t n = strlen(word);
    if ((size_t)(c->end - c->s) < n || memcmp(c->s, word, n)) return fail(c, "expected a value");
    if (!(*out = jv_new(t))) return fh_fail(c->err, FH_EXIT_FAILED, "out of memory");
    (*out)->num = num;
    c->s += n;
    return 0;
}

static int parse_value(cursor *c, int depth, jv **out)
{
    if (depth > JV_MAX_DEPTH) return fail(c, "nested too deeply");
    skip_ws(c);
    if (c->s >= c->end) return fail(c, "unexpected end of the document");
    switch (*c->s) {
    case '{': case '[': return parse_container(c, depth, out);
    case '"': {
        jv *v = jv_new(JV_STR);
        if (!v) return fh_fail(c->err, FH_EXIT_FAILED, "out of memory");
        if (parse_string(c, &v->str)) { free(v); return -1; }
        *out = v;
        return 0;
    }
    case 't': return literal(c, "true", JV_BOOL, 1, out);
    case 'f': return literal(c, "false", JV_BOOL, 0, out);
    case 'n': return literal(c, "null", JV_NULL, 0, out);
    default: return parse_number(c, out);
    }
}

int jv_parse(const char *text, size_t len, const char *name, jv **out, fh_error *err)
{
    cursor c = { text, text + len, name, 1, text, err };
    *out = NULL;
    jv *v = NULL;
    if (parse_value(&c, 0, &v)) return FH_EXIT_BADINPUT;
    skip_ws(&c);
    if (c.s < c.end) { jv_free(v); return fail(&c, "text after the document") ? FH_EXIT_BADINPUT : 0; }
    *out = v;
    return 0;
}

int jv_parse_file(const char *path, jv **out, fh_error *err)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot open: %s", path, strerror(errno));
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    do {
        if (len + 65536 > cap) {
            char *nb = realloc(buf, cap = 2 * cap + 65536);
            if (!nb) { free(buf); fclose(f); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
            buf = nb;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
    } while (got > 0);
    int bad = ferror(f);
    fclose(f);
    int rc = bad ? fh_fail(err, FH_EXIT_BADINPUT, "%s: read error", path) : jv_parse(buf, len, path, out, err);
    free(buf);
    return rc;
}

void jv_free(jv *v)
{
    if (!v) return;
    for (int i = 0; i < v->n; i++) {
        jv_free(v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
    free(v);
}

const jv *jv_get(const jv *v, const char *key)
{
    if (!v || v->type != JV_OBJ) return NULL;
    for (int i = 0; i < v->n; i++) if (!strcmp(v->keys[i], key)) return v->items[i];
    return NULL;
}

const jv *jv_path(const jv *v, const char *path)
{
    char part[256];
    while (v && *path) {
        const char *dot = strchr(path, '.');
        size_t n = dot ? (size_t)(dot - path) : strlen(path);
        if (n >= sizeof part) return NULL;
        memcpy(part, path, n);
        part[n] = '\0';
        v = jv_get(v, part);
        path += n + (dot ? 1 : 0);
    }
    return v;
}

double jv_number(const jv *v, double dflt) { return v && v->type == JV_NUM ? v->num : dflt; }
const char *jv_string(const jv *v, const char *dflt) { return v && v->type == JV_STR ? v->str : dflt; }
const jv *jv_at(const jv *v, int i) { return v && v->type == JV_ARR && i >= 0 && i < v->n ? v->items[i] : NULL; }
