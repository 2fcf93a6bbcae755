/* See transient_int.h: the free structure's static state under the hoist's pre-lift load,
 * over which the displacement drive integrates the motion. */
#include "pipeline/transient/transient_int.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/fem_static.h"
#include "fem/solvers/fem_solver.h"
#include "pipeline/study/study_cache.h"

static int oom(fh_error *err) { return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }

/* The free structure under its self-weight alone (u_grav) and under 1 N down spread over
 * the attachment set (unit), 6*nnode each: the static state under the hoist's pre-lift load
 * F is u_grav + (m3 g + F) unit, the structure being linear. */
typedef struct free_static_job { const fem_model *m; const fh_case *c; int attach; const fem_factor_options *fo; }
    free_static_job;

static int free_static_vectors(void *vjob, double *u_grav, double *unit, fh_error *err)
{
    const free_static_job *job = vjob;
    const fem_model *m = job->m;
    const fh_case *c = job->c;
    fem_assembly_opts ao = { c->transient.lumped_mass, 0, 1, 0 };   /* factorised next */
    fem_system *s = NULL;
    fem_factor *F = NULL;
    int rc = fem_system_new(m, NULL, &ao, &s, err);
    if (!rc) rc = fem_static_factorise(m, s, job->fo, &F, err);
    int n = s ? s->neq : 0, n6 = 6 * m->nnode;
    double *f = calloc(2 * (size_t)n + 1, sizeof(double)), *x = calloc(2 * (size_t)n + 1, sizeof(double));
    if (!rc && (!f || !x)) rc = oom(err);
    if (!rc) {
        fem_dload grav = { FEM_DLOAD_GRAV, -1, -1, c->hoist.g, { 0, 0, -1 } };
        fem_step st;
        memset(&st, 0, sizeof st);
        snprintf(st.name, sizeof st.name, "self-weight");
        st.dload = &grav;
        st.ndload = 1;
        rc = fem_system_load(m, s, &st, f, err);
    }
    if (!rc) {
        const fem_set *a = &m->set[job->attach];
        for (int i = 0; i < a->n; i++) {
            int q = s->eq_of_dof[6 * a->items[i] + 2];
            if (q >= 0) f[n + q] -= 1.0 / a->n;
        }
        rc = fem_factor_solve(F, f, x, 2, err);
    }
    if (!rc) {
        fem_system_expand(s, x, u_grav);
        for (int g = 0; g < n6; g++) unit[g] = s->eq_of_dof[g] >= 0 ? x[n + s->eq_of_dof[g]] : 0;
    }
    free(f); free(x);
    fem_factor_free(F);
    fem_system_free(s);
    return rc;
}

/* fs->u = u_grav + (m3 g + F0) unit, fs->unit = unit: from the study's reduce when it solved
 * them, else from the cache a sweep keeps between cases, else solved here. */
int pipeline_tr_free_static(const fem_model *m, const fh_case *c, int attach, double F0, const fem_factor_options *fo,
                            struct study_cache *cache, const pipeline_shared_system *sh, free_static *fs,
                            fh_error *err)
{
    int n6 = 6 * m->nnode;
    fs->u = calloc((size_t)n6 + 1, sizeof(double));
    fs->unit = calloc((size_t)n6 + 1, sizeof(double));
    double *ug = calloc((size_t)n6 + 1, sizeof(double));
    if (!fs->u || !fs->unit || !ug) { free(ug); return oom(err); }
    free_static_job job = { m, c, attach, fo };
    int rc;
    const double *cu = ug, *cunit = fs->unit;
    if (sh && sh->free_u_grav && sh->nnode == m->nnode && sh->nelem == m->nelem) {
        cu = sh->free_u_grav;     /* solved with the study's reduce, on the same bare K */
        cunit = sh->free_unit;
        fs->shared = 1;
        rc = 0;
    } else if (cache && study_cache_between_cases(cache)) {
        rc = study_cache_free_static(cache, c, n6, free_static_vectors, &job, &cu, &cunit, err);
    } else {
        rc = free_static_vectors(&job, ug, fs->unit, err);
        fs->solved = 1;       /* one more assembly and LL^T of the free structure */
    }
    if (!rc) {
        double w = c->hoist.m3 * c->hoist.g + F0;
        for (int g = 0; g < n6; g++) { fs->unit[g] = cunit[g]; fs->u[g] = cu[g] + w * cunit[g]; }
    }
    free(ug);
    return rc;
}

double pipeline_tr_set_mean(const fem_model *m, int set, const double *full, int d)
{
    const fem_set *s = &m->set[set];
    double sum = 0;
    for (int i = 0; i < s->n; i++) sum += full[6 * s->items[i] + d];
    return sum / s->n;
}

/* Adds the free structure's static state to the probe histories (the driver integrated
 * the motion over it from zero) and recomputes the peaks. */
void pipeline_tr_add_static(fem_transient_result *fe, const fem_model *m, const double *u)
{
    for (int i = 0; i < fe->nprobe; i++) {
        fem_tr_probe *p = &fe->probe[i];
        double s[3];
        for (int d = 0; d < 3; d++) { s[d] = pipeline_tr_set_mean(m, p->set, u, d); p->u0[d] += s[d]; p->peak_u[d] = 0; }
        for (int row = 0; row < p->nrow; row++)
            for (int d = 0; d < 3; d++) {
                double *v = &p->u[3 * row + d];
                *v += s[d];
                if (fabs(*v) > fabs(p->peak_u[d])) { p->peak_u[d] = *v; p->t_peak_u[d] = p->t[row]; }
            }
        if (p->node_u)
            for (int row = 0; row < p->nrow; row++)
                for (int k = 0; k < p->nnode; k++)
                    for (int d = 0; d < 3; d++)
                        p->node_u[((size_t)row * (size_t)p->nnode + (size_t)k) * 3 + (size_t)d] += u[6 * p->node[k] + d];
    }
    int n6 = 6 * m->nnode;
    for (int g = 0; g < n6; g++) fe->u0[g] += u[g];
}
