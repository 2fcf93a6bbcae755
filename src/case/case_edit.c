/* Setting numbers in a hand-written case file without disturbing the rest (see
 * case_edit.h). The TOML reader gives the byte span of every value, so the edit is a
 * list of splices on the original text: values replaced where they stand, missing keys
 * inserted after the table's last value. Nothing is re-serialised, so what is not edited
 * is kept byte for byte. */
#define _XOPEN_SOURCE 700   /* realpath */
#include "case/case_edit.h"
#include "case/case.h"
#include "case/toml.h"
#include "util/outfile.h"
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- a growable string ---- */

typedef struct sbuf { char *s; size_t n, cap; int oom; } sbuf;

static void sb_add(sbuf *b, const char *s, size_t n)
{
    if (b->oom) return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->n + n + 1) cap *= 2;
        char *ns = realloc(b->s, cap);
        if (!ns) { b->oom = 1; return; }
        b->s = ns; b->cap = cap;
    }
    memcpy(b->s + b->n, s, n);
    b->n += n;
    b->s[b->n] = '\0';
}

static void sb_str(sbuf *b, const char *s) { sb_add(b, s, strlen(s)); }

/* A key or table name as TOML writes it: bare when it can be, else quoted. */
static void sb_key(sbuf *b, const char *key)
{
    if (toml_key_is_bare(key)) { sb_str(b, key); return; }
    sb_str(b, "\"");
    for (const char *c = key; *c; c++) {
        if (*c == '"' || *c == '\\') sb_str(b, "\\");
        sb_add(b, c, 1);
    }
    sb_str(b, "\"");
}

/* "   # note" with control characters (a newline in a model's name) made harmless. */
static void sb_note(sbuf *b, const char *note)
{
    if (!note || !note[0]) return;
    sb_str(b, "   # ");
    for (const char *c = note; *c; c++) sb_add(b, (unsigned char)*c < 0x20 || *c == 0x7f ? "?" : c, 1);
}

/* The shortest of %.15g..%.17g that reads back as exactly x. */
static void fmt_number(double x, char *buf, size_t n)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, NULL) == x) return;
    }
}

/* ---- the edit on text ---- */

typedef struct splice { size_t start, end; sbuf with; } splice;

static int by_start(const void *a, const void *b)
{
    const splice *x = a, *y = b;
    return x->start < y->start ? -1 : x->start > y->start;
}

/* The offset just past the end of the line holding offset at (the text's end if none). */
static size_t line_end(const char *text, size_t len, size_t at)
{
    const char *nl = memchr(text + at, '\n', len - at);
    return nl ? (size_t)(nl - text) + 1 : len;
}

/* The end of the last value of t written in t's own section (its direct values and
 * those of tables dotted keys made inside it); 0 when there is none. */
static size_t last_value_end(const toml_value *t)
{
    size_t end = 0;
    for (int i = 0; i < t->n; i++) {
        const toml_value *v = t->items[i];
        size_t e = v->type != TOML_TABLE ? v->end : v->defined == TOML_BY_DOTTED ? last_value_end(v) : 0;
        if (e > end) end = e;
    }
    return end;
}

/* Replaces the value v by num, and the note after it (see FH_CASE_NOTE_MARK). */
static void replace_value(splice *sp, const char *text, const toml_value *v, const char *num, const char *note)
{
    size_t p = v->end;
    while (text[p] == ' ' || text[p] == '\t') p++;
    sp->start = v->start;
    sp->end = v->end;
    sb_str(&sp->with, num);
    if (!note || !note[0]) return;
    if (text[p] == '#') {
        size_t q = p + 1;
        while (text[q] == ' ') q++;
        if (strncmp(text + q, FH_CASE_NOTE_MARK, strlen(FH_CASE_NOTE_MARK))) return;   /* the user's comment */
        while (text[p] && text[p] != '\n' && text[p] != '\r') p++;
    } else if (text[p] && text[p] != '\n' && text[p] != '\r') {
        return;
    }
    sp->end = p;
    sb_note(&sp->with, note);
}

