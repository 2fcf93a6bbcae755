/* pipeline_transient_checked (src/pipeline/transient/transient_check.h), the comparison behind
 * `fehybrid transient --check-direct`, held against the same case run by each method on
 * its own through pipeline_transient: its direct run is that run (every probe's history
 * bit for bit), and its raw figures are recomputed here from the two runs' histories: the
 * relative difference of the peak |az| and the Pearson correlation of the two az
 * histories. It makes the direct run only when asked and only for a modal run. Coarse
 * bridge (cases/case_loose.toml), coupled drive, loose rope, 0.1 s, 20 modes. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "pipeline/transient/transient_check.h"
#include "testlib.h"

static const char *const sets[] = { "transient.end_s=0.1", "transient.nmodes=20" };

static void recompute(const fem_tr_probe *a, const fem_tr_probe *b, double *rel, double *corr)
{
    int n = a->nrow < b->nrow ? a->nrow : b->nrow;
    double pa = 0, pb = 0, ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < n; i++) {
        pa = fmax(pa, fabs(a->a[3 * i + 2])); pb = fmax(pb, fabs(b->a[3 * i + 2]));
        ma += a->a[3 * i + 2]; mb += b->a[3 * i + 2];
    }
    ma /= n; mb /= n;
    for (int i = 0; i < n; i++) {
        double x = a->a[3 * i + 2] - ma, y = b->a[3 * i + 2] - mb;
        sab += x * y; saa += x * x; sbb += y * y;
    }
    *rel = (pa - pb) / pb;
    *corr = sab / sqrt(saa * sbb);
}

static int same_histories(const fem_transient_result *a, const fem_transient_result *b)
{
    if (a->nprobe != b->nprobe) return 0;
    for (int i = 0; i < a->nprobe; i++) {
        const fem_tr_probe *p = &a->probe[i], *q = &b->probe[i];
        if (p->nrow != q->nrow || memcmp(p->a, q->a, sizeof(double) * 3 * (size_t)p->nrow)
            || memcmp(p->u, q->u, sizeof(double) * 3 * (size_t)p->nrow)) return 0;
    }
    return 1;
}

int main(void)
{
    test_plan(6);
    static fh_case c;
    fh_error err = { 0, "" };
    int rc = fh_case_load_set("cases/case_loose.toml", sets, 2, &c, &err);
    pipeline_transient_opts modal = { .quiet = 1, .drive = -1, .method = 1 }, direct = modal;
    direct.method = 0;
    pipeline_transient_result rm, rd;
    pipeline_direct_check ck;
    memset(&rd, 0, sizeof rd);
    if (!rc) rc = pipeline_transient_checked(&c, &modal, 1, 40, &rm, &ck, &err);
    if (!rc) rc = pipeline_transient(&c, &direct, &rd, &err);
    test_check(!rc && ck.done && rm.method == 1 && ck.direct.method == 0, "checked_modal_run_makes_a_direct_run",
               "rc %d (%s), done %d", rc, err.msg, ck.done);
    if (rc || !ck.done) return test_summary();
    test_check(same_histories(ck.direct.fe, rd.fe), "its_direct_run_is_the_direct_method_on_its_own",
               "every probe's u and a bit for bit, %d probes", rd.fe->nprobe);
    double worst = 0;
    for (int i = 0; i < rm.fe->nprobe; i++) {
        double rel, corr;
        recompute(&rm.fe->probe[i], &rd.fe->probe[i], &rel, &corr);
        worst = fmax(worst, fmax(fabs(rel - ck.peak[i]), fabs(corr - ck.corr[i])));
    }
    test_check(ck.nprobe == rm.fe->nprobe && worst < 1e-12, "peak_difference_and_correlation_recomputed",
               "largest difference %.3g over %d probes", worst, ck.nprobe);
    int band_ok = ck.band_hz == 40;
    for (int i = 0; i < ck.nprobe; i++) band_ok = band_ok && ck.corr_band[i] > 0 && ck.corr_band[i] <= 1;
    test_check(band_ok, "low_passed_comparison_in_its_band", "band %g Hz", ck.band_hz);
    pipeline_direct_check_free(&ck);
    pipeline_transient_result_free(&rm);
    pipeline_transient_result_free(&rd);
    rc = pipeline_transient_checked(&c, &modal, 0, 40, &rm, &ck, &err);
    test_check(!rc && !ck.done && !ck.direct.fe, "no_direct_run_unless_asked", "rc %d, done %d", rc, ck.done);
    pipeline_direct_check_free(&ck);
    pipeline_transient_result_free(&rm);
    rc = pipeline_transient_checked(&c, &direct, 1, 40, &rm, &ck, &err);
    test_check(!rc && !ck.done && !ck.direct.fe && rm.method == 0, "a_direct_run_is_not_checked_against_itself",
               "rc %d, done %d", rc, ck.done);
    pipeline_direct_check_free(&ck);
    pipeline_transient_result_free(&rm);
    return test_summary();
}
