/* The hoist model against outside oracles: the equations of DESIGN.md written out here
 * (static equilibrium, energy), the closed-form two-mass frequencies (REFERENCES.md),
 * Richardson's ratio for RK4's order, and the one-sided laws (a slack rope never pushes,
 * the ground never pulls). */
#include "lumped/lumped.h"
#include "testlib.h"
#include "util/fh_math.h"
#include <math.h>
#include <string.h>

static void reference(lumped_problem *pb, lumped_start_mode mode)
{
    lumped_params_default(&pb->p);
    lumped_drive_default(&pb->drive, &pb->p);
    lumped_sim_default(&pb->sim);
    pb->start.mode = mode;
    pb->start.slack_m = 0.01;
    pb->start.pretension = 1;
}

/* The message of the last failed simulation, for the checks that depended on it. */
static char run_error[sizeof ((fh_error *)0)->msg];

static int run(const lumped_problem *pb, lumped_result *r)
{
    fh_error err = { 0, "" };
    memset(r, 0, sizeof *r);
    int rc = lumped_simulate(pb, r, &err);
    if (rc) snprintf(run_error, sizeof run_error, "%s", err.msg);
    return rc;
}

/* A check whose simulation failed still prints, as a FAIL under its own name with the
 * reason: a check must never vanish behind an early return. */
static void fail_unrun(const char *name)
{
    test_check(0, name, "not run: the simulation failed: %s", run_error);
}

/* Residual forces of DESIGN.md's equations at rest, relative to the load's weight. */
static double static_residual(const lumped_params *p, const lumped_static *st)
{
    double cL = lumped_rope_stiffness(p, 0);
    double delta = -st->q2 - st->q3 - st->rope_offset;
    double F = delta > 0 ? cL * delta : 0;
    double N = st->q2 < 0 ? -p->c_p * st->q2 : 0;
    double r1 = p->m1 * p->g - p->c1 * st->q1 - p->c3 * (st->q1 - st->q3);
    double r3 = p->m3 * p->g + p->c3 * (st->q1 - st->q3) + F;
    double r2 = F - p->m2 * p->g + N;
    return fmax(fabs(r1), fmax(fabs(r2), fabs(r3))) / (p->m2 * p->g);
}

static void test_static(void)
{
    lumped_problem pb;
    lumped_static st;
    fh_error err;
    reference(&pb, LUMPED_START_LOOSE);
    lumped_static_state(&pb.p, &pb.start, &st, &err);
    test_check(static_residual(&pb.p, &st) < 1e-12, "static_loose_equilibrium", "residual %.3g", static_residual(&pb.p, &st));
    double delta = -st.q2 - st.q3 - st.rope_offset;
    test_close("static_loose_slack_is_s0", -delta, pb.start.slack_m, 1e-12);
    test_close("static_q1_unloaded_closed_form", st.q1_unloaded, (pb.p.m1 + pb.p.m3) * pb.p.g / pb.p.c1, 1e-14);
    test_close("static_q1_hanging_closed_form", st.q1_hanging, (pb.p.m1 + pb.p.m2 + pb.p.m3) * pb.p.g / pb.p.c1, 1e-14);
    for (int k = 0; k < 2; k++) {
        pb.start.mode = LUMPED_START_TENSIONED;
        pb.start.pretension = k ? 0.5 : 1.0;
        lumped_static_state(&pb.p, &pb.start, &st, &err);
        char name[64];
        snprintf(name, sizeof name, "static_tensioned_p%.1f_equilibrium", pb.start.pretension);
        test_check(static_residual(&pb.p, &st) < 1e-12, name, "residual %.3g", static_residual(&pb.p, &st));
        double F = lumped_rope_stiffness(&pb.p, 0) * (-st.q2 - st.q3 - st.rope_offset);
        snprintf(name, sizeof name, "static_tensioned_p%.1f_rope_force", pb.start.pretension);
        test_close(name, F, pb.start.pretension * pb.p.m2 * pb.p.g, 1e-9);
        /* held by exactly the torque the rope needs, nothing may move */
        lumped_result r;
        pb.drive.kind = LUMPED_DRIVE_CONSTANT_TORQUE;
        pb.drive.torque_nm = F * pb.p.R3 / pb.p.i_w;
        pb.sim.duration_s = 0.5;
        snprintf(name, sizeof name, "static_tensioned_p%.1f_stays_at_rest", pb.start.pretension);
        if (run(&pb, &r)) {
            fail_unrun(name);
        } else {
            double dev = 0;
            for (int i = 0; i < r.nrows; i++) {
                const lumped_sample *s = &r.rows[i];
                dev = fmax(dev, fmax(fabs(s->q1 - st.q1), fmax(fabs(s->q2 - st.q2), fabs(s->q3 - st.q3))));
                dev = fmax(dev, fabs(s->phi3) * pb.p.R3);
            }
            test_check(dev < 1e-9 * st.q1, name, "max drift %.3g m", dev);
            lumped_result_free(&r);
        }
        lumped_drive_default(&pb.drive, &pb.p);
        pb.sim.duration_s = 2;
    }
}

