/* Membrane patch test (MacNeal & Harder 1985) on the distorted five-element patch, for
 * S4 (MITC4: a bilinear membrane enriched by four incompatible modes, condensed, with
 * Taylor's centre-Jacobian correction, and a drilling penalty tying the drilling rotation
 * to the membrane's) and S3 (the ANDES OPT membrane with drilling rotations, Felippa
 * 2003, whose basic stiffness uses an Allman-type boundary field), flat in the x-y plane
 * and tilted into space: the constant strain state eps_x = eps_y = gamma_xy = 1e-3 (plus
 * a rigid in-plane rotation, which the drilling DOFs must follow) prescribed at the
 * boundary nodes must be reproduced exactly at the interior nodes, and the stresses
 * must be the constant sigma_x = sigma_y = 1333.3, tau_xy = 400 (von Mises 1502.6)
 * everywhere. Oracle: the closed-form state. */
#include "elem_patch.h"

#define ROT 2e-4   /* rigid in-plane rotation added to the strain state */

static void membrane_state(double x, double y, double u[3], double th[3])
{
    u[0] = 1e-3 * (x + y / 2) - ROT * y;
    u[1] = 1e-3 * (y + x / 2) + ROT * x;
    u[2] = 0;
    th[0] = th[1] = 0;
    th[2] = ROT;
}

static void run(int tri, int tilt)
{
    fem_shell_props p = {1e6, 0.25, 0, 0.001};
    double exact[48];
    char name[160];
    dfe d;
    const char *el = tri ? "S3" : "S4", *pl = tilt ? "tilted" : "flat";
    int rc = patch_solve(&d, tri, tilt, &p, membrane_state, exact);
    snprintf(name, sizeof name, "%s membrane patch (%s) solves", el, pl);
    test_check(rc == 0, name, "%s", rc ? d.msg : "");
    if (rc) { dfe_free(&d); return; }
    double e = patch_error(&d, exact);
    snprintf(name, sizeof name, "%s membrane patch (%s) reproduces the constant strain state", el, pl);
    test_check(e < 1e-8, name, "max interior error %.3g of the largest value", e);
    /* sigma = E/(1-nu^2) (1 + nu) 1e-3, tau = G 1e-3 */
    double s = p.E / (1 - p.nu * p.nu) * (1 + p.nu) * 1e-3, tau = p.E / (2 * (1 + p.nu)) * 1e-3;
    double want = sqrt(s * s + 3 * tau * tau);
    double worst = patch_von_mises_worst(&d, tri, &p, want);
    snprintf(name, sizeof name, "%s membrane patch (%s) von Mises stress is %.4g in every element", el, pl, want);
    test_check(worst < 1e-8 * want, name, "worst deviation %.3g", worst);
    dfe_free(&d);
}

int main(void)
{
    test_plan(12);
    for (int tri = 0; tri < 2; tri++)
        for (int tilt = 0; tilt < 2; tilt++) run(tri, tilt);
    return test_summary();
}
