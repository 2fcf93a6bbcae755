/* The LL^T through CHOLMOD's long-integer interface (fem_solver.c, forced by the index64
 * option: the int one serves small factors) against CHOLMOD's int interface called
 * directly here, and against dense LAPACK, on a small sparse SPD matrix
 * (a 2-D 5-point grid with random couplings): the same solution to 1e-12 under every
 * ordering, the same predicted factor size as the int analysis; and the memory check: a
 * "memory available" lowered below the predicted need refuses the factorisation before it
 * starts, with the sizes in the message, and the default limit lets it through. */
#include <cholmod.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>
#include "fem/solvers/fem_solver.h"
#include "testlib.h"

#define G 24                 /* grid side: n = 576 equations */
#define N (G * G)

static unsigned long rng = 987654321;
static double urand(void) { rng = rng * 6364136223846793005UL + 1442695040888963407UL; return (rng >> 11) * (1.0 / 9007199254740992.0); }

/* Dense SPD: the grid Laplacian, random extra couplings, diagonally dominant. */
static void grid_spd(double *D)
{
    memset(D, 0, sizeof(double) * N * N);
    for (int y = 0; y < G; y++)
        for (int x = 0; x < G; x++) {
            int i = y * G + x;
            if (x + 1 < G) D[i * N + i + 1] = D[(i + 1) * N + i] = -1.0 - urand();
            if (y + 1 < G) D[i * N + i + G] = D[(i + G) * N + i] = -1.0 - urand();
            if (x + 1 < G && y + 1 < G && urand() < 0.3) D[i * N + i + G + 1] = D[(i + G + 1) * N + i] = -0.5 * urand();
        }
    for (int i = 0; i < N; i++) {
        double s = 0;
        for (int j = 0; j < N; j++) if (j != i) s += fabs(D[i * N + j]);
        D[i * N + i] = s + 0.01 + urand();
    }
}

static fem_csc *to_csc(const double *D)
{
    size_t nnz = 0;
    for (int j = 0; j < N; j++) for (int i = 0; i <= j; i++) if (D[i * N + j] != 0) nnz++;
    fem_csc *A = fem_csc_new(N, nnz);
    size_t q = 0;
    for (int j = 0; j < N; j++) {
        for (int i = 0; i <= j; i++) if (D[i * N + j] != 0) { A->rowind[q] = i; A->val[q] = D[i * N + j]; q++; }
        A->colptr[j + 1] = (int)q;
    }
    return A;
}

static double max_rel(const double *x, const double *y)
{
    double d = 0, s = 0;
    for (int i = 0; i < N; i++) { d = fmax(d, fabs(x[i] - y[i])); s = fmax(s, fabs(y[i])); }
    return d / s;
}

/* CHOLMOD's int interface directly: x = A \ b; *lnz its factor's predicted entries (AMD). */
static int int_solve(const fem_csc *A, const double *b, double *x, double *lnz)
{
    cholmod_common c;
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_AMD;
    cholmod_sparse v;
    memset(&v, 0, sizeof v);
    v.nrow = v.ncol = N; v.nzmax = fem_csc_nnz(A);
    v.p = A->colptr; v.i = A->rowind; v.x = A->val;
    v.stype = 1; v.itype = CHOLMOD_INT; v.xtype = CHOLMOD_REAL; v.dtype = CHOLMOD_DOUBLE;
    v.sorted = v.packed = 1;
    cholmod_factor *L = cholmod_analyze(&v, &c);
    *lnz = c.lnz;
    int ok = L && cholmod_factorize(&v, L, &c) && c.status == CHOLMOD_OK;
    cholmod_dense bd;
    memset(&bd, 0, sizeof bd);
    bd.nrow = N; bd.ncol = 1; bd.nzmax = N; bd.d = N; bd.x = (void *)b;
    bd.xtype = CHOLMOD_REAL; bd.dtype = CHOLMOD_DOUBLE;
    cholmod_dense *X = ok ? cholmod_solve(CHOLMOD_A, L, &bd, &c) : NULL;
    if (X) memcpy(x, X->x, sizeof(double) * N);
    ok = ok && X;
    cholmod_free_dense(&X, &c);
    cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
    return ok ? 0 : -1;
}

