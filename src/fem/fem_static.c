/* The static driver (fem_static.h): for each *STATIC step, the system of its boundary
 * conditions (reused when an earlier step fixed the same DOFs), one Cholesky
 * factorisation, the solve, reactions, resultants and shell stresses. The mechanism
 * check lives here so that every caller gets a message naming a node and DOF. Also
 * fem_system_extend: the system of a model with nodes and elements appended to one already
 * assembled, without assembling the old elements again (fem_static.h says when). */
#include "fem/fem_static.h"
#include "fem/fem_assembly.h"
#include "fem/fem_assembly_internal.h"
#include "fem/elements/fem_element.h"
#include "fem/solvers/fem_solver.h"
#include "util/progress.h"
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fem_static_resultant(const fem_model *m, const double *v, double out[6])
{
    memset(out, 0, 6 * sizeof(double));
    for (int i = 0; i < m->nnode; i++) {
        const double *x = &m->xyz[3 * i], *f = &v[6 * i];
        for (int k = 0; k < 3; k++) out[k] += f[k];
        out[3] += x[1] * f[2] - x[2] * f[1] + f[3];
        out[4] += x[2] * f[0] - x[0] * f[2] + f[4];
        out[5] += x[0] * f[1] - x[1] * f[0] + f[5];
    }
}

void fem_static_run_free(fem_static_run *run)
{
    if (!run) return;
    for (int i = 0; i < run->nresult; i++) {
        free(run->res[i].u); free(run->res[i].r);
        free(run->res[i].vm_top); free(run->res[i].vm_bottom);
    }
    free(run->res);
    free(run);
}

static int mechanism(const fem_model *m, const fem_system *s, int col, fh_error *err)
{
    char name[96];
    return fh_fail(err, FH_EXIT_BADINPUT,
                   "the structure is not fully supported: %s is free to move (a mechanism)",
                   fem_system_dof_name(m, s, col, name, sizeof name));
}

/* Factorises K, turning a breakdown or a vanishing pivot into a named DOF. */
int fem_static_factorise(const fem_model *m, const fem_system *s, const fem_factor_options *o, fem_factor **F,
                         fh_error *err)
{
    return fem_static_factorise_last(m, s, NULL, 0, o, F, err);
}

int fem_static_factorise_last(const fem_model *m, const fem_system *s, const int *last, int nlast,
                              const fem_factor_options *o, fem_factor **F, fh_error *err)
{
    int bad = -1;
    /* A free DOF with nothing on its diagonal (only mass, or a zero spring) is named at once. */
    for (int j = 0; j < s->neq; j++) {
        long p = fem_csc_find(s->K, j, j);
        if (p < 0 || !(s->K->val[p] > 0)) return mechanism(m, s, j, err);
    }
    fh_error ferr = { 0, "" };
    int rc = fem_factor_new_last(s->K, NULL, 0.0, last, nlast, o, F, &bad, &ferr);
    if (rc) {
        if (bad >= 0) return mechanism(m, s, bad, err);
        if (err) *err = ferr;
        return rc;
    }
    int col = fem_factor_mechanism_col(*F);
    if (col >= 0) {
        rc = mechanism(m, s, col, err);
        fem_factor_free(*F);
        *F = NULL;
        return rc;
    }
    return 0;
}

static void shell_stresses(const fem_model *m, fem_static_result *r)
{
    for (int e = 0; e < m->nelem; e++) {
        const fem_element *el = &m->elem[e];
        r->vm_top[e] = r->vm_bottom[e] = 0.0;
        if (el->type != FEM_EL_S4 && el->type != FEM_EL_S3) continue;
        const fem_section *s = &m->sec[el->section];
        const fem_material *mat = &m->mat[s->material];
        fem_shell_props p = { mat->E, mat->nu, mat->rho, s->thickness };
        double x[4][3], ue[24], top = 0, bot = 0;
        for (int a = 0; a < el->nn; a++) {
            for (int k = 0; k < 3; k++) x[a][k] = m->xyz[3 * el->node[a] + k];
            for (int d = 0; d < 6; d++) ue[6 * a + d] = r->u[6 * el->node[a] + d];
        }
        int rc = el->type == FEM_EL_S4 ? fem_s4_von_mises((const double (*)[3])x, &p, ue, &top, &bot, NULL)
                                       : fem_s3_von_mises_axes((const double (*)[3])x, fem_model_s3_edge_axes(m, e), &p,
                                                               ue, &top, &bot, NULL);
        if (!rc && isfinite(top) && isfinite(bot)) { r->vm_top[e] = top; r->vm_bottom[e] = bot; }
    }
}

