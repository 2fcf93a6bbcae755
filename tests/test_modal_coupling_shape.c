/* The predict / commit coupling of fem_modal_dyn: an extra mass m_x on a spring k_x (with
 * a Rayleigh damper beta k_x) hung at one DOF of a chain of 8 masses, integrated by the
 * caller beside the modes of the chain alone, the spring force being the amplitude of a
 * coupling shape solved each step from trial_u, trial_v and the shape responses. Oracle:
 * the same system built monolithically (chain plus extra mass, 9 DOFs, Rayleigh damping on
 * the whole), by mode superposition on ALL its modes (dsygv) and by a dense direct
 * integration (LAPACK); Newmark and HHT-alpha; to 1e-10. */
#include "fem/integrators/fem_modal_dyn.h"
#include "modal_dyn_dense.h"
#include "testlib.h"
#include <stdio.h>

enum { N = 8, AT = 4, NSTEP = 600 };
static const double MX = 2, KX = 800, RA = 0.5, RB = 1e-4, H = 1e-3;

static double s_at(double t) { return sin(2 * DD_PI * 5 * t); }          /* chain load amplitude */
static double fx_at(double t) { return 30 * (1 - cos(2 * DD_PI * 3 * t)); } /* force on the extra mass */

/* The monolithic model: the chain's free DOFs, then the extra mass. */
static dd_model augmented(const dd_model *c)
{
    int n = N + 1;
    dd_model a = { n, 0, dd_zeros((size_t)n * n), dd_zeros((size_t)n * n), NULL, NULL, NULL, NULL };
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) { a.K[i + n * j] = c->K[i + N * j]; a.M[i + n * j] = c->M[i + N * j]; }
    a.K[AT + n * AT] += KX; a.K[N + n * N] = KX; a.K[AT + n * N] = a.K[N + n * AT] = -KX;
    a.M[N + n * N] = MX;
    return a;
}

/* The extra mass's own Newmark / HHT state, advanced by the caller. */
typedef struct sdof { double x, v, a, F, fx; } sdof;

/* One coupled step: predict the chain, solve the extra mass and the spring-damper force F
 * together (F = k_x (x - u) + c_s (v_x - v_u), u = u* + R F, v_u = v* + R_v F), commit F. */
static int coupled_step(fem_modal_dyn *d, sdof *e, double al, double t1, fh_error *err)
{
    double be = (1 - al) * (1 - al) / 4, ga = 0.5 - al, a0 = 1 / (be * H * H), a1 = ga / (be * H), a2 = 1 / (be * H);
    double a3 = 1 / (2 * be) - 1, a4 = 1 - ga / be, a5 = H * (1 - ga / (2 * be)), cs = RB * KX, s1 = s_at(t1), fx1 = fx_at(t1);
    int rc = fem_modal_dyn_predict(d, &s1, NULL, NULL, NULL, err);
    if (rc) return rc;
    double us = fem_modal_dyn_trial_u(d, 0), vs = fem_modal_dyn_trial_v(d, 0);
    double R = fem_modal_dyn_shape_response(d, 0, 0), Rv = fem_modal_dyn_shape_response_v(d, 0, 0);
    double cax = -a0 * e->x - a2 * e->v - a3 * e->a, cvx = -a1 * e->x + a4 * e->v + a5 * e->a;
    double D = 1 + KX * R + cs * Rv, p = (KX + cs * a1) / D, r0 = (-KX * us + cs * (cvx - vs)) / D;
    double x1 = ((1 + al) * fx1 - al * e->fx + al * (RA * MX * e->v + e->F) - MX * cax - (1 + al) * (RA * MX * cvx + r0)) /
                (MX * a0 + (1 + al) * (RA * MX * a1 + p));
    double F1 = p * x1 + r0;
    rc = fem_modal_dyn_commit(d, &F1, err);
    e->a = a0 * x1 + cax; e->v = a1 * x1 + cvx; e->x = x1; e->F = F1; e->fx = fx1;
    return rc;
}

