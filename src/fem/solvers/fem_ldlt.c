/* See fem_ldlt.h: the Sturm count by a multifrontal LDL^T on the LL^T's supernodes.
 *
 * A supernode s of the tree has nc columns and nr rows (its own columns first); its front
 * is an nr x nr dense matrix (lower triangle, column-major) holding A's entries of those nc
 * columns and the contribution blocks of s's children, added at the rows they share
 * (extend-add). The nc columns are eliminated (LDL^T without interchanges, in panels of
 * PANEL columns, level-3 updates by dgemm) and what is left, the Schur complement on the
 * nr - nc rows below, is s's own contribution block, packed (lower triangle by columns)
 * onto a stack. Supernodes are numbered in postorder (children first, every subtree a
 * contiguous range; checked, else refused), so the blocks a front needs are on top of the
 * stack and are popped by it.
 *
 * Two threads: the tree's heaviest subtrees are dealt to two workers (each with its own
 * front, stack and one BLAS thread); the supernodes above them are then done by one worker
 * with every BLAS thread. The task roots' blocks stay at the bottom of their workers'
 * stacks until the end. */
#include "fem/solvers/fem_ldlt.h"
#include "fem/solvers/fem_solver.h"
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"

enum { PANEL = 32, DGEMM_STRIP = 256, MAXCAND = 512, MAXSTEPS = 20000 };
static const double TOP_SPEEDUP = 1.6;  /* the top's fronts on two BLAS threads against one */
static const double THRESHOLD = 0.01;   /* MUMPS' CNTL(1) for symmetric indefinite matrices */

fem_ldlt_tree *fem_ldlt_tree_new(int n, int nsuper, int64_t nrows)
{
    fem_ldlt_tree *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    t->n = n;
    t->nsuper = nsuper;
    t->perm = malloc(sizeof(int) * (size_t)(n ? n : 1));
    t->super = malloc(sizeof(int) * ((size_t)nsuper + 1));
    t->pi = malloc(sizeof(int64_t) * ((size_t)nsuper + 1));
    t->rows = malloc(sizeof(int) * (size_t)(nrows ? nrows : 1));
    if (!t->perm || !t->super || !t->pi || !t->rows) { fem_ldlt_tree_free(t); return NULL; }
    return t;
}

void fem_ldlt_tree_free(fem_ldlt_tree *t)
{
    if (!t) return;
    free(t->perm); free(t->super); free(t->pi); free(t->rows);
    free(t);
}

/* A's entries by the new column that holds them (row >= column): where each value is. */
typedef struct permuted {
    int64_t *ptr;      /* n + 1 */
    int *row;          /* new row */
    int64_t *pos;      /* the entry's position in K's (and M's) value array */
} permuted;

enum { NWORK = 2 };

/* Everything the workers share. */
typedef struct job {
    const fem_ldlt_tree *t;
    const double *kv, *mv;       /* values of K and of M on K's pattern (mv NULL: none) */
    double sigma;
    permuted B;
    int *sparent, *head, *next;  /* supernodal tree: parent, first child, next sibling */
    size_t *cb_off;              /* each supernode's block: offset in its owner's stack */
    unsigned char *cb_owner;     /* which worker's stack holds it */
    int *cb_nfull;               /* rows of its block not eliminated (a delayed front: all its
                                  * fully summed rows), listed in cb_full[s]; 0 normally */
    int **cb_full;
    double *stack[NWORK];
    size_t cap[NWORK];           /* doubles each stack holds */
} job;

typedef struct worker {
    job *j;
    int id;
    double *F, *W;               /* front (nr^2) and L*D of its pivot columns (nr x nf) */
    int *map;                    /* row -> place in the front (n) */
    int *frows, *li;             /* the front's rows; a child's rows' places in it (nr) */
    lapack_int *ipiv;            /* a pivoted front's interchanges, its 2x2 pivots' */
    double *e;                   /*   off-diagonals, the order of its columns (nf each) */
    int *q;
    size_t fcap, wcap;           /* doubles F and W hold */
    int rcap, ccap;              /* entries frows and li, and ipiv, e and q hold */
    size_t top, floor, peak;
    int negative, refused_col;
    int pivoted;                 /* fronts factorised again with interchanges */
    int delayed;                 /* fronts passed whole to their parent */
    int oom;                     /* refused for want of memory */
    double flops;
    int ntask;
    int task[MAXCAND][2];        /* [first, last] supernodes of each subtree it factorises */
} worker;

