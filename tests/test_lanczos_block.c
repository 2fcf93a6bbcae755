/* The block Lanczos (fem_lanczos.c) through fem_modes_solve against dense LAPACK (dsygvd)
 * on the spectra a block is for: five identical chains (every eigenvalue five-fold: a
 * block of b >= 5 sees all copies in one run, where a single vector finds the copies only
 * through rounding or the Sturm count's second run), and three disconnected free-free chains
 * (a triple rigid mode at 0 beside elastic ones), each with blocks of 1, 2, 4 and 8. And
 * the Sturm count as a check that can fail: a found mode is dropped on purpose after the
 * first Lanczos run (fem_modes_opts.test_drop_mode); the count must see it missing (the
 * solve then factorises again, since its factor was let go for the count, and recovers it),
 * and the bare count at the same shift must disagree with the modes left. */
#include <lapacke.h>
#include <stdio.h>
#include "fem/eigensolver/fem_lanczos.h"
#include "fem/eigensolver/fem_modes.h"
#include "lanczos_testmodels.h"
#include "testlib.h"

static const int blocks[4] = { 1, 2, 4, 8 };

static int dense_eigs(const double *K, const double *M, int n, double *w)
{
    double *A = malloc((size_t)n * n * sizeof *A), *B = malloc((size_t)n * n * sizeof *B);
    memcpy(A, K, (size_t)n * n * sizeof *A);
    memcpy(B, M, (size_t)n * n * sizeof *B);
    int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'N', 'U', n, A, n, B, n, w);
    free(A); free(B);
    return info;
}

/* Worst error of the nev lowest against w (relative, or absolute over rigid_abs near 0). */
static double worst_error(const fem_modes *md, const double *w, int nev, double rigid_abs)
{
    double worst = 0;
    for (int i = 0; i < nev; i++) {
        double e = fabs(md->omega2[i] - w[i]);
        double rel = fabs(w[i]) > rigid_abs ? e / fabs(w[i]) : e / rigid_abs;
        if (!(rel <= worst)) worst = rel;
    }
    return worst;
}

static double max_residual(const fem_modes *md)
{
    double r = 0;
    for (int i = 0; i < md->nev; i++) if (!(md->residual[i] <= r)) r = md->residual[i];
    return r;
}

/* 2 checks per block size: eigenvalues, and every check passing with the block used. */
static void sweep_blocks(const char *name, fem_csc *K, fem_csc *M, const double *w, int nev, double rigid_abs,
                         int *nfactor, int *ncalls)
{
    for (int q = 0; q < 4; q++) {
        fem_modes_opts o = { .nev = nev, .quiet = 1, .block = blocks[q] };
        fem_modes *md = NULL;
        fh_error err = { 0 };
        int rc = fem_modes_solve(K, M, &o, &md, &err);
        char buf[200];
        snprintf(buf, sizeof buf, "%s, blocks of %d: %d eigenvalues match dsygvd to 1e-8", name, blocks[q], nev);
        double worst = rc ? INFINITY : worst_error(md, w, nev, rigid_abs);
        test_check(rc == 0 && worst <= 1e-8, buf, "rc %d %s worst %.3g", rc, err.msg, worst);
        snprintf(buf, sizeof buf, "%s, blocks of %d: residuals, M-orthonormality, Sturm; solves in blocks", name,
                 blocks[q]);
        int below = 0;
        for (int i = 0; !rc && i < K->n; i++) below += w[i] < md->sturm_shift;
        int ok = rc == 0 && max_residual(md) <= 1e-8 && md->max_orth_err <= 1e-10 && md->sturm_count == below &&
                 md->block == blocks[q] && md->nsolves <= md->block * md->nblocks &&
                 (blocks[q] == 1 || md->nsolves > md->nblocks);
        test_check(ok, buf, "residual %.3g orth %.3g sturm %d (dense %d), %d vectors in %d solves of %d",
                   rc ? 0 : max_residual(md), rc ? 0 : md->max_orth_err, rc ? -1 : md->sturm_count, below,
                   rc ? 0 : md->nsolves, rc ? 0 : md->nblocks, rc ? 0 : md->block);
        if (!rc) printf("  %s, blocks of %d: %d vectors in %d block solves, %d restarts, %d factorisations\n", name,
                        blocks[q], md->nsolves, md->nblocks, md->restarts, md->nfactor);
        nfactor[q] = rc ? -1 : md->nfactor;
        ncalls[q] = rc ? -1 : md->nblocks;
        fem_modes_free(md);
    }
}