/* The new keys' lines and where they go: after the table's last value, or, when the file
 * has no such table, at the end under a new [table] header. */
static void insert_keys(splice *sp, const char *text, size_t len, const toml_value *t, const char *table,
                        const sbuf *lines, const char *nl)
{
    int ends_nl = len == 0 || text[len - 1] == '\n';
    if (t && t->defined != TOML_IMPLICIT) {
        size_t after = last_value_end(t);
        sp->start = line_end(text, len, after ? after : t->end);
        if (sp->start == len && !ends_nl) sb_str(&sp->with, nl);
    } else {
        sp->start = len;
        if (!ends_nl) sb_str(&sp->with, nl);
        if (len) sb_str(&sp->with, nl);
        sb_str(&sp->with, "[");
        sb_key(&sp->with, table);
        sb_str(&sp->with, "]");
        sb_str(&sp->with, nl);
    }
    sp->end = sp->start;
    sb_add(&sp->with, lines->s, lines->n);
}

/* The edited text must parse and hold exactly the values set. */
static int check_edit(const char *name, const char *out, const char *table, const char *const *keys,
                      const double *vals, int n, fh_error *err)
{
    toml_doc *d;
    if (toml_parse_string(name, out, &d, err)) {
        fh_error_prefix(err, "%s: the edit would not parse (nothing written): ", name);
        return FH_EXIT_FAILED;
    }
    int rc = 0;
    const toml_value *t = toml_get(d->root, table);
    for (int i = 0; i < n && !rc; i++) {
        const toml_value *v = toml_get(t, keys[i]);
        if (!toml_is_number(v) || toml_number(v) != vals[i])
            rc = fh_fail(err, FH_EXIT_FAILED, "%s: the edit did not set %s.%s (nothing written)", name, table, keys[i]);
    }
    toml_free(d);
    return rc;
}

static int build(const char *name, const char *text, const toml_doc *d, const char *table, const char *const *keys,
                 const double *vals, int n, const char *note, sbuf *out, fh_error *err)
{
    size_t len = strlen(text);
    const char *nl = strstr(text, "\r\n") ? "\r\n" : "\n";
    const toml_value *t = toml_get(d->root, table);
    if (t && t->type != TOML_TABLE)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s:%d:%d: '%s' is a value, not the table [%s]", name, t->key_line,
                       t->key_col, table, table);
    splice *sp = calloc((size_t)n + 1, sizeof *sp);
    if (!sp) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int ns = 0, rc = 0;
    sbuf lines = { 0 };
    for (int i = 0; i < n && !rc; i++) {
        char num[40];
        if (!isfinite(vals[i])) { rc = fh_fail(err, FH_EXIT_FAILED, "%s.%s: the value is not finite", table, keys[i]); break; }
        fmt_number(vals[i], num, sizeof num);
        const toml_value *v = toml_get(t, keys[i]);
        if (v && v->type == TOML_TABLE)
            rc = fh_fail(err, FH_EXIT_BADINPUT, "%s:%d:%d: '%s.%s' is a table, not a number", name, v->key_line,
                         v->key_col, table, keys[i]);
        else if (v)
            replace_value(&sp[ns++], text, v, num, note);
        else {
            if (t && t->defined == TOML_BY_DOTTED) { sb_key(&lines, table); sb_str(&lines, "."); }
            sb_key(&lines, keys[i]);
            sb_str(&lines, " = ");
            sb_str(&lines, num);
            sb_note(&lines, note);
            sb_str(&lines, nl);
        }
    }
    if (!rc && lines.n) insert_keys(&sp[ns++], text, len, t, table, &lines, nl);
    qsort(sp, (size_t)ns, sizeof *sp, by_start);   /* the insertion sits after every value it follows */
    size_t at = 0;
    for (int k = 0; k < ns && !rc; k++) {
        sb_add(out, text + at, sp[k].start - at);
        sb_add(out, sp[k].with.s ? sp[k].with.s : "", sp[k].with.n);
        at = sp[k].end;
    }
    if (!rc) sb_add(out, text + at, len - at);
    int oom = lines.oom || out->oom;
    for (int k = 0; k < ns; k++) { oom |= sp[k].with.oom; free(sp[k].with.s); }
    free(sp);
    free(lines.s);
    if (!rc && oom) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    return rc;
}