static int nc_of(const fem_ldlt_tree *t, int s) { return t->super[s + 1] - t->super[s]; }
static int nr_of(const fem_ldlt_tree *t, int s) { return (int)(t->pi[s + 1] - t->pi[s]); }
static size_t packed(int m) { return (size_t)m * ((size_t)m + 1) / 2; }

/* Where s's block goes: on the lowest of its children's blocks in this stack above the
 * floor (they are the stack's top: postorder), else on top. */
static size_t place(const worker *w, int s)
{
    const job *j = w->j;
    size_t at = w->top;
    for (int c = j->head[s]; c >= 0; c = j->next[c])
        if (j->cb_owner[c] == w->id && j->cb_off[c] >= w->floor && j->cb_off[c] < at) at = j->cb_off[c];
    return at;
}

/* Claims the place of s's block of m rows (fills cb_off, cb_owner, top, peak); the
 * factorisation and the sizing pass both go through here, so the stack is as large as the
 * run needs unless a front is delayed (then it grows). */
static size_t push(worker *w, int s, int m)
{
    size_t at = place(w, s);
    w->j->cb_off[s] = at;
    w->j->cb_owner[s] = (unsigned char)w->id;
    w->top = at + packed(m);
    if (w->top > w->peak) w->peak = w->top;
    return at;
}

/* Room for a front of nr rows, nf of them fully summed, and for the stack's top. */
static int room(worker *w, int nr, int nf)
{
    size_t f = (size_t)nr * (size_t)nr, wsz = (size_t)nr * (size_t)(nf ? nf : 1);
    if (f > w->fcap) {
        free(w->F);
        w->F = malloc(sizeof(double) * f);
        w->fcap = w->F ? f : 0;
    }
    if (wsz > w->wcap) {
        free(w->W);
        w->W = malloc(sizeof(double) * wsz);
        w->wcap = w->W ? wsz : 0;
    }
    if (nr > w->rcap) {
        int *a = realloc(w->frows, sizeof(int) * (size_t)nr), *b = realloc(w->li, sizeof(int) * (size_t)nr);
        if (a) w->frows = a;
        if (b) w->li = b;
        if (a && b) w->rcap = nr;
    }
    if (nf > w->ccap) {
        lapack_int *a = realloc(w->ipiv, sizeof(lapack_int) * (size_t)nf);
        double *b = realloc(w->e, sizeof(double) * (size_t)nf);
        int *c = realloc(w->q, sizeof(int) * (size_t)nf);
        if (a) w->ipiv = a;
        if (b) w->e = b;
        if (c) w->q = c;
        if (a && b && c) w->ccap = nf;
    }
    return w->F && w->W && nr <= w->rcap && nf <= w->ccap ? 0 : -1;
}

/* The stack of worker k holds n doubles at least. */
static int stack_room(job *j, int k, size_t n)
{
    if (n <= j->cap[k]) return 0;
    size_t cap = n + n / 2;
    double *x = realloc(j->stack[k], sizeof(double) * cap);
    if (!x) return -1;
    j->stack[k] = x;
    j->cap[k] = cap;
    return 0;
}

static int build_permuted(const fem_ldlt_tree *t, const fem_csc *K, permuted *B)
{
    int n = t->n;
    size_t nnz = fem_csc_nnz(K);
    int *inv = malloc(sizeof(int) * (size_t)(n ? n : 1));
    int64_t *fill = malloc(sizeof(int64_t) * ((size_t)n + 1));
    B->ptr = calloc((size_t)n + 1, sizeof *B->ptr);
    B->row = malloc(sizeof(int) * (nnz ? nnz : 1));
    B->pos = malloc(sizeof(int64_t) * (nnz ? nnz : 1));
    if (!inv || !fill || !B->ptr || !B->row || !B->pos) { free(inv); free(fill); return -1; }
    for (int k = 0; k < n; k++) inv[t->perm[k]] = k;
    for (int c = 0; c < n; c++)
        for (int64_t p = K->colptr[c]; p < K->colptr[c + 1]; p++) {
            int a = inv[K->rowind[p]], b = inv[c];
            B->ptr[(a < b ? a : b) + 1]++;
        }
    for (int k = 0; k < n; k++) B->ptr[k + 1] += B->ptr[k];
    memcpy(fill, B->ptr, sizeof(int64_t) * (size_t)n);
    for (int c = 0; c < n; c++)
        for (int64_t p = K->colptr[c]; p < K->colptr[c + 1]; p++) {
            int a = inv[K->rowind[p]], b = inv[c];
            int64_t q = fill[a < b ? a : b]++;
            B->row[q] = a < b ? b : a;
            B->pos[q] = p;
        }
    free(fill);
    free(inv);
    return 0;
}

