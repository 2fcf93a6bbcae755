/* Private to the eigensolver: the Lanczos basis' tall, thin products on two threads (see
 * fem_lz_blas.c for why). Column-major, leading dimension n for the n-row operands. */
#ifndef FEM_LZ_BLAS_H
#define FEM_LZ_BLAS_H

/* C = A^T B: A is n x q, B n x nb, C q x nb (leading dimension q). */
void fem_lz_gemm_tn(int n, int q, int nb, const double *A, const double *B, double *C);
/* W += alpha A C: A n x q, C q x nb (leading dimension q), W n x nb. */
void fem_lz_gemm_nn(int n, int q, int nb, double alpha, const double *A, const double *C, double *W);
/* W <- W R^-1 with R upper triangular nb x nb (leading dimension nb), W n x nb. */
void fem_lz_trsm(int n, int nb, const double *R, double *W);
/* X[:, 0..k-1] <- X[:, 0..ms-1] S[:, 0..k-1] in place (S ms x k, leading dimension ms;
 * k <= ms), in blocks of rows. Returns 0, or -1 when out of memory (X unchanged). */
int fem_lz_rotate(int n, int ms, int k, const double *S, double *X);
/* Tests and benches: which code serves A^T B and W += A C. 0: BLAS; 1 (the default): the
 * own kernels (fem_lz_kern.h) where the processor has them, up to the width where they are
 * the faster; 2: the own kernels at every width where the processor has them; 3: as 2,
 * with the rotation's tiles in AVX2 even where the processor has AVX-512 (so that a test
 * reaches both). Returns the mode before (0 when the processor has no own kernels). */
int fem_lz_set_simd(int mode);
#endif
