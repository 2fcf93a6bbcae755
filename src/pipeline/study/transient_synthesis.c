/* See transient_synthesis.h. */
#include "pipeline/study/transient_synthesis.h"
#include <stdio.h>
#include "pipeline/study/coupled_travel.h"

int pipeline_synthesis_wanted(const fh_case *c)
{
    int drive = c->transient.drive;
    return c->transient.method == 1 && c->transient.modes_method == 1
           && (drive == FH_TR_DRIVE_FORCE || drive == FH_TR_DRIVE_COUPLED) && !pipeline_coupled_travel_on(c, drive);
}

int pipeline_synthesis_bare_nev(const fh_case *c)
{
    return c->transient.bare_modes > 0 ? c->transient.bare_modes : 2 * c->transient.nmodes;
}

void pipeline_synthesis_reduce_opts(const fh_case *c, pipeline_shared_system *sh, fem_reduce_opts *ro)
{
    if (!sh || !pipeline_synthesis_wanted(c)) return;
    int nev = pipeline_synthesis_bare_nev(c);
    if (sh->bare_modes && sh->bare_modes->nev != nev) { fem_modes_free(sh->bare_modes); sh->bare_modes = NULL; }
    ro->keep_modes = &sh->bare_modes;
    ro->keep_nev = nev;
}

int pipeline_synthesis_modes(const fh_case *c, const pipeline_shared_system *sh, const fem_system *sys,
                             const fem_factor *F, fem_modes **out, pipeline_synthesis *info, fh_error *err)
{
    *out = NULL;
    info->used = 0;
    if (!sh->bare || !sh->bare->K || !sh->bare->M || !sh->Kfac || !sh->bare_modes || !sys->M)
        return fh_fail(err, FH_EXIT_FAILED, "%s: transient.modes_method = \"synthesis\": the bare bridge's system, "
                       "factor or modes are not at hand", c->path);
    int rc = fem_modes_synthesis(sh->bare->K, sh->bare->M, sh->bare_modes, sh->Kfac, sys->K, sys->M, F,
                                 c->transient.nmodes, out, &info->info, err);
    if (rc) { fh_error_prefix(err, "%s: transient.modes_method = \"synthesis\" (transient.bare_modes = %d): ", c->path,
                              pipeline_synthesis_bare_nev(c)); return rc; }
    info->used = 1;
    return 0;
}
