/* Ritz pseudo-modes (modal truncation augmentation) for fem_modal_dyn: the residual vectors
 * psi_k = K^-1 b_k - Phi W^-2 Phi^T b_k of a few load shapes b_k (the part of each static
 * response the kept modes Phi miss) turned into extra modal coordinates, so that the
 * truncated modes' share of u, v and a is integrated in time like the kept modes instead
 * of being differentiated from a static correction. Given Phi (M-orthonormal eigenvectors)
 * and the psi_k, the result Z is M-orthonormal, M-orthogonal to Phi and diagonalises K:
 * Z^T M Z = I, Z^T K Z = diag(lambda), Z^T M Phi = 0, so that [Phi Z] is a modal basis and
 * each pseudo-mode gets an uncoupled equation of its own. Since K^-1 b_k lies in span
 * [Phi Z], the static response of the augmented basis to each b_k is K^-1 b_k exactly. */
#ifndef FEM_MODAL_RITZ_H
#define FEM_MODAL_RITZ_H
#include "fem/solvers/fem_sparse.h"
#include "util/fh_error.h"

/* psi: neq x nc residual vectors (column-major, overwritten); ref2[k]: the squared M-norm
 * of the kept modes' share of the static response, sum_j (phi_j^T b_k / w_j^2)^2, against
 * which a residual vector that has collapsed is told apart; phi: neq x nm. On success *Z
 * (neq x *nz) and *lam (*nz, ascending) are malloc'ed (NULL when *nz = 0), 0 <= *nz <= nc. */
int fem_modal_ritz(const fem_csc *K, const fem_csc *M, int nm, const double *phi, int nc, double *psi,
                   const double *ref2, double **Z, double **lam, int *nz, fh_error *err);
/* The pencil (H, G) of order r (both symmetric, column-major; G positive semidefinite,
 * overwritten): W (r x *nz) with W^T G W = I and W^T H W = diag(lam), lam ascending, the
 * directions whose G-eigenvalue is below 1e-10 of the largest dropped as dependent. A
 * stiffness eigenvalue that is not positive is an error. */
int fem_ritz_pencil(int r, double *G, double *H, double *W, double *lam, int *nz, fh_error *err);
#endif
