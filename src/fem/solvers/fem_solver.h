/* Sparse symmetric factorisation of A = K - sigma*M, one interface over two libraries:
 * LLT is CHOLMOD's supernodal Cholesky (A positive definite): CHOLMOD's analysis and
 * factor, the numeric factorisation our multifrontal one on its supernodes
 * (fem_multifrontal.h) unless that refuses a pivot; LDLT is MUMPS' multifrontal
 * LDL^T with pivoting (A may be indefinite; it gives the inertia; the Sturm counts go to
 * fem_inertia_tree first, fem_inertia.h). One factorisation
 * serves many solves (a static step's load cases, every Lanczos iteration, a whole
 * constant-step transient). The ordering is analysed once per pattern (fem_factor_options
 * below; by default the better of AMD and METIS for the LLT, MUMPS' choice for the LDLT) and
 * fem_factor_refactor() keeps that analysis for another shift of the same pattern.
 *
 * Sizes: the LL^T goes through CHOLMOD's long-integer interface (cholmod_l_*) when the
 * analysis finds its factor too large for int indices, so a factor of more than 2^31
 * entries works; K and M themselves keep int indices (fem_sparse.h says
 * why). Before the numeric factorisation the symbolic analysis' prediction of the factor
 * and its workspace is held against the memory available (fem_factor_options), and a model
 * that will not fit is refused with its sizes instead of failing inside the library.
 *
 * In the MPI build (make MPI=1, FH_MPI) with more than one rank, both kinds go to the
 * distributed MUMPS across all ranks (fem_mpi.h); the interface is the same.
 *
 * When there is no shift (M NULL or sigma 0) K itself is factorised in place: it must
 * stay alive, unchanged, while the factor is made and re-factorised; solves do not read
 * it (a study frees the bare K and keeps solving with its LL^T, fem_bordered.h). */
#ifndef FEM_SOLVER_H
#define FEM_SOLVER_H
#include "fem/solvers/fem_sparse.h"
#include "util/fh_error.h"

typedef struct fem_factor fem_factor;

typedef enum {
    FEM_FACTOR_LLT,    /* supernodal Cholesky: A must be positive definite */
    FEM_FACTOR_LDLT    /* multifrontal LDL^T with pivoting (MUMPS): A may be indefinite; gives
                          the inertia; a singular A is FH_EXIT_BADINPUT */
} fem_factor_kind;

/* Fill-reducing orderings (the --ordering option of modes and static). */
typedef enum {
    FEM_ORDER_AMD = 0,    /* approximate minimum degree */
    FEM_ORDER_METIS,      /* METIS nested dissection of the graph */
    FEM_ORDER_NESDIS,     /* CHOLMOD's own nested dissection (METIS bisection + CAMD); the
                             LDLT (MUMPS) has none and uses METIS */
    FEM_ORDER_BEST        /* the default. LLT: CHOLMOD's strategy, AMD and then, when AMD
                             fills much (nnz(L) >= 5 nnz(A) and flops >= 500 nnz(L)), METIS,
                             the one of least fill kept; LDLT: MUMPS' automatic choice. Neither
                             AMD nor METIS wins everywhere: AMD on the crane bridges (full
                             bridge 125 GFLOP against METIS' 176), METIS on square plates (68
                             against 86); trying both costs the second ordering's analysis
                             time (bench/bench_ordering.c, docs/ordering.md) */
} fem_ordering;

/* Which code solves with a supernodal LL^T (bench/bench_solve_bw.c): FEM_SOLVE_OWN, the
 * default, fehybrid's supernodal substitutions over CHOLMOD's factor (fem_supersolve.h: the
 * factor streamed once per pass for up to 8 right-hand sides by SIMD kernels, on 1 or 2
 * threads; it falls back on CHOLMOD's when out of memory), or FEM_SOLVE_CHOLMOD,
 * cholmod_solve2 on fem_blas_solve_threads BLAS threads. */
typedef enum { FEM_SOLVE_OWN = 0, FEM_SOLVE_CHOLMOD = 1 } fem_solve_code;

/* A factor's options, copied into it when it is made (fem_factor_new_opts,
 * fem_factor_new_last), so that two factors of one process may differ and a factor keeps
 * what it was made with, refactorisations included. The process holds none: whoever makes a
 * factor, a Sturm count or an integrator hands its options down with the call (the modes'
 * fem_modes_opts.factor_opts, fem_newmark_opts, fem_transient_opts, fem_reduce_opts,
 * fem_static_factorise, fem_inertia; the pipeline's study, transient and modes options),
 * and the CLI fills one from its command line (and the case's [structure] ordering). NULL
 * everywhere means the defaults: fem_factor_new takes them. Start from FEM_FACTOR_DEFAULTS
 * or fill with designated initialisers: 0 is the default of every field but the ordering
 * (FEM_ORDER_BEST). */