/* The rows of child ch's block, in order: those it passed up whole, then its static rows
 * below its columns. */
static int block_row(const job *j, int ch, int k)
{
    const fem_ldlt_tree *t = j->t;
    int nfull = j->cb_nfull[ch];
    return k < nfull ? j->cb_full[ch][k] : t->rows[t->pi[ch] + nc_of(t, ch) + (k - nfull)];
}

static int block_dim(const job *j, int ch) { return j->cb_nfull[ch] + nr_of(j->t, ch) - nc_of(j->t, ch); }

/* The front of s (rows w->frows, nr of them; nd delayed ones first): A's entries of s's own
 * columns and the children's blocks, added at the rows they share (extend-add). -1 when a
 * row is not in the front (A's pattern is not the tree's). */
static int assemble(worker *w, int s, int nd, int nr)
{
    const job *j = w->j;
    const fem_ldlt_tree *t = j->t;
    const int *rows = w->frows;
    int f = t->super[s], nc = nc_of(t, s);
    double *F = w->F;
    for (int k = 0; k < nr; k++) {
        w->map[rows[k]] = k;
        memset(F + (size_t)k * nr + k, 0, sizeof(double) * (size_t)(nr - k));
    }
    for (int c = 0; c < nc; c++)
        for (int64_t q = j->B.ptr[f + c]; q < j->B.ptr[f + c + 1]; q++) {
            int r = j->B.row[q], lr = w->map[r];
            if (lr < nd + c || lr >= nr || rows[lr] != r) return -1;
            int64_t p = j->B.pos[q];
            F[(size_t)(nd + c) * nr + lr] += j->mv ? j->kv[p] - j->sigma * j->mv[p] : j->kv[p];
        }
    for (int ch = j->head[s]; ch >= 0; ch = j->next[ch]) {
        int mc = block_dim(j, ch);
        for (int k = 0; k < mc; k++) {
            int r = block_row(j, ch, k), lr = w->map[r];
            if (lr < 0 || lr >= nr || rows[lr] != r || (k > 0 && lr <= w->li[k - 1])) return -1;
            w->li[k] = lr;
        }
        const double *cb = j->stack[j->cb_owner[ch]] + j->cb_off[ch];
        for (int b = 0; b < mc; b++) {
            double *col = F + (size_t)w->li[b] * nr;
            for (int a = b; a < mc; a++) col[w->li[a]] += *cb++;
        }
    }
    return 0;
}

/* Eliminates pivot columns k0 .. k0+kb-1 of the front (rows to nr), the earlier panels'
 * updates applied: L in place, L*D into W. The first pivot that fails the threshold test
 * stops it: returns its column, else -1. */
static int panel(worker *w, int nr, int k0, int kb)
{
    double *F = w->F, *W = w->W;
    for (int c = k0; c < k0 + kb; c++) {
        double *l = F + (size_t)c * nr, *wc = W + (size_t)c * nr, d = l[c], big = 0;
        for (int i = c + 1; i < nr; i++) if (fabs(l[i]) > big) big = fabs(l[i]);
        if (!(fabs(d) > 0) || !isfinite(d) || fabs(d) < THRESHOLD * big) return c;
        if (d < 0) w->negative++;
        for (int i = c + 1; i < nr; i++) { wc[i] = l[i]; l[i] /= d; }
        for (int c2 = c + 1; c2 < k0 + kb; c2++) {
            double x = wc[c2], *l2 = F + (size_t)c2 * nr;
            if (x != 0) for (int i = c2; i < nr; i++) l2[i] -= l[i] * x;
        }
    }
    return -1;
}

/* The Schur complement F22 - L21 (L21 D)^T, strip by strip (the lower triangle and a little
 * more), L21 in the front's pivot columns and L21 D in W's. */
static void schur(worker *w, int nr, int nc)
{
    double *F = w->F, *W = w->W;
    int m = nr - nc;
    for (int j0 = 0; j0 < m; j0 += DGEMM_STRIP) {
        int jb = m - j0 < DGEMM_STRIP ? m - j0 : DGEMM_STRIP;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, m - j0, jb, nc, -1.0, F + nc + j0, nr,
                    W + nc + j0, nr, 1.0, F + (size_t)(nc + j0) * nr + nc + j0, nr);
    }
    for (int c = 0; c < nc; c++) w->flops += (double)(nr - c - 1) * (nr - c);
}

/* LDL^T of s's nc pivot columns; the Schur complement left in the front's lower right.
 * Returns the column refused (front numbering) or -1. */
