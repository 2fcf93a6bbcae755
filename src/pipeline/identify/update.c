/* The updating loop (update.h). Each evaluation is one modes run of the model with the
 * current scales; the measured modes are paired with FE modes once at the start (by MAC
 * at the sensors when the measured modes have shapes, else by frequency) and then tracked
 * from one accepted point to the next by the MAC of the whole FE mode vectors, so that a
 * mode that changes places with another as the parameters move stays paired. The
 * Jacobian df_i/ds_k = (d omega^2_i / ds_k) / (8 pi^2 f_i) comes from fem_sens_eigen on
 * the same modes: no factorisation per parameter. The Levenberg-Marquardt step is
 * projected onto the bounds (clamped) and accepted only when the objective falls. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_sens.h"
#include "fem/reader/fem_inp.h"
#include "pipeline/study/modes.h"
#include "pipeline/identify/update_int.h"
#include "signal/sig_mac.h"
#include "util/fh_math.h"
#include "util/progress.h"

/* The sensors' equations in the current system (-1: the model does not move there). */
static int sensor_eqs(upd *U, fh_error *err)
{
    const update_measured *ms = U->ms;
    for (int c = 0; c < ms->nch; c++) {
        int ni = fem_model_node_index(U->m, ms->node[c]);
        if (ni < 0)
            return fh_fail(err, FH_EXIT_BADINPUT, "%s: sensor %d:%+d: sensor on no node: node %d is not in %s",
                           U->c->update.measured, ms->node[c], ms->dir[c], ms->node[c], U->c->structure.mesh);
        int eq = U->an->sys->eq_of_dof[6 * ni + abs(ms->dir[c]) - 1];
        if (eq < 0)
            return fh_fail(err, FH_EXIT_BADINPUT, "%s: sensor at node %d direction %d: the DOF is fixed or has no "
                           "stiffness or mass in %s", U->c->update.measured, ms->node[c], ms->dir[c],
                           U->c->structure.mesh);
        U->seq[c] = eq;
    }
    return 0;
}

void update_at_sensors(const upd *U, int k, double *v)
{
    const fem_modes *md = U->an->md;
    for (int c = 0; c < U->ms->nch; c++)
        v[c] = (U->ms->dir[c] < 0 ? -1 : 1) * md->phi[(size_t)k * md->n + U->seq[c]];
}

/* Without shapes: measured mode i (ascending) with FE mode pair[i], in the same order,
 * the sum of the relative frequency distances least (a dynamic programme over the
 * order-keeping matchings; a greedy nearest match would pair a spectrum shifted by a few
 * per cent one mode off). */
