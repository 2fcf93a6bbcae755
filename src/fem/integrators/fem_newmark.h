/* Direct implicit time integration of the linear structure
 *     M a + C v + K u = f(t)        (free equations, neq)
 * by Newmark's method (average acceleration beta = 1/4, gamma = 1/2 by default) or HHT-alpha
 * (Hilber-Hughes-Taylor, alpha in [-1/3, 0), beta = (1 - alpha)^2 / 4, gamma = 1/2 - alpha),
 * with a constant step dt. C = rayleigh_alpha M + rayleigh_beta K (+ an optional explicit C,
 * which acts on the free equations only: it has no coupling part to prescribed coordinates).
 *
 * The effective matrix K_eff = (1 + alpha)(K + a1 C) + a0 M (alpha = 0 for Newmark,
 * a0 = 1/(beta dt^2), a1 = gamma/(beta dt)) is factorised ONCE, in fem_newmark_new (and again
 * only if the caller changes dt, fem_newmark_set_dt); a step is
 * one solve with that factor plus symmetric sparse mat-vecs, nothing refactorised, nothing
 * dense of size n.
 *
 * Enforced motion: optionally np prescribed coordinates coupled to the free equations
 * through a fem_coupling (fem_coupling.h); each step takes their u_p, v_p, a_p at t_{n+1}
 * (v_p, a_p may be NULL: then they are differentiated from the latest u_p samples, second
 * order in dt (fem_newmark.c says why not by the Newmark relations); give them where known).
 *
 * Two-way coupling to another model (the hoist): load shapes b_k (neq) with amplitudes not
 * known until the step's end. fem_newmark_add_shape() precomputes g_k = K_eff^-1 b_k once;
 * a step is then fem_newmark_predict() (one solve: the trial u* with every shape at zero
 * amplitude), the caller's own equation for the amplitudes F_k using
 *     u_{n+1} = u* + sum_k F_k (1 + alpha) g_k,   v_{n+1} = v* + a1 (u_{n+1} - u*),
 * (fem_newmark_trial, fem_newmark_shape_response, fem_newmark_dv_du), then
 * fem_newmark_commit(F). fem_newmark_step() is predict + commit with all amplitudes 0.
 *
 * The object follows SUNDIALS' shape: create, (add shapes), init, step, read, free. */
#ifndef FEM_NEWMARK_H
#define FEM_NEWMARK_H
#include "fem/eigensolver/fem_modes.h"
#include "fem/fem_coupling.h"
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_sparse.h"
#include "util/fh_error.h"

typedef struct fem_newmark_opts {
    double dt;                   /* step [s], > 0 */
    double hht_alpha;            /* 0: Newmark; [-1/3, 0): HHT-alpha */
    double beta, gamma;          /* Newmark parameters; 0, 0: the defaults above */
    double rayleigh_alpha;       /* [1/s] */
    double rayleigh_beta;        /* [s] */
    const fem_csc *C;            /* optional explicit damping matrix (upper triangle), or NULL */
    /* Optional modal damping ratios: C += M Phi diag(2 zeta_j w_j) Phi^T M over the modes
       with zeta_j > 0 (modes M-orthonormal, of the same K, M; borrowed only during
       fem_newmark_new). A low-rank term kept out of K_eff's pattern (Woodbury with K_eff's
       factor: k extra solves once, O(k n) a step); no coupling part. */
    const fem_modes *modes;
    const double *modal_zeta;    /* modes->nev ratios, or NULL */
    const fem_factor_options *factor_opts;   /* K_eff's factorisation (NULL: the defaults);
                                    copied by fem_newmark_new, kept for every refactorisation */
} fem_newmark_opts;

typedef struct fem_newmark_stats {
    double factor_s;             /* analyse + factorise K_eff (and the modal damping's setup) */
    double solve_s;              /* accumulated over the solves (steps and add_shape) */
    double matvec_s;             /* accumulated: the step's right-hand side (mat-vecs, coupling) */
    long steps, solves;
    double nnz_factor;
} fem_newmark_stats;

typedef struct fem_newmark fem_newmark;

/* K, M: the free-free system (upper triangles); cp: the enforced-motion coupling or NULL.
 * The matrices are borrowed and must outlive the integrator. */
int fem_newmark_new(const fem_csc *K, const fem_csc *M, const fem_coupling *cp, const fem_newmark_opts *o,
                    fem_newmark **out, fh_error *err);
void fem_newmark_free(fem_newmark *nm);

/* A load shape with an amplitude solved by the caller each step; returns its index k, or
 * -1 with err set. One solve, once. Its amplitude at t0 is 0 unless fem_newmark_set_amplitudes. */
