/* See modes.h: the modes stage computed once, for every command and later stage. */
#include "pipeline/study/modes.h"
#include "util/fh_math.h"
#include <math.h>
#include <stdlib.h>

/* 4 pi^2: Hz^2 to rad^2/s^2 (FH_PI once src/util/fh_math.h is in) */
#define TWO_PI_SQUARED (4.0 * FH_PI * FH_PI)

int pipeline_modes_solve(const fem_model *m, const pipeline_modes_request *a, int case_nev,
                         pipeline_modes *an, fh_error *err)
{
    const fem_step *st = an->step;
    fem_assembly_opts ao = { .lumped_mass = a->lumped_mass, .want_mass = 1, .prefault_factor = a->factor == NULL };
    int rc = an->sys ? 0 : fem_system_new(m, st, &ao, &an->sys, err);   /* a study may hand one in */
    if (rc) { if (!a->keep_factor) fem_factor_free(a->factor); return rc; }
    fem_modes_opts o = { .nev = 10, .quiet = a->quiet, .block = a->block, .defer_sturm = a->defer_sturm,
                         .factor_opts = a->factor_opts };
    if (case_nev > 0) o.nev = case_nev;
    if (st && st->nev > 0) o.nev = st->nev;
    if (a->nev > 0) o.nev = a->nev;
    if (st) { o.fmin_hz = st->fmin; o.fmax_hz = st->fmax; }
    an->shift = NAN;
    if (a->has_shift) { o.has_sigma = 1; o.sigma = TWO_PI_SQUARED * a->shift_hz2; }
    else if (st && st->has_shift) { o.has_sigma = 1; o.sigma = TWO_PI_SQUARED * st->shift; }
    if (o.has_sigma) an->shift = o.sigma;
    /* *FREQUENCY with no number of eigenvalues but a highest frequency: every mode up to
     * it, found by asking for more until fewer than asked lie in the range. */
    int all_below = st && st->nev == 0 && st->fmax > 0 && a->nev == 0;
    if (all_below) o.nev = 20;
    if (a->factor && !o.has_sigma && !all_below && fem_factor_n(a->factor) == an->sys->neq) {
        o.factor = a->factor;   /* K's own factor: the shift-invert at sigma = 0 */
        o.take_factor = !a->keep_factor;
        o.has_sigma = 1;
        o.sigma = 0;
    } else if (!a->keep_factor) {
        fem_factor_free(a->factor);
    }
    for (;;) {
        rc = fem_modal_solve(m, an->sys, &o, &an->md, err);
        if (rc || !all_below || an->md->nev < o.nev || o.nev >= an->sys->neq) break;
        fem_modes_free(an->md);
        an->md = NULL;
        o.nev = 2 * o.nev < an->sys->neq ? 2 * o.nev : an->sys->neq;
    }
    if (rc) {
        char where[400];
        if (st) fh_error_prefix(err, "%s: ", fem_model_step_where(m, st, where, sizeof where));
        return rc;
    }
    an->max_residual = 0;
    for (int j = 0; j < an->md->nev; j++)
        if (an->md->residual[j] > an->max_residual) an->max_residual = an->md->residual[j];
    return fem_modal_mass_new(an->sys, an->md, &an->mm, err);
}

int pipeline_modes_of_model(const fem_model *m, const pipeline_modes_request *rq, int case_nev,
                            pipeline_modes **out, int *n, fh_error *err)
{
    int nfreq = 0;
    for (int i = 0; i < m->nstep; i++) nfreq += m->step[i].type == FEM_STEP_FREQUENCY;
    int nan = nfreq ? nfreq : 1;
    if (case_nev > 0 && nan > 1) nan = 1;           /* a case: one analysis */
    *n = 0;
    *out = calloc((size_t)nan, sizeof **out);
    if (!*out) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    *n = nan;
    for (int i = 0, k = 0; i < m->nstep && k < nan; i++)
        if (m->step[i].type == FEM_STEP_FREQUENCY) (*out)[k++].step = &m->step[i];
    for (int i = 0; i < nan; i++) {
        int rc = pipeline_modes_solve(m, rq, case_nev, &(*out)[i], err);
        if (rc) return rc;
    }
    return 0;
}

void pipeline_modes_release(pipeline_modes *an)
{
    fem_modal_mass_free(an->mm);
    fem_modes_free(an->md);
    fem_system_free(an->sys);
    free(an->name);
    an->mm = NULL; an->md = NULL; an->sys = NULL; an->name = NULL;
}

void pipeline_modes_free(pipeline_modes *an, int n)
{
    for (int i = 0; an && i < n; i++) pipeline_modes_release(&an[i]);
    free(an);
}
