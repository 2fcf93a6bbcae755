/* Scordelis-Lo roof (MacNeal & Harder 1985; REFERENCES.md): R = 25, L = 50, 80 degree
 * opening, t = 0.25, E = 4.32e8, nu = 0, self-weight 90 per unit area (as *DLOAD GRAV on
 * a density of 360 with g = 1), curved ends on rigid diaphragms, straight edges free.
 * Quarter model with symmetry, built in code and solved through the real global path.
 * Oracle: the published vertical displacement 0.3024 at the mid-point of the free edge:
 * 16 x 16 S4 within 1.5 %, the same mesh of S3 (each quad split in two) within 3 %. */
#include "testlib.h"
#include "elem_cylinder.h"
#include "util/fh_math.h"

#define TARGET 0.3024

/* Vertical displacement at the free-edge mid-point, or NAN with a message. */
static double roof(int n, int tri)
{
    cyl_mesh c = {n, n, 25.0, 25.0, 40.0 * FH_PI / 180.0};
    fh_error err = {0};
    fem_model *m = cyl_model(&c, tri, 4.32e8, 0.0, 360.0, 0.25, &err);
    if (!m) { printf("# model: %s\n", err.msg); return NAN; }
    int sym_x[3] = {1, 5, 6}, sym_y[3] = {2, 4, 6};
    for (int j = 0; j <= n; j++) {
        cyl_fix(m, &c, n, j, 2, 3);              /* diaphragm at x = 25: uy = uz = 0 */
        cyl_fix_dofs(m, &c, 0, j, sym_x, 3);     /* mid-span x = 0: XSYMM */
    }
    for (int i = 0; i <= n; i++) cyl_fix_dofs(m, &c, i, 0, sym_y, 3);   /* crown y = 0: YSYMM */
    int st = fem_model_add_step(m, "gravity", FEM_STEP_STATIC);
    fem_dload d = {FEM_DLOAD_GRAV, -1, -1, 1.0, {0, 0, -1}};
    fem_step_add_dload(&m->step[st], &d);
    double *u = calloc((size_t)(6 * m->nnode), sizeof *u), w = NAN;
    if (cyl_solve(m, u, &err)) printf("# solve: %s\n", err.msg);
    else w = -u[6 * fem_model_node_index(m, cyl_id(&c, 0, n)) + 2];
    free(u);
    fem_model_free(m);
    return w;
}

int main(void)
{
    test_plan(2);
    double w4 = roof(16, 0), w3 = roof(16, 1);
    test_close("Scordelis-Lo roof 16x16 S4: free-edge mid-point deflection within 1.5 % of 0.3024", w4, TARGET, 0.015);
    test_close("Scordelis-Lo roof 16x16x2 S3: free-edge mid-point deflection within 3 % of 0.3024", w3, TARGET, 0.03);
    return test_summary();
}
