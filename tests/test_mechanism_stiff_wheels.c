/* One mechanism rule for the static solve and the modes (FEM_MECHANISM_PIVOT_RATIO in
 * fem_solver.h), on the case that tempts a threshold to go wrong: a 3 mm steel plate
 * (2 m x 1 m, S4) standing on four 1e9 N/m wheel springs to fixed rail nodes, held in its
 * plane at two corners.
 *  - Supported: neither analysis may call it a mechanism; the static reactions balance the
 *    load (statics), the modes have no rigid mode.
 *  - One in-plane support removed: the plate can slide along x. Static: a mechanism naming
 *    a node's ux. Modes: not a mechanism (the motion carries mass): one 0 Hz rigid mode.
 *  - Axial (SPRINGA) wheels and one rail node's support removed: that node's ux and uy have
 *    neither stiffness nor mass; both analyses name it.
 *  - A massless wheel bracket hung on the plate corner by 0.01 N/m, its 1e9 N/m wheel spring
 *    leading nowhere: a near-mechanism (pivot ratio ~1e-11, fewer than 6 digits left in
 *    any units); both analyses must name it (before the rule was shared, the modes' own
 *    1e-12 let it through while the static 1e-10 refused it). */
#include <stdio.h>
#include <string.h>
#include "fem/eigensolver/fem_modal.h"
#include "fem/fem_static.h"
#include "fem/reader/fem_inp.h"
#include "testlib.h"

#define NX 12
#define NY 6
#define RAIL 100001        /* rail nodes 100001..100004 under the corners */
#define BRACKET 100011
#define WHEEL 100012

typedef struct variant { int springa, no_ux, free_rail, bracket; } variant;

static int corner(int w)
{
    int c[4] = { 1, NX + 1, 1 + NY * (NX + 1), (NY + 1) * (NX + 1) };
    return c[w];
}

