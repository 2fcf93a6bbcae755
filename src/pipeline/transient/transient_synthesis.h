/* The modal transient's modes by synthesis (transient.modes_method = "synthesis",
 * docs/transient.md "Modes by synthesis"): the bare bridge's modes, solved once with the
 * reduce's LL^T of the bare K (fem_reduce_opts.keep_modes) and kept with the study's shared
 * system (shared_system.h), so that a sweep lends them to its later cases with the bare
 * system; each case's transient model (the bridge with the drum hung at its place) gets its
 * modes by a Rayleigh-Ritz step on them and the static responses to the rows the drum's
 * springs change (fem_cms.h), with the factor bordered from the bare LL^T. A plain study
 * takes the same steps on the same factor, so a sweep's case is its plain study's, bit for
 * bit. Where the transient's model is no such extension of the bare bridge (the
 * displacement drive, the drum riding a travelling trolley) or no bare system is at hand
 * (the transient on its own, a study without the sharing), the modes are the Lanczos
 * run's, with a warning. */
#ifndef FH_PIPELINE_TRANSIENT_SYNTHESIS_H
#define FH_PIPELINE_TRANSIENT_SYNTHESIS_H
#include "case/case.h"
#include "fem/eigensolver/fem_cms.h"
#include "fem/fem_assembly.h"
#include "fem/fem_reduce.h"
#include "pipeline/study/shared_system.h"

/* 1: the case asks for synthesised modes of a model they apply to (a modal transient of the
 * force or coupled drive, the drum hung on the bridge). */
int pipeline_synthesis_wanted(const fh_case *c);
/* The bare bridge's modes the synthesis starts from: transient.bare_modes, else 2 x nmodes. */
int pipeline_synthesis_bare_nev(const fh_case *c);
/* For the reduce on sh (girder.c): the modes it solves, kept in sh->bare_modes (those there
 * already are used where they are as many as the case wants, else dropped). */
void pipeline_synthesis_reduce_opts(const fh_case *c, pipeline_shared_system *sh, fem_reduce_opts *ro);

/* What the synthesis did, for transient.json's `synthesis`. */
typedef struct pipeline_synthesis {
    int used;              /* the modes were synthesised */
    fem_cms_info info;
} pipeline_synthesis;

/* The transient model's modes (sys: its system extended from sh->bare; F: the factor of its
 * K bordered from sh->Kfac) into *out, nmodes of them. */
int pipeline_synthesis_modes(const fh_case *c, const pipeline_shared_system *sh, const fem_system *sys,
                             const fem_factor *F, fem_modes **out, pipeline_synthesis *info, fh_error *err);
/* In the transient (transient.c): whether its model is one the synthesis serves (the force
 * or coupled drive, the drum hung, not riding), warning where the case asks for it on another. */
int pipeline_synthesis_applies(const fh_case *c, int drive, int riding, const fh_warn_sink *warn);
/* The run's modes into *out where the study's bare system, LL^T and modes are at hand (sh)
 * and the structure's system and factor were made from them (sys extended, F bordered;
 * r->system_extended); else *synth = 0 with a warning: the run solves them by Lanczos. The
 * synthesis' figures go into r. */
struct pipeline_transient_result;
int pipeline_synthesis_for_run(const fh_case *c, const fh_warn_sink *warn, const pipeline_shared_system *sh,
                               const fem_system *sys, const fem_factor *F, int *synth, fem_modes **out,
                               struct pipeline_transient_result *r, fh_error *err);
#endif
