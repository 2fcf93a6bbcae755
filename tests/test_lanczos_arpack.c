/* fem_modes_solve against ARPACK (dsaupd/dseupd, shift-invert mode 3, bmat = 'G') as a
 * second oracle that shares none of our Lanczos code: the same kinds of small models as
 * the dense test, and 100 modes out of one run on a grid model of 3000 DOF (too big for a
 * dense solve in a test), with every check of fem_modes passing, by the default block
 * Lanczos and again with blocks of 8 and single vectors. ARPACK's operator uses a
 * CHOLMOD factorisation of K - sigma M through fem_solver.h. */
#include <stdio.h>
#include "fem/eigensolver/fem_modes.h"
#include "fem/solvers/fem_solver.h"
#include "lanczos_testmodels.h"
#include "testlib.h"
#include "util/progress.h"

/* Fortran interfaces of Debian's libarpack2 (gfortran: trailing hidden string lengths). */
void dsaupd_(int *ido, const char *bmat, const int *n, const char *which, const int *nev,
             const double *tol, double *resid, const int *ncv, double *v, const int *ldv,
             int *iparam, int *ipntr, double *workd, double *workl, const int *lworkl, int *info,
             size_t lbmat, size_t lwhich);
void dseupd_(const int *rvec, const char *howmny, int *select, double *d, double *z,
             const int *ldz, const double *sigma, const char *bmat, const int *n,
             const char *which, const int *nev, const double *tol, double *resid, const int *ncv,
             double *v, const int *ldv, int *iparam, int *ipntr, double *workd, double *workl,
             const int *lworkl, int *info, size_t lhowmny, size_t lbmat, size_t lwhich);

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The nev eigenvalues of (K, M) nearest sigma (from above, sigma below the spectrum). */
static int arpack_eigs(const fem_csc *K, const fem_csc *M, double sigma, int nev, double *d)
{
    int n = K->n, ncv = 2 * nev + 20 < n ? 2 * nev + 20 : n, ldv = n, ido = 0, info = 0;
    int lworkl = ncv * (ncv + 8), iparam[11] = { 0 }, ipntr[11] = { 0 };
    double tol = 0.0;
    double *resid = calloc(n, 8), *v = calloc((size_t)n * ncv, 8), *workd = calloc(3 * (size_t)n, 8);
    double *workl = calloc(lworkl, 8), *tmp = calloc(n, 8);
    fem_factor *F = NULL;
    fh_error err = { 0 };
    if (fem_factor_new(K, M, sigma, FEM_FACTOR_LDLT, &F, NULL, &err)) { info = -999; goto done; }
    iparam[0] = 1; iparam[2] = 3000; iparam[6] = 3;
    for (;;) {
        dsaupd_(&ido, "G", &n, "LM", &nev, &tol, resid, &ncv, v, &ldv, iparam, ipntr, workd,
                workl, &lworkl, &info, 1, 2);
        double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
        if (ido == -1) { fem_csc_symv(M, x, tmp); fem_factor_solve(F, tmp, y, 1, &err); }
        else if (ido == 1) fem_factor_solve(F, workd + ipntr[2] - 1, y, 1, &err);
        else if (ido == 2) fem_csc_symv(M, x, y);
        else break;
    }
    if (info < 0) goto done;
    int rvec = 0, *sel = calloc(ncv, sizeof *sel);
    dseupd_(&rvec, "A", sel, d, v, &ldv, &sigma, "G", &n, "LM", &nev, &tol, resid, &ncv, v, &ldv,
            iparam, ipntr, workd, workl, &lworkl, &info, 1, 1, 2);
    free(sel);
    qsort(d, nev, sizeof *d, cmp_dbl);
done:
    fem_factor_free(F);
    free(resid); free(v); free(workd); free(workl); free(tmp);
    return info;
}