static int eliminate(worker *w, int nr, int nc)
{
    double *F = w->F, *W = w->W;
    for (int k0 = 0; k0 < nc; k0 += PANEL) {
        int kb = nc - k0 < PANEL ? nc - k0 : PANEL, rest = k0 + kb;
        int bad = panel(w, nr, k0, kb);
        if (bad >= 0) return bad;
        if (rest < nc)      /* the pivot columns after this panel, every row below */
            cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, nr - rest, nc - rest, kb, -1.0,
                        F + (size_t)k0 * nr + rest, nr, W + (size_t)k0 * nr + rest, nr, 1.0,
                        F + (size_t)rest * nr + rest, nr);
    }
    schur(w, nr, nc);
    return -1;
}

/* The inertia of the D of LAPACK's rook LDL^T (dsytrf_rk: the diagonal, 2x2 blocks' other
 * entries in e); -1 when D is singular. */
static int negatives_of_d(const double *F, int nr, int nc, const double *e)
{
    int neg = 0;
    for (int k = 0; k < nc; k++) {
        double a = F[(size_t)k * nr + k];
        if (k + 1 < nc && e[k] != 0) {
            double c = F[(size_t)(k + 1) * nr + k + 1], det = a * c - e[k] * e[k];
            if (!(det != 0) || !isfinite(det)) return -1;
            neg += det < 0 ? 1 : a < 0 ? 2 : 0;    /* det > 0: both of the sign of a */
            k++;
        } else {
            if (!(a != 0) || !isfinite(a)) return -1;
            neg += a < 0;
        }
    }
    return neg;
}

/* A front whose pivots in order failed the threshold test, again with interchanges among its
 * pivot columns (rook pivoting, LAPACK's dsytrf_rk: A11 = P L D L^T P^T). Interchanges that
 * stay inside the supernode change nothing outside it: its block is the same Schur
 * complement. L21 = A21 P L^-T D^-1 is then held to the bound the threshold test gives
 * (|L21| <= 1/u), else the front is refused: it needs a pivot from outside (MUMPS delays
 * one to the parent). Returns the negative pivots, or -1. */
static int eliminate_pivoted(worker *w, int nr, int nc)
{
    double *F = w->F, *W = w->W;
    int m = nr - nc;
    if (LAPACKE_dsytrf_rk(LAPACK_COL_MAJOR, 'L', nc, F, nr, w->e, w->ipiv) != 0) return -1;
    int neg = negatives_of_d(F, nr, nc, w->e);
    if (neg < 0) return -1;
    for (int k = 0; k < nc; k++) w->q[k] = k;
    for (int k = 0; k < nc; k++) {           /* P^T, the interchanges in the order made */
        int kp = abs(w->ipiv[k]) - 1, x = w->q[k];
        w->q[k] = w->q[kp];
        w->q[kp] = x;
    }
    for (int k = 0; k < nc; k++)
        memcpy(W + (size_t)k * nr + nc, F + (size_t)w->q[k] * nr + nc, sizeof(double) * (size_t)m);
    if (m > 0)
        cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasUnit, m, nc, 1.0, F, nr, W + nc, nr);
    double big = 0, bound = 1.0 / THRESHOLD;
    for (int k = 0; k < nc; k++) {            /* L21 = (L21 D) D^-1 */
        double a = F[(size_t)k * nr + k];
        const double *wk = W + (size_t)k * nr + nc;
        double *lk = F + (size_t)k * nr + nc;
        if (k + 1 < nc && w->e[k] != 0) {
            double b = w->e[k], c = F[(size_t)(k + 1) * nr + k + 1], det = a * c - b * b;
            const double *wk1 = wk + nr;
            double *lk1 = lk + nr;
            for (int i = 0; i < m; i++) {
                double x = (wk[i] * c - wk1[i] * b) / det, y = (wk1[i] * a - wk[i] * b) / det;
                lk[i] = x;
                lk1[i] = y;
                if (fabs(x) > big) big = fabs(x);
                if (fabs(y) > big) big = fabs(y);
            }
            k++;
        } else {
            for (int i = 0; i < m; i++) {
                lk[i] = wk[i] / a;
                if (fabs(lk[i]) > big) big = fabs(lk[i]);
            }
        }
    }
    if (!(big <= bound)) return -1;
    schur(w, nr, nc);
    return neg;
}

/* The front's rows: the columns its children passed up whole, then its own static rows.
 * Returns how many were passed up (nd). */
