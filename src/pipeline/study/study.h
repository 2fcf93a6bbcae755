/* The whole study of `fehybrid CASE.toml [-o DIR]`, as the paper did it: the
 * structure reduced and its modes with the hoist hung (pipeline/study/run.h), the hoist, the
 * hybrid transient (pipeline/transient/transient.h), the spectra at every probe (pipeline/study/spectra.h)
 * and, when the case names a measured record, the comparison with it; then every output
 * into DIR: summary.json (one member per stage), lumped.csv, modes.csv, modes.vtu,
 * transient/, spectra/ and report.html. The command line only parses, calls and prints. */
#ifndef FH_PIPELINE_STUDY_H
#define FH_PIPELINE_STUDY_H
#include "case/case.h"
#include "pipeline/study/compare.h"
#include "pipeline/study/run.h"
#include "pipeline/study/spectra.h"
#include "pipeline/transient/transient.h"

struct study_cache;
typedef struct pipeline_study_opts {
    const char *dir;            /* the output folder, or a work folder (util/outdir.h) */
    const char *name_dir;       /* the output folder the files are moved to, NULL: dir itself */
    int quiet;                  /* no progress lines */
    const fh_warn_sink *warn;
    struct study_cache *cache;  /* the cache a sweep keeps between its cases (study_cache.h), or
                                   NULL: the study makes its own */
    int skip_structure_modes;   /* 1: no modes of the bridge with the hoist hung (a sweep's default) */
    int skip_snapshots;         /* 1: no .vtu of the transient (peak, snapshots) */
    int no_share;               /* 1: no model shares the bare system or its factorisation
                                   (`fehybrid run --no-share`: the check that sharing changes
                                   no result, docs/study_sharing.md) */
    const fem_factor_options *factor_opts;   /* the options of every factorisation of the study
                                   (the command line's, the case's ordering among them; NULL:
                                   the defaults), held by the caller until pipeline_study_free */
} pipeline_study_opts;

typedef struct pipeline_study {
    char dir[4096], tr_dir[4200], sp_dir[4200], cmp_csv[4300];   /* where the files are written */
    char name_dir[4096], name_tr_dir[4200], name_sp_dir[4200], name_cmp_csv[4300];   /* and where they
                                   end up (summary.json names these): o->name_dir, or the same */
    pipeline_run run;           /* structure and hoist */
    int have_tr;                /* the case names a mesh: the transient ran */
    pipeline_transient_result tr;
    int have_sp;
    pipeline_spectra sp;        /* spectra (and exposure) at every probe */
    int have_cmp;               /* the case names a measured record: compared with it */
    pipeline_compare cmp;
    double stage_s[4];          /* wall time: structure+hoist, transient, spectra, compare */
    double cpu_s;               /* the process's CPU time (all threads) over the stages */
    int mesh_reads;             /* meshes its stages read (fem_inp_read_count; summary.json's
                                   study_work.mesh_reads): 1, 0 in a sweep's case whose mesh an
                                   earlier case read */
} pipeline_study;

/* Runs every stage on c (left as it is: the stages take s->run.c, see run.h). Free s with
 * pipeline_study_free, also after a failure. */
int pipeline_study_run(const fh_case *c, const pipeline_study_opts *o, pipeline_study *s, fh_error *err);
/* Writes every output into s->dir, report.html last; c is the loaded case, the outputs
 * state the case as the stages took it (s->run.c) where the study ran. */
int pipeline_study_write(const fh_case *c, pipeline_study *s, fh_error *err);
void pipeline_study_free(pipeline_study *s);
/* out/NAME for .../NAME.toml, into buf. */
void pipeline_default_dir(char *buf, size_t n, const char *case_path);
#endif
