/* Modal analysis of a model that has no proper answer must fail with a clear error, never
 * return garbage modes: a massless mechanism (named by node and DOF), a model with no
 * mass at all, fewer DOFs with mass than modes asked, a mass matrix of lower rank than
 * the modes asked (diagonal entries present but dependent), and a shift that sits on an
 * eigenvalue is moved or reported, never silently wrong. Exit status 2 through the CLI is
 * checked by tests/test_modes_cli.sh. */
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_modal.h"
#include "lanczos_testmodels.h"
#include "testlib.h"

/* Node 1 fixed, SPRINGA 1-2 and 2-3 along x, point mass at 3; node 3 held in y and z.
 * Node 2's uy and uz have neither stiffness nor mass: a massless mechanism. */
static const char *mechanism_inp =
    "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 2, 0, 0\n"
    "*ELEMENT, TYPE=SPRINGA, ELSET=SPR\n1, 1, 2\n2, 2, 3\n"
    "*ELEMENT, TYPE=MASS, ELSET=PM\n3, 3\n"
    "*SPRING, ELSET=SPR\n\n1000.\n"
    "*MASS, ELSET=PM\n2.\n"
    "*BOUNDARY\n1, 1, 3\n3, 2, 3\n"
    "*STEP\n*FREQUENCY\n1\n*END STEP\n";

static int inp_modes(const char *text, int nev, fh_error *err)
{
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_modes *md = NULL;
    int rc = fem_inp_read_string(text, "mech.inp", NULL, &m, err);
    fem_assembly_opts ao = { .want_mass = 1 };
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, err);
    fem_modes_opts o = { .nev = nev, .quiet = 1 };
    if (!rc) rc = fem_modal_solve(m, s, &o, &md, err);
    fem_modes_free(md);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

static int csc_modes(const double *K, const double *M, int n, int nev, fh_error *err, fem_modes **md)
{
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    fem_modes_opts o = { .nev = nev, .quiet = 1 };
    int rc = fem_modes_solve(Kc, Mc, &o, md, err);
    fem_csc_free(Kc); fem_csc_free(Mc);
    return rc;
}

int main(void)
{
    test_plan(7);
    fh_error err = { 0 };
    int rc = inp_modes(mechanism_inp, 1, &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "mechanism") && strstr(err.msg, "node 2 DOF"),
               "massless mechanism: input error naming node 2", "rc %d: %s", rc, err.msg);

    int n = 20;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8);
    tm_chain(K, M, n, 1, 0, n, 100.0);
    double *Z = calloc((size_t)n * n, 8);
    fem_modes *md = NULL;
    fh_error_clear(&err);
    rc = csc_modes(K, Z, n, 3, &err, &md);
    test_check(rc == FH_EXIT_BADINPUT && md == NULL && strstr(err.msg, "mass"), "zero mass matrix: input error",
               "rc %d: %s", rc, err.msg);

    for (int i = 0; i < n; i++) Z[(size_t)i * n + i] = i < 4 ? 1.0 : 0.0;   /* 4 DOFs with mass */
    fh_error_clear(&err);
    rc = csc_modes(K, Z, n, 6, &err, &md);
    test_check(rc == FH_EXIT_BADINPUT && md == NULL && strstr(err.msg, "only 4"),
               "6 modes asked, 4 DOFs with mass: input error", "rc %d: %s", rc, err.msg);

    /* rank 2: M = u u^T + v v^T over 6 DOFs (every diagonal entry positive) */
    memset(Z, 0, (size_t)n * n * 8);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) Z[(size_t)j * n + i] = 1.0 + (i % 2 == 0 && j % 2 == 0 ? 1.0 : 0.0);
    fh_error_clear(&err);
    rc = csc_modes(K, Z, n, 4, &err, &md);
    test_check(rc == FH_EXIT_BADINPUT && md == NULL && strstr(err.msg, "rank"),
               "mass matrix of rank 2, 4 modes asked: input error", "rc %d: %s", rc, err.msg);
    fh_error_clear(&err);
    rc = csc_modes(K, Z, n, 2, &err, &md);
    test_check(rc == 0 && md && md->nev == 2, "the same rank-2 mass matrix gives its 2 modes", "rc %d: %s", rc, err.msg);
    fem_modes_free(md); md = NULL;

    fem_modes_opts o = { .nev = 0 };
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    fh_error_clear(&err);
    rc = fem_modes_solve(Kc, Mc, &o, &md, &err);
    test_check(rc == FH_EXIT_BADINPUT && md == NULL, "nev = 0: input error", "rc %d: %s", rc, err.msg);

    /* a shift exactly on an eigenvalue: either moved (the modes still check) or an error */
    o.nev = 3; o.quiet = 1;
    md = NULL;
    rc = fem_modes_solve(Kc, Mc, &o, &md, &err);
    double lam1 = rc == 0 ? md->omega2[1] : 0;
    fem_modes_free(md); md = NULL;
    o.has_sigma = 1; o.sigma = lam1;
    fh_error_clear(&err);
    rc = fem_modes_solve(Kc, Mc, &o, &md, &err);
    test_check((rc == 0 && md && md->nev == 3 && md->omega2[0] >= lam1 * (1 - 1e-8)) || (rc == FH_EXIT_BADINPUT && strstr(err.msg, "shift")),
               "shift on an eigenvalue: modes above it or a clear error", "rc %d: %s", rc, err.msg);
    fem_modes_free(md);
    fem_csc_free(Kc); fem_csc_free(Mc);
    free(K); free(M); free(Z);
    return test_summary();
}
