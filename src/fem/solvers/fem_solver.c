/* CHOLMOD behind fem_solver.h. Why a wrapper: the rest of the FE code sees only fem_csc
 * and plain arrays; CHOLMOD's common block, its printing and its failure codes stay here,
 * and a failure comes back as a column number the caller can turn into "node 17 DOF 2".
 *
 * LLT uses CHOLMOD's supernodal factorisation (BLAS-3, fastest) and needs a positive
 * definite matrix; LDLT, for an indefinite K - sigma*M and its inertia, goes to MUMPS'
 * multifrontal LDL^T with pivoting (fem_solver_mumps.c): CHOLMOD's own LDL^T is
 * simplicial (slow on shells) and does not pivot (unstable on indefinite matrices). */
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_solver_mumps.h"
#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"

struct fem_factor {
    cholmod_common c;
    cholmod_factor *L;
    fem_factor_kind kind;
    fem_csc *owned;          /* K - sigma*M when a copy was needed */
    const fem_csc *A;        /* the matrix factorised (owned or the caller's K) */
    cholmod_sparse view;     /* CHOLMOD header over A's arrays, no copy */
    cholmod_dense *X, *Y, *E;/* solve workspaces reused across solves */
    fem_mumps *mu;           /* LDLT: the indefinite factorisation */
    fem_factor_stats st;
    int n;                   /* equations, fixed for the factor's life */
    int analysed;            /* the analysis (L's symbolic part, or MUMPS') is that of A's pattern */
    int ok;                  /* the last (re)factorisation succeeded: solves are allowed */
};

static void set_view(fem_factor *F)
{
    cholmod_sparse *v = &F->view;
    memset(v, 0, sizeof *v);
    v->nrow = v->ncol = (size_t)F->A->n;
    v->nzmax = fem_csc_nnz(F->A);
    v->p = F->A->colptr;
    v->i = F->A->rowind;
    v->x = F->A->val;
    v->stype = 1;
    v->itype = CHOLMOD_INT;
    v->xtype = CHOLMOD_REAL;
    v->dtype = CHOLMOD_DOUBLE;
    v->sorted = 1;
    v->packed = 1;
}

/* The matrix to factorise: K itself when there is no shift, else a new K - sigma*M in
 * *owned. Touches nothing of the factor, so a failure leaves it as it was. */
static int form_matrix(const fem_csc *K, const fem_csc *M, double sigma, fem_csc **owned,
                       const fem_csc **A, fh_error *err)
{
    *owned = NULL;
    *A = K;
    if (!M || sigma == 0.0) return 0;
    if (M->n != K->n) return fh_fail(err, FH_EXIT_FAILED, "K and M differ in size (%d, %d)", K->n, M->n);
    *owned = fem_csc_add(K, -sigma, M);
    if (!*owned) return fh_fail(err, FH_EXIT_FAILED, "out of memory forming K - sigma*M");
    *A = *owned;
    return 0;
}

/* Makes A (and owned, which the factor now keeps) the factor's matrix, freeing the
 * previous copy only now that nothing points at it. */
static void adopt_matrix(fem_factor *F, fem_csc *owned, const fem_csc *A)
{
    fem_csc_free(F->owned);
    F->owned = owned;
    F->A = A;
    set_view(F);
}

static double diag_of(const fem_csc *A, int j)
{
    long p = fem_csc_find(A, j, j);
    return p >= 0 ? A->val[p] : 0.0;
}

/* Walks the diagonal of the supernodal LL^T for the smallest pivot L_kk^2 relative to the
 * matrix's own diagonal entry: a value near machine precision is the tell-tale of a
 * mechanism that rounding kept from breaking the factorisation down. */
static void pivot_survey(fem_factor *F)
{
    cholmod_factor *L = F->L;
    int n = (int)L->n, ncol = (int)L->minor < n ? (int)L->minor : n;
    const double *x = L->x;
    const int *super = L->super, *pi = L->pi, *px = L->px, *perm = L->Perm;
    F->st.negative_pivots = 0;
    F->st.min_pivot_ratio = INFINITY;
    F->st.min_pivot_col = -1;
    for (int s = 0; s < (int)L->nsuper; s++) {
        int nrow = pi[s + 1] - pi[s];
        for (int k = super[s]; k < super[s + 1] && k < ncol; k++) {
            int off = k - super[s], col = perm ? perm[k] : k;
            double l = x[px[s] + (size_t)off * nrow + off], a = fabs(diag_of(F->A, col));
            double r = a > 0 ? l * l / a : l * l;
            if (r < F->st.min_pivot_ratio) { F->st.min_pivot_ratio = r; F->st.min_pivot_col = col; }
        }
    }
}

