/* Streaming JSON writer (see json.h). Numbers use %.17g so that a value read back is
 * the value computed; strings are escaped per RFC 8259. */
#include "util/json.h"
#include <math.h>

void json_init(json_writer *w, FILE *f)
{
    w->f = f; w->depth = 0; w->after_key = 0; w->nonfinite = 0;
    w->last_key[0] = w->first_nonfinite_key[0] = 0;
    for (int i = 0; i < 64; i++) w->need_comma[i] = 0;
}

static void indent(json_writer *w)
{
    fputc('\n', w->f);
    for (int i = 0; i < w->depth; i++) fputs("  ", w->f);
}

/* Called before any value or key: writes the comma and newline it needs. */
static void before_item(json_writer *w)
{
    if (w->after_key) { w->after_key = 0; return; }
    if (w->depth == 0) return;
    if (w->need_comma[w->depth]) fputc(',', w->f);
    w->need_comma[w->depth] = 1;
    indent(w);
}

static void open(json_writer *w, char c)
{
    before_item(w);
    fputc(c, w->f);
    if (w->depth < 63) w->depth++;
    w->need_comma[w->depth] = 0;
}

static void close(json_writer *w, char c)
{
    int had = w->need_comma[w->depth];
    if (w->depth > 0) w->depth--;
    if (had) indent(w);
    fputc(c, w->f);
}

void json_begin_object(json_writer *w) { open(w, '{'); }
void json_end_object(json_writer *w) { close(w, '}'); }
void json_begin_array(json_writer *w) { open(w, '['); }
void json_end_array(json_writer *w) { close(w, ']'); }

static void write_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (*p < 0x20) fprintf(f, "\\u%04x", *p);
            else fputc(*p, f);
        }
    }
    fputc('"', f);
}

void json_key(json_writer *w, const char *key)
{
    before_item(w);
    write_string(w->f, key);
    fputs(": ", w->f);
    w->after_key = 1;
    snprintf(w->last_key, sizeof w->last_key, "%s", key);
}

static void note_nonfinite(json_writer *w)
{
    if (!w->nonfinite++) snprintf(w->first_nonfinite_key, sizeof w->first_nonfinite_key, "%s", w->last_key);
}

void json_num(json_writer *w, double v)
{
    before_item(w);
    if (!isfinite(v)) { note_nonfinite(w); fputs("null", w->f); return; }
    fprintf(w->f, "%.17g", v);
}

void json_int(json_writer *w, long long v) { before_item(w); fprintf(w->f, "%lld", v); }
void json_str(json_writer *w, const char *s) { before_item(w); write_string(w->f, s ? s : ""); }
void json_bool(json_writer *w, int b) { before_item(w); fputs(b ? "true" : "false", w->f); }
void json_null(json_writer *w) { before_item(w); fputs("null", w->f); }

void json_kv_num(json_writer *w, const char *k, double v) { json_key(w, k); json_num(w, v); }
void json_kv_int(json_writer *w, const char *k, long long v) { json_key(w, k); json_int(w, v); }
void json_kv_str(json_writer *w, const char *k, const char *s) { json_key(w, k); json_str(w, s); }
void json_kv_bool(json_writer *w, const char *k, int b) { json_key(w, k); json_bool(w, b); }

void json_kv_num_or_null(json_writer *w, const char *k, double v)
{
    json_key(w, k);
    if (isfinite(v)) json_num(w, v);
    else json_null(w);
}

void json_kv_num_array(json_writer *w, const char *key, const double *v, int n)
{
    json_key(w, key);
    before_item(w);
    w->after_key = 0;
    fputc('[', w->f);
    for (int i = 0; i < n; i++) {
        if (i) fputs(", ", w->f);
        if (!isfinite(v[i])) { note_nonfinite(w); fputs("null", w->f); }
        else fprintf(w->f, "%.17g", v[i]);
    }
    fputc(']', w->f);
}

void json_finish(json_writer *w) { fputc('\n', w->f); fflush(w->f); }
