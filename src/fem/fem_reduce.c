/* Reduction to one DOF at a node set: c1 by a static solve, m1 from the mode that
 * dominates the set's flexibility, b1 from a damping ratio (see fem_reduce.h for the
 * definitions). One assembly and one factorisation of K: fem_static_factorise's LL^T
 * (CHOLMOD, with the static solver's mechanism checks) gives the static solve, and the
 * eigensolver is handed the same factor as its shift-invert operator at sigma = 0
 * (fem_modes_opts.factor, handed over with take_factor so that the eigensolver frees it
 * before its Sturm count, unless the caller keeps it: a study solves the models it builds
 * on the same bridge with it, fem_reduce_opts.keep_factor) instead of factorising
 * K - sigma M itself. The only other
 * factorisation is the eigensolver's Sturm count (MUMPS LDL^T of K - s M that keeps no
 * factors, fem_inertia, at a shift s just above the modes it accepts), which a two-stage
 * search (fem_reduce_opts.nev_more, a study's) leaves out of its first stage. fem_reduce_system
 * does the same on a system the caller assembled (a study assembles its bridge once), and
 * solves the caller's extra right-hand sides with the LL^T before the modes take it (the
 * study's free static vectors for the displacement drive, on the same K). */
#include "fem/fem_static.h"
#include "fem/fem_reduce.h"
#include "fem/fem_rail.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/eigensolver/fem_modes.h"
#include "fem/solvers/fem_solver.h"
#include "util/progress.h"

/* Equation numbers of the set's nodes in direction dir, each weighted 1/n (a unit force
 * spread equally; the mean displacement); errors name the node. */
static int set_equations(const fem_model *m, const fem_system *s, const fem_set *set, int dir,
                         int *eq, double *w, fh_error *err)
{
    static const char *dname[3] = { "ux", "uy", "uz" };
    for (int i = 0; i < set->n; i++) {
        int node = set->items[i], d = 6 * node + dir - 1;
        eq[i] = s->eq_of_dof[d];
        w[i] = 1.0 / set->n;
        if (eq[i] >= 0) continue;
        return fh_fail(err, FH_EXIT_BADINPUT, "node set %s: node %d's %s is %s", set->name, m->node_id[node],
                       dname[dir - 1], s->fixed[d] ? "fixed by a boundary condition" : "not connected to any element");
    }
    return 0;
}

/* The equations of a coupling vector (fem_rail.h): a weight on a fixed DOF goes into the
 * support and drops out; a translation on no element is an error naming the node. *n is
 * the number kept. */
static int cvec_equations(const fem_model *m, const fem_system *s, const fem_cvec *cv, int *eq, double *w, int *n,
                          fh_error *err)
{
    static const char *dname[6] = { "ux", "uy", "uz", "rx", "ry", "rz" };
    int k = 0;
    for (int i = 0; i < cv->n; i++) {
        int g = cv->dof[i];
        if (g < 0 || g >= 6 * s->nnode) return fh_fail(err, FH_EXIT_BADINPUT, "reduce: coupling DOF %d outside the model", g);
        if (s->eq_of_dof[g] >= 0) { eq[k] = s->eq_of_dof[g]; w[k++] = cv->w[i]; continue; }
        if (!s->fixed[g] && !s->active[g] && g % 6 < 3)
            return fh_fail(err, FH_EXIT_BADINPUT, "reduce: node %d's %s is not connected to any element", m->node_id[g / 6],
                           dname[g % 6]);
    }
    *n = k;
    if (!k) return fh_fail(err, FH_EXIT_BADINPUT, "reduce: every DOF under the load is fixed by a boundary condition");
    return 0;
}

static double set_mean(const double *v, const int *eq, const double *w, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += w[i] * v[eq[i]];
    return s;
}

/* u = K^-1 f for the unit load spread over the set; returns the mean displacement. The
 * factorisation of K is the caller's: the modal part reuses it (a shift-invert at 0). */
static int static_part(const fem_system *s, fem_factor *F, const int *eq, const double *w, int n, double *u_mean,
                       fh_error *err)
{
    double *f = calloc((size_t)s->neq, sizeof *f);
    if (!f) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < n; i++) f[eq[i]] += w[i];
    int rc = fem_factor_solve(F, f, f, 1, err);
    if (!rc) {
        *u_mean = set_mean(f, eq, w, n);
        if (!(*u_mean > 0) || !isfinite(*u_mean))
            rc = fh_fail(err, FH_EXIT_FAILED, "reduce: the set's mean displacement under a unit load is %g", *u_mean);
    }
    free(f);
    return rc;
}

/* The mode among md's that the reduction takes (fem_reduce.h), its figures into r. final =
 * 0: a larger search follows when no mode takes half the flexibility; then this one only
 * reports that (r->share = 0, returns -1), without choosing. */
