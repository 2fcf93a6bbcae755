/* Modal extraction speed: a simply supported steel plate of S4 shells (2 m x 1.5 m x 10 mm,
 * all edges held in ux, uy, uz) of at least 500,000 DOF, 20 and 100 modes by fehybrid's
 * shift-invert Lanczos, split into factorisation, Lanczos iterations and checks, with the
 * number of solves. Then the same kind of plate (the very .inp text) through CalculiX
 * (`ccx`, *FREQUENCY, 20 modes) on a ladder of sizes, each run with a time limit, up to the
 * largest it finishes within about two minutes (ccx expands every shell into 20-node
 * bricks, so it solves many more unknowns than the shell model has): both times, their
 * ratio, and the largest frequency difference over the 20 modes.
 *
 * First, the block solves the block Lanczos leans on (fem_lanczos.c): on the full bridge mesh
 * (BENCH_MODES_MESH, default meshes/bridge_full.inp; skipped when it is missing), one LL^T of
 * K + c M and the median time of one solve with nrhs = 1, 2, 4, 8, 16 right-hand sides, on
 * 1 and on 2 BLAS threads, with the cost per vector solved; then the Sturm count's two
 * ways at a shift of (2 pi 41.2 Hz)^2 (between the bridge's 10th and 11th modes): MUMPS'
 * LDL^T kept as a factor (fem_factor_new, LDLT) against the count with the factors
 * discarded as they are made (fem_inertia, what the modes use), wall time and the rise of
 * the peak RSS during each (VmHWM, reset before each through /proc/self/clear_refs).
 *
 * Environment: BENCH_MODES_NX (default 340: 341 x 256 nodes, 523,776 DOF before
 * supports), BENCH_MODES_CCX=0 to skip CalculiX, BENCH_MODES_CCX_MAX (seconds, 120),
 * BENCH_MODES_SOLVES_ONLY=1 to run the block-solve part alone, BENCH_MODES_REPS (5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "fem/fem_assembly.h"
#include "fem/reader/fem_inp.h"
#include "fem/eigensolver/fem_modal.h"
#include "fem/solvers/fem_inertia.h"
#include "util/fh_math.h"
#include "util/progress.h"

int openblas_get_num_threads(void);

#define DIR "/tmp/fehybrid_bench_modes"

static int env_int(const char *name, int def)
{
    const char *s = getenv(name);
    return s && *s ? atoi(s) : def;
}

/* The plate .inp, nx x ny S4 (ny = 3/4 nx), SS edges, one *FREQUENCY step of nev modes. */
static int write_plate(const char *path, int nx, int nev)
{
    int ny = nx * 3 / 4, nn = nx + 1;
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "*NODE\n");
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) fprintf(f, "%d, %.9g, %.9g, 0\n", 1 + i + nn * j, 2.0 * i / nx, 1.5 * j / ny);
    fprintf(f, "*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0, e = 1; j < ny; j++)
        for (int i = 0; i < nx; i++, e++) {
            int p = 1 + i + nn * j;
            fprintf(f, "%d, %d, %d, %d, %d\n", e, p, p + 1, p + 1 + nn, p + nn);
        }
    fprintf(f, "*NSET, NSET=EDGE\n");
    int k = 0;
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            if (i && j && i < nx && j < ny) continue;
            fprintf(f, "%d%s", 1 + i + nn * j, ++k % 10 ? ", " : "\n");
        }
    if (k % 10) fprintf(f, "\n");
    fprintf(f, "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n"
               "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n"
               "*BOUNDARY\nEDGE, 1, 3\n*STEP\n*FREQUENCY\n%d\n*END STEP\n", nev);
    return fclose(f);
}

typedef struct ours { int dof, nev; double read_s, assemble_s, factor_s, lanczos_s, check_s, total_s; int nsolves; double f[100]; } ours;

static int run_ours(const char *path, int nev, ours *o, fh_error *err)
{
    memset(o, 0, sizeof *o);
    double t0 = fh_now();
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_modes *md = NULL;
    int rc = fem_inp_read(path, NULL, &m, err);
    o->read_s = fh_now() - t0;
    fem_assembly_opts ao = { .want_mass = 1 };
    double t1 = fh_now();
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, err);
    fem_modes_opts mo = { .nev = nev, .quiet = 1 };
    if (!rc) {
        o->assemble_s = fh_now() - t1;
        t1 = fh_now();
        rc = fem_modal_solve(m, s, &mo, &md, err);
    }
    if (!rc) {
        o->total_s = fh_now() - t1;
        o->dof = md->n; o->nev = md->nev; o->nsolves = md->nsolves;
        o->factor_s = md->factor_s; o->lanczos_s = md->lanczos_s; o->check_s = md->check_s;
        for (int i = 0; i < md->nev && i < 100; i++) o->f[i] = md->freq_hz[i];
    }
    fem_modes_free(md);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median wall time of reps solves of nrhs right-hand sides with F. */
