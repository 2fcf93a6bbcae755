/* Assembly, boundary conditions, loads and the static driver on models whose answers are
 * known by hand: springs in series along an inclined line (SPRINGA), a SPRING2 between
 * two DOFs, a prescribed end displacement, a point mass under GRAV, two steps sharing one
 * factorisation, reactions that balance the load, and mechanisms named by node and DOF;
 * and the assembled M of a free shell + beam + point mass model, whose rigid translation
 * carries the total mass worked out by hand, with K giving that motion no force. */
#include "testlib.h"
#include "fem/fem_assembly.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_model.h"
#include "fem/fem_static.h"
#include <stdlib.h>
#include <string.h>

static fh_error err;

static int spring(fem_model *m, int id, fem_eltype t, int n1, int n2, double k, int dof1, int dof2)
{
    int nodes[2] = { n1, n2 };
    int e = fem_model_add_element(m, id, t, nodes, 2, &err);
    char name[32];
    snprintf(name, sizeof name, "SPR%d", id);
    int set = fem_model_add_set(m, name, 1, &err);
    fem_set_add(&m->set[set], e);
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_SPRING; s.elset = set; s.material = -1; s.stiffness = k;
    s.dof1 = dof1; s.dof2 = dof2;
    return fem_model_add_section(m, &s, &err);
}

static void fix(fem_model *m, int id, int d1, int d2, double v)
{
    fem_model_add_bc(m, fem_model_node_index(m, id), d1, d2, v);
}

/* Three SPRINGA in series along d = (1,2,2)/3, each free node held laterally by two
 * ground springs perpendicular to d. Tip load along d: u.d = F (1/k1 + 1/k2 + 1/k3);
 * a lateral load along e1: u.e1 = F / kl. */
static void test_inclined_chain(void)
{
    const double d[3] = { 1 / 3.0, 2 / 3.0, 2 / 3.0 }, e1[3] = { 2 / 3.0, 1 / 3.0, -2 / 3.0 },
                 e2[3] = { 2 / 3.0, -2 / 3.0, 1 / 3.0 };
    const double k[3] = { 1e5, 2e5, 4e5 }, kl = 3e4, F = 1234.0, L = 1.5;
    fem_model *m = fem_model_new();
    int eid = 1;
    for (int i = 0; i < 4; i++) {
        fem_model_add_node(m, 10 + i, i * L * d[0], i * L * d[1], i * L * d[2], &err);
        if (i == 0) continue;
        /* ground nodes for the lateral springs */
        for (int g = 0; g < 2; g++) {
            const double *e = g ? e2 : e1;
            int gid = 100 + 2 * i + g;
            fem_model_add_node(m, gid, i * L * d[0] + e[0], i * L * d[1] + e[1], i * L * d[2] + e[2], &err);
            spring(m, eid++, FEM_EL_SPRINGA, 10 + i, gid, kl, 0, 0);
            fix(m, gid, 1, 3, 0.0);
        }
        spring(m, eid++, FEM_EL_SPRINGA, 10 + i - 1, 10 + i, k[i - 1], 0, 0);
    }
    fix(m, 10, 1, 3, 0.0);
    int s1 = fem_model_add_step(m, "axial", FEM_STEP_STATIC);
    int tip = fem_model_node_index(m, 13);
    for (int c = 0; c < 3; c++) fem_step_add_cload(&m->step[s1], tip, c + 1, F * d[c]);
    int s2 = fem_model_add_step(m, "lateral", FEM_STEP_STATIC);
    for (int c = 0; c < 3; c++) fem_step_add_cload(&m->step[s2], tip, c + 1, F * e1[c]);
    fem_static_run *run = NULL;
    int rc = fem_static_solve(m, NULL, &run, &err);
    test_check(rc == 0, "springa_chain_solves", "%s", rc ? err.msg : "");
    if (rc) { fem_model_free(m); return; }
    const double *u = &run->res[0].u[6 * tip];
    double ud = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
    test_close("springa_chain_series_displacement", ud, F * (1 / k[0] + 1 / k[1] + 1 / k[2]), 1e-10);
    double ue = u[0] * e1[0] + u[1] * e1[1] + u[2] * e1[2];
    test_check(fabs(ue) < 1e-12 * fabs(ud), "springa_chain_no_lateral_motion", "u.e1 = %g", ue);
    u = &run->res[1].u[6 * tip];
    test_close("springa_lateral_displacement", u[0] * e1[0] + u[1] * e1[1] + u[2] * e1[2], F / kl, 1e-10);
    test_check(run->res[1].reused_factor == 1, "second_step_reuses_factorisation", NULL);
    for (int s = 0; s < 2; s++) {
        const fem_static_result *r = &run->res[s];
        double worst = 0;
        for (int c = 0; c < 6; c++) worst = fmax(worst, fabs(r->reaction_sum[c] + r->applied_sum[c]));
        test_check(worst < 1e-9 * F, s ? "reactions_balance_lateral" : "reactions_balance_axial",
                   "max |R + A| = %g", worst);
    }
    test_close("applied_sum_is_the_load", run->res[0].applied_sum[1], F * d[1], 1e-14);
    fem_static_run_free(run);
    fem_model_free(m);
}

