/* Private to the files of `fehybrid update` (update.c, update_fit.c, update_mac.c,
 * update_damp.c): the state of one updating run. */
#ifndef FH_PIPELINE_UPDATE_INT_H
#define FH_PIPELINE_UPDATE_INT_H
#include "fem/fem_sens.h"
#include "pipeline/study/modes.h"
#include "pipeline/identify/update.h"

typedef struct upd {
    const fh_case *c;
    const update_measured *ms;
    fem_model *m;
    int np, nm, nev;
    int nr;                   /* residuals: nm frequencies, then nm (1 - MAC) terms when mac_w > 0 */
    double mac_w;             /* update.mac_weight */
    fem_sens_param p[FH_UPDATE_MAXPAR];
    double *w;                /* nm weights */
    int *seq;                 /* nch: the sensors' equations */
    pipeline_modes *an;       /* the last evaluation's modes */
    int nan;
    fem_factor *F;            /* with MAC terms: the factor of K the modes were solved with, kept */
    int *pair_acc;            /* nm: FE mode of each measured one at the accepted point */
    double *shape_acc;        /* nm x neq: those FE modes' vectors */
    int nmodes_runs, njac, shape_solves, shape_iterations;
    double modes_s, sens_s, shape_s, factor_s;
    double modes_cpu_s, sens_cpu_s;   /* processor time of the modes runs and the sensitivity sums */
    double *zeta;             /* nm measured damping ratios, NULL: none */
    update_measured kept;     /* the measured modes kept when some are like no FE mode (ms then points
                               * here; node and dir are the caller's) */
    int nleft, left[64], left_fe[64];   /* the measured modes left out (0-based), each one's likest FE mode */
    double left_mac[64];      /* and its MAC with it */
} upd;

/* update.c. An evaluation: f[] (nm) the paired FE frequencies, mac[] (nm) their MAC at the
 * sensors (NaN without shapes), obj the objective. J has nr x np entries, row-major: the
 * d f_i / d s_k, then (MAC terms) the d MAC_i / d s_k. */
int update_evaluate(upd *U, const double *scale, int first, int *pair, double *f, double *mac, double *obj,
                    fh_error *err);
int update_jacobian(upd *U, const double *scale, const int *pair, const double *f, double *J, fh_error *err);
void update_accept(upd *U, const int *pair);
/* FE mode k at the sensors into v (nch). */
void update_at_sensors(const upd *U, int k, double *v);

/* update_fit.c: the weighted residuals (nr) of an evaluation, the objective's two parts, */
void update_residuals(const upd *U, const double *f, const double *mac, double *r);
void update_objective_terms(const upd *U, const double *f, const double *mac, double *obj_f, double *obj_mac);
/* the singular values of the weighted Jacobian (nr x np) and the parameters the data
 * cannot determine (unid[k] = 1); a parameter with no effect is FH_EXIT_BADINPUT; */
int update_identify(const upd *U, const double *J, double *sv, int *nsv, int *unid, fh_error *err);
/* one projected Levenberg-Marquardt step from s with damping mu over the fitted parameters,
 * and *pred the objective the linearised residuals predict at s_new. */
int update_lm_step(const upd *U, const double *J, const double *f, const double *mac, const double *s,
                   const int *unid, double mu, double *s_new, double *pred, fh_error *err);

/* update_mac.c: d MAC_i / d s_k (nm x np into Jm) from the shape sensitivities at the
 * sensors; the factor they solve with (*of_k = 1: of K itself, which the modes can share). */
int update_mac_jacobian(upd *U, const double *scale, const int *pair, double *Jm, fh_error *err);
int update_mac_factor(upd *U, fem_system *sys, int *of_k, fh_error *err);

/* update_damp.c: Rayleigh alpha, beta fitted to the measured damping ratios (r->has_damping
 * and the damping fields), from the frequencies after. */
int update_damping(const fh_case *c, const update_measured *ms, const double *zeta, const double *w, update_result *r,
                   fh_error *err);
#endif
