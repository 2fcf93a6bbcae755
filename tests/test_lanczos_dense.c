/* Shift-invert Lanczos (fem_modes_solve) against a dense generalized eigensolver
 * (LAPACK dsygvd) on small models whose spectra are hard in known ways: a spring-mass
 * chain with a free end, random sparse SPD K with diagonal and with banded M, a free-free
 * chain with a rigid mode, two identical chains (every eigenvalue double: a single-vector
 * Krylov space sees one copy only, the Sturm count must bring back the other), and a
 * singular M (massless DOFs, condensed densely for the oracle). */
#include <lapacke.h>
#include <stdio.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_lanczos.h"
#include "fem/eigensolver/fem_modes.h"
#include "lanczos_testmodels.h"
#include "modes_testinp.h"
#include "testlib.h"

/* Lowest nev eigenvalues of dense (K, M) by dsygvd. */
static int dense_eigs(const double *K, const double *M, int n, double *w)
{
    double *A = malloc((size_t)n * n * sizeof *A), *B = malloc((size_t)n * n * sizeof *B);
    memcpy(A, K, (size_t)n * n * sizeof *A);
    memcpy(B, M, (size_t)n * n * sizeof *B);
    int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'N', 'U', n, A, n, B, n, w);
    free(A); free(B);
    return info;
}

/* Runs fem_modes_solve and compares the lowest nev with the oracle w[] (ascending). */
static void compare(const char *name, const double *K, const double *M, int n, int nev,
                    const double *w, int nw, double rigid_abs)
{
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    fem_modes_opts o = { .nev = nev, .quiet = 1 };
    fem_modes *md = NULL;
    fh_error err = { 0 };
    int rc = fem_modes_solve(Kc, Mc, &o, &md, &err);
    char buf[200];
    snprintf(buf, sizeof buf, "%s: solve succeeds", name);
    test_check(rc == 0 && md && md->nev == nev, buf, "rc %d, %s", rc, err.msg);
    if (rc == 0 && md) {
        double worst = 0, maxres = 0;
        for (int i = 0; i < nev; i++) {
            double e = fabs(md->omega2[i] - w[i]);
            double rel = fabs(w[i]) > rigid_abs ? e / fabs(w[i]) : e / rigid_abs;
            if (!(rel <= worst)) worst = rel;
            if (md->residual[i] > maxres) maxres = md->residual[i];
        }
        snprintf(buf, sizeof buf, "%s: %d eigenvalues match dsygvd to 1e-8", name, nev);
        test_check(worst <= 1e-8, buf, "worst relative error %.3g", worst);
        snprintf(buf, sizeof buf, "%s: residuals <= 1e-8 and M-orthonormal to 1e-10", name);
        test_check(maxres <= 1e-8 && md->max_orth_err <= 1e-10, buf, "max residual %.3g, orth %.3g",
                   maxres, md->max_orth_err);
        int below = 0;
        for (int i = 0; i < nw; i++) if (w[i] < md->sturm_shift) below++;
        snprintf(buf, sizeof buf, "%s: Sturm count equals the dense count below its shift", name);
        test_check(md->sturm_count == below && md->sturm_shift > md->omega2[nev - 1], buf,
                   "sturm %d at %.6g, dense %d", md->sturm_count, md->sturm_shift, below);
        printf("  %s: %d solves, %d restarts, worst %.2e, residual %.2e\n", name, md->nsolves,
               md->restarts, worst, maxres);
    }
    fem_modes_free(md);
    fem_csc_free(Kc); fem_csc_free(Mc);
}

static void run_case(const char *name, double *K, double *M, int n, int nev, double rigid_abs)
{
    double *w = malloc((size_t)n * sizeof *w);
    int info = dense_eigs(K, M, n, w);
    char buf[200];
    snprintf(buf, sizeof buf, "%s: dense oracle", name);
    test_check(info == 0, buf, "info %d", info);
    if (info == 0) compare(name, K, M, n, nev, w, n, rigid_abs);
    free(w);
}

static void case_chain(void)
{
    int n = 150;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_chain(K, M, n, 1, 0, n, 1e4);
    run_case("chain fixed-free", K, M, n, 12, 1e-12);
    free(K); free(M);
}

static void case_random(int banded_mass)
{
    int n = 220;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_random_spd(K, n, 6, 1.0);
    if (banded_mass) tm_random_spd(M, n, 2, 0.01);
    else for (int i = 0; i < n; i++) M[(size_t)i * n + i] = 0.01 * (0.2 + tm_rand());
    run_case(banded_mass ? "random K, banded M" : "random K, diagonal M", K, M, n, 20, 1e-12);
    free(K); free(M);
}