typedef struct fem_factor_options {
    fem_ordering ordering;
    double mem_available;  /* bytes the factorisation may use; 0: the environment variable
                              FEHYBRID_MEM_AVAILABLE (bytes, or with a suffix K, M, G), else
                              /proc/meminfo's MemAvailable; no check where none is known */
    int index64;           /* 1: CHOLMOD's long (64-bit) interface even where int indices do
                              (tests, measurements). 0: int, and long
                              only for a factor too large for it */
    int ooc;               /* the LLT out of core (MUMPS, factors on disk; docs/ooc.md): 0 auto
                              (chosen when the in-core factor will not fit and the out-of-core
                              one will), 1 always (--ooc), -1 never */
    const char *scratch;   /* folder for the out-of-core factor files (NULL: $FEHYBRID_SCRATCH,
                              else $TMPDIR, else /tmp); a private fehybrid-ooc-XXXXXX is made in
                              it and removed on exit, on error and on SIGINT/SIGTERM/SIGHUP */
    double lanczos_vectors;/* n-vectors of doubles the caller holds beside a shifted factor (the
                              Lanczos basis and its companions: fem_lz_memory_vectors), counted
                              by the fit check when M is given; 0: FEM_FIT_LANCZOS_DEFAULT */
    fh_warn_sink note;     /* told (one line) when a factorisation goes out of core and why; the
                              CLI prints it on stderr */
    fem_solve_code solve;  /* who solves with an in-core supernodal LL^T (FEM_SOLVE_OWN default) */
    int solve_threads;     /* the own solve's threads, 1 or 2 (0: 2) */
} fem_factor_options;
/* The defaults, as an initialiser: fem_factor_options o = FEM_FACTOR_DEFAULTS; */
#define FEM_FACTOR_DEFAULTS { .ordering = FEM_ORDER_BEST }
#define FEM_FIT_LANCZOS_DEFAULT 186   /* fem_lz_memory_vectors(20, 4), src/fem/eigensolver/fem_lanczos.h */

/* How a factor's last successful factorisation was made, for reports (the modes' JSON
 * timing, fem_modes.factor_method): method "multifrontal_in_core", "cholmod_in_core",
 * "mumps_in_core" or "mumps_out_of_core" ("none" before any succeeded), and for the last:
 * the scratch bytes its factor files took, and the bytes the fit check counted. A record of
 * the factor, not of the process: two factors made side by side each report their own. */
typedef struct fem_factor_method {
    const char *method;
    double scratch_bytes;
    double mem_counted;
} fem_factor_method;

/* The options a factorisation reads: o, or the defaults where o is NULL (FEM_FACTOR_DEFAULTS:
 * the best ordering, memory from the environment, in core unless it will not fit, the own
 * solve on two threads). */
const fem_factor_options *fem_factor_options_or_default(const fem_factor_options *o);
/* "amd", "metis", "nesdis", "best" <-> the enum; parse returns 0, or -1 for another name. */
int fem_ordering_parse(const char *s, fem_ordering *o);
const char *fem_ordering_name(fem_ordering o);

typedef struct fem_factor_stats {
    double analyse_s, factor_s;   /* wall times */
    double flops;                 /* floating-point operations of the numeric factorisation */
    double nnz_factor;            /* entries in the factor */
    int ordering;                 /* LLT: CHOLMOD's ordering code actually used */
    double mem_needed;            /* bytes the numeric factorisation was predicted to need */
    int negative_pivots;          /* LDLT only: negative eigenvalues of A (Sturm count) */
    int zero_pivot_col;           /* column of a zero/negative pivot that stopped it, -1 if none */
    double min_pivot_ratio;       /* LLT: min over columns of L_jj^2 / |A_jj|; a value near machine
                                     precision means a (near-)mechanism. LDLT: +inf (not surveyed) */
    int min_pivot_col;            /* the column (original numbering) where that minimum is */
    /* LLT, for the bandwidth bound of a solve (bench/): the entries one triangular solve reads
       (each supernode's lower trapezoid, amalgamation zeros included), the bytes of index
       structure it reads (row indices of the rows below each diagonal block, and the
       supernode, row-pointer and value-pointer arrays), the number of supernodes */
    double solve_entries, solve_index_bytes;
    int nsuper;
    int own_ldlt;                 /* Sturm count: 1 when counted by fem_multifrontal (the LL^T's supernodes),
                                     0 by MUMPS */
} fem_factor_stats;

