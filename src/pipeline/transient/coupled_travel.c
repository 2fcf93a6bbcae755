/* See coupled_travel.h. The drum's step: with Newmark's relations q'' = a0 q - A,
 * q' = a1 q - V (A, V from the state at t_n) and the wheels' point from the driver's trial,
 * y = y* + Gu F, y' = v* + Gv F, the axle spring's force on the rail (up positive, a damper
 * beta c3 beside it as the fixed drum's Rayleigh damping puts there)
 *     F = c3 (q - y) + beta c3 (q' - y')  =  kappa q - phi,
 *     kappa = (c3 + beta c3 a1) / D,  phi = (beta c3 V + c3 y* + beta c3 v*) / D,
 *     D = 1 + c3 Gu + beta c3 Gv,
 * and the drum's m3 q'' + alpha m3 q' = X - m3 g - F make its displacement linear in the
 * rope's force X on it:
 *     q = q* + G_D X,  G_D = 1 / (m3 a0 + alpha m3 a1 + kappa),
 *     q* = G_D (m3 (A - g) + alpha m3 V + phi),  q' = a1 q - V,
 * which is the fixed axle's y = y* + G X the hoist side's search takes (without damping
 * G_D = 1 / (m3 a0 + c3 / (1 + Gu c3))). */
#include "pipeline/transient/coupled_travel.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

int pipeline_coupled_travel_on(const fh_case *c, int drive)
{
    return drive == FH_TR_DRIVE_COUPLED && c->travel.p[0].kind != LUMPED_TRAVEL_NONE;
}

int pipeline_coupled_travel_rides(const fh_case *c, int drive, int attach, const fh_warn_sink *warn)
{
    if (!pipeline_coupled_travel_on(c, drive)) return 0;
    if (attach >= 0) return 1;
    fh_warn(warn, "%s: [travel.trolley]: the wheels stand between rail nodes at trolley.position_m = %g m, where the "
            "rope's horizontal force has no node set to act at; the coupled drive keeps the drum hung there (put "
            "the wheels on rail nodes to have the drum ride the rail)", c->path, c->trolley.position_m);
    return 0;
}

static double position(const pipeline_coupled_travel *ct, double t)
{
    double x;
    lumped_travel_eval(&ct->tx, t, &x, NULL, NULL);
    return x;
}

static int vector(void *ctx, int i, double t, const unsigned char *active, fem_cvec *cv, fh_error *err)
{
    const pipeline_coupled_travel *ct = ctx;
    (void)i;
    double x = position(ct, t), s[2] = { x + ct->off[0], x + ct->off[1] };
    return fem_rails_spread(ct->rails, ct->nrail, active, s, ct->nw, 3, cv, err);
}

static int solve(void *ctx, double t_next, const double *u, const double *v, const double *Gu, const double *Gv,
                 double *force, fh_error *err)
{
    pipeline_coupled_travel *ct = ctx;
    double dt = ct->dt, b = ct->nb, g = ct->ng, k = ct->c3, c = ct->ray_b * ct->c3, m = ct->m3;
    ct->A = ct->a0 * ct->q + ct->a0 * dt * ct->v + (1 / (2 * b) - 1) * ct->a;
    ct->V = ct->a1 * ct->q - (1 - g / b) * ct->v - dt * (1 - g / (2 * b)) * ct->a;
    double D = 1 + k * Gu[0] + c * Gv[0], kappa = (k + c * ct->a1) / D, phi = (c * ct->V + k * u[0] + c * v[0]) / D;
    double GD = 1 / (m * ct->a0 + ct->ray_a * m * ct->a1 + kappa);
    double qs = GD * (m * (ct->A - ct->g) + ct->ray_a * m * ct->V + phi), vs = ct->a1 * qs - ct->V, GvD = ct->a1 * GD;
    double X;
    int rc = ct->inner.solve(ct->inner.ctx, t_next, &qs, &vs, &GD, &GvD, &X, err);
    if (rc) return rc;
    ct->q_next = qs + GD * X;
    force[0] = kappa * ct->q_next - phi;
    return 0;
}

static int commit(void *ctx, double t, const double *u, const double *v, const double *a, fh_error *err)
{
    pipeline_coupled_travel *ct = ctx;
    (void)v; (void)a;
    if (!ct->started) {   /* t0: the drum at rest on its spring over the rail, the rope tensioned or not */
        ct->q = u[0] + ct->F0 / ct->c3;
        ct->v = ct->a = 0;
        ct->started = 1;
    } else {
        ct->q = ct->q_next;
        ct->a = ct->a0 * ct->q - ct->A;
        ct->v = ct->a1 * ct->q - ct->V;
    }
    return ct->inner.commit(ct->inner.ctx, t, &ct->q, &ct->v, &ct->a, err);
}

