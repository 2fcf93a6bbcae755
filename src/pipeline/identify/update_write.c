/* The outputs of `fehybrid update` (update.h). The updated deck is the input deck's own
 * text with the fitted values written over the old ones on their data lines (the first
 * field of a *SHELL SECTION's or *MASS's first data line, of a *SPRING's last one, of the
 * material's *ELASTIC line), and *INCLUDE paths made absolute so that it reads the same
 * files from its new folder. The updated case is the input case's text with
 * structure.mesh pointing at the updated deck and its other paths made absolute. */
#define _XOPEN_SOURCE 700   /* realpath */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "case/toml.h"
#include "fem/fem_sens.h"
#include "fem/reader/fem_inp.h"
#include "pipeline/identify/update.h"
#include "util/json.h"
#include "util/json_file.h"
#include "util/outfile.h"

typedef struct deck_lines { char *text; int n; char **line; } deck_lines;

static int split_lines(char *text, deck_lines *d)
{
    int n = 1;
    for (char *p = text; *p; p++) n += *p == '\n';
    d->text = text;
    d->line = malloc(sizeof(char *) * (size_t)(n + 1));
    if (!d->line) return -1;
    d->n = 0;
    for (char *p = text; p;) {
        d->line[d->n++] = p;
        char *e = strchr(p, '\n');
        if (e) *e++ = 0;
        p = e && *e ? e : NULL;
    }
    for (int i = 0; i < d->n; i++) {   /* CR of CRLF files */
        size_t k = strlen(d->line[i]);
        if (k && d->line[i][k - 1] == '\r') d->line[i][k - 1] = 0;
    }
    return 0;
}

/* Case-insensitive strstr (strcasestr is not POSIX). */
static const char *find_ci(const char *s, const char *w)
{
    size_t n = strlen(w);
    for (; *s; s++)
        if (!strncasecmp(s, w, n)) return s;
    return NULL;
}

static int is_kw(const char *s) { while (*s == ' ' || *s == '\t') s++; return s[0] == '*' && s[1] != '*'; }
static int is_data(const char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    return *s && *s != '*';
}

/* The 0-based line of a keyword's first (last: its last) data line, -1 when none. */
static int data_line(const deck_lines *d, int kw, int last)
{
    int found = -1;
    for (int i = kw + 1; i < d->n && !is_kw(d->line[i]); i++)
        if (is_data(d->line[i])) {
            found = i;
            if (!last) break;
        }
    return found;
}

/* The *ELASTIC data line of material name, -1 when it is not in this file. */
static int elastic_line(const deck_lines *d, const char *name)
{
    for (int i = 0; i < d->n; i++) {
        if (!is_kw(d->line[i]) || strncasecmp(d->line[i] + strspn(d->line[i], " \t"), "*MATERIAL", 9)) continue;
        const char *p = find_ci(d->line[i], "NAME=");
        if (!p) continue;
        p += 5;
        while (*p == ' ') p++;
        size_t n = strcspn(p, " ,\t");
        if (n != strlen(name) || strncasecmp(p, name, n)) continue;
        for (int j = i + 1; j < d->n; j++) {
            if (!is_kw(d->line[j])) continue;
            const char *k = d->line[j] + strspn(d->line[j], " \t");
            if (!strncasecmp(k, "*MATERIAL", 9)) return -1;
            if (!strncasecmp(k, "*ELASTIC", 8)) return data_line(d, j, 0);
        }
    }
    return -1;
}

