/* fem_newmark and fem_coupling on a B31 cantilever (L = 2 m, square 20 mm steel, L/a = 100,
 * 40 elements, bending in x-z only), against the continuous Euler-Bernoulli beam:
 *  - steady state at the tip under a harmonic tip force P sin(W t) and under a harmonic
 *    motion Y sin(W t) of the clamped end (enforced motion of uz there, the rotation held),
 *    W = 2.5 w1, between the first two modes, Rayleigh damping of 5 % at w1 and w2 so the
 *    transient dies. The closed form: with k^4 = rho A (W^2 - i W ar) / (E I (1 + i W br)),
 *    W(x) = c1 cos kx + c2 sin kx + c3 cosh kx + c4 sinh kx and the four end conditions
 *    (W(0) = 0 or Y, W'(0) = 0, W''(L) = 0, E I (1 + i W br) W'''(L) = -P or 0), solved by
 *    LAPACK zgesv. Amplitude within 0.5 %, phase within 0.005 rad; Newmark, HHT-alpha -0.05,
 *    and lumped mass for the base motion; the base's v_p, a_p given or left to the integrator;
 *  - the coupling blocks against rigid-body facts: K_full e_z = 0 on every row (free rows:
 *    K_ff e_f + K_fp e_p, prescribed rows: K_pf e_f + K_pp e_p) and e_z^T M_full e_z = rho A L;
 *  - every step of the base-motion runs: u_p is the prescribed motion exactly, and the
 *    total vertical force balances: r_z + f_z = e_z^T M_full (a + ar v) (K and br K give a
 *    rigid translation no force), to 1e-9 of the largest reaction; under HHT the same sum
 *    of its alpha-weighted equation (zbalance below says which);
 *  - undamped free vibration from a static tip deflection: 1/2 v^T M v + 1/2 u^T K u
 *    conserved to 1e-6 over 1000 steps. */
#include <complex.h>
#include "testlib.h"
#include "newmark_testlib.h"
#include "fem/elements/fem_element.h"
#include "fem/fem_assembly.h"
#include "fem/fem_coupling.h"
#include "fem/integrators/fem_newmark.h"
#include <lapacke.h>
#include <stdlib.h>

static fh_error err;
static const double E = 2.1e11, NU = 0.3, RHO = 7850, L = 2.0, A_SIDE = 0.02;
static const int NEL = 40;

typedef struct beam { fem_model *m; fem_system *s; fem_coupling *cp; int tip_eq; double ar; } beam;

static int beam_new(beam *b, int lumped)
{
    memset(b, 0, sizeof *b);
    fem_model *m = b->m = fem_model_new();
    fem_model_add_material(m, "STEEL", E, NU, RHO, &err);
    m->mat[0].has_elastic = 1; m->mat[0].has_density = 1;
    for (int i = 0; i <= NEL; i++) fem_model_add_node(m, i + 1, L * i / NEL, 0, 0, &err);
    int set = fem_model_add_set(m, "BEAM", 1, &err);
    for (int i = 0; i < NEL; i++) {
        int nodes[2] = { i + 1, i + 2 };
        fem_set_add(&m->set[set], fem_model_add_element(m, i + 1, FEM_EL_B31, nodes, 2, &err));
    }
    fem_section s;
    memset(&s, 0, sizeof s);
    double dims[2] = { A_SIDE, A_SIDE };
    s.kind = FEM_SEC_BEAM; s.elset = set; s.material = 0; s.shape = FEM_BEAM_RECT; s.ndims = 2;
    memcpy(s.dims, dims, sizeof dims);
    s.n1[2] = -1;
    int rc = fem_beam_section_props(FEM_BEAM_RECT, dims, 2, NU, &s.props, &err);
    if (rc) return rc;
    fem_model_add_section(m, &s, &err);
    for (int i = 0; i <= NEL; i++) {
        fem_model_add_bc(m, i, 1, 2, 0.0);
        fem_model_add_bc(m, i, 4, 4, 0.0);
        fem_model_add_bc(m, i, 6, 6, 0.0);
    }
    fem_model_add_bc(m, 0, 1, 6, 0.0);
    fem_assembly_opts ao = { .want_mass = 1, .lumped_mass = lumped };
    int pdof[2] = { 2, 4 };   /* node 1: uz (moved), ry (held) */
    rc = fem_system_new(m, NULL, &ao, &b->s, &err);
    if (!rc) rc = fem_coupling_new(m, b->s, 2, pdof, &ao, &b->cp, &err);
    if (!rc) b->tip_eq = b->s->eq_of_dof[6 * NEL + 2];
    return rc;
}

static void beam_free(beam *b)
{
    fem_coupling_free(b->cp); fem_system_free(b->s); fem_model_free(b->m);
}