/* E = T + V - W_drive - W_stiffness + dissipated, with T and V written from DESIGN.md. */
static double energy(const lumped_params *p, const lumped_static *st, const lumped_sample *s)
{
    double T = 0.5 * (p->m1 * s->v1 * s->v1 + p->m2 * s->v2 * s->v2 + p->m3 * s->v3 * s->v3 + p->J3 * s->w3 * s->w3);
    double delta = p->R3 * s->phi3 / p->i_w - s->q2 - s->q3 - st->rope_offset;
    double V = -p->m1 * p->g * s->q1 - p->m3 * p->g * s->q3 + p->m2 * p->g * s->q2 + 0.5 * p->c1 * s->q1 * s->q1
             + 0.5 * p->c3 * (s->q1 - s->q3) * (s->q1 - s->q3);
    if (delta > 0) V += 0.5 * lumped_rope_stiffness(p, s->phi3) * delta * delta;
    if (s->q2 < 0) V += 0.5 * p->c_p * s->q2 * s->q2;
    return T + V - s->work_drive - s->work_stiffness + s->dissipated;
}

static void test_energy(void)
{
    for (int k = 0; k < 4; k++) {
        lumped_problem pb;
        lumped_static st;
        lumped_result r;
        fh_error err;
        reference(&pb, k & 1 ? LUMPED_START_TENSIONED : LUMPED_START_LOOSE);
        pb.p.zeta = 0; pb.p.b1 = 0; pb.p.b_p = 0;
        pb.sim.output_every = 1;
        pb.sim.duration_s = 1;
        if (k & 2) pb.drive.kind = LUMPED_DRIVE_CONSTANT_TORQUE;
        lumped_static_state(&pb.p, &pb.start, &st, &err);
        char name[96];
        snprintf(name, sizeof name, "energy_balance_no_damping_%s_%s", k & 1 ? "tensioned" : "loose",
                 k & 2 ? "constant_torque" : "speed_limited");
        if (run(&pb, &r)) { fail_unrun(name); continue; }
        double e0 = energy(&pb.p, &st, &r.rows[0]), dev = 0, scale = 0, ke = 0;
        for (int i = 0; i < r.nrows; i++) {
            dev = fmax(dev, fabs(energy(&pb.p, &st, &r.rows[i]) - e0));
            scale = fmax(scale, fabs(r.rows[i].work_drive));
            ke = fmax(ke, fabs(r.rows[i].work_stiffness));
        }
        test_check(dev <= 1e-6 * scale && r.rows[r.nrows - 1].dissipated == 0 && ke > 0, name,
                   "max |dE| %.3g J of drive work %.4g J (rel %.3g); stiffness work %.3g J", dev, scale, dev / scale, ke);
        lumped_result_free(&r);
    }
}

/* Richardson: with no events, the RK4 error against a fine reference falls as h^4, so
 * halving h divides it by about 16. */
static int final_state(lumped_problem *pb, double h, double *v, long *events)
{
    lumped_result r;
    pb->sim.h = h;
    if (run(pb, &r)) return -1;
    const lumped_sample *s = &r.rows[r.nrows - 1];
    double x[8] = { s->q1, s->q2, s->q3, s->phi3, s->v1, s->v2, s->v3, s->w3 };
    memcpy(v, x, sizeof x);
    *events += r.events;
    lumped_result_free(&r);
    return 0;
}

