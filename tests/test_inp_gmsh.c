/* A mesh written by Debian's gmsh (`gmsh -2 -format inp`) reads through the wrapper deck
 * tests/data/inp/gmsh_plate/plate_deck.inp: CPS4/CPS3 become S4/S3 shells under the
 * *SHELL SECTION (with a warning), T3D2 edges are skipped (with a warning) but their
 * ELSETs still give node sets. The mesh is generated here, in $TESTS_OUT, from the
 * shipped plate.geo; the expected counts follow from its 8 x 4 transfinite grid. */
#include "testlib.h"
#include "fem/reader/fem_inp.h"
#include <stdlib.h>
#include <string.h>

typedef struct warns { int n, cps, t3d2; char last[2048]; } warns;
static void on_warn(void *ctx, const char *msg)
{
    warns *w = ctx;
    w->n++;
    if (strstr(msg, "plate_mesh.inp:") && strstr(msg, "read as S")) w->cps++;
    if (strstr(msg, "plate_mesh.inp:") && strstr(msg, "T3D2 elements skipped")) w->t3d2++;
    snprintf(w->last, sizeof w->last, "%s", msg);
}

static int set_size(const fem_model *m, const char *name, int is_elset)
{
    int s = fem_model_find_set(m, name, is_elset);
    return s < 0 ? -1 : m->set[s].n;
}

/* gmsh -setnumber Mesh.SaveGroupsOfNodes 1 adds an *NSET per physical group (a physical
 * point only appears that way): node and element sets of one name live apart. */
static void node_groups(const char *dir)
{
    char cmd[16384], deck[2100];
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s' && sed 's/^Physical Curve(\"RIGHT\").*/&\\nPhysical Point(\"CORNER\") = {3};/' "
             "tests/data/inp/gmsh_plate/plate.geo >'%s/plate.geo' && cp tests/data/inp/gmsh_plate/plate_deck.inp '%s/' && "
             "gmsh -2 -format inp -setnumber Mesh.SaveGroupsOfNodes 1 '%s/plate.geo' -o '%s/plate_mesh.inp' >'%s/gmsh.log' 2>&1",
             dir, dir, dir, dir, dir, dir);
    if (system(cmd) != 0) { test_check(0, "gmsh_node_groups_mesh_generated", "gmsh failed: %s", cmd); return; }
    snprintf(deck, sizeof deck, "%s/plate_deck.inp", dir);
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read(deck, NULL, &m, &err);
    test_check(rc == 0 && m, "gmsh_node_groups_deck_reads", "%s", err.msg);
    if (!m) return;
    int c = fem_model_find_set(m, "CORNER", 0);
    int ok = c >= 0 && m->set[c].n == 1 && m->xyz[3 * m->set[c].items[0]] == 2.0 && m->xyz[3 * m->set[c].items[0] + 1] == 0.5;
    test_check(ok, "gmsh_physical_point_as_nset", NULL);
    test_check(set_size(m, "LEFT", 0) == 5 && set_size(m, "LEFT", 1) == 0 && set_size(m, "PLATE", 0) == 45 && set_size(m, "PLATE", 1) == 32,
               "gmsh_node_and_element_groups_of_one_name_apart", "LEFT nodes %d, PLATE nodes %d", set_size(m, "LEFT", 0), set_size(m, "PLATE", 0));
    fem_model_free(m);
}

static void one_mesh(const char *dir, int tri)
{
    char cmd[16384], deck[2100];
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s' && cp tests/data/inp/gmsh_plate/plate_deck.inp '%s/' && "
             "gmsh -2 -format inp -setnumber tri %d tests/data/inp/gmsh_plate/plate.geo -o '%s/plate_mesh.inp' >'%s/gmsh.log' 2>&1",
             dir, dir, tri, dir, dir);
    const char *kind = tri ? "tri" : "quad";
    char name[128];
    snprintf(name, sizeof name, "gmsh_%s_mesh_generated", kind);
    if (system(cmd) != 0) { test_check(0, name, "gmsh failed: %s", cmd); return; }
    test_check(1, name, NULL);
    snprintf(deck, sizeof deck, "%s/plate_deck.inp", dir);
    warns w = { 0 };
    fh_warn_sink sink = { on_warn, &w };
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read(deck, &sink, &m, &err);
    snprintf(name, sizeof name, "gmsh_%s_deck_reads", kind);
    test_check(rc == 0 && m, name, "%s", err.msg);
    if (!m) return;
    int want_el = tri ? 64 : 32, ok = 1;
    for (int e = 0; e < m->nelem; e++)
        ok = ok && m->elem[e].type == (tri ? FEM_EL_S3 : FEM_EL_S4) && m->elem[e].section >= 0;
    snprintf(name, sizeof name, "gmsh_%s_counts", kind);
    test_check(m->nnode == 45 && m->nelem == want_el && ok, name, "nodes %d elements %d", m->nnode, m->nelem);
    snprintf(name, sizeof name, "gmsh_%s_edge_nsets_from_t3d2_elsets", kind);
    test_check(set_size(m, "CLAMPED", 0) == 5 && set_size(m, "TIP", 0) == 5 && set_size(m, "LEFT", 1) == 0 &&
               set_size(m, "PLATE", 1) == want_el, name, "CLAMPED %d TIP %d", set_size(m, "CLAMPED", 0), set_size(m, "TIP", 0));
    int ok_x = 1, c = fem_model_find_set(m, "CLAMPED", 0);
    for (int i = 0; c >= 0 && i < m->set[c].n; i++) ok_x = ok_x && m->xyz[3 * m->set[c].items[i]] == 0.0;
    snprintf(name, sizeof name, "gmsh_%s_clamped_nodes_on_x0", kind);
    test_check(ok_x && c >= 0, name, NULL);
    snprintf(name, sizeof name, "gmsh_%s_warnings", kind);
    test_check(w.cps == 1 && w.t3d2 == 2 && w.n == 4, name, "%d warnings (cps %d, t3d2 %d), last: %s", w.n, w.cps, w.t3d2, w.last);
    /* steel plate 2 x 0.5 x 0.01 m */
    snprintf(name, sizeof name, "gmsh_%s_total_mass_rho_t_area", kind);
    test_close(name, fem_model_total_mass(m), 7850 * 0.01 * 2.0 * 0.5, 1e-9);
    fem_model_free(m);
}

int main(void)
{
    test_plan(17);
    const char *out = getenv("TESTS_OUT");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/inp_gmsh_quad", out && out[0] ? out : "/tmp");
    one_mesh(dir, 0);
    snprintf(dir, sizeof dir, "%s/inp_gmsh_tri", out && out[0] ? out : "/tmp");
    one_mesh(dir, 1);
    snprintf(dir, sizeof dir, "%s/inp_gmsh_nodes", out && out[0] ? out : "/tmp");
    node_groups(dir);
    return test_summary();
}
