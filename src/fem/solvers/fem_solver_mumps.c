/* MUMPS behind FEM_FACTOR_LDLT (see fem_solver_mumps.h). The matrix goes in as the
 * coordinates of its upper triangle (SYM = 2: general symmetric, with pivoting); MUMPS
 * keeps its own copy of the factors, so one analysis and factorisation serve any number
 * of solves. Null-pivot detection (ICNTL(24)) turns an exactly singular K - sigma*M into
 * an error. Nothing is printed: MUMPS' output streams are switched off.
 *
 * The analysis and the factorisation are two calls, so that the analysis' estimate of the
 * memory the factorisation needs (INFOG(16), per rank) is checked first (fem_factor_fit.h).
 * Every call goes through fem_mpi_dmumps: in the MPI build the other ranks join it. */
#include "fem/solvers/fem_solver_mumps.h"
#include "fem/solvers/fem_factor_fit.h"
#define FEM_MPI_WANT_MUMPS
#include "fem/solvers/fem_mpi.h"
#include "fem/solvers/fem_solver_ooc.h"
#include <dmumps_c.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"


struct fem_mumps {
    DMUMPS_STRUC_C id;
    MUMPS_INT *irn, *jcn;
    int n;
    int slot;                /* the instance's name on the other MPI ranks */
    int icntl7;              /* ICNTL(7) the analysis uses (from its fem_factor_options' ordering) */
    double mem_available;    /* its options' memory budget (fem_factor_fit.h; 0: the environment) */
};

static void call(fem_mumps *mu, int job)
{
    mu->id.job = job;
    fem_mpi_dmumps(&mu->id, &mu->slot);
}

/* ICNTL(7) for an ordering and its name: fem_ooc_mumps_ordering, fem_ooc_ordering_name
 * (fem_solver_ooc.h), one map for both MUMPS drivers. */
/* MUMPS reports large counts negated, in millions. */
static double big_count(MUMPS_INT v) { return v >= 0 ? (double)v : -1e6 * (double)v; }

/* Row and column indices (1-based) of A's stored entries. */
static int set_pattern(fem_mumps *mu, const fem_csc *A, fh_error *err)
{
    size_t nnz = fem_csc_nnz(A);
    free(mu->irn); free(mu->jcn);
    mu->irn = malloc((nnz ? nnz : 1) * sizeof *mu->irn);
    mu->jcn = malloc((nnz ? nnz : 1) * sizeof *mu->jcn);
    if (!mu->irn || !mu->jcn) return fh_fail(err, FH_EXIT_FAILED, "out of memory for the indefinite factorisation");
    for (int j = 0; j < A->n; j++)
        for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++) { mu->irn[p] = A->rowind[p] + 1; mu->jcn[p] = j + 1; }
    mu->n = A->n;
    mu->id.n = A->n;
    mu->id.nnz = (MUMPS_INT8)nnz;
    mu->id.irn = mu->irn;
    mu->id.jcn = mu->jcn;
    return 0;
}

/* The analysis and its memory check. */
static int analyse(fem_mumps *mu, const fem_csc *A, fem_factor_stats *st, fh_error *err)
{
    mu->id.a = A->val;
    /* ICNTL(7) = 1: the order given in PERM_IN (fem_mumps_inertia_with) */
    mu->id.icntl[6] = mu->id.perm_in ? 1 : mu->icntl7;
    double t0 = fh_now();
    call(mu, JOB_ANALYSE);
    st->analyse_s = fh_now() - t0;
    int info1 = mu->id.infog[0];
    if (info1 == -9 || info1 == -8 || info1 == -13 || info1 == -7)
        return fh_fail(err, FH_EXIT_FAILED, "out of memory in the analysis of the indefinite factorisation "
                       "(%d equations, nnz = %zu)", A->n, fem_csc_nnz(A));
    if (info1 < 0)
        return fh_fail(err, FH_EXIT_FAILED, "the analysis of the indefinite factorisation failed (MUMPS "
                       "INFOG(1) = %d, INFOG(2) = %d)", info1, mu->id.infog[1]);
    int ranks = fem_mpi_size();
    /* INFOG(16): the largest rank's estimate in MB; the ranks on rank 0's host share it */
    double per_rank = 1e6 * mu->id.infog[15];
    st->mem_needed = per_rank * (ranks > 1 ? fem_mpi_local_ranks() : 1);
    st->ordering = mu->id.infog[6];
    fem_fit_sizes sz = { "MUMPS LDL^T", fem_ooc_ordering_name(mu->id.infog[6]), A->n, (double)fem_csc_nnz(A),
                         big_count(mu->id.infog[19]), mu->id.rinfog[0], st->mem_needed, ranks, 0, 0,
                         mu->mem_available };
    return fem_factor_fit_check(&sz, err);
}

