/* The inertia of K - sigma*M: how many of its eigenvalues are negative, i.e. (Sylvester)
 * how many eigenvalues of K phi = lambda M phi lie below sigma. This is the Sturm count
 * that proves a modal solve missed nothing. It is the inertia of fem_solver's LDLT
 * factorisation (MUMPS' multifrontal symmetric indefinite LDL^T). */
#ifndef FEM_INERTIA_H
#define FEM_INERTIA_H
#include "fem/solvers/fem_solver.h"
#include "util/fh_error.h"

/* *negative = number of negative eigenvalues of K - sigma*M (M may be NULL); st (may be
 * NULL) gets the times (analyse_s, factor_s), flops and factor size. Returns 0;
 * FH_EXIT_BADINPUT when the matrix is numerically singular at sigma (a zero pivot: sigma
 * sits on an eigenvalue; the caller moves it); FH_EXIT_FAILED on other failures. */
int fem_inertia(const fem_csc *K, const fem_csc *M, double sigma, int *negative, fem_factor_stats *st,
                fh_error *err);
#endif
