/* The MPI side of the sparse solvers (the MPI build, make MPI=1, defines FH_MPI=1 and links
 * Debian's OpenMPI build of MUMPS). Design: rank 0 runs the normal program; every other
 * rank, from main(), enters fem_mpi_serve(), a loop that waits for rank 0 to announce each
 * MUMPS call (which instance, which job, its control parameters) and then makes that call
 * with it, so the analysis, factorisation and solves run across all ranks' processors and
 * memory while the matrix and right-hand sides stay centralised on rank 0 (ICNTL(18) = 0,
 * ICNTL(20/21) = 0). rank 0 ends the loop at exit. In the serial build these are stubs
 * (one rank, nothing to serve) and MUMPS is the sequential library. See docs/mpi.md. */
#ifndef FEM_MPI_H
#define FEM_MPI_H

/* Initialises MPI in the MPI build (a no-op otherwise) and returns this process' rank;
 * rank 0 also registers fem_mpi_stop() to run at exit. independent != 0 (`fehybrid sweep`,
 * whose ranks each run their own cases) makes every rank run the program with
 * factorisations of its own (MUMPS on MPI_COMM_SELF, fem_mpi_size() 1): it returns 0 on
 * every rank, and nobody serves. MPI is initialised here only: other code tests
 * MPI_Initialized and never calls MPI_Init or MPI_Finalize itself. */
int fem_mpi_start(int *argc, char ***argv, int independent);
/* Ranks > 0: serves rank 0's MUMPS calls until it stops, then finalises MPI. */
void fem_mpi_serve(void);
/* rank 0: releases the other ranks and finalises MPI (idempotent; called at exit). */
void fem_mpi_stop(void);
/* Ranks taking part in a factorisation (1 in the serial build or before fem_mpi_start). */
int fem_mpi_size(void);
/* Ranks on rank 0's host (they share its memory). */
int fem_mpi_local_ranks(void);
/* 1 in the MPI build. */
int fem_mpi_built(void);

#ifdef FEM_MPI_WANT_MUMPS
#include <dmumps_c.h>
/* MUMPS' job codes (DMUMPS_STRUC_C.job), for the files that drive it. */
#define JOB_INIT -1
#define JOB_END -2
#define JOB_ANALYSE 1
#define JOB_FACTORISE 2
#define JOB_SOLVE 3
/* The communicator MUMPS instances use (Fortran handle for DMUMPS_STRUC_C.comm_fortran). */
int fem_mpi_mumps_comm(void);
/* rank 0's dmumps_c(id) made together with every other rank. *slot names the instance on
 * the other ranks: set by the JOB_INIT call (id->job = -1), released by JOB_END (-2). */
void fem_mpi_dmumps(DMUMPS_STRUC_C *id, int *slot);
#endif
#endif
