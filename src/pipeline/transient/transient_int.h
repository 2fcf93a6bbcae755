/* The transient's parts that stand by themselves (transient.c runs them): the coupled
 * drive's hoist side (coupled_drive.c), the free structure's static state for the
 * displacement drive (transient_static.c) and the snapshots of the run
 * (transient_snapshots.c). Private to src/pipeline/transient. */
#ifndef FH_PIPELINE_TRANSIENT_INT_H
#define FH_PIPELINE_TRANSIENT_INT_H
#include "case/case.h"
#include "fem/fem_transient.h"
#include "pipeline/study/shared_system.h"
#include "lumped/lumped.h"

/* The coupled drive: the hoist side met at the drum axle D, the structure's coupling channel
 * (fem_tr_couple) solve and commit with a coupled_ctx as their ctx. */
typedef struct coupled_ctx {
    lumped_problem pb;
    lumped_side *side;
    double dt, t_n, u_n, v_n;   /* drum axle D, z, total (up positive) at the committed time */
    double u1, v1;              /* its trial end state */
    double X;                   /* the last force on D (+z), -rope force */
    long iters;
    lumped_sample *rows;
    int nrows, cap;
    double max_F, t_max_F;
} coupled_ctx;
int pipeline_tr_coupled_solve(void *vctx, double t_next, const double *u_trial, const double *v_trial,
                              const double *G_u, const double *G_v, double *force, fh_error *err);
int pipeline_tr_coupled_commit(void *vctx, double t, const double *u, const double *v, const double *a,
                               fh_error *err);

typedef struct free_static {
    double *u;       /* 6*nnode under self-weight and the hoist's pre-lift load */
    double *unit;    /* 6*nnode under 1 N down spread over the attachment set */
    int shared;      /* taken from the study's reduce (shared_system.h), nothing solved here */
    int solved;      /* assembled and factorised here (free_static_vectors) */
} free_static;

/* fs->u = u_grav + (m3 g + F0) unit, fs->unit = unit (6*nnode each, allocated): the free
 * structure under its self-weight and the hoist's pre-lift load F0, and under 1 N down spread
 * over node set attach; from the study's shared system, else the sweep's cache, else solved
 * (factorised under fo, NULL: the defaults). */
struct study_cache;
int pipeline_tr_free_static(const fem_model *m, const fh_case *c, int attach, double F0, const fem_factor_options *fo,
                            struct study_cache *cache, const pipeline_shared_system *sh, free_static *fs,
                            fh_error *err);
/* The mean of component d of the full field over node set `set`. */
double pipeline_tr_set_mean(const fem_model *m, int set, const double *full, int d);
/* Adds the static field u to the probe histories and recomputes their peaks. */
void pipeline_tr_add_static(fem_transient_result *fe, const fem_model *m, const double *u);

typedef struct snap_ctx {
    const fem_model *m;
    const char *dir;
    const double *u_add;        /* static field to add (displacement drive), or NULL */
    double *buf;                /* 9*nnode */
    int n;
    double *times;
    int cap;
} snap_ctx;

/* fem_transient_opts.snapshot: DIR/snapshots/step_NNNNN.vtu, DIR/peak.vtu (index -1) and
 * DIR/peak_stress.vtu (index -2); ctx a snap_ctx. */
int pipeline_tr_write_snapshot(void *ctx, int index, double t, const double *u, const double *v, const double *a,
                               fh_error *err);
/* DIR/transient.pvd: the snapshot series. */
int pipeline_tr_write_pvd(const snap_ctx *s, fh_error *err);
#endif
