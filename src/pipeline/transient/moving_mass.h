/* The verification drive transient.drive = "moving_mass" (docs/trolley.md): a mass on a
 * spring, [transient.moving_mass], riding the rails of its set (default trolley.rail) at
 * constant speed from start_m, its weight reaching the structure through the spring, as
 * one moving coupling channel of the transient driver (fem_moving_osc.h). No hoist, no
 * self-weight: the response is the oscillator's alone. Kept apart from transient.c, which
 * only hands the coupling and the static case on. */
#ifndef PIPELINE_STUDY_MOVING_MASS_H
#define PIPELINE_STUDY_MOVING_MASS_H
#include "case/case.h"
#include "fem/fem_model.h"
#include "fem/fem_moving_osc.h"
#include "fem/fem_transient.h"
#include "pipeline/study/trolley.h"
#include "util/fh_error.h"

typedef struct pipeline_moving_mass {
    fem_rail *rails[PIPELINE_TROLLEY_MAX_RAILS];
    int nrail;
    fem_moving_osc *osc;
    /* the static case of the dynamic factor: the weight at the middle of each rail */
    int nforce;
    int *node, *dof;
    double *value;
    fem_tr_static_case sc;
} pipeline_moving_mass;

/* Reads the rails and makes the oscillator for the case (bad input exits 2 naming the
 * key: the drive's keys missing, a set that is not a line, start_m off a rail). */
int pipeline_moving_mass_build(const fem_model *m, const fh_case *c, pipeline_moving_mass *mm, fh_error *err);
/* The run's coupling and its static case (mm must outlive the run). */
void pipeline_moving_mass_opts(pipeline_moving_mass *mm, fem_transient_opts *o);
/* A copy of the oscillator's history after the run (*rows malloc'ed, NULL when empty). */
int pipeline_moving_mass_rows(const pipeline_moving_mass *mm, fem_moving_osc_row **rows, int *n, fh_error *err);
void pipeline_moving_mass_free(pipeline_moving_mass *mm);
#endif
