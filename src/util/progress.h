/* A progress line on standard error (done, rate, time left) for long work, shown only
 * when stderr is a terminal and the caller has not asked for quiet (--json). */
#ifndef FH_PROGRESS_H
#define FH_PROGRESS_H

typedef struct fh_progress {
    int enabled;
    const char *what;       /* e.g. "transient", "lanczos" */
    const char *unit;       /* e.g. "steps" */
    double total;
    double t0, last;
} fh_progress;

/* quiet != 0 turns it off (e.g. under --json). */
void fh_progress_start(fh_progress *p, const char *what, const char *unit, double total, int quiet);
void fh_progress_update(fh_progress *p, double done);
void fh_progress_end(fh_progress *p);
double fh_now(void);   /* monotonic seconds */
double fh_cpu_now(void);   /* processor seconds of the process, all its threads together */
#endif
