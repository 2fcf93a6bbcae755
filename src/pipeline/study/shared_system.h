/* The bare bridge's assembled system, made once per study and extended, instead of
 * assembled again, into the systems of the models built on it: the bridge with
 * the drum hung (the transient's force and coupled drives) and with the whole hoist hung
 * (the structure modes). Those models are the bare one with nodes and elements appended
 * and no boundary condition added; equations are numbered node by node, so the bare
 * equations keep their numbers, the new nodes' equations come after them, and the bare
 * columns of K and M keep their pattern. The extension copies the bare K and M and adds
 * the new elements' matrices in element order, as fem_system_new would after the bare
 * elements: the same additions in the same order, so the same numbers, bit for bit.
 *
 * One factorisation too: the reduce's LL^T of the bare K is kept (Kfac), and the hung and
 * drum models' K are solved with it (fem_bordered.h: their K is the bare one changed in
 * the trolley's rows, 3 per node, with the hoist's equations appended), so that a study
 * factorises K once where it did three times, at sigma = 0 for all three models' modes.
 *
 * The study's no_share option (`fehybrid run --no-share`) turns the sharing off, every
 * model assembled and factorised by itself, for the check that both give the same study. */
#ifndef FH_PIPELINE_SHARED_SYSTEM_H
#define FH_PIPELINE_SHARED_SYSTEM_H
#include "fem/fem_assembly.h"
#include "fem/fem_model.h"
#include "fem/solvers/fem_solver.h"

typedef struct pipeline_shared_system {
    fem_system *bare;           /* the bare model's K and M (consistent mass), or NULL */
    int nnode, nelem, nbc;      /* the bare model's sizes */
    int assemblies;             /* full assemblies made by the study (fem_system_new) */
    int extensions;             /* systems made by extending the bare one */
    /* the displacement drive's free static vectors (6*nnode each: self-weight, 1 N down
       spread over the attachment set), solved with the reduce's LL^T of the bare K */
    double *free_u_grav, *free_unit;
    int want_free_static;       /* set by the caller: solve them with the reduce (gravity g) */
    double g;
    fem_factor *Kfac;           /* the reduce's LL^T of the bare K (sigma 0), or NULL */
    int factor_last;            /* 1: Kfac orders an attachment set's rows last (so depends on
                                   it); 0: AMD's own order of the bare K, the same wherever the
                                   wheels stand between rail nodes */
    struct fem_bordered_cache *zcache;  /* its solves for the trolley's rows, made once */
    int bordered;               /* factors made from it for other models (fem_bordered.h) */
    int bordered_tail;          /* of which by refactorising its last block (no Z) */
    double bordered_s;          /* their set-up time */
    double *bare_u_grav;        /* the bare bridge under its self-weight (gravity bare_g, 6*nnode),
                                   solved with Kfac by the rated-load check; it goes with Kfac */
    double bare_g;
    struct fem_modes *bare_modes;   /* the bare K's modes the reduce solved for a synthesis of the
                                   transient's (transient_synthesis.h), or NULL; they go with the
                                   bare system and its LL^T */
    int keep;                   /* 1: a sweep's cache keeps it for the next case (study_cache.h):
                                   its users leave it whole instead of releasing it early */
} pipeline_shared_system;

/* Assembles the bare model m (no step, consistent mass, with M) into sh->bare. */
int pipeline_shared_assemble(pipeline_shared_system *sh, const fem_model *m, fh_error *err);
/* The system of m (the bare model with nodes and elements appended) for `step` (NULL or a
 * step without boundary conditions) and options ao: extended from sh->bare when that is
 * possible (ao consistent mass; no boundary condition added; no bare DOF made active by a
 * new element), else assembled by fem_system_new. *extended says which. last = 1: the
 * bare system's last use, its K and M move into the new system (no copy) and sh->bare is
 * released. */
int pipeline_shared_system_for(pipeline_shared_system *sh, const fem_model *m, const fem_step *step,
                               const fem_assembly_opts *ao, int last, fem_system **out, int *extended, fh_error *err);
/* The right-hand sides of the free static vectors on the bare system (2 neq vectors: the
 * self-weight under gravity g, and 1 N down spread over node set `attach`) into *rhs
 * (allocated, with room for the solutions after them: 4 neq). */
int pipeline_shared_free_static_rhs(const pipeline_shared_system *sh, const fem_model *m, double g, int attach,
                                    double **rhs, fh_error *err);
/* Keeps the solutions x (2 neq after the right-hand sides) as the full free static vectors. */
int pipeline_shared_keep_free_static(pipeline_shared_system *sh, const double *x, fh_error *err);
/* A factor of sys's K made from Kfac (fem_factor_bordered_new against the bare K, which
 * must still be held), or NULL where there is none to make it from or sys is not a small
 * extension of the bare model (the caller factorises then). */
fem_factor *pipeline_shared_factor_for(pipeline_shared_system *sh, const fem_system *sys);
/* The bare system's equations of the translations of node set `set`'s nodes (*eq, *n of
 * them, allocated): the rows the drum's springs change, which the reduce's LL^T orders last
 * so that the hung and drum models change only its last block (fem_bordered.h). */
int pipeline_shared_attach_equations(const pipeline_shared_system *sh, const fem_model *m, int set, int **eq, int *n,
                                     fh_error *err);
/* Frees the bare system and the free static vectors, not Kfac (the counters stay). */
void pipeline_shared_release_bare(pipeline_shared_system *sh);
/* Frees what belongs to one attachment (the free static vectors, the bordered solves for
 * its rows) and keeps the bare system and Kfac, for a case at another position. */
void pipeline_shared_forget_attachment(pipeline_shared_system *sh);
/* Frees all: the bare system, the free static vectors, Kfac and the bare modes. */
void pipeline_shared_release(pipeline_shared_system *sh);
#endif
