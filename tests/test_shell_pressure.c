/* Shell pressure loads and stresses (fem_s4/s3_pressure_load, fem_s4/s3_von_mises):
 *  - the nodal forces of a uniform pressure on a warped quad add up to -p times its vector
 *    area, which for any bilinear quad is exactly (1/2) d13 x d24 (the diagonals), and on a
 *    triangle to -p A n; Abaqus' sign: a positive pressure pushes against the normal of
 *    the node ordering;
 *  - a simply supported square plate under uniform pressure (Timoshenko & Woinowsky-Krieger,
 *    Table 8, nu = 0.3): centre deflection 0.00406 q a^4 / D and centre moment
 *    0.0479 q a^2, i.e. surface stress 6 M / t^2, from a 12 x 12 mesh of S4 and of S3,
 *    assembled densely and solved with LAPACK. */
#include "elem_dense_fe.h"
#include "testlib.h"

static void vector_area_checks(void)
{
    double x[4][3] = {{0, 0, 0}, {1.5, 1.0, 0.4}, {1.9, 2.3, 1.6}, {-0.3, 1.0, 0.9}}, f[24], d13[3], d24[3], va[3];
    fh_error err = {0};
    double p = 7.0;
    int rc = fem_s4_pressure_load(x, p, f, &err);
    test_check(rc == 0, "S4 pressure load is computed", "%s", rc ? err.msg : "");
    for (int k = 0; k < 3; k++) { d13[k] = x[2][k] - x[0][k]; d24[k] = x[3][k] - x[1][k]; }
    va[0] = 0.5 * (d13[1] * d24[2] - d13[2] * d24[1]);
    va[1] = 0.5 * (d13[2] * d24[0] - d13[0] * d24[2]);
    va[2] = 0.5 * (d13[0] * d24[1] - d13[1] * d24[0]);
    double worst = 0, mom = 0;
    for (int c = 0; c < 3; c++) {
        double s = 0;
        for (int a = 0; a < 4; a++) { s += f[6 * a + c]; mom = fmax(mom, fabs(f[6 * a + 3 + c])); }
        worst = fmax(worst, fabs(s + p * va[c]));
    }
    test_check(worst < 1e-12 * p * sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]) && mom == 0,
               "S4 pressure on a warped quad sums to -p times its vector area", "max deviation %.3g", worst);
    double t[3][3] = {{0.1, 0.2, 0.3}, {1.4, 0.5, 0.9}, {0.4, 1.6, 1.2}}, g[18], e1[3], e2[3], n[3];
    rc = fem_s3_pressure_load(t, p, g, &err);
    test_check(rc == 0, "S3 pressure load is computed", "%s", rc ? err.msg : "");
    for (int k = 0; k < 3; k++) { e1[k] = t[1][k] - t[0][k]; e2[k] = t[2][k] - t[0][k]; }
    n[0] = 0.5 * (e1[1] * e2[2] - e1[2] * e2[1]);
    n[1] = 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]);
    n[2] = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
    worst = 0;
    for (int c = 0; c < 3; c++) {
        double s = 0;
        for (int a = 0; a < 3; a++) s += g[6 * a + c];
        worst = fmax(worst, fabs(s + p * n[c]));
    }
    test_check(worst < 1e-12 * p, "S3 pressure sums to -p A n", "max deviation %.3g", worst);
}

#define NE 12

