/* Property keywords of the .inp reader: *MATERIAL with *ELASTIC, *DENSITY and *DAMPING, and the
 * sections (*SHELL SECTION, *BEAM SECTION, *MASS, *SPRING). Material names are resolved
 * at the end of reading (Abaqus/CAE writes materials after the sections), so are beam
 * section properties, which need the material's Poisson ratio. */
#include "fem/reader/fem_inp_priv.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int grow_int(int **a, int n, int *cap)
{
    if (n < *cap) return 0;
    int nc = *cap ? 2 * *cap : 16;
    while (nc <= n) nc *= 2;
    int *p = realloc(*a, (size_t)nc * sizeof *p);
    if (!p) return -1;
    *a = p;
    *cap = nc;
    return 0;
}

int fem_inp_kw_material(fem_inp_reader *r)
{
    const char *name = fem_inp_param_get(r, "NAME");
    if (!name || !name[0]) return fem_inp_fail_kw(r, "*MATERIAL needs NAME=");
    if (fem_inp_params_check(r)) return r->err->code;
    int k = fem_model_add_material(r->m, name, 0, 0, 0, r->err);
    if (k < 0) return fem_inp_prefix_err(r, r->kw_file, r->kw_line);
    int c1 = r->cap_matl, c2 = r->cap_matl;
    if (grow_int(&r->mat_file, k, &c1) || grow_int(&r->mat_line, k, &c2)) return fh_fail(r->err, FH_EXIT_FAILED, "out of memory");
    r->cap_matl = c1;
    r->mat_file[k] = r->kw_file;
    r->mat_line[k] = r->kw_line;
    r->cur_mat = k;
    return 0;
}

/* The single data line of a material option; more lines would be a temperature table. */
static int one_line(fem_inp_reader *r, const char *what)
{
    int rc = fem_inp_next_data(r);
    if (rc < 0) return r->err->code;
    if (rc == 0) return fem_inp_fail_kw(r, "%s: expected a data line with %s", r->kw, what);
    return 0;
}

static int no_more_lines(fem_inp_reader *r, const char *why)
{
    int rc = fem_inp_next_data(r);
    if (rc < 0) return r->err->code;
    if (rc == 1) return fem_inp_fail(r, "%s", why);
    return 0;
}

static int need_material(fem_inp_reader *r)
{
    if (r->cur_mat < 0) return fem_inp_fail_kw(r, "%s must follow a *MATERIAL", r->kw);
    return 0;
}

int fem_inp_kw_elastic(fem_inp_reader *r)
{
    const char *type = fem_inp_param_get(r, "TYPE");
    if (type && strcasecmp(type, "ISOTROPIC") && strcasecmp(type, "ISO"))
        return fem_inp_fail_kw(r, "*ELASTIC, TYPE=%s: only isotropic elasticity is supported", type);
    if (need_material(r) || fem_inp_params_check(r) || one_line(r, "E, nu")) return r->err->code;
    fem_material *mt = &r->m->mat[r->cur_mat];
    double E, nu;
    if (fem_inp_need_fields(r, 2, "E, nu")) return r->err->code;
    if (fem_inp_fld_double(r, 0, "Young's modulus E", &E) || fem_inp_fld_double(r, 1, "Poisson's ratio nu", &nu)) return r->err->code;
    if (r->nfld > 3) return fem_inp_fail_fld(r, 3, "*ELASTIC takes E, nu[, temperature]");
    if (!(E > 0)) return fem_inp_fail_fld(r, 0, "Young's modulus must be positive, found %g", E);
    if (!(nu > -1 && nu < 0.5)) return fem_inp_fail_fld(r, 1, "Poisson's ratio must lie in (-1, 0.5), found %g", nu);
    if (no_more_lines(r, "temperature-dependent elasticity is not supported (one data line E, nu)")) return r->err->code;
    mt->E = E; mt->nu = nu; mt->has_elastic = 1;
    return 0;
}

