/* What the modes mean for the structure: generalized masses, participation factors and
 * effective masses in x, y, z (with their running sums as a share of the total), computed
 * from M-normalised modes and the rigid-translation influence vectors of the system's
 * free DOFs; and fem_modal_solve(), fem_modes_solve() on an assembled fem_system that
 * names the node and DOF of a mechanism in its error. */
#ifndef FEM_MODAL_H
#define FEM_MODAL_H
#include "fem/fem_assembly.h"
#include "fem/eigensolver/fem_modes.h"

/* Conventions. r_d (d = x, y, z) is 1 at every free translational equation in direction d
 * and 0 elsewhere (rotations, other directions), i.e. a unit rigid translation of the free
 * DOFs; fixed DOFs do not move, so their mass is not in it. Then
 *   generalized mass  m_j   = phi_j^T M phi_j   (1 for the M-normalised modes of fem_modes)
 *   participation     G_jd  = phi_j^T M r_d / m_j
 *   effective mass    E_jd  = G_jd^2 m_j        (kg; independent of the scaling of phi_j)
 *   total mass        T_d   = r_d^T M r_d       (the translational mass of the free DOFs)
 * and the cumulative share after mode j is sum_{i<=j} E_id / T_d; over all modes of a
 * free-free model it reaches 1. */
typedef struct fem_modal_mass {
    int nev;
    double total_mass[3];     /* T_d, kg */
    double *gen_mass;         /* nev */
    double *participation;    /* 3*nev: G_jd at [3j+d] */
    double *eff_mass;         /* 3*nev: E_jd at [3j+d] */
    double *cum_share;        /* 3*nev: running share at [3j+d] */
} fem_modal_mass;

int fem_modal_mass_new(const fem_system *s, const fem_modes *md, fem_modal_mass **out, fh_error *err);
void fem_modal_mass_free(fem_modal_mass *mm);

/* fem_modes_solve(s->K, s->M, ...); a mechanism's error names the node and DOF. */
int fem_modal_solve(const fem_model *m, const fem_system *s, const fem_modes_opts *opts,
                    fem_modes **out, fh_error *err);

/* Mode j as a full 6*nnode vector (fixed and inactive DOFs 0) into u_full. */
void fem_modal_expand(const fem_system *s, const fem_modes *md, int j, double *u_full);
#endif
