/* See fem_check.h. Mass is summed element by element from the sections (not from M, which
 * holds only the free DOFs); the mechanism is the static factorisation's own test, so
 * `check` calls a deck a mechanism exactly when `static`, `modes` and `reduce` would. */
#include "fem/fem_check.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "fem/fem_assembly.h"
#include "fem/fem_static.h"

static void sub3(const double *a, const double *b, double *c) { for (int k = 0; k < 3; k++) c[k] = a[k] - b[k]; }
static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm3(const double *a) { return sqrt(dot3(a, a)); }

/* Mass and first moment of one element; 0 for springs and elements without a section. */
static double element_mass(const fem_model *m, const fem_element *el, double c[3])
{
    const double *x[4];
    for (int a = 0; a < el->nn; a++) x[a] = m->xyz + 3 * el->node[a];
    for (int k = 0; k < 3; k++) {
        c[k] = 0;
        for (int a = 0; a < el->nn; a++) c[k] += x[a][k] / el->nn;
    }
    if (el->section < 0) return 0;
    const fem_section *s = &m->sec[el->section];
    double rho = s->material >= 0 ? m->mat[s->material].rho : 0, d1[3], d2[3], n[3];
    switch (el->type) {
    case FEM_EL_S4:
        sub3(x[2], x[0], d1); sub3(x[3], x[1], d2); cross3(d1, d2, n);
        return 0.5 * norm3(n) * s->thickness * rho;
    case FEM_EL_S3:
        sub3(x[1], x[0], d1); sub3(x[2], x[0], d2); cross3(d1, d2, n);
        return 0.5 * norm3(n) * s->thickness * rho;
    case FEM_EL_B31:
        sub3(x[1], x[0], d1);
        return s->props.A * norm3(d1) * rho;
    case FEM_EL_MASS: return s->mass;
    default: return 0;
    }
}

/* Aspect (longest over shortest edge), warp (distance of the corners from their mean plane
 * over the mean diagonal) and whether the corners' normals agree with the element's. */
static void quad_quality(const double *x[4], double *aspect, double *warp, int *jac_bad)
{
    double lmin = INFINITY, lmax = 0, e[3], d1[3], d2[3], n[3];
    for (int a = 0; a < 4; a++) {
        sub3(x[(a + 1) % 4], x[a], e);
        double l = norm3(e);
        if (l < lmin) lmin = l;
        if (l > lmax) lmax = l;
    }
    *aspect = lmin > 0 ? lmax / lmin : INFINITY;
    sub3(x[2], x[0], d1); sub3(x[3], x[1], d2); cross3(d1, d2, n);
    double nn = norm3(n), size = 0.5 * (norm3(d1) + norm3(d2));
    *jac_bad = !(nn > 0);
    if (*jac_bad) { *warp = INFINITY; return; }
    double w[3];
    for (int k = 0; k < 3; k++) w[k] = x[0][k] - x[1][k] + x[2][k] - x[3][k];
    *warp = fabs(dot3(w, n)) / nn / 4 / size;
    for (int a = 0; a < 4 && !*jac_bad; a++) {
        double ea[3], eb[3], na[3];
        sub3(x[(a + 1) % 4], x[a], ea); sub3(x[(a + 3) % 4], x[a], eb); cross3(ea, eb, na);
        if (!(dot3(na, n) > 0)) *jac_bad = 1;
    }
}

static void shell_quality(const fem_model *m, int e, fem_check_result *r)
{
    const fem_element *el = &m->elem[e];
    const double *x[4];
    for (int a = 0; a < el->nn; a++) x[a] = m->xyz + 3 * el->node[a];
    double aspect, warp = 0;
    int jac_bad = 0;
    if (el->type == FEM_EL_S4) quad_quality(x, &aspect, &warp, &jac_bad);
    else {
        double lmin = INFINITY, lmax = 0, ed[3];
        for (int a = 0; a < 3; a++) {
            sub3(x[(a + 1) % 3], x[a], ed);
            double l = norm3(ed);
            lmin = fmin(lmin, l); lmax = fmax(lmax, l);
        }
        aspect = lmin > 0 ? lmax / lmin : INFINITY;
    }
    if (r->worst_aspect_elem < 0 || aspect > r->worst_aspect) { r->worst_aspect = aspect; r->worst_aspect_elem = e; }
    if (el->type == FEM_EL_S4 && (r->worst_warp_elem < 0 || warp > r->worst_warp)) { r->worst_warp = warp; r->worst_warp_elem = e; }
    r->n_aspect_over += aspect > FEM_CHECK_ASPECT_LIMIT;
    r->n_warp_over += warp > FEM_CHECK_WARP_LIMIT;
    if (jac_bad && !r->n_jacobian_bad++) r->first_jacobian_bad = e;
}

