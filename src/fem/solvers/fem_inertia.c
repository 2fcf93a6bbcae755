/* Sturm counts (see fem_inertia.h): the LDLT factorisation of fem_solver (MUMPS,
 * multifrontal, with pivoting) reports the number of negative pivots, which for a
 * symmetric matrix factorised with 1x1 and 2x2 pivots is its number of negative
 * eigenvalues. */
#include "fem/solvers/fem_inertia.h"
#include "fem/solvers/fem_solver.h"

int fem_inertia(const fem_csc *K, const fem_csc *M, double sigma, int *negative, fh_error *err)
{
    fem_factor *F = NULL;
    int rc = fem_factor_new(K, M, sigma, FEM_FACTOR_LDLT, &F, NULL, err);
    if (rc) return rc;
    *negative = fem_factor_get_stats(F)->negative_pivots;
    fem_factor_free(F);
    return 0;
}
