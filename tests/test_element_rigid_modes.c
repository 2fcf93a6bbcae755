/* One unsupported element at a time: its stiffness must have exactly six zero
 * eigenvalues (the rigid motions; any more is a mechanism, any fewer a spurious
 * stiffness that would resist a rigid motion) and its mass matrix must be positive
 * definite with the right total mass. Oracle: dense LAPACK eigenvalues, the rigid
 * motions built by hand, and rho t A / rho A L. */
#include "testlib.h"
#include "fem/elements/fem_element.h"
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

/* Eigenvalues (ascending) of a symmetric n x n matrix; returns 0 when symmetric. */
static double eig_sym(int n, const double *A, double *w)
{
    double *a = malloc((size_t)n * n * sizeof *a), asym = 0, amax = 0;
    memcpy(a, A, (size_t)n * n * sizeof *a);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            asym = fmax(asym, fabs(A[i * n + j] - A[j * n + i]));
            amax = fmax(amax, fabs(A[i * n + j]));
        }
    LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', n, a, n, w);
    free(a);
    return asym / amax;
}

/* Rigid motion k (0..2 translations, 3..5 rotations) at the nodes, 6 DOFs a node. */
static void rigid(int nn, const double x[][3], int k, double *u)
{
    memset(u, 0, 6 * nn * sizeof *u);
    for (int i = 0; i < nn; i++) {
        if (k < 3) { u[6 * i + k] = 1; continue; }
        double th[3] = {0}, *v = &u[6 * i];
        th[k - 3] = 1;
        v[0] = th[1] * x[i][2] - th[2] * x[i][1];
        v[1] = th[2] * x[i][0] - th[0] * x[i][2];
        v[2] = th[0] * x[i][1] - th[1] * x[i][0];
        v[3 + k - 3] = 1;
    }
}

static void check_stiffness(const char *name, int nn, const double x[][3], const double *K)
{
    int n = 6 * nn;
    double w[24], u[24], f[24];
    char label[160];
    double asym = eig_sym(n, K, w);
    snprintf(label, sizeof label, "%s stiffness is symmetric", name);
    test_check(asym < 1e-12, label, "max asymmetry %.3g of the largest entry", asym);
    double lmax = w[n - 1];
    int zeros = 0, negative = 0;
    for (int i = 0; i < n; i++) {
        if (fabs(w[i]) < 1e-10 * lmax) zeros++;
        else if (w[i] < 0) negative++;
    }
    snprintf(label, sizeof label, "%s stiffness has exactly six zero eigenvalues", name);
    test_check(zeros == 6 && negative == 0, label, "%d zero, %d negative; 6th %.3g, 7th %.3g of the largest",
               zeros, negative, w[5] / lmax, w[6] / lmax);
    double worst = 0;
    for (int k = 0; k < 6; k++) {
        rigid(nn, x, k, u);
        double un = 0, fn = 0;
        for (int i = 0; i < n; i++) {
            f[i] = 0;
            for (int j = 0; j < n; j++) f[i] += K[i * n + j] * u[j];
            un += u[i] * u[i];
            fn += f[i] * f[i];
        }
        worst = fmax(worst, sqrt(fn / un) / lmax);
    }
    snprintf(label, sizeof label, "%s rigid motions produce no forces", name);
    test_check(worst < 1e-10, label, "|K u|/(|u| lambda_max) = %.3g", worst);
}

/* tol: 1e-12 where the element's rule integrates its area exactly (flat quads,
 * triangles, beams); a warped quad's area element is a square root, which the 2x2 rule
 * gets to about 1e-6 for the strongly warped quad below. */
static void check_mass(const char *name, int nn, const double *M, double want, double tol)
{
    int n = 6 * nn;
    double w[24];
    char label[160];
    eig_sym(n, M, w);
    snprintf(label, sizeof label, "%s mass matrix is positive definite", name);
    test_check(w[0] > 1e-14 * w[n - 1], label, "smallest/largest eigenvalue %.3g", w[0] / w[n - 1]);
    for (int d = 0; d < 3; d++) {
        double tot = 0;
        for (int i = 0; i < nn; i++)
            for (int j = 0; j < nn; j++) tot += M[(6 * i + d) * n + 6 * j + d];
        snprintf(label, sizeof label, "%s total mass along %c", name, "xyz"[d]);
        test_close(label, tot, want, tol);
    }
}

/* Area of a (possibly warped) bilinear quad by a fine midpoint rule: the oracle for its
 * mass, independent of the element's Gauss rule. */
static double quad_area(const double x[4][3])
{
    int m = 400;
    double A = 0;
    for (int a = 0; a < m; a++)
        for (int b = 0; b < m; b++) {
            double r = -1 + (a + 0.5) * 2.0 / m, s = -1 + (b + 0.5) * 2.0 / m, gr[3], gs[3], c[3];
            for (int k = 0; k < 3; k++) {
                gr[k] = 0.25 * ((1 - s) * (x[1][k] - x[0][k]) + (1 + s) * (x[2][k] - x[3][k]));
                gs[k] = 0.25 * ((1 - r) * (x[3][k] - x[0][k]) + (1 + r) * (x[2][k] - x[1][k]));
            }
            c[0] = gr[1] * gs[2] - gr[2] * gs[1];
            c[1] = gr[2] * gs[0] - gr[0] * gs[2];
            c[2] = gr[0] * gs[1] - gr[1] * gs[0];
            A += sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) * (4.0 / (m * m));
        }
    return A;
}