int main(void)
{
    test_plan(10);
    double *D = malloc(sizeof(double) * N * N), *Dc = malloc(sizeof(double) * N * N);
    double b[N], xd[N], xi[N], x[N];
    grid_spd(D);
    fem_csc *A = to_csc(D);
    for (int i = 0; i < N; i++) b[i] = xd[i] = sin(0.37 * i) + 0.2;
    memcpy(Dc, D, sizeof(double) * N * N);
    int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', N, 1, Dc, N, xd, 1);
    double lnz_int = 0;
    test_check(info == 0 && int_solve(A, b, xi, &lnz_int) == 0, "oracles_solve",
               "dense LAPACK (info %d) and CHOLMOD's int interface solve the grid matrix", info);
    test_check(max_rel(xi, xd) < 1e-12, "int_interface_matches_lapack", "CHOLMOD int vs LAPACK %.2g", max_rel(xi, xd));

    const fem_ordering ord[] = { FEM_ORDER_AMD, FEM_ORDER_METIS, FEM_ORDER_NESDIS, FEM_ORDER_BEST };
    fem_factor_options o = FEM_FACTOR_DEFAULTS;
    o.index64 = 1;
    for (int k = 0; k < 4; k++) {
        o.ordering = ord[k];        /* each factor's own options */
        fem_factor *F = NULL;
        fh_error err = { 0, "" };
        int rc = fem_factor_new_opts(A, NULL, 0, FEM_FACTOR_LLT, &o, &F, NULL, &err);
        if (!rc) rc = fem_factor_solve(F, b, x, 1, &err);
        char name[64];
        snprintf(name, sizeof name, "long_interface_%s_matches_int", fem_ordering_name(ord[k]));
        test_check(!rc && max_rel(x, xi) < 1e-12, name, "rc %d (%s), long vs int %.2g", rc, err.msg,
                   rc ? -1.0 : max_rel(x, xi));
        fem_factor_free(F);
    }
    o.ordering = FEM_ORDER_AMD;     /* the factors below take o, the LDL^T (MUMPS) among them */
    fem_factor_stats st;
    fh_error err = { 0, "" };
    int rc = fem_factor_predict(A, FEM_ORDER_AMD, &st, &err);
    test_check(!rc && st.nnz_factor == lnz_int, "predicted_fill_same_as_int_analysis",
               "nnz(L) long %.0f, int %.0f", st.nnz_factor, lnz_int);

    /* the memory check: a limit below the prediction refuses, with the sizes */
    o.mem_available = 0.5 * st.mem_needed;
    fem_factor *F = NULL;
    rc = fem_factor_new_opts(A, NULL, 0, FEM_FACTOR_LLT, &o, &F, NULL, &err);
    char want[64];
    snprintf(want, sizeof want, "%d equations, nnz(K) = %zu", N, fem_csc_nnz(A));
    test_check(rc == FH_EXIT_FAILED && !F && strstr(err.msg, "will not fit in memory") && strstr(err.msg, want) &&
               strstr(err.msg, "nnz(L) = ") && strstr(err.msg, "GFLOP") && strstr(err.msg, "available (the options)"),
               "llt_refused_with_sizes_below_limit", "rc %d: %s", rc, err.msg);
    fem_factor_free(F);
    F = NULL;
    rc = fem_factor_new_opts(A, NULL, 0, FEM_FACTOR_LDLT, &o, &F, NULL, &err);
    test_check(rc == FH_EXIT_FAILED && !F && strstr(err.msg, "will not fit in memory") && strstr(err.msg, "MUMPS"),
               "ldlt_refused_with_sizes_below_limit", "rc %d: %s", rc, err.msg);
    fem_factor_free(F);
    F = NULL;
    o.mem_available = 2.0 * st.mem_needed + 64e6;   /* room for the MUMPS estimate too */
    rc = fem_factor_new_opts(A, NULL, 0, FEM_FACTOR_LLT, &o, &F, NULL, &err);
    if (!rc) rc = fem_factor_solve(F, b, x, 1, &err);
    test_check(!rc && max_rel(x, xd) < 1e-12, "llt_runs_above_limit", "rc %d (%s)", rc, rc ? err.msg : "");
    fem_factor_free(F);
    fem_csc_free(A);
    free(D); free(Dc);
    return test_summary();
}
