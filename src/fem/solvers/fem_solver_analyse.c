/* The analysis of a factor (see fem_solver_int.h): which ordering, CHOLMOD's symbolic
 * factorisation under it (with the int interface, or the long one where sizes need it),
 * whether the numeric factorisation will fit in memory, and when it will not, MUMPS'
 * out-of-core analysis instead (fem_solver_ooc.c). fem_solver.c then factorises on it. */
#include "fem/solvers/fem_solver_int.h"
#include "fem/solvers/fem_factor_fit.h"
#include "fem/solvers/fem_order_blocks.h"
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"

static void set_ordering(cholmod_common *c, fem_ordering o)
{
    if (o == FEM_ORDER_BEST) { c->nmethods = 0; return; }   /* CHOLMOD's own strategy */
    c->nmethods = 1;
    c->method[0].ordering = o == FEM_ORDER_METIS ? CHOLMOD_METIS : o == FEM_ORDER_NESDIS ? CHOLMOD_NESDIS
                                                                                      : CHOLMOD_AMD;
}

static const char *cholmod_ordering_name(int ord)
{
    switch (ord) {
    case CHOLMOD_AMD: return "AMD";
    case CHOLMOD_METIS: return "METIS";
    case CHOLMOD_NESDIS: return "NESDIS";
    case CHOLMOD_COLAMD: return "COLAMD";
    case CHOLMOD_NATURAL: return "natural";
    default: return "given";
    }
}

/* Bytes the numeric factorisation will allocate, from the symbolic supernodal factor: the
 * factor's values, the largest update matrix, the two permuted copies of A (values and
 * rows) cholmod_factorize makes, and O(n) integer workspace. */
static double predicted_bytes(const fem_factor *F)
{
    const cholmod_factor *L = F->L;
    double x = L->is_super ? (double)L->xsize + (double)L->maxcsize : F->c.lnz;
    return 8.0 * x + 2.0 * (F->wide ? 16.0 : 12.0) * (double)fem_csc_nnz(F->A) + 64.0 * (double)F->n;
}

/* The int analysis cannot serve: it failed (other than for memory), or its factor or index
 * arrays come within a factor 2 of 2^31 entries. */
static int needs_wide(const fem_factor *F)
{
    const double lim = INT_MAX / 2;
    if (!F->L) return F->c.status != CHOLMOD_OUT_OF_MEMORY;
    return F->c.lnz > lim || (F->L->is_super && ((double)F->L->xsize > lim || (double)F->L->ssize > lim));
}

/* CAMD with F->last in a constraint set of its own, ordered after every other equation,
 * and the analysis under that order (postordered: the last set, at the root of the
 * elimination tree, stays last). NULL (c.status says why) as cholmod_analyze. */
static cholmod_factor *analyze_last(fem_factor *F)
{
    size_t n = (size_t)F->n, w = F->wide ? sizeof(SuiteSparse_long) : sizeof(int);
    void *cm = calloc(n + 1, w), *perm = malloc((n + 1) * w);
    cholmod_factor *L = NULL;
    if (cm && perm) {
        for (int k = 0; k < F->nlast; k++) {
            if (F->wide) ((SuiteSparse_long *)cm)[F->last[k]] = 1;
            else ((int *)cm)[F->last[k]] = 1;
        }
        int ok = F->wide ? cholmod_l_camd(&F->view, NULL, 0, cm, perm, &F->c)
                         : cholmod_camd(&F->view, NULL, 0, cm, perm, &F->c);
        F->c.nmethods = 1;
        F->c.method[0].ordering = CHOLMOD_GIVEN;
        if (ok) L = F->wide ? cholmod_l_analyze_p(&F->view, perm, NULL, 0, &F->c)
                            : cholmod_analyze_p(&F->view, perm, NULL, 0, &F->c);
    } else {
        F->c.status = CHOLMOD_OUT_OF_MEMORY;
    }
    free(cm); free(perm);
    return L;
}

/* CHOLMOD's own strategy for "best" (AMD; METIS too where AMD's order is poor: fl >= 500
 * nnz(L) and nnz(L) >= 5 nnz(A); the one of least nnz(L) kept, AMD on a tie), with METIS
 * ordering the graph of the equations' blocks (fem_order_blocks.c) instead of the graph of
 * the equations, which on the 841k girder took longer than AMD's whole analysis
 * (bench/bench_ordering.c). The int interface; NULL with c.status as cholmod_analyze. */
