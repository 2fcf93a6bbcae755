/* B31 beam frequencies against beam theory, through the .inp reader, the assembly and
 * fem_modes: a slender beam (L/a = 200, Euler-Bernoulli: f_n = (beta_n L)^2/(2 pi L^2)
 * sqrt(EI/(rho A)), REFERENCES.md) simply supported and clamped-free, and a stocky
 * simply supported beam (L/a = 10) against Timoshenko theory, whose simply supported
 * frequencies solve the 2 x 2 determinant of w = W sin(kx), psi = P cos(kx), k = n pi/L:
 *   (kGA k^2 - rho A w^2)(EI k^2 + kGA - rho I w^2) - (kGA k)^2 = 0
 * (Timoshenko 1921; e.g. Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. for the
 * hinged-hinged beam), the lower root for each n. First five within 0.5 %. */
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_modal.h"
#include "modes_testinp.h"
#include "testlib.h"

static const double E = 2.1e11, NU = 0.3, RHO = 7850;

/* Frequencies (Hz) of the first nev modes of the model in text; 0 on success. */
static int model_modes(const char *text, int nev, double *f, double *kappa)
{
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_modes *md = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(text, "beam.inp", NULL, &m, &err);
    fem_assembly_opts ao = { .want_mass = 1 };
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, &err);
    fem_modes_opts o = { .nev = nev, .quiet = 1 };
    if (!rc) rc = fem_modal_solve(m, s, &o, &md, &err);
    if (!rc) for (int i = 0; i < nev; i++) f[i] = md->freq_hz[i];
    if (!rc && kappa) *kappa = m->sec[0].props.k2;
    if (rc) printf("  error: %s\n", err.msg);
    fem_modes_free(md);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

static void euler_bernoulli(const char *bc, const double *betaL)
{
    double L = 2.0, a = 0.01, A = a * a, I = a * a * a * a / 12, f[5], want;
    char *text = mt_beam(200, L, a, E, NU, RHO, bc);
    int rc = model_modes(text, 5, f, NULL);
    free(text);
    char name[120];
    snprintf(name, sizeof name, "B31 %s slender beam: 5 modes", bc);
    test_check(rc == 0, name, "");
    if (rc) return;
    for (int n = 0; n < 5; n++) {
        want = betaL[n] * betaL[n] / (2 * FH_PI * L * L) * sqrt(E * I / (RHO * A));
        snprintf(name, sizeof name, "B31 %s slender beam: mode %d within 0.5%% of Euler-Bernoulli", bc, n + 1);
        test_close(name, f[n], want, 5e-3);
    }
}

static double timoshenko_ss(int n, double L, double a, double kappa)
{
    double A = a * a, I = a * a * a * a / 12, G = E / (2 * (1 + NU)), k = n * FH_PI / L, kGA = kappa * G * A;
    /* c2 w^4 - c1 w^2 + c0 = 0 */
    double c2 = RHO * A * RHO * I;
    double c1 = RHO * A * (E * I * k * k + kGA) + RHO * I * kGA * k * k;
    double c0 = kGA * k * k * (E * I * k * k + kGA) - kGA * kGA * k * k;
    double w2 = (c1 - sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2);
    return sqrt(w2) / (2 * FH_PI);
}

static void timoshenko(void)
{
    double L = 1.0, a = 0.1, f[5], kappa = 0;
    char *text = mt_beam(200, L, a, E, NU, RHO, "SS");
    int rc = model_modes(text, 5, f, &kappa);
    free(text);
    test_check(rc == 0 && kappa > 0, "B31 SS stocky beam (L/a = 10): 5 modes", "kappa %g", kappa);
    if (rc) return;
    for (int n = 1; n <= 5; n++) {
        double want = timoshenko_ss(n, L, a, kappa);
        double eb = n * n * FH_PI / (2 * L * L) * sqrt(E * a * a / 12 / RHO);
        char name[120];
        snprintf(name, sizeof name, "B31 SS stocky beam: mode %d within 0.5%% of Timoshenko", n);
        test_close(name, f[n - 1], want, 5e-3);
        if (n == 5) {
            snprintf(name, sizeof name, "B31 SS stocky beam: mode 5 is well below Euler-Bernoulli (shear and rotary inertia matter)");
            test_check(f[4] < 0.9 * eb, name, "f %.6g, EB %.6g", f[4], eb);
        }
    }
}

int main(void)
{
    test_plan(19);
    const double ss[5] = { FH_PI, 2 * FH_PI, 3 * FH_PI, 4 * FH_PI, 5 * FH_PI };
    const double cf[5] = { 1.875104, 4.694091, 7.854757, 10.995541, 14.137168 };
    euler_bernoulli("SS", ss);
    euler_bernoulli("CF", cf);
    timoshenko();
    return test_summary();
}
