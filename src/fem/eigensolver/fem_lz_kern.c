/* The block Gram-Schmidt products on a row range, AVX2/FMA (see fem_lz_kern.h for why).
 *
 * tn (C = A^T B): the rows go in chunks of TN_CHUNK, so that B's chunk (at most 8 columns,
 * 32 KB) stays in the first-level cache while A's columns stream past it two at a time;
 * each pair of A columns meets four B columns in eight 4-wide accumulators (2 loads of A,
 * 4 of B, 8 FMAs every four rows). The accumulators of every (j, c) pair live in a small
 * array across chunks and are summed across their four lanes once at the end.
 *
 * nn (W += A S): eight rows of four W columns are eight registers; every column j of A
 * adds two loads of A and four broadcasts of S into them. A tile's q cache lines of A are
 * read from memory for its first four W columns and from the cache for the next four, and
 * they are prefetched a few tiles ahead: the q columns of A are q streams a page apart,
 * more than the hardware prefetcher follows.
 *
 * Remainders (fewer than four W or B columns, an odd A column, the last rows) go through
 * narrower tiles or plain loops of the same sums. */
#include "fem/eigensolver/fem_lz_kern.h"
#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define AVX __attribute__((target("avx2,fma")))
#define AVX_INLINE static inline __attribute__((always_inline, target("avx2,fma")))

enum { TN_CHUNK = 512, NN_PREFETCH = 32 };

