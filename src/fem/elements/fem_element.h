/* Element matrices in the global frame. Six DOFs a node, ordered node by node
 * (ux, uy, uz, rx, ry, rz); matrices are dense, row-major, (6*nn) x (6*nn), symmetric.
 * K or M may be NULL when not wanted. Each returns 0, or non-zero with err set for a
 * degenerate element (zero length or area, a non-positive Jacobian, a beam whose n1
 * is parallel to its axis). */
#ifndef FEM_ELEMENT_H
#define FEM_ELEMENT_H
#include "fem/fem_model.h"

typedef struct fem_shell_props { double E, nu, rho, t; } fem_shell_props;

/* MITC4 (Dvorkin-Bathe) 4-node shell; handles warped quads. */
int fem_s4_matrices(const double x[4][3], const fem_shell_props *p, int lumped_mass,
                    double *K, double *M, fh_error *err);
/* 3-node shell that does not lock. */
int fem_s3_matrices(const double x[3][3], const fem_shell_props *p, int lumped_mass,
                    double *K, double *M, fh_error *err);
/* 2-node Timoshenko beam, n1 the approximate first section axis. */
int fem_b31_matrices(const double x[2][3], const double n1[3], const fem_material *mat,
                     const fem_beam_props *bp, int lumped_mass, double *K, double *M, fh_error *err);

/* Section properties from an Abaqus *BEAM SECTION shape and its data line. */
int fem_beam_section_props(fem_beam_shape shape, const double *dims, int ndims, double nu,
                           fem_beam_props *out, fh_error *err);

/* Consistent nodal loads of a uniform pressure p on a shell (positive against the
 * normal n = (x2-x1) x (x3-x1) direction convention of Abaqus: pushes into the face). */
int fem_s4_pressure_load(const double x[4][3], double p, double f[24], fh_error *err);
int fem_s3_pressure_load(const double x[3][3], double p, double f[18], fh_error *err);

/* Von Mises stress at the element centre, top (+t/2 along the normal) and bottom
 * surfaces, from the element's global displacement vector u (6*nn). */
int fem_s4_von_mises(const double x[4][3], const fem_shell_props *p, const double u[24],
                     double *vm_top, double *vm_bottom, fh_error *err);
int fem_s3_von_mises(const double x[3][3], const fem_shell_props *p, const double u[18],
                     double *vm_top, double *vm_bottom, fh_error *err);
#endif