static int solve_step(const fem_model *m, const fem_system *s, fem_factor *F, const fem_step *st,
                      fem_static_result *r, fh_error *err)
{
    int n6 = 6 * m->nnode, rc;
    double *f = malloc(sizeof(double) * (size_t)(s->neq ? s->neq : 1));
    double *full = malloc(sizeof(double) * (size_t)(n6 ? n6 : 1));
    r->u = calloc((size_t)(n6 ? n6 : 1), sizeof(double));
    r->r = calloc((size_t)(n6 ? n6 : 1), sizeof(double));
    r->vm_top = calloc((size_t)(m->nelem ? m->nelem : 1), sizeof(double));
    r->vm_bottom = calloc((size_t)(m->nelem ? m->nelem : 1), sizeof(double));
    if (!f || !full || !r->u || !r->r || !r->vm_top || !r->vm_bottom) {
        rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
        goto done;
    }
    if ((rc = fem_system_load(m, s, st, f, err))) goto done;
    double t0 = fh_now();
    if (s->neq > 0 && (rc = fem_factor_solve(F, f, f, 1, err))) goto done;
    r->solve_s = fh_now() - t0;
    for (int q = 0; q < s->neq; q++)
        if (!isfinite(f[q])) {
            char name[96];
            rc = fh_fail(err, FH_EXIT_FAILED, "the solution is not finite at %s",
                         fem_system_dof_name(m, s, q, name, sizeof name));
            goto done;
        }
    fem_system_expand(s, f, r->u);
    if ((rc = fem_system_reactions(m, s, st, r->u, r->r, err))) goto done;
    if ((rc = fem_loads_full(m, st, full, err))) goto done;
    fem_static_resultant(m, r->r, r->reaction_sum);
    fem_static_resultant(m, full, r->applied_sum);
    r->max_u = 0; r->max_u_node = -1;
    for (int i = 0; i < m->nnode; i++) {
        const double *u = &r->u[6 * i];
        double a = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        if (a > r->max_u || r->max_u_node < 0) { r->max_u = a; r->max_u_node = i; }
    }
    shell_stresses(m, r);
    r->neq = s->neq;
done:
    free(f); free(full);
    return rc;
}

static int same_fixed(const fem_model *m, const fem_system *s, const fem_step *st, double *presc)
{
    int n6 = 6 * m->nnode, same = 1;
    unsigned char *fx = calloc((size_t)(n6 ? n6 : 1), 1);
    if (!fx) return 0;
    memset(presc, 0, sizeof(double) * (size_t)n6);
    for (int pass = 0; pass < 2; pass++) {
        const fem_bc *bc = pass ? st->bc : m->bc;
        int nbc = pass ? st->nbc : m->nbc;
        for (int i = 0; i < nbc; i++) {
            if (bc[i].node < 0 || bc[i].node >= m->nnode) continue;
            for (int d = bc[i].dof_first; d <= bc[i].dof_last; d++)
                if (d >= 1 && d <= 6) {
                    fx[6 * bc[i].node + d - 1] = 1;
                    presc[6 * bc[i].node + d - 1] = bc[i].value;
                }
        }
    }
    for (int g = 0; g < n6 && same; g++) if (fx[g] != s->fixed[g]) same = 0;
    free(fx);
    return same;
}

