/* libFuzzer target: the Abaqus/CalculiX .inp reader (fem_inp_read_string), and for a
 * model it accepts, the model checks and the assembly of K and M a run would do next.
 * Any input must end in a model or a clean FH_EXIT_BADINPUT with a "FILE:LINE:" message;
 * a crash, a leak, undefined behaviour or a hang is a finding. The path names a folder
 * that does not exist, so an *INCLUDE cannot reach the file system. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/reader/fem_inp.h"
#include "fem/fem_model.h"
#include "fem/fem_assembly.h"

static void fail_if(int bad, const char *what)
{
    if (bad) { fprintf(stderr, "fuzz_inp: %s\n", what); abort(); }
}

static void no_warn(void *ctx, const char *msg) { (void)ctx; (void)msg; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = 0;
    fh_warn_sink quiet = { no_warn, NULL };
    fem_model *m = NULL;
    fh_error err = { 0, "" };
    int rc = fem_inp_read_string(text, "/nonexistent-fuzz-dir/fuzz.inp", &quiet, &m, &err);
    free(text);
    if (rc) { fail_if(err.msg[0] == 0, "reader failed without a message"); return 0; }
    fail_if(m == NULL, "reader succeeded without a model");
    /* small models go on to the element routines (degenerate shapes reach them here) */
    if (m->nnode <= 4000 && m->nelem <= 4000) {
        fem_assembly_opts ao = { 0, 1, 0 };
        fem_system *s = NULL;
        err = (fh_error){ 0, "" };
        const fem_step *st = m->nstep ? &m->step[0] : NULL;
        if (fem_system_new(m, st, &ao, &s, &err) == 0) {
            double *f = calloc((size_t)s->neq + 1, sizeof *f);
            err = (fh_error){ 0, "" };
            if (st && fem_system_load(m, s, st, f, &err)) fail_if(err.msg[0] == 0, "load failed without a message");
            free(f);
            fem_system_free(s);
        } else {
            fail_if(err.msg[0] == 0, "assembly failed without a message");
        }
    }
    fem_model_free(m);
    return 0;
}
