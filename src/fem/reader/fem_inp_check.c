/* The end-of-deck checks of the .inp reader, which need everything read first: an open
 * *STEP, sections resolved against their materials, each element given exactly one
 * section of a kind that fits its type, beam section properties computed, every element
 * covered, and the gmsh warnings (CPS read as shells, T3D2 skipped). */
#include "fem/reader/fem_inp_priv.h"
#include "fem/elements/fem_element.h"
#include "util/fh_math.h"
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int sec_fail(fem_inp_reader *r, const fem_section *s, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int sec_fail(fem_inp_reader *r, const fem_section *s, const char *fmt, ...)
{
    char msg[1800];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return fh_fail(r->err, FH_EXIT_BADINPUT, "%s:%d: %s", s->file, s->line, msg);
}

static const char *type_name(const fem_inp_reader *r, int e)
{
    return r->block[r->elem_block[e]].type;
}

static int elem_file(const fem_inp_reader *r, int e) { return r->block[r->elem_block[e]].file; }

static int resolve_materials(fem_inp_reader *r)
{
    fem_model *m = r->m;
    for (int i = 0; i < m->nsec; i++) {
        fem_section *s = &m->sec[i];
        if (s->kind != FEM_SEC_SHELL && s->kind != FEM_SEC_BEAM) continue;
        s->material = fem_model_find_material(m, r->sec_mat[i]);
        if (s->material < 0) return sec_fail(r, s, "unknown material %s (no *MATERIAL, NAME=%s)", r->sec_mat[i], r->sec_mat[i]);
        const fem_material *mt = &m->mat[s->material];
        if (!mt->has_elastic)
            return sec_fail(r, s, "material %s (%s:%d) has no *ELASTIC", mt->name,
                            r->paths[r->mat_file[s->material]], r->mat_line[s->material]);
    }
    return 0;
}

static int kind_fits(fem_seckind k, fem_eltype t)
{
    switch (k) {
    case FEM_SEC_SHELL: return t == FEM_EL_S4 || t == FEM_EL_S3;
    case FEM_SEC_BEAM: return t == FEM_EL_B31;
    case FEM_SEC_MASS: return t == FEM_EL_MASS;
    case FEM_SEC_SPRING: return t == FEM_EL_SPRINGA || t == FEM_EL_SPRING2;
    }
    return 0;
}

static const char *kind_name(fem_seckind k)
{
    static const char *const n[] = { "*SHELL SECTION", "*BEAM SECTION", "*MASS", "*SPRING" };
    return n[k];
}

/* Gives each element its section, in the order the sections were written. */
static int assign_sections(fem_inp_reader *r)
{
    fem_model *m = r->m;
    for (int e = 0; e < m->nelem; e++) m->elem[e].section = -1;
    for (int i = 0; i < m->nsec; i++) {
        const fem_section *s = &m->sec[i];
        const fem_set *es = &m->set[s->elset];
        for (int j = 0; j < r->ngin; j++)
            if (r->gin[j].set == s->elset)
                return sec_fail(r, s, "element set %s holds T3D2 element %d: truss elements are not supported "
                                "(they are skipped only when no section covers them)", es->name, r->ghost[r->gin[j].ghost].id);
        for (int j = 0; j < es->n; j++) {
            fem_element *el = &m->elem[es->items[j]];
            if (el->section >= 0 && el->section != i) {
                const fem_section *o = &m->sec[el->section];
                return sec_fail(r, s, "element %d already has a section (%s:%d); an element takes one section", el->id, o->file, o->line);
            }
            if (!kind_fits(s->kind, el->type))
                return sec_fail(r, s, "%s cannot apply to element %d of type %s (element set %s)", kind_name(s->kind), el->id, type_name(r, es->items[j]), es->name);
            if (el->type == FEM_EL_SPRING2 && !s->dof1)
                return sec_fail(r, s, "SPRING2 element %d needs the DOFs i, j, which this *SPRING (written for SPRINGA) does not give", el->id);
            if (el->type == FEM_EL_SPRINGA && s->dof1)
                return sec_fail(r, s, "SPRINGA element %d acts along its axis: this *SPRING (written for SPRING2, with DOFs) cannot apply", el->id);
            el->section = i;
        }
    }
    return 0;
}

static int beam_props(fem_inp_reader *r)
{
    fem_model *m = r->m;
    for (int i = 0; i < m->nsec; i++) {
        fem_section *s = &m->sec[i];
        if (s->kind != FEM_SEC_BEAM) continue;
        if (fem_beam_section_props(s->shape, s->dims, s->ndims, m->mat[s->material].nu, &s->props, r->err)) {
            fh_error_prefix(r->err, "%s:%d: ", s->file, s->line);
            r->err->code = FH_EXIT_BADINPUT;
            return FH_EXIT_BADINPUT;
        }
    }
    return 0;
}

static int every_element_covered(fem_inp_reader *r)
{
    fem_model *m = r->m;
    for (int e = 0; e < m->nelem; e++) {
        if (m->elem[e].section >= 0) continue;
        const fem_inp_block *b = &r->block[r->elem_block[e]];
        const char *hint = m->elem[e].type == FEM_EL_S4 || m->elem[e].type == FEM_EL_S3 ? "*SHELL SECTION"
                         : m->elem[e].type == FEM_EL_B31 ? "*BEAM SECTION"
                         : m->elem[e].type == FEM_EL_MASS ? "*MASS" : "*SPRING";
        return fem_inp_fail_at(r, elem_file(r, e), m->elem[e].line, "element %d (%s) has no section: give an element set holding it a %s",
                           m->elem[e].id, b->type, hint);
    }
    return 0;
}

static void gmsh_warnings(fem_inp_reader *r)
{
    for (int i = 0; i < r->nblock; i++) {
        const fem_inp_block *b = &r->block[i];
        if (b->ghost && b->count)
            fem_inp_warn_at(r, b->file, b->line, "%d %s elements skipped (no section; their element sets still give node sets)", b->count, b->type);
        if (b->cps && b->count)
            fem_inp_warn_at(r, b->file, b->line, "%d %s elements (plane stress) read as %s shells under their *SHELL SECTION",
                        b->count, b->type, b->type[3] == '4' ? "S4" : "S3");
    }
}

/* Warp of an S4: the quad split into two triangles along one diagonal, the angle between
 * their normals, the larger over the two diagonals (the warp angle of OptiStruct's CQUAD4
 * check). A flat quad has 0. The bilinear MITC4 tolerates mild warp, but its mid-surface is
 * then a twisted (hyperbolic) patch that no flat plate of the real structure has, and a node
 * typed with a wrong coordinate shows up exactly like this. Warned above 30 degrees and
 * refused above 60 (the same tool's warning and error bounds). */
#define S4_WARP_WARN_DEG 30.0
#define S4_WARP_ERROR_DEG 60.0

static double tri_normal_angle(const double *a, const double *b, const double *c, const double *d)
{
    /* triangles (a, b, c) and (a, c, d) */
    double u[3], v[3], w[3], n1[3], n2[3];
    for (int k = 0; k < 3; k++) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; w[k] = d[k] - a[k]; }
    n1[0] = u[1] * v[2] - u[2] * v[1]; n1[1] = u[2] * v[0] - u[0] * v[2]; n1[2] = u[0] * v[1] - u[1] * v[0];
    n2[0] = v[1] * w[2] - v[2] * w[1]; n2[1] = v[2] * w[0] - v[0] * w[2]; n2[2] = v[0] * w[1] - v[1] * w[0];
    double l1 = sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
    double l2 = sqrt(n2[0] * n2[0] + n2[1] * n2[1] + n2[2] * n2[2]);
    if (!(l1 > 0) || !(l2 > 0)) return 0;   /* degenerate: the element routine says so */
    double c12 = (n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2]) / (l1 * l2);
    return acos(c12 > 1 ? 1 : c12 < -1 ? -1 : c12) * 180 / FH_PI;
}

