/* Mesh keywords of the .inp reader: *NODE, *ELEMENT, *NSET and *ELSET (lists, GENERATE,
 * set names as items, *NSET from an ELSET). gmsh meshes are accepted: CPS3/CPS4 become
 * S3/S4 (checked against a *SHELL SECTION at the end), T3D2 edges are kept aside as
 * "ghosts" so that their element sets still give node sets, but never reach the model. */
#include "fem/reader/fem_inp_priv.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int grow_arr(void **a, int *cap, int n, size_t sz)
{
    if (n < *cap) return 0;
    int nc = *cap ? 2 * *cap : 64;
    while (nc <= n) nc *= 2;
    void *p = realloc(*a, (size_t)nc * sz);
    if (!p) return -1;
    *a = p;
    *cap = nc;
    return 0;
}

static int oom(fem_inp_reader *r) { return fh_fail(r->err, FH_EXIT_FAILED, "out of memory"); }

/* Adds to a set, reporting the one failure it can have. */
static int set_add(fem_inp_reader *r, int set, int index)
{
    return fem_set_add(&r->m->set[set], index) < 0 ? oom(r) : 0;
}

static int named_set(fem_inp_reader *r, const char *param, int is_elset)
{
    const char *name = fem_inp_param_get(r, param);
    if (!name) return -2;
    if (!name[0]) return fem_inp_fail_kw(r, "%s= needs a name", param), -1;
    int s = fem_model_add_set(r->m, name, is_elset, r->err);
    if (s < 0) fem_inp_prefix_err(r, r->kw_file, r->kw_line);
    return s;
}

int fem_inp_kw_node(fem_inp_reader *r)
{
    int set = named_set(r, "NSET", 0);
    if (set == -1) return r->err->code;
    const char *sys = fem_inp_param_get(r, "SYSTEM");
    if (sys && strcasecmp(sys, "R")) return fem_inp_fail_kw(r, "*NODE, SYSTEM=%s: only rectangular coordinates (SYSTEM=R) are supported", sys);
    if (fem_inp_params_check(r)) return r->err->code;
    int rc;
    while ((rc = fem_inp_next_data(r)) == 1) {
        int id;
        double x[3] = { 0, 0, 0 };
        if (fem_inp_need_fields(r, 2, "node id, x[, y, z]")) return r->err->code;
        if (fem_inp_fld_int(r, 0, "a node id", &id)) return r->err->code;
        for (int k = 1; k < 4 && k < r->nfld; k++)
            if (!fem_inp_fld_empty(r, k) && fem_inp_fld_double(r, k, "a coordinate", &x[k - 1])) return r->err->code;
        for (int k = 4; k < r->nfld; k++)
            if (!fem_inp_fld_empty(r, k)) return fem_inp_fail_fld(r, k, "nodal normal directions are not supported (at most id, x, y, z)");
        int n = fem_model_add_node(r->m, id, x[0], x[1], x[2], r->err);
        if (n < 0) return fem_inp_prefix_err(r, r->file, r->line);
        if (set >= 0 && set_add(r, set, n)) return r->err->code;
    }
    return rc < 0 ? r->err->code : 0;
}

typedef struct eltype_name { const char *name; fem_eltype type; int nn, cps, ghost; } eltype_name;
static const eltype_name eltypes[] = {
    { "S4", FEM_EL_S4, 4, 0, 0 },     { "S4R", FEM_EL_S4, 4, 0, 0 },
    { "S3", FEM_EL_S3, 3, 0, 0 },     { "S3R", FEM_EL_S3, 3, 0, 0 },
    { "B31", FEM_EL_B31, 2, 0, 0 },   { "MASS", FEM_EL_MASS, 1, 0, 0 },
    { "SPRINGA", FEM_EL_SPRINGA, 2, 0, 0 }, { "SPRING2", FEM_EL_SPRING2, 2, 0, 0 },
    { "CPS4", FEM_EL_S4, 4, 1, 0 },   { "CPS3", FEM_EL_S3, 3, 1, 0 },
    { "T3D2", FEM_EL_B31, 2, 0, 1 },
};

