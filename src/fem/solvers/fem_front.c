/* See fem_front.h. The in-order LDL^T works in panels of PANEL columns: inside a panel,
 * column by column (each pivot's threshold test needs its column up to date); after it,
 * the panel's update of the later fully summed columns by one dgemm, and at the end the
 * Schur complement by dgemm in strips of DGEMM_STRIP columns (the lower triangle and a
 * little more: with D between L21 and its transpose there is no dsyrk). */
#include "fem/solvers/fem_front.h"
#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { PANEL = 32, DGEMM_STRIP = 256 };

double fem_front_flops(int nr, int nc)
{
    double f = 0;
    for (int c = 0; c < nc; c++) f += (double)(nr - c - 1) * (nr - c);
    return f;
}

/* Eliminates pivot columns k0 .. k0+kb-1 of the front (rows to nr), the earlier panels'
 * updates applied: L in place, L*D into W. The first pivot that fails the threshold test
 * stops it: returns its column, else -1. */
static int panel(double *F, int nr, int k0, int kb, double *W, double u, int *negative)
{
    for (int c = k0; c < k0 + kb; c++) {
        double *l = F + (size_t)c * nr, *wc = W + (size_t)c * nr, d = l[c], big = 0;
        for (int i = c + 1; i < nr; i++) if (fabs(l[i]) > big) big = fabs(l[i]);
        if (!(fabs(d) > 0) || !isfinite(d) || fabs(d) < u * big) return c;
        if (d < 0) (*negative)++;
        for (int i = c + 1; i < nr; i++) { wc[i] = l[i]; l[i] /= d; }
        for (int c2 = c + 1; c2 < k0 + kb; c2++) {
            double x = wc[c2], *l2 = F + (size_t)c2 * nr;
            if (x != 0) for (int i = c2; i < nr; i++) l2[i] -= l[i] * x;
        }
    }
    return -1;
}

/* The Schur complement F22 - L21 (L21 D)^T, strip by strip (the lower triangle and a little
 * more), L21 in the front's pivot columns and L21 D in W's. */
static void schur(double *F, int nr, int nc, const double *W, double *flops)
{
    int m = nr - nc;
    for (int j0 = 0; j0 < m; j0 += DGEMM_STRIP) {
        int jb = m - j0 < DGEMM_STRIP ? m - j0 : DGEMM_STRIP;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, m - j0, jb, nc, -1.0, F + nc + j0, nr,
                    W + nc + j0, nr, 1.0, F + (size_t)(nc + j0) * nr + nc + j0, nr);
    }
    *flops += fem_front_flops(nr, nc);
}

int fem_front_ldlt(double *F, int nr, int nc, double *W, double u, int *negative, double *flops)
{
    int neg = 0;
    for (int k0 = 0; k0 < nc; k0 += PANEL) {
        int kb = nc - k0 < PANEL ? nc - k0 : PANEL, rest = k0 + kb;
        int bad = panel(F, nr, k0, kb, W, u, &neg);
        if (bad >= 0) return bad;
        if (rest < nc)      /* the pivot columns after this panel, every row below */
            cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, nr - rest, nc - rest, kb, -1.0,
                        F + (size_t)k0 * nr + rest, nr, W + (size_t)k0 * nr + rest, nr, 1.0,
                        F + (size_t)rest * nr + rest, nr);
    }
    schur(F, nr, nc, W, flops);
    *negative = neg;
    return -1;
}

/* The inertia of the D of LAPACK's rook LDL^T (dsytrf_rk: the diagonal, 2x2 blocks' other
 * entries in e); -1 when D is singular. */
static int negatives_of_d(const double *F, int nr, int nc, const double *e)
{
    int neg = 0;
    for (int k = 0; k < nc; k++) {
        double a = F[(size_t)k * nr + k];
        if (k + 1 < nc && e[k] != 0) {
            double c = F[(size_t)(k + 1) * nr + k + 1], det = a * c - e[k] * e[k];
            if (!(det != 0) || !isfinite(det)) return -1;
            neg += det < 0 ? 1 : a < 0 ? 2 : 0;    /* det > 0: both of the sign of a */
            k++;
        } else {
            if (!(a != 0) || !isfinite(a)) return -1;
            neg += a < 0;
        }
    }
    return neg;
}

/* Rook pivoting (A11 = P L D L^T P^T). Interchanges that stay among the fully summed
 * columns change nothing outside them: the Schur complement is the same. L21 = A21 P L^-T
 * D^-1 is then held to the bound, which for bound = 1/u is what the threshold test gives its
 * pivots; a front that cannot meet it needs a pivot from outside. */
int fem_front_ldlt_rook(double *F, int nr, int nc, double *W, lapack_int *ipiv, double *e, int *q, double bound,
                        double *flops)
{
    int m = nr - nc;
    if (LAPACKE_dsytrf_rk(LAPACK_COL_MAJOR, 'L', nc, F, nr, e, ipiv) != 0) return -1;
    int neg = negatives_of_d(F, nr, nc, e);
    if (neg < 0) return -1;
    for (int k = 0; k < nc; k++) q[k] = k;
    for (int k = 0; k < nc; k++) {           /* P^T, the interchanges in the order made */
        int kp = abs(ipiv[k]) - 1, x = q[k];
        q[k] = q[kp];
        q[kp] = x;
    }
    for (int k = 0; k < nc; k++)
        memcpy(W + (size_t)k * nr + nc, F + (size_t)q[k] * nr + nc, sizeof(double) * (size_t)m);
    if (m > 0)
        cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasUnit, m, nc, 1.0, F, nr, W + nc, nr);
    double big = 0;
    for (int k = 0; k < nc; k++) {            /* L21 = (L21 D) D^-1 */
        double a = F[(size_t)k * nr + k];
        const double *wk = W + (size_t)k * nr + nc;
        double *lk = F + (size_t)k * nr + nc;
        if (k + 1 < nc && e[k] != 0) {
            double b = e[k], c = F[(size_t)(k + 1) * nr + k + 1], det = a * c - b * b;
            const double *wk1 = wk + nr;
            double *lk1 = lk + nr;
            for (int i = 0; i < m; i++) {
                double x = (wk[i] * c - wk1[i] * b) / det, y = (wk1[i] * a - wk[i] * b) / det;
                lk[i] = x;
                lk1[i] = y;
                if (fabs(x) > big) big = fabs(x);
                if (fabs(y) > big) big = fabs(y);
            }
            k++;
        } else {
            for (int i = 0; i < m; i++) {
                lk[i] = wk[i] / a;
                if (fabs(lk[i]) > big) big = fabs(lk[i]);
            }
        }
    }
    if (!(big <= bound)) return -1;
    schur(F, nr, nc, W, flops);
    return neg;
}

int fem_front_llt(double *F, int nr, int nc, double *flops)
{
    int m = nr - nc;
    lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', nc, F, nr);
    if (info != 0) return info > 0 ? (int)info - 1 : 0;
    if (m > 0) {
        cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, m, nc, 1.0, F, nr, F + nc, nr);
        cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, m, nc, -1.0, F + nc, nr, 1.0, F + (size_t)nc * nr + nc, nr);
    }
    *flops += fem_front_flops(nr, nc);
    return -1;
}


