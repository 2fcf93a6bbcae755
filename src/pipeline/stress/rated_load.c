/* See rated_load.h: the factored static state from the two unit states, its stresses, and
 * per ELSET the utilisation. */
#include "pipeline/stress/rated_load.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_static.h"
#include "fem/fem_stress.h"
#include "fem/elements/fem_element.h"
#include "pipeline/stress/hotspots.h"
#include "pipeline/study/study_cache.h"
#include "pipeline/study/trolley.h"
#include "util/outfile.h"
#include "util/progress.h"

/* The attachment node set; -1 with a [trolley] position (its wheels carry the load); -2
 * with err set when structure.attach names no node set. */
static int attach_set(const fh_case *c, const fem_model *m, fh_error *err)
{
    if (pipeline_trolley_given(c)) return -1;
    const char *name = c->structure.attach[0] ? c->structure.attach : "TROLLEY";
    int a = fem_model_find_set(m, name, 0);
    if (a >= 0 && m->set[a].n > 0) return a;
    fh_fail(err, FH_EXIT_BADINPUT, "%s: the rated-load check: structure.attach = \"%s\" names no node set with nodes "
            "in %s", c->path, name, c->structure.mesh);
    return -2;
}

/* The two unit states solved here: the bare bridge assembled and factorised once. */
typedef struct units_job { const fh_case *c; const fem_model *m; int attach; const fem_factor_options *fo; } units_job;

/* 1 N down at the trolley's wheels (their coupling vector, between rail nodes too) into the
 * second right-hand side f + neq. */
static int wheels_rhs(const fh_case *c, const fem_model *m, const fem_system *s, double *f, fh_error *err)
{
    unsigned char *active = pipeline_rotation_dofs(m);
    if (!active) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    fem_cvec cv = { 0 };
    int rc = pipeline_trolley_cvec(m, active, c, 3, &cv, err);
    free(active);
    for (int k = 0; !rc && k < cv.n; k++) {
        int q = s->eq_of_dof[cv.dof[k]];
        if (q >= 0) f[s->neq + q] -= cv.w[k];
    }
    fem_cvec_clear(&cv);
    return rc;
}

static int solve_units(void *vjob, double *ug, double *unit, fh_error *err)
{
    const units_job *job = vjob;
    const fh_case *c = job->c;
    const fem_model *m = job->m;
    int attach = job->attach;
    pipeline_shared_system tmp;
    memset(&tmp, 0, sizeof tmp);
    double *f = NULL;
    fem_factor *F = NULL;
    int rc = pipeline_shared_assemble(&tmp, m, err);
    if (!rc) rc = pipeline_shared_free_static_rhs(&tmp, m, c->hoist.g, attach, &f, err);
    if (!rc && attach < 0) rc = wheels_rhs(c, m, tmp.bare, f, err);
    if (!rc) rc = fem_static_factorise(m, tmp.bare, job->fo, &F, err);
    if (!rc) rc = fem_factor_solve(F, f, f + 2 * (size_t)tmp.bare->neq, 2, err);
    if (!rc) rc = pipeline_shared_keep_free_static(&tmp, f + 2 * (size_t)tmp.bare->neq, err);
    if (!rc) {
        memcpy(ug, tmp.free_u_grav, sizeof(double) * 6 * (size_t)m->nnode);
        memcpy(unit, tmp.free_unit, sizeof(double) * 6 * (size_t)m->nnode);
    }
    free(f);
    fem_factor_free(F);
    pipeline_shared_release(&tmp);
    return rc;
}

static const char *surface_name(int s, int beam)
{
    if (beam) return "extreme_fibre";
    return s == FEM_SURF_TOP ? "top" : s == FEM_SURF_BOTTOM ? "bottom" : "mid";
}

/* Per ELSET that gave a stress: where its largest von Mises stress is, and the utilisation. */
static int take_groups(const fem_model *m, const fem_stress_field *sf, pipeline_rated_load *r, fh_error *err)
{
    r->group = calloc((size_t)sf->ngroup + 1, sizeof *r->group);
    if (!r->group) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    r->governing = -1;
    r->max_utilisation = 0;
    for (int g = 0; g < sf->ngroup; g++) {
        const fem_stress_group *G = &sf->group[g];
        if (G->max_elem < 0) continue;
        rated_load_group *o = &r->group[r->ngroup];
        snprintf(o->name, sizeof o->name, "%s", G->name ? G->name : "?");
        o->is_beam = G->is_beam;
        o->max_mises = G->max_mises;
        o->element = m->elem[G->max_elem].id;
        o->surface = surface_name(G->max_surface, G->is_beam);
        o->node = G->max_node >= 0 ? m->node_id[G->max_node] : -1;
        memcpy(o->xyz, G->max_xyz, sizeof o->xyz);
        o->utilisation = G->max_mises / r->f_rd;
        if (r->governing < 0 || o->utilisation > r->max_utilisation) {
            r->governing = r->ngroup;
            r->max_utilisation = o->utilisation;
        }
        r->ngroup++;
    }
    return 0;
}

