/* B31 cantilevers through assembly and the static driver: RECT and PIPE sections, a tip
 * force along n1 and along n2 (bending about both section axes) and a tip torque, on an
 * axis-aligned and on an inclined beam. Oracles are Timoshenko beam theory,
 * tip deflection P L^3/(3 E I) + P L/(kappa G A), tip rotation P L^2/(2 E I), twist
 * T L/(G J), with section properties written here from textbook expressions (the
 * rectangle's torsion constant from the exact series of Saint-Venant, Cowper's shear
 * factors), never from the program's own section code. Tolerance 0.5 %. On the
 * axis-aligned beams also a prescribed tip displacement delta (a *BOUNDARY value): the
 * force it takes is delta / (L^3/(3EI) + L/(kappa G A)). */
#include "testlib.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_model.h"
#include "fem/fem_static.h"
#include "util/fh_math.h"
#include <string.h>

static const double E = 2.1e11, NU = 0.3;
static fh_error err;

typedef struct textbook { double A, I_n1, I_n2, J, kappa; } textbook;

/* Rectangle a (along n1) x b (along n2). Bending about n1 uses b^3. */
static textbook rect_props(double a, double b)
{
    textbook t;
    t.A = a * b;
    t.I_n1 = a * b * b * b / 12.0;
    t.I_n2 = b * a * a * a / 12.0;
    double lo = a < b ? a : b, hi = a < b ? b : a, sum = 0;
    for (int n = 1; n < 200; n += 2) sum += tanh(n * FH_PI * hi / (2 * lo)) / pow(n, 5);
    t.J = hi * lo * lo * lo / 3.0 * (1.0 - 192.0 / pow(FH_PI, 5) * (lo / hi) * sum);
    t.kappa = 10.0 * (1 + NU) / (12.0 + 11.0 * NU);          /* Cowper 1966, rectangle */
    return t;
}

