/* Linear static analysis of a model's *STATIC steps: assemble, factorise once, solve,
 * expand, reactions, resultants of the reactions and of the applied load, and shell von
 * Mises stress at the top and bottom surfaces. Steps whose boundary conditions fix the
 * same DOFs share one assembled K and one factorisation (prescribed values may differ).
 * Each step sees the model's boundary conditions plus its own (no propagation from an
 * earlier step).
 *
 * A model that is not fully supported is reported as an error that names a node and DOF
 * ("the structure is not fully supported: node 17 DOF 2 (uy) is free to move (a
 * mechanism)"), found from the column where Cholesky broke down or from the smallest
 * pivot relative to its diagonal entry (the rule of fem_solver.h, FEM_MECHANISM_PIVOT_RATIO,
 * which the modes share), never as a solver code. */
#ifndef FEM_STATIC_H
#define FEM_STATIC_H
#include "fem/fem_assembly.h"
#include "fem/fem_model.h"
#include "fem/solvers/fem_solver.h"

/* The LL^T of s->K (free DOFs of a supported structure), under the factorisation options o
 * (NULL: the defaults). A breakdown, an empty diagonal or a vanishing pivot is
 * FH_EXIT_BADINPUT naming the node and DOF that can move. */
int fem_static_factorise(const fem_model *m, const fem_system *s, const fem_factor_options *o, fem_factor **F,
                         fh_error *err);
/* The same with the nlast equations `last` ordered after all others (fem_factor_new_last):
 * a study orders the trolley's rows last, where the models it builds on the bridge change it. */
int fem_static_factorise_last(const fem_model *m, const fem_system *s, const int *last, int nlast,
                              const fem_factor_options *o, fem_factor **F, fh_error *err);

typedef struct fem_static_result {
    int step;                   /* index into m->step */
    int neq;                    /* free equations of this step's system */
    double *u;                  /* 6*nnode displacements and rotations (global frame) */
    double *r;                  /* 6*nnode reactions, zero at free DOFs */
    double reaction_sum[6];     /* Fx, Fy, Fz, Mx, My, Mz about the origin */
    double applied_sum[6];      /* the same for the applied loads */
    double *vm_top, *vm_bottom; /* nelem: shell von Mises at the top/bottom surface, 0 for other elements */
    double max_u;               /* largest |translation| over the nodes */
    int max_u_node;             /* its node index, -1 if none */
    double assemble_s, analyse_s, factor_s, solve_s;
    int reused_factor;          /* 1 if the factorisation of an earlier step served */
    double nnz_factor, flops;
} fem_static_result;

typedef struct fem_static_run {
    int nresult;
    fem_static_result *res;     /* one per *STATIC step, in step order */
} fem_static_run;

/* Solves every *STATIC step, each factorisation under fo (NULL: the defaults). Returns 0,
 * FH_EXIT_BADINPUT (no *STATIC step, a mechanism, a bad element or load) or
 * FH_EXIT_FAILED, with err set. */
int fem_static_solve(const fem_model *m, const fem_factor_options *fo, fem_static_run **out, fh_error *err);
void fem_static_run_free(fem_static_run *run);

/* Resultant [F; M about the origin] of a 6*nnode nodal vector. */
void fem_static_resultant(const fem_model *m, const double *v_full, double out[6]);

/* The system of model m from the assembled system `base` of a model that m extends: m is
 * that model with nodes and elements appended (base->nnode nodes and nelem0 elements
 * first, unchanged) and no boundary condition added on the base's nodes (its first nbc0
 * model boundary conditions the same; those after them only on new nodes, such as the
 * fixed ground node of springs; step NULL or without boundary conditions); base was assembled with the options
 * ao (with M when ao->want_mass). Equations are numbered node by node, so the base's keep
 * their numbers and its columns their pattern; the new elements' matrices are added to a
 * copy of base's K and M in element order, as fem_system_new adds them after the base's
 * elements: the same system, bit for bit, without assembling the base's elements again.
 * Returns 0 with *out set, 0 with *out NULL when m is not such an extension (a new element
 * gives a base DOF its first stiffness or mass, a boundary condition was added on a base
 * node), or an
 * error. take = 1: base's K and M are not needed any more, their arrays are grown in
 * place (no copy) and base is left without K and M (free it as usual); a declined
 * extension leaves base whole. Used by a study that builds several models on one mesh. */
int fem_system_extend(fem_system *base, int take, int nelem0, int nbc0, const fem_model *m, const fem_step *step,
                      const fem_assembly_opts *ao, fem_system **out, fh_error *err);
#endif
