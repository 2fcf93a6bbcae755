/* Sturm counts (see fem_inertia.h): MUMPS' multifrontal LDL^T with pivoting reports the
 * number of negative pivots, which for a symmetric matrix factorised with 1x1 and 2x2
 * pivots is its number of negative eigenvalues. Only the count is wanted, so the factors
 * are discarded as they are made (fem_mumps_inertia): the count costs the factorisation's
 * time but not the memory of a second factor beside the one the modes solve with. */
#include "fem/solvers/fem_inertia.h"
#include "fem/solvers/fem_solver_mumps.h"

int fem_inertia(const fem_csc *K, const fem_csc *M, double sigma, int *negative, fem_factor_stats *st,
                fh_error *err)
{
    fem_factor_stats tmp;
    if (!st) st = &tmp;
    fem_csc *A = NULL;
    if (M && sigma != 0.0) {
        if (M->n != K->n) return fh_fail(err, FH_EXIT_FAILED, "K and M differ in size (%d, %d)", K->n, M->n);
        A = fem_csc_add(K, -sigma, M);
        if (!A) return fh_fail(err, FH_EXIT_FAILED, "out of memory forming K - sigma*M");
    }
    int rc = fem_mumps_inertia(A ? A : K, negative, st, err);
    fem_csc_free(A);
    return rc;
}
