/* Modal damping ratios in fem_newmark (the low-rank C = M Phi diag(2 zeta w) Phi^T M solved
 * by Woodbury with K_eff's factor), on a B31 cantilever (20 elements, x-z bending, 40
 * equations), with the modes from dense LAPACK (dsygv on K, M written out densely here,
 * so M-orthonormal and independent of our Lanczos):
 *  - all 40 modes with zeta_j = (ar + br w_j^2) / (2 w_j) are Rayleigh damping exactly
 *    (Phi complete: M Phi diag(ar + br w^2) Phi^T M = ar M + br K): the tip history under a
 *    harmonic tip force equals that of the Rayleigh run to 1e-8 of its largest value, for
 *    Newmark and HHT-alpha -0.05; likewise an explicit C = ar M + br K (K_eff formed with
 *    fem_csc_add) against Rayleigh, both runs halving dt a third of the way through
 *    (fem_newmark_set_dt: K_eff refactorised on the same ordering), to 1e-9;
 *  - modes 1 and 2 at zeta = 5 % plus a light stiffness-proportional br for the rest: the
 *    steady tip amplitude and phase at W = 2.5 w1 against the dense complex solve of
 *    (K - W^2 M + i W (br K + M Phi_2 D Phi_2^T M)) u = f (LAPACK zgesv), 0.5 % and
 *    0.005 rad. */
#include <complex.h>
#include "testlib.h"
#include "newmark_testlib.h"
#include "fem/fem_assembly.h"
#include "fem/integrators/fem_newmark.h"
#include <lapacke.h>
#include <stdlib.h>

static fh_error err;
static const double E = 2.1e11, NU = 0.3, RHO = 7850, L = 2.0, A_SIDE = 0.02, P = 10.0;
enum { NEL = 20 };

static void dense(const fem_csc *A, double *D)
{
    int n = A->n;
    memset(D, 0, sizeof(double) * (size_t)n * n);
    for (int j = 0; j < n; j++)
        for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
            int i = A->rowind[p];
            D[i + (size_t)n * j] = D[j + (size_t)n * i] = A->val[p];
        }
}

/* All modes of (K, M) by dsygv into md (phi M-orthonormal). */
static int dense_modes(const fem_system *s, fem_modes *md, double *Kd, double *Md)
{
    int n = s->neq;
    double *A = malloc(sizeof(double) * (size_t)n * n), *B = malloc(sizeof(double) * (size_t)n * n);
    dense(s->K, A); dense(s->M, B);
    memcpy(Kd, A, sizeof(double) * (size_t)n * n);
    memcpy(Md, B, sizeof(double) * (size_t)n * n);
    md->n = md->nev = n;
    int rc = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', n, A, n, B, n, md->omega2);
    memcpy(md->phi, A, sizeof(double) * (size_t)n * n);
    free(A); free(B);
    return rc ? fh_fail(&err, 1, "dsygv failed (%d)", rc) : 0;
}

/* Tip history (nstep) under P sin(W t) at the tip, from rest. */
static int tip_history(const fem_system *s, const fem_newmark_opts *o, double W, int nstep, double *tip,
                       nt_fit *fit, int nfit, int halve_at)
{
    fem_newmark *nm = NULL;
    int n = s->neq, te = s->eq_of_dof[6 * NEL + 2];
    double *f = calloc((size_t)n, sizeof *f);
    int rc = fem_newmark_new(s->K, s->M, NULL, o, &nm, &err);
    if (!rc) rc = fem_newmark_init(nm, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, &err);
    double t = 0;
    for (int k = 1; k <= nstep && !rc; k++) {
        if (k == halve_at) rc = fem_newmark_set_dt(nm, o->dt / 2, &err);
        t += k >= halve_at && halve_at > 0 ? o->dt / 2 : o->dt;
        f[te] = P * sin(W * t);
        rc = fem_newmark_step(nm, f, NULL, NULL, NULL, &err);
        if (tip) tip[k - 1] = fem_newmark_u(nm)[te];
        if (fit && k > nstep - nfit) nt_fit_add(fit, W, t, fem_newmark_u(nm)[te]);
    }
    fem_newmark_free(nm);
    free(f);
    return rc;
}