static int new_block(fem_inp_reader *r, const eltype_name *t)
{
    if (grow_arr((void **)&r->block, &r->cap_block, r->nblock, sizeof *r->block)) return oom(r), -1;
    fem_inp_block *b = &r->block[r->nblock];
    memset(b, 0, sizeof *b);
    snprintf(b->type, sizeof b->type, "%s", t->name);
    b->file = r->kw_file; b->line = r->kw_line; b->cps = t->cps; b->ghost = t->ghost;
    return r->nblock++;
}

/* Reads one element's fields (id + nn nodes), following continuation lines: a line that
 * ends with a comma while nodes are still missing continues on the next data line. */
static int element_fields(fem_inp_reader *r, int nn, int *id, int *nodes, int *first_line)
{
    int got = -1;                            /* -1: id not yet read */
    *first_line = r->line;
    for (;;) {
        for (int k = 0; k < r->nfld; k++) {
            if (fem_inp_fld_empty(r, k)) return fem_inp_fail_fld(r, k, "empty field in an element definition");
            int v;
            if (fem_inp_fld_int(r, k, got < 0 ? "an element id" : "a node id", &v)) return r->err->code;
            if (got < 0) *id = v;
            else if (got < nn) nodes[got] = v;
            else return fem_inp_fail_fld(r, k, "too many nodes: element %d takes %d", *id, nn);
            got++;
        }
        if (got == nn) return 0;
        if (!r->trailing_comma) return fem_inp_fail(r, "too few values: element %d needs %d nodes, found %d", got < 0 ? 0 : *id, nn, got < 0 ? 0 : got);
        int rc = fem_inp_next_data(r);
        if (rc < 0) return r->err->code;
        if (rc == 0) return fem_inp_fail(r, "element %d continues (trailing comma) but no data line follows", *id);
    }
}

static int add_ghost(fem_inp_reader *r, int block, int id, const int *nodes, int set)
{
    int n[2];
    if (id <= 0) return fem_inp_fail(r, "element id %d: ids must be positive", id);
    for (int k = 0; k < 2; k++)
        if ((n[k] = fem_model_node_index(r->m, nodes[k])) < 0)
            return fem_inp_fail(r, "element %d: node %d is not defined", id, nodes[k]);
    if (fem_model_element_index(r->m, id) >= 0 || fem_inp_ghost_find(r, id) >= 0)
        return fem_inp_fail(r, "duplicate element id %d", id);
    if (grow_arr((void **)&r->ghost, &r->cap_ghost, r->nghost, sizeof *r->ghost)) return oom(r);
    r->ghost[r->nghost] = (fem_inp_ghost){ id, { n[0], n[1] }, block };
    if (fem_imap_put(&r->ghost_ix, id, r->nghost)) return oom(r);
    if (set >= 0) {
        if (grow_arr((void **)&r->gin, &r->cap_gin, r->ngin, sizeof *r->gin)) return oom(r);
        r->gin[r->ngin++] = (fem_inp_ghost_in){ set, r->nghost };
    }
    r->nghost++;
    return 0;
}

static int add_real(fem_inp_reader *r, const eltype_name *t, int block, int id, const int *nodes, int set, int line)
{
    if (fem_inp_ghost_find(r, id) >= 0) return fem_inp_fail(r, "duplicate element id %d", id);
    if (t->type != FEM_EL_SPRING2 && t->type != FEM_EL_SPRINGA)
        for (int a = 0; a < t->nn; a++)
            for (int b = a + 1; b < t->nn; b++)
                if (nodes[a] == nodes[b]) return fem_inp_fail(r, "element %d uses node %d twice", id, nodes[a]);
    int e = fem_model_add_element(r->m, id, t->type, nodes, t->nn, r->err);
    if (e < 0) return fem_inp_prefix_err(r, r->file, r->line);
    r->m->elem[e].line = line;
    if (grow_arr((void **)&r->elem_block, &r->cap_eb, e, sizeof *r->elem_block)) return oom(r);
    r->elem_block[e] = block;
    return set >= 0 ? set_add(r, set, e) : 0;
}