static int pair_by_frequency(const upd *U, int *pair, fh_error *err)
{
    int nm = U->nm, nev = U->an->md->nev;
    const double *fe = U->an->md->freq_hz, *fm = U->ms->f_hz;
    for (int i = 1; i < nm; i++)
        if (fm[i] < fm[i - 1])
            return fh_fail(err, FH_EXIT_BADINPUT, "%s: measured frequencies without shapes must be in ascending order "
                           "(mode %d, %g Hz, is below mode %d)", U->c->update.measured, i + 1, fm[i], i);
    /* C[i][k]: least cost of measured 0..i with measured i on FE k */
    double *C = malloc(sizeof(double) * ((size_t)nm * nev + 1));
    int *from = malloc(sizeof(int) * ((size_t)nm * nev + 1));
    if (!C || !from) { free(C); free(from); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (int i = 0; i < nm; i++)
        for (int k = 0; k < nev; k++) {
            double d = fabs(fe[k] - fm[i]) / fm[i], best = i ? INFINITY : 0;
            int arg = -1;
            for (int q = 0; i && q < k; q++)
                if (C[(size_t)(i - 1) * nev + q] < best) { best = C[(size_t)(i - 1) * nev + q]; arg = q; }
            C[(size_t)i * nev + k] = best + d;
            from[(size_t)i * nev + k] = arg;
        }
    int k = -1;
    for (int q = 0; q < nev; q++)
        if (isfinite(C[(size_t)(nm - 1) * nev + q]) && (k < 0 || C[(size_t)(nm - 1) * nev + q] < C[(size_t)(nm - 1) * nev + k]))
            k = q;
    for (int i = nm - 1; i >= 0; i--) { pair[i] = k; k = k >= 0 ? from[(size_t)i * nev + k] : -1; }
    free(C);
    free(from);
    return 0;
}

/* The first pairing: MAC at the sensors less a hundredth of the relative frequency
 * distance (as oma_fe.c), or by frequency when there are no shapes. */
static int first_pair(upd *U, int *pair, fh_error *err)
{
    const fem_modes *md = U->an->md;
    int nm = U->nm, nev = md->nev, nch = U->ms->nch;
    double *score = malloc(sizeof(double) * ((size_t)nm * nev + 1)), *v = malloc(sizeof(double) * (nch + 1));
    if (!score || !v) { free(score); free(v); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    int rc = nch ? sensor_eqs(U, err) : pair_by_frequency(U, pair, err);
    for (int k = 0; !rc && nch && k < nev; k++) {
        update_at_sensors(U, k, v);
        for (int i = 0; i < nm; i++) {
            double df = fmin(1, fabs(md->freq_hz[k] - U->ms->f_hz[i]) / U->ms->f_hz[i]);
            score[(size_t)i * nev + k] = sig_mac_real(U->ms->shape + (size_t)i * nch, v, nch) - 0.01 * df;
        }
    }
    if (!rc && nch) sig_mac_pair(score, nm, nev, SIG_MAC_PAIR_MIN, pair);
    for (int i = 0; !rc && !nch && i < nm; i++)   /* by frequency every mode has one when nev >= nm */
        if (pair[i] < 0)
            rc = fh_fail(err, FH_EXIT_BADINPUT, "measured mode %d (%g Hz) has no FE mode to pair with among the %d "
                         "computed: raise update.nev", i + 1, U->ms->f_hz[i], nev);
    free(score);
    free(v);
    return rc;
}

/* With shapes, a measured mode like none of the FE modes computed (no MAC of
 * SIG_MAC_PAIR_MIN with any left) is left out of the fit: a spurious pole of the
 * identification (an excitation's colour, the noise), a motion the model lacks, or a mode
 * above the update.nev computed. Fitted, it would drag the parameters towards a mode it is
 * not. The others are kept, in their order, in U->kept (with their weights, damping
 * ratios and pairs); what was left out is said in update.json (left_out[]). */
static int leave_out_unpaired(upd *U, int *pair, fh_error *err)
{
    const update_measured *ms = U->ms;
    int nm = U->nm, nch = ms->nch, nev = U->an->md->nev, keep = 0;
    for (int i = 0; i < nm; i++) keep += pair[i] >= 0;
    if (keep == nm) return 0;
    if (!keep)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: no measured mode is like any of the %d FE modes computed (a MAC "
                       "of %g with none): check the sensors' nodes and directions, or raise update.nev",
                       U->c->update.measured, nev, SIG_MAC_PAIR_MIN);
    update_measured *k = &U->kept;
    k->f_hz = malloc(sizeof(double) * (size_t)keep);
    k->shape = malloc(sizeof(double) * (size_t)keep * nch);
    double *v = malloc(sizeof(double) * (size_t)nch);
    if (!k->f_hz || !k->shape || !v) { free(v); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    k->nm = keep; k->nch = nch; k->node = ms->node; k->dir = ms->dir;
    for (int i = 0, j = 0; i < nm; i++) {
        if (pair[i] < 0) {   /* its likest FE mode, by MAC alone */
            int l = U->nleft++;
            U->left[l] = i; U->left_fe[l] = 0; U->left_mac[l] = -1;
            for (int q = 0; q < nev; q++) {
                update_at_sensors(U, q, v);
                double mq = sig_mac_real(ms->shape + (size_t)i * nch, v, nch);
                if (mq > U->left_mac[l]) { U->left_mac[l] = mq; U->left_fe[l] = q; }
            }
            continue;
        }
        k->f_hz[j] = ms->f_hz[i];
        memcpy(k->shape + (size_t)j * nch, ms->shape + (size_t)i * nch, sizeof(double) * (size_t)nch);
        U->w[j] = U->w[i];
        if (U->zeta) U->zeta[j] = U->zeta[i];
        pair[j++] = pair[i];
    }
    free(v);
    U->ms = k;
    U->nm = keep;
    U->nr = U->mac_w > 0 ? 2 * keep : keep;
    return 0;
}

/* Tracking: each measured mode follows the FE mode most like (MAC over every equation)
 * the one it was paired with at the last accepted point. */
static int track_pair(upd *U, int *pair, fh_error *err)
{
    const fem_modes *md = U->an->md;
    int nm = U->nm, nev = md->nev;
    double *score = malloc(sizeof(double) * ((size_t)nm * nev + 1));
    if (!score) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < nm; i++)
        for (int k = 0; k < nev; k++)
            score[(size_t)i * nev + k] = sig_mac_real(U->shape_acc + (size_t)i * md->n, md->phi + (size_t)k * md->n, md->n);
    sig_mac_pair(score, nm, nev, 0.0, pair);
    free(score);
    for (int i = 0; i < nm; i++)
        if (pair[i] < 0) return fh_fail(err, FH_EXIT_FAILED, "measured mode %d lost its FE partner while updating", i + 1);
    return 0;
}

/* One modes run of the model as it stands into U->an (its first *FREQUENCY step, or its
 * own boundary conditions). With MAC terms the system is assembled here and the factor of
 * K made first, handed to the modes and kept for the shape sensitivities. */
static int modes_run(upd *U, fh_error *err)
{
    pipeline_modes_free(U->an, U->nan);
    fem_factor_free(U->F);
    U->F = NULL;
    U->nan = 0;
    if (!(U->an = calloc(1, sizeof *U->an))) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    U->nan = 1;
    for (int i = 0; i < U->m->nstep && !U->an->step; i++)
        if (U->m->step[i].type == FEM_STEP_FREQUENCY) U->an->step = &U->m->step[i];
    pipeline_modes_request rq = { .nev = U->nev, .quiet = 1, .keep_factor = 1 };
    double t0 = fh_now(), c0 = fh_cpu_now();
    int rc = 0, of_k = 0;
    if (U->mac_w > 0) {
        fem_assembly_opts ao = { .want_mass = 1 };
        rc = fem_system_new(U->m, U->an->step, &ao, &U->an->sys, err);
        double t1 = fh_now(), c1 = fh_cpu_now();
        if (!rc) rc = update_mac_factor(U, U->an->sys, &of_k, err);
        t0 += fh_now() - t1;   /* the factor's time is counted apart (factor_s) */
        c0 += fh_cpu_now() - c1;
        if (of_k) rq.factor = U->F;
    }
    if (!rc) rc = pipeline_modes_solve(U->m, &rq, U->nev, U->an, err);
    U->modes_s += fh_now() - t0;
    U->modes_cpu_s += fh_cpu_now() - c0;
    U->nmodes_runs++;
    return rc;
}

/* One modes run at scale[], paired (first or tracked), f[], mac[] and the objective.
 * Leaves U->an (and U->F) for the sensitivities. */
int update_evaluate(upd *U, const double *scale, int first, int *pair, double *f, double *mac, double *obj,
                    fh_error *err)
{
    for (int k = 0; k < U->np; k++) fem_sens_apply(U->m, &U->p[k], scale[k]);
    int rc = modes_run(U, err);
    if (rc) return rc;
    if ((rc = first ? first_pair(U, pair, err) : track_pair(U, pair, err))) return rc;
    if (first && U->ms->nch && (rc = leave_out_unpaired(U, pair, err))) return rc;
    int nch = U->ms->nch;
    double *v = malloc(sizeof(double) * (size_t)(nch + 1));
    if (!v) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < U->nm; i++) {
        f[i] = U->an->md->freq_hz[pair[i]];
        mac[i] = NAN;
        if (!nch) continue;
        update_at_sensors(U, pair[i], v);
        mac[i] = sig_mac_real(U->ms->shape + (size_t)i * nch, v, nch);
    }
    free(v);
    double of, om;
    update_objective_terms(U, f, mac, &of, &om);
    *obj = of + om;
    return 0;
}

/* J[i * np + k] = d f_i / d s_k at the evaluation U->an holds, then (MAC terms) the rows
 * d MAC_i / d s_k. */
int update_jacobian(upd *U, const double *scale, const int *pair, const double *f, double *J, fh_error *err)
{
    double t0 = fh_now(), c0 = fh_cpu_now();
    int rc = fem_sens_eigen(U->m, U->an->sys, U->an->md, pair, U->nm, U->p, scale, U->np, 0, J, err);
    U->sens_s += fh_now() - t0;
    U->sens_cpu_s += fh_cpu_now() - c0;
    U->njac++;
    for (int i = 0; !rc && i < U->nm; i++)
        for (int k = 0; k < U->np; k++) J[(size_t)i * U->np + k] /= 8 * FH_PI * FH_PI * f[i];
    if (!rc && U->mac_w > 0) rc = update_mac_jacobian(U, scale, pair, J + (size_t)U->nm * U->np, err);
    return rc;
}

/* The accepted point: its pairs and mode vectors for the next tracking. */
void update_accept(upd *U, const int *pair)
{
    const fem_modes *md = U->an->md;
    memcpy(U->pair_acc, pair, sizeof(int) * (size_t)U->nm);
    for (int i = 0; i < U->nm; i++)
        memcpy(U->shape_acc + (size_t)i * md->n, md->phi + (size_t)pair[i] * md->n, sizeof(double) * (size_t)md->n);
}

static void upd_free(upd *U)
{
    fem_factor_free(U->F);
    pipeline_modes_free(U->an, U->nan);
    fem_model_free(U->m);
    free(U->w);
    free(U->seq);
    free(U->pair_acc);
    free(U->shape_acc);
    free(U->zeta);
    free(U->kept.f_hz);
    free(U->kept.shape);
}

/* What needs the measured file's contents: MAC terms need shapes, a Rayleigh fit damping ratios. */
static int setup_checks(const upd *U, const fh_case *c, const update_measured *ms, fh_error *err)
{
    if (!c->structure.mesh[0])
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: update needs a model: structure.mesh is not given", c->path);
    if (c->update.nweight && c->update.nweight != ms->nm)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: update.weights has %d values for %d measured modes in %s", c->path,
                       c->update.nweight, ms->nm, c->update.measured);
    if (U->nev < ms->nm)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: update.nev = %d is fewer than the %d measured modes", c->path,
                       U->nev, ms->nm);
    if (U->mac_w > 0 && !ms->nch)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: update.mac_weight = %g needs measured shapes, and %s has none (an "
                       "oma.json with channels[].node and .direction, or NODE:+DIR columns)", c->path, U->mac_w,
                       c->update.measured);
    if (c->update.damping == FH_UPDATE_DAMPING_RAYLEIGH && !U->zeta)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: update.damping = \"rayleigh\" needs measured damping ratios, and %s "
                       "has none (modes[].zeta of an oma.json, or a column zeta)", c->path, c->update.measured);
    return 0;
}

