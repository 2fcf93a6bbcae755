/* The hoist model's parameters and everything that needs no time integration: Table 2
 * defaults, the rope laws, the static states at t = 0, the linear modes of the lifted
 * state (LAPACKE_dsygv), the dynamic factors and EN 13001-2's phi2. */
#include "lumped/lumped.h"
#include "util/fh_math.h"
#include <lapacke.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

void lumped_params_default(lumped_params *p)
{
    p->m1 = 5000; p->m2 = 1800; p->m3 = 280; p->J3 = 16.15;
    p->c1 = 4.6e6; p->c_p = 2.0e8; p->c3 = 1.8e8;
    p->b_p = 1.0e6; p->b1 = 2.3e4;
    p->R3 = 0.25; p->L0 = 10;
    p->A_l = 5.53e-5; p->rho_l = 7850; p->E_l = 1.155e11;
    p->g = 9.81; p->v_p = 0.208; p->omega_b = 1.67;
    p->n_lin = 4; p->zeta = 0.07; p->i_p = 60; p->i_w = 2;
}

double lumped_rope_stiffness(const lumped_params *p, double phi3)
{
    return p->n_lin * p->A_l * p->E_l / (p->L0 - p->R3 * phi3);
}

double lumped_rope_mass(const lumped_params *p, double phi3)
{
    return p->n_lin * p->rho_l * p->A_l * (p->L0 - p->R3 * phi3);
}

double lumped_rope_damping(const lumped_params *p, double phi3)
{
    return 2 * p->zeta * sqrt(lumped_rope_stiffness(p, phi3) * (p->m2 + lumped_rope_mass(p, phi3)));
}

double lumped_holding_torque(const lumped_params *p)
{
    return p->m2 * p->g * p->R3 / p->i_w;
}

int lumped_params_check(const lumped_params *p, fh_error *err)
{
    static const struct { const char *name; size_t off; int zero_ok; } pos[] = {
        { "m1", offsetof(lumped_params, m1), 0 },   { "m2", offsetof(lumped_params, m2), 0 },
        { "m3", offsetof(lumped_params, m3), 0 },   { "J3", offsetof(lumped_params, J3), 0 },
        { "c1", offsetof(lumped_params, c1), 0 },   { "c_p", offsetof(lumped_params, c_p), 0 },
        { "c3", offsetof(lumped_params, c3), 0 },   { "b_p", offsetof(lumped_params, b_p), 1 },
        { "b1", offsetof(lumped_params, b1), 1 },   { "R3", offsetof(lumped_params, R3), 0 },
        { "L0", offsetof(lumped_params, L0), 0 },   { "A_l", offsetof(lumped_params, A_l), 0 },
        { "rho_l", offsetof(lumped_params, rho_l), 1 }, { "E_l", offsetof(lumped_params, E_l), 0 },
        { "g", offsetof(lumped_params, g), 1 },     { "v_p", offsetof(lumped_params, v_p), 1 },
        { "omega_b", offsetof(lumped_params, omega_b), 0 }, { "n_lin", offsetof(lumped_params, n_lin), 0 },
        { "zeta", offsetof(lumped_params, zeta), 1 }, { "i_p", offsetof(lumped_params, i_p), 0 },
        { "i_w", offsetof(lumped_params, i_w), 0 },
    };
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++) {
        double v = *(const double *)((const char *)p + pos[i].off);
        if (!isfinite(v) || v < 0 || (v == 0 && !pos[i].zero_ok))
            return fh_fail(err, FH_EXIT_BADINPUT, "hoist.%s = %g: must be %s", pos[i].name, v,
                           pos[i].zero_ok ? "zero or positive" : "positive");
    }
    if (p->zeta > 1)
        return fh_fail(err, FH_EXIT_BADINPUT, "hoist.zeta = %g: must lie in [0, 1]", p->zeta);
    return 0;
}

/* Static equilibrium at t = 0 with the rope force F0 and the rest of the load's weight on
 * the ground (equations of DESIGN.md with all rates zero). */
int lumped_static_state(const lumped_params *p, const lumped_startup *s, lumped_static *st, fh_error *err)
{
    double W = p->m2 * p->g, F0;
    memset(st, 0, sizeof *st);
    if (s->mode == LUMPED_START_LOOSE) {
        if (!(s->slack_m >= 0)) return fh_fail(err, FH_EXIT_BADINPUT, "startup.slack_m = %g: must be >= 0", s->slack_m);
        F0 = 0;
    } else {
        if (!(s->pretension > 0 && s->pretension <= 1))
            return fh_fail(err, FH_EXIT_BADINPUT, "startup.pretension = %g: must lie in (0, 1]", s->pretension);
        F0 = s->pretension * W;
    }
    st->rope_force = F0;
    st->ground_force = W - F0;
    st->q2 = -(W - F0) / p->c_p;
    st->q1 = (p->m1 + p->m3) * p->g / p->c1 + F0 / p->c1;
    st->q3 = st->q1 + (p->m3 * p->g + F0) / p->c3;
    /* Delta(0) = -q2 - q3 - delta0 is -s0 (loose) or F0 / c_L(0) (tensioned) */
    double delta_init = s->mode == LUMPED_START_LOOSE ? -s->slack_m : F0 / lumped_rope_stiffness(p, 0);
    st->rope_offset = -st->q2 - st->q3 - delta_init;
    st->q1_unloaded = (p->m1 + p->m3) * p->g / p->c1;
    st->q1_hanging = (p->m1 + p->m3 + p->m2) * p->g / p->c1;
    return 0;
}

