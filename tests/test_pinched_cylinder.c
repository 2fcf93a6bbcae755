/* Pinched cylinder with end diaphragms (MacNeal & Harder 1985; REFERENCES.md): R = 300,
 * L = 600, t = 3, E = 3e6, nu = 0.3, two opposite radial loads P = 1 at mid-length, ends
 * on rigid diaphragms. One-eighth model with symmetry (the loaded node carries P/4), built
 * in code and solved through the real global path. Oracle: the closed-form radial
 * displacement under the load, 164.24 P/(E t) = 1.8248e-5; 32 x 32 S4 within 3 %. */
#include "testlib.h"
#include "elem_cylinder.h"
#include "util/fh_math.h"

static double pinched(int n, int tri)
{
    cyl_mesh c = {n, n, 300.0, 300.0, FH_PI / 2};
    fh_error err = {0};
    fem_model *m = cyl_model(&c, tri, 3e6, 0.3, 0.0, 3.0, &err);
    if (!m) { printf("# model: %s\n", err.msg); return NAN; }
    int sym_x[3] = {1, 5, 6}, sym_y[3] = {2, 4, 6}, sym_z[3] = {3, 4, 5};
    for (int j = 0; j <= n; j++) {
        cyl_fix(m, &c, n, j, 2, 3);              /* diaphragm at x = 300: uy = uz = 0 */
        cyl_fix_dofs(m, &c, 0, j, sym_x, 3);     /* load plane x = 0: XSYMM */
    }
    for (int i = 0; i <= n; i++) {
        cyl_fix_dofs(m, &c, i, 0, sym_y, 3);     /* phi = 0, plane y = 0: YSYMM */
        cyl_fix_dofs(m, &c, i, n, sym_z, 3);     /* phi = 90 deg, plane z = 0: ZSYMM */
    }
    int st = fem_model_add_step(m, "pinch", FEM_STEP_STATIC);
    int load = fem_model_node_index(m, cyl_id(&c, 0, 0));
    fem_step_add_cload(&m->step[st], load, 3, -0.25);
    double *u = calloc((size_t)(6 * m->nnode), sizeof *u), w = NAN;
    if (cyl_solve(m, u, &err)) printf("# solve: %s\n", err.msg);
    else w = -u[6 * load + 2];
    free(u);
    fem_model_free(m);
    return w;
}

int main(void)
{
    test_plan(1);
    double w = pinched(32, 0);
    test_close("pinched cylinder 32x32 S4: radial displacement under the load within 3 % of 1.8248e-5", w, 1.8248e-5, 0.03);
    return test_summary();
}
