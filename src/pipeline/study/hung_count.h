/* The hung model's Sturm count, left by the structure stage to the modal transient
 * (run.h: structure_modes 2): the transient's model is the hung one without the load, so
 * its own checked modes settle the hung model's count (fem_sturm_extended.h) and no LDL^T
 * of the hung K - s M is made; where they do not (another drive, modes reused by a sweep,
 * a shift the bounds leave open), the count is an LDL^T as the modes solve would have made. */
#ifndef PIPELINE_HUNG_COUNT_H
#define PIPELINE_HUNG_COUNT_H
#include "fem/fem_assembly.h"
#include "fem/eigensolver/fem_sturm_extended.h"
#include "pipeline/study/modes.h"

/* Fills hung->md's sturm_count (and sturm_shift, sturm_own_ldlt: 2 when from the drum
 * model's modes, timings, factorisations); drum_sys: the transient's system (NULL: none
 * shared), watch: its run's view from the drum's DOFs (nmode -1: none). A count that is
 * not the modes found below the shift fails with FH_EXIT_FAILED: a mode was missed. fo:
 * the LDL^T's factorisation options where one counts (NULL: the defaults). */
int pipeline_hung_count(pipeline_modes *hung, const fem_system *drum_sys, const fem_spectrum_at *watch,
                        const fem_factor_options *fo, fh_error *err);
#endif
