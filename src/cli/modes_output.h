/* The modes stage's results as the command line shows and writes them: one analysis
 * (assemble, Lanczos, modal masses) per *FREQUENCY step or per case, its JSON members,
 * its CSV table, its .vtu of mode shapes and a text table. `fehybrid modes` and
 * `fehybrid run` (the whole pipeline) share them. */
#ifndef FH_MODES_OUTPUT_H
#define FH_MODES_OUTPUT_H
#include <stdio.h>
#include "fem/fem_assembly.h"
#include "fem/eigensolver/fem_modal.h"
#include "util/json.h"

/* What the user asked for on top of the model's own *FREQUENCY step (0/unset: keep). */
typedef struct modes_request {
    int nev;
    int has_shift;
    double shift_hz2;
    int lumped_mass;        /* lumped (row-sum) instead of consistent mass */
    int quiet;              /* no progress line */
} modes_request;

/* One analysis: the step it came from (NULL: the model's boundary conditions alone). */
typedef struct modes_analysis {
    const fem_step *step;
    fem_system *sys;
    fem_modes *md;
    fem_modal_mass *mm;
    double shift;           /* rad^2/s^2 used (NaN: the default) */
} modes_analysis;

/* Number of eigenvalues: the request's, else the step's, else case_nev, else 10. */
int modes_analysis_solve(const fem_model *m, const modes_request *a, int case_nev, modes_analysis *an, fh_error *err);
/* The analysis as members of the JSON object open in w (DESIGN.md's `modes` keys). */
void modes_analysis_json(json_writer *w, const fem_model *m, const modes_analysis *an);
/* A whole document: the first analysis at the top level, all of them under "steps". */
void modes_json_doc(FILE *f, const fem_model *m, const modes_analysis *an, int nan, int *nonfinite);
int modes_write_csv(const char *path, const modes_analysis *an, fh_error *err);
int modes_write_vtu(const char *path, const fem_model *m, const modes_analysis *an, fh_error *err);
/* DIR/modes.csv, modes.vtu, summary.json (further steps: stepN_modes.*). */
int modes_write_outputs(const char *dir, const fem_model *m, const modes_analysis *an, int nan, fh_error *err);
void modes_print_text(FILE *out, const modes_analysis *an);
void modes_analyses_free(modes_analysis *an, int n);
#endif
