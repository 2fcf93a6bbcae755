/* `fehybrid transient CASE.toml|MODEL.inp [-o DIR] [--json] ...`: the bridge's transient.
 * For a case: the hoist drives the structure ([transient] table; --drive, --method and --set
 * override it); DIR (default out/CASENAME/transient) gets probe_SET.csv for every probe
 * set, hoist.csv, peak.vtu, snapshots/ with transient.pvd, and transient.json (the same JSON
 * as --json). --check-direct runs a modal case again by the direct method and reports how
 * far the two are apart at every probe, as computed and low-passed to --band HZ (default
 * 50 Hz: above it the modal method has no modes and the direct one only its numerics). For an .inp: the deck's own *DYNAMIC or
 * *MODAL DYNAMIC step, from rest, with the node sets of its *NODE PRINT / *NODE OUTPUT as
 * probes. Nothing is computed here: src/pipeline and src/fem do the work. */
#include "case/case.h"
#include "cli/cli_util.h"
#include "util/interrupt.h"
#include "util/outdir.h"
#include "cli/commands.h"
#include "fem/fem_transient.h"
#include "fem/reader/fem_inp.h"
#include "pipeline/stress/hotspots.h"
#include "pipeline/transient/transient.h"
#include "pipeline/transient/transient_check.h"
#include "pipeline/output/transient_output.h"
#include "pipeline/output/travel_output.h"
#include "util/json.h"
#include "util/json_file.h"
#include "util/outfile.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *usage =
    "fehybrid transient CASE.toml|MODEL.inp [-o DIR] [--json] [--drive displacement|force|coupled|moving_force|\n"
    "                   moving_mass] [--method direct|modal] [--check-direct [--band HZ]] [--all-nodes]\n"
    "                   [--set TABLE.KEY=VALUE ...]";
static const char *help =
    "The bridge's transient response. For a case: the hoist drives the FE structure by the\n"
    "case's [transient] table (docs/transient.md); for an .inp: its *DYNAMIC or *MODAL DYNAMIC\n"
    "step from rest, probes its *NODE PRINT / *NODE OUTPUT sets. Histories in SI units\n"
    "(t s, u m, v m/s, a m/s^2).\n"
    "\n"
    "options:\n"
    "  -o DIR                  output folder (default out/CASE/transient, or out/MODEL):\n"
    "                          probe CSVs, hoist.csv, peak.vtu, transient.json, snapshots\n"
    "  --json                  print one JSON document on stdout, nothing else there\n"
    "  --drive KIND            displacement, force or coupled (default: transient.drive, coupled);\n"
    "                          moving_force: no hoist, a constant force crossing the rails\n"
    "                          ([transient.moving_force] force_n, speed_m_s, start_m, set;\n"
    "                          docs/trolley.md); moving_mass: a mass on a spring riding the\n"
    "                          rails ([transient.moving_mass] mass_kg, stiffness_n_m,\n"
    "                          damping_ns_m, speed_m_s, start_m, set)\n"
    "  --method M              direct or modal (default: transient.method, direct)\n"
    "  --check-direct          a modal run is run again directly and the two compared\n"
    "  --band HZ               the low-pass band of that comparison, Hz (default 50)\n"
    "  --all-nodes             also every node's history\n"
    "  --set TABLE.KEY=VALUE   override one case key, TOML syntax (repeatable; cases only)\n"
    "  -h, --help              this text\n";

typedef struct args {
    const char *model, *dir;
    int json, drive, method, check_direct, all_nodes;
    double band_hz;
    const char *sets[64];
    int nset;
} args;

static int pick(const char *v, const char *const *names, int *out)
{
    for (int i = 0; names[i]; i++) if (!strcmp(v, names[i])) { *out = i; return 0; }
    return -1;
}

