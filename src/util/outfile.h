/* Output files are written under a temporary name and renamed into place only when
 * complete, so a failed run never leaves a half-written file (DESIGN.md). */
#ifndef FH_OUTFILE_H
#define FH_OUTFILE_H
#include <stdio.h>
#include "util/fh_error.h"

typedef struct fh_outfile {
    FILE *f;
    char path[4096];
    char tmp[4096 + 16];
    int cleanup_slot;   /* the temporary is removed if the run is interrupted (interrupt.h) */
} fh_outfile;

/* Opens PATH.tmp-XXXX for writing (an existing PATH that is not a regular file, such as
 * /dev/null or a FIFO, is opened and written in place instead). */
int fh_outfile_open(fh_outfile *o, const char *path, fh_error *err);
/* Flushes, closes and renames into place; on a write error removes the temporary. */
int fh_outfile_commit(fh_outfile *o, fh_error *err);
/* Closes and removes the temporary (use on any failure path). Safe to call twice. */
void fh_outfile_abort(fh_outfile *o);
/* mkdir -p DIR */
int fh_mkdir_p(const char *dir, fh_error *err);
/* Joins DIR and NAME into buf. */
const char *fh_path_join(char *buf, size_t n, const char *dir, const char *name);
/* The directory part of PATH ("." when none) into buf. */
const char *fh_path_dir(char *buf, size_t n, const char *path);
#endif