static char *deck(const variant *v)
{
    static char b[1 << 17];
    size_t n = 0, cap = sizeof b;
#define P(...) n += (size_t)snprintf(b + n, cap - n, __VA_ARGS__)
    P("*NODE\n");
    for (int j = 0; j <= NY; j++)
        for (int i = 0; i <= NX; i++) P("%d, %.17g, %.17g, 0\n", 1 + i + j * (NX + 1), 2.0 * i / NX, 1.0 * j / NY);
    for (int w = 0; w < 4; w++) {
        int c = corner(w) - 1;
        P("%d, %.17g, %.17g, -0.5\n", RAIL + w, 2.0 * (c % (NX + 1)) / NX, 1.0 * (c / (NX + 1)) / NY);
    }
    P("%d, 2, 1, 0.2\n%d, 2, 1, 0.4\n", BRACKET, WHEEL);
    P("*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0, e = 1; j < NY; j++)
        for (int i = 0; i < NX; i++, e++) {
            int a = 1 + i + j * (NX + 1);
            P("%d, %d, %d, %d, %d\n", e, a, a + 1, a + NX + 2, a + NX + 1);
        }
    P("*ELEMENT, TYPE=%s, ELSET=WHEELS\n", v->springa ? "SPRINGA" : "SPRING2");
    for (int w = 0; w < 4; w++) P("%d, %d, %d\n", 9001 + w, corner(w), RAIL + w);
    if (v->bracket)
        P("*ELEMENT, TYPE=SPRING2, ELSET=HANGER\n9011, %d, %d\n"
          "*ELEMENT, TYPE=SPRING2, ELSET=BWHEEL\n9012, %d, %d\n", corner(3), BRACKET, BRACKET, WHEEL);
    P("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n"
      "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.003\n");
    if (v->springa) P("*SPRING, ELSET=WHEELS\n\n1e9\n");
    else P("*SPRING, ELSET=WHEELS\n3, 3\n1e9\n");
    if (v->bracket) P("*SPRING, ELSET=HANGER\n3, 3\n0.01\n*SPRING, ELSET=BWHEEL\n3, 3\n1e9\n");
    P("*BOUNDARY\n");
    for (int w = 0; w < 4; w++) if (!(v->free_rail && w == 3)) P("%d, 1, 6\n", RAIL + w);
    P("%d, 2, 2\n%d, 2, 2\n", corner(0), corner(1));
    if (!v->no_ux) P("%d, 1, 1\n", corner(0));
    P("*STEP, NAME=load\n*STATIC\n*CLOAD\n%d, 3, -1000.\n*END STEP\n", corner(3) / 2);
    return b;
}

typedef struct outcome {
    int static_rc, modes_rc;
    char static_msg[2048], modes_msg[2048];
    double reaction_z, f[3];
} outcome;

static void analyse(const variant *v, outcome *o)
{
    memset(o, 0, sizeof *o);
    fem_model *m = NULL;
    fh_error err = { 0, "" };
    int rc = fem_inp_read_string(deck(v), "wheels.inp", NULL, &m, &err);
    if (rc) {
        o->static_rc = o->modes_rc = rc;
        snprintf(o->static_msg, sizeof o->static_msg, "%s", err.msg);
        return;
    }
    fem_static_run *run = NULL;
    o->static_rc = fem_static_solve(m, NULL, &run, &err);
    snprintf(o->static_msg, sizeof o->static_msg, "%s", o->static_rc ? err.msg : "");
    if (!o->static_rc) o->reaction_z = run->res[0].reaction_sum[2];
    fem_static_run_free(run);
    fem_system *s = NULL;
    fem_modes *md = NULL;
    fem_assembly_opts ao = { .want_mass = 1 };
    fem_modes_opts mo = { .nev = 3, .quiet = 1 };
    fh_error_clear(&err);
    o->modes_rc = fem_system_new(m, NULL, &ao, &s, &err);
    if (!o->modes_rc) o->modes_rc = fem_modal_solve(m, s, &mo, &md, &err);
    snprintf(o->modes_msg, sizeof o->modes_msg, "%s", o->modes_rc ? err.msg : "");
    for (int j = 0; !o->modes_rc && j < 3 && j < md->nev; j++) o->f[j] = md->freq_hz[j];
    fem_modes_free(md);
    fem_system_free(s);
    fem_model_free(m);
}

/* A static mechanism message naming what. */
static int static_names(const outcome *o, const char *what)
{
    return o->static_rc == FH_EXIT_BADINPUT && strstr(o->static_msg, "not fully supported") &&
           strstr(o->static_msg, "mechanism") && strstr(o->static_msg, what);
}

static int modes_names(const outcome *o, const char *what)
{
    return o->modes_rc == FH_EXIT_BADINPUT && strstr(o->modes_msg, "mechanism") && strstr(o->modes_msg, what);
}

int main(void)
{
    test_plan(8);
    outcome o;
    variant supported = { 0, 0, 0, 0 };
    analyse(&supported, &o);
    test_check(o.static_rc == 0 && fabs(o.reaction_z - 1000.0) < 1e-6 * 1000.0,
               "supported: static solve, reactions balance the 1 kN load", "rc %d %s, sum Rz %.9g N",
               o.static_rc, o.static_msg, o.reaction_z);
    test_check(o.modes_rc == 0 && o.f[0] > 0.1, "supported: modes found, no rigid mode",
               "rc %d %s, f1 %.6g Hz", o.modes_rc, o.modes_msg, o.f[0]);

    variant slides = { 0, 1, 0, 0 };
    analyse(&slides, &o);
    test_check(static_names(&o, "DOF 1 (ux)") && strstr(o.static_msg, "node "),
               "in-plane support removed: static names a node's ux", "rc %d: %s", o.static_rc, o.static_msg);
    test_check(o.modes_rc == 0 && o.f[0] < 1e-3 && o.f[1] > 0.1,
               "in-plane support removed: modes give one 0 Hz rigid mode, no mechanism",
               "rc %d %s, f1 %.3g Hz, f2 %.6g Hz", o.modes_rc, o.modes_msg, o.f[0], o.f[1]);

    variant rail = { 1, 0, 1, 0 };
    char want[64];
    snprintf(want, sizeof want, "node %d DOF ", RAIL + 3);
    analyse(&rail, &o);
    test_check(static_names(&o, want), "rail node support removed: static names the rail node",
               "rc %d: %s", o.static_rc, o.static_msg);
    test_check(modes_names(&o, want), "rail node support removed: modes name the rail node",
               "rc %d: %s", o.modes_rc, o.modes_msg);

    variant bracket = { 0, 0, 0, 1 };
    analyse(&bracket, &o);
    int named_s = static_names(&o, "DOF 3 (uz)") &&
                  (strstr(o.static_msg, "node 100011 ") || strstr(o.static_msg, "node 100012 "));
    int named_m = modes_names(&o, "DOF 3 (uz)") &&
                  (strstr(o.modes_msg, "node 100011 ") || strstr(o.modes_msg, "node 100012 "));
    test_check(named_s, "bracket on 0.01 N/m: static names the bracket or its wheel", "rc %d: %s",
               o.static_rc, o.static_msg);
    test_check(named_m, "bracket on 0.01 N/m: modes name it too (one rule)", "rc %d: %s", o.modes_rc,
               o.modes_msg);
    return test_summary();
}
