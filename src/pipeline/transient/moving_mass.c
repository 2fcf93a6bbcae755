/* See moving_mass.h. The spring's axis is global z, up: gravity acts along -z. */
#include "pipeline/transient/moving_mass.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int static_case(pipeline_moving_mass *mm, const fem_model *m, double weight, fh_error *err)
{
    unsigned char *active = pipeline_rotation_dofs(m);
    fem_cvec cv = { 0 };
    int rc = active ? 0 : fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; i < mm->nrail && !rc; i++)
        rc = fem_rail_point(mm->rails[i], active, mm->rails[i]->length / 2, 3, weight / mm->nrail, &cv, err);
    free(active);
    mm->node = malloc(sizeof(int) * (size_t)(cv.n + 1));
    mm->dof = malloc(sizeof(int) * (size_t)(cv.n + 1));
    mm->value = malloc(sizeof(double) * (size_t)(cv.n + 1));
    if (!rc && (!mm->node || !mm->dof || !mm->value)) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int k = 0; k < cv.n && !rc; k++) {
        mm->node[k] = cv.dof[k] / 6;
        mm->dof[k] = cv.dof[k] % 6 + 1;
        mm->value[k] = cv.w[k];
    }
    mm->nforce = rc ? 0 : cv.n;
    fem_cvec_clear(&cv);
    return rc;
}

int pipeline_moving_mass_build(const fem_model *m, const fh_case *c, pipeline_moving_mass *mm, fh_error *err)
{
    memset(mm, 0, sizeof *mm);
    const struct fh_case_moving_mass *mv = &c->transient.moving_mass;
    const char *set = mv->set[0] ? mv->set : c->trolley.rail;
    const char *key = mv->set[0] ? "transient.moving_mass.set" : "trolley.rail";
    int rc = fh_case_moving_mass_check(c, err);
    if (!rc) rc = pipeline_rails_read(m, c, set, key, mm->rails, &mm->nrail, err);
    for (int i = 0; i < mm->nrail && !rc; i++)
        if (!(mv->start_m < mm->rails[i]->length))
            rc = fh_fail(err, FH_EXIT_BADINPUT, "%s: transient.moving_mass.start_m = %g is off rail %s (0 to %g m)",
                         c->path, mv->start_m, mm->rails[i]->name, mm->rails[i]->length);
    fem_moving_osc_opts oo = {
        .rails = mm->rails, .nrail = mm->nrail, .dir = 3, .mass = mv->mass_kg, .stiffness = mv->stiffness_n_m,
        .damping = mv->damping_ns_m, .gravity = -c->hoist.g, .speed = mv->speed_m_s, .start = mv->start_m,
        .dt = c->transient.dt_s, .hht_alpha = c->transient.integrator == 1 ? c->transient.hht_alpha : 0,
    };
    if (!rc) rc = fem_moving_osc_new(&oo, &mm->osc, err);
    if (!rc) rc = static_case(mm, m, -mv->mass_kg * c->hoist.g, err);
    if (rc) pipeline_moving_mass_free(mm);
    return rc;
}

void pipeline_moving_mass_opts(pipeline_moving_mass *mm, fem_transient_opts *o)
{
    fem_moving_osc_couple(mm->osc, &o->couple);
    mm->sc = (fem_tr_static_case){ mm->nforce, mm->node, mm->dof, mm->value, 0 };
    o->ncase = 1;
    o->cases = &mm->sc;
}

int pipeline_moving_mass_rows(const pipeline_moving_mass *mm, fem_moving_osc_row **rows, int *n, fh_error *err)
{
    *rows = NULL;
    *n = mm->osc ? fem_moving_osc_nrow(mm->osc) : 0;
    if (!*n) return 0;
    *rows = malloc(sizeof **rows * (size_t)*n);
    if (!*rows) { *n = 0; return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    memcpy(*rows, fem_moving_osc_rows(mm->osc), sizeof **rows * (size_t)*n);
    return 0;
}

void pipeline_moving_mass_free(pipeline_moving_mass *mm)
{
    for (int i = 0; i < mm->nrail; i++) fem_rail_free(mm->rails[i]);
    fem_moving_osc_free(mm->osc);
    free(mm->node); free(mm->dof); free(mm->value);
    memset(mm, 0, sizeof *mm);
}
