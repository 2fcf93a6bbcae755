/* fehybrid's own supernodal substitutions (src/fem/solvers/fem_supersolve.c) against dense
 * LAPACK (dposv) on grid Laplacians with random weights: a 2-D grid (n = 900, many small
 * supernodes, a tree that splits for two threads) and a 3-D one (n = 1000, supernodes of
 * tens of columns, so every kernel's column blocks of four, their narrower last block and
 * long runs of rows below them are used): every count of right-hand sides the chunking has
 * a path for (1, 2, 3, 4, 5, 8, 9), on one and two threads, CHOLMOD's int and long
 * interfaces, with the plain C kernels, the AVX2 ones and the AVX-512 one of eight
 * right-hand sides (each skipped, and counted so, only on a processor without it); and
 * through fem_factor_solve (FEM_SOLVE_OWN, the default) on the 2-D matrix. */
#include <cholmod.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_supersolve.h"
#include "fem/solvers/fem_supersolve_kern.h"
#include "fem/solvers/fem_testing.h"
#include "testlib.h"

enum { G = 30, N = G * G, G3 = 10, MAXR = 9 };

static int n_of;   /* the order of the matrix being tested: N or G3^3 */

static unsigned long rng = 2026;
static double urand(void) { rng = rng * 6364136223846793005UL + 1442695040888963407UL; return (rng >> 11) * (1.0 / 9007199254740992.0); }

/* Upper triangle of a weighted grid Laplacian (g x g, or g x g x g when three) plus a small
 * diagonal, and its dense copy D (n x n). */
static fem_csc *grid(double *D, int g, int three)
{
    int n = three ? g * g * g : g * g;
    n_of = n;
    memset(D, 0, sizeof(double) * (size_t)n * n);
    for (int i = 0; i < n; i++) {
        int x = i % g, y = (i / g) % g, z = i / (g * g);
        int nb[3] = { x + 1 < g ? i + 1 : -1, y + 1 < g ? i + g : -1, three && z + 1 < g ? i + g * g : -1 };
        for (int k = 0; k < 3; k++)
            if (nb[k] >= 0) {
                double w = 0.5 + urand();
                D[(size_t)i * n + nb[k]] = D[(size_t)nb[k] * n + i] = -w;
                D[(size_t)i * n + i] += w;
                D[(size_t)nb[k] * n + nb[k]] += w;
            }
        D[(size_t)i * n + i] += 0.01;
    }
    size_t nnz = 0;
    for (int j = 0; j < n; j++) for (int i = 0; i <= j; i++) nnz += D[(size_t)i * n + j] != 0;
    fem_csc *A = fem_csc_new(n, nnz);
    size_t q = 0;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i <= j; i++) if (D[(size_t)i * n + j] != 0) { A->rowind[q] = i; A->val[q++] = D[(size_t)i * n + j]; }
        A->colptr[j + 1] = (int)q;
    }
    return A;
}

/* Largest |x - x_dense| over all right-hand sides, relative to the largest |x_dense|. */
static double rel_diff(const double *x, const double *xd, int nrhs)
{
    double d = 0, m = 0;
    for (int i = 0; i < n_of * nrhs; i++) { d = fmax(d, fabs(x[i] - xd[i])); m = fmax(m, fabs(xd[i])); }
    return d / m;
}

/* The plan's solves with CHOLMOD's factor of A (int or long interface) on 1 and 2 threads,
 * with the kernels fh_cpu_cap allows; returns the largest supernode's column count. */
