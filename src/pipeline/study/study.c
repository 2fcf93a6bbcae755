/* See study.h: the stages of the whole study run one after another, values handed on,
 * and the outputs written from them. */
#include "pipeline/study/study.h"
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include "fem/reader/fem_inp.h"
#include "pipeline/study/inputs.h"
#include "pipeline/output/lumped_output.h"
#include "pipeline/study/mesh_origin.h"
#include "pipeline/study/mode_shapes.h"
#include "pipeline/output/modes_output.h"
#include "pipeline/report/report.h"
#include "pipeline/study/shared_system.h"
#include "pipeline/output/transient_output.h"
#include "pipeline/study/trolley.h"
#include "util/json_file.h"
#include "util/outfile.h"
#include "util/version.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The process's CPU time, every thread's: with the wall time it tells a case's own work from
 * its wait on a shared machine. */
static double cpu_now_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return 0;
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int study_stages(const fh_case *c_in, const pipeline_study_opts *o, pipeline_study *s, fh_error *err);

int pipeline_study_run(const fh_case *c_in, const pipeline_study_opts *o, pipeline_study *s, fh_error *err)
{
    double c0 = cpu_now_s();
    int rc = study_stages(c_in, o, s, err);
    s->cpu_s = cpu_now_s() - c0;
    return rc;
}

void pipeline_default_dir(char *buf, size_t n, const char *case_path)
{
    const char *base = strrchr(case_path, '/');
    base = base ? base + 1 : case_path;
    size_t len = strlen(base);
    if (len > 5 && !strcmp(base + len - 5, ".toml")) len -= 5;
    snprintf(buf, n, "out/%.*s", (int)len, base);
}

static int study_stages(const fh_case *c_in, const pipeline_study_opts *o, pipeline_study *s, fh_error *err)
{
    memset(s, 0, sizeof *s);
    if (strlen(o->dir) >= sizeof s->dir) return fh_fail(err, FH_EXIT_BADINPUT, "output folder name too long");
    snprintf(s->dir, sizeof s->dir, "%s", o->dir);
    fh_path_join(s->tr_dir, sizeof s->tr_dir, s->dir, "transient");
    fh_path_join(s->sp_dir, sizeof s->sp_dir, s->dir, "spectra");
    fh_path_join(s->cmp_csv, sizeof s->cmp_csv, s->dir, "compare/aligned.csv");
    snprintf(s->name_dir, sizeof s->name_dir, "%s", o->name_dir ? o->name_dir : o->dir);
    fh_path_join(s->name_tr_dir, sizeof s->name_tr_dir, s->name_dir, "transient");
    fh_path_join(s->name_sp_dir, sizeof s->name_sp_dir, s->name_dir, "spectra");
    fh_path_join(s->name_cmp_csv, sizeof s->name_cmp_csv, s->name_dir, "compare/aligned.csv");
    const fh_case *c = c_in;
    if (c->transient.drive == FH_TR_DRIVE_MOVING_FORCE || c->transient.drive == FH_TR_DRIVE_MOVING_MASS)
        return fh_fail(err, FH_EXIT_BADINPUT, "%s: transient.drive = \"%s\" is a verification drive of "
                       "`fehybrid transient` (no hoist to study)", c->path, fh_case_tr_drive_name(c->transient.drive));
    /* every file the case names is checked now, not after the transient (inputs.h) */
    int rc = pipeline_check_inputs(c, err);
    if (rc) return rc;
    double t0 = now_s();
    long reads0 = fem_inp_read_count();   /* the meshes read by every stage, counted at the reader */
    /* the hung model's Sturm count left to the modal transient on the drum model, which counts
       it from its own checked modes (docs/study_sharing.md) */
    int defer = c->transient.method == 1
                && (c->transient.drive == FH_TR_DRIVE_COUPLED || c->transient.drive == FH_TR_DRIVE_FORCE);
    int structure_modes = o->skip_structure_modes ? 0 : defer ? 2 : 1;
    rc = pipeline_run_stages_cached(c, o->quiet, o->warn, o->cache, o->factor_opts, structure_modes, !o->no_share, &s->run, err);
    double t1 = now_s();
    s->stage_s[0] = t1 - t0;
    s->mesh_reads = (int)(fem_inp_read_count() - reads0);
    if (rc || !s->run.structure.present) return rc;
    c = s->run.c;   /* from here the case as the stages derived it (run.h) */
    /* the hybrid step: the bridge's response to the hoist, by the case's [transient], on the
       bridge the structure stage read and the girder it reduced */
    pipeline_transient_opts to = { .quiet = o->quiet, .out_dir = o->skip_snapshots ? NULL : s->tr_dir, .drive = -1,
                                   .method = -1, .warn = o->warn, .cache = s->run.cache,
                                   .bare = s->run.structure.bare, .hung = &s->run.structure.an,
                                   .factor_opts = o->factor_opts };
    rc = fh_mkdir_p(s->tr_dir, err);
    if (!rc) rc = pipeline_transient_shared(c, &to, &s->run.structure.shared, &s->tr, err);  /* the bare system, once */
    if (rc) return rc;
    s->have_tr = 1;
    s->mesh_reads = (int)(fem_inp_read_count() - reads0);
    double t2 = now_s();
    s->stage_s[1] = t2 - t1;
    rc = pipeline_spectra_run(s->tr.fe, &s->sp, err);
    s->have_sp = !rc;
    double t3 = now_s();
    s->stage_s[2] = t3 - t2;
    if (rc || !c->measured.file[0]) return rc;
    rc = pipeline_compare_run(c, s->tr.fe, &s->cmp, err);
    if (!rc) {   /* the simulated history compared is the probe's CSV the transient writes */
        char name[120];
        snprintf(name, sizeof name, "probe_%s.csv", s->cmp.probe);
        fh_path_join(s->cmp.sim_file, sizeof s->cmp.sim_file, s->name_tr_dir, name);
    }
    s->have_cmp = !rc;
    if (rc) pipeline_compare_free(&s->cmp);
    s->stage_s[3] = now_s() - t3;
    return rc;
}

