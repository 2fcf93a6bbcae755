/* B31 with a section that has a product of inertia (a BOX whose opposite walls all
 * differ): it must bend about its principal axes, so a tip force along n1 also moves the
 * tip along n2. Oracle: unsymmetric bending of a slender Euler-Bernoulli cantilever,
 * tip displacement (along n1, n2) = L^3/(3E) S^-1 F with S = [[I22, I12], [I12, I11]]
 * (I22 = int x1^2, I12 = int x1 x2, I11 = int x2^2 about the centroid); the section
 * values come from a raster integration drawn here, not from the program. L/depth = 200,
 * so shear adds under 1e-4. Ten elements, assembled densely, solved with LAPACK. */
#include "elem_dense_fe.h"
#include "testlib.h"

static const double dims[6] = {0.3, 0.5, 0.01, 0.03, 0.012, 0.02};

static void raster_box(double Iv[3])   /* I22, I12, I11 */
{
    double a = dims[0], b = dims[1], h = 1e-4, A = 0, Sx = 0, Sy = 0, Ixx = 0, Iyy = 0, Ixy = 0;
    int nx = (int)lround(a / h), ny = (int)lround(b / h);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) {
            double x = -a / 2 + (i + 0.5) * h, y = -b / 2 + (j + 0.5) * h;
            int inner = x > -a / 2 + dims[4] && x < a / 2 - dims[2] && y > -b / 2 + dims[5] && y < b / 2 - dims[3];
            if (inner) continue;
            double da = h * h;
            A += da; Sx += da * x; Sy += da * y; Ixx += da * y * y; Iyy += da * x * x; Ixy += da * x * y;
        }
    double xc = Sx / A, yc = Sy / A;
    Iv[0] = Iyy - A * xc * xc;
    Iv[1] = Ixy - A * xc * yc;
    Iv[2] = Ixx - A * yc * yc;
}

int main(void)
{
    test_plan(4);
    const int ne = 10;
    const double L = 100, E = 2.1e11;
    fem_material mat = {.name = "steel", .E = E, .nu = 0.3, .rho = 7850, .has_elastic = 1, .has_density = 1};
    fem_beam_props bp;
    fh_error err = {0};
    int rc = fem_beam_section_props(FEM_BEAM_BOX, dims, 6, mat.nu, &bp, &err);
    test_check(rc == 0, "BOX section with unequal walls is accepted", "%s", rc ? err.msg : "");
    if (rc) return test_summary();
    /* Beam along x, n1 = +y, so n2 = t x n1 = +z: displacement along n1 is uy, along n2 uz. */
    double x[11][3], n1[3] = {0, 1, 0};
    for (int i = 0; i <= ne; i++) { x[i][0] = L * i / ne; x[i][1] = x[i][2] = 0; }
    dfe d;
    dfe_init(&d, ne + 1, (const double(*)[3])x);
    for (int e = 0; e < ne && !rc; e++) {
        double xe[2][3] = {{x[e][0], 0, 0}, {x[e + 1][0], 0, 0}}, K[144];
        int nodes[2] = {e, e + 1};
        rc = fem_b31_matrices(xe, n1, &mat, &bp, 0, K, NULL, &err);
        if (!rc) dfe_scatter(d.K, &d, 2, nodes, K);
    }
    for (int k = 0; k < 6; k++) dfe_fix(&d, 0, k, 0);
    double F[2] = {1000.0, 0.0};   /* along n1 only */
    d.f[6 * ne + 1] = F[0];
    d.f[6 * ne + 2] = F[1];
    rc = rc || dfe_solve(&d);
    test_check(rc == 0, "unsymmetric cantilever solves", "%s", err.msg);
    if (!rc) {
        double Iv[3], S[2][2], det, want[2];
        raster_box(Iv);
        S[0][0] = Iv[0]; S[0][1] = S[1][0] = Iv[1]; S[1][1] = Iv[2];
        det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
        double c = L * L * L / (3 * E);
        want[0] = c * (S[1][1] * F[0] - S[0][1] * F[1]) / det;
        want[1] = c * (-S[1][0] * F[0] + S[0][0] * F[1]) / det;
        test_close("tip displacement along n1 (unsymmetric bending)", d.u[6 * ne + 1], want[0], 2e-3);
        test_close("tip displacement along n2 under a force along n1 alone", d.u[6 * ne + 2], want[1], 2e-3);
    }
    dfe_free(&d);
    return test_summary();
}
