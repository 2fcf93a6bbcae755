/* The compare stage of the study: when the case names a measured record ([measured]
 * file, column, probe, unit), the simulated vertical acceleration at that probe against
 * the record, by src/signal's comparison (sig_compare.h: common rate, alignment by
 * cross-correlation, main frequencies, peak and RMS, correlation, Sprague-Geers, ISO
 * 2631-1 Wk figures). Plain values out for summary.json's `compare` member, the aligned
 * pair as DIR/compare/aligned.csv (t, simulated, measured) for the report. */
#ifndef FH_PIPELINE_COMPARE_H
#define FH_PIPELINE_COMPARE_H
#include "case/case.h"
#include "fem/fem_transient.h"
#include "signal/sig_compare.h"
#include "util/json.h"

typedef struct pipeline_compare {
    char file[4096], column[80], probe[80];
    int unit_stated;            /* the record (or the case) stated its unit */
    sig_compare_result r;       /* owned */
} pipeline_compare;

/* Runs the comparison of c->measured against fe's probe; a record that cannot be read is
 * FH_EXIT_BADINPUT naming the file (and measured.* key). Free with pipeline_compare_free. */
int pipeline_compare_run(const fh_case *c, const fem_transient_result *fe, pipeline_compare *p, fh_error *err);
void pipeline_compare_free(pipeline_compare *p);
int pipeline_compare_write_csv(const char *path, const pipeline_compare *p, fh_error *err);
void pipeline_compare_json(json_writer *w, const pipeline_compare *p, const char *csv_path);
#endif