static void test_s4(const char *name, const double x[4][3], int warp)
{
    fem_shell_props p = {2.1e11, 0.3, 7850, 0.01};
    double K[576], M[576];
    fh_error err = {0};
    int rc = fem_s4_matrices(x, &p, 0, K, M, &err);
    char label[160];
    snprintf(label, sizeof label, "%s matrices are computed", name);
    test_check(rc == 0, label, "%s", rc ? err.msg : "");
    if (rc) return;
    check_stiffness(name, 4, x, K);
    double want = p.rho * p.t * quad_area(x);
    check_mass(name, 4, M, want, warp ? 1e-5 : 1e-12);
    snprintf(label, sizeof label, "%s lumped", name);
    fem_s4_matrices(x, &p, 1, NULL, M, &err);
    check_mass(label, 4, M, want, warp ? 1e-5 : 1e-12);
}

int main(void)
{
    test_plan(53);
    double flat[4][3] = {{0, 0, 0}, {2.0, 0.1, 0}, {2.3, 1.7, 0}, {-0.2, 1.2, 0}};
    /* The same quad tilted in space and warped: node 3 lifted out of the plane. */
    double warped[4][3] = {{0, 0, 0}, {1.5, 1.0, 0.4}, {1.9, 2.3, 1.6}, {-0.3, 1.0, 0.9}};
    test_s4("S4 flat distorted", flat, 0);
    test_s4("S4 warped", warped, 1);

    fem_shell_props p = {2.1e11, 0.3, 7850, 0.01};
    double tri[3][3] = {{0.1, 0.2, 0.3}, {1.4, 0.5, 0.9}, {0.4, 1.6, 1.2}};
    double K[324], M[324];
    fh_error err = {0};
    int rc = fem_s3_matrices(tri, &p, 0, K, M, &err);
    test_check(rc == 0, "S3 matrices are computed", "%s", rc ? err.msg : "");
    if (!rc) {
        double e1[3], e2[3], c[3];
        for (int k = 0; k < 3; k++) { e1[k] = tri[1][k] - tri[0][k]; e2[k] = tri[2][k] - tri[0][k]; }
        c[0] = e1[1] * e2[2] - e1[2] * e2[1];
        c[1] = e1[2] * e2[0] - e1[0] * e2[2];
        c[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double A = 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        check_stiffness("S3", 3, tri, K);
        check_mass("S3", 3, M, p.rho * p.t * A, 1e-12);
        fem_s3_matrices(tri, &p, 1, NULL, M, &err);
        check_mass("S3 lumped", 3, M, p.rho * p.t * A, 1e-12);
    }

    double xb[2][3] = {{0.2, -0.1, 0.3}, {1.7, 0.9, 1.1}}, n1[3] = {0, 0, -1};
    fem_material mat = {.name = "steel", .E = 2.1e11, .nu = 0.3, .rho = 7850, .has_elastic = 1, .has_density = 1};
    fem_beam_props bp;
    double dims[2] = {0.05, 0.08};
    rc = fem_beam_section_props(FEM_BEAM_RECT, dims, 2, mat.nu, &bp, &err);
    double Kb[144], Mb[144];
    if (!rc) rc = fem_b31_matrices(xb, n1, &mat, &bp, 0, Kb, Mb, &err);
    test_check(rc == 0, "B31 matrices are computed", "%s", rc ? err.msg : "");
    if (!rc) {
        double L = 0;
        for (int k = 0; k < 3; k++) L += (xb[1][k] - xb[0][k]) * (xb[1][k] - xb[0][k]);
        L = sqrt(L);
        check_stiffness("B31", 2, xb, Kb);
        check_mass("B31", 2, Mb, mat.rho * bp.A * L, 1e-12);
        fem_b31_matrices(xb, n1, &mat, &bp, 1, NULL, Mb, &err);
        check_mass("B31 lumped", 2, Mb, mat.rho * bp.A * L, 1e-12);
    }

    /* Degenerate elements are errors, not NaN. */
    double line[4][3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    test_check(fem_s4_matrices(line, &p, 0, K, NULL, &err) != 0, "S4 with collinear nodes is an error", "%s", err.msg);
    double arrow[4][3] = {{0, 0, 0}, {2, 0, 0}, {0.5, 0.5, 0}, {0, 2, 0}};   /* re-entrant corner at node 3 */
    test_check(fem_s4_matrices(arrow, &p, 0, K, NULL, &err) != 0, "S4 that is not convex is an error", "%s", err.msg);
    double tline[3][3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
    test_check(fem_s3_matrices(tline, &p, 0, K, NULL, &err) != 0, "S3 with zero area is an error", "%s", err.msg);
    double n1bad[3] = {1.5, 1.0, 0.8};
    test_check(fem_b31_matrices(xb, n1bad, &mat, &bp, 0, Kb, NULL, &err) != 0, "B31 with n1 along the axis is an error",
               "%s", err.msg);
    double zero[2][3] = {{1, 1, 1}, {1, 1, 1}};
    test_check(fem_b31_matrices(zero, n1, &mat, &bp, 0, Kb, NULL, &err) != 0, "B31 of zero length is an error", "%s",
               err.msg);
    return test_summary();
}
