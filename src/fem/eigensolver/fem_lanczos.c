/* Thick-restart Lanczos (Wu & Simon 2000) on the shift-invert operator
 * A = (K - sigma M)^-1 M, which is self-adjoint in the M inner product <x,y> = x^T M y.
 * Its largest eigenvalues theta = 1/(lambda - sigma) are the eigenvalues lambda of
 * K phi = lambda M phi just above sigma, and they are well separated, so a basis of
 * m ~ 2 nwant + 20 vectors converges in a few restarts with one factorisation.
 *
 * Every new vector is orthogonalised twice (classical Gram-Schmidt, "twice is enough",
 * Kahan-Parlett) against all basis vectors and against locked vectors Y, so there are no
 * ghost copies. The projected matrix T is kept dense (m x m, small): tridiagonal after a
 * fresh start, an arrowhead plus tridiagonal after a thick restart; dsyev solves it.
 * At a restart the k best Ritz vectors are kept (V <- V S, in row blocks, no n x m copy)
 * together with the last residual vector. Ritz vectors are returned purified
 * (Ericsson-Ruhe: y + beta s_mi / theta_i v_m+1 = A y / theta without another solve),
 * which removes components along the null space of a singular M. */
#include "fem/eigensolver/fem_lanczos.h"
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "util/progress.h"

typedef struct lz {
    int n, m, nlock;
    const fem_csc *M;
    fem_factor *F;
    const double *Y;
    double *MY;       /* M Y (n x nlock) */
    double *V;        /* n x (m+1) basis, column j at V + j n */
    double *MV;       /* M V, kept alongside so that an M inner product costs no matvec */
    double *T;        /* m x m projected matrix, column-major */
    double *beta;     /* m: coupling of step j to vector j+1 (0 after a breakdown) */
    double *theta;    /* m Ritz values, descending */
    double *S;        /* m x m Ritz vectors of T, column i for theta[i] */
    double *h, *hy;   /* Gram-Schmidt coefficients (m+1, nlock) */
    double *w;        /* n work vector */
    uint64_t rng;
    int nsolves;
    fh_error *err;
} lz;

static double *col(lz *L, int j) { return L->V + (size_t)j * (size_t)L->n; }
static double *mcol(lz *L, int j) { return L->MV + (size_t)j * (size_t)L->n; }

