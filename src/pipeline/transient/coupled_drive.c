/* The coupled drive's hoist side (transient_int.h): each step of the structure's driver
 * solves the rope force at the drum axle D against the lumped hoist integrated over the
 * same interval, with D's motion interpolated through the step, so that the structure and
 * the hoist meet at D in force and motion instead of one driving the other. */
#include "pipeline/transient/transient_int.h"
#include <math.h>
#include <stdlib.h>

/* The drum axle over the interval: cubic Hermite through (u_n, v_n) and (u1, v1); the
 * hoist's q3 is down positive. */
static void axle_motion(void *vctx, double t, double *q3, double *v3)
{
    const coupled_ctx *c = vctx;
    double h = c->dt, s = (t - c->t_n) / h;
    if (s < 0) s = 0;
    if (s > 1) s = 1;
    double s2 = s * s, s3 = s2 * s;
    double u = (2 * s3 - 3 * s2 + 1) * c->u_n + (s3 - 2 * s2 + s) * h * c->v_n + (-2 * s3 + 3 * s2) * c->u1
             + (s3 - s2) * h * c->v1;
    double du = ((6 * s2 - 6 * s) * c->u_n + (3 * s2 - 4 * s + 1) * h * c->v_n + (-6 * s2 + 6 * s) * c->u1
                 + (3 * s2 - 2 * s) * h * c->v1) / h;
    *q3 = -u;
    *v3 = -du;
}

/* Residual of the step's force balance at D for a trial force X: X + F_rope(t_next). */
static int coupled_residual(coupled_ctx *c, double X, double ut, double vt, double Gu, double Gv, double *R,
                            fh_error *err)
{
    c->u1 = ut + Gu * X;
    c->v1 = vt + Gv * X;
    lumped_axle_fn fn = { axle_motion, c };
    double F_end, F_mean;
    int rc = lumped_side_trial(c->side, c->dt, &fn, &F_end, &F_mean, err);
    if (rc) return rc;
    c->iters++;
    *R = X + F_end;
    return 0;
}

/* The scalar force balance at D, R(X) = X + F_rope(X), is increasing in X with a slope of
 * at least 1 (a force up on D lifts the axle, which stretches the rope: dF/dX >= 0), so
 * the fixed-point step X1 = X0 - R(X0) lands on the other side of the root or on it:
 * [X0, X1] brackets it, and the Illinois variant of regula falsi inside the bracket
 * converges whatever the rope does. F_rope(X) jumps where the rope goes taut exactly at the
 * step's end (F = b_L Delta' there), so the bracket's width ends the search too. The last
 * residual evaluated is at the answer, so the hoist side's trial state goes with it. */
int pipeline_tr_coupled_solve(void *vctx, double t_next, const double *u_trial, const double *v_trial,
                               const double *G_u, const double *G_v, double *force, fh_error *err)
{
    coupled_ctx *c = vctx;
    double ut = u_trial[0], vt = v_trial[0], Gu = G_u[0], Gv = G_v[0];
    double scale = fmax(c->pb.p.m2 * c->pb.p.g, fabs(c->X)), tol = 1e-10 * scale, width = 1e-12 * scale;
    double a = c->X, fa, b, fb;
    int rc = coupled_residual(c, a, ut, vt, Gu, Gv, &fa, err);
    if (rc) return rc;
    if (fabs(fa) <= tol) { force[0] = c->X = a; return 0; }
    b = a - fa;
    rc = coupled_residual(c, b, ut, vt, Gu, Gv, &fb, err);
    if (rc) return rc;
    for (int expand = 0; fa * fb > 0 && fabs(fb) > tol; expand++) {   /* not bracketed: step on */
        if (expand >= 40)
            return fh_fail(err, FH_EXIT_FAILED, "coupled drive: no bracket for the rope force at t = %.6g s "
                           "(residual %.3g N); a smaller transient.dt_s may help", t_next, fb);
        double step = 2 * (b - a);
        a = b; fa = fb; b = a + step;
        rc = coupled_residual(c, b, ut, vt, Gu, Gv, &fb, err);
        if (rc) return rc;
    }
    double x = b, fx = fb;
    for (int it = 0; fabs(fx) > tol && fabs(b - a) > width; it++) {
        if (it >= 200)
            return fh_fail(err, FH_EXIT_FAILED, "coupled drive: the rope force did not converge at t = %.6g s "
                           "(residual %.3g N)", t_next, fx);
        x = b - fb * (b - a) / (fb - fa);
        if (!(x > fmin(a, b) && x < fmax(a, b))) x = 0.5 * (a + b);
        rc = coupled_residual(c, x, ut, vt, Gu, Gv, &fx, err);
        if (rc) return rc;
        if (fx * fb < 0) { a = b; fa = fb; }
        else fa *= 0.5;                            /* Illinois: the end kept twice is halved */
        b = x; fb = fx;
    }
    force[0] = x;
    c->X = x;
    return 0;
}

static int coupled_record(coupled_ctx *c, fh_error *err)
{
    if (c->nrows == c->cap) {
        int cap = c->cap ? 2 * c->cap : 4096;
        lumped_sample *n = realloc(c->rows, sizeof *n * (size_t)cap);
        if (!n) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
        c->rows = n; c->cap = cap;
    }
    lumped_sample *s = &c->rows[c->nrows++];
    lumped_side_sample(c->side, s);
    s->t = c->t_n;
    s->q3 = -c->u_n;
    s->v3 = -c->v_n;
    if (s->rope_force > c->max_F) { c->max_F = s->rope_force; c->t_max_F = s->t; }
    return 0;
}

int pipeline_tr_coupled_commit(void *vctx, double t, const double *u, const double *v, const double *a,
                               fh_error *err)
{
    coupled_ctx *c = vctx;
    (void)a;
    if (!c->side) {   /* the initial state: the hoist side starts at rest with D where it is */
        int rc = lumped_side_new(&c->pb, -u[0], &c->side, err);
        if (rc) return rc;
    } else {
        lumped_side_commit(c->side, c->dt);
    }
    c->t_n = t;
    c->u_n = u[0];
    c->v_n = v[0];
    return coupled_record(c, err);
}

