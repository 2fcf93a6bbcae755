/* fem_modes_solve(): the lowest modes of K phi = omega^2 M phi, found by shift-invert
 * Lanczos (fem_lanczos.c) on one factorisation and accepted only when checked
 * (fem_lanczos_check.c). This file holds the policy: the shift, how many extra modes to
 * converge, the Sturm shift, the retry that recovers a missed (e.g. repeated) eigenvalue,
 * and the errors a user can act on.
 *
 * Default shift: sigma = -c with c = min((2 pi 0.1 Hz)^2, 1e-3 trace(K)/trace(M)). It is
 * negative, so K - sigma M = K + c M is positive definite for a free-free model (its rigid
 * modes, omega^2 = 0, become theta = 1/c, the best separated of all), and the Cholesky
 * (supernodal, the fastest factorisation) can be used. 0.1 Hz is far below any crane mode
 * while still close enough to zero that the low elastic modes keep distinct theta; the
 * trace ratio (the order of the highest omega^2) only matters for models in other units.
 * The same c is the "rigid" cut: a mode with |omega^2| <= c is treated as rigid and its
 * omega^2 (rounding, possibly slightly negative) reported as 0 Hz.
 *
 * With a shift given (opts, or fmin), the modes are the nev eigenvalues above it and the
 * factorisation is an LDL^T, whose negative pivots count the eigenvalues below it.
 *
 * The checks' order keeps the peak memory at one factorisation: the residuals
 * of every pair found are taken first, with block solves on the Lanczos factor; then that
 * factor is freed (when it is this solve's: made here, or handed over with take_factor)
 * and the Sturm count's LDL^T, which keeps no factors (fem_inertia.h), runs alone. Only a
 * count that finds a mode missing makes the factor again for another Lanczos run. */
#include "fem/eigensolver/fem_lanczos.h"
#include "fem/solvers/fem_multifrontal.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"
#include "util/fh_math.h"

#define RES_TOL  1e-8
#define ORTH_TOL 1e-10
/* The Lanczos stopping test, |beta s_mi| <= LZ_TOL theta_i, is not the accuracy reported:
 * each pair leaves purified (one more application of the operator, fem_lanczos.c) and its
 * true residual is then checked against RES_TOL. Measured on the full bridge (12 modes,
 * blocks of 4): 1e-9 took 168 solves where 1e-11 took 192, with the largest residual
 * 5.7e-11 against 5.2e-11, both 175 times inside RES_TOL. */
#define LZ_TOL   1e-9
#define TWO_PI   (2 * FH_PI)

static int validate(const fem_csc *K, const fem_csc *M, const fem_modes_opts *o, fh_error *err)
{
    if (!K || !M) return fh_fail(err, FH_EXIT_BADINPUT, "modes: both a stiffness and a mass matrix are needed");
    if (K->n != M->n) return fh_fail(err, FH_EXIT_BADINPUT, "modes: K and M differ in size (%d, %d)", K->n, M->n);
    if (K->n < 1) return fh_fail(err, FH_EXIT_BADINPUT, "modes: the model has no free equations");
    if (o->nev < 1) return fh_fail(err, FH_EXIT_BADINPUT, "modes: the number of modes must be at least 1 (got %d)", o->nev);
    if (o->fmin_hz < 0 || o->fmax_hz < 0 || (o->fmax_hz > 0 && o->fmax_hz < o->fmin_hz))
        return fh_fail(err, FH_EXIT_BADINPUT, "modes: bad frequency range %g..%g Hz", o->fmin_hz, o->fmax_hz);
    if (o->has_sigma && !isfinite(o->sigma))
        return fh_fail(err, FH_EXIT_BADINPUT, "modes: the shift is not a finite number");
    return 0;
}

static double diag(const fem_csc *A, int j)
{
    long p = fem_csc_find(A, j, j);
    return p >= 0 ? A->val[p] : 0.0;
}