static double rnd(lz *L)
{
    /* xorshift64*: a reproducible start vector, independent of the C library */
    L->rng ^= L->rng >> 12; L->rng ^= L->rng << 25; L->rng ^= L->rng >> 27;
    return (double)((L->rng * 2685821657736338717ULL) >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* w = (K - sigma M)^-1 b */
static int solve(lz *L, const double *b, double *w)
{
    if (fem_factor_solve(L->F, b, w, 1, L->err)) return -1;
    L->nsolves++;
    return 0;
}

/* One classical Gram-Schmidt pass of w (with z = M w) against Y and V[:, 0..nv-1] in the M
 * inner product, updating z alongside from the stored M Y and M V; the coefficients
 * against V are added into h (may be NULL). */
static void gs_pass(lz *L, double *w, double *z, int nv, double *h)
{
    int n = L->n;
    if (L->nlock > 0) {
        cblas_dgemv(CblasColMajor, CblasTrans, n, L->nlock, 1.0, L->Y, n, z, 1, 0.0, L->hy, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, L->nlock, -1.0, L->Y, n, L->hy, 1, 1.0, w, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, L->nlock, -1.0, L->MY, n, L->hy, 1, 1.0, z, 1);
    }
    if (nv > 0) {
        double *c = L->h + L->m + 1;   /* scratch half of h */
        cblas_dgemv(CblasColMajor, CblasTrans, n, nv, 1.0, L->V, n, z, 1, 0.0, c, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, nv, -1.0, L->V, n, c, 1, 1.0, w, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, nv, -1.0, L->MV, n, c, 1, 1.0, z, 1);
        if (h) for (int i = 0; i < nv; i++) h[i] += c[i];
    }
}

static double mdot(lz *L, const double *w, const double *z)
{
    double s = cblas_ddot(L->n, w, 1, z, 1);
    return s > 0 ? sqrt(s) : 0.0;
}

/* Orthogonalises w against Y and V[:, 0..nv-1]: a full pass, and a second one when the
 * first removed most of w (Daniel-Gragg-Kaufman-Stewart: "twice is enough"). z = M w is
 * recomputed at the end; returns ||w||_M. */
static double orthogonalise(lz *L, double *w, double *z, int nv, double *h)
{
    double before = mdot(L, w, z);
    gs_pass(L, w, z, nv, h);
    double after = mdot(L, w, z);
    if (after < 0.7071 * before) gs_pass(L, w, z, nv, h);
    fem_csc_symv(L->M, w, z);
    return mdot(L, w, z);
}

/* Puts into column j a new direction A r (r random) M-orthogonal to Y and V[:, 0..j-1],
 * of unit M-norm, and M times it into M V. Returns 1 when there is none left (the finite
 * spectrum is exhausted), -1 on a solver error. */
static int fresh_vector(lz *L, int j)
{
    double *w = col(L, j), *z = mcol(L, j), *r = L->w;
    for (int i = 0; i < L->n; i++) r[i] = rnd(L);
    fem_csc_symv(L->M, r, z);
    if (solve(L, z, w)) return -1;
    fem_csc_symv(L->M, w, z);
    double n0 = mdot(L, w, z);
    if (!(n0 > 0)) return 1;
    gs_pass(L, w, z, j, NULL);
    double b = orthogonalise(L, w, z, j, NULL);
    if (!(b > 1e-8 * n0)) return 1;
    cblas_dscal(L->n, 1.0 / b, w, 1);
    cblas_dscal(L->n, 1.0 / b, z, 1);
    return 0;
}

/* Lanczos step j: v_j -> w = A v_j = (K - sigma M)^-1 (M v_j), orthogonalised (first
 * against v_j alone, the three-term part, then fully); T[j][j] and beta[j] set; v_{j+1}
 * and M v_{j+1} stored. Returns 1 when the space is exhausted, -1 on a solver error. */
static int extend(lz *L, int j)
{
    int n = L->n, m = L->m;
    double *w = col(L, j + 1), *z = mcol(L, j + 1);
    if (solve(L, mcol(L, j), w)) return -1;
    fem_csc_symv(L->M, w, z);
    double n0 = mdot(L, w, z);
    double alpha = cblas_ddot(n, col(L, j), 1, z, 1);
    cblas_daxpy(n, -alpha, col(L, j), 1, w, 1);
    cblas_daxpy(n, -alpha, mcol(L, j), 1, z, 1);
    memset(L->h, 0, (size_t)(m + 1) * sizeof *L->h);
    double b = orthogonalise(L, w, z, j + 1, L->h);
    L->T[(size_t)j * m + j] = alpha + L->h[j];
    if (b > 1e-8 * n0 && b > 0) {
        cblas_dscal(n, 1.0 / b, w, 1);
        cblas_dscal(n, 1.0 / b, z, 1);
        L->beta[j] = b;
    } else {                       /* invariant subspace: continue with a fresh direction */
        int rc = fresh_vector(L, j + 1);
        if (rc) return rc;
        L->beta[j] = 0.0;
    }
    if (j + 1 < m) L->T[(size_t)j * m + j + 1] = L->T[(size_t)(j + 1) * m + j] = L->beta[j];
    return 0;
}

/* Ritz pairs of the leading ms x ms block of T, theta descending. */
static int ritz(lz *L, int ms)
{
    int m = L->m;
    double *A = L->S, *ev = L->theta;
    double *tmp = malloc((size_t)ms * ms * sizeof *tmp);
    double *wv = malloc((size_t)ms * sizeof *wv);
    if (!tmp || !wv) { free(tmp); free(wv); return fh_fail(L->err, FH_EXIT_FAILED, "out of memory"); }
    for (int c = 0; c < ms; c++)
        for (int r = 0; r < ms; r++) tmp[(size_t)c * ms + r] = L->T[(size_t)c * m + r];
    int info = LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', ms, tmp, ms, wv);
    if (info != 0) {
        free(tmp); free(wv);
        return fh_fail(L->err, FH_EXIT_FAILED, "LAPACK dsyev failed on the Lanczos matrix (info %d)", info);
    }
    for (int i = 0; i < ms; i++) {         /* reverse: largest theta first */
        ev[i] = wv[ms - 1 - i];
        memcpy(A + (size_t)i * ms, tmp + (size_t)(ms - 1 - i) * ms, (size_t)ms * sizeof *A);
    }
    free(tmp); free(wv);
    return 0;
}

/* X[:, 0..k-1] <- X[:, 0..ms-1] S[:, 0..k-1] for X = V or M V, in blocks of rows. */
static int rotate_basis(lz *L, double *X, int ms, int k)
{
    const int B = 256;
    double *tmp = malloc((size_t)B * k * sizeof *tmp);
    if (!tmp) return fh_fail(L->err, FH_EXIT_FAILED, "out of memory");
    for (int r0 = 0; r0 < L->n; r0 += B) {
        int nb = L->n - r0 < B ? L->n - r0 : B;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, nb, k, ms, 1.0, X + r0, L->n,
                    L->S, ms, 0.0, tmp, nb);
        for (int c = 0; c < k; c++)
            memcpy(X + (size_t)c * L->n + r0, tmp + (size_t)c * nb, (size_t)nb * sizeof *tmp);
    }
    free(tmp);
    return 0;
}

/* Thick restart: keep k Ritz vectors, then the residual vector v_ms as vector k; T becomes
 * diag(theta) bordered by beta s_{ms-1, i} in row and column k. */
static int restart(lz *L, int ms, int k)
{
    int m = L->m;
    double b = L->beta[ms - 1];
    if (rotate_basis(L, L->V, ms, k) || rotate_basis(L, L->MV, ms, k)) return -1;
    memcpy(col(L, k), col(L, ms), (size_t)L->n * sizeof(double));
    memcpy(mcol(L, k), mcol(L, ms), (size_t)L->n * sizeof(double));
    memset(L->T, 0, (size_t)m * m * sizeof *L->T);
    for (int i = 0; i < k; i++) {
        double s = b * L->S[(size_t)i * ms + ms - 1];
        L->T[(size_t)i * m + i] = L->theta[i];
        L->T[(size_t)k * m + i] = L->T[(size_t)i * m + k] = s;
    }
    return 0;
}

static int converged_count(lz *L, int ms, int nwant, double tol)
{
    double b = L->beta[ms - 1];
    int nc = 0;
    for (int i = 0; i < nwant && i < ms; i++) {
        double est = fabs(b * L->S[(size_t)i * ms + ms - 1]);
        if (L->theta[i] > 0 && est <= tol * L->theta[i]) nc++;
    }
    return nc;
}

/* Purified Ritz vectors of the nf best pairs into out (n x nf). */
static int extract(lz *L, int ms, int nf, double *out)
{
    int n = L->n;
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, nf, ms, 1.0, L->V, n, L->S, ms,
                0.0, out, n);
    double b = L->beta[ms - 1];
    for (int i = 0; i < nf; i++) {
        double c = b * L->S[(size_t)i * ms + ms - 1] / L->theta[i];
        if (c != 0.0) cblas_daxpy(n, c, col(L, ms), 1, out + (size_t)i * n, 1);
    }
    return 0;
}