static int parse_args(int argc, char **argv, args *a)
{
    static const char *const drives[] = { "displacement", "force", "coupled", "moving_force", "moving_mass", NULL };
    static const char *const methods[] = { "direct", "modal", NULL };
    memset(a, 0, sizeof *a);
    a->drive = a->method = -1;
    a->band_hz = 50;
    if (cli_help(argc, argv, usage, help)) return -1;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--json")) a->json = 1;
        else if (!strcmp(s, "--check-direct")) a->check_direct = 1;
        else if (!strcmp(s, "--all-nodes")) a->all_nodes = 1;
        else if (!strcmp(s, "-o") || !strcmp(s, "--drive") || !strcmp(s, "--method") || !strcmp(s, "--set")
                 || !strcmp(s, "--band")) {
            if (i + 1 >= argc) return cli_usage(usage, "transient: %s needs a value", s);
            const char *v = argv[++i];
            if (!strcmp(s, "-o")) a->dir = v;
            else if (!strcmp(s, "--band")) {
                if (cli_parse_double(v, &a->band_hz) || !(a->band_hz > 0))
                    return cli_usage(usage, "transient: --band '%s': a frequency in Hz > 0 expected", v);
            }
            else if (!strcmp(s, "--drive")) {
                if (pick(v, drives, &a->drive))
                    return cli_usage(usage, "transient: --drive '%s': displacement, force or coupled (or moving_force, "
                                     "moving_mass: verifications)", v);
            } else if (!strcmp(s, "--method")) {
                if (pick(v, methods, &a->method)) return cli_usage(usage, "transient: --method '%s': direct or modal", v);
            } else {
                if (a->nset >= 64) return cli_usage(usage, "transient: too many --set options");
                a->sets[a->nset++] = v;
            }
        } else if (s[0] == '-' && s[1]) return cli_usage(usage, "transient: unknown option '%s'", s);
        else if (a->model) return cli_usage(usage, "transient: more than one input ('%s')", s);
        else a->model = s;
    }
    if (!a->model) return cli_usage(usage, "transient: no case or model given");
    return 0;
}

/* out/NAME/transient for NAME.toml, out/NAME for NAME.inp */
static void default_dir(char *buf, size_t n, const char *path, int is_case)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t len = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot) len = (size_t)(dot - base);
    snprintf(buf, n, "out/%.*s%s", (int)len, base, is_case ? "/transient" : "");
}

static void print_probes(const fem_transient_result *fe)
{
    for (int i = 0; i < fe->nprobe; i++) {
        const fem_tr_probe *p = &fe->probe[i];
        printf("  %-8s peak uz %+.4f mm   peak az %+.4f m/s^2 (t = %.3f s)   static uz %+.4f mm\n", p->name,
               1e3 * p->peak_u[2], p->peak_a[2], p->t_peak_a[2], 1e3 * p->u0[2]);
    }
}

/* The hot spots named by coordinates: where each point was taken and how far away. */
static void print_snapped(const fem_model *m, const pipeline_hotspots *hs)
{
    for (int i = 0; hs && i < hs->n; i++) {
        const pipeline_hotspot *h = &hs->h[i];
        if (!h->by_xyz) continue;
        char where[40] = "centre";
        if (h->row.node >= 0) snprintf(where, sizeof where, "node %d", m->node_id[m->elem[h->row.elem].node[h->row.node]]);
        printf("  hot spot %s: (%g, %g, %g) taken at element %d's %s (%g, %g, %g), %.4g m away\n", h->name, h->at[0],
               h->at[1], h->at[2], m->elem[h->row.elem].id, where, h->snapped[0], h->snapped[1], h->snapped[2], h->snap_m);
    }
}

static int emit_json(fh_json_members_fn fn, const void *ctx, fh_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    if (!mem) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    json_writer w;
    json_init(&w, mem);
    json_begin_object(&w);
    fn(&w, ctx);
    json_end_object(&w);
    json_finish(&w);
    fclose(mem);
    int rc = 0;
    if (w.nonfinite) rc = fh_fail(err, FH_EXIT_FAILED, "transient: %d results are not finite numbers", w.nonfinite);
    else fwrite(buf, 1, len, stdout);
    free(buf);
    return rc;
}