static int upd_setup(upd *U, const fh_case *c, const update_measured *ms, const fh_warn_sink *warn, fh_error *err)
{
    memset(U, 0, sizeof *U);
    U->c = c;
    U->ms = ms;
    U->np = c->update.npar;
    U->nm = ms->nm;
    U->nev = c->update.nev > 0 ? c->update.nev : ms->nm + 6;
    U->mac_w = c->update.mac_weight;
    U->nr = U->mac_w > 0 ? 2 * U->nm : U->nm;
    int rc = update_measured_zeta(c->update.measured, ms->nm, &U->zeta, err);
    if (!rc) rc = setup_checks(U, c, ms, err);
    if (!rc) rc = fem_inp_read(c->structure.mesh, warn, &U->m, err);
    for (int k = 0; !rc && k < U->np; k++) {
        rc = fem_sens_param_find(U->m, fem_sens_kind_parse(c->update.par[k].kind), c->update.par[k].target, &U->p[k], err);
        if (rc) fh_error_prefix(err, "%s: update.parameters.%s: %s: ", c->path, c->update.par[k].name, c->structure.mesh);
    }
    for (int ch = 0; !rc && ch < ms->nch; ch++)   /* said before the first modes run */
        if (fem_model_node_index(U->m, ms->node[ch]) < 0)
            rc = fh_fail(err, FH_EXIT_BADINPUT, "%s: sensor %d: sensor on no node: node %d is not in %s",
                         c->update.measured, ch + 1, ms->node[ch], c->structure.mesh);
    if (rc) return rc;
    U->w = malloc(sizeof(double) * (size_t)(U->nm + 1));
    U->seq = malloc(sizeof(int) * (size_t)(ms->nch + 1));
    U->pair_acc = malloc(sizeof(int) * (size_t)(U->nm + 1));
    if (!U->w || !U->seq || !U->pair_acc) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < U->nm; i++) U->w[i] = c->update.nweight ? c->update.weights[i] : 1;
    return 0;
}