static int direct(const fem_csc *A, int wide, const double *B, const double *Xd, const char *what, int *split)
{
    int n = A->n, widest = 0;
    cholmod_common c;
    wide ? cholmod_l_start(&c) : cholmod_start(&c);
    c.print = 0;
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_ll = 1;
    cholmod_sparse v = { 0 };
    SuiteSparse_long *lp = NULL, *li = NULL;
    v.nrow = v.ncol = (size_t)n;
    v.nzmax = fem_csc_nnz(A);
    v.p = A->colptr; v.i = A->rowind; v.x = A->val;
    if (wide) {
        lp = malloc(sizeof *lp * (size_t)(n + 1)); li = malloc(sizeof *li * v.nzmax);
        for (int j = 0; j <= n; j++) lp[j] = A->colptr[j];
        for (size_t p = 0; p < v.nzmax; p++) li[p] = A->rowind[p];
        v.p = lp; v.i = li;
    }
    v.stype = 1; v.itype = wide ? CHOLMOD_LONG : CHOLMOD_INT; v.xtype = CHOLMOD_REAL; v.dtype = CHOLMOD_DOUBLE;
    v.sorted = v.packed = 1;
    cholmod_factor *L = wide ? cholmod_l_analyze(&v, &c) : cholmod_analyze(&v, &c);
    int ok = L && (wide ? cholmod_l_factorize(&v, L, &c) : cholmod_factorize(&v, L, &c)) && L->is_super;
    for (size_t s = 0; ok && s < L->nsuper; s++) {
        long k1 = wide ? ((SuiteSparse_long *)L->super)[s] : ((int *)L->super)[s];
        long k2 = wide ? ((SuiteSparse_long *)L->super)[s + 1] : ((int *)L->super)[s + 1];
        if (k2 - k1 > widest) widest = (int)(k2 - k1);
    }
    static const int nr[7] = { 1, 2, 3, 4, 5, 8, 9 };
    double *X = malloc(sizeof(double) * (size_t)n * MAXR);
    /* the solves read the values packed: a copy of CHOLMOD's layout kept to compare after */
    fem_ss *p0 = ok ? fem_ss_new(L, wide, 1) : NULL;
    double *x0 = p0 ? malloc(sizeof(double) * L->xsize) : NULL;
    if (x0) { memcpy(x0, L->x, sizeof(double) * L->xsize); fem_ss_pack(p0, L->x); }
    for (int th = 1; th <= 2; th++) {
        fem_ss *p = ok && X ? fem_ss_new(L, wide, th) : NULL;
        double worst = p ? 0 : INFINITY;
        for (int q = 0; p && q < 7; q++) {
            memset(X, 0, sizeof(double) * (size_t)n * MAXR);
            if (fem_ss_solve(p, L->x, B, X, nr[q])) { worst = INFINITY; break; }
            worst = fmax(worst, rel_diff(X, Xd, nr[q]));
        }
        if (th == 2 && p && split) *split = fem_ss_threads_used(p);
        char name[160];
        snprintf(name, sizeof name, "%s, %s kernels, %s interface, %d thread%s: 1..9 right-hand sides match dposv to 1e-12",
                 what, p ? fem_ss_kernels(p) : "no", wide ? "long" : "int", th, th > 1 ? "s" : "");
        test_check(worst < 1e-12, name, "largest relative difference %.3g, %zu supernodes, the widest %d columns",
                   worst, L ? L->nsuper : 0, widest);
        fem_ss_free(p);
    }
    /* back to CHOLMOD's layout: the values as they were, and CHOLMOD's own solve reads them */
    double back = INFINITY;
    if (x0) {
        fem_ss_unpack(p0, L->x);
        int same = !memcmp(x0, L->x, sizeof(double) * L->xsize);
        cholmod_dense b = { 0 };
        b.nrow = b.d = (size_t)n; b.ncol = 1; b.nzmax = (size_t)n; b.x = (void *)B;
        b.xtype = CHOLMOD_REAL; b.dtype = CHOLMOD_DOUBLE;
        cholmod_dense *Y = wide ? cholmod_l_solve(CHOLMOD_A, L, &b, &c) : cholmod_solve(CHOLMOD_A, L, &b, &c);
        if (same && Y) back = rel_diff(Y->x, Xd, 1);
        if (Y) wide ? cholmod_l_free_dense(&Y, &c) : cholmod_free_dense(&Y, &c);
    }
    char name[160];
    snprintf(name, sizeof name, "%s, %s interface: packed and unpacked, the values are CHOLMOD's again bit for bit, "
             "and its solve matches dposv", what, wide ? "long" : "int");
    test_check(back < 1e-12, name, "relative difference %.3g", back);
    fem_ss_free(p0);
    free(x0);
    free(X);
    if (L) wide ? cholmod_l_free_factor(&L, &c) : cholmod_free_factor(&L, &c);
    wide ? cholmod_l_finish(&c) : cholmod_finish(&c);
    free(lp); free(li);
    return widest;
}

