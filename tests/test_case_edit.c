/* fh_case_edit_text (case_edit.h): numbers set in a case's table with every other byte
 * kept. Each check gives a text and the exact text expected after the edit, written by
 * hand from the rules in case_edit.h (the oracle); the corners are the ones a splice
 * gets wrong: CRLF lines, a last line without its newline, a byte order mark, a header
 * with no values, a table only implied by [hoist.x], a value spread over lines, values
 * that need 17 digits, notes with control characters, places a number cannot go. */
#include "case/case_edit.h"
#include "case/toml.h"
#include "testlib.h"
#include <stdlib.h>
#include <string.h>

static const char *const K3[3] = { "m1", "c1", "b1" };
static const double V3[3] = { 250, 4e5, 1520 };

/* s with \r and \n shown as such, for a one-line message. */
static const char *shown(const char *s, char *buf, size_t n)
{
    size_t k = 0;
    for (; s && *s && k + 3 < n; s++) {
        if (*s == '\n' || *s == '\r') { buf[k++] = '\\'; buf[k++] = *s == '\n' ? 'n' : 'r'; }
        else buf[k++] = *s;
    }
    buf[k] = '\0';
    return buf;
}

/* Edits text (n of K3/V3, with note) and compares with want. */
static void edit(const char *name, const char *text, int n, const char *note, const char *want)
{
    char *out = NULL;
    fh_error err = { 0, "" };
    int rc = fh_case_edit_text("e.toml", text, "hoist", K3, V3, n, note, &out, &err);
    int ok = rc == 0 && out && !strcmp(out, want);
    char got[512];
    test_check(ok, name, ok ? NULL : "rc %d %s; got [%s]", rc, err.msg, shown(out, got, sizeof got));
    free(out);
}

static void refuse(const char *name, const char *text, const char *words)
{
    char *out = NULL;
    fh_error err = { 0, "" };
    int rc = fh_case_edit_text("e.toml", text, "hoist", K3, V3, 3, "fehybrid t", &out, &err);
    test_check(rc == FH_EXIT_BADINPUT && !out && strstr(err.msg, words), name, "rc %d: %s", rc, err.msg);
    free(out);
}

int main(void)
{
    test_plan(16);
    edit("case_edit_crlf_lines_stay_crlf", "[hoist]\r\nm1 = 1\r\n[drive]\r\n", 2, "fehybrid t",
         "[hoist]\r\nm1 = 250   # fehybrid t\r\nc1 = 400000   # fehybrid t\r\n[drive]\r\n");
    edit("case_edit_last_line_without_newline", "[hoist]\nm1 = 1", 2, "fehybrid t",
         "[hoist]\nm1 = 250   # fehybrid t\nc1 = 400000   # fehybrid t\n");
    edit("case_edit_keeps_byte_order_mark", "\xEF\xBB\xBF[hoist]\nm1 = 1\n", 1, "fehybrid t",
         "\xEF\xBB\xBF[hoist]\nm1 = 250   # fehybrid t\n");
    edit("case_edit_header_without_values", "[hoist] # h\n# about the drive\n[drive]\n", 1, "fehybrid t",
         "[hoist] # h\nm1 = 250   # fehybrid t\n# about the drive\n[drive]\n");
    edit("case_edit_after_last_value_of_section", "[hoist]\nm2 = 1\nx.y = 2 # sub\n\n[drive]\n", 1, NULL,
         "[hoist]\nm2 = 1\nx.y = 2 # sub\nm1 = 250\n\n[drive]\n");
    edit("case_edit_table_only_implied", "[hoist.x]\ny = 1\n", 1, "fehybrid t",
         "[hoist.x]\ny = 1\n\n[hoist]\nm1 = 250   # fehybrid t\n");
    edit("case_edit_value_over_lines", "[hoist]\nm1 = [1,\n  2]   # mine\nc1 = 3\n", 2, "fehybrid t",
         "[hoist]\nm1 = 250   # mine\nc1 = 400000   # fehybrid t\n");
    edit("case_edit_old_note_replaced_user_comment_kept", "[hoist]\nm1 = 1 #fehybrid old\nc1 = 2\t# c1 by hand\n", 2,
         "fehybrid new", "[hoist]\nm1 = 250   # fehybrid new\nc1 = 400000\t# c1 by hand\n");
    edit("case_edit_no_note_value_only", "[hoist]\nm1 = 1   \n", 1, NULL, "[hoist]\nm1 = 250   \n");
    edit("case_edit_note_control_characters", "[hoist]\nm1 = 1\n", 1, "fehybrid a\nb = 1",
         "[hoist]\nm1 = 250   # fehybrid a?b = 1\n");
    edit("case_edit_empty_text", "", 1, NULL, "[hoist]\nm1 = 250\n");

    /* a value that needs 17 digits is written so that it reads back exactly */
    const char *k1[1] = { "m1" };
    double v1[1] = { 0.1 + 0.2 };
    char *out = NULL;
    fh_error err = { 0, "" };
    int rc = fh_case_edit_text("e.toml", "[hoist]\nm1 = 1\n", "hoist", k1, v1, 1, NULL, &out, &err);
    char got[512];
    test_check(rc == 0 && out && !strcmp(out, "[hoist]\nm1 = 0.30000000000000004\n"), "case_edit_shortest_exact_number",
               "%s", out ? shown(out, got, sizeof got) : err.msg);
    free(out);

    refuse("case_edit_refuses_table_as_value", "hoist = 5\n", "e.toml:1:1: 'hoist' is a value, not the table [hoist]");
    refuse("case_edit_refuses_key_as_table", "[hoist]\nm1.x = 1\n", "e.toml:2:1: 'hoist.m1' is a table");
    refuse("case_edit_refuses_unparsable", "[hoist]\nm1 = 0x-5\n", "e.toml:2:6:");

    rc = fh_case_set_numbers("/nonexistent-folder-of-fehybrid/case.toml", "hoist", K3, V3, 3, NULL, &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "does not exist"), "case_edit_missing_folder_refused", "%s", err.msg);
    return test_summary();
}