static int result_alloc(update_result *r, int np, int nm)
{
    memset(r, 0, sizeof *r);
    r->np = np;
    r->nm = nm;
    r->scale = calloc((size_t)np + 1, sizeof(double));
    r->value = calloc((size_t)np + 1, sizeof(double));
    r->sv = calloc((size_t)np + 1, sizeof(double));
    r->sens = calloc((size_t)np * nm + 1, sizeof(double));
    r->unidentifiable = calloc((size_t)np + 1, sizeof(int));
    double **a[8] = { &r->f_before, &r->f_after, &r->f_meas, &r->mac, &r->mac_before, &r->zeta_meas, &r->zeta_before,
                      &r->zeta_after };
    int ok = r->scale && r->value && r->sv && r->sens && r->unidentifiable;
    for (int i = 0; i < 8; i++) ok = (*a[i] = calloc((size_t)nm + 1, sizeof(double))) && ok;
    r->fe_mode = calloc((size_t)nm + 1, sizeof(int));
    r->left_mode = calloc((size_t)nm + 1, sizeof(int));
    r->left_fe = calloc((size_t)nm + 1, sizeof(int));
    r->left_f_hz = calloc((size_t)nm + 1, sizeof(double));
    r->left_mac = calloc((size_t)nm + 1, sizeof(double));
    r->gradient_check = r->gradient_check_mac = NAN;
    return ok && r->fe_mode && r->left_mode && r->left_fe && r->left_f_hz && r->left_mac;
}

