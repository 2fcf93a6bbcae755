/* The inertia of K - sigma*M: how many of its eigenvalues are negative, i.e. (Sylvester)
 * how many eigenvalues of K phi = lambda M phi lie below sigma. This is the Sturm count
 * that proves a modal solve missed nothing. It is the inertia of fem_solver's LDLT
 * factorisation (MUMPS' multifrontal symmetric indefinite LDL^T). */
#ifndef FEM_INERTIA_H
#define FEM_INERTIA_H
#include "fem/solvers/fem_solver.h"
#include "util/fh_error.h"

/* *negative = number of negative eigenvalues of K - sigma*M (M may be NULL), counted under
 * the factorisation options fo (the ordering of MUMPS' analysis and the memory budget; NULL:
 * the defaults); st (may be NULL) gets the times (analyse_s, factor_s), flops and factor size. Returns 0;
 * FH_EXIT_BADINPUT when the matrix is numerically singular at sigma (a zero pivot: sigma
 * sits on an eigenvalue; the caller moves it); FH_EXIT_FAILED on other failures. */
int fem_inertia(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo, int *negative,
                fem_factor_stats *st, fh_error *err);
/* The same count with the elimination order given: order[k] = the equation eliminated k-th
 * (0-based), e.g. the modes' LL^T's (fem_factor_order), which orders every matrix of the
 * pattern of K - sigma*M; NULL: as fem_inertia. An order that is not a permutation of the
 * equations is refused (FH_EXIT_FAILED). The count does not depend on the order. */
int fem_inertia_ordered(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo,
                        const int *order, int *negative, fem_factor_stats *st, fh_error *err);
/* The same count on the supernodes of the modes' LL^T (fem_factor_tree, fem_multifrontal.h): no
 * analysis, two threads; when that factorisation refuses a pivot (it does not interchange
 * any), MUMPS counts, with tree->perm as its order. tree NULL: fem_inertia_ordered with
 * order. st->own_ldlt says which counted. */
struct fem_mf_tree;
int fem_inertia_tree(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo,
                     const struct fem_mf_tree *tree, const int *order, int *negative, fem_factor_stats *st,
                     fh_error *err);
/* A fill-reducing order of A's pattern (upper triangle) by CHOLMOD's AMD, or METIS when o is
 * FEM_ORDER_METIS; order[k] = the equation eliminated k-th (n entries). */
int fem_pattern_order(const fem_csc *A, fem_ordering o, int *order, fh_error *err);
#endif
