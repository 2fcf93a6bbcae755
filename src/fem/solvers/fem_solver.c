/* CHOLMOD behind fem_solver.h. Why a wrapper: the rest of the FE code sees only fem_csc
 * and plain arrays; CHOLMOD's common block, its printing and its failure codes stay here,
 * and a failure comes back as a column number the caller can turn into "node 17 DOF 2".
 * The analysis (ordering, symbolic factorisation, fit check, out of core) is in
 * fem_solver_analyse.c; the factor's state, shared with it, in fem_solver_int.h.
 *
 * LLT uses CHOLMOD's supernodal analysis and factor (BLAS-3, fastest) and needs a positive
 * definite matrix; its numeric factorisation is our multifrontal one on CHOLMOD's
 * supernodes (own_numeric, fem_multifrontal.h), CHOLMOD's when ours refuses a pivot; LDLT, for an indefinite K - sigma*M and its inertia, goes to MUMPS'
 * multifrontal LDL^T with pivoting (fem_solver_mumps.c): CHOLMOD's own LDL^T is
 * simplicial (slow on shells) and does not pivot (unstable on indefinite matrices).
 *
 * 64-bit indices: CHOLMOD's supernodal factor indexes its values with the integer type of
 * the interface, so the int interface stops at 2^31 factor entries. The analysis is made
 * with the int interface, and when it fails or predicts a factor (or its index arrays)
 * beyond 2^30 entries, made again with the long interface (cholmod_l_*, SuiteSparse_long),
 * which then serves that pattern: the matrix's pattern copied once into 64-bit arrays (lp,
 * li: 8 bytes per stored entry of K, small beside such a factor), the values not copied.
 * Models that fit the int interface keep it: the long one cost 12 % more peak memory and
 * a slower analysis on a plate of a quarter of a million equations (bench/bench_static.c
 * with index64 set). fem_factor_options.index64 forces the long one, for tests. */
#include "fem/solvers/fem_solver_int.h"
#include "fem/solvers/fem_testing.h"
#include "fem/solvers/fem_factor_fit.h"
#include "fem/solvers/fem_mpi.h"
#include "fem/solvers/fem_multifrontal.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"


/* CHOLMOD's int or long interface (F->wide), the same calls either way. */
void fem_factor_ch_start(fem_factor *F, int wide)
{
    F->wide = wide;
    if (wide) cholmod_l_start(&F->c);
    else cholmod_start(&F->c);
    F->c.print = 0;                     /* never print: errors come back to the caller */
    F->c.error_handler = NULL;
    F->c.supernodal = CHOLMOD_SUPERNODAL;
    F->c.final_ll = 1;
    F->c.quick_return_if_not_posdef = 1;
}

static void free_values(fem_factor *F, double *x, size_t size)
{
    if (F->wide) cholmod_l_free(size, sizeof(double), x, &F->c);
    else cholmod_free(size, sizeof(double), x, &F->c);
}

void fem_factor_ch_free_factor(fem_factor *F)
{
    fem_ss_free(F->ss);
    F->ss = NULL;
    if (F->pk.x) free_values(F, F->pk.x, F->pk.size);
    memset(&F->pk, 0, sizeof F->pk);
    F->layout_fixed = 0;
    if (!F->L) return;
    if (F->wide) cholmod_l_free_factor(&F->L, &F->c);
    else cholmod_free_factor(&F->L, &F->c);
}

static void ch_free_dense(fem_factor *F, cholmod_dense **X)
{
    if (!*X) return;
    if (F->wide) cholmod_l_free_dense(X, &F->c);
    else cholmod_free_dense(X, &F->c);
}

void fem_factor_ch_finish(fem_factor *F)
{
    fem_factor_ch_free_factor(F);
    ch_free_dense(F, &F->X);
    ch_free_dense(F, &F->Y);
    ch_free_dense(F, &F->E);
    if (F->wide) cholmod_l_finish(&F->c);
    else cholmod_finish(&F->c);
}

/* Entry k of one of L's integer arrays, whichever interface made it. */
static long long ix(const void *a, size_t k, int wide)
{
    return wide ? (long long)((const SuiteSparse_long *)a)[k] : (long long)((const int *)a)[k];
}

/* CHOLMOD's header over A: its own arrays (int), or the 64-bit copy of its pattern (wide;
 * kept when same is set: the previous matrix had that pattern). */
