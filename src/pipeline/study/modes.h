/* The modes stage as plain values: for a model, one analysis per *FREQUENCY step (or one
 * on the model's own boundary conditions): the assembled system, the checked Lanczos modes,
 * their generalized and effective masses, and the timings inside those. `fehybrid modes`,
 * `fehybrid run`, the transient (modal superposition) and the report read them; nothing
 * here prints (a progress line on a terminal aside, off with quiet). */
#ifndef FH_PIPELINE_MODES_H
#define FH_PIPELINE_MODES_H
#include "fem/fem_assembly.h"
#include "fem/eigensolver/fem_modal.h"

/* What the user asked for on top of the model's own *FREQUENCY step (0/unset: keep). */
typedef struct pipeline_modes_request {
    int nev;
    int has_shift;
    double shift_hz2;       /* Hz^2, as Abaqus' *FREQUENCY shift */
    int lumped_mass;        /* lumped (row-sum) instead of consistent mass */
    int quiet;              /* no progress line */
    int block;              /* Lanczos block size (0: the default) */
    fem_factor *factor;     /* optional: a factor of the system's K (sigma 0) that the modes
                               take over and free (a study's bordered one, shared_system.h);
                               used where no shift and no "every mode up to" is asked */
    int keep_factor;        /* 1: that factor stays the caller's, never freed here (the
                               updating's shape sensitivities solve with it afterwards) */
    int defer_sturm;        /* 1: no Sturm count here (fem_modes_opts.defer_sturm): the study's
                               transient settles it (pipeline_transient_opts.hung) */
    const fem_factor_options *factor_opts;  /* the modes' factorisations (NULL: the defaults) */
} pipeline_modes_request;

/* One analysis. Timings: sys->assemble_s, md->factor_s, md->lanczos_s, md->check_s. */
typedef struct pipeline_modes {
    const fem_step *step;   /* the *FREQUENCY step it came from (NULL: the model's BCs alone) */
    fem_system *sys;
    fem_modes *md;
    fem_modal_mass *mm;
    double shift;           /* rad^2/s^2 used (NaN: the default) */
    double max_residual;    /* the largest relative residual of the modes */
    char (*name)[32];       /* what each mode is (mode_shapes.h), NULL: not named */
} pipeline_modes;

/* Solves an->step's analysis (an->step set by the caller, or NULL). Number of eigenvalues:
 * the request's, else the step's, else case_nev, else 10; a step with no number but a
 * highest frequency gets every mode up to it. Errors name the step (FILE:LINE). */
int pipeline_modes_solve(const fem_model *m, const pipeline_modes_request *rq, int case_nev,
                         pipeline_modes *an, fh_error *err);
/* Every analysis of a model: one per *FREQUENCY step, or one with none; a case
 * (case_nev > 0) has one. *out (n of them) is freed with pipeline_modes_free, also after
 * a failure. */
int pipeline_modes_of_model(const fem_model *m, const pipeline_modes_request *rq, int case_nev,
                            pipeline_modes **out, int *n, fh_error *err);
/* Frees what one analysis holds (not the struct). */
void pipeline_modes_release(pipeline_modes *an);
void pipeline_modes_free(pipeline_modes *an, int n);
#endif
