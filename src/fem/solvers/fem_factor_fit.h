/* Private to src/fem/solvers: the options' defaults (fem_solver.h) and the
 * check, made from the symbolic analysis before the numeric factorisation, that the factor
 * fits in the memory available, so that a model too large fails at once with its sizes
 * (equations, nnz(K), predicted nnz(L) and flops, memory needed and available) instead of
 * with a library's bare out-of-memory status minutes later, or the machine swapping. */
#ifndef FEM_FACTOR_FIT_H
#define FEM_FACTOR_FIT_H
#include <stddef.h>
#include "util/fh_error.h"

/* Bytes available and where that figure came from: given when > 0 ("the options"), else
 * FEHYBRID_MEM_AVAILABLE, else "MemAvailable in /proc/meminfo"; 0 when nothing is known
 * (no check then). */
double fem_mem_available(double given, const char **source);

typedef struct fem_fit_sizes {
    const char *solver;   /* "CHOLMOD LL^T", "MUMPS LDL^T" */
    const char *ordering; /* name of the ordering the analysis used */
    int n;                /* equations */
    double nnz_a;         /* stored entries of the matrix (upper triangle) */
    double nnz_l;         /* predicted entries of the factor */
    double flops;         /* predicted operations of the numeric factorisation */
    double need;          /* predicted bytes of the numeric factorisation (factor + workspace) */
    int ranks;            /* MPI ranks sharing it (1 serial) */
    double held;          /* bytes the caller already holds (K, M, K - sigma M): counted only
                             against a stated budget (FEHYBRID_MEM_AVAILABLE, the options), as
                             MemAvailable, read now, has them taken off already */
    double later;         /* bytes the caller will allocate beside the factor (the Lanczos basis) */
    double budget;        /* the factor's options' mem_available (0: the environment, /proc) */
} fem_fit_sizes;

/* The bytes sz needs in all against the memory available (what it is compared with) and that
 * memory (0: unknown); *fits = 1 when it fits or nothing is known. */
double fem_fit_total(const fem_fit_sizes *sz, double *avail, const char **source, int *fits);
/* 0 when sz fits the memory available (or none is known), else FH_EXIT_FAILED with the
 * message. */
int fem_factor_fit_check(const fem_fit_sizes *sz, fh_error *err);
/* "812 MiB", "5.31 GiB" into buf. */
const char *fem_bytes_text(double b, char *buf, size_t n);
#endif
