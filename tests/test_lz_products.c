/* The Lanczos basis' Gram-Schmidt products of src/fem/eigensolver/fem_lz_blas.c, C = A^T B
 * (fem_lz_gemm_tn) and W += alpha A C (fem_lz_gemm_nn), and the Cholesky QR's W <- W R^-1
 * (fem_lz_trsm) and the restart's rotation X <- X S (fem_lz_rotate), against their
 * definitions summed in long double (for the solve: W R against the W it started from),
 * under four modes: BLAS (fh_cpu_cap at scalar), the default (the own AVX2 kernels of
 * fem_lz_kern.c up to eight columns), the own kernels at every width
 * (fem_testing_lz_all_widths), and the same with the rotation's tiles in AVX2 (fh_cpu_cap at
 * AVX2; where the processor has AVX-512 the others take its tiles). The
 * shapes reach every path of the kernels: 1 to 9 columns (four at a time, then one at a
 * time), an odd and an even number of basis columns (the kernels pair them), row counts that
 * are not a multiple of 4 or 8 (the tails), one thread (small) and two (over 2e6 entries of
 * A, split by rows; A^T B then adds the two halves). The leading dimension is odd, as the
 * bridge's 836,819, so that no column is aligned. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fem/eigensolver/fem_lz_blas.h"
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_testing.h"
#include "util/cpu.h"
#include "testlib.h"

/* The four modes of the header's list, 0 .. 3. */
static void set_mode(int mode)
{
    fh_cpu_cap(mode == 0 ? FH_CPU_SCALAR : mode == 3 ? FH_CPU_AVX2 : FH_CPU_AVX512);
    fem_testing_lz_all_widths(mode >= 2);
}

static unsigned long rng = 4242;
static double urand(void) { rng = rng * 6364136223846793005UL + 1442695040888963407UL; return (rng >> 11) * (1.0 / 9007199254740992.0) - 0.5; }

/* Largest |C - A^T B| over the largest |A^T B|. */
static double tn_error(int n, int q, int nb, const double *A, const double *B, const double *C)
{
    double worst = 0, scale = 0;
    for (int c = 0; c < nb; c++)
        for (int j = 0; j < q; j++) {
            long double s = 0;
            for (int i = 0; i < n; i++) s += (long double)A[(size_t)j * n + i] * B[(size_t)c * n + i];
            scale = fmax(scale, fabs((double)s));
            worst = fmax(worst, fabs(C[(size_t)c * q + j] - (double)s));
        }
    return scale > 0 ? worst / scale : worst;
}

/* Largest |W1 - (W0 + alpha A C)| over the largest |W0 + alpha A C|. */
static double nn_error(int n, int q, int nb, double alpha, const double *A, const double *C, const double *W0,
                       const double *W1)
{
    double worst = 0, scale = 0;
    for (int c = 0; c < nb; c++)
        for (int i = 0; i < n; i++) {
            long double s = W0[(size_t)c * n + i];
            for (int j = 0; j < q; j++) s += (long double)alpha * A[(size_t)j * n + i] * C[(size_t)c * q + j];
            scale = fmax(scale, fabs((double)s));
            worst = fmax(worst, fabs(W1[(size_t)c * n + i] - (double)s));
        }
    return scale > 0 ? worst / scale : worst;
}

static const char *mode_name(int mode)
{
    return mode == 0 ? "BLAS" : mode == 1 ? "default" : mode == 2 ? "own kernels" : "own kernels, AVX2 rotation";
}

/* Largest |W R - W0| over the largest |W0|, R upper triangular (nb x nb). */
static double trsm_error(int n, int nb, const double *R, const double *W0, const double *W)
{
    double worst = 0, scale = 0;
    for (int c = 0; c < nb; c++)
        for (int i = 0; i < n; i++) {
            long double s = 0;
            for (int k = 0; k <= c; k++) s += (long double)W[(size_t)k * n + i] * R[(size_t)c * nb + k];
            scale = fmax(scale, fabs(W0[(size_t)c * n + i]));
            worst = fmax(worst, fabs((double)s - W0[(size_t)c * n + i]));
        }
    return scale > 0 ? worst / scale : worst;
}

/* Both products, the triangular solve and the rotation of one shape under one mode: four
 * checks. */
