/* Helpers for the direct time integration tests: a harmonic fit of a sampled steady state
 * (exact least squares over whole periods), point masses and SPRING2 elements built in
 * code, and a 1 x 1 fem_csc. */
#ifndef NEWMARK_TESTLIB_H
#define NEWMARK_TESTLIB_H
#include "util/fh_math.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_model.h"
#include "fem/solvers/fem_sparse.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#define NT_PI FH_PI

/* Accumulates x(t) samples over whole periods of w: x ~ A sin(w t) + B cos(w t). With an
 * integer number of samples per period and whole periods the sums are orthogonal exactly. */
typedef struct nt_fit { double ss, sc, n; } nt_fit;
static inline void nt_fit_add(nt_fit *f, double w, double t, double x)
{
    f->ss += x * sin(w * t); f->sc += x * cos(w * t); f->n += 1;
}
/* Amplitude R and phase lag phi of x = R sin(w t - phi). */
static inline void nt_fit_get(const nt_fit *f, double *R, double *phi)
{
    double A = 2 * f->ss / f->n, B = 2 * f->sc / f->n;
    *R = hypot(A, B);
    *phi = atan2(-B, A);
}
/* Phase difference wrapped to (-pi, pi]. */
static inline double nt_wrap(double d)
{
    while (d > NT_PI) d -= 2 * NT_PI;
    while (d <= -NT_PI) d += 2 * NT_PI;
    return d;
}

__attribute__((unused)) static int nt_spring2(fem_model *m, int id, int n1, int n2, int d1, int d2, double k,
                                              fh_error *err)
{
    int nodes[2] = { n1, n2 };
    int e = fem_model_add_element(m, id, FEM_EL_SPRING2, nodes, 2, err);
    char name[32];
    snprintf(name, sizeof name, "SPR%d", id);
    int set = fem_model_add_set(m, name, 1, err);
    fem_set_add(&m->set[set], e);
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_SPRING; s.elset = set; s.material = -1; s.stiffness = k; s.dof1 = d1; s.dof2 = d2;
    return fem_model_add_section(m, &s, err);
}

__attribute__((unused)) static int nt_mass(fem_model *m, int id, int node, double mass, fh_error *err)
{
    int e = fem_model_add_element(m, id, FEM_EL_MASS, &node, 1, err);
    char name[32];
    snprintf(name, sizeof name, "MASS%d", id);
    int set = fem_model_add_set(m, name, 1, err);
    fem_set_add(&m->set[set], e);
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_MASS; s.elset = set; s.material = -1; s.mass = mass;
    return fem_model_add_section(m, &s, err);
}

/* A cantilever of nel B31 along x (nodes 1..nel+1), square a x a section, clamped at node 1,
 * bending in x-z only (ux, uy, rx, rz fixed everywhere). NULL on a section error. */
__attribute__((unused)) static fem_model *nt_cantilever(int nel, double L, double a, double E, double nu,
                                                        double rho, fh_error *err)
{
    fem_model *m = fem_model_new();
    fem_model_add_material(m, "STEEL", E, nu, rho, err);
    m->mat[0].has_elastic = 1; m->mat[0].has_density = 1;
    for (int i = 0; i <= nel; i++) fem_model_add_node(m, i + 1, L * i / nel, 0, 0, err);
    int set = fem_model_add_set(m, "BEAM", 1, err);
    for (int i = 0; i < nel; i++) {
        int nodes[2] = { i + 1, i + 2 };
        fem_set_add(&m->set[set], fem_model_add_element(m, i + 1, FEM_EL_B31, nodes, 2, err));
    }
    fem_section s;
    memset(&s, 0, sizeof s);
    double dims[2] = { a, a };
    s.kind = FEM_SEC_BEAM; s.elset = set; s.material = 0; s.shape = FEM_BEAM_RECT; s.ndims = 2;
    memcpy(s.dims, dims, sizeof dims);
    s.n1[2] = -1;
    if (fem_beam_section_props(FEM_BEAM_RECT, dims, 2, nu, &s.props, err)) { fem_model_free(m); return NULL; }
    fem_model_add_section(m, &s, err);
    for (int i = 0; i <= nel; i++) {
        fem_model_add_bc(m, i, 1, 2, 0.0);
        fem_model_add_bc(m, i, 4, 4, 0.0);
        fem_model_add_bc(m, i, 6, 6, 0.0);
    }
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    return m;
}

__attribute__((unused)) static fem_csc *nt_scalar(double v)
{
    fem_csc *A = fem_csc_new(1, 1);
    if (!A) return NULL;
    A->colptr[0] = 0; A->colptr[1] = 1; A->rowind[0] = 0; A->val[0] = v;
    return A;
}
#endif
