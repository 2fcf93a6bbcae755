/* An output folder filled all at once. A run writes its files into a work folder beside
 * the output folder (PARENT/.NAME.partial-PID, hidden) and fh_outdir_commit moves them in,
 * one rename each, summary.json last. So the output folder never holds a half-written file:
 * interrupted before the commit (a signal, a crash, SIGKILL), it still holds the previous
 * run's files, untouched; interrupted during the commit's few renames, a mixture of whole
 * files of both runs, with the previous summary.json. Files of the user's own in the folder
 * are never removed. A work folder left by a killed run is removed by the next
 * fh_outdir_begin on the same output folder (when its process is gone). */
#ifndef FH_OUTDIR_H
#define FH_OUTDIR_H
#include "util/fh_error.h"

typedef struct fh_outdir {
    char final[4096];     /* the output folder */
    char work[4700];      /* where the run writes; pass this to the stages */
    int cleanup_slot;     /* interrupt.h */
} fh_outdir;

int fh_outdir_begin(fh_outdir *d, const char *final, fh_error *err);
/* Moves every file of the work folder into the output folder (sub-folders too, created as
 * needed) and removes the work folder. */
int fh_outdir_commit(fh_outdir *d, fh_error *err);
/* Removes the work folder and all in it (any failure path). Safe to call twice. */
void fh_outdir_abort(fh_outdir *d);
#endif
