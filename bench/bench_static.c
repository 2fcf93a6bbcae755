/* Static solution speed on a model users would call large: a square S4 plate, clamped on
 * its edges, under uniform pressure, built in code with at least 500,000 equations.
 * Prints assembly time, the ordering/analysis and factorisation times, the DOF count,
 * the factor's entries, the factorisation's GFLOP/s (CHOLMOD's flop count / factor
 * time), the solve time, and the centre deflection against the Kirchhoff clamped-plate
 * value 0.00126532 q a^4 / D (Timoshenko & Woinowsky-Krieger, table 35: 0.00126) as a
 * sanity check. Usage: bench_static [NODES_PER_SIDE] (default 291: 501,126 equations). */
#include "fem/fem_assembly.h"
#include "fem/fem_model.h"
#include "fem/solvers/fem_solver.h"
#include "util/progress.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static fem_model *plate(int n, double a, double t, double E, double nu, double q, fh_error *err)
{
    fem_model *m = fem_model_new();
    fem_model_add_material(m, "STEEL", E, nu, 7850, err);
    m->mat[0].has_elastic = 1;
    m->mat[0].has_density = 1;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            fem_model_add_node(m, 1 + j * n + i, a * i / (n - 1), a * j / (n - 1), 0, err);
    int set = fem_model_add_set(m, "PLATE", 1, err);
    for (int j = 0; j + 1 < n; j++)
        for (int i = 0; i + 1 < n; i++) {
            int c = 1 + j * n + i, nodes[4] = { c, c + 1, c + 1 + n, c + n };
            fem_set_add(&m->set[set], fem_model_add_element(m, j * (n - 1) + i + 1, FEM_EL_S4, nodes, 4, err));
        }
    fem_section s;
    memset(&s, 0, sizeof s);
    s.kind = FEM_SEC_SHELL; s.elset = set; s.material = 0; s.thickness = t;
    fem_model_add_section(m, &s, err);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            if (i == 0 || j == 0 || i == n - 1 || j == n - 1) fem_model_add_bc(m, j * n + i, 1, 6, 0.0);
    int st = fem_model_add_step(m, "pressure", FEM_STEP_STATIC);
    fem_dload d = { FEM_DLOAD_P, set, -1, q, { 0, 0, 0 } };
    fem_step_add_dload(&m->step[st], &d);
    return m;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 291;
    if (n < 3) { fprintf(stderr, "bench_static: NODES_PER_SIDE must be at least 3\n"); return 2; }
    const double a = 1.0, t = 0.01, E = 2.1e11, nu = 0.3, q = 1e4;
    fh_error err = { 0, "" };
    double t0 = fh_now();
    fem_model *m = plate(n, a, t, E, nu, q, &err);
    double build_s = fh_now() - t0;
    fem_system *s = NULL;
    fem_factor *F = NULL;
    double *f = NULL;
    int rc = fem_system_new(m, &m->step[0], NULL, &s, &err);
    if (!rc) {
        f = malloc(sizeof(double) * (size_t)s->neq);
        rc = f ? fem_system_load(m, s, &m->step[0], f, &err) : fh_fail(&err, 1, "out of memory");
    }
    if (!rc) rc = fem_factor_new(s->K, NULL, 0.0, FEM_FACTOR_LLT, &F, NULL, &err);
    double solve_s = 0;
    if (!rc) {
        t0 = fh_now();
        rc = fem_factor_solve(F, f, f, 1, &err);
        solve_s = fh_now() - t0;
    }
    if (rc) {
        fprintf(stderr, "bench_static: %s\n", err.msg);
        return 1;
    }
    const fem_factor_stats *st = fem_factor_get_stats(F);
    double D = E * t * t * t / (12 * (1 - nu * nu));
    int centre = (n / 2) * n + n / 2;
    int eq = s->eq_of_dof[6 * centre + 2];
    double w = eq >= 0 ? f[eq] : 0, w_kirchhoff = 0.00126532 * q * a * a * a * a / D;
    printf("bench_static: clamped S4 plate %d x %d nodes, %d elements\n", n, n, m->nelem);
    printf("  equations (DOF)          %d\n", s->neq);
    printf("  K entries (upper)        %zu\n", fem_csc_nnz(s->K));
    printf("  model build              %.3f s\n", build_s);
    printf("  assembly                 %.3f s\n", s->assemble_s);
    printf("  ordering + analysis      %.3f s\n", st->analyse_s);
    printf("  factorisation            %.3f s\n", st->factor_s);
    printf("  factor entries nnz(L)    %.0f\n", st->nnz_factor);
    printf("  factorisation flops      %.3g\n", st->flops);
    printf("  factorisation rate       %.2f GFLOP/s\n", st->factor_s > 0 ? st->flops / st->factor_s / 1e9 : 0.0);
    printf("  solve                    %.3f s\n", solve_s);
    if (n % 2 == 1)
        printf("  centre deflection        %.6g m (Kirchhoff %.6g, ratio %.4f)\n", -w, w_kirchhoff, -w / w_kirchhoff);
    else
        printf("  deflection near centre   %.6g m (Kirchhoff at the centre %.6g)\n", -w, w_kirchhoff);
    free(f);
    fem_factor_free(F);
    fem_system_free(s);
    fem_model_free(m);
    return 0;
}