static int front_rows(worker *w, int s)
{
    const job *j = w->j;
    const fem_ldlt_tree *t = j->t;
    int nd = 0;
    for (int ch = j->head[s]; ch >= 0; ch = j->next[ch])
        for (int k = 0; k < j->cb_nfull[ch]; k++) w->frows[nd++] = j->cb_full[ch][k];
    memcpy(w->frows + nd, t->rows + t->pi[s], sizeof(int) * (size_t)nr_of(t, s));
    return nd;
}

/* Copies the lower triangle of the front's rows from k0 on, packed by columns, onto the
 * stack as s's block; -1 when out of memory. */
static int push_block(worker *w, int s, int nr, int k0)
{
    int m = nr - k0;
    size_t at = push(w, s, m);
    if (stack_room(w->j, w->id, w->top)) return -1;
    double *cb = w->j->stack[w->id] + at;
    for (int b = 0; b < m; b++) {
        memcpy(cb, w->F + (size_t)(k0 + b) * nr + k0 + b, sizeof(double) * (size_t)(m - b));
        cb += m - b;
    }
    return 0;
}

/* The rows s's children passed up are in s's front now. */
static void forget_children(job *j, int s)
{
    for (int ch = j->head[s]; ch >= 0; ch = j->next[ch]) {
        free(j->cb_full[ch]);
        j->cb_full[ch] = NULL;
        j->cb_nfull[ch] = 0;
    }
}

/* One supernode: its front; its pivots in order, else with interchanges among its fully
 * summed columns, else (not a root) the front passed whole to the parent, as MUMPS delays
 * pivots; its block pushed. 0, or -1 when refused (the column in w->refused_col). */
static int factor_one(worker *w, int s)
{
    job *j = w->j;
    const fem_ldlt_tree *t = j->t;
    int nd_max = 0;
    for (int ch = j->head[s]; ch >= 0; ch = j->next[ch]) nd_max += j->cb_nfull[ch];
    int nr = nd_max + nr_of(t, s), nc = nc_of(t, s), nf = nd_max + nc, neg0 = w->negative;
    if (room(w, nr, nf)) { w->refused_col = t->super[s]; w->oom = 1; return -1; }
    int nd = front_rows(w, s);
    if (assemble(w, s, nd, nr)) { w->refused_col = t->super[s]; return -1; }
    int bad = eliminate(w, nr, nf), delay = 0;
    if (bad >= 0) {                  /* again from the start, with interchanges */
        w->negative = neg0;
        w->pivoted++;
        int neg = assemble(w, s, nd, nr) ? -2 : eliminate_pivoted(w, nr, nf);
        if (neg == -2 || (neg < 0 && j->sparent[s] < 0)) { w->refused_col = t->super[s]; return -1; }
        if (neg < 0) delay = 1;
        else w->negative += neg;
    }
    if (delay) {                     /* the whole front, not eliminated, to the parent */
        w->delayed++;
        int *full = malloc(sizeof(int) * (size_t)nf);
        if (!full || assemble(w, s, nd, nr)) { free(full); w->refused_col = t->super[s]; w->oom = !full; return -1; }
        memcpy(full, w->frows, sizeof(int) * (size_t)nf);
        forget_children(j, s);
        j->cb_full[s] = full;
        j->cb_nfull[s] = nf;
        if (push_block(w, s, nr, 0)) { w->refused_col = t->super[s]; w->oom = 1; return -1; }
        return 0;
    }
    forget_children(j, s);
    if (push_block(w, s, nr, nf)) { w->refused_col = t->super[s]; w->oom = 1; return -1; }
    return 0;
}

static void run_tasks(worker *w)
{
    for (int k = 0; k < w->ntask && w->refused_col < 0; k++)
        for (int s = w->task[k][0]; s <= w->task[k][1] && w->refused_col < 0; s++)
            if (factor_one(w, s)) break;
    w->floor = w->top;     /* the task roots' blocks stay */
}

static void *task_thread(void *arg)
{
    run_tasks(arg);
    return NULL;
}

/* The supernodal tree (parent, children in increasing order); 0, or -1 when the
 * supernodes are not in postorder (then the stack would not hold). first[s]: the first
 * supernode of s's subtree, which is [first[s], s]. */
