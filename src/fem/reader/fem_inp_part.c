/* Abaqus/CAE writes decks with *PART, *ASSEMBLY and *INSTANCE even for one plain part.
 * That case is flat in all but syntax, and is read here: one *PART, one *INSTANCE of it
 * with no translation or rotation, names qualified by the instance ("Part-1-1.Set-2",
 * "Part-1-1.17") or given INSTANCE=. Anything more (several parts or instances, moved
 * instances, a set name used both in the part and in the assembly) is an error that says
 * so, never a silent merge. */
#include "fem/reader/fem_inp_priv.h"
#include <stdio.h>
#include <string.h>
#include <strings.h>

static int copy_name(fem_inp_reader *r, char *dst, const char *param)
{
    const char *v = fem_inp_param_get(r, param);
    if (!v || !v[0]) return fem_inp_fail_kw(r, "%s needs %s=", r->kw, param);
    if (strlen(v) >= FEM_NAME_MAX) return fem_inp_fail_kw(r, "%s=%s is too long", param, v);
    strcpy(dst, v);
    return 0;
}

int fem_inp_kw_part(fem_inp_reader *r)
{
    if (r->part_state == 1) return fem_inp_fail_kw(r, "*PART inside *PART %s (missing *END PART)", r->part_name);
    if (r->part_state == 2)
        return fem_inp_fail_kw(r, "a second *PART: only a single part with one instance is supported (or write the model flat; "
                              "Abaqus/CAE: Model attributes, 'Do not use parts and assemblies in input files')");
    if (r->m->nnode || r->m->nelem) return fem_inp_fail_kw(r, "*PART after model data outside any part: mixing is not supported");
    if (copy_name(r, r->part_name, "NAME") || fem_inp_params_check(r)) return r->err->code;
    r->part_state = 1;
    r->part_file = r->kw_file;
    r->part_line = r->kw_line;
    return 0;
}

int fem_inp_kw_end_part(fem_inp_reader *r)
{
    if (r->part_state != 1) return fem_inp_fail_kw(r, "*END PART without *PART");
    if (fem_inp_params_check(r)) return r->err->code;
    r->part_state = 2;
    r->part_nsets_end = r->m->nset;
    return 0;
}

int fem_inp_kw_assembly(fem_inp_reader *r)
{
    if (r->part_state == 1) return fem_inp_fail_kw(r, "*ASSEMBLY inside *PART %s (missing *END PART)", r->part_name);
    if (r->in_assembly || r->assembly_done) return fem_inp_fail_kw(r, "a second *ASSEMBLY");
    fem_inp_param_get(r, "NAME");
    if (fem_inp_params_check(r)) return r->err->code;
    r->in_assembly = 1;
    return 0;
}

int fem_inp_kw_end_assembly(fem_inp_reader *r)
{
    if (!r->in_assembly) return fem_inp_fail_kw(r, "*END ASSEMBLY without *ASSEMBLY");
    if (r->in_instance) return fem_inp_fail_kw(r, "*END ASSEMBLY inside *INSTANCE %s (missing *END INSTANCE)", r->inst_name);
    if (fem_inp_params_check(r)) return r->err->code;
    r->in_assembly = 0;
    r->assembly_done = 1;
    return 0;
}

/* The optional data lines of *INSTANCE are a translation and a rotation: only zero ones. */
static int instance_transform(fem_inp_reader *r)
{
    int rc;
    while ((rc = fem_inp_next_data(r)) == 1)
        for (int k = 0; k < r->nfld; k++) {
            double v = 0;
            if (!fem_inp_fld_empty(r, k) && fem_inp_fld_double(r, k, "a translation or rotation value", &v)) return r->err->code;
            if (v != 0) return fem_inp_fail_fld(r, k, "moved or rotated instances are not supported (translation and rotation must be zero)");
        }
    return rc < 0 ? r->err->code : 0;
}

int fem_inp_kw_instance(fem_inp_reader *r)
{
    char part[FEM_NAME_MAX];
    if (!r->in_assembly) return fem_inp_fail_kw(r, "*INSTANCE outside *ASSEMBLY");
    if (r->inst_name[0]) return fem_inp_fail_kw(r, "a second *INSTANCE: only one instance of a single part is supported");
    if (copy_name(r, r->inst_name, "NAME") || copy_name(r, part, "PART") || fem_inp_params_check(r)) return r->err->code;
    if (r->part_state != 2 || strcasecmp(part, r->part_name))
        return fem_inp_fail_kw(r, "*INSTANCE of part %s, which is not the *PART defined before", part);
    r->in_instance = 1;
    return instance_transform(r);
}

int fem_inp_kw_end_instance(fem_inp_reader *r)
{
    if (!r->in_instance) return fem_inp_fail_kw(r, "*END INSTANCE without *INSTANCE");
    if (fem_inp_params_check(r)) return r->err->code;
    r->in_instance = 0;
    return 0;
}

/* "Part-1-1.Set-2" -> "Set-2" when Part-1-1 is the instance; other names unchanged. */
const char *fem_inp_unqualify(const fem_inp_reader *r, const char *name)
{
    size_t n = strlen(r->inst_name);
    if (n && !strncasecmp(name, r->inst_name, n) && name[n] == '.' && name[n + 1]) return name + n + 1;
    return name;
}

/* The INSTANCE= parameter of a set or load keyword, if any, must name our instance. */
int fem_inp_instance_param(fem_inp_reader *r)
{
    const char *v = fem_inp_param_get(r, "INSTANCE");
    if (v && (!r->inst_name[0] || strcasecmp(v, r->inst_name)))
        return fem_inp_fail_kw(r, "INSTANCE=%s is not the instance defined in the *ASSEMBLY", v);
    return 0;
}

/* A set written in the assembly must not reuse a part-level name: Abaqus keeps the two
 * apart, a flat reader would merge them. */
int fem_inp_assembly_set_check(fem_inp_reader *r, const char *name, int is_elset)
{
    if (!r->in_assembly || r->part_nsets_end <= 0) return 0;
    int s = fem_model_find_set(r->m, name, is_elset);
    if (s >= 0 && s < r->part_nsets_end)
        return fem_inp_fail_kw(r, "set %s is defined in the part and again in the assembly: rename one (a flat model has one name space)", name);
    return 0;
}

/* End of deck: every block closed, and a part that was instanced. */
int fem_inp_part_finish(fem_inp_reader *r)
{
    if (r->part_state == 1) return fem_inp_fail_at(r, r->part_file, r->part_line, "*PART %s has no *END PART", r->part_name);
    if (r->in_instance) return fem_inp_fail_at(r, r->part_file, r->part_line, "*INSTANCE %s has no *END INSTANCE", r->inst_name);
    if (r->in_assembly) return fem_inp_fail_at(r, r->part_file, r->part_line, "the *ASSEMBLY has no *END ASSEMBLY");
    if (r->part_state == 2 && !r->inst_name[0])
        return fem_inp_fail_at(r, r->part_file, r->part_line, "*PART %s is never instanced (*INSTANCE inside *ASSEMBLY)", r->part_name);
    return 0;
}
