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
    if (!A->pattern_refs || --*A->pattern_refs == 0) {
        free(A->colptr); free(A->rowind); free(A->pattern_refs);
    }
    free(A->val); free(A);
}

/* A matrix without values on A's pattern, whose count pattern_refs already exists. */
static fem_csc *share_pattern(const fem_csc *A)
{
    fem_csc *B = calloc(1, sizeof *B);
    if (!B) return NULL;
    B->n = A->n;
    B->colptr = A->colptr;
    B->rowind = A->rowind;
    B->pattern_refs = A->pattern_refs;
    ++*A->pattern_refs;
    return B;
}

/* The same with its values zero. */
static fem_csc *share_counted(const fem_csc *A)
{
    size_t nnz = fem_csc_nnz(A);
    double *val = calloc(nnz ? nnz : 1, sizeof *val);
    fem_csc *B = val ? share_pattern(A) : NULL;
    if (!B) { free(val); return NULL; }
    B->val = val;
    return B;
}

fem_csc *fem_csc_new_sharing(fem_csc *A)
{
    if (!A->pattern_refs) {
        A->pattern_refs = malloc(sizeof *A->pattern_refs);
        if (!A->pattern_refs) return NULL;
        *A->pattern_refs = 1;
    }
    return share_counted(A);
}

int fem_csc_same_arrays(const fem_csc *A, const fem_csc *B)
{
    return A->n == B->n && A->colptr == B->colptr && A->rowind == B->rowind;
}

fem_csc *fem_csc_new_pattern_only(const fem_csc *A)
{
    return A->pattern_refs ? share_pattern(A) : NULL;
}

int fem_csc_fill_add(fem_csc *C, const fem_csc *A, double alpha, const fem_csc *B)
{
    size_t nnz = fem_csc_nnz(C);
    double *v = malloc((nnz ? nnz : 1) * sizeof *v);
    if (!v) return -1;
    for (size_t p = 0; p < nnz; p++) v[p] = A->val[p] + alpha * B->val[p];
    free(C->val);
    C->val = v;
    return 0;
}

/* A + alpha B when both hold one pattern: entry by entry, the pattern shared once more. */
static fem_csc *add_shared(const fem_csc *A, double alpha, const fem_csc *B)
{
    fem_csc *C = share_pattern(A);
    if (C && fem_csc_fill_add(C, A, alpha, B)) { fem_csc_free(C); return NULL; }
    return C;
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

/* Merges two sorted columns; used twice, first to count, then to fill. */
fem_csc *fem_csc_add(const fem_csc *A, double alpha, const fem_csc *B)
{
    if (!A || !B || A->n != B->n) return NULL;
    if (A->pattern_refs && fem_csc_same_arrays(A, B)) return add_shared(A, alpha, B);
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
