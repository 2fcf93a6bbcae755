/* See transient_int.h: the transient's snapshots as .vtu files and their .pvd series. */
#include "pipeline/transient/transient_int.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fem/fem_stress.h"
#include "fem/fem_vtu.h"
#include "util/outfile.h"

static int oom(fh_error *err) { return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }

/* DIR/peak_stress.vtu: the whole stress field at the hot spots' largest von Mises stress. */
static int write_peak_stress(snap_ctx *s, const double *u, double t, fh_error *err)
{
    const fem_model *m = s->m;
    int nn = m->nnode, ne = m->nelem;
    double *U = malloc(sizeof(double) * (6 * (size_t)nn + 3 * (size_t)nn + 9 * (size_t)ne + 1));
    if (!U) return oom(err);
    double *D = U + 6 * (size_t)nn, *C = D + 3 * (size_t)nn;
    for (int g = 0; g < 6 * nn; g++) U[g] = u[g] + (s->u_add ? s->u_add[g] : 0);
    for (int i = 0; i < nn; i++) for (int d = 0; d < 3; d++) D[3 * i + d] = U[6 * i + d];
    fem_stress_field *sf = NULL;
    int rc = fem_stress_compute(m, U, &sf, err);
    if (!rc) {
        for (int e = 0; e < ne; e++)
            for (int k = 0; k < 3; k++) {
                C[3 * e + k] = sf->mises[3 * (size_t)e + 2 - k];          /* top, mid, bottom */
                C[3 * (size_t)ne + 3 * e + k] = sf->sig[9 * (size_t)e + 6 + k];
                C[6 * (size_t)ne + 3 * e + k] = sf->sig[9 * (size_t)e + k];
            }
        fem_vtu_field pf[4] = { { "displacement", 3, D }, { "nodal_von_mises_top", 1, NULL },
                                { "nodal_von_mises_bottom", 1, NULL }, { "time", 1, NULL } };
        double *nt = malloc(sizeof(double) * 2 * ((size_t)nn + 1));
        if (!nt) rc = oom(err);
        else {
            for (int i = 0; i < nn; i++) { nt[i] = sf->node_mises[3 * i + 2]; nt[nn + i] = sf->node_mises[3 * i]; }
            pf[1].data = nt; pf[2].data = nt + nn;
            fem_vtu_field cf[3] = { { "von_mises_top_mid_bottom", 3, C }, { "stress_top_local", 3, C + 3 * (size_t)ne },
                                    { "stress_bottom_local", 3, C + 6 * (size_t)ne } };
            fem_vtu_field fd = { "time_s", 1, &t };
            char path[4200];
            fh_path_join(path, sizeof path, s->dir, "peak_stress.vtu");
            rc = fem_vtu_write_fd(path, m, pf, 3, cf, 3, &fd, 1, err);
            free(nt);
        }
    }
    fem_stress_free(sf);
    free(U);
    return rc;
}

int pipeline_tr_write_snapshot(void *vctx, int index, double t, const double *u, const double *v, const double *a,
                          fh_error *err)
{
    snap_ctx *s = vctx;
    int nn = s->m->nnode;
    for (int i = 0; i < nn; i++)
        for (int d = 0; d < 3; d++) {
            s->buf[3 * i + d] = u[6 * i + d] + (s->u_add ? s->u_add[6 * i + d] : 0);
            s->buf[3 * nn + 3 * i + d] = v[6 * i + d];
            s->buf[6 * nn + 3 * i + d] = a[6 * i + d];
        }
    fem_vtu_field f[3] = { { "displacement", 3, s->buf }, { "velocity", 3, s->buf + 3 * nn },
                           { "acceleration", 3, s->buf + 6 * nn } };
    char name[64], path[4200];
    if (index == -2) return write_peak_stress(s, u, t, err);
    if (index < 0) snprintf(name, sizeof name, "peak.vtu");
    else snprintf(name, sizeof name, "snapshots/step_%05d.vtu", index);
    fh_path_join(path, sizeof path, s->dir, name);
    if (index == 0) {   /* the folder made with its first snapshot: no run leaves it empty */
        char sub[4200];
        if (fh_mkdir_p(fh_path_join(sub, sizeof sub, s->dir, "snapshots"), err)) return FH_EXIT_FAILED;
    }
    int rc = fem_vtu_write(path, s->m, f, 3, NULL, 0, err);
    if (rc || index < 0) return rc;
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 64;
        double *nt = realloc(s->times, sizeof *nt * (size_t)cap);
        if (!nt) return oom(err);
        s->times = nt; s->cap = cap;
    }
    s->times[s->n++] = t;
    return 0;
}

/* DIR/transient.pvd: the snapshot series, for ParaView to play. */
int pipeline_tr_write_pvd(const snap_ctx *s, fh_error *err)
{
    char path[4200];
    fh_path_join(path, sizeof path, s->dir, "transient.pvd");
    fh_outfile o;
    if (fh_outfile_open(&o, path, err)) return FH_EXIT_FAILED;
    fprintf(o.f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    for (int i = 0; i < s->n; i++)
        fprintf(o.f, "    <DataSet timestep=\"%.9g\" part=\"0\" file=\"snapshots/step_%05d.vtu\"/>\n", s->times[i], i);
    fprintf(o.f, "  </Collection>\n</VTKFile>\n");
    return fh_outfile_commit(&o, err);
}
