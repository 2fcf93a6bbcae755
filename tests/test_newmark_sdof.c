/* fem_newmark on a single mass-spring, against closed forms:
 *  - a harmonic force F0 sin(W t) on a damped oscillator (mass-proportional Rayleigh
 *    damping c = ar m): steady-state amplitude F0 / |k - m W^2 + i W c| and phase lag
 *    arg(k - m W^2 + i W c), within 0.5 % (amplitude) and 0.005 rad (phase), fitted over
 *    whole periods after the transient has died (zeta = 5 %, 100 steps a period: Newmark's
 *    frequency warp (W dt)^2/12 = 3e-4 is far inside the tolerance);
 *  - a harmonic base motion Y sin(W t) of the spring's far end, as enforced motion through
 *    fem_coupling, with stiffness-proportional damping (c = br k on the relative velocity):
 *    transmissibility |k + i W c| / |k - m W^2 + i W c|, same tolerances; the base's velocity
 *    and acceleration, left to the integrator (differentiated from the u_p samples), match
 *    Y W cos, -Y W^2 sin to 1e-3 and 5e-3 (the formula's error 11/12 (W dt)^2 = 3.6e-3);
 *    and the reaction at the base balances the inertia at every step (r_p + f = m a, the
 *    base carrying no mass), to round-off;
 *  - free vibration without damping: the energy 1/2 m v^2 + 1/2 k u^2 is conserved to 1e-6
 *    over 1000 steps, and u_n = cos(n theta) with Newmark's closed form theta = 2 atan(w dt/2)
 *    (average acceleration = trapezoidal rule), to 1e-9;
 *  - the error against cos(w t) over ten periods falls by 4 (3.8 .. 4.2) on halving dt;
 *  - HHT-alpha: spectral radius at w dt = 1000 equal to (1 + alpha)/(1 - alpha) (Hilber,
 *    Hughes & Taylor 1977) within 0.1 % for alpha = -0.05, -0.1, -1/3, and 1 for Newmark
 *    (eigenvalues of the black-box step's 3 x 3 amplification matrix by LAPACK dgeev), while
 *    at w dt = 0.1 it stays within 1e-5 of 1 (low modes nearly undamped);
 *  - a halving of dt mid-run keeps to that closed form, segment by segment;
 *  - bad input (a free DOF or one named twice as prescribed, dt <= 0, alpha < -1/3) is
 *    FH_EXIT_BADINPUT. */
#include "testlib.h"
#include "newmark_testlib.h"
#include "fem/fem_assembly.h"
#include "fem/fem_coupling.h"
#include "fem/integrators/fem_newmark.h"
#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>

static fh_error err;
static const double MASS = 2.0, WN = 2 * NT_PI;   /* natural frequency 1 Hz */

/* Mass at node 2 (uz only), SPRING2 (uz) to node 1 whose uz is the one prescribed coordinate. */
static fem_model *sdof_model(void)
{
    fem_model *m = fem_model_new();
    fem_model_add_node(m, 1, 0, 0, 0, &err);
    fem_model_add_node(m, 2, 1, 0, 0, &err);
    nt_spring2(m, 1, 1, 2, 3, 3, MASS * WN * WN, &err);
    nt_mass(m, 2, 2, MASS, &err);
    fem_model_add_bc(m, 0, 3, 3, 0.0);
    fem_model_add_bc(m, 1, 1, 2, 0.0);
    return m;
}

typedef struct sdof { fem_model *m; fem_system *s; fem_coupling *cp; } sdof;

static int sdof_new(sdof *d)
{
    memset(d, 0, sizeof *d);
    d->m = sdof_model();
    fem_assembly_opts ao = { .want_mass = 1 };
    int base = 2;   /* node index 0, uz */
    int rc = fem_system_new(d->m, NULL, &ao, &d->s, &err);
    if (!rc) rc = fem_coupling_new(d->m, d->s, 1, &base, &ao, &d->cp, &err);
    if (!rc && d->s->neq != 1) rc = fh_fail(&err, 1, "expected one equation, got %d", d->s->neq);
    return rc;
}

static void sdof_free(sdof *d)
{
    fem_coupling_free(d->cp); fem_system_free(d->s); fem_model_free(d->m);
}