/* The line holding parameter k's value in the top file, -1 (err set) when it is elsewhere. */
static int value_line(const fh_case *c, const fem_model *m, const deck_lines *d, int k, fh_error *err)
{
    const fh_update_param *up = &c->update.par[k];
    fem_sens_param p;
    if (fem_sens_param_find(m, fem_sens_kind_parse(up->kind), up->target, &p, err)) return -1;
    int line = -1;
    if (p.kind == FEM_SENS_E) line = elastic_line(d, up->target);
    else {
        const fem_section *s = &m->sec[p.target];
        if (!strcmp(s->file, c->structure.mesh) && s->line >= 1 && s->line <= d->n)
            line = data_line(d, s->line - 1, p.kind == FEM_SENS_SPRING);
    }
    if (line < 0)
        fh_fail(err, FH_EXIT_BADINPUT, "%s: update.parameters.%s: the %s of %s is not written in %s itself (an "
                "*INCLUDE'd file): the updated deck cannot be written", c->path, up->name, up->kind, up->target,
                c->structure.mesh);
    return line;
}

/* One line of the updated deck: a new first field, an *INCLUDE made absolute, or as it was. */
static void put_line(FILE *f, const char *l, const double *v, const char *deck_dir)
{
    if (v) {
        const char *rest = strchr(l, ',');
        fprintf(f, "%.15g%s\n", *v, rest ? rest : "");
        return;
    }
    const char *in = is_kw(l) && find_ci(l, "*INCLUDE") ? find_ci(l, "INPUT=") : NULL;
    if (in && in[6] && in[6] != '/') {
        fprintf(f, "%.*s%s/%s\n", (int)(in + 6 - l), l, deck_dir, in + 6);
        return;
    }
    fprintf(f, "%s\n", l);
}

static int write_deck(const fh_case *c, const update_result *r, const char *path, fh_error *err)
{
    fem_model *m = NULL;
    char *text = NULL, dir[4096], absdir[4096];
    size_t len;
    deck_lines d = { 0 };
    int rc = fem_inp_read(c->structure.mesh, NULL, &m, err), *at = NULL;
    if (!rc) rc = toml_read_file(c->structure.mesh, &text, &len, err);
    if (!rc && split_lines(text, &d)) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (!rc && !(at = malloc(sizeof(int) * (size_t)(d.n + 1)))) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; !rc && i < d.n; i++) at[i] = -1;
    for (int k = 0; !rc && k < r->np; k++) {
        int line = value_line(c, m, &d, k, err);
        if (line < 0) rc = FH_EXIT_BADINPUT;
        else at[line] = k;
    }
    fh_path_dir(dir, sizeof dir, c->structure.mesh);
    if (!realpath(dir, absdir)) snprintf(absdir, sizeof absdir, "%s", dir);
    fh_outfile o;
    if (!rc) rc = fh_outfile_open(&o, path, err);
    if (!rc) {
        fprintf(o.f, "** fehybrid update: %s with the fitted values of %s\n", c->structure.mesh, c->path);
        for (int i = 0; i < d.n; i++) put_line(o.f, d.line[i], at[i] >= 0 ? &r->value[at[i]] : NULL, absdir);
        rc = fh_outfile_commit(&o, err);
    }
    free(at);
    free(d.line);
    free(text);
    fem_model_free(m);
    return rc;
}

/* A TOML basic string of s. */
static void toml_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') fputc('\\', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

typedef struct splice { size_t start, end; int raw; char val[4200]; } splice;   /* raw: no quotes */

/* The string value table.key of the case: its span and an absolute path (or, for
 * structure.mesh, the updated deck's name) to put there. */
static void add_splice(const toml_doc *doc, const char *table, const char *key, const char *val, splice *sp, int *n)
{
    const toml_value *v = toml_get(toml_get(doc->root, table), key);
    if (!v || v->type != TOML_STRING || v->end <= v->start) return;
    char abs[4096];
    if (!val && v->s[0] != '/') {
        char dir[4096], joined[8200];
        fh_path_dir(dir, sizeof dir, doc->name);
        snprintf(joined, sizeof joined, "%s/%s", dir, v->s);
        if (!realpath(joined, abs)) return;
        val = abs;
    }
    if (!val) return;
    sp[*n].start = v->start;
    sp[*n].end = v->end;
    sp[*n].raw = 0;
    snprintf(sp[*n].val, sizeof sp[*n].val, "%s", val);
    (*n)++;
}

