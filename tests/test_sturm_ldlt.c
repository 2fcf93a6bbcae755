/* The Sturm count by our own multifrontal LDL^T on the LL^T's supernodes (src/fem/solvers/
 * fem_multifrontal.c) against dense LAPACK (dsygvd) as the oracle:
 *  - an S4 plate (a real CHOLMOD tree): at shifts halfway between eigenvalues k and k+1 the
 *    count is k+1, on one thread and on two, with the same flops; at shifts 1e-7 below and
 *    above an eigenvalue (where pivots come small) every count that is not refused is
 *    exact, and through fem_inertia_tree (MUMPS when refused) all are;
 *  - the same plate's modes through fem_modes_solve: the count is ours, and it is the
 *    number of modes below the shift;
 *  - tridiag(1, 0, 1) on a chain of one-column supernodes, two chains of it joined at a root:
 *    every pivot in order is zero, so every front is delayed to its parent and the parent
 *    takes 2x2 pivots; the count is the dense one (half the eigenvalues are negative);
 *  - a matrix with an entry outside the tree's pattern is refused, not miscounted. */
#include <lapacke.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_modal.h"
#include "fem/solvers/fem_inertia.h"
#include "fem/solvers/fem_multifrontal.h"
#include "fem/solvers/fem_solver.h"
#include "lanczos_testmodels.h"
#include "modes_testinp.h"
#include "testlib.h"

/* Dense symmetric, column-major, of an upper-triangle matrix. */
static double *dense_of(const fem_csc *A)
{
    int n = A->n;
    double *D = calloc((size_t)n * n, sizeof *D);
    for (int j = 0; j < n; j++)
        for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++)
            D[(size_t)j * n + A->rowind[p]] = D[(size_t)A->rowind[p] * n + j] = A->val[p];
    return D;
}

static int dense_eigs(const fem_csc *K, const fem_csc *M, double *w)
{
    double *A = dense_of(K), *B = dense_of(M);
    int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'N', 'U', K->n, A, K->n, B, K->n, w);
    free(A); free(B);
    return info;
}

static int below(const double *w, int n, double s)
{
    int k = 0;
    while (k < n && w[k] < s) k++;
    return k;
}

/* The first k' >= k with eigenvalues k' and k'+1 apart by 1e-4 relative (and k-1, k'
 * too), -1 if none. */
static int next_gap(const double *w, int n, int k)
{
    for (; k >= 0 && k + 1 < n; k++)
        if (w[k + 1] - w[k] > 1e-4 * fabs(w[k + 1]) && (k == 0 || w[k] - w[k - 1] > 1e-4 * fabs(w[k]))) return k;
    return -1;
}

/* Plate checks: 5. */
static void plate_counts(void)
{
    char *text = mt_plate(14, 1.0, 0.01, 2.1e11, 0.3, 7850, 1);
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_factor *F = NULL;
    fem_mf_tree *t = NULL;
    fh_error err = { 0 };
    int rc = mt_system(text, &m, &s, &err);
    int n = s ? s->neq : 0;
    double *w = malloc(sizeof(double) * (size_t)(n ? n : 1));
    if (!rc) rc = dense_eigs(s->K, s->M, w) ? FH_EXIT_FAILED : 0;
    if (!rc) rc = fem_factor_new(s->K, s->M, -1.0, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) t = fem_factor_tree(F);
    test_check(!rc && t && t->nsuper > 1, "plate: CHOLMOD's supernodal tree is read", "rc %d, %d equations, %d supernodes %s",
               rc, n, t ? t->nsuper : 0, err.msg);
    if (!t) {
        test_skip("plate: counts halfway between eigenvalues, 1 and 2 threads", "no tree");
        test_skip("plate: 1 and 2 threads do the same flops", "no tree");
        test_skip("plate: counts 1e-7 beside eigenvalues: not refused means exact", "no tree");
        test_skip("plate: fem_inertia_tree's counts are all exact", "no tree");
    } else {
        const int ks[] = { 0, 1, 5, 20, 100, 300, 600, 900, n - 2 };
        int bad = 0, refused = 0, tried = 0, two = 0;
        double fl1 = 0, fl2 = 0;
        for (size_t a = 0; a < sizeof ks / sizeof ks[0]; a++) {
            int k = next_gap(w, n, ks[a]);     /* a square plate has double eigenvalues */
            if (k < 0) continue;
            double sigma = 0.5 * (w[k] + w[k + 1]);
            for (int th = 1; th <= 2; th++) {
                fem_mf_result r;
                tried++;
                if (fem_mf_inertia(t, s->K, s->M, sigma, th, &r, &err)) { bad++; continue; }
                if (r.refused) { refused++; printf("  k %d threads %d: refused at column %d\n", k, th, r.refused_col); continue; }
                if (r.negative != k + 1) { bad++; printf("  k %d threads %d: counted %d\n", k, th, r.negative); }
                if (th == 1) fl1 += r.flops; else { fl2 += r.flops; two += r.threads == 2; }
            }
        }
        test_check(!bad && !refused && two > 0, "plate: counts halfway between eigenvalues, 1 and 2 threads",
                   "%d shifts, %d wrong, %d refused, %d on two threads", tried, bad, refused, two);
        test_check(fl1 > 0 && fl1 == fl2, "plate: 1 and 2 threads do the same flops", "%.6g and %.6g", fl1, fl2);
        int wrong = 0, refused_near = 0, wrong_tree = 0, near = 0;
        for (size_t a = 0; a < sizeof ks / sizeof ks[0]; a++) {
            int k = next_gap(w, n, ks[a]);
            if (k < 1) continue;
            for (int side = -1; side <= 1; side += 2) {
                double sigma = w[k] * (1 + side * 1e-7);
                int want = below(w, n, sigma);
                fem_mf_result r;
                near++;
                if (fem_mf_inertia(t, s->K, s->M, sigma, 2, &r, &err)) { wrong++; continue; }
                if (r.refused) { refused_near++; printf("  near %d (%+d): refused at column %d\n", k, side, r.refused_col); }
                else if (r.negative != want) { wrong++; printf("  near %d (%+d): counted %d, want %d\n", k, side, r.negative, want); }
                int got = -1;
                fem_factor_stats st;
                if (fem_inertia_tree(s->K, s->M, sigma, NULL, t, NULL, &got, &st, &err) || got != want) wrong_tree++;
            }
        }
        test_check(!wrong && near > 0, "plate: counts 1e-7 beside eigenvalues: not refused means exact",
                   "%d shifts, %d wrong, %d refused", near, wrong, refused_near);
        test_check(!wrong_tree && near > 0, "plate: fem_inertia_tree's counts are all exact", "%d shifts, %d wrong", near, wrong_tree);
    }
    fem_mf_tree_free(t);
    fem_factor_free(F);
    fem_modes *md = NULL;
    fem_modes_opts o = { .nev = 12, .quiet = 1 };
    rc = s ? fem_modes_solve(s->K, s->M, &o, &md, &err) : FH_EXIT_FAILED;
    int want = md ? below(w, n, md->sturm_shift) : -1;
    test_check(!rc && md->sturm_own_ldlt && md->sturm_count == want, "plate modes: the Sturm count is ours and exact",
               "rc %d, ours %d, count %d, dense %d %s", rc, md ? md->sturm_own_ldlt : -1, md ? md->sturm_count : -1,
               want, err.msg);
    fem_modes_free(md);
    free(w);
    fem_system_free(s);
    fem_model_free(m);
    free(text);
}

