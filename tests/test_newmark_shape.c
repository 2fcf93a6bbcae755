/* The two-way coupling protocol of fem_newmark (add_shape, predict, the caller's equation,
 * commit) against one monolithic model: a B31 cantilever (20 elements, x-z bending) carries
 * at its tip a second mass m2 on a spring k2 (SPRING2, uz to uz), under a harmonic force at
 * mid-span and a constant weight P0 on m2, from static equilibrium, with Rayleigh damping.
 *  - monolithic: beam + spring + mass in one fem_model, one fem_newmark;
 *  - split: the beam alone, the spring force F as the amplitude of the shape b = e_tip; m2
 *    integrated by the test with the same scheme (Newmark relations, HHT weighting of the
 *    spring and damping forces), and the step's linear 2 x 2 equations for (x2, F) solved
 *    exactly from u_tip = u* + s F, v_tip = v* + a1 s F (s = fem_newmark_shape_response).
 * The tip and m2 histories agree to 1e-9 of their largest values over 2000 steps, for
 * Newmark and for HHT-alpha -0.1 (whose alpha-weighted terms take the previous step's
 * amplitude, and the start's from fem_newmark_set_amplitudes). That the comparison can
 * fail: under HHT, the same split run without telling the integrator the start's amplitude
 * F0 must part from the monolithic history by more than 1e-6. */
#include "testlib.h"
#include "newmark_testlib.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_assembly.h"
#include "fem/integrators/fem_newmark.h"
#include <stdlib.h>

static fh_error err;
static const double E = 2.1e11, NU = 0.3, RHO = 7850, L = 2.0, A_SIDE = 0.02, M2 = 1.5, K2 = 4.0e3;
static const double P = 20.0, P0 = -15.0;
enum { NEL = 20, XNODE = 100 };

static fem_model *model(int with_mass)
{
    fem_model *m = nt_cantilever(NEL, L, A_SIDE, E, NU, RHO, &err);
    if (!m) return NULL;
    if (with_mass) {
        fem_model_add_node(m, XNODE, L, 0, -0.5, &err);
        nt_spring2(m, 1000, NEL + 1, XNODE, 3, 3, K2, &err);
        nt_mass(m, 1001, XNODE, M2, &err);
        fem_model_add_bc(m, fem_model_node_index(m, XNODE), 1, 2, 0.0);
    }
    return m;
}

typedef struct hist { double *tip, *x2; } hist;

/* Static equilibrium of the monolithic model under the weight P0 on m2. */
static int static_start(const fem_system *s, int xeq, double *u0, fh_error *e)
{
    fem_factor *F = NULL;
    memset(u0, 0, sizeof(double) * (size_t)s->neq);
    u0[xeq] = P0;
    int rc = fem_factor_new(s->K, NULL, 0, FEM_FACTOR_LLT, &F, NULL, e);
    if (!rc) rc = fem_factor_solve(F, u0, u0, 1, e);
    fem_factor_free(F);
    return rc;
}

static int monolithic(const fem_newmark_opts *o, int nstep, double W, hist *h, double *u_start)
{
    fem_model *m = model(1);
    fem_system *s = NULL;
    fem_newmark *nm = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = m ? fem_system_new(m, NULL, &ao, &s, &err) : 1;
    int tip = rc ? 0 : s->eq_of_dof[6 * NEL + 2], mid = rc ? 0 : s->eq_of_dof[6 * (NEL / 2) + 2];
    int xeq = rc ? 0 : s->eq_of_dof[6 * fem_model_node_index(m, XNODE) + 2];
    double *f = rc ? NULL : calloc((size_t)s->neq, sizeof *f), *u0 = rc ? NULL : calloc((size_t)s->neq, sizeof *u0);
    if (!rc) rc = static_start(s, xeq, u0, &err);
    if (!rc) rc = fem_newmark_new(s->K, s->M, NULL, o, &nm, &err);
    if (!rc) { f[xeq] = P0; rc = fem_newmark_init(nm, 0, u0, NULL, NULL, f, NULL, NULL, NULL, &err); }
    if (!rc) { u_start[0] = u0[tip]; u_start[1] = u0[xeq]; }
    for (int n = 1; n <= nstep && !rc; n++) {
        f[mid] = P * sin(W * n * o->dt);
        rc = fem_newmark_step(nm, f, NULL, NULL, NULL, &err);
        h->tip[n] = fem_newmark_u(nm)[tip];
        h->x2[n] = fem_newmark_u(nm)[xeq];
    }
    free(f); free(u0);
    fem_newmark_free(nm); fem_system_free(s); fem_model_free(m);
    return rc;
}