static double EI(void) { return E * A_SIDE * A_SIDE * A_SIDE * A_SIDE / 12; }
static double RHOA(void) { return RHO * A_SIDE * A_SIDE; }
static double omega_n(double betaL) { return betaL * betaL / (L * L) * sqrt(EI() / RHOA()); }

/* The continuous beam's complex tip amplitude (u = Im(W(L) e^{iWt})). */
static int analytic_tip(int base, double W, double P, double Y, double ar, double br, double complex *tip)
{
    double complex k = cpow(RHOA() * (W * W - I * W * ar) / (EI() * (1 + I * W * br)), 0.25), kL = k * L;
    double complex s = csin(kL), c = ccos(kL), sh = csinh(kL), ch = ccosh(kL);
    /* rows: W(0), W'(0)/k, W''(L)/k^2, W'''(L)/k^3; columns c1..c4 (column-major) */
    lapack_complex_double A[16] = { 1, 0, -c, s, 0, 1, -s, -c, 1, 0, ch, sh, 0, 1, sh, ch };
    lapack_complex_double rhs[4] = { base ? Y : 0, 0, 0, base ? 0 : -P / (EI() * (1 + I * W * br) * k * k * k) };
    lapack_int ipiv[4];
    if (LAPACKE_zgesv(LAPACK_COL_MAJOR, 4, 1, A, 4, ipiv, rhs, 4)) return fh_fail(&err, 1, "zgesv failed");
    *tip = rhs[0] * c + rhs[1] * s + rhs[2] * ch + rhs[3] * sh;
    return 0;
}

/* e_z^T M_full x: the z rows of the free equations and of the prescribed coordinates;
 * *prow: the prescribed rows' share alone. */
static double z_inertia(const beam *b, const double *xf, const double *xp, double *work, double *prow)
{
    double sum = 0, yp[2] = { 0, 0 };
    fem_csc_symv(b->s->M, xf, work);
    fem_coupling_mfp(b->cp, 1.0, xp, work);
    for (int q = 0; q < b->s->neq; q++) if (b->s->dof_of_eq[q] % 6 == 2) sum += work[q];
    fem_coupling_mpf(b->cp, 1.0, xf, yp);
    *prow = 0;
    for (int j = 0; j < 2; j++) {
        for (int q = 0; q < 2; q++) yp[j] += b->cp->Mpp[j + 2 * q] * xp[q];
        if (b->cp->dof[j] % 6 == 2) *prow += yp[j];
    }
    return sum + *prow;
}

/* The vertical balance of HHT's equation summed over every z row (alpha = 0: Newmark's
 * instantaneous balance r_z + f_z = e_z^T M (a + ar v)), with r the instantaneous reactions:
 *   e_z^T M a' + ar ((1+al) e_z^T M v' - al e_z^T M v)
 *     = (1+al)(f' + r') - al (f + r) - al ((M a)_p' - (M a)_p)
 * (primes at t_{n+1}; (M a)_p the prescribed rows' inertia). Returns |lhs - rhs|. */
typedef struct zstate { double r, f, Ma, Mv, Map; } zstate;
static double zbalance(const beam *b, fem_newmark *nm, double f, double al, double *work, zstate *prev)
{
    zstate z = { 0, f, 0, 0, 0 };
    double dummy, r2[2];
    fem_newmark_reactions(nm, r2, NULL);
    z.r = r2[0];
    z.Ma = z_inertia(b, fem_newmark_a(nm), fem_newmark_ap(nm), work, &z.Map);
    z.Mv = z_inertia(b, fem_newmark_v(nm), fem_newmark_vp(nm), work, &dummy);
    double ar = b->ar;
    double lhs = z.Ma + ar * ((1 + al) * z.Mv - al * prev->Mv);
    double rhs = (1 + al) * (z.f + z.r) - al * (prev->f + prev->r) - al * (z.Map - prev->Map);
    *prev = z;
    return fabs(lhs - rhs);
}

typedef struct run_opts { int base, lumped, give_va; double hht; } run_opts;
typedef struct run_out { double R, phi, worst_balance, worst_up; } run_out;

