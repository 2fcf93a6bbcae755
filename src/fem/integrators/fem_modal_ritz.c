/* Ritz pseudo-modes from residual vectors (fem_modal_ritz.h): M-orthogonalised against the
 * kept modes once more (the residual vectors are so already in exact arithmetic, since
 * Phi^T M K^-1 = W^-2 Phi^T, but Lanczos modes are only nearly exact), near-dependent ones
 * dropped, and the small pencil (Psi^T K Psi, Psi^T M Psi) solved through two symmetric
 * eigenproblems (LAPACK dsyev) of the order of the number of shapes: first the M-Gram
 * matrix, whose small eigenvalues reveal dependence, then K in the basis it orthonormalises. */
#include "fem/integrators/fem_modal_ritz.h"
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A residual vector whose M-norm is below this share of the M-norm of its whole static
 * response is what is left of a shape the kept modes already represent: round-off of
 * K^-1 b - Phi W^-2 Phi^T b and the modes' own error, no content; dropped. */
#define RITZ_COLLAPSE 1e-7
/* Among unit residual vectors, a combination whose M-norm squared is below this share of
 * the largest is a near dependence (two shapes with almost the same residual); its
 * direction would carry round-off magnified by 1/sqrt of it, so it is dropped. */
#define RITZ_DEPENDENT 1e-10

static double dotn(int n, const double *x, const double *y)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += x[i] * y[i];
    return s;
}

/* Removes the M-component along Phi from psi (Mpsi: work of n) and returns |psi|_M^2. */
static double orth_phi(const fem_csc *M, int nm, const double *phi, double *psi, double *Mpsi)
{
    int n = M->n;
    fem_csc_symv(M, psi, Mpsi);
    for (int j = 0; j < nm; j++) {
        const double *pj = phi + (size_t)j * n;
        double c = dotn(n, pj, Mpsi);
        for (int i = 0; i < n; i++) psi[i] -= c * pj[i];
    }
    fem_csc_symv(M, psi, Mpsi);
    return dotn(n, psi, Mpsi);
}

/* Keeps the columns of psi that have not collapsed, each scaled to unit M-norm, packed to
 * the front; returns how many. */
static int keep_columns(const fem_csc *M, int nm, const double *phi, int nc, double *psi, const double *ref2,
                        double *work)
{
    int n = M->n, r = 0;
    for (int k = 0; k < nc; k++) {
        double *p = psi + (size_t)k * n, m2 = orth_phi(M, nm, phi, p, work);
        if (!(m2 > RITZ_COLLAPSE * RITZ_COLLAPSE * (m2 + ref2[k])) || !isfinite(m2)) continue;
        double s = 1 / sqrt(m2);
        double *dst = psi + (size_t)r * n;
        for (int i = 0; i < n; i++) dst[i] = p[i] * s;
        r++;
    }
    return r;
}

/* Columns taken TILE at a time by the r x r and n x r products below: each pass over n
 * then serves TILE^2 (or TILE) results instead of one, while every entry is still summed
 * over i in the same order as one dotn would, so that the result is that of the plain
 * loops to the bit, whatever the tiling. */
#define TILE 4

/* First column c0 of a tile and its width: pointers to the columns of X (n x r), the
 * missing ones standing in as the tile's first. */
static int tile_cols(const double *X, int n, int r, int c0, const double **x)
{
    int w = r - c0 < TILE ? r - c0 : TILE;
    for (int k = 0; k < TILE; k++) x[k] = X + (size_t)(c0 + (k < w ? k : 0)) * n;
    return w;
}

/* G = Psi^T A Psi (r x r, column-major), AP: n x r work, Y: n x TILE work (a tile of AP's
 * columns interleaved, so that the TILE sums of one column of Psi run side by side). */
static void gram(const fem_csc *A, int r, const double *psi, double *AP, double *Y, double *G)
{
    int n = A->n;
    fem_csc_symm(A, psi, AP, r);
    for (int b0 = 0; b0 < r; b0 += TILE) {
        const double *y[TILE];
        int wb = tile_cols(AP, n, r, b0, y);
        for (int i = 0; i < n; i++)
            for (int q = 0; q < TILE; q++) Y[(size_t)i * TILE + q] = y[q][i];
        for (int a = 0; a < r; a++) {
            const double *x = psi + (size_t)a * n;
            double s[TILE] = { 0 };
            for (int i = 0; i < n; i++)
                for (int q = 0; q < TILE; q++) s[q] += x[i] * Y[(size_t)i * TILE + q];
            for (int q = 0; q < wb; q++) G[a + (size_t)r * (b0 + q)] = s[q];
        }
    }
}

