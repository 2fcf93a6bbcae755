/* `fehybrid static MODEL.inp [--json] [-o DIR]`: solves every *STATIC step of an .inp and
 * reports, per step, the displacements and rotations of every node set of at most 20
 * nodes, the resultant of the reactions against that of the applied load, timings, and
 * writes DIR/stepN_NAME.vtu (displacement, rotation, and the stress field of fem_stress.h:
 * cell fields at the element centres, point fields averaged within each ELSET), and gives
 * per step and ELSET the largest von Mises stress with its element, surface and place.
 * DIR defaults to out/MODEL (the model's file name without .inp, under the current
 * folder). --json prints only the JSON document on stdout; warnings go to stderr. */
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "fem/reader/fem_inp.h"
#include "fem/fem_balance.h"
#include "fem/fem_static.h"
#include "fem/fem_stress.h"
#include "fem/elements/fem_element.h"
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
    "the nodes of every *NSET of at most 20 nodes, reaction sums (N), and per ELSET the\n"
    "largest von Mises stress (Pa) with its element, surface and place. DIR/stepN_NAME.vtu\n"
    "holds the stress field (docs/stress.md).\n"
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

/* Cell fields of the stress field: per element, scalars gathered from its arrays. */
typedef struct vtu_bufs { double *c[24]; double *p[12]; } vtu_bufs;

static void free_bufs(vtu_bufs *b)
{
    for (int i = 0; i < 24; i++) free(b->c[i]);
    for (int i = 0; i < 12; i++) free(b->p[i]);
}

/* out[e*nc + k] = src[e*stride + off + k] for k < nc (nc 1 or 3, padded with zeros). */
static double *gather(const double *src, int n, int stride, int off, int take, int nc)
{
    double *o = calloc((size_t)(n ? n : 1) * (size_t)nc, sizeof *o);
    if (!o) return NULL;
    for (int e = 0; e < n; e++)
        for (int k = 0; k < take; k++) o[(size_t)e * nc + k] = src[(size_t)e * stride + off + k];
    return o;
}

static int stress_fields(const fem_model *m, const fem_stress_field *sf, vtu_bufs *b, fem_vtu_field *cf, int *ncf,
                         fem_vtu_field *pf, int *npf)
{
    int ne = m->nelem, nn = m->nnode, k = 0, q = 0;
    static const char *surf[3] = {"bottom", "mid", "top"};
    static char names[16][48], pnames[12][48];
    for (int s = 0; s < 3; s++) {
        snprintf(names[k], sizeof names[k], "von_mises_%s", surf[s]);
        b->c[k] = gather(sf->mises, ne, 3, s, 1, 1); cf[k] = (fem_vtu_field){names[k], 1, b->c[k]}; k++;
        snprintf(names[k], sizeof names[k], "principal_%s", surf[s]);   /* s1, s2, 0 */
        b->c[k] = gather(sf->principal, ne, 6, 2 * s, 2, 3); cf[k] = (fem_vtu_field){names[k], 3, b->c[k]}; k++;
        snprintf(pnames[q], sizeof pnames[q], "nodal_von_mises_%s", surf[s]);
        b->p[q] = gather(sf->node_mises, nn, 3, s, 1, 1); pf[q] = (fem_vtu_field){pnames[q], 1, b->p[q]}; q++;
        snprintf(pnames[q], sizeof pnames[q], "nodal_principal_%s", surf[s]);
        b->p[q] = gather(sf->node_principal, nn, 6, 2 * s, 2, 3); pf[q] = (fem_vtu_field){pnames[q], 3, b->p[q]}; q++;
    }
    b->c[k] = gather(sf->sig, ne, 9, 6, 3, 3); cf[k] = (fem_vtu_field){"stress_top_local", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->sig, ne, 9, 3, 3, 3); cf[k] = (fem_vtu_field){"stress_mid_local", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->sig, ne, 9, 0, 3, 3); cf[k] = (fem_vtu_field){"stress_bottom_local", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->N, ne, 3, 0, 3, 3); cf[k] = (fem_vtu_field){"membrane_force_local", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->M, ne, 3, 0, 3, 3); cf[k] = (fem_vtu_field){"bending_moment_local", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->Q, ne, 2, 0, 2, 3); cf[k] = (fem_vtu_field){"shear_force_local", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->frame, ne, 9, 0, 3, 3); cf[k] = (fem_vtu_field){"local_e1", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->frame, ne, 9, 6, 3, 3); cf[k] = (fem_vtu_field){"local_e3", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->beam_force, ne, 6, 0, 3, 3); cf[k] = (fem_vtu_field){"beam_force", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->beam_force, ne, 6, 3, 3, 3); cf[k] = (fem_vtu_field){"beam_moment", 3, b->c[k]}; k++;
    b->c[k] = gather(sf->beam_stress, ne, 3, 0, 3, 3); cf[k] = (fem_vtu_field){"beam_stress", 3, b->c[k]}; k++;
    pf[q++] = (fem_vtu_field){"nodal_membrane_force", 6, sf->node_N};
    pf[q++] = (fem_vtu_field){"nodal_bending_moment", 6, sf->node_M};
    *ncf = k; *npf = q;
    for (int i = 0; i < k; i++) if (!cf[i].data) return -1;
    for (int i = 0; i < q; i++) if (!pf[i].data) return -1;
    return 0;
}

