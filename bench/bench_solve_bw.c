/* One solve against its bandwidth bound, and the Sturm count's settings.
 *
 * Why: a supernodal triangular solve does two flops per factor entry it reads, so it is
 * bound by memory bandwidth: the forward and the back substitution each read the whole
 * factor once (fem_factor_stats.solve_entries doubles, solve_index_bytes of row indices and
 * supernode pointers). The bound of one solve is those bytes, twice, over the machine's
 * bandwidth, and the ratio of the measured solve to it says how much a better solve could
 * still gain. The Lanczos of the modes is mostly such solves (44 block solves of 4 on the
 * girder n = 46), and its Sturm count is one LDL^T of K - s M by MUMPS, so both are here.
 *
 * 1. Bandwidth: STREAM-like copy (c = a), triad (a = b + q c) and read (sum of a) loops over
 *    arrays of BENCH_SOLVE_BW_MB (256) MB each, far beyond the caches, on 1 and 2 threads
 *    (pthreads, each its own slice), best of 7. STREAM's counting: copy 16, triad 24, read 8
 *    bytes per element (write-allocate traffic not counted).
 * 2. For each mesh (BENCH_SOLVE_BW_MESHES, space separated: paths, or girder:N for the
 *    girder deck of `fehybrid mesh girder --n N`, written to DIR; default girder:46 and
 *    meshes/bridge_full.inp when present): one LL^T of K + c M (c = (2 pi 0.1 Hz)^2, as the
 *    modes), then one solve of 1, 4 and 8 right-hand sides (best of BENCH_SOLVE_BW_REPS = 5
 *    after one warm-up) by CHOLMOD on 1 and 2 BLAS threads (fem_blas_solve_threads) and by
 *    fehybrid's own solve (the default, fem_supersolve.h) on 1 and 2 threads, against the bound
 *    at the triad bandwidth of 1 thread and of 2, at the read bandwidth, and at the read
 *    bandwidth over one array as large as one pass of the solve reads. Then the
 *    LL^T's numeric factorisation once more by ours (fem_multifrontal.h) and once by
 *    CHOLMOD's, on the same analysis.
 * 3. The Sturm count at s (BENCH_SOLVE_BW_SHIFT_HZ, else 34.065 Hz on the girder (the modes' own shift for 20 modes) and 41.2 Hz on
 *    the bridge; (2 pi f)^2) with MUMPS' LDL^T, factors discarded, under each setting of
 *    BENCH_SOLVE_BW_STURM (default "tree llt"; none: no counts): tree = fehybrid's count now,
 *    our multifrontal LDL^T on the LL^T's supernodes (fem_multifrontal.h); the others MUMPS':
 *    old =
 *    MUMPS choosing its ordering (ICNTL(7) = 7); amd, metis, amf, qamd, pord,
 *    scotch = that ordering of MUMPS'; llt = PERM_IN from the LL^T's own ordering
 *    (fem_factor_order); camd = PERM_IN from CHOLMOD's AMD of K - s M (its time counted);
 *    -noscale: ICNTL(8) = 0; -ws20: ICNTL(14) = 20; -nocomp: ICNTL(12) = 1; used = what
 *    fem_inertia does now. Each line: analysis and factorisation times, the whole count's
 *    wall time (forming K - s M and any ordering included), the count, the factor's entries
 *    and flops, the peak RSS rise. Every setting must give the same count.
 *
 * BENCH_SOLVE_BW_PROFILE=N: after the factorisation only N CHOLMOD solves of BENCH_SOLVE_BW_NRHS
 * (1..8) right-hand sides, then the next mesh (for `perf record`).
 *
 * Run: build/bench/bench_solve_bw (make bench). The LL^T of the girder n = 46 holds about
 * 2.5 GB; the bench frees it before the Sturm counts. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/solvers/fem_inertia.h"
#include "fem/solvers/fem_multifrontal.h"
#include "fem/solvers/fem_solver.h"
#include "fem/solvers/fem_testing.h"
#include "fem/solvers/fem_solver_mumps.h"
#include "mesh/mesh_girder.h"
#include "util/fh_math.h"
#include "util/progress.h"

#define DIR "/tmp/fehybrid_bench_solve_bw"

static int env_int(const char *name, int def)
{
    const char *s = getenv(name);
    return s && *s ? atoi(s) : def;
}

/* ---- 1. bandwidth ---- */

