/* The threaded element loop (src/fem/fem_assembly_elements.c) gives the serial loop's K and
 * M bit for bit, on 2, 3 and 8 threads, for a mesh numbered in order and for the same mesh
 * with its nodes numbered at random (most elements then straddle a cut between threads);
 * and a bad element is reported as the serial loop reports it: the first in the model's
 * order, even when it has no equation at all (every node fixed) and a later bad element
 * sits in another thread's columns. */
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "modes_testinp.h"
#include "testlib.h"

enum { NX = 60, NY = 40 };

/* A warped NX x NY plate of S4 (z = a gentle saddle, so bending and membrane couple), a B31
 * stiffener along its first row of nodes, a point mass at the far corner; the two rows of
 * nodes at y = 0 fixed, so the first row of elements has no equation. Node ids follow
 * perm (node k of the grid is id perm[k] + 1). bad = 1 adds two vertical B31 on the
 * stiffener's section, whose n1 (0, 0, -1) is then parallel to their axis, which only the
 * element's matrices find: element 300001 on grid node 5, its top node fixed too (no
 * equation), after the stiffener, and element 300002 on the last grid node, after the
 * point mass. */
static char *plate(const int *perm, int bad)
{
    mt_buf b = { 0 };
    int nn = NX + 1, nnode = nn * (NY + 1);
    mt_printf(&b, "*NODE\n");
    for (int k = 0; k < nnode; k++) {
        int i = k % nn, j = k / nn;
        double x = 0.05 * i, y = 0.05 * j, z = 0.02 * (x - 1.5) * (y - 1.0);
        mt_printf(&b, "%d, %.17g, %.17g, %.17g\n", perm[k] + 1, x, y, z);
    }
    if (bad) mt_printf(&b, "900001, 0.25, 0, 0.33\n900002, %.17g, %.17g, %.17g\n", 0.05 * NX, 0.05 * NY,
                       0.02 * (0.05 * NX - 1.5) * (0.05 * NY - 1.0) + 0.3);
    mt_printf(&b, "*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            int id = 1 + i + NX * j, p = i + nn * j;
            int n1 = perm[p] + 1, n2 = perm[p + 1] + 1, n3 = perm[p + 1 + nn] + 1, n4 = perm[p + nn] + 1;
            mt_printf(&b, "%d, %d, %d, %d, %d\n", id, n1, n2, n3, n4);
        }
    mt_printf(&b, "*ELEMENT, TYPE=B31, ELSET=RIB\n");
    for (int i = 0; i < NX; i++) mt_printf(&b, "%d, %d, %d\n", 100000 + i, perm[nn + i] + 1, perm[nn + i + 1] + 1);
    if (bad) mt_printf(&b, "300001, %d, 900001\n", perm[5] + 1);
    mt_printf(&b, "*ELEMENT, TYPE=MASS, ELSET=PM\n200000, %d\n", perm[nnode - 1] + 1);
    if (bad) mt_printf(&b, "*ELEMENT, TYPE=B31, ELSET=RIB\n300002, %d, 900002\n", perm[nnode - 1] + 1);
    mt_printf(&b, "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n");
    mt_printf(&b, "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n");
    mt_printf(&b, "*BEAM SECTION, ELSET=RIB, MATERIAL=STEEL, SECTION=RECT\n0.05, 0.1\n0, 0, -1\n");
    mt_printf(&b, "*MASS, ELSET=PM\n12.5\n");
    mt_printf(&b, "*BOUNDARY\n");
    for (int k = 0; k < 2 * nn; k++) mt_printf(&b, "%d, 1, 6\n", perm[k] + 1);
    if (bad) mt_printf(&b, "900001, 1, 6\n");
    mt_printf(&b, "*STEP\n*FREQUENCY\n4\n*END STEP\n");
    return b.s;
}

