/* The stages of `fehybrid run CASE.toml`, as plain values handed on, so that the command
 * line, the transient and the report run them the same way:
 *   1. when the case names a bridge mesh ([structure] mesh): the mesh read once (from the
 *      study's cache, study_cache.h), the structure reduced at the hoist's attachment set
 *      (c1, m1, b1; with girder_from_mesh they replace the girder the hoist runs on), then
 *      the bridge with the hoist hung on it (a copy of the same model) and its natural
 *      modes, the coupled girder-load modes picked out;
 *   2. the hoist (lumped 4-DOF model through the lift-off).
 * The loaded case is not changed: what the stages derive from it (girder_from_mesh's
 * default, the reduced girder) goes into the run's own copy of it
 * (pipeline_run's c), which the later stages and the outputs take. Nothing here prints or
 * writes; cli/cmd_run.c prints and writes the outputs. */
#ifndef FH_PIPELINE_RUN_H
#define FH_PIPELINE_RUN_H
#include "case/case.h"
#include "fem/fem_reduce.h"
#include "pipeline/study/hoist.h"
#include "pipeline/study/modes.h"
#include "pipeline/stress/rated_load.h"
#include "pipeline/study/shared_system.h"
#include "pipeline/study/study_cache.h"

typedef struct pipeline_structure {
    int present;                  /* the case names a mesh */
    const fem_model *bare;        /* the bridge as read (owned by the study's cache) */
    mesh_origin origin;           /* its header, from the bytes it was read from (mesh_origin.h) */
    fem_model *model;             /* a copy of it, reduced, then with the hoist hung */
    int bare_nodes, bare_elements;/* the bridge alone */
    fem_reduce_opts ro;
    fem_reduce_result red;        /* the girder at the attachment set */
    int bare_lent;                /* the bare system and its LL^T came from a sweep's earlier case
                                     (the same position, or another between rail nodes): the
                                     reduce assembled and factorised nothing */
    int reduce_reused;            /* red came from a sweep's earlier case (study_cache.h): its
                                     factorisations and times are that case's */
    double case_m1, case_c1;      /* the case's own girder (girder_from_mesh replaces it in r->c) */
    double m1_change, c1_change;  /* red / case - 1 */
    pipeline_modes an;            /* modes of the bridge with the hoist hung */
    int vertical[2], nvertical;   /* the two modes with the largest vertical effective mass, by frequency */
    double vertical_hz[2];
    /* the bare bridge assembled once (held until the transient has used it) */
    pipeline_shared_system shared;
    int sharing;                  /* 1: the models share it (0: each assembled and factorised
                                     by itself, pipeline_study_opts.no_share) */
    int modes_system_extended;    /* the hung model's system was extended from the bare one */
    int modes_factor_shared;      /* and solved with the bare K's LL^T (fem_bordered.h) */
    double read_s, reduce_s, hang_s, modes_s;   /* wall times of the structure stage's parts */
    pipeline_rated_load rated;    /* the rated-load check on the bare bridge (stress.check) */
} pipeline_structure;

typedef struct pipeline_run {
    fh_case *c;                   /* the case as the stages take it: the loaded case with what
                                     they derived (girder_from_mesh's default; with it the
                                     reduced girder in [hoist]); owned */
    study_cache *cache;           /* the study's cache: the caller's, or own_cache */
    study_cache *own_cache;       /* made for this run where the caller gave none */
    const fem_factor_options *factor_opts;   /* every factorisation's options (the caller's;
                                     NULL: the defaults) */
    pipeline_structure structure;
    pipeline_hoist hoist;
    double hoist_s;               /* wall time of the hoist stage */
} pipeline_run;

/* Runs the stages on c (left as it is; r->c is the case as they took it). quiet: no
 * progress lines; warn: the readers' warnings. Free r with pipeline_run_free, also after
 * a failure. */
int pipeline_run_stages(const fh_case *c, int quiet, const fh_warn_sink *warn, pipeline_run *r, fh_error *err);
/* The same with the study's cache (NULL: the run makes one of its own, in memory alone; a
 * sweep gives the one it keeps between cases) and, with structure_modes 0, no modes of the
 * bridge with the hoist hung (structure.an stays empty: an.md NULL); with 2 (and share)
 * their Sturm count is not taken (an.md->sturm_count -1): the caller's transient takes it
 * (pipeline_transient_opts.hung). share 0: the bare
 * system and its factorisation are not shared between the models (each assembled and
 * factorised by itself; docs/study_sharing.md). fo: the options of every factorisation of the
 * stages (NULL: the defaults; pipeline_run_stages takes them), held by the caller until
 * pipeline_run_free. */
int pipeline_run_stages_cached(const fh_case *c, int quiet, const fh_warn_sink *warn, study_cache *cache,
                               const fem_factor_options *fo, int structure_modes, int share, pipeline_run *r,
                               fh_error *err);
void pipeline_run_free(pipeline_run *r);
#endif
