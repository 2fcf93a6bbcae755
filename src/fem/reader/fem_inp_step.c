/* Boundary conditions, steps and loads of the .inp reader: *BOUNDARY (numbered DOFs and
 * the named types ENCASTRE, PINNED, XSYMM...), *STEP ... *END STEP with *STATIC or
 * *FREQUENCY, *CLOAD and *DLOAD (GRAV, P). The transient procedures and the AMPLITUDE=
 * of *CLOAD and *BOUNDARY are in fem_inp_dyn.c. */
#include "fem/reader/fem_inp_priv.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* Abaqus named boundary types as DOF lists (0-terminated). */
typedef struct bc_type { const char *name; int dof[7]; } bc_type;
static const bc_type bc_types[] = {
    { "ENCASTRE", { 1, 2, 3, 4, 5, 6, 0 } },
    { "PINNED", { 1, 2, 3, 0 } },
    { "XSYMM", { 1, 5, 6, 0 } },   /* U1 = UR2 = UR3 = 0 */
    { "YSYMM", { 2, 4, 6, 0 } },   /* U2 = UR1 = UR3 = 0 */
    { "ZSYMM", { 3, 4, 5, 0 } },   /* U3 = UR1 = UR2 = 0 */
    { "XASYMM", { 2, 3, 4, 0 } },  /* U2 = U3 = UR1 = 0 */
    { "YASYMM", { 1, 3, 5, 0 } },  /* U1 = U3 = UR2 = 0 */
    { "ZASYMM", { 1, 2, 6, 0 } },  /* U1 = U2 = UR3 = 0 */
};

static fem_step *cur_step(fem_inp_reader *r) { return r->cur_step >= 0 ? &r->m->step[r->cur_step] : NULL; }

static int add_bc(fem_inp_reader *r, int node, int a, int b, double v, int amp)
{
    fem_step *st = cur_step(r);
    int k = st ? fem_step_add_bc(st, node, a, b, v) : fem_model_add_bc(r->m, node, a, b, v);
    if (k < 0) return fh_fail(r->err, FH_EXIT_FAILED, "out of memory");
    (st ? st->bc : r->m->bc)[k].amplitude = amp;
    return 0;
}

static int dof_field(fem_inp_reader *r, int k, const char *what, int *d)
{
    if (fem_inp_fld_int(r, k, what, d)) return r->err->code;
    if (*d < 1 || *d > 6) return fem_inp_fail_fld(r, k, "%s must be 1..6, found %d", what, *d);
    return 0;
}

static int boundary_line(fem_inp_reader *r, int amp)
{
    const int *nodes;
    int n, a, b;
    double v = 0;
    if (fem_inp_need_fields(r, 2, "node or node set, first DOF[, last DOF[, value]] or a type such as ENCASTRE")) return r->err->code;
    if (fem_inp_node_targets(r, 0, &nodes, &n)) return r->err->code;
    int dummy;
    if (!fem_inp_is_int(r->fld[1].s, &dummy)) {
        const bc_type *t = NULL;
        for (size_t i = 0; i < sizeof bc_types / sizeof *bc_types; i++)
            if (!strcasecmp(bc_types[i].name, r->fld[1].s)) t = &bc_types[i];
        if (!t) return fem_inp_fail_fld(r, 1, "expected a DOF number or ENCASTRE, PINNED, XSYMM, YSYMM, ZSYMM, XASYMM, YASYMM, ZASYMM; found '%s'", r->fld[1].s);
        if (r->nfld > 2) return fem_inp_fail_fld(r, 2, "a named boundary type takes no further values");
        /* one entry per run of consecutive DOFs (ENCASTRE is 1..6) */
        for (int i = 0; i < n; i++)
            for (int k = 0, j; t->dof[k]; k = j) {
                for (j = k + 1; t->dof[j] && t->dof[j] == t->dof[j - 1] + 1; j++) {}
                if (add_bc(r, nodes[i], t->dof[k], t->dof[j - 1], 0, amp)) return r->err->code;
            }
        return 0;
    }
    if (dof_field(r, 1, "the first DOF", &a)) return r->err->code;
    b = a;
    if (!fem_inp_fld_empty(r, 2) && dof_field(r, 2, "the last DOF", &b)) return r->err->code;
    if (b < a) return fem_inp_fail_fld(r, 2, "the last DOF %d is below the first %d", b, a);
    if (!fem_inp_fld_empty(r, 3) && fem_inp_fld_double(r, 3, "the prescribed value", &v)) return r->err->code;
    if (r->nfld > 4) return fem_inp_fail_fld(r, 4, "*BOUNDARY takes node, first DOF, last DOF, value");
    for (int i = 0; i < n; i++)
        if (add_bc(r, nodes[i], a, b, v, amp)) return r->err->code;
    return 0;
}

