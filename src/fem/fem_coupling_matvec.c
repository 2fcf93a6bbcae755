/* The four products with the enforced-motion coupling blocks K_fp, M_fp (fem_coupling.h),
 * which the mode superposition needs; kept apart so fem_modal_dyn links before the
 * assembly of the blocks (fem_coupling.c) lands. lead: merge with fem_coupling.c */
#include "fem/fem_coupling.h"

/* y(neq) += alpha * A_fp x(np), A_fp stored by column on colptr/rowind. */
static void fp_times(const fem_coupling *c, const double *val, double alpha, const double *x, double *y)
{
    for (int j = 0; j < c->np; j++) {
        double s = alpha * x[j];
        if (s == 0) continue;
        for (int p = c->colptr[j]; p < c->colptr[j + 1]; p++) y[c->rowind[p]] += val[p] * s;
    }
}

/* y(np) += alpha * A_fp^T x(neq). */
static void pf_times(const fem_coupling *c, const double *val, double alpha, const double *x, double *y)
{
    for (int j = 0; j < c->np; j++) {
        double s = 0;
        for (int p = c->colptr[j]; p < c->colptr[j + 1]; p++) s += val[p] * x[c->rowind[p]];
        y[j] += alpha * s;
    }
}

void fem_coupling_kfp(const fem_coupling *c, double alpha, const double *x, double *y) { fp_times(c, c->kval, alpha, x, y); }
void fem_coupling_mfp(const fem_coupling *c, double alpha, const double *x, double *y) { fp_times(c, c->mval, alpha, x, y); }
void fem_coupling_kpf(const fem_coupling *c, double alpha, const double *x, double *y) { pf_times(c, c->kval, alpha, x, y); }
void fem_coupling_mpf(const fem_coupling *c, double alpha, const double *x, double *y) { pf_times(c, c->mval, alpha, x, y); }
