/* A small streaming JSON writer. Output is pretty-printed, keys in the order written.
 * Non-finite numbers are never written: json_num() of a NaN or Inf writes null and marks
 * the writer, so a caller can refuse to publish a document with a NaN in it. */
#ifndef FH_JSON_H
#define FH_JSON_H
#include <stdio.h>

typedef struct json_writer {
    FILE *f;
    int depth;
    int need_comma[64];
    int after_key;
    int nonfinite;      /* count of NaN/Inf values met (written as null) */
    char last_key[64];  /* the key written last, and the key of the first non-finite value, */
    char first_nonfinite_key[64];   /* so that a refusal can say which figure it was */
} json_writer;

void json_init(json_writer *w, FILE *f);
void json_begin_object(json_writer *w);
void json_end_object(json_writer *w);
void json_begin_array(json_writer *w);
void json_end_array(json_writer *w);
void json_key(json_writer *w, const char *key);
void json_num(json_writer *w, double v);
void json_int(json_writer *w, long long v);
void json_str(json_writer *w, const char *s);
void json_bool(json_writer *w, int b);
void json_null(json_writer *w);
/* Shorthands: a key and its value. */
void json_kv_num(json_writer *w, const char *key, double v);
void json_kv_int(json_writer *w, const char *key, long long v);
void json_kv_str(json_writer *w, const char *key, const char *s);
void json_kv_bool(json_writer *w, const char *key, int b);
/* A figure that may legitimately be undefined (a main frequency when the band holds no
 * peak): null when not finite, without marking the writer. */
void json_kv_num_or_null(json_writer *w, const char *key, double v);
void json_kv_num_array(json_writer *w, const char *key, const double *v, int n);
/* Ends the document with a newline. */
void json_finish(json_writer *w);
#endif