/* Displacement, rotation and stresses of one step into DIR. */
static int write_vtu(const char *path, const fem_model *m, const fem_static_result *r, const fem_stress_field *sf,
                     fh_error *err)
{
    double *u = malloc(sizeof(double) * 3 * (size_t)(m->nnode ? m->nnode : 1));
    double *rot = malloc(sizeof(double) * 3 * (size_t)(m->nnode ? m->nnode : 1));
    vtu_bufs b = {{0}, {0}};
    fem_vtu_field pf[16], cf[24];
    int ncf = 0, npf = 0, rc;
    if (!u || !rot || stress_fields(m, sf, &b, cf, &ncf, pf + 2, &npf)) {
        rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
        goto done;
    }
    for (int i = 0; i < m->nnode; i++)
        for (int k = 0; k < 3; k++) { u[3 * i + k] = r->u[6 * i + k]; rot[3 * i + k] = r->u[6 * i + 3 + k]; }
    pf[0] = (fem_vtu_field){ "displacement", 3, u };
    pf[1] = (fem_vtu_field){ "rotation", 3, rot };
    rc = fem_vtu_write(path, m, pf, 2 + npf, cf, ncf, err);
done:
    free(u); free(rot); free_bufs(&b);
    return rc;
}

static const char *surface_name(int s, int beam)
{
    if (beam) return "extreme_fibre";
    return s == FEM_SURF_TOP ? "top" : s == FEM_SURF_BOTTOM ? "bottom" : "mid";
}

