/* The default numeric LL^T (our multifrontal factorisation on CHOLMOD's analysis,
 * fem_multifrontal.h) on every kind of element the reader takes: an S4 plate, an S3 plate,
 * a B31 space frame, a plate of S4 and S3 with B31 stiffeners, and a plate on SPRINGA
 * springs with MASS elements. For each model, K + c M (c = 1000: the modes' kind of shift)
 * is factorised by ours on one thread and on two, through CHOLMOD's long-index interface,
 * and by CHOLMOD's own numeric factorisation (fem_testing.h), and every factor's solve is
 * held against dense LAPACK's dposv of the same matrix; ours and CHOLMOD's must also agree
 * with each other to rounding (1e-11 of the largest entry, ten times under the dposv
 * checks' bound). Two threads must really have split the tree, or the check fails. */
#include <lapacke.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_testing.h"
#include "modes_testinp.h"
#include "testlib.h"

#define SHIFT (-1000.0)

static void grid_nodes(mt_buf *b, int n, double a)
{
    mt_printf(b, "*NODE\n");
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) mt_printf(b, "%d, %.17g, %.17g, 0\n", 1 + i + (n + 1) * j, a * i / n, a * j / n);
}

/* Squares i < tri_cols of each row as two S3, the rest S4 (tri_cols = n: all S3). */
static void grid_shells(mt_buf *b, int n, int tri_cols)
{
    int nn = n + 1, id = 1;
    if (tri_cols < n) {
        mt_printf(b, "*ELEMENT, TYPE=S4, ELSET=QUADS\n");
        for (int j = 0; j < n; j++)
            for (int i = tri_cols; i < n; i++) {
                int p = 1 + i + nn * j;
                mt_printf(b, "%d, %d, %d, %d, %d\n", id++, p, p + 1, p + 1 + nn, p + nn);
            }
    }
    if (tri_cols > 0) {
        mt_printf(b, "*ELEMENT, TYPE=S3, ELSET=TRIS\n");
        for (int j = 0; j < n; j++)
            for (int i = 0; i < tri_cols; i++) {
                int p = 1 + i + nn * j;
                mt_printf(b, "%d, %d, %d, %d\n%d, %d, %d, %d\n", id, p, p + 1, p + 1 + nn, id + 1, p, p + 1 + nn, p + nn);
                id += 2;
            }
    }
    mt_printf(b, "*ELSET, ELSET=PLATE\n%s\n", tri_cols == 0 ? "QUADS" : tri_cols == n ? "TRIS" : "QUADS, TRIS");
    mt_printf(b, "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n");
}

static const char *steel = "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n";
static const char *step = "*STEP\n*FREQUENCY\n6\n*END STEP\n";

/* A 1 m plate of n x n squares clamped along x = 0; tri_cols, stiffeners, springs: the
 * mixed and the spring-and-mass variants. */
