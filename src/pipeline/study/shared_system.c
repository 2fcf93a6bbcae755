/* See shared_system.h: one assembly of the bare bridge per study, extended for the models
 * built on it (fem_system_extend does the extension). */
#include "pipeline/study/shared_system.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_static.h"
#include "fem/eigensolver/fem_modes.h"
#include "fem/solvers/fem_bordered.h"
#include "util/progress.h"

int pipeline_shared_assemble(pipeline_shared_system *sh, const fem_model *m, fh_error *err)
{
    pipeline_shared_release(sh);
    fem_assembly_opts ao = { 0, 1, 1, 0 };     /* the reduce factorises this K next */
    int rc = fem_system_new(m, NULL, &ao, &sh->bare, err);
    if (rc) return rc;
    sh->assemblies++;
    sh->nnode = m->nnode;
    sh->nelem = m->nelem;
    sh->nbc = m->nbc;
    return 0;
}

int pipeline_shared_system_for(pipeline_shared_system *sh, const fem_model *m, const fem_step *step,
                               const fem_assembly_opts *ao, int last, fem_system **out, int *extended, fh_error *err)
{
    *out = NULL;
    *extended = 0;
    if (sh && sh->bare && sh->bare->K && !ao->lumped_mass && sh->bare->nnode == sh->nnode) {
        if (sh->Kfac || sh->keep) last = 0;   /* the bare K is needed beside the new one for a bordered
                                                 factor, or kept for the next case */
        int rc = fem_system_extend(sh->bare, last, sh->nelem, sh->nbc, m, step, ao, out, err);
        if (last && !sh->bare->K) pipeline_shared_release_bare(sh);   /* its matrices moved into *out */
        if (rc) return rc;
        if (*out) { *extended = 1; sh->extensions++; return 0; }
    }
    int rc = fem_system_new(m, step, ao, out, err);
    if (!rc && sh) sh->assemblies++;
    return rc;
}

int pipeline_shared_free_static_rhs(const pipeline_shared_system *sh, const fem_model *m, double g, int attach,
                                    double **rhs, fh_error *err)
{
    const fem_system *s = sh->bare;
    int n = s->neq;
    double *f = calloc(4 * (size_t)n + 1, sizeof(double));
    if (!f) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    fem_dload grav = { FEM_DLOAD_GRAV, -1, -1, g, { 0, 0, -1 } };
    fem_step st;
    memset(&st, 0, sizeof st);
    snprintf(st.name, sizeof st.name, "self-weight");
    st.dload = &grav;
    st.ndload = 1;
    int rc = fem_system_load(m, s, &st, f, err);
    if (rc) { free(f); return rc; }
    const fem_set *a = &m->set[attach >= 0 ? attach : 0];
    for (int i = 0; attach >= 0 && i < a->n; i++) {
        int q = s->eq_of_dof[6 * a->items[i] + 2];
        if (q >= 0) f[n + q] -= 1.0 / a->n;
    }
    *rhs = f;
    return 0;
}

int pipeline_shared_keep_free_static(pipeline_shared_system *sh, const double *x, fh_error *err)
{
    const fem_system *s = sh->bare;
    size_t n6 = 6 * (size_t)s->nnode;
    free(sh->free_u_grav);
    free(sh->free_unit);
    sh->free_u_grav = malloc(sizeof(double) * (n6 + 1));
    sh->free_unit = malloc(sizeof(double) * (n6 + 1));
    if (!sh->free_u_grav || !sh->free_unit) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    fem_system_expand(s, x, sh->free_u_grav);
    for (size_t g = 0; g < n6; g++) sh->free_unit[g] = s->eq_of_dof[g] >= 0 ? x[s->neq + s->eq_of_dof[g]] : 0;
    return 0;
}

fem_factor *pipeline_shared_factor_for(pipeline_shared_system *sh, const fem_system *sys)
{
    if (!sh || !sh->Kfac || !sh->bare || !sh->bare->K || !sys || !sys->K) return NULL;
    double t0 = fh_now();
    fem_factor *F = NULL;
    fh_error err = { 0, "" };
    /* a refusal is no error: the model is not a small change of the bare one, and its own
     * factorisation follows */
    if (!sh->zcache) sh->zcache = fem_bordered_cache_new();
    if (fem_factor_bordered_new(sh->Kfac, sh->bare->K, sys->K, sh->zcache, &F, &err) != 0) return NULL;
    sh->bordered++;
    sh->bordered_s += fh_now() - t0;
    fem_bordered_info bi;
    if (fem_bordered_get_info(F, &bi) == 0 && bi.tail) sh->bordered_tail++;
    return F;
}

int pipeline_shared_attach_equations(const pipeline_shared_system *sh, const fem_model *m, int set, int **eq, int *n,
                                     fh_error *err)
{
    const fem_set *a = &m->set[set];
    *n = 0;
    *eq = malloc(sizeof(int) * (3 * (size_t)a->n + 1));
    if (!*eq) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < a->n; i++)
        for (int d = 0; d < 3; d++) {
            int q = sh->bare->eq_of_dof[6 * a->items[i] + d];
            if (q >= 0) (*eq)[(*n)++] = q;
        }
    return 0;
}

void pipeline_shared_release_bare(pipeline_shared_system *sh)
{
    if (!sh) return;
    fem_system_free(sh->bare);
    sh->bare = NULL;
    free(sh->free_u_grav);
    free(sh->free_unit);
    sh->free_u_grav = sh->free_unit = NULL;
}

void pipeline_shared_forget_attachment(pipeline_shared_system *sh)
{
    if (!sh) return;
    free(sh->free_u_grav);
    free(sh->free_unit);
    sh->free_u_grav = sh->free_unit = NULL;
    fem_bordered_cache_free(sh->zcache);
    sh->zcache = NULL;
}

void pipeline_shared_release(pipeline_shared_system *sh)
{
    if (!sh) return;
    pipeline_shared_release_bare(sh);
    fem_bordered_cache_free(sh->zcache);
    sh->zcache = NULL;
    fem_factor_free(sh->Kfac);
    sh->Kfac = NULL;
    fem_modes_free(sh->bare_modes);
    sh->bare_modes = NULL;
    free(sh->bare_u_grav);
    sh->bare_u_grav = NULL;
}
