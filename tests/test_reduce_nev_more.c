/* fem_reduce's two-stage search (fem_reduce_opts.nev_more, what a study asks: 6 modes, then
 * 12 only when none of the 6 takes half of the flexibility at the set): on the coarse bridge
 * at TROLLEY, where the mode that takes it is not the first, the reduction found with 6 modes,
 * and the one found with 1 mode first (so that the second search runs), are the one found
 * by a plain search of 12: the same mode, the same m1 and f1 (to the rounding of different
 * Lanczos runs on the same factor), with 6, 12 and 12 modes found; the first search takes
 * no Sturm count (its answer does not depend on it), the second does. */
#include <math.h>
#include <string.h>
#include "fem/fem_reduce.h"
#include "fem/reader/fem_inp.h"
#include "testlib.h"

#define MESH "meshes/bridge_coarse.inp"

static int reduce(const fem_model *m, int nev, int nev_more, fem_reduce_result *r, fh_error *err)
{
    fem_reduce_opts o;
    memset(&o, 0, sizeof o);
    o.nset = "TROLLEY";
    o.dir = 3;
    o.zeta = 0.05;
    o.nev = nev;
    o.nev_more = nev_more;
    o.quiet = 1;
    return fem_reduce(m, &o, r, err);
}

int main(void)
{
    test_plan(9);
    fh_error err;
    fem_model *m = NULL;
    int rc = fem_inp_read(MESH, NULL, &m, &err);
    fem_reduce_result plain, few, one;
    if (!rc) rc = reduce(m, 12, 0, &plain, &err);
    test_check(rc == 0 && plain.share >= 0.5 && plain.mode >= 1, "a plain search of 12 finds the mode, above the first",
               "rc %d, mode %d, share %.3f", rc, rc ? -1 : plain.mode, rc ? 0 : plain.share);
    int rc6 = rc ? rc : reduce(m, 6, 12, &few, &err);
    int rc1 = rc ? rc : reduce(m, 1, 12, &one, &err);
    test_check(rc6 == 0 && few.nmodes == 6, "6 then 12: the 6 suffice", "rc %d, modes found %d", rc6, rc6 ? 0 : few.nmodes);
    test_check(rc1 == 0 && one.nmodes == 12, "1 then 12: the second search runs", "rc %d, modes found %d", rc1,
               rc1 ? 0 : one.nmodes);
    if (rc || rc6 || rc1) {
        for (int k = 0; k < 6; k++) test_check(0, "the searches agree", "a reduction failed: %s", err.msg);
    } else {
        test_check(few.mode == plain.mode && one.mode == plain.mode, "the same mode all three ways", "%d, %d, %d",
                   plain.mode, few.mode, one.mode);
        test_close("6 then 12: m1 as with 12", few.m1, plain.m1, 1e-9);
        test_close("6 then 12: f1 as with 12", few.f1_hz, plain.f1_hz, 1e-9);
        test_close("1 then 12: m1 as with 12", one.m1, plain.m1, 1e-9);
        test_close("1 then 12: f1 as with 12", one.f1_hz, plain.f1_hz, 1e-9);
        /* the first search takes no Sturm count; the LL^T is made again (not kept) for the second */
        test_check(few.nfactor == plain.nfactor - 1 && one.nfactor == plain.nfactor + 1,
                   "6 then 12: no Sturm count; 1 then 12: the LL^T once more",
                   "factorisations %d and %d against %d", few.nfactor, one.nfactor, plain.nfactor);
    }
    fem_model_free(m);
    return test_summary();
}
