/* MPI glue for the distributed MUMPS factorisation (see fem_mpi.h for the design). Each
 * MUMPS call of rank 0 is preceded by one broadcast of a small command: the instance
 * (slot), the job and the instance's control arrays, so the other ranks' MUMPS structures
 * carry the same settings; the call itself is then collective inside MUMPS. */
#define FEM_MPI_WANT_MUMPS
#include "fem/solvers/fem_mpi.h"
#include <stdlib.h>
#include <string.h>

#if FH_MPI
#include <mpi.h>

enum { CMD_CALL = 1, CMD_QUIT = 2 };

typedef struct mpi_cmd {
    int op, slot, job, sym, par;
    MUMPS_INT icntl[60];
    DMUMPS_REAL cntl[15];
} mpi_cmd;

static int g_started, g_stopped, g_next_slot, g_local = 1, g_independent;

static int initialised(void)
{
    int on = 0, off = 0;
    MPI_Initialized(&on);
    MPI_Finalized(&off);
    return on && !off;
}

int fem_mpi_built(void) { return 1; }

/* A library user (a test program) that never called fem_mpi_start runs as one rank. */
static void ensure_started(void)
{
    if (!initialised()) fem_mpi_start(NULL, NULL, 0);
}

int fem_mpi_start(int *argc, char ***argv, int independent)
{
    int rank = 0;
    if (!initialised()) MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (!g_started && independent) {
        g_independent = 1;
        atexit(fem_mpi_stop);
        g_started = 1;
        return 0;
    }
    if (!g_started) {
        MPI_Comm node;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
        MPI_Comm_size(node, &g_local);
        MPI_Comm_free(&node);
        if (rank == 0) atexit(fem_mpi_stop);
    }
    g_started = 1;
    return rank;
}

int fem_mpi_size(void)
{
    int size = 1;
    if (initialised() && !g_independent) MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
}

int fem_mpi_mumps_comm(void)
{
    ensure_started();
    return (int)MPI_Comm_c2f(g_independent ? MPI_COMM_SELF : MPI_COMM_WORLD);
}

/* Counted once in fem_mpi_start, where every rank is present: the split is collective. */
int fem_mpi_local_ranks(void) { return g_local; }

void fem_mpi_stop(void)
{
    if (g_stopped || !initialised()) return;
    g_stopped = 1;
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0 && !g_independent) {
        mpi_cmd c;
        memset(&c, 0, sizeof c);
        c.op = CMD_QUIT;
        MPI_Bcast(&c, (int)sizeof c, MPI_BYTE, 0, MPI_COMM_WORLD);
    }
    MPI_Finalize();
}


void fem_mpi_dmumps(DMUMPS_STRUC_C *id, int *slot)
{
    ensure_started();
    if (!g_independent && fem_mpi_size() > 1) {
        mpi_cmd c;
        memset(&c, 0, sizeof c);
        c.op = CMD_CALL;
        if (id->job == -1) *slot = g_next_slot++;
        c.slot = *slot;
        c.job = id->job;
        c.sym = id->sym;
        c.par = id->par;
        memcpy(c.icntl, id->icntl, sizeof c.icntl);
        memcpy(c.cntl, id->cntl, sizeof c.cntl);
        MPI_Bcast(&c, (int)sizeof c, MPI_BYTE, 0, MPI_COMM_WORLD);
    }
    dmumps_c(id);
}

/* The other ranks' instances, indexed by slot. */
typedef struct slots { DMUMPS_STRUC_C **id; int n; } slots;

static DMUMPS_STRUC_C *slot_get(slots *t, int s, int create)
{
    if (s >= t->n) {
        if (!create) return NULL;
        int n = s + 16;
        DMUMPS_STRUC_C **p = realloc(t->id, (size_t)n * sizeof *p);
        if (!p) return NULL;
        memset(p + t->n, 0, (size_t)(n - t->n) * sizeof *p);
        t->id = p;
        t->n = n;
    }
    if (!t->id[s] && create) t->id[s] = calloc(1, sizeof(DMUMPS_STRUC_C));
    return t->id[s];
}

static void serve_call(slots *t, const mpi_cmd *c)
{
    DMUMPS_STRUC_C *id = slot_get(t, c->slot, c->job == -1);
    if (!id) MPI_Abort(MPI_COMM_WORLD, 1);   /* out of memory, or a protocol error */
    if (c->job == -1) {
        id->comm_fortran = (MUMPS_INT)MPI_Comm_c2f(MPI_COMM_WORLD);
        id->sym = c->sym;
        id->par = c->par;
    } else {
        memcpy(id->icntl, c->icntl, sizeof c->icntl);
        memcpy(id->cntl, c->cntl, sizeof c->cntl);
    }
    id->job = c->job;
    dmumps_c(id);
    if (c->job == -2) { free(id); t->id[c->slot] = NULL; }
}

void fem_mpi_serve(void)
{
    slots t = { NULL, 0 };
    for (;;) {
        mpi_cmd c;
        MPI_Bcast(&c, (int)sizeof c, MPI_BYTE, 0, MPI_COMM_WORLD);
        if (c.op != CMD_CALL) break;
        serve_call(&t, &c);
    }
    for (int s = 0; s < t.n; s++) free(t.id[s]);
    free(t.id);
    g_stopped = 1;
    MPI_Finalize();
}

#else /* the serial build: one rank, sequential MUMPS */

int fem_mpi_built(void) { return 0; }
int fem_mpi_start(int *argc, char ***argv, int independent) { (void)argc; (void)argv; (void)independent; return 0; }
int fem_mpi_mumps_comm(void) { return -987654; }   /* the sequential MUMPS' "world" */
void fem_mpi_serve(void) {}
void fem_mpi_stop(void) {}
int fem_mpi_size(void) { return 1; }
int fem_mpi_local_ranks(void) { return 1; }
void fem_mpi_dmumps(DMUMPS_STRUC_C *id, int *slot) { (void)slot; dmumps_c(id); }
#endif