typedef struct stream_job {
    double *a, *b, *c;
    size_t lo, hi;
    int kind;          /* 0 copy, 1 triad, 2 read */
    double sum;
} stream_job;

#if defined(__x86_64__)
#include <immintrin.h>
/* The read loop in AVX2 registers, four of them: the scalar loop (eight partial sums) was
 * bound by its adds, at well under half the speed of this one on the machines here; a bound
 * from the slower loop made the solve look closer to it than it is. */
__attribute__((target("avx2"))) static double read_avx2(const double *a, size_t lo, size_t hi)
{
    __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
    size_t i = lo;
    for (; i + 16 <= hi; i += 16) {
        s0 = _mm256_add_pd(s0, _mm256_loadu_pd(a + i));
        s1 = _mm256_add_pd(s1, _mm256_loadu_pd(a + i + 4));
        s2 = _mm256_add_pd(s2, _mm256_loadu_pd(a + i + 8));
        s3 = _mm256_add_pd(s3, _mm256_loadu_pd(a + i + 12));
    }
    double t[4], s = 0;
    _mm256_storeu_pd(t, _mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3)));
    for (; i < hi; i++) s += a[i];
    return s + t[0] + t[1] + t[2] + t[3];
}
static int have_avx2(void) { return __builtin_cpu_supports("avx2"); }
#else
static double read_avx2(const double *a, size_t lo, size_t hi) { (void)a; (void)lo; (void)hi; return 0; }
static int have_avx2(void) { return 0; }
#endif

static void *stream_worker(void *arg)
{
    stream_job *j = arg;
    double *a = j->a, *b = j->b, *c = j->c, s = 0;
    if (j->kind == 0) for (size_t i = j->lo; i < j->hi; i++) c[i] = a[i];
    else if (j->kind == 1) for (size_t i = j->lo; i < j->hi; i++) a[i] = b[i] + 3.0 * c[i];
    else if (have_avx2()) s = read_avx2(a, j->lo, j->hi);
    else {   /* eight partial sums: one chain of dependent adds would be bound by their latency */
        double p[8] = { 0 };
        size_t i = j->lo;
        for (; i + 8 <= j->hi; i += 8)
            for (int k = 0; k < 8; k++) p[k] += a[i + k];
        for (; i < j->hi; i++) p[0] += a[i];
        for (int k = 0; k < 8; k++) s += p[k];
    }
    j->sum = s;
    return NULL;
}

/* Bytes per second of one kind of loop on nt threads, best of reps. */
static double stream_bw(double *a, double *b, double *c, size_t n, int nt, int kind, int reps)
{
    static const double bytes[3] = { 16, 24, 8 };
    double best = 0, sink = 0;
    for (int r = 0; r < reps; r++) {
        stream_job j[2];
        pthread_t th[2];
        double t0 = fh_now();
        for (int k = 0; k < nt; k++) {
            j[k] = (stream_job){ a, b, c, n * (size_t)k / (size_t)nt, n * (size_t)(k + 1) / (size_t)nt, kind, 0 };
            if (k > 0) pthread_create(&th[k], NULL, stream_worker, &j[k]);
        }
        stream_worker(&j[0]);
        for (int k = 1; k < nt; k++) pthread_join(th[k], NULL);
        double t = fh_now() - t0;
        for (int k = 0; k < nt; k++) sink += j[k].sum;
        if (bytes[kind] * (double)n / t > best) best = bytes[kind] * (double)n / t;
    }
    if (sink == 42.0) printf(" ");    /* keeps the read loop from being optimised away */
    return best;
}

