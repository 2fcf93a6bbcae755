/* Damping of the updated model (docs/update.md): Rayleigh alpha and beta fitted to the
 * measured damping ratios, zeta_i = alpha / (2 w_i) + beta w_i / 2, once the frequencies are
 * fitted. It is linear in (alpha, beta), so the fit is a weighted linear least squares,
 * bounded to alpha, beta >= 0 (the range of transient.rayleigh_alpha and rayleigh_beta):
 * with two unknowns its minimum is either the unconstrained one, or the best with one of
 * them at 0, or both at 0 (the KKT cases), each a closed form. w_i are the measured
 * frequencies (where the ratios were identified), so the fit does not inherit what is left
 * of the frequency residual. The damping before is what the case's [transient] gives. */
#include <math.h>
#include <string.h>
#include "pipeline/identify/update_int.h"
#include "util/fh_math.h"

typedef struct damp_ls { double saa, sab, sbb, saz, sbz, szz; } damp_ls;

static double damp_obj(const damp_ls *L, double al, double be)
{
    return al * al * L->saa + 2 * al * be * L->sab + be * be * L->sbb - 2 * al * L->saz - 2 * be * L->sbz + L->szz;
}

/* The bounded least squares over n modes (omega in rad/s, weights wt). The columns are
 * scaled to unit norm first: 1 / 2w and w / 2 differ by w^2, some 1e4 on a crane. */
static void rayleigh_fit(const double *om, const double *z, const double *wt, int n, double *al, double *be)
{
    double na = 0, nb = 0;
    for (int i = 0; i < n; i++) {
        na += wt[i] / (4 * om[i] * om[i]);
        nb += wt[i] * om[i] * om[i] / 4;
    }
    na = na > 0 ? sqrt(na) : 1;
    nb = nb > 0 ? sqrt(nb) : 1;
    damp_ls L = { 0 };
    for (int i = 0; i < n; i++) {
        double a = 1 / (2 * om[i]) / na, b = om[i] / 2 / nb;
        L.saa += wt[i] * a * a; L.sab += wt[i] * a * b; L.sbb += wt[i] * b * b;
        L.saz += wt[i] * a * z[i]; L.sbz += wt[i] * b * z[i]; L.szz += wt[i] * z[i] * z[i];
    }
    double cand[4][2] = { { 0, 0 }, { L.saa > 0 ? fmax(0, L.saz / L.saa) : 0, 0 },
                          { 0, L.sbb > 0 ? fmax(0, L.sbz / L.sbb) : 0 }, { -1, -1 } };
    double det = L.saa * L.sbb - L.sab * L.sab;
    if (det > 1e-14 * L.saa * L.sbb) {
        cand[3][0] = (L.sbb * L.saz - L.sab * L.sbz) / det;
        cand[3][1] = (L.saa * L.sbz - L.sab * L.saz) / det;
    }
    int best = 0;
    for (int k = 1; k < 4; k++)
        if (cand[k][0] >= 0 && cand[k][1] >= 0 && damp_obj(&L, cand[k][0], cand[k][1]) <= damp_obj(&L, cand[best][0], cand[best][1]))
            best = k;
    *al = cand[best][0] / na;
    *be = cand[best][1] / nb;
}

/* The case's damping: Rayleigh alpha, beta given, or holding zeta at f1 and f2 (as the
 * transient takes them), or modal (the same zeta in every mode: alpha, beta NaN). */
static void damping_before(const fh_case *c, double *al, double *be)
{
    if (c->transient.damping == 1) { *al = *be = NAN; return; }
    if (c->transient.has_alpha_beta) { *al = c->transient.rayleigh_alpha; *be = c->transient.rayleigh_beta; return; }
    double w1 = 2 * FH_PI * c->transient.f1_hz, w2 = 2 * FH_PI * c->transient.f2_hz, z = c->transient.zeta;
    *al = 2 * z * w1 * w2 / (w1 + w2);
    *be = 2 * z / (w1 + w2);
}

static double zeta_of(double al, double be, double f_hz)
{
    double om = 2 * FH_PI * f_hz;
    return al / (2 * om) + be * om / 2;
}

int update_damping(const fh_case *c, const update_measured *ms, const double *zeta, const double *w, update_result *r,
                   fh_error *err)
{
    int nm = ms->nm;
    double om[64], wt[64];
    if (nm > 64) return fh_fail(err, FH_EXIT_BADINPUT, "update: at most 64 measured modes");
    for (int i = 0; i < nm; i++) {
        om[i] = 2 * FH_PI * ms->f_hz[i];
        wt[i] = w[i];
    }
    r->has_damping = 1;
    damping_before(c, &r->alpha[0], &r->beta[0]);
    r->damping_before_modal = c->transient.damping == 1;
    rayleigh_fit(om, zeta, wt, nm, &r->alpha[1], &r->beta[1]);
    memcpy(r->zeta_meas, zeta, sizeof(double) * (size_t)nm);
    double ss = 0;
    for (int i = 0; i < nm; i++) {
        r->zeta_before[i] = r->damping_before_modal ? c->transient.zeta : zeta_of(r->alpha[0], r->beta[0], r->f_before[i]);
        r->zeta_after[i] = zeta_of(r->alpha[1], r->beta[1], r->f_after[i]);
        double d = zeta_of(r->alpha[1], r->beta[1], ms->f_hz[i]) - zeta[i];
        ss += d * d;
    }
    r->damping_rms = sqrt(ss / nm);
    return 0;
}