int fem_factor_set_view(fem_factor *F, int same, fh_error *err)
{
    const fem_csc *A = F->A;
    size_t nnz = fem_csc_nnz(A);
    if (!F->wide) { free(F->lp); free(F->li); F->lp = NULL; F->li = NULL; }
    else if (!same || !F->lp) {
        free(F->lp); free(F->li);
        F->lp = malloc(((size_t)A->n + 1) * sizeof *F->lp);
        F->li = malloc((nnz ? nnz : 1) * sizeof *F->li);
        if (!F->lp || !F->li)
            return fh_fail(err, FH_EXIT_FAILED, "out of memory for the matrix pattern (%zu entries)", nnz);
        for (int j = 0; j <= A->n; j++) F->lp[j] = A->colptr[j];
        for (size_t p = 0; p < nnz; p++) F->li[p] = A->rowind[p];
    }
    cholmod_sparse *v = &F->view;
    memset(v, 0, sizeof *v);
    v->nrow = v->ncol = (size_t)A->n;
    v->nzmax = nnz;
    v->p = F->wide ? (void *)F->lp : (void *)A->colptr;
    v->i = F->wide ? (void *)F->li : (void *)A->rowind;
    v->x = A->val;
    v->stype = 1;
    v->itype = F->wide ? CHOLMOD_LONG : CHOLMOD_INT;
    v->xtype = A->val ? CHOLMOD_REAL : CHOLMOD_PATTERN;   /* values still to come: the analysis needs none */
    v->dtype = CHOLMOD_DOUBLE;
    v->sorted = 1;
    v->packed = 1;
    return 0;
}

/* The matrix to factorise: K itself when there is no shift, else a new K - sigma*M in
 * *owned. Touches nothing of the factor, so a failure leaves it as it was. Where K and M hold
 * one pattern, owned holds it too and its values wait (fill_values): made only once the
 * factor's values are allocated, they and CHOLMOD's permuted copy of them lie above the
 * factor at the top of the heap, and when they are freed after the factorisation that
 * memory is one block again, where the Lanczos basis fits (measured on the 841k girder:
 * made first, they left holes of 190-210 MB below the factor, each too small for a basis
 * array of 316 MB, and the basis took 0.4 GB of fresh memory beside them). */
static int form_matrix(const fem_csc *K, const fem_csc *M, double sigma, fem_csc **owned,
                       const fem_csc **A, fh_error *err)
{
    *owned = NULL;
    *A = K;
    if (!M || sigma == 0.0) return 0;
    if (M->n != K->n) return fh_fail(err, FH_EXIT_FAILED, "K and M differ in size (%d, %d)", K->n, M->n);
    *owned = fem_csc_same_arrays(K, M) && K->pattern_refs ? fem_csc_new_pattern_only(K) : fem_csc_add(K, -sigma, M);
    if (!*owned) return fh_fail(err, FH_EXIT_FAILED, "out of memory forming K - sigma*M");
    *A = *owned;
    return 0;
}

/* The values of K - sigma M that form_matrix left to be made, now. */
int fem_factor_fill_values(fem_factor *F, fh_error *err)
{
    if (!F->owned || F->owned->val || !F->pend_K) return 0;
    if (fem_csc_fill_add(F->owned, F->pend_K, -F->pend_sigma, F->pend_M))
        return fh_fail(err, FH_EXIT_FAILED, "out of memory forming K - sigma*M (%zu entries)", fem_csc_nnz(F->owned));
    F->view.x = F->owned->val;
    F->view.xtype = CHOLMOD_REAL;
    return 0;
}

/* Makes A (and owned, which the factor now keeps) the factor's matrix, freeing the
 * previous copy only now that nothing points at it; same: A has the previous pattern. */
static int adopt_matrix(fem_factor *F, fem_csc *owned, const fem_csc *A, int same, fh_error *err)
{
    fem_csc_free(F->owned);
    F->owned = owned;
    F->A = A;
    if (F->use_mumps) return 0;        /* MUMPS reads fem_csc itself */
    return fem_factor_set_view(F, same, err);
}

static double diag_of(const fem_csc *A, int j)
{
    long p = fem_csc_find(A, j, j);
    return p >= 0 ? A->val[p] : 0.0;
}

/* -1 never out of core, 0 when the in-core factor will not fit, 1 always (fem_solver.h). */
int fem_factor_ooc_mode(const fem_factor *F)
{
    return F->opt.ooc;
}

const fem_factor_method *fem_factor_get_method(const fem_factor *F)
{
    return F->ops && F->ops->method ? F->ops->method(F->ops_ctx) : &F->method;
}