typedef struct bandwidth { double copy[2], triad[2], read[2]; } bandwidth;

static int measure_bandwidth(bandwidth *bw)
{
    size_t n = (size_t)env_int("BENCH_SOLVE_BW_MB", 256) * 1024 * 1024 / 8;
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *c = malloc(n * sizeof *c);
    if (!a || !b || !c) { free(a); free(b); free(c); return -1; }
    for (size_t i = 0; i < n; i++) { a[i] = 1.0; b[i] = 2.0; c[i] = 0.5; }
    for (int nt = 1; nt <= 2; nt++) {
        bw->copy[nt - 1] = stream_bw(a, b, c, n, nt, 0, 7);
        bw->triad[nt - 1] = stream_bw(a, b, c, n, nt, 1, 7);
        bw->read[nt - 1] = stream_bw(a, b, c, n, nt, 2, 7);
    }
    printf("bench_solve_bw: bandwidth, arrays of %zu MB, best of 7 (GB/s = 1e9 B/s)\n", n * 8 / (1024 * 1024));
    for (int k = 0; k < 2; k++)
        printf("  %d thread%s: copy %6.2f GB/s, triad %6.2f GB/s, read %6.2f GB/s\n", k + 1, k ? "s" : " ",
               bw->copy[k] / 1e9, bw->triad[k] / 1e9, bw->read[k] / 1e9);
    free(a); free(b); free(c);
    return 0;
}

/* ---- 2. solves ---- */

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Best wall time of reps solves; *cpu: the process CPU time of that one (under load, a wall
 * time well above it means the solve waited for a core). */
static double best_solve(fem_factor *F, const double *B, double *X, int nrhs, int reps, double *cpu, fh_error *err)
{
    double best = INFINITY;
    if (fem_factor_solve(F, B, X, nrhs, err)) return -1;    /* warm-up */
    for (int r = 0; r < reps; r++) {
        double t0 = fh_now(), c0 = cpu_now();
        if (fem_factor_solve(F, B, X, nrhs, err)) return -1;
        double t = fh_now() - t0;
        if (t < best) { best = t; *cpu = cpu_now() - c0; }
    }
    return best;
}

/* The read loop's bandwidth on 1 and 2 threads over one array as large as what one pass of
 * the solve reads (best of 5). Why beside the 256 MB arrays: on the virtual machines here
 * the read speed depends on where the memory lies, and over 1.6 GB it was a fifth lower a
 * thread than over 256 MB, so the 256 MB figure is a bound the factor's own bytes could
 * not reach. NULL (and out 0) where the array cannot be had. */
static double *read_bw_at_size(double bytes, double out[2])
{
    size_t n = (size_t)(bytes / 8.0);
    double *a = malloc(sizeof(double) * (n ? n : 1));
    out[0] = out[1] = 0;
    if (!a) return NULL;
    for (size_t i = 0; i < n; i++) a[i] = 1.0;
    for (int nt = 1; nt <= 2; nt++) out[nt - 1] = stream_bw(a, NULL, NULL, n, nt, 2, 5);
    return a;
}

/* The aim's figure: fehybrid's solve of one right-hand side on 2 threads against the read
 * loop over one pass's bytes on 2 threads, one after the other nine times, best of each.
 * Why alternate: the two-thread bandwidth of the machines here can double or halve from
 * one second to the next, so a bound measured a minute before the solve
 * can be either side of the one the solve ran under. */
