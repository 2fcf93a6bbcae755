/* Private to the assembly files (fem_assembly.c, fem_loads.c, fem_static.c): one
 * element's matrices on the DOFs it touches. Shells and beams touch six DOFs a node, a
 * point mass the three translations of its node, SPRINGA the translations of its two
 * nodes, SPRING2 one DOF of each of its nodes. Not a public interface. */
#ifndef FEM_ASSEMBLY_INTERNAL_H
#define FEM_ASSEMBLY_INTERNAL_H
#include "fem/fem_model.h"
#include "fem/solvers/fem_sparse.h"

#define FEM_ELMAT_MAX 24

typedef struct fem_elmat {
    int nd;                               /* number of local DOFs */
    int node[FEM_ELMAT_MAX];              /* node index of local DOF a */
    int dof[FEM_ELMAT_MAX];               /* its DOF, 0..5 */
    double K[FEM_ELMAT_MAX * FEM_ELMAT_MAX];  /* nd x nd, row-major */
    double M[FEM_ELMAT_MAX * FEM_ELMAT_MAX];
} fem_elmat;

/* Fills em->nd, node[], dof[] only (no matrices). Returns 0 or an error for an element
 * without a usable section. */
int fem_elmat_dofs(const fem_model *m, int e, fem_elmat *em, fh_error *err);
/* Fills the DOFs and K and/or M (want_K, want_M). Errors name the element. */
int fem_elmat_compute(const fem_model *m, int e, int lumped, int want_K, int want_M,
                      fem_elmat *em, fh_error *err);
/* "line N: element ID" (or "element ID" when the line is unknown), to start a message. */
const char *fem_elmat_where(const fem_model *m, int e, char *buf, int n);

/* Where the element loop adds: K (and M unless NULL) on one pattern, upper triangle. */
typedef struct fem_assembly_target {
    const int *eq_of_dof;   /* 6*nnode: equation of each DOF, -1 if none */
    fem_csc *K, *M;
    int lumped;             /* lumped mass */
} fem_assembly_target;

/* Every element's K (and M) added into t (fem_assembly_elements.c): nthreads threads, 0 for
 * one a core (and one only for a small model). The sums are the serial loop's bit for bit;
 * an error names the first failing element in the model's order. */
int fem_assembly_elements(const fem_model *m, const fem_assembly_target *t, int nthreads, fh_error *err);

/* Applied nodal loads of a step on all 6*nnode DOFs (*CLOAD, GRAV, P), no prescribed
 * displacement effect. f_full is zeroed first. */
int fem_loads_full(const fem_model *m, const fem_step *step, double *f_full, fh_error *err);
#endif
