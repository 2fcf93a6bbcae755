/* The CHOLMOD wrapper against dense LAPACK on small random sparse pencils:
 * - solves of K - sigma*M agree with a dense LAPACK solve,
 * - the LDL^T negative-pivot count equals the number of generalized eigenvalues below
 *   sigma (Sylvester's law of inertia), eigenvalues from LAPACKE_dsygv, and so does the
 *   MUMPS inertia count used for the Sturm checks, also with the elimination order given
 *   (CHOLMOD's AMD, the LL^T's), and at shifts between the members of a cluster of 12
 *   eigenvalues 1e-9 apart (relative),
 * - a singular K (a free DOF) is caught by LLT with the right column,
 * - symv and add agree with dense products. */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>
#include "fem/solvers/fem_inertia.h"
#include "fem/solvers/fem_solver.h"
#include "testlib.h"

static unsigned long rng = 12345;
static double urand(void) { rng = rng * 6364136223846793005UL + 1442695040888963407UL; return (rng >> 11) * (1.0 / 9007199254740992.0); }

/* Random sparse SPD matrix: a chain plus random couplings, diagonally dominant. */
static void random_spd(int n, double *D, double scale)
{
    memset(D, 0, sizeof(double) * n * n);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < j; i++)
            if (i == j - 1 || urand() < 0.15) { double a = -scale * urand(); D[i * n + j] = D[j * n + i] = a; }
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int j = 0; j < n; j++) if (j != i) s += fabs(D[i * n + j]);
        D[i * n + i] = s + scale * (0.1 + urand());
    }
}

static fem_csc *to_csc(int n, const double *D)
{
    size_t nnz = 0;
    for (int j = 0; j < n; j++) for (int i = 0; i <= j; i++) if (D[i * n + j] != 0) nnz++;
    fem_csc *A = fem_csc_new(n, nnz);
    size_t q = 0;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i <= j; i++) if (D[i * n + j] != 0) { A->rowind[q] = i; A->val[q] = D[i * n + j]; q++; }
        A->colptr[j + 1] = (int)q;
    }
    return A;
}

