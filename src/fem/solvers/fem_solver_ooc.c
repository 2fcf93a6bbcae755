/* MUMPS' positive definite factorisation, in core or out of core (see fem_solver_ooc.h).
 *
 * The scratch files: MUMPS names them OOC_TMPDIR/OOC_PREFIX... and removes them itself at
 * JOB = -2. They are put in a folder of their own, made with mkdtemp, so that whatever
 * happens the whole folder can go: fem_ooc_free removes it (after MUMPS' own cleanup, for
 * the files a failed factorisation left), and it is registered with fh_cleanup_add, so
 * that SIGINT, SIGTERM and SIGHUP remove it too (util/interrupt.h). SIGKILL cannot be
 * caught: its folder stays, named fehybrid-ooc-XXXXXX, for the user to delete. */
#define _DEFAULT_SOURCE   /* mkdtemp, DT_DIR */
#include "fem/solvers/fem_solver_ooc.h"
#define FEM_MPI_WANT_MUMPS
#include "fem/solvers/fem_mpi.h"
#include "util/interrupt.h"
#include "util/progress.h"
#include <dirent.h>
#include <dmumps_c.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>


struct fem_ooc {
    DMUMPS_STRUC_C id;
    MUMPS_INT *irn, *jcn;
    int n, sym, ooc;
    int slot;                /* the instance's name on other MPI ranks (fem_mpi.h) */
    char dir[256];           /* the scratch folder, "" until made */
    int cleanup_slot;        /* its entry in the interruption handler's table, or -1 */
};

static void call(fem_ooc *o, int job)
{
    o->id.job = job;
    fem_mpi_dmumps(&o->id, &o->slot);
}

int fem_ooc_mumps_ordering(fem_ordering o)
{
    switch (o) {
    case FEM_ORDER_AMD: return 0;
    case FEM_ORDER_METIS: case FEM_ORDER_NESDIS: return 5;
    default: return 7;
    }
}

const char *fem_ooc_ordering_name(int icntl7)
{
    switch (icntl7) {
    case 0: return "AMD";
    case 2: return "AMF";
    case 3: return "SCOTCH";
    case 4: return "PORD";
    case 5: return "METIS";
    case 6: return "QAMD";
    default: return "automatic";
    }
}

/* MUMPS reports large counts negated, in millions. */
static double big_count(MUMPS_INT v) { return v >= 0 ? (double)v : -1e6 * (double)v; }

static fem_ooc *instance(int sym)
{
    fem_ooc *o = calloc(1, sizeof *o);
    if (!o) return NULL;
    o->cleanup_slot = -1;
    o->sym = sym;
    o->id.comm_fortran = (MUMPS_INT)fem_mpi_mumps_comm();
    o->id.par = 1;
    o->id.sym = sym;
    call(o, JOB_INIT);
    o->id.icntl[0] = o->id.icntl[1] = o->id.icntl[2] = -1;   /* no output streams */
    o->id.icntl[3] = 0;
    o->id.icntl[13] = sym == 1 ? 20 : 60;   /* ICNTL(14): % extra workspace (pivoting needs more) */
    o->id.icntl[23] = 1;                    /* ICNTL(24): null pivots detected */
    return o;
}

/* The coordinates of A's entries (1-based), MUMPS' input to the analysis and to each
 * factorisation; freed after a factorisation (the solves do not read them: no iterative
 * refinement, no error analysis), so that they do not sit beside the Lanczos basis. */
static int set_pattern(fem_ooc *o, const fem_csc *A, fh_error *err)
{
    size_t nnz = fem_csc_nnz(A);
    free(o->irn); free(o->jcn);
    o->irn = malloc((nnz ? nnz : 1) * sizeof *o->irn);
    o->jcn = malloc((nnz ? nnz : 1) * sizeof *o->jcn);
    if (!o->irn || !o->jcn) return fh_fail(err, FH_EXIT_FAILED, "out of memory for MUMPS' copy of the matrix pattern");
    for (int j = 0; j < A->n; j++)
        for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++) { o->irn[p] = A->rowind[p] + 1; o->jcn[p] = j + 1; }
    o->n = A->n;
    o->id.n = A->n;
    o->id.nnz = (MUMPS_INT8)nnz;
    o->id.irn = o->irn;
    o->id.jcn = o->jcn;
    return 0;
}