static int op_mod_only(fem_inp_reader *r)
{
    const char *op = fem_inp_param_get(r, "OP");
    if (op && strcasecmp(op, "MOD")) return fem_inp_fail_kw(r, "%s, OP=%s is not supported (only OP=MOD)", r->kw, op);
    return 0;
}

int fem_inp_kw_boundary(fem_inp_reader *r)
{
    const char *type = fem_inp_param_get(r, "TYPE");
    if (type && strcasecmp(type, "DISPLACEMENT"))
        return fem_inp_fail_kw(r, "*BOUNDARY, TYPE=%s is not supported (only TYPE=DISPLACEMENT: give an enforced motion "
                               "as a displacement history, *BOUNDARY, AMPLITUDE=)", type);
    int amp, rc;
    if (op_mod_only(r) || fem_inp_amplitude_param(r, &amp) || fem_inp_params_check(r)) return r->err->code;
    while ((rc = fem_inp_next_data(r)) == 1)
        if (boundary_line(r, amp)) return r->err->code;
    return rc < 0 ? r->err->code : 0;
}

int fem_inp_kw_step(fem_inp_reader *r)
{
    if (r->cur_step >= 0)
        return fem_inp_fail_kw(r, "*STEP inside step %s (line %d): missing *END STEP", r->m->step[r->cur_step].name, r->m->step[r->cur_step].line);
    const char *name = fem_inp_param_get(r, "NAME");
    const char *nl = fem_inp_param_get(r, "NLGEOM");
    if (nl && strcasecmp(nl, "NO")) return fem_inp_fail_kw(r, "*STEP, NLGEOM: only linear analysis is supported");
    fem_inp_param_get(r, "INC");
    fem_inp_param_get(r, "PERTURBATION");
    const char *amp = fem_inp_param_get(r, "AMPLITUDE");   /* RAMP or STEP: the same end state of a linear static step */
    if (amp && strcasecmp(amp, "RAMP") && strcasecmp(amp, "STEP")) return fem_inp_fail_kw(r, "*STEP, AMPLITUDE=%s: expected RAMP or STEP", amp);
    if (fem_inp_params_check(r)) return r->err->code;
    if (name && strlen(name) >= FEM_NAME_MAX) return fem_inp_fail_kw(r, "step name longer than %d characters", FEM_NAME_MAX - 1);
    int k = fem_model_add_step(r->m, name, FEM_STEP_STATIC);
    if (k < 0) return fh_fail(r->err, FH_EXIT_FAILED, "out of memory");
    r->m->step[k].line = r->kw_line;
    r->m->step[k].file = r->kw_file;
    r->cur_step = k;
    r->step_file = r->kw_file;
    r->step_has_proc = 0;
    r->step_ramp = amp && !strcasecmp(amp, "RAMP");
    /* data lines of *STEP are a title */
    return fem_inp_skip_data(r);
}

static int need_step(fem_inp_reader *r)
{
    if (r->cur_step < 0) return fem_inp_fail_kw(r, "%s outside a *STEP", r->kw);
    return 0;
}

int fem_inp_procedure(fem_inp_reader *r)
{
    if (need_step(r)) return r->err->code;
    if (r->step_has_proc)
        return fem_inp_fail_kw(r, "step %s already has a procedure (one *STATIC, *FREQUENCY, *DYNAMIC or *MODAL DYNAMIC a step)", cur_step(r)->name);
    r->step_has_proc = 1;
    return 0;
}

