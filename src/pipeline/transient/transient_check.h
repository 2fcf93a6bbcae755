/* `fehybrid transient --check-direct`: a modal transient held against the same case run by
 * the direct method (Newmark on the full system, the modal method's reference). Both runs
 * and their comparison are made here, so the command line only parses and prints; the
 * comparison's JSON member (`check_direct`) has one writer, below. Per probe: the relative
 * difference of the peak vertical acceleration and the correlation of the two vertical
 * acceleration histories, as computed and low-passed to a band (above it the modal method
 * has no modes and the direct one only its numerics). */
#ifndef FH_PIPELINE_TRANSIENT_CHECK_H
#define FH_PIPELINE_TRANSIENT_CHECK_H
#include "pipeline/transient/transient.h"
#include "util/json.h"

typedef struct pipeline_direct_check {
    int done;                          /* 1: the direct run was made and compared */
    double band_hz;                    /* the low-pass band of the second comparison */
    int nprobe;
    double *peak, *corr;               /* per probe: peak az relative difference, correlation */
    double *peak_band, *corr_band;     /* the same below band_hz */
    pipeline_transient_result direct;  /* the direct run (no files written) */
} pipeline_direct_check;

/* Runs the transient of c with o into *r; when check is set and the run is modal, runs it
 * again by the direct method (no output folder) and compares the two into *ck
 * (ck->done = 1). Free both with pipeline_transient_result_free and
 * pipeline_direct_check_free, also after a failure. */
int pipeline_transient_checked(const fh_case *c, const pipeline_transient_opts *o, int check, double band_hz,
                               pipeline_transient_result *r, pipeline_direct_check *ck, fh_error *err);
/* The member "check_direct": {band_hz, PROBE: {peak_accel_rel_diff, accel_correlation,
 * peak_accel_rel_diff_band, accel_correlation_band, peak_accel_direct_m_s2,
 * peak_accel_modal_m_s2}, dynamic_factor_direct, wall_direct_s}, into the open object. */
void pipeline_direct_check_json(json_writer *w, const pipeline_transient_result *modal, const pipeline_direct_check *ck);
void pipeline_direct_check_free(pipeline_direct_check *ck);
#endif
