/* The JSON reader (util/json_read.h) on documents whose values are known by hand: nesting,
 * numbers in every form RFC 8259 allows, escapes (\u with a surrogate pair: U+1F600 is
 * F0 9F 98 80 in UTF-8), keys in order; malformed documents are refused with the line and
 * column of the fault; and a document written by the project's own JSON writer reads back
 * to the values written. */
#include "testlib.h"
#include "util/json.h"
#include "util/json_read.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static jv *parse(const char *s, fh_error *err) { jv *v = NULL; jv_parse(s, strlen(s), "doc", &v, err); return v; }

static void check_refused(const char *text, const char *where, const char *name)
{
    fh_error err = { 0, "" };
    jv *v = parse(text, &err);
    test_check(!v && err.code == FH_EXIT_BADINPUT && strstr(err.msg, where), name, "msg '%s', want '%s'", err.msg, where);
    jv_free(v);
}

int main(void)
{
    test_plan(17);
    fh_error err = { 0, "" };
    const char *doc = "{ \"a\": {\"b\": [1, -2.5e3, 0.125, true, false, null]},\n"
                      "  \"s\": \"x\\\"y\\\\z\\n\\u00e9\\ud83d\\ude00\", \"z\": -0, \"k2\": 3, \"k1\": 4 }";
    jv *v = parse(doc, &err);
    test_check(v && v->type == JV_OBJ && v->n == 5, "object with 5 members", "%s", err.msg);
    const jv *b = jv_path(v, "a.b");
    test_check(b && b->type == JV_ARR && b->n == 6, "a.b is an array of 6", " ");
    test_check(jv_number(jv_at(b, 0), 0) == 1 && jv_number(jv_at(b, 1), 0) == -2500 && jv_number(jv_at(b, 2), 0) == 0.125,
               "numbers 1, -2.5e3, 0.125", " ");
    test_check(jv_at(b, 3)->type == JV_BOOL && jv_at(b, 3)->num == 1 && jv_at(b, 4)->num == 0 && jv_at(b, 5)->type == JV_NULL,
               "true, false, null", " ");
    const char *s = jv_string(jv_get(v, "s"), "");
    test_check(!strcmp(s, "x\"y\\z\n\xc3\xa9\xf0\x9f\x98\x80"), "escapes and a surrogate pair decoded", "'%s'", s);
    test_check(v->n == 5 && !strcmp(v->keys[3], "k2") && !strcmp(v->keys[4], "k1"), "keys kept in file order", " ");
    test_check(jv_path(v, "a.c") == NULL && jv_number(jv_path(v, "a.b.x"), 7) == 7 && jv_at(b, 6) == NULL,
               "missing members are NULL, defaults used", " ");
    jv_free(v);

    check_refused("{\"a\": 1,\n  \"b\" 2}", "doc:2:7:", "missing ':' at line 2 column 7");
    check_refused("[1, 2", "doc:1:6:", "unterminated array");
    check_refused("{\"a\": 01}", "leading zero", "leading zero refused");
    check_refused("[1] x", "text after", "text after the document refused");
    check_refused("\"\\ud800\"", "surrogate", "lone surrogate refused");
    check_refused("[\"a\tb\"]", "control character", "raw tab in a string refused");
    char deep[600];
    memset(deep, '[', 300); deep[300] = '\0';
    check_refused(deep, "nested too deeply", "nesting limit");

    /* the writer's output reads back */
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    json_writer w;
    json_init(&w, mem);
    json_begin_object(&w);
    double arr[3] = { 3.7530856864270152, -1e-300, 6.02214076e23 };
    json_kv_num_array(&w, "f", arr, 3);
    json_kv_str(&w, "path", "a \"quoted\"\\path\n");
    json_end_object(&w);
    json_finish(&w);
    fclose(mem);
    v = NULL;
    int rc = jv_parse(buf, len, "mem", &v, &err);
    const jv *f = jv_get(v, "f");
    test_check(!rc && jv_number(jv_at(f, 0), 0) == arr[0] && jv_number(jv_at(f, 1), 0) == arr[1]
               && jv_number(jv_at(f, 2), 0) == arr[2], "numbers round-trip exactly", "%s", err.msg);
    test_check(!strcmp(jv_string(jv_get(v, "path"), ""), "a \"quoted\"\\path\n"), "a string round-trips", " ");
    jv_free(v);
    free(buf);
    rc = jv_parse_file("tests/data/does/not/exist.json", &v, &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "does/not/exist.json"), "a missing file names itself", "%s", err.msg);
    return test_summary();
}