static int solve_against_read(fem_factor *F, const double *B, double *X, double bytes, double *a, fh_error *err)
{
    size_t n = (size_t)(bytes / 16.0);      /* a's doubles: one pass, half the solve's bytes */
    fem_solve_code prev = fem_factor_set_solve(F, FEM_SOLVE_OWN, 2);
    double best_t = INFINITY, best_bw = 0;
    int rc = fem_factor_solve(F, B, X, 1, err);
    for (int r = 0; r < 9 && !rc; r++) {
        double bw = stream_bw(a, NULL, NULL, n, 2, 2, 1), t0 = fh_now();
        rc = fem_factor_solve(F, B, X, 1, err);
        double t = fh_now() - t0;
        if (bw > best_bw) best_bw = bw;
        if (t < best_t) best_t = t;
    }
    fem_factor_set_solve(F, prev, 0);
    if (!rc)
        printf("  the aim: fehybrid's solve, 2 threads, 1 right-hand side, alternating with the read loop over one"
               " pass's bytes (best of 9 each): %.1f ms against a bound of %.1f ms (%.2f GB/s): %.2fx\n",
               1e3 * best_t, 1e3 * bytes / best_bw, best_bw / 1e9, best_t / (bytes / best_bw));
    return rc ? FH_EXIT_FAILED : 0;
}

static int bench_solves(fem_factor *F, int n, const bandwidth *bw, fh_error *err)
{
    const fem_factor_stats *st = fem_factor_get_stats(F);
    double bytes = 2.0 * (8.0 * st->solve_entries + st->solve_index_bytes), big[2];
    printf("  LL^T: nnz(L) %.4g, %d supernodes, one pass reads %.4g entries + %.3g MB of indices;"
           " a solve reads %.3f GB\n", st->nnz_factor, st->nsuper, st->solve_entries, st->solve_index_bytes / 1e6,
           bytes / 1e9);
    double *big_a = read_bw_at_size(bytes / 2, big);
    if (big_a)
        printf("  read loop over one array of %.2f GB (one pass's bytes): 1 thread %.2f GB/s, 2 threads %.2f GB/s\n",
               bytes / 2e9, big[0] / 1e9, big[1] / 1e9);
    else {
        printf("  no room for one array of %.2f GB (one pass's bytes): the bound at the factor's size below is the"
               " 256 MB read's, and the aim's line is left out\n", bytes / 2e9);
        big[1] = bw->read[1];
    }
    printf("  bound = bytes / bandwidth: triad 1 thread %.1f ms, triad 2 threads %.1f ms, read 2 threads %.1f ms,"
           " read 2 threads at the factor's size %.1f ms\n",
           1e3 * bytes / bw->triad[0], 1e3 * bytes / bw->triad[1], 1e3 * bytes / bw->read[1], 1e3 * bytes / big[1]);
    double *B = malloc(sizeof(double) * (size_t)n * 8), *X = malloc(sizeof(double) * (size_t)n * 8);
    if (!B || !X) { free(B); free(X); free(big_a); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (size_t i = 0; i < (size_t)n * 8; i++) B[i] = sin(0.37 * (double)i);
    int reps = env_int("BENCH_SOLVE_BW_REPS", 5), rc = 0, prev = fem_blas_solve_threads(0);
    int profile = env_int("BENCH_SOLVE_BW_PROFILE", 0);
    if (profile > 0) {          /* for perf: only that many CHOLMOD solves of BENCH_SOLVE_BW_NRHS */
        int nrhs = env_int("BENCH_SOLVE_BW_NRHS", 1);
        fem_solve_code was = fem_factor_set_solve(F, FEM_SOLVE_CHOLMOD, 0);
        double t0 = fh_now();
        for (int r = 0; r < profile && !rc; r++) rc = fem_factor_solve(F, B, X, nrhs > 8 ? 8 : nrhs, err);
        printf("  %d solves of %d: %.1f ms each\n", profile, nrhs, 1e3 * (fh_now() - t0) / profile);
        fem_factor_set_solve(F, was, 0);
        free(B); free(X); free(big_a);
        return rc ? rc : -1;
    }
    printf("  %-26s %4s %10s %10s %9s %18s %18s %16s %16s\n", "solve (threads)", "nrhs", "time", "CPU", "GB/s",
           "/ bound triad 1t", "/ bound triad 2t", "/ bound read 2t", "/ read 2t, size");
    for (int way = 0; way < 4 && !rc; way++) {
        int th = 1 + way % 2;
        fem_solve_code prev_code = fem_factor_set_solve(F, way < 2 ? FEM_SOLVE_CHOLMOD : FEM_SOLVE_OWN, th);
        fem_blas_solve_threads(th);
        for (int nrhs = 1; nrhs <= 8 && !rc; nrhs *= nrhs == 1 ? 4 : 2) {
            double cpu = 0, t = best_solve(F, B, X, nrhs, reps, &cpu, err);
            if (t < 0) { rc = FH_EXIT_FAILED; break; }
            char what[64];
            snprintf(what, sizeof what, "%s (%d)", way < 2 ? "CHOLMOD, BLAS threads" : "fehybrid's, threads", th);
            printf("  %-26s %4d %7.1f ms %7.1f ms %9.2f %17.2fx %17.2fx %15.2fx %15.2fx\n", what, nrhs, 1e3 * t,
                   1e3 * cpu, bytes / t / 1e9, t / (bytes / bw->triad[0]), t / (bytes / bw->triad[1]),
                   t / (bytes / bw->read[1]), t / (bytes / big[1]));
        }
        fem_factor_set_solve(F, prev_code, 0);
    }
    fem_factor_set_solve(F, FEM_SOLVE_OWN, 2);
    fem_blas_solve_threads(prev);
    if (!rc && big_a) rc = solve_against_read(F, B, X, bytes, big_a, err);
    free(B); free(X); free(big_a);
    return rc;
}

/* ---- 3. Sturm counts ---- */

static double peak_mb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    double v = 0;
    while (f && fgets(line, sizeof line, f))
        if (!strncmp(line, "VmHWM:", 6)) v = atof(line + 6) / 1024.0;
    if (f) fclose(f);
    return v;
}