int fem_ooc_analyse(const fem_csc *A, int sym, int ooc, int discard, int icntl7, fem_ooc **out,
                    fem_ooc_estimate *e, fh_error *err)
{
    if (out) *out = NULL;
    fem_ooc *o = instance(sym);
    if (!o) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    o->ooc = ooc;
    o->id.icntl[21] = ooc ? 1 : 0;          /* ICNTL(22): out of core */
    o->id.icntl[30] = discard ? 1 : 0;      /* ICNTL(31): discard the factors */
    o->id.icntl[6] = icntl7;                /* ICNTL(7): ordering */
    int rc = set_pattern(o, A, err);
    if (!rc) {
        o->id.a = A->val;
        double t0 = fh_now();
        call(o, JOB_ANALYSE);
        e->analyse_s = fh_now() - t0;
        int i1 = o->id.infog[0];
        if (i1 == -9 || i1 == -8 || i1 == -13 || i1 == -7)
            rc = fh_fail(err, FH_EXIT_FAILED, "out of memory in MUMPS' analysis (%d equations, nnz = %zu)",
                         A->n, fem_csc_nnz(A));
        else if (i1 < 0)
            rc = fh_fail(err, FH_EXIT_FAILED, "MUMPS' analysis failed (INFOG(1) = %d, INFOG(2) = %d)", i1,
                         o->id.infog[1]);
    }
    if (!rc) {
        e->nnz_l = big_count(o->id.infog[19]);
        e->factor_bytes = 8.0 * big_count(o->id.infog[2]);
        e->flops = o->id.rinfog[0];
        e->incore_bytes = 1e6 * o->id.infog[15];
        e->ooc_bytes = 1e6 * o->id.infog[25];
        e->ordering = o->id.infog[6];
    }
    if (rc || !out) { fem_ooc_free(o); return rc; }
    *out = o;
    return 0;
}

const char *fem_ooc_scratch_base(const char *base)
{
    if (!base || !*base) base = getenv("FEHYBRID_SCRATCH");
    if (!base || !*base) base = getenv("TMPDIR");
    if (!base || !*base) base = "/tmp";
    return base;
}

/* The scratch folder under base (see the header for the default). */
static int make_scratch(fem_ooc *o, const char *base, fh_error *err)
{
    if (o->dir[0]) return 0;
    base = fem_ooc_scratch_base(base);
    char tmpl[sizeof o->dir];
    int len = snprintf(tmpl, sizeof tmpl, "%s/fehybrid-ooc-XXXXXX", base);
    if (len < 0 || (size_t)len >= sizeof o->id.ooc_tmpdir)
        return fh_fail(err, FH_EXIT_BADINPUT, "the scratch folder '%s' is too long a path for MUMPS (at most %zu "
                       "characters)", base, sizeof o->id.ooc_tmpdir - 22);
    if (!mkdtemp(tmpl))
        return fh_fail(err, FH_EXIT_FAILED, "cannot make a scratch folder under '%s' for the out-of-core "
                       "factorisation (--scratch DIR or FEHYBRID_SCRATCH choose another)", base);
    snprintf(o->dir, sizeof o->dir, "%s", tmpl);
    o->cleanup_slot = fh_cleanup_add(o->dir, 1);
    snprintf(o->id.ooc_tmpdir, sizeof o->id.ooc_tmpdir, "%s", o->dir);
    snprintf(o->id.ooc_prefix, sizeof o->id.ooc_prefix, "fh");
    return 0;
}