void update_result_free(update_result *r)
{
    free(r->scale); free(r->value); free(r->sv); free(r->sens); free(r->unidentifiable);
    free(r->f_before); free(r->f_after); free(r->f_meas); free(r->mac); free(r->fe_mode);
    free(r->mac_before); free(r->zeta_meas); free(r->zeta_before); free(r->zeta_after);
    free(r->left_mode); free(r->left_fe); free(r->left_f_hz); free(r->left_mac);
    memset(r, 0, sizeof *r);
}

/* Central differences of the frequencies (and, with MAC terms, of the MACs), step 1e-4 of
 * each scale (truncation and the eigen-solver's own error both near 1e-8 of the
 * derivative), against J: the worst relative difference of each into worst[0], worst[1]. */
static int gradient_check(upd *U, const double *s0, const double *J, double *worst, fh_error *err)
{
    int np = U->np, nm = U->nm, pair[64];
    double s[FH_UPDATE_MAXPAR], fp[64], fm[64], mp[64], mm[64], obj;
    worst[0] = 0;
    worst[1] = U->mac_w > 0 ? 0 : NAN;
    for (int k = 0; k < np; k++) {
        double h = 1e-4 * s0[k];
        memcpy(s, s0, sizeof(double) * (size_t)np);
        s[k] = s0[k] + h;
        int rc = update_evaluate(U, s, 0, pair, fp, mp, &obj, err);
        s[k] = s0[k] - h;
        if (!rc) rc = update_evaluate(U, s, 0, pair, fm, mm, &obj, err);
        if (rc) return rc;
        for (int blk = 0; blk < (U->mac_w > 0 ? 2 : 1); blk++) {
            const double *Jb = J + (size_t)blk * nm * np, *xp = blk ? mp : fp, *xm = blk ? mm : fm;
            double big = 0;   /* a mode the parameter barely moves is judged against its largest effect */
            for (int i = 0; i < nm; i++) big = fmax(big, fabs(Jb[(size_t)i * np + k]));
            for (int i = 0; i < nm; i++) {
                double fd = (xp[i] - xm[i]) / (2 * h), a = Jb[(size_t)i * np + k];
                double e = fabs(a - fd) / fmax(fabs(fd), 1e-3 * big);
                if (e > worst[blk]) worst[blk] = e;
            }
        }
    }
    return 0;
}