static void peak_reset(void)
{
    FILE *f = fopen("/proc/self/clear_refs", "w");
    if (f) { fputs("5", f); fclose(f); }
}

static const char *const icntl7_names[] = { "amd", NULL, "amf", "scotch", "pord", "metis", "qamd", "auto" };

/* One count under the setting named w (see the top of the file); llt: the LL^T's order. */
static int sturm_one(const fem_system *sy, double s, const char *w, const int *llt, const fem_mf_tree *tree, int *neg,
                     fh_error *err)
{
    fem_mumps_inertia_opts o = { .order = NULL, .icntl7 = FEM_MUMPS_KEEP, .icntl8 = FEM_MUMPS_KEEP,
                                 .icntl12 = FEM_MUMPS_KEEP, .icntl14 = FEM_MUMPS_KEEP };
    int camd = 0, used = !strcmp(w, "used"), old = !strcmp(w, "old"), own = !strcmp(w, "tree");
    char base[32];
    snprintf(base, sizeof base, "%s", w);
    char *dash = strchr(base, '-');
    if (dash) *dash = 0;
    if (strstr(w, "-noscale")) o.icntl8 = 0;
    if (strstr(w, "-ws20")) o.icntl14 = 20;
    if (strstr(w, "-nocomp")) o.icntl12 = 1;
    if (!strcmp(base, "llt")) { if (!llt) return fh_fail(err, FH_EXIT_FAILED, "no LL^T order"); o.order = llt; }
    else if (!strcmp(base, "camd")) camd = 1;
    else if (!used && !old && !own) {
        int k = 0;
        while (k < 8 && !(icntl7_names[k] && !strcmp(icntl7_names[k], base))) k++;
        if (k == 8) return fh_fail(err, FH_EXIT_FAILED, "unknown Sturm setting %s", w);
        o.icntl7 = k;
    }
    peak_reset();
    double p0 = peak_mb(), t0 = fh_now(), order_s = 0;
    fem_factor_stats st;
    memset(&st, 0, sizeof st);
    int rc;
    if (own) rc = tree ? fem_inertia_tree(sy->K, sy->M, s, NULL, tree, NULL, neg, &st, err) : fh_fail(err, FH_EXIT_FAILED, "no tree");
    else if (used) rc = fem_inertia(sy->K, sy->M, s, NULL, neg, &st, err);
    else if (old) {
        fem_csc *A = fem_csc_add(sy->K, -s, sy->M);
        rc = A ? fem_mumps_inertia(A, neg, &st, err) : fh_fail(err, FH_EXIT_FAILED, "out of memory");
        fem_csc_free(A);
    } else {
        fem_csc *A = fem_csc_add(sy->K, -s, sy->M);
        int *ord = camd ? malloc(sizeof(int) * (size_t)sy->neq) : NULL;
        rc = A && (!camd || ord) ? 0 : fh_fail(err, FH_EXIT_FAILED, "out of memory");
        double t1 = fh_now();
        if (!rc && camd) { rc = fem_pattern_order(A, FEM_ORDER_AMD, ord, err); o.order = ord; }
        order_s = fh_now() - t1;
        if (!rc) rc = fem_mumps_inertia_with(A, &o, neg, &st, err);
        fem_csc_free(A);
        free(ord);
    }
    if (rc) return rc;
    printf("  %-20s %8d %9.2f s %9.2f s %9.2f s %9.2f s %12.4g %9.1f %8.0f\n", w, *neg, order_s, st.analyse_s,
           st.factor_s, fh_now() - t0, st.nnz_factor, st.flops / 1e9, peak_mb() - p0);
    return 0;
}

