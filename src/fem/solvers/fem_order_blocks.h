/* Private to fem_solver.c: a METIS order of a matrix's equations from the graph of its
 * blocks of equations (a node's DOFs), for the "best" ordering (see fem_order_blocks.c). */
#ifndef FEM_ORDER_BLOCKS_H
#define FEM_ORDER_BLOCKS_H
#include <cholmod.h>
#include "fem/solvers/fem_sparse.h"

/* perm (A->n entries) <- the order; 0, or -1 when METIS or the memory failed (c->status). */
int fem_order_metis_blocks(const fem_csc *A, cholmod_common *c, int *perm);
#endif
