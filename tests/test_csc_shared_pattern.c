/* K, M and K - sigma M on one pattern held once (fem_csc_new_sharing):
 * - the assembly gives M K's very arrays, and so does K - sigma M (fem_csc_add), whose
 *   values equal the merge of two separately held patterns exactly;
 * - the pattern lives as long as the last matrix that holds it: M and K - sigma M are
 *   still right after K is freed (AddressSanitizer, make test SAN=1, sees any read of
 *   freed memory), and freeing all of them in any order frees it once;
 * - a factorisation of K - sigma M from shared patterns solves to the dense LAPACK answer,
 *   and a refactorisation at another shift keeps its analysis (same pattern);
 * - a system grown by fem_system_extend keeps M on the grown K's pattern, and its
 *   frequencies equal those of the system assembled whole. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/fem_static.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_modal.h"
#include "fem/solvers/fem_solver.h"
#include "modes_testinp.h"
#include "testlib.h"

static fem_system *assemble(const char *text, fem_model **mout)
{
    fem_model *m = NULL;
    fem_system *s = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(text, "plate.inp", NULL, &m, &err);
    fem_assembly_opts ao = { .want_mass = 1 };
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, &err);
    if (rc) printf("  error: %s\n", err.msg);
    *mout = m;
    return s;
}

/* Dense symmetric n x n (row-major) of an upper-triangle matrix. */
static double *dense(const fem_csc *A)
{
    int n = A->n;
    double *D = calloc((size_t)n * n, sizeof *D);
    for (int j = 0; j < n; j++)
        for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
            int i = A->rowind[p];
            D[(size_t)i * n + j] = D[(size_t)j * n + i] = A->val[p];
        }
    return D;
}

/* The largest relative difference of x from the dense solve of A x = b. */
static double solve_error(const fem_csc *A, const double *b, const double *x)
{
    int n = A->n, *ipiv = malloc(sizeof(int) * (size_t)n);
    double *D = dense(A), *xd = malloc(sizeof(double) * (size_t)n), worst = 0, scale = 0;
    memcpy(xd, b, sizeof(double) * (size_t)n);
    int info = LAPACKE_dsysv(LAPACK_ROW_MAJOR, 'U', n, 1, D, n, ipiv, xd, 1);
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs(xd[i]));
    for (int i = 0; i < n; i++) worst = fmax(worst, fabs(x[i] - xd[i]) / scale);
    free(D); free(xd); free(ipiv);
    return info ? INFINITY : worst;
}

static void shared_matrices(void)
{
    fem_model *m = NULL;
    char *text = mt_plate(6, 1.0, 0.01, 2.1e11, 0.3, 7850, 1);
    fem_system *s = assemble(text, &m);
    free(text);
    test_check(s && s->M, "plate of S4: assembled with M", "");
    if (!s || !s->M) { for (int k = 0; k < 6; k++) test_skip("shared pattern", "no system"); fem_model_free(m); return; }
    fem_csc *K = s->K, *M = s->M;
    int n = K->n;
    size_t nnz = fem_csc_nnz(K);
    test_check(fem_csc_same_arrays(K, M) && K->pattern_refs && *K->pattern_refs == 2,
               "the assembly puts M on K's arrays (two holders)", "refs %d", K->pattern_refs ? *K->pattern_refs : 0);

    double sigma = 1234.5;
    fem_csc *A = fem_csc_add(K, -sigma, M);
    fem_csc *Kc = fem_csc_copy(K), *Mc = fem_csc_copy(M);
    fem_csc *Ac = fem_csc_add(Kc, -sigma, Mc);     /* two patterns held apart: the merge */
    int same = A && Ac && fem_csc_same_arrays(A, K) && fem_csc_nnz(Ac) == nnz &&
               !memcmp(A->val, Ac->val, nnz * sizeof *A->val) && !memcmp(Ac->rowind, K->rowind, nnz * sizeof(int));
    test_check(same && *K->pattern_refs == 3, "K - sigma M shares the pattern (three holders), values equal the merge's "
               "bit for bit", "refs %d", *K->pattern_refs);

    /* K goes first: M and A must keep the pattern */
    s->K = NULL;
    fem_csc_free(K);
    double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    double *yc = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) x[i] = sin(0.37 * i + 0.1);
    fem_csc_symv(M, x, y);
    fem_csc_symv(Mc, x, yc);
    test_check(!memcmp(y, yc, sizeof(double) * (size_t)n) && *M->pattern_refs == 2,
               "after K is freed, M's product is unchanged (two holders left)", "");

    /* a factorisation of the shared-pattern matrices, and a refactorisation at another shift */
    fem_csc *K2 = fem_csc_add(A, sigma, M);     /* K again, on the shared pattern */
    fem_factor *F = NULL;
    fh_error err = { 0 };
    int rc = fem_factor_new(K2, M, sigma, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) rc = fem_factor_solve(F, x, y, 1, &err);
    double e = rc ? INFINITY : solve_error(Ac, x, y);
    test_check(e < 1e-10, "LL^T of K - sigma M from shared patterns solves as dense LAPACK", "rel err %.3g %s", e,
               rc ? err.msg : "");
    double analyse0 = rc ? 0 : fem_factor_get_stats(F)->analyse_s;
    rc = rc ? rc : fem_factor_refactor(F, K2, M, 0.5 * sigma, NULL, &err);
    fem_csc *A2 = fem_csc_add(Kc, -0.5 * sigma, Mc);
    if (!rc) rc = fem_factor_solve(F, x, y, 1, &err);
    e = rc ? INFINITY : solve_error(A2, x, y);
    test_check(e < 1e-10 && fem_factor_get_stats(F)->analyse_s == analyse0,
               "a refactorisation at another shift keeps the analysis and solves as dense LAPACK", "rel err %.3g", e);
    fem_factor_free(F);

    /* the rest freed in another order: the pattern goes with the last holder */
    fem_csc_free(M); s->M = NULL;
    fem_csc_free(K2);
    test_check(*A->pattern_refs == 1, "one holder left after M and the second K", "refs %d", *A->pattern_refs);
    fem_csc_free(A);
    fem_csc_free(A2); fem_csc_free(Ac); fem_csc_free(Kc); fem_csc_free(Mc);
    free(x); free(y); free(yc);
    fem_system_free(s);
    fem_model_free(m);
}

