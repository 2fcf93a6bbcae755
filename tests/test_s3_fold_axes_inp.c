/* S3 fold drilling axes on models read from .inp (fem_model_s3_axes, called by the
 * reader; used by the assembly, fem_stress and fem_static's von Mises).
 *  - An open quarter cylinder (r = 1, t = 0.02, L = 2; symmetry planes x = 0, y = 0,
 *    z = 0 as XSYMM, YSYMM, ZSYMM; a free end at x = L) under internal pressure p, S3 in
 *    alternating diagonals (a third of them numbered the other way round), 8 x 32 quads,
 *    written as a deck and solved by
 *    fem_static_solve. Oracle: the thin cylinder's membrane state, hoop stress pr/t and
 *    radial displacement w0 = p r^2/(E t), no bending (with N_x = 0 it meets the free
 *    end's conditions; Love's hoop-curvature moment at the end moves w by 0.2 % there).
 *    With the facet normals as drilling axes OPT's membrane drilling moments bend the free
 *    end (w/w0 about 2.5, docs/s3_curved.md); with the folds' bisectors, and the
 *    symmetry planes' mirror bisectors, w/w0 and the hoop stress (fem_stress, mid-surface
 *    at each centre) and the von Mises stress of fem_static (pure hoop: pr/t) are within
 *    1 % everywhere but at the free edge's two corners.
 *  - An L of two flat S3 plates at 90 degrees in a skewed orientation: the junction is a
 *    sharp corner (beyond the 20-degree feature angle) and the plates are flat, so no
 *    element gets an axis other than its normal and the assembled K is bit for bit the
 *    one with the facet normals. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_assembly.h"
#include "fem/fem_static.h"
#include "fem/fem_stress.h"
#include "fem/reader/fem_inp.h"
#include "modes_testinp.h"
#include "testlib.h"

#define CY_R 1.0
#define CY_T 0.02
#define CY_P 1e6
#define CY_E 2.1e11
#define CY_NU 0.3
#define CY_L 2.0
#define NX 8
#define NP 32

static int cyl_id(int i, int j) { return 1 + i * (NP + 1) + j; }

/* The deck: nodes (i along x, j around from z towards y); triangles numbered so that
 * their normal points outwards (ELSET OUT) but every third the other way round (ELSET
 * IN), so that folds between facets of opposite orientation are met too; the internal
 * pressure is P = -p on OUT and +p on IN (Abaqus: positive pushes against the normal). */
static char *cylinder_deck(void)
{
    mt_buf b = { 0 };
    mt_printf(&b, "*NODE\n");
    for (int i = 0; i <= NX; i++)
        for (int j = 0; j <= NP; j++) {
            double phi = 0.5 * FH_PI * j / NP;
            mt_printf(&b, "%d, %.17g, %.17g, %.17g\n", cyl_id(i, j), CY_L * i / NX, CY_R * sin(phi), CY_R * cos(phi));
        }
    mt_buf flip = { 0 };   /* every third triangle numbered the other way round */
    mt_printf(&b, "*ELEMENT, TYPE=S3, ELSET=OUT\n");
    mt_printf(&flip, "*ELEMENT, TYPE=S3, ELSET=IN\n");
    int id = 1;
    for (int i = 0; i < NX; i++)
        for (int j = 0; j < NP; j++) {
            int q[4] = { cyl_id(i, j), cyl_id(i + 1, j), cyl_id(i + 1, j + 1), cyl_id(i, j + 1) };
            int alt = (i + j) % 2, t[2][3] = { { q[0], q[1], alt ? q[3] : q[2] }, { alt ? q[1] : q[0], q[2], q[3] } };
            for (int k = 0; k < 2; k++, id++) {
                if (id % 3) mt_printf(&b, "%d, %d, %d, %d\n", id, t[k][0], t[k][1], t[k][2]);
                else mt_printf(&flip, "%d, %d, %d, %d\n", id, t[k][0], t[k][2], t[k][1]);
            }
        }
    mt_printf(&b, "%s", flip.s);
    free(flip.s);
    mt_printf(&b, "*NSET, NSET=XS\n");
    for (int j = 0; j <= NP; j++) mt_printf(&b, "%d\n", cyl_id(0, j));
    mt_printf(&b, "*NSET, NSET=YS\n");
    for (int i = 0; i <= NX; i++) mt_printf(&b, "%d\n", cyl_id(i, 0));
    mt_printf(&b, "*NSET, NSET=ZS\n");
    for (int i = 0; i <= NX; i++) mt_printf(&b, "%d\n", cyl_id(i, NP));
    mt_printf(&b, "*MATERIAL, NAME=STEEL\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n7850\n", CY_E, CY_NU);
    for (int k = 0; k < 2; k++) mt_printf(&b, "*SHELL SECTION, ELSET=%s, MATERIAL=STEEL\n%.17g\n", k ? "IN" : "OUT", CY_T);
    mt_printf(&b, "*BOUNDARY\nXS, XSYMM\nYS, YSYMM\nZS, ZSYMM\n");
    mt_printf(&b, "*STEP\n*STATIC\n*DLOAD\nOUT, P, %.17g\nIN, P, %.17g\n*END STEP\n", -CY_P, CY_P);
    return b.s;
}

