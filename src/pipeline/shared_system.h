/* The bare bridge's assembled system, made once per study and extended, instead of
 * assembled again, into the systems of the models built on it (issue 10): the bridge with
 * the drum hung (the transient's force and coupled drives) and with the whole hoist hung
 * (the structure modes). Those models are the bare one with nodes and elements appended
 * and no boundary condition added; equations are numbered node by node, so the bare
 * equations keep their numbers, the new nodes' equations come after them, and the bare
 * columns of K and M keep their pattern. The extension copies the bare K and M and adds
 * the new elements' matrices in element order, as fem_system_new would after the bare
 * elements: the same additions in the same order, so the same numbers, bit for bit.
 *
 * FEHYBRID_STUDY_SHARE=0 in the environment turns the sharing off (every model assembled
 * by itself, as before), for the tests that show both give the same study. */
#ifndef FH_PIPELINE_SHARED_SYSTEM_H
#define FH_PIPELINE_SHARED_SYSTEM_H
#include "fem/fem_assembly.h"
#include "fem/fem_model.h"

typedef struct pipeline_shared_system {
    fem_system *bare;           /* the bare model's K and M (consistent mass), or NULL */
    int nnode, nelem, nbc;      /* the bare model's sizes */
    int assemblies;             /* full assemblies made by the study (fem_system_new) */
    int extensions;             /* systems made by extending the bare one */
} pipeline_shared_system;

/* 1 unless FEHYBRID_STUDY_SHARE=0. */
int pipeline_share_enabled(void);
/* Assembles the bare model m (no step, consistent mass, with M) into sh->bare. */
int pipeline_shared_assemble(pipeline_shared_system *sh, const fem_model *m, fh_error *err);
/* The system of m (the bare model with nodes and elements appended) for `step` (NULL or a
 * step without boundary conditions) and options ao: extended from sh->bare when that is
 * possible (ao consistent mass; no boundary condition added; no bare DOF made active by a
 * new element), else assembled by fem_system_new. *extended says which. */
int pipeline_shared_system_for(pipeline_shared_system *sh, const fem_model *m, const fem_step *step,
                               const fem_assembly_opts *ao, fem_system **out, int *extended, fh_error *err);
/* Frees the bare system (the counters stay). */
void pipeline_shared_release(pipeline_shared_system *sh);
#endif