int main(void)
{
    test_plan(1 + 2 + 2 + 3);
    fem_model *m = nt_cantilever(NEL, L, A_SIDE, E, NU, RHO, &err);
    fem_system *s = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = m ? fem_system_new(m, NULL, &ao, &s, &err) : 1, n = rc ? 1 : s->neq;
    fem_modes md = { 0 };
    md.omega2 = calloc((size_t)n, sizeof(double));
    md.phi = calloc((size_t)n * n, sizeof(double));
    double *Kd = calloc((size_t)n * n, sizeof(double)), *Md = calloc((size_t)n * n, sizeof(double));
    double *zeta = calloc((size_t)n, sizeof(double));
    if (!rc) rc = dense_modes(s, &md, Kd, Md);
    test_check(rc == 0, "modal_damping_setup", "%s", rc ? err.msg : "");
    if (rc) return test_summary();
    double w1 = sqrt(md.omega2[0]), w2 = sqrt(md.omega2[1]), W = 2.5 * w1, T = 2 * NT_PI / W;

    /* 1. complete modal set = Rayleigh */
    const int nstep = 1500;
    double ar = 0.8, br = 3e-4, *h1 = calloc(nstep, sizeof(double)), *h2 = calloc(nstep, sizeof(double));
    for (int j = 0; j < n; j++) { double w = sqrt(md.omega2[j]); zeta[j] = (ar + br * w * w) / (2 * w); }
    double alphas[2] = { 0.0, -0.05 };
    for (int a = 0; a < 2; a++) {
        fem_newmark_opts ray = { .dt = T / 100, .hht_alpha = alphas[a], .rayleigh_alpha = ar, .rayleigh_beta = br };
        fem_newmark_opts mod = { .dt = T / 100, .hht_alpha = alphas[a], .modes = &md, .modal_zeta = zeta };
        rc = tip_history(s, &ray, W, nstep, h1, NULL, 0, 0);
        if (!rc) rc = tip_history(s, &mod, W, nstep, h2, NULL, 0, 0);
        double d = 0, mx = 0;
        for (int k = 0; k < nstep; k++) {
            if (fabs(h1[k] - h2[k]) > d) d = fabs(h1[k] - h2[k]);
            if (fabs(h1[k]) > mx) mx = fabs(h1[k]);
        }
        char name[96];
        snprintf(name, sizeof name, "modal_damping_all_modes_equals_rayleigh_alpha_%.2f", alphas[a]);
        test_check(!rc && mx > 0 && d / mx < 1e-8, name, "worst |difference| / max |u_tip| = %.3g%s%s", d / mx,
                   rc ? ": " : "", rc ? err.msg : "");
    }

    /* 1b. an explicit C = ar M + br K against Rayleigh, both through a halving of dt mid-run */
    fem_csc *C = fem_csc_add(s->M, br / ar, s->K);
    for (size_t p = 0; C && p < fem_csc_nnz(C); p++) C->val[p] *= ar;
    for (int a = 0; a < 2; a++) {
        fem_newmark_opts ray = { .dt = T / 100, .hht_alpha = alphas[a], .rayleigh_alpha = ar, .rayleigh_beta = br };
        fem_newmark_opts exp = { .dt = T / 100, .hht_alpha = alphas[a], .C = C };
        rc = C ? tip_history(s, &ray, W, nstep, h1, NULL, 0, nstep / 3) : 1;
        if (!rc) rc = tip_history(s, &exp, W, nstep, h2, NULL, 0, nstep / 3);
        double d = 0, mx = 0;
        for (int k = 0; k < nstep; k++) {
            if (fabs(h1[k] - h2[k]) > d) d = fabs(h1[k] - h2[k]);
            if (fabs(h1[k]) > mx) mx = fabs(h1[k]);
        }
        char name[96];
        snprintf(name, sizeof name, "explicit_C_equals_rayleigh_through_dt_change_alpha_%.2f", alphas[a]);
        test_check(!rc && mx > 0 && d / mx < 1e-9, name, "worst |difference| / max |u_tip| = %.3g%s%s", d / mx,
                   rc ? ": " : "", rc ? err.msg : "");
    }
    fem_csc_free(C);

    /* 2. two damped modes + light br, steady state vs the dense complex solve */
    double br2 = 2 * 0.005 / w2;   /* 0.5 % at w2, less below, more above */
    for (int j = 0; j < n; j++) zeta[j] = j < 2 ? 0.05 : 0.0;
    fem_newmark_opts o = { .dt = T / 100, .rayleigh_beta = br2, .modes = &md, .modal_zeta = zeta };
    int nper = (int)ceil(14.0 / (0.05 * w1) / T), nfit = 1000;
    nt_fit fit = { 0 };
    rc = tip_history(s, &o, W, 100 * nper, NULL, &fit, nfit, 0);
    test_check(rc == 0, "modal_damping_two_modes_runs", "%s", rc ? err.msg : "");
    double R = 0, phi = 0;
    if (!rc) nt_fit_get(&fit, &R, &phi);
    lapack_complex_double *Z = calloc((size_t)n * n, sizeof *Z), *rhs = calloc((size_t)n, sizeof *rhs);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double c = br2 * Kd[i + (size_t)n * j];
            for (int q = 0; q < 2; q++) {   /* (M phi_q)_i 2 zeta w_q (M phi_q)_j */
                double mi = 0, mj = 0;
                for (int k = 0; k < n; k++) {
                    mi += Md[i + (size_t)n * k] * md.phi[k + (size_t)n * q];
                    mj += Md[j + (size_t)n * k] * md.phi[k + (size_t)n * q];
                }
                c += mi * mj * 2 * 0.05 * sqrt(md.omega2[q]);
            }
            Z[i + (size_t)n * j] = Kd[i + (size_t)n * j] - W * W * Md[i + (size_t)n * j] + I * W * c;
        }
    int te = s->eq_of_dof[6 * NEL + 2];
    rhs[te] = P;
    lapack_int *ipiv = calloc((size_t)n, sizeof *ipiv);
    int lrc = LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 1, Z, n, ipiv, rhs, n);
    double complex want = rhs[te];
    test_close("modal_damping_two_modes_steady_amplitude", !rc && !lrc ? R : NAN, cabs(want), 5e-3);
    test_check(!rc && !lrc && fabs(nt_wrap(phi + carg(want))) < 5e-3, "modal_damping_two_modes_steady_phase",
               "phase lag %.6f rad, want %.6f", phi, -carg(want));
    free(Z); free(rhs); free(ipiv); free(h1); free(h2);
    free(md.omega2); free(md.phi); free(Kd); free(Md); free(zeta);
    fem_system_free(s); fem_model_free(m);
    return test_summary();
}
