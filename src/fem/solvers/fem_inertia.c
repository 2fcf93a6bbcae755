/* Sturm counts (see fem_inertia.h): MUMPS' multifrontal LDL^T with pivoting reports the
 * number of negative pivots, which for a symmetric matrix factorised with 1x1 and 2x2
 * pivots is its number of negative eigenvalues. Only the count is wanted, so the factors
 * are discarded as they are made (fem_mumps_inertia_with): the count costs the
 * factorisation's time but not the memory of a second factor beside the one the modes
 * solve with.
 *
 * The settings (bench/bench_solve_bw.c measures them on the girder n = 46 and the full
 * bridge): see defaults() below. */
#include "fem/solvers/fem_inertia.h"
#include "fem/solvers/fem_solver_mumps.h"
#include "fem/solvers/fem_factor_fit.h"
#include "fem/solvers/fem_multifrontal.h"
#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"

/* The count's settings: scaling (ICNTL(8) automatic) and the 60 % margin as every MUMPS
 * factorisation of fehybrid; the ordering is the caller's (fem_inertia_ordered, PERM_IN),
 * else AMD (MUMPS' own, ICNTL(7) = 0) unless --ordering asks METIS or NESDIS. Why AMD and not
 * MUMPS' automatic choice (what --ordering best gives the other LDL^T factorisations): on
 * these shell models the automatic choice is METIS, and METIS' factor costs 1.4x the flops
 * (girder n = 46: 239 against 170 GFLOP, 2.70e8 against 2.21e8 entries) after an analysis
 * several times as long (BENCH_SOLVE_BW_STURM="amd metis" bench_solve_bw times both); AMD
 * also wins the LL^T there (fem_solver.h). The order
 * of the modes' own LL^T costs nothing and is a little better still (163 GFLOP).
 * Scaling off (ICNTL(8) = 0) and a 20 % margin measured the same within the noise of the
 * loaded machine (the -noscale and -ws20 settings of bench_solve_bw), so the defaults stay;
 * none of these changes the exact inertia. */
static fem_mumps_inertia_opts defaults(const int *order, const fem_factor_options *fo)
{
    fem_ordering o = fem_factor_options_or_default(fo)->ordering;
    fem_mumps_inertia_opts d = { .order = order, .icntl7 = o == FEM_ORDER_METIS || o == FEM_ORDER_NESDIS ? 5 : 0,
                                 .icntl8 = FEM_MUMPS_KEEP, .icntl12 = FEM_MUMPS_KEEP, .icntl14 = FEM_MUMPS_KEEP,
                                 .factor_opts = fo };
    return d;
}

/* K - sigma*M, or NULL when there is no shift (K itself); *fail set when it cannot be made. */
static fem_csc *shifted(const fem_csc *K, const fem_csc *M, double sigma, int *fail, fh_error *err)
{
    *fail = 0;
    if (!M || sigma == 0.0) return NULL;
    if (M->n != K->n) { *fail = fh_fail(err, FH_EXIT_FAILED, "K and M differ in size (%d, %d)", K->n, M->n); return NULL; }
    fem_csc *A = fem_csc_add(K, -sigma, M);
    if (!A) *fail = fh_fail(err, FH_EXIT_FAILED, "out of memory forming K - sigma*M");
    return A;
}

/* Every entry of 0..n-1 once. */
static int is_permutation(const int *order, int n)
{
    unsigned char *seen = calloc(n ? (size_t)n : 1, 1);
    int ok = seen != NULL;
    for (int k = 0; ok && k < n; k++) {
        ok = order[k] >= 0 && order[k] < n && !seen[order[k]];
        if (ok) seen[order[k]] = 1;
    }
    free(seen);
    return ok;
}

int fem_pattern_order(const fem_csc *A, fem_ordering o, int *order, fh_error *err)
{
    cholmod_common c;
    cholmod_start(&c);
    c.print = 0;
    c.error_handler = NULL;
    cholmod_sparse v = { 0 };
    v.nrow = v.ncol = (size_t)A->n;
    v.nzmax = fem_csc_nnz(A);
    v.p = A->colptr;
    v.i = A->rowind;
    v.x = A->val;
    v.stype = 1;
    v.itype = CHOLMOD_INT;
    v.xtype = CHOLMOD_PATTERN;
    v.dtype = CHOLMOD_DOUBLE;
    v.sorted = 1;
    v.packed = 1;
    int ok = o == FEM_ORDER_METIS ? cholmod_metis(&v, NULL, 0, 1, order, &c) : cholmod_amd(&v, NULL, 0, order, &c);
    int status = c.status;
    cholmod_finish(&c);
    if (!ok) return fh_fail(err, FH_EXIT_FAILED, "ordering the Sturm count's matrix failed (CHOLMOD status %d)", status);
    return 0;
}

int fem_inertia_ordered(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo,
                        const int *order, int *negative, fem_factor_stats *st, fh_error *err)
{
    fem_factor_stats tmp;
    if (!st) st = &tmp;
    if (order && !is_permutation(order, K->n))
        return fh_fail(err, FH_EXIT_FAILED, "the ordering given to the Sturm count is not a permutation of %d equations", K->n);
    int rc;
    fem_csc *A = shifted(K, M, sigma, &rc, err);
    if (rc) return rc;
    fem_mumps_inertia_opts o = defaults(order, fo);
    rc = fem_mumps_inertia_with(A ? A : K, &o, negative, st, err);
    fem_csc_free(A);
    return rc;
}

int fem_inertia_tree(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo,
                     const fem_mf_tree *tree, const int *order, int *negative, fem_factor_stats *st, fh_error *err)
{
    fem_factor_stats tmp;
    if (!st) st = &tmp;
    if (!tree) return fem_inertia_ordered(K, M, sigma, fo, order, negative, st, err);
    fem_mf_result r;
    int rc = fem_mf_inertia(tree, K, M, sigma, 2, &r, err);
    if (rc) return rc;
    if (!r.refused) {
        memset(st, 0, sizeof *st);
        st->factor_s = r.seconds;
        st->flops = r.flops;
        st->mem_needed = (double)r.stack_bytes;
        st->negative_pivots = *negative = r.negative;
        st->zero_pivot_col = st->min_pivot_col = -1;
        st->min_pivot_ratio = INFINITY;
        st->own_ldlt = 1;
        return 0;
    }
    rc = fem_inertia_ordered(K, M, sigma, fo, tree->perm, negative, st, err);
    st->factor_s += r.seconds;   /* the refused attempt's time counts too */
    st->own_ldlt = 0;
    return rc;
}

int fem_inertia(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo, int *negative,
                fem_factor_stats *st, fh_error *err)
{
    return fem_inertia_ordered(K, M, sigma, fo, NULL, negative, st, err);
}