static void geometry(const fem_model *m, fem_check_result *r)
{
    for (int k = 0; k < 3; k++) { r->bbox_min[k] = m->nnode ? INFINITY : 0; r->bbox_max[k] = m->nnode ? -INFINITY : 0; }
    for (int i = 0; i < m->nnode; i++)
        for (int k = 0; k < 3; k++) {
            r->bbox_min[k] = fmin(r->bbox_min[k], m->xyz[3 * i + k]);
            r->bbox_max[k] = fmax(r->bbox_max[k], m->xyz[3 * i + k]);
        }
    double mom[3] = { 0, 0, 0 };
    for (int e = 0; e < m->nelem; e++) {
        const fem_element *el = &m->elem[e];
        double c[3], me = element_mass(m, el, c);
        r->mass_kg += me;
        for (int k = 0; k < 3; k++) mom[k] += me * c[k];
        if (el->section < 0 && !r->nunsectioned++) r->first_unsectioned = e;
        r->nshell += el->type == FEM_EL_S4 || el->type == FEM_EL_S3;
        r->nbeam += el->type == FEM_EL_B31;
        r->nmass += el->type == FEM_EL_MASS;
        r->nspring += el->type == FEM_EL_SPRINGA || el->type == FEM_EL_SPRING2;
        if (el->type == FEM_EL_S4 || el->type == FEM_EL_S3) shell_quality(m, e, r);
    }
    for (int k = 0; k < 3; k++) r->com[k] = r->mass_kg > 0 ? mom[k] / r->mass_kg : 0;
}

static int supports(const fem_model *m, fem_check_result *r, fh_error *err)
{
    unsigned char *fix = calloc((size_t)m->nnode * 6 + 1, 1);
    if (!fix) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int b = 0; b < m->nbc; b++)
        for (int d = m->bc[b].dof_first; d <= m->bc[b].dof_last; d++)
            if (d >= 1 && d <= 6 && m->bc[b].node >= 0 && m->bc[b].node < m->nnode) fix[6 * m->bc[b].node + d - 1] = 1;
    for (int i = 0; i < m->nnode; i++) {
        int any = 0;
        for (int d = 0; d < 6; d++) { r->fixed_by_dof[d] += fix[6 * i + d]; any |= fix[6 * i + d]; }
        r->nsupport_nodes += any;
    }
    free(fix);
    return 0;
}

/* The LL^T of K under the model's supports: a failure that names a DOF is a mechanism. */
static void mechanism(const fem_model *m, fem_check_result *r)
{
    fem_assembly_opts ao = { 0, 0, 0, 0 };
    fem_system *s = NULL;
    fh_error e = { 0, "" };
    if (fem_system_new(m, NULL, &ao, &s, &e)) {
        r->assembly_failed = 1;
        snprintf(r->mechanism_msg, sizeof r->mechanism_msg, "%.*s", (int)sizeof r->mechanism_msg - 1, e.msg);
        return;
    }
    fem_factor *F = NULL;
    if (s->neq > 0 && fem_static_factorise(m, s, NULL, &F, &e)) {
        r->mechanism = e.code == FH_EXIT_BADINPUT;
        r->assembly_failed = !r->mechanism;
        snprintf(r->mechanism_msg, sizeof r->mechanism_msg, "%.*s", (int)sizeof r->mechanism_msg - 1, e.msg);
    }
    fem_factor_free(F);
    fem_system_free(s);
}

int fem_check_model(const fem_model *m, int with_mechanism, fem_check_result *r, fh_error *err)
{
    memset(r, 0, sizeof *r);
    r->worst_aspect_elem = r->worst_warp_elem = r->first_jacobian_bad = r->first_unsectioned = -1;
    geometry(m, r);
    if (supports(m, r, err)) return FH_EXIT_FAILED;
    if (with_mechanism && !r->nunsectioned) mechanism(m, r);
    return 0;
}

int fem_check_edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 79 || lb > 79) return 99;
    int row[80];
    for (int j = 0; j <= lb; j++) row[j] = j;
    for (int i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = i;
        for (int j = 1; j <= lb; j++) {
            int up = row[j];
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int v = diag + cost;
            if (row[j] + 1 < v) v = row[j] + 1;
            if (row[j - 1] + 1 < v) v = row[j - 1] + 1;
            row[j] = v;
            diag = up;
        }
    }
    return row[lb];
}

static int prefix_ci(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), n = la < lb ? la : lb;
    return n >= 2 && !strncasecmp(a, b, n);
}

void fem_check_suggest(const fem_model *m, const char *name, int is_elset, char *out, int n)
{
    out[0] = '\0';
    int used = 0;
    for (int dist = 0; dist <= 3; dist++)
        for (int i = 0; i < m->nset; i++) {
            const fem_set *s = &m->set[i];
            if (s->is_elset != is_elset) continue;
            int d = fem_check_edit_distance(name, s->name);
            if (d > 3 && prefix_ci(name, s->name)) d = 3;
            if (d != dist || used >= 3) continue;
            int w = snprintf(out + strlen(out), (size_t)(n - (int)strlen(out)), "%s%s", used ? ", " : "", s->name);
            if (w < 0) return;
            used++;
        }
}
