/* fem_sturm_extended: the Sturm count of the hung model (the coarse bridge with the drum, the
 * load on its rope and pendulum springs) from the drum model's checked modes and its
 * flexibility at the drum, against the negative pivots of an LDL^T of the hung K - s M
 * (fem_lz_sturm) at shifts across the range the drum model's count covers. Every count
 * it settles is the LDL^T's; it settles most of them; they differ from the drum model's own
 * (the load's modes); it declines a shift at or past the
 * base's Sturm shift; and a hung system changed outside the drum's equations is refused. */
#include <stdlib.h>
#include <string.h>
#include "case/case.h"
#include "fem/eigensolver/fem_lanczos.h"
#include "fem/eigensolver/fem_sturm_extended.h"
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "pipeline/study/case_model.h"
#include "testlib.h"

#define NSHIFT 24

/* The drum model's 20 modes and flexibility at the drum (sp's arrays malloc'd). */
static int base_view(const fem_system *st, int drum, fem_spectrum_at *sp, fem_modes **md, fh_error *err)
{
    fem_modes_opts o = { .nev = 20, .quiet = 1 };
    int rc = fem_modes_solve(st->K, st->M, &o, md, err);
    if (rc) return rc;
    int n = st->neq, below = 0;
    for (int j = 0; j < (*md)->nev; j++) below += (*md)->omega2[j] < (*md)->sturm_shift;
    sp->ne = 3;
    for (int a = 0; a < 3; a++) sp->e[a] = st->eq_of_dof[6 * drum + a];
    sp->nmode = below;
    sp->shift = (*md)->sturm_shift;
    double *lam = malloc(sizeof(double) * (size_t)below), *phi = malloc(sizeof(double) * 3 * (size_t)below);
    double *E = calloc((size_t)n * 3, sizeof(double));
    fem_factor *F = NULL;
    rc = fem_factor_new(st->K, st->M, 0.0, FEM_FACTOR_LLT, &F, NULL, err);
    for (int a = 0; a < 3; a++) E[(size_t)a * n + sp->e[a]] = 1;
    if (!rc) rc = fem_factor_solve(F, E, E, 3, err);
    for (int a = 0; !rc && a < 3; a++)
        for (int b = 0; b < 3; b++) sp->flex[a * 3 + b] = E[(size_t)a * n + sp->e[b]];
    for (int j = 0; j < below; j++) {
        lam[j] = (*md)->omega2[j];
        for (int a = 0; a < 3; a++) phi[j * 3 + a] = (*md)->phi[(size_t)j * n + sp->e[a]];
    }
    sp->lambda = lam;
    sp->phi = phi;
    fem_factor_free(F);
    free(E);
    return rc;
}

int main(void)
{
    test_plan(6);
    fh_error err;
    fh_case c;
    fem_model *mt = NULL, *mh = NULL;
    fem_system *st = NULL, *sh = NULL;
    fem_modes *md = NULL;
    fem_spectrum_at sp;
    memset(&sp, 0, sizeof sp);
    int drum = -1;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = fh_case_load("cases/case_loose.toml", &c, &err);
    if (!rc) rc = fem_inp_read(c.structure.mesh, NULL, &mt, &err);
    if (!rc) rc = fem_model_copy(mt, &mh, &err);
    if (!rc) rc = pipeline_hang_drum(mt, &c, &drum, &err);
    if (!rc) rc = pipeline_hang_hoist(mh, &c, &err);
    if (!rc) rc = fem_system_new(mt, NULL, &ao, &st, &err);
    if (!rc) rc = fem_system_new(mh, NULL, &ao, &sh, &err);
    if (!rc) rc = base_view(st, drum, &sp, &md, &err);
    test_check(rc == 0 && sh->neq == st->neq + 3 && sp.nmode >= 20, "the drum model's checked modes and the hung model",
               "rc %d %s", rc, rc ? err.msg : "");
    if (rc) { for (int k = 0; k < 5; k++) test_check(0, "skipped", NULL); return test_summary(); }
    int decided_n = 0, agree = 1, worst_at = -1, got_w = 0, want_w = 0, differ = 0;
    for (int k = 1; k <= NSHIFT; k++) {
        double s = sp.shift * k / (NSHIFT + 1.0);
        int cnt = -1, dec = 0, want = -1;
        double used;
        rc = fem_sturm_extended(sh->K, sh->M, st->K, st->M, &sp, s, &cnt, &dec, &err);
        if (!rc && dec) {
            rc = fem_lz_sturm(sh->K, sh->M, s, NULL, NULL, NULL, &want, &used, NULL, &err);
            decided_n++;
            int base = 0;
            for (int j = 0; j < sp.nmode; j++) base += sp.lambda[j] < s;
            differ += cnt != base;   /* the load's own modes: the extension's part of the count */
            if (rc || want != cnt) { agree = 0; worst_at = k; got_w = cnt; want_w = want; }
        }
        if (rc) { agree = 0; break; }
    }
    test_check(agree, "every count settled is the LDL^T's", "first disagreement at shift %d: %d against %d", worst_at,
               got_w, want_w);
    test_check(decided_n >= NSHIFT * 3 / 4, "most shifts are settled", "%d of %d", decided_n, NSHIFT);
    test_check(differ >= NSHIFT / 2, "the load's modes count: the hung count is not the drum model's", "%d of %d differ",
               differ, decided_n);
    int cnt, dec = 1;
    rc = fem_sturm_extended(sh->K, sh->M, st->K, st->M, &sp, 1.01 * sp.shift, &cnt, &dec, &err);
    test_check(rc == 0 && !dec, "a shift past the base's Sturm shift is left to an LDL^T", "rc %d, decided %d", rc, dec);
    sh->K->val[sh->K->colptr[1] - 1] *= 1.0001;   /* K's (0, 0): a base equation away from the drum */
    rc = fem_sturm_extended(sh->K, sh->M, st->K, st->M, &sp, 0.5 * sp.shift, &cnt, &dec, &err);
    test_check(rc == FH_EXIT_FAILED && !dec, "a change outside the drum's equations is refused", "rc %d", rc);
    free((double *)sp.lambda); free((double *)sp.phi);
    fem_modes_free(md);
    fem_system_free(st); fem_system_free(sh);
    fem_model_free(mt); fem_model_free(mh);
    return test_summary();
}
