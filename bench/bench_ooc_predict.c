/* What a deck's factorisations would need, from the symbolic analyses alone (no numeric
 * factorisation, so it runs on decks whose factor would not fit): for the matrix the modes
 * factorise (the pattern of K + c M) CHOLMOD's supernodal LL^T under AMD and METIS
 * (nnz(L), GFLOP, factor + workspace), MUMPS' positive definite analysis (SYM = 1) under AMD
 * and METIS (INFOG(20) entries, RINFOG(1) flops, INFOG(3) factor, INFOG(16) all in core,
 * INFOG(26) all out of core), and the Sturm count's (SYM = 2, factors discarded,
 * ICNTL(31) = 1, MUMPS' own ordering: INFOG(16)); beside them the bytes of K and M and of
 * the Lanczos basis for 20 modes (fem_lz_memory_vectors). Behind docs/ooc.md's table and
 * bench_girder_big.sh's "largest deck that fits in core".
 *
 * Usage: bench_ooc_predict [--no-cholmod] [--no-mumps] [MESH.inp ...] (default, as `make
 * bench` runs it: meshes/bridge_coarse.inp). One line per deck and analysis, "key=value"
 * fields, for scripts. */
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_solver_ooc.h"
#include "fem/eigensolver/fem_lanczos.h"
#include <stdio.h>
#include <string.h>

static double gib(double b) { return b / (1024.0 * 1024.0 * 1024.0); }
static double csc_bytes(const fem_csc *A) { return 12.0 * (double)fem_csc_nnz(A) + 4.0 * (A->n + 1.0); }

static void cholmod_line(const char *path, const fem_csc *A, fem_ordering o)
{
    fh_error err = { 0, "" };
    fem_factor_stats st;
    if (fem_factor_predict(A, o, &st, &err)) { printf("%s cholmod %s failed: %s\n", path, fem_ordering_name(o), err.msg); return; }
    printf("%s solver=cholmod_llt ordering=%s analyse_s=%.1f nnz_l=%.4g gflop=%.1f factor_gib=%.3f incore_gib=%.3f\n",
           path, fem_ordering_name(o), st.analyse_s, st.nnz_factor, st.flops / 1e9, gib(8.0 * st.nnz_factor),
           gib(st.mem_needed));
    fflush(stdout);
}

static void mumps_line(const char *path, const fem_csc *A, int sym, int discard, int icntl7, const char *what)
{
    fh_error err = { 0, "" };
    fem_ooc_estimate e;
    if (fem_ooc_analyse(A, sym, 1, discard, icntl7, NULL, &e, &err)) {
        printf("%s mumps %s failed: %s\n", path, what, err.msg);
        return;
    }
    printf("%s solver=%s ordering=%s analyse_s=%.1f nnz_l=%.4g gflop=%.1f factor_gib=%.3f incore_gib=%.3f "
           "ooc_gib=%.3f\n", path, what, fem_ooc_ordering_name(e.ordering), e.analyse_s, e.nnz_l, e.flops / 1e9,
           gib(e.factor_bytes), gib(e.incore_bytes), gib(e.ooc_bytes));
    fflush(stdout);
}

static int one_mesh(const char *path, int cholmod, int mumps)
{
    fh_error err = { 0, "" };
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = fem_inp_read(path, NULL, &m, &err);
    if (!rc) rc = fem_system_new(m, m->nstep ? &m->step[0] : NULL, &ao, &s, &err);
    fem_csc *A = rc ? NULL : fem_csc_add(s->K, 1.0, s->M);
    if (!rc && !A) rc = fh_fail(&err, FH_EXIT_FAILED, "out of memory forming K + M");
    if (rc) { fprintf(stderr, "bench_ooc_predict: %s: %s\n", path, err.msg); goto done; }
    printf("%s equations=%d nnz_a=%zu k_m_gib=%.3f a_gib=%.3f lanczos20_gib=%.3f\n", path, A->n, fem_csc_nnz(A),
           gib(csc_bytes(s->K) + csc_bytes(s->M)), gib(csc_bytes(A)), gib(8.0 * fem_lz_memory_vectors(20, 4) * A->n));
    fflush(stdout);
    if (cholmod) { cholmod_line(path, A, FEM_ORDER_AMD); cholmod_line(path, A, FEM_ORDER_METIS); }
    if (mumps) {
        mumps_line(path, A, 1, 0, 0, "mumps_spd");
        mumps_line(path, A, 1, 0, 5, "mumps_spd");
        mumps_line(path, A, 2, 1, 7, "mumps_sturm");
    }
done:
    fem_csc_free(A);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

int main(int argc, char **argv)
{
    int rc = 0, cholmod = 1, mumps = 1, meshes = 0;
    printf("bench_ooc_predict: symbolic analyses of K + c M, in core and out of core (no numeric factorisation)\n");
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--no-cholmod")) cholmod = 0;
        else if (!strcmp(argv[i], "--no-mumps")) mumps = 0;
        else { rc |= one_mesh(argv[i], cholmod, mumps); meshes++; }
    }
    if (!meshes) rc = one_mesh("meshes/bridge_coarse.inp", cholmod, mumps);
    return rc ? 1 : 0;
}