/* Forced (base = 0) or base-excited steady state; returns 0 and the fitted R, phi. */
static int steady(int base, double W, fem_newmark_opts *o, double *R, double *phi, double *worst_balance,
                  double *worst_vp, double *worst_ap)
{
    sdof d;
    fem_newmark *nm = NULL;
    int rc = sdof_new(&d);
    double Y = 0.01, F0 = 10.0, T = 2 * NT_PI / W;
    o->dt = T / 100;
    if (!rc) rc = fem_newmark_new(d.s->K, d.s->M, d.cp, o, &nm, &err);
    double vp0 = base ? Y * W : 0.0;
    if (!rc) rc = fem_newmark_init(nm, 0.0, NULL, NULL, NULL, NULL, NULL, &vp0, NULL, &err);
    int nper = 120, nfit = 10;
    nt_fit fit = { 0 };
    *worst_balance = *worst_vp = *worst_ap = 0;
    for (int n = 1; n <= 100 * nper && !rc; n++) {
        double t = n * o->dt, f = base ? 0.0 : F0 * sin(W * t), up = base ? Y * sin(W * t) : 0.0, r;
        rc = fem_newmark_step(nm, &f, &up, NULL, NULL, &err);
        if (!rc) rc = fem_newmark_reactions(nm, &r, &err);
        if (rc) break;
        /* 1^T (M a + C v + K u) = 1^T (f + r): K and the br K part of C give a translation no
           force, the ar M part gives ar m v. */
        double a = fem_newmark_a(nm)[0], v = fem_newmark_v(nm)[0];
        double bal = fabs(r + f - MASS * a - o->rayleigh_alpha * MASS * v) / (MASS * WN * WN * (base ? Y : F0 / (MASS * WN * WN)));
        if (bal > *worst_balance) *worst_balance = bal;
        if (base) {
            double ev = fabs(fem_newmark_vp(nm)[0] - Y * W * cos(W * t)) / (Y * W);
            double ea = fabs(fem_newmark_ap(nm)[0] + Y * W * W * sin(W * t)) / (Y * W * W);
            if (ev > *worst_vp) *worst_vp = ev;
            if (ea > *worst_ap) *worst_ap = ea;
        }
        if (n > 100 * (nper - nfit)) nt_fit_add(&fit, W, t, fem_newmark_u(nm)[0]);
    }
    if (!rc) nt_fit_get(&fit, R, phi);
    fem_newmark_free(nm);
    sdof_free(&d);
    return rc;
}

static void test_harmonic_force(void)
{
    double W = 1.5 * WN, zeta = 0.05, ar = 2 * zeta * WN, k = MASS * WN * WN, F0 = 10.0, R, phi, bal, ev, ea;
    fem_newmark_opts o = { .rayleigh_alpha = ar };
    int rc = steady(0, W, &o, &R, &phi, &bal, &ev, &ea);
    test_check(rc == 0, "sdof_force_runs", "%s", rc ? err.msg : "");
    double complex D = k - MASS * W * W + I * W * ar * MASS;
    test_close("sdof_force_steady_amplitude", rc ? NAN : R, F0 / cabs(D), 5e-3);
    test_check(!rc && fabs(nt_wrap(phi - carg(D))) < 5e-3, "sdof_force_steady_phase",
               "phase %.6f rad, want %.6f", phi, carg(D));
    test_check(!rc && bal < 1e-10, "sdof_force_reaction_balances_inertia", "worst |r + f - m a - ar m v| / k x %.3g", bal);
}

static void test_base_motion(void)
{
    double W = 1.4 * WN, zeta = 0.05, br = 2 * zeta / WN, k = MASS * WN * WN, Y = 0.01, R, phi, bal, ev, ea;
    fem_newmark_opts o = { .rayleigh_beta = br };
    int rc = steady(1, W, &o, &R, &phi, &bal, &ev, &ea);
    test_check(rc == 0, "sdof_base_runs", "%s", rc ? err.msg : "");
    double complex H = (k + I * W * br * k) / (k - MASS * W * W + I * W * br * k);
    test_close("sdof_base_steady_amplitude", rc ? NAN : R, Y * cabs(H), 5e-3);
    test_check(!rc && fabs(nt_wrap(phi + carg(H))) < 5e-3, "sdof_base_steady_phase",
               "phase %.6f rad, want %.6f", phi, -carg(H));
    test_check(!rc && ev < 1e-3 && ea < 5e-3, "sdof_base_velocity_acceleration_differentiated",
               "worst rel. error v_p %.3g, a_p %.3g", ev, ea);
    test_check(!rc && bal < 1e-10, "sdof_base_reaction_balances_inertia", "worst |r - m a| / k Y %.3g", bal);
}

/* Undamped free vibration u0 = 1 on the 1 x 1 system (k = w^2, m = 1); worst energy drift,
 * worst |u_n - cos(n theta)|, worst |u_n - cos(w t_n)| over nstep steps. */