static int choose_mode(const fem_modes *md, int final, const int *eq, const double *w, int n, fem_reduce_result *r,
                       fh_error *err)
{
    r->nmodes = md->nev;
    r->share_sum = 0;
    int best = -1, first = -1;
    double best_share = 0;
    for (int j = 0; j < md->nev; j++) {   /* the figures of the first FEM_REDUCE_MAX_MODES are kept */
        double phi = set_mean(md->phi + (size_t)j * md->n, eq, w, n);
        double w2 = md->omega2[j], share = w2 > 0 ? phi * phi / (w2 * r->u_mean) : 0;
        if (j < FEM_REDUCE_MAX_MODES) { r->freq_hz[j] = md->freq_hz[j]; r->shares[j] = share; }
        r->share_sum += share;
        if (best < 0 || share > best_share) { best = j; best_share = share; }
        if (first < 0 && share >= 0.5) first = j;
    }
    if (r->nmodes > FEM_REDUCE_MAX_MODES) r->nmodes = FEM_REDUCE_MAX_MODES;
    if (first < 0 && !final) { r->share = 0; return -1; }
    int j = first >= 0 ? first : best;
    if (j < 0 || !(md->omega2[j] > 0)) return fh_fail(err, FH_EXIT_FAILED, "reduce: no mode with a positive frequency moves the set");
    double phi = set_mean(md->phi + (size_t)j * md->n, eq, w, n);
    r->mode = j;
    r->omega1 = sqrt(md->omega2[j]);
    r->f1_hz = md->freq_hz[j];
    r->share = phi * phi / (md->omega2[j] * r->u_mean);
    r->gen_mass = 1.0 / (phi * phi);
    r->gen_stiffness = md->omega2[j] / (phi * phi);
    r->m1 = r->c1 / md->omega2[j];
    return 0;
}

/* final = 0: a larger search follows when no mode takes half the flexibility; then this
 * one only reports that (r->share = 0), without choosing. keep: the modes are handed back
 * there instead of freed. */
static int modal_part(const fem_system *s, fem_factor *F, const fem_reduce_opts *o, int nev, int final,
                      const int *eq, const double *w, int n, fem_reduce_result *r, fem_modes **keep, fh_error *err)
{
    fem_modes_opts mo = { 0 };
    mo.has_sigma = 1;       /* sigma = 0: K itself, already factorised for the static part */
    mo.sigma = 0.0;
    mo.factor = F;
    mo.take_factor = !o->keep_factor;   /* the static part is done: the modes free it before their
                                           Sturm count, unless the caller keeps it */
    mo.nev = nev;
    mo.no_sturm = !final;   /* see fem_reduce_opts.nev_more: the first search needs no count */
    if (mo.nev > FEM_REDUCE_MAX_MODES && !keep) mo.nev = FEM_REDUCE_MAX_MODES;
    if (mo.nev > s->neq) mo.nev = s->neq;
    mo.quiet = o->quiet;
    mo.factor_opts = o->factor_opts;
    fem_modes *md = NULL;
    double t0 = fh_now();
    int rc = fem_modes_solve(s->K, s->M, &mo, &md, err);
    r->modes_s += fh_now() - t0;
    if (rc) return rc;
    r->lanczos_s += md->lanczos_s;
    r->check_s += md->check_s;
    r->sturm_s += md->sturm_s;
    r->nfactor += md->nfactor;
    rc = choose_mode(md, final, eq, w, n, r, err);
    if (keep && rc == 0) *keep = md;
    else fem_modes_free(md);
    return rc < 0 ? 0 : rc;
}

/* The set (or the coupling vector) checked before any assembly. */
static int check_opts(const fem_model *m, const fem_reduce_opts *o, fh_error *err)
{
    if (o->dir < 1 || o->dir > 3) return fh_fail(err, FH_EXIT_BADINPUT, "--dir: must be x, y or z (1, 2, 3)");
    if (!(o->zeta >= 0 && o->zeta < 1)) return fh_fail(err, FH_EXIT_BADINPUT, "--zeta %g: must be in [0, 1)", o->zeta);
    if (o->at) return o->at->n > 0 ? 0 : fh_fail(err, FH_EXIT_BADINPUT, "reduce: the coupling vector is empty");
    if (!o->nset) return fh_fail(err, FH_EXIT_BADINPUT, "reduce: no node set given");
    int si = fem_model_find_set(m, o->nset, 0);
    if (si < 0) return fh_fail(err, FH_EXIT_BADINPUT, "--at %s: no node set of that name in the model", o->nset);
    if (m->set[si].n == 0) return fh_fail(err, FH_EXIT_BADINPUT, "--at %s: the node set is empty", o->nset);
    return 0;
}

