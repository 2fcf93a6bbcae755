/* The TOML reader: every value type with its line:column, and every kind of malformed
 * input rejected with the place named. The expected values are written in the TOML text
 * itself (the TOML spec is the oracle). Also the case layer's override API. */
#include "case/case.h"
#include "case/toml.h"
#include "testlib.h"
#include <math.h>
#include <string.h>

static const char *good =
    "# a comment line\n"
    "title = \"basic \\\"quoted\\\" \\u00e9\"   # trailing comment\n"
    "lit = 'C:\\path'\n"
    "\n"
    "[hoist]\n"
    "m1 = 5_000\n"
    "  c1 = 4.6e6\n"
    "neg = -1.5E-3\n"
    "plus = +7\n"
    "hex = 0xff\n"
    "flag = true\n"
    "off = false\n"
    "big = 1e300\n"
    "\"quoted key\" = 1.0\n"
    "[a.b]\n"
    "arr = [ 1, 2,\n"
    "        3, ]  # multi-line, trailing comma\n"
    "nested = [[1.5, 2], [\"x\"], []]\n"
    "dotted.key = \"d\"\n";

static void test_good(void)
{
    toml_doc *d;
    fh_error err = { 0, "" };
    int rc = toml_parse_string("good.toml", good, &d, &err);
    test_check(rc == 0, "toml_parses_valid_document", "%s", err.msg);
    if (rc) return;
    const toml_value *r = d->root, *h = toml_get(r, "hoist"), *v;
    v = toml_get(r, "title");
    test_check(v && v->type == TOML_STRING && !strcmp(v->s, "basic \"quoted\" \xc3\xa9"), "toml_basic_string_escapes", "%s", v ? v->s : "");
    v = toml_get(r, "lit");
    test_check(v && !strcmp(v->s, "C:\\path"), "toml_literal_string_keeps_backslash", "%s", v ? v->s : "");
    v = toml_get(h, "m1");
    test_check(v && v->type == TOML_INT && v->i == 5000 && v->line == 6 && v->col == 6, "toml_integer_underscore_line_col",
               "line %d col %d", v ? v->line : 0, v ? v->col : 0);
    v = toml_get(h, "c1");
    test_check(v && v->type == TOML_FLOAT && v->f == 4.6e6 && v->key_line == 7 && v->key_col == 3, "toml_float_exponent_key_col",
               "key at %d:%d", v ? v->key_line : 0, v ? v->key_col : 0);
    v = toml_get(h, "neg");
    test_check(v && v->type == TOML_FLOAT && v->f == -1.5e-3, "toml_negative_float", "%s", "");
    v = toml_get(h, "plus");
    test_check(v && v->type == TOML_INT && v->i == 7, "toml_plus_sign", "%s", "");
    v = toml_get(h, "hex");
    test_check(v && v->type == TOML_INT && v->i == 255, "toml_hex_integer", "%s", "");
    v = toml_get(h, "flag");
    test_check(v && v->type == TOML_BOOL && v->i == 1 && toml_get(h, "off")->i == 0, "toml_booleans", "%s", "");
    v = toml_get(h, "quoted key");
    test_check(v && v->type == TOML_FLOAT, "toml_quoted_key", "%s", "");
    const toml_value *ab = toml_get(toml_get(r, "a"), "b");
    v = toml_get(ab, "arr");
    test_check(v && v->type == TOML_ARRAY && v->n == 3 && v->items[2]->i == 3 && v->items[2]->line == 17,
               "toml_multiline_array_trailing_comma", "n %d", v ? v->n : -1);
    v = toml_get(ab, "nested");
    test_check(v && v->n == 3 && v->items[0]->n == 2 && v->items[0]->items[0]->f == 1.5 && v->items[2]->n == 0,
               "toml_nested_arrays", "%s", "");
    v = toml_get(toml_get(ab, "dotted"), "key");
    test_check(v && !strcmp(v->s, "d"), "toml_dotted_key", "%s", "");
    toml_free(d);
}

/* Each bad text must fail with exit code 2 and name the line:column given. */
static void bad(const char *name, const char *text, const char *where, const char *words)
{
    toml_doc *d = NULL;
    fh_error err = { 0, "" };
    int rc = toml_parse_string("bad.toml", text, &d, &err);
    int ok = rc == FH_EXIT_BADINPUT && d == NULL && strstr(err.msg, where) && strstr(err.msg, words);
    test_check(ok, name, "rc %d: %s", rc, err.msg);
    toml_free(d);
}

