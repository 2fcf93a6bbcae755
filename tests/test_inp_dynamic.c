/* The .inp reader reads the transient keywords to what the Abaqus and CalculiX manuals
 * say they mean: the two peer-check decks of tests/data/transient/ (run unchanged by
 * CalculiX) read to the values written in them, and small decks check one rule each
 * (amplitude tables and their interpolation, defaults of *DYNAMIC and *MODAL DYNAMIC,
 * modal damping carried to later steps, which output requests become probe sets and
 * which warn). Expected values are read off the decks by hand; amplitude values between
 * points are the linear interpolation computed here from the two points. */
#include "util/fh_math.h"
#include "testlib.h"
#include "fem/reader/fem_inp.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct warns { int n; char all[8192]; } warns;
static void on_warn(void *ctx, const char *msg)
{
    warns *w = ctx;
    w->n++;
    size_t l = strlen(w->all);
    snprintf(w->all + l, sizeof w->all - l, "%s%s", l ? " | " : "", msg);
}

static fem_model *read_str(const char *deck, warns *w)
{
    fh_warn_sink sink = { on_warn, w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    if (fem_inp_read_string(deck, "d.inp", &sink, &m, &err)) printf("# read failed: %s\n", err.msg);
    return m;
}

static int all_cloads(const fem_step *s, int dof, double v, int amp)
{
    int ok = s->ncload > 0;
    for (int i = 0; i < s->ncload; i++) ok = ok && s->cload[i].dof == dof && s->cload[i].value == v && s->cload[i].amplitude == amp;
    return ok;
}

/* The coarse bridge under a lift force by mode superposition (15 checks). */
static void bridge_deck(void)
{
    warns w = { 0 };
    fh_warn_sink sink = { on_warn, &w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read("tests/data/transient/bridge_modal_dynamic.inp", &sink, &m, &err);
    test_check(rc == 0 && m, "bridge_modal_dynamic_reads", "%s", err.msg);
    if (!m) { for (int i = 0; i < 14; i++) test_skip("bridge_modal_dynamic_detail", "deck not read"); return; }
    test_check(w.n == 0, "bridge_modal_dynamic_no_warnings", "%d: %s", w.n, w.all);
    test_check(m->nnode == 3936 && m->nstep == 3, "bridge_mesh_included_and_three_steps", "nodes %d steps %d", m->nnode, m->nstep);
    const fem_step *f = &m->step[1], *d = &m->step[2];
    int trolley = fem_model_find_set(m, "TROLLEY", 0), S = fem_model_find_set(m, "S", 0), lift = fem_model_find_amplitude(m, "lift");
    test_check(f->type == FEM_STEP_FREQUENCY && f->nev == 20 && f->ncload == 5 && all_cloads(f, 3, 0.0, -1),
               "frequency_step_with_zero_load_for_ccx", "nev %d ncload %d", f->nev, f->ncload);
    test_check(d->type == FEM_STEP_MODAL_DYNAMIC, "modal_dynamic_step_type", NULL);
    test_check(d->dt == 1e-3 && d->t_end == 1.0, "modal_dynamic_dt_and_period", "dt %g t_end %g", d->dt, d->t_end);
    test_check(d->nev == 20, "modal_dynamic_takes_nev_of_the_last_frequency_step", "nev %d", d->nev);
    const fem_modal_damping *md = &d->modal_damping;
    test_check(!md->rayleigh && md->nrange == 1 && md->first[0] == 1 && md->last[0] == 20 && md->ratio[0] == 0.02,
               "modal_damping_ratio_table", "nrange %d", md->nrange);
    test_check(lift >= 0 && m->namp == 1 && m->amp[lift].n == 3, "amplitude_defined_in_the_step", "namp %d", m->namp);
    test_check(d->ncload == 5 && all_cloads(d, 3, -4000.0, lift), "cload_with_amplitude_on_every_trolley_node", "ncload %d", d->ncload);
    int ok = trolley >= 0 && d->ncload == m->set[trolley].n;
    for (int i = 0; ok && i < d->ncload; i++) ok = d->cload[i].node == m->set[trolley].items[i];
    test_check(ok, "cload_nodes_are_the_trolley_set", NULL);
    test_check(d->nprint == 1 && S >= 0 && d->print_sets[0] == S && d->print_frequency == 0, "node_print_set_S", "nprint %d", d->nprint);
    const fem_amplitude *A = lift >= 0 ? &m->amp[lift] : NULL;
    test_close("lift_amplitude_half_way_up_the_ramp", fem_amplitude_value(A, 0.05), 0.5, 1e-12);
    test_close("lift_amplitude_held_after_the_ramp", fem_amplitude_value(A, 0.5), 1.0, 1e-12);
    test_close("lift_amplitude_held_beyond_the_table", fem_amplitude_value(A, 2.0), 1.0, 1e-12);
    fem_model_free(m);
}

/* The cantilever under a direct *DYNAMIC step (12 checks). */
static void beam_deck(void)
{
    warns w = { 0 };
    fh_warn_sink sink = { on_warn, &w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read("tests/data/transient/beam_dynamic.inp", &sink, &m, &err);
    test_check(rc == 0 && m && w.n == 0, "beam_dynamic_reads_without_warnings", "%s %s", err.msg, w.all);
    if (!m) { for (int i = 0; i < 11; i++) test_skip("beam_dynamic_detail", "deck not read"); return; }
    test_check(m->nnode == 41 && m->nelem == 40 && m->nstep == 1 && m->nbc == 2, "beam_mesh_and_model_supports", "nbc %d", m->nbc);
    const fem_step *d = &m->step[0];
    test_check(d->type == FEM_STEP_DYNAMIC && d->dt == 1e-3 && d->t_end == 1.0, "dynamic_step_dt_and_period", NULL);
    test_check(d->has_alpha && d->hht_alpha == -0.05, "dynamic_alpha_given", "%g", d->hht_alpha);
    const fem_material *mt = &m->mat[0];
    test_check(mt->has_damping && mt->damp_alpha == 2.0 && mt->damp_beta == 1e-4, "material_rayleigh_damping", NULL);
    int base = fem_model_find_amplitude(m, "BASE"), force = fem_model_find_amplitude(m, "force");
    int root = fem_model_node_index(m, 1), tip = fem_model_node_index(m, 41);
    test_check(d->nbc == 1 && d->bc[0].node == root && d->bc[0].dof_first == 3 && d->bc[0].dof_last == 3 &&
               d->bc[0].value == 0.002 && d->bc[0].amplitude == base && base >= 0, "enforced_root_motion_with_amplitude", NULL);
    int ok = 1;
    for (int i = 0; i < m->nbc; i++) ok = ok && m->bc[i].amplitude == -1;
    test_check(ok, "model_supports_without_amplitude", NULL);
    test_check(d->ncload == 1 && d->cload[0].node == tip && all_cloads(d, 3, 20.0, force) && force >= 0, "tip_force_with_amplitude", NULL);
    int tips = fem_model_find_set(m, "TIP", 0);
    test_check(d->nprint == 1 && d->print_sets[0] == tips, "node_print_set_tip", NULL);
    test_check(force >= 0 && m->amp[force].n == 101 && base >= 0 && m->amp[base].n == 101, "amplitude_tables_four_pairs_a_line",
               "%d %d", force >= 0 ? m->amp[force].n : -1, base >= 0 ? m->amp[base].n : -1);
    /* halfway between the table's first two points, 0 and sin(2 pi 8 0.005) */
    double want = 0.5 * sin(2 * FH_PI * 8 * 0.005);
    test_close("force_amplitude_between_points", fem_amplitude_value(force >= 0 ? &m->amp[force] : NULL, 0.0025), want, 1e-5);
    test_close("base_amplitude_back_to_zero", fem_amplitude_value(base >= 0 ? &m->amp[base] : NULL, 0.9), 0.0, 1e-12);
    fem_model_free(m);
}

#define HEAD "*NODE, NSET=all\n1, 0, 0, 0\n2, 1, 0, 0\n*NSET, NSET=tip\n2\n"

/* Amplitude forms: EQUALLY SPACED, SHIFTX/SHIFTY, TOTAL TIME after frequency steps (5 checks). */
static void amplitude_forms(void)
{
    warns w = { 0 };
    fem_model *m = read_str(HEAD
        "*AMPLITUDE, NAME=eq, DEFINITION=EQUALLY SPACED, FIXED INTERVAL=0.5, BEGIN=1.\n0., 2., 4.\n6.\n"
        "*AMPLITUDE, NAME=sh, SHIFTX=1., SHIFTY=-1.\n0., 0., 2., 4.\n"
        "*AMPLITUDE, NAME=tt, TIME=TOTAL TIME, DEFINITION=TABULAR, VALUE=RELATIVE, SMOOTH=0.\n0., 0., 1., 1.\n"
        "*STEP\n*FREQUENCY\n5\n*END STEP\n"
        "*STEP\n*DYNAMIC, DIRECT\n0.1, 1.\n*CLOAD, AMPLITUDE=tt\ntip, 3, 1.\n*END STEP\n", &w);
    test_check(m && m->namp == 3 && w.n == 0, "amplitude_forms_read", "%s", w.all);
    if (!m) { for (int i = 0; i < 4; i++) test_skip("amplitude_forms_detail", "not read"); return; }
    const fem_amplitude *eq = &m->amp[0], *sh = &m->amp[1];
    test_check(eq->n == 4 && eq->t[0] == 1.0 && eq->t[3] == 2.5 && eq->a[3] == 6.0, "equally_spaced_from_begin", "n %d", eq->n);
    test_close("equally_spaced_interpolates", fem_amplitude_value(eq, 1.25), 1.0, 1e-12);
    test_check(sh->t[0] == 1.0 && sh->t[1] == 3.0 && sh->a[0] == -1.0 && sh->a[1] == 3.0, "shiftx_shifty_move_the_points", NULL);
    test_check(m->step[1].cload[0].amplitude == 2, "total_time_accepted_after_frequency_steps_only", NULL);
    fem_model_free(m);
}

/* *DYNAMIC without DIRECT or ALPHA, *MODAL DYNAMIC without *FREQUENCY (6 checks). */
static void procedure_defaults(void)
{
    warns w = { 0 };
    fem_model *m = read_str(HEAD
        "*STEP\n*DYNAMIC\n0.01\n*END STEP\n"
        "*STEP\n*DYNAMIC, ALPHA=-0.3333334\n0.02, 2., 1e-5, 0.1\n*END STEP\n"
        "*STEP\n*MODAL DYNAMIC\n, 0.5\n*END STEP\n", &w);
    test_check(m && m->nstep == 3, "procedure_defaults_read", NULL);
    if (!m) { for (int i = 0; i < 5; i++) test_skip("procedure_defaults_detail", "not read"); return; }
    const fem_step *a = &m->step[0], *b = &m->step[1], *c = &m->step[2];
    test_check(a->dt == 0.01 && a->t_end == 1.0, "dynamic_period_defaults_to_one", "t_end %g", a->t_end);
    test_check(!a->has_alpha && a->hht_alpha == -0.05, "dynamic_alpha_defaults_to_minus_0_05", "%g", a->hht_alpha);
    test_check(w.n == 1 && strstr(w.all, "d.inp:7:") && strstr(w.all, "automatic incrementation"), "automatic_incrementation_warned_once",
               "%d: %s", w.n, w.all);
    test_check(b->has_alpha && b->hht_alpha == -1.0 / 3.0 && b->dt == 0.02 && b->t_end == 2.0, "alpha_a_hair_below_minus_one_third_taken_as_it", NULL);
    test_check(c->type == FEM_STEP_MODAL_DYNAMIC && c->dt == 0.5 && c->t_end == 0.5 && c->nev == 0 && c->modal_damping.nrange == 0 &&
               !c->modal_damping.rayleigh, "modal_dynamic_without_frequency_and_increment", "dt %g nev %d", c->dt, c->nev);
    fem_model_free(m);
}

/* *MODAL DAMPING: Rayleigh, carried on to later modal steps, replaced by a new one (6 checks). */
static void modal_damping_carried(void)
{
    warns w = { 0 };
    fem_model *m = read_str(HEAD
        "*STEP\n*FREQUENCY\n8, 0.5, 200.\n*MODAL DAMPING, RAYLEIGH\n,, 0.5, 2.e-4\n*END STEP\n"
        "*STEP\n*MODAL DYNAMIC, DIRECT\n0.001, 0.1\n*END STEP\n"
        "*STEP\n*MODAL DAMPING, MODAL=DIRECT\n1, , 0.05\n2, 8, 0.01\n*MODAL DYNAMIC\n0.001, 0.1\n*END STEP\n"
        "*STEP\n*MODAL DYNAMIC\n0.001, 0.1\n*MODAL DAMPING, RAYLEIGH\n1, 8, 0., 1e-3\n*END STEP\n", &w);
    test_check(m && m->nstep == 4 && w.n == 0, "modal_damping_decks_read", "%s", w.all);
    if (!m) { for (int i = 0; i < 5; i++) test_skip("modal_damping_detail", "not read"); return; }
    const fem_modal_damping *a = &m->step[1].modal_damping, *b = &m->step[2].modal_damping, *c = &m->step[3].modal_damping;
    test_check(a->rayleigh && a->alpha == 0.5 && a->beta == 2e-4, "rayleigh_from_a_frequency_step_carried_on", NULL);
    test_check(m->step[1].nev == 8 && m->step[1].fmin == 0.5 && m->step[1].fmax == 200.0, "modal_dynamic_takes_the_frequency_request", NULL);
    test_check(!b->rayleigh && b->nrange == 2 && b->first[0] == 1 && b->last[0] == 1 && b->ratio[0] == 0.05 &&
               b->first[1] == 2 && b->last[1] == 8 && b->ratio[1] == 0.01, "ratio_table_before_the_procedure_last_mode_default", NULL);
    test_check(c->rayleigh && c->alpha == 0 && c->beta == 1e-3 && c->nrange == 0, "rayleigh_after_the_procedure_replaces", NULL);
    test_check(m->step[3].nev == 8, "nev_from_the_last_frequency_step_two_steps_back", NULL);
    fem_model_free(m);
}

/* Output requests: probe sets in dynamic steps, warnings elsewhere (8 checks). */
static void output_requests(void)
{
    warns w = { 0 };
    fem_model *m = read_str(HEAD
        "*NSET, NSET=root\n1\n"
        "*STEP\n*STATIC\n*NODE PRINT, NSET=tip\nU\n*END STEP\n"                         /* 8-12: warns */
        "*NODE PRINT, NSET=tip\nU\n"                                                    /* 13: between steps, warns */
        "*STEP\n*NODE PRINT, NSET=root\nU\n*STATIC\n*END STEP\n"                         /* 15: dropped, warns */
        "*STEP\n*NODE PRINT, NSET=root, FREQUENCY=5\nU, RF\n*DYNAMIC, DIRECT\n0.01, 1.\n" /* 20: RF warns */
        "*OUTPUT, HISTORY\n*NODE OUTPUT, NSET=tip, FREQUENCY=5\nV, A\n*NODE PRINT, NSET=root, TOTALS=YES\nU\n*END STEP\n"
        "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*NODE OUTPUT\nU\n*NODE PRINT, NSET=tip, FREQUENCY=0\nU\n*END STEP\n", &w);
    test_check(m && m->nstep == 4, "output_request_decks_read", NULL);
    if (!m) { for (int i = 0; i < 7; i++) test_skip("output_requests_detail", "not read"); return; }
    int root = fem_model_find_set(m, "root", 0), tip = fem_model_find_set(m, "tip", 0);
    const fem_step *s0 = &m->step[0], *s1 = &m->step[1], *s2 = &m->step[2], *s3 = &m->step[3];
    test_check(s0->nprint == 0 && strstr(w.all, "d.inp:10: *NODE PRINT ignored"), "node_print_in_static_step_warns", NULL);
    test_check(strstr(w.all, "d.inp:13: *NODE PRINT ignored") != NULL, "node_print_between_steps_warns", NULL);
    test_check(s1->nprint == 0 && strstr(w.all, "d.inp:16: output request ignored"), "node_print_before_static_dropped_at_end_step", "%s", w.all);
    test_check(s2->nprint == 2 && s2->print_sets[0] == root && s2->print_sets[1] == tip, "dynamic_step_probe_sets_unique_in_order",
               "nprint %d", s2->nprint);
    test_check(s2->print_frequency == 5, "print_frequency", "%d", s2->print_frequency);
    test_check(strstr(w.all, "d.inp:21: *NODE PRINT: RF not written") != NULL, "unsupported_print_key_warns", NULL);
    test_check(s3->nprint == 0 && strstr(w.all, "without NSET=") && strstr(w.all, "FREQUENCY=0: no output"),
               "node_output_without_nset_and_frequency_zero_warn", "%s", w.all);
    fem_model_free(m);
}

int main(void)
{
    test_plan(15 + 12 + 5 + 6 + 6 + 8);
    bridge_deck();
    beam_deck();
    amplitude_forms();
    procedure_defaults();
    modal_damping_carried();
    output_requests();
    return test_summary();
}
