/* Private to tests and benches: the switches that reach the solver layer's internals, so
 * that a test can hold one path against another (our numeric factorisation against
 * CHOLMOD's, the Lanczos products' own kernels against BLAS at every width). Nothing in
 * the program calls these and no environment variable sets them: what a user may choose is
 * in fem_factor_options and the command-line options (docs/solvers.md). The C kernels
 * beside the SIMD ones are reached through fh_cpu_cap (util/cpu.h).
 *
 * Each setter is process-wide, takes effect for what starts after it, and returns the
 * setting before, to restore with the same call. */
#ifndef FEM_TESTING_H
#define FEM_TESTING_H
#include <cholmod.h>
#include "fem/solvers/fem_solver.h"

/* 1: the LL^T's numeric factorisation is CHOLMOD's supernodal one instead of our
 * multifrontal one (fem_multifrontal.h), the default 0. */
int fem_testing_numeric_cholmod(int on);
/* Our multifrontal LL^T on 1 thread or 2 (the default: the tree's heaviest subtrees dealt to
 * two workers where it splits), and how many F's last one used (0: none of ours). */
int fem_testing_numeric_threads(int n);
int fem_testing_numeric_threads_used(const fem_factor *F);
/* 1: the Lanczos basis products A^T B and W += A C go through the own kernels
 * (fem_lz_kern.h) at every block width, not only up to the width where they beat dgemm. */
int fem_testing_lz_all_widths(int on);
/* CHOLMOD's own factor inside an in-core supernodal LL^T (NULL for any other), to show that
 * while the own solve holds the values packed CHOLMOD's object holds none. */
const cholmod_factor *fem_testing_cholmod_factor(const fem_factor *F);
#endif