/* x-chain A-B-C, ux only (uy, uz fixed everywhere): A fixed, C prescribed delta.
 * u_B = delta k2/(k1+k2); reaction at A = -k1 u_B. Then a point mass at B under GRAV
 * along x with C fixed: u_B = m g / (k1 + k2). */
static void test_prescribed_and_grav(void)
{
    const double k1 = 2e6, k2 = 5e6, delta = 0.004, mass = 350.0, g = 9.81;
    for (int variant = 0; variant < 2; variant++) {
        fem_model *m = fem_model_new();
        for (int i = 0; i < 3; i++) fem_model_add_node(m, i + 1, i * 2.0, 0, 0, &err);
        spring(m, 1, FEM_EL_SPRINGA, 1, 2, k1, 0, 0);
        spring(m, 2, FEM_EL_SPRINGA, 2, 3, k2, 0, 0);
        for (int i = 0; i < 3; i++) fix(m, i + 1, 2, 3, 0.0);
        fix(m, 1, 1, 1, 0.0);
        int st = fem_model_add_step(m, "s", FEM_STEP_STATIC);
        if (variant == 0) {
            fem_step_add_bc(&m->step[st], 2, 1, 1, delta);   /* node index 2 = id 3 */
            int st2 = fem_model_add_step(m, "s2", FEM_STEP_STATIC);   /* same DOF, another value */
            fem_step_add_bc(&m->step[st2], 2, 1, 1, -3 * delta);
        }
        else {
            fix(m, 3, 1, 1, 0.0);
            int nodes[1] = { 2 };
            int e = fem_model_add_element(m, 3, FEM_EL_MASS, nodes, 1, &err);
            int set = fem_model_add_set(m, "MASSSET", 1, &err);
            fem_set_add(&m->set[set], e);
            fem_section s;
            memset(&s, 0, sizeof s);
            s.kind = FEM_SEC_MASS; s.elset = set; s.material = -1; s.mass = mass;
            fem_model_add_section(m, &s, &err);
            fem_dload dl = { FEM_DLOAD_GRAV, -1, -1, g, { 1, 0, 0 } };
            fem_step_add_dload(&m->step[st], &dl);
        }
        fem_static_run *run = NULL;
        int rc = fem_static_solve(m, NULL, &run, &err);
        test_check(rc == 0, variant ? "grav_mass_solves" : "prescribed_solves", "%s", rc ? err.msg : "");
        if (!rc) {
            const fem_static_result *r = &run->res[0];
            if (variant == 0) {
                double uB = delta * k2 / (k1 + k2);
                test_close("prescribed_middle_node", r->u[6 * 1], uB, 1e-12);
                test_close("prescribed_end_value_kept", r->u[6 * 2], delta, 0);
                test_close("prescribed_reaction_at_fixed_end", r->r[0], -k1 * uB, 1e-12);
                test_close("prescribed_reactions_balance", r->r[0] + r->r[12], 0.0, 1e-9);
                const fem_static_result *r2 = &run->res[1];
                test_check(r2->reused_factor == 1, "prescribed_new_value_reuses_factorisation", NULL);
                test_close("prescribed_new_value_middle_node", r2->u[6 * 1], -3 * uB, 1e-12);
            } else {
                test_close("grav_point_mass_displacement", r->u[6 * 1], mass * g / (k1 + k2), 1e-12);
                test_close("grav_applied_load_is_weight", r->applied_sum[0], mass * g, 1e-14);
                test_close("grav_reactions_balance_weight", r->reaction_sum[0], -mass * g, 1e-12);
            }
        }
        fem_static_run_free(run);
        fem_model_free(m);
    }
}

