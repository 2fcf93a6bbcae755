/* Fill-reducing orderings on the crane bridge: for each mesh present (meshes/bridge_coarse,
 * bridge_medium and bridge_full .inp; `make meshes` writes the last two) the matrix the
 * modes factorise (the pattern of K + c M), and for each ordering CHOLMOD offers (AMD, METIS,
 * NESDIS, and "best": CHOLMOD's default strategy, AMD then METIS when AMD fills much, the
 * better kept) the symbolic analysis alone: its time, the predicted entries of the factor
 * nnz(L), the flops of the numeric factorisation and the memory it would need. This is the
 * table behind fem_solver's default ordering (best: AMD on the bridges, METIS on plates). Nothing is factorised numerically, so
 * even the full bridge (837k equations) stays within about 2 GB.
 *
 * Usage: bench_ordering [MESH.inp ...] (default: the three bridge meshes that exist). */
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/solvers/fem_solver.h"
#include <stdio.h>
#include <sys/stat.h>

static const char *const default_meshes[] = { "meshes/bridge_coarse.inp", "meshes/bridge_medium.inp",
                                               "meshes/bridge_full.inp" };

static int one_mesh(const char *path)
{
    fh_error err = { 0, "" };
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = fem_inp_read(path, NULL, &m, &err);
    if (!rc) rc = fem_system_new(m, m->nstep ? &m->step[0] : NULL, &ao, &s, &err);
    fem_csc *A = rc ? NULL : fem_csc_add(s->K, 1.0, s->M);
    if (!rc && !A) rc = fh_fail(&err, FH_EXIT_FAILED, "out of memory forming K + M");
    if (rc) { fprintf(stderr, "bench_ordering: %s: %s\n", path, err.msg); goto done; }
    printf("%s: %d equations, nnz(K + M) = %zu (upper triangle)\n", path, A->n, fem_csc_nnz(A));
    printf("  %-7s %-8s %10s %14s %10s %10s\n", "asked", "used", "analyse_s", "nnz(L)", "GFLOP", "mem_GiB");
    const fem_ordering ord[] = { FEM_ORDER_AMD, FEM_ORDER_METIS, FEM_ORDER_NESDIS, FEM_ORDER_BEST };
    for (int k = 0; k < 4 && !rc; k++) {
        fem_factor_stats st;
        rc = fem_factor_predict(A, ord[k], &st, &err);
        if (rc) { fprintf(stderr, "bench_ordering: %s: %s\n", path, err.msg); break; }
        const char *used = st.ordering == 2 ? "AMD" : st.ordering == 3 ? "METIS" : st.ordering == 4 ? "NESDIS" : "other";
        printf("  %-7s %-8s %10.3f %14.0f %10.2f %10.3f\n", fem_ordering_name(ord[k]), used, st.analyse_s,
               st.nnz_factor, st.flops / 1e9, st.mem_needed / (1024.0 * 1024.0 * 1024.0));
        fflush(stdout);
    }
done:
    fem_csc_free(A);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

int main(int argc, char **argv)
{
    printf("bench_ordering: CHOLMOD's symbolic analysis of K + c M per ordering (default: best)\n");
    int rc = 0;
    if (argc > 1) {
        for (int i = 1; i < argc; i++) rc |= one_mesh(argv[i]);
        return rc ? 1 : 0;
    }
    struct stat sb;
    for (int i = 0; i < 3; i++)
        if (stat(default_meshes[i], &sb) == 0) rc |= one_mesh(default_meshes[i]);
        else printf("%s: absent (make meshes)\n", default_meshes[i]);
    return rc ? 1 : 0;
}