/* The beam alone; m2 and the spring force by the predict / commit protocol. */
static int split(const fem_newmark_opts *o, int nstep, double W, hist *h, const double *u_start, int tell_start)
{
    fem_model *m = model(0);
    fem_system *s = NULL;
    fem_newmark *nm = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = m ? fem_system_new(m, NULL, &ao, &s, &err) : 1;
    int tip = rc ? 0 : s->eq_of_dof[6 * NEL + 2], mid = rc ? 0 : s->eq_of_dof[6 * (NEL / 2) + 2];
    double *f = rc ? NULL : calloc((size_t)s->neq, sizeof *f), *u0 = rc ? NULL : calloc((size_t)s->neq, sizeof *u0);
    fem_factor *FK = NULL;
    if (!rc) rc = fem_newmark_new(s->K, s->M, NULL, o, &nm, &err);
    int k = -1;
    if (!rc) { f[tip] = 1.0; k = fem_newmark_add_shape(nm, f, &err); f[tip] = 0; if (k < 0) rc = 1; }
    /* the beam's static state under the spring's pull F0 = k2 (x2 - u_tip) at the tip */
    double F = (u_start[1] - u_start[0]) * K2, x2 = u_start[1], v2 = 0, a2 = 0;
    if (!rc) rc = fem_factor_new(s->K, NULL, 0, FEM_FACTOR_LLT, &FK, NULL, &err);
    if (!rc) { u0[tip] = F; rc = fem_factor_solve(FK, u0, u0, 1, &err); }
    if (!rc) rc = fem_newmark_init(nm, 0, u0, NULL, NULL, NULL, NULL, NULL, NULL, &err);
    if (!rc && tell_start) rc = fem_newmark_set_amplitudes(nm, &F, &err);
    double al = o->hht_alpha, be = (1 - al) * (1 - al) / 4, ga = 0.5 - al, dt = o->dt;
    double a0 = 1 / (be * dt * dt), a1 = ga / (be * dt), ar = o->rayleigh_alpha, br = o->rayleigh_beta;
    for (int n = 1; n <= nstep && !rc; n++) {
        f[mid] = P * sin(W * n * dt);
        rc = fem_newmark_predict(nm, f, NULL, NULL, NULL, &err);
        if (rc) break;
        double us = fem_newmark_trial(nm)[tip], vs = fem_newmark_trial_v(nm, tip), sr = fem_newmark_shape_response(nm, k, tip);
        double A2 = a0 * x2 + a0 * dt * v2 + (1 / (2 * be) - 1) * a2;
        double V2 = a1 * x2 - (1 - ga / be) * v2 - dt * (1 - ga / (2 * be)) * a2;
        /* spring: F' (1 + k2 s + br k2 a1 s) - x2' k2 (1 + br a1) = -k2 u* - br k2 (V2 + v*)
           mass:   F' (1 + al) + x2' m2 (a0 + (1 + al) ar a1) = m2 A2 + (1 + al) ar m2 V2 + al (ar m2 v2 + F) + P0 */
        double c11 = 1 + K2 * sr + br * K2 * a1 * sr, c12 = -K2 * (1 + br * a1), r1 = -K2 * us - br * K2 * (V2 + vs);
        double c21 = 1 + al, c22 = M2 * (a0 + (1 + al) * ar * a1);
        double r2 = M2 * A2 + (1 + al) * ar * M2 * V2 + al * (ar * M2 * v2 + F) + P0;
        double det = c11 * c22 - c12 * c21;
        double Fn = (r1 * c22 - c12 * r2) / det, xn = (c11 * r2 - c21 * r1) / det;
        rc = fem_newmark_commit(nm, &Fn, &err);
        F = Fn;
        double an = a0 * xn - A2, vn = a1 * xn - V2;
        x2 = xn; v2 = vn; a2 = an;
        h->tip[n] = fem_newmark_u(nm)[tip];
        h->x2[n] = x2;
    }
    free(f); free(u0);
    fem_factor_free(FK);
    fem_newmark_free(nm); fem_system_free(s); fem_model_free(m);
    return rc;
}

static double worst_rel(const double *a, const double *b, int n)
{
    double d = 0, s = 0;
    for (int i = 1; i <= n; i++) {
        if (fabs(a[i] - b[i]) > d) d = fabs(a[i] - b[i]);
        if (fabs(a[i]) > s) s = fabs(a[i]);
    }
    return s > 0 ? d / s : d;
}

static void compare(const char *tag, double alpha)
{
    const int nstep = 2000;
    double w1 = 1.8751 * 1.8751 / (L * L) * sqrt(E * A_SIDE * A_SIDE / 12 / RHO), W = 1.7 * w1;
    fem_newmark_opts o = { .dt = 2 * NT_PI / W / 80, .hht_alpha = alpha, .rayleigh_alpha = 0.3, .rayleigh_beta = 2e-4 };
    hist hm = { calloc(nstep + 1, sizeof(double)), calloc(nstep + 1, sizeof(double)) };
    hist hs = { calloc(nstep + 1, sizeof(double)), calloc(nstep + 1, sizeof(double)) };
    double u_start[2] = { 0, 0 };
    int rc = monolithic(&o, nstep, W, &hm, u_start);
    if (!rc) rc = split(&o, nstep, W, &hs, u_start, 1);
    char name[96];
    snprintf(name, sizeof name, "shape_%s_runs", tag);
    test_check(rc == 0, name, "%s", rc ? err.msg : "");
    double et = rc ? NAN : worst_rel(hm.tip, hs.tip, nstep), ex = rc ? NAN : worst_rel(hm.x2, hs.x2, nstep);
    snprintf(name, sizeof name, "shape_%s_tip_history_matches_monolithic", tag);
    test_check(!rc && et < 1e-9, name, "worst |difference| / max |u_tip| = %.3g", et);
    snprintf(name, sizeof name, "shape_%s_mass_history_matches_monolithic", tag);
    test_check(!rc && ex < 1e-9, name, "worst |difference| / max |x2| = %.3g", ex);
    if (alpha != 0 && !rc) {
        /* the same without the start's amplitude: must differ (the check can fail) */
        rc = split(&o, nstep, W, &hs, u_start, 0);
        double e0 = rc ? NAN : worst_rel(hm.tip, hs.tip, nstep);
        snprintf(name, sizeof name, "shape_%s_start_amplitude_matters", tag);
        test_check(!rc && e0 > 1e-6, name, "without it the tip differs by %.3g", e0);
    } else if (alpha != 0) {
        test_check(0, "shape_start_amplitude_matters", "not run");
    }
    free(hm.tip); free(hm.x2); free(hs.tip); free(hs.x2);
}

int main(void)
{
    test_plan(3 + 4);
    compare("newmark", 0.0);
    compare("hht", -0.1);
    return test_summary();
}
