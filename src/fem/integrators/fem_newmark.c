/* Newmark / HHT-alpha direct integration (fem_newmark.h).
 *
 * With a0 = 1/(beta dt^2), a1 = gamma/(beta dt), the Newmark relations read
 *     a_{n+1} = a0 u_{n+1} - A_n,   A_n = a0 u_n + a0 dt v_n + (1/(2 beta) - 1) a_n,
 *     v_{n+1} = a1 u_{n+1} - V_n,   V_n = a1 u_n - (1 - gamma/beta) v_n - dt (1 - gamma/(2 beta)) a_n,
 * and HHT's equation of motion (alpha <= 0; alpha = 0 is Newmark)
 *     M a_{n+1} + (1+alpha)(C v_{n+1} + K u_{n+1}) - alpha (C v_n + K u_n) = (1+alpha) f_{n+1} - alpha f_n
 * becomes K_eff u_{n+1} = r with K_eff = a0 M + (1+alpha)(K + a1 C) and
 *     r = (1+alpha) f_{n+1} - alpha f_n + M A_n + C w + alpha K u_n,   w = (1+alpha) V_n + alpha v_n.
 * For Rayleigh C = ar M + br K this is r = K (br w + alpha u_n) + M (A_n + ar w) + loads: two
 * symmetric mat-vecs, fused into one pass when K and M share a pattern (fem_system's do), and
 * K_eff = cK (K - sigma M) with cK = (1+alpha)(1 + a1 br), sigma = -(a0 + (1+alpha) a1 ar)/cK,
 * which fem_factor_new factorises without our forming it. The prescribed coordinates enter r
 * as the full system's rows would: -M_fp a_p(n+1) - (1+alpha)(C_fp v_p + K_fp u_p)(n+1)
 * + alpha (C_fp v_p + K_fp u_p)(n), with C_fp = ar M_fp + br K_fp (an explicit C has no
 * coupling part). Load shapes b_k with caller-solved amplitudes F_k enter r as
 * (1+alpha) F_k(n+1) b_k - alpha F_k(n) b_k; the first part is added after the solve as
 * F_k (1+alpha) g_k, g_k = K_eff^-1 b_k.
 *
 * Modal damping ratios add the low-rank C_md = U D U^T, U = M Phi (n x k), D = diag(2 zeta_j w_j),
 * which would fill K_eff's pattern: K_eff = A + U D' U^T, D' = (1+alpha) a1 D, is solved by
 * Woodbury with A's factor, K_eff^-1 r = A^-1 r - Z S^-1 U^T A^-1 r, Z = A^-1 U (k solves,
 * once), S = D'^-1 + U^T Z (k x k, Cholesky, once); per step 4 k n flops beyond the solve. */
#include "fem/integrators/fem_newmark.h"
#include "util/progress.h"
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct fem_newmark {
    int n, np;
    const fem_csc *K, *M, *C;
    const fem_coupling *cp;
    fem_csc *owned;                 /* K + (cM/cK) M + ... when an explicit C is given */
    fem_factor *F;
    fem_factor_options fopt;     /* K_eff's factorisation options (fem_newmark_opts.factor_opts) */
    double cK;                      /* K_eff = cK * (factorised matrix) */
    double dt, alpha, beta, gamma, a0, a1, ar, br;
    int fused;                      /* K and M share one pattern */
    double t;
    double *u, *v, *a, *fprev, *fnext;
    double *An, *Vn, *x1, *x2, *w, *r, *cw, *ustar;
    double *up, *vp, *ap, *up1, *vp1, *ap1;
    double *uph1, *uph2, *up_init, *vp_init;   /* u_p at t_{n-1}, t_{n-2}; u_p, v_p at t0 */
    long steps0;                    /* st.steps at init */
    int nshape, cap_shape;
    double **b, **g, *amp;          /* amp: the shapes' amplitudes at t_n */
    int nmd;                        /* modal damping: rank k of C_md */
    double *U, *Z, *S, *dmd, *tk;   /* n*k, n*k, k*k (Cholesky factor), k, k */
    int predicted, initialised;
    fem_newmark_stats st;
};

