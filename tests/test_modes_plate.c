/* S4 shell frequencies through the .inp reader, the assembly and fem_modes (the whole
 * `fehybrid modes` path): a hard simply supported square plate (a/t = 100) against the
 * Kirchhoff closed form of REFERENCES.md, f_mn = (pi/2) ((m/a)^2 + (n/b)^2) sqrt(D/(rho h)),
 * D = E h^3/(12(1-nu^2)); first six: (1,1), (1,2), (2,1), (2,2), (1,3), (3,1), with two
 * exact double eigenvalues, which a single-vector Lanczos must not miss. On 20 x 20 S4
 * the first four are within 1 %; (1,3) and (3,1), 6.7 elements a half wave, carry the
 * O(h^2) discretisation error of MITC4 with consistent mass (2.3 %, measured; within
 * 3 % is asked), so the six are also asked within 1 % on 40 x 40, and the error of
 * (1,3) must fall by at least 3x from 20 x 20 to 40 x 40 (second-order convergence to the
 * closed form). With the lumped mass option (row sums, as most codes use for 4-node
 * shells) the 20 x 20 mesh has all six within 1 %: the lumped mass's softening offsets the
 * bilinear element's stiffening. A free-free plate: exactly six rigid modes below 1e-3 Hz, the seventh
 * well above. */
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_modal.h"
#include "modes_testinp.h"
#include "testlib.h"

static const double E = 2.1e11, NU = 0.3, RHO = 7850, A = 1.0, T = 0.01;

static int plate_modes(int ne, int ss, int lumped, int nev, double *f, int *sturm)
{
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_modes *md = NULL;
    fh_error err = { 0 };
    char *text = mt_plate(ne, A, T, E, NU, RHO, ss);
    int rc = fem_inp_read_string(text, "plate.inp", NULL, &m, &err);
    free(text);
    fem_assembly_opts ao = { .want_mass = 1, .lumped_mass = lumped };
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, &err);
    fem_modes_opts o = { .nev = nev, .quiet = 1 };
    if (!rc) rc = fem_modal_solve(m, s, &o, &md, &err);
    if (!rc) { for (int i = 0; i < nev; i++) f[i] = md->freq_hz[i]; *sturm = md->sturm_count; }
    if (rc) printf("  error: %s\n", err.msg);
    fem_modes_free(md);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

static const int MN[6][2] = { { 1, 1 }, { 1, 2 }, { 2, 1 }, { 2, 2 }, { 1, 3 }, { 3, 1 } };

static double kirchhoff(int i)
{
    double D = E * T * T * T / (12 * (1 - NU * NU));
    return FH_PI / 2 * (pow(MN[i][0] / A, 2) + pow(MN[i][1] / A, 2)) * sqrt(D / (RHO * T));
}

/* The six SS modes on ne x ne; returns the relative error of mode 5, or -1. */
static double ss_plate(int ne, int lumped, const double *tol)
{
    double f[8];
    int sturm = 0;
    char name[120];
    int rc = plate_modes(ne, 1, lumped, 6, f, &sturm);
    const char *mass = lumped ? " lumped mass" : "";
    snprintf(name, sizeof name, "SS plate %dx%d S4%s: six modes", ne, ne, mass);
    test_check(rc == 0, name, "");
    if (rc) return -1;
    for (int i = 0; i < 6; i++) {
        snprintf(name, sizeof name, "SS plate %dx%d S4%s: mode %d (m=%d, n=%d) within %g%% of Kirchhoff", ne, ne,
                 mass, i + 1, MN[i][0], MN[i][1], 100 * tol[i]);
        test_close(name, f[i], kirchhoff(i), tol[i]);
    }
    snprintf(name, sizeof name, "SS plate %dx%d: the Sturm count sees both copies of each double mode", ne, ne);
    test_check(sturm == 6, name, "sturm %d", sturm);
    return fabs(f[4] - kirchhoff(4)) / kirchhoff(4);
}

int main(void)
{
    test_plan(28);
    const double tol20[6] = { 0.01, 0.01, 0.01, 0.01, 0.03, 0.03 }, tol40[6] = { 0.01, 0.01, 0.01, 0.01, 0.01, 0.01 };
    double e20 = ss_plate(20, 0, tol20), e40 = ss_plate(40, 0, tol40);
    ss_plate(20, 1, tol40);
    test_check(e20 > 0 && e40 > 0 && e20 / e40 >= 3.0, "SS plate: mode (1,3) converges at second order (20 -> 40)",
               "error %.4g -> %.4g, ratio %.2f", e20, e40, e40 > 0 ? e20 / e40 : 0);
    double f[8];
    int sturm = 0;
    int rc = plate_modes(20, 0, 0, 8, f, &sturm);
    test_check(rc == 0, "free-free plate: eight modes", "");
    if (!rc) {
        int rigid = 0;
        for (int i = 0; i < 8; i++) if (f[i] < 1e-3) rigid++;
        test_check(rigid == 6, "free-free plate: exactly six modes below 1e-3 Hz", "%d (f6 %.3g Hz, f7 %.6g Hz)",
                   rigid, f[5], f[6]);
        test_check(f[6] > 1.0, "free-free plate: the seventh mode is well above (> 1 Hz)", "f7 %.6g Hz", f[6]);
    }
    return test_summary();
}