/* With a damping fit: transient.damping = "rayleigh" and rayleigh_alpha, rayleigh_beta the
 * fitted values, written over the case's own keys, or added below its [transient] header,
 * or (no such header) in a [transient] table at the end (*tail). */
static void damping_splices(const toml_doc *doc, const char *text, size_t len, const update_result *r, splice *sp,
                            int *n, char *tail, size_t ntail)
{
    static const char *key[3] = { "damping", "rayleigh_alpha", "rayleigh_beta" };
    char val[3][64], add[400] = "";
    snprintf(val[0], sizeof val[0], "\"rayleigh\"");
    snprintf(val[1], sizeof val[1], "%.15g", r->alpha[1]);
    snprintf(val[2], sizeof val[2], "%.15g", r->beta[1]);
    const toml_value *tr = toml_get(doc->root, "transient");
    for (int k = 0; k < 3; k++) {
        const toml_value *v = toml_get(tr, key[k]);
        if (v && v->end > v->start) {
            sp[*n] = (splice){ .start = v->start, .end = v->end, .raw = 1 };
            snprintf(sp[(*n)++].val, sizeof sp[0].val, "%s", val[k]);
        } else {
            size_t at = strlen(add);
            snprintf(add + at, sizeof add - at, "%s = %s\n", key[k], val[k]);
        }
    }
    tail[0] = 0;
    if (!add[0]) return;
    if (tr && tr->end > tr->start) {   /* just after the header's line */
        size_t at = tr->end;
        while (at < len && text[at] != '\n') at++;
        at += at < len;
        sp[*n] = (splice){ .start = at, .end = at, .raw = 1 };
        snprintf(sp[(*n)++].val, sizeof sp[0].val, "%s%s", at == len && len && text[len - 1] != '\n' ? "\n" : "", add);
    } else {
        snprintf(tail, ntail, "%s\n[transient]   # fitted by fehybrid update\n%s", len && text[len - 1] != '\n' ? "\n" : "",
                 add);
    }
}

static int write_case(const fh_case *c, const update_result *r, const char *path, fh_error *err)
{
    char *text = NULL, tail[600] = "";
    size_t len;
    toml_doc *doc = NULL;
    splice sp[7];
    int n = 0, rc = toml_read_file(c->path, &text, &len, err);
    if (!rc) rc = toml_parse_string(c->path, text, &doc, err);
    if (!rc) {
        add_splice(doc, "structure", "mesh", "updated.inp", sp, &n);
        add_splice(doc, "measured", "file", NULL, sp, &n);
        add_splice(doc, "update", "measured", NULL, sp, &n);
        if (r->has_damping) damping_splices(doc, text, len, r, sp, &n, tail, sizeof tail);
        for (int a = 0; a < n; a++)   /* in the order of the text */
            for (int b = a + 1; b < n; b++)
                if (sp[b].start < sp[a].start) { splice t = sp[a]; sp[a] = sp[b]; sp[b] = t; }
    }
    fh_outfile o;
    if (!rc) rc = fh_outfile_open(&o, path, err);
    if (!rc) {
        size_t at = 0;
        for (int a = 0; a < n; a++) {
            fwrite(text + at, 1, sp[a].start - at, o.f);
            if (sp[a].raw) fputs(sp[a].val, o.f);
            else toml_str(o.f, sp[a].val);
            at = sp[a].end;
        }
        fwrite(text + at, 1, len - at, o.f);
        fputs(tail, o.f);
        rc = fh_outfile_commit(&o, err);
    }
    toml_free(doc);
    free(text);
    return rc;
}