/* A's bytes: its values, and its pattern unless it shares K's (counted with K). */
static double csc_bytes(const fem_csc *A, const fem_csc *K)
{
    if (!A) return 0.0;
    double pattern = A != K && fem_csc_same_arrays(A, K) ? 0.0 : 4.0 * (double)fem_csc_nnz(A) + 4.0 * ((double)A->n + 1);
    return 8.0 * (double)fem_csc_nnz(A) + pattern;
}

/* What the fit check counts beside the factor: K, M and K - sigma M; and, for a shifted
 * factor (the modes), the Lanczos basis. */
static void set_reserve(fem_factor *F, const fem_csc *K, const fem_csc *M)
{
    const fem_factor_options *o = &F->opt;
    double vec = o->lanczos_vectors > 0 ? o->lanczos_vectors : FEM_FIT_LANCZOS_DEFAULT;
    F->held = csc_bytes(K, K) + (M ? csc_bytes(M, K) + csc_bytes(F->owned, K) : 0.0);
    F->later = M ? 8.0 * vec * (double)K->n : 0.0;
}

/* The factorised matrix's diagonal entry j, from K and M when its values were not formed
 * (own_numeric reads them there). */
static double matrix_diag(const fem_factor *F, int j)
{
    if (F->A->val || !F->pend_K) return diag_of(F->A, j);
    return diag_of(F->pend_K, j) - (F->pend_M ? F->pend_sigma * diag_of(F->pend_M, j) : 0.0);
}

/* Walks the diagonal of the supernodal LL^T for the smallest pivot L_kk^2 relative to the
 * matrix's own diagonal entry: a value near machine precision is the tell-tale of a
 * mechanism that rounding kept from breaking the factorisation down. */