static int run(fem_mumps *mu, const fem_csc *A, int job, fem_factor_stats *st, fh_error *err)
{
    mu->id.a = A->val;
    double t0 = fh_now();
    int prev = fem_blas_threads(0);     /* a factorisation: the program's BLAS threads */
    call(mu, job);
    fem_blas_threads(prev);
    st->factor_s = fh_now() - t0;
    st->zero_pivot_col = -1;
    st->min_pivot_ratio = INFINITY;     /* not surveyed: null pivots are detected instead */
    st->min_pivot_col = -1;
    int info1 = mu->id.infog[0], info2 = mu->id.infog[1], nulls = mu->id.infog[27];
    if (info1 == -10 || (info1 >= 0 && nulls > 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "the matrix is singular (%d null pivots): the shift sits on an "
                       "eigenvalue, or a motion has neither stiffness nor mass", nulls > 0 ? nulls : 1);
    if (info1 == -9 || info1 == -8 || info1 == -13)
        return fh_fail(err, FH_EXIT_FAILED, "out of memory in the indefinite factorisation (n = %d)", A->n);
    if (info1 < 0)
        return fh_fail(err, FH_EXIT_FAILED, "the indefinite factorisation failed (MUMPS INFOG(1) = %d, INFOG(2) = %d)",
                       info1, info2);
    st->negative_pivots = mu->id.infog[11];
    st->flops = mu->id.rinfog[2];
    /* INFOG(29): entries in the factors; negative means millions */
    st->nnz_factor = big_count(mu->id.infog[28]);
    return 0;
}

/* A MUMPS instance with fehybrid's settings (see the top of the file) and o's ordering and
 * memory budget (NULL: the defaults). */
static fem_mumps *instance(const fem_factor_options *o)
{
    fem_mumps *mu = calloc(1, sizeof *mu);
    if (!mu) return NULL;
    o = fem_factor_options_or_default(o);
    mu->id.comm_fortran = (MUMPS_INT)fem_mpi_mumps_comm();
    mu->id.par = 1;
    mu->id.sym = 2;
    mu->icntl7 = fem_ooc_mumps_ordering(o->ordering);
    mu->mem_available = o->mem_available;
    call(mu, JOB_INIT);
    mu->id.icntl[0] = mu->id.icntl[1] = mu->id.icntl[2] = -1;   /* no output streams */
    mu->id.icntl[3] = 0;
    mu->id.icntl[6] = 7;     /* ICNTL(7): ordering chosen by MUMPS */
    mu->id.icntl[13] = 60;   /* ICNTL(14): room for the extra fill of pivoting, percent */
    mu->id.icntl[23] = 1;    /* ICNTL(24): detect null pivots (exactly singular matrices; a
                                shift within rounding of an eigenvalue passes, and the
                                modal solve's own checks catch what follows from it) */
    return mu;
}

int fem_mumps_new(const fem_csc *A, const fem_factor_options *o, fem_mumps **out, fem_factor_stats *st,
                  fh_error *err)
{
    *out = NULL;
    fem_mumps *mu = instance(o);
    if (!mu) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int rc = set_pattern(mu, A, err);
    if (!rc) rc = analyse(mu, A, st, err);
    if (!rc) rc = run(mu, A, JOB_FACTORISE, st, err);
    if (rc) { fem_mumps_free(mu); return rc; }
    *out = mu;
    return 0;
}

/* Why a separate entry: a Sturm count needs only the signs of the pivots, so MUMPS is
 * told to discard each front's factors once eliminated (ICNTL(31) = 1): the memory held
 * is the active fronts' stack, not the whole factor (measured on the medium bridge: +20 MB
 * against +283 MB with the factors kept, bench/bench_modes.c). */
int fem_mumps_inertia(const fem_csc *A, int *negative, fem_factor_stats *st, fh_error *err)
{
    fem_mumps *mu = instance(NULL);
    if (!mu) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    mu->id.icntl[30] = 1;    /* ICNTL(31): discard the factors */
    int rc = set_pattern(mu, A, err);
    if (!rc) rc = analyse(mu, A, st, err);
    if (!rc) rc = run(mu, A, JOB_FACTORISE, st, err);
    if (!rc) *negative = st->negative_pivots;
    fem_mumps_free(mu);
    return rc;
}

/* The same count with the analysis' knobs set (fem_solver_mumps.h): the ordering (a given
 * one through PERM_IN, or ICNTL(7)), the scaling (ICNTL(8)), the compressed ordering switch
 * (ICNTL(12)) and the workspace margin (ICNTL(14)). None changes the exact inertia: an
 * ordering is a symmetric permutation P A P^T, a symmetric scaling D A D with D > 0 is a
 * congruence (Sylvester), and the margin is memory. The count stays that of MUMPS' LDL^T with
 * threshold pivoting (CNTL(1) left at its default): no BLR, no static pivoting. */
int fem_mumps_inertia_with(const fem_csc *A, const fem_mumps_inertia_opts *o, int *negative,
                           fem_factor_stats *st, fh_error *err)
{
    fem_mumps *mu = instance(o->factor_opts);
    if (!mu) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    MUMPS_INT *perm = NULL;
    mu->id.icntl[30] = 1;    /* ICNTL(31): discard the factors */
    if (o->icntl8 != FEM_MUMPS_KEEP) mu->id.icntl[7] = o->icntl8;
    if (o->icntl12 != FEM_MUMPS_KEEP) mu->id.icntl[11] = o->icntl12;
    if (o->icntl14 != FEM_MUMPS_KEEP) mu->id.icntl[13] = o->icntl14;
    if (o->icntl7 != FEM_MUMPS_KEEP) mu->icntl7 = o->icntl7;
    int rc = 0;
    if (o->order) {
        /* PERM_IN(i): the position (1-based) of variable i in the pivot order */
        perm = malloc((A->n ? (size_t)A->n : 1) * sizeof *perm);
        if (!perm) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory for the given ordering");
        for (int k = 0; !rc && k < A->n; k++) perm[o->order[k]] = k + 1;
        mu->id.perm_in = perm;
    }
    if (!rc) rc = set_pattern(mu, A, err);
    if (!rc) rc = analyse(mu, A, st, err);
    if (!rc) rc = run(mu, A, JOB_FACTORISE, st, err);
    if (!rc) *negative = st->negative_pivots;
    mu->id.perm_in = NULL;
    fem_mumps_free(mu);
    free(perm);
    return rc;
}

int fem_mumps_refactor(fem_mumps *mu, const fem_csc *A, int same_pattern, fem_factor_stats *st, fh_error *err)
{
    if (same_pattern) return run(mu, A, JOB_FACTORISE, st, err);
    int rc = set_pattern(mu, A, err);
    if (!rc) rc = analyse(mu, A, st, err);
    return rc ? rc : run(mu, A, JOB_FACTORISE, st, err);
}

int fem_mumps_solve(fem_mumps *mu, const double *B, double *X, int nrhs, fh_error *err)
{
    if (X != B) memmove(X, B, (size_t)mu->n * nrhs * sizeof *X);
    mu->id.rhs = X;
    mu->id.nrhs = nrhs;
    mu->id.lrhs = mu->n;
    mu->id.icntl[19] = 0;    /* ICNTL(20): dense right-hand sides */
    mu->id.icntl[20] = 0;    /* ICNTL(21): solution returned in rhs */
    call(mu, JOB_SOLVE);
    if (mu->id.infog[0] < 0)
        return fh_fail(err, FH_EXIT_FAILED, "indefinite solve failed (MUMPS INFOG(1) = %d)", mu->id.infog[0]);
    return 0;
}

void fem_mumps_free(fem_mumps *mu)
{
    if (!mu) return;
    call(mu, JOB_END);
    free(mu->irn); free(mu->jcn);
    free(mu);
}
