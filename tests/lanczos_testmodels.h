/* Small test models for the Lanczos tests, built as dense symmetric matrices (column-major,
 * n x n, small n only) and turned into the upper-triangle fem_csc the solver reads.
 * Shared by test_lanczos_dense.c, test_lanczos_arpack.c and test_modes_errors.c. */
#ifndef LANCZOS_TESTMODELS_H
#define LANCZOS_TESTMODELS_H
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "fem/solvers/fem_sparse.h"

static uint64_t tm_rng_ = 88172645463325252ULL;
__attribute__((unused)) static double tm_rand(void)
{
    tm_rng_ ^= tm_rng_ << 13; tm_rng_ ^= tm_rng_ >> 7; tm_rng_ ^= tm_rng_ << 17;
    return (double)(tm_rng_ >> 11) / 9007199254740992.0;
}

/* Upper triangle of a dense symmetric matrix (entries with |a| > 0 kept, diagonal always). */
__attribute__((unused)) static fem_csc *tm_csc(const double *A, int n)
{
    size_t nnz = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i <= j; i++) if (i == j || A[(size_t)j * n + i] != 0) nnz++;
    fem_csc *C = fem_csc_new(n, nnz);
    size_t q = 0;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i <= j; i++) {
            double a = A[(size_t)j * n + i];
            if (i != j && a == 0) continue;
            C->rowind[q] = i; C->val[q] = a; q++;
        }
        C->colptr[j + 1] = (int)q;
    }
    return C;
}

__attribute__((unused)) static void tm_add(double *A, int n, int i, int j, double v)
{
    A[(size_t)j * n + i] += v;
    if (i != j) A[(size_t)i * n + j] += v;
}

/* Spring chain: springs k[e] between masses e-1 and e (mass -1 is the wall when fixed). */
__attribute__((unused)) static void tm_chain(double *K, double *M, int n, int fixed, int off, int N, double kscale)
{
    for (int e = 0; e < n; e++) {
        double k = kscale * (1.0 + tm_rand());
        int a = e - 1, b = e;
        if (a < 0 && !fixed) continue;
        tm_add(K, N, off + b, off + b, k);
        if (a >= 0) { tm_add(K, N, off + a, off + a, k); tm_add(K, N, off + a, off + b, -k); }
    }
    for (int i = 0; i < n; i++) M[(size_t)(off + i) * N + off + i] += 0.5 + tm_rand();
}

/* Random sparse SPD matrix: banded random entries made diagonally dominant. */
__attribute__((unused)) static void tm_random_spd(double *A, int n, int band, double dscale)
{
    for (int j = 0; j < n; j++)
        for (int i = j - band; i < j; i++) {
            if (i < 0) continue;
            if (tm_rand() < 0.5) tm_add(A, n, i, j, dscale * (tm_rand() - 0.5));
        }
    for (int j = 0; j < n; j++) {
        double s = 0;
        for (int i = 0; i < n; i++) if (i != j) s += fabs(A[(size_t)j * n + i]);
        A[(size_t)j * n + j] = s + dscale * (0.1 + tm_rand());
    }
}

/* Membrane-like grid, nx x ny nodes with one DOF each: random springs to the right and
 * upper neighbours, the left column tied to the ground, random masses. Built straight
 * into compressed columns (node j = ix + nx*iy; neighbours below j in the upper triangle
 * are j-1 and j-nx). */
__attribute__((unused)) static void tm_grid(int nx, int ny, fem_csc **Kp, fem_csc **Mp)
{
    int n = nx * ny;
    fem_csc *K = fem_csc_new(n, 3 * (size_t)n), *M = fem_csc_new(n, (size_t)n);
    double *kx = malloc((size_t)n * sizeof *kx), *ky = malloc((size_t)n * sizeof *ky);
    for (int j = 0; j < n; j++) { kx[j] = 1 + tm_rand(); ky[j] = 1 + tm_rand(); }
    size_t q = 0;
    for (int j = 0; j < n; j++) {
        int ix = j % nx, iy = j / nx;
        double d = 0;
        if (ix == 0) d += kx[j];                          /* spring to the ground */
        if (ix > 0) d += kx[j - 1];                       /* spring j-1 -- j */
        if (ix < nx - 1) d += kx[j];                      /* spring j -- j+1 */
        if (iy > 0) d += ky[j - nx];
        if (iy < ny - 1) d += ky[j];
        if (iy > 0) { K->rowind[q] = j - nx; K->val[q++] = -ky[j - nx]; }
        if (ix > 0) { K->rowind[q] = j - 1; K->val[q++] = -kx[j - 1]; }
        K->rowind[q] = j; K->val[q++] = d;
        K->colptr[j + 1] = (int)q;
        M->rowind[j] = j; M->val[j] = 0.5 + tm_rand();
        M->colptr[j + 1] = j + 1;
    }
    free(kx); free(ky);
    *Kp = K; *Mp = M;
}
#endif