/* What one forward (or back) substitution of the supernodal solve reads: per supernode the
 * lower triangle of its diagonal block (dtrsv) and the rows below it (dgemv) with their row
 * indices (the gather/scatter), and the three nsuper+1 arrays that locate supernodes. */
static void solve_survey(fem_factor *F)
{
    const cholmod_factor *L = F->L;
    const int *super = L->super, *pi = L->pi;
    double e = 0, idx = 3.0 * sizeof(int) * ((double)L->nsuper + 1);
    for (size_t s = 0; s < L->nsuper; s++) {
        double ncol = super[s + 1] - super[s], nrow = pi[s + 1] - pi[s];
        e += ncol * (ncol + 1) / 2 + (nrow - ncol) * ncol;
        idx += sizeof(int) * (nrow - ncol);
    }
    F->st.solve_entries = e;
    F->st.solve_index_bytes = idx;
    F->st.nsuper = (int)L->nsuper;
}

static int numeric(fem_factor *F, int *bad_col, fh_error *err)
{
    double t0 = fh_now();
    int prev = fem_blas_threads(0);
    cholmod_factorize(&F->view, F->L, &F->c);
    fem_blas_threads(prev);
    F->st.factor_s = fh_now() - t0;
    F->st.zero_pivot_col = -1;
    F->ok = 0;
    if (F->c.status == CHOLMOD_OUT_OF_MEMORY)
        return fh_fail(err, FH_EXIT_FAILED, "out of memory in the sparse factorisation (n = %d)", F->A->n);
    if (F->c.status < 0)
        return fh_fail(err, FH_EXIT_FAILED, "sparse factorisation failed (CHOLMOD status %d)", F->c.status);
    pivot_survey(F);
    if (F->L->minor < F->L->n) {
        int col = F->L->Perm ? ((int *)F->L->Perm)[F->L->minor] : (int)F->L->minor;
        F->st.zero_pivot_col = col;
        if (bad_col) *bad_col = col;
        return fh_fail(err, FH_EXIT_BADINPUT,
                       "the matrix is not positive definite: the factorisation broke down at equation %d", col);
    }
    F->ok = 1;
    F->st.flops = F->c.fl;
    F->st.nnz_factor = F->c.lnz;
    if (F->L->is_super) solve_survey(F);
    return 0;
}

/* The ordering and symbolic factorisation of A's pattern (replacing any earlier one). */
static int analyse(fem_factor *F, fh_error *err)
{
    F->analysed = 0;
    if (F->L) cholmod_free_factor(&F->L, &F->c);
    double t0 = fh_now();
    F->L = cholmod_analyze(&F->view, &F->c);
    F->st.analyse_s = fh_now() - t0;
    if (!F->L) return fh_fail(err, FH_EXIT_FAILED, "sparse analysis (ordering) failed for n = %d", F->n);
    F->st.ordering = F->c.method[F->c.selected].ordering;
    F->analysed = 1;
    return 0;
}

int fem_factor_new(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind,
                   fem_factor **out, int *bad_col, fh_error *err)
{
    *out = NULL;
    if (bad_col) *bad_col = -1;
    fem_factor *F = calloc(1, sizeof *F);
    if (!F) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    F->kind = kind;
    cholmod_start(&F->c);
    F->c.print = 0;                     /* never print: errors come back to the caller */
    F->c.error_handler = NULL;
    F->c.supernodal = CHOLMOD_SUPERNODAL;
    F->c.final_ll = 1;
    F->c.quick_return_if_not_posdef = 1;
    F->n = K->n;
    fem_csc *owned;
    const fem_csc *A;
    int rc = form_matrix(K, M, sigma, &owned, &A, err);
    if (rc) { fem_factor_free(F); return rc; }
    adopt_matrix(F, owned, A);
    if (kind == FEM_FACTOR_LDLT) {
        rc = fem_mumps_new(F->A, &F->mu, &F->st, err);
        if (rc) { fem_factor_free(F); return rc; }
        F->analysed = F->ok = 1;
        *out = F;
        return 0;
    }
    if ((rc = analyse(F, err)) || (rc = numeric(F, bad_col, err))) { fem_factor_free(F); return rc; }
    *out = F;
    return 0;
}

static int same_pattern(const fem_csc *a, const fem_csc *b)
{
    if (a->n != b->n || fem_csc_nnz(a) != fem_csc_nnz(b)) return 0;
    return !memcmp(a->colptr, b->colptr, ((size_t)a->n + 1) * sizeof *a->colptr) &&
           !memcmp(a->rowind, b->rowind, fem_csc_nnz(a) * sizeof *a->rowind);
}