/* SPRING2 between uz of P and uz of a fixed Q, P's other DOFs fixed: u_z = F/k. Then
 * the same spring left without the BC on Q: a mechanism naming P or Q and DOF 3. */
static void test_spring2_and_mechanisms(void)
{
    const double k = 7.5e5, F = -300.0;
    for (int variant = 0; variant < 3; variant++) {
        fem_model *m = fem_model_new();
        fem_model_add_node(m, 7, 0, 0, 0, &err);
        fem_model_add_node(m, 8, 0, 0, 1, &err);
        spring(m, 1, FEM_EL_SPRING2, 7, 8, k, 3, 3);
        if (variant != 1) fix(m, 8, 3, 3, 0.0);
        int st = fem_model_add_step(m, "s", FEM_STEP_STATIC);
        fem_step_add_cload(&m->step[st], 0, 3, F);
        if (variant == 2) {   /* a SPRINGA along z leaves ux, uy of both nodes free */
            spring(m, 2, FEM_EL_SPRINGA, 7, 8, k, 0, 0);
            fix(m, 8, 1, 3, 0.0);
        }
        fem_static_run *run = NULL;
        fh_error_clear(&err);
        int rc = fem_static_solve(m, NULL, &run, &err);
        if (variant == 0) {
            test_check(rc == 0, "spring2_solves", "%s", rc ? err.msg : "");
            if (!rc) {
                test_close("spring2_displacement", run->res[0].u[2], F / k, 1e-12);
                test_close("spring2_reaction", run->res[0].r[6 + 2], -F, 1e-12);
            }
        } else {
            test_check(rc == FH_EXIT_BADINPUT, variant == 1 ? "spring2_mechanism_is_bad_input" : "springa_lateral_mechanism_is_bad_input",
                       "rc %d", rc);
            int named = variant == 1 ? (strstr(err.msg, "node 7 DOF 3 (uz)") || strstr(err.msg, "node 8 DOF 3 (uz)"))
                                     : (strstr(err.msg, "node 7 DOF 1 (ux)") || strstr(err.msg, "node 7 DOF 2 (uy)"));
            test_check(named && strstr(err.msg, "mechanism") && !strstr(err.msg, "CHOLMOD"),
                       variant == 1 ? "spring2_mechanism_names_node_and_dof" : "springa_mechanism_names_node_and_dof",
                       "%s", err.msg);
        }
        fem_static_run_free(run);
        fem_model_free(m);
    }
}

/* The pattern: upper triangle, rows sorted and unique, a diagonal in every column, and
 * an entry for every pair of DOFs joined by an element (and none for unjoined nodes). */