/* One matrix: its dense oracle, then the plan's solves with both kernel sets. */
static void one_matrix(int g, int three, int *split, int *widest)
{
    int n = three ? g * g * g : g * g;
    double *D = malloc(sizeof(double) * (size_t)n * n), *B = malloc(sizeof(double) * (size_t)n * MAXR);
    double *Xd = malloc(sizeof(double) * (size_t)n * MAXR);
    fem_csc *A = grid(D, g, three);
    for (int i = 0; i < n * MAXR; i++) B[i] = urand() - 0.5;
    memcpy(Xd, B, sizeof(double) * (size_t)n * MAXR);
    /* B and X: n x 9, column after column (LAPACK column-major, leading dimension n) */
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', n, MAXR, D, n, Xd, n);
    char what[64];
    snprintf(what, sizeof what, "%d-D grid, n = %d", three ? 3 : 2, n);
    char name[96];
    snprintf(name, sizeof name, "%s: dense oracle dposv", what);
    test_check(info == 0, name, "info %d", info);
    for (int simd = 0; simd <= 2; simd++) {     /* fh_cpu_cap: C, AVX2, AVX-512 for 8 */
        if ((int)fh_cpu_detected() < simd) {
            for (int k = 0; k < 6; k++)
                test_skip(simd == 1 ? "AVX2 kernels" : "AVX-512 kernel", fh_cpu_why_not());
            continue;
        }
        fh_cpu_level prev = fh_cpu_cap((fh_cpu_level)simd);
        *widest = direct(A, 0, B, Xd, what, simd ? NULL : split);
        direct(A, 1, B, Xd, what, NULL);
        fh_cpu_cap(prev);
    }
    fem_csc_free(A);
    free(D); free(B); free(Xd);
}

