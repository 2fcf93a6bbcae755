/* The coupled drive with the trolley travelling ([travel.trolley] and trolley.rail): the
 * drum leaves the mesh and rides the rail as a lumped mass m3 on the axle spring c3 over
 * the wheels' moving point (s(t) -+ wheelbase/2 on every rail, equal shares, as the force
 * drive's wheels), one moving coupling channel of the driver (fem_tr_couple). The hoist
 * side's rope-force search (transient.c's coupled solve) is kept as it is and handed the
 * drum's own trial state and flexibility instead of the structure's at a fixed axle. */
#ifndef PIPELINE_COUPLED_TRAVEL_H
#define PIPELINE_COUPLED_TRAVEL_H
#include "case/case.h"
#include "fem/fem_model.h"
#include "fem/fem_rail.h"
#include "fem/fem_transient.h"
#include "lumped/lumped_travel.h"
#include "pipeline/study/trolley.h"

typedef struct pipeline_coupled_travel {
    fem_rail *rails[PIPELINE_TROLLEY_MAX_RAILS];
    int nrail, nw;
    double off[2];
    lumped_travel tx;
    double m3, c3, g, ray_a, ray_b;     /* the drum, the axle spring, Rayleigh's alpha and beta */
    double dt, a0, a1, nb, ng;          /* Newmark's constants */
    double q, v, a, A, V, q_next, F0;   /* the drum, z up, total; F0 its static force on the rail */
    int started;
    unsigned char moving1;
    int node0, dof0;
    fem_tr_couple inner;                /* the hoist side's fixed-axle coupling it wraps */
    int nforce, *node, *dof;
    double *value;
    fem_tr_static_case sc;
} pipeline_coupled_travel;

/* 1 when the coupled drive rides: drive coupled and a [travel.trolley] profile. */
int pipeline_coupled_travel_on(const fh_case *c, int drive);
/* Whether this run's drum rides: on, and an attachment set (index attach >= 0) for the
 * rope's horizontal force and the trolley's parts to stay at. With the wheels between rail
 * nodes at trolley.position_m there is none: the drum stays hung there, with a warning. */
int pipeline_coupled_travel_rides(const fh_case *c, int drive, int attach, const fh_warn_sink *warn);
/* The rails, the profile and the drum's constants; every wheel on its rail at every step
 * time up to t_end, else FH_EXIT_BADINPUT naming travel.trolley, the time and the place. */
int pipeline_coupled_travel_build(const fem_model *m, const fh_case *c, double t_end, pipeline_coupled_travel *ct,
                                  fh_error *err);
/* The driver's coupling (one moving channel wrapping inner, whose static rope force on
 * the drum is X0, up positive) and its unit static case (1 N down at the wheels at t = 0),
 * with the run's Rayleigh alpha and beta for the drum's damping. */
int pipeline_coupled_travel_opts(pipeline_coupled_travel *ct, const fem_model *m, const fem_tr_couple *inner, double X0,
                                 fem_transient_opts *to, fh_error *err);
void pipeline_coupled_travel_free(pipeline_coupled_travel *ct);
#endif