static void pivot_survey(fem_factor *F)
{
    cholmod_factor *L = F->L;
    int n = (int)L->n, ncol = L->minor < L->n ? (int)L->minor : n, w = F->wide;
    const double *x = L->x;
    F->st.negative_pivots = 0;
    F->st.min_pivot_ratio = INFINITY;
    F->st.min_pivot_col = -1;
    for (size_t s = 0; s < L->nsuper; s++) {
        long long nrow = ix(L->pi, s + 1, w) - ix(L->pi, s, w), k0 = ix(L->super, s, w), px = ix(L->px, s, w);
        for (long long k = k0; k < ix(L->super, s + 1, w) && k < ncol; k++) {
            long long off = k - k0;
            int col = (int)(L->Perm ? ix(L->Perm, (size_t)k, w) : k);
            double l = x[px + off * nrow + off], a = fabs(matrix_diag(F, col));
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
    int w = F->wide;
    double isz = w ? sizeof(SuiteSparse_long) : sizeof(int);
    double e = 0, idx = 3.0 * isz * ((double)L->nsuper + 1);
    for (size_t s = 0; s < L->nsuper; s++) {
        double ncol = (double)(ix(L->super, s + 1, w) - ix(L->super, s, w));
        double nrow = (double)(ix(L->pi, s + 1, w) - ix(L->pi, s, w));
        e += ncol * (ncol + 1) / 2 + (nrow - ncol) * ncol;
        idx += isz * (nrow - ncol);
    }
    F->st.solve_entries = e;
    F->st.solve_index_bytes = idx;
    F->st.nsuper = (int)L->nsuper;
}

/* Once factorised, the values of our own copy K - sigma M are read by nothing (a refactor
 * forms the next matrix afresh and compares only patterns): they are freed, 8 bytes an
 * entry (186 MB on the 841k-equation girder), so that the Lanczos basis has the room. */
static void release_values(fem_factor *F)
{
    if (!F->owned || !F->owned->val) return;
    free(F->owned->val);
    F->owned->val = NULL;
    F->view.x = NULL;
}

/* A values array of CHOLMOD's allocator (*size doubles, F->wide's interface) resized to nx;
 * the new pointer and *size = nx, or NULL with x as it was. */
static double *resize_values(fem_factor *F, double *x, size_t *size, size_t nx)
{
    size_t have = *size;
    void *y = F->wide ? cholmod_l_realloc(nx, sizeof(double), x, &have, &F->c)
                      : cholmod_realloc(nx, sizeof(double), x, &have, &F->c);
    if (!y || have != nx) return NULL;
    *size = nx;
    return y;
}

/* The own solve's layout: L's values packed (fem_ss_pack) in their array, the array moved
 * out of L into F->pk and shrunk, so that the zeros CHOLMOD kept above the diagonal blocks
 * go back to the heap. Where the shrink cannot be had the array keeps its size. */
static void pack_values(fem_factor *F)
{
    cholmod_factor *L = F->L;
    if (F->pk.x || F->layout_fixed || !F->ss || !L->x) return;
    size_t used = (size_t)fem_ss_packed_entries(F->ss);
    fem_ss_pack(F->ss, L->x);
    F->pk = (fem_packed_factor){ .x = L->x, .size = L->xsize, .full = L->xsize };
    L->x = NULL;
    L->xsize = 0;
    L->xtype = CHOLMOD_PATTERN;
    if (used < F->pk.size) {
        double *y = resize_values(F, F->pk.x, &F->pk.size, used ? used : 1);
        if (y) F->pk.x = y;
    }
}

/* The values back to L in CHOLMOD's layout before CHOLMOD reads L (keep: the values moved
 * back) or refactorises it (only the room made again). */
static int unpack_values(fem_factor *F, int keep, fh_error *err)
{
    if (!F->pk.x) return 0;
    if (F->layout_fixed)
        return fh_fail(err, FH_EXIT_FAILED, "the factor's values are in use in the packed layout");
    double *x = F->pk.x;
    if (F->pk.size < F->pk.full && !(x = resize_values(F, F->pk.x, &F->pk.size, F->pk.full)))
        return fh_fail(err, FH_EXIT_FAILED, "out of memory for the factor's values (%.0f MB)",
                       8.0 * (double)F->pk.full / 1e6);
    if (keep) fem_ss_unpack(F->ss, x);
    cholmod_factor *L = F->L;
    L->x = x;
    L->xsize = F->pk.size;
    L->xtype = CHOLMOD_REAL;
    memset(&F->pk, 0, sizeof F->pk);
    return 0;
}

static int numeric_ooc(fem_factor *F, fh_error *err);
static void pack_for_own_solve(fem_factor *F);

/* Whether the LL^T's numeric factorisation is our own multifrontal one (fem_multifrontal.h)
 * or CHOLMOD's, which tests and bench_solve_bw ask for to compare (fem_testing.h). */
static int numeric_cholmod = 0, numeric_threads = 2;
int fem_testing_numeric_cholmod(int on)
{
    int prev = numeric_cholmod;
    numeric_cholmod = on;
    return prev;
}
int fem_testing_numeric_threads(int n)
{
    int prev = numeric_threads;
    numeric_threads = n == 1 ? 1 : 2;
    return prev;
}
int fem_testing_numeric_threads_used(const fem_factor *F) { return F ? F->numeric_threads : 0; }
const cholmod_factor *fem_testing_cholmod_factor(const fem_factor *F)
{
    return F->mu || F->ooc || F->ops || !F->L || !F->L->is_super ? NULL : F->L;
}
static int own_numeric_wanted(void) { return !numeric_cholmod; }

/* The LL^T's values by our multifrontal factorisation on CHOLMOD's analysis, straight from K
 * and M (their values are not formed into K - sigma M): 1 when done; 0 when it does not
 * apply or refused a pivot (CHOLMOD then factorises, and reports the breakdown as it
 * always has); -1 on an error (out of memory). Why: CHOLMOD's supernodal factorisation
 * keeps the second core in OpenBLAS' spin-waits over small supernodes; ours gives the
 * tree's two halves a core each (bench_solve_bw times both on one analysis;
 * docs/multifrontal.md). */
static int own_numeric(fem_factor *F, fh_error *err)
{
    cholmod_factor *L = F->L;
    if (!own_numeric_wanted() || !L->is_super || L->xtype != CHOLMOD_REAL || !L->x) return 0;
    const fem_csc *K = F->A, *M = NULL;
    double sigma = 0;
    if (F->owned && !F->owned->val && F->pend_K) { K = F->pend_K; M = F->pend_M; sigma = F->pend_sigma; }
    if (!K->val) return 0;
    fem_mf_tree *t = fem_factor_tree(F);
    if (!t) return 0;
    fem_mf_result r;
    int rc = fem_mf_cholesky(t, K, M, sigma, numeric_threads, L->x, &r, err);
    fem_mf_tree_free(t);
    if (rc) return -1;
    F->numeric_threads = r.threads;
    if (r.refused) return 0;
    L->minor = L->n;
    F->c.status = CHOLMOD_OK;
    F->own_numeric = 1;
    return 1;
}

static int numeric(fem_factor *F, int *bad_col, fh_error *err)
{
    if (F->ooc) return fem_factor_fill_values(F, err) ? FH_EXIT_FAILED : numeric_ooc(F, err);
    if (unpack_values(F, 0, err)) return FH_EXIT_FAILED;
    if (F->L->is_super && F->L->xtype == CHOLMOD_PATTERN) {     /* the factor's values first: form_matrix */
        int ok = F->wide ? cholmod_l_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, F->L, &F->c)
                         : cholmod_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, F->L, &F->c);
        if (!ok) return fh_fail(err, FH_EXIT_FAILED, "out of memory for the factor's values (%.0f MB)",
                                8.0 * (double)F->L->xsize / 1e6);
    }
    double t0 = fh_now();
    F->own_numeric = 0;
    int own = own_numeric(F, err);
    if (own < 0) return FH_EXIT_FAILED;
    if (!own) {
        if (fem_factor_fill_values(F, err)) return FH_EXIT_FAILED;
        int prev = fem_blas_threads(0);
        if (F->wide) cholmod_l_factorize(&F->view, F->L, &F->c);
        else cholmod_factorize(&F->view, F->L, &F->c);
        fem_blas_threads(prev);
    }
    F->st.factor_s = fh_now() - t0;
    F->st.zero_pivot_col = -1;
    F->ok = 0;
    if (F->c.status == CHOLMOD_OUT_OF_MEMORY)
        return fh_fail(err, FH_EXIT_FAILED, "out of memory in the sparse factorisation (n = %d)", F->A->n);
    if (F->c.status < 0)
        return fh_fail(err, FH_EXIT_FAILED, "sparse factorisation failed (CHOLMOD status %d)", F->c.status);
    pivot_survey(F);
    if (F->L->minor < F->L->n) {
        int col = (int)(F->L->Perm ? ix(F->L->Perm, F->L->minor, F->wide) : (long long)F->L->minor);
        F->st.zero_pivot_col = col;
        if (bad_col) *bad_col = col;
        return fh_fail(err, FH_EXIT_BADINPUT,
                       "the matrix is not positive definite: the factorisation broke down at equation %d", col);
    }
    F->ok = 1;
    F->st.flops = F->c.fl;
    F->st.nnz_factor = F->c.lnz;
    if (F->L->is_super) solve_survey(F);
    release_values(F);
    /* CHOLMOD's workspace (Flag, Head, Iwork: 20 MB on the 841k girder) is made again by
     * whatever needs it; freed here, it leaves one hole with the released values, where the
     * Lanczos basis fits instead of on fresh pages */
    if (F->wide) cholmod_l_free_work(&F->c);
    else cholmod_free_work(&F->c);
    pack_for_own_solve(F);
    F->method.method = F->own_numeric ? "multifrontal_in_core" : "cholmod_in_core";
    F->method.scratch_bytes = 0;
    return 0;
}

