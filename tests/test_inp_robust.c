/* The .inp reader never crashes, hangs or half-succeeds on damaged input: every prefix of
 * tests/data/inp/all_keywords.inp, the deck with any one line deleted, and the deck with
 * single characters overwritten by ',', '*', 'x' or '9' either read (status 0) or fail with
 * FH_EXIT_BADINPUT and a message that begins "FILE:LINE:". (Run under SAN=1 this also
 * proves the paths are free of memory errors.) */
#include "testlib.h"
#include "fem/reader/fem_inp.h"
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

static const char *deck_path = "tests/data/inp/all_keywords.inp";

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) { free(s); s = NULL; }
    if (s) s[n] = '\0';
    fclose(f);
    return s;
}

/* "path:123:" at the start of msg, path any of the deck's folder. */
static int located(const char *msg)
{
    if (strncmp(msg, "tests/data/inp/", 15)) return 0;
    const char *c = strstr(msg, ".inp:");
    if (!c || !isdigit((unsigned char)c[5])) return 0;
    c += 5;
    while (isdigit((unsigned char)*c)) c++;
    return *c == ':';
}

typedef struct tally { int runs, ok, bad, wrong; char first_wrong[2300]; } tally;

static void try_text(tally *t, const char *text)
{
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(text, deck_path, NULL, &m, &err);
    t->runs++;
    if (rc == 0 && m) t->ok++;
    else if (rc == FH_EXIT_BADINPUT && !m && located(err.msg)) t->bad++;
    else {
        if (!t->wrong) snprintf(t->first_wrong, sizeof t->first_wrong, "rc %d: %s", rc, err.msg);
        t->wrong++;
    }
    fem_model_free(m);
}

int main(void)
{
    test_plan(4);
    char *deck = slurp(deck_path);
    test_check(deck != NULL, "robust_deck_found", "%s", deck_path);
    if (!deck) return test_summary();
    size_t n = strlen(deck);
    char *buf = malloc(n + 1);
    tally pre = { 0 }, del = { 0 }, mut = { 0 };
    for (size_t i = 0; i <= n; i++)                  /* every prefix ending at a line end */
        if (i == n || deck[i] == '\n') { memcpy(buf, deck, i); buf[i] = '\0'; try_text(&pre, buf); }
    for (size_t a = 0; a < n;) {                     /* delete one line */
        size_t b = a;
        while (b < n && deck[b] != '\n') b++;
        if (b < n) b++;
        memcpy(buf, deck, a);
        memcpy(buf + a, deck + b, n - b + 1);
        try_text(&del, buf);
        a = b;
    }
    static const char junk[] = ",*x9";
    for (size_t i = 0; i < n; i++) {                 /* overwrite one character */
        if (deck[i] == '\n') continue;
        for (int j = 0; junk[j]; j++) {
            memcpy(buf, deck, n + 1);
            if (buf[i] == junk[j]) continue;
            buf[i] = junk[j];
            try_text(&mut, buf);
        }
    }
    test_check(pre.wrong == 0 && pre.ok >= 1, "robust_every_prefix_reads_or_fails_located",
               "%d runs, %d read, %d errors; %s", pre.runs, pre.ok, pre.bad, pre.first_wrong);
    test_check(del.wrong == 0 && del.bad > 0, "robust_any_line_deleted", "%d runs, %d read, %d errors; %s",
               del.runs, del.ok, del.bad, del.first_wrong);
    test_check(mut.wrong == 0 && mut.bad > mut.runs / 4, "robust_character_overwritten", "%d runs, %d read, %d errors; %s",
               mut.runs, mut.ok, mut.bad, mut.first_wrong);
    free(buf);
    free(deck);
    return test_summary();
}
