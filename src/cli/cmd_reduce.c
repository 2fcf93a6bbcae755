/* `fehybrid reduce MODEL.inp --at NSET [--dir x|y|z] [--zeta Z] [--nev N] [--json]
 *  [--write-case CASE.toml]`: the structure reduced to one DOF at a node set (c1, m1, b1
 * of the lumped hoist model, fem_reduce.h). --write-case puts m1, c1 and b1 into the
 * [hoist] table of a case file through fh_case_set_numbers (case/case_edit.h): values
 * already there are replaced in place and the rest of the file is kept byte for byte,
 * missing keys are added to [hoist], a missing [hoist] table is appended, a file that
 * does not exist is created with just that table, and one that exists but cannot be read
 * or parsed is refused (exit 2) and left alone. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "case/case_edit.h"
#include "cli/commands.h"
#include "cli/cli_util.h"
#include "fem/reader/fem_inp.h"
#include "fem/fem_reduce.h"
#include "util/json.h"

static const char *usage =
    "fehybrid reduce MODEL.inp --at NSET [--dir x|y|z] [--zeta Z] [--nev N] [--json] [--write-case CASE.toml]";
static const char *help =
    "The structure reduced to one DOF at a node set: the hoist model's girder stiffness c1\n"
    "(N/m), mass m1 (kg), damping b1 (N s/m) and frequency f1 (Hz).\n"
    "\n"
    "options:\n"
    "  --at NSET               the node set the load acts at (required)\n"
    "  --dir x|y|z             the direction (default z)\n"
    "  --zeta Z                damping ratio for b1, in [0, 1) (default 0.076, Table 2's b1)\n"
    "  --nev N                 modes searched, 1..64 (default 12)\n"
    "  --write-case CASE.toml  put m1, c1, b1 into the case's [hoist] table (rest kept)\n"
    "  --json                  print one JSON document on stdout, nothing else there\n"
    "  -h, --help              this text\n";

/* Default damping ratio: the paper's Table 2 b1 = 2.3e4 N s/m with its m1 = 5000 kg and
 * c1 = 4.6e6 N/m is zeta = b1 / (2 sqrt(c1 m1)) = 0.076. */
#define REDUCE_DEFAULT_ZETA 0.076

/* x to 9 significant digits, as the case file will hold it (more than the reduction's
 * accuracy, and readable). */
static double sig9(double x)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.9g", x);
    return strtod(buf, NULL);
}

static void print_json(const char *model, const fem_reduce_opts *o, const fem_reduce_result *r)
{
    static const char *dn[3] = { "x", "y", "z" };
    json_writer w;
    json_init(&w, stdout);
    json_begin_object(&w);
    json_kv_str(&w, "model", model);
    json_kv_str(&w, "nset", o->nset);
    json_kv_str(&w, "dir", dn[o->dir - 1]);
    json_kv_int(&w, "nodes", r->nnode);
    json_kv_int(&w, "dof", r->neq);
    json_kv_num(&w, "c1_n_per_m", r->c1);
    json_kv_num(&w, "m1_kg", r->m1);
    json_kv_num(&w, "f1_hz", r->f1_hz);
    json_kv_num(&w, "b1_n_s_per_m", r->b1);
    json_kv_num(&w, "zeta", o->zeta);
    json_kv_num(&w, "u_mean_m_per_n", r->u_mean);
    json_kv_int(&w, "mode", r->mode + 1);
    json_kv_num(&w, "flexibility_share", r->share);
    json_kv_num(&w, "generalized_mass_kg", r->gen_mass);
    json_kv_num(&w, "generalized_stiffness_n_per_m", r->gen_stiffness);
    json_kv_num(&w, "flexibility_share_of_modes_found", r->share_sum);
    json_key(&w, "modes");
    json_begin_array(&w);
    for (int j = 0; j < r->nmodes; j++) {
        json_begin_object(&w);
        json_kv_num(&w, "f_hz", r->freq_hz[j]);
        json_kv_num(&w, "flexibility_share", r->shares[j]);
        json_end_object(&w);
    }
    json_end_array(&w);
    json_end_object(&w);
    json_finish(&w);
}

