/* Progress line (see progress.h). Redrawn at most ten times a second. */
#include "util/progress.h"
#include <stdio.h>
#include <time.h>
#include <unistd.h>

double fh_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double fh_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void fh_progress_start(fh_progress *p, const char *what, const char *unit, double total, int quiet)
{
    p->enabled = !quiet && isatty(2);
    p->what = what; p->unit = unit; p->total = total;
    p->t0 = p->last = fh_now();
}

void fh_progress_update(fh_progress *p, double done)
{
    if (!p->enabled) return;
    double now = fh_now();
    if (now - p->last < 0.1 && done < p->total) return;
    p->last = now;
    double el = now - p->t0, rate = el > 0 ? done / el : 0;
    double left = rate > 0 && p->total > done ? (p->total - done) / rate : 0;
    fprintf(stderr, "\r%s: %.0f/%.0f %s, %.3g %s/s, %.0f s left   ", p->what, done, p->total,
            p->unit, rate, p->unit, left);
}

void fh_progress_end(fh_progress *p)
{
    if (!p->enabled) return;
    fprintf(stderr, "\r%s: done in %.2f s%40s\n", p->what, fh_now() - p->t0, "");
}