int fem_newmark_add_shape(fem_newmark *nm, const double *b, fh_error *err);

/* Shape k's vector replaced by b (neq) and g_k solved again (one solve): a moving coupling
 * point. Between predict and commit only, so that HHT's -alpha F_k(n) b_k term, which
 * predict takes, is the previous step's vector and the new one enters with F_k(n+1). */
int fem_newmark_set_shape(fem_newmark *nm, int k, const double *b, fh_error *err);

/* Initial state at t0: u0, v0, a0 (neq; NULL = zero), f0 the load at t0 (NULL = zero),
 * up0, vp0, ap0 the prescribed coordinates (NULL = zero). The caller starts from a state in
 * equilibrium (M a0 + C v0 + K u0 = f0 - coupling terms); it is not solved for here. */
int fem_newmark_init(fem_newmark *nm, double t0, const double *u0, const double *v0, const double *a0,
                     const double *f0, const double *up0, const double *vp0, const double *ap0, fh_error *err);

/* The shapes' amplitudes at t0 (nshape; NULL = zero), after init: HHT weights the previous
 * step's amplitude, so a start from a loaded state (a pre-tensioned rope) must say it. */
int fem_newmark_set_amplitudes(fem_newmark *nm, const double *amp0, fh_error *err);

/* f_next: the load at t_{n+1} (neq; NULL = zero), excluding the shapes. */
int fem_newmark_predict(fem_newmark *nm, const double *f_next, const double *up_next, const double *vp_next,
                        const double *ap_next, fh_error *err);
const double *fem_newmark_trial(const fem_newmark *nm);             /* u* (neq) */
/* v* and a* at one equation: v_{n+1} = v* + a1 (u_{n+1} - u*), a_{n+1} = a* + a0 (u_{n+1} - u*). */
double fem_newmark_trial_v(const fem_newmark *nm, int eq);
double fem_newmark_trial_a(const fem_newmark *nm, int eq);
/* u_{n+1} per unit amplitude of shape k at equation eq ((1 + alpha) g_k[eq]). */
double fem_newmark_shape_response(const fem_newmark *nm, int k, int eq);
double fem_newmark_dv_du(const fem_newmark *nm);                     /* a1 = gamma / (beta dt) */
double fem_newmark_da_du(const fem_newmark *nm);                     /* a0 = 1 / (beta dt^2) */
double fem_newmark_alpha(const fem_newmark *nm);                     /* HHT alpha (0: Newmark) */
/* amp: nshape amplitudes at t_{n+1} (NULL = all zero). Advances t by dt. */
int fem_newmark_commit(fem_newmark *nm, const double *amp, fh_error *err);
int fem_newmark_step(fem_newmark *nm, const double *f_next, const double *up_next, const double *vp_next,
                     const double *ap_next, fh_error *err);

/* A new constant step from now on (e.g. halved around an event the caller locates): K_eff is
 * factorised again on the same ordering (fem_factor_refactor), the shapes' g_k and the modal
 * damping's Woodbury terms recomputed; the state is kept. Not between predict and commit. */
int fem_newmark_set_dt(fem_newmark *nm, double dt, fh_error *err);
double fem_newmark_dt(const fem_newmark *nm);
double fem_newmark_time(const fem_newmark *nm);
const double *fem_newmark_u(const fem_newmark *nm);
const double *fem_newmark_v(const fem_newmark *nm);
const double *fem_newmark_a(const fem_newmark *nm);
/* The prescribed coordinates' u_p, v_p, a_p at the current time (np), as given or as
 * differentiated from the u_p samples. */
const double *fem_newmark_up(const fem_newmark *nm);
const double *fem_newmark_vp(const fem_newmark *nm);
const double *fem_newmark_ap(const fem_newmark *nm);
/* Reactions at the prescribed coordinates (np) for the current state: the forces the
 * supports apply, K_pf u + K_pp u_p + C_pf v + C_pp v_p + M_pf a + M_pp a_p (C: the Rayleigh
 * part). Instantaneous: with Newmark the whole system balances at every step, r + f =
 * M_full a + C_full v + K_full u summed over any rigid motion; under HHT it is the
 * alpha-weighted equation that balances (tests/test_newmark_cantilever.c, zbalance). */
int fem_newmark_reactions(const fem_newmark *nm, double *r_p, fh_error *err);
const fem_newmark_stats *fem_newmark_get_stats(const fem_newmark *nm);
/* The factor of K_eff / c (c = (1 + alpha)(1 + a1 rayleigh_beta); without modal damping's
 * low-rank term), for solves of one's own (a bench); borrowed. */
fem_factor *fem_newmark_factor(const fem_newmark *nm);
#endif