static void test_pattern(void)
{
    fem_model *m = fem_model_new();
    for (int i = 0; i < 5; i++) fem_model_add_node(m, 50 - i, i, 0.5 * i, 0, &err);
    spring(m, 1, FEM_EL_SPRINGA, 50, 49, 1.0, 0, 0);
    spring(m, 2, FEM_EL_SPRINGA, 49, 47, 1.0, 0, 0);
    spring(m, 3, FEM_EL_SPRINGA, 47, 46, 1.0, 0, 0);
    spring(m, 4, FEM_EL_SPRINGA, 48, 46, 1.0, 0, 0);
    fem_system *s = NULL;
    int rc = fem_system_new(m, NULL, NULL, &s, &err);
    test_check(rc == 0 && s->neq == 15, "pattern_equation_count", "neq %d", rc ? -1 : s->neq);
    if (rc) { fem_model_free(m); return; }
    int ok = 1;
    for (int j = 0; j < s->neq; j++) {
        for (int p = s->K->colptr[j]; p < s->K->colptr[j + 1]; p++) {
            if (s->K->rowind[p] > j) ok = 0;
            if (p > s->K->colptr[j] && s->K->rowind[p] <= s->K->rowind[p - 1]) ok = 0;
        }
        if (s->K->colptr[j + 1] == s->K->colptr[j] || s->K->rowind[s->K->colptr[j + 1] - 1] != j) ok = 0;
    }
    test_check(ok, "pattern_upper_sorted_with_diagonal", NULL);
    /* node index 0 (id 50) and 2 (id 48) share no element: no entry between them */
    int a = s->eq_of_dof[6 * 0], b = s->eq_of_dof[6 * 2];
    test_check(fem_csc_find(s->K, a < b ? a : b, a < b ? b : a) < 0, "pattern_no_entry_for_unjoined_nodes", NULL);
    int c = s->eq_of_dof[6 * 3], dd = s->eq_of_dof[6 * 4 + 2];
    test_check(fem_csc_find(s->K, c < dd ? c : dd, c < dd ? dd : c) >= 0, "pattern_entry_for_joined_nodes", NULL);
    test_check(s->active[6 * 0 + 3] == 0 && s->eq_of_dof[6 * 0 + 3] == -1, "springs_leave_rotations_inactive", NULL);
    char name[64];
    fem_system_dof_name(m, s, s->eq_of_dof[6 * 1 + 1], name, sizeof name);
    test_check(strcmp(name, "node 49 DOF 2 (uy)") == 0, "dof_name_uses_node_id", "%s", name);
    fem_system_free(s);
    fem_model_free(m);
}

/* A free 3 x 2 S4 plate (0.9 x 0.4 m, t = 0.008) with a B31 RECT 0.03 x 0.05 along its
 * y = 0 edge and a 12 kg point mass: e^T M e for a unit translation e = rho t A +
 * rho A_b L + m (consistent and lumped), and K e = 0. */