int fem_lzk_have_simd(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

/* Two A columns against four B columns over len rows (len a multiple of 4). */
AVX_INLINE void tn_2x4(long len, const double *a0, const double *a1, const double *const b[4], __m256d *acc0,
                       __m256d *acc1)
{
    __m256d s00 = acc0[0], s01 = acc0[1], s02 = acc0[2], s03 = acc0[3];
    __m256d s10 = acc1[0], s11 = acc1[1], s12 = acc1[2], s13 = acc1[3];
    const double *b0 = b[0], *b1 = b[1], *b2 = b[2], *b3 = b[3];
    for (long i = 0; i < len; i += 4) {
        __m256d x0 = _mm256_loadu_pd(a0 + i), x1 = _mm256_loadu_pd(a1 + i), y;
        y = _mm256_loadu_pd(b0 + i); s00 = _mm256_fmadd_pd(x0, y, s00); s10 = _mm256_fmadd_pd(x1, y, s10);
        y = _mm256_loadu_pd(b1 + i); s01 = _mm256_fmadd_pd(x0, y, s01); s11 = _mm256_fmadd_pd(x1, y, s11);
        y = _mm256_loadu_pd(b2 + i); s02 = _mm256_fmadd_pd(x0, y, s02); s12 = _mm256_fmadd_pd(x1, y, s12);
        y = _mm256_loadu_pd(b3 + i); s03 = _mm256_fmadd_pd(x0, y, s03); s13 = _mm256_fmadd_pd(x1, y, s13);
    }
    acc0[0] = s00; acc0[1] = s01; acc0[2] = s02; acc0[3] = s03;
    acc1[0] = s10; acc1[1] = s11; acc1[2] = s12; acc1[3] = s13;
}

/* Four A columns against one B column over len rows (len a multiple of 4). */
AVX_INLINE void tn_4x1(long len, const double *const a[4], const double *b0, __m256d *const acc[4])
{
    __m256d s0 = *acc[0], s1 = *acc[1], s2 = *acc[2], s3 = *acc[3];
    const double *a0 = a[0], *a1 = a[1], *a2 = a[2], *a3 = a[3];
    for (long i = 0; i < len; i += 4) {
        __m256d y = _mm256_loadu_pd(b0 + i);
        s0 = _mm256_fmadd_pd(_mm256_loadu_pd(a0 + i), y, s0);
        s1 = _mm256_fmadd_pd(_mm256_loadu_pd(a1 + i), y, s1);
        s2 = _mm256_fmadd_pd(_mm256_loadu_pd(a2 + i), y, s2);
        s3 = _mm256_fmadd_pd(_mm256_loadu_pd(a3 + i), y, s3);
    }
    *acc[0] = s0; *acc[1] = s1; *acc[2] = s2; *acc[3] = s3;
}

/* One chunk of len rows (a multiple of 4) starting at row i0 into acc[j nb + c]. */
AVX_INLINE void tn_chunk(long i0, long len, int q, int nb, const double *A, long lda, const double *B, long ldb,
                             __m256d *acc)
{
    __m256d junk[4];
    int c = 0;
    for (; c + 4 <= nb; c += 4) {
        const double *b[4] = { B + c * ldb + i0, B + (c + 1) * ldb + i0, B + (c + 2) * ldb + i0,
                               B + (c + 3) * ldb + i0 };
        for (int j = 0; j < q; j += 2) {
            const double *a0 = A + j * lda + i0;
            int two = j + 1 < q;
            tn_2x4(len, a0, two ? a0 + lda : a0, b, acc + (size_t)j * nb + c, two ? acc + (size_t)(j + 1) * nb + c : junk);
        }
    }
    for (; c < nb; c++) {
        const double *b0 = B + c * ldb + i0;
        for (int j = 0; j < q; j += 4) {
            const double *a[4];
            __m256d *s[4];
            for (int k = 0; k < 4; k++) {
                int jj = j + k < q ? j + k : j;
                a[k] = A + jj * lda + i0;
                s[k] = j + k < q ? acc + (size_t)(j + k) * nb + c : junk + k;
            }
            tn_4x1(len, a, b0, s);
        }
    }
}

AVX int fem_lzk_tn(int rows, int q, int nb, const double *A, long lda, const double *B, long ldb, double *C)
{
    if (q <= 0 || nb <= 0) return 0;
    size_t m = (size_t)q * nb;
    __m256d *acc = aligned_alloc(32, m * sizeof *acc);
    if (!acc) return -1;
    for (size_t k = 0; k < m; k++) acc[k] = _mm256_setzero_pd();
    long rows4 = rows & ~3L;
    for (long i0 = 0; i0 < rows4; i0 += TN_CHUNK)
        tn_chunk(i0, rows4 - i0 < TN_CHUNK ? rows4 - i0 : TN_CHUNK, q, nb, A, lda, B, ldb, acc);
    for (int j = 0; j < q; j++)
        for (int c = 0; c < nb; c++) {
            double lane[4];
            _mm256_storeu_pd(lane, acc[(size_t)j * nb + c]);
            double s = (lane[0] + lane[1]) + (lane[2] + lane[3]);
            for (long i = rows4; i < rows; i++) s += A[j * lda + i] * B[c * ldb + i];
            C[(size_t)c * q + j] = s;
        }
    free(acc);
    return 0;
}

/* Eight rows of four W columns: w[c] += sum_j A[:, j] S[j nb + c]. */
AVX_INLINE void nn_8x4(int q, const double *A, long lda, const double *S, int nb, double *const w[4])
{
    __m256d w00 = _mm256_loadu_pd(w[0]), w01 = _mm256_loadu_pd(w[0] + 4);
    __m256d w10 = _mm256_loadu_pd(w[1]), w11 = _mm256_loadu_pd(w[1] + 4);
    __m256d w20 = _mm256_loadu_pd(w[2]), w21 = _mm256_loadu_pd(w[2] + 4);
    __m256d w30 = _mm256_loadu_pd(w[3]), w31 = _mm256_loadu_pd(w[3] + 4);
    for (int j = 0; j < q; j++, A += lda, S += nb) {
        _mm_prefetch((const char *)(A + NN_PREFETCH), _MM_HINT_T0);
        __m256d x0 = _mm256_loadu_pd(A), x1 = _mm256_loadu_pd(A + 4), s;
        s = _mm256_broadcast_sd(S);     w00 = _mm256_fmadd_pd(x0, s, w00); w01 = _mm256_fmadd_pd(x1, s, w01);
        s = _mm256_broadcast_sd(S + 1); w10 = _mm256_fmadd_pd(x0, s, w10); w11 = _mm256_fmadd_pd(x1, s, w11);
        s = _mm256_broadcast_sd(S + 2); w20 = _mm256_fmadd_pd(x0, s, w20); w21 = _mm256_fmadd_pd(x1, s, w21);
        s = _mm256_broadcast_sd(S + 3); w30 = _mm256_fmadd_pd(x0, s, w30); w31 = _mm256_fmadd_pd(x1, s, w31);
    }
    _mm256_storeu_pd(w[0], w00); _mm256_storeu_pd(w[0] + 4, w01);
    _mm256_storeu_pd(w[1], w10); _mm256_storeu_pd(w[1] + 4, w11);
    _mm256_storeu_pd(w[2], w20); _mm256_storeu_pd(w[2] + 4, w21);
    _mm256_storeu_pd(w[3], w30); _mm256_storeu_pd(w[3] + 4, w31);
}

/* Eight rows of one W column. */
AVX_INLINE void nn_8x1(int q, const double *A, long lda, const double *S, int nb, double *w)
{
    __m256d w0 = _mm256_loadu_pd(w), w1 = _mm256_loadu_pd(w + 4);
    for (int j = 0; j < q; j++, A += lda, S += nb) {
        __m256d s = _mm256_broadcast_sd(S);
        w0 = _mm256_fmadd_pd(_mm256_loadu_pd(A), s, w0);
        w1 = _mm256_fmadd_pd(_mm256_loadu_pd(A + 4), s, w1);
    }
    _mm256_storeu_pd(w, w0);
    _mm256_storeu_pd(w + 4, w1);
}

AVX void fem_lzk_nn(int rows, int q, int nb, const double *A, long lda, const double *S, double *W, long ldw)
{
    if (q <= 0 || nb <= 0) return;
    long rows8 = rows & ~7L;
    for (long i = 0; i < rows8; i += 8) {
        int c = 0;
        for (; c + 4 <= nb; c += 4) {
            double *w[4] = { W + c * ldw + i, W + (c + 1) * ldw + i, W + (c + 2) * ldw + i, W + (c + 3) * ldw + i };
            nn_8x4(q, A + i, lda, S + c, nb, w);
        }
        for (; c < nb; c++) nn_8x1(q, A + i, lda, S + c, nb, W + c * ldw + i);
    }
    for (long i = rows8; i < rows; i++)
        for (int c = 0; c < nb; c++) {
            double s = W[c * ldw + i];
            for (int j = 0; j < q; j++) s += A[j * lda + i] * S[(size_t)j * nb + c];
            W[c * ldw + i] = s;
        }
}
#else
int fem_lzk_have_simd(void) { return 0; }
int fem_lzk_tn(int rows, int q, int nb, const double *A, long lda, const double *B, long ldb, double *C)
{
    (void)rows; (void)q; (void)nb; (void)A; (void)lda; (void)B; (void)ldb; (void)C;
    return -1;
}
void fem_lzk_nn(int rows, int q, int nb, const double *A, long lda, const double *S, double *W, long ldw)
{
    (void)rows; (void)q; (void)nb; (void)A; (void)lda; (void)S; (void)W; (void)ldw;
}
#endif