static int run_case(const args *a, fh_error *err)
{
    fh_case c;
    int rc = fh_case_load_set(a->model, a->sets, a->nset, &c, err);   /* every --set, then one check */
    if (rc) return rc;
    fem_factor_options fo = FEM_FACTOR_DEFAULTS;   /* every factorisation of the transient */
    cli_case_ordering(c.structure.ordering, 0, &fo);
    fh_case_warn(&c, &cli_warn_stderr);
    char dir[4200];
    if (a->dir) snprintf(dir, sizeof dir, "%s", a->dir);
    else default_dir(dir, sizeof dir, a->model, 1);
    /* written into a work folder and moved into dir at the end: an interrupted run leaves
       dir as it was (util/outdir.h); the files are named by where they end up */
    fh_outdir od;
    if ((rc = fh_outdir_begin(&od, dir, err))) return rc;
    pipeline_transient_opts o = { .quiet = a->json, .out_dir = od.work, .drive = a->drive, .method = a->method,
                                  .all_nodes = a->all_nodes, .warn = &cli_warn_stderr, .factor_opts = &fo };
    pipeline_transient_result r;
    pipeline_direct_check ck;
    fh_stage_set("transient");
    rc = pipeline_transient_checked(&c, &o, a->check_direct, a->band_hz, &r, &ck, err);
    if (!rc) rc = pipeline_write_probes(od.work, r.model, r.fe, err);
    if (!rc) rc = pipeline_write_hoist_csv(od.work, &r, err);
    if (!rc) rc = pipeline_write_hotspots(od.work, &r, err);
    if (!rc) rc = pipeline_write_transient_json(od.work, dir, &c, &r, &ck, err);
    if (!rc) rc = fh_outdir_commit(&od, err);
    fh_outdir_abort(&od);
    pipeline_transient_doc d = { .c = &c, .r = &r, .dir = dir, .ck = &ck };
    if (!rc && a->json) rc = emit_json(pipeline_transient_doc_members, &d, err);
    else if (!rc) {
        printf("transient of %s: drive %s, method %s, dt %g s, %ld steps, %d equations, %.2f s\n", c.path,
               fh_case_tr_drive_name(r.drive), fh_case_tr_method_name(r.method), r.fe->dt, r.fe->steps, r.fe->neq,
               r.total_s);
        print_probes(r.fe);
        print_snapped(r.model, r.hot);
        printf("  dynamic factor at %s: %.4f (load part), %.4f (total); deflection max %.3f mm, hanging %.3f mm, unloaded %.3f mm\n",
               r.fe->probe[r.s_probe].name, r.dynamic_factor, r.dynamic_factor_total, 1e3 * r.defl_max_m,
               1e3 * r.defl_hanging_m, 1e3 * r.defl_unloaded_m);
        printf("  peak rope force %.1f N at %.3f s; lift-off %.4f s\n", r.max_rope_force_n, r.t_max_rope_force, r.liftoff_s);
        pipeline_travel_print(stdout, &r);
        if (ck.done) {
            for (int i = 0; i < r.fe->nprobe; i++)
                printf("  modal vs direct at %s: peak az %+.3f %%, correlation %.6f; below %g Hz: %+.3f %%, %.6f\n",
                       r.fe->probe[i].name, 100 * ck.peak[i], ck.corr[i], ck.band_hz, 100 * ck.peak_band[i],
                       ck.corr_band[i]);
        }
        printf("wrote %s/transient.json, probe_*.csv, hoist.csv%s, peak.vtu%s\n", dir, r.travel ? ", travel.csv" : "",
               r.nsnapshot ? ", transient.pvd" : "");
    }
    pipeline_direct_check_free(&ck);
    pipeline_transient_result_free(&r);
    return rc;
}

typedef struct inp_doc {
    const char *model;
    const fem_transient_result *fe;
    const char *dir;
    const fem_model *m;
    const pipeline_hotspots *hot;
} inp_doc;

