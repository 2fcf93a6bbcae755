/* See run.h: the stages of a run, computed here and handed on as values. */
#include "pipeline/study/run.h"
#include <stdlib.h>
#include <string.h>
#include "pipeline/study/case_model.h"
#include "pipeline/study/girder.h"
#include "pipeline/study/hoist.h"
#include "pipeline/study/mode_shapes.h"
#include "util/progress.h"

/* The coupled girder-load modes are the ones that move mass vertically: take the two
 * with the largest effective mass in z, in order of frequency. */
static void find_vertical_modes(pipeline_structure *s)
{
    const fem_modal_mass *mm = s->an.mm;
    s->nvertical = 0;
    int best[2] = { -1, -1 };
    for (int j = 0; j < mm->nev; j++) {
        double e = mm->eff_mass[3 * j + 2];
        if (best[0] < 0 || e > mm->eff_mass[3 * best[0] + 2]) { best[1] = best[0]; best[0] = j; }
        else if (best[1] < 0 || e > mm->eff_mass[3 * best[1] + 2]) best[1] = j;
    }
    for (int k = 0; k < 2; k++) if (best[k] >= 0) s->vertical[s->nvertical++] = best[k];
    if (s->nvertical == 2 && s->vertical[0] > s->vertical[1]) {
        int t = s->vertical[0]; s->vertical[0] = s->vertical[1]; s->vertical[1] = t;
    }
    for (int k = 0; k < s->nvertical; k++) s->vertical_hz[k] = s->an.md->freq_hz[s->vertical[k]];
}

/* The reduce on the study's copy of the bridge, on its shared bare system (sh, NULL: by
 * itself); for study_cache_reduce, which a sweep answers from its earlier cases instead. */
typedef struct reduce_job {
    const fh_case *c;
    int quiet;
    const fem_factor_options *fo;
    pipeline_structure *s;
} reduce_job;

static int reduce_now(void *ctx, fem_reduce_opts *ro, fem_reduce_result *red, fh_error *err)
{
    const reduce_job *j = ctx;
    return pipeline_reduce_girder_on(j->c, j->quiet, j->fo, j->s->model, ro, red, j->s->sharing ? &j->s->shared : NULL,
                                     err);
}

/* Runs before the hoist stage, so that with girder_from_mesh the hoist uses the girder
 * the structure gives (put into r->c, the run's copy of the case). */