int fem_inp_kw_element(fem_inp_reader *r)
{
    const char *tn = fem_inp_param_get(r, "TYPE");
    if (!tn || !tn[0]) return fem_inp_fail_kw(r, "*ELEMENT needs TYPE=");
    const eltype_name *t = NULL;
    for (size_t i = 0; i < sizeof eltypes / sizeof *eltypes; i++)
        if (!strcasecmp(eltypes[i].name, tn)) t = &eltypes[i];
    if (!t) return fem_inp_fail_kw(r, "element type %s is not supported (S4, S4R, S3, S3R, B31, MASS, SPRINGA, SPRING2; CPS3/CPS4 under a *SHELL SECTION)", tn);
    int set = named_set(r, "ELSET", 1);
    if (set == -1 || fem_inp_params_check(r)) return r->err->code;
    int block = new_block(r, t);
    if (block < 0) return r->err->code;
    int rc;
    while ((rc = fem_inp_next_data(r)) == 1) {
        int id = 0, nodes[4], line;
        if (element_fields(r, t->nn, &id, nodes, &line)) return r->err->code;
        if (t->ghost ? add_ghost(r, block, id, nodes, set) : add_real(r, t, block, id, nodes, set, line)) return r->err->code;
        r->block[block].count++;
    }
    return rc < 0 ? r->err->code : 0;
}


/* Index of the skipped T3D2 element with that id, -1 if none. */
int fem_inp_ghost_find(fem_inp_reader *r, int id)
{
    return fem_imap_get(&r->ghost_ix, id);
}

/* Duplicates are harmless here (the node sets they feed are unique), so only an
 * immediate repeat is skipped. */
static int ghost_to_set(fem_inp_reader *r, int set, int g)
{
    if (r->ngin && r->gin[r->ngin - 1].set == set && r->gin[r->ngin - 1].ghost == g) return 0;
    if (grow_arr((void **)&r->gin, &r->cap_gin, r->ngin, sizeof *r->gin)) return oom(r);
    r->gin[r->ngin++] = (fem_inp_ghost_in){ set, g };
    return 0;
}

/* The element set called name, or an error at field k (at the keyword when k < 0). */
int fem_inp_find_elset(fem_inp_reader *r, const char *name, int k)
{
    name = fem_inp_unqualify(r, name);
    int s = fem_model_find_set(r->m, name, 1);
    if (s >= 0) return s;
    if (k < 0) fem_inp_fail_kw(r, "element set %s is not defined (before this line)", name);
    else fem_inp_fail_fld(r, k, "element set %s is not defined (before this line)", name);
    return -1;
}

int fem_inp_find_nset(fem_inp_reader *r, const char *name, int k)
{
    name = fem_inp_unqualify(r, name);
    int s = fem_model_find_set(r->m, name, 0);
    if (s >= 0) return s;
    if (k < 0) fem_inp_fail_kw(r, "node set %s is not defined (before this line)", name);
    else fem_inp_fail_fld(r, k, "node set %s is not defined (before this line)", name);
    return -1;
}

int fem_inp_node_targets(fem_inp_reader *r, int k, const int **nodes, int *n)
{
    int id;
    if (fem_inp_fld_empty(r, k)) return fem_inp_fail_fld(r, k, "expected a node id or node set, found nothing");
    if (fem_inp_is_int(fem_inp_unqualify(r, r->fld[k].s), &id)) {
        r->one_node = fem_model_node_index(r->m, id);
        if (r->one_node < 0) return fem_inp_fail_fld(r, k, "node %d is not defined", id);
        *nodes = &r->one_node;
        *n = 1;
        return 0;
    }
    int s = fem_inp_find_nset(r, r->fld[k].s, k);
    if (s < 0) return r->err->code;
    if (!r->m->set[s].n) return fem_inp_fail_fld(r, k, "node set %s is empty", r->m->set[s].name);
    *nodes = r->m->set[s].items;
    *n = r->m->set[s].n;
    return 0;
}