static double time_solve(fem_factor *F, double *B, double *X, int nrhs, int reps, fh_error *err)
{
    double t[16];
    if (reps > 16) reps = 16;
    for (int r = 0; r < reps; r++) {
        double t0 = fh_now();
        if (fem_factor_solve(F, B, X, nrhs, err)) return -1;
        t[r] = fh_now() - t0;
    }
    qsort(t, (size_t)reps, sizeof *t, cmp_double);
    return t[reps / 2];
}

/* The block-solve table on a mesh: one factorisation of K + c M (c = (2 pi 0.1 Hz)^2, the
 * modes' default shift), then nrhs = 1..16 on 1 and 2 BLAS threads. */
static int bench_block_solves(const char *path, int reps)
{
    fh_error err = { 0 };
    fem_model *m = NULL;
    fem_system *s = NULL;
    fem_factor *F = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = fem_inp_read(path, NULL, &m, &err);
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s, &err);
    double c = pow(2 * FH_PI * 0.1, 2);
    if (!rc) rc = fem_factor_new(s->K, s->M, -c, FEM_FACTOR_LLT, &F, NULL, &err);
    int n = s ? s->neq : 0, nthr = openblas_get_num_threads();
    double *B = rc ? NULL : malloc(sizeof(double) * (size_t)n * 16), *X = rc ? NULL : malloc(sizeof(double) * (size_t)n * 16);
    if (!rc && (!B || !X)) rc = fh_fail(&err, FH_EXIT_FAILED, "out of memory");
    if (!rc) {
        const fem_factor_stats *st = fem_factor_get_stats(F);
        printf("bench_modes: block solves on %s: %d equations, nnz(L) %.4g, factorise %.1f s (%d BLAS threads)\n",
               path, n, st->nnz_factor, st->analyse_s + st->factor_s, nthr);
        for (size_t i = 0; i < (size_t)n * 16; i++) B[i] = sin(0.37 * (double)i);
        printf("  %5s %16s %16s %16s %16s\n", "nrhs", "1 thread: solve", "per vector", "2 threads: solve", "per vector");
        static const int nr[5] = { 1, 2, 4, 8, 16 };
        double one[2] = { 0, 0 };
        for (int q = 0; q < 5 && !rc; q++) {
            double t[2];
            for (int th = 0; th < 2 && !rc; th++) {
                fem_blas_solve_threads(th + 1);
                t[th] = time_solve(F, B, X, nr[q], reps, &err);
                if (t[th] < 0) rc = FH_EXIT_FAILED;
                if (q == 0) one[th] = t[th];
            }
            if (!rc)
                printf("  %5d %13.1f ms %10.1f ms %4.2fx %10.1f ms %10.1f ms %4.2fx\n", nr[q], 1e3 * t[0], 1e3 * t[0] / nr[q],
                       t[0] / nr[q] / one[0], 1e3 * t[1], 1e3 * t[1] / nr[q], t[1] / nr[q] / one[1]);
        }
        printf("  (per vector: solve time / nrhs, and that over the 1-RHS solve on the same threads)\n");
        fem_blas_solve_threads(1);
    }
    if (rc) fprintf(stderr, "bench_modes: %s\n", err.msg);
    free(B); free(X);
    fem_factor_free(F);
    fem_system_free(s);
    fem_model_free(m);
    return rc;
}

/* Peak RSS (VmHWM) in MB, and its reset to the current RSS. */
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

/* The two Sturm counts at s on the mesh's K, M (see the top of the file). */
static int bench_sturm(const char *path, double s)
{
    fh_error err = { 0 };
    fem_model *m = NULL;
    fem_system *sy = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = fem_inp_read(path, NULL, &m, &err);
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &sy, &err);
    for (int way = 0; way < 2 && !rc; way++) {
        peak_reset();
        double p0 = peak_mb(), t0 = fh_now();
        int neg = -1;
        fem_factor_stats st;
        if (way == 0) {
            fem_factor *F = NULL;
            rc = fem_factor_new(sy->K, sy->M, s, FEM_FACTOR_LDLT, &F, NULL, &err);
            if (!rc) { st = *fem_factor_get_stats(F); neg = st.negative_pivots; }
            fem_factor_free(F);
        } else {
            rc = fem_inertia(sy->K, sy->M, s, NULL, &neg, &st, &err);
        }
        if (!rc)
            printf("  Sturm count, %-34s %d below %.6g: %6.1f s, nnz(factor) %.4g, peak RSS +%.0f MB\n",
                   way == 0 ? "MUMPS LDL^T kept as a factor:" : "MUMPS, factors discarded (used):", neg, s,
                   fh_now() - t0, st.nnz_factor, peak_mb() - p0);
    }
    if (rc) fprintf(stderr, "bench_modes: %s\n", err.msg);
    fem_system_free(sy);
    fem_model_free(m);
    return rc;
}