int fem_inp_kw_density(fem_inp_reader *r)
{
    if (need_material(r) || fem_inp_params_check(r) || one_line(r, "the density")) return r->err->code;
    double rho;
    if (fem_inp_fld_double(r, 0, "the density", &rho)) return r->err->code;
    if (r->nfld > 2) return fem_inp_fail_fld(r, 2, "*DENSITY takes rho[, temperature]");
    if (rho < 0) return fem_inp_fail_fld(r, 0, "the density must not be negative, found %g", rho);
    if (no_more_lines(r, "temperature-dependent density is not supported (one data line)")) return r->err->code;
    r->m->mat[r->cur_mat].rho = rho;
    r->m->mat[r->cur_mat].has_density = 1;
    return 0;
}

/* Rayleigh damping of the material, C_e = alpha M_e + beta K_e (Abaqus' meaning; CalculiX
 * reads one *DAMPING for the whole model, which is the same for a one-material deck). */
int fem_inp_kw_damping(fem_inp_reader *r)
{
    if (need_material(r)) return r->err->code;
    if (fem_inp_param_get(r, "STRUCTURAL"))
        return fem_inp_fail_kw(r, "*DAMPING, STRUCTURAL= (hysteretic, for steady-state dynamics) is not supported: give Rayleigh ALPHA=, BETA=");
    if (fem_inp_param_get(r, "COMPOSITE")) return fem_inp_fail_kw(r, "*DAMPING, COMPOSITE= is not supported: give Rayleigh ALPHA=, BETA=");
    double alpha = 0, beta = 0;
    int ga, gb;
    if (fem_inp_param_double(r, "ALPHA", &alpha, &ga) || fem_inp_param_double(r, "BETA", &beta, &gb) || fem_inp_params_check(r))
        return r->err->code;
    if (!ga && !gb) return fem_inp_fail_kw(r, "*DAMPING needs ALPHA= and/or BETA= (Rayleigh C = alpha M + beta K)");
    if (alpha < 0 || beta < 0) return fem_inp_fail_kw(r, "*DAMPING: ALPHA and BETA must not be negative (found %g, %g)", alpha, beta);
    fem_material *mt = &r->m->mat[r->cur_mat];
    if (mt->has_damping) return fem_inp_fail_kw(r, "material %s has *DAMPING twice", mt->name);
    if (no_more_lines(r, "*DAMPING takes no data lines (ALPHA= and BETA= are parameters)")) return r->err->code;
    mt->damp_alpha = alpha;
    mt->damp_beta = beta;
    mt->has_damping = 1;
    return 0;
}

/* Starts a section of the given kind on the ELSET= of the keyword. */
static int section_start(fem_inp_reader *r, fem_seckind kind, int wants_material, fem_section *s, char *matname)
{
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->material = -1;
    s->line = r->kw_line;
    snprintf(s->file, sizeof s->file, "%s", r->paths[r->kw_file]);
    const char *es = fem_inp_param_get(r, "ELSET");
    if (!es || !es[0]) return fem_inp_fail_kw(r, "%s needs ELSET=", r->kw);
    if ((s->elset = fem_inp_find_elset(r, es, -1)) < 0) return r->err->code;
    matname[0] = '\0';
    if (wants_material) {
        const char *mn = fem_inp_param_get(r, "MATERIAL");
        if (!mn || !mn[0]) return fem_inp_fail_kw(r, "%s has no material: MATERIAL= is required", r->kw);
        if (strlen(mn) >= FEM_NAME_MAX) return fem_inp_fail_kw(r, "material name too long");
        strcpy(matname, mn);
    }
    return 0;
}

static int section_add(fem_inp_reader *r, const fem_section *s, const char *matname)
{
    int k = fem_model_add_section(r->m, s, r->err);
    if (k < 0) return fem_inp_prefix_err(r, r->kw_file, r->kw_line);
    if (k >= r->cap_secm) {
        int nc = r->cap_secm ? 2 * r->cap_secm : 16;
        while (nc <= k) nc *= 2;
        void *p = realloc(r->sec_mat, (size_t)nc * sizeof *r->sec_mat);
        if (!p) return fh_fail(r->err, FH_EXIT_FAILED, "out of memory");
        r->sec_mat = p;
        r->cap_secm = nc;
    }
    strcpy(r->sec_mat[k], matname);
    return 0;
}