/* K and M of the lifted state. DOF order q1, q3, q2, phi3. The rope's elongation is
 * R3 phi3 / i_w - q2 - q3, so its stiffness couples q3, q2 and phi3 with the vector
 * a = (0, -1, -1, R3/i_w). */
int lumped_modes(const lumped_params *p, int drum_locked, double *freq_hz, fh_error *err)
{
    int n = drum_locked ? 3 : 4;
    double K[16] = { 0 }, M[16] = { 0 }, w[4];
    double cL = lumped_rope_stiffness(p, 0);
    double a[4] = { 0, -1, -1, p->R3 / p->i_w };
    K[0] = p->c1 + p->c3; K[1] = K[4] = -p->c3; K[5] = p->c3;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) K[i * 4 + j] += cL * a[i] * a[j];
    M[0] = p->m1; M[5] = p->m3; M[10] = p->m2; M[15] = p->J3;
    /* compact to n x n, row-major with leading dimension n */
    double Kn[16], Mn[16];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) { Kn[i * n + j] = K[i * 4 + j]; Mn[i * n + j] = M[i * 4 + j]; }
    int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', n, Kn, n, Mn, n, w);
    if (info != 0) return fh_fail(err, FH_EXIT_FAILED, "lumped modes: LAPACKE_dsygv failed (info %d)", info), -1;
    /* the free drum's rigid rotation comes out as a tiny (possibly negative) eigenvalue */
    if (!drum_locked && fabs(w[0]) < 1e-8 * w[1]) w[0] = 0;
    for (int i = 0; i < n; i++) freq_hz[i] = sqrt(w[i] > 0 ? w[i] : 0) / (2 * FH_PI);
    return n;
}

double lumped_girder_acceleration(const lumped_params *p, double q1, double v1, double q3)
{
    return (p->m1 * p->g - p->c1 * q1 - p->b1 * v1 - p->c3 * (q1 - q3)) / p->m1;
}

double lumped_dynamic_factor(const lumped_static *st, double max_q1)
{
    return (max_q1 - st->q1_unloaded) / (st->q1_hanging - st->q1_unloaded);
}

double lumped_dynamic_factor_total(const lumped_static *st, double max_q1)
{
    return max_q1 / st->q1_hanging;
}

/* REFERENCES.md: beta2 and phi2min by hoisting class; vh by drive class. */
int lumped_en13001_phi2(lumped_en13001 *e, fh_error *err)
{
    static const double beta2[4] = { 0.17, 0.34, 0.51, 0.68 };
    static const double phimin[4] = { 1.05, 1.10, 1.15, 1.20 };
    if (e->hoisting_class < 1 || e->hoisting_class > 4)
        return fh_fail(err, FH_EXIT_BADINPUT, "en13001.hoisting_class: HC%d is not one of HC1..HC4", e->hoisting_class);
    if (e->drive_class < 1 || e->drive_class > 5)
        return fh_fail(err, FH_EXIT_BADINPUT, "en13001.drive_class: HD%d is not one of HD1..HD5", e->drive_class);
    int hc = e->hoisting_class - 1, hd = e->drive_class;
    e->beta2 = beta2[hc];
    e->phi2min = (hd == 3 || hd == 5) ? 1.05 : phimin[hc];
    switch (hd) {
    case 1: e->vh = e->max_speed; break;
    case 2: case 3:
        if (!(e->creep_speed > 0))
            return fh_fail(err, FH_EXIT_BADINPUT, "en13001.creep_speed_m_s: drive class HD%d needs a creep speed > 0", hd);
        e->vh = e->creep_speed;
        break;
    case 4: e->vh = 0.5 * e->max_speed; break;
    default: e->vh = 0; break;
    }
    e->phi2 = e->phi2min + e->beta2 * e->vh;
    return 0;
}

double lumped_highest_frequency(const lumped_params *p)
{
    double f[4], fmax = 0;
    fh_error e = { 0, "" };
    for (int locked = 0; locked <= 1; locked++) {
        int n = lumped_modes(p, locked, f, &e);
        if (n < 0) return -1;
        for (int k = 0; k < n; k++) fmax = fmax > f[k] ? fmax : f[k];
    }
    double grounded = sqrt((p->c_p + lumped_rope_stiffness(p, 0)) / p->m2) / (2 * FH_PI);
    return fmax > grounded ? fmax : grounded;
}