static int bench_sturm(const fem_system *sy, double s, const int *llt, const fem_mf_tree *tree, fh_error *err)
{
    const char *list = getenv("BENCH_SOLVE_BW_STURM");
    if (!list || !*list) list = "tree llt";
    if (!strcmp(list, "none")) return 0;
    printf("  Sturm count at s = %.6g (tree: our multifrontal LDL^T on the LL^T's supernodes; else MUMPS' LDL^T;\n"
           "  factors discarded)\n", s);
    printf("  %-20s %8s %11s %11s %11s %11s %12s %9s %8s\n", "setting", "count", "order", "analysis", "factor",
           "whole", "nnz(factor)", "GFLOP", "+RSS MB");
    char buf[512];
    snprintf(buf, sizeof buf, "%s", list);
    int first = -1, rc = 0;
    for (char *w = strtok(buf, " "); w && !rc; w = strtok(NULL, " ")) {
        int neg = -1;
        rc = sturm_one(sy, s, w, llt, tree, &neg, err);
        if (!rc && first < 0) first = neg;
        else if (!rc && neg != first) rc = fh_fail(err, FH_EXIT_FAILED, "setting %s counts %d, the first %d", w, neg, first);
    }
    return rc;
}

/* The LL^T's numeric factorisation again, ours against CHOLMOD's on the same analysis
 * (a refactorisation at the same shift, fem_testing_numeric_cholmod for CHOLMOD's). */
static int bench_numeric(fem_factor *F, const fem_system *sy, double c, fh_error *err)
{
    double t[2];
    const char *method[2];
    for (int k = 0; k < 2; k++) {
        if (k == 1) fem_testing_numeric_cholmod(1);
        int rc = fem_factor_refactor(F, sy->K, sy->M, -c, NULL, err);
        if (k == 1) fem_testing_numeric_cholmod(0);
        if (rc) return rc;
        t[k] = fem_factor_get_stats(F)->factor_s;
        method[k] = fem_factor_get_method(F)->method;
    }
    printf("  LL^T numeric factorisation, the same analysis: %s %.2f s, %s %.2f s (%.2fx)\n", method[0], t[0],
           method[1], t[1], t[1] / t[0]);
    return fem_factor_refactor(F, sy->K, sy->M, -c, NULL, err);   /* ours again, for what follows */
}