static char *plate(int n, int tri_cols, int stiffener, int springs)
{
    mt_buf b = { 0 };
    int nn = n + 1;
    grid_nodes(&b, n, 1.0);
    grid_shells(&b, n, tri_cols);
    mt_printf(&b, "%s", steel);
    if (stiffener) {          /* B31 along y = 1/2, sharing the plate's nodes */
        mt_printf(&b, "*ELEMENT, TYPE=B31, ELSET=STIFF\n");
        for (int i = 0; i < n; i++) mt_printf(&b, "%d, %d, %d\n", 100000 + i, 1 + i + nn * (n / 2), 2 + i + nn * (n / 2));
        mt_printf(&b, "*BEAM SECTION, ELSET=STIFF, MATERIAL=STEEL, SECTION=RECT\n0.02, 0.06\n0, 0, 1\n");
    }
    if (springs) {            /* each node of x = 1 on a spring to its own fixed node below; masses at every fourth node */
        mt_printf(&b, "*NODE\n");
        for (int j = 0; j <= n; j++) mt_printf(&b, "%d, 1, %.17g, -0.5\n", 200000 + j, (double)j / n);
        mt_printf(&b, "*NSET, NSET=GROUND, GENERATE\n200000, %d, 1\n", 200000 + n);
        mt_printf(&b, "*ELEMENT, TYPE=SPRINGA, ELSET=SPR\n");
        for (int j = 0; j <= n; j++) mt_printf(&b, "%d, %d, %d\n", 300000 + j, nn * (j + 1), 200000 + j);
        mt_printf(&b, "*SPRING, ELSET=SPR\n\n1.0e6\n*ELEMENT, TYPE=MASS, ELSET=PM\n");
        for (int k = 1; k <= nn * nn; k += 4) mt_printf(&b, "%d, %d\n", 400000 + k, k);
        mt_printf(&b, "*MASS, ELSET=PM\n25.\n");
    }
    mt_printf(&b, "*NSET, NSET=EDGE, GENERATE\n1, %d, %d\n*BOUNDARY\nEDGE, ENCASTRE\n", 1 + nn * n, nn);
    if (springs) mt_printf(&b, "GROUND, ENCASTRE\n");
    mt_printf(&b, "%s", step);
    return b.s;
}

/* A space frame of B31 members on an m x m x m grid of nodes 0.5 m apart, the base clamped. */
static char *frame(int m)
{
    mt_buf b = { 0 };
    mt_printf(&b, "*NODE\n");
#define NODE(i, j, k) (1 + (i) + m * ((j) + m * (k)))
    for (int k = 0; k < m; k++)
        for (int j = 0; j < m; j++)
            for (int i = 0; i < m; i++) mt_printf(&b, "%d, %g, %g, %g\n", NODE(i, j, k), 0.5 * i, 0.5 * j, 0.5 * k);
    mt_printf(&b, "*ELEMENT, TYPE=B31, ELSET=FRAME\n");
    int id = 1;
    for (int k = 0; k < m; k++)
        for (int j = 0; j < m; j++)
            for (int i = 0; i < m; i++) {
                if (i + 1 < m) mt_printf(&b, "%d, %d, %d\n", id++, NODE(i, j, k), NODE(i + 1, j, k));
                if (j + 1 < m) mt_printf(&b, "%d, %d, %d\n", id++, NODE(i, j, k), NODE(i, j + 1, k));
                if (k + 1 < m) mt_printf(&b, "%d, %d, %d\n", id++, NODE(i, j, k), NODE(i, j, k + 1));
            }
    mt_printf(&b, "%s*BEAM SECTION, ELSET=FRAME, MATERIAL=STEEL, SECTION=RECT\n0.05, 0.08\n0.267, 0.535, 0.802\n", steel);
    mt_printf(&b, "*NSET, NSET=BASE, GENERATE\n1, %d, 1\n*BOUNDARY\nBASE, ENCASTRE\n%s", m * m, step);
#undef NODE
    return b.s;
}

/* dposv's solution of (K - SHIFT M) x = b, b[i] = sin(0.37 i) + 0.1; NULL on failure. */
static double *dense_solution(const fem_csc *K, const fem_csc *M)
{
    int n = K->n;
    double *D = calloc((size_t)n * n, sizeof *D), *x = malloc(sizeof(double) * (size_t)n);
    for (int j = 0; j < n; j++)
        for (int p = K->colptr[j]; p < K->colptr[j + 1]; p++)
            D[(size_t)j * n + K->rowind[p]] = D[(size_t)K->rowind[p] * n + j] = K->val[p] - SHIFT * M->val[p];
    for (int i = 0; i < n; i++) x[i] = sin(0.37 * i) + 0.1;
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', n, 1, D, n, x, n);
    free(D);
    if (info) { free(x); return NULL; }
    return x;
}

static double max_rel(const double *x, const double *ref, int n)
{
    double worst = 0, scale = 0;
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs(ref[i]));
    for (int i = 0; i < n; i++) worst = fmax(worst, fabs(x[i] - ref[i]) / scale);
    return worst;
}