static void print_text(const fem_reduce_opts *o, const fem_reduce_result *r)
{
    static const char *dn[3] = { "x", "y", "z" };
    printf("reduced at %s (%d nodes), direction %s, %d equations\n", o->nset, r->nnode, dn[o->dir - 1], r->neq);
    printf("  c1 = %.6g N/m      (unit load spread over the set, mean displacement %.6g m/N)\n", r->c1, r->u_mean);
    printf("  m1 = %.6g kg       (c1 / omega^2 of mode %d)\n", r->m1, r->mode + 1);
    printf("  f1 = %.6g Hz       (share of the set's static flexibility %.3f)\n", r->f1_hz, r->share);
    printf("  b1 = %.6g N s/m    (zeta %.4g)\n", r->b1, o->zeta);
    printf("  mode %d scaled to 1 at the set: generalised mass %.6g kg, stiffness %.6g N/m\n", r->mode + 1,
           r->gen_mass, r->gen_stiffness);
}

static int parse_dir(const char *s)
{
    if (!strcmp(s, "x") || !strcmp(s, "1")) return 1;
    if (!strcmp(s, "y") || !strcmp(s, "2")) return 2;
    if (!strcmp(s, "z") || !strcmp(s, "3")) return 3;
    return 0;
}

int cmd_reduce(int argc, char **argv)
{
    const char *model = NULL, *casefile = NULL;
    fem_reduce_opts o = { 0 };
    o.dir = 3;
    o.zeta = REDUCE_DEFAULT_ZETA;
    int json = 0;
    if (cli_help(argc, argv, usage, help)) return 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "--at") && more) o.nset = argv[++i];
        else if (!strcmp(a, "--dir") && more) {
            if (!(o.dir = parse_dir(argv[++i]))) return cli_usage(usage, "reduce: --dir %s: expected x, y or z", argv[i]);
        } else if (!strcmp(a, "--zeta") && more) {
            if (cli_parse_double(argv[++i], &o.zeta) || !(o.zeta >= 0 && o.zeta < 1))
                return cli_usage(usage, "reduce: --zeta %s: expected a number in [0, 1)", argv[i]);
        } else if (!strcmp(a, "--nev") && more) {
            if (cli_parse_int(argv[++i], &o.nev) || o.nev < 1 || o.nev > FEM_REDUCE_MAX_MODES)
                return cli_usage(usage, "reduce: --nev %s: expected 1..%d", argv[i], FEM_REDUCE_MAX_MODES);
        } else if (!strcmp(a, "--write-case") && more) casefile = argv[++i];
        else if (!strcmp(a, "--json")) json = 1;
        else if (a[0] == '-' || model) return cli_usage(usage, "reduce: unexpected argument '%s'", a);
        else model = a;
    }
    if (!model) return cli_usage(usage, "reduce: no model given");
    if (!o.nset) return cli_usage(usage, "reduce: --at NSET is required");
    o.quiet = json;
    fh_error err = { 0 };
    fem_model *m = NULL;
    if (fem_inp_read(model, &cli_warn_stderr, &m, &err)) return cli_report(&err);
    fem_reduce_result r;
    int rc = fem_reduce(m, &o, &r, &err);
    fem_model_free(m);
    if (rc) { fh_error_prefix(&err, "%s: ", model); return cli_report(&err); }
    if (casefile) {
        const char *keys[3] = { "m1", "c1", "b1" };
        double vals[3] = { sig9(r.m1), sig9(r.c1), sig9(r.b1) };
        char why[512];
        snprintf(why, sizeof why, FH_CASE_NOTE_MARK "reduce %s --at %s", model, o.nset);
        if (fh_case_set_numbers(casefile, "hoist", keys, vals, 3, why, &err)) return cli_report(&err);
        fprintf(stderr, "fehybrid reduce: wrote m1, c1, b1 into [hoist] of %s\n", casefile);
    }
    if (json) print_json(model, &o, &r);
    else print_text(&o, &r);
    return 0;
}