/* ---- per mesh ---- */

static int mesh_path(const char *token, char *path, size_t size, fh_error *err)
{
    if (strncmp(token, "girder:", 7)) { snprintf(path, size, "%s", token); return 0; }
    mesh_girder_params p;
    mesh_girder_defaults(&p);
    p.n = atoi(token + 7);
    snprintf(path, size, DIR "/girder_%d.inp", p.n);
    struct stat sb;
    if (stat(path, &sb) == 0) return 0;
    int rc = mesh_girder_check(&p, err);
    return rc ? rc : mesh_girder_write_file(&p, path, err);
}

static int one_mesh(const char *token, const bandwidth *bw)
{
    fh_error err = { 0 };
    char path[512];
    fem_model *m = NULL;
    fem_system *sy = NULL;
    fem_factor *F = NULL;
    int *llt = NULL;
    fem_mf_tree *tree = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = mesh_path(token, path, sizeof path, &err);
    if (!rc) rc = fem_inp_read(path, NULL, &m, &err);
    if (!rc) rc = fem_system_new(m, m->nstep ? &m->step[0] : NULL, &ao, &sy, &err);
    double c = pow(2 * FH_PI * 0.1, 2);
    double t0 = fh_now();
    if (!rc) rc = fem_factor_new(sy->K, sy->M, -c, FEM_FACTOR_LLT, &F, NULL, &err);
    if (!rc) {
        const fem_factor_stats *st = fem_factor_get_stats(F);
        printf("bench_solve_bw: %s: %d equations, nnz(K + c M) %zu; LL^T analyse %.1f s + factorise %.1f s (wall %.1f s)\n",
               path, sy->neq, fem_csc_nnz(sy->K), st->analyse_s, st->factor_s, fh_now() - t0);
        rc = bench_solves(F, sy->neq, bw, &err);
        if (rc < 0) { fem_factor_free(F); fem_system_free(sy); fem_model_free(m); return 0; }   /* profiled */
    }
    if (!rc) rc = bench_numeric(F, sy, c, &err);
    if (!rc) {
        llt = malloc(sizeof(int) * (size_t)sy->neq);
        if (llt && fem_factor_order(F, llt)) { free(llt); llt = NULL; }
        tree = fem_factor_tree(F);
    }
    fem_factor_free(F);
    double fhz = getenv("BENCH_SOLVE_BW_SHIFT_HZ") ? atof(getenv("BENCH_SOLVE_BW_SHIFT_HZ"))
                                                  : strstr(token, "girder") ? 34.065 : 41.2;
    if (!rc) rc = bench_sturm(sy, pow(2 * FH_PI * fhz, 2), llt, tree, &err);
    if (rc) fprintf(stderr, "bench_solve_bw: %s: %s\n", token, err.msg);
    free(llt);
    fem_mf_tree_free(tree);
    fem_system_free(sy);
    fem_model_free(m);
    return rc;
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    mkdir(DIR, 0755);
    bandwidth bw;
    if (measure_bandwidth(&bw)) { fprintf(stderr, "bench_solve_bw: out of memory for the bandwidth arrays\n"); return 1; }
    const char *list = getenv("BENCH_SOLVE_BW_MESHES");
    struct stat sb;
    char buf[1024];
    if (list && *list) snprintf(buf, sizeof buf, "%s", list);
    else snprintf(buf, sizeof buf, "girder:46%s", stat("meshes/bridge_full.inp", &sb) == 0 ? " meshes/bridge_full.inp" : "");
    for (char *save = NULL, *w = strtok_r(buf, " ", &save); w; w = strtok_r(NULL, " ", &save))
        if (one_mesh(w, &bw)) return 1;
    return 0;
}
