/* Symmetric compressed-column matrices, upper triangle stored (see fem_sparse.h). */
#include "fem/solvers/fem_sparse.h"
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

fem_csc *fem_csc_new(int n, size_t nnz)
{
    fem_csc *A = calloc(1, sizeof *A);
    if (!A) return NULL;
    A->n = n;
    A->colptr = calloc((size_t)n + 1, sizeof *A->colptr);
    A->rowind = malloc((nnz ? nnz : 1) * sizeof *A->rowind);
    A->val = calloc(nnz ? nnz : 1, sizeof *A->val);
    if (!A->colptr || !A->rowind || !A->val) { fem_csc_free(A); return NULL; }
    return A;
}

void fem_csc_free(fem_csc *A)
{
    if (!A) return;
    free(A->colptr); free(A->rowind); free(A->val); free(A);
}

size_t fem_csc_nnz(const fem_csc *A) { return (size_t)A->colptr[A->n]; }

fem_csc *fem_csc_copy(const fem_csc *A)
{
    size_t nnz = fem_csc_nnz(A);
    fem_csc *B = fem_csc_new(A->n, nnz);
    if (!B) return NULL;
    memcpy(B->colptr, A->colptr, ((size_t)A->n + 1) * sizeof *A->colptr);
    memcpy(B->rowind, A->rowind, nnz * sizeof *A->rowind);
    memcpy(B->val, A->val, nnz * sizeof *A->val);
    return B;
}

/* Column j holds A(i,j) for i <= j; each off-diagonal entry also stands for A(j,i). */
/* y = A x for G interleaved columns (x[i G + c]); called with G = 1. Two accumulators for
 * the column's own sum (even and odd entries): with one, each entry waits for the previous
 * addition (4 cycles), and that, not reading A, bounded the product (full bridge's M:
 * 32 ms a product before, 22 ms after). The diagonal, when present, is a column's last
 * entry (rows sorted, upper triangle). Measured too: G = 4 columns in one pass over A, laid
 * out row by row, was no faster than four passes (the transposes cost what the shared
 * reads of A saved), so fem_csc_symm goes column by column. */
static inline __attribute__((always_inline)) void symm_rows(const fem_csc *A, const double *x, double *y, const int G)
{
    int n = A->n;
    memset(y, 0, (size_t)n * G * sizeof *y);
    for (int j = 0; j < n; j++) {
        double xj[8], s0[8], s1[8];
        const double *xr = x + (size_t)j * G;
        for (int c = 0; c < G; c++) { xj[c] = xr[c]; s0[c] = s1[c] = 0; }
        int p = A->colptr[j], e = A->colptr[j + 1];
        int diag = e > p && A->rowind[e - 1] == j;
        if (diag) e--;
        for (; p + 1 < e; p += 2) {
            size_t i0 = (size_t)A->rowind[p], i1 = (size_t)A->rowind[p + 1];
            double a0 = A->val[p], a1 = A->val[p + 1];
            double *y0 = y + i0 * G, *y1 = y + i1 * G;
            const double *x0 = x + i0 * G, *x1 = x + i1 * G;
            for (int c = 0; c < G; c++) { y0[c] += a0 * xj[c]; s0[c] += a0 * x0[c]; }
            for (int c = 0; c < G; c++) { y1[c] += a1 * xj[c]; s1[c] += a1 * x1[c]; }
        }
        if (p < e) {
            size_t i0 = (size_t)A->rowind[p];
            double a0 = A->val[p];
            for (int c = 0; c < G; c++) { y[i0 * G + c] += a0 * xj[c]; s0[c] += a0 * x[i0 * G + c]; }
        }
        double dj = diag ? A->val[e] : 0.0;
        double *yj = y + (size_t)j * G;
        for (int c = 0; c < G; c++) yj[c] += s0[c] + s1[c] + dj * xj[c];
    }
}

void fem_csc_symv(const fem_csc *A, const double *x, double *y)
{
    symm_rows(A, x, y, 1);      /* one column: the row-by-row layout is x itself */
}

int fem_csc_symm(const fem_csc *A, const double *X, double *Y, int nb)
{
    size_t n = (size_t)A->n;
    for (int c = 0; c < nb; c++) symm_rows(A, X + (size_t)c * n, Y + (size_t)c * n, 1);
    return 0;
}

/* Merges two sorted columns; used twice, first to count, then to fill. */
fem_csc *fem_csc_add(const fem_csc *A, double alpha, const fem_csc *B)
{
    if (!A || !B || A->n != B->n) return NULL;
    int n = A->n;
    size_t nnz = 0;
    for (int j = 0; j < n; j++) {
        int pa = A->colptr[j], ea = A->colptr[j + 1], pb = B->colptr[j], eb = B->colptr[j + 1];
        while (pa < ea || pb < eb) {
            if (pb >= eb || (pa < ea && A->rowind[pa] < B->rowind[pb])) pa++;
            else if (pa >= ea || B->rowind[pb] < A->rowind[pa]) pb++;
            else { pa++; pb++; }
            nnz++;
        }
    }
    if (nnz > (size_t)INT_MAX) return NULL;   /* int column pointers (fem_sparse.h) */
    fem_csc *C = fem_csc_new(n, nnz);
    if (!C) return NULL;
    size_t q = 0;
    for (int j = 0; j < n; j++) {
        int pa = A->colptr[j], ea = A->colptr[j + 1], pb = B->colptr[j], eb = B->colptr[j + 1];
        while (pa < ea || pb < eb) {
            if (pb >= eb || (pa < ea && A->rowind[pa] < B->rowind[pb])) {
                C->rowind[q] = A->rowind[pa]; C->val[q] = A->val[pa]; pa++;
            } else if (pa >= ea || B->rowind[pb] < A->rowind[pa]) {
                C->rowind[q] = B->rowind[pb]; C->val[q] = alpha * B->val[pb]; pb++;
            } else {
                C->rowind[q] = A->rowind[pa]; C->val[q] = A->val[pa] + alpha * B->val[pb]; pa++; pb++;
            }
            q++;
        }
        C->colptr[j + 1] = (int)q;
    }
    return C;
}

long fem_csc_find(const fem_csc *A, int i, int j)
{
    if (i > j) { int t = i; i = j; j = t; }
    int lo = A->colptr[j], hi = A->colptr[j + 1] - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2, r = A->rowind[mid];
        if (r == i) return mid;
        if (r < i) lo = mid + 1; else hi = mid - 1;
    }
    return -1;
}

double fem_csc_max_diag(const fem_csc *A)
{
    double m = 0;
    for (int j = 0; j < A->n; j++) {
        long p = fem_csc_find(A, j, j);
        if (p >= 0 && fabs(A->val[p]) > m) m = fabs(A->val[p]);
    }
    return m;
}
