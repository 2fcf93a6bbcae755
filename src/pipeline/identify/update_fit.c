/* The linear algebra of the updating (update_int.h): the weighted residuals, whose sum of
 * squares is the objective, sum_i w_i [((f_i - f~_i) / f~_i)^2 + mac_weight (1 - MAC_i)^2];
 * identifiability from the singular values of the weighted sensitivity matrix; and the
 * bounded Levenberg-Marquardt step. All work on the small nr x np matrix only. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "pipeline/identify/update_int.h"

/* Row i's weight: sqrt(w_i) / f~_i for a frequency, -sqrt(w_i mac_weight) for a MAC (the
 * residual is 1 - MAC). */
static double row_weight(const upd *U, int i)
{
    return i < U->nm ? sqrt(U->w[i]) / U->ms->f_hz[i] : -sqrt(U->w[i - U->nm] * U->mac_w);
}

/* Jw (column-major, nr rows) = the weighted rows of J over the columns listed in col[] (nc of them). */
static void weighted(const upd *U, const double *J, const int *col, int nc, double *Jw)
{
    for (int i = 0; i < U->nr; i++)
        for (int c = 0; c < nc; c++) Jw[(size_t)c * U->nr + i] = row_weight(U, i) * J[(size_t)i * U->np + col[c]];
}

void update_residuals(const upd *U, const double *f, const double *mac, double *r)
{
    for (int i = 0; i < U->nm; i++) r[i] = sqrt(U->w[i]) * (f[i] - U->ms->f_hz[i]) / U->ms->f_hz[i];
    for (int i = 0; U->nr > U->nm && i < U->nm; i++) r[U->nm + i] = sqrt(U->w[i] * U->mac_w) * (1 - mac[i]);
}

void update_objective_terms(const upd *U, const double *f, const double *mac, double *obj_f, double *obj_mac)
{
    double r[128];
    update_residuals(U, f, mac, r);
    *obj_f = *obj_mac = 0;
    for (int i = 0; i < U->nr; i++) *(i < U->nm ? obj_f : obj_mac) += r[i] * r[i];
}

/* SVD of the columns col[] of Jw: sv (min(nm, nc), descending) and the right singular
 * vector of the smallest direction into vmin (nc). */
static int svd(const upd *U, const double *J, const int *col, int nc, double *sv, double *vmin, fh_error *err)
{
    int nm = U->nr, ns = nm < nc ? nm : nc;
    double *A = malloc(sizeof(double) * ((size_t)nm * nc + 1)), *VT = malloc(sizeof(double) * ((size_t)nc * nc + 1));
    double *sup = malloc(sizeof(double) * (size_t)(ns + 1)), u1 = 0;
    if (!A || !VT || !sup) { free(A); free(VT); free(sup); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    weighted(U, J, col, nc, A);
    int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', nm, nc, A, nm, sv, &u1, 1, VT, nc, sup);
    for (int c = 0; c < nc; c++) vmin[c] = VT[(size_t)c * nc + nc - 1];
    free(A); free(VT); free(sup);
    return info ? fh_fail(err, FH_EXIT_FAILED, "update: the SVD of the sensitivity matrix failed (%d)", info) : 0;
}

int update_identify(const upd *U, const double *J, double *sv, int *nsv, int *unid, fh_error *err)
{
    int np = U->np, nm = U->nr, col[FH_UPDATE_MAXPAR] = { 0 }, nc = np;
    double norm[FH_UPDATE_MAXPAR], big = 0, vmin[FH_UPDATE_MAXPAR], s[FH_UPDATE_MAXPAR + 1];
    for (int k = 0; k < np; k++) {
        norm[k] = 0;
        for (int i = 0; i < nm; i++) {
            double v = row_weight(U, i) * J[(size_t)i * np + k];
            norm[k] += v * v;
        }
        if (norm[k] > big) big = norm[k];
        col[k] = k;
        unid[k] = 0;
    }
    for (int k = 0; k < np; k++)
        if (!(norm[k] > 1e-24 * big) || !(big > 0))
            return fh_fail(err, FH_EXIT_BADINPUT, "update.parameters.%s (%s of %s) has no effect on any measured mode: "
                           "remove it, or measure a mode it moves", U->c->update.par[k].name, U->c->update.par[k].kind,
                           U->c->update.par[k].target);
    *nsv = nm < np ? nm : np;
    if (svd(U, J, col, np, sv, vmin, err)) return FH_EXIT_FAILED;
    /* Drop, one at a time, the parameter that weighs most in the weakest direction, until
     * what is left is determined (every singular value above the tolerance, and no more
     * parameters than measured modes). */
    while (nc > 0) {
        if (svd(U, J, col, nc, s, vmin, err)) return FH_EXIT_FAILED;
        double smin = nc > nm ? 0 : s[nc - 1];
        if (smin >= U->c->update.svd_tolerance * s[0]) break;
        int worst = 0;
        for (int c = 1; c < nc; c++)
            if (fabs(vmin[c]) > fabs(vmin[worst])) worst = c;
        unid[col[worst]] = 1;
        memmove(col + worst, col + worst + 1, sizeof(int) * (size_t)(nc - worst - 1));
        nc--;
    }
    return 0;
}

int update_lm_step(const upd *U, const double *J, const double *f, const double *mac, const double *s,
                   const int *unid, double mu, double *s_new, double *pred, fh_error *err)
{
    int np = U->np, nm = U->nr, col[FH_UPDATE_MAXPAR], nc = 0;
    for (int k = 0; k < np; k++)
        if (!unid[k]) col[nc++] = k;
    memcpy(s_new, s, sizeof(double) * (size_t)np);
    *pred = 0;
    if (!nc) return 0;
    double Jw[128 * FH_UPDATE_MAXPAR], A[FH_UPDATE_MAXPAR * FH_UPDATE_MAXPAR], g[FH_UPDATE_MAXPAR], r[128];
    if (nm > 128) return fh_fail(err, FH_EXIT_BADINPUT, "update: at most 64 measured modes");
    weighted(U, J, col, nc, Jw);
    update_residuals(U, f, mac, r);
    for (int a = 0; a < nc; a++) {
        g[a] = 0;
        for (int i = 0; i < nm; i++) g[a] -= Jw[(size_t)a * nm + i] * r[i];
        for (int b = 0; b < nc; b++) {
            double v = 0;
            for (int i = 0; i < nm; i++) v += Jw[(size_t)a * nm + i] * Jw[(size_t)b * nm + i];
            A[b * nc + a] = v;
        }
    }
    for (int a = 0; a < nc; a++) A[a * nc + a] *= 1 + mu;
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', nc, 1, A, nc, g, nc);
    if (info) return fh_fail(err, FH_EXIT_FAILED, "update: the Levenberg-Marquardt system is singular (%d)", info);
    for (int a = 0; a < nc; a++) {   /* projected onto the bounds */
        const fh_update_param *p = &U->c->update.par[col[a]];
        double v = s[col[a]] + g[a];
        s_new[col[a]] = v < p->lower ? p->lower : v > p->upper ? p->upper : v;
    }
    for (int i = 0; i < nm; i++) {   /* the linear model at the projected step */
        double ri = r[i];
        for (int a = 0; a < nc; a++) ri += Jw[(size_t)a * nm + i] * (s_new[col[a]] - s[col[a]]);
        *pred += ri * ri;
    }
    return 0;
}
