/* Stress recovery (fem_stress_compute and the element recoveries under it) against closed
 * forms, each on a model built in code and solved through fem_static_solve:
 *  - a cantilever plate strip (nu = 0, where the strip is exactly a beam) under a tip
 *    line load: root bending stress 6PL/(b t^2) at mid-width, S4 and S3, from the nodal
 *    averages at the root and from the first row's centres (6P(L - x)/(b t^2)), within 2 %;
 *  - a slice of a long cylinder under internal pressure (*DLOAD P), a quarter ring between
 *    two symmetry planes across the axis (plane strain): hoop stress pr/t at the
 *    mid-surface and hoop force pr, S4 and S3, within 1 %;
 *  - B31 cantilevers of every section shape under tip forces, an axial force and a
 *    torque: the root's extreme fibre stress N/A + M1 c2/I11 + M2 c1/I22 (round sections:
 *    N/A + |M| r/I) with I and c from the textbook formulas written here, and the
 *    torsional shear (T r/J; Timoshenko & Goodier's k = 0.246 for a 2:1 rectangle;
 *    Bredt's T/(2 Am t) for a box; T t/J with J = sum b t^3/3 for an I), within 0.5 %;
 *  - the Scordelis-Lo roof (MacNeal & Harder 1985; REFERENCES.md), 16 x 16 S4 and S3: the
 *    stress resultants at the element centres next to the midspan section, integrated
 *    over the roof's cross-section, carry the statics of the half roof as a simply
 *    supported beam: zero axial force, and the bending moment of the quarter's weight W
 *    (-12.5 W at midspan, averaged over the first row of elements), within 3 %. REFERENCES.md
 *    gives no published resultant values for this roof, so the statics are the oracle. */
#include "testlib.h"
#include "elem_cylinder.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_static.h"
#include "fem/fem_stress.h"
#include "util/fh_math.h"
#include <string.h>

/* d^T S d for a global tensor (xx yy zz xy yz xz). */
static double along6(const double s[6], const double d[3])
{
    return s[0] * d[0] * d[0] + s[1] * d[1] * d[1] + s[2] * d[2] * d[2] + 2 * (s[3] * d[0] * d[1] + s[4] * d[1] * d[2] + s[5] * d[0] * d[2]);
}
/* d^T S d for local plane components (11 22 12) in frame e. */
static double along3(const double s[3], const double *e, const double d[3])
{
    double a = e[0] * d[0] + e[1] * d[1] + e[2] * d[2], b = e[3] * d[0] + e[4] * d[1] + e[5] * d[2];
    return s[0] * a * a + s[1] * b * b + 2 * s[2] * a * b;
}
/* The slot of node i in the only group (every model here has one section). */
static int slot_at(const fem_stress_field *f, int node)
{
    for (int s = 0; s < f->nslot; s++) if (f->slot_node[s] == node) return s;
    return -1;
}

static fem_stress_field *solve_and_recover(fem_model *m, fem_static_run **run)
{
    fh_error err = {0};
    fem_stress_field *f = NULL;
    if (fem_static_solve(m, NULL, run, &err) || fem_stress_compute(m, (*run)->res[0].u, &f, &err)) {
        printf("# %s\n", err.msg);
        return NULL;
    }
    return f;
}

