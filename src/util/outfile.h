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

/* Notes a file this process reads (the readers call it on every file they open), so that
 * no output is ever written over an input: fh_outfile_open refuses a target that is one
 * of them (same device and inode). */
void fh_input_note(const char *path);
/* Opens PATH.tmp-XXXX for writing (an existing PATH that is not a regular file, such as
 * /dev/null or a FIFO, is opened and written in place instead). Refused (FH_EXIT_BADINPUT)
 * when PATH is an input (fh_input_note); the one command meant to rewrite its input
 * (reduce --write-case) uses fh_outfile_open_replacing. */
int fh_outfile_open(fh_outfile *o, const char *path, fh_error *err);
int fh_outfile_open_replacing(fh_outfile *o, const char *path, fh_error *err);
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