/* Z = Psi W (n x m): Z's columns TILE at a time, Psi's in order for each. */
static void combine(int n, int r, int m, const double *psi, const double *W, double *z)
{
    memset(z, 0, sizeof(double) * (size_t)n * m);
    for (int a0 = 0; a0 < m; a0 += TILE) {
        int wa = m - a0 < TILE ? m - a0 : TILE;
        for (int b = 0; b < r; b++) {
            const double *pb = psi + (size_t)b * n;
            for (int p = 0; p < wa; p++) {
                double w = W[b + (size_t)r * (a0 + p)], *za = z + (size_t)(a0 + p) * n;
                for (int i = 0; i < n; i++) za[i] += w * pb[i];
            }
        }
    }
}

/* W (r x *nz) with W^T G W = I and W^T H W = diag(lam): G = V mu V^T, T = V_kept mu^-1/2,
 * T^T H T = Y lam Y^T, W = T Y. */
int fem_ritz_pencil(int r, double *G, double *H, double *W, double *lam, int *nz, fh_error *err)
{
    double *mu = malloc(sizeof(double) * (size_t)r), *T = malloc(sizeof(double) * (size_t)r * r);
    double *HT = malloc(sizeof(double) * (size_t)r * r);
    int rc = 0;
    if (!mu || !T || !HT) { rc = fh_fail(err, FH_EXIT_FAILED, "pseudo-modes: out of memory"); goto out; }
    if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', r, G, r, mu) != 0) {
        rc = fh_fail(err, FH_EXIT_FAILED, "pseudo-modes: the residual vectors' Gram matrix did not diagonalise");
        goto out;
    }
    int m = 0;
    for (int a = 0; a < r; a++) {
        if (!(mu[a] > RITZ_DEPENDENT * mu[r - 1])) continue;
        for (int i = 0; i < r; i++) T[i + (size_t)r * m] = G[i + (size_t)r * a] / sqrt(mu[a]);
        m++;
    }
    for (int a = 0; a < m; a++)           /* HT = H T (r x m), then H := T^T H T (m x m) */
        for (int i = 0; i < r; i++) HT[i + (size_t)r * a] = dotn(r, H + (size_t)r * i, T + (size_t)r * a);
    for (int a = 0; a < m; a++)
        for (int b = 0; b < m; b++) G[a + (size_t)m * b] = dotn(r, T + (size_t)r * a, HT + (size_t)r * b);
    if (m && LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', m, G, m, lam) != 0) {
        rc = fh_fail(err, FH_EXIT_FAILED, "pseudo-modes: the reduced stiffness did not diagonalise");
        goto out;
    }
    for (int a = 0; a < m; a++)
        if (!(lam[a] > 0)) { rc = fh_fail(err, FH_EXIT_FAILED, "pseudo-modes: pseudo-stiffness %g is not positive", lam[a]); goto out; }
    for (int a = 0; a < m; a++)
        for (int i = 0; i < r; i++) {
            double s = 0;
            for (int b = 0; b < m; b++) s += T[i + (size_t)r * b] * G[b + (size_t)m * a];
            W[i + (size_t)r * a] = s;
        }
    *nz = m;
out:
    free(mu); free(T); free(HT);
    return rc;
}

int fem_modal_ritz(const fem_csc *K, const fem_csc *M, int nm, const double *phi, int nc, double *psi,
                   const double *ref2, double **Z, double **lam, int *nz, fh_error *err)
{
    *Z = NULL; *lam = NULL; *nz = 0;
    int n = M->n;
    if (nc <= 0) return 0;
    size_t ncl = (size_t)nc;
    double *AP = malloc(sizeof(double) * (size_t)n * ncl), *G = malloc(sizeof(double) * ncl * ncl);
    double *Y = malloc(sizeof(double) * (size_t)n * TILE);
    double *H = malloc(sizeof(double) * ncl * ncl), *W = malloc(sizeof(double) * ncl * ncl);
    double *L = malloc(sizeof(double) * ncl);
    int rc = 0, r = 0, m = 0;
    if (!AP || !Y || !G || !H || !W || !L) { rc = fh_fail(err, FH_EXIT_FAILED, "pseudo-modes: out of memory"); goto out; }
    r = keep_columns(M, nm, phi, nc, psi, ref2, AP);
    if (r == 0) goto out;
    gram(M, r, psi, AP, Y, G);
    gram(K, r, psi, AP, Y, H);
    rc = fem_ritz_pencil(r, G, H, W, L, &m, err);
    if (rc || m == 0) goto out;
    double *z = malloc(sizeof(double) * (size_t)n * m);
    if (!z) { rc = fh_fail(err, FH_EXIT_FAILED, "pseudo-modes: out of memory"); goto out; }
    combine(n, r, m, psi, W, z);
    *Z = z;
    *lam = L; L = NULL;
    *nz = m;
out:
    free(AP); free(Y); free(G); free(H); free(W); free(L);
    return rc;
}
