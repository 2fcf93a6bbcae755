/* Solves with a matrix that differs from a factorised one only in a few rows and columns
 * and in equations appended after it, by the factor of the first one.
 *
 * Why: a study builds several FE models on one bridge (the bare bridge, the bridge with the
 * drum, the bridge with the drum and the hung load; src/pipeline/study/shared_system.h). Their
 * stiffness matrices are the bare one with springs added at the trolley's nodes and the
 * hoist's nodes appended: a change of rank ~60 in a matrix of 837,000 equations. One LL^T
 * of the bare K then serves all three (each further LL^T would cost a whole factorisation
 * there, bench/bench_bordered.c times both; this costs one block solve with ~60 right-hand
 * sides and, per solve, a product with an n x 60 block).
 *
 * The algebra. With A0 (n0 x n0) factorised, A (n x n, n = n0 + p, equations 0..n0-1 the
 * same unknowns as A0's) is written
 *     A = [ A0 + E Dp E^T   E G ]      E: the r columns of the identity at the set P of
 *         [ G^T E^T         D   ]      A0's equations where A differs or couples to the
 *                                      new ones; Dp (r x r) the change there, G (r x p), D (p x p).
 * A x = b: with z = Dp E^T x0 + G xN, x0 = u0 - Z z where u0 = A0^-1 b0, Z = A0^-1 E
 * (n0 x r, made once), so with S = E^T Z (r x r) and e = E^T u0:
 *     [ I + Dp S   -G ] [ z  ]   [ Dp e         ]
 *     [ -G^T S      D ] [ xN ] = [ bN - G^T e   ]
 * a dense (r + p) system factorised once (LU with partial pivoting; it is not symmetric),
 * then x0 = u0 - Z z: the general way.
 *
 * The tail way, taken when P is exactly the base factor's last r columns and they form its
 * last dense block (fem_factor_new_last orders them there; fem_factor_tail finds them):
 * eliminating the appended unknowns, A0 + E W E^T with W = Dp - G D^-1 G^T is what remains
 * to solve, and a change confined to the last block of an LL^T changes only that block:
 * L_PP' = chol(L_PP L_PP^T + W). Each solve swaps L_PP' into the base factor's values,
 * solves, and swaps the base's own block back; b0 -= E G D^-1 bN before and
 * xN = D^-1 (bN - G^T E^T x0) after. No Z, nothing per solve beyond the base's own solve.
 *
 * Both are exact in exact arithmetic; their rounding error is measured against dense LAPACK
 * and a direct factorisation of A in tests/test_bordered.c. */
#ifndef FEM_BORDERED_H
#define FEM_BORDERED_H
#include "fem/solvers/fem_solver.h"

/* The most changed rows (r) and appended equations (p) accepted: beyond that a factorisation
 * of its own is the cheaper road, and the caller makes one. */
#define FEM_BORDERED_MAX_RANK 600

typedef struct fem_bordered_cache fem_bordered_cache;

/* A factor of A from base, the factor of A0 (the very matrices factorised: K - sigma M of
 * each, the same sigma; both upper triangle stored, fem_sparse.h). A's first A0->n
 * equations are A0's. Entries of A's leading block that differ from A0's by no more than
 * 1e-14 of the larger diagonal of the two are taken as equal (a model assembled afresh
 * rather than extended sums the same element terms in another order). base is borrowed:
 * it must outlive *out and must not be refactorised meanwhile. Returns FH_EXIT_BADINPUT
 * (err says why; *out NULL) when A is not such an extension (fewer equations, r + p above
 * FEM_BORDERED_MAX_RANK, or a bordered system that is numerically singular), so that the
 * caller can factorise A itself; FH_EXIT_FAILED on a solve's failure or lack of memory.
 * The factor's stats: base's, with factor_s the set-up time and analyse_s 0; its order
 * (fem_factor_order) is base's with the appended equations last. */
int fem_factor_bordered_new(fem_factor *base, const fem_csc *A0, const fem_csc *A, fem_bordered_cache *cache,
                            fem_factor **out, fh_error *err);
/* Z = A0^-1 E made once for the set P: a cache given to fem_factor_bordered_new hands the Z
 * of an earlier call with the same base and the same changed rows to the next (a study's
 * hung and drum models both change the trolley's rows), and keeps the last one made. The
 * factors share it by counted reference: freeing the cache or a factor in any order is
 * safe, and base must outlive them all. NULL: out of memory. */
fem_bordered_cache *fem_bordered_cache_new(void);
void fem_bordered_cache_free(fem_bordered_cache *c);
/* What a factor made by fem_factor_bordered_new is (for reports and tests): 0, or -1 for
 * another factor. */
typedef struct fem_bordered_info {
    int r, p;          /* changed rows of A0, appended equations */
    int z_reused;      /* Z came from the cache (no solves in the set-up) */
    int tail;          /* the changed rows are the base factor's last block: refactorised, no Z */
} fem_bordered_info;
int fem_bordered_get_info(const fem_factor *F, fem_bordered_info *info);
/* The rows of A0's block where A differs from A0 or couples to A's appended equations (as
 * fem_factor_bordered_new finds them): *P (malloc'ed, ascending) and the count, or -1 (a
 * column's rows out of order, or out of memory). */
int fem_bordered_changed_rows(const fem_csc *A0, const fem_csc *A, int **P);
/* The changed rows of a factor fem_factor_bordered_new made (*P, *r, borrowed) and, the
 * general way, its Z = A0^-1 E (A0->n x r, borrowed; NULL the tail way). 0, or -1 for
 * another factor. */
int fem_bordered_get_z(const fem_factor *F, const int **P, int *r, const double **Z);
#endif