/* Adds the nodes of every element (and ghost) of element set es to node set ns. */
static int nodes_of_elset(fem_inp_reader *r, int ns, int es)
{
    fem_model *m = r->m;
    for (int i = 0; i < m->set[es].n; i++) {
        const fem_element *el = &m->elem[m->set[es].items[i]];
        for (int k = 0; k < el->nn; k++)
            if (set_add(r, ns, el->node[k])) return r->err->code;
    }
    for (int i = 0; i < r->ngin; i++)
        if (r->gin[i].set == es)
            for (int k = 0; k < 2; k++)
                if (set_add(r, ns, r->ghost[r->gin[i].ghost].node[k])) return r->err->code;
    return 0;
}

/* One id of a set line: a node index, an element index, or a ghost (is_ghost set). */
static int lookup_item(fem_inp_reader *r, int is_elset, int id, int *is_ghost)
{
    *is_ghost = 0;
    if (!is_elset) return fem_model_node_index(r->m, id);
    int e = fem_model_element_index(r->m, id);
    if (e >= 0) return e;
    int g = fem_inp_ghost_find(r, id);
    if (g >= 0) *is_ghost = 1;
    return g;
}

static int add_item(fem_inp_reader *r, int set, int index, int is_ghost)
{
    return is_ghost ? ghost_to_set(r, set, index) : set_add(r, set, index);
}

/* Copies set src (same kind) into set dst, ghosts included. */
static int add_whole_set(fem_inp_reader *r, int dst, int src, int is_elset)
{
    int n = r->m->set[src].n;
    for (int i = 0; i < n; i++)
        if (set_add(r, dst, r->m->set[src].items[i])) return r->err->code;
    if (is_elset)
        for (int i = 0, ng = r->ngin; i < ng; i++)
            if (r->gin[i].set == src && ghost_to_set(r, dst, r->gin[i].ghost)) return r->err->code;
    return 0;
}

static int cmp_int2(const void *x, const void *y)
{
    const int *a = x, *b = y;
    return (a[0] > b[0]) - (a[0] < b[0]);
}

/* GENERATE over a range far wider than the model (1, 2000000000): walk the ids that
 * exist instead of the range, then add them in increasing order as the range would. */
static int generate_sparse(fem_inp_reader *r, int set, int is_elset, int a, int b, int inc)
{
    const fem_model *m = r->m;
    int cap = is_elset ? m->nelem + r->nghost : m->nnode, n = 0;
    int *pick = malloc(2 * (size_t)(cap ? cap : 1) * sizeof *pick);
    if (!pick) return oom(r);
    for (int i = 0; i < cap; i++) {
        int ghost = is_elset && i >= m->nelem;
        int id = !is_elset ? m->node_id[i] : ghost ? r->ghost[i - m->nelem].id : m->elem[i].id;
        if (id < a || id > b || ((long)id - a) % inc) continue;
        pick[2 * n] = id;
        pick[2 * n + 1] = ghost ? -(i - m->nelem) - 1 : i;
        n++;
    }
    qsort(pick, (size_t)n, 2 * sizeof *pick, cmp_int2);
    int rc = 0;
    for (int k = 0; k < n && !rc; k++) {
        int v = pick[2 * k + 1];
        rc = v < 0 ? add_item(r, set, -v - 1, 1) : add_item(r, set, v, 0);
    }
    free(pick);
    if (rc) return rc;
    if (!n) return fem_inp_fail(r, "GENERATE %d..%d: none of these %s is defined", a, b, is_elset ? "elements" : "nodes");
    fem_inp_warn_at(r, r->file, r->line, "GENERATE %d..%d step %d: only %d of the ids are defined; the others were skipped", a, b, inc, n);
    return 0;
}