static double *vec(int n) { return calloc((size_t)(n > 0 ? n : 1), sizeof(double)); }

static int same_pattern(const fem_csc *A, const fem_csc *B)
{
    if (A->n != B->n) return 0;
    if (A->colptr == B->colptr && A->rowind == B->rowind) return 1;
    size_t nnz = fem_csc_nnz(A);
    return nnz == fem_csc_nnz(B) && !memcmp(A->colptr, B->colptr, sizeof(int) * ((size_t)A->n + 1)) &&
           !memcmp(A->rowind, B->rowind, sizeof(int) * nnz);
}

/* y = K x1 + M x2 (both symmetric, upper triangles, one shared pattern): one pass. */
static void symv2(const fem_csc *K, const fem_csc *M, const double *x1, const double *x2, double *y)
{
    int n = K->n;
    const int *cp = K->colptr, *ri = K->rowind;
    const double *kv = K->val, *mv = M->val;
    memset(y, 0, sizeof(double) * (size_t)n);
    for (int j = 0; j < n; j++) {
        double p1 = x1[j], p2 = x2[j], yj = 0;
        for (int p = cp[j]; p < cp[j + 1]; p++) {
            int i = ri[p];
            double k = kv[p], m = mv[p];
            if (i == j) { yj += k * p1 + m * p2; continue; }
            y[i] += k * p1 + m * p2;
            yj += k * x1[i] + m * x2[i];
        }
        y[j] += yj;
    }
}

void fem_newmark_free(fem_newmark *nm)
{
    if (!nm) return;
    fem_factor_free(nm->F);
    fem_csc_free(nm->owned);
    double *vs[] = { nm->u, nm->v, nm->a, nm->fprev, nm->fnext, nm->An, nm->Vn, nm->x1, nm->x2, nm->w,
                     nm->r, nm->cw, nm->ustar, nm->up, nm->vp, nm->ap, nm->up1, nm->vp1, nm->ap1, nm->amp,
                     nm->uph1, nm->uph2, nm->up_init, nm->vp_init };
    for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) free(vs[i]);
    for (int k = 0; k < nm->nshape; k++) { free(nm->b[k]); free(nm->g[k]); }
    free(nm->b); free(nm->g);
    free(nm->U); free(nm->Z); free(nm->S); free(nm->dmd); free(nm->tk);
    free(nm);
}