static void lz_free(lz *L)
{
    free(L->V); free(L->MV); free(L->MY); free(L->T); free(L->beta); free(L->theta); free(L->S);
    free(L->h); free(L->hy); free(L->w);
}

static int lz_alloc(lz *L, const fem_lz_in *in, fh_error *err)
{
    memset(L, 0, sizeof *L);
    L->n = in->M->n;
    L->nlock = in->nlock;
    L->M = in->M; L->F = in->F; L->Y = in->Y; L->err = err;
    L->rng = in->seed ? in->seed : 0x9E3779B97F4A7C15ULL;
    int room = L->n - in->nlock;
    int m = 2 * in->nwant + 20;
    if (m > room) m = room;
    L->m = m;
    size_t n = (size_t)L->n;
    L->V = malloc(n * (size_t)(m + 1) * sizeof(double));
    L->MV = malloc(n * (size_t)(m + 1) * sizeof(double));
    L->MY = malloc(n * (size_t)(in->nlock ? in->nlock : 1) * sizeof(double));
    L->T = calloc((size_t)m * m, sizeof(double));
    L->beta = calloc((size_t)m, sizeof(double));
    L->theta = calloc((size_t)m, sizeof(double));
    L->S = calloc((size_t)m * m, sizeof(double));
    L->h = calloc(2 * (size_t)(m + 1), sizeof(double));
    L->hy = calloc((size_t)in->nlock + 1, sizeof(double));
    L->w = malloc(n * sizeof(double));
    if (!L->V || !L->MV || !L->MY || !L->T || !L->beta || !L->theta || !L->S || !L->h || !L->hy || !L->w) {
        lz_free(L);
        return fh_fail(err, FH_EXIT_FAILED, "out of memory for a Lanczos basis of %d vectors of %d "
                       "(%.0f MB, twice: with M V)", m + 1, L->n, (double)n * (m + 1) * 8 / 1e6);
    }
    for (int i = 0; i < in->nlock; i++) fem_csc_symv(L->M, in->Y + (size_t)i * n, L->MY + (size_t)i * n);
    return 0;
}