int fem_inp_kw_static(fem_inp_reader *r)
{
    if (fem_inp_procedure(r)) return r->err->code;
    if (fem_inp_param_get(r, "RIKS")) return fem_inp_fail_kw(r, "*STATIC, RIKS: only linear analysis is supported");
    for (int i = 0; i < r->nparam; i++) r->param[i].used = 1;   /* SOLVER=, DIRECT...: no effect on a linear solve */
    cur_step(r)->type = FEM_STEP_STATIC;
    return fem_inp_skip_data(r);   /* time increments mean nothing for a linear step */
}

int fem_inp_kw_frequency(fem_inp_reader *r)
{
    if (fem_inp_procedure(r)) return r->err->code;
    fem_inp_param_get(r, "EIGENSOLVER");
    fem_inp_param_get(r, "STORAGE");
    fem_inp_param_get(r, "SOLVER");
    fem_inp_param_get(r, "NORMALIZATION");
    fem_inp_param_get(r, "SIM");                 /* Abaqus/CAE writes these two; no effect here */
    fem_inp_param_get(r, "ACOUSTIC COUPLING");
    if (fem_inp_params_check(r)) return r->err->code;
    fem_step *st = cur_step(r);
    st->type = FEM_STEP_FREQUENCY;
    int rc = fem_inp_next_data(r);
    if (rc < 0) return r->err->code;
    if (rc == 0) return fem_inp_fail_kw(r, "*FREQUENCY: expected a data line with the number of eigenvalues");
    if (!fem_inp_fld_empty(r, 0) && fem_inp_fld_int(r, 0, "the number of eigenvalues", &st->nev)) return r->err->code;
    if (!fem_inp_fld_empty(r, 1) && fem_inp_fld_double(r, 1, "the lowest frequency", &st->fmin)) return r->err->code;
    if (!fem_inp_fld_empty(r, 2) && fem_inp_fld_double(r, 2, "the highest frequency", &st->fmax)) return r->err->code;
    if (!fem_inp_fld_empty(r, 3)) {
        if (fem_inp_fld_double(r, 3, "the shift point", &st->shift)) return r->err->code;
        st->has_shift = 1;
    }
    if (st->nev < 0) return fem_inp_fail_fld(r, 0, "the number of eigenvalues must be positive");
    if (st->nev == 0 && !(st->fmax > 0)) return fem_inp_fail_fld(r, 0, "expected the number of eigenvalues (or a highest frequency)");
    if (st->fmin < 0 || st->fmax < 0) return fem_inp_fail(r, "frequencies must not be negative");
    if (st->fmax > 0 && st->fmax <= st->fmin) return fem_inp_fail_fld(r, 2, "the highest frequency %g is not above the lowest %g", st->fmax, st->fmin);
    /* block size, Lanczos steps...: no effect on the answer */
    rc = fem_inp_next_data(r);
    if (rc < 0) return r->err->code;
    if (rc == 1) return fem_inp_fail(r, "*FREQUENCY takes one data line");
    return 0;
}

int fem_inp_kw_cload(fem_inp_reader *r)
{
    int amp, rc;
    if (need_step(r) || op_mod_only(r) || fem_inp_amplitude_param(r, &amp) || fem_inp_params_check(r)) return r->err->code;
    while ((rc = fem_inp_next_data(r)) == 1) {
        const int *nodes;
        int n, dof;
        double v;
        if (fem_inp_need_fields(r, 3, "node or node set, DOF, value")) return r->err->code;
        if (fem_inp_node_targets(r, 0, &nodes, &n) || dof_field(r, 1, "the DOF", &dof) ||
            fem_inp_fld_double(r, 2, "the load value", &v)) return r->err->code;
        if (r->nfld > 3) return fem_inp_fail_fld(r, 3, "*CLOAD takes node, DOF, value");
        if (n == 0) return fem_inp_fail_fld(r, 0, "node set %s is empty", r->fld[0].s);
        for (int i = 0; i < n; i++) {
            int k = fem_step_add_cload(cur_step(r), nodes[i], dof, v);
            if (k < 0) return fh_fail(r->err, FH_EXIT_FAILED, "out of memory");
            cur_step(r)->cload[k].amplitude = amp;
        }
    }
    return rc < 0 ? r->err->code : 0;
}