static int check_opts(const fem_newmark_opts *o, double *beta, double *gamma, fh_error *err)
{
    if (!(o->dt > 0) || !isfinite(o->dt)) return fh_fail(err, FH_EXIT_BADINPUT, "time step dt = %g must be > 0", o->dt);
    if (!(o->hht_alpha >= -1.0 / 3.0 - 1e-12 && o->hht_alpha <= 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "HHT alpha = %g must be in [-1/3, 0]", o->hht_alpha);
    if (!(o->rayleigh_alpha >= 0) || !(o->rayleigh_beta >= 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "Rayleigh damping alpha = %g, beta = %g must be >= 0",
                       o->rayleigh_alpha, o->rayleigh_beta);
    *beta = o->beta; *gamma = o->gamma;
    if (*beta == 0 && *gamma == 0) {
        *beta = (1 - o->hht_alpha) * (1 - o->hht_alpha) / 4;
        *gamma = 0.5 - o->hht_alpha;
    }
    if (!(*beta > 0) || !(*gamma >= 0.5))
        return fh_fail(err, FH_EXIT_BADINPUT, "Newmark beta = %g must be > 0 and gamma = %g >= 1/2", *beta, *gamma);
    return 0;
}

/* Factorises K_eff: a shifted K (Rayleigh) or an explicitly formed matrix (explicit C). Once
 * in fem_newmark_new; again, keeping the ordering, only when fem_newmark_set_dt changes dt. */
static int factorise(fem_newmark *nm, fh_error *err)
{
    double op = 1 + nm->alpha;
    double cK = op * (1 + nm->a1 * nm->br), cM = nm->a0 + op * nm->a1 * nm->ar;
    double t0 = fh_now();
    int bad = -1, rc;
    const fem_csc *A = nm->K, *B = nm->M;
    fem_csc *prev = NULL;            /* explicit C: the previous K_eff, which the factor reads until refactored */
    double sigma = -cM / cK;
    nm->cK = cK;
    if (nm->C) {
        fem_csc *T = fem_csc_add(nm->K, cM / cK, nm->M), *next = T ? fem_csc_add(T, op * nm->a1 / cK, nm->C) : NULL;
        fem_csc_free(T);
        if (!next) return fh_fail(err, FH_EXIT_FAILED, "out of memory forming the effective matrix");
        prev = nm->owned;
        nm->owned = next;
        A = next; B = NULL; sigma = 0.0;
    }
    rc = nm->F ? fem_factor_refactor(nm->F, A, B, sigma, &bad, err)
               : fem_factor_new_opts(A, B, sigma, FEM_FACTOR_LLT, &nm->fopt, &nm->F, &bad, err);
    fem_csc_free(prev);
    if (rc) {
        if (bad >= 0) fh_error_prefix(err, "effective matrix of the time integration (equation %d): ", bad);
        return rc;
    }
    nm->st.factor_s += fh_now() - t0;
    nm->st.nnz_factor = fem_factor_get_stats(nm->F)->nnz_factor;
    return 0;
}

static int modal_setup(fem_newmark *nm, const fem_modes *md, const double *zeta, fh_error *err);

int fem_newmark_new(const fem_csc *K, const fem_csc *M, const fem_coupling *cp, const fem_newmark_opts *o,
                    fem_newmark **out, fh_error *err)
{
    *out = NULL;
    double beta = 0, gamma = 0;
    if (!K || !M || !o) return fh_fail(err, FH_EXIT_FAILED, "fem_newmark_new needs K, M and options");
    if (K->n != M->n || (o->C && o->C->n != K->n))
        return fh_fail(err, FH_EXIT_FAILED, "K, M (and C) differ in size");
    if (cp && cp->neq != K->n) return fh_fail(err, FH_EXIT_FAILED, "the coupling has %d equations, K %d", cp->neq, K->n);
    int rc = check_opts(o, &beta, &gamma, err);
    if (rc) return rc;
    fem_newmark *nm = calloc(1, sizeof *nm);
    if (!nm) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int n = K->n, np = cp ? cp->np : 0;
    nm->n = n; nm->np = np; nm->K = K; nm->M = M; nm->C = o->C; nm->cp = cp;
    nm->fopt = *fem_factor_options_or_default(o->factor_opts);
    nm->dt = o->dt; nm->alpha = o->hht_alpha; nm->beta = beta; nm->gamma = gamma;
    nm->a0 = 1 / (beta * o->dt * o->dt); nm->a1 = gamma / (beta * o->dt);
    nm->ar = o->rayleigh_alpha; nm->br = o->rayleigh_beta;
    nm->fused = same_pattern(K, M);
    double **vs[] = { &nm->u, &nm->v, &nm->a, &nm->fprev, &nm->fnext, &nm->An, &nm->Vn, &nm->x1, &nm->x2,
                      &nm->w, &nm->r, &nm->cw, &nm->ustar };
    for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++)
        if (!(*vs[i] = vec(n))) { fem_newmark_free(nm); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    double **ps[] = { &nm->up, &nm->vp, &nm->ap, &nm->up1, &nm->vp1, &nm->ap1,
                      &nm->uph1, &nm->uph2, &nm->up_init, &nm->vp_init };
    for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++)
        if (!(*ps[i] = vec(np))) { fem_newmark_free(nm); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    if ((rc = factorise(nm, err))) { fem_newmark_free(nm); return rc; }
    double t0 = fh_now();
    if (o->modes && o->modal_zeta && (rc = modal_setup(nm, o->modes, o->modal_zeta, err))) {
        fem_newmark_free(nm);
        return rc;
    }
    nm->st.factor_s += fh_now() - t0;
    *out = nm;
    return 0;
}

/* x = A^-1 y, through the factor of A / cK (A = K_eff without modal damping). y may be x. */
static int solve_base(fem_newmark *nm, const double *y, double *x, int nrhs, fh_error *err)
{
    size_t len = (size_t)nm->n * (size_t)nrhs;
    if (x != y) memcpy(x, y, sizeof(double) * len);
    for (size_t i = 0; i < len; i++) x[i] /= nm->cK;
    return nm->n > 0 ? fem_factor_solve(nm->F, x, x, nrhs, err) : 0;
}

/* x = K_eff^-1 y (Woodbury for the modal damping). y may be x. */
static int solve(fem_newmark *nm, const double *y, double *x, int nrhs, fh_error *err)
{
    double t0 = fh_now();
    int rc = solve_base(nm, y, x, nrhs, err), n = nm->n, k = nm->nmd;
    for (int c = 0; c < nrhs && !rc && k; c++) {
        double *xc = x + (size_t)n * c;
        for (int j = 0; j < k; j++) {
            const double *uj = nm->U + (size_t)n * j;
            double t = 0;
            for (int i = 0; i < n; i++) t += uj[i] * xc[i];
            nm->tk[j] = t;
        }
        if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', k, 1, nm->S, k, nm->tk, k))
            rc = fh_fail(err, FH_EXIT_FAILED, "modal damping: the k x k Woodbury solve failed");
        for (int j = 0; j < k && !rc; j++) {
            const double *zj = nm->Z + (size_t)n * j;
            double t = nm->tk[j];
            for (int i = 0; i < n; i++) xc[i] -= t * zj[i];
        }
    }
    nm->st.solve_s += fh_now() - t0;
    nm->st.solves += nrhs;
    return rc;
}

/* y += C_md w = U D (U^T w). */
static void modal_damping_times(fem_newmark *nm, const double *w, double *y)
{
    int n = nm->n;
    for (int j = 0; j < nm->nmd; j++) {
        const double *uj = nm->U + (size_t)n * j;
        double t = 0;
        for (int i = 0; i < n; i++) t += uj[i] * w[i];
        t *= nm->dmd[j];
        for (int i = 0; i < n; i++) y[i] += t * uj[i];
    }
}

static int modal_factor(fem_newmark *nm, fh_error *err);

/* U = M phi_j and D for the modes with zeta_j > 0; Z = A^-1 U; S = D'^-1 + U^T Z, factorised. */
static int modal_setup(fem_newmark *nm, const fem_modes *md, const double *zeta, fh_error *err)
{
    int n = nm->n, k = 0;
    if (md->n != n) return fh_fail(err, FH_EXIT_FAILED, "modal damping: the modes have %d equations, K %d", md->n, n);
    for (int j = 0; j < md->nev; j++) {
        if (!(zeta[j] >= 0) || !isfinite(zeta[j]))
            return fh_fail(err, FH_EXIT_BADINPUT, "modal damping ratio of mode %d is %g: must be >= 0", j + 1, zeta[j]);
        k += zeta[j] > 0 && md->omega2[j] > 0;
    }
    if (!k) return 0;
    nm->U = malloc(sizeof(double) * (size_t)n * k);
    nm->Z = malloc(sizeof(double) * (size_t)n * k);
    nm->S = calloc((size_t)k * k, sizeof(double));
    nm->dmd = malloc(sizeof(double) * (size_t)k);
    nm->tk = malloc(sizeof(double) * (size_t)k);
    if (!nm->U || !nm->Z || !nm->S || !nm->dmd || !nm->tk)
        return fh_fail(err, FH_EXIT_FAILED, "out of memory for modal damping of rank %d", k);
    int c = 0;
    for (int j = 0; j < md->nev; j++) {
        if (!(zeta[j] > 0 && md->omega2[j] > 0)) continue;
        fem_csc_symv(nm->M, md->phi + (size_t)n * j, nm->U + (size_t)n * c);
        nm->dmd[c++] = 2 * zeta[j] * sqrt(md->omega2[j]);
    }
    nm->nmd = k;
    return modal_factor(nm, err);
}

/* Z = A^-1 U and the Cholesky factor of S = D'^-1 + U^T Z (again after a change of dt). */
static int modal_factor(fem_newmark *nm, fh_error *err)
{
    int n = nm->n, k = nm->nmd;
    if (!k) return 0;
    int rc = solve_base(nm, nm->U, nm->Z, k, err);
    if (rc) return rc;
    memset(nm->S, 0, sizeof(double) * (size_t)k * k);
    double op = (1 + nm->alpha) * nm->a1;
    for (int q = 0; q < k; q++)
        for (int p = q; p < k; p++) {
            const double *up = nm->U + (size_t)n * p, *zq = nm->Z + (size_t)n * q;
            double t = 0;
            for (int i = 0; i < n; i++) t += up[i] * zq[i];
            nm->S[p + (size_t)k * q] = t + (p == q ? 1 / (op * nm->dmd[p]) : 0);
        }
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', k, nm->S, k))
        return fh_fail(err, FH_EXIT_FAILED, "modal damping: the k x k Woodbury matrix is not positive definite");
    return 0;
}

int fem_newmark_add_shape(fem_newmark *nm, const double *b, fh_error *err)
{
    if (nm->nshape == nm->cap_shape) {
        int cap = nm->cap_shape ? 2 * nm->cap_shape : 4;
        double **nb = realloc(nm->b, sizeof *nb * (size_t)cap);
        if (!nb) { fh_fail(err, FH_EXIT_FAILED, "out of memory"); return -1; }
        nm->b = nb;
        double **ng = realloc(nm->g, sizeof *ng * (size_t)cap);
        if (!ng) { fh_fail(err, FH_EXIT_FAILED, "out of memory"); return -1; }
        nm->g = ng;
        double *na = realloc(nm->amp, sizeof *na * (size_t)cap);
        if (!na) { fh_fail(err, FH_EXIT_FAILED, "out of memory"); return -1; }
        nm->amp = na;
        nm->cap_shape = cap;
    }
    int k = nm->nshape;
    double *bk = vec(nm->n), *gk = vec(nm->n);
    if (!bk || !gk) { free(bk); free(gk); fh_fail(err, FH_EXIT_FAILED, "out of memory"); return -1; }
    memcpy(bk, b, sizeof(double) * (size_t)nm->n);
    int rc = solve(nm, bk, gk, 1, err);
    if (rc) { free(bk); free(gk); return -1; }
    nm->b[k] = bk; nm->g[k] = gk; nm->amp[k] = 0.0;
    nm->nshape++;
    return k;
}

int fem_newmark_set_shape(fem_newmark *nm, int k, const double *b, fh_error *err)
{
    if (k < 0 || k >= nm->nshape) return fh_fail(err, FH_EXIT_FAILED, "Newmark: no load shape %d", k);
    if (!nm->predicted) return fh_fail(err, FH_EXIT_FAILED, "fem_newmark_set_shape outside predict and commit");
    memcpy(nm->b[k], b, sizeof(double) * (size_t)nm->n);
    return solve(nm, nm->b[k], nm->g[k], 1, err);
}

static void copy_or_zero(double *dst, const double *src, int n)
{
    if (src) memcpy(dst, src, sizeof(double) * (size_t)n);
    else memset(dst, 0, sizeof(double) * (size_t)(n > 0 ? n : 0));
}

int fem_newmark_init(fem_newmark *nm, double t0, const double *u0, const double *v0, const double *a0,
                     const double *f0, const double *up0, const double *vp0, const double *ap0, fh_error *err)
{
    (void)err;
    nm->t = t0;
    copy_or_zero(nm->u, u0, nm->n);
    copy_or_zero(nm->v, v0, nm->n);
    copy_or_zero(nm->a, a0, nm->n);
    copy_or_zero(nm->fprev, f0, nm->n);
    copy_or_zero(nm->up, up0, nm->np);
    copy_or_zero(nm->vp, vp0, nm->np);
    copy_or_zero(nm->ap, ap0, nm->np);
    copy_or_zero(nm->up_init, up0, nm->np);
    copy_or_zero(nm->vp_init, vp0, nm->np);
    nm->steps0 = nm->st.steps;
    for (int k = 0; k < nm->nshape; k++) nm->amp[k] = 0.0;
    nm->predicted = 0;
    nm->initialised = 1;
    return 0;
}

int fem_newmark_set_amplitudes(fem_newmark *nm, const double *amp0, fh_error *err)
{
    (void)err;
    for (int k = 0; k < nm->nshape; k++) nm->amp[k] = amp0 ? amp0[k] : 0.0;
    return 0;
}

/* The prescribed motion at t_{n+1}, v_p and a_p where not given from the cubic through the
 * latest u_p samples, differentiated at t_{n+1}: on the first two steps the cubic also
 * matches u_p, v_p (and a_p) at t0; from the third on it runs through u_{n-2} .. u_{n+1}
 *     v = (11 u_{n+1} - 18 u_n + 9 u_{n-1} - 2 u_{n-2}) / (6 dt),
 *     a = (2 u_{n+1} - 5 u_n + 4 u_{n-1} - u_{n-2}) / dt^2   (error 11/12 dt^2 u^(4)).
 * Why not the Newmark relations: completing a_p from sampled u_p by them is marginally
 * stable with a double root at -1, so its round-off and truncation errors grow linearly
 * into a sawtooth (hundreds of times a_p after 10^4 steps); the difference formulas carry
 * no history of their own errors. */
static void prescribed_next(fem_newmark *nm, const double *up, const double *vp, const double *ap)
{
    double dt = nm->dt;
    long k = nm->st.steps - nm->steps0 + 1;   /* the step being taken, 1-based since init */
    for (int j = 0; j < nm->np; j++) {
        double u3 = up ? up[j] : 0.0, u2 = nm->up[j], u1 = nm->uph1[j], u0 = nm->uph2[j], v1, a1;
        if (k == 1) {
            double c3 = (u3 - u2 - nm->vp[j] * dt - nm->ap[j] * dt * dt / 2) / (dt * dt * dt);
            v1 = nm->vp[j] + nm->ap[j] * dt + 3 * c3 * dt * dt;
            a1 = nm->ap[j] + 6 * c3 * dt;
        } else if (k == 2) {
            double ui = nm->up_init[j], vi = nm->vp_init[j];
            double d1 = u2 - ui - vi * dt, d2 = u3 - ui - 2 * vi * dt;
            double c3 = (d2 - 4 * d1) / (4 * dt * dt * dt), c2 = (d1 - c3 * dt * dt * dt) / (dt * dt);
            v1 = vi + 4 * c2 * dt + 12 * c3 * dt * dt;
            a1 = 2 * c2 + 12 * c3 * dt;
        } else {
            v1 = (11 * u3 - 18 * u2 + 9 * u1 - 2 * u0) / (6 * dt);
            a1 = (2 * u3 - 5 * u2 + 4 * u1 - u0) / (dt * dt);
        }
        nm->up1[j] = u3;
        nm->vp1[j] = vp ? vp[j] : v1;
        nm->ap1[j] = ap ? ap[j] : a1;
    }
}

/* r -= the prescribed coordinates' share of the alpha-weighted equation (header comment). */
static void coupling_rhs(fem_newmark *nm)
{
    const fem_coupling *c = nm->cp;
    double op = 1 + nm->alpha, al = nm->alpha, ar = nm->ar, br = nm->br;
    for (int j = 0; j < nm->np; j++) {
        double xk = op * (nm->up1[j] + br * nm->vp1[j]) - al * (nm->up[j] + br * nm->vp[j]);
        double xm = nm->ap1[j] + op * ar * nm->vp1[j] - al * ar * nm->vp[j];
        if (xk == 0.0 && xm == 0.0) continue;
        for (int p = c->colptr[j]; p < c->colptr[j + 1]; p++)
            nm->r[c->rowind[p]] -= c->kval[p] * xk + c->mval[p] * xm;
    }
}

int fem_newmark_predict(fem_newmark *nm, const double *f_next, const double *up_next, const double *vp_next,
                        const double *ap_next, fh_error *err)
{
    if (!nm->initialised) return fh_fail(err, FH_EXIT_FAILED, "fem_newmark_predict before fem_newmark_init");
    int n = nm->n;
    double dt = nm->dt, be = nm->beta, ga = nm->gamma, a0 = nm->a0, a1 = nm->a1, al = nm->alpha;
    double op = 1 + al, ca = 1 / (2 * be) - 1, cv = 1 - ga / be, cva = dt * (1 - ga / (2 * be));
    double t0 = fh_now();
    for (int i = 0; i < n; i++) {
        double ui = nm->u[i], vi = nm->v[i], ai = nm->a[i];
        double An = a0 * ui + a0 * dt * vi + ca * ai, Vn = a1 * ui - cv * vi - cva * ai;
        double w = op * Vn + al * vi;
        nm->An[i] = An; nm->Vn[i] = Vn; nm->w[i] = w;
        nm->x1[i] = nm->br * w + al * ui;
        nm->x2[i] = An + nm->ar * w;
    }
    if (nm->fused) symv2(nm->K, nm->M, nm->x1, nm->x2, nm->r);
    else {
        fem_csc_symv(nm->K, nm->x1, nm->r);
        fem_csc_symv(nm->M, nm->x2, nm->cw);
        for (int i = 0; i < n; i++) nm->r[i] += nm->cw[i];
    }
    if (nm->C) {
        fem_csc_symv(nm->C, nm->w, nm->cw);
        for (int i = 0; i < n; i++) nm->r[i] += nm->cw[i];
    }
    if (nm->nmd) modal_damping_times(nm, nm->w, nm->r);
    if (nm->np) {
        prescribed_next(nm, up_next, vp_next, ap_next);
        coupling_rhs(nm);
    }
    nm->st.matvec_s += fh_now() - t0;
    if (f_next) for (int i = 0; i < n; i++) nm->r[i] += op * f_next[i];
    if (al != 0) {
        for (int i = 0; i < n; i++) nm->r[i] -= al * nm->fprev[i];
        for (int k = 0; k < nm->nshape; k++) {
            double s = al * nm->amp[k];
            if (s != 0.0) for (int i = 0; i < n; i++) nm->r[i] -= s * nm->b[k][i];
        }
        copy_or_zero(nm->fnext, f_next, n);
    }
    int rc = solve(nm, nm->r, nm->ustar, 1, err);
    if (rc) return rc;
    nm->predicted = 1;
    return 0;
}

const double *fem_newmark_trial(const fem_newmark *nm) { return nm->ustar; }
double fem_newmark_trial_v(const fem_newmark *nm, int eq) { return nm->a1 * nm->ustar[eq] - nm->Vn[eq]; }
double fem_newmark_trial_a(const fem_newmark *nm, int eq) { return nm->a0 * nm->ustar[eq] - nm->An[eq]; }
double fem_newmark_shape_response(const fem_newmark *nm, int k, int eq) { return (1 + nm->alpha) * nm->g[k][eq]; }
double fem_newmark_dv_du(const fem_newmark *nm) { return nm->a1; }
double fem_newmark_da_du(const fem_newmark *nm) { return nm->a0; }
double fem_newmark_alpha(const fem_newmark *nm) { return nm->alpha; }

int fem_newmark_commit(fem_newmark *nm, const double *amp, fh_error *err)
{
    if (!nm->predicted) return fh_fail(err, FH_EXIT_FAILED, "fem_newmark_commit without fem_newmark_predict");
    int n = nm->n;
    memcpy(nm->u, nm->ustar, sizeof(double) * (size_t)n);
    for (int k = 0; k < nm->nshape; k++) {
        double s = amp ? (1 + nm->alpha) * amp[k] : 0.0;
        if (s != 0.0) for (int i = 0; i < n; i++) nm->u[i] += s * nm->g[k][i];
        nm->amp[k] = amp ? amp[k] : 0.0;
    }
    for (int i = 0; i < n; i++) {
        nm->a[i] = nm->a0 * nm->u[i] - nm->An[i];
        nm->v[i] = nm->a1 * nm->u[i] - nm->Vn[i];
    }
    if (nm->alpha != 0) { double *t = nm->fprev; nm->fprev = nm->fnext; nm->fnext = t; }
    double *s;
    s = nm->uph2; nm->uph2 = nm->uph1; nm->uph1 = s;
    memcpy(nm->uph1, nm->up, sizeof(double) * (size_t)nm->np);
    s = nm->up; nm->up = nm->up1; nm->up1 = s;
    s = nm->vp; nm->vp = nm->vp1; nm->vp1 = s;
    s = nm->ap; nm->ap = nm->ap1; nm->ap1 = s;
    nm->t += nm->dt;
    nm->st.steps++;
    nm->predicted = 0;
    return 0;
}

int fem_newmark_step(fem_newmark *nm, const double *f_next, const double *up_next, const double *vp_next,
                     const double *ap_next, fh_error *err)
{
    int rc = fem_newmark_predict(nm, f_next, up_next, vp_next, ap_next, err);
    return rc ? rc : fem_newmark_commit(nm, NULL, err);
}

int fem_newmark_set_dt(fem_newmark *nm, double dt, fh_error *err)
{
    if (!(dt > 0) || !isfinite(dt)) return fh_fail(err, FH_EXIT_BADINPUT, "time step dt = %g must be > 0", dt);
    if (nm->predicted) return fh_fail(err, FH_EXIT_FAILED, "fem_newmark_set_dt between predict and commit");
    if (dt == nm->dt) return 0;
    nm->dt = dt;
    nm->a0 = 1 / (nm->beta * dt * dt);
    nm->a1 = nm->gamma / (nm->beta * dt);
    int rc = factorise(nm, err);
    if (!rc) {
        double t0 = fh_now();
        rc = modal_factor(nm, err);
        nm->st.factor_s += fh_now() - t0;
    }
    for (int k = 0; k < nm->nshape && !rc; k++) rc = solve(nm, nm->b[k], nm->g[k], 1, err);
    /* the u_p difference formulas restart from the current state */
    nm->steps0 = nm->st.steps;
    memcpy(nm->up_init, nm->up, sizeof(double) * (size_t)nm->np);
    memcpy(nm->vp_init, nm->vp, sizeof(double) * (size_t)nm->np);
    return rc;
}

double fem_newmark_dt(const fem_newmark *nm) { return nm->dt; }
double fem_newmark_time(const fem_newmark *nm) { return nm->t; }
const double *fem_newmark_u(const fem_newmark *nm) { return nm->u; }
const double *fem_newmark_v(const fem_newmark *nm) { return nm->v; }
const double *fem_newmark_a(const fem_newmark *nm) { return nm->a; }
const double *fem_newmark_up(const fem_newmark *nm) { return nm->up; }
const double *fem_newmark_vp(const fem_newmark *nm) { return nm->vp; }
const double *fem_newmark_ap(const fem_newmark *nm) { return nm->ap; }

int fem_newmark_reactions(const fem_newmark *nm, double *r_p, fh_error *err)
{
    const fem_coupling *c = nm->cp;
    if (!c) return fh_fail(err, FH_EXIT_FAILED, "reactions asked of an integrator without prescribed coordinates");
    int np = c->np;
    double ar = nm->ar, br = nm->br;
    for (int j = 0; j < np; j++) {
        double s = 0;
        for (int p = c->colptr[j]; p < c->colptr[j + 1]; p++) {
            int i = c->rowind[p];
            s += c->kval[p] * (nm->u[i] + br * nm->v[i]) + c->mval[p] * (nm->a[i] + ar * nm->v[i]);
        }
        for (int q = 0; q < np; q++) {
            size_t at = (size_t)j + (size_t)np * q;
            s += c->Kpp[at] * (nm->up[q] + br * nm->vp[q]) + c->Mpp[at] * (nm->ap[q] + ar * nm->vp[q]);
        }
        r_p[j] = s;
    }
    return 0;
}

const fem_newmark_stats *fem_newmark_get_stats(const fem_newmark *nm) { return &nm->st; }
fem_factor *fem_newmark_factor(const fem_newmark *nm) { return nm->F; }