/* Richardson's ratio for each state component j = 0, step, 2 step, ... below 8; ok = 0
 * (a run failed) fails each of them by name. */
static void check_order(const char *prefix, int ok, const double *ref, const double *a, const double *b, int step,
                        double lo, double hi)
{
    static const char *names[8] = { "q1", "q2", "q3", "phi3", "v1", "v2", "v3", "w3" };
    for (int j = 0; j < 8; j += step) {
        char name[64];
        snprintf(name, sizeof name, "%s%s", prefix, names[j]);
        if (!ok) { fail_unrun(name); continue; }
        double ratio = fabs(a[j] - ref[j]) / fabs(b[j] - ref[j]);
        test_check(ratio > lo && ratio < hi, name, "error ratio %.3f (16 expected)", ratio);
    }
}

static void test_rk4_order(void)
{
    lumped_problem pb;
    reference(&pb, LUMPED_START_TENSIONED);
    pb.drive.kind = LUMPED_DRIVE_CONSTANT_TORQUE;
    pb.sim.duration_s = 0.4;
    /* a softer drum axle (13 Hz instead of 132 Hz) puts steps of 1 ms and 0.5 ms in the
     * asymptotic range, with errors far above rounding */
    pb.p.c3 = 1.8e6;
    double ref[8], a[8], b[8];
    long events = 0;
    int ok = !final_state(&pb, 2.5e-5, ref, &events) && !final_state(&pb, 1e-3, a, &events)
          && !final_state(&pb, 5e-4, b, &events);
    if (ok) test_check(events == 0, "rk4_order_stretch_has_no_events", "%ld events", events);
    else fail_unrun("rk4_order_stretch_has_no_events");
    check_order("rk4_fourth_order_", ok, ref, a, b, 1, 13, 19);
    /* through the events of the loose start-up (rope taut, lift-off, speed limit): landing
     * on each switch keeps the order; stepping over them would fall to first order */
    reference(&pb, LUMPED_START_LOOSE);
    pb.sim.duration_s = 0.4;
    pb.p.c3 = 1.8e6;
    events = 0;
    ok = !final_state(&pb, 2.5e-5, ref, &events) && !final_state(&pb, 1e-3, a, &events)
      && !final_state(&pb, 5e-4, b, &events);
    if (ok) test_check(events == 9, "rk4_order_events_met", "%ld events in three runs", events);
    else fail_unrun("rk4_order_events_met");
    check_order("rk4_fourth_order_through_events_", ok, ref, a, b, 4, 12, 20);
}

static void test_adaptive_agrees(void)
{
    for (int k = 0; k < 2; k++) {
        lumped_problem pb;
        lumped_result a, b;
        reference(&pb, k ? LUMPED_START_TENSIONED : LUMPED_START_LOOSE);
        const char *sc = k ? "tensioned" : "loose";
        char name[5][96];
        snprintf(name[0], sizeof name[0], "adaptive_vs_rk4_%s_max_q1", sc);
        snprintf(name[1], sizeof name[1], "adaptive_vs_rk4_%s_dynamic_factor", sc);
        snprintf(name[2], sizeof name[2], "adaptive_vs_rk4_%s_max_rope_force", sc);
        snprintf(name[3], sizeof name[3], "adaptive_vs_rk4_%s_liftoff", sc);
        snprintf(name[4], sizeof name[4], "adaptive_fewer_steps_%s", sc);
        memset(&b, 0, sizeof b);
        int failed = run(&pb, &a);
        pb.sim.integrator = LUMPED_ADAPTIVE;
        failed = failed || run(&pb, &b);
        if (failed) {
            for (int j = 0; j < 5; j++) fail_unrun(name[j]);
            lumped_result_free(&a);
            lumped_result_free(&b);
            continue;
        }
        test_close(name[0], b.max_q1, a.max_q1, 1e-3);
        lumped_static st;
        fh_error err;
        lumped_static_state(&pb.p, &pb.start, &st, &err);
        test_close(name[1], lumped_dynamic_factor(&st, b.max_q1), lumped_dynamic_factor(&st, a.max_q1), 1e-3);
        test_close(name[2], b.max_rope_force, a.max_rope_force, 1e-3);
        if (k) test_check(a.liftoff_s == 0 && b.liftoff_s == 0, name[3], "rk4 %g adaptive %g", a.liftoff_s, b.liftoff_s);
        else test_close(name[3], b.liftoff_s, a.liftoff_s, 1e-3);
        test_check(b.steps < a.steps, name[4], "adaptive %ld, rk4 %ld steps", b.steps, a.steps);
        lumped_result_free(&a);
        lumped_result_free(&b);
    }
}