static void test_mass_assembly(void)
{
    const double rho = 7850, t = 0.008, a = 0.9, b = 0.4, pm = 12.0;
    for (int lumped = 0; lumped < 2; lumped++) {
        fem_model *m = fem_model_new();
        fem_model_add_material(m, "STEEL", 2.1e11, 0.3, rho, &err);
        m->mat[0].has_elastic = m->mat[0].has_density = 1;
        for (int j = 0; j <= 2; j++)
            for (int i = 0; i <= 3; i++) fem_model_add_node(m, 1 + j * 4 + i, a * i / 3, b * j / 2, 0, &err);
        int ps = fem_model_add_set(m, "PLATE", 1, &err), bs = fem_model_add_set(m, "BEAM", 1, &err);
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < 3; i++) {
                int c = 1 + j * 4 + i, nodes[4] = { c, c + 1, c + 5, c + 4 };
                fem_set_add(&m->set[ps], fem_model_add_element(m, 1 + j * 3 + i, FEM_EL_S4, nodes, 4, &err));
            }
        for (int i = 0; i < 3; i++) {
            int nodes[2] = { 1 + i, 2 + i };
            fem_set_add(&m->set[bs], fem_model_add_element(m, 20 + i, FEM_EL_B31, nodes, 2, &err));
        }
        int pmn[1] = { 12 };
        int e = fem_model_add_element(m, 30, FEM_EL_MASS, pmn, 1, &err);
        int ms = fem_model_add_set(m, "PM", 1, &err);
        fem_set_add(&m->set[ms], e);
        fem_section s;
        memset(&s, 0, sizeof s);
        s.kind = FEM_SEC_SHELL; s.elset = ps; s.material = 0; s.thickness = t;
        fem_model_add_section(m, &s, &err);
        memset(&s, 0, sizeof s);
        s.kind = FEM_SEC_BEAM; s.elset = bs; s.material = 0; s.shape = FEM_BEAM_RECT; s.ndims = 2;
        s.dims[0] = 0.03; s.dims[1] = 0.05; s.n1[2] = -1;
        fem_beam_section_props(FEM_BEAM_RECT, s.dims, 2, 0.3, &s.props, &err);
        fem_model_add_section(m, &s, &err);
        memset(&s, 0, sizeof s);
        s.kind = FEM_SEC_MASS; s.elset = ms; s.material = -1; s.mass = pm;
        fem_model_add_section(m, &s, &err);
        fem_assembly_opts o = { lumped, 1, 0, 0 };
        fem_system *sys = NULL;
        int rc = fem_system_new(m, NULL, &o, &sys, &err);
        test_check(rc == 0 && sys->M && sys->neq == 72, lumped ? "mass_assembly_lumped_builds" : "mass_assembly_builds",
                   "%s", rc ? err.msg : "");
        if (!rc) {
            double area = a * b;
            double want = rho * t * area + rho * 0.03 * 0.05 * a + pm;
            double *e = calloc((size_t)sys->neq, sizeof(double)), *y = calloc((size_t)sys->neq, sizeof(double));
            for (int dir = 0; dir < 3; dir++) {
                memset(e, 0, sizeof(double) * (size_t)sys->neq);
                for (int i = 0; i < m->nnode; i++) e[sys->eq_of_dof[6 * i + dir]] = 1.0;
                fem_csc_symv(sys->M, e, y);
                double mass = 0;
                for (int q = 0; q < sys->neq; q++) mass += e[q] * y[q];
                char name[64];
                snprintf(name, sizeof name, "%s_total_mass_dir%d", lumped ? "lumped" : "consistent", dir + 1);
                test_close(name, mass, want, 1e-12);
                fem_csc_symv(sys->K, e, y);
                double worst = 0;
                for (int q = 0; q < sys->neq; q++) worst = fmax(worst, fabs(y[q]));
                snprintf(name, sizeof name, "%s_rigid_translation_has_no_force_dir%d", lumped ? "lumped" : "consistent", dir + 1);
                test_check(worst < 1e-6 * fem_csc_max_diag(sys->K), name, "max |K e| = %g", worst);
            }
            free(e); free(y);
        }
        fem_system_free(sys);
        fem_model_free(m);
    }
}

static void test_no_static_step(void)
{
    fem_model *m = fem_model_new();
    fem_model_add_node(m, 1, 0, 0, 0, &err);
    fem_model_add_node(m, 2, 1, 0, 0, &err);
    spring(m, 1, FEM_EL_SPRINGA, 1, 2, 1.0, 0, 0);
    fem_model_add_step(m, "f", FEM_STEP_FREQUENCY);
    fem_static_run *run = NULL;
    int rc = fem_static_solve(m, NULL, &run, &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "*STATIC"), "no_static_step_is_bad_input", "%s", err.msg);
    fem_model_free(m);
}

int main(void)
{
    test_plan(47);
    test_inclined_chain();
    test_prescribed_and_grav();
    test_spring2_and_mechanisms();
    test_pattern();
    test_mass_assembly();
    test_no_static_step();
    return test_summary();
}