static int corner_node(const fem_model *m, int n)
{
    int id = m->node_id[n];
    return id == cyl_id(NX, 0) || id == cyl_id(NX, NP);
}

/* Worst |w/w0 - 1| over the nodes but the free edge's corners. */
static double radial_worst(const fem_model *m, const double *u, double *worst_all)
{
    double w0 = CY_P * CY_R * CY_R / (CY_E * CY_T), worst = 0;
    *worst_all = 0;
    for (int n = 0; n < m->nnode; n++) {
        const double *x = m->xyz + 3 * n;
        double rr = hypot(x[1], x[2]), w = (u[6 * n + 1] * x[1] + u[6 * n + 2] * x[2]) / rr;
        double e = fabs(w / w0 - 1);
        *worst_all = fmax(*worst_all, e);
        if (!corner_node(m, n)) worst = fmax(worst, e);
    }
    return worst;
}

/* Worst |hoop stress t/(p r) - 1| at the centres (mid-surface, fem_stress) and worst
 * |von Mises t/(p r) - 1| of fem_static (both surfaces), over the elements not touching a
 * free-edge corner. */
static void hoop_worst(const fem_model *m, const fem_static_result *res, const fem_stress_field *f, double *hoop,
                       double *vm)
{
    *hoop = *vm = 0;
    double s0 = CY_P * CY_R / CY_T;
    for (int e = 0; e < m->nelem; e++) {
        const fem_element *el = &m->elem[e];
        double y = 0, z = 0;
        int corner = 0;
        for (int a = 0; a < 3; a++) {
            y += m->xyz[3 * el->node[a] + 1]; z += m->xyz[3 * el->node[a] + 2];
            corner |= corner_node(m, el->node[a]);
        }
        if (corner) continue;
        double phi = atan2(y, z), dh[3] = { 0, cos(phi), -sin(phi) }, a = 0, c = 0;
        const double *fr = f->frame + 9 * (size_t)e, *sm = f->sig + 9 * (size_t)e + 3 * 1;
        for (int k = 0; k < 3; k++) { a += fr[k] * dh[k]; c += fr[3 + k] * dh[k]; }
        *hoop = fmax(*hoop, fabs((sm[0] * a * a + sm[1] * c * c + 2 * sm[2] * a * c) / s0 - 1));
        *vm = fmax(*vm, fmax(fabs(res->vm_top[e] / s0 - 1), fabs(res->vm_bottom[e] / s0 - 1)));
    }
}

static void pressurised_cylinder(void)
{
    char *deck = cylinder_deck();
    fem_model *m = NULL;
    fem_static_run *run = NULL;
    fem_stress_field *f = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(deck, "quarter_cylinder.inp", NULL, &m, &err);
    if (!rc) rc = fem_static_solve(m, NULL, &run, &err);
    if (!rc) rc = fem_stress_compute(m, run->res[0].u, &f, &err);
    test_check(rc == 0 && run && run->nresult == 1, "S3 quarter cylinder deck is read and solved", "%s", err.msg);
    if (!rc) {
        double all, w = radial_worst(m, run->res[0].u, &all), hoop, vm;
        hoop_worst(m, &run->res[0], f, &hoop, &vm);
        test_check(w < 0.01, "S3 pressurised open cylinder, free end: w within 1 % of p r^2/(E t) off the free corners",
                   "worst |w/w0 - 1| %.4g (%.4g with the corners)", w, all);
        test_check(hoop < 0.01, "S3 pressurised open cylinder, free end: hoop stress within 1 % of p r/t at the centres",
                   "worst %.4g", hoop);
        test_check(vm < 0.01, "S3 pressurised open cylinder, free end: static von Mises within 1 % of p r/t",
                   "worst %.4g", vm);
    }
    fem_stress_free(f);
    fem_static_run_free(run);
    fem_model_free(m);
    free(deck);
}

