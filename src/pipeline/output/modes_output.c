/* The modes stage's outputs, shared by `fehybrid modes` and `fehybrid run` (see
 * modes_output.h). */
#include "pipeline/output/modes_output.h"
#include "fem/fem_vtu.h"
#include "util/json_file.h"
#include "util/outfile.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

void modes_analysis_json(json_writer *w, const fem_model *m, const pipeline_modes *an)
{
    const fem_modes *md = an->md;
    const fem_modal_mass *mm = an->mm;
    json_kv_str(w, "step", an->step ? an->step->name : "");
    json_kv_int(w, "dof", md->n);
    json_kv_num_array(w, "frequencies_hz", md->freq_hz, md->nev);
    json_key(w, "modes");
    json_begin_array(w);
    for (int j = 0; j < md->nev; j++) {
        json_begin_object(w);
        json_kv_int(w, "mode", j + 1);
        json_kv_num(w, "f_hz", md->freq_hz[j]);
        if (an->name) json_kv_str(w, "name", an->name[j]);
        json_kv_num(w, "omega2", md->omega2[j]);
        json_kv_num(w, "generalized_mass", mm->gen_mass[j]);
        json_kv_num_array(w, "participation", mm->participation + 3 * j, 3);
        json_kv_num_array(w, "effective_mass_kg", mm->eff_mass + 3 * j, 3);
        json_kv_num_array(w, "effective_mass_share_cumulative", mm->cum_share + 3 * j, 3);
        json_kv_num(w, "residual", md->residual[j]);
        json_end_object(w);
    }
    json_end_array(w);
    json_kv_num_array(w, "total_mass_kg", mm->total_mass, 3);
    json_kv_num(w, "model_mass_kg", fem_model_total_mass(m));
    json_key(w, "checks");
    json_begin_object(w);
    json_kv_num(w, "max_residual", an->max_residual);
    json_kv_num(w, "max_orth_error", md->max_orth_err);
    json_kv_int(w, "sturm_count", md->sturm_count);
    json_kv_num(w, "sturm_shift", md->sturm_shift);
    json_kv_str(w, "sturm_factorisation", md->sturm_own_ldlt == 2 ? "none_from_transient_modes"
                : md->sturm_own_ldlt ? "supernodal_ldlt" : "mumps");
    json_end_object(w);
    json_key(w, "timing");
    json_begin_object(w);
    json_kv_num(w, "assemble_s", an->sys->assemble_s);
    json_kv_num(w, "factor_s", md->factor_s);
    json_kv_num(w, "lanczos_s", md->lanczos_s);
    json_kv_num(w, "check_s", md->check_s);
    json_kv_int(w, "nsolves", md->nsolves);
    json_kv_int(w, "iterations", md->iterations);
    json_kv_int(w, "restarts", md->restarts);
    json_kv_int(w, "block", md->block);
    json_kv_int(w, "block_solves", md->nblocks);
    json_kv_num(w, "lanczos_solves_s", md->solve_s);
    json_kv_num(w, "sturm_s", md->sturm_s);
    json_kv_int(w, "factorisations", md->nfactor);
    const fem_factor_method *fm = &md->factor_method;
    json_kv_str(w, "factor_method", fm->method ? fm->method : "none");
    json_kv_num(w, "ooc_scratch_bytes", fm->scratch_bytes);
    json_end_object(w);
}

/* The document's members: the first analysis at the top level, "steps" lists all. */
typedef struct modes_doc { const fem_model *m; const pipeline_modes *an; int nan; } modes_doc;

static void modes_doc_members(json_writer *w, const void *ctx)
{
    const modes_doc *d = ctx;
    modes_analysis_json(w, d->m, &d->an[0]);
    if (d->nan < 2) return;
    json_key(w, "steps");
    json_begin_array(w);
    for (int i = 0; i < d->nan; i++) {
        json_begin_object(w);
        modes_analysis_json(w, d->m, &d->an[i]);
        json_end_object(w);
    }
    json_end_array(w);
}

void modes_json_doc(FILE *f, const fem_model *m, const pipeline_modes *an, int nan, int *nonfinite)
{
    modes_doc d = { m, an, nan };
    json_writer w;
    json_init(&w, f);
    json_begin_object(&w);
    modes_doc_members(&w, &d);
    json_end_object(&w);
    json_finish(&w);
    *nonfinite = w.nonfinite;
}