static cholmod_factor *analyze_best_blocks(fem_factor *F)
{
    cholmod_common *c = &F->c;
    c->nmethods = 1;
    c->method[0].ordering = CHOLMOD_AMD;
    cholmod_factor *L = cholmod_analyze(&F->view, c);
    double lnz = c->lnz, fl = c->fl;
    if (!L || fl < 500 * lnz || lnz < 5 * (double)fem_csc_nnz(F->A)) return L;
    int *perm = malloc(sizeof(int) * (size_t)F->n);
    cholmod_factor *Lm = NULL;
    if (perm && fem_order_metis_blocks(F->A, c, perm) == 0) {
        c->method[0].ordering = CHOLMOD_GIVEN;
        Lm = cholmod_analyze_p(&F->view, perm, NULL, 0, c);
    }
    free(perm);
    c->status = CHOLMOD_OK;                     /* a failed second try leaves AMD's */
    if (Lm && c->lnz < lnz) {
        cholmod_free_factor(&L, c);
        F->metis_given = 1;
        return Lm;
    }
    if (Lm) cholmod_free_factor(&Lm, c);
    c->method[0].ordering = CHOLMOD_AMD;        /* what fem_factor_symbolic reports: AMD's */
    c->selected = 0;
    c->lnz = lnz;
    c->fl = fl;
    return L;
}

/* Ordering and symbolic factorisation of A's pattern under o (or CAMD with F->last last):
 * with the int interface, and again with the long one when needs_wide (or when index64
 * forces it). */
int fem_factor_symbolic(fem_factor *F, fem_ordering o, fh_error *err)
{
    fem_factor_ch_free_factor(F);
    int wide = F->opt.index64;
    double t0 = fh_now();
    for (;;) {
        if (wide != F->wide) { fem_factor_ch_finish(F); fem_factor_ch_start(F, wide); }
        int rc = fem_factor_set_view(F, 0, err);
        if (rc) return rc;
        set_ordering(&F->c, o);
        F->metis_given = 0;
        if (F->nlast > 0) F->L = analyze_last(F);
        else if (o == FEM_ORDER_BEST && !wide) F->L = analyze_best_blocks(F);
        else F->L = wide ? cholmod_l_analyze(&F->view, &F->c) : cholmod_analyze(&F->view, &F->c);
        if (wide || !needs_wide(F)) break;
        fem_factor_ch_free_factor(F);
        wide = 1;
    }
    F->st.analyse_s = fh_now() - t0;
    if (F->L) {
        F->st.ordering = F->metis_given ? CHOLMOD_METIS : F->c.method[F->c.selected].ordering;
        F->st.flops = F->c.fl;
        F->st.nnz_factor = F->c.lnz;
        F->st.mem_needed = predicted_bytes(F);
    }
    return 0;
}

/* MUMPS' ordering for the out-of-core analysis: the one asked, or for "best" the one
 * CHOLMOD's analysis chose when it ran (AMD or METIS), else AMD (forced out of core: what
 * CHOLMOD's strategy keeps on the bridges and girders; MUMPS' own choice there, SCOTCH, gave
 * a 22 % larger factor on the girder at --n 46, bench_ooc_predict). */
static int ooc_ordering(const fem_factor *F, int cholmod_ran)
{
    fem_ordering o = F->opt.ordering;
    if (o != FEM_ORDER_BEST) return fem_ooc_mumps_ordering(o);
    if (cholmod_ran && F->st.ordering == CHOLMOD_AMD) return 0;
    if (cholmod_ran && (F->st.ordering == CHOLMOD_METIS || F->st.ordering == CHOLMOD_NESDIS)) return 5;
    return 0;
}

/* The out-of-core analysis, its fit check (MUMPS' INFOG(26) estimate of all its data with
 * the factors on disk, plus held, plus the larger of its copy of the pattern, held during
 * the factorisation only, and the Lanczos basis, allocated after it) and the cap on
 * its working memory (ICNTL(23)): what is left of the memory, at most 1.5 times the
 * estimate (MUMPS asks for room above its lower bound INFOG(26)). incore: the in-core
 * sizes refused (NULL when forced or when CHOLMOD's analysis itself ran out of memory);
 * why: what sent it here, for the note and the error. */