int fem_inp_kw_shell_section(fem_inp_reader *r)
{
    fem_section s;
    char mat[FEM_NAME_MAX];
    if (section_start(r, FEM_SEC_SHELL, 1, &s, mat)) return r->err->code;
    const char *off = fem_inp_param_get(r, "OFFSET");
    double o;
    if (off && (sscanf(off, "%lf", &o) != 1 || o != 0))
        return fem_inp_fail_kw(r, "*SHELL SECTION, OFFSET=%s: only mid-surface shells (OFFSET=0) are supported", off);
    fem_inp_param_get(r, "SECTION INTEGRATION");
    if (fem_inp_params_check(r) || one_line(r, "the thickness")) return r->err->code;
    if (fem_inp_fld_double(r, 0, "the shell thickness", &s.thickness)) return r->err->code;
    if (!(s.thickness > 0)) return fem_inp_fail_fld(r, 0, "the shell thickness must be positive, found %g", s.thickness);
    if (no_more_lines(r, "*SHELL SECTION takes one data line (thickness)")) return r->err->code;
    return section_add(r, &s, mat);
}

typedef struct beam_shape_name { const char *name; fem_beam_shape shape; int ndims; const char *dims; } beam_shape_name;
static const beam_shape_name beam_shapes[] = {
    { "RECT", FEM_BEAM_RECT, 2, "a, b" },
    { "BOX", FEM_BEAM_BOX, 6, "a, b, t1, t2, t3, t4" },
    { "PIPE", FEM_BEAM_PIPE, 2, "r, t" },
    { "CIRC", FEM_BEAM_CIRC, 1, "r" },
    { "I", FEM_BEAM_I, 7, "l, h, b1, b2, t1, t2, t3" },
};

static int beam_n1(fem_inp_reader *r, fem_section *s)
{
    int rc = fem_inp_next_data(r);
    if (rc <= 0) return rc < 0 ? r->err->code : 0;
    double len2 = 0;
    if (fem_inp_need_fields(r, 3, "the n1 direction n1x, n1y, n1z")) return r->err->code;
    for (int k = 0; k < 3; k++) {
        if (fem_inp_fld_double(r, k, "a component of n1", &s->n1[k])) return r->err->code;
        len2 += s->n1[k] * s->n1[k];
    }
    if (r->nfld > 3) return fem_inp_fail_fld(r, 3, "the n1 line takes three values");
    if (!(len2 > 0)) return fem_inp_fail(r, "the n1 direction is zero");
    return no_more_lines(r, "*BEAM SECTION takes at most two data lines (dimensions, n1)");
}

int fem_inp_kw_beam_section(fem_inp_reader *r)
{
    fem_section s;
    char mat[FEM_NAME_MAX];
    if (section_start(r, FEM_SEC_BEAM, 1, &s, mat)) return r->err->code;
    const char *sh = fem_inp_param_get(r, "SECTION");
    if (!sh || !sh[0]) return fem_inp_fail_kw(r, "*BEAM SECTION needs SECTION= (RECT, BOX, PIPE, CIRC or I)");
    const beam_shape_name *b = NULL;
    for (size_t i = 0; i < sizeof beam_shapes / sizeof *beam_shapes; i++)
        if (!strcasecmp(beam_shapes[i].name, sh)) b = &beam_shapes[i];
    if (!b) return fem_inp_fail_kw(r, "beam section type %s is not supported (RECT, BOX, PIPE, CIRC, I)", sh);
    fem_inp_param_get(r, "TEMPERATURE");        /* Abaqus/CAE writes TEMPERATURE=GRADIENTS: no temperatures here */
    if (fem_inp_params_check(r) || one_line(r, b->dims)) return r->err->code;
    if (fem_inp_need_fields(r, b->ndims, b->dims)) return r->err->code;
    if (r->nfld > b->ndims) return fem_inp_fail_fld(r, b->ndims, "SECTION=%s takes %d dimensions (%s)", b->name, b->ndims, b->dims);
    for (int k = 0; k < b->ndims; k++) {
        if (fem_inp_fld_double(r, k, "a section dimension", &s.dims[k])) return r->err->code;
        int may_be_any = b->shape == FEM_BEAM_I && k == 0;   /* l: position of the origin */
        if (!may_be_any && !(s.dims[k] > 0)) return fem_inp_fail_fld(r, k, "section dimension must be positive, found %g", s.dims[k]);
    }
    s.shape = b->shape;
    s.ndims = b->ndims;
    s.n1[0] = 0; s.n1[1] = 0; s.n1[2] = -1;
    if (beam_n1(r, &s)) return r->err->code;
    return section_add(r, &s, mat);
}

