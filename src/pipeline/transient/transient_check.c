/* See transient_check.h. */
#include "pipeline/transient/transient_check.h"
#include <stdlib.h>
#include <string.h>

static int compare_methods(const pipeline_transient_result *modal, pipeline_direct_check *ck, fh_error *err)
{
    int n = modal->fe->nprobe;
    ck->peak = calloc(4 * (size_t)(n > 0 ? n : 1), sizeof(double));
    if (!ck->peak) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    ck->corr = ck->peak + n;
    ck->peak_band = ck->corr + n;
    ck->corr_band = ck->peak_band + n;
    ck->nprobe = n;
    for (int i = 0; i < n; i++) {
        const fem_tr_probe *a = &modal->fe->probe[i], *b = &ck->direct.fe->probe[i];
        int rc = pipeline_probe_difference(a, b, 2, 0, &ck->peak[i], &ck->corr[i], err);
        if (!rc) rc = pipeline_probe_difference(a, b, 2, ck->band_hz, &ck->peak_band[i], &ck->corr_band[i], err);
        if (rc) return rc;
    }
    return 0;
}

int pipeline_transient_checked(const fh_case *c, const pipeline_transient_opts *o, int check, double band_hz,
                               pipeline_transient_result *r, pipeline_direct_check *ck, fh_error *err)
{
    memset(ck, 0, sizeof *ck);
    ck->band_hz = band_hz;
    int rc = pipeline_transient(c, o, r, err);
    if (rc || !check || r->method != 1) return rc;
    pipeline_transient_opts od = *o;
    od.out_dir = NULL;      /* the reference run writes nothing */
    od.method = 0;
    rc = pipeline_transient(c, &od, &ck->direct, err);
    if (!rc) rc = compare_methods(r, ck, err);
    if (!rc) ck->done = 1;
    return rc;
}

void pipeline_direct_check_json(json_writer *w, const pipeline_transient_result *modal, const pipeline_direct_check *ck)
{
    json_key(w, "check_direct");
    json_begin_object(w);
    json_kv_num(w, "band_hz", ck->band_hz);
    for (int i = 0; i < ck->nprobe; i++) {
        const fem_tr_probe *a = &modal->fe->probe[i], *b = &ck->direct.fe->probe[i];
        json_key(w, a->name);
        json_begin_object(w);
        json_kv_num(w, "peak_accel_rel_diff", ck->peak[i]);
        json_kv_num(w, "accel_correlation", ck->corr[i]);
        json_kv_num(w, "peak_accel_rel_diff_band", ck->peak_band[i]);
        json_kv_num(w, "accel_correlation_band", ck->corr_band[i]);
        json_kv_num(w, "peak_accel_direct_m_s2", b->peak_a[2]);
        json_kv_num(w, "peak_accel_modal_m_s2", a->peak_a[2]);
        json_end_object(w);
    }
    json_kv_num(w, "dynamic_factor_direct", ck->direct.dynamic_factor);
    json_kv_num(w, "wall_direct_s", ck->direct.total_s);
    json_end_object(w);
}

void pipeline_direct_check_free(pipeline_direct_check *ck)
{
    free(ck->peak);
    pipeline_transient_result_free(&ck->direct);
    memset(ck, 0, sizeof *ck);
}
