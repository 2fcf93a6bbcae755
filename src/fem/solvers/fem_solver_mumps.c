/* MUMPS behind FEM_FACTOR_LDLT (see fem_solver_mumps.h). The matrix goes in as the
 * coordinates of its upper triangle (SYM = 2: general symmetric, with pivoting); MUMPS
 * keeps its own copy of the factors, so one analysis and factorisation serve any number
 * of solves. Null-pivot detection (ICNTL(24)) turns an exactly singular K - sigma*M into
 * an error. Nothing is printed: MUMPS' output streams are switched off. */
#include "fem/solvers/fem_solver_mumps.h"
#include <dmumps_c.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"

#define JOB_INIT -1
#define JOB_END -2
#define JOB_FACTORISE 2
#define JOB_SOLVE 3
#define JOB_ANALYSE_FACTORISE 4
#define USE_COMM_WORLD -987654

struct fem_mumps {
    DMUMPS_STRUC_C id;
    MUMPS_INT *irn, *jcn;
    int n;
};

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

static int run(fem_mumps *mu, const fem_csc *A, int job, fem_factor_stats *st, fh_error *err)
{
    mu->id.a = A->val;
    mu->id.job = job;
    double t0 = fh_now();
    int prev = fem_blas_threads(0);     /* a factorisation: the program's BLAS threads */
    dmumps_c(&mu->id);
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
    st->nnz_factor = mu->id.infog[28] >= 0 ? mu->id.infog[28] : -1e6 * mu->id.infog[28];
    return 0;
}

/* The MUMPS instance with fehybrid's settings (see the top of the file). */
static void init(fem_mumps *mu)
{
    mu->id.comm_fortran = USE_COMM_WORLD;
    mu->id.par = 1;
    mu->id.sym = 2;
    mu->id.job = JOB_INIT;
    dmumps_c(&mu->id);
    mu->id.icntl[0] = mu->id.icntl[1] = mu->id.icntl[2] = -1;   /* no output streams */
    mu->id.icntl[3] = 0;
    mu->id.icntl[6] = 7;     /* ICNTL(7): ordering chosen by MUMPS */
    mu->id.icntl[13] = 60;   /* ICNTL(14): room for the extra fill of pivoting, percent */
    mu->id.icntl[23] = 1;    /* ICNTL(24): detect null pivots (exactly singular matrices; a
                                shift within rounding of an eigenvalue passes, and the
                                modal solve's own checks catch what follows from it) */
}

int fem_mumps_new(const fem_csc *A, fem_mumps **out, fem_factor_stats *st, fh_error *err)
{
    *out = NULL;
    fem_mumps *mu = calloc(1, sizeof *mu);
    if (!mu) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    init(mu);
    int rc = set_pattern(mu, A, err);
    if (!rc) rc = run(mu, A, JOB_ANALYSE_FACTORISE, st, err);
    st->analyse_s = 0;       /* analysis and factorisation are timed together */
    if (rc) { fem_mumps_free(mu); return rc; }
    *out = mu;
    return 0;
}

/* Why a separate entry: a Sturm count needs only the signs of the pivots, so MUMPS is
 * told to discard each front's factors once eliminated (ICNTL(31) = 1): the memory held
 * is the active fronts' stack, not the whole factor, so the count can run beside the
 * shift-invert factorisation of the modes without doubling the peak. */
int fem_mumps_inertia(const fem_csc *A, int *negative, fem_factor_stats *st, fh_error *err)
{
    fem_mumps *mu = calloc(1, sizeof *mu);
    if (!mu) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    init(mu);
    mu->id.icntl[30] = 1;    /* ICNTL(31): discard the factors */
    double t0 = fh_now();
    int rc = set_pattern(mu, A, err);
    if (!rc) rc = run(mu, A, 1, st, err);
    double ta = fh_now() - t0;
    if (!rc) rc = run(mu, A, JOB_FACTORISE, st, err);
    st->analyse_s = ta;
    if (!rc) *negative = st->negative_pivots;
    fem_mumps_free(mu);
    return rc;
}

int fem_mumps_refactor(fem_mumps *mu, const fem_csc *A, int same_pattern, fem_factor_stats *st, fh_error *err)
{
    if (same_pattern) return run(mu, A, JOB_FACTORISE, st, err);
    int rc = set_pattern(mu, A, err);
    return rc ? rc : run(mu, A, JOB_ANALYSE_FACTORISE, st, err);
}

int fem_mumps_solve(fem_mumps *mu, const double *B, double *X, int nrhs, fh_error *err)
{
    if (X != B) memmove(X, B, (size_t)mu->n * nrhs * sizeof *X);
    mu->id.rhs = X;
    mu->id.nrhs = nrhs;
    mu->id.lrhs = mu->n;
    mu->id.icntl[19] = 0;    /* ICNTL(20): dense right-hand sides */
    mu->id.icntl[20] = 0;    /* ICNTL(21): solution returned in rhs */
    mu->id.job = JOB_SOLVE;
    dmumps_c(&mu->id);
    if (mu->id.infog[0] < 0)
        return fh_fail(err, FH_EXIT_FAILED, "indefinite solve failed (MUMPS INFOG(1) = %d)", mu->id.infog[0]);
    return 0;
}

void fem_mumps_free(fem_mumps *mu)
{
    if (!mu) return;
    mu->id.job = JOB_END;
    dmumps_c(&mu->id);
    free(mu->irn); free(mu->jcn);
    free(mu);
}