/* Two chains of nchain columns, each tridiag(1, 0, 1), the last of each joined to a root
 * column (entry 1, root diagonal 0): the path of 2 nchain + 1 nodes, whose eigenvalues are
 * 2 cos(k pi / (2 nchain + 2)), one of them 0; the tree: one-column supernodes, each the parent of
 * the one before, both chains' ends children of the root. extra: one entry outside the
 * tree's pattern (columns 0 and the root). */
static void chains(int nchain, int extra, fem_csc **Aout, fem_mf_tree **tout)
{
    int n = 2 * nchain + 1, root = n - 1;
    double *D = calloc((size_t)n * n, sizeof *D);
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < nchain; k++) {
            int i = c * nchain + k, up = k + 1 < nchain ? i + 1 : root;
            D[(size_t)i * n + up] = D[(size_t)up * n + i] = 1.0;
        }
    if (extra) D[(size_t)root * n] = D[root] = 0.5;
    fem_mf_tree *t = fem_mf_tree_new(n, n, 2 * (int64_t)n - 1);
    int64_t q = 0;
    for (int i = 0; i < n; i++) {
        t->perm[i] = i;
        t->super[i] = i;
        t->pi[i] = q;
        t->rows[q++] = i;
        if (i != root) t->rows[q++] = (i % nchain) + 1 < nchain && i < 2 * nchain ? i + 1 : root;
    }
    t->super[n] = n;
    t->pi[n] = q;
    *Aout = tm_csc(D, n);
    *tout = t;
    free(D);
}

/* Chain checks: 3. */
static void chain_counts(void)
{
    fem_csc *A = NULL;
    fem_mf_tree *t = NULL;
    chains(40, 0, &A, &t);
    int n = A->n;
    double *D = dense_of(A), *w = malloc(sizeof(double) * (size_t)n), *one = malloc(sizeof(double) * (size_t)n * n);
    for (size_t q = 0; q < (size_t)n * n; q++) one[q] = q % ((size_t)n + 1) == 0 ? 1.0 : 0.0;
    fem_csc *eye = tm_csc(one, n);     /* its own pattern: K - sigma*M is formed */
    int info = LAPACKE_dsyevd(LAPACK_COL_MAJOR, 'N', 'U', n, D, n, w);
    const double sigma = 1e-3;       /* pivots -1e-3 beside 1: each fails the threshold test */
    int want = below(w, n, sigma);
    fh_error err = { 0 };
    for (int th = 1; th <= 2; th++) {
        fem_mf_result r;
        int rc = fem_mf_inertia(t, A, eye, sigma, th, &r, &err);
        char name[120];
        snprintf(name, sizeof name, "tiny pivots, %d thread%s: fronts delayed, 2x2 pivots, the dense count", th,
                 th > 1 ? "s" : "");
        test_check(!rc && !info && !r.refused && r.negative == want && r.delayed_fronts > 0 && r.threads == th, name,
                   "counted %d, dense %d, %d delayed, %d pivoted, refused %d, threads %d", r.negative, want,
                   r.delayed_fronts, r.pivoted_fronts, r.refused, r.threads);
    }
    fem_csc_free(A);
    fem_mf_tree_free(t);
    chains(40, 1, &A, &t);
    fem_mf_result r;
    int rc = fem_mf_inertia(t, A, NULL, 0.0, 2, &r, &err);
    test_check(!rc && r.refused, "an entry outside the tree's pattern: refused", "rc %d, refused %d", rc, r.refused);
    fem_csc_free(A);
    fem_mf_tree_free(t);
    fem_csc_free(eye);
    free(one);
    free(D);
    free(w);
}

int main(void)
{
    test_plan(9);
    plate_counts();
    chain_counts();
    return test_summary();
}
