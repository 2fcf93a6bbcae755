/* What a transient with [travel] writes (docs/transient.md "Travel on the structure"):
 * DIR/travel.csv and the summary's `travel` object. */
#ifndef FH_PIPELINE_TRAVEL_OUTPUT_H
#define FH_PIPELINE_TRAVEL_OUTPUT_H
#include "pipeline/transient/transient.h"
#include "pipeline/transient/travel_loads.h"
#include "util/json.h"
#include <stdio.h>

/* DIR/travel.csv: t_s, trolley_m, bridge_m, the accelerations, sway angles, the rope's
 * force (horizontal components and the whole) and the drive forces into the structure,
 * units in the header. Nothing without travel. */
int pipeline_travel_write_csv(const char *dir, const pipeline_travel_loads *t, fh_error *err);
/* The `travel` member (nothing without travel); dir: where travel.csv is (NULL: no path). */
void pipeline_travel_json(json_writer *w, const pipeline_transient_result *r, const char *dir);
/* The text lines of `fehybrid transient`: per profile its figures and ratios (nothing
 * without travel). */
void pipeline_travel_print(FILE *f, const pipeline_transient_result *r);
#endif
