/* See compare.h. */
#include "pipeline/compare.h"
#include <stdlib.h>
#include <string.h>
#include "signal/sig_series.h"
#include "util/outfile.h"

int pipeline_compare_run(const fh_case *c, const fem_transient_result *fe, pipeline_compare *p, fh_error *err)
{
    memset(p, 0, sizeof *p);
    snprintf(p->file, sizeof p->file, "%s", c->measured.file);
    snprintf(p->column, sizeof p->column, "%s", c->measured.column);
    snprintf(p->probe, sizeof p->probe, "%s", c->measured.probe);
    const fem_tr_probe *pr = NULL;
    for (int i = 0; i < fe->nprobe; i++) if (!strcmp(fe->probe[i].name, c->measured.probe)) pr = &fe->probe[i];
    if (!pr || pr->nrow < 2)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: measured.probe = \"%s\": the transient has no such probe", c->path,
                       c->measured.probe);
    static const int units[3] = { SIG_UNIT_UNKNOWN, SIG_UNIT_MS2, SIG_UNIT_G };
    sig_read_opts ro = { 0, units[c->measured.unit] };
    sig_series *s = NULL;
    if (sig_series_read(c->measured.file, &ro, &s, err)) {
        fh_error_prefix(err, "%s: measured.file: ", c->path);
        return FH_EXIT_BADINPUT;
    }
    int j = sig_series_column(s, c->measured.column);
    int rc = 0;
    if (j < 0) rc = fh_fail(err, FH_EXIT_BADINPUT, "%s: measured.column = \"%s\": %s has no such column", c->path,
                            c->measured.column, c->measured.file);
    double *az = rc ? NULL : malloc(sizeof(double) * pr->nrow);
    if (!rc && !az) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (!rc) {
        p->unit_stated = s->unit[j] != SIG_UNIT_UNKNOWN;
        for (int i = 0; i < pr->nrow; i++) az[i] = pr->a[3 * i + 2];
        double dt = (pr->t[pr->nrow - 1] - pr->t[0]) / (pr->nrow - 1);
        sig_compare_opts o = { 0, c->measured.band_hz, c->measured.max_lag_s, SIG_WIN_HANN, 5, 0.05 };
        rc = sig_compare(az, pr->nrow, dt, pr->t[0], s->col[j], s->n, s->dt, s->t0, &o, &p->r, err);
        if (rc) fh_error_prefix(err, "compare with %s: ", c->measured.file);
    }
    free(az);
    sig_series_free(s);
    return rc;
}

void pipeline_compare_free(pipeline_compare *p) { sig_compare_result_free(&p->r); }

int pipeline_compare_write_csv(const char *path, const pipeline_compare *p, fh_error *err)
{
    fh_outfile o;
    if (fh_outfile_open(&o, path, err)) return FH_EXIT_FAILED;
    fprintf(o.f, "t,simulated,measured\n");
    for (int i = 0; i < p->r.n; i++) fprintf(o.f, "%.9g,%.9g,%.9g\n", p->r.t[i], p->r.sim[i], p->r.meas[i]);
    return fh_outfile_commit(&o, err) ? FH_EXIT_FAILED : 0;
}

static void peaks(json_writer *w, const char *key, const sig_peak *pk, int n)
{
    json_key(w, key);
    json_begin_array(w);
    for (int k = 0; k < n; k++) {
        json_begin_object(w);
        json_kv_num(w, "f_hz", pk[k].f_hz);
        json_kv_num(w, "amplitude", pk[k].amplitude);
        json_end_object(w);
    }
    json_end_array(w);
}

void pipeline_compare_json(json_writer *w, const pipeline_compare *p, const char *csv_path)
{
    const sig_compare_result *r = &p->r;
    json_kv_str(w, "measured", p->file);
    json_kv_str(w, "column", p->column);
    json_kv_str(w, "probe", p->probe);
    json_kv_bool(w, "unit_stated", p->unit_stated);
    json_kv_str(w, "csv", csv_path);
    json_kv_num(w, "dt_s", r->dt_s);
    json_kv_num(w, "lag_s", r->lag_s);
    json_kv_num(w, "correlation", r->correlation);
    json_key(w, "sprague_geers");
    json_begin_object(w);
    json_kv_num(w, "M", r->sg.M);
    json_kv_num(w, "P", r->sg.P);
    json_kv_num(w, "C", r->sg.C);
    json_end_object(w);
    json_kv_num(w, "f_main_simulated_hz", r->f_main_sim_hz);
    json_kv_num(w, "f_main_measured_hz", r->f_main_meas_hz);
    json_kv_num(w, "f_diff_hz", r->f_diff_hz);
    json_kv_num(w, "peak_simulated_m_s2", r->peak_sim);
    json_kv_num(w, "peak_measured_m_s2", r->peak_meas);
    json_kv_num(w, "rms_simulated_m_s2", r->rms_sim);
    json_kv_num(w, "rms_measured_m_s2", r->rms_meas);
    json_kv_num(w, "iso2631_aw_simulated_m_s2", r->iso_sim.a_w);
    json_kv_num(w, "iso2631_aw_measured_m_s2", r->iso_meas.a_w);
    json_kv_num(w, "iso2631_vdv_simulated", r->iso_sim.vdv);
    json_kv_num(w, "iso2631_vdv_measured", r->iso_meas.vdv);
    json_kv_int(w, "overlap_samples", r->n);
    peaks(w, "peaks_simulated", r->peaks_sim, r->npeaks_sim);
    peaks(w, "peaks_measured", r->peaks_meas, r->npeaks_meas);
}
