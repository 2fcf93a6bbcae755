/* MAC of identified modes against FE modes at the sensors (oma_fe.h). A sensor's reading
 * of FE mode k is the mode's value at its node's DOF, times -1 for a reversed direction;
 * a DOF that is no equation of the model (fixed, or given neither stiffness nor mass) has
 * no reading, which is bad input: the sensor is not where the model moves. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_model.h"
#include "fem/reader/fem_inp.h"
#include "pipeline/study/modes.h"
#include "pipeline/identify/oma_fe.h"
#include "signal/sig_mac.h"

static int check_sensors(const char *inp, const fem_model *m, const oma_fe_sensor *s, int nch, int *idx,
                         fh_error *err)
{
    for (int c = 0; c < nch; c++) {
        if (!s[c].node || !s[c].dir || abs(s[c].dir) > 6)
            return fh_fail(err, FH_EXIT_BADINPUT,
                           "channel '%s' has no node and direction to be read on %s: use UFF 58 with record 6's "
                           "response node and direction, or name the CSV column NODE:+DIR (e.g. 12:+Z)",
                           s[c].label, inp);
        if (m && (idx[c] = fem_model_node_index(m, s[c].node)) < 0)
            return fh_fail(err, FH_EXIT_BADINPUT, "channel '%s': sensor on no node: node %d is not in %s",
                           s[c].label, s[c].node, inp);
    }
    return 0;
}

/* The FE modes at the sensors: shape[k * nch + c]. */
static int fe_at_sensors(const char *inp, const pipeline_modes *an, const oma_fe_sensor *s, const int *idx, int nch,
                         oma_fe_result *o, fh_error *err)
{
    static const char *dn[] = { "ux", "uy", "uz", "rx", "ry", "rz" };
    const fem_modes *md = an->md;
    o->nfe = md->nev;
    o->fe_f_hz = malloc(sizeof(double) * (size_t)(md->nev + 1));
    o->fe_shape = malloc(sizeof(double) * (size_t)(md->nev + 1) * nch);
    if (!o->fe_f_hz || !o->fe_shape) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int c = 0; c < nch; c++) {
        int d = abs(s[c].dir) - 1, eq = an->sys->eq_of_dof[6 * idx[c] + d];
        if (eq < 0)
            return fh_fail(err, FH_EXIT_BADINPUT,
                           "channel '%s': node %d %s is fixed or has no stiffness or mass in %s: the model does "
                           "not move there", s[c].label, s[c].node, dn[d], inp);
        for (int k = 0; k < md->nev; k++)
            o->fe_shape[(size_t)k * nch + c] = (s[c].dir < 0 ? -1 : 1) * md->phi[(size_t)k * md->n + eq];
    }
    for (int k = 0; k < md->nev; k++) o->fe_f_hz[k] = md->freq_hz[k];
    return 0;
}