/* Girder (m1, c1) and load (m2, c_L) alone: det(K - w^2 M) = 0 is a quadratic in w^2. */
static void two_mass(double m1, double c1, double m2, double cL, double f[2])
{
    double a = m1 * m2, b = -(m1 * cL + m2 * (c1 + cL)), c = c1 * cL;
    double disc = sqrt(b * b - 4 * a * c);
    f[0] = sqrt((-b - disc) / (2 * a)) / (2 * FH_PI);
    f[1] = sqrt((-b + disc) / (2 * a)) / (2 * FH_PI);
}

static void test_modes(void)
{
    lumped_params p;
    fh_error err;
    double f[4], fc[2], ff[4];
    lumped_params_default(&p);
    double cL = p.n_lin * p.A_l * p.E_l / p.L0;
    test_close("rope_stiffness_formula", lumped_rope_stiffness(&p, 0), cL, 1e-14);
    /* a massless drum axle: the two-mass system, its spring the axle c3 and the rope in series */
    lumped_params q = p;
    q.m3 = 1e-3;
    int n = lumped_modes(&q, 1, f, &err);
    two_mass(p.m1, p.c1, p.m2, p.c3 * cL / (p.c3 + cL), fc);
    test_check(n == 3, "modes_locked_count", "%d", n);
    test_close("modes_two_mass_girder", f[0], fc[0], 1e-5);
    test_close("modes_two_mass_load", f[1], fc[1], 1e-5);
    /* Table 2 against REFERENCES.md's two-mass estimate (3.81 Hz, 7.6 Hz from m1, c1, m2,
     * c_L alone): the drum's 280 kg and the axle's flexibility lower both by under 2.5 % */
    n = lumped_modes(&p, 1, f, &err);
    two_mass(p.m1, p.c1, p.m2, cL, fc);
    test_close("modes_table2_near_two_mass_3.81Hz", f[0], fc[0], 2.5e-2);
    test_close("modes_table2_near_two_mass_7.6Hz", f[1], fc[1], 2.5e-2);
    /* a free drum has a rigid rotation; a very heavy free drum is a locked one */
    n = lumped_modes(&p, 0, ff, &err);
    test_check(n == 4 && ff[0] == 0, "modes_free_drum_rigid_mode", "f0 = %g", ff[0]);
    lumped_params h = p;
    h.J3 = 1e9;
    lumped_modes(&h, 0, ff, &err);
    test_close("modes_heavy_free_drum_equals_locked_low", ff[1], f[0], 1e-6);
    test_close("modes_heavy_free_drum_equals_locked_high", ff[2], f[1], 1e-6);
}