static void json_structure(json_writer *w, const fh_case *c, const pipeline_structure *s)
{
    json_kv_str(w, "mesh", c->structure.mesh);
    json_kv_str(w, "attach", pipeline_attach_name(c));
    if (pipeline_trolley_given(c)) {   /* the wheels' nodes on the rails (trolley.h) */
        json_kv_str(w, "trolley_rail", c->trolley.rail);
        json_kv_num(w, "trolley_position_m", c->trolley.position_m);
        json_kv_num(w, "trolley_wheelbase_m", c->trolley.wheelbase_m);
    }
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
    json_key(w, "timing");   /* where the structure stage's time went */
    json_begin_object(w);
    json_kv_num(w, "read_s", s->read_s);
    json_kv_num(w, "reduce_s", s->reduce_s);
    json_kv_num(w, "reduce_assemble_s", s->red.assemble_s);
    json_kv_num(w, "reduce_factor_s", s->red.factor_s);
    json_kv_num(w, "reduce_static_s", s->red.static_s);
    json_kv_num(w, "reduce_modes_s", s->red.modes_s);
    json_kv_num(w, "reduce_lanczos_s", s->red.lanczos_s);
    json_kv_num(w, "reduce_check_s", s->red.check_s);
    json_kv_num(w, "reduce_sturm_s", s->red.sturm_s);
    json_kv_int(w, "reduce_factorisations", s->red.nfactor);
    json_kv_int(w, "reduce_modes", s->red.nmodes);
    json_kv_num(w, "hang_s", s->hang_s);
    json_kv_num(w, "modes_s", s->modes_s);
    json_kv_bool(w, "modes_system_extended", s->modes_system_extended);
    json_kv_bool(w, "modes_factor_shared", s->modes_factor_shared);
    json_end_object(w);
    if (!s->an.md) return;   /* a sweep's case: no modes with the hoist hung */
    json_key(w, "modes");
    json_begin_object(w);
    modes_analysis_json(w, s->model, &s->an);
    json_end_object(w);
    json_kv_num_array(w, "vertical_modes_hz", s->vertical_hz, s->nvertical);
}

/* What the study's FE stages did, counted (each thing once): full assemblies,
 * systems extended from the bare bridge's instead, and factorisations (LL^T, LDL^T of the
 * Sturm counts, K_eff) of the reduce, the structure modes and the transient. */
static void study_work_json(json_writer *w, const pipeline_study *s)
{
    const pipeline_structure *st = &s->run.structure;
    if (!st->present) return;
    const pipeline_shared_system *sh = &st->shared;
    int asm_tr = s->have_tr ? !s->tr.fe->system_given + s->tr.free_static_solved : 0;
    int f_modes = st->an.md ? st->an.md->nfactor : 0;
    int f_tr = s->have_tr ? s->tr.fe->nfactor + s->tr.free_static_solved : 0;
    int f_red = st->reduce_reused ? 0 : st->red.nfactor;
    json_key(w, "study_work");
    json_begin_object(w);
    json_kv_bool(w, "sharing", st->sharing);
    /* a system lent by a sweep's earlier case (study_cache.h) took no assembly here */
    json_kv_int(w, "assemblies", (sh->assemblies || sh->Kfac ? sh->assemblies : 1 + (st->an.md ? 1 : 0)) + asm_tr);
    json_kv_int(w, "systems_extended", sh->extensions);
    json_kv_int(w, "factorisations", f_red + f_modes + f_tr);
    json_kv_int(w, "factorisations_reduce", f_red);
    json_kv_int(w, "factorisations_structure_modes", f_modes);
    json_kv_int(w, "factorisations_transient", f_tr);
    json_kv_int(w, "factors_bordered", sh->bordered);   /* solved with the reduce's LL^T instead */
    json_kv_int(w, "factors_bordered_tail", sh->bordered_tail);   /* by their last block alone */
    json_kv_num(w, "bordered_setup_s", sh->bordered_s);
    json_kv_bool(w, "bare_system_lent", st->bare_lent);   /* a sweep's earlier case made it */
    json_kv_int(w, "mesh_reads", s->mesh_reads);   /* 0 where a sweep's earlier case read it */
    json_kv_num(w, "cpu_s", s->cpu_s);             /* the stages' CPU time, every thread's */
    json_end_object(w);
}

