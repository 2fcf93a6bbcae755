/* The .inp reader reads a correct deck to exactly what it says: tests/data/inp/all_keywords.inp
 * uses every keyword of the subset (mixed case, ids out of order with gaps, nested
 * *INCLUDE, a continued element line, GENERATE, sets of sets, *NSET from an ELSET), and
 * the expected values below are read off that file by hand. Smaller decks check one
 * feature each. */
#include "testlib.h"
#include "fem/reader/fem_inp.h"
#include "util/fh_math.h"
#include <stdlib.h>
#include <string.h>

typedef struct warns { int n; char last[2048]; char all[8192]; } warns;
static void on_warn(void *ctx, const char *msg)
{
    warns *w = ctx;
    w->n++;
    snprintf(w->last, sizeof w->last, "%s", msg);
    size_t l = strlen(w->all);
    snprintf(w->all + l, sizeof w->all - l, "%s\n", msg);
}

static int node_ix(const fem_model *m, int id) { return fem_model_node_index(m, id); }

static int set_has_node(const fem_model *m, const char *set, int id)
{
    int s = fem_model_find_set(m, set, 0), ix = node_ix(m, id);
    if (s < 0 || ix < 0) return 0;
    for (int i = 0; i < m->set[s].n; i++) if (m->set[s].items[i] == ix) return 1;
    return 0;
}

static void check_mesh(const fem_model *m)
{
    test_check(m->nnode == 8, "all_keywords_node_count", "%d", m->nnode);
    test_check(m->nelem == 7, "all_keywords_element_count", "%d", m->nelem);
    int n7 = node_ix(m, 7), n100 = node_ix(m, 100);
    test_check(n7 >= 0 && m->xyz[3 * n7] == 1.0 && m->xyz[3 * n7 + 1] == 2.0 && m->xyz[3 * n7 + 2] == 3.0,
               "node_fortran_exponent_and_spaces", NULL);
    test_check(node_ix(m, 8) < 0 && node_ix(m, 99) < 0 && n100 >= 0, "node_ids_with_gaps", NULL);
    int n6 = node_ix(m, 6);
    test_check(n6 >= 0 && m->xyz[3 * n6] == 2.0 && m->xyz[3 * n6 + 1] == 1.0, "nested_include_relative_to_including_file", NULL);
    int e3 = fem_model_element_index(m, 3);
    const int want3[4] = { 2, 3, 6, 5 };
    int ok = e3 >= 0 && m->elem[e3].type == FEM_EL_S4 && m->elem[e3].nn == 4;
    for (int k = 0; ok && k < 4; k++) ok = m->elem[e3].node[k] == node_ix(m, want3[k]);
    test_check(ok && m->elem[e3].line == 14, "element_continuation_line", "line %d", e3 >= 0 ? m->elem[e3].line : -1);
    int e41 = fem_model_element_index(m, 41), e10 = fem_model_element_index(m, 10);
    test_check(e41 >= 0 && m->elem[e41].type == FEM_EL_SPRING2 && e10 >= 0 && m->elem[e10].type == FEM_EL_S3,
               "element_types_case_insensitive", NULL);
    int gen = fem_model_find_set(m, "GEN", 0);
    test_check(gen >= 0 && m->set[gen].n == 3 && set_has_node(m, "gen", 1) && set_has_node(m, "gen", 3) && set_has_node(m, "gen", 5),
               "nset_generate", NULL);
    int sh = fem_model_find_set(m, "shells", 1);
    test_check(sh >= 0 && m->set[sh].n == 3, "elset_from_sets_with_trailing_comma", "%d", sh >= 0 ? m->set[sh].n : -1);
    int pn = fem_model_find_set(m, "platenodes", 0);
    ok = pn >= 0 && m->set[pn].n == 6;
    for (int id = 1; ok && id <= 6; id++) ok = set_has_node(m, "platenodes", id);
    test_check(ok, "nset_from_elset", "%d", pn >= 0 ? m->set[pn].n : -1);
    test_check(fem_model_find_set(m, "extra", 0) >= 0 && fem_model_find_set(m, "extra", 1) < 0, "node_and_element_sets_apart", NULL);
}

