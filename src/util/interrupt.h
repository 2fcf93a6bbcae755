/* What a run does when it is interrupted (SIGINT, SIGTERM, SIGHUP). Every output is first
 * written to a temporary (outfile.h) inside a work folder beside the output folder
 * (outdir.h), so what is already in the output folder is whole. The handler removes the
 * temporaries and work folders this process registered, says on stderr which stage was
 * running (fh_stage_set) and that the output folder holds only whole files of the previous
 * run (or of this one, moved in before the signal), and ends the process with the signal's
 * own status (128 + N), as a shell expects. SIGKILL cannot be caught: then the work folder
 * is left beside the output folder (a hidden name) and the next run removes it. */
#ifndef FH_INTERRUPT_H
#define FH_INTERRUPT_H

/* Installs the handler (once; the command line's main does it). */
void fh_interrupt_install(void);
/* Names the stage now running, for the message ("modes", "transient"); a string literal. */
void fh_stage_set(const char *stage);
/* Registers a path to remove on interruption (a file, or with is_dir a folder, removed
 * with everything in it); returns a slot for fh_cleanup_forget, or -1 when the table is full
 * (then the path is simply not cleaned up). */
int fh_cleanup_add(const char *path, int is_dir);
void fh_cleanup_forget(int slot);
#endif
