/* A model that is not fully supported must be an input error (exit status 2) whose
 * message names a node and DOF, never a solver code: a free-floating beam, a beam held
 * by one pin (free to spin about it), a point mass hanging on nothing, and a chain with a
 * hinge in the middle. A slender but properly clamped beam must not be taken for a
 * mechanism. */
#include "testlib.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_model.h"
#include "fem/fem_static.h"
#include <string.h>

static fh_error err;

/* nel B31 along x, RECT a x b, total length L; node ids 1..nel+1. */
static fem_model *beam(int nel, double L, double a, double b)
{
    fem_model *m = fem_model_new();
    fem_model_add_material(m, "STEEL", 2.1e11, 0.3, 7850, &err);
    m->mat[0].has_elastic = 1;
    for (int i = 0; i <= nel; i++) fem_model_add_node(m, i + 1, L * i / nel, 0, 0, &err);
    int set = fem_model_add_set(m, "BEAM", 1, &err);
    for (int i = 0; i < nel; i++) {
        int nodes[2] = { i + 1, i + 2 };
        fem_set_add(&m->set[set], fem_model_add_element(m, i + 1, FEM_EL_B31, nodes, 2, &err));
    }
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_BEAM; s.elset = set; s.material = 0; s.shape = FEM_BEAM_RECT; s.ndims = 2;
    s.dims[0] = a; s.dims[1] = b;
    s.n1[2] = -1;
    fem_beam_section_props(FEM_BEAM_RECT, s.dims, 2, 0.3, &s.props, &err);
    fem_model_add_section(m, &s, &err);
    int st = fem_model_add_step(m, "load", FEM_STEP_STATIC);
    fem_step_add_cload(&m->step[st], nel, 3, -1000.0);
    return m;
}

static void expect_mechanism(const char *name, fem_model *m, const char *must_name)
{
    fem_static_run *run = NULL;
    fh_error_clear(&err);
    int rc = fem_static_solve(m, NULL, &run, &err);
    int ok = rc == FH_EXIT_BADINPUT && strstr(err.msg, "not fully supported") && strstr(err.msg, "mechanism") &&
             strstr(err.msg, "node ") && strstr(err.msg, " DOF ") && !strstr(err.msg, "CHOLMOD") &&
             !strstr(err.msg, "equation") && (!must_name || strstr(err.msg, must_name));
    test_check(ok, name, "rc %d: %s", rc, err.msg);
    fem_static_run_free(run);
    fem_model_free(m);
}

int main(void)
{
    test_plan(6);
    expect_mechanism("free_floating_beam_names_a_dof", beam(6, 3.0, 0.1, 0.2), NULL);

    fem_model *m = beam(6, 3.0, 0.1, 0.2);
    fem_model_add_bc(m, 0, 1, 3, 0.0);                     /* a pin: translations only */
    expect_mechanism("pinned_beam_names_a_dof", m, NULL);

    m = beam(6, 3.0, 0.1, 0.2);
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    fem_model_add_node(m, 99, 5, 5, 5, &err);              /* a point mass on a node nothing else holds */
    int nodes[1] = { 99 };
    int e = fem_model_add_element(m, 50, FEM_EL_MASS, nodes, 1, &err);
    int set = fem_model_add_set(m, "PM", 1, &err);
    fem_set_add(&m->set[set], e);
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_MASS; s.elset = set; s.material = -1; s.mass = 10;
    fem_model_add_section(m, &s, &err);
    expect_mechanism("lone_point_mass_names_its_node", m, "node 99 DOF 1 (ux)");

    /* two clamped-free halves joined by a SPRINGA hinge only along x: the second half
     * hangs on an axial spring, free to move sideways and to rotate */
    m = beam(4, 2.0, 0.1, 0.2);
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    fem_model_add_node(m, 20, 2.5, 0, 0, &err);
    fem_model_add_node(m, 21, 3.5, 0, 0, &err);
    int bn[2] = { 20, 21 };
    int e2 = fem_model_add_element(m, 30, FEM_EL_B31, bn, 2, &err);
    fem_set_add(&m->set[0], e2);
    m->elem[e2].section = 0;
    int sn[2] = { 5, 20 };
    int e3 = fem_model_add_element(m, 31, FEM_EL_SPRINGA, sn, 2, &err);
    int sset = fem_model_add_set(m, "SP", 1, &err);
    fem_set_add(&m->set[sset], e3);
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_SPRING; s.elset = sset; s.material = -1; s.stiffness = 1e7;
    fem_model_add_section(m, &s, &err);
    expect_mechanism("hinged_chain_names_a_dof", m, NULL);

    /* slender (L/h = 1000) but clamped: a valid model, not a mechanism */
    m = beam(200, 10.0, 0.01, 0.01);
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    fem_static_run *run = NULL;
    int rc = fem_static_solve(m, NULL, &run, &err);
    test_check(rc == 0, "slender_clamped_beam_is_not_a_mechanism", "%s", rc ? err.msg : "");
    if (!rc) {
        double EI = 2.1e11 * pow(0.01, 4) / 12.0;
        test_close("slender_clamped_beam_deflection", run->res[0].u[6 * 200 + 2], -1000.0 * 1000.0 / (3 * EI), 1e-3);
    }
    fem_static_run_free(run);
    fem_model_free(m);
    return test_summary();
}
