/* Natural modes: the lowest eigenpairs of K phi = omega^2 M phi by shift-invert Lanczos
 * on one factorisation of K - sigma*M (CHOLMOD LL^T, or MUMPS LDL^T for an indefinite shift), with every reported pair checked
 * (residual, M-orthonormality, and a Sturm count that nothing below was missed). */
#ifndef FEM_MODES_H
#define FEM_MODES_H
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_sparse.h"
#include "util/fh_error.h"

typedef struct fem_modes_opts {
    int nev;                /* number of modes wanted */
    double sigma;           /* shift in omega^2 units (rad^2/s^2); used when has_sigma */
    int has_sigma;          /* 0: a negative default shift, so free-free models work */
    double fmin_hz, fmax_hz;/* optional range (0 = none): modes outside are not reported */
    int quiet;              /* no progress line */
    fem_factor *factor;     /* optional: the caller's factorisation of K - sigma*M for this
                               opts->sigma (has_sigma must be set), used instead of a new
                               one and left to the caller to free (e.g. the LL^T of K that
                               a static solve already made, with sigma = 0) */
    int take_factor;        /* with factor: the solve may free it as soon as it is done with it
                               (before its Sturm count, so that no two factorisations are held at
                               once), and frees it in any case before returning */
    int test_drop_mode;     /* testing only (0: off): forget found mode number k (1-based) after
                               the first Lanczos run, so that a test can show the Sturm count
                               catching a missed mode (and the solve recovering it) */
    int no_sturm;           /* 1: no Sturm count (sturm_count -1): for a caller whose use of the
                               modes needs no proof that none was missed (fem_reduce's first
                               search); residuals and M-orthonormality are checked as always */
    int defer_sturm;        /* 1: the Sturm shift is chosen (in a clear gap past mode nev, the
                               extra modes converged for it) but no count is taken: sturm_count
                               -1, sturm_shift and sturm_expect say where and what a caller's
                               count must find (fem_sturm_extended.h: one from another system's
                               verified spectrum, or fem_lz_sturm) */
    int block;              /* Lanczos block size, right-hand sides per solve (0: the default,
                               fem_lz_default_block: 4, and 8 from 21 modes on; 1:
                               single-vector Lanczos) */
    const fem_factor_options *factor_opts;  /* the options of the factorisations this solve
                               makes (the Lanczos factor, the Sturm counts' LDL^T); NULL: the
                               defaults. Read during the call only */
} fem_modes_opts;

typedef struct fem_modes {
    int n;                  /* equations */
    int nev;                /* modes found and checked */
    double *omega2;         /* nev eigenvalues omega^2 (ascending) */
    double *freq_hz;        /* nev */
    double *phi;            /* n*nev, mode j at phi + j*n, M-orthonormal (phi^T M phi = I) */
    double *residual;       /* nev: relative residual ||(K - sigma M)^-1 (K phi - omega^2 M phi)||_M
                               / ||phi||_M, i.e. ||K phi - omega^2 M phi|| measured through the
                               shift-invert operator (why not / ||K phi||: fem_lanczos_check.c) */
    double max_orth_err;    /* max |phi_i^T M phi_j - delta_ij| */
    int sturm_count;        /* eigenvalues below the Sturm shift, from LDL^T inertia */
    double sturm_shift;     /* where that count was taken (defer_sturm: is to be taken) */
    int sturm_expect;       /* defer_sturm: the count that proves no mode was missed (the modes
                               found below sturm_shift, those past nev included) */
    int sturm_own_ldlt;     /* 1: the last count was fem_multifrontal's (the LL^T's supernodes), 0: MUMPS';
                               2: no LDL^T, from another system's checked modes (defer_sturm's
                               caller, fem_sturm_extended.h) */
    /* statistics for `make bench` */
    int nsolves, iterations, restarts;
    int nblocks, block;     /* solve calls (block solves), right-hand sides per block */
    int nfactor;            /* factorisations made for this answer (the main one and the Sturm ones) */
    double factor_s, lanczos_s, check_s;
    double sturm_s;         /* of check_s: the Sturm counts */
    double solve_s;         /* of lanczos_s: the block solves */
    fem_factor_method factor_method;   /* how the factor of the solves was last made
                               (fem_factor_get_method; the JSON timing's factor_method) */
} fem_modes;

int fem_modes_solve(const fem_csc *K, const fem_csc *M, const fem_modes_opts *opts,
                    fem_modes **out, fh_error *err);
void fem_modes_free(fem_modes *md);
#endif
