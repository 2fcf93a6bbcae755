/* A cylindrical shell panel built in code through the public fem_model API and solved
 * through the real global path (fem_system_new, fem_system_load, fem_factor_new,
 * fem_factor_solve): shared by the Scordelis-Lo and pinched-cylinder benchmarks.
 * The panel is x in [0, xlen] along the axis, phi in [0, phi1] from the crown, at
 * (x, R sin phi, R cos phi); node (i, j) has id 1 + i (nphi + 1) + j. Quads, or each
 * quad split into two triangles along its (i,j)-(i+1,j+1) diagonal. */
#ifndef ELEM_CYLINDER_H
#define ELEM_CYLINDER_H
#include "fem/fem_model.h"
#include "fem/fem_assembly.h"
#include "fem/solvers/fem_solver.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct cyl_mesh { int nx, nphi; double R, xlen, phi1; } cyl_mesh;

static inline int cyl_id(const cyl_mesh *c, int i, int j) { return 1 + i * (c->nphi + 1) + j; }

/* Nodes, elements, material, shell section; returns NULL with err set on failure. */
static inline fem_model *cyl_model(const cyl_mesh *c, int tri, double E, double nu, double rho, double t, fh_error *err)
{
    fem_model *m = fem_model_new();
    int ok = m != NULL, eid = 1;
    for (int i = 0; ok && i <= c->nx; i++)
        for (int j = 0; ok && j <= c->nphi; j++) {
            double x = c->xlen * i / c->nx, phi = c->phi1 * j / c->nphi;
            ok = fem_model_add_node(m, cyl_id(c, i, j), x, c->R * sin(phi), c->R * cos(phi), err) >= 0;
        }
    int set = ok ? fem_model_add_set(m, "SHELL", 1, err) : -1;
    ok = ok && set >= 0;
    for (int i = 0; ok && i < c->nx; i++)
        for (int j = 0; ok && j < c->nphi; j++) {
            int q[4] = {cyl_id(c, i, j), cyl_id(c, i + 1, j), cyl_id(c, i + 1, j + 1), cyl_id(c, i, j + 1)};
            int e;
            if (!tri) {
                ok = (e = fem_model_add_element(m, eid++, FEM_EL_S4, q, 4, err)) >= 0 && fem_set_add(&m->set[set], e) >= 0;
            } else {
                int t1[3] = {q[0], q[1], q[2]}, t2[3] = {q[0], q[2], q[3]};
                ok = (e = fem_model_add_element(m, eid++, FEM_EL_S3, t1, 3, err)) >= 0 && fem_set_add(&m->set[set], e) >= 0;
                ok = ok && (e = fem_model_add_element(m, eid++, FEM_EL_S3, t2, 3, err)) >= 0 &&
                     fem_set_add(&m->set[set], e) >= 0;
            }
        }
    int mat = ok ? fem_model_add_material(m, "MAT", E, nu, rho, err) : -1;
    ok = ok && mat >= 0;
    if (ok) {   /* as *ELASTIC and *DENSITY would mark them */
        m->mat[mat].has_elastic = 1;
        m->mat[mat].has_density = 1;
        fem_section s = {0};
        s.kind = FEM_SEC_SHELL;
        s.elset = set;
        s.material = mat;
        s.thickness = t;
        ok = fem_model_add_section(m, &s, err) >= 0;
    }
    if (!ok) { fem_model_free(m); return NULL; }
    return m;
}

/* Fixes DOFs first..last (1-based) at node (i, j). */
static inline void cyl_fix(fem_model *m, const cyl_mesh *c, int i, int j, int first, int last)
{
    fem_model_add_bc(m, fem_model_node_index(m, cyl_id(c, i, j)), first, last, 0.0);
}
static inline void cyl_fix_dofs(fem_model *m, const cyl_mesh *c, int i, int j, const int *dofs, int n)
{
    for (int k = 0; k < n; k++) cyl_fix(m, c, i, j, dofs[k], dofs[k]);
}

/* Solves the model's first step; u_full (6 nnode) receives the displacements. */
static inline int cyl_solve(const fem_model *m, double *u_full, fh_error *err)
{
    fem_assembly_opts o = {0, 0, 0, 0};
    fem_system *s = NULL;
    fem_factor *F = NULL;
    const fem_step *st = &m->step[0];
    int rc = fem_system_new(m, st, &o, &s, err);
    double *f = NULL;
    if (!rc) {
        f = calloc((size_t)s->neq, sizeof *f);
        rc = fem_system_load(m, s, st, f, err);
    }
    if (!rc) rc = fem_factor_new(s->K, NULL, 0.0, FEM_FACTOR_LLT, &F, NULL, err);
    if (!rc) rc = fem_factor_solve(F, f, f, 1, err);
    if (!rc) fem_system_expand(s, f, u_full);
    fem_factor_free(F);
    fem_system_free(s);
    free(f);
    return rc;
}
#endif