/* Every wheel on every rail at every step time. */
static int wheels_on_rails(const pipeline_coupled_travel *ct, const fh_case *c, double t_end, fh_error *err)
{
    long n = (long)floor(t_end / ct->dt * (1 + 1e-12)) + 1;
    for (int r = 0; r < ct->nrail; r++)
        for (long k = 0; k < n; k++)
            for (int j = 0; j < ct->nw; j++) {
                double x = position(ct, ct->dt * (double)k), s = x + ct->off[j], L = ct->rails[r]->length;
                if (s < -1e-9 * L || s > L * (1 + 1e-9))
                    return fh_fail(err, FH_EXIT_BADINPUT,
                                   "%s: [travel.trolley]: at t = %g s the trolley stands at %g m and a wheel at %g m, "
                                   "off rail %s (0 to %g m, trolley.rail); the coupled drive's drum rides the wheels",
                                   c->path, ct->dt * (double)k, x, s, ct->rails[r]->name, L);
            }
    return 0;
}

int pipeline_coupled_travel_build(const fem_model *m, const fh_case *c, double t_end, pipeline_coupled_travel *ct,
                                  fh_error *err)
{
    memset(ct, 0, sizeof *ct);
    double wb = c->trolley.wheelbase_m, al = c->transient.integrator == 1 ? c->transient.hht_alpha : 0;
    ct->nw = wb > 0 ? 2 : 1;
    ct->off[0] = wb > 0 ? -wb / 2 : 0;
    ct->off[1] = wb > 0 ? wb / 2 : 0;
    ct->m3 = c->hoist.m3;
    ct->c3 = c->hoist.c3;
    ct->g = c->hoist.g;
    ct->dt = c->transient.dt_s;
    ct->nb = (1 - al) * (1 - al) / 4;
    ct->ng = 0.5 - al;
    ct->a0 = 1 / (ct->nb * ct->dt * ct->dt);
    ct->a1 = ct->ng / (ct->nb * ct->dt);
    ct->moving1 = 1;
    if (!(ct->m3 > 0) || !(ct->c3 > 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: [travel.trolley]: the riding drum needs hoist.m3 > 0 and hoist.c3 > 0 "
                       "(%g kg, %g N/m)", c->path, ct->m3, ct->c3);
    if (lumped_travel_build(&c->travel.p[0], "travel.trolley", &ct->tx, err)) return FH_EXIT_BADINPUT;
    int rc = pipeline_trolley_rails(m, c, ct->rails, &ct->nrail, err);
    if (!rc) rc = wheels_on_rails(ct, c, t_end, err);
    if (rc) pipeline_coupled_travel_free(ct);
    return rc;
}

/* The unit static case: 1 N down at the wheels where they stand at t = 0. */
static int static_case(pipeline_coupled_travel *ct, const fem_model *m, fh_error *err)
{
    unsigned char *active = pipeline_rotation_dofs(m);
    if (!active) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    fem_cvec cv = { 0 };
    int rc = vector(ct, 0, 0, active, &cv, err);
    free(active);
    ct->node = malloc(sizeof(int) * (size_t)(cv.n + 1));
    ct->dof = malloc(sizeof(int) * (size_t)(cv.n + 1));
    ct->value = malloc(sizeof(double) * (size_t)(cv.n + 1));
    if (!rc && (!ct->node || !ct->dof || !ct->value)) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int k = 0; k < cv.n && !rc; k++) {
        ct->node[k] = cv.dof[k] / 6;
        ct->dof[k] = cv.dof[k] % 6 + 1;
        ct->value[k] = -cv.w[k];
    }
    ct->nforce = rc ? 0 : cv.n;
    fem_cvec_clear(&cv);
    return rc;
}

int pipeline_coupled_travel_opts(pipeline_coupled_travel *ct, const fem_model *m, const fem_tr_couple *inner, double X0,
                                 fem_transient_opts *to, fh_error *err)
{
    ct->inner = *inner;
    ct->ray_a = to->rayleigh_alpha;
    ct->ray_b = to->rayleigh_beta;
    ct->F0 = X0 - ct->m3 * ct->g;
    int rc = static_case(ct, m, err);
    if (rc) return rc;
    to->couple = (fem_tr_couple){ .n = 1, .node = &ct->node0, .dof = &ct->dof0, .solve = solve, .commit = commit,
                                  .ctx = ct, .force0 = &ct->F0, .moving = &ct->moving1, .vector = vector, .vctx = ct };
    ct->sc = (fem_tr_static_case){ ct->nforce, ct->node, ct->dof, ct->value, 0 };
    to->ncase = 1;
    to->cases = &ct->sc;
    return 0;
}

void pipeline_coupled_travel_free(pipeline_coupled_travel *ct)
{
    for (int i = 0; i < ct->nrail; i++) fem_rail_free(ct->rails[i]);
    free(ct->node); free(ct->dof); free(ct->value);
    memset(ct, 0, sizeof *ct);
}
