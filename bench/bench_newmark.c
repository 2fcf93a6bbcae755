/* The cost of a direct time step (fem_newmark) against one solve with the same factor, on
 * a bridge mesh (default meshes/bridge_coarse.inp; any .inp as the first argument), for
 * the two ways a hoist drives it: a force history at the TROLLEY nodes (uz) and enforced
 * motion of those nodes' uz (fem_coupling), average acceleration, Rayleigh damping.
 * Prints equations, factor entries, factorisation time, the median step and the median of
 * a bare fem_factor_solve with K_eff's factor interleaved with the steps (the machine is
 * shared: medians of interleaved timings), their ratio (the aim: <= 1.3), and the
 * mean solve and mat-vec shares of a step from the integrator's stats.
 * Usage: bench_newmark [MESH.inp] [STEPS] (default 100). */
#include "util/fh_math.h"
#include "fem/fem_assembly.h"
#include "fem/fem_coupling.h"
#include "fem/integrators/fem_newmark.h"
#include "fem/reader/fem_inp.h"
#include "util/progress.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of n timings (sorts them): the machine is shared, a mean would measure the others. */
static double median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

static int run(fem_model *m, int enforced, int nstep, fh_error *err)
{
    int set = fem_model_find_set(m, "TROLLEY", 0);
    if (set < 0) return fh_fail(err, FH_EXIT_BADINPUT, "the mesh has no NSET TROLLEY");
    const fem_set *tr = &m->set[set];
    int nbc0 = m->nbc;
    if (enforced) for (int i = 0; i < tr->n; i++) fem_model_add_bc(m, tr->items[i], 3, 3, 0.0);
    fem_system *s = NULL;
    fem_coupling *cp = NULL;
    fem_newmark *nm = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int *pdof = malloc(sizeof(int) * (size_t)tr->n), rc = 0;
    double *f = NULL, *up = calloc((size_t)tr->n, sizeof *up), *x = NULL, *tstep = NULL, *tsolve = NULL;
    for (int i = 0; i < tr->n; i++) pdof[i] = 6 * tr->items[i] + 2;
    double t0 = fh_now();
    if ((rc = fem_system_new(m, NULL, &ao, &s, err))) goto done;
    double asm_s = fh_now() - t0;
    if (enforced && (rc = fem_coupling_new(m, s, tr->n, pdof, &ao, &cp, err))) goto done;
    fem_newmark_opts o = { .dt = 1e-3, .rayleigh_alpha = 0.5, .rayleigh_beta = 1e-4 };
    if ((rc = fem_newmark_new(s->K, s->M, cp, &o, &nm, err))) goto done;
    if ((rc = fem_newmark_init(nm, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, err))) goto done;
    f = calloc((size_t)s->neq, sizeof *f);
    x = calloc((size_t)s->neq, sizeof *x);
    tstep = calloc((size_t)nstep, sizeof *tstep);
    tsolve = calloc((size_t)nstep, sizeof *tsolve);
    if (!f || !x || !tstep || !tsolve) { rc = fh_fail(err, FH_EXIT_FAILED, "out of memory"); goto done; }
    double tall = fh_now();
    for (int n = 1; n <= nstep && !rc; n++) {
        double amp = sin(2 * FH_PI * 5.0 * n * o.dt);
        if (enforced) {
            for (int i = 0; i < tr->n; i++) up[i] = -1e-3 * amp;
        } else {
            for (int i = 0; i < tr->n; i++) {
                int q = s->eq_of_dof[6 * tr->items[i] + 2];
                if (q >= 0) f[q] = -1e4 * amp;
            }
        }
        t0 = fh_now();
        rc = fem_newmark_step(nm, enforced ? NULL : f, enforced ? up : NULL, NULL, NULL, err);
        tstep[n - 1] = fh_now() - t0;
        /* a bare solve with the same factor, interleaved so both see the same machine load */
        for (int q = 0; q < s->neq && !rc; q++) x[q] = fem_newmark_u(nm)[q];
        t0 = fh_now();
        if (!rc) rc = fem_factor_solve(fem_newmark_factor(nm), x, x, 1, err);
        tsolve[n - 1] = fh_now() - t0;
    }
    tall = fh_now() - tall;
    if (rc) goto done;
    const fem_newmark_stats *st = fem_newmark_get_stats(nm);
    double step1 = median(tstep, nstep), solve1 = median(tsolve, nstep);
    double in_solve = st->solve_s / st->solves, mv = st->matvec_s / st->steps;
    printf("bench_newmark: %s drive, %d equations, %d steps of %g s\n", enforced ? "enforced-motion" : "force",
           s->neq, nstep, o.dt);
    printf("  assembly %.3f s; K_eff analyse + factorise %.3f s, %.3g entries in the factor\n", asm_s, st->factor_s,
           st->nnz_factor);
    printf("  one step (median) %.3f ms; means over the run: solve %.3f ms, mat-vecs and coupling %.3f ms\n",
           1e3 * step1, 1e3 * in_solve, 1e3 * mv);
    printf("  one bare solve with the same factor (median) %.3f ms; step / solve = %.3f\n", 1e3 * solve1,
           step1 / solve1);
    printf("  whole loop %.2f s (steps and the interleaved bare solves)\n", tall);
done:
    fem_newmark_free(nm);
    fem_coupling_free(cp);
    fem_system_free(s);
    free(pdof); free(f); free(up); free(x); free(tstep); free(tsolve);
    m->nbc = nbc0;
    return rc;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "meshes/bridge_coarse.inp";
    int nstep = argc > 2 ? atoi(argv[2]) : 100;
    if (nstep < 1) { fprintf(stderr, "bench_newmark: STEPS must be at least 1\n"); return 2; }
    fh_error err = { 0, "" };
    fem_model *m = NULL;
    int rc = fem_inp_read(path, NULL, &m, &err);
    if (!rc) rc = run(m, 0, nstep, &err);
    if (!rc) rc = run(m, 1, nstep, &err);
    if (rc) fprintf(stderr, "bench_newmark: %s\n", err.msg);
    fem_model_free(m);
    return rc ? 1 : 0;
}
