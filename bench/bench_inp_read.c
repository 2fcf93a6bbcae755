/* Reading speed of the .inp reader: a flat plate of S4 shells on an n x n grid (default
 * 500 x 500: 251,001 nodes, 250,000 elements, with a GENERATE set, a node set taken from
 * an element set and a step) written to a temporary file, then read by fem_inp_read, best
 * of three; and meshes/bridge_full.inp when it is there (`make meshes`). Prints nodes,
 * elements, megabytes, seconds and MB/s.
 *
 * Environment: BENCH_INP_N (grid size, default 500). */
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>
#include "fem/reader/fem_inp.h"
#include "util/progress.h"

static int write_plate(const char *path, int n)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    int nn = n + 1;
    fprintf(f, "** bench_inp_read: %d x %d S4 plate\n*NODE, NSET=ALLN\n", n, n);
    for (int j = 0; j < nn; j++)
        for (int i = 0; i < nn; i++) fprintf(f, "%d, %.15g, %.15g, 0.\n", 1 + i + nn * j, (double)i / n, (double)j / n);
    fprintf(f, "*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int p = 1 + i + nn * j;
            fprintf(f, "%d, %d, %d, %d, %d\n", 1 + i + n * j, p, p + 1, p + 1 + nn, p + nn);
        }
    fprintf(f, "*NSET, NSET=EDGE, GENERATE\n1, %d, 1\n*NSET, NSET=PN, ELSET=PLATE\n", nn);
    fprintf(f, "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n");
    fprintf(f, "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n*BOUNDARY\nEDGE, ENCASTRE\n");
    fprintf(f, "*STEP\n*STATIC\n*DLOAD\nPLATE, P, 1000.\n*END STEP\n");
    return fclose(f) ? -1 : 0;
}

static int time_read(const char *label, const char *path)
{
    struct stat st;
    if (stat(path, &st)) return 0;
    double best = 1e30;
    int nnode = 0, nelem = 0;
    for (int k = 0; k < 3; k++) {
        fem_model *m = NULL;
        fh_error err = { 0 };
        double t0 = fh_now();
        if (fem_inp_read(path, NULL, &m, &err)) { fprintf(stderr, "bench_inp_read: %s\n", err.msg); return 1; }
        double t = fh_now() - t0;
        if (t < best) best = t;
        nnode = m->nnode;
        nelem = m->nelem;
        fem_model_free(m);
    }
    double mb = (double)st.st_size / 1e6;
    printf("inp read %-12s %8d nodes %8d elements %7.1f MB  %.3f s  %.0f MB/s\n", label, nnode, nelem, mb, best, mb / best);
    return 0;
}

int main(void)
{
    const char *env = getenv("BENCH_INP_N");
    int n = env && atoi(env) > 0 ? atoi(env) : 500;
    char path[] = "/tmp/bench_inp_read_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) { perror("bench_inp_read: mkstemp"); return 1; }
    close(fd);
    int rc = write_plate(path, n);
    if (rc) fprintf(stderr, "bench_inp_read: cannot write %s\n", path);
    else rc = time_read("plate", path);
    remove(path);
    if (!rc) rc = time_read("bridge_full", "meshes/bridge_full.inp");
    return rc;
}
