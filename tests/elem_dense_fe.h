/* A tiny dense finite-element assembler for the element patch tests: a handful of S4/S3
 * elements, prescribed DOFs, solved with LAPACK. It exists so that the patch tests check
 * the element library alone, independent of the sparse assembly (fem_assembly.c). */
#ifndef ELEM_DENSE_FE_H
#define ELEM_DENSE_FE_H
#include "fem/elements/fem_element.h"
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct dfe {
    int nnode, n;
    double (*x)[3];
    double *K, *M, *f, *u;   /* M: mass, assembled alongside K */
    unsigned char *fixed;
    int failed;
    char msg[2048];
} dfe;

static inline void dfe_init(dfe *d, int nnode, const double (*x)[3])
{
    d->nnode = nnode;
    d->n = 6 * nnode;
    d->x = malloc(sizeof(double[3]) * nnode);
    memcpy(d->x, x, sizeof(double[3]) * nnode);
    d->K = calloc((size_t)d->n * d->n, sizeof *d->K);
    d->M = calloc((size_t)d->n * d->n, sizeof *d->M);
    d->f = calloc(d->n, sizeof *d->f);
    d->u = calloc(d->n, sizeof *d->u);
    d->fixed = calloc(d->n, 1);
    d->failed = 0;
}
static inline void dfe_free(dfe *d) { free(d->x); free(d->K); free(d->M); free(d->f); free(d->u); free(d->fixed); }

static inline void dfe_scatter(double *K, const dfe *d, int nn, const int *nodes, const double *Ke)
{
    int ne = 6 * nn;
    for (int a = 0; a < ne; a++)
        for (int b = 0; b < ne; b++)
            K[(size_t)(6 * nodes[a / 6] + a % 6) * d->n + 6 * nodes[b / 6] + b % 6] += Ke[a * ne + b];
}

static inline void dfe_add_shell_lumped(dfe *d, int nn, const int *nodes, const fem_shell_props *p, int lumped)
{
    double xe[4][3], Ke[576], Me[576];
    fh_error err = {0};
    for (int i = 0; i < nn; i++) memcpy(xe[i], d->x[nodes[i]], sizeof xe[i]);
    int rc = nn == 4 ? fem_s4_matrices((const double(*)[3])xe, p, lumped, Ke, Me, &err)
                     : fem_s3_matrices((const double(*)[3])xe, p, lumped, Ke, Me, &err);
    if (rc) { d->failed = 1; snprintf(d->msg, sizeof d->msg, "%s", err.msg); return; }
    dfe_scatter(d->K, d, nn, nodes, Ke);
    dfe_scatter(d->M, d, nn, nodes, Me);
}
static inline void dfe_add_shell(dfe *d, int nn, const int *nodes, const fem_shell_props *p)
{
    dfe_add_shell_lumped(d, nn, nodes, p, 0);
}

static inline void dfe_fix(dfe *d, int node, int dof, double value)
{
    d->fixed[6 * node + dof] = 1;
    d->u[6 * node + dof] = value;
}

/* Solves K_ff u_f = f_f - K_fp u_p; returns 0 on success. */
static inline int dfe_solve(dfe *d)
{
    if (d->failed) return 1;
    int n = d->n, nf = 0, *map = malloc(n * sizeof *map);
    for (int i = 0; i < n; i++) map[i] = d->fixed[i] ? -1 : nf++;
    double *A = calloc((size_t)nf * nf, sizeof *A), *b = calloc(nf, sizeof *b);
    for (int i = 0; i < n; i++) {
        if (map[i] < 0) continue;
        b[map[i]] = d->f[i];
        for (int j = 0; j < n; j++) {
            double k = d->K[(size_t)i * n + j];
            if (map[j] < 0) b[map[i]] -= k * d->u[j];
            else A[(size_t)map[i] * nf + map[j]] = k;
        }
    }
    int info = nf ? LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', nf, 1, A, nf, b, 1) : 0;
    if (info == 0)
        for (int i = 0; i < n; i++)
            if (map[i] >= 0) d->u[i] = b[map[i]];
    free(A); free(b); free(map);
    if (info) snprintf(d->msg, sizeof d->msg, "dposv info %d", info);
    return info != 0;
}

/* The lowest nev eigenvalues of K_ff x = lambda M_ff x (fixed DOFs removed); 0 on success. */
static inline int dfe_eigen(dfe *d, int nev, double *lambda)
{
    int n = d->n, nf = 0, *map = malloc(n * sizeof *map);
    for (int i = 0; i < n; i++) map[i] = d->fixed[i] ? -1 : nf++;
    double *A = malloc((size_t)nf * nf * sizeof *A), *B = malloc((size_t)nf * nf * sizeof *B);
    double *w = malloc(nf * sizeof *w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (map[i] >= 0 && map[j] >= 0) {
                A[(size_t)map[i] * nf + map[j]] = d->K[(size_t)i * n + j];
                B[(size_t)map[i] * nf + map[j]] = d->M[(size_t)i * n + j];
            }
    int info = LAPACKE_dsygvd(LAPACK_ROW_MAJOR, 1, 'N', 'U', nf, A, nf, B, nf, w);
    for (int k = 0; k < nev && k < nf; k++) lambda[k] = info ? NAN : w[k];
    free(A); free(B); free(w); free(map);
    return info != 0;
}
#endif