/* ---- cantilever plate strip ---- */
#define PL_L 1.0
#define PL_B 0.2
#define PL_T 0.01
#define PL_P 50.0
static void plate(int tri)
{
    int nx = 50, ny = 4;
    cyl_mesh c = {ny, nx, 0, 0, 0};   /* ids only: node (i = along y, j = along x) */
    fh_error err = {0};
    fem_model *m = fem_model_new();
    for (int i = 0; i <= ny; i++)
        for (int j = 0; j <= nx; j++) fem_model_add_node(m, cyl_id(&c, i, j), PL_L * j / nx, PL_B * i / ny, 0, &err);
    int set = fem_model_add_set(m, "PLATE", 1, &err), eid = 1;
    for (int i = 0; i < ny; i++)
        for (int j = 0; j < nx; j++) {
            int q[4] = {cyl_id(&c, i, j), cyl_id(&c, i, j + 1), cyl_id(&c, i + 1, j + 1), cyl_id(&c, i + 1, j)};
            if (!tri) fem_set_add(&m->set[set], fem_model_add_element(m, eid++, FEM_EL_S4, q, 4, &err));
            else {
                int t1[3] = {q[0], q[1], q[2]}, t2[3] = {q[0], q[2], q[3]};
                fem_set_add(&m->set[set], fem_model_add_element(m, eid++, FEM_EL_S3, t1, 3, &err));
                fem_set_add(&m->set[set], fem_model_add_element(m, eid++, FEM_EL_S3, t2, 3, &err));
            }
        }
    int mat = fem_model_add_material(m, "STEEL", 2.1e11, 0.0, 7850, &err);
    m->mat[mat].has_elastic = m->mat[mat].has_density = 1;
    fem_section s = {0};
    s.kind = FEM_SEC_SHELL; s.elset = set; s.material = mat; s.thickness = PL_T;
    fem_model_add_section(m, &s, &err);
    for (int i = 0; i <= ny; i++) fem_model_add_bc(m, fem_model_node_index(m, cyl_id(&c, i, 0)), 1, 6, 0.0);
    int st = fem_model_add_step(m, "tip", FEM_STEP_STATIC);
    for (int i = 0; i <= ny; i++)   /* consistent line load: half shares at the corners */
        fem_step_add_cload(&m->step[st], fem_model_node_index(m, cyl_id(&c, i, nx)), 3,
                           PL_P / ny * (i == 0 || i == ny ? 0.5 : 1.0));
    fem_static_run *run = NULL;
    fem_stress_field *f = solve_and_recover(m, &run);
    const char *el = tri ? "S3" : "S4";
    char name[200];
    double want = -6 * PL_P * PL_L / (PL_B * PL_T * PL_T), dx[3] = {1, 0, 0};   /* top (+z) in compression */
    int root = fem_model_node_index(m, cyl_id(&c, ny / 2, 0)), sl = f ? slot_at(f, root) : -1;
    snprintf(name, sizeof name, "%s cantilever plate: top root stress at mid-width (nodal average) within 2 %% of -6PL/(bt^2)", el);
    test_close(name, sl >= 0 ? along6(&f->slot_sig[18 * sl + 12], dx) : NAN, want, 0.02);
    snprintf(name, sizeof name, "%s cantilever plate: bottom root stress at mid-width within 2 %% of +6PL/(bt^2)", el);
    test_close(name, sl >= 0 ? along6(&f->slot_sig[18 * sl], dx) : NAN, -want, 0.02);
    /* the first row's element at mid-width whose centre is nearest the root */
    int best = -1;
    double bx = 1e9, xc = 0;
    for (int e = 0; f && e < m->nelem; e++) {
        double cx = 0, cy = 0;
        for (int a = 0; a < m->elem[e].nn; a++) { cx += m->xyz[3 * m->elem[e].node[a]] / m->elem[e].nn; cy += m->xyz[3 * m->elem[e].node[a] + 1] / m->elem[e].nn; }
        if (cy > 0.25 * PL_B && cy < 0.75 * PL_B && cx < bx) { bx = cx; best = e; xc = cx; }
    }
    double wantc = -6 * PL_P * (PL_L - xc) / (PL_B * PL_T * PL_T);
    snprintf(name, sizeof name, "%s cantilever plate: top stress at the first element's centre within 2 %% of -6P(L-x)/(bt^2)", el);
    test_close(name, best >= 0 ? along3(&f->sig[9 * best + 6], &f->frame[9 * best], dx) : NAN, wantc, 0.02);
    snprintf(name, sizeof name, "%s cantilever plate: bending moment there within 2 %% of -P(L-x)/b", el);
    test_close(name, best >= 0 ? along3(&f->M[3 * best], &f->frame[9 * best], dx) : NAN, -PL_P * (PL_L - xc) / PL_B, 0.02);
    fem_stress_free(f);
    fem_static_run_free(run);
    fem_model_free(m);
}