static void compare(const char *name, fem_csc *K, fem_csc *M, int nev, double sigma, double rigid_abs, int block)
{
    double *d = calloc(nev, sizeof *d);
    char buf[200];
    double t0 = fh_now();
    int info = arpack_eigs(K, M, sigma, nev, d);
    double t_arpack = fh_now() - t0;
    snprintf(buf, sizeof buf, "%s: ARPACK oracle converges", name);
    test_check(info == 0, buf, "info %d", info);
    fem_modes_opts o = { .nev = nev, .quiet = 1, .block = block };
    fem_modes *md = NULL;
    fh_error err = { 0 };
    t0 = fh_now();
    int rc = fem_modes_solve(K, M, &o, &md, &err);
    double t_ours = fh_now() - t0;
    snprintf(buf, sizeof buf, "%s: %d modes in one run", name, nev);
    test_check(rc == 0 && md && md->nev == nev, buf, "rc %d %s", rc, err.msg);
    if (rc == 0 && info == 0) {
        double worst = 0, maxres = 0;
        for (int i = 0; i < nev; i++) {
            double e = fabs(md->omega2[i] - d[i]);
            double rel = fabs(d[i]) > rigid_abs ? e / fabs(d[i]) : e / rigid_abs;
            if (!(rel <= worst)) worst = rel;
            if (!(md->residual[i] <= maxres)) maxres = md->residual[i];
        }
        snprintf(buf, sizeof buf, "%s: eigenvalues match ARPACK to 1e-8", name);
        test_check(worst <= 1e-8, buf, "worst relative error %.3g", worst);
        snprintf(buf, sizeof buf, "%s: all checks pass (residual, orthonormality, Sturm)", name);
        test_check(maxres <= 1e-8 && md->max_orth_err <= 1e-10 && md->sturm_count >= nev &&
                   md->sturm_shift > md->omega2[nev - 1], buf,
                   "residual %.3g, orth %.3g, sturm %d at %.6g", maxres, md->max_orth_err,
                   md->sturm_count, md->sturm_shift);
        printf("  %s: n %d, %d vectors in %d block solves of %d, %d restarts; ours %.3f s, ARPACK %.3f s\n",
               name, K->n, md->nsolves, md->nblocks, md->block, md->restarts, t_ours, t_arpack);
    }
    fem_modes_free(md);
    free(d);
}

static void dense_case(const char *name, double *K, double *M, int n, int nev, double sigma, double rigid_abs)
{
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    compare(name, Kc, Mc, nev, sigma, rigid_abs, 0);
    fem_csc_free(Kc); fem_csc_free(Mc);
}

int main(void)
{
    test_plan(24);
    int n = 150;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_chain(K, M, n, 1, 0, n, 1e4);
    dense_case("chain fixed-free", K, M, n, 12, -1.0, 1e-12);
    memset(K, 0, (size_t)n * n * 8); memset(M, 0, (size_t)n * n * 8);
    tm_random_spd(K, n, 6, 1.0);
    tm_random_spd(M, n, 2, 0.01);
    dense_case("random K, banded M", K, M, n, 20, -1.0, 1e-12);
    memset(K, 0, (size_t)n * n * 8); memset(M, 0, (size_t)n * n * 8);
    tm_chain(K, M, 80, 0, 0, n, 1e3);
    for (int i = 80; i < n; i++) { K[(size_t)i * n + i] = 1e9; M[(size_t)i * n + i] = 1; }
    dense_case("free-free chain (rigid mode)", K, M, n, 8, -0.1, 1e-3);
    free(K); free(M);

    fem_csc *Kg, *Mg;
    tm_grid(60, 50, &Kg, &Mg);
    compare("grid 60x50, 100 modes", Kg, Mg, 100, -1e-4, 1e-12, 0);
    compare("grid 60x50, 100 modes, blocks of 8", Kg, Mg, 100, -1e-4, 1e-12, 8);
    compare("grid 60x50, 100 modes, single vectors", Kg, Mg, 100, -1e-4, 1e-12, 1);
    fem_csc_free(Kg); fem_csc_free(Mg);
    return test_summary();
}
