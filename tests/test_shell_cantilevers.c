/* Beam-like shell benchmarks of MacNeal & Harder (1985), the same paper as the shell
 * benchmarks of REFERENCES.md, that expose what the patch tests cannot: in-plane bending
 * of coarse elements (parasitic shear, which S4's incompatible membrane modes remove) and
 * warped elements (the twisted beam). Assembled densely and solved with LAPACK.
 *  - Straight cantilever L = 6, width 0.2, t = 0.1, E = 1e7, nu = 0.3, 6 x 1 S4, unit tip
 *    load: in-plane 0.1081, out-of-plane 0.4321 (published answers); out-of-plane also on
 *    the trapezoidal mesh. (In-plane on the trapezoidal mesh every 4-node element of the
 *    paper, ours included, gives under 10 % of the answer: not a useful check.)
 *  - Twisted beam L = 12, width 1.1, t = 0.32, twist 90 degrees, E = 29e6, nu = 0.22,
 *    12 x 2 S4, unit tip load: along the tip's width 5.424e-3, across it 1.754e-3.
 * Both also with S3 (every quad split in two): the OPT membrane must bend in its plane
 * (a constant-strain or Allman membrane gives a few to 22 % of the in-plane answer). */
#include "elem_dense_fe.h"
#include "testlib.h"
#include "util/fh_math.h"

/* Average tip displacement along dir of a clamped nx x ny strip; geometry from pos(). */
typedef void (*strip_pos)(int i, int j, int nx, int ny, double x[3]);

/* tri: each quad split into two S3 along its 1-3 diagonal. */
static double strip(strip_pos pos, int nx, int ny, const fem_shell_props *p, int dir, int tri, char *msg)
{
    int nn = (nx + 1) * (ny + 1);
    double (*x)[3] = malloc(sizeof(double[3]) * nn), w = NAN;
    for (int i = 0; i <= nx; i++)
        for (int j = 0; j <= ny; j++) pos(i, j, nx, ny, x[i * (ny + 1) + j]);
    dfe d;
    dfe_init(&d, nn, (const double(*)[3])x);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) {
            int q[4] = {i * (ny + 1) + j, (i + 1) * (ny + 1) + j, (i + 1) * (ny + 1) + j + 1, i * (ny + 1) + j + 1};
            int t1[3] = {q[0], q[1], q[2]}, t2[3] = {q[0], q[2], q[3]};
            if (!tri) { dfe_add_shell(&d, 4, q, p); continue; }
            dfe_add_shell(&d, 3, t1, p);
            dfe_add_shell(&d, 3, t2, p);
        }
    for (int j = 0; j <= ny; j++)
        for (int k = 0; k < 6; k++) dfe_fix(&d, j, k, 0);
    for (int j = 0; j <= ny; j++) d.f[6 * (nx * (ny + 1) + j) + dir] = 1.0 / (ny + 1);
    if (dfe_solve(&d) == 0) {
        w = 0;
        for (int j = 0; j <= ny; j++) w += d.u[6 * (nx * (ny + 1) + j) + dir] / (ny + 1);
    } else {
        snprintf(msg, 256, "%.200s", d.msg);
    }
    dfe_free(&d);
    free(x);
    return w;
}

static void straight(int i, int j, int nx, int ny, double x[3])
{
    x[0] = 6.0 * i / nx; x[1] = 0.2 * j / ny; x[2] = 0;
}
/* MacNeal-Harder trapezoidal mesh: interior edges slanted by +-45 degrees alternately. */
static void trapezoid(int i, int j, int nx, int ny, double x[3])
{
    double X = 6.0 * i / nx, s = (i % 2 ? -1 : 1) * 0.1;
    if (i == 0 || i == nx) s = 0;
    x[0] = X + (j == ny ? s : -s); x[1] = 0.2 * j / ny; x[2] = 0;
}
static void twisted(int i, int j, int nx, int ny, double x[3])
{
    double X = 12.0 * i / nx, s = -0.55 + 1.1 * j / ny, th = FH_PI / 2 * X / 12;
    x[0] = X; x[1] = s * cos(th); x[2] = s * sin(th);
}

int main(void)
{
    test_plan(9);
    char msg[256] = "";
    fem_shell_props cant = {1e7, 0.3, 0, 0.1}, tw = {29e6, 0.22, 0, 0.32};
    test_close("straight cantilever 6x1 S4, in-plane tip load: 0.1081", strip(straight, 6, 1, &cant, 1, 0, msg), 0.1081, 0.02);
    test_close("straight cantilever 6x1 S4, out-of-plane tip load: 0.4321", strip(straight, 6, 1, &cant, 2, 0, msg), 0.4321, 0.03);
    test_close("trapezoidal cantilever 6x1 S4, out-of-plane tip load: 0.4321", strip(trapezoid, 6, 1, &cant, 2, 0, msg), 0.4321, 0.05);
    test_close("twisted beam 12x2 S4, tip load along the tip width: 5.424e-3", strip(twisted, 12, 2, &tw, 2, 0, msg), 5.424e-3, 0.02);
    test_close("twisted beam 12x2 S4, tip load across the tip width: 1.754e-3", strip(twisted, 12, 2, &tw, 1, 0, msg), 1.754e-3, 0.02);
    /* S3 (OPT membrane + DKT), the same meshes with every quad split in two */
    test_close("straight cantilever 6x1x2 S3, in-plane tip load: 0.1081", strip(straight, 6, 1, &cant, 1, 1, msg), 0.1081, 0.06);
    test_close("straight cantilever 6x1x2 S3, out-of-plane tip load: 0.4321", strip(straight, 6, 1, &cant, 2, 1, msg), 0.4321, 0.03);
    test_close("twisted beam 12x2x2 S3, tip load along the tip width: 5.424e-3", strip(twisted, 12, 2, &tw, 2, 1, msg), 5.424e-3, 0.02);
    test_close("twisted beam 12x2x2 S3, tip load across the tip width: 1.754e-3", strip(twisted, 12, 2, &tw, 1, 1, msg), 1.754e-3, 0.02);
    if (msg[0]) printf("# %s\n", msg);
    return test_summary();
}
