/* Internals of the modal solver shared by its files: the thick-restart Lanczos iteration
 * (fem_lanczos.c), the final Rayleigh-Ritz, residual and Sturm checks
 * (fem_lanczos_check.c), and the driver behind fem_modes_solve() (fem_lanczos_solve.c).
 * Callers outside src/fem use fem_modes.h (and fem_modal.h for the equation of a
 * mechanism); these are not part of the agreed interface. */
#ifndef FEM_LANCZOS_H
#define FEM_LANCZOS_H
#include "fem/eigensolver/fem_modes.h"
#include "fem/solvers/fem_solver.h"

/* Default block size of the Lanczos (fem_lanczos.c): right-hand sides per solve. Chosen by
 * bench/bench_modes.c on the full bridge (the per-vector cost of a solve against nrhs). */
#define FEM_LZ_BLOCK 4
/* ... and 8 from 24 wanted modes on (fem_lz_extra_modes included: 21 modes asked). On the
 * full bridge a solve of 8 right-hand sides costs 1.4 of one of 4; with the hoist hung, 30
 * modes took 57 block steps of 4 against 34 of 8 (less Lanczos time with 8), while the bare
 * bridge's 12 took 42 steps of 4 against 35 of 8 (more time with 8: for few modes the basis
 * is too small for blocks of 8 and restarts too often; bench/bench_modes.c times both). */
static inline int fem_lz_default_block(int nwant) { return nwant >= 24 ? 8 : FEM_LZ_BLOCK; }

/* One block thick-restart Lanczos run on A = (K - sigma M)^-1 M in the M inner product.
 * Finds the nwant largest positive theta (the eigenvalues lambda = sigma + 1/theta just
 * above sigma), every Lanczos vector also kept M-orthogonal to the nlock columns of Y. */
typedef struct fem_lz_in {
    const fem_csc *M;
    fem_factor *F;            /* factorisation of K - sigma M */
    const double *Y;          /* n x nlock locked vectors, M-orthonormal (NULL if nlock = 0) */
    int nlock;
    int nwant;
    double tol;               /* converged when |beta s_mi| <= tol * theta_i */
    unsigned long long seed;  /* start vector */
    int quiet;
    int block;                /* vectors per block (0: fem_lz_default_block(nwant)) */
} fem_lz_in;

typedef struct fem_lz_out {
    double *phi;              /* n x nfound approximate eigenvectors (malloc'd) */
    int nfound;               /* <= nwant */
    int exhausted;            /* the Krylov space ran out: every finite eigenvalue is found */
    int nsolves;              /* vectors solved for (right-hand sides) */
    int nblocks;              /* solves called (each with up to `block` right-hand sides) */
    int iterations, restarts; /* block steps, thick restarts */
    int block;                /* the block size used */
    double solve_s;           /* wall time in the solves */
} fem_lz_out;

/* The modes sought beyond nev (their convergence protects the last wanted ones). */
static inline int fem_lz_extra_modes(int nev) { return nev < 30 ? 3 : nev / 10; }
/* The n-vectors of doubles a modes solve of nev modes with Lanczos block `block` holds at
 * its peak (the basis, M times it, the locked set, the answer, the checks' blocks): what the
 * factorisation's fit check counts beside the factor (fem_factor_options.lanczos_vectors). */
double fem_lz_memory_vectors(int nev, int block);
int fem_lz_run(const fem_lz_in *in, fem_lz_out *out, fh_error *err);

/* Rayleigh-Ritz with K and M on the k columns of phi (n x k): rotates them in place to
 * M-orthonormal vectors with lambda[] ascending (k x k generalised problem by LAPACK).
 * precise: K phi in long double (needed for rigid modes, fem_lanczos_check.c). */
int fem_lz_rayleigh_ritz(const fem_csc *K, const fem_csc *M, double *phi, int k, double *lambda,
                         int precise, fh_error *err);

/* Relative residuals of the first k pairs, rho_j = ||F^-1 (K phi_j - lambda_j M phi_j)||_M
 * / ||phi_j||_M with F the factorisation of K - sigma M (why: fem_lanczos_check.c; precise:
 * the residual vector in long double); the largest |phi_i^T M phi_j - delta_ij| in *orth. */
int fem_lz_residuals(const fem_csc *K, const fem_csc *M, fem_factor *F, const double *phi, int k,
                     const double *lambda, int precise, double *res, double *orth, fh_error *err);

/* Number of eigenvalues below s: negative pivots of an LDL^T of K - s M. The shift is
 * nudged upwards (at most by 1e-6 relative) when a pivot comes out exactly zero; the shift
 * used is returned in *s_used; st (may be NULL) gets the factorisation's statistics. The
 * factors are not kept (fem_inertia.h), so the count's memory is the active fronts only.
 * order: a fill-reducing order of the pattern (the LL^T's, fem_factor_order), or NULL for
 * the count's own; tree: the LL^T's supernodes (fem_factor_tree), which count first
 * (fem_inertia_tree), or NULL; fo: the count's factorisation options (NULL: the defaults). */
struct fem_mf_tree;
int fem_lz_sturm(const fem_csc *K, const fem_csc *M, double s, const fem_factor_options *fo, const int *order,
                 const struct fem_mf_tree *tree, int *count, double *s_used, fem_factor_stats *st, fh_error *err);

/* fem_modes_solve() that also returns the equation where K - sigma M broke down (-1 if
 * it did not), so that a caller with the fem_system can name the node and DOF. */
int fem_modes_solve_eq(const fem_csc *K, const fem_csc *M, const fem_modes_opts *opts,
                       fem_modes **out, int *bad_eq, fh_error *err);
#endif