/* The one rule for "the factorised matrix is (numerically) singular: a mechanism", used by
 * the static solve (K) and the modes' Cholesky (K + c M), on the pivot ratio
 * r_j = L_jj^2 / |A_jj| of the LL^T.
 *
 * Why that quantity: r_j is the j-th pivot of the Jacobi-scaled matrix D^-1/2 A D^-1/2
 * (D = diag A), so it depends neither on the units nor on how stiff one part is beside
 * another (1e9 N/m wheels beside a 3 mm plate), only on how nearly singular the model is.
 *  - A supported model: every pivot of a positive definite matrix is at least its lowest
 *    eigenvalue, and the scaled matrix has trace n, so its highest eigenvalue is >= 1:
 *    r_min >= 1/cond. Conversely r_min < RATIO proves that the scaled condition number
 *    exceeds 1/RATIO, i.e. that the answers have lost more than log10(1/RATIO) of their 16
 *    digits, in any units (van der Sluis: no other diagonal scaling is better by more than
 *    a factor n).
 *  - A mechanism: the exact pivot is 0 and the computed one is round-off, about
 *    n_j * eps * (the stiffness disparity along the free motion): measured 7e-15 to
 *    6.5e-13 on S4 plates of 2 to 5 mm on 1e9 to 3.3e9 N/m wheels, most breaking down
 *    outright (a negative pivot); only disparities of 1e12 (1e12 N/m on a 1 mm plate)
 *    reached 2e-9.
 *  - What legitimate models reach: r_min = 8e-5 for the bridge meshes (coarse and medium,
 *    static and modes), 2e-6 to 4e-5 for wheel-supported plates of 1 to 5 mm. The modes'
 *    K + c M of a model with a free rigid motion carrying mass m has r ~ c m / K_jj, for a
 *    free steel plate about 1.6e-8 per square metre of plate (any thickness).
 * 1e-10 sits four orders below the stiff crane models, two below a free 1 m^2 plate's rigid
 * modes, and two to three above the round-off of mechanisms in models whose stiffnesses span
 * ~1e4. It leans towards calling a mechanism: one that slips through gives a static answer
 * that is silently wrong, while a false alarm is loud. What it refuses that might be meant:
 * models with a scaled condition above 1e10 (fewer than 6 digits left), and, in a modes
 * analysis, free-floating steel plates smaller than about 70 cm^2.
 * tests/test_mechanism_stiff_wheels.c holds the rule to a 3 mm plate on 1e9 N/m wheels,
 * supported, with supports removed, and with a massless wheel bracket held by 0.01 N/m
 * (r = 1e-11: refused by both analyses). */
#define FEM_MECHANISM_PIVOT_RATIO 1e-10

/* Factorises K - sigma*M (M may be NULL: factorises K) under the default options. On failure, err says so and, for
 * a matrix that is not positive definite under LLT, the column where it broke down is in
 * *bad_col (if bad_col is not NULL) so the caller can name the node and DOF. */
int fem_factor_new(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind,
                   fem_factor **out, int *bad_col, fh_error *err);
/* The same with this factor's own options (NULL: the defaults). */
int fem_factor_new_opts(const fem_csc *K, const fem_csc *M, double sigma, fem_factor_kind kind,
                        const fem_factor_options *o, fem_factor **out, int *bad_col, fh_error *err);
/* The same LL^T with the nlast equations `last` ordered after all others (CHOLMOD's CAMD,
 * a constraint set of their own; no AMD/METIS choice), so that a change confined to their
 * rows touches only the factor's last dense block (fem_bordered.h refactorises just that
 * block for a study's models built on the bare bridge: on the full bridge, the trolley's
 * 63 rows cost no fill, 1.987e8 entries and 125 GFLOP either way). Out of core or MUMPS
 * factors ignore `last`. */
int fem_factor_new_last(const fem_csc *K, const fem_csc *M, double sigma, const int *last, int nlast,
                        const fem_factor_options *o, fem_factor **out, int *bad_col, fh_error *err);
/* The trailing r x r lower block of an in-core supernodal LL^T when its last r columns lie in
 * its last supernode with nothing below it (a dense block): cols[j] (r of them) points into
 * the factor's own values at the diagonal of the block's column j, its r - j entries down
 * to the last row side by side (writable, for fem_bordered.c's swaps), and tail_eq[k] is
 * the equation (original numbering) of the k-th of those columns. The values then stay
 * where they are for the factor's life (solves read them as they are). 0, or -1 where the
 * factor has no such block. */
int fem_factor_tail(fem_factor *F, int r, double **cols, int *tail_eq);
/* Re-factorises K - sigma*M (a new shift, or new values of K and M), keeping the analysis
 * when the pattern is the previous one's, re-analysing otherwise; K must have the
 * factor's number of equations. Failure (err and, for a matrix that is not positive
 * definite under LLT, *bad_col as in fem_factor_new) leaves the factor UNUSABLE, never
 * dangling: fem_factor_solve refuses (FH_EXIT_FAILED, nothing written to X) until a later
 * fem_factor_refactor succeeds, which makes it usable again (a failed refactor is a
 * clean state to retry from, e.g. with another shift); fem_factor_n, fem_factor_usable,
 * fem_factor_get_stats (where it broke down) and fem_factor_free always work. */