static void check_props(const fem_model *m)
{
    int s = fem_model_find_material(m, "STEEL");
    test_check(m->nmat == 1 && s >= 0 && m->mat[s].E == 2.1e11 && m->mat[s].nu == 0.3 && m->mat[s].rho == 7850.0,
               "material_elastic_density", NULL);
    test_check(m->nsec == 5, "section_count", "%d", m->nsec);
    int e1 = fem_model_element_index(m, 1), e20 = fem_model_element_index(m, 20);
    int e30 = fem_model_element_index(m, 30), e40 = fem_model_element_index(m, 40), e41 = fem_model_element_index(m, 41);
    int ok = 1;
    for (int e = 0; e < m->nelem; e++) ok = ok && m->elem[e].section >= 0;
    test_check(ok, "every_element_has_a_section", NULL);
    const fem_section *sh = &m->sec[m->elem[e1].section], *bm = &m->sec[m->elem[e20].section];
    test_check(sh->kind == FEM_SEC_SHELL && sh->thickness == 0.01 && sh->material == s, "shell_section", NULL);
    test_check(bm->kind == FEM_SEC_BEAM && bm->shape == FEM_BEAM_RECT && bm->ndims == 2 && bm->n1[0] == 0 && bm->n1[1] == 1 && bm->n1[2] == 0,
               "beam_section_rect_and_n1", NULL);
    test_close("beam_section_area_a_times_b", bm->props.A, 0.1 * 0.2, 1e-12);
    test_check(m->sec[m->elem[e30].section].mass == 250.0, "mass_section", NULL);
    const fem_section *sa = &m->sec[m->elem[e40].section], *s2 = &m->sec[m->elem[e41].section];
    test_check(sa->kind == FEM_SEC_SPRING && sa->stiffness == 1e6, "springa_blank_first_line", NULL);
    test_check(s2->kind == FEM_SEC_SPRING && s2->stiffness == 2e5 && s2->dof1 == 3 && s2->dof2 == 3, "spring2_dofs", NULL);
    /* rho t A for the two unit squares and the triangle (0,1,0) (1,1,0) (1,2,3) of area
     * sqrt(10)/2, rho A L for the 5 m beam, and the point mass */
    double want = 7850 * 0.01 * (2 + sqrt(10.0) / 2) + 7850 * 0.02 * 5 + 250;
    test_close("total_mass_closed_form", fem_model_total_mass(m), want, 1e-12);
}

static int has_bc(const fem_bc *bc, int n, int node, int a, int b, double v)
{
    for (int i = 0; i < n; i++)
        if (bc[i].node == node && bc[i].dof_first == a && bc[i].dof_last == b && bc[i].value == v) return 1;
    return 0;
}

static void check_steps(const fem_model *m)
{
    int ok = m->nbc == 5 && has_bc(m->bc, m->nbc, node_ix(m, 3), 1, 6, 0) && has_bc(m->bc, m->nbc, node_ix(m, 100), 1, 3, 0) &&
             has_bc(m->bc, m->nbc, node_ix(m, 7), 2, 2, 0.001);
    test_check(ok, "model_boundary_encastre_range_value", "nbc %d", m->nbc);
    test_check(m->nstep == 2, "step_count", "%d", m->nstep);
    if (m->nstep != 2) return;
    const fem_step *s = &m->step[0], *f = &m->step[1];
    test_check(s->type == FEM_STEP_STATIC && !strcmp(s->name, "load"), "static_step_named", "%s", s->name);
    test_check(s->ncload == 7, "cload_on_nset_every_node", "%d", s->ncload);
    ok = s->nbc == 2 && has_bc(s->bc, s->nbc, node_ix(m, 6), 1, 1, 0) && has_bc(s->bc, s->nbc, node_ix(m, 6), 5, 6, 0);
    test_check(ok, "step_boundary_xsymm_is_1_5_6", "nbc %d", s->nbc);
    ok = s->ndload == 3 && s->dload[0].kind == FEM_DLOAD_GRAV && s->dload[0].elset == -1 && s->dload[0].value == 9.81 &&
         s->dload[0].dir[2] == -1 && s->dload[0].dir[0] == 0;
    test_check(ok, "dload_grav_all_elements_direction_normalised", NULL);
    ok = s->ndload == 3 && s->dload[1].kind == FEM_DLOAD_P && s->dload[1].elset == fem_model_find_set(m, "plate", 1) &&
         s->dload[2].element == fem_model_element_index(m, 3) && s->dload[2].value == 50;
    test_check(ok, "dload_pressure_on_set_and_element", NULL);
    test_check(f->type == FEM_STEP_FREQUENCY && f->nev == 10 && f->fmin == 0.5 && f->fmax == 100 && !f->has_shift,
               "frequency_step", "nev %d", f->nev);
}

