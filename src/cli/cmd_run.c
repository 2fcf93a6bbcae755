/* `fehybrid run CASE.toml [-o DIR]` (also `fehybrid CASE.toml [-o DIR]`): the whole
 * pipeline as far as it is built. The stages run in src/pipeline (pipeline/run.h: the
 * structure reduced and its modes with the hoist hung, then the hoist); this file parses
 * the arguments, prints the summary and writes DIR/lumped.csv, DIR/modes.csv,
 * DIR/modes.vtu (when the case names a bridge mesh) and DIR/summary.json, one member per
 * stage. DIR defaults to out/CASENAME. The hoist-driven transient, spectra and comparison
 * with measured records are later stages and will add their members here. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/lumped_output.h"
#include "cli/modes_output.h"
#include "pipeline/run.h"
#include "util/json_file.h"
#include "util/outfile.h"
#include "pipeline/transient.h"
#include "pipeline/transient_output.h"

static const char *usage = "fehybrid [run] CASE.toml [-o DIR]";

/* out/NAME for cases/NAME.toml */
static void default_dir(char *buf, size_t n, const char *case_path)
{
    const char *base = strrchr(case_path, '/');
    base = base ? base + 1 : case_path;
    size_t len = strlen(base);
    if (len > 5 && cli_ends_with(base, ".toml")) len -= 5;
    snprintf(buf, n, "out/%.*s", (int)len, base);
}

static void json_structure(json_writer *w, const fh_case *c, const pipeline_structure *s)
{
    json_kv_str(w, "mesh", c->structure.mesh);
    json_kv_str(w, "attach", c->structure.attach);
    json_kv_int(w, "nodes", s->bare_nodes);
    json_kv_int(w, "elements", s->bare_elements);
    json_key(w, "reduce");
    json_begin_object(w);
    json_kv_num(w, "c1_n_per_m", s->red.c1);
    json_kv_num(w, "m1_kg", s->red.m1);
    json_kv_num(w, "f1_hz", s->red.f1_hz);
    json_kv_num(w, "b1_n_s_per_m", s->red.b1);
    json_kv_num(w, "zeta", s->ro.zeta);
    json_kv_num(w, "case_c1_n_per_m", s->case_c1);
    json_kv_num(w, "case_m1_kg", s->case_m1);
    json_kv_bool(w, "used_by_hoist", c->structure.girder_from_mesh);
    json_end_object(w);
    json_key(w, "modes");
    json_begin_object(w);
    modes_analysis_json(w, s->model, &s->an);
    json_end_object(w);
    json_kv_num_array(w, "vertical_modes_hz", s->vertical_hz, s->nvertical);
}

/* summary.json: one member per stage. */
typedef struct run_doc {
    const fh_case *c;
    const pipeline_hoist *r;
    const pipeline_structure *s;
    const pipeline_transient_result *tr;   /* NULL without a mesh */
    const char *tr_dir;
} run_doc;

static void run_doc_members(json_writer *w, const void *ctx)
{
    const run_doc *d = ctx;
    json_kv_str(w, "case", d->c->path);
    json_key(w, "lumped");
    json_begin_object(w);
    lumped_report_json(w, d->c, d->r);
    json_end_object(w);
    if (d->s->present) {
        json_key(w, "structure");
        json_begin_object(w);
        json_structure(w, d->c, d->s);
        json_end_object(w);
    }
    if (d->tr) {
        json_key(w, "transient");
        json_begin_object(w);
        pipeline_transient_json(w, d->c, d->tr, d->tr_dir);
        json_end_object(w);
    }
}

static int write_outputs(const char *dir, const fh_case *c, const pipeline_hoist *r,
                         const pipeline_structure *s, const pipeline_transient_result *tr, const char *tr_dir,
                         fh_error *err)
{
    char path[4200];
    if (fh_mkdir_p(dir, err)) return FH_EXIT_FAILED;
    if (lumped_report_write_csv(fh_path_join(path, sizeof path, dir, "lumped.csv"), r, err)) return FH_EXIT_FAILED;
    if (s->present) {
        if (modes_write_csv(fh_path_join(path, sizeof path, dir, "modes.csv"), &s->an, err)) return FH_EXIT_FAILED;
        if (modes_write_vtu(fh_path_join(path, sizeof path, dir, "modes.vtu"), s->model, &s->an, err))
            return FH_EXIT_FAILED;
    }
    if (tr) {
        if (pipeline_write_probes(tr_dir, tr->model, tr->fe, err) || pipeline_write_hoist_csv(tr_dir, tr, err)
            || pipeline_write_transient_json(tr_dir, c, tr, err))
            return FH_EXIT_FAILED;
    }
    run_doc d = { c, r, s, tr, tr_dir };
    return fh_json_write_file(fh_path_join(path, sizeof path, dir, "summary.json"), run_doc_members, &d, err);
}