int fh_case_edit_text(const char *name, const char *text, const char *table, const char *const *keys,
                      const double *vals, int n, const char *note, char **out, fh_error *err)
{
    toml_doc *d;
    *out = NULL;
    if (toml_parse_string(name, text, &d, err)) return FH_EXIT_BADINPUT;
    sbuf b = { 0 };
    int rc = build(name, text, d, table, keys, vals, n, note, &b, err);
    toml_free(d);
    if (!rc && !b.s) sb_str(&b, "");
    if (!rc) rc = check_edit(name, b.s, table, keys, vals, n, err);
    if (rc) { free(b.s); return rc; }
    *out = b.s;
    return 0;
}

/* ---- the file ---- */

/* Removes PATH.tmp-XXXXXX files (fh_outfile's temporaries) that killed edits left. */
static void remove_stale_temporaries(const char *path)
{
    char dir[4096], full[8192];
    fh_path_dir(dir, sizeof dir, path);
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    size_t bl = strlen(base);
    DIR *dp = opendir(dir);
    if (!dp) return;
    for (struct dirent *e; (e = readdir(dp));) {
        const char *nm = e->d_name;
        if (strlen(nm) != bl + 11 || strncmp(nm, base, bl) || strncmp(nm + bl, ".tmp-", 5)) continue;
        int ok = 1;
        for (int k = 0; k < 6; k++) ok &= (nm[bl + 5 + k] >= '0' && nm[bl + 5 + k] <= '9') ||
                                          (nm[bl + 5 + k] >= 'a' && nm[bl + 5 + k] <= 'z') ||
                                          (nm[bl + 5 + k] >= 'A' && nm[bl + 5 + k] <= 'Z');
        struct stat st;
        fh_path_join(full, sizeof full, slash ? dir : NULL, nm);
        if (ok && lstat(full, &st) == 0 && S_ISREG(st.st_mode)) unlink(full);
    }
    closedir(dp);
}

/* The file to edit (a symbolic link followed) and whether it exists; refuses a path
 * that exists but is no regular file, or cannot be looked at. */
static int find_target(const char *path, char *target, size_t n, struct stat *st, int *exists, fh_error *err)
{
    *exists = 0;
    snprintf(target, n, "%s", path);
    if (lstat(path, st) != 0) {
        if (errno != ENOENT)
            return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot read: %s (the case is left as it was)", path, strerror(errno));
        char dir[4096];
        struct stat ds;
        fh_path_dir(dir, sizeof dir, path);
        if (stat(dir, &ds) != 0 || !S_ISDIR(ds.st_mode))
            return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot create: the folder %s does not exist", path, dir);
        return 0;
    }
    if (S_ISLNK(st->st_mode)) {
        char real[PATH_MAX];
        if (!realpath(path, real) || stat(real, st) != 0)
            return fh_fail(err, FH_EXIT_BADINPUT, "%s: a symbolic link that cannot be followed: %s (left as it was)",
                           path, strerror(errno));
        snprintf(target, n, "%s", real);
    }
    if (S_ISDIR(st->st_mode))
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot read: it is a folder, not a case file (left as it was)", path);
    if (!S_ISREG(st->st_mode))
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot read: not a regular file (left as it was)", path);
    *exists = 1;
    return 0;
}

/* Replaces the temporary's name in a message by the case's, so errors name the file the
 * user knows. */
static void name_case_in(fh_error *err, const char *tmp, const char *path)
{
    char *at = strstr(err->msg, tmp);
    if (!at) return;
    sbuf b = { 0 };
    sb_add(&b, err->msg, (size_t)(at - err->msg));
    sb_str(&b, path);
    sb_str(&b, at + strlen(tmp));
    if (b.s) snprintf(err->msg, sizeof err->msg, "%.*s", (int)sizeof err->msg - 1, b.s);
    free(b.s);
}