static int ooc_analyse(fem_factor *F, const fem_fit_sizes *incore, const char *why, fh_error *err)
{
    char reason[2048];
    snprintf(reason, sizeof reason, "%s", why);
    if (fem_factor_fill_values(F, err)) return FH_EXIT_FAILED;
    fem_ooc_estimate e;
    int rc = fem_ooc_analyse(F->A, 1, 1, 0, ooc_ordering(F, incore != NULL), &F->ooc, &e, err);
    if (rc) { fh_error_prefix(err, "%s; out of core: ", reason); return rc; }
    F->st.analyse_s += e.analyse_s;
    F->st.ordering = e.ordering;
    F->st.flops = e.flops;
    F->st.nnz_factor = e.nnz_l;
    double own = 8.0 * (double)fem_csc_nnz(F->A);     /* fem_ooc's irn, jcn */
    F->st.mem_needed = e.ooc_bytes + own;
    fem_fit_sizes sz = { "MUMPS out-of-core LL^T", fem_ooc_ordering_name(e.ordering), F->n,
                         (double)fem_csc_nnz(F->A), e.nnz_l, e.flops, e.ooc_bytes, 1, F->held,
                         fmax(own, F->later), F->opt.mem_available };
    double avail;
    const char *src;
    int fits;
    double total = fem_fit_total(&sz, &avail, &src, &fits);
    char b1[32], b2[32], b3[32], b4[32];
    if (!fits) {
        fem_ooc_free(F->ooc);
        F->ooc = NULL;
        return fh_fail(err, FH_EXIT_FAILED, "%s; out of core it will not fit either: MUMPS' analysis (%s "
                       "ordering) predicts %s in memory with the factor (%s) on disk, %s in all with the "
                       "matrices and the Lanczos basis, %s available (%s)", reason, sz.ordering,
                       fem_bytes_text(e.ooc_bytes + own, b1, sizeof b1), fem_bytes_text(e.factor_bytes, b2, sizeof b2),
                       fem_bytes_text(total, b3, sizeof b3), fem_bytes_text(avail, b4, sizeof b4), src);
    }
    double room = avail > 0 ? avail - (total - e.ooc_bytes) : 0.0;
    F->ooc_cap = room > 0 ? fmin(room, 1.5 * e.ooc_bytes) : 0.0;
    if (F->ooc_cap > 0 && F->ooc_cap < e.ooc_bytes) F->ooc_cap = e.ooc_bytes;
    F->method.mem_counted = total;
    fh_warn(&F->opt.note, "%s; factorising out of core with MUMPS (%s ordering): %s in memory (%s counted with the "
         "matrices and the Lanczos basis), the factor's %s written to a folder under %s", reason,
         sz.ordering, fem_bytes_text(e.ooc_bytes + own, b1, sizeof b1), fem_bytes_text(total, b3, sizeof b3),
         fem_bytes_text(e.factor_bytes, b2, sizeof b2), fem_ooc_scratch_base(F->opt.scratch));
    F->analysed = 1;
    return 0;
}

/* The ordering and symbolic factorisation of A's pattern (replacing any earlier one), and
 * the check that the numeric factorisation will fit in memory; when it will not (or
 * the options force it: --ooc), the out-of-core analysis (fem_solver_ooc.c). */
int fem_factor_analyse(fem_factor *F, fh_error *err)
{
    F->analysed = 0;
    fem_ooc_free(F->ooc);
    F->ooc = NULL;
    int mode = fem_factor_ooc_mode(F);
    if (mode == 1) { fem_factor_ch_free_factor(F); return ooc_analyse(F, NULL, "forced (--ooc)", err); }
    int rc = fem_factor_symbolic(F, F->opt.ordering, err);
    if (rc) return rc;
    if (!F->L) {
        if (F->c.status == CHOLMOD_OUT_OF_MEMORY || F->c.status == CHOLMOD_TOO_LARGE) {
            rc = fh_fail(err, FH_EXIT_FAILED, "out of memory in the sparse analysis (ordering) of %d "
                         "equations, nnz(K) = %zu", F->n, fem_csc_nnz(F->A));
            return mode == 0 ? ooc_analyse(F, NULL, err->msg, err) : rc;
        }
        return fh_fail(err, FH_EXIT_FAILED, "sparse analysis (ordering) failed for n = %d (CHOLMOD "
                       "status %d)", F->n, F->c.status);
    }
    fem_fit_sizes sz = { "CHOLMOD LL^T", cholmod_ordering_name(F->st.ordering), F->n,
                         (double)fem_csc_nnz(F->A), F->c.lnz, F->c.fl, F->st.mem_needed, 1, F->held, F->later,
                         F->opt.mem_available };
    rc = fem_factor_fit_check(&sz, err);
    if (rc) {
        fem_factor_ch_free_factor(F);
        return mode == 0 ? ooc_analyse(F, &sz, err->msg, err) : rc;
    }
    F->analysed = 1;
    return 0;
}