static int structure_stage(pipeline_run *run, int quiet, const fh_warn_sink *warn, int structure_modes, int share,
                           fh_error *err)
{
    fh_case *c = run->c;
    pipeline_structure *s = &run->structure;
    if (!c->structure.mesh[0] && !c->structure.girder_from_mesh) return 0;
    if (!c->structure.mesh[0])
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: structure.girder_from_mesh needs structure.mesh, the bridge to reduce",
                       c->path);
    s->present = 1;
    s->case_m1 = c->hoist.m1;
    s->case_c1 = c->hoist.c1;
    s->sharing = share;
    /* the displacement drive's free static vectors: the same bare K, so the reduce's LL^T */
    s->shared.want_free_static = c->transient.drive == FH_TR_DRIVE_DISPLACEMENT || c->stress.check;
    s->shared.g = c->hoist.g;
    double t0 = fh_now();
    int rc = study_cache_mesh(run->cache, c->structure.mesh, warn, &s->bare, &s->read_s, err);   /* read once */
    const mesh_origin *o = rc ? NULL : study_cache_mesh_origin(run->cache, c->structure.mesh);
    if (o) s->origin = *o;
    if (!rc) pipeline_girder_default_known(c, s->origin.paper_header);   /* from the bytes read: no second open */
    if (!rc) rc = fem_model_copy(s->bare, &s->model, err);
    reduce_job job = { c, quiet, run->factor_opts, s };
    if (!rc) rc = study_cache_reduce(run->cache, c, quiet, reduce_now, &job, share ? &s->shared : NULL, &s->ro, &s->red,
                                     err);
    s->reduce_s = fh_now() - t0 - s->read_s;
    if (rc) return rc;
    s->reduce_reused = study_cache_stats_get(run->cache)->reduce_hit;
    /* so far only the bare system counts as an assembly: none where one was lent */
    s->bare_lent = share && study_cache_stats_get(run->cache)->system_kept && s->shared.assemblies == 0;
    s->m1_change = s->red.m1 / s->case_m1 - 1;
    s->c1_change = s->red.c1 / s->case_c1 - 1;
    pipeline_girder_coherence(c, s->m1_change, s->c1_change, warn);
    if (c->structure.girder_from_mesh) pipeline_girder_into_hoist(c, &s->red);
    s->bare_nodes = s->model->nnode;
    s->bare_elements = s->model->nelem;
    /* on the bare bridge, before the hoist is hung on it */
    if (c->stress.check) {
        rc = pipeline_rated_load_run(c, s->model, run->factor_opts, share ? &s->shared : NULL,
                                     study_cache_between_cases(run->cache) ? run->cache : NULL, &s->rated, err);
        if (rc) return rc;
        const pipeline_rated_load *q = &s->rated;
        if (q->max_utilisation > 1)
            fh_warn(warn, "%s: the rated-load check: utilisation %.3g > 1 in ELSET %s (element %d): von Mises "
                    "%.4g MPa above f_y / gamma_m = %.4g MPa", c->path, q->max_utilisation,
                    q->group[q->governing].name, q->group[q->governing].element,
                    q->group[q->governing].max_mises / 1e6, q->f_rd / 1e6);
    }
    if (!structure_modes) return 0;
    double t1 = fh_now();
    rc = pipeline_hang_hoist(s->model, c, err);     /* on the copy the reduce used */
    s->hang_s = fh_now() - t1;
    if (rc) return rc;
    /* 2: the hung model's Sturm count is left to the transient, which counts it from its own
       checked modes (pipeline_transient_opts.hung, docs/study_sharing.md) */
    pipeline_modes_request req = { .quiet = quiet, .defer_sturm = structure_modes == 2 && share,
                                  .factor_opts = run->factor_opts };
    t1 = fh_now();
    if (s->shared.bare) {   /* the hung model's system: the bare one extended by the hoist */
        fem_assembly_opts ao = { 0, 1, 0, 0 };   /* extended, solved with the shared factor */
        rc = pipeline_shared_system_for(&s->shared, s->model, NULL, &ao, 0, &s->an.sys, &s->modes_system_extended, err);
        if (rc) return rc;
        req.factor = pipeline_shared_factor_for(&s->shared, s->an.sys);   /* no LL^T of its own */
        s->modes_factor_shared = req.factor != NULL;
    }
    rc = pipeline_modes_solve(s->model, &req, c->structure.nev, &s->an, err);
    s->modes_s = fh_now() - t1;
    if (rc) return rc;
    find_vertical_modes(s);
    /* the hoist's nodes follow the bridge's (pipeline_hang_hoist): the drum, then the load */
    mode_hoist h = { s->bare_nodes, s->bare_nodes + 1, c->hoist.m3, c->hoist.m2 };
    return pipeline_mode_names(s->model, &s->an, s->bare_nodes, &h, err);
}

int pipeline_run_stages(const fh_case *c, int quiet, const fh_warn_sink *warn, pipeline_run *r, fh_error *err)
{
    return pipeline_run_stages_cached(c, quiet, warn, NULL, NULL, 1, 1, r, err);
}

int pipeline_run_stages_cached(const fh_case *c_in, int quiet, const fh_warn_sink *warn, study_cache *cache,
                               const fem_factor_options *fo, int structure_modes, int share, pipeline_run *r,
                               fh_error *err)
{
    memset(r, 0, sizeof *r);
    r->factor_opts = fo;
    r->c = malloc(sizeof *r->c);
    if (!r->c) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    *r->c = *c_in;
    fh_case *c = r->c;
    if (!cache && study_cache_open(NULL, &r->own_cache, err)) return FH_EXIT_FAILED;
    r->cache = cache ? cache : r->own_cache;
    if ((c->structure.mesh[0] || c->structure.girder_from_mesh) && pipeline_hoist_precheck(c, err))
        return FH_EXIT_BADINPUT;
    int rc = structure_stage(r, quiet, warn, structure_modes, share, err);
    if (rc) return rc;
    double t0 = fh_now();
    rc = pipeline_hoist_run(c, &r->hoist, err);
    r->hoist_s = fh_now() - t0;
    if (!rc) fh_case_warn_result(c, "lumped", r->hoist.res.liftoff_s, c->sim.duration_s, r->hoist.dynamic_factor, warn);
    return rc;
}

void pipeline_run_free(pipeline_run *r)
{
    pipeline_modes_release(&r->structure.an);
    study_cache_keep_system(r->cache, &r->structure.shared);   /* a sweep's next case may use it */
    pipeline_shared_release(&r->structure.shared);
    pipeline_rated_load_free(&r->structure.rated);
    fem_model_free(r->structure.model);
    r->structure.model = NULL;
    r->structure.bare = NULL;
    pipeline_hoist_free(&r->hoist);
    study_cache_close(r->own_cache);
    r->own_cache = r->cache = NULL;
    free(r->c);
    r->c = NULL;
}