/* The out-of-core numeric factorisation (the analysis made by fem_factor_analyse, fem_solver_analyse.c). */
static int numeric_ooc(fem_factor *F, fh_error *err)
{
    F->ok = 0;
    int rc = fem_ooc_factorise(F->ooc, F->A, F->opt.scratch, F->ooc_cap, &F->st, err);
    if (rc) return rc;
    F->ok = 1;
    F->method.method = "mumps_out_of_core";
    F->method.scratch_bytes = fem_ooc_scratch_bytes(F->ooc);
    return 0;
}

/* MUMPS instead of CHOLMOD: an LDLT, or either kind across several MPI ranks. An LLT
 * through MUMPS' pivoting LDL^T must find no negative pivot. */
static int mumps_check_llt(fem_factor *F, int rc, fh_error *err)
{
    if (rc || F->kind != FEM_FACTOR_LLT || F->st.negative_pivots == 0) return rc;
    return fh_fail(err, FH_EXIT_BADINPUT, "the matrix is not positive definite (%d negative pivots in "
                   "the distributed LDL^T)", F->st.negative_pivots);
}

/* The own solve's threads: 2 (1 where asked); fem_solver.c's solve section says why. */
#define FEM_SOLVE_THREADS 2
static int solve_threads_of(int threads) { return threads <= 0 || threads > 2 ? FEM_SOLVE_THREADS : threads; }

