/* Bending patch test (MacNeal & Harder 1985) on the distorted five-element patch, for
 * S4 (MITC4) and S3 (DKT), flat and tilted into space: the constant curvature state
 * w = 1e-3 (x^2 + x y + y^2)/2 with the Kirchhoff rotations theta_x = dw/dy,
 * theta_y = -dw/dx prescribed at the boundary nodes must be reproduced exactly at the
 * interior nodes (MITC4's assumed shear strains vanish for it, DKT is built to pass), and
 * the surface stresses must be the constant +-(t/2) * (the membrane patch's 1502.6 per
 * unit strain) in every element. Oracle: the closed-form state. */
#include "elem_patch.h"

static void bending_state(double x, double y, double u[3], double th[3])
{
    u[0] = u[1] = 0;
    u[2] = 1e-3 * (x * x + x * y + y * y) / 2;
    th[0] = 1e-3 * (x / 2 + y);
    th[1] = -1e-3 * (x + y / 2);
    th[2] = 0;
}

static void run(int tri, int tilt)
{
    fem_shell_props p = {1e6, 0.25, 0, 0.001};
    double exact[48];
    char name[160];
    dfe d;
    const char *el = tri ? "S3" : "S4", *pl = tilt ? "tilted" : "flat";
    int rc = patch_solve(&d, tri, tilt, &p, bending_state, exact);
    snprintf(name, sizeof name, "%s bending patch (%s) solves", el, pl);
    test_check(rc == 0, name, "%s", rc ? d.msg : "");
    if (rc) { dfe_free(&d); return; }
    double e = patch_error(&d, exact);
    snprintf(name, sizeof name, "%s bending patch (%s) reproduces the constant curvature state", el, pl);
    test_check(e < 1e-8, name, "max interior error %.3g of the largest value", e);
    /* curvatures kx = ky = kxy = -1e-3: surface strains (t/2) 1e-3 in magnitude */
    double z = p.t / 2, s = p.E / (1 - p.nu * p.nu) * (1 + p.nu) * 1e-3 * z, tau = p.E / (2 * (1 + p.nu)) * 1e-3 * z;
    double want = sqrt(s * s + 3 * tau * tau);
    double worst = patch_von_mises_worst(&d, tri, &p, want);
    snprintf(name, sizeof name, "%s bending patch (%s) surface von Mises stress is %.4g in every element", el, pl, want);
    test_check(worst < 1e-6 * want, name, "worst deviation %.3g", worst);
    dfe_free(&d);
}

int main(void)
{
    test_plan(12);
    for (int tri = 0; tri < 2; tri++)
        for (int tilt = 0; tilt < 2; tilt++) run(tri, tilt);
    return test_summary();
}
