/* Convergence of the shell elements on the two MacNeal-Harder benchmarks of
 * REFERENCES.md (Scordelis-Lo roof, target 0.3024; pinched cylinder, target 1.8248e-5),
 * S4 and S3 (each quad split in two) on 4x4 ... 32x32 meshes, through the real global
 * path (the same model builder as tests/test_scordelis_lo.c and test_pinched_cylinder.c).
 * Prints the table that goes into the README; a few seconds in all. */
#include "util/fh_math.h"
#include "../tests/elem_cylinder.h"
#include <time.h>

static double roof(int n, int tri)
{
    const double pi = FH_PI;
    cyl_mesh c = {n, n, 25.0, 25.0, 40.0 * pi / 180.0};
    fh_error err = {0};
    fem_model *m = cyl_model(&c, tri, 4.32e8, 0.0, 360.0, 0.25, &err);
    if (!m) return NAN;
    int sym_x[3] = {1, 5, 6}, sym_y[3] = {2, 4, 6};
    for (int j = 0; j <= n; j++) {
        cyl_fix(m, &c, n, j, 2, 3);
        cyl_fix_dofs(m, &c, 0, j, sym_x, 3);
    }
    for (int i = 0; i <= n; i++) cyl_fix_dofs(m, &c, i, 0, sym_y, 3);
    int st = fem_model_add_step(m, "gravity", FEM_STEP_STATIC);
    fem_dload d = {FEM_DLOAD_GRAV, -1, -1, 1.0, {0, 0, -1}};
    fem_step_add_dload(&m->step[st], &d);
    double *u = calloc((size_t)(6 * m->nnode), sizeof *u), w = NAN;
    if (!cyl_solve(m, u, &err)) w = -u[6 * fem_model_node_index(m, cyl_id(&c, 0, n)) + 2];
    free(u);
    fem_model_free(m);
    return w;
}

static double pinched(int n, int tri)
{
    const double pi = FH_PI;
    cyl_mesh c = {n, n, 300.0, 300.0, pi / 2};
    fh_error err = {0};
    fem_model *m = cyl_model(&c, tri, 3e6, 0.3, 0.0, 3.0, &err);
    if (!m) return NAN;
    int sym_x[3] = {1, 5, 6}, sym_y[3] = {2, 4, 6}, sym_z[3] = {3, 4, 5};
    for (int j = 0; j <= n; j++) {
        cyl_fix(m, &c, n, j, 2, 3);
        cyl_fix_dofs(m, &c, 0, j, sym_x, 3);
    }
    for (int i = 0; i <= n; i++) {
        cyl_fix_dofs(m, &c, i, 0, sym_y, 3);
        cyl_fix_dofs(m, &c, i, n, sym_z, 3);
    }
    int st = fem_model_add_step(m, "pinch", FEM_STEP_STATIC);
    int load = fem_model_node_index(m, cyl_id(&c, 0, 0));
    fem_step_add_cload(&m->step[st], load, 3, -0.25);
    double *u = calloc((size_t)(6 * m->nnode), sizeof *u), w = NAN;
    if (!cyl_solve(m, u, &err)) w = -u[6 * load + 2];
    free(u);
    fem_model_free(m);
    return w;
}

int main(void)
{
    int ns[4] = {4, 8, 16, 32};
    clock_t t0 = clock();
    printf("shell convergence (value / target)\n");
    printf("| mesh | Scordelis-Lo S4 | Scordelis-Lo S3 | pinched cyl. S4 | pinched cyl. S3 |\n");
    printf("| --- | --- | --- | --- | --- |\n");
    for (int k = 0; k < 4; k++) {
        double a = roof(ns[k], 0), b = roof(ns[k], 1), c = pinched(ns[k], 0), d = pinched(ns[k], 1);
        printf("| %dx%d | %.4f (%.3f) | %.4f (%.3f) | %.4e (%.3f) | %.4e (%.3f) |\n", ns[k], ns[k], a, a / 0.3024, b,
               b / 0.3024, c, c / 1.8248e-5, d, d / 1.8248e-5);
    }
    printf("(%.1f s CPU)\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
    return 0;
}
