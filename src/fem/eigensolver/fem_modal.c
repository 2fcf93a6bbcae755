/* Generalized and effective masses of the modes (conventions in fem_modal.h), and the
 * modes of an assembled system with errors that name nodes. */
#include "fem/eigensolver/fem_modal.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/eigensolver/fem_lanczos.h"

void fem_modal_mass_free(fem_modal_mass *mm)
{
    if (!mm) return;
    free(mm->gen_mass); free(mm->participation); free(mm->eff_mass); free(mm->cum_share);
    free(mm);
}

int fem_modal_mass_new(const fem_system *s, const fem_modes *md, fem_modal_mass **out, fh_error *err)
{
    *out = NULL;
    if (!s->M) return fh_fail(err, FH_EXIT_FAILED, "modal masses: the system has no mass matrix");
    int n = s->neq, k = md->nev;
    if (md->n != n) return fh_fail(err, FH_EXIT_FAILED, "modal masses: %d equations in the modes, %d in the system", md->n, n);
    fem_modal_mass *mm = calloc(1, sizeof *mm);
    double *r = malloc(3 * (size_t)n * sizeof *r), *mr = malloc(3 * (size_t)n * sizeof *mr);
    double *mp = malloc((size_t)n * sizeof *mp);
    size_t kk = k ? (size_t)k : 1;
    if (mm) {
        mm->gen_mass = malloc(kk * sizeof(double));
        mm->participation = malloc(3 * kk * sizeof(double));
        mm->eff_mass = malloc(3 * kk * sizeof(double));
        mm->cum_share = malloc(3 * kk * sizeof(double));
    }
    if (!mm || !r || !mr || !mp || !mm->gen_mass || !mm->participation || !mm->eff_mass || !mm->cum_share) {
        fem_modal_mass_free(mm); free(r); free(mr); free(mp);
        return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    }
    mm->nev = k;
    memset(r, 0, 3 * (size_t)n * sizeof *r);
    for (int e = 0; e < n; e++) {
        int d = s->dof_of_eq[e] % 6;
        if (d < 3) r[(size_t)d * n + e] = 1.0;
    }
    for (int d = 0; d < 3; d++) {
        fem_csc_symv(s->M, r + (size_t)d * n, mr + (size_t)d * n);
        double t = 0;
        for (int e = 0; e < n; e++) t += r[(size_t)d * n + e] * mr[(size_t)d * n + e];
        mm->total_mass[d] = t;
    }
    double cum[3] = { 0, 0, 0 };
    for (int j = 0; j < k; j++) {
        const double *p = md->phi + (size_t)j * n;
        fem_csc_symv(s->M, p, mp);
        double g = 0;
        for (int e = 0; e < n; e++) g += p[e] * mp[e];
        mm->gen_mass[j] = g;
        for (int d = 0; d < 3; d++) {
            double l = 0;
            for (int e = 0; e < n; e++) l += p[e] * mr[(size_t)d * n + e];
            double G = g > 0 ? l / g : 0.0, E = G * G * g;
            cum[d] += E;
            mm->participation[3 * j + d] = G;
            mm->eff_mass[3 * j + d] = E;
            mm->cum_share[3 * j + d] = mm->total_mass[d] > 0 ? cum[d] / mm->total_mass[d] : 0.0;
        }
    }
    free(r); free(mr); free(mp);
    *out = mm;
    return 0;
}

int fem_modal_solve(const fem_model *m, const fem_system *s, const fem_modes_opts *opts,
                    fem_modes **out, fh_error *err)
{
    int bad = -1;
    if (!s->M) return fh_fail(err, FH_EXIT_FAILED, "modes: the system was assembled without a mass matrix");
    int rc = fem_modes_solve_eq(s->K, s->M, opts, out, &bad, err);
    if (rc && bad >= 0 && bad < s->neq && err) {
        char name[128];
        fem_system_dof_name(m, s, bad, name, sizeof name);
        size_t len = strlen(err->msg);
        snprintf(err->msg + len, sizeof err->msg - len, " [%s]", name);
    }
    return rc;
}

void fem_modal_expand(const fem_system *s, const fem_modes *md, int j, double *u_full)
{
    memset(u_full, 0, (size_t)6 * s->nnode * sizeof *u_full);
    const double *p = md->phi + (size_t)j * md->n;
    for (int e = 0; e < s->neq; e++) u_full[s->dof_of_eq[e]] = p[e];
}
