/* Helpers for the direct time integration tests: a harmonic fit of a sampled steady state
 * (exact least squares over whole periods), point masses and SPRING2 elements built in
 * code, and a 1 x 1 fem_csc. */
#ifndef NEWMARK_TESTLIB_H
#define NEWMARK_TESTLIB_H
#include "fem/fem_model.h"
#include "fem/solvers/fem_sparse.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#define NT_PI 3.14159265358979323846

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

__attribute__((unused)) static fem_csc *nt_scalar(double v)
{
    fem_csc *A = fem_csc_new(1, 1);
    if (!A) return NULL;
    A->colptr[0] = 0; A->colptr[1] = 1; A->rowind[0] = 0; A->val[0] = v;
    return A;
}
#endif
