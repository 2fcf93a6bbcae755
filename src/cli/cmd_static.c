/* `fehybrid static MODEL.inp [--json] [-o DIR]`: solves every *STATIC step of an .inp and
 * reports, per step, the displacements and rotations of every node set of at most 20
 * nodes, the resultant of the reactions against that of the applied load, timings, and
 * writes DIR/stepN_NAME.vtu (displacement, rotation, shell von Mises top/bottom).
 * DIR defaults to out/MODEL (the model's file name without .inp, under the current
 * folder). --json prints only the JSON document on stdout; warnings go to stderr. */
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "fem/reader/fem_inp.h"
#include "fem/fem_static.h"
#include "fem/fem_vtu.h"
#include "util/json.h"
#include "util/outfile.h"
#include "util/progress.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *usage = "fehybrid static MODEL.inp [--json] [--ordering NAME] [-o DIR]";
static const char *help =
    "Every *STATIC step of an Abaqus-style .inp: displacements (m) and rotations (rad) at\n"
    "the nodes of every *NSET of at most 20 nodes, reaction sums (N).\n"
    "\n"
    "options:\n"
    "  -o DIR      output folder (default out/MODEL, MODEL the file name without .inp)\n"
    "  --json      print one JSON document on stdout, nothing else there\n"
    CLI_ORDERING_HELP
    "  -h, --help  this text\n";

static void model_stem(const char *path, char *buf, size_t n)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(buf, n, "%s", base);
    size_t len = strlen(buf);
    if (len > 4 && cli_ends_with(buf, ".inp")) buf[len - 4] = '\0';
    if (!buf[0]) snprintf(buf, n, "model");
}

static void vtu_name(int k, const char *step, char *buf, size_t n)
{
    char clean[FEM_NAME_MAX];
    int j = 0;
    for (const char *p = step; *p && j < FEM_NAME_MAX - 1; p++)
        clean[j++] = isalnum((unsigned char)*p) || *p == '-' || *p == '_' ? *p : '_';
    clean[j] = '\0';
    snprintf(buf, n, "step%d_%s.vtu", k + 1, j ? clean : "step");
}

/* Displacement, rotation and stresses of one step into DIR. */
static int write_vtu(const char *path, const fem_model *m, const fem_static_result *r, fh_error *err)
{
    double *u = malloc(sizeof(double) * 3 * (size_t)(m->nnode ? m->nnode : 1));
    double *rot = malloc(sizeof(double) * 3 * (size_t)(m->nnode ? m->nnode : 1));
    if (!u || !rot) { free(u); free(rot); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (int i = 0; i < m->nnode; i++)
        for (int k = 0; k < 3; k++) { u[3 * i + k] = r->u[6 * i + k]; rot[3 * i + k] = r->u[6 * i + 3 + k]; }
    fem_vtu_field pf[2] = { { "displacement", 3, u }, { "rotation", 3, rot } };
    fem_vtu_field cf[2] = { { "von_mises_top", 1, r->vm_top }, { "von_mises_bottom", 1, r->vm_bottom } };
    int rc = fem_vtu_write(path, m, pf, 2, cf, 2, err);
    free(u); free(rot);
    return rc;
}

static void json_nsets(json_writer *w, const fem_model *m, const fem_static_result *r)
{
    json_key(w, "nsets");
    json_begin_object(w);
    for (int s = 0; s < m->nset; s++) {
        const fem_set *set = &m->set[s];
        if (set->is_elset || set->n > 20) continue;
        json_key(w, set->name);
        json_begin_array(w);
        for (int q = 0; q < set->n; q++) {
            int i = set->items[q];
            json_begin_object(w);
            json_kv_int(w, "node", m->node_id[i]);
            json_kv_num_array(w, "u", &r->u[6 * i], 3);
            json_kv_num_array(w, "rot", &r->u[6 * i + 3], 3);
            json_end_object(w);
        }
        json_end_array(w);
    }
    json_end_object(w);
}

/* |reaction resultant + applied resultant| relative to the applied load (0 when balanced). */
static double imbalance(const fem_static_result *r)
{
    double num = 0, den = 0;
    for (int k = 0; k < 3; k++) {
        num += pow(r->reaction_sum[k] + r->applied_sum[k], 2);
        den += pow(r->applied_sum[k], 2) + pow(r->reaction_sum[k], 2);
    }
    return den > 0 ? sqrt(num / den) : sqrt(num);
}

static void json_step(json_writer *w, const fem_model *m, const fem_static_result *r, const char *vtu)
{
    json_begin_object(w);
    json_kv_str(w, "name", m->step[r->step].name);
    json_kv_int(w, "dof", r->neq);
    json_nsets(w, m, r);
    json_kv_num_array(w, "reaction_sum", r->reaction_sum, 6);
    json_kv_num_array(w, "applied_load_sum", r->applied_sum, 6);
    json_kv_num(w, "force_imbalance", imbalance(r));
    json_kv_num(w, "max_displacement", r->max_u);
    json_kv_int(w, "max_displacement_node", r->max_u_node >= 0 ? m->node_id[r->max_u_node] : -1);
    json_kv_str(w, "vtu", vtu);
    json_kv_bool(w, "reused_factorisation", r->reused_factor);
    json_kv_num(w, "factor_nnz", r->nnz_factor);
    json_key(w, "timings_s");
    json_begin_object(w);
    json_kv_num(w, "assemble", r->assemble_s);
    json_kv_num(w, "analyse", r->analyse_s);
    json_kv_num(w, "factorise", r->factor_s);
    json_kv_num(w, "solve", r->solve_s);
    json_end_object(w);
    json_end_object(w);
}

static void print_text(const fem_model *m, const fem_static_result *r, const char *vtu)
{
    const double *R = r->reaction_sum, *A = r->applied_sum;
    printf("step '%s': %d equations%s\n", m->step[r->step].name, r->neq,
           r->reused_factor ? " (factorisation reused)" : "");
    if (r->max_u_node >= 0)
        printf("  largest displacement %.6g at node %d\n", r->max_u, m->node_id[r->max_u_node]);
    printf("  applied load  F = [%.6g %.6g %.6g]  M = [%.6g %.6g %.6g]\n", A[0], A[1], A[2], A[3], A[4], A[5]);
    printf("  reactions     F = [%.6g %.6g %.6g]  M = [%.6g %.6g %.6g]\n", R[0], R[1], R[2], R[3], R[4], R[5]);
    printf("  timings: assemble %.3f s, analyse %.3f s, factorise %.3f s, solve %.3f s\n",
           r->assemble_s, r->analyse_s, r->factor_s, r->solve_s);
    printf("  wrote %s\n", vtu);
}

/* Library messages about a step start "line N: "; make them "MODEL:N: ", others "MODEL: ",
 * except those that already name one of the model's files (an element's "FILE:LINE: "). */
static void name_file(fh_error *err, const char *path, const fem_model *m)
{
    for (int i = 0; m && i < m->nfile; i++) {
        size_t k = strlen(m->files[i]);
        if (!strncmp(err->msg, m->files[i], k) && err->msg[k] == ':') return;
    }
    int line = 0, used = 0;
    if (sscanf(err->msg, "line %d: %n", &line, &used) >= 1 && used > 0) {
        char rest[1024];
        snprintf(rest, sizeof rest, "%s", err->msg + used);
        snprintf(err->msg, sizeof err->msg, "%.900s:%d: %s", path, line, rest);
    } else fh_error_prefix(err, "%s: ", path);
}

static int parse_args(int argc, char **argv, const char **model, const char **dir, int *json)
{
    *model = NULL; *dir = NULL; *json = 0;
    if (cli_help(argc, argv, usage, help)) return -1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json")) *json = 1;
        else if (!strcmp(argv[i], "--ordering")) {
            if (++i >= argc) return cli_usage(usage, "static: --ordering needs a name");
            if (cli_set_ordering(usage, "static", argv[i])) return FH_EXIT_BADINPUT;
        }
        else if (!strcmp(argv[i], "-o")) {
            if (++i >= argc) return cli_usage(usage, "static: -o needs a folder");
            *dir = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) return cli_usage(usage, "static: unknown option '%s'", argv[i]);
        else if (*model) return cli_usage(usage, "static: more than one model ('%s')", argv[i]);
        else *model = argv[i];
    }
    if (!*model) return cli_usage(usage, "static: no model given");
    return 0;
}