static void test_bad(void)
{
    bad("toml_error_unterminated_string", "a = \"abc\n", "bad.toml:1:5:", "unterminated string");
    bad("toml_error_missing_value", "[x]\n\nkey =   \n", "bad.toml:3:9:", "missing value for the key 'key'");
    bad("toml_error_missing_equals", "key 5\n", "bad.toml:1:5:", "expected '='");
    bad("toml_error_duplicate_key", "a = 1\nb = 2\na = 3\n", "bad.toml:3:1:", "duplicate key 'a'");
    bad("toml_error_table_twice", "[t]\na = 1\n[t]\n", "bad.toml:3:1:", "defined twice");
    bad("toml_error_leading_zero", "a = 007\n", "bad.toml:1:5:", "leading zeros");
    bad("toml_error_bad_exponent", "a = 1e\n", "bad.toml:1:5:", "exponent");
    bad("toml_error_dot_without_digits", "a = 1.\n", "bad.toml:1:5:", "digits on both sides");
    bad("toml_error_misplaced_underscore", "a = 1__0\n", "bad.toml:1:6:", "'_'");
    bad("toml_error_garbage_after_value", "a = 1 2\n", "bad.toml:1:7:", "end of the line");
    bad("toml_error_unknown_escape", "a = \"x\\q\"\n", "bad.toml:1:7:", "escape");
    bad("toml_error_inline_table", "a = { b = 1 }\n", "bad.toml:1:5:", "inline tables");
    bad("toml_error_array_of_tables", "[[t]]\n", "bad.toml:1:1:", "arrays of tables");
    bad("toml_error_unterminated_array", "a = [1, 2\n\n", "bad.toml:1:5:", "unterminated array");
    bad("toml_error_array_separator", "a = [1 2]\n", "bad.toml:1:8:", "expected ',' or ']'");
    bad("toml_error_bad_header", "[t\n", "bad.toml:1:3:", "']'");
    bad("toml_error_bad_word", "a = yes\n", "bad.toml:1:5:", "expected a value");
    bad("toml_error_value_then_table", "a = 1\n[a]\n", "bad.toml:2:2:", "already a value");
    bad("toml_error_huge_integer", "a = 99999999999999999999\n", "bad.toml:1:5:", "64-bit");
}

static void test_override(void)
{
    fh_case c;
    fh_error err = { 0, "" };
    fh_case_defaults(&c);
    snprintf(c.path, sizeof c.path, "x.toml");
    int rc = fh_case_override(&c, "drive.torque_nm=5000", &err);
    test_check(rc == 0 && c.drive.torque_nm == 5000, "case_override_sets_torque", "%s", err.msg);
    rc = fh_case_override(&c, "drive.torque_factor=3", &err);
    test_close("case_override_torque_factor_replaces_torque", c.drive.torque_nm, 3 * c.hoist.m2 * c.hoist.g * c.hoist.R3 / c.hoist.i_w, 1e-14);
    rc = fh_case_override(&c, "hoist.m2=2000", &err);
    test_close("case_override_m2_rederives_torque", c.drive.torque_nm, 3 * 2000 * c.hoist.g * c.hoist.R3 / c.hoist.i_w, 1e-14);
    rc = fh_case_override(&c, "startup.mode=\"tensioned\"", &err);
    test_check(rc == 0 && c.startup.mode == LUMPED_START_TENSIONED, "case_override_enum", "%s", err.msg);
    rc = fh_case_override(&c, "hoist.zeta=1.5", &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "hoist.zeta") && strstr(err.msg, "out of range"),
               "case_override_range_error", "%s", err.msg);
    rc = fh_case_override(&c, "drive.torqe_nm=1", &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "did you mean 'torque_nm'"), "case_override_typo_suggestion", "%s", err.msg);
    rc = fh_case_override(&c, "hoist.m1=\"heavy\"", &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "expected a number, found a string"), "case_override_type_error", "%s", err.msg);
    rc = fh_case_override(&c, "m1=5", &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "TABLE.KEY=VALUE"), "case_override_syntax_error", "%s", err.msg);
    rc = fh_case_override(&c, "structure.nev=12", &err);
    test_check(rc == 0 && c.structure.nev == 12, "case_override_structure_nev", "%s", err.msg);
}

/* Every prefix of a document, and every single-byte corruption of it, either parses or
 * fails cleanly with exit code 2 and a message naming the file (run under ASan by
 * `make test SAN=1`: no crash, no leak, no read past the end). */
static void test_robust(void)
{
    static const char corrupt[] = { '"', '\'', '[', ']', '=', '#', '\n', '.', ',', 'e', '_', '\\', '{', 0x7f };
    size_t n = strlen(good);
    char buf[2048];
    int bad_prefix = 0, bad_corrupt = 0, parsed = 0, rejected = 0;
    for (size_t len = 0; len <= n && len < sizeof buf; len++) {
        for (size_t k = 0; k <= sizeof corrupt; k++) {
            memcpy(buf, good, len);
            buf[len] = '\0';
            if (k < sizeof corrupt && len > 0) buf[len / 2] = corrupt[k];
            toml_doc *d = NULL;
            fh_error err = { 0, "" };
            int rc = toml_parse_string("cut.toml", buf, &d, &err);
            if (rc == 0 && d) parsed++;
            else if (rc == FH_EXIT_BADINPUT && !d && !strncmp(err.msg, "cut.toml:", 9)) rejected++;
            else if (k == sizeof corrupt) bad_prefix++;
            else bad_corrupt++;
            toml_free(d);
            if (k < sizeof corrupt && len == 0) break;
        }
    }
    test_check(bad_prefix == 0 && bad_corrupt == 0 && parsed > 0 && rejected > 0, "toml_prefixes_and_corruptions_fail_cleanly",
               "%d parsed, %d rejected, %d + %d bad", parsed, rejected, bad_prefix, bad_corrupt);
}

int main(void)
{
    test_plan(42);
    test_good();
    test_bad();
    test_robust();
    test_override();
    return test_summary();
}