int main(void)
{
    test_plan(12);
    enum { N = 60 };
    static double Kd[N * N], Md[N * N], A[N * N], B[N * N], w[N];
    random_spd(N, Kd, 10.0);
    random_spd(N, Md, 1.0);
    fem_csc *K = to_csc(N, Kd), *M = to_csc(N, Md);
    memcpy(A, Kd, sizeof A); memcpy(B, Md, sizeof B);
    int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', N, A, N, B, N, w);
    test_check(info == 0, "dense oracle dsygv", "info %d", info);

    /* symv and add against dense products */
    double x[N], y[N], yd[N];
    for (int i = 0; i < N; i++) x[i] = urand() - 0.5;
    fem_csc *C = fem_csc_add(K, -0.7, M);
    fem_csc_symv(C, x, y);
    double err = 0;
    for (int i = 0; i < N; i++) {
        yd[i] = 0;
        for (int j = 0; j < N; j++) yd[i] += (Kd[i * N + j] - 0.7 * Md[i * N + j]) * x[j];
        err = fmax(err, fabs(y[i] - yd[i]));
    }
    test_check(err < 1e-12 * 10 * N, "symv of K - 0.7 M matches dense", "max err %g", err);

    /* solve against the dense residual */
    fh_error e; fem_factor *F; int bad;
    int rc = fem_factor_new(K, M, -0.5, FEM_FACTOR_LLT, &F, &bad, &e);
    test_check(rc == 0, "LLT of K + 0.5 M", "%s", rc ? e.msg : "");
    if (rc == 0) {
        double xs[2 * N], b2[2 * N];
        for (int i = 0; i < 2 * N; i++) b2[i] = urand();
        fem_factor_solve(F, b2, xs, 2, &e);
        double res = 0, bn = 0;
        for (int r = 0; r < 2; r++)
            for (int i = 0; i < N; i++) {
                double s = 0;
                for (int j = 0; j < N; j++) s += (Kd[i * N + j] + 0.5 * Md[i * N + j]) * xs[r * N + j];
                res = fmax(res, fabs(s - b2[r * N + i])); bn = fmax(bn, fabs(b2[r * N + i]));
            }
        test_check(res < 1e-10 * bn, "two right-hand sides solve to 1e-10", "residual %g", res);
        fem_factor_free(F);
    }

    /* an indefinite K - sigma*M (sigma between eigenvalues 10 and 11) solves accurately */
    {
        double sigma = 0.5 * (w[9] + w[10]), xs[N], b1[N], res = 0, bn = 0;
        rc = fem_factor_new(K, M, sigma, FEM_FACTOR_LDLT, &F, &bad, &e);
        test_check(rc == 0, "LDLT of an indefinite K - sigma M", "%s", rc ? e.msg : "");
        if (rc == 0) {
            for (int i = 0; i < N; i++) b1[i] = urand() - 0.5;
            fem_factor_solve(F, b1, xs, 1, &e);
            for (int i = 0; i < N; i++) {
                double s2 = 0;
                for (int j = 0; j < N; j++) s2 += (Kd[i * N + j] - sigma * Md[i * N + j]) * xs[j];
                res = fmax(res, fabs(s2 - b1[i])); bn = fmax(bn, fabs(b1[i]));
            }
            test_check(res < 1e-9 * bn, "indefinite solve to 1e-9", "residual %g", res);
            fem_factor_free(F);
        }
    }

    /* inertia at shifts between and beside eigenvalues */
    int all_ok = 1;
    for (int k = 0; k <= N; k += 7) {
        double sigma = k == 0 ? 0.5 * w[0] : (k >= N ? w[N - 1] * 1.1 : 0.5 * (w[k - 1] + w[k]));
        int want = 0;
        for (int i = 0; i < N; i++) if (w[i] < sigma) want++;
        rc = fem_factor_new(K, M, sigma, FEM_FACTOR_LDLT, &F, &bad, &e);
        int got = rc ? -1 : fem_factor_get_stats(F)->negative_pivots;
        if (got != want) { all_ok = 0; printf("sigma %g: %d negative pivots, %d eigenvalues below\n", sigma, got, want); }
        fem_factor_free(F);
    }
    test_check(all_ok, "LDLT negative pivots count the eigenvalues below the shift", "");
    all_ok = 1;
    for (int k = 0; k <= N; k += 3) {
        double sigma = k == 0 ? 0.5 * w[0] : (k >= N ? w[N - 1] * 1.1 : 0.5 * (w[k - 1] + w[k]));
        int want = 0, got = -1;
        for (int i = 0; i < N; i++) if (w[i] < sigma) want++;
        rc = fem_inertia(K, M, sigma, NULL, &got, NULL, &e);
        if (rc || got != want) { all_ok = 0; printf("sigma %g: inertia %d (rc %d), %d eigenvalues below\n", sigma, got, rc, want); }
    }
    test_check(all_ok, "MUMPS inertia counts the eigenvalues below the shift", "");

    /* the same counts with the elimination order given: CHOLMOD's AMD of K - sigma M, and the
       order of the LL^T of K + 0.5 M (same pattern), as the modes may hand it over */
    all_ok = 1;
    {
        int order[N], llt[N];
        fem_factor *Fl = NULL;
        rc = fem_factor_new(K, M, -0.5, FEM_FACTOR_LLT, &Fl, &bad, &e);
        if (rc || fem_factor_order(Fl, llt)) all_ok = 0;
        fem_factor_free(Fl);
        for (int k = 0; all_ok && k <= N; k += 5) {
            double sigma = k == 0 ? 0.5 * w[0] : (k >= N ? w[N - 1] * 1.1 : 0.5 * (w[k - 1] + w[k]));
            int want = 0, got_amd = -1, got_llt = -1;
            for (int i = 0; i < N; i++) if (w[i] < sigma) want++;
            fem_csc *S = fem_csc_add(K, -sigma, M);
            rc = fem_pattern_order(S, FEM_ORDER_AMD, order, &e);
            fem_csc_free(S);
            if (!rc) rc = fem_inertia_ordered(K, M, sigma, NULL, order, &got_amd, NULL, &e);
            if (!rc) rc = fem_inertia_ordered(K, M, sigma, NULL, llt, &got_llt, NULL, &e);
            if (rc || got_amd != want || got_llt != want) {
                all_ok = 0;
                printf("sigma %g: given AMD %d, given LL^T order %d (rc %d), %d eigenvalues below\n", sigma, got_amd, got_llt, rc, want);
            }
        }
        order[3] = order[4];          /* no longer a permutation */
        int got = -1;
        rc = fem_inertia_ordered(K, M, w[5], NULL, order, &got, NULL, &e);
        test_check(rc == FH_EXIT_FAILED && strstr(e.msg, "permutation"), "an order that is not a permutation is refused",
                   "rc %d: %s", rc, rc ? e.msg : "");
    }
    test_check(all_ok, "MUMPS inertia with a given order (AMD, the LL^T's) counts the eigenvalues below the shift", "");

    /* a cluster: 12 chains of 5 springs and masses, chain b 1 + b*1e-9 times as stiff, their
       DOFs interleaved, so the lowest eigenvalue comes 12 times within 1.1e-8 of itself;
       shifts between the members must count 1, 2, ..., 11 (dense dsygv agrees) */
    {
        enum { NB = 12, NC = 5, NN = NB * NC };
        static double Kc[NN * NN], Mc[NN * NN], A2[NN * NN], B2[NN * NN], wc[NN];
        const double delta = 1e-9;
        memset(Kc, 0, sizeof Kc); memset(Mc, 0, sizeof Mc);
        for (int b = 0; b < NB; b++)
            for (int i = 0; i < NC; i++) {
                int g = i * NB + b, h = (i + 1) * NB + b;
                double k = 1000.0 * (1.0 + b * delta);
                Kc[g * NN + g] += k;                      /* spring to the ground or to DOF i-1 */
                if (i + 1 < NC) { Kc[g * NN + g] += k; Kc[g * NN + h] = Kc[h * NN + g] = -k; }
                Mc[g * NN + g] = 2.0;
                if (i + 1 < NC) { Mc[g * NN + h] = Mc[h * NN + g] = 0.25; Mc[g * NN + g] += 0.5; }
            }
        memcpy(A2, Kc, sizeof Kc); memcpy(B2, Mc, sizeof Mc);
        info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', NN, A2, NN, B2, NN, wc);
        fem_csc *Kcc = to_csc(NN, Kc), *Mcc = to_csc(NN, Mc);
        int ok = info == 0, worst_b = -1, worst_got = -1;
        for (int b = 0; ok && b < NB - 1; b++) {
            double sigma = 0.5 * (wc[b] + wc[b + 1]);
            int want = 0, got = -1;
            for (int i = 0; i < NN; i++) want += wc[i] < sigma;
            rc = fem_inertia(Kcc, Mcc, sigma, NULL, &got, NULL, &e);
            if (rc || got != want || want != b + 1) { ok = 0; worst_b = b; worst_got = got; }
        }
        test_check(ok, "Sturm counts inside a cluster of 12 eigenvalues 1e-9 apart (relative) match dsygv",
                   "dsygv info %d, cluster %.12g .. %.12g; first wrong at member %d: counted %d", info, wc[0], wc[NB - 1],
                   worst_b, worst_got);
        fem_csc_free(Kcc); fem_csc_free(Mcc);
    }

    /* a zero row/column: equation 17 has no stiffness at all */
    for (int i = 0; i < N; i++) { Kd[17 * N + i] = Kd[i * N + 17] = 0; }
    fem_csc *Ks = to_csc(N, Kd);
    rc = fem_factor_new(Ks, NULL, 0, FEM_FACTOR_LLT, &F, &bad, &e);
    test_check(rc == FH_EXIT_BADINPUT && bad == 17, "singular K names the free equation", "rc %d bad %d", rc, bad);
    fem_factor_free(rc ? NULL : F);
    fem_csc_free(Ks); fem_csc_free(C); fem_csc_free(K); fem_csc_free(M);
    return test_summary();
}