/* ---- pressurised cylinder (quarter ring between two planes of symmetry across the axis) ---- */
static void cylinder(int tri)
{
    const double R = 1.0, t = 0.02, p = 1e6;
    cyl_mesh c = {2, 32, R, 0.1, FH_PI / 2};
    fh_error err = {0};
    fem_model *m = cyl_model(&c, tri, 2.1e11, 0.3, 7850, t, &err);
    int ysym[3] = {2, 4, 6}, zsym[3] = {3, 4, 5}, xsym[3] = {1, 5, 6};
    for (int i = 0; i <= c.nx; i++) { cyl_fix_dofs(m, &c, i, 0, ysym, 3); cyl_fix_dofs(m, &c, i, c.nphi, zsym, 3); }
    for (int j = 0; j <= c.nphi; j++) { cyl_fix_dofs(m, &c, 0, j, xsym, 3); cyl_fix_dofs(m, &c, c.nx, j, xsym, 3); }
    int st = fem_model_add_step(m, "pressure", FEM_STEP_STATIC);
    fem_dload d = {FEM_DLOAD_P, -1, -1, -p, {0, 0, 0}};   /* the normal points outwards: -p pushes out */
    fem_step_add_dload(&m->step[st], &d);
    fem_static_run *run = NULL;
    fem_stress_field *f = solve_and_recover(m, &run);
    const char *el = tri ? "S3" : "S4";
    char name[200];
    double worst = 0, worstN = 0, worstNode = 0;
    for (int e = 0; f && e < m->nelem; e++) {   /* hoop direction at each centre */
        double y = 0, z = 0;
        for (int a = 0; a < m->elem[e].nn; a++) { y += m->xyz[3 * m->elem[e].node[a] + 1]; z += m->xyz[3 * m->elem[e].node[a] + 2]; }
        double phi = atan2(y, z), dh[3] = {0, cos(phi), -sin(phi)};
        double s = along3(&f->sig[9 * e + 3], &f->frame[9 * e], dh), N = along3(&f->N[3 * e], &f->frame[9 * e], dh);
        worst = fmax(worst, fabs(s / (p * R / t) - 1));
        worstN = fmax(worstN, fabs(N / (p * R) - 1));
    }
    for (int j = 1; f && j < c.nphi; j++) {   /* nodal averages on the free end's ring */
        int node = fem_model_node_index(m, cyl_id(&c, c.nx, j)), sl = slot_at(f, node);
        double phi = c.phi1 * j / c.nphi, dh[3] = {0, cos(phi), -sin(phi)};
        worstNode = fmax(worstNode, sl >= 0 ? fabs(along6(&f->slot_sig[18 * sl + 6], dh) / (p * R / t) - 1) : 1);
    }
    snprintf(name, sizeof name, "%s pressurised cylinder: mid-surface hoop stress at every centre within 1 %% of pr/t (worst %.3f %%)", el, 100 * worst);
    test_check(f && worst < 0.01, name, "");
    snprintf(name, sizeof name, "%s pressurised cylinder: hoop force at every centre within 1 %% of pr (worst %.3f %%)", el, 100 * worstN);
    test_check(f && worstN < 0.01, name, "");
    snprintf(name, sizeof name, "%s pressurised cylinder: nodal averaged hoop stress within 1 %% of pr/t (worst %.3f %%)", el, 100 * worstNode);
    test_check(f && worstNode < 0.01, name, "");
    fem_stress_free(f);
    fem_static_run_free(run);
    fem_model_free(m);
}

/* ---- B31 sections ---- */
typedef struct beam_case {
    const char *name;
    fem_beam_shape shape;
    double dims[7];
    int nd;
    double A, I11, I22, c1, c2, round, tau_per_T;   /* textbook values, filled below */
} beam_case;

static void beam_textbook(beam_case *b)
{
    const double *d = b->dims;
    switch (b->shape) {
    case FEM_BEAM_RECT:   /* a along n1, b along n2; a = 2 b: k = 0.246 (Timoshenko & Goodier) */
        b->A = d[0] * d[1]; b->I11 = d[0] * pow(d[1], 3) / 12; b->I22 = d[1] * pow(d[0], 3) / 12;
        b->c1 = d[0] / 2; b->c2 = d[1] / 2; b->tau_per_T = 1 / (0.246 * d[0] * d[1] * d[1]);
        break;
    case FEM_BEAM_CIRC:
        b->A = FH_PI * d[0] * d[0]; b->I11 = b->I22 = FH_PI * pow(d[0], 4) / 4; b->round = d[0];
        b->tau_per_T = d[0] / (FH_PI * pow(d[0], 4) / 2);
        break;
    case FEM_BEAM_PIPE: {
        double ri = d[0] - d[1];
        b->A = FH_PI * (d[0] * d[0] - ri * ri); b->I11 = b->I22 = FH_PI * (pow(d[0], 4) - pow(ri, 4)) / 4;
        b->round = d[0]; b->tau_per_T = d[0] / (FH_PI * (pow(d[0], 4) - pow(ri, 4)) / 2);
        break;
    }
    case FEM_BEAM_BOX: {   /* equal walls t */
        double a = d[0], h = d[1], t = d[2];
        b->A = a * h - (a - 2 * t) * (h - 2 * t);
        b->I11 = (a * pow(h, 3) - (a - 2 * t) * pow(h - 2 * t, 3)) / 12;
        b->I22 = (h * pow(a, 3) - (h - 2 * t) * pow(a - 2 * t, 3)) / 12;
        b->c1 = a / 2; b->c2 = h / 2; b->tau_per_T = 1 / (2 * (a - t) * (h - t) * t);
        break;
    }
    case FEM_BEAM_I: {   /* doubly symmetric: h, flanges w x tf, web tw; J on the centre lines */
        double h = d[1], w = d[2], tf = d[4], tw = d[6];
        b->A = 2 * w * tf + (h - 2 * tf) * tw;
        b->I11 = (w * pow(h, 3) - (w - tw) * pow(h - 2 * tf, 3)) / 12;
        b->I22 = 2 * tf * pow(w, 3) / 12 + (h - 2 * tf) * pow(tw, 3) / 12;
        b->c1 = w / 2; b->c2 = h / 2;
        b->tau_per_T = fmax(tf, tw) / ((2 * w * pow(tf, 3) + (h - tf) * pow(tw, 3)) / 3);
        break;
    }
    }
}