static int build_tree(job *j, int *first)
{
    const fem_ldlt_tree *t = j->t;
    int ns = t->nsuper;
    int *col_super = malloc(sizeof(int) * (size_t)(t->n ? t->n : 1));
    if (!col_super) return -2;
    for (int s = 0; s < ns; s++)
        for (int c = t->super[s]; c < t->super[s + 1]; c++) col_super[c] = s;
    int ok = 1;
    for (int s = 0; s < ns; s++) {
        int nr = nr_of(t, s), nc = nc_of(t, s);
        j->sparent[s] = nr > nc ? col_super[t->rows[t->pi[s] + nc]] : -1;
        if (j->sparent[s] >= 0 && j->sparent[s] <= s) ok = 0;
        j->head[s] = -1;
    }
    free(col_super);
    for (int s = ns - 1; ok && s >= 0; s--)
        if (j->sparent[s] >= 0) { j->next[s] = j->head[j->sparent[s]]; j->head[j->sparent[s]] = s; }
    for (int s = 0; ok && s < ns; s++) {     /* children c1 < .. < ck: first(c1) .. ck = s - 1 in a row */
        int prev = -1;
        first[s] = s;
        for (int c = j->head[s]; c >= 0 && ok; c = j->next[c]) {
            if (prev < 0) first[s] = first[c];
            else if (first[c] != prev + 1) ok = 0;
            prev = c;
        }
        if (prev >= 0 && prev != s - 1) ok = 0;
    }
    return ok ? 0 : -1;
}

/* Subtrees for the two workers. From the roots down, the heaviest subtree is split into its
 * children (its root joins the top, done after them by one worker on every BLAS thread),
 * and each set of subtrees is dealt heaviest first to the lighter worker. The set kept is
 * the one of least estimated time: the heavier worker's flops on one core, plus the top's
 * on two at TOP_SPEEDUP. Why not stop at the first balanced deal: AMD's tree of a long
 * girder is a chain of large fronts with small subtrees beside it, so balance comes late,
 * and the chain is better left to both BLAS threads. Marks in_task[s] for every supernode
 * in a task. */
typedef struct cand_set { int n; int s[MAXCAND]; } cand_set;

static const double *sort_weight;
static int heavier_first(const void *a, const void *b)
{
    double x = sort_weight[*(const int *)a], y = sort_weight[*(const int *)b];
    return x < y ? 1 : x > y ? -1 : 0;
}

/* Deals c (sorted heaviest first) to the workers; returns the heavier worker's load. */
static double deal(const cand_set *c, const double *W, const int *first, worker *wk)
{
    double bin[2] = { 0, 0 };
    wk[0].ntask = wk[1].ntask = 0;
    for (int a = 0; a < c->n; a++) {
        int k = bin[1] < bin[0];
        wk[k].task[wk[k].ntask][0] = first[c->s[a]];
        wk[k].task[wk[k].ntask++][1] = c->s[a];
        bin[k] += W[c->s[a]];
    }
    return bin[0] > bin[1] ? bin[0] : bin[1];
}

static void split(const job *j, const int *first, const double *w, worker *wk, unsigned char *in_task)
{
    int ns = j->t->nsuper;
    double *W = malloc(sizeof(double) * (size_t)(ns ? ns : 1)), total = 0, serial = 0;
    cand_set *c = malloc(sizeof *c), *best = malloc(sizeof *best);
    wk[0].ntask = wk[1].ntask = 0;
    if (!W || !c || !best) { free(W); free(c); free(best); return; }
    c->n = 0;
    best->n = 0;
    int ok = 1;
    for (int s = 0; s < ns; s++) W[s] = w[s];
    for (int s = 0; s < ns; s++) {
        total += w[s];
        if (j->sparent[s] >= 0) W[j->sparent[s]] += W[s];
        else if (c->n < MAXCAND) c->s[c->n++] = s;
        else ok = 0;                               /* a forest too wide to deal: one worker */
    }
    double best_time = total / TOP_SPEEDUP;        /* no tasks: everything on both BLAS threads */
    sort_weight = W;
    for (int step = 0; ok && step < MAXSTEPS; step++) {
        qsort(c->s, (size_t)c->n, sizeof(int), heavier_first);
        double time = deal(c, W, first, wk) + serial / TOP_SPEEDUP;
        if (time < best_time) { best_time = time; *best = *c; }
        int top = c->s[0], nch = 0;
        for (int k = j->head[top]; k >= 0; k = j->next[k]) nch++;
        if (nch == 0 || c->n - 1 + nch > MAXCAND) break;
        serial += w[top];
        c->s[0] = c->s[--c->n];
        for (int k = j->head[top]; k >= 0; k = j->next[k]) c->s[c->n++] = k;
    }
    wk[0].ntask = wk[1].ntask = 0;
    if (best->n > 0) {
        qsort(best->s, (size_t)best->n, sizeof(int), heavier_first);
        deal(best, W, first, wk);
    }
    free(W); free(c); free(best);
    for (int k = 0; k < 2; k++)
        for (int a = 0; a < wk[k].ntask; a++)
            memset(in_task + wk[k].task[a][0], 1, (size_t)(wk[k].task[a][1] - wk[k].task[a][0] + 1));
}

