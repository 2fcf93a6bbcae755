/* FE model updating (`fehybrid update`, docs/update.md): the scales of a case's [update]
 * parameters fitted so that the model's natural frequencies meet measured ones, by a
 * bounded (projected) Levenberg-Marquardt on sum w ((f - f_meas) / f_meas)^2 with the
 * analytic eigen-sensitivities of fem_sens.h. Joins src/fem, src/signal (MAC) and the
 * case; prints nothing. */
#ifndef FH_PIPELINE_UPDATE_H
#define FH_PIPELINE_UPDATE_H
#include "case/case.h"
#include "util/fh_error.h"

/* The measured modes: frequencies and, when the file has them, shapes at sensors. */
typedef struct update_measured {
    int nm;
    double *f_hz;            /* nm, ascending as given */
    int nch;                 /* sensors (0: no shapes) */
    int *node, *dir;         /* nch: mesh node id, direction 1..6 (negative: reversed) */
    double *shape;           /* nm x nch, mode i at shape + i nch; NULL without sensors */
} update_measured;

/* Reads an oma.json (modes[].f_hz, shape[], channels[].node/direction) or a CSV with a
 * column f_hz and optional shape columns named NODE:+DIR. */
int update_measured_read(const char *path, update_measured *ms, fh_error *err);
/* The same, with the channels that carry no node and direction (an oma.json of a CSV
 * record, a CSV column not named NODE:+DIR) placed by the case's [measured] sensors
 * (placed on the mesh, pipeline/identify/sensors.h), by column name. */
int update_measured_read_sensors(const char *path, const fh_case_sensor *sn, int nsn, update_measured *ms,
                                 fh_error *err);
void update_measured_free(update_measured *ms);

typedef struct update_opts {
    int check_gradient;      /* 1: central differences of the frequencies at the start, against the analytic */
} update_opts;

typedef struct update_result {
    int np, nm;
    double *scale;           /* np: fitted scales */
    double *value;           /* np: the deck's values they give (thickness, E, mass, stiffness) */
    double *f_before, *f_after, *f_meas;   /* nm each, paired FE frequencies before and after */
    double *mac;             /* nm: paired MAC at the sensors after (NaN: no shapes) */
    double *mac_before;      /* nm: the same at the start */
    double mac_weight;       /* of the (1 - MAC)^2 terms (0: not in the objective) */
    double obj_f[2], obj_mac[2];   /* the objective's frequency and MAC terms, before and after */
    double gradient_check_mac;     /* as gradient_check, for d MAC / d scale (NaN: not run) */
    int has_damping;         /* 1: Rayleigh alpha, beta fitted to the measured damping ratios */
    int damping_before_modal;      /* 1: the case's damping was modal (zeta_before constant) */
    double alpha[2], beta[2];      /* before (the case's [transient]) and after */
    double *zeta_meas;       /* nm: the measured damping ratios (with has_damping) */
    double *zeta_before, *zeta_after;   /* nm each: at the paired FE modes (with has_damping) */
    double damping_rms;      /* rms of (zeta_fit - zeta_measured) over the measured modes */
    int *fe_mode;            /* nm: the FE mode paired with each measured one, after (0-based) */
    int nleft;               /* measured modes like no FE mode (MAC below SIG_MAC_PAIR_MIN), left out;
                              * nm and every array by measured mode hold the others */
    int *left_mode, *left_fe;      /* nleft: each one's index in the measured file, its likest FE mode (0-based) */
    double *left_f_hz, *left_mac;  /* nleft: its frequency, its MAC with that FE mode (at the start) */
    int iterations;          /* accepted Levenberg-Marquardt steps */
    int converged;
    double objective_before, objective_after;
    int nsv;
    double *sv;              /* singular values of the weighted sensitivity matrix at the start */
    double *sens;            /* nm x np at the start: (d f_i / d s_k) / f~_i, the relative change of
                              * measured mode i's frequency per unit of scale k */
    int *unidentifiable;     /* np: 1 when the data cannot determine it (kept at its initial scale) */
    double gradient_check;   /* largest relative difference analytic vs central differences (NaN: not run) */
    int nmodes_runs;
    double modes_s, sens_s;  /* total time in modes runs and in sensitivity sums */
    double modes_cpu_s, sens_cpu_s;   /* the same in processor time (every thread) */
    int njac;                /* sensitivity evaluations */
    double shape_s, factor_s;      /* of which in shape sensitivities; time of the factors of K made for them */
    int shape_solves, shape_iterations;   /* right-hand sides solved, the most CG iterations */
} update_result;

/* Runs the update of case c (its [update] table and structure.mesh). Parameters with no
 * effect on any measured mode are FH_EXIT_BADINPUT, before any iteration. */
int update_run(const fh_case *c, const update_measured *ms, const update_opts *o, update_result *r,
               const fh_warn_sink *warn, fh_error *err);
void update_result_free(update_result *r);

/* The measured modes' damping ratios (oma.json modes[].zeta, or a CSV column zeta) into
 * *zeta (nm, the caller frees), NULL unless every mode has one; a ratio outside [0, 1) is
 * FH_EXIT_BADINPUT. */
int update_measured_zeta(const char *path, int nm, double **zeta, fh_error *err);

/* Writes into dir: updated.inp (the deck with the fitted values, the input untouched),
 * updated.toml (the case pointing at it) and update.json. */
int update_write(const fh_case *c, const update_measured *ms, const update_result *r, const char *dir,
                 fh_error *err);
#endif
