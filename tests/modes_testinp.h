/* .inp text for the modal tests, generated in code (a beam on a line, a flat plate of S4
 * on a grid) and read through fem_inp_read_string, so the tests go through the same reader,
 * assembly and solver as `fehybrid modes`. */
#ifndef MODES_TESTINP_H
#define MODES_TESTINP_H
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "util/fh_math.h"
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"

typedef struct mt_buf { char *s; size_t n, cap; } mt_buf;

static void mt_printf(mt_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void mt_printf(mt_buf *b, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (b->s && b->n + (size_t)k < b->cap) { b->n += (size_t)k; return; }
        b->cap = 2 * (b->cap + (size_t)k + 1024);
        b->s = realloc(b->s, b->cap);
    }
}

/* A straight beam along x, nel B31 elements, square section a x a, nodes 1..nel+1; only
 * bending in the x-z plane is left (ux, uy, rx, rz fixed everywhere: the axial and the
 * other plane's modes are decoupled from it). bc: "SS" pins both ends (uz), "CF" clamps
 * node 1. */
__attribute__((unused)) static char *mt_beam(int nel, double L, double a, double E, double nu, double rho, const char *bc)
{
    mt_buf b = { 0 };
    mt_printf(&b, "*NODE\n");
    for (int i = 0; i <= nel; i++) mt_printf(&b, "%d, %.17g, 0, 0\n", i + 1, L * i / nel);
    mt_printf(&b, "*ELEMENT, TYPE=B31, ELSET=BEAM\n");
    for (int i = 0; i < nel; i++) mt_printf(&b, "%d, %d, %d\n", i + 1, i + 1, i + 2);
    mt_printf(&b, "*NSET, NSET=ALL, GENERATE\n1, %d, 1\n", nel + 1);
    mt_printf(&b, "*MATERIAL, NAME=STEEL\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n%.17g\n", E, nu, rho);
    mt_printf(&b, "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT\n%.17g, %.17g\n0, 0, -1\n", a, a);
    mt_printf(&b, "*BOUNDARY\nALL, 1, 2\nALL, 4, 4\nALL, 6, 6\n");
    if (!strcmp(bc, "SS")) mt_printf(&b, "1, 3, 3\n%d, 3, 3\n", nel + 1);
    else mt_printf(&b, "1, 1, 6\n");
    mt_printf(&b, "*STEP\n*FREQUENCY\n5\n*END STEP\n");
    return b.s;
}

/* A flat a x a plate in the x-y plane, n x n S4 elements, thickness t. ss = 1: hard simply
 * supported edges (uz and the rotation about the edge fixed), one corner fixed in plane
 * and a second against in-plane rotation; ss = 0: free-free. */
__attribute__((unused)) static char *mt_plate(int n, double a, double t, double E, double nu, double rho, int ss)
{
    mt_buf b = { 0 };
    int nn = n + 1;
    mt_printf(&b, "*NODE\n");
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) mt_printf(&b, "%d, %.17g, %.17g, 0\n", 1 + i + nn * j, a * i / n, a * j / n);
    mt_printf(&b, "*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int p = 1 + i + nn * j;
            mt_printf(&b, "%d, %d, %d, %d, %d\n", 1 + i + n * j, p, p + 1, p + 1 + nn, p + nn);
        }
    mt_printf(&b, "*MATERIAL, NAME=STEEL\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n%.17g\n", E, nu, rho);
    mt_printf(&b, "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n%.17g\n", t);
    if (ss) {
        mt_printf(&b, "*BOUNDARY\n");
        for (int k = 0; k <= n; k++) {
            int left = 1 + nn * k, right = nn * (k + 1), bottom = 1 + k, top = 1 + k + nn * n;
            mt_printf(&b, "%d, 3, 4\n%d, 3, 4\n%d, 3, 3\n%d, 5, 5\n%d, 3, 3\n%d, 5, 5\n", left, right,
                      bottom, bottom, top, top);
        }
        mt_printf(&b, "1, 1, 2\n%d, 2, 2\n", nn);
    }
    mt_printf(&b, "*STEP\n*FREQUENCY\n6\n*END STEP\n");
    return b.s;
}
/* The model of an .inp text and its first step's K and M (consistent mass); 0 or the error. */
__attribute__((unused)) static int mt_system(const char *text, fem_model **m, fem_system **s, fh_error *err)
{
    *m = NULL;
    *s = NULL;
    int rc = fem_inp_read_string(text, "plate.inp", NULL, m, err);
    fem_assembly_opts ao = { .want_mass = 1 };
    if (!rc) rc = fem_system_new(*m, &(*m)->step[0], &ao, s, err);
    return rc;
}
#endif