int fem_factor_refactor(fem_factor *F, const fem_csc *K, const fem_csc *M, double sigma,
                        int *bad_col, fh_error *err);
/* 1 when the last (re)factorisation succeeded and solves are allowed. */
int fem_factor_usable(const fem_factor *F);
/* The column (original numbering) of a mechanism by that rule, or -1: the smallest pivot
 * ratio of a successful LL^T when it is below FEM_MECHANISM_PIVOT_RATIO. An LDL^T is not
 * surveyed (-1): there an exactly singular matrix is already an error. */
int fem_factor_mechanism_col(const fem_factor *F);
/* Solves A X = B for nrhs right-hand sides stored column after column (n*nrhs). X may be B.
 * Refused (FH_EXIT_FAILED) on a factor whose last factorisation failed. */
int fem_factor_solve(fem_factor *F, const double *B, double *X, int nrhs, fh_error *err);
/* OpenBLAS threads for what follows; returns the previous count, to restore with the same
 * call. n <= 0: the count the program started with, which the factorisations use; solves
 * use 1 (fem_solver.c says why), and so does the Lanczos vector work (fem_lanczos.c). */
int fem_blas_threads(int n);
/* The BLAS threads CHOLMOD's solves use (1 unless changed; n <= 0 only asks); returns the previous. */
int fem_blas_solve_threads(int n);
/* This factor's solve from now on (its options' solve and solve_threads; threads <= 0 keeps
 * them); returns the code before. For tests and benches that hold one way against the other. */
fem_solve_code fem_factor_set_solve(fem_factor *F, fem_solve_code code, int threads);
/* The symbolic analysis alone of A's LL^T under ordering o (no numeric factorisation, no
 * memory check): fills st's analyse_s, ordering, nnz_factor, flops and mem_needed. For the
 * ordering bench and tests. */
int fem_factor_predict(const fem_csc *A, fem_ordering o, fem_factor_stats *st, fh_error *err);
/* order[k] = the equation the LL^T eliminated k-th (its fill-reducing ordering, n entries):
 * 0; -1 for a factor that has none (an LDLT, MUMPS). It orders every matrix of K - sigma*M's
 * pattern, e.g. the Sturm count's (fem_inertia_ordered). */
int fem_factor_order(const fem_factor *F, int *order);
/* The LL^T's supernodes and order, copied (fem_multifrontal.h: the Sturm count's fronts); NULL for
 * a factor that is not CHOLMOD's supernodal LL^T (a factor made by fem_factor_from_ops: its
 * ops' tree, e.g. a bordered factor's, fem_bordered.h), or when out of memory. */
struct fem_mf_tree *fem_factor_tree(const fem_factor *F);
/* The supernodal tree of A's own pattern from an analysis of it alone (no values read, no
 * numeric factorisation): o's ordering (NULL: the defaults), AMD for "best". For a Sturm
 * count whose factor's tree does not fit its matrix well. NULL on failure. */
struct fem_mf_tree *fem_factor_analysed_tree(const fem_csc *A, const fem_factor_options *o);
const fem_factor_stats *fem_factor_get_stats(const fem_factor *F);
/* How F's last successful factorisation was made (see fem_factor_method); a factor made by
 * fem_factor_from_ops reports what its ops->method says ("none" without one). */
const fem_factor_method *fem_factor_get_method(const fem_factor *F);
int fem_factor_n(const fem_factor *F);
/* A factor whose solves another module makes (fem_bordered.h: a matrix that differs from a
 * factorised one in a few rows and columns): fem_factor_solve calls ops->solve, and
 * fem_factor_order ops->order (NULL: no order); fem_factor_free calls ops->free(ctx). The
 * stats are the caller's (its own set-up time in factor_s). NULL when out of memory (ctx
 * is then the caller's to free). Refactorising such a factor is refused. */
typedef struct fem_factor_ops {
    int (*solve)(void *ctx, const double *B, double *X, int nrhs, fh_error *err);
    int (*order)(const void *ctx, int *order);
    void (*free)(void *ctx);
    struct fem_mf_tree *(*tree)(const void *ctx);   /* fem_factor_tree; NULL: none */
    const fem_factor_method *(*method)(const void *ctx);   /* fem_factor_get_method; NULL: "none" */
} fem_factor_ops;
fem_factor *fem_factor_from_ops(int n, const fem_factor_ops *ops, void *ctx, const fem_factor_stats *st);
/* The ctx of a factor made by fem_factor_from_ops with these very ops, else NULL. */
void *fem_factor_ops_ctx(const fem_factor *F, const fem_factor_ops *ops);
void fem_factor_free(fem_factor *F);
#endif
