/* Private to fem_solver.c: the symmetric indefinite factorisation behind FEM_FACTOR_LDLT,
 * MUMPS' multifrontal LDL^T with 1x1/2x2 pivoting (BLAS-3, numerically stable on an
 * indefinite K - sigma*M, where a factorisation without pivoting is not). */
#ifndef FEM_SOLVER_MUMPS_H
#define FEM_SOLVER_MUMPS_H
#include "fem/solvers/fem_solver.h"

typedef struct fem_mumps fem_mumps;

/* Analyses and factorises A (upper triangle); fills the stats' times, flops, factor size
 * and negative_pivots. A singular A (null pivots) is FH_EXIT_BADINPUT. */
int fem_mumps_new(const fem_csc *A, fem_mumps **out, fem_factor_stats *st, fh_error *err);
/* New values; same_pattern != 0 keeps the analysis. */
int fem_mumps_refactor(fem_mumps *mu, const fem_csc *A, int same_pattern, fem_factor_stats *st, fh_error *err);
/* Inertia only: analyses and factorises A with the factors discarded as they are made;
 * *negative = negative pivots; stats as fem_mumps_new (analyse_s timed apart). */
int fem_mumps_inertia(const fem_csc *A, int *negative, fem_factor_stats *st, fh_error *err);
int fem_mumps_solve(fem_mumps *mu, const double *B, double *X, int nrhs, fh_error *err);
void fem_mumps_free(fem_mumps *mu);
#endif