static void inp_members(json_writer *w, const void *ctx)
{
    const inp_doc *d = ctx;
    json_kv_str(w, "model", d->model);
    json_kv_str(w, "drive", "inp");
    pipeline_transient_fe_json(w, d->fe, d->dir);
    if (d->hot) pipeline_hotspots_json(w, d->m, d->hot, d->dir);
    if (d->hot && d->hot->fatigue) pipeline_hotspots_fatigue_json(w, d->hot, d->hot->lifts);
}

static int run_inp(const args *a, fh_error *err)
{
    if (a->drive >= 0 || a->nset || a->check_direct)
        return fh_fail(err, FH_EXIT_BADINPUT, "transient %s: --drive, --set and --check-direct are for a case file", a->model);
    fem_model *m = NULL;
    int rc = fem_inp_read(a->model, &cli_warn_stderr, &m, err);
    if (rc) return rc;
    int step = fem_transient_find_step(m);
    fem_transient_opts o;
    double *zeta = NULL;
    int *probes = NULL;
    fem_transient_result *fe = NULL;
    pipeline_hotspots *hot = NULL;
    if (step < 0) rc = fh_fail(err, FH_EXIT_BADINPUT, "%s: no *DYNAMIC or *MODAL DYNAMIC step", a->model);
    if (!rc) rc = fem_transient_opts_for_step(m, step, &o, &zeta, &probes, err);
    if (!rc && o.nprobe == 0)
        rc = fh_fail(err, FH_EXIT_BADINPUT, "%s: step '%s' has no *NODE PRINT or *NODE OUTPUT with NSET= to report",
                     a->model, m->step[step].name);
    if (!rc) {
        if (a->method >= 0) o.method = a->method ? FEM_TR_MODAL : FEM_TR_DIRECT;
        o.all_nodes = a->all_nodes;
        o.quiet = a->json;
        /* the generated bridge's hot spots, where the deck has its ELSETs and a set S */
        rc = pipeline_hotspots_default(m, fem_model_find_set(m, "S", 0), &hot, err);
        if (!rc && hot) pipeline_hotspots_opts(hot, &o);
        if (!rc) rc = fem_transient_run(m, step, &o, &fe, err);
        if (!rc && hot) pipeline_hotspots_finish(hot, fe);
        if (!rc && hot) rc = pipeline_hotspots_fatigue_defaults(hot, fe, err);
    }
    char dir[4200];
    if (a->dir) snprintf(dir, sizeof dir, "%s", a->dir);
    else default_dir(dir, sizeof dir, a->model, 0);
    if (!rc) rc = pipeline_write_probes(dir, m, fe, err);
    if (!rc && hot) rc = pipeline_hotspots_write_csv(dir, hot, fe, err);
    inp_doc d = { a->model, fe, dir, m, hot };
    char path[4300];
    if (!rc) rc = fh_json_write_file(fh_path_join(path, sizeof path, dir, "transient.json"), inp_members, &d, err);
    if (!rc && a->json) rc = emit_json(inp_members, &d, err);
    else if (!rc) {
        printf("transient of %s, step '%s': %s, dt %g s, %ld steps, %d equations, %.2f s\n", a->model,
               m->step[step].name, fe->method == FEM_TR_MODAL ? "modal" : "direct", fe->dt, fe->steps, fe->neq,
               fe->total_s);
        print_probes(fe);
        printf("wrote %s/transient.json, probe_*.csv\n", dir);
    }
    fem_transient_result_free(fe);
    pipeline_hotspots_free(hot);
    free(zeta);
    free(probes);
    fem_model_free(m);
    return rc;
}

int cmd_transient(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc) return rc < 0 ? 0 : rc;   /* -1: help was printed */
    fh_error err;
    fh_error_clear(&err);
    rc = cli_ends_with(a.model, ".toml") ? run_case(&a, &err) : run_inp(&a, &err);
    return rc ? cli_report(&err) : 0;
}