int main(void)
{
    test_plan(45);
    int split = 0, widest2 = 0, widest3 = 0;
    one_matrix(G, 0, &split, &widest2);
    test_check(split == 2, "the 2-D grid's supernodal tree splits for two threads", "threads used %d", split);
    one_matrix(G3, 1, &split, &widest3);
    test_check(widest3 >= 20, "the 3-D grid has supernodes of many column blocks", "the widest %d columns",
               widest3);

    /* through fem_factor_solve, the own solve being the default for a supernodal LL^T */
    static double D[N * N], Dc[N * N], B[N * MAXR], Xd[N * MAXR], X[N * MAXR];
    fem_csc *A = grid(D, G, 0);
    for (int i = 0; i < N * MAXR; i++) B[i] = urand() - 0.5;
    memcpy(Dc, D, sizeof D);
    memcpy(Xd, B, sizeof B);
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', N, MAXR, Dc, N, Xd, N);
    fh_error err;
    fem_factor *F = NULL;
    fem_solve_code prev = FEM_SOLVE_CHOLMOD;
    int rc = fem_factor_new(A, NULL, 0, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) prev = fem_factor_set_solve(F, FEM_SOLVE_OWN, 2);
    if (!rc) rc = fem_factor_solve(F, B, X, MAXR, &err);
    test_check(info == 0 && rc == 0 && rel_diff(X, Xd, MAXR) < 1e-12, "fem_factor_solve with FEM_SOLVE_OWN matches dposv",
               "rc %d, largest relative difference %.3g", rc, rc ? 0 : rel_diff(X, Xd, MAXR));
    test_check(prev == FEM_SOLVE_OWN, "the own solve is the default", "fem_factor_set_solve returned %d", (int)prev);
    /* the factor's values packed by the own solve go back for CHOLMOD's, packed again for
     * the own one, and a refactorisation (K + I: the dense oracle again) starts from CHOLMOD's */
    double d[4];
    if (F) fem_factor_set_solve(F, FEM_SOLVE_CHOLMOD, 0);
    d[0] = rc || fem_factor_solve(F, B, X, MAXR, &err) ? INFINITY : rel_diff(X, Xd, MAXR);
    if (F) fem_factor_set_solve(F, FEM_SOLVE_OWN, 0);
    d[1] = rc || fem_factor_solve(F, B, X, 3, &err) ? INFINITY : rel_diff(X, Xd, 3);
    fem_csc *Id = fem_csc_new(N, N);
    for (int j = 0; j < N; j++) { Id->rowind[j] = j; Id->val[j] = 1.0; Id->colptr[j + 1] = j + 1; }
    for (int j = 0; j < N; j++) D[(size_t)j * N + j] += 1.0;
    memcpy(Xd, B, sizeof B);
    info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', N, MAXR, D, N, Xd, N);
    int rc2 = rc ? rc : fem_factor_refactor(F, A, Id, -1.0, NULL, &err);
    d[2] = rc2 || fem_factor_solve(F, B, X, MAXR, &err) ? INFINITY : rel_diff(X, Xd, MAXR);
    if (F) fem_factor_set_solve(F, FEM_SOLVE_CHOLMOD, 0);
    d[3] = rc2 || fem_factor_solve(F, B, X, 2, &err) ? INFINITY : rel_diff(X, Xd, 2);
    if (F) fem_factor_set_solve(F, FEM_SOLVE_OWN, 0);
    test_check(info == 0 && d[0] < 1e-12 && d[1] < 1e-12 && d[2] < 1e-12 && d[3] < 1e-12,
               "own, CHOLMOD's, own, refactorised own and CHOLMOD's solves with one factor match dposv",
               "largest relative differences %.3g %.3g %.3g %.3g", d[0], d[1], d[2], d[3]);
    /* the packed values are the own solve's, not CHOLMOD's: while it holds them CHOLMOD's
     * factor has none (a cholmod_solve on it is refused, not fed the packed layout); once
     * CHOLMOD's solve has taken them back, cholmod_solve on the very object solves as dposv */
    double e[2] = { INFINITY, INFINITY };
    int refused = 0;
    cholmod_common cc;
    cholmod_start(&cc);
    cc.print = 0;
    cc.error_handler = NULL;
    for (int k = 0; k < 2 && !rc2; k++) {
        fem_factor_set_solve(F, k ? FEM_SOLVE_CHOLMOD : FEM_SOLVE_OWN, 0);
        if (fem_factor_solve(F, B, X, 1, &err)) break;
        const cholmod_factor *L = fem_testing_cholmod_factor(F);
        cholmod_dense *b = cholmod_zeros(N, 1, CHOLMOD_REAL, &cc);
        memcpy(b->x, B, sizeof(double) * N);
        cholmod_dense *x = L ? cholmod_solve(CHOLMOD_A, (cholmod_factor *)L, b, &cc) : NULL;
        if (k == 0) refused = L && !L->x && L->xtype == CHOLMOD_PATTERN && !x;
        else e[1] = x ? rel_diff(x->x, Xd, 1) : INFINITY;
        e[0] = k == 0 ? rel_diff(X, Xd, 1) : e[0];
        cholmod_free_dense(&x, &cc);
        cholmod_free_dense(&b, &cc);
    }
    cholmod_finish(&cc);
    test_check(refused && e[0] < 1e-12, "while the own solve holds the values packed, CHOLMOD's factor holds none",
               "refused %d, own solve's difference %.3g", refused, e[0]);
    test_check(e[1] < 1e-12, "after CHOLMOD's solve, cholmod_solve on CHOLMOD's own factor matches dposv",
               "largest relative difference %.3g", e[1]);
    fem_factor_set_solve(F, FEM_SOLVE_OWN, 0);
    fem_csc_free(Id);
    fem_factor_free(F);
    fem_csc_free(A);
    return test_summary();
}