/* Rotates p about the axis (1, 2, 3)/|.| by 0.7 rad: the plates lie in no coordinate plane. */
static void skew(const double p[3], double q[3])
{
    double k[3] = { 1, 2, 3 }, l = sqrt(14.0), c = cos(0.7), s = sin(0.7);
    for (int i = 0; i < 3; i++) k[i] /= l;
    double kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
    double kx[3] = { k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0] };
    for (int i = 0; i < 3; i++) q[i] = p[i] * c + kx[i] * s + k[i] * kp * (1 - c);
}

/* Two 4 x 4 plates of S3 (1 x 1 m), a flange in the local x-y plane and a web in the
 * local x-z plane, meeting along the local x axis; one end clamped. */
static char *junction_deck(void)
{
    mt_buf b = { 0 };
    mt_printf(&b, "*NODE\n");
    for (int p = 0; p < 2; p++)
        for (int i = 0; i <= 4; i++)
            for (int j = (p ? 1 : 0); j <= 4; j++) {
                double x[3] = { 0.25 * i, p ? 0 : 0.25 * j, p ? 0.25 * j : 0 }, y[3];
                skew(x, y);
                mt_printf(&b, "%d, %.17g, %.17g, %.17g\n", 100 * p + 10 * i + j + 1, y[0], y[1], y[2]);
            }
    mt_printf(&b, "*ELEMENT, TYPE=S3, ELSET=PLATES\n");
    int id = 1;
    for (int p = 0; p < 2; p++)
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                int q[4];
                int jj[2] = { j, j + 1 };
                for (int c = 0; c < 4; c++) {
                    int ii = i + (c == 1 || c == 2), jc = jj[c >= 2];
                    q[c] = (p && jc == 0 ? 0 : 100 * p) + 10 * ii + jc + 1;
                }
                mt_printf(&b, "%d, %d, %d, %d\n%d, %d, %d, %d\n", id, q[0], q[1], q[2], id + 1, q[0], q[2], q[3]);
                id += 2;
            }
    mt_printf(&b, "*NSET, NSET=END\n");
    for (int j = 0; j <= 4; j++) mt_printf(&b, "%d\n%d\n", j + 1, j ? 100 + j + 1 : 1);
    mt_printf(&b, "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n");
    mt_printf(&b, "*SHELL SECTION, ELSET=PLATES, MATERIAL=STEEL\n0.01\n");
    mt_printf(&b, "*BOUNDARY\nEND, ENCASTRE\n*STEP\n*FREQUENCY\n3\n*END STEP\n");
    return b.s;
}

static void plate_junction_unchanged(void)
{
    char *deck = junction_deck();
    fem_model *m = NULL;
    fem_system *s1 = NULL, *s0 = NULL;
    fh_error err = { 0 };
    fem_assembly_opts ao = { .want_mass = 1 };
    int rc = fem_inp_read_string(deck, "junction.inp", NULL, &m, &err);
    if (!rc) rc = fem_system_new(m, &m->step[0], &ao, &s1, &err);
    int with_axes = 0;
    for (int e = 0; !rc && e < m->nelem; e++) with_axes += fem_model_s3_edge_axes(m, e) != NULL;
    if (!rc) {   /* the same model with the facet normals on every edge */
        free(m->s3_axes_of); free(m->s3_axes);
        m->s3_axes_of = NULL; m->s3_axes = NULL; m->ns3_axes_elem = 0;
        rc = fem_system_new(m, &m->step[0], &ao, &s0, &err);
    }
    test_check(rc == 0, "S3 plate junction deck is read and assembled", "%s", err.msg);
    if (!rc) {
        size_t nnz = fem_csc_nnz(s1->K), differ = 0;
        for (size_t k = 0; k < nnz; k++)
            differ += s1->K->val[k] != s0->K->val[k] || s1->M->val[k] != s0->M->val[k];
        test_check(with_axes == 0 && nnz == fem_csc_nnz(s0->K) && differ == 0,
                   "S3 plate junction at 90 degrees: K and M bit for bit those of the facet normals",
                   "%d elements with edge axes, %zu entries differ", with_axes, differ);
    }
    fem_system_free(s1);
    fem_system_free(s0);
    fem_model_free(m);
    free(deck);
}

int main(void)
{
    test_plan(6);
    pressurised_cylinder();
    plate_junction_unchanged();
    return test_summary();
}