static void plate(int tri)
{
    const char *el = tri ? "S3" : "S4";
    fem_shell_props p = {2.1e11, 0.3, 7850, 0.01};
    double q = 1000, a = 1, x[(NE + 1) * (NE + 1)][3];
    for (int i = 0; i <= NE; i++)
        for (int j = 0; j <= NE; j++) {
            double *v = x[i * (NE + 1) + j];
            v[0] = a * i / NE; v[1] = a * j / NE; v[2] = 0;
        }
    dfe d;
    dfe_init(&d, (NE + 1) * (NE + 1), (const double(*)[3])x);
    int conn[2 * NE * NE][4], nel = 0, nn = tri ? 3 : 4;
    for (int i = 0; i < NE; i++)
        for (int j = 0; j < NE; j++) {
            int c[4] = {i * (NE + 1) + j, (i + 1) * (NE + 1) + j, (i + 1) * (NE + 1) + j + 1, i * (NE + 1) + j + 1};
            if (!tri) { memcpy(conn[nel++], c, sizeof c); continue; }
            int t1[4] = {c[0], c[1], c[2], 0}, t2[4] = {c[0], c[2], c[3], 0};
            memcpy(conn[nel++], t1, sizeof t1);
            memcpy(conn[nel++], t2, sizeof t2);
        }
    for (int e = 0; e < nel; e++) {
        double xe[4][3], fe[24];
        fh_error err = {0};
        dfe_add_shell(&d, nn, conn[e], &p);
        for (int k = 0; k < nn; k++) memcpy(xe[k], x[conn[e][k]], sizeof xe[k]);
        if (tri) fem_s3_pressure_load((const double(*)[3])xe, q, fe, &err);
        else fem_s4_pressure_load((const double(*)[3])xe, q, fe, &err);
        for (int k = 0; k < 6 * nn; k++) d.f[6 * conn[e][k / 6] + k % 6] += fe[k];
    }
    for (int i = 0; i <= NE; i++)
        for (int j = 0; j <= NE; j++) {
            int k = i * (NE + 1) + j, on_x = (i == 0 || i == NE), on_y = (j == 0 || j == NE);
            if (!on_x && !on_y) continue;
            dfe_fix(&d, k, 0, 0); dfe_fix(&d, k, 1, 0); dfe_fix(&d, k, 2, 0);
            if (on_x) dfe_fix(&d, k, 3, 0);
            if (on_y) dfe_fix(&d, k, 4, 0);
        }
    char label[160];
    int rc = dfe_solve(&d);
    snprintf(label, sizeof label, "%s plate under pressure solves", el);
    test_check(rc == 0, label, "%s", d.msg);
    if (rc) { dfe_free(&d); return; }
    double D = p.E * p.t * p.t * p.t / (12 * (1 - p.nu * p.nu));
    int centre = (NE / 2) * (NE + 1) + NE / 2;
    snprintf(label, sizeof label, "%s plate centre deflection 0.00406 q a^4/D (pressure pushes against +z)", el);
    test_close(label, -d.u[6 * centre + 2], 0.00406 * q * a * a * a * a / D, 0.02);
    /* The elements touching the centre: their centres are h/(2 sqrt 2) or so away. */
    double vm = 0, vmb = 0;
    int cnt = 0;
    for (int e = 0; e < nel; e++) {
        int touches = 0;
        for (int k = 0; k < nn; k++) touches |= conn[e][k] == centre;
        if (!touches) continue;
        double ue[24], xe[4][3], top, bot;
        fh_error err = {0};
        for (int k = 0; k < nn; k++) {
            memcpy(xe[k], x[conn[e][k]], sizeof xe[k]);
            for (int c = 0; c < 6; c++) ue[6 * k + c] = d.u[6 * conn[e][k] + c];
        }
        if (tri) fem_s3_von_mises((const double(*)[3])xe, &p, ue, &top, &bot, &err);
        else fem_s4_von_mises((const double(*)[3])xe, &p, ue, &top, &bot, &err);
        vm += top; vmb += bot; cnt++;
    }
    snprintf(label, sizeof label, "%s plate surface stress near the centre 6 (0.0479 q a^2)/t^2", el);
    test_close(label, vm / cnt, 6 * 0.0479 * q * a * a / (p.t * p.t), 0.04);
    snprintf(label, sizeof label, "%s plate top and bottom von Mises agree in pure bending", el);
    test_close(label, vmb / cnt, vm / cnt, 1e-9);
    dfe_free(&d);
}

int main(void)
{
    test_plan(12);
    vector_area_checks();
    plate(0);
    plate(1);
    return test_summary();
}
