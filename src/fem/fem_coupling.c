/* The blocks that couple prescribed (fixed) DOFs to the free equations (fem_coupling.h),
 * assembled element by element as fem_system_reactions does: only elements that touch a
 * prescribed DOF are computed, their entries (free row a, prescribed column b) collected
 * per column as (row, K, M) triplets, then each column is sorted and duplicates summed.
 * Nothing of size n x n; the work arrays are O(6 nnode) and O(entries). */
#include "fem/fem_coupling.h"
#include "fem/fem_assembly_internal.h"
#include <stdlib.h>
#include <string.h>

typedef struct cp_entry { int row; double k, m; } cp_entry;
typedef struct cp_col { cp_entry *e; int n, cap; } cp_col;

static int col_push(cp_col *c, int row, double k, double m)
{
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 64;
        cp_entry *e = realloc(c->e, sizeof *e * (size_t)cap);
        if (!e) return -1;
        c->e = e; c->cap = cap;
    }
    c->e[c->n++] = (cp_entry){ row, k, m };
    return 0;
}

static int cmp_entry(const void *a, const void *b)
{
    int x = ((const cp_entry *)a)->row, y = ((const cp_entry *)b)->row;
    return (x > y) - (x < y);
}

void fem_coupling_free(fem_coupling *c)
{
    if (!c) return;
    free(c->dof); free(c->colptr); free(c->rowind); free(c->kval); free(c->mval);
    free(c->Kpp); free(c->Mpp);
    free(c);
}

/* pidx[g] = index of DOF g among the prescribed ones, or -1; checks each is fixed, active
 * and named once. */
static int prescribed_index(const fem_model *m, const fem_system *s, int np, const int *dof, int *pidx,
                            fh_error *err)
{
    int n6 = 6 * s->nnode;
    for (int g = 0; g < n6; g++) pidx[g] = -1;
    for (int j = 0; j < np; j++) {
        int g = dof[j];
        if (g < 0 || g >= n6)
            return fh_fail(err, FH_EXIT_BADINPUT, "prescribed coordinate %d: DOF %d is outside the model", j, g);
        if (!s->fixed[g] || !s->active[g])
            return fh_fail(err, FH_EXIT_BADINPUT,
                           "prescribed coordinate %d (node %d DOF %d) is %s", j, m->node_id[g / 6], g % 6 + 1,
                           !s->active[g] ? "not on any element" : "not fixed by a boundary condition");
        if (pidx[g] >= 0)
            return fh_fail(err, FH_EXIT_BADINPUT, "node %d DOF %d is prescribed twice", m->node_id[g / 6], g % 6 + 1);
        pidx[g] = j;
    }
    return 0;
}

/* Scatters one element's entries into the per-column lists and the dense pp blocks. */
static int add_element(fem_coupling *c, const fem_system *s, const fem_elmat *em, const int *pidx,
                       cp_col *col)
{
    int nd = em->nd, np = c->np;
    for (int b = 0; b < nd; b++) {
        int jb = pidx[6 * em->node[b] + em->dof[b]];
        if (jb < 0) continue;
        for (int a = 0; a < nd; a++) {
            int g = 6 * em->node[a] + em->dof[a];
            double k = em->K[a * nd + b], m = em->M[a * nd + b];
            if (k == 0.0 && m == 0.0) continue;
            int ja = pidx[g], q = s->eq_of_dof[g];
            if (ja >= 0) {
                c->Kpp[ja + (size_t)np * jb] += k;
                c->Mpp[ja + (size_t)np * jb] += m;
            } else if (q >= 0 && col_push(&col[jb], q, k, m)) {
                return -1;
            }
        }
    }
    return 0;
}

/* Sorts each column, sums duplicates, packs them into the compressed-column arrays. */
static int pack(fem_coupling *c, cp_col *col)
{
    size_t total = 0;
    for (int j = 0; j < c->np; j++) total += (size_t)col[j].n;
    c->rowind = malloc(sizeof(int) * (total ? total : 1));
    c->kval = malloc(sizeof(double) * (total ? total : 1));
    c->mval = malloc(sizeof(double) * (total ? total : 1));
    if (!c->rowind || !c->kval || !c->mval) return -1;
    size_t q = 0;
    c->colptr[0] = 0;
    for (int j = 0; j < c->np; j++) {
        cp_col *cl = &col[j];
        if (cl->n > 1) qsort(cl->e, (size_t)cl->n, sizeof *cl->e, cmp_entry);   /* a column may be empty */
        for (int i = 0; i < cl->n; i++) {
            if (q > (size_t)c->colptr[j] && c->rowind[q - 1] == cl->e[i].row) {
                c->kval[q - 1] += cl->e[i].k;
                c->mval[q - 1] += cl->e[i].m;
                continue;
            }
            c->rowind[q] = cl->e[i].row; c->kval[q] = cl->e[i].k; c->mval[q] = cl->e[i].m;
            q++;
        }
        c->colptr[j + 1] = (int)q;
    }
    return 0;
}