/* Mass checks a user can act on, and the scale c of the default shift. */
static int mass_survey(const fem_csc *K, const fem_csc *M, int nev, double *c, fh_error *err)
{
    double trK = 0, trM = 0;
    int nmass = 0;
    for (int j = 0; j < K->n; j++) {
        double mj = diag(M, j);
        trK += diag(K, j);
        trM += mj;
        if (mj > 0) nmass++;
    }
    if (!(trM > 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "modes: the mass matrix is zero (no *DENSITY on the "
                       "materials and no point masses): there are no modes to find");
    if (nmass < nev)
        return fh_fail(err, FH_EXIT_BADINPUT, "modes: only %d equations carry mass, fewer than the "
                       "%d modes asked", nmass, nev);
    double w01 = TWO_PI * 0.1;
    *c = fmin(w01 * w01, 1e-3 * fabs(trK) / trM);
    if (!(*c > 0)) *c = w01 * w01;
    return 0;
}

static int factor_main(const fem_csc *K, const fem_csc *M, double sigma, const fem_factor_options *fo,
                       fem_factor **F, int *bad_eq, fh_error *err)
{
    fem_factor_kind kind = sigma <= 0 ? FEM_FACTOR_LLT : FEM_FACTOR_LDLT;
    int bad = -1;
    int rc = fem_factor_new_opts(K, M, sigma, kind, fo, F, &bad, err);
    if (rc == 0) {
        /* A massless mechanism need not break the LL^T down in floating point: its pivot
         * comes out as rounding. A rigid motion with mass keeps a pivot ratio of the order
         * c * (its mass) / K_jj, above the threshold (the rule and its figures are in
         * fem_solver.h, shared with the static solve). The LDL^T of a positive shift is not
         * surveyed; there an exactly singular matrix is an error and a near-singular one is
         * caught by the residual checks. */
        int col = fem_factor_mechanism_col(*F);
        if (col >= 0) {
            double ratio = fem_factor_get_stats(*F)->min_pivot_ratio;
            fem_factor_free(*F);
            *F = NULL;
            if (bad_eq) *bad_eq = col;
            return fh_fail(err, FH_EXIT_BADINPUT, "modes: K - sigma M (sigma = %.6g) is singular to "
                           "working precision at equation %d (pivot ratio %.2g): a mechanism (a motion "
                           "with neither stiffness nor mass; check the boundary conditions and "
                           "connections)", sigma, col, ratio);
        }
    }
    if (rc == 0) return 0;
    if (bad_eq) *bad_eq = bad;
    if (rc == FH_EXIT_BADINPUT && kind == FEM_FACTOR_LLT)
        return fh_fail(err, FH_EXIT_BADINPUT, "modes: K - sigma M (sigma = %.6g) is not positive "
                       "definite, it broke down at equation %d: a mechanism (a motion with neither "
                       "stiffness nor mass; check the boundary conditions and connections)",
                       sigma, bad);
    if (rc == FH_EXIT_BADINPUT)
        return fh_fail(err, FH_EXIT_BADINPUT, "modes: the shift %.9g rad^2/s^2 lies on an eigenvalue "
                       "or there is a mechanism (zero pivot at equation %d); move the shift", sigma, bad);
    return rc;
}

/* Where to take the Sturm count: in the first clear gap at or after mode nev, so that a
 * repeated eigenvalue is never split. *expect = found modes below the returned shift. */
static double sturm_shift(const double *lam, int nhave, int nev, int exhausted, double c, int *expect)
{
    for (int p = nev - 1; p + 1 < nhave; p++) {
        double gap = lam[p + 1] - lam[p], sc = fmax(fabs(lam[p + 1]), c);
        if (gap > 1e-6 * sc) { *expect = p + 1; return 0.5 * (lam[p] + lam[p + 1]); }
    }
    double top = lam[nhave - 1];
    *expect = nhave;
    if (exhausted) return top + fmax(fabs(top), c);
    return top + 1e-7 * fmax(fabs(top), c);
}

typedef struct run_state {
    double *phi;      /* n x nhave, M-orthonormal after each Rayleigh-Ritz */
    double *lam;
    double *res;      /* nhave residuals of the last check (fem_lz_residuals) */
    double orth;      /* and their M-orthonormality error */
    int nhave, exhausted;
    double c;         /* the rigid cut */
    int rigid;        /* some mode is rigid: checks in long double */
    int block;        /* Lanczos block size (0: default) */
    double sigma;     /* the shift of F */
    fem_factor *F;    /* the factorisation of K - sigma M; NULL while freed for a Sturm count */
    int own;          /* F is this solve's to free (made here, or handed over with take_factor) */
    int drop;         /* fem_modes_opts.test_drop_mode */
    int *order;       /* the LL^T's fill-reducing order, kept for the Sturm counts (NULL: none) */
    fem_mf_tree *tree;  /* the LL^T's supernodes, kept for the Sturm counts (NULL: none) */
    int no_sturm;     /* fem_modes_opts.no_sturm */
    int defer;        /* fem_modes_opts.defer_sturm */
    const fem_factor_options *fopt;   /* fem_modes_opts.factor_opts */
} run_state;

/* The testing hook: forgets mode k (1-based) of those found. */
static void drop_mode(run_state *st, int n, int k)
{
    if (k < 1 || k > st->nhave) return;
    for (int i = k; i < st->nhave; i++) {
        memcpy(st->phi + (size_t)(i - 1) * n, st->phi + (size_t)i * n, (size_t)n * sizeof *st->phi);
        st->lam[i - 1] = st->lam[i];
    }
    st->nhave--;
}

/* One Lanczos run for nwant more modes (deflated against those already found), then a
 * Rayleigh-Ritz on all of them. */
static int one_run(const fem_csc *K, const fem_csc *M, run_state *st, int nwant,
                   unsigned long long seed, int quiet, fem_modes *md, fh_error *err)
{
    int n = K->n;
    fem_lz_in in = { M, st->F, st->phi, st->nhave, nwant, LZ_TOL, seed, quiet, st->block };
    fem_lz_out o;
    if (fem_lz_run(&in, &o, err)) return FH_EXIT_FAILED;
    md->nsolves += o.nsolves; md->iterations += o.iterations; md->restarts += o.restarts;
    md->nblocks += o.nblocks; md->block = o.block; md->solve_s += o.solve_s;
    st->exhausted |= o.exhausted;
    int tot = st->nhave + o.nfound;
    double *l = realloc(st->lam, (size_t)(tot ? tot : 1) * sizeof *l);
    if (l) st->lam = l;
    if (!l) { free(o.phi); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    if (st->nhave == 0 && o.phi) {      /* the first run's vectors are the modes: no copy beside them */
        free(st->phi);
        st->phi = o.phi;
    } else {
        double *p = realloc(st->phi, (size_t)n * (tot ? tot : 1) * sizeof *p);
        if (!p) { free(o.phi); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
        st->phi = p;
        memcpy(st->phi + (size_t)n * st->nhave, o.phi, (size_t)n * o.nfound * sizeof *p);
        free(o.phi);
    }
    st->nhave = tot;
    if (fem_lz_rayleigh_ritz(K, M, st->phi, tot, st->lam, 0, err)) return FH_EXIT_FAILED;
    st->rigid = tot > 0 && st->lam[0] <= st->c;
    if (st->rigid && fem_lz_rayleigh_ritz(K, M, st->phi, tot, st->lam, 1, err)) return FH_EXIT_FAILED;
    return 0;
}

/* Residuals and M-orthonormality of every pair found, by block solves with F (before the
 * Sturm count, so that F can be let go for it). */
static int residual_check(const fem_csc *K, const fem_csc *M, run_state *st, fem_modes *md, fh_error *err)
{
    double t0 = fh_now();
    double *r = realloc(st->res, (size_t)(st->nhave ? st->nhave : 1) * sizeof *r);
    if (!r) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    st->res = r;
    int rc = fem_lz_residuals(K, M, st->F, st->phi, st->nhave, st->lam, st->rigid, st->res, &st->orth, err);
    md->check_s += fh_now() - t0;
    return rc;
}

/* One step of subspace iteration on the pairs found, X = (K - sigma M)^-1 M phi, then
 * Rayleigh-Ritz, and their residuals again. Why: the Lanczos stopping test bounds each pair's
 * residual in the shifted-inverted operator's terms, and on an ill-conditioned model (the
 * slender clamped-free beam of tests/test_beam_frequencies.c, residuals 2-5e-9 against
 * RES_TOL 1e-8) the purified pair's true residual lies close enough to RES_TOL that the
 * rounding of the Gram-Schmidt products decides on which side. Inverse iteration shrinks each
 * pair's error by (lambda_i - sigma) / (lambda_next - sigma), far below 1 for the modes of a
 * shift below them all; it runs only where a check would fail. */
static int refine(const fem_csc *K, const fem_csc *M, run_state *st, fem_modes *md, fh_error *err)
{
    int n = K->n, k = st->nhave;
    double t0 = fh_now();
    double *X = malloc((size_t)n * (k ? k : 1) * sizeof *X);
    if (!X) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int rc = fem_csc_symm(M, st->phi, X, k) ? fh_fail(err, FH_EXIT_FAILED, "out of memory") : 0;
    if (!rc) rc = fem_factor_solve(st->F, X, X, k, err);
    if (!rc) {
        memcpy(st->phi, X, (size_t)n * k * sizeof *X);
        rc = fem_lz_rayleigh_ritz(K, M, st->phi, k, st->lam, st->rigid, err);
    }
    free(X);
    md->check_s += fh_now() - t0;
    return rc ? FH_EXIT_FAILED : residual_check(K, M, st, md, err);
}

static int any_residual_above(const run_state *st, double tol)
{
    for (int i = 0; i < st->nhave; i++)
        if (!(st->res[i] <= tol)) return 1;
    return 0;
}

/* The Sturm count at s. The factorisation of the solves is freed first when it is this
 * solve's own (it is made again only if the count finds a mode missed): so the count's
 * LDL^T never sits in memory beside the LL^T. */
static int sturm(const fem_csc *K, const fem_csc *M, run_state *st, double s, int *cnt, double *s_used,
                 fem_modes *md, fh_error *err)
{
    /* The LL^T's ordering serves the count's LDL^T too (the same pattern): no second
     * analysis, and less fill than MUMPS' own choice (163 against 239 GFLOP on the 841k
     * girder, docs/solve_bandwidth.md). Read before the factor is let go. */
    if (!st->order && !st->tree && st->F) {
        st->tree = fem_factor_tree(st->F);   /* its perm is the order */
        /* A bordered factor's tree is its base's (ordered with the changed rows last) with
         * one dense root put on: on the double_box's transient system at the 40th mode that
         * LDL^T delays pivots in 13 fronts and costs 2.5 times the flops of one on a tree of
         * the matrix's own analysis (4 fronts), 5 times the time; the analysis costs less
         * than a tenth of the difference. */
        if (st->tree && st->tree->merged_root) {
            fem_mf_tree *own = fem_factor_analysed_tree(K, st->fopt);
            if (own) { fem_mf_tree_free(st->tree); st->tree = own; }
        }
        if (!st->tree) {
            st->order = malloc((size_t)K->n * sizeof *st->order);
            if (st->order && fem_factor_order(st->F, st->order) != 0) { free(st->order); st->order = NULL; }
        }
    }
    if (st->own && st->F) { fem_factor_free(st->F); st->F = NULL; }
    double t0 = fh_now();
    fem_factor_stats fs;
    memset(&fs, 0, sizeof fs);
    int rc = fem_lz_sturm(K, M, s, st->fopt, st->order, st->tree, cnt, s_used, &fs, err);
    if (!rc) md->sturm_own_ldlt = fs.own_ldlt;
    double dt = fh_now() - t0;
    md->check_s += dt;
    md->sturm_s += dt;
    md->nfactor++;
    return rc;
}

/* Converges modes until the Sturm count agrees with what was found; the residuals of the
 * last run are in st->res. */
static int converge(const fem_csc *K, const fem_csc *M, int count0, int nev, int quiet, run_state *st,
                    fem_modes *md, fh_error *err)
{
    /* The extra modes are there for the Sturm count: its shift goes in a clear gap past mode
     * nev. Without a count (no_sturm) only the nev asked are converged: the extra ones would
     * serve nothing (fem_modes_opts.no_sturm's caller reads the nev it asked for). */
    int n = K->n, nextra = st->no_sturm ? 0 : fem_lz_extra_modes(nev), nwant = nev + nextra;
    if (nwant > n) nwant = n;
    for (int attempt = 0; attempt < 5; attempt++) {
        if (!st->F) {                     /* freed for the last Sturm count: made again */
            int rc = factor_main(K, M, st->sigma, st->fopt, &st->F, NULL, err);
            if (rc) return rc;
            st->own = 1;
            md->nfactor++;
            md->factor_method = *fem_factor_get_method(st->F);
            const fem_factor_stats *fs = fem_factor_get_stats(st->F);
            md->factor_s += fs->analyse_s + fs->factor_s;
        }
        if (one_run(K, M, st, nwant, 0x9E3779B97F4A7C15ULL + 7919ULL * attempt, quiet, md, err))
            return FH_EXIT_FAILED;
        if (attempt == 0 && st->drop) drop_mode(st, n, st->drop);
        if (st->nhave < nev) {
            if (st->exhausted)
                return fh_fail(err, FH_EXIT_BADINPUT, "modes: the model has only %d modes above the "
                               "shift (its mass matrix has rank %d or less), fewer than the %d asked",
                               st->nhave, st->nhave + count0, nev);
            nwant = nev - st->nhave + nextra;
            continue;
        }
        if (residual_check(K, M, st, md, err)) return FH_EXIT_FAILED;
        for (int r = 0; r < 2 && any_residual_above(st, RES_TOL); r++)
            if (refine(K, M, st, md, err)) return FH_EXIT_FAILED;
        if (st->no_sturm) {               /* the caller needs no completeness */
            md->sturm_count = -1;
            md->sturm_shift = 0;
            return 0;
        }
        int expect, cnt;
        double s = sturm_shift(st->lam, st->nhave, nev, st->exhausted, st->c, &expect), s_used;
        if (st->defer) {                  /* the caller counts (fem_modes_opts.defer_sturm) */
            int below = 0;
            for (int i = 0; i < st->nhave; i++) below += st->lam[i] < s;
            md->sturm_count = -1;
            md->sturm_shift = s;
            md->sturm_expect = below + count0;
            return 0;
        }
        if (sturm(K, M, st, s, &cnt, &s_used, md, err)) return FH_EXIT_FAILED;
        int below = 0;
        for (int i = 0; i < st->nhave; i++) if (st->lam[i] < s_used) below++;
        md->sturm_count = cnt;
        md->sturm_shift = s_used;
        if (cnt - count0 == below) return 0;
        if (cnt - count0 < below)
            return fh_fail(err, FH_EXIT_FAILED, "modes: the Sturm count (%d eigenvalues between the "
                           "shift and %.9g) is below the %d modes found there", cnt - count0, s_used, below);
        nwant = cnt - count0 - below + nextra;      /* missed some: look again, deflated */
        if (nwant > n - st->nhave) nwant = n - st->nhave;
        if (nwant < 1) break;
    }
    return fh_fail(err, FH_EXIT_FAILED, "modes: the Sturm count (%d below %.9g) still disagrees with "
                   "the %d modes found after 5 Lanczos runs", md->sturm_count - count0,
                   md->sturm_shift, st->nhave);
}

/* Keeps the modes in the frequency range (at most nev), fills the result and checks it
 * (the residuals were computed by converge()). */
static int report(const fem_csc *K, const fem_modes_opts *o, run_state *st, fem_modes *md, fh_error *err)
{
    int n = K->n, k = 0;
    double c = st->c;
    double lo = o->fmin_hz > 0 ? pow(TWO_PI * o->fmin_hz, 2) : -INFINITY;
    double hi = o->fmax_hz > 0 ? pow(TWO_PI * o->fmax_hz, 2) : INFINITY;
    for (int i = 0; i < st->nhave && k < o->nev; i++) {
        double l = fabs(st->lam[i]) <= c ? fmax(st->lam[i], 0.0) : st->lam[i];
        if (l < lo || l > hi) continue;
        if (k != i) memmove(st->phi + (size_t)k * n, st->phi + (size_t)i * n, (size_t)n * sizeof(double));
        st->lam[k] = st->lam[i];
        st->res[k++] = st->res[i];
    }
    md->n = n;
    md->nev = k;
    md->omega2 = malloc((size_t)(k ? k : 1) * sizeof(double));
    md->freq_hz = malloc((size_t)(k ? k : 1) * sizeof(double));
    md->residual = malloc((size_t)(k ? k : 1) * sizeof(double));
    if (!md->omega2 || !md->freq_hz || !md->residual) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < k; i++) {
        md->omega2[i] = st->lam[i];
        md->freq_hz[i] = st->lam[i] > 0 ? sqrt(st->lam[i]) / TWO_PI : 0.0;
        md->residual[i] = st->res[i];
    }
    md->phi = st->phi;
    st->phi = NULL;
    md->max_orth_err = st->orth;      /* over all pairs found, the reported ones among them */
    for (int i = 0; i < k; i++)
        if (!(md->residual[i] <= RES_TOL))
            return fh_fail(err, FH_EXIT_FAILED, "modes: mode %d (%.6g Hz) fails its check: relative "
                           "residual %.3g > %.0e", i + 1, md->freq_hz[i], md->residual[i], RES_TOL);
    if (!(md->max_orth_err <= ORTH_TOL))
        return fh_fail(err, FH_EXIT_FAILED, "modes: the modes are not M-orthonormal (error %.3g > %.0e)",
                       md->max_orth_err, ORTH_TOL);
    return 0;
}

int fem_modes_solve_eq(const fem_csc *K, const fem_csc *M, const fem_modes_opts *opts,
                       fem_modes **out, int *bad_eq, fh_error *err)
{
    *out = NULL;
    if (bad_eq) *bad_eq = -1;
    fem_factor *given = opts->factor;
    int rc = validate(K, M, opts, err);
    double c = 0;
    if (!rc) rc = mass_survey(K, M, opts->nev, &c, err);
    if (rc) { if (opts->take_factor) fem_factor_free(given); return FH_EXIT_BADINPUT; }
    double sigma = -c;
    if (opts->has_sigma) sigma = opts->sigma;
    else if (opts->fmin_hz > 0) sigma = 0.99 * pow(TWO_PI * opts->fmin_hz, 2);
    fem_modes *md = calloc(1, sizeof *md);
    if (!md) { if (opts->take_factor) fem_factor_free(given); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    run_state st = { NULL, NULL, NULL, 0, 0, 0, c, 0, opts->block, sigma, given, opts->take_factor,
                     opts->test_drop_mode, NULL, NULL, opts->no_sturm, opts->defer_sturm, opts->factor_opts };
    if (given && (!opts->has_sigma || fem_factor_n(given) != K->n))
        rc = fh_fail(err, FH_EXIT_FAILED, "modes: a factorisation given without its shift, or of another size");
    else if (!given) {
        rc = factor_main(K, M, sigma, st.fopt, &st.F, bad_eq, err);
        st.own = 1;
        md->nfactor = 1;
    }
    if (rc) { if (st.own) fem_factor_free(st.F); free(md); return rc; }
    const fem_factor_stats *fs = fem_factor_get_stats(st.F);
    md->factor_s = fs->analyse_s + fs->factor_s;
    md->factor_method = *fem_factor_get_method(st.F);
    int count0 = sigma <= 0 ? 0 : fs->negative_pivots;
    double t0 = fh_now(), f0 = md->factor_s;
    rc = converge(K, M, count0, opts->nev, opts->quiet, &st, md, err);
    md->lanczos_s = fh_now() - t0 - md->check_s - (md->factor_s - f0);
    if (!rc) rc = report(K, opts, &st, md, err);
    if (st.own) fem_factor_free(st.F);
    free(st.phi);
    free(st.lam);
    free(st.res);
    free(st.order);
    fem_mf_tree_free(st.tree);
    if (rc) { fem_modes_free(md); return rc; }
    *out = md;
    return 0;
}

int fem_modes_solve(const fem_csc *K, const fem_csc *M, const fem_modes_opts *opts,
                    fem_modes **out, fh_error *err)
{
    return fem_modes_solve_eq(K, M, opts, out, NULL, err);
}

void fem_modes_free(fem_modes *md)
{
    if (!md) return;
    free(md->omega2); free(md->freq_hz); free(md->phi); free(md->residual);
    free(md);
}
