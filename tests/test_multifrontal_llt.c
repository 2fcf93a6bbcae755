/* The LL^T by our multifrontal factorisation on CHOLMOD's analysis (src/fem/solvers/
 * fem_multifrontal.c, fem_solver.c's own_numeric) against dense LAPACK: on an S4 plate,
 * K + c M factorised by it (factor_method multifrontal_in_core) solves as dposv does, and
 * as CHOLMOD's own numeric factorisation (fem_testing_numeric_cholmod) does; K - sigma M above
 * its third eigenvalue is refused by it and reported by CHOLMOD as before, at the same
 * equation either way. */
#include <lapacke.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_testing.h"
#include "modes_testinp.h"
#include "testlib.h"

static double *dense_of(const fem_csc *K, const fem_csc *M, double sigma)
{
    int n = K->n;
    double *D = calloc((size_t)n * n, sizeof *D);
    for (int j = 0; j < n; j++)
        for (int p = K->colptr[j]; p < K->colptr[j + 1]; p++) {
            int i = K->rowind[p];
            double a = K->val[p] - sigma * M->val[p];
            D[(size_t)j * n + i] = D[(size_t)i * n + j] = a;
        }
    return D;
}

/* x from the factor, against dposv's: the largest difference over the largest |x|. */
static double solve_error(const fem_csc *K, const fem_csc *M, double sigma, fem_factor *F)
{
    int n = K->n;
    double *b = calloc((size_t)n + 1, sizeof(double)), *x = calloc((size_t)n + 1, sizeof(double));
    double *xd = calloc((size_t)n + 1, sizeof(double)), *D = dense_of(K, M, sigma);
    for (int i = 0; i < n; i++) b[i] = xd[i] = sin(0.37 * i) + 0.1;
    fh_error err = { 0 };
    int rc = fem_factor_solve(F, b, x, 1, &err);
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', n, 1, D, n, xd, n);
    double worst = 0, scale = 0;
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs(xd[i]));
    for (int i = 0; i < n; i++) worst = fmax(worst, fabs(x[i] - xd[i]) / scale);
    free(b); free(x); free(xd); free(D);
    return rc || info ? INFINITY : worst;
}

int main(void)
{
    test_plan(5);
    char *text = mt_plate(14, 1.0, 0.01, 2.1e11, 0.3, 7850, 1);
    fem_model *m = NULL;
    fem_system *s = NULL;
    fh_error err = { 0 };
    int rc = mt_system(text, &m, &s, &err);
    if (rc) printf("  %s\n", err.msg);
    const double shift = -1000.0;    /* K + 1000 M */
    double e[2] = { INFINITY, INFINITY };
    const char *method[2] = { "", "" };
    for (int k = 0; k < 2 && !rc; k++) {
        fem_testing_numeric_cholmod(k == 1);
        fem_factor *F = NULL;
        if (fem_factor_new(s->K, s->M, shift, FEM_FACTOR_LLT, &F, NULL, &err) == 0) {
            method[k] = fem_factor_get_method(F)->method;
            e[k] = solve_error(s->K, s->M, shift, F);
        } else printf("  %s\n", err.msg);
        fem_factor_free(F);
    }
    fem_testing_numeric_cholmod(0);
    test_check(!strcmp(method[0], "multifrontal_in_core") && e[0] < 1e-10, "K + c M: the multifrontal LL^T solves as dposv",
               "method %s, error %.3g", method[0], e[0]);
    test_check(!strcmp(method[1], "cholmod_in_core") && e[1] < 1e-10, "CHOLMOD's numeric factorisation (fem_testing.h) solves as dposv",
               "method %s, error %.3g", method[1], e[1]);
    /* above the third eigenvalue: not positive definite */
    double *D = s ? dense_of(s->K, s->M, 0) : NULL, *B = NULL, *w = NULL;
    int n = s ? s->neq : 0;
    if (s) {
        B = calloc((size_t)n * n, sizeof *B);
        w = malloc(sizeof(double) * (size_t)n);
        for (int j = 0; j < n; j++)
            for (int p = s->M->colptr[j]; p < s->M->colptr[j + 1]; p++)
                B[(size_t)j * n + s->M->rowind[p]] = B[(size_t)s->M->rowind[p] * n + j] = s->M->val[p];
    }
    int info = s ? LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'N', 'U', n, D, n, B, n, w) : -1;
    int bad[2] = { -2, -2 }, code[2] = { 0, 0 };
    char msg[2][2048] = { "", "" };
    for (int k = 0; k < 2 && !info; k++) {
        fem_testing_numeric_cholmod(k == 1);
        fem_factor *F = NULL;
        fh_error e2 = { 0 };
        code[k] = fem_factor_new(s->K, s->M, 0.5 * (w[2] + w[3]), FEM_FACTOR_LLT, &F, &bad[k], &e2);
        snprintf(msg[k], sizeof msg[k], "%s", e2.msg);
        fem_factor_free(F);
    }
    fem_testing_numeric_cholmod(0);
    test_check(code[0] == FH_EXIT_BADINPUT && strstr(msg[0], "not positive definite") && bad[0] >= 0,
               "K - sigma M indefinite: refused, then reported as a breakdown", "rc %d, equation %d: %s", code[0], bad[0],
               msg[0]);
    test_check(code[1] == code[0] && bad[1] == bad[0], "the same equation as CHOLMOD's numeric factorisation names",
               "%d and %d", bad[0], bad[1]);
    /* a refactorisation reuses the analysis and is ours again */
    fem_factor *F = NULL;
    double e3 = INFINITY;
    const char *m3 = "";
    if (s && fem_factor_new(s->K, s->M, shift, FEM_FACTOR_LLT, &F, NULL, &err) == 0 &&
        fem_factor_refactor(F, s->K, s->M, 2 * shift, NULL, &err) == 0) {
        m3 = fem_factor_get_method(F)->method;
        e3 = solve_error(s->K, s->M, 2 * shift, F);
    }
    fem_factor_free(F);
    test_check(!strcmp(m3, "multifrontal_in_core") && e3 < 1e-10, "a refactorisation at another shift: ours, as dposv",
               "method %s, error %.3g", m3, e3);
    free(D); free(B); free(w);
    fem_system_free(s);
    fem_model_free(m);
    free(text);
    return test_summary();
}