int fem_static_solve(const fem_model *m, const fem_factor_options *fo, fem_static_run **out, fh_error *err)
{
    *out = NULL;
    int nstatic = 0, rc = 0;
    for (int i = 0; i < m->nstep; i++) nstatic += m->step[i].type == FEM_STEP_STATIC;
    if (!nstatic) return fh_fail(err, FH_EXIT_BADINPUT, "the model has no *STATIC step");
    fem_static_run *run = calloc(1, sizeof *run);
    double *presc = malloc(sizeof(double) * (size_t)(6 * m->nnode + 1));
    if (!run || !presc || !(run->res = calloc((size_t)nstatic, sizeof *run->res))) {
        free(run); free(presc);
        return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    }
    fem_system *s = NULL;
    fem_factor *F = NULL;
    fem_assembly_opts opts = { 0, 0, 1, 0 };   /* each system is factorised next */
    for (int i = 0; i < m->nstep && !rc; i++) {
        const fem_step *st = &m->step[i];
        if (st->type != FEM_STEP_STATIC) continue;
        fem_static_result *r = &run->res[run->nresult++];
        r->step = i;
        if (s && same_fixed(m, s, st, presc)) {
            memcpy(s->prescribed, presc, sizeof(double) * (size_t)(6 * m->nnode));
            r->reused_factor = 1;
        } else {
            fem_factor_free(F); F = NULL;
            fem_system_free(s); s = NULL;
            if ((rc = fem_system_new(m, st, &opts, &s, err))) break;
            r->assemble_s = s->assemble_s;
            if (s->neq > 0 && (rc = fem_static_factorise(m, s, fo, &F, err))) break;
        }
        if (F) {
            const fem_factor_stats *fs = fem_factor_get_stats(F);
            if (!r->reused_factor) { r->analyse_s = fs->analyse_s; r->factor_s = fs->factor_s; }
            r->nnz_factor = fs->nnz_factor;
            r->flops = fs->flops;
        }
        rc = solve_step(m, s, F, st, r, err);   /* its messages name the step's line */
    }
    fem_factor_free(F);
    fem_system_free(s);
    free(presc);
    if (rc) { fem_static_run_free(run); return rc; }
    *out = run;
    return 0;
}

/* ---- extending an assembled system (fem_system_extend) ---- */

/* Equations of the extension: the base's, then the new nodes' in node order (their DOFs held
 * by the boundary conditions after the base's nbc0 get none). *ok = 0 when a new element
 * makes a base DOF active (the base's numbers would shift). */
static int extend_numbers(const fem_system *b, int nelem0, int nbc0, const fem_model *m, fem_system *s, int *ok,
                          fh_error *err)
{
    size_t n6 = 6 * (size_t)m->nnode, b6 = 6 * (size_t)b->nnode;
    s->nnode = m->nnode;
    s->eq_of_dof = malloc(sizeof(int) * (n6 + 1));
    s->active = calloc(n6 + 1, 1);
    s->fixed = calloc(n6 + 1, 1);
    s->prescribed = calloc(n6 + 1, sizeof(double));
    if (!s->eq_of_dof || !s->active || !s->fixed || !s->prescribed) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    memcpy(s->active, b->active, b6);
    memcpy(s->fixed, b->fixed, b6);
    memcpy(s->prescribed, b->prescribed, b6 * sizeof(double));
    memcpy(s->eq_of_dof, b->eq_of_dof, b6 * sizeof(int));
    fem_elmat em;
    for (int e = nelem0; e < m->nelem; e++) {
        int rc = fem_elmat_dofs(m, e, &em, err);
        if (rc) return rc;
        for (int a = 0; a < em.nd; a++) {
            size_t g = 6 * (size_t)em.node[a] + (size_t)em.dof[a];
            if (g < b6 && !b->active[g]) { *ok = 0; return 0; }
            s->active[g] = 1;
        }
    }
    for (int i = nbc0; i < m->nbc; i++)   /* the new nodes' supports (a ground node of springs) */
        for (int d = m->bc[i].dof_first; d <= m->bc[i].dof_last; d++) {
            if (d < 1 || d > 6 || m->bc[i].node < 0 || m->bc[i].node >= m->nnode) continue;
            s->fixed[6 * (size_t)m->bc[i].node + d - 1] = 1;
            s->prescribed[6 * (size_t)m->bc[i].node + d - 1] = m->bc[i].value;
        }
    int neq = b->neq;
    for (size_t g = b6; g < n6; g++) s->eq_of_dof[g] = s->active[g] && !s->fixed[g] ? neq++ : -1;
    s->neq = neq;
    s->dof_of_eq = malloc(sizeof(int) * (size_t)(neq + 1));
    if (!s->dof_of_eq) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    memcpy(s->dof_of_eq, b->dof_of_eq, sizeof(int) * (size_t)b->neq);
    for (size_t g = b6; g < n6; g++) if (s->eq_of_dof[g] >= 0) s->dof_of_eq[s->eq_of_dof[g]] = (int)g;
    *ok = 1;
    return 0;
}