/* damping: null without a fit, else the Rayleigh coefficients and ratios before and after. */
static void json_damping(json_writer *w, const update_result *r)
{
    json_key(w, "damping");
    if (!r->has_damping) { json_null(w); return; }
    json_begin_object(w);
    json_kv_str(w, "model", "rayleigh");
    json_kv_str(w, "before_model", r->damping_before_modal ? "modal" : "rayleigh");
    json_kv_num_or_null(w, "alpha_before", r->alpha[0]);
    json_kv_num_or_null(w, "beta_before", r->beta[0]);
    json_kv_num(w, "alpha_after", r->alpha[1]);
    json_kv_num(w, "beta_after", r->beta[1]);
    json_kv_num_array(w, "zeta_measured", r->zeta_meas, r->nm);
    json_kv_num_array(w, "zeta_before", r->zeta_before, r->nm);
    json_kv_num_array(w, "zeta_after", r->zeta_after, r->nm);
    json_kv_num(w, "rms_error", r->damping_rms);
    json_end_object(w);
}

/* cost: the time of the stages (docs/update.md). */
static void json_cost(json_writer *w, const update_result *r)
{
    json_key(w, "cost");
    json_begin_object(w);
    json_kv_int(w, "modes_runs", r->nmodes_runs);
    json_kv_num(w, "modes_s", r->modes_s);
    json_kv_num(w, "sensitivities_s", r->sens_s);
    json_kv_num_or_null(w, "sensitivities_per_modes_run", r->nmodes_runs && r->modes_s > 0 && r->njac ?
                        (r->sens_s / r->njac) / (r->modes_s / r->nmodes_runs) : NAN);
    json_kv_num(w, "modes_cpu_s", r->modes_cpu_s);
    json_kv_num(w, "sensitivities_cpu_s", r->sens_cpu_s);
    json_kv_num_or_null(w, "sensitivities_per_modes_run_cpu", r->nmodes_runs && r->modes_cpu_s > 0 && r->njac ?
                        (r->sens_cpu_s / r->njac) / (r->modes_cpu_s / r->nmodes_runs) : NAN);
    json_kv_int(w, "sensitivity_evaluations", r->njac);
    json_kv_num(w, "shape_sensitivities_s", r->shape_s);
    json_kv_num(w, "shape_factor_s", r->factor_s);
    json_kv_int(w, "shape_solves", r->shape_solves);
    json_kv_int(w, "shape_cg_iterations", r->shape_iterations);
    json_kv_num_or_null(w, "iteration_s", r->nmodes_runs && r->njac ? (r->modes_s + r->factor_s) / r->nmodes_runs +
                        (r->sens_s + r->shape_s) / r->njac : NAN);
    json_end_object(w);
}

/* left_out[]: the measured modes like no FE mode, not fitted. */
static void json_left_out(json_writer *w, const update_result *r)
{
    json_key(w, "left_out");
    json_begin_array(w);
    for (int l = 0; l < r->nleft; l++) {
        json_begin_object(w);
        json_kv_int(w, "index", r->left_mode[l]);
        json_kv_num(w, "f_hz", r->left_f_hz[l]);
        json_kv_int(w, "fe_mode", r->left_fe[l]);
        json_kv_num(w, "mac", r->left_mac[l]);
        json_end_object(w);
    }
    json_end_array(w);
}

/* sensitivities {name: [(d f_i / d s_k) / f~_i by measured mode]} at the start. */
static void json_sensitivities(json_writer *w, const fh_case_update *u, const update_result *r)
{
    json_key(w, "sensitivities");
    json_begin_object(w);
    for (int k = 0; k < r->np; k++) {
        json_key(w, u->par[k].name);
        json_begin_array(w);
        for (int i = 0; i < r->nm; i++) json_num(w, r->sens[(size_t)i * r->np + k]);
        json_end_array(w);
    }
    json_end_object(w);
}

typedef struct json_ctx { const fh_case *c; const update_measured *ms; const update_result *r; } json_ctx;