static double front_flops(int nr, int nc)
{
    double f = 0;
    for (int c = 0; c < nc; c++) f += (double)(nr - c - 1) * (nr - c);
    return f;
}

typedef struct work_set {
    job j;
    worker w[NWORK];
    int *first;
    unsigned char *in_task;
    double *weight;
    fem_csc *A;                  /* K - sigma*M when M has a pattern of its own */
    double tasks_s, top_s;       /* the two workers' subtrees, then the top */
} work_set;

static void work_set_free(work_set *ws)
{
    free(ws->j.B.ptr); free(ws->j.B.row); free(ws->j.B.pos);
    free(ws->j.sparent); free(ws->j.head); free(ws->j.next);
    free(ws->j.cb_off); free(ws->j.cb_owner); free(ws->j.cb_nfull);
    for (int s = 0; ws->j.cb_full && s < ws->j.t->nsuper; s++) free(ws->j.cb_full[s]);
    free(ws->j.cb_full);
    for (int k = 0; k < NWORK; k++) {
        free(ws->j.stack[k]);
        free(ws->w[k].F); free(ws->w[k].W); free(ws->w[k].map); free(ws->w[k].li); free(ws->w[k].frows);
        free(ws->w[k].ipiv); free(ws->w[k].e); free(ws->w[k].q);
    }
    free(ws->first); free(ws->in_task); free(ws->weight);
    fem_csc_free(ws->A);
}

/* The workers' fronts, maps and stacks, sized by a pass that places every block as the run
 * will. nwork workers: worker 1 only has tasks; worker 0 its tasks, then the rest. */
static int size_workers(work_set *ws, int nwork)
{
    const fem_ldlt_tree *t = ws->j.t;
    int nrmax = 1, ncmax = 1;
    for (int s = 0; s < t->nsuper; s++) {
        if (nr_of(t, s) > nrmax) nrmax = nr_of(t, s);
        if (nc_of(t, s) > ncmax) ncmax = nc_of(t, s);
    }
    for (int k = 0; k < nwork; k++) {
        worker *w = &ws->w[k];
        w->j = &ws->j;
        w->id = k;
        w->refused_col = -1;
        for (int a = 0; a < w->ntask; a++)
            for (int s = w->task[a][0]; s <= w->task[a][1]; s++) push(w, s, nr_of(t, s) - nc_of(t, s));
        w->floor = w->top;
    }
    for (int s = 0; s < t->nsuper; s++)
        if (!ws->in_task[s]) push(&ws->w[0], s, nr_of(t, s) - nc_of(t, s));
    for (int k = 0; k < nwork; k++) {
        worker *w = &ws->w[k];
        w->map = malloc(sizeof(int) * (size_t)(t->n ? t->n : 1));
        if (!w->map || stack_room(&ws->j, k, w->peak ? w->peak : 1) || room(w, nrmax, ncmax)) return -1;
        for (int q = 0; q < t->n; q++) w->map[q] = -1;
        w->top = w->floor = w->peak = 0;
    }
    return 0;
}

/* The values the fronts read: K's and M's on one pattern, else K - sigma*M formed. */
static int choose_values(work_set *ws, const fem_csc *K, const fem_csc *M, double sigma, const fem_csc **P)
{
    *P = K;
    ws->j.kv = K->val;
    ws->j.mv = NULL;
    ws->j.sigma = sigma;
    if (!M || sigma == 0.0) return 0;
    if (fem_csc_same_arrays(K, M)) { ws->j.mv = M->val; return 0; }
    ws->A = fem_csc_add(K, -sigma, M);
    if (!ws->A) return -1;
    *P = ws->A;
    ws->j.kv = ws->A->val;
    return 0;
}