enum { WAY_ONE, WAY_TWO, WAY_LONG, WAY_CHOLMOD, NWAY };
static const char *const way_name[NWAY] = { "ours, one thread", "ours, two threads", "ours, long-index interface",
                                            "CHOLMOD's numeric factorisation" };

/* One way's solution into x (n); the method it reports and the threads ours used. */
static int solve_one_way(const fem_system *s, int way, double *x, const char **method, int *threads, fh_error *err)
{
    fem_factor_options o = FEM_FACTOR_DEFAULTS;
    o.index64 = way == WAY_LONG;
    fem_testing_numeric_cholmod(way == WAY_CHOLMOD);
    fem_testing_numeric_threads(way == WAY_ONE ? 1 : 2);
    fem_factor *F = NULL;
    int rc = fem_factor_new_opts(s->K, s->M, SHIFT, FEM_FACTOR_LLT, &o, &F, NULL, err);
    *method = rc ? "failed" : fem_factor_get_method(F)->method;
    *threads = fem_testing_numeric_threads_used(F);
    for (int i = 0; i < s->neq; i++) x[i] = sin(0.37 * i) + 0.1;
    if (!rc) rc = fem_factor_solve(F, x, x, 1, err);
    fem_factor_free(F);
    fem_testing_numeric_cholmod(0);
    fem_testing_numeric_threads(2);
    return rc;
}

/* Five checks: each way against dposv, and ours against CHOLMOD's. */
static void one_model(const char *what, char *text)
{
    fem_model *m = NULL;
    fem_system *s = NULL;
    fh_error err = { 0 };
    int rc = mt_system(text, &m, &s, &err);
    if (rc) printf("  %s: %s\n", what, err.msg);
    int n = rc ? 0 : s->neq;
    double *xd = rc ? NULL : dense_solution(s->K, s->M);
    double *x[NWAY] = { 0 };
    char name[160];
    for (int w = 0; w < NWAY; w++) {
        const char *method = "none";
        int threads = 0;
        x[w] = malloc(sizeof(double) * ((size_t)n + 1));
        int bad = !xd || solve_one_way(s, w, x[w], &method, &threads, &err);
        double e = bad ? INFINITY : max_rel(x[w], xd, n);
        int ok = e < 1e-10 && !strcmp(method, w == WAY_CHOLMOD ? "cholmod_in_core" : "multifrontal_in_core");
        if (w == WAY_ONE) ok = ok && threads == 1;
        if (w == WAY_TWO) ok = ok && threads == 2;
        snprintf(name, sizeof name, "%s (%d equations), %s: solves as dposv", what, n, way_name[w]);
        test_check(ok, name, "method %s, threads %d, error %.3g%s%s", method, threads, e, bad && rc == 0 ? ": " : "",
                   bad && rc == 0 ? err.msg : "");
    }
    double d = xd ? fmax(max_rel(x[WAY_ONE], x[WAY_CHOLMOD], n), max_rel(x[WAY_TWO], x[WAY_CHOLMOD], n)) : INFINITY;
    snprintf(name, sizeof name, "%s: ours and CHOLMOD's numeric factorisations agree to rounding", what);
    test_check(d < 1e-11, name, "largest difference %.3g", d);
    for (int w = 0; w < NWAY; w++) free(x[w]);
    free(xd);
    fem_system_free(s);
    fem_model_free(m);
    free(text);
}

int main(void)
{
    test_plan(5 * 5);
    one_model("S4 plate", plate(16, 0, 0, 0));
    one_model("S3 plate", plate(12, 12, 0, 0));
    one_model("B31 frame", frame(6));
    one_model("S4, S3 and B31 stiffener", plate(16, 4, 1, 0));
    one_model("S4 plate on springs, with masses", plate(14, 0, 0, 1));
    return test_summary();
}