static int restart_size(int ms, int nwant, int nconv)
{
    int k = nwant + (ms - nwant) / 2;
    if (nconv > nwant) k = nconv;
    if (k > ms - 1) k = ms - 1;
    return k;
}

int fem_lz_run(const fem_lz_in *in, fem_lz_out *out, fh_error *err)
{
    memset(out, 0, sizeof *out);
    if (in->nwant < 1) return 0;
    if (in->M->n - in->nlock < 1) { out->exhausted = 1; return 0; }
    lz L;
    if (lz_alloc(&L, in, err)) return FH_EXIT_FAILED;
    int rc = fresh_vector(&L, 0);
    if (rc) {
        lz_free(&L);
        if (rc < 0) return FH_EXIT_FAILED;
        out->exhausted = 1;            /* no direction with mass left at all */
        return 0;
    }
    int max_restarts = 60 + 4 * in->nwant, k = 0, ms = L.m, restarts = 0, iters = 0;
    fh_progress pr;
    fh_progress_start(&pr, "lanczos", "modes converged", in->nwant, in->quiet);
    for (;;) {
        ms = L.m;
        for (int j = k; j < L.m; j++) {
            rc = extend(&L, j);
            iters++;
            if (rc < 0) { fh_progress_end(&pr); lz_free(&L); return FH_EXIT_FAILED; }
            if (rc == 1) { ms = j + 1; L.beta[j] = 0.0; out->exhausted = 1; break; }
        }
        if (ritz(&L, ms)) { fh_progress_end(&pr); lz_free(&L); return FH_EXIT_FAILED; }
        int nw = in->nwant < ms ? in->nwant : ms;
        int nconv = converged_count(&L, ms, nw, in->tol);
        fh_progress_update(&pr, nconv);
        if (nconv >= nw || out->exhausted || ms < L.m) break;
        if (restarts >= max_restarts) {
            fh_progress_end(&pr); lz_free(&L);
            return fh_fail(err, FH_EXIT_FAILED, "Lanczos did not converge: %d of %d modes after "
                           "%d restarts (%d solves)", nconv, nw, restarts, L.nsolves);
        }
        k = restart_size(ms, nw, nconv);
        if (restart(&L, ms, k)) { fh_progress_end(&pr); lz_free(&L); return FH_EXIT_FAILED; }
        restarts++;
    }
    fh_progress_end(&pr);
    int nf = in->nwant < ms ? in->nwant : ms;
    while (nf > 0 && !(L.theta[nf - 1] > 0)) nf--;  /* only eigenvalues above sigma */
    out->phi = malloc((size_t)L.n * (nf ? nf : 1) * sizeof(double));
    if (!out->phi) { lz_free(&L); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    extract(&L, ms, nf, out->phi);
    out->nfound = nf;
    out->nsolves = L.nsolves;
    out->iterations = iters;
    out->restarts = restarts;
    lz_free(&L);
    return 0;
}
