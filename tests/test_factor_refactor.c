/* fem_factor_refactor(), which the transient and shift strategies lean on: a new shift on
 * the same factor must solve like a fresh dense LAPACK solve of K - sigma*M; a refactor
 * that fails (a shift above the lowest eigenvalue under LL^T, matrices of the wrong size)
 * must leave a factor that refuses to solve, never one that solves with a stale or freed
 * matrix; and a later refactor must make it usable again, also with a new pattern (a
 * re-analysis) and for MUMPS' LDL^T, whose negative pivots must count the eigenvalues
 * below the shift (LAPACK's dsygv is the oracle). Run it under `make test SAN=1` too:
 * the fault it guards against was a use after free. */
#include <lapacke.h>
#include "fem/solvers/fem_solver.h"
#include "lanczos_testmodels.h"
#include "testlib.h"

#define N 40

static double Kd[N * N], Md[N * N], w[N];

/* max |x - x_ref| / max |x_ref| for A x = b, x_ref from LAPACK's dgesv of the dense A. */
static double dense_error(double sigma, const double *b, const double *x)
{
    static double A[N * N], xr[N];
    lapack_int ipiv[N];
    for (int i = 0; i < N * N; i++) A[i] = Kd[i] - sigma * Md[i];
    memcpy(xr, b, sizeof xr);
    if (LAPACKE_dgesv(LAPACK_COL_MAJOR, N, 1, A, N, ipiv, xr, N)) return INFINITY;
    double e = 0, s = 0;
    for (int i = 0; i < N; i++) { e = fmax(e, fabs(x[i] - xr[i])); s = fmax(s, fabs(xr[i])); }
    return e / s;
}

/* Solves with F and compares with the dense solve at sigma. */
static void check_solve(fem_factor *F, double sigma, const char *name)
{
    double b[N], x[N];
    for (int i = 0; i < N; i++) b[i] = tm_rand() - 0.5;
    fh_error err = { 0, "" };
    int rc = fem_factor_solve(F, b, x, 1, &err);
    double e = rc ? INFINITY : dense_error(sigma, b, x);
    test_check(rc == 0 && e < 1e-9, name, "rc %d %s, error %.3g against LAPACK", rc, err.msg, e);
}

/* A solve on F must be refused and leave X as it was. */
static void check_refused(fem_factor *F, const char *name)
{
    double b[N], x[N];
    for (int i = 0; i < N; i++) { b[i] = 1; x[i] = 12345; }
    fh_error err = { 0, "" };
    int rc = fem_factor_solve(F, b, x, 1, &err), same = 1;
    for (int i = 0; i < N; i++) same &= x[i] == 12345;
    test_check(rc == FH_EXIT_FAILED && same && !fem_factor_usable(F) && strstr(err.msg, "refused"), name,
               "rc %d, X untouched %d: %s", rc, same, err.msg);
}