static void print_structure(const fh_case *c, const pipeline_structure *s)
{
    const fem_reduce_result *red = &s->red;
    printf("structure: %s: %d nodes, %d elements, %d equations with the hoist hung at %s\n",
           c->structure.mesh, s->bare_nodes, s->bare_elements, s->an.md->n, c->structure.attach);
    printf("structure: reduced at %s: c1 = %.4g N/m (case %.4g, %+.1f %%), m1 = %.1f kg (case %.1f, %+.1f %%), "
           "f1 = %.3f Hz, b1 = %.4g N s/m%s\n", c->structure.attach, red->c1, s->case_c1,
           100 * s->c1_change, red->m1, s->case_m1, 100 * s->m1_change,
           red->f1_hz, red->b1, c->structure.girder_from_mesh ? " (the hoist stage used these)" : "");
    modes_print_text(stdout, &s->an);
    printf("structure: coupled vertical girder-load modes:");
    for (int k = 0; k < s->nvertical; k++) printf(" %.3f Hz", s->vertical_hz[k]);
    printf(" (the paper measured 3.8 and 7.5 Hz)\n");
}

static void print_transient(const fh_case *c, const pipeline_transient_result *r)
{
    const fem_transient_result *fe = r->fe;
    printf("transient: drive %s, method %s, dt %g s, %ld steps, %d equations, %.2f s\n",
           fh_case_tr_drive_name(r->drive), fh_case_tr_method_name(r->method), fe->dt, fe->steps, fe->neq, r->total_s);
    for (int i = 0; i < fe->nprobe; i++)
        printf("transient: %-4s peak az %+.3f m/s^2 at %.3f s, peak uz %+.3f mm (static %+.3f mm)\n", fe->probe[i].name,
               fe->probe[i].peak_a[2], fe->probe[i].t_peak_a[2], 1e3 * fe->probe[i].peak_u[2], 1e3 * fe->probe[i].u0[2]);
    printf("transient: dynamic factor at %s %.4f (load part), %.4f (total); peak rope force %.1f N; lift-off %.4f s\n",
           fe->probe[r->s_probe].name, r->dynamic_factor, r->dynamic_factor_total, r->max_rope_force_n, r->liftoff_s);
    (void)c;
}

int cmd_run(int argc, char **argv)
{
    const char *case_path = NULL, *dir = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-o")) {
            if (i + 1 >= argc) return cli_usage(usage, "run: -o needs a folder");
            dir = argv[++i];
        } else if (argv[i][0] == '-' && argv[i][1]) return cli_usage(usage, "run: unknown option '%s'", argv[i]);
        else if (!case_path) case_path = argv[i];
        else return cli_usage(usage, "run: more than one case file ('%s')", argv[i]);
    }
    if (!case_path) return cli_usage(usage, "run: no case file given");
    char dbuf[4200];
    if (!dir) { default_dir(dbuf, sizeof dbuf, case_path); dir = dbuf; }
    static fh_case c;
    fh_error err = { 0, "" };
    if (fh_case_load(case_path, &c, &err)) return cli_report(&err);
    fh_case_warn(&c, &cli_warn_stderr);
    pipeline_run run;
    int rc = pipeline_run_stages(&c, 0, &cli_warn_stderr, &run, &err);
    const pipeline_structure *s = &run.structure;
    /* the hybrid step: the bridge's response to the hoist, by the case's [transient] */
    pipeline_transient_result tr;
    int have_tr = 0;
    char tr_dir[4300];
    fh_path_join(tr_dir, sizeof tr_dir, dir, "transient");
    if (!rc && s->present) {
        pipeline_transient_opts to = { 0, tr_dir, -1, -1, 0, c.structure.girder_from_mesh, &cli_warn_stderr };
        rc = fh_mkdir_p(tr_dir, &err);
        if (!rc) rc = pipeline_transient(&c, &to, &tr, &err);
        have_tr = !rc;
    }
    if (!rc) rc = write_outputs(dir, &c, &run.hoist, s, have_tr ? &tr : NULL, tr_dir, &err);
    if (!rc) {
        lumped_report_print(stdout, &c, &run.hoist);
        if (s->present) print_structure(&c, s);
        if (have_tr) print_transient(&c, &tr);
        printf("run: wrote %s/lumped.csv%s and %s/summary.json\n", dir,
               s->present ? ", modes.csv, modes.vtu, transient/" : "", dir);
    }
    if (have_tr) pipeline_transient_result_free(&tr);
    pipeline_run_free(&run);
    return rc ? cli_report(&err) : 0;
}