int fem_reduce(const fem_model *m, const fem_reduce_opts *o, fem_reduce_result *r, fh_error *err)
{
    memset(r, 0, sizeof *r);
    int rc = check_opts(m, o, err);
    if (rc) return rc;
    fem_assembly_opts ao = { 0, 1, 1, 0 };   /* factorised next */
    fem_system *s = NULL;
    rc = fem_system_new(m, NULL, &ao, &s, err);
    if (rc) return rc;
    rc = fem_reduce_system(m, s, o, r, err);
    r->assemble_s = s->assemble_s;
    fem_system_free(s);
    return rc;
}

/* The equations and weights of the load: the set's nodes in dir, or the coupling vector. */
static int load_equations(const fem_model *m, const fem_system *s, const fem_reduce_opts *o, int **eq, double **w,
                          int *n, int *nnode, fh_error *err)
{
    int cap = o->at ? o->at->n : m->set[fem_model_find_set(m, o->nset, 0)].n;
    *eq = malloc(sizeof **eq * (size_t)cap);
    *w = malloc(sizeof **w * (size_t)cap);
    if (!*eq || !*w) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (!o->at) {
        const fem_set *set = &m->set[fem_model_find_set(m, o->nset, 0)];
        *n = *nnode = set->n;
        return set_equations(m, s, set, o->dir, *eq, *w, err);
    }
    int rc = cvec_equations(m, s, o->at, *eq, *w, n, err);
    *nnode = 0;   /* distinct nodes under the load */
    for (int i = 0; i < o->at->n; i++) {
        int seen = 0;
        for (int j = 0; j < i && !seen; j++) seen = o->at->dof[j] / 6 == o->at->dof[i] / 6;
        *nnode += !seen;
    }
    return rc;
}

int fem_reduce_system(const fem_model *m, const fem_system *s, const fem_reduce_opts *o, fem_reduce_result *r,
                      fh_error *err)
{
    memset(r, 0, sizeof *r);
    int rc = check_opts(m, o, err);
    if (rc) return rc;
    if (!s->M) return fh_fail(err, FH_EXIT_FAILED, "reduce: the system was assembled without a mass matrix");
    int *eq = NULL, n = 0;
    double *w = NULL;
    rc = load_equations(m, s, o, &eq, &w, &n, &r->nnode, err);
    r->neq = s->neq;
    /* a factor handed in through keep_factor is this K's already (a sweep's earlier case) */
    int given = o->keep_factor && *o->keep_factor;
    fem_factor *F = given ? *o->keep_factor : NULL;
    double t0 = fh_now();
    if (!rc && !given) rc = fem_static_factorise_last(m, s, o->last_eqs, o->nlast, o->factor_opts, &F, err);   /* both parts use it */
    double t1 = fh_now();
    r->factor_s = given ? 0 : t1 - t0;
    if (!rc) r->nfactor = !given;
    if (!rc) rc = static_part(s, F, eq, w, n, &r->u_mean, err);
    if (!rc && o->nextra > 0) rc = fem_factor_solve(F, o->extra_rhs, o->extra_x, o->nextra, err);
    r->static_s = fh_now() - t1;
    if (!rc) {
        r->c1 = 1.0 / r->u_mean;
        int nev = o->nev > 0 ? o->nev : 12, more = o->nev_more > nev;
        if (o->keep_modes) { nev = o->keep_nev > 0 ? o->keep_nev : nev; more = 0; }
        int have = o->keep_modes && *o->keep_modes;
        if (have) rc = choose_mode(*o->keep_modes, 1, eq, w, n, r, err);   /* solved by an earlier case */
        else rc = modal_part(s, F, o, nev, !more, eq, w, n, r, o->keep_modes, err);
        if (have && !o->keep_factor) fem_factor_free(F);
        if (!o->keep_factor) F = NULL;          /* the modal part took it */
        /* none of the first nev took half the flexibility: the mode may be further up (a
         * mode with share >= 1/2 is the only one, so one found among the first nev is the
         * answer of any larger search) */
        if (!rc && more && !(r->share >= 0.5)) {
            if (!F) rc = fem_static_factorise_last(m, s, o->last_eqs, o->nlast, o->factor_opts, &F, err);
            if (!rc) {
                r->nfactor += !o->keep_factor;
                rc = modal_part(s, F, o, o->nev_more, 1, eq, w, n, r, NULL, err);
                if (!o->keep_factor) F = NULL;
            }
        }
        if (!rc && o->keep_factor) { *o->keep_factor = F; F = NULL; }
    }
    if (given && o->keep_factor && *o->keep_factor == F) F = NULL;   /* still the caller's */
    fem_factor_free(F);
    if (!rc) r->b1 = 2.0 * o->zeta * sqrt(r->c1 * r->m1);
    free(eq);
    free(w);
    return rc;
}
