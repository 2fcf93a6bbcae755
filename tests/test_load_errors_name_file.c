/* A load that cannot be applied must be reported at FILE:LINE, like an element error,
 * also when the step sits in an *INCLUDE'd file: a pressure on a beam (the step's file
 * and line, and the element's own), a moment on a node whose only element is a point
 * mass (no rotational DOF), and a model built in code (no file: the step's name only). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "fem/fem_assembly.h"
#include "fem/fem_assembly_internal.h"
#include "fem/reader/fem_inp.h"
#include "testlib.h"

static char dir[64];

static void write_file(const char *name, const char *text)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (f) { fputs(text, f); fclose(f); }
}

/* Reads DIR/main.inp and applies the loads of step k; returns the rc, message in err. */
static int load_step(int k, fh_error *err)
{
    char path[256];
    snprintf(path, sizeof path, "%s/main.inp", dir);
    fem_model *m = NULL;
    int rc = fem_inp_read(path, NULL, &m, err);
    if (rc) return -100 - rc;
    fem_system *s = NULL;
    fem_assembly_opts ao = { 0, 0, 0, 0 };
    rc = fem_system_new(m, &m->step[k], &ao, &s, err);
    double *f = rc ? NULL : calloc((size_t)s->neq + 1, sizeof *f);
    if (!rc) rc = fem_system_load(m, s, &m->step[k], f, err);
    free(f);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

static const char *model_part =
    "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 2, 0, 0\n"          /* lines 1-4 */
    "*ELEMENT, TYPE=B31, ELSET=BEAM\n1, 1, 2\n"            /* lines 5-6: element 1 at line 6 */
    "*ELEMENT, TYPE=MASS, ELSET=PM\n2, 3\n"                /* lines 7-8 */
    "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n"
    "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT\n0.1, 0.1\n0, 1, 0\n"
    "*MASS, ELSET=PM\n5.\n"
    "*BOUNDARY\n1, 1, 6\n3, 1, 3\n";                       /* ends at line 21 */

int main(void)
{
    test_plan(3);
    snprintf(dir, sizeof dir, "/tmp/fh_loaderr_XXXXXX");
    if (!mkdtemp(dir)) { perror("mkdtemp"); return 1; }
    char main_inp[4096];
    snprintf(main_inp, sizeof main_inp, "%s"
             "*STEP, NAME=press\n*STATIC\n*DLOAD\nBEAM, P, 1000.\n*END STEP\n"   /* *STEP at line 22 */
             "*INCLUDE, INPUT=steps.inp\n", model_part);
    write_file("main.inp", main_inp);
    write_file("steps.inp", "** a step kept in its own file\n"
               "*STEP, NAME=twist\n*STATIC\n*CLOAD\n3, 4, 10.\n*END STEP\n");    /* *STEP at line 2 */

    fh_error err = { 0, "" };
    int rc = load_step(0, &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "main.inp:22: step 'press'") &&
               strstr(err.msg, "main.inp:6: element 1") && strstr(err.msg, "not a shell"),
               "pressure on a beam names the step's and the element's FILE:LINE", "rc %d: %s", rc, err.msg);

    fh_error_clear(&err);
    rc = load_step(1, &err);
    test_check(rc == FH_EXIT_BADINPUT && strstr(err.msg, "steps.inp:2: step 'twist'") &&
               strstr(err.msg, "node 3 DOF 4"),
               "moment on a point mass names the included file and line of its step", "rc %d: %s", rc, err.msg);

    /* built in code: no file, no line; the step's name is all there is */
    fem_model *m = fem_model_new();
    fem_model_add_node(m, 1, 0, 0, 0, &err);
    int k = fem_model_add_step(m, "coded", FEM_STEP_STATIC);
    fem_step_add_cload(&m->step[k], 7, 3, 1.0);            /* node index 7 does not exist */
    double f[6];
    fh_error_clear(&err);
    rc = fem_loads_full(m, &m->step[k], f, &err);
    test_check(rc == FH_EXIT_BADINPUT && !strncmp(err.msg, "step 'coded': *CLOAD", 20),
               "a coded model's load error names the step", "rc %d: %s", rc, err.msg);
    fem_model_free(m);

    char path[256];
    snprintf(path, sizeof path, "%s/main.inp", dir); unlink(path);
    snprintf(path, sizeof path, "%s/steps.inp", dir); unlink(path);
    rmdir(dir);
    return test_summary();
}
