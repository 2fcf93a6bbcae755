/* The rated-load check: the bridge under its factored self-weight plus the factored
 * rated load times EN 13001-2's phi2, hung at the hoist's attachment set as the study
 * hangs the hoist (with a [trolley] position_m, on the trolley's wheels there, between rail
 * nodes too), solved statically on the bare bridge, with per ELSET the largest von
 * Mises stress against the design resistance f_y / gamma_m (the utilisation), and the same
 * at the transient's hot spots (`[stress] points`, or the generated bridge's). The two
 * unit static states (self-weight; 1 N down spread over the attachment set) are the ones
 * the study's reduce solves with its LL^T of the bare K (shared_system.h), so the check
 * costs a stress recovery and no factorisation; a sweep's cases take them from the sweep's
 * cache; without either it assembles and factorises the bare bridge once. docs/stress.md gives the combination, the defaults and their
 * sources. */
#ifndef FH_PIPELINE_RATED_LOAD_H
#define FH_PIPELINE_RATED_LOAD_H
#include <stdio.h>
#include "case/case.h"
#include "fem/fem_model.h"
#include "pipeline/study/shared_system.h"
#include "util/json.h"

typedef struct rated_load_group {
    char name[FEM_NAME_MAX];     /* the section's ELSET */
    int is_beam;
    double max_mises;            /* Pa */
    int element;                 /* element id (the mesh's number) */
    const char *surface;         /* "top", "mid", "bottom", "extreme_fibre" */
    int node;                    /* node id where it is, -1 at the element's centre */
    double xyz[3];
    double utilisation;          /* max_mises / (f_y / gamma_m) */
} rated_load_group;

typedef struct rated_load_point {  /* a transient hot spot (hotspots.h) in the factored state */
    char name[64];
    int element;                 /* element id */
    const char *surface;         /* "top", "mid", "bottom" */
    int node;                    /* node id of the point, -1 at the element's centre */
    double mises, span;          /* von Mises and the normal stress along the span (Pa) */
    double utilisation;          /* mises / (f_y / gamma_m) */
} rated_load_point;

typedef struct pipeline_rated_load {
    int present;                 /* the check ran */
    double phi2, rated_load_kg, g;
    double gamma_p_self, gamma_p_load, yield_pa, gamma_m, f_rd;
    double load_n;               /* the factored load at the attachment: gamma_p_load phi2 m g */
    char attach[80];             /* structure.attach, or "rail R at S wheelbase B" with a [trolley] */
    int trolley;                 /* 1: the load stands on the trolley's wheels at trolley.position_m */
    double trolley_position_m;
    int ngroup;
    rated_load_group *group;
    int npoint;
    rated_load_point *point;     /* the case's [stress] points, else the generated bridge's defaults */
    double max_utilisation;
    int governing;               /* index into group, -1 when none gave a stress */
    int shared;                  /* 1: the unit states came from the study's reduce or its LL^T */
    double seconds;              /* wall time of the check (solve, if any, and stresses) */
} pipeline_rated_load;

/* The check of case c on the bare bridge m (before the hoist is hung on it). sh: the
 * study's shared system holding the free static vectors of m, or the LL^T of its bare K to
 * solve them with (the self-weight state is kept there, sh->bare_u_grav), or NULL; cache: a
 * sweep's cache (study_cache.h) that keeps them from case to case, or NULL. Neither: they
 * are solved here, factorised under fo (NULL: the defaults). */
struct study_cache;
int pipeline_rated_load_run(const fh_case *c, const fem_model *m, const fem_factor_options *fo,
                            pipeline_shared_system *sh, struct study_cache *cache, pipeline_rated_load *r,
                            fh_error *err);
void pipeline_rated_load_free(pipeline_rated_load *r);
/* summary.json's rated_load_check members (inside an object the caller opened). */
void pipeline_rated_load_json(json_writer *w, const pipeline_rated_load *r);
/* rated_load.csv: one row per ELSET, units in the header. */
int pipeline_rated_load_write_csv(const char *path, const pipeline_rated_load *r, fh_error *err);
#endif
