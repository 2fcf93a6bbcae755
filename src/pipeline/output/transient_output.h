/* What a transient writes and reports: one CSV per probe set (DESIGN.md: t, ux, uy, uz,
 * vx, vy, vz, ax, ay, az in SI units, the set's mean), optionally each node's history, the
 * hoist's history, and the JSON members of the `transient` contract. Shared by
 * `fehybrid transient` (a case or an .inp) and the whole study. Files are written under a
 * temporary name and renamed, so an interrupted run leaves the previous outputs whole. */
#ifndef FH_PIPELINE_TRANSIENT_OUTPUT_H
#define FH_PIPELINE_TRANSIENT_OUTPUT_H
#include "fem/fem_transient.h"
#include "pipeline/transient/transient.h"
#include "util/json.h"

/* DIR/probe_NAME.csv for every probe (and DIR/probe_NAME_nodes.csv with all_nodes). */
int pipeline_write_probes(const char *dir, const fem_model *m, const fem_transient_result *fe, fh_error *err);
/* DIR/stress_NAME.csv for every hot spot (hotspots.h), when the run had any. */
int pipeline_write_hotspots(const char *dir, const pipeline_transient_result *r, fh_error *err);
/* DIR/hoist.csv: the hoist's history the transient used or integrated. */
int pipeline_write_hoist_csv(const char *dir, const pipeline_transient_result *r, fh_error *err);
/* JSON members of the structure's side (dt_s, steps, method, probes{...}, timing), written into
 * the object open in w; dir is where the CSVs are (their paths go in `csv`). */
void pipeline_transient_fe_json(json_writer *w, const fem_transient_result *fe, const char *dir);
/* All members for a case: drive, dynamic factor at S (both readings), hoist figures, then
 * the structure's members. */
void pipeline_transient_json(json_writer *w, const fh_case *c, const pipeline_transient_result *r, const char *dir);
/* The whole transient document of a case, the one writer of transient.json and of
 * `fehybrid transient --json`: the members above, then `check_direct` when ck holds a
 * finished comparison (transient_check.h; NULL: none). ctx is a pipeline_transient_doc. */
struct pipeline_direct_check;
typedef struct pipeline_transient_doc {
    const fh_case *c;
    const pipeline_transient_result *r;
    const char *dir;                        /* where the files will be (their names) */
    const struct pipeline_direct_check *ck; /* or NULL */
} pipeline_transient_doc;
void pipeline_transient_doc_members(json_writer *w, const void *ctx);
/* DIR/transient.json with the members above, its file names under NAME_DIR (the folder the
 * files will be in once the run's outputs are moved into place, util/outdir.h). */
int pipeline_write_transient_json(const char *dir, const char *name_dir, const fh_case *c,
                                  const pipeline_transient_result *r, const struct pipeline_direct_check *ck,
                                  fh_error *err);
#endif