/* The trial and the accepted point of the iterations. */
typedef struct upd_pt { double s[FH_UPDATE_MAXPAR], f[64], mac[64], obj; } upd_pt;

/* The Levenberg-Marquardt iterations from the accepted point a (its J). */
static int iterate(upd *U, upd_pt *a, double *J, const int *unid, update_result *r, fh_error *err)
{
    int np = U->np, pair[64], rc = 0;
    upd_pt t;
    double mu = 1e-3, pred;
    while (r->iterations < U->c->update.max_iterations && a->obj > 0) {
        if ((rc = update_lm_step(U, J, a->f, a->mac, a->s, unid, mu, t.s, &pred, err))) return rc;
        double move = 0;
        for (int k = 0; k < np; k++) move = fmax(move, fabs(t.s[k] - a->s[k]) / fabs(a->s[k]));
        /* Nothing left to move (pinned at the bounds, or a step of 1e-8 of the scales: the
         * frequencies would move by about 1e-9, the eigen-solver's own error, where an
         * objective of exact data comes to rest), or a step whose linear model lowers the
         * objective by less than the tolerance: neither can pay for its modes run. */
        if (move <= 1e-8 || a->obj - pred <= U->c->update.tolerance * a->obj) { r->converged = 1; break; }
        if ((rc = update_evaluate(U, t.s, 0, pair, t.f, t.mac, &t.obj, err))) return rc;
        if (!(t.obj < a->obj)) {
            mu *= 10;
            if (mu > 1e10) { r->converged = 1; break; }   /* no step lowers it: a minimum within the bounds */
            continue;
        }
        if ((rc = update_jacobian(U, t.s, pair, t.f, J, err))) return rc;
        update_accept(U, pair);
        double drop = (a->obj - t.obj) / a->obj;
        *a = t;
        r->iterations++;
        mu = fmax(mu / 3, 1e-9);
        if (drop <= U->c->update.tolerance || t.obj <= 1e-28) { r->converged = 1; break; }
    }
    if (a->obj <= 0) r->converged = 1;
    memcpy(r->fe_mode, U->pair_acc, sizeof(int) * (size_t)U->nm);
    memcpy(r->mac, a->mac, sizeof(double) * (size_t)U->nm);
    return 0;
}

