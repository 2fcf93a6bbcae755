/* The output folder filled at once (outdir.h). */
#define _XOPEN_SOURCE 700
#include "util/outdir.h"
#include "util/interrupt.h"
#include "util/outfile.h"
#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st; (void)flag; (void)ftw;
    remove(path);
    return 0;
}

static void remove_tree(const char *path) { nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS); }

/* PARENT and NAME of the output folder (a trailing slash ignored) */
static void split(const char *final, char *parent, size_t np, char *name, size_t nn)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", final);
    size_t len = strlen(buf);
    while (len > 1 && buf[len - 1] == '/') buf[--len] = 0;
    fh_path_dir(parent, np, buf);
    const char *slash = strrchr(buf, '/');
    snprintf(name, nn, "%s", slash ? slash + 1 : buf);
}

/* work folders of runs that were killed: .NAME.partial-PID whose process is gone */
static void remove_stale(const char *parent, const char *name)
{
    DIR *dir = opendir(parent);
    if (!dir) return;
    char prefix[600];
    snprintf(prefix, sizeof prefix, ".%s.partial-", name);
    size_t lp = strlen(prefix);
    struct dirent *e;
    while ((e = readdir(dir))) {
        if (strncmp(e->d_name, prefix, lp)) continue;
        char *end;
        long pid = strtol(e->d_name + lp, &end, 10);
        if (*end || pid <= 0 || (kill((pid_t)pid, 0) == 0 || errno == EPERM)) continue;
        char path[4800];
        snprintf(path, sizeof path, "%s/%s", parent, e->d_name);
        remove_tree(path);
    }
    closedir(dir);
}

int fh_outdir_begin(fh_outdir *d, const char *final, fh_error *err)
{
    char parent[4096], name[512];
    d->cleanup_slot = -1;
    d->work[0] = 0;
    if (strlen(final) >= sizeof d->final) return fh_fail(err, FH_EXIT_BADINPUT, "%s: output path too long", final);
    snprintf(d->final, sizeof d->final, "%s", final);
    split(final, parent, sizeof parent, name, sizeof name);
    if (fh_mkdir_p(parent, err)) return FH_EXIT_FAILED;
    struct stat st;
    if (stat(final, &st) == 0 && !S_ISDIR(st.st_mode))
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: exists and is not a folder", final);
    remove_stale(parent, name);
    snprintf(d->work, sizeof d->work, "%s/.%s.partial-%ld", parent, name, (long)getpid());
    remove_tree(d->work);   /* our own pid: a leftover of a process that had it before */
    if (mkdir(d->work, 0755) != 0) {
        int e = errno;
        d->work[0] = 0;
        return fh_fail(err, FH_EXIT_FAILED, "%s: cannot create a work folder beside it: %s", final, strerror(e));
    }
    d->cleanup_slot = fh_cleanup_add(d->work, 1);
    return 0;
}

/* Moves the entries of src into dst (created), sub-folders recursively; at the top level
 * summary.json goes last, so that it describes a folder whose other files are in place. */
static int move_tree(const char *src, const char *dst, int top, fh_error *err)
{
    if (mkdir(dst, 0755) != 0 && errno != EEXIST)
        return fh_fail(err, FH_EXIT_FAILED, "%s: cannot create directory: %s", dst, strerror(errno));
    DIR *dir = opendir(src);
    if (!dir) return fh_fail(err, FH_EXIT_FAILED, "%s: cannot read: %s", src, strerror(errno));
    int rc = 0, have_summary = 0;
    struct dirent *e;
    while (!rc && (e = readdir(dir))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (top && !strcmp(e->d_name, "summary.json")) { have_summary = 1; continue; }
        char a[4800], b[4800];
        snprintf(a, sizeof a, "%s/%s", src, e->d_name);
        snprintf(b, sizeof b, "%s/%s", dst, e->d_name);
        struct stat st;
        if (lstat(a, &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
            struct stat sb;
            if (lstat(b, &sb) == 0 && !S_ISDIR(sb.st_mode)) remove(b);
            rc = move_tree(a, b, 0, err);
        } else if (rename(a, b) != 0) {
            rc = fh_fail(err, FH_EXIT_FAILED, "%s: cannot move into place: %s", b, strerror(errno));
        }
    }
    closedir(dir);
    if (!rc && have_summary) {
        char a[4800], b[4800];
        snprintf(a, sizeof a, "%s/summary.json", src);
        snprintf(b, sizeof b, "%s/summary.json", dst);
        if (rename(a, b) != 0) rc = fh_fail(err, FH_EXIT_FAILED, "%s: cannot move into place: %s", b, strerror(errno));
    }
    return rc;
}

int fh_outdir_commit(fh_outdir *d, fh_error *err)
{
    if (!d->work[0]) return fh_fail(err, FH_EXIT_FAILED, "%s: no work folder to commit", d->final);
    int rc = move_tree(d->work, d->final, 1, err);
    if (!rc) fh_outdir_abort(d);   /* what is left is empty folders */
    return rc;
}

void fh_outdir_abort(fh_outdir *d)
{
    if (d->work[0]) remove_tree(d->work);
    fh_cleanup_forget(d->cleanup_slot);
    d->cleanup_slot = -1;
    d->work[0] = 0;
}
