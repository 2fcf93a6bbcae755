/* The static driver (fem_static.h): for each *STATIC step, the system of its boundary
 * conditions (reused when an earlier step fixed the same DOFs), one Cholesky
 * factorisation, the solve, reactions, resultants and shell stresses. The mechanism
 * check lives here so that every caller gets a message naming a node and DOF. */
#include "fem/fem_static.h"
#include "fem/fem_assembly.h"
#include "fem/fem_assembly_internal.h"
#include "fem/elements/fem_element.h"
#include "fem/solvers/fem_solver.h"
#include "util/progress.h"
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
int fem_static_factorise(const fem_model *m, const fem_system *s, fem_factor **F, fh_error *err)
{
    int bad = -1;
    /* A free DOF with nothing on its diagonal (only mass, or a zero spring) is named at once. */
    for (int j = 0; j < s->neq; j++) {
        long p = fem_csc_find(s->K, j, j);
        if (p < 0 || !(s->K->val[p] > 0)) return mechanism(m, s, j, err);
    }
    fh_error ferr = { 0, "" };
    int rc = fem_factor_new(s->K, NULL, 0.0, FEM_FACTOR_LLT, F, &bad, &ferr);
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
                                       : fem_s3_von_mises((const double (*)[3])x, &p, ue, &top, &bot, NULL);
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

int fem_static_solve(const fem_model *m, fem_static_run **out, fh_error *err)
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
    fem_assembly_opts opts = { 0, 0 };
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
            if (s->neq > 0 && (rc = fem_static_factorise(m, s, &F, err))) break;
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