static void json_mesh_origin(json_writer *w, const mesh_origin *origin)
{
    mesh_origin o = *origin;
    json_key(w, "mesh_origin");
    json_begin_object(w);
    json_kv_bool(w, "generated", o.generated);
    json_kv_bool(w, "paper_bridge", o.paper_bridge);
    if (o.generated) {
        json_kv_num(w, "span_m", o.span);
        json_kv_num(w, "depth_m", o.depth);
        json_kv_num(w, "width_m", o.width);
        json_kv_num(w, "t_top_m", o.t_top);
        json_kv_num(w, "t_bottom_m", o.t_bottom);
        json_kv_num(w, "t_web_m", o.t_web);
        json_kv_int(w, "nx", o.nx);
        json_kv_int(w, "ny", o.ny);
        json_kv_int(w, "nz", o.nz);
    }
    json_end_object(w);
}

/* What was run, as the report's first table echoes it: the program, the files, the
 * parameters that decide the result and the --set overrides in the order applied. */
static void json_inputs(json_writer *w, const fh_case *c, const pipeline_study *s)
{
    const lumped_params *h = &c->hoist;
    json_kv_str(w, "version", fh_version());
    json_kv_str(w, "case", c->path);
    json_kv_str(w, "mesh", c->structure.mesh);
    if (s->run.structure.present) {
        json_kv_int(w, "mesh_nodes", s->run.structure.bare_nodes);
        json_kv_int(w, "mesh_elements", s->run.structure.bare_elements);
        json_mesh_origin(w, &s->run.structure.origin);
    }
    json_kv_num(w, "m1_kg", h->m1);
    json_kv_num(w, "m2_kg", h->m2);
    json_kv_num(w, "m3_kg", h->m3);
    json_kv_num(w, "c1_n_per_m", h->c1);
    json_kv_num(w, "c3_n_per_m", h->c3);
    json_kv_num(w, "c_p_n_per_m", h->c_p);
    json_kv_num(w, "L0_m", h->L0);
    json_kv_num(w, "v_p_m_s", h->v_p);
    json_kv_str(w, "drive", fh_case_drive_name(c->drive.kind));
    json_kv_num(w, "drive_torque_nm", c->drive.torque_nm);
    json_kv_str(w, "start_mode", fh_case_start_name(c->startup.mode));
    json_kv_num(w, "slack_m", c->startup.slack_m);
    json_kv_str(w, "hoist_integrator", fh_case_integrator_name(c->sim.integrator));
    json_kv_num(w, "hoist_h_s", c->sim.h);
    json_kv_num(w, "duration_s", c->sim.duration_s);
    json_kv_bool(w, "girder_from_mesh", c->structure.girder_from_mesh);
    if (s->have_tr) {
        json_kv_str(w, "transient_drive", fh_case_tr_drive_name(c->transient.drive));
        json_kv_str(w, "transient_method", fh_case_tr_method_name(c->transient.method));
        json_kv_num(w, "transient_dt_s", s->tr.fe->dt);
        if (c->transient.method == 1) json_kv_int(w, "transient_modes", c->transient.nmodes);
    }
    if (s->run.structure.present) json_kv_int(w, "structure_modes", c->structure.nev);
    json_key(w, "overrides");
    json_begin_array(w);
    for (int i = 0; i < c->noverride && i < 64; i++) json_str(w, c->overrides[i]);
    json_end_array(w);
}

typedef struct study_doc { const fh_case *c; const pipeline_study *s; } study_doc;