static int node_eqs(const fem_system *s, int i, int *first)
{
    int n = 0;
    *first = -1;
    for (int d = 0; d < 6; d++) {
        int q = s->eq_of_dof[6 * i + d];
        if (q < 0) continue;
        if (*first < 0) *first = q;
        n++;
    }
    return n;
}

static int cmp_node(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* The neighbours i < j (with equations) of new node j through the new elements, sorted. */
static int new_neighbours(const fem_model *m, const fem_system *s, int nelem0, int j, int *mark, int *lst)
{
    int cnt = 0, f;
    for (int e = nelem0; e < m->nelem; e++) {
        const fem_element *E = &m->elem[e];
        int has = 0;
        for (int a = 0; a < E->nn; a++) has |= E->node[a] == j;
        if (!has) continue;
        for (int a = 0; a < E->nn; a++) {
            int i = E->node[a];
            if (i >= j || mark[i] == j || node_eqs(s, i, &f) == 0) continue;
            mark[i] = j;
            lst[cnt++] = i;
        }
    }
    qsort(lst, (size_t)cnt, sizeof(int), cmp_node);
    return cnt;
}

/* An n x n matrix for nnz entries with its first nnz0 columns' worth (colptr up to n0, rowind
 * and val up to nnz0) from A: A's own arrays grown in place when take (A is emptied), else
 * copies (always for a pattern A shares with another matrix); the values past nnz0 zeroed
 * (the caller writes the pattern past n0). */
static fem_csc *csc_grow(fem_csc *A, int take, int n, int n0, size_t nnz)
{
    size_t nnz0 = fem_csc_nnz(A);
    fem_csc *B = calloc(1, sizeof *B);
    if (!B) return NULL;
    B->n = n;
    if (take && !A->pattern_refs) {
        B->colptr = realloc(A->colptr, sizeof(int) * ((size_t)n + 1));
        if (B->colptr) A->colptr = NULL;
        B->rowind = realloc(A->rowind, sizeof(int) * (nnz + 1));
        if (B->rowind) A->rowind = NULL;
        B->val = realloc(A->val, sizeof(double) * (nnz + 1));
        if (B->val) A->val = NULL;
    } else {
        B->colptr = malloc(sizeof(int) * ((size_t)n + 1));
        B->rowind = malloc(sizeof(int) * (nnz + 1));
        B->val = malloc(sizeof(double) * (nnz + 1));
        if (B->colptr) memcpy(B->colptr, A->colptr, sizeof(int) * ((size_t)n0 + 1));
        if (B->rowind) memcpy(B->rowind, A->rowind, sizeof(int) * nnz0);
        if (B->val) memcpy(B->val, A->val, sizeof(double) * nnz0);
    }
    if (!B->colptr || !B->rowind || !B->val) { fem_csc_free(B); return NULL; }
    memset(B->val + nnz0, 0, sizeof(double) * (nnz - nnz0));
    return B;
}

/* The grown M: on the grown K's pattern (shared, as fem_system_new makes it), the base's
 * values first (its columns come first in K's), zeros after. */
static fem_csc *share_grown(const fem_csc *M0, fem_csc *K)
{
    fem_csc *M = fem_csc_new_sharing(K);
    if (M) memcpy(M->val, M0->val, sizeof(double) * fem_csc_nnz(M0));
    return M;
}

/* K's pattern: the base's columns, then each new node's as build_pattern makes them (the
 * neighbours' equations, then the node's own up to the column), the base's values kept. */
static int extend_pattern(fem_system *b, int take, int nelem0, const fem_model *m, fem_system *s, fh_error *err)
{
    int nn = m->nnode, *mark = malloc(sizeof(int) * (size_t)(nn + 1)), *lst = malloc(sizeof(int) * (size_t)(nn + 1));
    if (!mark || !lst) { free(mark); free(lst); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (int i = 0; i < nn; i++) mark[i] = -1;
    size_t nnz0 = fem_csc_nnz(b->K), nnz = nnz0;
    for (int pass = 0; pass < 2; pass++) {
        size_t pos = nnz0;
        for (int j = b->nnode; j < nn; j++) {
            int fj, nj = node_eqs(s, j, &fj);
            if (nj == 0) continue;
            int cnt = new_neighbours(m, s, nelem0, j, mark, lst);
            for (int k = 0; k < nj; k++) {
                for (int q = 0; q < cnt; q++) {
                    int fi, ni = node_eqs(s, lst[q], &fi);
                    for (int r = 0; r < ni; r++) { if (pass) s->K->rowind[pos] = fi + r; pos++; }
                }
                for (int r = 0; r <= k; r++) { if (pass) s->K->rowind[pos] = fj + r; pos++; }
                if (pass) s->K->colptr[fj + k + 1] = (int)pos;
            }
        }
        if (pass) break;
        nnz = pos;
        if (nnz > (size_t)INT_MAX) { free(mark); free(lst); return fh_fail(err, FH_EXIT_FAILED, "the model is too large"); }
        s->K = csc_grow(b->K, take, s->neq, b->neq, nnz);
        if (!s->K) { free(mark); free(lst); return fh_fail(err, FH_EXIT_FAILED, "out of memory for %zu entries", nnz); }
        for (int i = 0; i < nn; i++) mark[i] = -1;
    }
    free(mark); free(lst);
    return 0;
}

/* The new elements' K and M added in element order (fem_system_new's scatter). */
static int extend_values(int nelem0, const fem_model *m, const fem_assembly_opts *ao, fem_system *s, fh_error *err)
{
    fem_elmat *em = malloc(sizeof *em);
    if (!em) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int rc = 0;
    for (int e = nelem0; e < m->nelem && !rc; e++) {
        rc = fem_elmat_compute(m, e, ao->lumped_mass, 1, ao->want_mass, em, err);
        if (rc) break;
        int nd = em->nd, eq[FEM_ELMAT_MAX];
        for (int a = 0; a < nd; a++) eq[a] = s->eq_of_dof[6 * em->node[a] + em->dof[a]];
        for (int bb = 0; bb < nd; bb++)
            for (int a = 0; a < nd; a++) {
                if (eq[a] < 0 || eq[bb] < 0 || eq[a] > eq[bb]) continue;
                long p = fem_csc_find(s->K, eq[a], eq[bb]);
                if (p < 0) { rc = fh_fail(err, FH_EXIT_FAILED, "extending the system: entry (%d, %d) is not in the pattern", eq[a], eq[bb]); break; }
                s->K->val[p] += em->K[a * nd + bb];
                if (ao->want_mass) s->M->val[p] += em->M[a * nd + bb];
            }
    }
    free(em);
    return rc;
}

int fem_system_extend(fem_system *base, int take, int nelem0, int nbc0, const fem_model *m, const fem_step *step,
                      const fem_assembly_opts *ao, fem_system **out, fh_error *err)
{
    double t0 = fh_now();
    *out = NULL;
    if (!base || m->nnode < base->nnode || m->nelem < nelem0 || m->nbc < nbc0 || (step && step->nbc > 0)
        || (ao->want_mass && !base->M))
        return 0;
    for (int i = 0; i < nbc0; i++) if (m->bc[i].node >= base->nnode) return 0;
    for (int i = nbc0; i < m->nbc; i++) if (m->bc[i].node < base->nnode) return 0;   /* only new nodes held */
    fem_system *s = calloc(1, sizeof *s);
    if (!s) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int ok = 0, rc = extend_numbers(base, nelem0, nbc0, m, s, &ok, err);
    if (!rc && ok) rc = extend_pattern(base, take, nelem0, m, s, err);
    if (!rc && ok && ao->want_mass) {
        s->M = share_grown(base->M, s->K);
        if (!s->M) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory for M");
    }
    if (take && ok) {   /* what is left of the base's matrices (a failed grow) goes */
        fem_csc_free(base->K); fem_csc_free(base->M);
        base->K = base->M = NULL;
    }
    if (!rc && ok) rc = extend_values(nelem0, m, ao, s, err);
    if (rc || !ok) { fem_system_free(s); return rc; }
    s->assemble_s = fh_now() - t0;
    *out = s;
    return 0;
}