/* A hard jerk on a loose rope throws the load up: the rope must go slack and push never. */
static void test_one_sided(void)
{
    lumped_problem pb;
    lumped_result r;
    lumped_static st;
    fh_error err;
    reference(&pb, LUMPED_START_LOOSE);
    pb.p.omega_b = 8;                   /* ~1 m/s hoisting: the load overshoots */
    pb.drive.torque_nm = 6 * lumped_holding_torque(&pb.p);
    pb.sim.duration_s = 1;
    pb.sim.output_every = 1;
    lumped_static_state(&pb.p, &pb.start, &st, &err);
    if (run(&pb, &r)) {
        fail_unrun("slack_rope_scenario_goes_slack");
        fail_unrun("slack_rope_never_pushes");
        fail_unrun("ground_never_pulls");
        fail_unrun("slack_rope_never_pushes_adaptive");
        return;
    }
    int bad_rope = 0, bad_ground = 0, slack_rows = 0;
    for (int i = 0; i < r.nrows; i++) {
        const lumped_sample *s = &r.rows[i];
        double delta = pb.p.R3 * s->phi3 / pb.p.i_w - s->q2 - s->q3 - st.rope_offset;
        if (s->rope_force < 0 || (delta <= 0 && s->rope_force != 0)) bad_rope++;
        if (delta < 0) slack_rows++;
        if (s->ground_force < 0 || (s->q2 >= 0 && s->ground_force != 0)) bad_ground++;
    }
    test_check(r.n_slack > 0 && slack_rows > 0, "slack_rope_scenario_goes_slack", "%d slackenings, %d slack rows",
               r.n_slack, slack_rows);
    test_check(bad_rope == 0, "slack_rope_never_pushes", "%d bad rows", bad_rope);
    test_check(bad_ground == 0, "ground_never_pulls", "%d bad rows", bad_ground);
    lumped_result_free(&r);
    /* the same with the adaptive integrator, which must land on each event */
    pb.sim.integrator = LUMPED_ADAPTIVE;
    lumped_result b;
    if (run(&pb, &b)) { fail_unrun("slack_rope_never_pushes_adaptive"); return; }
    bad_rope = 0;
    for (int i = 0; i < b.nrows; i++) {
        const lumped_sample *s = &b.rows[i];
        double delta = pb.p.R3 * s->phi3 / pb.p.i_w - s->q2 - s->q3 - st.rope_offset;
        if (s->rope_force < 0 || (delta <= 0 && s->rope_force != 0)) bad_rope++;
    }
    test_check(bad_rope == 0 && b.n_slack > 0, "slack_rope_never_pushes_adaptive", "%d bad rows, %d slackenings",
               bad_rope, b.n_slack);
    lumped_result_free(&b);
}

/* The ramp drive: the drum speed follows the ramp, the torque is inertia plus rope. */
static void test_drive_ramp(const lumped_problem *pb, const lumped_result *r)
{
    double dev = 0, tdev = 0;
    for (int i = 0; i < r->nrows; i++) {
        const lumped_sample *s = &r->rows[i];
        double w = pb->p.omega_b * fmin(s->t / pb->drive.ramp_s, 1);
        dev = fmax(dev, fabs(s->w3 - w));
        double a = s->t < pb->drive.ramp_s ? pb->p.omega_b / pb->drive.ramp_s : 0;
        if (fabs(s->t - pb->drive.ramp_s) > 1e-9)
            tdev = fmax(tdev, fabs(s->drive_torque - (pb->p.J3 * a + s->rope_force * pb->p.R3 / pb->p.i_w)));
    }
    test_check(dev < 1e-9, "drive_ramp_speed_follows_ramp", "max speed error %.3g rad/s", dev);
    test_check(tdev < 1e-6 * lumped_holding_torque(&pb->p), "drive_ramp_torque_is_inertia_plus_rope", "max error %.3g N m", tdev);
}

/* The speed limit: reached when the free drum's acceleration says, then held, with the
 * rope's torque as the constraint torque. */
static void test_drive_speed_limit(const lumped_problem *pb, const lumped_result *r)
{
    double dev = 0, tdev = 0;
    int locked_rows = 0;
    for (int i = 0; i < r->nrows; i++) {
        const lumped_sample *s = &r->rows[i];
        if (s->t <= r->limit_switch_s) continue;
        locked_rows++;
        dev = fmax(dev, fabs(s->w3 - pb->p.omega_b));
        tdev = fmax(tdev, fabs(s->drive_torque - s->rope_force * pb->p.R3 / pb->p.i_w));
    }
    /* before the switch: phi3'' = M / J3 with the rope slack, so the limit comes at J3 omega_b / M */
    test_close("drive_speed_limit_reached_at_J3_wb_over_M", r->limit_switch_s, pb->p.J3 * pb->p.omega_b / pb->drive.torque_nm, 1e-9);
    test_check(locked_rows > 0 && dev < 1e-12, "drive_speed_limit_holds_speed", "max error %.3g rad/s", dev);
    test_check(tdev < 1e-9 * pb->drive.torque_nm, "drive_speed_limit_torque_is_rope_torque", "max error %.3g N m", tdev);
}

