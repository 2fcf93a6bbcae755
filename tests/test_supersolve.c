/* fehybrid's own supernodal substitutions (src/fem/solvers/fem_supersolve.c) against dense
 * LAPACK (dposv) on a 2-D grid Laplacian with random weights (n = 900, many supernodes, a
 * tree that splits for two threads): every count of right-hand sides the chunking has a
 * path for (1, 2, 3, 4, 5, 8, 9), on one and two threads, CHOLMOD's int and long
 * interfaces; and through fem_factor_solve (fem_solve_set(FEM_SOLVE_OWN)) on the same matrix. */
#include <cholmod.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_supersolve.h"
#include "testlib.h"

enum { G = 30, N = G * G, MAXR = 9 };

static unsigned long rng = 2026;
static double urand(void) { rng = rng * 6364136223846793005UL + 1442695040888963407UL; return (rng >> 11) * (1.0 / 9007199254740992.0); }

/* Upper triangle of a weighted grid Laplacian plus a small diagonal, and its dense copy. */
static fem_csc *grid(double *D)
{
    memset(D, 0, sizeof(double) * N * N);
    for (int y = 0; y < G; y++)
        for (int x = 0; x < G; x++) {
            int i = x + G * y, nb[2] = { x + 1 < G ? i + 1 : -1, y + 1 < G ? i + G : -1 };
            for (int k = 0; k < 2; k++)
                if (nb[k] >= 0) {
                    double w = 0.5 + urand();
                    D[i * N + nb[k]] = D[nb[k] * N + i] = -w;
                    D[i * N + i] += w;
                    D[nb[k] * N + nb[k]] += w;
                }
            D[i * N + i] += 0.01;
        }
    size_t nnz = 0;
    for (int j = 0; j < N; j++) for (int i = 0; i <= j; i++) nnz += D[i * N + j] != 0;
    fem_csc *A = fem_csc_new(N, nnz);
    size_t q = 0;
    for (int j = 0; j < N; j++) {
        for (int i = 0; i <= j; i++) if (D[i * N + j] != 0) { A->rowind[q] = i; A->val[q++] = D[i * N + j]; }
        A->colptr[j + 1] = (int)q;
    }
    return A;
}

/* Largest |x - x_dense| over all right-hand sides, relative to the largest |x_dense|. */
static double rel_diff(const double *x, const double *xd, int nrhs)
{
    double d = 0, m = 0;
    for (int i = 0; i < N * nrhs; i++) { d = fmax(d, fabs(x[i] - xd[i])); m = fmax(m, fabs(xd[i])); }
    return d / m;
}

/* The plan's solves with CHOLMOD's factor of A (int or long interface) on 1 and 2 threads. */
static void direct(const fem_csc *A, int wide, const double *B, const double *Xd, int *split)
{
    cholmod_common c;
    wide ? cholmod_l_start(&c) : cholmod_start(&c);
    c.print = 0;
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_ll = 1;
    cholmod_sparse v = { 0 };
    SuiteSparse_long *lp = NULL, *li = NULL;
    v.nrow = v.ncol = N;
    v.nzmax = fem_csc_nnz(A);
    v.p = A->colptr; v.i = A->rowind; v.x = A->val;
    if (wide) {
        lp = malloc(sizeof *lp * (N + 1)); li = malloc(sizeof *li * v.nzmax);
        for (int j = 0; j <= N; j++) lp[j] = A->colptr[j];
        for (size_t p = 0; p < v.nzmax; p++) li[p] = A->rowind[p];
        v.p = lp; v.i = li;
    }
    v.stype = 1; v.itype = wide ? CHOLMOD_LONG : CHOLMOD_INT; v.xtype = CHOLMOD_REAL; v.dtype = CHOLMOD_DOUBLE;
    v.sorted = v.packed = 1;
    cholmod_factor *L = wide ? cholmod_l_analyze(&v, &c) : cholmod_analyze(&v, &c);
    int ok = L && (wide ? cholmod_l_factorize(&v, L, &c) : cholmod_factorize(&v, L, &c)) && L->is_super;
    static const int nr[7] = { 1, 2, 3, 4, 5, 8, 9 };
    static double X[N * MAXR];
    for (int th = 1; th <= 2; th++) {
        fem_ss *p = ok ? fem_ss_new(L, wide, th) : NULL;
        double worst = p ? 0 : INFINITY;
        for (int q = 0; p && q < 7; q++) {
            memset(X, 0, sizeof X);
            if (fem_ss_solve(p, L, B, X, nr[q])) { worst = INFINITY; break; }
            worst = fmax(worst, rel_diff(X, Xd, nr[q]));
        }
        if (th == 2 && p) *split = fem_ss_threads_used(p);
        char name[96];
        snprintf(name, sizeof name, "%s interface, %d thread%s: 1..9 right-hand sides match dposv to 1e-12",
                 wide ? "long" : "int", th, th > 1 ? "s" : "");
        test_check(worst < 1e-12, name, "largest relative difference %.3g, %zu supernodes", worst,
                   L ? L->nsuper : 0);
        fem_ss_free(p);
    }
    if (L) wide ? cholmod_l_free_factor(&L, &c) : cholmod_free_factor(&L, &c);
    wide ? cholmod_l_finish(&c) : cholmod_finish(&c);
    free(lp); free(li);
}

int main(void)
{
    test_plan(7);
    static double D[N * N], Dc[N * N], B[N * MAXR], Xd[N * MAXR];
    fem_csc *A = grid(D);
    for (int i = 0; i < N * MAXR; i++) B[i] = urand() - 0.5;
    memcpy(Dc, D, sizeof D);
    memcpy(Xd, B, sizeof B);
    /* B and X: n x 9, column after column (LAPACK column-major, leading dimension n) */
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', N, MAXR, Dc, N, Xd, N);
    test_check(info == 0, "dense oracle dposv", "info %d", info);
    int split = 0;
    direct(A, 0, B, Xd, &split);
    test_check(split == 2, "the grid's supernodal tree splits for two threads", "threads used %d", split);
    direct(A, 1, B, Xd, &split);

    fh_error err;
    fem_factor *F = NULL;
    static double X[N * MAXR];
    fem_solve_set(FEM_SOLVE_OWN, 2);
    int rc = fem_factor_new(A, NULL, 0, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) rc = fem_factor_solve(F, B, X, MAXR, &err);
    test_check(rc == 0 && rel_diff(X, Xd, MAXR) < 1e-12, "fem_factor_solve with FEM_SOLVE_OWN matches dposv",
               "rc %d, largest relative difference %.3g", rc, rc ? 0 : rel_diff(X, Xd, MAXR));
    fem_factor_free(F);
    fem_csc_free(A);
    return test_summary();
}
