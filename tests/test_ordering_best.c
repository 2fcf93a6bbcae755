/* The default ordering ("best": AMD, and METIS where AMD's fill is high, the one of least
 * fill kept), whose METIS try orders the graph of the equations' blocks (a node's six DOFs)
 * instead of the equations' graph (fem_order_blocks.c). On patterns built like the
 * assembly's (a grid of nodes, six equations each, numbered by node):
 * - a square grid of 150 x 150 nodes, where METIS wins: "best" keeps METIS, with no more
 *   fill than AMD and within 3 % of CHOLMOD's own METIS on the equations, and its factor
 *   solves A x = b to a residual of 1e-12; the same numbered DOF by DOF (no blocks found,
 *   METIS on the equations' graph): the same;
 * - a long strip, where AMD wins: "best" keeps AMD, fill equal to AMD's alone;
 * - a grid of single equations, whose AMD fill is not high enough for METIS to be tried:
 *   AMD. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cholmod.h>
#include "fem/solvers/fem_solver.h"
#include "testlib.h"

/* The pattern of an nx x ny grid of nodes (8 neighbours each), d equations a node,
 * numbered node by node (by_dof 0: as the assembly does) or DOF by DOF (1: no blocks to
 * find); values: a block Laplacian made definite (6 on the diagonal, -1/8 between nodes,
 * 0.1 inside a node). */
typedef struct entry { int row, col; double v; } entry;

static int by_col(const void *a, const void *b)
{
    const entry *x = a, *y = b;
    return x->col != y->col ? (x->col > y->col) - (x->col < y->col) : (x->row > y->row) - (x->row < y->row);
}

static fem_csc *grid(int nx, int ny, int d, int by_dof)
{
    int nn = nx * ny, n = nn * d;
    entry *e = malloc(sizeof *e * (size_t)n * (size_t)(9 * d));
    size_t q = 0;
    for (int node = 0; node < nn; node++) {
        int ix = node % nx, iy = node / nx;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int jx = ix + dx, jy = iy + dy, other = jy * nx + jx;
                if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
                for (int k = 0; k < d; k++)
                    for (int r = 0; r < d; r++) {
                        int i = by_dof ? r * nn + other : other * d + r, j = by_dof ? k * nn + node : node * d + k;
                        if (i > j) continue;
                        double v = other != node ? -0.125 : r == k ? 6.0 : 0.1;
                        e[q++] = (entry){ i, j, v };
                    }
            }
    }
    qsort(e, q, sizeof *e, by_col);
    fem_csc *A = fem_csc_new(n, q);
    for (size_t k = 0; k < q; k++) { A->rowind[k] = e[k].row; A->val[k] = e[k].v; A->colptr[e[k].col + 1] = (int)k + 1; }
    for (int j = 0; j < n; j++) if (A->colptr[j + 1] < A->colptr[j]) A->colptr[j + 1] = A->colptr[j];
    free(e);
    return A;
}

static double fill(const fem_csc *A, fem_ordering o, int *ordering)
{
    fem_factor_stats st;
    fh_error err = { 0, "" };
    if (fem_factor_predict(A, o, &st, &err)) { printf("  %s\n", err.msg); return -1; }
    if (ordering) *ordering = st.ordering;
    return st.nnz_factor;
}

/* ||A x - b|| / ||b|| after a solve with the "best" factor. */
static double solve_residual(const fem_csc *A)
{
    int n = A->n;
    double *b = malloc(sizeof(double) * (size_t)n), *x = malloc(sizeof(double) * (size_t)n);
    double *r = malloc(sizeof(double) * (size_t)n), num = 0, den = 0;
    for (int i = 0; i < n; i++) b[i] = sin(0.1 * i) + 0.5;
    fem_factor *F = NULL;
    fh_error err = { 0, "" };
    int rc = fem_factor_new(A, NULL, 0, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) rc = fem_factor_solve(F, b, x, 1, &err);
    if (!rc) {
        fem_csc_symv(A, x, r);
        for (int i = 0; i < n; i++) { num += (r[i] - b[i]) * (r[i] - b[i]); den += b[i] * b[i]; }
    }
    fem_factor_free(F);
    free(b); free(x); free(r);
    return rc ? INFINITY : sqrt(num / den);
}

static void one(const char *what, int nx, int ny, int d, int by_dof, int metis_wins)
{
    fem_csc *A = grid(nx, ny, d, by_dof);
    int ob = -1;
    double amd = fill(A, FEM_ORDER_AMD, NULL), metis = fill(A, FEM_ORDER_METIS, NULL), best = fill(A, FEM_ORDER_BEST, &ob);
    char name[200];
    if (metis_wins) {
        snprintf(name, sizeof name, "%s (%d equations): best keeps METIS, no more fill than AMD, within 3 %% of "
                 "CHOLMOD's METIS", what, A->n);
        test_check(ob == CHOLMOD_METIS && best > 0 && best <= amd && fabs(best - metis) <= 0.03 * metis, name,
                   "nnz(L) best %.0f (ordering %d), AMD %.0f, METIS %.0f", best, ob, amd, metis);
        double res = solve_residual(A);
        snprintf(name, sizeof name, "%s: the best factor solves A x = b", what);
        test_check(res < 1e-12, name, "relative residual %.3g", res);
    } else {
        snprintf(name, sizeof name, "%s (%d equations): best keeps AMD, its fill", what, A->n);
        test_check(ob == CHOLMOD_AMD && best == amd, name, "nnz(L) best %.0f (ordering %d), AMD %.0f, METIS %.0f",
                   best, ob, amd, metis);
    }
    fem_csc_free(A);
}

int main(void)
{
    test_plan(6);
    one("square grid of 6-DOF nodes", 150, 150, 6, 0, 1);
    one("the same grid numbered DOF by DOF", 150, 150, 6, 1, 1);
    one("long strip of 6-DOF nodes", 2000, 4, 6, 0, 0);
    one("square grid of single equations", 250, 250, 1, 0, 0);
    return test_summary();
}