static void beam(beam_case *b)
{
    const double L = 2.0, Nax = 1e4, Py = 300, Pz = -500, T = 200;
    const int ne = 4;
    fh_error err = {0};
    fem_model *m = fem_model_new();
    for (int i = 0; i <= ne; i++) fem_model_add_node(m, i + 1, L * i / ne, 0, 0, &err);
    int set = fem_model_add_set(m, "BEAM", 1, &err);
    for (int i = 0; i < ne; i++) {
        int q[2] = {i + 1, i + 2};
        fem_set_add(&m->set[set], fem_model_add_element(m, i + 1, FEM_EL_B31, q, 2, &err));
    }
    int mat = fem_model_add_material(m, "STEEL", 2.1e11, 0.3, 7850, &err);
    m->mat[mat].has_elastic = m->mat[mat].has_density = 1;
    fem_section s = {0};
    s.kind = FEM_SEC_BEAM; s.elset = set; s.material = mat; s.shape = b->shape; s.ndims = b->nd;
    memcpy(s.dims, b->dims, sizeof b->dims);
    s.n1[1] = 1;
    int rc = fem_beam_section_props(b->shape, b->dims, b->nd, 0.3, &s.props, &err);
    fem_model_add_section(m, &s, &err);
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    int st = fem_model_add_step(m, "tip", FEM_STEP_STATIC);
    fem_step_add_cload(&m->step[st], ne, 1, Nax);
    fem_step_add_cload(&m->step[st], ne, 2, Py);
    fem_step_add_cload(&m->step[st], ne, 3, Pz);
    fem_step_add_cload(&m->step[st], ne, 4, T);
    fem_static_run *run = NULL;
    fem_stress_field *f = rc ? NULL : solve_and_recover(m, &run);
    beam_textbook(b);
    double want = b->round > 0 ? Nax / b->A + L * hypot(Py, Pz) * b->round / b->I11
                               : Nax / b->A + fabs(Pz) * L * b->c2 / b->I11 + fabs(Py) * L * b->c1 / b->I22;
    double wantmin = b->round > 0 ? Nax / b->A - L * hypot(Py, Pz) * b->round / b->I11
                                  : Nax / b->A - fabs(Pz) * L * b->c2 / b->I11 - fabs(Py) * L * b->c1 / b->I22;
    char name[200];
    snprintf(name, sizeof name, "B31 %s: largest root fibre stress within 0.5 %% of N/A + Mc/I", b->name);
    test_close(name, f ? f->beam_stress[0] : NAN, want, 0.005);
    snprintf(name, sizeof name, "B31 %s: smallest root fibre stress within 0.5 %% of N/A - Mc/I", b->name);
    test_close(name, f ? f->beam_stress[1] : NAN, wantmin, 0.005);
    snprintf(name, sizeof name, "B31 %s: torsional shear within 0.5 %% of the section's formula", b->name);
    test_close(name, f ? f->beam_stress[2] : NAN, T * b->tau_per_T, 0.005);
    fem_stress_free(f);
    fem_static_run_free(run);
    fem_model_free(m);
}

