/* See hung_count.h. */
#include "pipeline/study/hung_count.h"
#include "fem/eigensolver/fem_lanczos.h"
#include "fem/solvers/fem_multifrontal.h"
#include <string.h>
#include "util/progress.h"

/* The count by an LDL^T of the hung K - s M, on a tree of its own analysis (as the modes
 * solve's count on a bordered factor takes, fem_lanczos_solve.c). */
static int count_ldlt(pipeline_modes *hung, const fem_factor_options *fo, fh_error *err)
{
    fem_modes *md = hung->md;
    const fem_csc *K = hung->sys->K, *M = hung->sys->M;
    double t0 = fh_now(), s_used = md->sturm_shift;
    fem_mf_tree *tree = fem_factor_analysed_tree(K, fo);
    fem_factor_stats fs;
    memset(&fs, 0, sizeof fs);
    int cnt = -1, rc = fem_lz_sturm(K, M, md->sturm_shift, fo, NULL, tree, &cnt, &s_used, &fs, err);
    fem_mf_tree_free(tree);
    double dt = fh_now() - t0;
    md->check_s += dt;
    md->sturm_s += dt;
    md->nfactor++;
    if (rc) return rc;
    md->sturm_own_ldlt = fs.own_ldlt;
    md->sturm_count = cnt;
    md->sturm_shift = s_used;
    return 0;
}

int pipeline_hung_count(pipeline_modes *hung, const fem_system *drum_sys, const fem_spectrum_at *watch,
                        const fem_factor_options *fo, fh_error *err)
{
    fem_modes *md = hung->md;
    if (!md || md->sturm_count >= 0) return 0;   /* counted already */
    int cnt = -1, decided = 0;
    double t0 = fh_now();
    if (drum_sys && watch && watch->nmode >= 0) {
        fh_error e2;   /* a system not of the extended form: counted by an LDL^T instead */
        fh_error_clear(&e2);
        if (fem_sturm_extended(hung->sys->K, hung->sys->M, drum_sys->K, drum_sys->M, watch, md->sturm_shift, &cnt,
                               &decided, &e2))
            decided = 0;
    }
    md->check_s += fh_now() - t0;
    if (decided) {
        md->sturm_count = cnt;
        md->sturm_own_ldlt = 2;
    } else {
        int rc = count_ldlt(hung, fo, err);
        if (rc) return rc;
    }
    if (md->sturm_count != md->sturm_expect)
        return fh_fail(err, FH_EXIT_FAILED, "structure modes: the Sturm count (%d eigenvalues below %.9g rad^2/s^2) "
                       "is not the %d modes found there: a mode was missed (`fehybrid run CASE --no-share` solves "
                       "them with their own count and another Lanczos run where one is missed)", md->sturm_count,
                       md->sturm_shift, md->sturm_expect);
    return 0;
}