/* The start: one evaluation, its Jacobian and the identifiability. */
static int start(upd *U, upd_pt *a, double **J, update_result *r, fh_error *err)
{
    int pair[64];
    const update_measured *ms0 = U->ms;   /* as read, before any mode is left out */
    for (int k = 0; k < U->np; k++) a->s[k] = U->c->update.par[k].initial;
    int rc = update_evaluate(U, a->s, 1, pair, a->f, a->mac, &a->obj, err);
    if (!rc) {
        U->shape_acc = malloc(sizeof(double) * (size_t)U->nm * (size_t)U->an->md->n + 1);
        *J = malloc(sizeof(double) * (size_t)U->nr * U->np + 1);
        if (!U->shape_acc || !*J) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    }
    if (!rc) rc = update_jacobian(U, a->s, pair, a->f, *J, err);
    if (!rc) update_accept(U, pair);
    if (!rc) rc = update_identify(U, *J, r->sv, &r->nsv, r->unidentifiable, err);
    if (rc) return rc;
    memcpy(r->f_before, a->f, sizeof(double) * (size_t)U->nm);
    memcpy(r->mac_before, a->mac, sizeof(double) * (size_t)U->nm);
    memcpy(r->f_meas, U->ms->f_hz, sizeof(double) * (size_t)U->nm);
    r->nm = U->nm;   /* the modes kept */
    r->nleft = U->nleft;
    for (int l = 0; l < U->nleft; l++) {
        r->left_mode[l] = U->left[l];
        r->left_fe[l] = U->left_fe[l];
        r->left_mac[l] = U->left_mac[l];
        r->left_f_hz[l] = ms0->f_hz[U->left[l]];
    }
    for (int i = 0; i < U->nm; i++)
        for (int k = 0; k < U->np; k++) r->sens[(size_t)i * U->np + k] = (*J)[(size_t)i * U->np + k] / U->ms->f_hz[i];
    r->objective_before = a->obj;
    update_objective_terms(U, a->f, a->mac, &r->obj_f[0], &r->obj_mac[0]);
    return 0;
}

int update_run(const fh_case *c, const update_measured *ms, const update_opts *o, update_result *r,
               const fh_warn_sink *warn, fh_error *err)
{
    upd U;
    upd_pt a;
    int rc = upd_setup(&U, c, ms, warn, err), np = U.np;
    if (!rc && U.nm > 64) rc = fh_fail(err, FH_EXIT_BADINPUT, "%s: at most 64 measured modes", c->update.measured);
    if (!rc && !result_alloc(r, np, U.nm)) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    double *J = NULL, gw[2];
    if (!rc) rc = start(&U, &a, &J, r, err);
    if (!rc && o->check_gradient && !(rc = gradient_check(&U, a.s, J, gw, err))) {
        r->gradient_check = gw[0];
        r->gradient_check_mac = gw[1];
    }
    if (!rc) rc = iterate(&U, &a, J, r->unidentifiable, r, err);
    if (!rc) {
        r->mac_weight = U.mac_w;
        memcpy(r->f_after, a.f, sizeof(double) * (size_t)U.nm);
        memcpy(r->scale, a.s, sizeof(double) * (size_t)np);
        for (int k = 0; k < np; k++) r->value[k] = U.p[k].base * a.s[k];
        r->objective_after = a.obj;
        update_objective_terms(&U, a.f, a.mac, &r->obj_f[1], &r->obj_mac[1]);
        r->nmodes_runs = U.nmodes_runs;
        r->njac = U.njac;
        r->modes_s = U.modes_s;
        r->sens_s = U.sens_s;
        r->modes_cpu_s = U.modes_cpu_s;
        r->sens_cpu_s = U.sens_cpu_s;
        r->shape_s = U.shape_s;
        r->factor_s = U.factor_s;
        r->shape_solves = U.shape_solves;
        r->shape_iterations = U.shape_iterations;
        if (U.zeta && c->update.damping != FH_UPDATE_DAMPING_NONE) rc = update_damping(c, U.ms, U.zeta, U.w, r, err);
    }
    free(J);
    upd_free(&U);
    return rc;
}