static int steady(const run_opts *ro, double W, double P, double Y, run_out *out)
{
    beam b;
    fem_newmark *nm = NULL;
    double w1 = omega_n(1.8751040687), w2 = omega_n(4.6940911330), zeta = 0.05;
    fem_newmark_opts o = { .hht_alpha = ro->hht, .rayleigh_alpha = 2 * zeta * w1 * w2 / (w1 + w2),
                           .rayleigh_beta = 2 * zeta / (w1 + w2) };
    double T = 2 * NT_PI / W;
    o.dt = T / 100;
    int rc = beam_new(&b, ro->lumped), n = b.s ? b.s->neq : 0;
    if (!rc) rc = fem_newmark_new(b.s->K, b.s->M, b.cp, &o, &nm, &err);
    double up0[2] = { 0, 0 }, vp0[2] = { ro->base ? Y * W : 0, 0 };
    if (!rc) rc = fem_newmark_init(nm, 0.0, NULL, NULL, NULL, NULL, up0, vp0, NULL, &err);
    b.ar = o.rayleigh_alpha;
    zstate zprev = { 0 };
    double *f = calloc((size_t)n + 1, sizeof *f);
    double *work = calloc((size_t)n + 1, sizeof *work);
    if (!rc) zbalance(&b, nm, 0.0, o.hht_alpha, work, &zprev);
    int nper = (int)ceil(12.0 / (zeta * w1) / T), nfit = 10;
    nt_fit fit = { 0 };
    double worst_bal = 0, max_r = 0, worst_up = 0;
    for (int s = 1; s <= 100 * nper && !rc; s++) {
        double t = s * o.dt, up[2] = { ro->base ? Y * sin(W * t) : 0, 0 };
        double vp[2] = { ro->base ? Y * W * cos(W * t) : 0, 0 }, ap[2] = { ro->base ? -Y * W * W * sin(W * t) : 0, 0 };
        f[b.tip_eq] = ro->base ? 0 : P * sin(W * t);
        rc = fem_newmark_step(nm, f, up, ro->give_va ? vp : NULL, ro->give_va ? ap : NULL, &err);
        double r[2];
        if (!rc) rc = fem_newmark_reactions(nm, r, &err);
        if (rc) break;
        const double *upn = fem_newmark_up(nm);
        double d = fabs(upn[0] - up[0]) + fabs(upn[1]);
        if (d > worst_up) worst_up = d;
        double bal = zbalance(&b, nm, f[b.tip_eq], o.hht_alpha, work, &zprev);
        if (bal > worst_bal) worst_bal = bal;
        if (fabs(r[0]) > max_r) max_r = fabs(r[0]);
        if (s > 100 * (nper - nfit)) nt_fit_add(&fit, W, t, fem_newmark_u(nm)[b.tip_eq]);
    }
    if (!rc) nt_fit_get(&fit, &out->R, &out->phi);
    out->worst_balance = max_r > 0 ? worst_bal / max_r : worst_bal;
    out->worst_up = worst_up;
    free(f); free(work);
    fem_newmark_free(nm);
    beam_free(&b);
    return rc;
}

static void check_steady(const char *tag, const run_opts *ro)
{
    double w1 = omega_n(1.8751040687), w2 = omega_n(4.6940911330), W = 2.5 * w1, zeta = 0.05;
    double ar = 2 * zeta * w1 * w2 / (w1 + w2), br = 2 * zeta / (w1 + w2), P = 10.0, Y = 1e-3;
    run_out out = { 0 };
    double complex tip = 0;
    int rc = analytic_tip(ro->base, W, P, Y, ar, br, &tip);
    if (!rc) rc = steady(ro, W, P, Y, &out);
    char name[128];
    snprintf(name, sizeof name, "cantilever_%s_runs", tag);
    test_check(rc == 0, name, "%s", rc ? err.msg : "");
    snprintf(name, sizeof name, "cantilever_%s_tip_amplitude", tag);
    test_close(name, rc ? NAN : out.R, cabs(tip), 5e-3);
    snprintf(name, sizeof name, "cantilever_%s_tip_phase", tag);
    test_check(!rc && fabs(nt_wrap(out.phi + carg(tip))) < 5e-3, name, "phase lag %.6f rad, want %.6f",
               out.phi, -carg(tip));
    if (ro->base) {
        snprintf(name, sizeof name, "cantilever_%s_base_follows_prescribed_motion", tag);
        test_check(!rc && out.worst_up == 0.0, name, "worst |u_p - Y sin(W t)| = %.3g", out.worst_up);
        snprintf(name, sizeof name, "cantilever_%s_vertical_force_balance_every_step", tag);
        test_check(!rc && out.worst_balance < 1e-9, name,
                   "worst imbalance / max |r_z| = %.3g", out.worst_balance);
    }
}