/* ---- Scordelis-Lo roof: statics of the midspan section ---- */
static void roof(int tri)
{
    int n = 16;
    cyl_mesh c = {n, n, 25.0, 25.0, 40.0 * FH_PI / 180.0};
    fh_error err = {0};
    fem_model *m = cyl_model(&c, tri, 4.32e8, 0.0, 360.0, 0.25, &err);
    int sym_x[3] = {1, 5, 6}, sym_y[3] = {2, 4, 6};
    for (int j = 0; j <= n; j++) { cyl_fix(m, &c, n, j, 2, 3); cyl_fix_dofs(m, &c, 0, j, sym_x, 3); }
    for (int i = 0; i <= n; i++) cyl_fix_dofs(m, &c, i, 0, sym_y, 3);
    int st = fem_model_add_step(m, "gravity", FEM_STEP_STATIC);
    fem_dload d = {FEM_DLOAD_GRAV, -1, -1, 1.0, {0, 0, -1}};
    fem_step_add_dload(&m->step[st], &d);
    fem_static_run *run = NULL;
    fem_stress_field *f = solve_and_recover(m, &run);
    /* The resultants of the first row of elements (0 < x < h) averaged over the row:
     * (1/h) sum_e A_e (N_e, N_e z_e + M_e n_z,e), against the mean of the section's statics
     * over the row (the moment M(x) = -(W u - w u^2/2), u = 25 - x, w = W/25). */
    double F = 0, Fabs = 0, My = 0, dx[3] = {1, 0, 0}, h = c.xlen / n;
    for (int e = 0; f && e < m->nelem; e++) {
        const fem_element *el = &m->elem[e];
        double xc[3] = {0}, d1[3], d2[3], cr[3];
        for (int a = 0; a < el->nn; a++)
            for (int k = 0; k < 3; k++) xc[k] += m->xyz[3 * el->node[a] + k] / el->nn;
        if (xc[0] > h) continue;
        for (int k = 0; k < 3; k++) {   /* area: the diagonals' cross product (a triangle: two edges) */
            d1[k] = m->xyz[3 * el->node[2] + k] - m->xyz[3 * el->node[0] + k];
            d2[k] = m->xyz[3 * el->node[el->nn == 4 ? 3 : 1] + k] - m->xyz[3 * el->node[el->nn == 4 ? 1 : 0] + k];
        }
        cr[0] = d1[1] * d2[2] - d1[2] * d2[1]; cr[1] = d1[2] * d2[0] - d1[0] * d2[2]; cr[2] = d1[0] * d2[1] - d1[1] * d2[0];
        double A = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
        double Nxx = along3(&f->N[3 * e], &f->frame[9 * e], dx), Mxx = along3(&f->M[3 * e], &f->frame[9 * e], dx);
        F += A / h * Nxx; Fabs += A / h * fabs(Nxx);
        My += A / h * (Nxx * xc[2] + Mxx * f->frame[9 * e + 8]);
    }
    double W = 90.0 * c.R * c.phi1 * c.xlen, w = W / c.xlen, u1 = c.xlen, u0 = c.xlen - h;
    double want = -((W * u1 * u1 / 2 - w * u1 * u1 * u1 / 6) - (W * u0 * u0 / 2 - w * u0 * u0 * u0 / 6)) / h;
    char name[200];
    snprintf(name, sizeof name, "Scordelis-Lo 16x16 %s: midspan axial force within 3 %% of zero (of the integral of |Nx|)", tri ? "S3" : "S4");
    test_check(f && fabs(F) < 0.03 * Fabs, name, "F %g, integral |Nx| %g", F, Fabs);
    snprintf(name, sizeof name, "Scordelis-Lo 16x16 %s: midspan bending moment within 3 %% of the half roof's statics", tri ? "S3" : "S4");
    test_close(name, f ? My : NAN, want, 0.03);
    fem_stress_free(f);
    fem_static_run_free(run);
    fem_model_free(m);
}

int main(void)
{
    beam_case beams[] = {
        {"RECT", FEM_BEAM_RECT, {0.1, 0.05}, 2, 0, 0, 0, 0, 0, 0, 0},
        {"CIRC", FEM_BEAM_CIRC, {0.04}, 1, 0, 0, 0, 0, 0, 0, 0},
        {"PIPE", FEM_BEAM_PIPE, {0.05, 0.005}, 2, 0, 0, 0, 0, 0, 0, 0},
        {"BOX", FEM_BEAM_BOX, {0.2, 0.3, 0.01, 0.01, 0.01, 0.01}, 6, 0, 0, 0, 0, 0, 0, 0},
        {"I", FEM_BEAM_I, {0.15, 0.3, 0.15, 0.15, 0.012, 0.012, 0.008}, 7, 0, 0, 0, 0, 0, 0, 0},
    };
    test_plan(8 + 6 + 15 + 4);
    plate(0);
    plate(1);
    cylinder(0);
    cylinder(1);
    for (int k = 0; k < 5; k++) beam(&beams[k]);
    roof(0);
    roof(1);
    return test_summary();
}