static int free_vibration(double w, double dt, double alpha, int nstep, double *drift, double *err_theta,
                          double *err_exact, double *rho)
{
    fem_csc *K = nt_scalar(w * w), *M = nt_scalar(1.0);
    fem_newmark *nm = NULL;
    fem_newmark_opts o = { .dt = dt, .hht_alpha = alpha };
    int rc = fem_newmark_new(K, M, NULL, &o, &nm, &err);
    double u0 = 1.0, a0 = -w * w;
    if (!rc) rc = fem_newmark_init(nm, 0.0, &u0, NULL, &a0, NULL, NULL, NULL, NULL, &err);
    double theta = 2 * atan(w * dt / 2), E0 = 0.5 * w * w, e_half = 0;
    *drift = *err_theta = *err_exact = 0;
    for (int n = 1; n <= nstep && !rc; n++) {
        rc = fem_newmark_step(nm, NULL, NULL, NULL, NULL, &err);
        double u = fem_newmark_u(nm)[0], v = fem_newmark_v(nm)[0];
        double E = 0.5 * v * v + 0.5 * w * w * u * u;
        if (fabs(E - E0) / E0 > *drift) *drift = fabs(E - E0) / E0;
        if (fabs(u - cos(n * theta)) > *err_theta) *err_theta = fabs(u - cos(n * theta));
        if (fabs(u - cos(w * n * dt)) > *err_exact) *err_exact = fabs(u - cos(w * n * dt));
        if (n == nstep / 2) e_half = E;
        if (n == nstep && rho) *rho = pow(E / e_half, 1.0 / nstep);   /* E ~ rho^(2n) */
    }
    fem_newmark_free(nm);
    fem_csc_free(K); fem_csc_free(M);
    return rc;
}

static void test_free_vibration(void)
{
    double w = WN, T = 2 * NT_PI / w, drift = 0, eth = 0, eex = 0, e1 = 0, e2 = 0, dummy = 0;
    int rc = free_vibration(w, T / 20, 0.0, 1000, &drift, &eth, &eex, NULL);
    test_check(rc == 0 && drift < 1e-6, "sdof_energy_conserved_1000_steps", "worst relative drift %.3g", drift);
    test_check(rc == 0 && eth < 1e-9, "sdof_frequency_is_newmark_closed_form",
               "worst |u_n - cos(n 2 atan(w dt/2))| = %.3g", eth);
    rc = free_vibration(w, T / 40, 0.0, 400, &dummy, &dummy, &e1, NULL);
    if (!rc) rc = free_vibration(w, T / 80, 0.0, 800, &dummy, &dummy, &e2, NULL);
    test_check(rc == 0 && e1 / e2 > 3.8 && e1 / e2 < 4.2, "sdof_error_falls_as_dt_squared",
               "error over 10 periods %.4g at T/40, %.4g at T/80, ratio %.4f", e1, e2, e1 / e2);
}

/* Spectral radius of one step's amplification matrix, the integrator taken as a black box:
 * its columns are one unforced step from the unit states (u, v, a) = e_1, e_2, e_3; the
 * eigenvalues come from LAPACK's dgeev. */