static int factor_new(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind, const int *last,
                      int nlast, const fem_factor_options *o, fem_factor **out, int *bad_col, fh_error *err)
{
    *out = NULL;
    if (bad_col) *bad_col = -1;
    fem_factor *F = calloc(1, sizeof *F);
    if (!F) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    F->kind = kind;
    F->method.method = "none";
    F->opt = *fem_factor_options_or_default(o);
    F->opt.solve_threads = solve_threads_of(F->opt.solve_threads);
    /* all equations last is no constraint (and CAMD aborts on it for n = 1) */
    if (nlast > 0 && nlast < K->n && kind == FEM_FACTOR_LLT) {
        F->last = malloc(sizeof(int) * (size_t)nlast);
        if (!F->last) { free(F); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
        for (int k = 0; k < nlast; k++) {
            if (last[k] < 0 || last[k] >= K->n) {
                free(F->last); free(F);
                return fh_fail(err, FH_EXIT_FAILED, "factorisation: equation %d to order last is not one of %d",
                               last[k], K->n);
            }
            F->last[k] = last[k];
        }
        F->nlast = nlast;
    }
    fem_factor_ch_start(F, 0);
    F->n = K->n;
    F->use_mumps = kind == FEM_FACTOR_LDLT || fem_mpi_size() > 1;
    fem_csc *owned;
    const fem_csc *A;
    int rc = form_matrix(K, M, sigma, &owned, &A, err);
    if (!rc) rc = adopt_matrix(F, owned, A, 0, err);
    else fem_csc_free(owned);
    if (rc) { fem_factor_free(F); return rc; }
    set_reserve(F, K, M && sigma != 0.0 ? M : NULL);
    F->pend_K = K; F->pend_M = M; F->pend_sigma = sigma;
    if (F->use_mumps) {
        rc = fem_factor_fill_values(F, err);
        if (!rc) rc = mumps_check_llt(F, fem_mumps_new(F->A, &F->opt, &F->mu, &F->st, err), err);
        if (rc) { fem_factor_free(F); return rc; }
        F->pend_K = F->pend_M = NULL;
        F->analysed = F->ok = 1;
        F->method.method = "mumps_in_core";
        F->method.scratch_bytes = 0;
        *out = F;
        return 0;
    }
    if ((rc = fem_factor_analyse(F, err)) || (rc = numeric(F, bad_col, err))) { fem_factor_free(F); return rc; }
    F->pend_K = F->pend_M = NULL;     /* K and M are the caller's: not held past this call */
    *out = F;
    return 0;
}

int fem_factor_new(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind,
                   fem_factor **out, int *bad_col, fh_error *err)
{
    return factor_new(K, M, sigma, kind, NULL, 0, NULL, out, bad_col, err);
}

int fem_factor_new_opts(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind,
                        const fem_factor_options *o, fem_factor **out, int *bad_col, fh_error *err)
{
    return factor_new(K, M, sigma, kind, NULL, 0, o, out, bad_col, err);
}

int fem_factor_new_last(const fem_csc *K, const fem_csc *M, double sigma, const int *last, int nlast,
                        const fem_factor_options *o, fem_factor **out, int *bad_col, fh_error *err)
{
    return factor_new(K, M, sigma, FEM_FACTOR_LLT, last, nlast, o, out, bad_col, err);
}

static int same_pattern(const fem_csc *a, const fem_csc *b)
{
    if (a->n != b->n || fem_csc_nnz(a) != fem_csc_nnz(b)) return 0;
    if (fem_csc_same_arrays(a, b)) return 1;
    return !memcmp(a->colptr, b->colptr, ((size_t)a->n + 1) * sizeof *a->colptr) &&
           !memcmp(a->rowind, b->rowind, fem_csc_nnz(a) * sizeof *a->rowind);
}

/* See fem_solver.h for what a failure leaves. The previous matrix is compared with the
 * new one before it is let go, and let go only once the factor points at the new one. */
int fem_factor_refactor(fem_factor *F, const fem_csc *K, const fem_csc *M, double sigma,
                        int *bad_col, fh_error *err)
{
    if (bad_col) *bad_col = -1;
    if (F->ops) return fh_fail(err, FH_EXIT_FAILED, "re-factorisation of a factor made from another one");
    F->ok = 0;                        /* until this factorisation succeeds */
    if (K->n != F->n)
        return fh_fail(err, FH_EXIT_FAILED, "re-factorisation: %d equations, the factorisation has %d", K->n, F->n);
    fem_csc *owned;
    const fem_csc *A;
    int rc = form_matrix(K, M, sigma, &owned, &A, err);
    if (rc) return rc;
    int keep = F->analysed && same_pattern(F->A, A);
    if ((rc = adopt_matrix(F, owned, A, keep, err))) { F->analysed = 0; return rc; }
    F->pend_K = K; F->pend_M = M; F->pend_sigma = sigma;
    if (F->mu) {
        F->analysed = 0;              /* MUMPS re-analyses when the pattern changed */
        rc = fem_factor_fill_values(F, err);
        if (!rc) rc = mumps_check_llt(F, fem_mumps_refactor(F->mu, F->A, keep, &F->st, err), err);
        F->analysed = F->ok = rc == 0;
    } else {
        rc = !keep ? fem_factor_analyse(F, err) : 0;
        if (!rc) rc = numeric(F, bad_col, err);
    }
    F->pend_K = F->pend_M = NULL;     /* K and M are the caller's: not held past this call */
    return rc;
}

/* BLAS threads per operation (see fem_solver.h). A supernodal solve is bound by
 * memory bandwidth, with small dense blocks per supernode, and the Lanczos vector work
 * (dgemm of n x 50 by 50 x 4) is too: on a 2-core machine under load a second BLAS thread
 * made a solve slower, not faster (bench/bench_modes.c prints the table), and OpenBLAS'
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

/* Which code solves with a supernodal LL^T (fem_solver.h, fem_supersolve.h): the own one by
 * default, on FEM_SOLVE_THREADS threads: with its SIMD kernels it takes about half
 * CHOLMOD's time for one right-hand side and less for eight (bench/bench_solve_bw.c prints
 * both against the bandwidth bound; docs/solve_bandwidth.md). CHOLMOD's still serves
 * simplicial factors and the out-of-core ones. */

fem_solve_code fem_factor_set_solve(fem_factor *F, fem_solve_code code, int threads)
{
    fem_solve_code prev = F->opt.solve;
    F->opt.solve = code;
    if (threads > 0) F->opt.solve_threads = solve_threads_of(threads);
    return prev;
}

/* The own solve's plan for a supernodal LL^T, (re)made for the thread count asked; 1 when
 * there is one. */
static int own_plan(fem_factor *F)
{
    if (F->mu || F->ooc || !F->L || !F->L->is_super) return 0;
    int threads = F->opt.solve_threads;
    if (F->ss && fem_ss_threads(F->ss) != threads) { fem_ss_free(F->ss); F->ss = NULL; }
    if (!F->ss) F->ss = fem_ss_new(F->L, F->wide, threads);
    return F->ss != NULL;
}

/* Packed now, not at the first solve, where the own solve will serve: what the packing
 * gives back then lies at the top of the heap before the Lanczos basis is allocated. */
static void pack_for_own_solve(fem_factor *F)
{
    if (F->opt.solve == FEM_SOLVE_OWN && own_plan(F)) pack_values(F);
}

/* The own solve, when it serves this factor: asked for (the default), or the values already
 * packed and held so (CHOLMOD's cannot read them). 1 when it solved, 0 to fall back on
 * CHOLMOD's. */
static int own_solve(fem_factor *F, const double *B, double *X, int nrhs)
{
    int forced = F->pk.x && F->layout_fixed;
    if ((F->opt.solve != FEM_SOLVE_OWN && !forced) || !own_plan(F)) return 0;
    pack_values(F);
    if (!F->pk.x) return 0;
    return fem_ss_solve(F->ss, F->pk.x, B, X, nrhs) == 0;
}

int fem_factor_tail(fem_factor *F, int r, double **cols, int *tail_eq)
{
    const cholmod_factor *L = F->L;
    if (!F->ok || F->ops || F->mu || F->ooc || !L || !L->is_super || r < 1 || r > F->n) return -1;
    size_t ns = L->nsuper;
    long long c0 = ix(L->super, ns - 1, F->wide), nrows = ix(L->pi, ns, F->wide) - ix(L->pi, ns - 1, F->wide);
    long long ncols = F->n - c0;
    if (nrows != ncols || ncols < r) return -1;     /* the last r columns are not one dense block */
    if (F->opt.solve == FEM_SOLVE_OWN && own_plan(F)) pack_values(F);   /* the layout the solves will read */
    F->layout_fixed = 1;
    for (int j = 0; j < r; j++) {                   /* column c of the last supernode, from its diagonal */
        long long c = ncols - r + j;
        cols[j] = F->pk.x ? fem_ss_packed_column(F->ss, F->pk.x, (int)ns - 1, c)
                          : (double *)L->x + ix(L->px, ns - 1, F->wide) + c * nrows + c;
    }
    for (int k = 0; k < r; k++) tail_eq[k] = (int)ix(L->Perm, (size_t)(F->n - r + k), F->wide);
    return 0;
}

int fem_factor_solve(fem_factor *F, const double *B, double *X, int nrhs, fh_error *err)
{
    if (!F->ok)
        return fh_fail(err, FH_EXIT_FAILED, "solve refused: the last factorisation of this matrix failed");
    if (F->ops) return F->ops->solve(F->ops_ctx, B, X, nrhs, err);
    if (own_solve(F, B, X, nrhs)) return 0;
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
    if (F->ooc) return fem_ooc_solve(F->ooc, B, X, nrhs, err);
    if (unpack_values(F, 1, err)) return FH_EXIT_FAILED;
    cholmod_dense b;
    memset(&b, 0, sizeof b);
    b.nrow = (size_t)F->n;
    b.ncol = (size_t)nrhs;
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = (void *)B;
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    int ok = F->wide ? cholmod_l_solve2(CHOLMOD_A, F->L, &b, NULL, &F->X, NULL, &F->Y, &F->E, &F->c)
                     : cholmod_solve2(CHOLMOD_A, F->L, &b, NULL, &F->X, NULL, &F->Y, &F->E, &F->c);
    if (!ok)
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
    if (F->ops) {
        F->ops->free(F->ops_ctx);
        free(F);
        return;
    }
    fem_mumps_free(F->mu);
    fem_ooc_free(F->ooc);
    fem_factor_ch_finish(F);
    free(F->lp); free(F->li); free(F->last);
    fem_csc_free(F->owned);
    free(F);
}

int fem_factor_predict(const fem_csc *A, fem_ordering o, fem_factor_stats *st, fh_error *err)
{
    fem_factor F;
    memset(&F, 0, sizeof F);
    fem_factor_ch_start(&F, 0);
    F.n = A->n;
    F.A = A;
    int rc = fem_factor_symbolic(&F, o, err);
    if (!rc && !F.L) rc = fh_fail(err, FH_EXIT_FAILED, "sparse analysis failed (CHOLMOD status %d)", F.c.status);
    *st = F.st;
    fem_factor_ch_finish(&F);
    free(F.lp); free(F.li);
    return rc;
}

fem_mf_tree *fem_factor_analysed_tree(const fem_csc *A, const fem_factor_options *opts)
{
    fem_factor F;
    memset(&F, 0, sizeof F);
    fem_factor_ch_start(&F, 0);
    F.n = A->n;
    F.A = A;
    fem_ordering o = fem_factor_options_or_default(opts)->ordering;
    fh_error e;
    fh_error_clear(&e);
    fem_mf_tree *t = NULL;
    if (fem_factor_symbolic(&F, o == FEM_ORDER_BEST ? FEM_ORDER_AMD : o, &e) == 0 && F.L) t = fem_factor_tree(&F);
    fem_factor_ch_finish(&F);
    free(F.lp); free(F.li);
    return t;
}

/* The LL^T's fill-reducing order, for a Sturm count of the same pattern (fem_inertia.h):
 * whichever interface made L, copied into ints. */
int fem_factor_order(const fem_factor *F, int *order)
{
    if (F->ops) return F->ops->order ? F->ops->order(F->ops_ctx, order) : -1;
    if (!F->L || F->mu || !F->L->Perm) return -1;
    for (size_t k = 0; k < F->L->n; k++) order[k] = (int)ix(F->L->Perm, k, F->wide);
    return 0;
}

fem_mf_tree *fem_factor_tree(const fem_factor *F)
{
    const cholmod_factor *L = F->L;
    if (F->ops) return F->ops->tree ? F->ops->tree(F->ops_ctx) : NULL;
    if (F->mu || !L || !L->is_super || !L->Perm) return NULL;
    int w = F->wide, ns = (int)L->nsuper;
    fem_mf_tree *t = fem_mf_tree_new((int)L->n, ns, ix(L->pi, (size_t)ns, w));
    if (!t) return NULL;
    for (size_t k = 0; k < L->n; k++) t->perm[k] = (int)ix(L->Perm, k, w);
    for (int s = 0; s <= ns; s++) {
        t->super[s] = (int)ix(L->super, (size_t)s, w);
        t->pi[s] = ix(L->pi, (size_t)s, w);
        t->px[s] = ix(L->px, (size_t)s, w);
    }
    for (int64_t q = 0; q < t->pi[ns]; q++) t->rows[q] = (int)ix(L->s, (size_t)q, w);
    return t;
}

fem_factor *fem_factor_from_ops(int n, const fem_factor_ops *ops, void *ctx, const fem_factor_stats *st)
{
    fem_factor *F = calloc(1, sizeof *F);
    if (!F) return NULL;
    F->ops = ops;
    F->ops_ctx = ctx;
    F->n = n;
    F->ok = 1;
    F->method.method = "none";
    F->st = *st;
    F->st.zero_pivot_col = F->st.min_pivot_col = -1;
    return F;
}

void *fem_factor_ops_ctx(const fem_factor *F, const fem_factor_ops *ops)
{
    return F && F->ops == ops ? F->ops_ctx : NULL;
}
