/* See girder.h. */
#include "pipeline/study/girder.h"
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "fem/reader/fem_inp.h"
#include "mesh/mesh_bridge.h"
#include "pipeline/study/check.h"
#include "pipeline/study/shared_system.h"
#include "pipeline/transient/transient_synthesis.h"
#include "pipeline/study/trolley.h"
#include "util/progress.h"

int pipeline_reduce_girder(const fh_case *c, int quiet, const fh_warn_sink *warn, fem_model **bare,
                           fem_reduce_opts *ro, fem_reduce_result *r, fh_error *err)
{
    *bare = NULL;
    if (!c->structure.mesh[0])
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: structure.girder_from_mesh needs structure.mesh, the bridge to reduce",
                       c->path);
    int rc = fem_inp_read(c->structure.mesh, warn, bare, err);
    return rc ? rc : pipeline_reduce_girder_on(c, quiet, NULL, *bare, ro, r, NULL, err);
}

/* Wheels between rail nodes: the unit load is the wheels' coupling vector in z, equal
 * shares, built against the same DOFs as the hung model's springs (case_model.c), so that
 * c1 is work-conjugate to the drum axle's coupling. No free static vectors (the
 * displacement drive needs nodes) and no reordering for the hung models' rows. */
static int reduce_at_points(const fh_case *c, int quiet, fem_model *bare, fem_reduce_opts *ro, fem_reduce_result *r,
                            pipeline_shared_system *sh, fh_error *err)
{
    unsigned char *active = pipeline_rotation_dofs(bare);
    if (!active) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    fem_cvec cv = { 0 };
    int rc = pipeline_trolley_cvec(bare, active, c, 3, &cv, err);
    free(active);
    ro->at = &cv;
    ro->nset = pipeline_attach_name(c);
    ro->dir = 3;
    ro->zeta = c->hoist.b1 / (2.0 * sqrt(c->hoist.c1 * c->hoist.m1));
    ro->nev = PIPELINE_REDUCE_NEV;
    ro->nev_more = PIPELINE_REDUCE_NEV_MORE;
    ro->quiet = quiet;
    if (!rc && sh) {
        /* a system lent by a sweep's earlier case at another position (study_cache.h) is this
           bare K with its AMD-ordered LL^T: used as it is */
        int lent = sh->bare && sh->Kfac && !sh->factor_last;
        if (!lent) {
            rc = pipeline_shared_assemble(sh, bare, err);
            fem_factor_free(sh->Kfac);
            sh->Kfac = NULL;
        }
        sh->factor_last = 0;
        ro->keep_factor = &sh->Kfac;
        pipeline_synthesis_reduce_opts(c, sh, ro);   /* the bare modes, once, for the transient's */
        if (!rc) rc = fem_reduce_system(bare, sh->bare, ro, r, err);
        if (!rc) r->assemble_s = lent ? 0 : sh->bare->assemble_s;
        ro->keep_factor = NULL;
        ro->keep_modes = NULL;
    } else if (!rc) {
        rc = fem_reduce(bare, ro, r, err);
    }
    ro->at = NULL;   /* cv is freed here; the caller keeps ro's other fields */
    fem_cvec_clear(&cv);
    if (rc) fh_error_prefix(err, "%s: reduce at trolley.position_m = %g: ", c->structure.mesh, c->trolley.position_m);
    return rc;
}