static int run(const char *model_path, const char *dir, int json, fh_error *err)
{
    fem_model *m = NULL;
    fem_static_run *run = NULL;
    char *doc = NULL;
    size_t doclen = 0;
    FILE *mem = NULL;
    int rc = fem_inp_read(model_path, &cli_warn_stderr, &m, err);
    if (rc) return rc ? rc : FH_EXIT_BADINPUT;
    if ((rc = fem_static_solve(m, &run, err))) {
        name_file(err, model_path, m);
        goto done;
    }
    if ((rc = fh_mkdir_p(dir, err))) goto done;
    if (json) {
        if (!(mem = open_memstream(&doc, &doclen))) { rc = fh_fail(err, FH_EXIT_FAILED, "out of memory"); goto done; }
    }
    json_writer w;
    json_init(&w, mem);
    if (json) {
        json_begin_object(&w);
        json_kv_str(&w, "model", model_path);
        json_kv_int(&w, "nodes", m->nnode);
        json_kv_int(&w, "elements", m->nelem);
        json_kv_int(&w, "dof", run->nresult ? run->res[0].neq : 0);
        json_key(&w, "steps");
        json_begin_array(&w);
    }
    for (int k = 0; k < run->nresult; k++) {
        char name[FEM_NAME_MAX + 32], path[4096 + 128];
        vtu_name(k, m->step[run->res[k].step].name, name, sizeof name);
        fh_path_join(path, sizeof path, dir, name);
        if ((rc = write_vtu(path, m, &run->res[k], err))) goto done;
        if (json) json_step(&w, m, &run->res[k], path);
        else print_text(m, &run->res[k], path);
    }
    if (json) {
        json_end_array(&w);
        json_end_object(&w);
        json_finish(&w);
        fclose(mem); mem = NULL;
        if (w.nonfinite) { rc = fh_fail(err, FH_EXIT_FAILED, "%s: the results contain %d non-finite values", model_path, w.nonfinite); goto done; }
        fwrite(doc, 1, doclen, stdout);
    }
done:
    if (mem) fclose(mem);
    free(doc);
    fem_static_run_free(run);
    fem_model_free(m);
    return rc;
}

int cmd_static(int argc, char **argv)
{
    const char *model, *dir;
    int json;
    int rc = parse_args(argc, argv, &model, &dir, &json);
    if (rc) return rc < 0 ? 0 : rc;   /* -1: help was printed */
    char stem[512], defdir[600];
    if (!dir) {
        model_stem(model, stem, sizeof stem);
        snprintf(defdir, sizeof defdir, "out/%s", stem);
        dir = defdir;
    }
    fh_error err = { 0, "" };
    rc = run(model, dir, json, &err);
    if (rc) return cli_report(&err);
    return 0;
}
