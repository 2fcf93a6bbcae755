/* Symmetric sparse matrices in compressed-column form, upper triangle stored (row <= col
 * in every column, rows sorted), which is what CHOLMOD reads as stype = +1 without a copy.
 * Used for the global K and M.
 *
 * Indices are int, column pointers included: nnz(K) passes 2^31 only beyond about 35
 * million equations (the crane shells store ~60 entries per column of the upper triangle),
 * where the factor (tens of times nnz(K)) would need terabytes, beyond any one machine and
 * beyond rank 0 of the MPI build, which holds K whole; so the counts are made in size_t and
 * a larger matrix is refused with its size (fem_assembly.c, fem_csc_add). What does pass 2^31 on one machine is the FACTOR,
 * and that is indexed in 64 bits (CHOLMOD's long interface, fem_solver.c). */
#ifndef FEM_SPARSE_H
#define FEM_SPARSE_H
#include <stddef.h>

typedef struct fem_csc {
    int n;
    int *colptr;     /* n+1 */
    int *rowind;     /* nnz */
    double *val;     /* nnz */
} fem_csc;

/* Allocates an n x n matrix with room for nnz entries (colptr zeroed). */
fem_csc *fem_csc_new(int n, size_t nnz);
fem_csc *fem_csc_copy(const fem_csc *A);
void fem_csc_free(fem_csc *A);
size_t fem_csc_nnz(const fem_csc *A);
/* y = A x for the symmetric matrix (both triangles implied). */
void fem_csc_symv(const fem_csc *A, const double *x, double *y);
/* Y = A X for nb columns (column-major, leading dimension n); Y may not be X. Returns 0. */
int fem_csc_symm(const fem_csc *A, const double *X, double *Y, int nb);
/* C = A + alpha B for two matrices of the same pattern or different ones (new matrix);
 * NULL when out of memory or when C would hold more than INT_MAX entries. */
fem_csc *fem_csc_add(const fem_csc *A, double alpha, const fem_csc *B);
/* Position of entry (i, j), i <= j, in val[], or -1 if not in the pattern. */
long fem_csc_find(const fem_csc *A, int i, int j);
/* Largest |a_ii|. */
double fem_csc_max_diag(const fem_csc *A);
#endif