int fem_coupling_new(const fem_model *m, const fem_system *s, int np, const int *dof,
                     const fem_assembly_opts *opts, fem_coupling **out, fh_error *err)
{
    *out = NULL;
    if (np < 0) return fh_fail(err, FH_EXIT_BADINPUT, "negative number of prescribed coordinates");
    int lumped = opts ? opts->lumped_mass : 0, rc = 0;
    fem_coupling *c = calloc(1, sizeof *c);
    int *pidx = malloc(sizeof(int) * (size_t)(6 * s->nnode + 1));
    cp_col *col = calloc((size_t)(np ? np : 1), sizeof *col);
    fem_elmat *em = malloc(sizeof *em);
    if (!c || !pidx || !col || !em) { rc = fh_fail(err, FH_EXIT_FAILED, "out of memory"); goto done; }
    c->neq = s->neq;
    c->np = np;
    c->dof = malloc(sizeof(int) * (size_t)(np ? np : 1));
    c->colptr = calloc((size_t)np + 1, sizeof(int));
    size_t npp = (size_t)np * (size_t)np;
    c->Kpp = calloc(npp ? npp : 1, sizeof(double));
    c->Mpp = calloc(npp ? npp : 1, sizeof(double));
    if (!c->dof || !c->colptr || !c->Kpp || !c->Mpp) { rc = fh_fail(err, FH_EXIT_FAILED, "out of memory"); goto done; }
    if (np) memcpy(c->dof, dof, sizeof(int) * (size_t)np);
    if ((rc = prescribed_index(m, s, np, dof, pidx, err))) goto done;
    for (int e = 0; e < m->nelem && np; e++) {
        if ((rc = fem_elmat_dofs(m, e, em, err))) goto done;
        int any = 0;
        for (int a = 0; a < em->nd && !any; a++) any = pidx[6 * em->node[a] + em->dof[a]] >= 0;
        if (!any) continue;
        if ((rc = fem_elmat_compute(m, e, lumped, 1, 1, em, err))) goto done;
        if (add_element(c, s, em, pidx, col)) { rc = fh_fail(err, FH_EXIT_FAILED, "out of memory"); goto done; }
    }
    if (pack(c, col)) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
done:
    for (int j = 0; j < np && col; j++) free(col[j].e);
    free(col); free(pidx); free(em);
    if (rc) { fem_coupling_free(c); return rc; }
    *out = c;
    return 0;
}

static void col_times(const fem_coupling *c, const double *val, double alpha, const double *x, double *y)
{
    for (int j = 0; j < c->np; j++) {
        double xj = alpha * x[j];
        if (xj == 0.0) continue;
        for (int p = c->colptr[j]; p < c->colptr[j + 1]; p++) y[c->rowind[p]] += val[p] * xj;
    }
}

static void col_dots(const fem_coupling *c, const double *val, double alpha, const double *x, double *y)
{
    for (int j = 0; j < c->np; j++) {
        double s = 0;
        for (int p = c->colptr[j]; p < c->colptr[j + 1]; p++) s += val[p] * x[c->rowind[p]];
        y[j] += alpha * s;
    }
}

void fem_coupling_kfp(const fem_coupling *c, double alpha, const double *x, double *y) { col_times(c, c->kval, alpha, x, y); }
void fem_coupling_mfp(const fem_coupling *c, double alpha, const double *x, double *y) { col_times(c, c->mval, alpha, x, y); }
void fem_coupling_kpf(const fem_coupling *c, double alpha, const double *x, double *y) { col_dots(c, c->kval, alpha, x, y); }
void fem_coupling_mpf(const fem_coupling *c, double alpha, const double *x, double *y) { col_dots(c, c->mval, alpha, x, y); }
