/* Sparse symmetric factorisation of A = K - sigma*M, one interface over two libraries:
 * LLT is CHOLMOD's supernodal Cholesky (A positive definite), LDLT is MUMPS' multifrontal
 * LDL^T with pivoting (A may be indefinite; it gives the inertia). One factorisation
 * serves many solves (a static step's load cases, every Lanczos iteration, a whole
 * constant-step transient). The ordering is analysed once per pattern (LLT: CHOLMOD's
 * best of AMD and METIS; LDLT: MUMPS' automatic choice, ICNTL(7) = 7) and
 * fem_factor_refactor() keeps that analysis for another shift of the same pattern. */
#ifndef FEM_SOLVER_H
#define FEM_SOLVER_H
#include "fem/solvers/fem_sparse.h"
#include "util/fh_error.h"

typedef struct fem_factor fem_factor;

typedef enum {
    FEM_FACTOR_LLT,    /* supernodal Cholesky: A must be positive definite */
    FEM_FACTOR_LDLT    /* multifrontal LDL^T with pivoting (MUMPS): A may be indefinite; gives
                          the inertia; a singular A is FH_EXIT_BADINPUT */
} fem_factor_kind;

typedef struct fem_factor_stats {
    double analyse_s, factor_s;   /* wall times */
    double flops;                 /* floating-point operations of the numeric factorisation */
    double nnz_factor;            /* entries in the factor */
    int ordering;                 /* LLT: CHOLMOD's ordering code actually used */
    int negative_pivots;          /* LDLT only: negative eigenvalues of A (Sturm count) */
    int zero_pivot_col;           /* column of a zero/negative pivot that stopped it, -1 if none */
    double min_pivot_ratio;       /* LLT: min over columns of L_jj^2 / |A_jj|; a value near machine
                                     precision means a (near-)mechanism. LDLT: +inf (not surveyed) */
    int min_pivot_col;            /* the column (original numbering) where that minimum is */
} fem_factor_stats;

/* Factorises K - sigma*M (M may be NULL: factorises K). On failure, err says so and, for
 * a matrix that is not positive definite under LLT, the column where it broke down is in
 * *bad_col (if bad_col is not NULL) so the caller can name the node and DOF. */
int fem_factor_new(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind,
                   fem_factor **out, int *bad_col, fh_error *err);
/* Re-factorises with a new shift, same pattern, keeping the analysis. */
int fem_factor_refactor(fem_factor *F, const fem_csc *K, const fem_csc *M, double sigma,
                        int *bad_col, fh_error *err);
/* Solves A X = B for nrhs right-hand sides stored column after column (n*nrhs). X may be B. */
int fem_factor_solve(fem_factor *F, const double *B, double *X, int nrhs, fh_error *err);
const fem_factor_stats *fem_factor_get_stats(const fem_factor *F);
int fem_factor_n(const fem_factor *F);
void fem_factor_free(fem_factor *F);
#endif