/* Pipe of outer radius ro and wall t. */
static textbook pipe_props(double ro, double t)
{
    textbook p;
    double ri = ro - t, m = ri / ro;
    p.A = FH_PI * (ro * ro - ri * ri);
    p.I_n1 = p.I_n2 = FH_PI / 4.0 * (pow(ro, 4) - pow(ri, 4));
    p.J = FH_PI / 2.0 * (pow(ro, 4) - pow(ri, 4));
    double q = (1 + m * m) * (1 + m * m);                     /* Cowper 1966, hollow circle */
    p.kappa = 6.0 * (1 + NU) * q / ((7.0 + 6.0 * NU) * q + (20.0 + 12.0 * NU) * m * m);
    return p;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Builds a cantilever of nel B31 along unit axis t from the origin, clamped at node 1,
 * and runs three steps: force P along n1, force P along n2, torque T about t. */
static void cantilever(const char *tag, fem_beam_shape shape, const double *dims, int ndims,
                       textbook tb, const double t[3], const double n1[3], int prescribed)
{
    const double L = 1.0, P = 1000.0, T = 500.0, G = E / (2 * (1 + NU));
    const int nel = 4;
    fem_model *m = fem_model_new();
    fem_model_add_material(m, "STEEL", E, NU, 7850, &err);
    m->mat[0].has_elastic = 1;
    for (int i = 0; i <= nel; i++)
        fem_model_add_node(m, i + 1, t[0] * L * i / nel, t[1] * L * i / nel, t[2] * L * i / nel, &err);
    int set = fem_model_add_set(m, "BEAM", 1, &err);
    for (int i = 0; i < nel; i++) {
        int nodes[2] = { i + 1, i + 2 };
        fem_set_add(&m->set[set], fem_model_add_element(m, i + 1, FEM_EL_B31, nodes, 2, &err));
    }
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_BEAM; s.elset = set; s.material = 0; s.shape = shape; s.ndims = ndims;
    memcpy(s.dims, dims, sizeof(double) * (size_t)ndims);
    memcpy(s.n1, n1, sizeof s.n1);
    if (fem_beam_section_props(shape, dims, ndims, NU, &s.props, &err)) {
        test_check(0, tag, "section: %s", err.msg);
        fem_model_free(m);
        return;
    }
    fem_model_add_section(m, &s, &err);
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    double n2[3];
    cross(t, n1, n2);
    const double *dir[3] = { n1, n2, t };
    const char *name[3] = { "force_n1", "force_n2", "torque" };
    for (int c = 0; c < 3; c++) {
        int st = fem_model_add_step(m, name[c], FEM_STEP_STATIC);
        for (int k = 0; k < 3; k++) fem_step_add_cload(&m->step[st], nel, (c == 2 ? 4 : 1) + k, (c == 2 ? T : P) * dir[c][k]);
    }
    const double delta = 2e-4;   /* along n2 = +y for the axis-aligned beams */
    if (prescribed) {
        int st = fem_model_add_step(m, "prescribed", FEM_STEP_STATIC);
        fem_step_add_bc(&m->step[st], nel, 2, 2, delta);
    }
    fem_static_run *run = NULL;
    int rc = fem_static_solve(m, NULL, &run, &err);
    char label[128];
    snprintf(label, sizeof label, "b31_%s_solves", tag);
    test_check(rc == 0, label, "%s", rc ? err.msg : "");
    if (rc) { fem_model_free(m); return; }
    for (int c = 0; c < 3; c++) {
        const double *u = &run->res[c].u[6 * nel], *r = &run->res[c].u[6 * nel + 3];
        const double *d = dir[c];
        if (c < 2) {
            /* force along n1 bends about n2 (I22); along n2 bends about n1 (I11) */
            double I = c == 0 ? tb.I_n2 : tb.I_n1;
            double want = P * L * L * L / (3 * E * I) + P * L / (tb.kappa * G * tb.A);
            snprintf(label, sizeof label, "b31_%s_%s_tip_deflection_timoshenko", tag, name[c]);
            test_close(label, u[0] * d[0] + u[1] * d[1] + u[2] * d[2], want, 5e-3);
            /* rotation about the axis t x d: P L^2 / (2 E I) */
            double ax[3];
            cross(t, d, ax);
            snprintf(label, sizeof label, "b31_%s_%s_tip_rotation", tag, name[c]);
            test_close(label, r[0] * ax[0] + r[1] * ax[1] + r[2] * ax[2], P * L * L / (2 * E * I), 5e-3);
        } else {
            snprintf(label, sizeof label, "b31_%s_torsion_twist", tag);
            test_close(label, r[0] * t[0] + r[1] * t[1] + r[2] * t[2], T * L / (G * tb.J), 5e-3);
        }
        double worst = 0, scale = c == 2 ? T : P * L;
        for (int k = 0; k < 6; k++) worst = fmax(worst, fabs(run->res[c].reaction_sum[k] + run->res[c].applied_sum[k]));
        snprintf(label, sizeof label, "b31_%s_%s_reactions_balance", tag, name[c]);
        test_check(worst < 1e-8 * scale, label, "max |R + A| = %g", worst);
    }
    if (prescribed) {
        const fem_static_result *r = &run->res[3];
        double P_want = delta / (L * L * L / (3 * E * tb.I_n1) + L / (tb.kappa * G * tb.A));
        snprintf(label, sizeof label, "b31_%s_prescribed_tip_displacement_force", tag);
        test_close(label, r->r[6 * nel + 1], P_want, 5e-3);
        snprintf(label, sizeof label, "b31_%s_prescribed_value_kept", tag);
        test_close(label, r->u[6 * nel + 1], delta, 1e-15);
        snprintf(label, sizeof label, "b31_%s_prescribed_reactions_cancel", tag);
        test_check(fabs(r->reaction_sum[1]) < 1e-8 * P_want && r->reused_factor == 0, label,
                   "sum Fy %g, reused %d", r->reaction_sum[1], r->reused_factor);
    }
    fem_static_run_free(run);
    fem_model_free(m);
}

int main(void)
{
    test_plan(33);   /* 12 per cantilever with a prescribed step (rect, pipe), 9 for the inclined one */
    const double x[3] = { 1, 0, 0 }, n1x[3] = { 0, 0, -1 };
    const double rect[2] = { 0.1, 0.2 }, pipe[2] = { 0.1, 0.01 };
    cantilever("rect", FEM_BEAM_RECT, rect, 2, rect_props(0.1, 0.2), x, n1x, 1);
    cantilever("pipe", FEM_BEAM_PIPE, pipe, 2, pipe_props(0.1, 0.01), x, n1x, 1);
    /* inclined: axis (1,2,2)/3 with n1 (2,1,-2)/3 exactly perpendicular */
    const double t[3] = { 1 / 3.0, 2 / 3.0, 2 / 3.0 }, n1[3] = { 2 / 3.0, 1 / 3.0, -2 / 3.0 };
    cantilever("rect_inclined", FEM_BEAM_RECT, rect, 2, rect_props(0.1, 0.2), t, n1, 0);
    return test_summary();
}
