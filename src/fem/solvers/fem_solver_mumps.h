/* Private to fem_solver.c: the symmetric indefinite factorisation behind FEM_FACTOR_LDLT,
 * MUMPS' multifrontal LDL^T with 1x1/2x2 pivoting (BLAS-3, numerically stable on an
 * indefinite K - sigma*M, where a factorisation without pivoting is not). */
#ifndef FEM_SOLVER_MUMPS_H
#define FEM_SOLVER_MUMPS_H
#include "fem/solvers/fem_solver.h"

typedef struct fem_mumps fem_mumps;

/* Analyses and factorises A (upper triangle) with o's ordering and memory budget (NULL: the
 * defaults); fills the stats' times, flops, factor size
 * and negative_pivots. A singular A (null pivots) is FH_EXIT_BADINPUT. */
int fem_mumps_new(const fem_csc *A, const fem_factor_options *o, fem_mumps **out, fem_factor_stats *st,
                  fh_error *err);
/* New values; same_pattern != 0 keeps the analysis. */
int fem_mumps_refactor(fem_mumps *mu, const fem_csc *A, int same_pattern, fem_factor_stats *st, fh_error *err);
/* Inertia only: analyses and factorises A with the factors discarded as they are made, under
 * the default options; *negative = negative pivots; stats as fem_mumps_new (analyse_s timed
 * apart). */
int fem_mumps_inertia(const fem_csc *A, int *negative, fem_factor_stats *st, fh_error *err);
/* The analysis' settings of a Sturm count (fem_mumps_inertia_with); FEM_MUMPS_KEEP leaves a
 * knob at fehybrid's setting (fem_solver_mumps.c, instance()). */
#define FEM_MUMPS_KEEP (-999)
typedef struct fem_mumps_inertia_opts {
    const int *order;  /* order[k] = the variable eliminated k-th (0-based, as CHOLMOD's L->Perm),
                          a permutation of 0..n-1 the caller has checked; NULL: MUMPS orders */
    int icntl7;        /* MUMPS' ordering when order is NULL (ICNTL(7): 0 AMD, 2 AMF, 3 SCOTCH,
                          4 PORD, 5 METIS, 6 QAMD, 7 automatic); KEEP: factor_opts' ordering */
    int icntl8;        /* scaling, ICNTL(8) (77 automatic, 0 none); KEEP: MUMPS' default */
    int icntl12;       /* ICNTL(12) (1: order the graph itself, no compression); KEEP: default */
    int icntl14;       /* workspace margin, percent (ICNTL(14)); KEEP: fehybrid's 60 */
    const fem_factor_options *factor_opts;   /* the ordering (icntl7 KEEP) and the memory budget
                                                of the count; NULL: the defaults */
} fem_mumps_inertia_opts;
/* fem_mumps_inertia with those settings. */
int fem_mumps_inertia_with(const fem_csc *A, const fem_mumps_inertia_opts *o, int *negative,
                           fem_factor_stats *st, fh_error *err);
int fem_mumps_solve(fem_mumps *mu, const double *B, double *X, int nrhs, fh_error *err);
void fem_mumps_free(fem_mumps *mu);
#endif