static void case_free_free(void)
{
    int n = 80;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_chain(K, M, n, 0, 0, n, 1e3);
    /* the rigid mode: both omega^2 are rounding around 0; compare it in absolute terms,
     * relative to the first elastic eigenvalue */
    double *w = malloc((size_t)n * sizeof *w);
    dense_eigs(K, M, n, w);
    run_case("free-free chain (rigid mode)", K, M, n, 8, w[1]);
    free(w); free(K); free(M);
}

static void case_double(void)
{
    int n1 = 60, n = 2 * n1;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    uint64_t save = tm_rng_;
    tm_chain(K, M, n1, 1, 0, n, 1e2);
    tm_rng_ = save;                      /* the same springs and masses again */
    tm_chain(K, M, n1, 1, n1, n, 1e2);
    run_case("two identical chains (double eigenvalues)", K, M, n, 10, 1e-12);
    free(K); free(M);
}

/* Three identical 5-mass chains: each eigenvalue three times, so the Krylov space of one
 * start vector breaks down after 5 steps and must be continued with fresh directions. */
static void case_triple(void)
{
    int n1 = 5, n = 3 * n1;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    uint64_t save = tm_rng_;
    for (int c = 0; c < 3; c++) { tm_rng_ = save; tm_chain(K, M, n1, 1, c * n1, n, 10.0); }
    run_case("three identical chains (triple eigenvalues)", K, M, n, 12, 1e-12);
    free(K); free(M);
}

/* Every other DOF massless: the oracle condenses them out densely. */
static void case_singular_mass(void)
{
    int n = 120, nm = n / 2;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_chain(K, M, n, 1, 0, n, 1.0);
    for (int i = 1; i < n; i += 2) M[(size_t)i * n + i] = 0;
    int *mi = malloc(nm * sizeof *mi), *si = malloc((n - nm) * sizeof *si), a = 0, b = 0;
    for (int i = 0; i < n; i++) { if (i % 2 == 0) mi[a++] = i; else si[b++] = i; }
    int ns = n - nm;
    double *Kss = malloc((size_t)ns * ns * 8), *Ksm = malloc((size_t)ns * nm * 8);
    double *Ks = malloc((size_t)nm * nm * 8), *Ms = calloc((size_t)nm * nm, 8);
    for (int c = 0; c < ns; c++) for (int r = 0; r < ns; r++) Kss[(size_t)c * ns + r] = K[(size_t)si[c] * n + si[r]];
    for (int c = 0; c < nm; c++) for (int r = 0; r < ns; r++) Ksm[(size_t)c * ns + r] = K[(size_t)mi[c] * n + si[r]];
    LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', ns, nm, Kss, ns, Ksm, ns);   /* Ksm <- Kss^-1 Ksm */
    for (int c = 0; c < nm; c++)
        for (int r = 0; r < nm; r++) {
            double s = K[(size_t)mi[c] * n + mi[r]];
            for (int k = 0; k < ns; k++) s -= K[(size_t)si[k] * n + mi[r]] * Ksm[(size_t)c * ns + k];
            Ks[(size_t)c * nm + r] = s;
        }
    for (int i = 0; i < nm; i++) Ms[(size_t)i * nm + i] = M[(size_t)mi[i] * n + mi[i]];
    double *w = malloc((size_t)nm * sizeof *w);
    int info = dense_eigs(Ks, Ms, nm, w);
    test_check(info == 0, "singular M: condensed dense oracle", "info %d", info);
    if (info == 0) compare("singular M (massless DOFs)", K, M, n, 10, w, nm, 1e-12);
    free(w); free(mi); free(si); free(Kss); free(Ksm); free(Ks); free(Ms); free(K); free(M);
}

/* A problem so small that the whole space is the Krylov space: all n modes. */
static void case_all_modes(void)
{
    int n = 7;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_random_spd(K, n, 3, 1.0);
    tm_random_spd(M, n, 1, 1.0);
    run_case("all 7 modes of a 7-DOF system", K, M, n, 7, 1e-12);
    free(K); free(M);
}

/* The deflated run that recovers a missed eigenvalue: with the 5 lowest modes locked,
 * a Lanczos run must return modes 6..10 (against dsygvd) and nothing of the locked ones. */
