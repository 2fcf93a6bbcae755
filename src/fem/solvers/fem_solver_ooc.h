/* Private to src/fem/solvers: MUMPS' factorisation of a symmetric positive definite A
 * (SYM = 1, no pivoting: the LL^T-like LDL^T of K + c M that the Lanczos solves with),
 * optionally OUT OF CORE (ICNTL(22) = 1): the factors go to files in a private scratch
 * folder as they are made and are read back at each solve, so the memory held is the
 * active fronts' stack and buffers, not the factor. Why a second MUMPS wrapper beside
 * fem_solver_mumps.c: that one is the pivoting LDL^T of an indefinite shift and of the
 * Sturm count, with its own options; this one owns the scratch files and their removal
 * (on exit, on error, and by the interruption handler, util/interrupt.h), and also serves
 * the analysis alone (the estimates in and out of core), for the fit check and bench/.
 * fem_solver.c chooses it when CHOLMOD's in-core factor will not fit (docs/ooc.md). */
#ifndef FEM_SOLVER_OOC_H
#define FEM_SOLVER_OOC_H
#include "fem/solvers/fem_solver.h"

typedef struct fem_ooc fem_ooc;

/* What MUMPS' analysis predicts (bytes are 1e6 * MUMPS' MB figures). */
typedef struct fem_ooc_estimate {
    double analyse_s;
    double nnz_l;          /* INFOG(20): entries in the factors */
    double factor_bytes;   /* INFOG(3) * 8: the factors' real storage */
    double flops;          /* RINFOG(1) */
    double incore_bytes;   /* INFOG(16): all of MUMPS' data, factors in core */
    double ooc_bytes;      /* INFOG(26): all of MUMPS' data, factors out of core */
    int ordering;          /* INFOG(7): the ordering MUMPS used */
} fem_ooc_estimate;

/* MUMPS ordering (ICNTL(7)) for fehybrid's; and the name of one MUMPS reports. */
int fem_ooc_mumps_ordering(fem_ordering o);
const char *fem_ooc_ordering_name(int icntl7);

/* Analysis of A (upper triangle) for SYM = sym (1: positive definite, 2: general symmetric),
 * out of core (ooc = 1) or not, discarding the factors (discard = 1, ICNTL(31), as a Sturm
 * count does) or not; icntl7 the MUMPS ordering. The instance is kept, ready for
 * fem_ooc_factorise, when out is not NULL, else freed. */
int fem_ooc_analyse(const fem_csc *A, int sym, int ooc, int discard, int icntl7, fem_ooc **out,
                    fem_ooc_estimate *e, fh_error *err);
/* Numeric factorisation of A (the pattern analysed) with at most cap_bytes of MUMPS working
 * memory (ICNTL(23); 0: MUMPS' own estimate). Out of core, the factor files go to a new
 * folder fehybrid-ooc-XXXXXX under scratch (NULL: $FEHYBRID_SCRATCH, else $TMPDIR, else
 * /tmp), registered for removal on interruption. Fills st's factor_s, flops, nnz_factor,
 * negative_pivots; an A that is not positive definite is FH_EXIT_BADINPUT. */
int fem_ooc_factorise(fem_ooc *o, const fem_csc *A, const char *scratch, double cap_bytes,
                      fem_factor_stats *st, fh_error *err);
int fem_ooc_solve(fem_ooc *o, const double *B, double *X, int nrhs, fh_error *err);
/* The folder the scratch folder goes under: scratch, else $FEHYBRID_SCRATCH, $TMPDIR, /tmp. */
const char *fem_ooc_scratch_base(const char *scratch);
/* The scratch folder ("" when in core or not yet made) and the bytes its files take now. */
const char *fem_ooc_scratch_dir(const fem_ooc *o);
double fem_ooc_scratch_bytes(const fem_ooc *o);
/* Frees MUMPS' instance and removes the scratch folder with its files. */
void fem_ooc_free(fem_ooc *o);
#endif