/* Field 0 of a *DLOAD line: an element id, an element set, or empty (all elements, GRAV only). */
static int dload_target(fem_inp_reader *r, fem_dload *d)
{
    int id;
    d->elset = -1;
    d->element = -1;
    if (fem_inp_fld_empty(r, 0)) return 0;
    if (fem_inp_is_int(fem_inp_unqualify(r, r->fld[0].s), &id)) {
        d->element = fem_model_element_index(r->m, id);
        if (d->element >= 0) return 0;
        if (fem_inp_ghost_find(r, id) >= 0) return fem_inp_fail_fld(r, 0, "element %d is a skipped T3D2 element", id);
        return fem_inp_fail_fld(r, 0, "element %d is not defined", id);
    }
    d->elset = fem_inp_find_elset(r, r->fld[0].s, 0);
    if (d->elset < 0) return r->err->code;
    if (!r->m->set[d->elset].n) return fem_inp_fail_fld(r, 0, "element set %s holds no elements that are read (empty, or only skipped T3D2)", r->m->set[d->elset].name);
    return 0;
}

static int dload_line(fem_inp_reader *r)
{
    fem_dload d;
    memset(&d, 0, sizeof d);
    if (fem_inp_need_fields(r, 3, "element or element set, load type, value")) return r->err->code;
    if (dload_target(r, &d)) return r->err->code;
    const char *label = r->fld[1].s;
    if (!strcasecmp(label, "GRAV")) {
        double len = 0;
        d.kind = FEM_DLOAD_GRAV;
        if (fem_inp_need_fields(r, 6, "element set, GRAV, g, nx, ny, nz")) return r->err->code;
        if (fem_inp_fld_double(r, 2, "the acceleration", &d.value)) return r->err->code;
        for (int k = 0; k < 3; k++) {
            if (fem_inp_fld_double(r, 3 + k, "a component of the gravity direction", &d.dir[k])) return r->err->code;
            len += d.dir[k] * d.dir[k];
        }
        if (r->nfld > 6) return fem_inp_fail_fld(r, 6, "GRAV takes g, nx, ny, nz");
        len = sqrt(len);
        if (!(len > 0)) return fem_inp_fail_fld(r, 3, "the gravity direction is zero");
        for (int k = 0; k < 3; k++) d.dir[k] /= len;
    } else if (!strcasecmp(label, "P")) {
        d.kind = FEM_DLOAD_P;
        if (d.elset < 0 && d.element < 0) return fem_inp_fail_fld(r, 0, "a pressure load needs an element or element set");
        if (fem_inp_fld_double(r, 2, "the pressure", &d.value)) return r->err->code;
        if (r->nfld > 3) return fem_inp_fail_fld(r, 3, "P takes one value");
    } else {
        return fem_inp_fail_fld(r, 1, "load type %s is not supported (GRAV, P)", label);
    }
    return fem_step_add_dload(cur_step(r), &d) < 0 ? fh_fail(r->err, FH_EXIT_FAILED, "out of memory") : 0;
}

int fem_inp_kw_dload(fem_inp_reader *r)
{
    if (need_step(r) || op_mod_only(r) || fem_inp_params_check(r)) return r->err->code;
    int rc;
    while ((rc = fem_inp_next_data(r)) == 1)
        if (dload_line(r)) return r->err->code;
    return rc < 0 ? r->err->code : 0;
}

int fem_inp_kw_end_step(fem_inp_reader *r)
{
    if (need_step(r) || fem_inp_params_check(r)) return r->err->code;
    if (!r->step_has_proc)
        return fem_inp_fail_kw(r, "step %s has no procedure (*STATIC, *FREQUENCY, *DYNAMIC or *MODAL DYNAMIC)", cur_step(r)->name);
    if (fem_inp_dyn_end_step(r)) return r->err->code;
    r->cur_step = -1;
    return 0;
}