/* Runs ccx on DIR/job.inp with a time limit; frequencies from job.dat. */
static int run_ccx(int limit_s, int nev, double *f, double *secs)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cd %s && timeout %d ccx job > ccx.log 2>&1", DIR, limit_s);
    double t0 = fh_now();
    int rc = system(cmd);
    *secs = fh_now() - t0;
    if (rc != 0) return -1;
    FILE *d = fopen(DIR "/job.dat", "r");
    if (!d) return -1;
    char line[512];
    int got = 0, in = 0;
    while (fgets(line, sizeof line, d) && got < nev) {
        if (strstr(line, "E I G E N V A L U E   O U T P U T")) { in = 1; continue; }
        int mode;
        double ev, w, cyc;
        if (in && sscanf(line, "%d %lf %lf %lf", &mode, &ev, &w, &cyc) == 4 && mode == got + 1) f[got++] = cyc;
    }
    fclose(d);
    return got == nev ? 0 : -1;
}

static void print_ours(const char *what, const ours *o)
{
    printf("  %-26s %8d DOF %4d modes: factorise %7.2f s, Lanczos %7.2f s, checks %7.2f s, total %7.2f s, %4d solves"
           " (read %.2f s, assemble %.2f s)\n", what, o->dof, o->nev, o->factor_s, o->lanczos_s, o->check_s,
           o->total_s, o->nsolves, o->read_s, o->assemble_s);
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);   /* figures appear as they come, also into a file */
    int nx = env_int("BENCH_MODES_NX", 340), use_ccx = env_int("BENCH_MODES_CCX", 1);
    int ccx_max = env_int("BENCH_MODES_CCX_MAX", 120);
    mkdir(DIR, 0755);
    const char *mesh = getenv("BENCH_MODES_MESH");
    if (!mesh || !*mesh) mesh = "meshes/bridge_full.inp";
    struct stat sb;
    if (stat(mesh, &sb) == 0) {
        if (bench_block_solves(mesh, env_int("BENCH_MODES_REPS", 5))) return 1;
        if (bench_sturm(mesh, pow(2 * FH_PI * 41.2, 2))) return 1;
    }
    else printf("bench_modes: block solves skipped (%s missing: make meshes)\n", mesh);
    if (env_int("BENCH_MODES_SOLVES_ONLY", 0)) return 0;
    char path[256];
    fh_error err = { 0 };
    ours o;
    printf("bench_modes: SS steel plate 2 x 1.5 m, t = 10 mm, S4 %d x %d\n", nx, nx * 3 / 4);
    snprintf(path, sizeof path, DIR "/plate_%d.inp", nx);
    if (write_plate(path, nx, 20)) { fprintf(stderr, "bench_modes: cannot write %s\n", path); return 1; }
    const int nevs[2] = { 20, 100 };
    for (int q = 0; q < 2; q++) {
        if (run_ours(path, nevs[q], &o, &err)) { fprintf(stderr, "bench_modes: %s\n", err.msg); return 1; }
        char what[64];
        snprintf(what, sizeof what, "fehybrid, %d modes", nevs[q]);
        print_ours(what, &o);
        printf("    f1 %.4f Hz, f%d %.4f Hz\n", o.f[0], o.nev, o.f[o.nev - 1]);
    }
    if (!use_ccx || system("command -v ccx > /dev/null 2>&1") != 0) {
        printf("  CalculiX: skipped (%s)\n", use_ccx ? "ccx not found" : "BENCH_MODES_CCX=0");
        return 0;
    }
    printf("  CalculiX comparison (20 modes, same .inp; ccx expands S4 into 20-node bricks, so the\n"
           "  500k-DOF plate is out of its reach here: the largest size it finishes in ~%d s is used):\n", ccx_max);
    const int ladder[] = { 40, 80, 120, 160, 200, 240 };
    for (int r = 0; r < (int)(sizeof ladder / sizeof *ladder); r++) {
        int n = ladder[r];
        if (write_plate(DIR "/job.inp", n, 20)) return 1;
        double fc[20], tc;
        int rc = run_ccx(ccx_max + 30, 20, fc, &tc);
        if (rc) { printf("    S4 %d x %d: ccx did not finish within %d s (or failed): stop\n", n, n * 3 / 4, ccx_max + 30); break; }
        if (run_ours(DIR "/job.inp", 20, &o, &err)) { fprintf(stderr, "bench_modes: %s\n", err.msg); return 1; }
        double worst = 0;
        int wi = 0;
        for (int i = 0; i < 20; i++) {
            double d = fabs(o.f[i] - fc[i]) / fc[i];
            if (d > worst) { worst = d; wi = i; }
        }
        printf("    S4 %3d x %3d (%7d shell DOF): fehybrid %7.2f s (modes only %6.2f s), ccx %7.2f s, ccx/fehybrid %6.1f;"
               " f1 %.4f vs %.4f Hz, largest difference %.2f %% (mode %d)\n", n, n * 3 / 4, o.dof,
               o.read_s + o.assemble_s + o.total_s, o.total_s, tc, tc / (o.read_s + o.assemble_s + o.total_s),
               o.f[0], fc[0], 100 * worst, wi + 1);
        if (tc > ccx_max / 2.5) break;    /* the next size (about 2.5x the work or more) would not fit */
    }
    return 0;
}
