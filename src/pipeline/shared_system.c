/* See shared_system.h: one assembly of the bare bridge per study, extended for the models
 * built on it (fem_system_extend does the extension). */
#include "pipeline/shared_system.h"
#include <stdlib.h>
#include <string.h>
#include "fem/fem_static.h"

int pipeline_share_enabled(void)
{
    const char *v = getenv("FEHYBRID_STUDY_SHARE");
    return !(v && !strcmp(v, "0"));
}

int pipeline_shared_assemble(pipeline_shared_system *sh, const fem_model *m, fh_error *err)
{
    pipeline_shared_release(sh);
    fem_assembly_opts ao = { 0, 1 };
    int rc = fem_system_new(m, NULL, &ao, &sh->bare, err);
    if (rc) return rc;
    sh->assemblies++;
    sh->nnode = m->nnode;
    sh->nelem = m->nelem;
    sh->nbc = m->nbc;
    return 0;
}

int pipeline_shared_system_for(pipeline_shared_system *sh, const fem_model *m, const fem_step *step,
                               const fem_assembly_opts *ao, fem_system **out, int *extended, fh_error *err)
{
    *out = NULL;
    *extended = 0;
    if (sh && sh->bare && !ao->lumped_mass && sh->bare->nnode == sh->nnode) {
        int rc = fem_system_extend(sh->bare, sh->nelem, sh->nbc, m, step, ao, out, err);
        if (rc) return rc;
        if (*out) { *extended = 1; sh->extensions++; return 0; }
    }
    int rc = fem_system_new(m, step, ao, out, err);
    if (!rc && sh) sh->assemblies++;
    return rc;
}

void pipeline_shared_release(pipeline_shared_system *sh)
{
    if (!sh) return;
    fem_system_free(sh->bare);
    sh->bare = NULL;
}