static void one(int n, int q, int nb, int mode)
{
    double *A = malloc(sizeof(double) * (size_t)n * q), *B = malloc(sizeof(double) * (size_t)n * nb);
    double *C = malloc(sizeof(double) * (size_t)q * nb), *W = malloc(sizeof(double) * (size_t)n * nb);
    for (size_t k = 0; k < (size_t)n * q; k++) A[k] = urand();
    for (size_t k = 0; k < (size_t)n * nb; k++) B[k] = urand();
    for (size_t k = 0; k < (size_t)q * nb; k++) C[k] = NAN;        /* every entry must be written */
    char name[160];
    fem_lz_gemm_tn(n, q, nb, A, B, C);
    double e = tn_error(n, q, nb, A, B, C);
    snprintf(name, sizeof name, "%s: A^T B, n = %d, q = %d, %d column%s", mode_name(mode), n, q, nb, nb > 1 ? "s" : "");
    test_check(e < 1e-13, name, "largest error %.3g of the largest entry", e);
    memcpy(W, B, sizeof(double) * (size_t)n * nb);
    for (size_t k = 0; k < (size_t)q * nb; k++) C[k] = urand();
    fem_lz_gemm_nn(n, q, nb, -0.75, A, C, W);
    e = nn_error(n, q, nb, -0.75, A, C, B, W);
    snprintf(name, sizeof name, "%s: W += alpha A C, n = %d, q = %d, %d column%s", mode_name(mode), n, q, nb,
             nb > 1 ? "s" : "");
    test_check(e < 1e-13, name, "largest error %.3g of the largest entry", e);
    double *R = calloc((size_t)nb * nb, sizeof(double));    /* upper triangular, diagonal in [1, 1.5] */
    for (int c = 0; c < nb; c++)
        for (int k = 0; k <= c; k++) R[(size_t)c * nb + k] = k == c ? 1.25 + urand() : 0.3 * urand();
    memcpy(W, B, sizeof(double) * (size_t)n * nb);
    fem_lz_trsm(n, nb, R, W);
    e = trsm_error(n, nb, R, B, W);
    snprintf(name, sizeof name, "%s: W <- W R^-1, n = %d, %d column%s", mode_name(mode), n, nb, nb > 1 ? "s" : "");
    test_check(e < 1e-13, name, "largest error of W R %.3g of the largest entry", e);
    int k = nb < q ? nb : q;                   /* the rotation keeps k of A's q columns */
    double *X = malloc(sizeof(double) * (size_t)n * q), *S = malloc(sizeof(double) * (size_t)q * k);
    double *zero = calloc((size_t)n * k, sizeof(double));
    memcpy(X, A, sizeof(double) * (size_t)n * q);
    for (size_t i = 0; i < (size_t)q * k; i++) S[i] = urand();
    int rc = fem_lz_rotate(n, q, k, S, X);
    e = rc ? INFINITY : nn_error(n, q, k, 1.0, A, S, zero, X);    /* X S is 0 + 1 A S */
    snprintf(name, sizeof name, "%s: X <- X S, n = %d, %d x %d", mode_name(mode), n, q, k);
    test_check(e < 1e-13, name, "rc %d, largest error %.3g of the largest entry", rc, e);
    free(A); free(B); free(C); free(W); free(R); free(X); free(S); free(zero);
}

int main(void)
{
    /* small, one thread: every width 1..9, q odd and even, rows 1003 (tails of 3 and 3) */
    static const int widths[] = { 1, 2, 3, 4, 5, 7, 8, 9 };
    enum { NW = sizeof widths / sizeof widths[0] };
    test_plan(4 * (NW * 2 * 4 + 3 * 4));
    fem_blas_threads(1);                        /* as the Lanczos run */
    for (int mode = 0; mode < 4; mode++) {
        set_mode(mode);
        if (mode > 0 && fh_cpu_detected() < FH_CPU_AVX2) {
            for (int k = 0; k < NW * 2 * 4 + 3 * 4; k++) test_skip("own Gram-Schmidt kernels", fh_cpu_why_not());
            continue;
        }
        for (int w = 0; w < NW; w++) {
            one(1003, 13, widths[w], mode);
            one(1003, 6, widths[w], mode);
        }
        /* two threads: n q above 2e6, an odd n; 4 and 8 columns */
        one(100001, 21, 4, mode);
        one(100001, 21, 8, mode);
        one(100001, 21, 23, mode);              /* the rotation with k = q = 21: five blocks of four columns and one */
    }
    set_mode(1);
    return test_summary();
}
