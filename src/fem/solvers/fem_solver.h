/* Sparse symmetric factorisation on CHOLMOD. One factorisation of A = K - sigma*M serves
 * many solves (a static step's load cases, every Lanczos iteration, a whole constant-step
 * transient). LLT is CHOLMOD's supernodal Cholesky; LDLT is MUMPS' multifrontal LDL^T. The ordering (METIS or AMD, CHOLMOD's best) is analysed once per pattern
 * and can be reused for another shift through fem_factor_refactor(). */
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
    /* LLT, for the bandwidth bound of a solve (bench/): the entries one triangular solve reads
       (each supernode's lower trapezoid, amalgamation zeros included), the bytes of index
       structure it reads (row indices of the rows below each diagonal block, and the
       supernode, row-pointer and value-pointer arrays), the number of supernodes */
    double solve_entries, solve_index_bytes;
    int nsuper;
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