int modes_write_csv(const char *path, const pipeline_modes *an, fh_error *err)
{
    fh_outfile o;
    if (fh_outfile_open(&o, path, err)) return FH_EXIT_FAILED;
    const fem_modes *md = an->md;
    const fem_modal_mass *mm = an->mm;
    /* units as util/csv_read.h's convention; the shapes count as dimensionless, so the
       generalized mass is in kg and the participation factors are ratios */
    fprintf(o.f, "mode_no,f_hz,omega2_rad2_s2,generalized_mass_kg,participation_x_1,participation_y_1,participation_z_1,"
            "effective_mass_x_kg,effective_mass_y_kg,effective_mass_z_kg,"
            "cumulative_share_x_1,cumulative_share_y_1,cumulative_share_z_1,residual_1\n");
    for (int j = 0; j < md->nev; j++) {
        const double *p = mm->participation + 3 * j, *e = mm->eff_mass + 3 * j, *c = mm->cum_share + 3 * j;
        fprintf(o.f, "%d,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.3g\n", j + 1,
                md->freq_hz[j], md->omega2[j], mm->gen_mass[j], p[0], p[1], p[2], e[0], e[1], e[2],
                c[0], c[1], c[2], md->residual[j]);
    }
    return fh_outfile_commit(&o, err) ? FH_EXIT_FAILED : 0;
}

/* Mode j's translations into d (3 per node). */
static void mode_shape(const fem_model *m, const pipeline_modes *an, int j, double *full, double *d)
{
    fem_modal_expand(an->sys, an->md, j, full);
    for (int i = 0; i < m->nnode; i++)
        for (int c = 0; c < 3; c++) d[3 * i + c] = full[6 * i + c];
}

/* PATH without its ".vtu": the stem the per-mode folder and the .pvd are named by. */
static void vtu_stem(char *buf, size_t n, const char *path)
{
    size_t l = strlen(path);
    if (l > 4 && !strcmp(path + l - 4, ".vtu")) l -= 4;
    snprintf(buf, n, "%.*s", (int)l, path);
}

/* STEM/mode_NNN.vtu, one a mode, each with the same field "mode_shape" (so ParaView can
 * colour every frame by it) and its frequency as field data, and STEM.pvd playing them
 * with the mode's number as the time step. The mesh's text and each mode's lines are the
 * ones modes.vtu was written from (t, text): formatted once for all the files. */
static int write_mode_series(const char *path, const fem_model *m, const pipeline_modes *an, const fem_vtu_mesh *t,
                             const char *const *text, fh_error *err)
{
    char stem[4096], file[4200], pvd[4200];
    vtu_stem(stem, sizeof stem, path);
    const char *slash = strrchr(stem, '/'), *base = slash ? slash + 1 : stem;
    if (an->md->nev == 0) return 0;     /* no folder without a mode to put in it */
    if (fh_mkdir_p(stem, err)) return FH_EXIT_FAILED;
    for (int j = 0; j < an->md->nev; j++) {
        double no = j + 1, f = an->md->freq_hz[j];
        fem_vtu_field pf = { "mode_shape", 3, NULL };
        fem_vtu_field fd[2] = { { "mode_no", 1, &no }, { "frequency_hz", 1, &f } };
        const char *tx[1] = { text[j] };
        snprintf(file, sizeof file, "%s/mode_%03d.vtu", stem, j + 1);
        if (fem_vtu_write_mesh(file, m, t, &pf, tx, 1, fd, 2, err)) return FH_EXIT_FAILED;
    }
    snprintf(pvd, sizeof pvd, "%s.pvd", stem);
    fh_outfile o;
    if (fh_outfile_open(&o, pvd, err)) return FH_EXIT_FAILED;
    fprintf(o.f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    for (int j = 0; j < an->md->nev; j++)
        fprintf(o.f, "    <DataSet timestep=\"%d\" part=\"0\" file=\"%s/mode_%03d.vtu\"/>  <!-- %.6g Hz -->\n", j + 1,
                base, j + 1, an->md->freq_hz[j]);
    fprintf(o.f, "  </Collection>\n</VTKFile>\n");
    return fh_outfile_commit(&o, err) ? FH_EXIT_FAILED : 0;
}

/* Every mode's translations as a point field named by its number and frequency,
 * mode_001_3.753Hz, mode_002_7.457Hz, ..., the frequencies also as field data
 * (frequencies_hz); then the series of write_mode_series. */
int modes_write_vtu(const char *path, const fem_model *m, const pipeline_modes *an, fh_error *err)
{
    int k = an->md->nev, nn = m->nnode;
    double *full = malloc((size_t)6 * (nn ? nn : 1) * sizeof *full);
    double *d = malloc((size_t)3 * (nn ? nn : 1) * sizeof *d);
    fem_vtu_field *f = calloc(k ? k : 1, sizeof *f);
    char (*names)[48] = calloc(k ? k : 1, sizeof *names);
    char **text = calloc(k ? k : 1, sizeof *text);
    fem_vtu_mesh *t = fem_vtu_mesh_new(m);
    int rc = 0;
    if (!full || !d || !f || !names || !text || !t) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int j = 0; !rc && j < k; j++) {
        mode_shape(m, an, j, full, d);
        snprintf(names[j], sizeof names[j], "mode_%03d_%.4gHz", j + 1, an->md->freq_hz[j]);
        f[j] = (fem_vtu_field){ names[j], 3, d };
        rc = fem_vtu_field_text(&f[j], nn, &text[j], err);
        f[j].data = NULL;   /* d is the next mode's: the file takes the text */
    }
    fem_vtu_field fd = { "frequencies_hz", k, an->md->freq_hz };
    if (!rc) rc = fem_vtu_write_mesh(path, m, t, f, (const char *const *)text, k, &fd, k > 0, err);
    if (!rc) rc = write_mode_series(path, m, an, t, (const char *const *)text, err);
    for (int j = 0; text && j < k; j++) free(text[j]);
    fem_vtu_mesh_free(t);
    free(full); free(d); free(f); free(names); free(text);
    return rc;
}