/* Per ELSET: the largest von Mises stress, its element, surface and place. */
static void json_stress(json_writer *w, const fem_model *m, const fem_stress_field *sf)
{
    json_key(w, "stress");
    json_begin_object(w);
    for (int g = 0; g < sf->ngroup; g++) {
        const fem_stress_group *G = &sf->group[g];
        if (G->max_elem < 0) continue;
        json_key(w, G->name);
        json_begin_object(w);
        json_kv_num(w, "max_mises_pa", G->max_mises);
        json_kv_int(w, "element", m->elem[G->max_elem].id);
        json_kv_str(w, "surface", surface_name(G->max_surface, G->is_beam));
        json_kv_str(w, "at", G->max_node >= 0 ? "node" : "centre");
        json_kv_int(w, "node", G->max_node >= 0 ? m->node_id[G->max_node] : -1);
        json_kv_num_array(w, "coordinates", G->max_xyz, 3);
        json_kv_int(w, "elements", G->nelem);
        json_end_object(w);
    }
    json_end_object(w);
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

static void json_step(json_writer *w, const fem_model *m, const fem_static_result *r, const fem_stress_field *sf,
                      const char *vtu)
{
    json_begin_object(w);
    json_kv_str(w, "name", m->step[r->step].name);
    json_kv_int(w, "dof", r->neq);
    json_nsets(w, m, r);
    fem_static_balance bal;
    fem_static_balance_of(r, &bal);
    json_kv_num_array(w, "reaction_sum", bal.reaction, 6);
    json_kv_num_array(w, "applied_load_sum", bal.applied, 6);
    json_kv_num(w, "force_imbalance", bal.force_imbalance);
    json_kv_num(w, "max_displacement", r->max_u);
    json_kv_int(w, "max_displacement_node", r->max_u_node >= 0 ? m->node_id[r->max_u_node] : -1);
    json_stress(w, m, sf);
    json_kv_str(w, "vtu", vtu);
    json_kv_bool(w, "reused_factorisation", r->reused_factor);
    json_kv_num(w, "factor_nnz", r->nnz_factor);
    json_key(w, "timings_s");
    json_begin_object(w);
    json_kv_num(w, "assemble", r->assemble_s);
    json_kv_num(w, "analyse", r->analyse_s);
    json_kv_num(w, "factorise", r->factor_s);
    json_kv_num(w, "solve", r->solve_s);
    json_kv_num(w, "stress", sf->seconds);
    json_end_object(w);
    json_end_object(w);
}

static void print_text(const fem_model *m, const fem_static_result *r, const fem_stress_field *sf, const char *vtu)
{
    fem_static_balance bal;
    fem_static_balance_of(r, &bal);
    const double *R = bal.reaction, *A = bal.applied;
    printf("step '%s': %d equations%s\n", m->step[r->step].name, r->neq,
           r->reused_factor ? " (factorisation reused)" : "");
    if (r->max_u_node >= 0)
        printf("  largest displacement %.6g at node %d\n", r->max_u, m->node_id[r->max_u_node]);
    printf("  applied load  F = [%.6g %.6g %.6g]  M = [%.6g %.6g %.6g]\n", A[0], A[1], A[2], A[3], A[4], A[5]);
    printf("  reactions     F = [%.6g %.6g %.6g]  M = [%.6g %.6g %.6g]\n", R[0], R[1], R[2], R[3], R[4], R[5]);
    for (int g = 0; g < sf->ngroup; g++) {
        const fem_stress_group *G = &sf->group[g];
        if (G->max_elem < 0) continue;
        char at[32];
        if (G->max_node >= 0) snprintf(at, sizeof at, "node %d", m->node_id[G->max_node]);
        else snprintf(at, sizeof at, "centre");
        printf("  %-20s largest von Mises %.4g MPa, element %d, %s, %s (%.4g, %.4g, %.4g)\n", G->name,
               G->max_mises / 1e6, m->elem[G->max_elem].id, surface_name(G->max_surface, G->is_beam), at,
               G->max_xyz[0], G->max_xyz[1], G->max_xyz[2]);
    }
    printf("  timings: assemble %.3f s, analyse %.3f s, factorise %.3f s, solve %.3f s, stresses %.3f s\n",
           r->assemble_s, r->analyse_s, r->factor_s, r->solve_s, sf->seconds);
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

static int parse_args(int argc, char **argv, const char **model, const char **dir, int *json, fem_factor_options *fo)
{
    *model = NULL; *dir = NULL; *json = 0;
    if (cli_help(argc, argv, usage, help)) return -1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json")) *json = 1;
        else if (!strcmp(argv[i], "--ordering")) {
            if (++i >= argc) return cli_usage(usage, "static: --ordering needs a name");
            if (cli_set_ordering(usage, "static", argv[i], fo)) return FH_EXIT_BADINPUT;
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

static int run(const char *model_path, const char *dir, int json, const fem_factor_options *fo, fh_error *err)
{
    fem_model *m = NULL;
    fem_static_run *run = NULL;
    char *doc = NULL;
    size_t doclen = 0;
    FILE *mem = NULL;
    int rc = fem_inp_read(model_path, &cli_warn_stderr, &m, err);
    if (rc) return rc ? rc : FH_EXIT_BADINPUT;
    if ((rc = fem_static_solve(m, fo, &run, err))) {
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
        fem_stress_field *sf = NULL;
        if ((rc = fem_stress_compute(m, run->res[k].u, &sf, err))) { name_file(err, model_path, m); goto done; }
        rc = write_vtu(path, m, &run->res[k], sf, err);
        if (!rc && json) json_step(&w, m, &run->res[k], sf, path);
        else if (!rc) print_text(m, &run->res[k], sf, path);
        fem_stress_free(sf);
        if (rc) goto done;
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
    fem_factor_options fo = FEM_FACTOR_DEFAULTS;   /* the factorisations' options, from the command line */
    int rc = parse_args(argc, argv, &model, &dir, &json, &fo);
    if (rc) return rc < 0 ? 0 : rc;   /* -1: help was printed */
    char stem[512], defdir[600];
    if (!dir) {
        model_stem(model, stem, sizeof stem);
        snprintf(defdir, sizeof defdir, "out/%s", stem);
        dir = defdir;
    }
    fh_error err = { 0, "" };
    rc = run(model, dir, json, &fo, &err);
    if (rc) return cli_report(&err);
    return 0;
}