static void study_members(json_writer *w, const void *ctx)
{
    const study_doc *d = ctx;
    const pipeline_study *s = d->s;
    json_kv_str(w, "case", d->c->path);
    json_kv_str(w, "title", d->c->title);
    json_key(w, "inputs");
    json_begin_object(w);
    json_inputs(w, d->c, s);
    json_end_object(w);
    json_key(w, "lumped");
    json_begin_object(w);
    lumped_report_json(w, d->c, &s->run.hoist);
    json_end_object(w);
    if (s->run.structure.present) {
        json_key(w, "structure");
        json_begin_object(w);
        json_structure(w, d->c, &s->run.structure);
        json_end_object(w);
    }
    if (s->run.structure.rated.present) {
        json_key(w, "rated_load_check");
        json_begin_object(w);
        pipeline_rated_load_json(w, &s->run.structure.rated);
        json_end_object(w);
    }
    if (s->have_tr) {
        json_key(w, "transient");
        json_begin_object(w);
        pipeline_transient_json(w, d->c, &s->tr, s->name_tr_dir);
        json_end_object(w);
    }
    if (s->have_sp) {
        json_key(w, "spectra");
        json_begin_object(w);
        pipeline_spectra_json(w, &s->sp, s->name_sp_dir);
        json_end_object(w);
    }
    if (s->have_cmp) {
        json_key(w, "compare");
        json_begin_object(w);
        pipeline_compare_json(w, &s->cmp, s->name_cmp_csv);
        json_end_object(w);
    }
    json_key(w, "stage_wall_s");
    json_begin_object(w);
    json_kv_num(w, "structure_and_hoist", s->stage_s[0]);
    json_kv_num(w, "hoist", s->run.hoist_s);
    json_kv_num(w, "transient", s->stage_s[1]);
    json_kv_num(w, "spectra", s->stage_s[2]);
    json_kv_num(w, "compare", s->stage_s[3]);
    json_end_object(w);
    study_work_json(w, s);
}

int pipeline_study_write(const fh_case *c, pipeline_study *s, fh_error *err)
{
    if (s->run.c) c = s->run.c;   /* the case as the stages took it */
    char path[4300];
    const char *dir = s->dir;
    if (fh_mkdir_p(dir, err)) return FH_EXIT_FAILED;
    if (lumped_report_write_csv(fh_path_join(path, sizeof path, dir, "lumped.csv"), &s->run.hoist, err))
        return FH_EXIT_FAILED;
    const pipeline_structure *st = &s->run.structure;
    if (st->present && st->an.md) {
        if (modes_write_csv(fh_path_join(path, sizeof path, dir, "modes.csv"), &st->an, err)) return FH_EXIT_FAILED;
        if (modes_write_vtu(fh_path_join(path, sizeof path, dir, "modes.vtu"), st->model, &st->an, err))
            return FH_EXIT_FAILED;
        /* the report's pictures of the mesh and the first vertical and lateral modes */
        if (pipeline_shapes_write(fh_path_join(path, sizeof path, dir, "shapes.json"), st->model, &st->an,
                                  st->bare_nodes, err))
            return FH_EXIT_FAILED;
    }
    if (st->rated.present
        && pipeline_rated_load_write_csv(fh_path_join(path, sizeof path, dir, "rated_load.csv"), &st->rated, err))
        return FH_EXIT_FAILED;
    if (s->have_tr) {
        if (pipeline_write_probes(s->tr_dir, s->tr.model, s->tr.fe, err) || pipeline_write_hoist_csv(s->tr_dir, &s->tr, err)
            || pipeline_write_hotspots(s->tr_dir, &s->tr, err)
            || pipeline_write_transient_json(s->tr_dir, s->name_tr_dir, c, &s->tr, NULL, err))
            return FH_EXIT_FAILED;
    }
    if (s->have_sp && (fh_mkdir_p(s->sp_dir, err) || pipeline_spectra_write_csv(s->sp_dir, &s->sp, err)))
        return FH_EXIT_FAILED;
    if (s->have_cmp) {
        char cdir[4300];
        if (fh_mkdir_p(fh_path_join(cdir, sizeof cdir, dir, "compare"), err)
            || pipeline_compare_write_csv(s->cmp_csv, &s->cmp, err))
            return FH_EXIT_FAILED;
    }
    study_doc d = { c, s };
    if (fh_json_write_file(fh_path_join(path, sizeof path, dir, "summary.json"), study_members, &d, err))
        return FH_EXIT_FAILED;
    /* the report reads what was just written, the same way `fehybrid report DIR_A DIR_B` does */
    return pipeline_report_write_study(fh_path_join(path, sizeof path, dir, "report.html"), dir, s->name_dir, err);
}

void pipeline_study_free(pipeline_study *s)
{
    if (s->have_cmp) pipeline_compare_free(&s->cmp);
    s->have_cmp = 0;
    if (s->have_sp) pipeline_spectra_free(&s->sp);
    if (s->have_tr) pipeline_transient_result_free(&s->tr);
    s->have_sp = s->have_tr = 0;
    pipeline_run_free(&s->run);
}