static void json_members(json_writer *w, const void *vctx)
{
    const json_ctx *x = vctx;
    const update_result *r = x->r;
    const fh_case_update *u = &x->c->update;
    json_key(w, "parameters");
    json_begin_object(w);
    for (int k = 0; k < r->np; k++) json_kv_num(w, u->par[k].name, r->scale[k]);
    json_end_object(w);
    json_key(w, "parameter_details");
    json_begin_array(w);
    for (int k = 0; k < r->np; k++) {
        json_begin_object(w);
        json_kv_str(w, "name", u->par[k].name);
        json_kv_str(w, "kind", u->par[k].kind);
        json_kv_str(w, "target", u->par[k].target);
        json_kv_num(w, "initial", u->par[k].initial);
        json_kv_num(w, "lower", u->par[k].lower);
        json_kv_num(w, "upper", u->par[k].upper);
        json_kv_num(w, "scale", r->scale[k]);
        json_kv_num(w, "value", r->value[k]);
        json_kv_bool(w, "fitted", !r->unidentifiable[k]);
        json_end_object(w);
    }
    json_end_array(w);
    json_kv_num_array(w, "frequencies_before_hz", r->f_before, r->nm);
    json_kv_num_array(w, "frequencies_after_hz", r->f_after, r->nm);
    json_kv_num_array(w, "frequencies_measured_hz", r->f_meas, r->nm);
    json_key(w, "mac");
    json_begin_array(w);
    for (int i = 0; i < r->nm; i++)
        if (isfinite(r->mac[i])) json_num(w, r->mac[i]); else json_null(w);
    json_end_array(w);
    json_key(w, "mac_before");
    json_begin_array(w);
    for (int i = 0; i < r->nm; i++)
        if (isfinite(r->mac_before[i])) json_num(w, r->mac_before[i]); else json_null(w);
    json_end_array(w);
    json_key(w, "fe_modes");
    json_begin_array(w);
    for (int i = 0; i < r->nm; i++) json_int(w, r->fe_mode[i]);
    json_end_array(w);
    json_left_out(w, r);
    json_kv_int(w, "iterations", r->iterations);
    json_kv_bool(w, "converged", r->converged);
    json_kv_num(w, "objective_before", r->objective_before);
    json_kv_num(w, "objective_after", r->objective_after);
    json_key(w, "objective_terms");
    json_begin_object(w);
    json_kv_num(w, "mac_weight", r->mac_weight);
    json_kv_num(w, "frequency_before", r->obj_f[0]);
    json_kv_num(w, "frequency_after", r->obj_f[1]);
    json_kv_num(w, "mac_before", r->obj_mac[0]);
    json_kv_num(w, "mac_after", r->obj_mac[1]);
    json_end_object(w);
    json_damping(w, r);
    json_kv_num_array(w, "singular_values", r->sv, r->nsv);
    json_sensitivities(w, u, r);
    json_kv_num(w, "svd_tolerance", u->svd_tolerance);
    json_key(w, "unidentifiable");
    json_begin_array(w);
    for (int k = 0; k < r->np; k++)
        if (r->unidentifiable[k]) json_str(w, u->par[k].name);
    json_end_array(w);
    json_kv_num_or_null(w, "gradient_check", r->gradient_check);
    json_kv_num_or_null(w, "gradient_check_mac", r->gradient_check_mac);
    json_cost(w, r);
    json_kv_str(w, "updated_deck", "updated.inp");
    json_kv_str(w, "updated_case", "updated.toml");
}

int update_write(const fh_case *c, const update_measured *ms, const update_result *r, const char *dir,
                 fh_error *err)
{
    char p[4200];
    int rc = write_deck(c, r, fh_path_join(p, sizeof p, dir, "updated.inp"), err);
    if (!rc) rc = write_case(c, r, fh_path_join(p, sizeof p, dir, "updated.toml"), err);
    json_ctx x = { c, ms, r };
    if (!rc) rc = fh_json_write_file(fh_path_join(p, sizeof p, dir, "update.json"), json_members, &x, err);
    return rc;
}