/* The hot spots the transient records (the case's [stress] points, else the generated
 * bridge's defaults, an ELSET's element taken nearest the node set S), in the state u. */
static int take_points(const fh_case *c, const fem_model *m, const double *u, pipeline_rated_load *r, fh_error *err)
{
    static const char *surf[3] = { "bottom", "mid", "top" };
    pipeline_hotspots *hs = NULL;
    int s_set = fem_model_find_set(m, "S", 0), rc;
    if (c->stress.npoints) {
        const char *spec[FH_CASE_MAX_POINTS];
        char what[4200];
        for (int i = 0; i < c->stress.npoints; i++) spec[i] = c->stress.points[i];
        snprintf(what, sizeof what, "%s: stress.points", c->path);
        rc = pipeline_hotspots_parse(m, spec, c->stress.npoints, s_set, what, &hs, err);
    } else {
        rc = pipeline_hotspots_default(m, s_set, &hs, err);
    }
    if (rc || !hs) return rc;
    r->point = calloc((size_t)hs->n + 1, sizeof *r->point);
    if (!r->point) { pipeline_hotspots_free(hs); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (int i = 0; i < hs->n; i++) {
        const fem_hotspot_row *row = &hs->h[i].row;
        rated_load_point *p = &r->point[i];
        double s[3];
        fem_hotspot_eval(row, u, s);
        snprintf(p->name, sizeof p->name, "%s", hs->h[i].name);
        p->element = m->elem[row->elem].id;
        p->surface = surf[row->surface];
        p->node = row->node >= 0 ? m->node_id[m->elem[row->elem].node[row->node]] : -1;
        p->mises = fem_plane_von_mises(s);
        p->span = fem_hotspot_along(row, s, hs->span);
        p->utilisation = p->mises / r->f_rd;
    }
    r->npoint = hs->n;
    pipeline_hotspots_free(hs);
    return 0;
}

static void take_factors(const fh_case *c, const lumped_en13001 *en, pipeline_rated_load *r)
{
    r->phi2 = en->phi2;
    r->rated_load_kg = c->stress.rated_load_kg > 0 ? c->stress.rated_load_kg : c->hoist.m2;
    r->g = c->hoist.g;
    r->gamma_p_self = c->stress.gamma_p_self;
    r->gamma_p_load = c->stress.gamma_p_load;
    r->yield_pa = c->stress.yield_pa;
    r->gamma_m = c->stress.gamma_m;
    r->f_rd = r->yield_pa / r->gamma_m;
    r->load_n = r->gamma_p_load * r->phi2 * r->rated_load_kg * r->g;
    pipeline_attach_key(c, r->attach, sizeof r->attach);
    r->trolley = pipeline_trolley_given(c);
    r->trolley_position_m = c->trolley.position_m;
}

/* The self-weight state with the study's LL^T of the bare K: it does not depend on the
 * trolley's position, so it is kept with the bare system (sh->bare_u_grav, for gravity g)
 * and a sweep's case at another position is lent it with the LL^T; one solve of its own, so
 * that the lent state is the one a plain study solves, bit for bit. */
static int self_weight_shared(const fem_model *m, double g, pipeline_shared_system *sh, fh_error *err)
{
    if (sh->bare_u_grav && sh->bare_g == g) return 0;
    double *f = NULL;
    int neq = sh->bare->neq;
    int rc = pipeline_shared_free_static_rhs(sh, m, g, -1, &f, err);
    free(sh->bare_u_grav);
    sh->bare_u_grav = rc ? NULL : malloc(sizeof(double) * (6 * (size_t)m->nnode + 1));
    if (!rc && !sh->bare_u_grav) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (!rc) rc = fem_factor_solve(sh->Kfac, f, f + 2 * (size_t)neq, 1, err);
    if (!rc) { fem_system_expand(sh->bare, f + 2 * (size_t)neq, sh->bare_u_grav); sh->bare_g = g; }
    if (rc) { free(sh->bare_u_grav); sh->bare_u_grav = NULL; }
    free(f);
    return rc;
}

/* The two unit states solved with the study's LL^T of the bare K (the reduce's, or one a
 * sweep's earlier case lent it) on its bare system: no assembly or factorisation, and under
 * the wheels one solve. */
static int solve_units_shared(const fh_case *c, const fem_model *m, int attach, pipeline_shared_system *sh,
                              double *ug, double *unit, fh_error *err)
{
    int neq = sh->bare->neq, rc = self_weight_shared(m, c->hoist.g, sh, err);
    double *f = rc ? NULL : calloc(3 * (size_t)neq + 1, sizeof(double));   /* [unused, rhs, x] */
    if (!rc && !f) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    const fem_set *a = attach >= 0 ? &m->set[attach] : NULL;
    for (int i = 0; !rc && a && i < a->n; i++) {   /* 1 N down spread over the set, as the reduce's */
        int q = sh->bare->eq_of_dof[6 * a->items[i] + 2];
        if (q >= 0) f[neq + q] -= 1.0 / a->n;
    }
    if (!rc && !a) rc = wheels_rhs(c, m, sh->bare, f, err);
    if (!rc) rc = fem_factor_solve(sh->Kfac, f + neq, f + 2 * (size_t)neq, 1, err);
    if (!rc) {
        const double *x = f + 2 * (size_t)neq;
        memcpy(ug, sh->bare_u_grav, sizeof(double) * 6 * (size_t)m->nnode);
        for (size_t g = 0; g < 6 * (size_t)m->nnode; g++)
            unit[g] = sh->bare->eq_of_dof[g] >= 0 ? x[sh->bare->eq_of_dof[g]] : 0;
    }
    free(f);
    return rc;
}

/* The unit states: the study's (from its reduce), solved with its LL^T, a sweep's cache's
 * (the transient's free static vectors, which are these where the transient's mass is
 * consistent), or solved. */
static int unit_states(const fh_case *c, const fem_model *m, int attach, const fem_factor_options *fo,
                       pipeline_shared_system *sh, struct study_cache *cache, double *own, const double **ug,
                       const double **unit, pipeline_rated_load *r, fh_error *err)
{
    size_t n6 = 6 * (size_t)m->nnode;
    units_job job = { c, m, attach, fo };
    r->shared = sh && sh->free_u_grav && sh->free_unit && sh->nnode == m->nnode && sh->nelem == m->nelem;
    if (r->shared) { *ug = sh->free_u_grav; *unit = sh->free_unit; return 0; }
    if (sh && sh->Kfac && sh->bare && sh->bare->K && sh->nnode == m->nnode && sh->nelem == m->nelem) {
        *ug = own;
        *unit = own + n6;
        r->shared = 1;
        return solve_units_shared(c, m, attach, sh, own, own + n6, err);
    }
    if (cache && !c->transient.lumped_mass) return study_cache_free_static(cache, c, (int)n6, solve_units, &job, ug, unit, err);
    *ug = own;
    *unit = own + n6;
    return solve_units(&job, own, own + n6, err);
}

int pipeline_rated_load_run(const fh_case *c, const fem_model *m, const fem_factor_options *fo,
                            pipeline_shared_system *sh, struct study_cache *cache, pipeline_rated_load *r,
                            fh_error *err)
{
    memset(r, 0, sizeof *r);
    double t0 = fh_now();
    lumped_en13001 en = c->en13001;
    if (lumped_en13001_phi2(&en, err)) return FH_EXIT_BADINPUT;
    take_factors(c, &en, r);
    int attach = attach_set(c, m, err);
    if (attach < -1) return FH_EXIT_BADINPUT;
    size_t n6 = 6 * (size_t)m->nnode;
    double *u = calloc(3 * n6 + 1, sizeof(double));
    if (!u) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    const double *ug = NULL, *unit = NULL;
    int rc = unit_states(c, m, attach, fo, sh, cache, u + n6, &ug, &unit, r, err);
    /* linear: the factored state is the unit states scaled (unit is 1 N down in all) */
    for (size_t i = 0; !rc && i < n6; i++) u[i] = r->gamma_p_self * ug[i] + r->load_n * unit[i];
    fem_stress_field *sf = NULL;
    if (!rc) rc = fem_stress_compute(m, u, &sf, err);
    if (!rc) rc = take_groups(m, sf, r, err);
    if (!rc) rc = take_points(c, m, u, r, err);
    fem_stress_free(sf);
    free(u);
    if (rc) {
        fh_error_prefix(err, "%s: the rated-load check: ", c->path);
        pipeline_rated_load_free(r);
        return rc;
    }
    r->present = 1;
    r->seconds = fh_now() - t0;
    return 0;
}

void pipeline_rated_load_free(pipeline_rated_load *r)
{
    free(r->group);
    free(r->point);
    memset(r, 0, sizeof *r);
}

void pipeline_rated_load_json(json_writer *w, const pipeline_rated_load *r)
{
    json_kv_num(w, "phi2", r->phi2);
    json_kv_num(w, "rated_load_kg", r->rated_load_kg);
    json_kv_str(w, "attach", r->attach);
    if (r->trolley) json_kv_num(w, "trolley_position_m", r->trolley_position_m);
    json_kv_num(w, "g_m_s2", r->g);
    json_key(w, "factors");
    json_begin_object(w);
    json_kv_num(w, "gamma_p_self", r->gamma_p_self);
    json_kv_num(w, "gamma_p_load", r->gamma_p_load);
    json_kv_str(w, "source", "EN 13001-2 load combination A1 (case keys stress.gamma_p_self, stress.gamma_p_load)");
    json_end_object(w);
    json_kv_num(w, "factored_load_n", r->load_n);
    json_kv_num(w, "yield_pa", r->yield_pa);
    json_kv_num(w, "gamma_m", r->gamma_m);
    json_kv_num(w, "design_resistance_pa", r->f_rd);
    json_key(w, "elsets");
    json_begin_object(w);
    for (int i = 0; i < r->ngroup; i++) {
        const rated_load_group *g = &r->group[i];
        json_key(w, g->name);
        json_begin_object(w);
        json_kv_int(w, "elset_id", i + 1);   /* the row of rated_load.csv */
        json_kv_num(w, "max_mises_pa", g->max_mises);
        json_kv_int(w, "element", g->element);
        json_kv_str(w, "surface", g->surface);
        json_kv_int(w, "node", g->node);
        json_kv_num_array(w, "coordinates", g->xyz, 3);
        json_kv_num(w, "utilisation", g->utilisation);
        json_end_object(w);
    }
    json_end_object(w);
    json_key(w, "points");
    json_begin_object(w);
    for (int i = 0; i < r->npoint; i++) {
        const rated_load_point *p = &r->point[i];
        json_key(w, p->name);
        json_begin_object(w);
        json_kv_int(w, "element", p->element);
        json_kv_str(w, "surface", p->surface);
        json_kv_int(w, "node", p->node);
        json_kv_num(w, "mises_pa", p->mises);
        json_kv_num(w, "span_pa", p->span);
        json_kv_num(w, "utilisation", p->utilisation);
        json_end_object(w);
    }
    json_end_object(w);
    json_kv_num(w, "max_utilisation", r->max_utilisation);
    json_kv_str(w, "governing_elset", r->governing >= 0 ? r->group[r->governing].name : "");
    json_kv_bool(w, "exceeded", r->max_utilisation > 1);
    json_kv_bool(w, "unit_states_from_reduce", r->shared);
    json_kv_num(w, "wall_s", r->seconds);
}

int pipeline_rated_load_write_csv(const char *path, const pipeline_rated_load *r, fh_error *err)
{
    fh_outfile o;
    if (fh_outfile_open(&o, path, err)) return FH_EXIT_FAILED;
    /* the ELSET's name is summary.json's rated_load_check.elsets member with this elset_id */
    fprintf(o.f, "elset_id,max_mises_pa,utilisation_1,design_resistance_pa,element_id,node_id,x_m,y_m,z_m\n");
    for (int i = 0; i < r->ngroup; i++) {
        const rated_load_group *g = &r->group[i];
        fprintf(o.f, "%d,%.10g,%.10g,%.10g,%d,%d,%.10g,%.10g,%.10g\n", i + 1, g->max_mises, g->utilisation, r->f_rd,
                g->element, g->node, g->xyz[0], g->xyz[1], g->xyz[2]);
    }
    return fh_outfile_commit(&o, err) ? FH_EXIT_FAILED : 0;
}