static int generate_line(fem_inp_reader *r, int set, int is_elset)
{
    int a, b, inc = 1, missing = 0, found = 0;
    if (fem_inp_need_fields(r, 2, "first, last[, increment]")) return r->err->code;
    if (fem_inp_fld_int(r, 0, "the first id", &a) || fem_inp_fld_int(r, 1, "the last id", &b)) return r->err->code;
    if (!fem_inp_fld_empty(r, 2) && fem_inp_fld_int(r, 2, "the increment", &inc)) return r->err->code;
    if (r->nfld > 3) return fem_inp_fail_fld(r, 3, "GENERATE takes first, last[, increment]");
    if (inc <= 0) return fem_inp_fail_fld(r, 2, "the increment must be positive");
    if (b < a) return fem_inp_fail_fld(r, 1, "the last id %d is below the first %d", b, a);
    long span = ((long)b - a) / inc + 1, have = is_elset ? (long)r->m->nelem + r->nghost : r->m->nnode;
    if (span > 4 * have + 100000) return generate_sparse(r, set, is_elset, a, b, inc);
    for (long id = a; id <= b; id += inc) {
        int g, i = lookup_item(r, is_elset, (int)id, &g);
        if (i < 0) { missing++; continue; }
        found++;
        if (add_item(r, set, i, g)) return r->err->code;
    }
    if (!found) return fem_inp_fail(r, "GENERATE %d..%d: none of these %s is defined", a, b, is_elset ? "elements" : "nodes");
    if (missing) fem_inp_warn_at(r, r->file, r->line, "GENERATE %d..%d step %d: %d of the ids are not defined and were skipped", a, b, inc, missing);
    return 0;
}

static int list_line(fem_inp_reader *r, int set, int is_elset)
{
    for (int k = 0; k < r->nfld; k++) {
        const char *s = fem_inp_unqualify(r, r->fld[k].s);
        int id;
        if (!s[0]) continue;
        if (fem_inp_is_int(s, &id)) {
            int g, i = lookup_item(r, is_elset, id, &g);
            if (i < 0) return fem_inp_fail_fld(r, k, "%s %d is not defined", is_elset ? "element" : "node", id);
            if (add_item(r, set, i, g)) return r->err->code;
        } else {
            int src = is_elset ? fem_inp_find_elset(r, s, k) : fem_inp_find_nset(r, s, k);
            if (src < 0) return r->err->code;
            if (add_whole_set(r, set, src, is_elset)) return r->err->code;
        }
    }
    return 0;
}

static int set_keyword(fem_inp_reader *r, int is_elset)
{
    const char *pname = is_elset ? "ELSET" : "NSET";
    const char *nm = fem_inp_param_get(r, pname);
    if (fem_inp_instance_param(r) || (nm && fem_inp_assembly_set_check(r, nm, is_elset))) return r->err->code;
    int set = named_set(r, pname, is_elset);
    if (set == -2) return fem_inp_fail_kw(r, "*%s needs %s=", pname, pname);
    if (set < 0) return r->err->code;
    int gen = fem_inp_param_get(r, "GENERATE") != NULL;
    fem_inp_param_get(r, "UNSORTED");
    fem_inp_param_get(r, "INTERNAL");
    const char *from = is_elset ? NULL : fem_inp_param_get(r, "ELSET");
    if (fem_inp_params_check(r)) return r->err->code;
    if (from) {
        int es = fem_inp_find_elset(r, from, -1);
        if (es < 0 || nodes_of_elset(r, set, es)) return r->err->code;
    }
    int rc;
    while ((rc = fem_inp_next_data(r)) == 1)
        if (gen ? generate_line(r, set, is_elset) : list_line(r, set, is_elset)) return r->err->code;
    return rc < 0 ? r->err->code : 0;
}

int fem_inp_kw_nset(fem_inp_reader *r) { return set_keyword(r, 0); }
int fem_inp_kw_elset(fem_inp_reader *r) { return set_keyword(r, 1); }
