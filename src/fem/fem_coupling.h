/* Enforced motion needs the parts of K and M that a fixed DOF shares with the free
 * equations. fem_system keeps only the free-free block (K_ff, M_ff); this module assembles,
 * element by element (no full matrix), the blocks that couple np chosen fixed DOFs p to the
 * free equations f and to each other:
 *     K_fp, M_fp   neq x np, sparse by column;
 *     K_pp, M_pp   np x np, dense (np is a handful: the DOFs of a trolley's nodes).
 * With them the free equations under a prescribed motion u_p(t) are
 *     M_ff a_f + C_ff v_f + K_ff u_f = f_f - M_fp a_p - C_fp v_p - K_fp u_p
 * and the reactions at p are
 *     r_p = K_pf u_f + K_pp u_p + C_pf v_f + C_pp v_p + M_pf a_f + M_pp a_p - f_p. */
#ifndef FEM_COUPLING_H
#define FEM_COUPLING_H
#include "fem/fem_assembly.h"

typedef struct fem_coupling {
    int neq, np;
    int *dof;           /* np: the global DOF 6*node + d (d 0-based) of each prescribed coordinate */
    int *colptr;        /* np+1: column j of K_fp/M_fp holds rows rowind[colptr[j] .. colptr[j+1]-1] */
    int *rowind;        /* free equation numbers, sorted within a column */
    double *kval, *mval;/* K_fp and M_fp entries on that pattern */
    double *Kpp, *Mpp;  /* np*np, column-major */
} fem_coupling;

/* The coupling blocks for np DOFs (each must be fixed in s, i.e. s->fixed[dof] == 1, and
 * active). opts->lumped_mass as for the system's M. */
int fem_coupling_new(const fem_model *m, const fem_system *s, int np, const int *dof,
                     const fem_assembly_opts *opts, fem_coupling **out, fh_error *err);
void fem_coupling_free(fem_coupling *c);
/* y(neq) += alpha * K_fp x(np)  (resp. M_fp). */
void fem_coupling_kfp(const fem_coupling *c, double alpha, const double *x, double *y);
void fem_coupling_mfp(const fem_coupling *c, double alpha, const double *x, double *y);
/* y(np) += alpha * K_pf x(neq) = alpha * K_fp^T x  (resp. M). */
void fem_coupling_kpf(const fem_coupling *c, double alpha, const double *x, double *y);
void fem_coupling_mpf(const fem_coupling *c, double alpha, const double *x, double *y);
#endif