static int check_warp(fem_inp_reader *r)
{
    const fem_model *m = r->m;
    int nwarn = 0;
    for (int e = 0; e < m->nelem; e++) {
        const fem_element *el = &m->elem[e];
        if (el->type != FEM_EL_S4) continue;
        const double *x[4];
        for (int k = 0; k < 4; k++) x[k] = &m->xyz[3 * el->node[k]];
        double w1 = tri_normal_angle(x[0], x[1], x[2], x[3]), w2 = tri_normal_angle(x[1], x[2], x[3], x[0]);
        double warp = w1 > w2 ? w1 : w2;
        if (warp > S4_WARP_ERROR_DEG)
            return fem_inp_fail_at(r, elem_file(r, e), el->line, "element %d: S4 element is warped by %.1f degrees "
                                   "(the angle between its two triangles' normals; at most %g allowed): check its "
                                   "nodes' coordinates", el->id, warp, S4_WARP_ERROR_DEG);
        if (warp > S4_WARP_WARN_DEG && nwarn++ < 10)
            fem_inp_warn_at(r, elem_file(r, e), el->line, "element %d: S4 element is warped by %.1f degrees (above %g "
                            "the twisted element is stiffer than the plate it stands for)", el->id, warp, S4_WARP_WARN_DEG);
    }
    return 0;
}

int fem_inp_finish(fem_inp_reader *r)
{
    if (r->cur_step >= 0)
        return fem_inp_fail_at(r, r->step_file, r->m->step[r->cur_step].line, "step %s has no *END STEP", r->m->step[r->cur_step].name);
    if (fem_inp_part_finish(r) || resolve_materials(r) || assign_sections(r) || beam_props(r) || every_element_covered(r)
        || check_warp(r)) return r->err->code;
    gmsh_warnings(r);
    return 0;
}