static int spectral_radius(double Omega, double alpha, double *rho)
{
    fem_csc *K = nt_scalar(Omega * Omega), *M = nt_scalar(1.0);
    fem_newmark *nm = NULL;
    fem_newmark_opts o = { .dt = 1.0, .hht_alpha = alpha };
    double A[9], wr[3], wi[3];
    int rc = fem_newmark_new(K, M, NULL, &o, &nm, &err);
    for (int j = 0; j < 3 && !rc; j++) {
        double x[3] = { 0, 0, 0 };
        x[j] = 1;
        rc = fem_newmark_init(nm, 0.0, &x[0], &x[1], &x[2], NULL, NULL, NULL, NULL, &err);
        if (!rc) rc = fem_newmark_step(nm, NULL, NULL, NULL, NULL, &err);
        A[0 + 3 * j] = fem_newmark_u(nm)[0];
        A[1 + 3 * j] = fem_newmark_v(nm)[0];
        A[2 + 3 * j] = fem_newmark_a(nm)[0];
    }
    if (!rc && LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', 3, A, 3, wr, wi, NULL, 1, NULL, 1) != 0)
        rc = fh_fail(&err, 1, "dgeev failed");
    *rho = 0;
    for (int i = 0; i < 3 && !rc; i++) if (hypot(wr[i], wi[i]) > *rho) *rho = hypot(wr[i], wi[i]);
    fem_newmark_free(nm);
    fem_csc_free(K); fem_csc_free(M);
    return rc;
}

static void test_spectral_radius(void)
{
    double alphas[4] = { 0.0, -0.05, -0.1, -1.0 / 3.0 }, rho = 0;
    for (int i = 0; i < 4; i++) {
        double al = alphas[i], want = (1 + al) / (1 - al);
        int rc = spectral_radius(1e6, al, &rho);
        char name[96];
        snprintf(name, sizeof name, "hht_spectral_radius_alpha_%.3f", al);
        test_close(name, rc ? NAN : rho, want, al == 0 ? 1e-9 : 1e-3);
        if (al == 0) continue;
        rc = spectral_radius(0.1, al, &rho);
        snprintf(name, sizeof name, "hht_alpha_%.3f_low_modes_nearly_undamped", al);
        test_check(!rc && rho < 1 && 1 - rho < 1e-5, name, "1 - rho at w dt = 0.1: %.3g", 1 - rho);
    }
}

/* Halving dt mid-run (fem_newmark_set_dt): the trapezoidal rule turns the state (u, v/w) by
 * theta(dt) = 2 atan(w dt/2) a step whatever dt was before, so after N steps of dt and N of
 * dt/2 from u0 = 1, u = cos(N theta(dt) + N theta(dt/2)); a shape added before the change
 * must have its response recomputed: (1 + alpha) g = 1 / (k + 4 m / (dt/2)^2). */
static void test_set_dt(void)
{
    double w = WN, dt = 2 * NT_PI / w / 30, worst = 0;
    fem_csc *K = nt_scalar(w * w), *M = nt_scalar(1.0);
    fem_newmark *nm = NULL;
    fem_newmark_opts o = { .dt = dt };
    int rc = fem_newmark_new(K, M, NULL, &o, &nm, &err), N = 200;
    double u0 = 1.0, a0 = -w * w, b = 1.0;
    if (!rc && fem_newmark_add_shape(nm, &b, &err) < 0) rc = 1;
    if (!rc) rc = fem_newmark_init(nm, 0.0, &u0, NULL, &a0, NULL, NULL, NULL, NULL, &err);
    double th1 = 2 * atan(w * dt / 2), th2 = 2 * atan(w * dt / 4);
    for (int n = 1; n <= 2 * N && !rc; n++) {
        if (n == N + 1) rc = fem_newmark_set_dt(nm, dt / 2, &err);
        if (!rc) rc = fem_newmark_step(nm, NULL, NULL, NULL, NULL, &err);
        double want = cos(n <= N ? n * th1 : N * th1 + (n - N) * th2);
        if (!rc && fabs(fem_newmark_u(nm)[0] - want) > worst) worst = fabs(fem_newmark_u(nm)[0] - want);
    }
    double g_ratio = rc ? 0 : fem_newmark_shape_response(nm, 0, 0) * (w * w + 4 / (dt * dt / 4));
    double t_end = rc ? 0 : fem_newmark_time(nm);
    test_check(!rc && worst < 1e-9, "set_dt_halving_follows_newmark_closed_form", "worst |u_n - cos| = %.3g%s%s", worst,
               rc ? ": " : "", rc ? err.msg : "");
    test_check(!rc && fabs(g_ratio - 1) < 1e-12 && fabs(t_end - 1.5 * N * dt) < 1e-12,
               "set_dt_recomputes_shapes_and_time", "g K_eff(dt/2) = %.15g, t = %.15g", g_ratio, t_end);
    fem_newmark_free(nm);
    fem_csc_free(K); fem_csc_free(M);
}

/* Bad input comes back as FH_EXIT_BADINPUT with a message, not a crash. */
static void test_errors(void)
{
    sdof d;
    int rc = sdof_new(&d), mass_uz = 6 * 1 + 2, twice[2] = { 2, 2 };
    fem_coupling *cp = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int e1 = rc ? -1 : fem_coupling_new(d.m, d.s, 1, &mass_uz, &ao, &cp, &err);
    test_check(e1 == FH_EXIT_BADINPUT && !cp && strstr(err.msg, "not fixed"), "coupling_rejects_a_free_dof", "%s", err.msg);
    int e2 = rc ? -1 : fem_coupling_new(d.m, d.s, 2, twice, &ao, &cp, &err);
    test_check(e2 == FH_EXIT_BADINPUT && !cp && strstr(err.msg, "twice"), "coupling_rejects_a_dof_named_twice", "%s", err.msg);
    fem_newmark *nm = NULL;
    fem_newmark_opts bad_dt = { .dt = 0 }, bad_alpha = { .dt = 0.01, .hht_alpha = -0.5 };
    int e3 = rc ? -1 : fem_newmark_new(d.s->K, d.s->M, d.cp, &bad_dt, &nm, &err);
    int e4 = rc ? -1 : fem_newmark_new(d.s->K, d.s->M, d.cp, &bad_alpha, &nm, &err);
    test_check(e3 == FH_EXIT_BADINPUT && e4 == FH_EXIT_BADINPUT && !nm, "newmark_rejects_bad_dt_and_alpha",
               "%s", err.msg);
    sdof_free(&d);
}

int main(void)
{
    test_plan(4 + 5 + 3 + 4 + 3 + 2 + 3);
    test_harmonic_force();
    test_base_motion();
    test_free_vibration();
    test_spectral_radius();
    test_set_dt();
    test_errors();
    return test_summary();
}
