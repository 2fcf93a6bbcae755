/* The hoist stage's results as the command line shows and writes them: one call runs the
 * lumped model for a case and gathers every reported figure; others print the summary,
 * write the JSON members, the CSV history and the output folder. `fehybrid lumped` and
 * `fehybrid run` (which the FE stages extend) share them. */
#ifndef FH_LUMPED_OUTPUT_H
#define FH_LUMPED_OUTPUT_H
#include <stdio.h>
#include "case/case.h"
#include "util/json.h"

typedef struct lumped_report {
    lumped_problem pb;
    lumped_static st;
    lumped_result res;
    double freq_locked[4], freq_free[4];
    int nlocked, nfree;
    double dynamic_factor, dynamic_factor_total;
    lumped_en13001 en;
    double wall_s;
} lumped_report;

/* Runs the case's hoist model and fills r (free it with lumped_report_free). */
int lumped_report_compute(const fh_case *c, lumped_report *r, fh_error *err);
void lumped_report_free(lumped_report *r);
/* Writes the lumped figures as members of the JSON object currently open in w. */
void lumped_report_json(json_writer *w, const fh_case *c, const lumped_report *r);
/* A few human-readable lines (stdout of `fehybrid lumped` / `run`). */
void lumped_report_print(FILE *f, const fh_case *c, const lumped_report *r);
/* The time history as CSV: t, q1, q2, q3, phi3, their rates (w3 = phi3', the drum speed),
 * rope and ground forces, drive torque: 12 columns. */
int lumped_report_write_csv(const char *path, const lumped_report *r, fh_error *err);
/* DIR/lumped.csv and DIR/summary.json (the same JSON as --json), written atomically. */
int lumped_report_write_dir(const char *dir, const fh_case *c, const lumped_report *r, fh_error *err);
#endif