int fem_ooc_factorise(fem_ooc *o, const fem_csc *A, const char *scratch, double cap_bytes,
                      fem_factor_stats *st, fh_error *err)
{
    if (o->ooc) {
        int rc = make_scratch(o, scratch, err);
        if (rc) return rc;
    }
    if (!o->irn) {
        int rc = set_pattern(o, A, err);
        if (rc) return rc;
    }
    o->id.a = A->val;
    o->id.icntl[22] = cap_bytes > 0 ? (MUMPS_INT)(cap_bytes / 1e6) : 0;   /* ICNTL(23), MB */
    double t0 = fh_now();
    int prev = fem_blas_threads(0);
    call(o, JOB_FACTORISE);
    fem_blas_threads(prev);
    st->factor_s = fh_now() - t0;
    free(o->irn); free(o->jcn);
    o->irn = o->jcn = NULL;
    o->id.irn = o->id.jcn = NULL;
    st->zero_pivot_col = -1;
    st->min_pivot_ratio = INFINITY;
    st->min_pivot_col = -1;
    int i1 = o->id.infog[0], nulls = o->id.infog[27];
    st->negative_pivots = o->id.infog[11];
    if (i1 == -10 || (i1 >= 0 && nulls > 0) || (i1 >= 0 && o->sym == 1 && st->negative_pivots > 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "the matrix is not positive definite (MUMPS: %d null and %d "
                       "negative pivots)", nulls, st->negative_pivots);
    if (i1 == -9 || i1 == -8 || i1 == -13 || i1 == -19)
        return fh_fail(err, FH_EXIT_FAILED, "out of memory in MUMPS' %s factorisation (n = %d, INFOG(1) = %d, "
                       "INFOG(2) = %d)", o->ooc ? "out-of-core" : "in-core", A->n, i1, o->id.infog[1]);
    if (i1 == -90 || i1 == -91 || i1 == -92 || i1 == -93 || i1 == -95)
        return fh_fail(err, FH_EXIT_FAILED, "MUMPS could not write its factor files to '%s' (INFOG(1) = %d): "
                       "the disk is full or not writable", o->dir, i1);
    if (i1 < 0)
        return fh_fail(err, FH_EXIT_FAILED, "MUMPS' factorisation failed (INFOG(1) = %d, INFOG(2) = %d)", i1,
                       o->id.infog[1]);
    st->flops = o->id.rinfog[2];
    st->nnz_factor = big_count(o->id.infog[28]);
    return 0;
}

int fem_ooc_solve(fem_ooc *o, const double *B, double *X, int nrhs, fh_error *err)
{
    if (X != B) memmove(X, B, (size_t)o->n * nrhs * sizeof *X);
    o->id.rhs = X;
    o->id.nrhs = nrhs;
    o->id.lrhs = o->n;
    o->id.icntl[19] = 0;    /* ICNTL(20): dense right-hand sides */
    o->id.icntl[20] = 0;    /* ICNTL(21): the solution in rhs */
    call(o, JOB_SOLVE);
    if (o->id.infog[0] < 0)
        return fh_fail(err, FH_EXIT_FAILED, "MUMPS' %s solve failed (INFOG(1) = %d)",
                       o->ooc ? "out-of-core" : "in-core", o->id.infog[0]);
    return 0;
}

const char *fem_ooc_scratch_dir(const fem_ooc *o) { return o ? o->dir : ""; }

double fem_ooc_scratch_bytes(const fem_ooc *o)
{
    if (!o || !o->dir[0]) return 0;
    DIR *d = opendir(o->dir);
    if (!d) return 0;
    double sum = 0;
    char path[512];
    struct stat sb;
    for (struct dirent *de; (de = readdir(d));) {
        if (de->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "%s/%s", o->dir, de->d_name);
        if (stat(path, &sb) == 0 && S_ISREG(sb.st_mode)) sum += 512.0 * (double)sb.st_blocks;
    }
    closedir(d);
    return sum;
}

/* The folder's files (MUMPS removed its own at JOB_END; this catches a failure's), then it. */
static void remove_scratch(fem_ooc *o)
{
    if (!o->dir[0]) return;
    DIR *d = opendir(o->dir);
    char path[512];
    if (d) {
        for (struct dirent *de; (de = readdir(d));) {
            if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
            snprintf(path, sizeof path, "%s/%s", o->dir, de->d_name);
            unlink(path);
        }
        closedir(d);
    }
    rmdir(o->dir);
    fh_cleanup_forget(o->cleanup_slot);
    o->cleanup_slot = -1;
    o->dir[0] = '\0';
}

void fem_ooc_free(fem_ooc *o)
{
    if (!o) return;
    call(o, JOB_END);
    remove_scratch(o);
    free(o->irn); free(o->jcn);
    free(o);
}