static void case_five_fold(void)
{
    int n1 = 40, n = 5 * n1, nev = 15;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8), *w = malloc(sizeof *w * n);
    uint64_t save = tm_rng_;
    for (int c = 0; c < 5; c++) { tm_rng_ = save; tm_chain(K, M, n1, 1, c * n1, n, 1e2); }
    test_check(dense_eigs(K, M, n, w) == 0 && fabs(w[4] - w[0]) <= 1e-9 * w[0] && w[5] > w[4] * 1.5,
               "five identical chains: dense oracle, lowest eigenvalue five-fold", "w0 %.9g w4 %.9g w5 %.9g", w[0],
               w[4], w[5]);
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    int nf[4], nc[4];
    sweep_blocks("five identical chains", Kc, Mc, w, nev, 1e-12, nf, nc);
    test_check(nf[3] == 2, "five identical chains: blocks of 8 find every copy in one run (one factorisation, "
               "one Sturm count)", "%d factorisations", nf[3]);
    test_check(nc[2] > 0 && nc[2] < nc[0], "five identical chains: blocks of 4 need fewer solve calls (passes over "
               "the factor) than single vectors", "%d block solves against %d", nc[2], nc[0]);
    fem_csc_free(Kc); fem_csc_free(Mc);
    free(K); free(M); free(w);
}

static void case_rigid(void)
{
    int n1 = 50, n = 3 * n1, nev = 9;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8), *w = malloc(sizeof *w * n);
    for (int c = 0; c < 3; c++) tm_chain(K, M, n1, 0, c * n1, n, 1e3 * (1 + c));
    test_check(dense_eigs(K, M, n, w) == 0, "three free-free chains: dense oracle", "");
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    int nf[4], nc[4];
    sweep_blocks("three free-free chains (triple rigid mode)", Kc, Mc, w, nev, w[3], nf, nc);
    fem_csc_free(Kc); fem_csc_free(Mc);
    free(K); free(M); free(w);
}

/* The missed mode: dropped after the first run, the Sturm count must notice. */
static void case_missed(void)
{
    int n = 150, nev = 10;
    double *K = calloc((size_t)n * n, 8), *M = calloc((size_t)n * n, 8), *w = malloc(sizeof *w * n);
    tm_chain(K, M, n, 1, 0, n, 1e4);
    dense_eigs(K, M, n, w);
    fem_csc *Kc = tm_csc(K, n), *Mc = tm_csc(M, n);
    fem_modes_opts o = { .nev = nev, .quiet = 1, .test_drop_mode = 4 };
    fem_modes *md = NULL;
    fh_error err = { 0 };
    int rc = fem_modes_solve(Kc, Mc, &o, &md, &err);
    test_check(rc == 0 && worst_error(md, w, nev, 1e-12) <= 1e-8,
               "mode 4 dropped after the first run: the solve still returns the dense spectrum", "rc %d %s", rc, err.msg);
    test_check(rc == 0 && md->nfactor >= 4, "mode 4 dropped: the Sturm count caught it (factorised again, counted again)",
               "%d factorisations", rc ? -1 : md->nfactor);
    /* the bare count at a shift between modes 10 and 11 against the 9 modes left */
    double s = 0.5 * (w[nev - 1] + w[nev]), used;
    int cnt = -1;
    rc = fem_lz_sturm(Kc, Mc, s, NULL, NULL, NULL, &cnt, &used, NULL, &err);
    test_check(rc == 0 && cnt == nev && cnt != nev - 1, "the Sturm count disagrees with a set missing one mode",
               "count %d below %.6g, %d modes left", cnt, used, nev - 1);
    fem_modes_free(md);
    fem_csc_free(Kc); fem_csc_free(Mc);
    free(K); free(M); free(w);
}

int main(void)
{
    test_plan(1 + 8 + 2 + 1 + 8 + 3);
    case_five_fold();
    case_rigid();
    case_missed();
    return test_summary();
}
