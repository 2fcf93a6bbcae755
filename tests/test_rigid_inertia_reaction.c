/* The rigid-body inertia load of a structure that its supports accelerate (the bridge's
 * travel, src/pipeline/transient/travel_loads.c, through fem_rigid_inertia): a plate deck of
 * S4 with a B31 rib and a point mass, simply supported at its four corners, under a uniform
 * acceleration a along y and along x, with the consistent and with the lumped mass. The load
 * -M r a sums to -m a and the static reactions to +m a, m the deck's mass computed here from
 * its density and dimensions (plate, rib, point mass), within 1e-9; the inertia of one
 * element set (the point mass) is that mass times a. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "fem/fem_assembly.h"
#include "fem/fem_static.h"
#include "fem/reader/fem_inp.h"
#include "modes_testinp.h"
#include "testlib.h"

enum { NX = 8, NY = 4 };
static const double LX = 2.0, LY = 1.0, T = 0.01, RHO = 7850, RIB_B = 0.05, RIB_H = 0.1, PM = 12.5;

static char *deck(void)
{
    mt_buf b = { 0 };
    int nn = NX + 1;
    mt_printf(&b, "*NODE\n");
    for (int j = 0; j <= NY; j++)
        for (int i = 0; i <= NX; i++) mt_printf(&b, "%d, %.17g, %.17g, 0\n", 1 + i + nn * j, LX * i / NX, LY * j / NY);
    mt_printf(&b, "*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            int p = 1 + i + nn * j;
            mt_printf(&b, "%d, %d, %d, %d, %d\n", 1 + i + NX * j, p, p + 1, p + 1 + nn, p + nn);
        }
    mt_printf(&b, "*ELEMENT, TYPE=B31, ELSET=RIB\n");
    for (int i = 0; i < NX; i++) mt_printf(&b, "%d, %d, %d\n", 1000 + i, 1 + i, 2 + i);
    mt_printf(&b, "*ELEMENT, TYPE=MASS, ELSET=PM\n2000, %d\n", 1 + NX / 2 + nn * (NY / 2));
    mt_printf(&b, "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n%.17g\n", RHO);
    mt_printf(&b, "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n%.17g\n", T);
    mt_printf(&b, "*BEAM SECTION, ELSET=RIB, MATERIAL=STEEL, SECTION=RECT\n%.17g, %.17g\n0, 0, -1\n", RIB_B, RIB_H);
    mt_printf(&b, "*MASS, ELSET=PM\n%.17g\n", PM);
    mt_printf(&b, "*BOUNDARY\n1, 1, 3\n%d, 1, 3\n%d, 1, 3\n%d, 1, 3\n", nn, 1 + nn * NY, nn * (NY + 1));
    mt_printf(&b, "*STEP\n*STATIC\n*END STEP\n");
    return b.s;
}

/* The deck under acceleration a along d: the load's sum and the reactions' sum along d. */
static int accelerate(const char *text, int lumped, int d, double a, double *load, double *reaction)
{
    fem_model *m = NULL;
    fem_static_run *run = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(text, "deck.inp", NULL, &m, &err);
    double *f = rc ? NULL : calloc(6 * (size_t)m->nnode, sizeof(double)), acc[3] = { 0, 0, 0 };
    acc[d] = -a;      /* f = M (-a r): the inertia load */
    if (!rc) rc = fem_rigid_inertia(m, lumped, -1, acc, f, &err);
    *load = 0;
    for (int g = 0; !rc && g < 6 * m->nnode; g++) {
        if (g % 6 == d) *load += f[g];
        if (f[g] != 0 && fem_step_add_cload(&m->step[0], g / 6, g % 6 + 1, f[g]) < 0) rc = 1;
    }
    if (!rc) rc = fem_static_solve(m, NULL, &run, &err);
    if (!rc) *reaction = run->res[0].reaction_sum[d];
    if (rc) fprintf(stderr, "%s\n", err.msg);
    fem_static_run_free(run);
    free(f);
    fem_model_free(m);
    return rc;
}

int main(void)
{
    test_plan(9);
    char *text = deck();
    double mass = RHO * (LX * LY * T + LX * RIB_B * RIB_H) + PM, a = 0.7;
    static const char *const dname[2] = { "x", "y" };
    for (int lumped = 0; lumped < 2; lumped++)
        for (int d = 0; d < 2; d++) {
            double load = 0, reaction = 0;
            char name[120];
            int rc = accelerate(text, lumped, d, a, &load, &reaction);
            snprintf(name, sizeof name, "%s mass, a along %s: the inertia load sums to -m a", lumped ? "lumped" : "consistent",
                     dname[d]);
            test_close(name, rc ? NAN : load, -mass * a, 1e-9);
            snprintf(name, sizeof name, "%s mass, a along %s: the reactions sum to m a", lumped ? "lumped" : "consistent",
                     dname[d]);
            test_close(name, rc ? NAN : reaction, mass * a, 1e-9);
        }
    fem_model *m = NULL;
    fh_error err = { 0 };
    double pm_load = NAN;
    if (!fem_inp_read_string(text, "deck.inp", NULL, &m, &err)) {
        double *f = calloc(6 * (size_t)m->nnode, sizeof(double)), acc[3] = { 0, a, 0 };
        if (f && !fem_rigid_inertia(m, 0, fem_model_find_set(m, "PM", 1), acc, f, &err)) {
            pm_load = 0;
            for (int i = 0; i < m->nnode; i++) pm_load += f[6 * i + 1];
        }
        free(f);
    }
    test_close("the point mass's set alone: its mass times a", pm_load, PM * a, 1e-12);
    fem_model_free(m);
    free(text);
    return test_summary();
}
