/* The Sturm count of an extended system without its LDL^T. The extended system (K, M) is a
 * base system (Kb, Mb, n equations) with entries added at a few of its equations e (at
 * most 6) and p equations appended after them that couple to the base at e alone: a study's
 * hung model is its transient's model (the bridge with the drum) with the load on its rope
 * and pendulum springs. When the base's modes below a shift s_b are all known (a Sturm
 * count at s_b proved it), the count of the extended system at any s < s_b follows from the
 * base's modes, its flexibility at e and a few small dense matrices; the truncated modes'
 * part is bounded, not neglected, so the count is exact or the answer says it is not
 * settled (the caller then counts with an LDL^T). docs/study_sharing.md has the algebra. */
#ifndef FEM_STURM_EXTENDED_H
#define FEM_STURM_EXTENDED_H
#include "fem/solvers/fem_sparse.h"
#include "util/fh_error.h"

#define FEM_STURM_EXT_MAXE 6

/* What a checked modes solve of the base says at its equations e. */
typedef struct fem_spectrum_at {
    int ne;                 /* equations e (<= FEM_STURM_EXT_MAXE) */
    int e[FEM_STURM_EXT_MAXE];
    int nmode;              /* modes: exactly these eigenvalues lie below `shift` */
    const double *lambda;   /* nmode eigenvalues, rad^2/s^2 */
    const double *phi;      /* nmode x ne: M-normalised mode j at e[k], phi[j * ne + k] */
    double shift;           /* where the base's Sturm count found nmode eigenvalues below */
    double flex[FEM_STURM_EXT_MAXE * FEM_STURM_EXT_MAXE];   /* ne x ne: E^T Kb^-1 E */
} fem_spectrum_at;

/* The count of eigenvalues of (K, M) below s into *count with *decided = 1, or *decided = 0
 * where the bounds do not settle it (s not below sp->shift, s close to a base eigenvalue, a
 * small matrix near singular). FH_EXIT_FAILED when (K, M) is not the base extended as
 * above (an entry of the base's columns other than at e x e differs, or an appended
 * equation couples to a base equation outside e). */
int fem_sturm_extended(const fem_csc *K, const fem_csc *M, const fem_csc *Kb, const fem_csc *Mb,
                       const fem_spectrum_at *sp, double s, int *count, int *decided, fh_error *err);
#endif