int fem_inp_kw_mass(fem_inp_reader *r)
{
    fem_section s;
    char mat[FEM_NAME_MAX];
    if (section_start(r, FEM_SEC_MASS, 0, &s, mat) || fem_inp_params_check(r) || one_line(r, "the mass")) return r->err->code;
    if (fem_inp_fld_double(r, 0, "the mass", &s.mass)) return r->err->code;
    if (!(s.mass > 0)) return fem_inp_fail_fld(r, 0, "the mass must be positive, found %g", s.mass);
    if (r->nfld > 1) return fem_inp_fail_fld(r, 1, "*MASS takes one value");
    if (no_more_lines(r, "*MASS takes one data line")) return r->err->code;
    return section_add(r, &s, mat);
}

static int all_empty(const fem_inp_reader *r)
{
    for (int k = 0; k < r->nfld; k++) if (r->fld[k].s[0]) return 0;
    return 1;
}

/* SPRINGA: an (optional) empty first line, then the stiffness. SPRING2: "dof1, dof2",
 * then the stiffness. The kind comes from the elements already in the set. */
int fem_inp_kw_spring(fem_inp_reader *r)
{
    fem_section s;
    char mat[FEM_NAME_MAX];
    if (section_start(r, FEM_SEC_SPRING, 0, &s, mat) || fem_inp_params_check(r)) return r->err->code;
    const fem_set *es = &r->m->set[s.elset];
    if (!es->n) return fem_inp_fail_kw(r, "*SPRING: element set %s has no spring elements", es->name);
    fem_eltype t = r->m->elem[es->items[0]].type;
    if (t != FEM_EL_SPRINGA && t != FEM_EL_SPRING2) return fem_inp_fail_kw(r, "*SPRING: element set %s holds elements that are not springs", es->name);
    if (one_line(r, t == FEM_EL_SPRING2 ? "the DOFs i, j" : "the stiffness")) return r->err->code;
    if (t == FEM_EL_SPRING2) {
        if (fem_inp_need_fields(r, 2, "the DOFs i, j")) return r->err->code;
        if (fem_inp_fld_int(r, 0, "the DOF at node 1", &s.dof1) || fem_inp_fld_int(r, 1, "the DOF at node 2", &s.dof2)) return r->err->code;
        if (s.dof1 < 1 || s.dof1 > 6) return fem_inp_fail_fld(r, 0, "DOF must be 1..6, found %d", s.dof1);
        if (s.dof2 < 1 || s.dof2 > 6) return fem_inp_fail_fld(r, 1, "DOF must be 1..6, found %d", s.dof2);
        if (one_line(r, "the stiffness")) return r->err->code;
    } else if (all_empty(r)) {
        if (one_line(r, "the stiffness")) return r->err->code;
    }
    if (fem_inp_fld_double(r, 0, "the spring stiffness", &s.stiffness)) return r->err->code;
    if (!(s.stiffness > 0)) return fem_inp_fail_fld(r, 0, "the spring stiffness must be positive, found %g", s.stiffness);
    if (r->nfld > 1) return fem_inp_fail_fld(r, 1, "a linear spring takes one stiffness value");
    if (no_more_lines(r, "*SPRING: a linear spring takes one stiffness line")) return r->err->code;
    return section_add(r, &s, mat);
}