int main(void)
{
    test_plan(16);
    tm_random_spd(Kd, N, 4, 10.0);
    for (int i = 0; i < N; i++) Md[(size_t)i * N + i] = 0.5 + tm_rand();
    static double Kc[N * N], Mc[N * N];
    memcpy(Kc, Kd, sizeof Kc);
    memcpy(Mc, Md, sizeof Mc);
    int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', N, Kc, N, Mc, N, w);
    fem_csc *K = tm_csc(Kd, N), *M = tm_csc(Md, N);
    fem_csc *M1 = fem_csc_new(N - 1, (size_t)(N - 1));
    for (int j = 0; j < N - 1; j++) { M1->rowind[j] = j; M1->val[j] = 1; M1->colptr[j + 1] = j + 1; }
    fh_error err = { 0, "" };
    fem_factor *F = NULL;
    int bad = -2;

    int rc = fem_factor_new(K, M, -1.0, FEM_FACTOR_LLT, &F, &bad, &err);
    test_check(info == 0 && rc == 0, "LLT factor of K + M", "dsygv %d, rc %d %s", info, rc, err.msg);
    if (rc) return test_summary();        /* nothing below can run: the plan's shortfall fails it */
    check_solve(F, -1.0, "LLT solve matches LAPACK (sigma = -1)");

    double s1 = 0.5 * w[0];
    rc = fem_factor_refactor(F, K, M, s1, &bad, &err);
    test_check(rc == 0 && bad == -1, "refactor with a new shift below the lowest eigenvalue", "rc %d %s", rc, rc ? err.msg : "");
    check_solve(F, s1, "solve after the refactor matches LAPACK at the new shift");

    double sbad = 0.5 * (w[2] + w[3]);
    rc = fem_factor_refactor(F, K, M, sbad, &bad, &err);
    test_check(rc == FH_EXIT_BADINPUT && bad >= 0 && bad < N && strstr(err.msg, "not positive definite"),
               "refactor above three eigenvalues fails under LLT, naming a column", "rc %d, column %d: %s", rc, bad, err.msg);
    check_refused(F, "solve after the failed refactor is refused");
    test_check(fem_factor_n(F) == N && fem_factor_get_stats(F)->zero_pivot_col == bad,
               "the failed factor still answers its size and where it broke down", "n %d", fem_factor_n(F));

    double s2 = 0.3 * w[0];
    rc = fem_factor_refactor(F, K, M, s2, &bad, &err);
    test_check(rc == 0 && fem_factor_usable(F), "a further refactor recovers the factor", "rc %d %s", rc, rc ? err.msg : "");
    check_solve(F, s2, "solve after the recovery matches LAPACK");

    rc = fem_factor_refactor(F, K, M1, s2, &bad, &err);
    test_check(rc == FH_EXIT_FAILED, "refactor with a mass matrix of the wrong size fails", "rc %d %s", rc, rc ? err.msg : "");
    check_refused(F, "solve after that failure is refused");

    /* a new pattern (one more coupling), no shift: the factor re-analyses */
    tm_add(Kd, N, 0, N - 1, -0.25);
    tm_add(Kd, N, 0, 0, 0.25);
    tm_add(Kd, N, N - 1, N - 1, 0.25);
    fem_csc *K2 = tm_csc(Kd, N);
    rc = fem_factor_refactor(F, K2, NULL, 0.0, &bad, &err);
    test_check(rc == 0, "refactor with a new pattern after a failure", "rc %d %s", rc, rc ? err.msg : "");
    check_solve(F, 0.0, "solve with the new pattern matches LAPACK");
    fem_factor_free(F);

    /* MUMPS' LDL^T: indefinite shifts, inertia and the same failure rules */
    memcpy(Kc, Kd, sizeof Kc);
    memcpy(Mc, Md, sizeof Mc);
    info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', N, Kc, N, Mc, N, w);
    double sa = 0.5 * (w[1] + w[2]), sb = 0.5 * (w[4] + w[5]);
    F = NULL;
    rc = fem_factor_new(K2, M, sa, FEM_FACTOR_LDLT, &F, &bad, &err);
    int neg = rc ? -1 : fem_factor_get_stats(F)->negative_pivots;
    test_check(info == 0 && rc == 0 && neg == 2, "LDLT between eigenvalues 2 and 3: two negative pivots",
               "rc %d, %d negative %s", rc, neg, rc ? err.msg : "");
    if (rc) return test_summary();
    rc = fem_factor_refactor(F, K2, M1, sb, &bad, &err);
    int refused = rc == FH_EXIT_FAILED && !fem_factor_usable(F);
    rc = fem_factor_refactor(F, K2, M, sb, &bad, &err);
    neg = fem_factor_get_stats(F)->negative_pivots;
    test_check(refused && rc == 0 && neg == 5, "LDLT refactor fails cleanly, then recovers with five negative pivots",
               "rc %d, %d negative %s", rc, neg, rc ? err.msg : "");
    check_solve(F, sb, "LDLT solve after the refactor matches LAPACK");
    fem_factor_free(F);
    fem_csc_free(K); fem_csc_free(K2); fem_csc_free(M); fem_csc_free(M1);
    return test_summary();
}