/* See fem_solver.h for what a failure leaves. The previous matrix is compared with the
 * new one before it is let go, and let go only once the factor points at the new one. */
int fem_factor_refactor(fem_factor *F, const fem_csc *K, const fem_csc *M, double sigma,
                        int *bad_col, fh_error *err)
{
    if (bad_col) *bad_col = -1;
    F->ok = 0;                        /* until this factorisation succeeds */
    if (K->n != F->n)
        return fh_fail(err, FH_EXIT_FAILED, "re-factorisation: %d equations, the factorisation has %d", K->n, F->n);
    fem_csc *owned;
    const fem_csc *A;
    int rc = form_matrix(K, M, sigma, &owned, &A, err);
    if (rc) return rc;
    int keep = F->analysed && same_pattern(F->A, A);
    adopt_matrix(F, owned, A);
    if (F->mu) {
        F->analysed = 0;              /* MUMPS re-analyses when the pattern changed */
        rc = fem_mumps_refactor(F->mu, F->A, keep, &F->st, err);
        F->analysed = F->ok = rc == 0;
        return rc;
    }
    if (!keep && (rc = analyse(F, err))) return rc;
    return numeric(F, bad_col, err);
}

/* BLAS threads per operation (issue 10; see fem_solver.h). A supernodal solve is bound by
 * memory bandwidth, with small dense blocks per supernode, and the Lanczos vector work
 * (dgemm of n x 50 by 50 x 4) is too: on this 2-core machine under load a second BLAS
 * thread made a solve 1.7-2x slower (bench/bench_modes.c prints the table), and OpenBLAS'
 * idle thread spins in sched_yield between calls. So solves run on FEM_SOLVE_BLAS_THREADS
 * threads, and only the factorisations (large BLAS-3 fronts) on the count the program
 * started with. */
#define FEM_SOLVE_BLAS_THREADS 1
static int solve_threads = FEM_SOLVE_BLAS_THREADS;
int openblas_get_num_threads(void);
void openblas_set_num_threads(int n);
int fem_blas_threads(int n)
{
    static int initial = 0;
    int prev = openblas_get_num_threads();
    if (initial == 0) initial = prev;
    if (n <= 0) n = initial;
    if (n != prev) openblas_set_num_threads(n);
    return prev;
}

int fem_blas_solve_threads(int n)
{
    int prev = solve_threads;
    if (n > 0) solve_threads = n;
    return prev;
}

static int cholmod_solve_x(fem_factor *F, const double *B, double *X, int nrhs, fh_error *err);

int fem_factor_solve(fem_factor *F, const double *B, double *X, int nrhs, fh_error *err)
{
    int prev = fem_blas_threads(solve_threads);
    int rc = cholmod_solve_x(F, B, X, nrhs, err);
    fem_blas_threads(prev);
    return rc;
}

static int cholmod_solve_x(fem_factor *F, const double *B, double *X, int nrhs, fh_error *err)
{
    if (!F->ok)
        return fh_fail(err, FH_EXIT_FAILED, "solve refused: the last factorisation of this matrix failed");
    if (F->mu) return fem_mumps_solve(F->mu, B, X, nrhs, err);
    cholmod_dense b;
    memset(&b, 0, sizeof b);
    b.nrow = (size_t)F->A->n;
    b.ncol = (size_t)nrhs;
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = (void *)B;
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, F->L, &b, NULL, &F->X, NULL, &F->Y, &F->E, &F->c))
        return fh_fail(err, FH_EXIT_FAILED, "sparse solve failed (CHOLMOD status %d)", F->c.status);
    memcpy(X, F->X->x, b.nzmax * sizeof(double));
    return 0;
}

const fem_factor_stats *fem_factor_get_stats(const fem_factor *F) { return &F->st; }
int fem_factor_n(const fem_factor *F) { return F->n; }
int fem_factor_usable(const fem_factor *F) { return F->ok; }

int fem_factor_mechanism_col(const fem_factor *F)
{
    if (!F->ok || F->mu || F->st.min_pivot_col < 0) return -1;
    return F->st.min_pivot_ratio < FEM_MECHANISM_PIVOT_RATIO ? F->st.min_pivot_col : -1;
}

void fem_factor_free(fem_factor *F)
{
    if (!F) return;
    fem_mumps_free(F->mu);
    if (F->L) cholmod_free_factor(&F->L, &F->c);
    if (F->X) cholmod_free_dense(&F->X, &F->c);
    if (F->Y) cholmod_free_dense(&F->Y, &F->c);
    if (F->E) cholmod_free_dense(&F->E, &F->c);
    cholmod_finish(&F->c);
    fem_csc_free(F->owned);
    free(F);
}