/* K_full e_z = 0 row by row and e_z^T M_full e_z = rho A L, through the coupling blocks. */
static void test_rigid_body(void)
{
    beam b;
    int rc = beam_new(&b, 0), n = rc ? 0 : b.s->neq;
    double *ef = calloc((size_t)n + 1, sizeof *ef), *y = calloc((size_t)n + 1, sizeof *y), ep[2] = { 1, 0 };
    double worst = 0, kscale = rc ? 1 : fem_csc_max_diag(b.s->K), mass = 0;
    for (int q = 0; q < n; q++) ef[q] = b.s->dof_of_eq[q] % 6 == 2;
    if (!rc) {
        fem_csc_symv(b.s->K, ef, y);
        fem_coupling_kfp(b.cp, 1.0, ep, y);
        for (int q = 0; q < n; q++) if (fabs(y[q]) > worst) worst = fabs(y[q]);
        double yp[2] = { 0, 0 };
        fem_coupling_kpf(b.cp, 1.0, ef, yp);
        for (int j = 0; j < 2; j++) {
            for (int q = 0; q < 2; q++) yp[j] += b.cp->Kpp[j + 2 * q] * ep[q];
            if (fabs(yp[j]) > worst) worst = fabs(yp[j]);
        }
        double prow;
        mass = z_inertia(&b, ef, ep, y, &prow);
    }
    test_check(!rc && worst < 1e-10 * kscale, "coupling_stiffness_gives_rigid_translation_no_force",
               "worst |K_full e_z| / max K_ii = %.3g", worst / kscale);
    test_close("coupling_mass_of_rigid_translation_is_rho_A_L", rc ? NAN : mass, RHOA() * L, 1e-12);
    free(ef); free(y);
    if (!rc) beam_free(&b);
}

/* Undamped free vibration from the static deflection under a tip load. */
static void test_energy(void)
{
    beam b;
    fem_newmark *nm = NULL;
    fem_factor *FK = NULL, *FM = NULL;
    int rc = beam_new(&b, 0), n = rc ? 0 : b.s->neq;
    double *u0 = calloc((size_t)n + 1, sizeof *u0), *a0 = calloc((size_t)n + 1, sizeof *a0);
    double *w = calloc((size_t)n + 1, sizeof *w), drift = 0, E0 = 0;
    fem_newmark_opts o = { .dt = 2 * NT_PI / omega_n(1.8751040687) / 50 };
    if (!rc) {
        u0[b.tip_eq] = 100.0;
        a0[b.tip_eq] = -100.0;
        rc = fem_factor_new(b.s->K, NULL, 0, FEM_FACTOR_LLT, &FK, NULL, &err);
        if (!rc) rc = fem_factor_new(b.s->M, NULL, 0, FEM_FACTOR_LLT, &FM, NULL, &err);
        if (!rc) rc = fem_factor_solve(FK, u0, u0, 1, &err);     /* K u0 = f */
        if (!rc) rc = fem_factor_solve(FM, a0, a0, 1, &err);     /* M a0 = -f = -K u0 */
    }
    if (!rc) rc = fem_newmark_new(b.s->K, b.s->M, NULL, &o, &nm, &err);
    if (!rc) rc = fem_newmark_init(nm, 0, u0, NULL, a0, NULL, NULL, NULL, NULL, &err);
    for (int s = 0; s <= 1000 && !rc; s++) {
        if (s) rc = fem_newmark_step(nm, NULL, NULL, NULL, NULL, &err);
        const double *u = fem_newmark_u(nm), *v = fem_newmark_v(nm);
        double e = 0;
        fem_csc_symv(b.s->K, u, w);
        for (int q = 0; q < n; q++) e += 0.5 * u[q] * w[q];
        fem_csc_symv(b.s->M, v, w);
        for (int q = 0; q < n; q++) e += 0.5 * v[q] * w[q];
        if (!s) E0 = e;
        else if (fabs(e - E0) / E0 > drift) drift = fabs(e - E0) / E0;
    }
    test_check(!rc && E0 > 0 && drift < 1e-6, "cantilever_energy_conserved_1000_steps",
               "worst relative drift %.3g%s%s", drift, rc ? ": " : "", rc ? err.msg : "");
    fem_newmark_free(nm);
    fem_factor_free(FK); fem_factor_free(FM);
    free(u0); free(a0); free(w);
    if (b.m) beam_free(&b);
}

int main(void)
{
    test_plan(2 + 1 + 3 + 3 + 5 + 5 + 5 + 5);
    test_rigid_body();
    test_energy();
    run_opts force = { 0, 0, 1, 0.0 }, force_hht = { 0, 0, 1, -0.05 };
    run_opts base = { 1, 0, 1, 0.0 }, base_hht = { 1, 0, 1, -0.05 }, base_lumped = { 1, 1, 1, 0.0 };
    run_opts base_diff = { 1, 0, 0, 0.0 };
    check_steady("force_newmark", &force);
    check_steady("force_hht", &force_hht);
    check_steady("base_newmark", &base);
    check_steady("base_hht", &base_hht);
    check_steady("base_lumped", &base_lumped);
    check_steady("base_va_differentiated", &base_diff);
    return test_summary();
}
