/* The hybrid loop closed the other way round: the lumped model's girder (m1, c1, b1)
 * taken from the FE model of the structure, reduced at the hoist's attachment set,
 * instead of being estimated by hand (the weak point the paper names). A case asks for
 * it with [structure] girder_from_mesh = true. */
#ifndef FH_GIRDER_H
#define FH_GIRDER_H
#include "case/case.h"
#include "fem/fem_reduce.h"

/* The reduction's modes: the first few, and more only when none of them takes half of the
 * flexibility at the trolley (fem_reduce_opts.nev_more). Only that mode is used (m1, f1), and
 * a mode with share >= 1/2 is the only one, so a search of 3 finds the answer a search of 12
 * finds whenever it lies among the first 3. A crane girder's first modes are its lateral
 * and vertical bending (and torsion); on the full bridge the answer is the second mode
 * (4.81 Hz, share 0.979). `fehybrid reduce meshes/bridge_full.inp --at TROLLEY --nev N`
 * (every check on, its JSON `timing`) shows what a search of 3 saves against one of 6. */
#define PIPELINE_REDUCE_NEV 3
#define PIPELINE_REDUCE_NEV_MORE 12

/* Reads the case's mesh into *bare and reduces it at structure.attach in z, with the
 * damping ratio the case's own m1, c1, b1 imply. Bad input (no mesh named, no such set,
 * a mechanism) is FH_EXIT_BADINPUT naming the key, file or node. */
int pipeline_reduce_girder(const fh_case *c, int quiet, const fh_warn_sink *warn, fem_model **bare,
                           fem_reduce_opts *ro, fem_reduce_result *r, fh_error *err);
/* The same on the bare bridge the study has read (bare), assembled once into sh
 * (shared_system.h) and reduced on that system, which stays in sh for the study's later
 * models; sh NULL: reduced by itself. fo: the factorisations' options (NULL: the defaults;
 * pipeline_reduce_girder takes the defaults). */
struct pipeline_shared_system;
int pipeline_reduce_girder_on(const fh_case *c, int quiet, const fem_factor_options *fo, fem_model *bare,
                              fem_reduce_opts *ro, fem_reduce_result *r, struct pipeline_shared_system *sh,
                              fh_error *err);
/* The relative difference of the case's [hoist] m1 or c1 from the mesh's reduction past
 * which a study that keeps the case's values warns (a case written for another bridge). */
#define PIPELINE_GIRDER_COHERENCE 0.05
/* Warns, naming the fix (structure.girder_from_mesh = true), when the case does not take the
 * mesh's girder and its own differs from it by more than PIPELINE_GIRDER_COHERENCE. */
void pipeline_girder_coherence(const fh_case *c, double m1_change, double c1_change, const fh_warn_sink *warn);
/* structure.girder_from_mesh's default: on wherever the case does not set it and its mesh is
 * not the paper's bridge (whose [hoist] girder the paper's Table 2 gives). Returns 1 when it
 * turned it on. */
int pipeline_girder_default(fh_case *c);
/* The same where the mesh's first line was read already (paper_header: it is the paper's,
 * mesh_origin.h), so that the study opens its mesh once. */
int pipeline_girder_default_known(fh_case *c, int paper_header);
/* Puts the reduced m1, c1, b1 into the case's hoist parameters. */
void pipeline_girder_into_hoist(fh_case *c, const fem_reduce_result *r);
#endif