int modes_write_outputs(const char *dir, const fem_model *m, const pipeline_modes *an, int nan, fh_error *err)
{
    if (fh_mkdir_p(dir, err)) return FH_EXIT_FAILED;
    char path[4096], name[64];
    for (int i = 0; i < nan; i++) {
        snprintf(name, sizeof name, i ? "step%d_modes.csv" : "modes.csv", i + 1);
        if (modes_write_csv(fh_path_join(path, sizeof path, dir, name), &an[i], err)) return FH_EXIT_FAILED;
        snprintf(name, sizeof name, i ? "step%d_modes.vtu" : "modes.vtu", i + 1);
        if (modes_write_vtu(fh_path_join(path, sizeof path, dir, name), m, &an[i], err)) return FH_EXIT_FAILED;
    }
    modes_doc d = { m, an, nan };
    return fh_json_write_file(fh_path_join(path, sizeof path, dir, "summary.json"), modes_doc_members, &d, err);
}

void modes_print_text(FILE *out, const pipeline_modes *an)
{
    const fem_modes *md = an->md;
    const fem_modal_mass *mm = an->mm;
    fprintf(out, "%s%s%s%d equations, %d modes (Sturm count %d below %.6g rad^2/s^2)\n",
           an->step ? "step '" : "", an->step ? an->step->name : "", an->step ? "': " : "",
           md->n, md->nev, md->sturm_count, md->sturm_shift);
    fprintf(out, "  mode       f [Hz]   eff. mass x [kg]   y [kg]        z [kg]     cum. share x     y      z\n");
    for (int j = 0; j < md->nev; j++) {
        const double *e = mm->eff_mass + 3 * j, *c = mm->cum_share + 3 * j;
        fprintf(out, "  %4d %12.6g  %12.5g %12.5g %12.5g    %6.3f %6.3f %6.3f\n", j + 1, md->freq_hz[j],
               e[0], e[1], e[2], c[0], c[1], c[2]);
    }
    fprintf(out, "  checks: max residual %.2e, M-orthonormality %.2e\n", an->max_residual, md->max_orth_err);
    fprintf(out, "  timings: assemble %.3f s, factorise %.3f s, Lanczos %.3f s (%d vectors in %d block solves of %d), "
            "checks %.3f s (Sturm %.3f s)\n", an->sys->assemble_s, md->factor_s, md->lanczos_s, md->nsolves,
            md->nblocks, md->block, md->check_s, md->sturm_s);
}