static int compare(const sig_oma_result *r, int nch, oma_fe_result *o, fh_error *err)
{
    int nid = r->nmodes, nfe = o->nfe;
    double *A = malloc(sizeof(double) * (size_t)(nid + 1) * nch);
    o->nid = nid;
    o->mac = malloc(sizeof(double) * (size_t)(nid + 1) * (nfe + 1));
    o->pair = malloc(sizeof(int) * (size_t)(nid + 1));
    size_t np = (size_t)nfe * (nfe + 1) / 2 + 1;
    o->auto_i = malloc(sizeof(int) * np);
    o->auto_j = malloc(sizeof(int) * np);
    o->auto_mac = malloc(sizeof(double) * np);
    if (!A || !o->mac || !o->pair || !o->auto_i || !o->auto_j || !o->auto_mac) {
        free(A);
        return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    }
    for (int i = 0; i < nid; i++) memcpy(A + (size_t)i * nch, r->modes[i].shape, sizeof(double) * nch);
    sig_mac_matrix(A, nid, o->fe_shape, nfe, nch, o->mac);
    /* paired by MAC, less a hundredth of the relative frequency distance (at most 0.01): so
     * that shapes the sensors cannot tell apart (one sensor: every MAC 1) go by frequency */
    double *score = malloc(sizeof(double) * (size_t)(nid + 1) * (nfe + 1));
    if (!score) { free(A); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (int i = 0; i < nid; i++)
        for (int k = 0; k < nfe; k++)
            score[(size_t)i * nfe + k] = o->mac[(size_t)i * nfe + k] -
                                         0.01 * fmin(1, fabs(r->modes[i].f_hz - o->fe_f_hz[k]) / o->fe_f_hz[k]);
    sig_mac_pair(score, nid, nfe, SIG_MAC_PAIR_MIN, o->pair);
    free(score);
    free(A);
    for (int a = 0; a < nfe; a++)
        for (int b = a + 1; b < nfe; b++) {
            double m = sig_mac_real(o->fe_shape + (size_t)a * nch, o->fe_shape + (size_t)b * nch, nch);
            if (m > OMA_FE_AUTO_MAC_MAX) {
                o->auto_i[o->nauto] = a;
                o->auto_j[o->nauto] = b;
                o->auto_mac[o->nauto++] = m;
            }
        }
    return 0;
}

struct oma_fe_ctx {
    const char *inp;
    fem_model *m;
    oma_fe_sensor *s;
    int nch, *idx;
};

void oma_fe_ctx_free(oma_fe_ctx *c)
{
    if (!c) return;
    fem_model_free(c->m);
    free(c->s);
    free(c->idx);
    free(c);
}

int oma_fe_prepare(const char *inp, const oma_fe_sensor *s, int nch, const fh_warn_sink *warn, oma_fe_ctx **ctx,
                   fh_error *err)
{
    oma_fe_ctx *c = calloc(1, sizeof *c);
    if (!c) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    c->inp = inp;
    c->nch = nch;
    c->s = malloc(sizeof *c->s * (size_t)(nch + 1));
    c->idx = malloc(sizeof(int) * (size_t)(nch + 1));
    int rc = !c->s || !c->idx ? fh_fail(err, FH_EXIT_FAILED, "out of memory") : 0;
    if (!rc) memcpy(c->s, s, sizeof *s * (size_t)nch);
    for (int k = 0; !rc && k < nch; k++)   /* a channel with no node needs no model to be refused */
        if (!s[k].node || !s[k].dir || abs(s[k].dir) > 6) rc = check_sensors(inp, NULL, s + k, 1, c->idx, err);
    if (!rc) rc = fem_inp_read(inp, warn, &c->m, err);
    if (!rc) rc = check_sensors(inp, c->m, s, nch, c->idx, err);
    if (rc) { oma_fe_ctx_free(c); return rc; }
    *ctx = c;
    return 0;
}

int oma_fe_compare(oma_fe_ctx *c, int nev, const sig_oma_result *r, oma_fe_result *out, fh_error *err)
{
    memset(out, 0, sizeof *out);
    out->nch = c->nch;
    pipeline_modes *an = NULL;
    int nan = 0;
    pipeline_modes_request rq = { .nev = nev > 0 ? nev : OMA_FE_NEV_DEFAULT, .quiet = 1 };
    int rc = pipeline_modes_of_model(c->m, &rq, 0, &an, &nan, err), have = 0;
    /* the default asks for more modes than a small model has: take every one it has */
    if (rc == FH_EXIT_BADINPUT && nev <= 0 && sscanf(err->msg, "modes: only %d equations carry mass", &have) == 1 &&
        have > 0) {
        pipeline_modes_free(an, nan);
        an = NULL;
        nan = 0;
        fh_error_clear(err);
        rq.nev = have;
        rc = pipeline_modes_of_model(c->m, &rq, 0, &an, &nan, err);
    }
    if (!rc && nan < 1) rc = fh_fail(err, FH_EXIT_FAILED, "%s: no modes analysis", c->inp);
    if (!rc) rc = fe_at_sensors(c->inp, &an[0], c->s, c->idx, c->nch, out, err);
    if (!rc) rc = compare(r, c->nch, out, err);
    pipeline_modes_free(an, nan);
    if (rc) oma_fe_release(out);
    return rc;
}

void oma_fe_release(oma_fe_result *o)
{
    free(o->fe_f_hz);
    free(o->fe_shape);
    free(o->mac);
    free(o->pair);
    free(o->auto_i);
    free(o->auto_j);
    free(o->auto_mac);
    memset(o, 0, sizeof *o);
}
