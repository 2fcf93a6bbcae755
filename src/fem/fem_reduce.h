/* Reduction of a structure to one degree of freedom at a node set, for a lumped model
 * that needs "the girder's mass and stiffness under the trolley" (m1, c1, b1).
 *
 *  c1: a unit force spread equally over the set's nodes (or any coupling vector w:
 *      then u = w . K^-1 w, fem_reduce_opts.at) in direction dir; the work-
 *      conjugate displacement is the mean of their displacements u (static condensation
 *      of the structure to that one generalised DOF), c1 = 1/u.
 *  m1: from the first mode that moves the set in dir: m1 = c1/omega^2. "Moves" is
 *      measured by the mode's share of the static flexibility at the set,
 *      share_j = phi_j^2 / (omega_j^2 u) with phi_j the mean of the M-normalised mode at
 *      the set (the shares of all modes add up to 1); the first mode with share >= 1/2
 *      is taken (there can be only one), else the one with the largest share.
 *      Also given: that mode scaled to 1 at the set, its generalised mass 1/phi^2 and
 *      stiffness omega^2/phi^2 (m1 = share * generalised mass).
 *  b1: 2 zeta sqrt(c1 m1) for a given damping ratio.
 * Crane-agnostic: any model, any node set. */
#ifndef FEM_REDUCE_H
#define FEM_REDUCE_H
#include "fem/fem_assembly.h"
#include "fem/fem_model.h"
#include "fem/solvers/fem_solver.h"

typedef struct fem_reduce_opts {
    const char *nset;          /* node set name (unless at is given) */
    const struct fem_cvec *at; /* not NULL: the load is this coupling vector instead of the
                                  set's mean (fem_rail.h: points on rails between nodes);
                                  c1 = 1 / (w . u) under f = w, m1 and the shares alike */
    int dir;                   /* 1, 2 or 3 (x, y, z) */
    double zeta;               /* damping ratio for b1 */
    int nev;                   /* modes searched (0: 12) */
    int nev_more;              /* > nev: searched again with this many when none of the first
                                  nev takes half of the flexibility (a study asks few first).
                                  The first search then takes no Sturm count: a mode that takes
                                  half is the answer whatever modes were missed (the shares of
                                  all modes add up to at most 1, so no other can), and it is
                                  checked by its residual; the second search is checked in full */
    int quiet;                 /* no progress line from the eigensolver */
    int nextra;                /* extra right-hand sides solved with the LL^T of K before the
                                  modes take it (0: none): extra_rhs holds nextra vectors of
                                  neq, one after the other, extra_x receives the solutions */
    const double *extra_rhs;
    double *extra_x;
    const int *last_eqs;       /* nlast equations the LL^T orders last (fem_factor_new_last), or NULL */
    int nlast;
    fem_factor **keep_factor;  /* not NULL: the LL^T of K is handed back here after the modes,
                                  which then do not free it first (their Sturm count's LDL^T
                                  sits beside it); a study keeps it to solve with the models it
                                  builds on the same bridge (fem_bordered.h). Where *keep_factor
                                  already holds the LL^T of this very K (with these last_eqs),
                                  it is used and not made again (nfactor, factor_s 0): a
                                  sweep's case lent an earlier case's bare system */
    struct fem_modes **keep_modes;  /* not NULL: the modes are keep_nev of them, solved once with every
                                  check (no two-stage search) and handed back here for the
                                  caller's later use of this K's modes (a study's synthesis of
                                  the hung models' modes, fem_cms.h); where *keep_modes already
                                  holds modes of this very K (a sweep's earlier case), the mode
                                  is chosen among them and nothing is solved */
    int keep_nev;
    const fem_factor_options *factor_opts;   /* the LL^T's and the modes' factorisation options
                                  (NULL: the defaults); read during the call only */
} fem_reduce_opts;

#define FEM_REDUCE_MAX_MODES 64

typedef struct fem_reduce_result {
    int nnode;                 /* nodes in the set (under the coupling vector) */
    double u_mean;             /* mean displacement under the unit load, m/N */
    double c1;                 /* N/m */
    double m1;                 /* kg */
    double f1_hz, omega1;      /* the chosen mode */
    int mode;                  /* its index (0-based) among the modes found */
    double share;              /* its share of the static flexibility */
    double gen_mass, gen_stiffness;  /* the mode scaled to 1 at the set */
    double b1;                 /* N s/m */
    int neq;                   /* equations of the model */
    int nmodes;                /* modes found */
    double freq_hz[FEM_REDUCE_MAX_MODES];
    double shares[FEM_REDUCE_MAX_MODES];
    double share_sum;          /* sum of the shares of the modes found (<= 1) */
    /* where the time went (wall seconds) and the factorisations made */
    double assemble_s;         /* 0 when the system was given (fem_reduce_system) */
    double factor_s, static_s; /* the LL^T of K (with its mechanism checks); the static solve */
    double modes_s;            /* the whole modal part: Lanczos, residuals, Sturm count */
    double lanczos_s, check_s, sturm_s;   /* of modes_s, as fem_modes reports them */
    int nfactor;               /* factorisations: the LL^T and the modes' (Sturm counts) */
} fem_reduce_result;

/* Reduces model m (its model-level boundary conditions) at the set. Bad input (no such
 * set, a node whose DOF is fixed or has no stiffness, dir out of range) is
 * FH_EXIT_BADINPUT naming the set or node. */
int fem_reduce(const fem_model *m, const fem_reduce_opts *o, fem_reduce_result *r, fh_error *err);
/* The same on m's system assembled already (fem_system_new(m, NULL, consistent mass, with
 * M)), which stays the caller's: a study that assembles its bridge once hands it here. */
int fem_reduce_system(const fem_model *m, const fem_system *s, const fem_reduce_opts *o, fem_reduce_result *r,
                      fh_error *err);
#endif