/* Writes text to the temporary, flushes it to disk, reads it back and loads it as a
 * case, then gives it the old file's mode and owner; any fault leaves the temporary to
 * the caller to abort. */
static int write_and_check(fh_outfile *o, const char *path, const char *text, const struct stat *old, fh_error *err)
{
    size_t len = strlen(text);
    if (fwrite(text, 1, len, o->f) != len || fflush(o->f) != 0 || fsync(fileno(o->f)) != 0)
        return fh_fail(err, FH_EXIT_FAILED, "%s: cannot write %s: %s (the case is left as it was)", path, o->tmp,
                       strerror(errno));
    char *back;
    size_t blen;
    if (toml_read_file(o->tmp, &back, &blen, err)) return FH_EXIT_FAILED;
    int same = blen == len && !memcmp(back, text, len);
    free(back);
    if (!same) return fh_fail(err, FH_EXIT_FAILED, "%s: %s does not read back as written (the case is left as it was)",
                              path, o->tmp);
    fh_case c;
    if (fh_case_load(o->tmp, &c, err)) {
        name_case_in(err, o->tmp, path);
        fh_error_prefix(err, "%s: not written, the edited case would not load: ", path);
        return FH_EXIT_BADINPUT;
    }
    /* the case's mode and owner, set last so that the checks above can read it back */
    if (old) {
        if (fchmod(fileno(o->f), old->st_mode & 07777) != 0) { /* keeps 0644 */ }
        if (fchown(fileno(o->f), old->st_uid, old->st_gid) != 0) { /* not ours to give away */ }
    }
    return 0;
}

/* The file is still the one read (same inode, size and time), so no edit made
 * meanwhile is lost by the rename. */
static int unchanged(const char *target, int existed, const struct stat *old)
{
    struct stat now;
    if (lstat(target, &now) != 0) return !existed && errno == ENOENT;
    return existed && now.st_ino == old->st_ino && now.st_dev == old->st_dev && now.st_size == old->st_size &&
           now.st_mtim.tv_sec == old->st_mtim.tv_sec && now.st_mtim.tv_nsec == old->st_mtim.tv_nsec;
}

int fh_case_set_numbers(const char *path, const char *table, const char *const *keys, const double *vals, int n,
                        const char *note, fh_error *err)
{
    char target[PATH_MAX + 1];
    struct stat st;
    int exists, rc;
    char *text = NULL, *out = NULL;
    size_t len = 0;
    if ((rc = find_target(path, target, sizeof target, &st, &exists, err))) return rc;
    if (exists && toml_read_file(target, &text, &len, err)) {
        fh_error_prefix(err, "%s: cannot read the case (it is left as it was): ", path);
        return FH_EXIT_BADINPUT;
    }
    rc = fh_case_edit_text(path, text ? text : "", table, keys, vals, n, note, &out, err);
    free(text);
    if (rc) {
        size_t l = strlen(err->msg);
        snprintf(err->msg + l, sizeof err->msg - l, " (%s is left as it was)", path);
        return rc;
    }
    remove_stale_temporaries(target);
    fh_outfile o;
    if ((rc = fh_outfile_open_replacing(&o, target, err))) { free(out); return rc; }
    rc = write_and_check(&o, path, out, exists ? &st : NULL, err);
    free(out);
    if (!rc && !unchanged(target, exists, &st))
        rc = fh_fail(err, FH_EXIT_FAILED, "%s: changed by someone else while being edited; left as it is", path);
    if (rc) { fh_outfile_abort(&o); return rc; }
    if ((rc = fh_outfile_commit(&o, err))) return rc;
    char dir[4096];
    int dfd = open(fh_path_dir(dir, sizeof dir, target), O_RDONLY);
    if (dfd >= 0) { fsync(dfd); close(dfd); }     /* the rename itself on disk */
    return 0;
}
