/* Mass and stiffness together: the lowest natural frequencies of a simply supported
 * square Kirchhoff plate (REFERENCES.md: f_mn = (pi/2)((m/a)^2 + (n/b)^2) sqrt(D/(rho h)))
 * from a 10 x 10 mesh of S4 (consistent and lumped mass) and of S3 (each quad split in
 * two), assembled densely and solved with LAPACK's generalized symmetric eigensolver.
 * Thin plate (a/t = 100), edges w = 0 with the rotation along the edge fixed. With
 * consistent mass the error must also fall like h^2 from a 5 x 5 to the 10 x 10 mesh
 * (ratio near 4), which shows convergence to the closed form, not mere closeness. */
#include "elem_dense_fe.h"
#include "testlib.h"
#include "util/fh_math.h"

/* Relative error of f11 on an NE x NE mesh; checks f11 and f12 against tol1, tol2
 * unless tol1 is 0. */
static double run(const char *name, int NE, int tri, int lumped, double tol1, double tol2)
{
    fem_shell_props p = {2.1e11, 0.3, 7850, 0.01};
    double (*x)[3] = malloc(sizeof(double[3]) * (NE + 1) * (NE + 1)), ferr = NAN;
    for (int i = 0; i <= NE; i++)
        for (int j = 0; j <= NE; j++) {
            x[i * (NE + 1) + j][0] = (double)i / NE;
            x[i * (NE + 1) + j][1] = (double)j / NE;
            x[i * (NE + 1) + j][2] = 0;
        }
    dfe d;
    dfe_init(&d, (NE + 1) * (NE + 1), (const double(*)[3])x);
    for (int i = 0; i < NE; i++)
        for (int j = 0; j < NE; j++) {
            int q[4] = {i * (NE + 1) + j, (i + 1) * (NE + 1) + j, (i + 1) * (NE + 1) + j + 1, i * (NE + 1) + j + 1};
            int t1[3] = {q[0], q[1], q[2]}, t2[3] = {q[0], q[2], q[3]};
            if (!tri) dfe_add_shell_lumped(&d, 4, q, &p, lumped);
            else { dfe_add_shell_lumped(&d, 3, t1, &p, lumped); dfe_add_shell_lumped(&d, 3, t2, &p, lumped); }
        }
    for (int i = 0; i <= NE; i++)
        for (int j = 0; j <= NE; j++) {
            int k = i * (NE + 1) + j, on_x = (i == 0 || i == NE), on_y = (j == 0 || j == NE);
            if (!on_x && !on_y) continue;
            dfe_fix(&d, k, 0, 0); dfe_fix(&d, k, 1, 0); dfe_fix(&d, k, 2, 0);
            if (on_x) dfe_fix(&d, k, 3, 0);   /* edge along y: rotation about x (along-edge slope) */
            if (on_y) dfe_fix(&d, k, 4, 0);
        }
    double lam[3], D = p.E * p.t * p.t * p.t / (12 * (1 - p.nu * p.nu)), c = sqrt(D / (p.rho * p.t));
    char label[160];
    int rc = d.failed || dfe_eigen(&d, 3, lam);
    snprintf(label, sizeof label, "%s eigenproblem solves", name);
    test_check(rc == 0, label, "%s", d.failed ? d.msg : "");
    if (!rc) ferr = sqrt(lam[0]) / (2 * FH_PI) / (FH_PI * c) - 1;
    if (!rc && tol1 > 0) {
        snprintf(label, sizeof label, "%s f11 of the simply supported plate", name);
        test_close(label, sqrt(lam[0]) / (2 * FH_PI), FH_PI / 2 * 2 * c, tol1);
        snprintf(label, sizeof label, "%s f12 = f21 of the simply supported plate", name);
        test_close(label, sqrt(lam[1]) / (2 * FH_PI), FH_PI / 2 * 5 * c, tol2);
        test_close(label, sqrt(lam[2]) / (2 * FH_PI), FH_PI / 2 * 5 * c, tol2);
    }
    dfe_free(&d);
    free(x);
    return ferr;
}

int main(void)
{
    test_plan(20);
    const char *names[4] = {"S4 consistent mass", "S4 lumped mass", "S3 consistent mass", "S3 lumped mass"};
    for (int k = 0; k < 4; k++) {
        int tri = k / 2, lumped = k % 2;
        double e10 = run(names[k], 10, tri, lumped, 0.015, 0.05);
        if (lumped) continue;
        double e5 = run(names[k], 5, tri, lumped, 0, 0);
        char label[160];
        snprintf(label, sizeof label, "%s f11 error falls like h^2 (5x5 -> 10x10)", names[k]);
        test_check(e5 > 0 && e10 > 0 && e5 / e10 > 3 && e5 / e10 < 5.5, label, "errors %.4g, %.4g, ratio %.3g", e5, e10, e5 / e10);
    }
    return test_summary();
}
