/* Atomic output files and small path helpers (see outfile.h). */
#include "util/outfile.h"
#include "util/interrupt.h"
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_INPUTS 64
static struct { dev_t dev; ino_t ino; } inputs[MAX_INPUTS];
static int ninputs;

void fh_input_note(const char *path)
{
    struct stat st;
    if (ninputs >= MAX_INPUTS || stat(path, &st) != 0 || !S_ISREG(st.st_mode)) return;
    for (int i = 0; i < ninputs; i++)
        if (inputs[i].dev == st.st_dev && inputs[i].ino == st.st_ino) return;
    inputs[ninputs].dev = st.st_dev;
    inputs[ninputs].ino = st.st_ino;
    ninputs++;
}

static int is_input(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0) return 0;
    for (int i = 0; i < ninputs; i++)
        if (inputs[i].dev == st.st_dev && inputs[i].ino == st.st_ino) return 1;
    return 0;
}

static int open_tmp(fh_outfile *o, const char *path, fh_error *err);

int fh_outfile_open(fh_outfile *o, const char *path, fh_error *err)
{
    o->f = NULL;
    o->cleanup_slot = -1;
    if (is_input(path))
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: is an input of this run; refusing to write over it (name another "
                       "output)", path);
    return open_tmp(o, path, err);
}

int fh_outfile_open_replacing(fh_outfile *o, const char *path, fh_error *err)
{
    o->f = NULL;
    o->cleanup_slot = -1;
    return open_tmp(o, path, err);
}

static int open_tmp(fh_outfile *o, const char *path, fh_error *err)
{
    o->f = NULL;
    o->cleanup_slot = -1;
    snprintf(o->path, sizeof o->path, "%s", path);
    /* An existing target that is not a regular file (/dev/null, a FIFO, a terminal) is
     * written in place: renaming a temporary over it would replace the device itself. */
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        o->tmp[0] = '\0';
        o->f = fopen(path, "w");
        if (!o->f) return fh_fail(err, FH_EXIT_FAILED, "%s: cannot open: %s", path, strerror(errno));
        return 0;
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.tmp-XXXXXX", path);
    int fd = mkstemp(o->tmp);
    if (fd < 0)
        return fh_fail(err, FH_EXIT_FAILED, "%s: cannot create: %s", path, strerror(errno));
    o->cleanup_slot = fh_cleanup_add(o->tmp, 0);
    fchmod(fd, 0644);
    o->f = fdopen(fd, "w");
    if (!o->f) {
        close(fd);
        unlink(o->tmp);
        fh_cleanup_forget(o->cleanup_slot);
        return fh_fail(err, FH_EXIT_FAILED, "%s: cannot open: %s", path, strerror(errno));
    }
    return 0;
}

int fh_outfile_commit(fh_outfile *o, fh_error *err)
{
    if (!o->f) return fh_fail(err, FH_EXIT_FAILED, "%s: not open", o->path);
    int bad = ferror(o->f), rc = 0;
    if (fclose(o->f) != 0) bad = 1;
    o->f = NULL;
    if (bad) {
        if (o->tmp[0]) unlink(o->tmp);
        rc = fh_fail(err, FH_EXIT_FAILED, "%s: write failed", o->path);
    } else if (o->tmp[0] && rename(o->tmp, o->path) != 0) {
        int e = errno;
        unlink(o->tmp);
        rc = fh_fail(err, FH_EXIT_FAILED, "%s: cannot rename into place: %s", o->path, strerror(e));
    }
    /* forgotten only now: a signal before the rename still removes the temporary */
    fh_cleanup_forget(o->cleanup_slot);
    o->cleanup_slot = -1;
    return rc;
}

void fh_outfile_abort(fh_outfile *o)
{
    if (o->f) { fclose(o->f); o->f = NULL; if (o->tmp[0]) unlink(o->tmp); fh_cleanup_forget(o->cleanup_slot); o->cleanup_slot = -1; }
}

int fh_mkdir_p(const char *dir, fh_error *err)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(buf, 0755) != 0 && errno != EEXIST)
            return fh_fail(err, FH_EXIT_FAILED, "%s: cannot create directory: %s", buf, strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
        return fh_fail(err, FH_EXIT_FAILED, "%s: cannot create directory: %s", buf, strerror(errno));
    return 0;
}

const char *fh_path_join(char *buf, size_t n, const char *dir, const char *name)
{
    if (!dir || !dir[0] || name[0] == '/') snprintf(buf, n, "%s", name);
    else snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}

const char *fh_path_dir(char *buf, size_t n, const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(buf, n, ".");
    else if (slash == path) snprintf(buf, n, "/");
    else snprintf(buf, n, "%.*s", (int)(slash - path), path);
    return buf;
}