/* Frequencies of the first nev modes of s. */
static int freqs(const fem_model *m, const fem_system *s, int nev, double *f)
{
    fem_modes *md = NULL;
    fh_error err = { 0 };
    fem_modes_opts o = { .nev = nev, .quiet = 1 };
    int rc = fem_modal_solve(m, s, &o, &md, &err);
    if (!rc) for (int i = 0; i < nev; i++) f[i] = md->freq_hz[i];
    else printf("  error: %s\n", err.msg);
    fem_modes_free(md);
    return rc;
}

/* A plate, then the same plate with a row of elements more, grown from the first system
 * (fem_system_extend, taking its arrays): M must follow K onto the grown pattern. */
static void grown_system(void)
{
    fem_model *m0 = NULL, *m1 = NULL;
    char *t0 = mt_plate(6, 1.0, 0.01, 2.1e11, 0.3, 7850, 1);
    fem_system *s0 = assemble(t0, &m0);
    free(t0);
    char *t1 = mt_plate(6, 1.0, 0.01, 2.1e11, 0.3, 7850, 1), *step = strstr(t1, "*STEP");
    mt_buf b = { 0 };
    *step = 0;                                   /* a post of B31 under the plate's centre (node 25) */
    mt_printf(&b, "%s*NODE\n1000, 0.5, 0.5, -0.3\n*ELEMENT, TYPE=B31, ELSET=POST\n1000, 25, 1000\n"
              "*BEAM SECTION, ELSET=POST, MATERIAL=STEEL, SECTION=RECT\n0.02, 0.02\n1, 0, 0\n", t1);
    *step = '*';
    mt_printf(&b, "%s", step);
    free(t1);
    fem_system *whole = assemble(b.s, &m1);
    fem_system *grown = NULL;
    fh_error err = { 0 };
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = s0 && whole ? fem_system_extend(s0, 1, m0->nelem, m0->nbc, m1, NULL, &ao, &grown, &err) : -1;
    double fw[4], fg[4];
    int ok = rc == 0 && grown && grown->M && fem_csc_same_arrays(grown->K, grown->M) && grown->K->n > s0->neq;
    test_check(ok, "a system grown in place keeps M on the grown K's arrays", "%s", rc ? err.msg : "");
    ok = ok && !freqs(m1, whole, 4, fw) && !freqs(m1, grown, 4, fg);
    double worst = 0;
    for (int i = 0; ok && i < 4; i++) worst = fmax(worst, fabs(fg[i] - fw[i]) / fw[i]);
    test_check(ok && worst < 1e-12, "its first four frequencies equal the whole system's", "worst rel diff %.3g", worst);
    fem_system_free(grown); fem_system_free(whole); fem_system_free(s0);
    fem_model_free(m0); fem_model_free(m1);
    free(b.s);
}

int main(void)
{
    test_plan(9);
    shared_matrices();
    grown_system();
    return test_summary();
}
