/* Private to fem_solver.c and fem_solver_analyse.c: the factor's state, and the few steps
 * both files take on it. Why two files: the analysis (the ordering, the symbolic
 * factorisation, the fit check and the out-of-core fallback it may choose) is one decision
 * made before any value is computed; fem_solver.c keeps the factor's life: the numeric
 * factorisations, the solves and what the rest of the program asks of a factor. */
#ifndef FEM_SOLVER_INT_H
#define FEM_SOLVER_INT_H
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_solver_mumps.h"
#include "fem/solvers/fem_solver_ooc.h"
#include "fem/solvers/fem_supersolve.h"
#include <cholmod.h>

/* The LL^T's values in the own solve's packed layout (fem_ss_pack): an array of its own,
 * taken out of CHOLMOD's factor, which meanwhile holds no values (xtype CHOLMOD_PATTERN, x
 * NULL: a symbolic factor as far as any cholmod_* call can tell, never one whose values
 * read as garbage), and given back to it, unpacked, before CHOLMOD reads or refactorises
 * it. The array is CHOLMOD's own allocation moved across (packed in place, then shrunk), so
 * packing costs no second copy of the factor. */
typedef struct fem_packed_factor {
    double *x;               /* the packed values, NULL when L holds its values itself */
    size_t size;             /* doubles allocated at x */
    size_t full;             /* CHOLMOD's xsize, for the way back */
} fem_packed_factor;

struct fem_factor {
    cholmod_common c;
    cholmod_factor *L;
    fem_factor_kind kind;
    fem_csc *owned;          /* K - sigma*M when a copy was needed */
    const fem_csc *A;        /* the matrix factorised (owned or the caller's K) */
    cholmod_sparse view;     /* CHOLMOD header over A (or lp, li) and A's values */
    SuiteSparse_long *lp, *li;/* wide: A's pattern in 64-bit indices */
    int wide;                /* CHOLMOD's long interface is the one in use (c, L, X, Y, E) */
    cholmod_dense *X, *Y, *E;/* solve workspaces reused across solves */
    fem_ss *ss;              /* the own supernodal solve's plan for L's pattern (made at the first solve) */
    fem_packed_factor pk;    /* the values the own solve reads, out of L (pk.x NULL: none) */
    int layout_fixed;        /* pointers into L's values are out (fem_factor_tail): never moved again */
    int metis_given;         /* L's order is METIS' on the equations' blocks (analyze_best_blocks) */
    fem_mumps *mu;           /* LDLT: the indefinite factorisation */
    fem_ooc *ooc;            /* LLT out of core (MUMPS; fem_solver_ooc.h), else NULL */
    const fem_factor_ops *ops;/* solves made by another module (fem_factor_from_ops), else NULL */
    void *ops_ctx;
    int *last, nlast;        /* equations the LL^T orders last (fem_factor_new_last), else 0 */
    double ooc_cap;          /* its working-memory cap, bytes (ICNTL(23)) */
    double held, later;      /* bytes of K, M, K - sigma M; of the Lanczos basis (fit check) */
    const fem_csc *pend_K, *pend_M;/* owned's values still to be made, K - pend_sigma M (only
                                during the call that formed it: fem_factor_fill_values) */
    double pend_sigma;
    fem_factor_options opt;  /* this factor's options, copied when it was made */
    fem_factor_stats st;
    fem_factor_method method; /* how its last successful factorisation was made (fem_factor_get_method) */
    int n;                   /* equations, fixed for the factor's life */
    int use_mumps;           /* LDLT, or any kind across several MPI ranks */
    int analysed;            /* the analysis (L's symbolic part, or MUMPS') is that of A's pattern */
    int ok;                  /* the last (re)factorisation succeeded: solves are allowed */
    int own_numeric;         /* the last LL^T's values are our multifrontal one's (own_numeric) */
    int numeric_threads;     /* the threads its last multifrontal LL^T ran on (fem_testing.h) */
};

/* CHOLMOD's common block for the int or the long interface (F->wide), and its release. */
void fem_factor_ch_start(fem_factor *F, int wide);
void fem_factor_ch_free_factor(fem_factor *F);
void fem_factor_ch_finish(fem_factor *F);
/* CHOLMOD's header over F->A (same: F->A has the previous matrix's pattern). */
int fem_factor_set_view(fem_factor *F, int same, fh_error *err);
/* The values of K - sigma M that were left to be made, now. */
int fem_factor_fill_values(fem_factor *F, fh_error *err);
/* -1 never out of core, 0 when the in-core factor will not fit, 1 always (fem_solver.h). */
int fem_factor_ooc_mode(const fem_factor *F);

/* fem_solver_analyse.c: the ordering and symbolic factorisation of F->A's pattern under o
 * (or CAMD with F->last last); and the whole analysis, with the fit check and, where the
 * in-core factor will not fit (or out of core is forced), MUMPS' out-of-core analysis. */
int fem_factor_symbolic(fem_factor *F, fem_ordering o, fh_error *err);
int fem_factor_analyse(fem_factor *F, fh_error *err);
#endif
