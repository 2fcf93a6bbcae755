/* Dense kernels on one front of a multifrontal factorisation (fem_front.c), knowing nothing
 * of the tree: the front is nr x nr, column-major, leading dimension nr, lower triangle; its
 * first nf columns ("fully summed") are eliminated and the Schur complement on the rows
 * below is left in its lower right corner. W is nr x nf (leading dimension nr). flops gets
 * the elimination's operations added. */
#ifndef FEM_FRONT_H
#define FEM_FRONT_H
#include <lapacke.h>

/* LDL^T, pivots in order: each must pass the threshold test |d_j| >= u max_i>j |a_ij|.
 * L in place, L D in W. Returns -1, or the first column that failed (the front is then
 * spoilt: assemble it again). *negative gets the negative pivots on success. */
int fem_front_ldlt(double *F, int nr, int nf, double *W, double u, int *negative, double *flops);

/* LDL^T with rook pivoting among the fully summed columns (LAPACK dsytrf_rk), and every
 * |L21| <= bound. ipiv, e and q hold nf each. Returns the negative pivots, or -1 when the
 * fully summed block is singular or L21 passes the bound. */
int fem_front_ldlt_rook(double *F, int nr, int nf, double *W, lapack_int *ipiv, double *e, int *q, double bound,
                        double *flops);

/* The operations of eliminating nc columns of an nr-row front (as CHOLMOD counts them:
 * each column's update of the lower triangle below it, two a multiply-add). */
double fem_front_flops(int nr, int nc);

/* LL^T (Cholesky) of the nf fully summed columns, L in place. Returns -1, or the first
 * column whose pivot is not positive. */
int fem_front_llt(double *F, int nr, int nf, double *flops);
#endif