int pipeline_reduce_girder_on(const fh_case *c, int quiet, const fem_factor_options *fo, fem_model *bare,
                              fem_reduce_opts *ro, fem_reduce_result *r, pipeline_shared_system *sh, fh_error *err)
{
    int rc;
    if (!pipeline_trolley_given(c) && fem_model_find_set(bare, c->structure.attach, 0) < 0) {   /* the key the user wrote */
        char msg[1200];
        pipeline_check_missing_set(bare, "structure.attach", c->structure.attach, c->structure.mesh, msg, sizeof msg);
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: %s", c->path, msg);
    }
    memset(ro, 0, sizeof *ro);
    ro->factor_opts = fo;
    const lumped_params *h = &c->hoist;
    int attach = -1, between = 0;   /* structure.attach, or the trolley's wheels' nodes (trolley.h) */
    if ((rc = pipeline_trolley_between(bare, c, &between, err))) return rc;
    if (between && c->transient.drive == FH_TR_DRIVE_DISPLACEMENT)   /* refused before the long stages */
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: trolley.position_m = %g: a wheel stands between rail nodes; the "
                       "displacement drive enforces the motion of nodes (the force and coupled drives take any "
                       "position)", c->path, c->trolley.position_m);
    if (between) return reduce_at_points(c, quiet, bare, ro, r, sh, err);
    if (pipeline_trolley_given(c) && (rc = pipeline_attach_set(bare, c, &attach, err))) return rc;
    ro->nset = pipeline_attach_name(c);
    ro->dir = 3;
    ro->zeta = h->b1 / (2.0 * sqrt(h->c1 * h->m1));
    ro->nev = PIPELINE_REDUCE_NEV;
    ro->nev_more = PIPELINE_REDUCE_NEV_MORE;
    ro->quiet = quiet;
    if (sh) {
        rc = pipeline_shared_assemble(sh, bare, err);
        double *f = NULL;
        attach = fem_model_find_set(bare, pipeline_attach_name(c), 0);
        if (!rc && sh->want_free_static && attach >= 0 && bare->set[attach].n > 0) {
            rc = pipeline_shared_free_static_rhs(sh, bare, sh->g, attach, &f, err);
            if (!rc) { ro->nextra = 2; ro->extra_rhs = f; ro->extra_x = f + 2 * (size_t)sh->bare->neq; }
        }
        fem_factor_free(sh->Kfac);
        sh->Kfac = NULL;
        ro->keep_factor = &sh->Kfac;     /* for the models built on this bridge */
        int *last = NULL, nlast = 0;     /* where they change it: the attachment set's translations */
        if (!rc && attach >= 0) rc = pipeline_shared_attach_equations(sh, bare, attach, &last, &nlast, err);
        ro->last_eqs = last;
        ro->nlast = nlast;
        sh->factor_last = nlast > 0;
        pipeline_synthesis_reduce_opts(c, sh, ro);
        if (!rc) rc = fem_reduce_system(bare, sh->bare, ro, r, err);
        if (!rc && f) rc = pipeline_shared_keep_free_static(sh, f + 2 * (size_t)sh->bare->neq, err);
        if (!rc) r->assemble_s = sh->bare->assemble_s;
        free(f);
        ro->nextra = 0; ro->extra_rhs = NULL; ro->extra_x = NULL; ro->keep_factor = NULL; ro->keep_modes = NULL;
        free(last);
        ro->last_eqs = NULL; ro->nlast = 0;
    } else {
        rc = fem_reduce(bare, ro, r, err);
    }
    if (rc) fh_error_prefix(err, "%s: reduce at %s%s: ", c->structure.mesh,
                            pipeline_trolley_given(c) ? "" : "structure.attach = ", pipeline_attach_name(c));
    return rc;
}

void pipeline_girder_into_hoist(fh_case *c, const fem_reduce_result *r)
{
    c->hoist.m1 = r->m1;
    c->hoist.c1 = r->c1;
    c->hoist.b1 = r->b1;
}

void pipeline_girder_coherence(const fh_case *c, double m1_change, double c1_change, const fh_warn_sink *warn)
{
    if (c->structure.girder_from_mesh) return;
    if (!(fabs(m1_change) > PIPELINE_GIRDER_COHERENCE) && !(fabs(c1_change) > PIPELINE_GIRDER_COHERENCE)) return;
    fh_warn(warn, "%s: the case's [hoist] girder differs from its mesh's, reduced at structure.attach = %s: "
            "c1 %+.1f %%, m1 %+.1f %% (more than %g %%); the hoist runs on the case's values. To take the mesh's, "
            "set structure.girder_from_mesh = true", c->path, c->structure.attach, 100 * c1_change, 100 * m1_change,
            100 * PIPELINE_GIRDER_COHERENCE);
}

/* The paper's bridge is told by the first line `mesh bridge` writes for it alone. */
int pipeline_girder_default_known(fh_case *c, int paper_header)
{
    if (c->structure.girder_from_mesh_given || c->structure.girder_from_mesh || !c->structure.mesh[0]) return 0;
    if (paper_header) return 0;
    c->structure.girder_from_mesh = 1;
    return 1;
}

int pipeline_girder_default(fh_case *c)
{
    if (c->structure.girder_from_mesh_given || c->structure.girder_from_mesh || !c->structure.mesh[0]) return 0;
    FILE *f = fopen(c->structure.mesh, "r");
    if (!f) return 0;                      /* the reader names the file when it is read */
    char line[256] = "";
    if (!fgets(line, sizeof line, f)) line[0] = '\0';
    fclose(f);
    return pipeline_girder_default_known(c, !strncmp(line, MESH_PAPER_HEADER, strlen(MESH_PAPER_HEADER)));
}
