/* One LL^T for the study's three models (src/fem/solvers/fem_bordered.h): what a
 * bordered factor costs against a factorisation of its own, on the full bridge.
 *
 * The study (cases/case_loose.toml on BENCH_BORDERED_MESH, default meshes/bridge_full.inp)
 * builds the bare bridge, the bridge with the drum (the transient's model) and with drum and
 * load hung (the structure modes'). Two ways, each printed beside the drum model's own LL^T:
 *  - general: the bare K's LL^T (AMD), the drum model's bordered factor (its set-up: one
 *    block solve of r right-hand sides for A0^-1 E) and then the hung model's (Z from the
 *    cache: no solve);
 *  - tail (what the study does): the bare K's LL^T with the trolley's rows ordered last
 *    (CAMD), and both models' factors by refactorising its last block alone.
 * Then a solve with 1 and 4 right-hand sides by each (best of 5), and the largest difference
 * between the bordered and the own solutions.
 *
 * Run: build/bench/bench_bordered (make bench). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "case/case.h"
#include "fem/fem_static.h"
#include "fem/reader/fem_inp.h"
#include "fem/solvers/fem_bordered.h"
#include "pipeline/study/case_model.h"
#include "pipeline/study/shared_system.h"
#include "util/progress.h"

static double best_solve(fem_factor *F, const double *b, double *x, int nrhs)
{
    fh_error err = { 0, "" };
    double best = INFINITY;
    for (int k = 0; k < 5; k++) {
        double t0 = fh_now();
        if (fem_factor_solve(F, b, x, nrhs, &err)) { printf("solve failed: %s\n", err.msg); return NAN; }
        double t = fh_now() - t0;
        if (t < best) best = t;
    }
    return best;
}

static fem_model *read(const char *mesh)
{
    fem_model *m = NULL;
    fh_error err = { 0, "" };
    if (fem_inp_read(mesh, NULL, &m, &err)) { printf("%s\n", err.msg); return NULL; }
    return m;
}

int main(void)
{
    const char *mesh = getenv("BENCH_BORDERED_MESH");
    if (!mesh || !*mesh) mesh = "meshes/bridge_full.inp";
    FILE *f = fopen(mesh, "r");
    if (!f) { printf("bench_bordered: %s not found (make meshes): skipped\n", mesh); return 0; }
    fclose(f);
    fh_error err = { 0, "" };
    fh_case c;
    if (fh_case_load("cases/case_loose.toml", &c, &err)) { printf("%s\n", err.msg); return 1; }
    fem_model *bare = read(mesh), *drum = read(mesh), *hung = read(mesh);
    if (!bare || !drum || !hung) return 1;
    int di;
    pipeline_shared_system sh;
    memset(&sh, 0, sizeof sh);
    fem_assembly_opts ao = { 0, 1, 1, 0 };
    fem_system *sd = NULL, *sdh = NULL;
    int rc = pipeline_shared_assemble(&sh, bare, &err);
    if (!rc) rc = pipeline_hang_drum(drum, &c, &di, &err);
    if (!rc) rc = pipeline_hang_hoist(hung, &c, &err);
    if (!rc) rc = fem_system_extend(sh.bare, 0, sh.nelem, sh.nbc, drum, NULL, &ao, &sd, &err);
    if (!rc) rc = fem_system_extend(sh.bare, 0, sh.nelem, sh.nbc, hung, NULL, &ao, &sdh, &err);
    if (rc || !sd || !sdh) { printf("bench_bordered: %s\n", err.msg); return 1; }
    printf("bench_bordered: %s, bare %d equations, drum model %d, hung model %d\n", mesh, sh.bare->neq, sd->neq,
           sdh->neq);
    fem_factor *Fb = NULL, *Fd = NULL, *Fh = NULL, *Fo = NULL, *Ft = NULL, *Ftd = NULL, *Fth = NULL;
    double t0 = fh_now();
    rc = fem_factor_new(sh.bare->K, NULL, 0, FEM_FACTOR_LLT, &Fb, NULL, &err);
    double t_base = fh_now() - t0;
    fem_bordered_cache *cache = fem_bordered_cache_new();
    t0 = fh_now();
    if (!rc) rc = fem_factor_bordered_new(Fb, sh.bare->K, sd->K, cache, &Fd, &err);
    double t_drum = fh_now() - t0;
    t0 = fh_now();
    if (!rc) rc = fem_factor_bordered_new(Fb, sh.bare->K, sdh->K, cache, &Fh, &err);
    double t_hung = fh_now() - t0;
    t0 = fh_now();
    if (!rc) rc = fem_factor_new(sd->K, NULL, 0, FEM_FACTOR_LLT, &Fo, NULL, &err);
    double t_own = fh_now() - t0;
    int *last = NULL, nlast = 0, s = fem_model_find_set(bare, "TROLLEY", 0);
    if (!rc && s >= 0) rc = pipeline_shared_attach_equations(&sh, bare, s, &last, &nlast, &err);
    t0 = fh_now();
    if (!rc) rc = fem_factor_new_last(sh.bare->K, NULL, 0, last, nlast, NULL, &Ft, NULL, &err);
    double t_tail = fh_now() - t0;
    free(last);
    t0 = fh_now();
    if (!rc) rc = fem_factor_bordered_new(Ft, sh.bare->K, sd->K, NULL, &Ftd, &err);
    double t_tdrum = fh_now() - t0;
    t0 = fh_now();
    if (!rc) rc = fem_factor_bordered_new(Ft, sh.bare->K, sdh->K, NULL, &Fth, &err);
    double t_thung = fh_now() - t0;
    if (rc) { printf("bench_bordered: %s\n", err.msg); return 1; }
    fem_bordered_info bi;
    fem_bordered_get_info(Fd, &bi);
    printf("  LL^T of the bare K                         %8.2f s\n", t_base);
    printf("  drum model, bordered (r %d, p %d): set-up   %8.2f s (one solve of %d right-hand sides)\n", bi.r, bi.p,
           t_drum, bi.r);
    fem_bordered_get_info(Fh, &bi);
    printf("  hung model, bordered (r %d, p %d): set-up   %8.2f s (A0^-1 E from the cache: %s)\n", bi.r, bi.p, t_hung,
           bi.z_reused ? "yes" : "no");
    printf("  drum model, its own LL^T                   %8.2f s\n", t_own);
    const fem_factor_stats *sb = fem_factor_get_stats(Fb), *stl = fem_factor_get_stats(Ft);
    printf("  LL^T of the bare K, trolley's %d rows last  %8.2f s (nnz(L) %.4g, %.4g GFLOP; AMD: %.4g, %.4g)\n",
           nlast, t_tail, stl->nnz_factor, stl->flops / 1e9, sb->nnz_factor, sb->flops / 1e9);
    fem_bordered_get_info(Ftd, &bi);
    printf("  drum model, tail way (%s): set-up %8.2f s\n", bi.tail ? "its last block" : "NOT the tail", t_tdrum);
    fem_bordered_get_info(Fth, &bi);
    printf("  hung model, tail way (%s): set-up %8.2f s\n", bi.tail ? "its last block" : "NOT the tail", t_thung);
    int n = sd->neq;
    double *b = malloc(sizeof(double) * 4 * (size_t)n), *x = malloc(sizeof(double) * 4 * (size_t)n),
           *y = malloc(sizeof(double) * 4 * (size_t)n);
    if (!b || !x || !y) return 1;
    for (size_t i = 0; i < 4 * (size_t)n; i++) b[i] = cos(0.013 * (double)i);
    for (int nrhs = 1; nrhs <= 4; nrhs += 3) {
        double tb = best_solve(Fb, b, y, nrhs);   /* timing only: b read as columns of the bare size */
        double td = best_solve(Fd, b, x, nrhs), to = best_solve(Fo, b, y, nrhs);
        double d = 0, sc = 0;
        for (size_t i = 0; i < (size_t)n * nrhs; i++) { d = fmax(d, fabs(x[i] - y[i])); sc = fmax(sc, fabs(y[i])); }
        double tt = best_solve(Ftd, b, x, nrhs), dt = 0;
        for (size_t i = 0; i < (size_t)n * nrhs; i++) dt = fmax(dt, fabs(x[i] - y[i]));
        printf("  solve, %d right-hand side%s: bare %.3f s, general way %.3f s (x %.3f), tail way %.3f s (x %.3f), "
               "own %.3f s; max rel diff %.2g, %.2g\n", nrhs, nrhs > 1 ? "s" : " ", tb, td, td / tb, tt, tt / tb, to,
               d / sc, dt / sc);
    }
    printf("  study: one LL^T (%.1f s) and set-ups (%.1f s general, %.2f s tail) instead of three LL^T (%.1f s)\n",
           t_tail, t_drum + t_hung, t_tdrum + t_thung, t_base + 2 * t_own);
    free(b); free(x); free(y);
    fem_factor_free(Fd); fem_factor_free(Fh); fem_factor_free(Fo);
    fem_factor_free(Ftd); fem_factor_free(Fth); fem_factor_free(Ft);
    fem_bordered_cache_free(cache);
    fem_factor_free(Fb);
    fem_system_free(sd); fem_system_free(sdh);
    pipeline_shared_release(&sh);
    fem_model_free(bare); fem_model_free(drum); fem_model_free(hung);
    return 0;
}