static void all_keywords(void)
{
    warns w = { 0 };
    fh_warn_sink sink = { on_warn, &w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read("tests/data/inp/all_keywords.inp", &sink, &m, &err);
    test_check(rc == 0 && m, "all_keywords_reads", "%s", err.msg);
    if (!m) return;
    test_check(w.n == 2 && strstr(w.all, "all_keywords.inp:5:") && strstr(w.all, "all_keywords.inp:64:"),
               "heading_and_node_print_warn_with_line", "%d warnings, last: %s", w.n, w.last);
    check_mesh(m);
    check_props(m);
    check_steps(m);
    fem_model_free(m);
}

/* Generated ranges may cross gaps in the numbering: those ids are skipped with a warning. */
static void generate_over_gaps(void)
{
    const char *deck =
        "*NODE\n1,0,0,0\n2,1,0,0\n5,2,0,0\n7,3,0,0\n"
        "*NSET, NSET=odd, GENERATE\n1, 7, 2\n"
        "*NSET, NSET=all\n odd , 2\n";
    warns w = { 0 };
    fh_warn_sink sink = { on_warn, &w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(deck, "gaps.inp", &sink, &m, &err);
    int s = m ? fem_model_find_set(m, "odd", 0) : -1, a = m ? fem_model_find_set(m, "ALL", 0) : -1;
    test_check(rc == 0 && s >= 0 && m->set[s].n == 3 && a >= 0 && m->set[a].n == 4, "generate_skips_missing_ids", "%s", err.msg);
    test_check(w.n == 1 && strstr(w.last, "gaps.inp:7:"), "generate_gap_warning_names_line", "%s", w.last);
    fem_model_free(m);
    /* a range two billion wide is walked through the ids that exist, in increasing order */
    const char *wide = "*NODE\n2000000000,0,0,0\n7,1,0,0\n3,2,0,0\n4,3,0,0\n*NSET, NSET=w, GENERATE\n3, 2000000000, 4\n";
    m = NULL;
    rc = fem_inp_read_string(wide, "wide.inp", NULL, &m, &err);
    s = m ? fem_model_find_set(m, "w", 0) : -1;
    test_check(rc == 0 && s >= 0 && m->set[s].n == 2 && m->node_id[m->set[s].items[0]] == 3 && m->node_id[m->set[s].items[1]] == 7,
               "generate_huge_range_fast_and_ordered", "%s", err.msg);
    fem_model_free(m);
}

/* Keywords and parameters in any case and spacing; CRLF line ends; comments anywhere. */
static void case_and_spacing(void)
{
    const char *deck =
        "**comment\r\n*nOdE ,  NsEt = Top\r\n1, 0, 0, 0\r\n** between data lines\r\n2, 1, 0, 0\r\n"
        "*eLeMeNt, TyPe=b31, eLsEt=BARS\r\n1, 1, 2\r\n"
        "*material, name=m\r\n*elastic, type=isotropic\r\n1e9, 0.25\r\n"
        "*beam section, elset=bars, material=M, section=circ\r\n0.05\r\n"
        "*boundary\r\ntop, pinned\r\n"
        "*step\r\n*static\r\n0.1, 1.\r\n*cload, op=mod\r\n2, 2, 1.\r\n*end   step\r\n";
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(deck, "case.inp", NULL, &m, &err);
    test_check(rc == 0 && m && m->nnode == 2 && m->nelem == 1 && m->nstep == 1 && m->step[0].ncload == 1 && m->nbc == 2,
               "keywords_any_case_crlf_comments", "%s", err.msg);
    test_close("circ_section_area_pi_r2", m ? m->sec[0].props.A : NAN, FH_PI * 0.05 * 0.05, 1e-12);
    fem_model_free(m);
    m = NULL;
    rc = fem_inp_read_string("\xEF\xBB\xBF*NODE\r\n1, 0, 0, 0\r\n", "bom.inp", NULL, &m, &err);
    test_check(rc == 0 && m && m->nnode == 1, "utf8_byte_order_mark_skipped", "%s", err.msg);
    fem_model_free(m);
}

/* A long element line continued over several lines and a model built in code. */
static void building_in_code(void)
{
    fh_error err = { 0 };
    fem_model *m = fem_model_new();
    int ok = fem_model_add_node(m, 10, 0, 0, 0, &err) == 0 && fem_model_add_node(m, 3, 1, 0, 0, &err) == 1;
    ok = ok && fem_model_add_node(m, 3, 2, 0, 0, &err) < 0 && strstr(err.msg, "duplicate node id 3");
    int ids[2] = { 3, 10 }, bad[2] = { 3, 11 };
    ok = ok && fem_model_add_element(m, 5, FEM_EL_B31, ids, 2, &err) == 0;
    ok = ok && fem_model_add_element(m, 6, FEM_EL_B31, bad, 2, &err) < 0 && strstr(err.msg, "node 11");
    int s = fem_model_add_set(m, "A", 0, &err);
    ok = ok && s == 0 && fem_model_add_set(m, "a", 0, &err) == 0 && fem_model_add_set(m, "a", 1, &err) == 1;
    ok = ok && fem_set_add(&m->set[0], 1) == 1 && fem_set_add(&m->set[0], 1) == 0 && m->set[0].n == 1;
    test_check(ok, "model_api_ids_sets_duplicates", "%s", err.msg);
    /* many set members stay unique and ordered */
    for (int i = 0; i < 100000; i++) fem_set_add(&m->set[1], (i * 7919) % 50000);
    test_check(m->set[1].n == 50000 && m->set[1].items[0] == 0 && m->set[1].items[1] == 7919, "large_set_unique_in_order", "%d", m->set[1].n);
    fem_model_free(m);
}

/* A deck in Abaqus/CAE's layout (one *PART, one *INSTANCE without transform, names
 * qualified by the instance, INSTANCE= on assembly sets) reads as the flat model. */
static void cae_single_part(void)
{
    warns w = { 0 };
    fh_warn_sink sink = { on_warn, &w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read("tests/data/inp/cae_part.inp", &sink, &m, &err);
    test_check(rc == 0 && m, "cae_part_reads", "%s", err.msg);
    if (!m) return;
    test_check(m->nnode == 6 && m->nelem == 2 && m->nsec == 1 && m->elem[0].section == 0 && m->elem[1].section == 0,
               "cae_part_mesh_and_section", "nodes %d elements %d", m->nnode, m->nelem);
    const fem_step *s0 = m->nstep ? &m->step[0] : NULL;
    test_check(m->nbc == 0 && s0 && s0->nbc == 2 && s0->bc[0].node == fem_model_node_index(m, 1) && s0->bc[1].node == fem_model_node_index(m, 4) &&
               s0->bc[0].dof_first == 1 && s0->bc[0].dof_last == 6, "cae_part_assembly_nset_with_instance", "nbc %d", s0 ? s0->nbc : -1);
    int ok = m->nstep == 2 && m->step[0].ncload == 3 && m->step[0].cload[0].node == fem_model_node_index(m, 3) &&
             m->step[0].cload[0].value == -50 && m->step[0].ndload == 1 && m->step[0].dload[0].elset == -1;
    test_check(ok, "cae_part_qualified_node_and_whole_model_gravity", NULL);
    test_check(m->nstep == 2 && m->step[1].type == FEM_STEP_FREQUENCY && m->step[1].nev == 6 && !strcmp(m->step[1].name, "Modes"),
               "cae_part_frequency_step_with_cae_parameters", NULL);
    test_check(w.n == 5, "cae_part_output_requests_warn", "%d warnings, last: %s", w.n, w.last);
    test_close("cae_part_total_mass", fem_model_total_mass(m), 7850 * 0.01 * 2.0, 1e-12);
    fem_model *f = NULL;
    rc = fem_inp_read("tests/data/inp/flat_equivalent.inp", NULL, &f, &err);
    ok = rc == 0 && f && f->nnode == m->nnode && f->nelem == m->nelem && f->nstep == m->nstep;
    for (int i = 0; ok && i < m->nnode; i++)
        ok = f->node_id[i] == m->node_id[i] && !memcmp(f->xyz + 3 * i, m->xyz + 3 * i, 3 * sizeof(double));
    for (int e = 0; ok && e < m->nelem; e++)
        ok = f->elem[e].type == m->elem[e].type && !memcmp(f->elem[e].node, m->elem[e].node, sizeof m->elem[e].node);
    for (int k = 0; ok && k < m->nstep; k++) {
        const fem_step *a = &m->step[k], *b = &f->step[k];
        ok = a->type == b->type && a->nbc == b->nbc && a->ncload == b->ncload && a->ndload == b->ndload && a->nev == b->nev &&
             !strcmp(a->name, b->name);
        for (int i = 0; ok && i < a->nbc; i++)
            ok = a->bc[i].node == b->bc[i].node && a->bc[i].dof_first == b->bc[i].dof_first &&
                 a->bc[i].dof_last == b->bc[i].dof_last && a->bc[i].value == b->bc[i].value;
        for (int i = 0; ok && i < a->ncload; i++)
            ok = a->cload[i].node == b->cload[i].node && a->cload[i].dof == b->cload[i].dof && a->cload[i].value == b->cload[i].value;
    }
    test_check(ok, "cae_part_reads_as_its_flat_equivalent", "%s", err.msg);
    fem_model_free(f);
    fem_model_free(m);
}

/* An included file may hold data lines only, continuing the keyword before *INCLUDE. */
static void data_only_include(void)
{
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read("tests/data/inp/data_include.inp", NULL, &m, &err);
    int all = m ? fem_model_find_set(m, "ALL", 0) : -1;
    test_check(rc == 0 && m && m->nnode == 4 && all >= 0 && m->set[all].n == 4 && m->nelem == 1 && m->elem[0].section == 0,
               "include_of_data_lines_only", "%s", err.msg);
    fem_model_free(m);
}

int main(void)
{
    test_plan(48);
    data_only_include();
    cae_single_part();
    all_keywords();
    generate_over_gaps();
    case_and_spacing();
    building_in_code();
    return test_summary();
}