static void compare(double al)
{
    dd_model c = dd_chain(N), a = augmented(&c);
    fem_csc *K = dd_csc(N, c.K), *M = dd_csc(N, c.M), *Ka = dd_csc(N + 1, a.K), *Ma = dd_csc(N + 1, a.M);
    fem_modes *md = dd_modes(N, c.K, c.M, N), *mda = dd_modes(N + 1, a.K, a.M, N + 1);
    fem_factor *F = NULL, *Fa = NULL;
    fh_error err = { 0 };
    int rc = fem_factor_new(K, NULL, 0, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) rc = fem_factor_new(Ka, NULL, 0, FEM_FACTOR_LLT, &Fa, NULL, &err);
    double b[N] = { 0 }, ba[N + 1] = { 0 }, ex[N + 1] = { 0 }, eat[N] = { 0 };
    b[2] = ba[2] = 50;
    ex[N] = 1;
    eat[AT] = 1;
    int oc = AT, om[2] = { AT, N };
    fem_modal_dyn_opts o = { .dt = H, .hht_alpha = al, .rayleigh_alpha = RA, .rayleigh_beta = RB, .static_correction = 1 };
    fem_modal_dyn *dc = NULL, *dm = NULL;
    if (!rc) rc = fem_modal_dyn_new(K, M, md, F, NULL, &o, &dc, &err);
    if (!rc && (fem_modal_dyn_add_load(dc, b, &err) < 0 || fem_modal_dyn_add_shape(dc, eat, &err) < 0)) rc = 1;
    if (!rc) rc = fem_modal_dyn_set_outputs(dc, 1, &oc, &err);
    if (!rc) rc = fem_modal_dyn_new(Ka, Ma, mda, Fa, NULL, &o, &dm, &err);
    if (!rc && (fem_modal_dyn_add_load(dm, ba, &err) < 0 || fem_modal_dyn_add_load(dm, ex, &err) < 0)) rc = 1;
    if (!rc) rc = fem_modal_dyn_set_outputs(dm, 2, om, &err);
    double s0[2] = { 0, 0 };
    if (!rc) rc = fem_modal_dyn_init(dc, 0, s0, NULL, NULL, NULL, NULL, &err);
    if (!rc) rc = fem_modal_dyn_init(dm, 0, s0, NULL, NULL, NULL, NULL, &err);
    dd_newmark *dn = dd_newmark_new(&a, H, al, RA, RB, NULL);
    dd_newmark_init(dn, NULL, NULL, NULL, NULL, NULL, NULL, NULL);
    sdof e = { 0 };
    double emod = 0, edir = 0, emono = 0, mx = 0, f[N + 1];
    for (int st = 1; !rc && st <= NSTEP; st++) {
        double t = st * H, sm[2] = { s_at(t), fx_at(t) }, u, um[2];
        rc = coupled_step(dc, &e, al, t, &err);
        if (!rc) rc = fem_modal_dyn_step(dm, sm, NULL, NULL, NULL, &err);
        for (int i = 0; i <= N; i++) f[i] = ba[i] * sm[0] + ex[i] * sm[1];
        dd_newmark_step(dn, f, NULL, NULL, NULL);
        fem_modal_dyn_output(dc, 0, &u, NULL, NULL);
        fem_modal_dyn_output(dm, 0, um, NULL, NULL);
        fem_modal_dyn_output(dm, 1, um + 1, NULL, NULL);
        double got[2] = { u, e.x };
        for (int q = 0; q < 2; q++) {
            int i = om[q];
            emod = fmax(emod, fabs(got[q] - um[q]));
            edir = fmax(edir, fabs(got[q] - dn->u[i]));
            emono = fmax(emono, fabs(um[q] - dn->u[i]));
            mx = fmax(mx, fabs(dn->u[i]));
        }
    }
    if (rc) printf("  error: %s\n", err.msg);
    char name[200];
    const char *sch = al ? "HHT" : "Newmark";
    snprintf(name, sizeof name, "%s: mass-spring on a coupling shape == monolithic modal (all modes) at the DOF and the mass, to 1e-10", sch);
    test_check(!rc && mx > 0 && emod <= 1e-10 * mx, name, "max diff %.3g of %.3g", emod, mx);
    snprintf(name, sizeof name, "%s: mass-spring on a coupling shape == monolithic dense direct, to 1e-10", sch);
    test_check(!rc && mx > 0 && edir <= 1e-10 * mx, name, "max diff %.3g of %.3g", edir, mx);
    snprintf(name, sizeof name, "%s: monolithic modal == monolithic dense direct, to 1e-10", sch);
    test_check(!rc && mx > 0 && emono <= 1e-10 * mx, name, "max diff %.3g of %.3g", emono, mx);
    fem_modal_dyn_free(dc); fem_modal_dyn_free(dm); dd_newmark_free(dn);
    fem_factor_free(F); fem_factor_free(Fa); fem_modes_free(md); fem_modes_free(mda);
    fem_csc_free(K); fem_csc_free(M); fem_csc_free(Ka); fem_csc_free(Ma);
    dd_model_free(&c); dd_model_free(&a);
}

int main(void)
{
    test_plan(6);
    compare(0);
    compare(-0.1);
    return test_summary();
}