/* The drives against their definitions: the ramp's drum speed, the speed limit's held
 * speed and constraint torque, the induction motor's steady slip (Kloss curve solved for
 * the holding torque in closed form). */
static void test_drives(void)
{
    lumped_problem pb;
    lumped_result r;
    reference(&pb, LUMPED_START_TENSIONED);
    pb.drive.kind = LUMPED_DRIVE_RAMP;
    pb.drive.ramp_s = 0.5;
    pb.sim.duration_s = 1;
    if (run(&pb, &r)) {
        fail_unrun("drive_ramp_speed_follows_ramp");
        fail_unrun("drive_ramp_torque_is_inertia_plus_rope");
    } else {
        test_drive_ramp(&pb, &r);
        lumped_result_free(&r);
    }

    reference(&pb, LUMPED_START_LOOSE);
    pb.sim.duration_s = 1;
    if (run(&pb, &r)) {
        fail_unrun("drive_speed_limit_reached_at_J3_wb_over_M");
        fail_unrun("drive_speed_limit_holds_speed");
        fail_unrun("drive_speed_limit_torque_is_rope_torque");
    } else {
        test_drive_speed_limit(&pb, &r);
        lumped_result_free(&r);
    }

    reference(&pb, LUMPED_START_TENSIONED);
    pb.drive.kind = LUMPED_DRIVE_INDUCTION;
    pb.sim.duration_s = 4;
    double Ml = lumped_holding_torque(&pb.p) / pb.p.i_p, Mb = pb.drive.motor_breakdown_nm, sb = pb.drive.motor_breakdown_slip;
    if (run(&pb, &r)) {
        fail_unrun("drive_induction_steady_speed_from_kloss");
    } else {
        double slip = sb * (Mb / Ml - sqrt((Mb / Ml) * (Mb / Ml) - 1));
        double w_steady = (1 - slip) * pb.drive.motor_sync_rad_s / pb.p.i_p;
        test_close("drive_induction_steady_speed_from_kloss", r.rows[r.nrows - 1].w3, w_steady, 1e-4);
        lumped_result_free(&r);
    }
    test_close("drive_kloss_breakdown_torque", lumped_kloss_torque(&pb.drive, sb), Mb, 1e-14);
}
static void test_en13001(void)
{
    lumped_en13001 e = { 3, 1, 0, 0.5, 0, 0, 0, 0 };
    fh_error err;
    test_check(lumped_en13001_phi2(&e, &err) == 0, "en13001_hc3_hd1_ok", "%s", "");
    test_close("en13001_hc3_hd1_phi2", e.phi2, 1.15 + 0.51 * 0.5, 1e-14);
    e.drive_class = 5;
    lumped_en13001_phi2(&e, &err);
    test_close("en13001_hd5_phi2min_only", e.phi2, 1.05, 1e-14);
    e.drive_class = 2;
    test_check(lumped_en13001_phi2(&e, &err) == FH_EXIT_BADINPUT, "en13001_hd2_needs_creep_speed", "%s", err.msg);
    e.creep_speed = 0.1;
    lumped_en13001_phi2(&e, &err);
    test_close("en13001_hd2_creep", e.phi2, 1.15 + 0.51 * 0.1, 1e-14);
    e.drive_class = 4;
    lumped_en13001_phi2(&e, &err);
    test_close("en13001_hd4_half_speed", e.phi2, 1.15 + 0.51 * 0.25, 1e-14);
}

int main(void)
{
    test_plan(62);   /* static 10, energy 4, rk4 12, adaptive 10, modes 9, one-sided 4, drives 7, EN 13001 6 */
    test_static();
    test_energy();
    test_rk4_order();
    test_adaptive_agrees();
    test_modes();
    test_one_sided();
    test_drives();
    test_en13001();
    return test_summary();
}
