/* What a study computes that something else may use again: the bare bridge as read (one
 * read per distinct mesh), and the girder's reduction, the free structure's static vectors
 * and the transient's modes. A plain study owns one in memory alone (study_cache_open with
 * no folder), so that its stages read the mesh once and take the model from here; a
 * parameter sweep is one more user: it keeps one for all the cases a process runs, backed
 * by a folder, so that cases whose mesh and FE settings agree share the work. The bare
 * system and its factorisation, extended and bordered for the models built on the bridge,
 * are the study's own (shared_system.h), made on the model read here; between cases the
 * cache keeps the last one and lends it to the next case with the same mesh and
 * attachment, so that a sweep's case computes what a plain study of it computes, bit for
 * bit (the same factor, the same bordered factors from it). Another process (a worker,
 * a resumed sweep) makes its own: with the sharing on (always in a sweep) the reduction is
 * never taken from disk, which would leave the case's models to be assembled and
 * factorised each by itself, the same only to round-off (reduce.bin serves studies without
 * the sharing). The modal transient's modes reused between cases (below) are the exception:
 * such a case runs on the modes and the LL^T an earlier case computed for the transient's
 * own model, the same as its plain study to round-off.
 *
 * The pieces kept between cases are keyed by the mesh file's content (a 64-bit FNV-1a hash
 * of the bytes study_cache_mesh read the model from: a process opens each mesh once) and the settings they depend on (a canonical "key=value" text, whose hash
 * names the folder), kept in memory for the cases a process runs next, and on disk under
 * DIR/fe_cache/KEY/ so that other workers and a resumed sweep read them instead of
 * computing them.
 *
 * The disk files (modes.bin, free_static.bin, reduce.bin) are binary: a header (magic
 * "FHFECAC1", format version, kind, the key's hash, two sizes, the payload's length and
 * its FNV-1a checksum), then the key text, then the payload (little-endian doubles of
 * this machine). A file whose magic, version, kind, key text, sizes or checksum do not
 * match is refused (counted in the case's stats, with the reason) and recomputed. A
 * worker about to compute a piece takes an exclusive lock (flock) on KEY/lock first and
 * looks again, so that two workers never compute the same modes at once.
 *
 * The transient's modes are reused with transient.method = "modal" only (the direct method
 * refactorises its own effective stiffness every run). Nothing here prints. */
#ifndef FH_PIPELINE_STUDY_CACHE_H
#define FH_PIPELINE_STUDY_CACHE_H
#include "case/case.h"
#include "fem/fem_model.h"
#include "fem/fem_reduce.h"
#include "fem/fem_transient.h"
#include "pipeline/study/mesh_origin.h"
#include "pipeline/study/shared_system.h"

typedef struct study_cache study_cache;

/* What the current case found (reset by study_cache_begin_case); the sweep reports them
 * as figures sweep.cache.* of each case. */
typedef struct study_cache_stats {
    int modes_computed;     /* the transient's modes were solved for */
    int modes_from_disk;    /* read from fe_cache */
    int modes_in_memory;    /* kept from an earlier case of this process */
    int factor_reused;      /* the LL^T of K came from an earlier case */
    int reduce_hit;         /* the girder's reduction came from the cache */
    int static_hit;         /* the free structure's static vectors came from the cache */
    int rejected;           /* cache files refused (stale, corrupt) and recomputed */
    int mesh_reads;         /* meshes read (fem_inp_read) for this case: 0 where it was in memory */
    int system_kept;        /* the bare system and its LL^T came from an earlier case */
    char reject_msg[512];   /* the last refusal's reason */
} study_cache_stats;

/* dir: the cache's folder (DIR/fe_cache), made when missing; NULL: in memory alone, for one
 * study (nothing kept between cases: only the mesh is held). */
int study_cache_open(const char *dir, study_cache **out, fh_error *err);
/* 1: the cache keeps work between cases (it has a folder). */
int study_cache_between_cases(const study_cache *c);
void study_cache_close(study_cache *c);
void study_cache_begin_case(study_cache *c);
const study_cache_stats *study_cache_stats_get(const study_cache *c);

/* The bare model of the mesh file `path` as read (*m owned by the cache; the stages build on
 * a copy, fem_model_copy): read at the first call for that file (a file changed since, by
 * size or time, is read again), from memory after. *read_s: the time the read took (0 from
 * memory). */
int study_cache_mesh(study_cache *c, const char *path, const fh_warn_sink *warn, const fem_model **m, double *read_s,
                     fh_error *err);
/* The header facts of the mesh study_cache_mesh read from path (from the same bytes: the
 * file is opened once), or NULL where it read none. */
const mesh_origin *study_cache_mesh_origin(const study_cache *c, const char *path);

/* The girder reduced at the case's attachment set (girder.h): from the cache between cases,
 * or compute(ctx, ro, r, err) (and stored). sh: the study's shared system (shared_system.h;
 * NULL: none), which compute fills; between cases, one kept from an earlier case with the
 * same key is moved into it instead (and sh->keep set: its users leave it whole, for
 * study_cache_keep_system). */
typedef int (*study_reduce_fn)(void *ctx, fem_reduce_opts *ro, fem_reduce_result *r, fh_error *err);
int study_cache_reduce(study_cache *c, const fh_case *cs, int quiet, study_reduce_fn compute, void *ctx,
                       pipeline_shared_system *sh, fem_reduce_opts *ro, fem_reduce_result *r, fh_error *err);
/* At the end of a case: between cases, its shared system (made or lent by
 * study_cache_reduce) moves into the cache for the next case (sh is left empty); else
 * nothing. */
void study_cache_keep_system(study_cache *c, pipeline_shared_system *sh);

/* The free structure's static vectors for the displacement drive (6*nnode each): under its
 * self-weight alone and under 1 N down spread over the attachment set. compute(ctx, ug,
 * unit, err) fills them when the cache has none. The vectors stay owned by the cache (valid
 * until the next call). */
typedef int (*study_static_fn)(void *ctx, double *u_grav, double *unit, fh_error *err);
int study_cache_free_static(study_cache *c, const fh_case *cs, int n6, study_static_fn compute, void *ctx,
                            const double **u_grav, const double **unit, fh_error *err);

/* The transient's kept work for case cs with this drive (FH_TR_DRIVE_*) and nmodes: *reuse
 * (owned by the cache) for fem_transient_opts.reuse, its modes filled from disk when there;
 * NULL (no reuse) unless method is modal. shared 1: the run is handed its system and factor
 * (extended and bordered from the study's shared bare ones), and only the modes are kept;
 * 0: the run's own system and LL^T are kept too. Call study_cache_transient_done after the
 * run (it saves modes the run computed and releases the lock). */
int study_cache_transient(study_cache *c, const fh_case *cs, int drive, int method, int shared,
                          fem_transient_reuse **reuse, fh_error *err);
int study_cache_transient_done(study_cache *c, int run_ok, fh_error *err);

/* 64-bit FNV-1a of a file's bytes / of a buffer (continue from h; start with
 * STUDY_FNV_OFFSET). */
#define STUDY_FNV_OFFSET 0xcbf29ce484222325ULL
unsigned long long study_fnv1a(unsigned long long h, const void *data, size_t n);
int study_hash_file(const char *path, unsigned long long *h, fh_error *err);
#endif