static int prepare(work_set *ws, const fem_ldlt_tree *t, const fem_csc *K, const fem_csc *M, double sigma,
                   int threads, int *postordered)
{
    int ns = t->nsuper;
    size_t nsz = (size_t)(ns ? ns : 1);
    const fem_csc *P;
    ws->j.t = t;
    if (choose_values(ws, K, M, sigma, &P) || build_permuted(t, P, &ws->j.B)) return -1;
    ws->j.sparent = malloc(sizeof(int) * nsz);
    ws->j.head = malloc(sizeof(int) * nsz);
    ws->j.next = malloc(sizeof(int) * nsz);
    ws->j.cb_off = calloc(nsz, sizeof(size_t));
    ws->j.cb_owner = calloc(nsz, 1);
    ws->j.cb_nfull = calloc(nsz, sizeof(int));
    ws->j.cb_full = calloc(nsz, sizeof(int *));
    ws->first = malloc(sizeof(int) * nsz);
    ws->in_task = calloc(nsz, 1);
    ws->weight = malloc(sizeof(double) * nsz);
    if (!ws->j.sparent || !ws->j.head || !ws->j.next || !ws->j.cb_off || !ws->j.cb_owner || !ws->j.cb_nfull ||
        !ws->j.cb_full || !ws->first ||
        !ws->in_task || !ws->weight)
        return -1;
    int rc = build_tree(&ws->j, ws->first);
    if (rc == -2) return -1;
    *postordered = rc == 0;
    if (!*postordered) return 0;
    for (int s = 0; s < ns; s++) ws->weight[s] = front_flops(nr_of(t, s), nc_of(t, s));
    if (threads > 1) split(&ws->j, ws->first, ws->weight, ws->w, ws->in_task);
    int nwork = ws->w[0].ntask > 0 && ws->w[1].ntask > 0 ? 2 : 1;
    if (nwork == 1) { ws->w[0].ntask = ws->w[1].ntask = 0; memset(ws->in_task, 0, nsz); }
    return size_workers(ws, nwork);
}

static void run(work_set *ws)
{
    worker *w = ws->w;
    int two = w[1].ntask > 0;
    double t0 = fh_now();
    if (two) {
        int prev = fem_blas_threads(1);        /* each worker one BLAS thread, both cores busy */
        pthread_t th;
        int started = pthread_create(&th, NULL, task_thread, &w[1]) == 0;
        run_tasks(&w[0]);
        if (started) pthread_join(th, NULL);
        else run_tasks(&w[1]);
        fem_blas_threads(prev);
    }
    double t1 = fh_now();
    for (int s = 0; s < ws->j.t->nsuper && w[0].refused_col < 0 && w[1].refused_col < 0; s++)
        if (!ws->in_task[s]) factor_one(&w[0], s);
    ws->top_s = fh_now() - t1;
    ws->tasks_s = t1 - t0;
}

int fem_ldlt_inertia(const fem_ldlt_tree *t, const fem_csc *K, const fem_csc *M, double sigma, int threads,
                     fem_ldlt_result *r, fh_error *err)
{
    double t0 = fh_now();
    memset(r, 0, sizeof *r);
    r->refused_col = -1;
    if (K->n != t->n || (M && M->n != K->n))
        return fh_fail(err, FH_EXIT_FAILED, "Sturm count: the matrices (%d, %d) are not the tree's size (%d)", K->n,
                       M ? M->n : K->n, t->n);
    work_set ws;
    memset(&ws, 0, sizeof ws);
    ws.w[0].refused_col = ws.w[1].refused_col = -1;
    int postordered = 0, oom = 0;
    if (prepare(&ws, t, K, M, sigma, threads, &postordered)) {
        work_set_free(&ws);
        return fh_fail(err, FH_EXIT_FAILED, "out of memory for the Sturm count's fronts (n = %d)", t->n);
    }
    if (!postordered) {
        r->refused = 1;
    } else {
        run(&ws);
        for (int k = 0; k < NWORK; k++) {
            r->negative += ws.w[k].negative;
            r->flops += ws.w[k].flops;
            r->stack_bytes += ws.w[k].peak * sizeof(double);
            r->pivoted_fronts += ws.w[k].pivoted;
            r->delayed_fronts += ws.w[k].delayed;
            r->tasks_flops[k] = ws.w[k].flops;
            oom |= ws.w[k].oom;
            if (ws.w[k].refused_col >= 0 && (r->refused_col < 0 || ws.w[k].refused_col < r->refused_col))
                r->refused_col = ws.w[k].refused_col;
        }
        r->refused = r->refused_col >= 0;
        r->threads = ws.w[1].ntask > 0 ? 2 : 1;
        r->tasks_s = ws.tasks_s;
        r->top_s = ws.top_s;
        for (int q = 0; q < t->nsuper; q++) r->top_fronts += !ws.in_task[q];
    }
    work_set_free(&ws);
    r->seconds = fh_now() - t0;
    if (oom) return fh_fail(err, FH_EXIT_FAILED, "out of memory for the Sturm count's fronts (n = %d)", t->n);
    return 0;
}