static int assemble(const char *text, int threads, fem_system **s, fem_model **m, fh_error *err)
{
    *s = NULL;
    *m = NULL;
    int rc = fem_inp_read_string(text, "plate.inp", NULL, m, err);
    fem_assembly_opts ao = { .want_mass = 1, .threads = threads };
    if (!rc) rc = fem_system_new(*m, &(*m)->step[0], &ao, s, err);
    return rc;
}

static int same_system(const fem_system *a, const fem_system *b)
{
    if (a->neq != b->neq || a->K->n != b->K->n) return 0;
    size_t nnz = fem_csc_nnz(a->K);
    if (nnz != fem_csc_nnz(b->K)) return 0;
    return !memcmp(a->K->colptr, b->K->colptr, sizeof(int) * ((size_t)a->K->n + 1)) &&
           !memcmp(a->K->rowind, b->K->rowind, sizeof(int) * nnz) &&
           !memcmp(a->K->val, b->K->val, sizeof(double) * nnz) &&
           !memcmp(a->M->val, b->M->val, sizeof(double) * nnz);
}

/* Threads 2, 3 and 8 against 1, on the mesh numbered by perm: 3 checks. */
static void check_numbering(const int *perm, const char *what)
{
    char *text = plate(perm, 0);
    fh_error err = { 0 };
    fem_system *ref = NULL;
    fem_model *mref = NULL;
    int rc = assemble(text, 1, &ref, &mref, &err);
    const int threads[3] = { 2, 3, 8 };
    for (int k = 0; k < 3; k++) {
        char name[160];
        snprintf(name, sizeof name, "%s: %d threads give the serial K and M bit for bit", what, threads[k]);
        fem_system *s = NULL;
        fem_model *m = NULL;
        fh_error e2 = { 0 };
        int rc2 = rc ? rc : assemble(text, threads[k], &s, &m, &e2);
        int ok = !rc && !rc2 && same_system(ref, s);
        double knorm = 0;
        if (ok) for (size_t q = 0; q < fem_csc_nnz(s->K); q++) knorm += fabs(s->K->val[q]);
        test_check(ok && knorm > 0, name, "rc %d/%d, %d equations, sum|K| %.6g %s%s", rc, rc2,
                   ref ? ref->neq : -1, knorm, err.msg, e2.msg);
        fem_system_free(s);
        fem_model_free(m);
    }
    fem_system_free(ref);
    fem_model_free(mref);
    free(text);
}

/* Bad elements 300001 (no equation: only thread 0 takes it) and 300002 (in the last
 * thread's columns, later in the model): the message names 300001 whatever the threads:
 * 3 checks. */
static void check_first_error(const int *perm)
{
    char *text = plate(perm, 1);
    const int threads[3] = { 1, 3, 8 };
    for (int k = 0; k < 3; k++) {
        fh_error err = { 0 };
        fem_system *s = NULL;
        fem_model *m = NULL;
        int rc = assemble(text, threads[k], &s, &m, &err);
        char name[160];
        snprintf(name, sizeof name, "%d threads: the first bad element (300001, no equation) is the one named", threads[k]);
        test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "element 300001:") && strstr(err.msg, "parallel") && !s,
                   name, "rc %d: %s", rc, err.msg);
        fem_system_free(s);
        fem_model_free(m);
    }
    free(text);
}

int main(void)
{
    test_plan(9);
    int nnode = (NX + 1) * (NY + 1);
    int *perm = malloc(sizeof(int) * (size_t)nnode);
    for (int k = 0; k < nnode; k++) perm[k] = k;
    check_numbering(perm, "nodes in order");
    check_first_error(perm);
    unsigned long long x = 88172645463325252ULL;   /* xorshift: the same shuffle every run */
    for (int k = nnode - 1; k > 0; k--) {
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        int r = (int)(x % (unsigned long long)(k + 1)), t = perm[k];
        perm[k] = perm[r];
        perm[r] = t;
    }
    check_numbering(perm, "nodes shuffled");
    free(perm);
    return test_summary();
}