static void case_locked(void)
{
    int n = 150;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8), *w = malloc((size_t)n * 8);
    tm_chain(K, M, n, 1, 0, n, 1e4);
    dense_eigs(K, M, n, w);
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    fem_modes_opts o = { .nev = 5, .quiet = 1 };
    fem_modes *md = NULL;
    fem_factor *F = NULL;
    fh_error err = { 0 };
    int rc = fem_modes_solve(Kc, Mc, &o, &md, &err);
    if (!rc) rc = fem_factor_new(Kc, Mc, -1.0, FEM_FACTOR_LLT, &F, NULL, &err);
    fem_lz_in in = { Mc, F, rc ? NULL : md->phi, 5, 5, 1e-11, 12345, 1, 0 };
    fem_lz_out out = { 0 };
    if (!rc) rc = fem_lz_run(&in, &out, &err);
    double lam[5] = { 0 }, worst = INFINITY, leak = 0;
    if (!rc && out.nfound == 5) {
        for (int j = 0; j < 5; j++)            /* M-overlap with the locked modes */
            for (int i = 0; i < 5; i++) {
                double *z = malloc((size_t)n * 8);
                fem_csc_symv(Mc, md->phi + (size_t)i * n, z);
                double d = 0;
                for (int k = 0; k < n; k++) d += z[k] * out.phi[(size_t)j * n + k];
                free(z);
                if (fabs(d) > leak) leak = fabs(d);
            }
        rc = fem_lz_rayleigh_ritz(Kc, Mc, out.phi, 5, lam, 0, &err);
        worst = 0;
        for (int i = 0; !rc && i < 5; i++) worst = fmax(worst, fabs(lam[i] - w[5 + i]) / w[5 + i]);
    }
    test_check(rc == 0 && out.nfound == 5 && worst <= 1e-8 && leak <= 1e-10,
               "locked (deflated) run: finds modes 6..10, orthogonal to the locked 1..5", "rc %d %s, found %d, "
               "worst %.3g, overlap %.3g", rc, err.msg, out.nfound, worst, leak);
    free(out.phi);
    fem_factor_free(F);
    fem_modes_free(md);
    fem_csc_free(Kc); fem_csc_free(Mc);
    free(K); free(M); free(w);
}

/* Dense copy of a symmetric upper-triangle CSC matrix. */
static double *dense_of(const fem_csc *A)
{
    int n = A->n;
    double *D = calloc((size_t)n * n, sizeof *D);
    for (int j = 0; j < n; j++)
        for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
            int i = A->rowind[p];
            D[(size_t)j * n + i] = D[(size_t)i * n + j] = A->val[p];
        }
    return D;
}

/* A real FE model from .inp text: K and M from the assembly, densified for the oracle. */
static void case_inp(const char *name, char *text, int nev, int rigid)
{
    fem_model *m = NULL;
    fem_system *s = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(text, "model.inp", NULL, &m, &err);
    free(text);
    fem_assembly_opts ao = { .want_mass = 1 };
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, &err);
    char buf[160];
    snprintf(buf, sizeof buf, "%s: read and assembled", name);
    test_check(rc == 0, buf, "%s", err.msg);
    if (!rc) {
        double *K = dense_of(s->K), *M = dense_of(s->M);
        int n = s->neq;
        double *w = malloc((size_t)n * sizeof *w);
        int info = dense_eigs(K, M, n, w);
        snprintf(buf, sizeof buf, "%s: dense oracle (%d DOF)", name, n);
        test_check(info == 0, buf, "info %d", info);
        if (info == 0) compare(name, K, M, n, nev, w, n, rigid ? w[rigid] : 1e-12);
        free(w); free(K); free(M);
    }
    fem_system_free(s);
    fem_model_free(m);
}

int main(void)
{
    test_plan(59);
    case_chain();
    case_random(0);
    case_random(1);
    case_free_free();
    case_double();
    case_triple();
    case_singular_mass();
    case_all_modes();
    case_locked();
    case_inp("B31 cantilever from .inp", mt_beam(30, 1.0, 0.02, 2.1e11, 0.3, 7850, "CF"), 5, 0);
    case_inp("free-free S4 plate 6x6 from .inp (six rigid modes)", mt_plate(6, 1.0, 0.01, 2.1e11, 0.3, 7850, 0), 10, 6);
    case_inp("SS S4 plate 6x6 from .inp", mt_plate(6, 1.0, 0.01, 2.1e11, 0.3, 7850, 1), 8, 0);
    return test_summary();
}
