/* See study_cache.h: what a study computes, kept for its stages and a sweep's next cases,
 * in memory and on disk. */
#define _DEFAULT_SOURCE
#include "pipeline/study/study_cache.h"
#include "pipeline/transient/coupled_travel.h"
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include "fem/reader/fem_inp.h"
#include "pipeline/study/girder.h"
#include "pipeline/study/trolley.h"
#include "util/outfile.h"
#include "util/progress.h"

#define MAGIC "FHFECAC1"
#define VERSION 1u
enum { KIND_MODES = 1, KIND_STATIC = 2, KIND_REDUCE = 3 };

/* A mesh as read, told from a changed file by its size and modification time; the file is
 * opened once, and its bytes give the model, the hash the keys name (h) and the header
 * facts (origin) before they are let go. */
typedef struct mesh_model {
    char path[4096];
    off_t size;
    struct timespec mtime;
    fem_model *m;
    unsigned long long h;
    mesh_origin origin;
} mesh_model;
#define CACHE_MODELS 4

struct study_cache {
    char dir[4096];
    study_cache_stats st;
    mesh_model model[CACHE_MODELS];   /* the meshes read, the oldest replaced first */
    int nmodel, next_model;
    /* the transient's work for one key */
    char tr_key[8192];
    fem_transient_reuse tr;
    int lock_fd;                 /* held while this process computes tr_key's modes */
    /* the free structure's static vectors for one key */
    char fs_key[8192];
    double *fs_u, *fs_unit;
    int fs_n6;
    /* the bare system kept between cases, made by the reduce under sys_key */
    char sys_key[8300];
    pipeline_shared_system sys;
    fem_reduce_result sys_red;
    char cur_key[8300];          /* the current case's: its system is kept under this key */
    fem_reduce_result cur_red;
    /* what the bare system and an AMD-ordered LL^T depend on (mesh, ordering): lent under it
       to a case at another trolley position between rail nodes, which reduces on it again */
    char sys_bare[128], cur_bare[128];
};

unsigned long long study_fnv1a(unsigned long long h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) { h ^= p[i]; h *= 0x100000001b3ULL; }
    return h;
}

int study_hash_file(const char *path, unsigned long long *h, fh_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) return fh_fail(err, FH_EXIT_BADINPUT, "%s: cannot read the mesh (%s)", path, strerror(errno));
    unsigned long long x = STUDY_FNV_OFFSET;
    unsigned char buf[1 << 16];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) x = study_fnv1a(x, buf, n);
    int bad = ferror(f);
    fclose(f);
    if (bad) return fh_fail(err, FH_EXIT_BADINPUT, "%s: read error", path);
    *h = x;
    return 0;
}

int study_cache_open(const char *dir, study_cache **out, fh_error *err)
{
    *out = NULL;
    if (dir && fh_mkdir_p(dir, err)) return FH_EXIT_FAILED;
    study_cache *c = calloc(1, sizeof *c);
    if (!c) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    snprintf(c->dir, sizeof c->dir, "%s", dir ? dir : "");
    c->lock_fd = -1;
    *out = c;
    return 0;
}

static void unlock(study_cache *c)
{
    if (c->lock_fd >= 0) { flock(c->lock_fd, LOCK_UN); close(c->lock_fd); c->lock_fd = -1; }
}

void study_cache_close(study_cache *c)
{
    if (!c) return;
    unlock(c);
    fem_transient_reuse_release(&c->tr);
    free(c->fs_u); free(c->fs_unit);
    for (int i = 0; i < c->nmodel; i++) fem_model_free(c->model[i].m);
    pipeline_shared_release(&c->sys);
    free(c);
}

int study_cache_between_cases(const study_cache *c) { return c->dir[0] != 0; }

/* The entry read from path as it is now (stat), or NULL. */
static const mesh_model *find_model(const study_cache *c, const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0) return NULL;   /* the read names the file */
    for (int i = 0; i < c->nmodel; i++) {
        const mesh_model *e = &c->model[i];
        if (!strcmp(e->path, path) && e->size == sb.st_size && e->mtime.tv_sec == sb.st_mtim.tv_sec
            && e->mtime.tv_nsec == sb.st_mtim.tv_nsec)
            return e;
    }
    return NULL;
}

/* The file's bytes (*text malloc'd, NUL-terminated at *len) and its fstat, from one open;
 * the messages are the reader's (fem_inp.h). */
static int slurp(const char *path, char **text, size_t *len, struct stat *sb, fh_error *err)
{
    *text = NULL;
    *len = 0;
    int fd = open(path, O_RDONLY);
    if (fd < 0) return fh_fail(err, FH_EXIT_BADINPUT, "cannot open %s: %s", path, strerror(errno));
    size_t cap = fstat(fd, sb) == 0 && sb->st_size > 0 ? (size_t)sb->st_size + 1 : 1 << 16;
    char *t = malloc(cap);
    ssize_t got = 1;
    while (t && got > 0) {
        if (cap - *len < 2) {
            char *u = realloc(t, 2 * cap);
            if (!u) { free(t); t = NULL; break; }
            t = u; cap *= 2;
        }
        got = read(fd, t + *len, cap - *len - 1);
        if (got < 0 && errno == EINTR) got = 1;
        else if (got > 0) *len += (size_t)got;
    }
    close(fd);
    if (!t) return fh_fail(err, FH_EXIT_FAILED, "out of memory reading %s", path);
    if (got < 0) { free(t); return fh_fail(err, FH_EXIT_BADINPUT, "cannot read %s", path); }
    t[*len] = '\0';
    *text = t;
    return 0;
}

int study_cache_mesh(study_cache *c, const char *path, const fh_warn_sink *warn, const fem_model **m, double *read_s,
                     fh_error *err)
{
    *m = NULL;
    *read_s = 0;
    const mesh_model *have = find_model(c, path);
    if (have) { *m = have->m; return 0; }
    double t0 = fh_now();
    fem_model *read = NULL;
    char *text = NULL;
    size_t len = 0;
    struct stat sb;
    memset(&sb, 0, sizeof sb);
    int rc = slurp(path, &text, &len, &sb, err);
    if (!rc) rc = fem_inp_read_bytes(text, len, path, warn, &read, err);
    *read_s = fh_now() - t0;
    c->st.mesh_reads++;
    if (rc) { free(text); return rc; }
    mesh_model *e = &c->model[c->nmodel < CACHE_MODELS ? c->nmodel++ : c->next_model];
    if (c->nmodel == CACHE_MODELS) c->next_model = (int)(e - c->model + 1) % CACHE_MODELS;
    fem_model_free(e->m);
    snprintf(e->path, sizeof e->path, "%s", path);
    e->size = sb.st_size;
    e->mtime = sb.st_mtim;
    e->m = read;
    e->h = study_fnv1a(STUDY_FNV_OFFSET, text, len);
    pipeline_mesh_origin_text(text, len, &e->origin);
    free(text);
    *m = read;
    return 0;
}

const mesh_origin *study_cache_mesh_origin(const study_cache *c, const char *path)
{
    const mesh_model *e = find_model(c, path);
    return e ? &e->origin : NULL;
}

void study_cache_begin_case(study_cache *c)
{
    memset(&c->st, 0, sizeof c->st);
    c->cur_key[0] = 0;
}
const study_cache_stats *study_cache_stats_get(const study_cache *c) { return &c->st; }

/* The hash of the case's mesh: of the bytes study_cache_mesh read it from (the file is not
 * opened again), or, for a mesh not read through the cache, of the file. */
static int mesh_of(study_cache *c, const fh_case *cs, unsigned long long *h, fh_error *err)
{
    const mesh_model *e = find_model(c, cs->structure.mesh);
    if (e) { *h = e->h; return 0; }
    return study_hash_file(cs->structure.mesh, h, err);
}

/* The attachment as the keys name it (trolley.h): with a trolley position, its rails and place. */
static const char *attach_of(const fh_case *cs, char *buf, size_t n)
{
    pipeline_attach_key(cs, buf, n);
    return buf;
}

/* ---- the file format ---- */

typedef struct file_head {
    char magic[8];
    uint32_t version, kind;
    uint64_t key_hash, n, m, key_len, payload_len, checksum;
} file_head;

static void key_path(const study_cache *c, const char *key, const char *name, char *buf, size_t n)
{
    unsigned long long h = study_fnv1a(STUDY_FNV_OFFSET, key, strlen(key));
    snprintf(buf, n, "%s/%016llx/%s", c->dir, h, name);
}

static int key_dir(const study_cache *c, const char *key, fh_error *err)
{
    char p[8300];
    key_path(c, key, "", p, sizeof p);
    return fh_mkdir_p(p, err) ? FH_EXIT_FAILED : 0;
}

/* Writes head + key + the parts (pointer, bytes) atomically. */
static int write_blob(const study_cache *c, const char *key, const char *name, int kind, uint64_t n, uint64_t m,
                      const void *const *part, const size_t *len, int nparts, fh_error *err)
{
    char path[8300];
    if (key_dir(c, key, err)) return FH_EXIT_FAILED;
    key_path(c, key, name, path, sizeof path);
    file_head h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, MAGIC, 8);
    h.version = VERSION; h.kind = (uint32_t)kind; h.n = n; h.m = m;
    h.key_len = strlen(key);
    h.key_hash = study_fnv1a(STUDY_FNV_OFFSET, key, strlen(key));
    uint64_t sum = study_fnv1a(STUDY_FNV_OFFSET, key, strlen(key));
    for (int i = 0; i < nparts; i++) { h.payload_len += len[i]; sum = study_fnv1a(sum, part[i], len[i]); }
    h.checksum = sum;
    fh_outfile o;
    if (fh_outfile_open(&o, path, err)) return FH_EXIT_FAILED;
    int bad = fwrite(&h, sizeof h, 1, o.f) != 1 || fwrite(key, 1, strlen(key), o.f) != strlen(key);
    for (int i = 0; i < nparts && !bad; i++) bad = len[i] && fwrite(part[i], 1, len[i], o.f) != len[i];
    if (bad) { fh_outfile_abort(&o); return fh_fail(err, FH_EXIT_FAILED, "%s: write error", path); }
    return fh_outfile_commit(&o, err);
}

static void reject(study_cache *c, const char *path, const char *why)
{
    c->st.rejected++;
    snprintf(c->st.reject_msg, sizeof c->st.reject_msg, "%.300s: %.200s", path, why);
}

/* Reads and checks a blob; 0 with *payload (malloc'd) and h, or 1 when absent or refused
 * (refusals counted). */
static int read_blob(study_cache *c, const char *key, const char *name, int kind, file_head *h, unsigned char **payload)
{
    char path[8300];
    key_path(c, key, name, path, sizeof path);
    *payload = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return 1;
    char *kbuf = NULL;
    const char *why = NULL;
    if (fread(h, sizeof *h, 1, f) != 1) why = "truncated header";
    else if (memcmp(h->magic, MAGIC, 8)) why = "not a fehybrid FE cache file (magic)";
    else if (h->version != VERSION) why = "another format version";
    else if (h->kind != (uint32_t)kind) why = "another kind of file";
    else if (h->key_len != strlen(key) || h->payload_len > ((uint64_t)1 << 36)) why = "stale: another key";
    if (!why) {
        kbuf = malloc(h->key_len + 1);
        *payload = malloc(h->payload_len + 1);
        if (!kbuf || !*payload) why = "out of memory";
        else if (fread(kbuf, 1, h->key_len, f) != h->key_len) why = "truncated";
        else if (memcmp(kbuf, key, h->key_len)) why = "stale: another key";
        else if (fread(*payload, 1, h->payload_len, f) != h->payload_len) why = "truncated";
        else if (fgetc(f) != EOF) why = "longer than its header says";
        else {
            uint64_t sum = study_fnv1a(study_fnv1a(STUDY_FNV_OFFSET, key, strlen(key)), *payload, h->payload_len);
            if (sum != h->checksum) why = "corrupt (checksum mismatch)";
        }
    }
    fclose(f);
    free(kbuf);
    if (why) { reject(c, path, why); free(*payload); *payload = NULL; return 1; }
    return 0;
}

/* ---- the reduction ---- */

/* The reduce's options as fem_reduce would have had them (the girder.h settings). */
static void reduce_opts(const fh_case *cs, int quiet, double zeta, fem_reduce_opts *ro)
{
    ro->nset = pipeline_attach_name(cs); ro->dir = 3; ro->zeta = zeta; ro->nev = PIPELINE_REDUCE_NEV;
    ro->nev_more = PIPELINE_REDUCE_NEV_MORE; ro->quiet = quiet;
}

/* The kept system moved into sh when it was made under key (the counters start again); or,
 * with r NULL, when its LL^T is the bare K's in AMD's own order (no attachment's rows last)
 * and bare names its mesh and ordering: then without what belongs to the earlier case's
 * attachment (the free static vectors, the bordered solves for its rows, the reduction). */
static int lend_system(study_cache *c, const char *key, pipeline_shared_system *sh, fem_reduce_result *r)
{
    if (!sh || !c->sys.Kfac) return 0;
    if (r ? strcmp(key, c->sys_key) : c->sys.factor_last || strcmp(key, c->sys_bare)) return 0;
    int want = sh->want_free_static;
    double g = sh->g;
    pipeline_shared_release(sh);
    *sh = c->sys;
    sh->want_free_static = want; sh->g = g;
    sh->assemblies = sh->extensions = sh->bordered = sh->bordered_tail = 0;
    sh->bordered_s = 0;
    sh->keep = 1;
    memset(&c->sys, 0, sizeof c->sys);
    if (r) *r = c->sys_red;
    else pipeline_shared_forget_attachment(sh);
    c->sys_key[0] = c->sys_bare[0] = 0;
    c->st.system_kept = 1;
    return 1;
}

int study_cache_reduce(study_cache *c, const fh_case *cs, int quiet, study_reduce_fn compute, void *ctx,
                       pipeline_shared_system *sh, fem_reduce_opts *ro, fem_reduce_result *r, fh_error *err)
{
    if (!study_cache_between_cases(c)) return compute(ctx, ro, r, err);
    unsigned long long mh = 0;
    int rc = cs->structure.mesh[0] ? mesh_of(c, cs, &mh, err) : 0;
    if (rc) return rc;
    const lumped_params *p = &cs->hoist;
    double zeta = p->b1 / (2.0 * sqrt(p->c1 * p->m1));
    char key[8192], abuf[400], skey[8300];
    snprintf(key, sizeof key, "what=reduce\nmesh=%016llx\nattach=%s\ndir=3\nzeta=%.17g\nnev=%d\nnev_more=%d\n", mh,
             attach_of(cs, abuf, sizeof abuf), zeta, PIPELINE_REDUCE_NEV, PIPELINE_REDUCE_NEV_MORE);
    /* the system's key: the reduce's, and the free static vectors it solved */
    snprintf(skey, sizeof skey, "%sfree_static=%d\ng=%.17g\nordering=%d\n", key, sh ? sh->want_free_static : -1,
             sh ? sh->g : 0, cs->structure.ordering);
    snprintf(c->cur_bare, sizeof c->cur_bare, "mesh=%016llx\nordering=%d\n", mh, cs->structure.ordering);
    if (lend_system(c, skey, sh, r)) {
        reduce_opts(cs, quiet, zeta, ro);
        c->st.reduce_hit = 1;
        snprintf(c->cur_key, sizeof c->cur_key, "%s", skey);
        c->cur_red = *r;
        return 0;
    }
    lend_system(c, c->cur_bare, sh, NULL);   /* the reduce below runs on it (girder.c) */
    file_head h;
    unsigned char *pl;
    /* with the study's sharing the reduce is made here, on the case's own shared system: the
       models built on it are then what a plain study of the case computes, bit for bit */
    if (!sh && !read_blob(c, key, "reduce.bin", KIND_REDUCE, &h, &pl)) {
        if (h.payload_len == sizeof *r) {
            memcpy(r, pl, sizeof *r);
            free(pl);
            reduce_opts(cs, quiet, zeta, ro);
            c->st.reduce_hit = 1;
            return 0;
        }
        free(pl);
        char path[8300];
        key_path(c, key, "reduce.bin", path, sizeof path);
        reject(c, path, "stale: another size");
    }
    if (sh) sh->keep = 1;   /* made for this case and the next ones */
    rc = compute(ctx, ro, r, err);
    if (rc) return rc;
    snprintf(c->cur_key, sizeof c->cur_key, "%s", skey);
    c->cur_red = *r;
    if (sh) return 0;
    const void *part[1] = { r };
    size_t len[1] = { sizeof *r };
    return write_blob(c, key, "reduce.bin", KIND_REDUCE, 1, 0, part, len, 1, err);
}

void study_cache_keep_system(study_cache *c, pipeline_shared_system *sh)
{
    if (!c || !sh || !study_cache_between_cases(c) || !c->cur_key[0] || !sh->Kfac) return;
    pipeline_shared_release(&c->sys);
    c->sys = *sh;
    c->sys.keep = 0;
    memset(sh, 0, sizeof *sh);
    snprintf(c->sys_key, sizeof c->sys_key, "%s", c->cur_key);
    snprintf(c->sys_bare, sizeof c->sys_bare, "%s", c->cur_bare);
    c->sys_red = c->cur_red;
    c->cur_key[0] = 0;
}

/* ---- the free structure's static vectors ---- */

int study_cache_free_static(study_cache *c, const fh_case *cs, int n6, study_static_fn compute, void *ctx,
                            const double **u_grav, const double **unit, fh_error *err)
{
    unsigned long long mh;
    int rc = mesh_of(c, cs, &mh, err);
    if (rc) return rc;
    char key[8192], abuf[400];
    snprintf(key, sizeof key, "what=free_static\nmesh=%016llx\nattach=%s\ng=%.17g\nlumped_mass=%d\nn6=%d\n", mh,
             attach_of(cs, abuf, sizeof abuf), cs->hoist.g, cs->transient.lumped_mass, n6);
    if (!strcmp(key, c->fs_key) && c->fs_n6 == n6) {
        *u_grav = c->fs_u; *unit = c->fs_unit;
        c->st.static_hit = 1;
        return 0;
    }
    free(c->fs_u); free(c->fs_unit);
    c->fs_key[0] = 0;
    size_t bytes = sizeof(double) * (size_t)n6;
    c->fs_u = malloc(bytes + 8); c->fs_unit = malloc(bytes + 8);
    if (!c->fs_u || !c->fs_unit) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    c->fs_n6 = n6;
    file_head h;
    unsigned char *pl;
    int have = 0;
    if (!read_blob(c, key, "free_static.bin", KIND_STATIC, &h, &pl)) {
        if (h.payload_len == 2 * bytes && h.n == (uint64_t)n6) {
            memcpy(c->fs_u, pl, bytes); memcpy(c->fs_unit, pl + bytes, bytes);
            have = 1;
            c->st.static_hit = 1;
        }
        free(pl);
    }
    if (!have) {
        rc = compute(ctx, c->fs_u, c->fs_unit, err);
        if (rc) return rc;
        const void *part[2] = { c->fs_u, c->fs_unit };
        size_t len[2] = { bytes, bytes };
        rc = write_blob(c, key, "free_static.bin", KIND_STATIC, (uint64_t)n6, 2, part, len, 2, err);
        if (rc) return rc;
    }
    snprintf(c->fs_key, sizeof c->fs_key, "%s", key);
    *u_grav = c->fs_u; *unit = c->fs_unit;
    return 0;
}

/* ---- the transient's modes ---- */

static int load_modes(study_cache *c, const char *key, fem_modes **out)
{
    *out = NULL;
    file_head h;
    unsigned char *pl;
    if (read_blob(c, key, "modes.bin", KIND_MODES, &h, &pl)) return 1;
    uint64_t n = h.n, m = h.m;
    uint64_t want = sizeof(double) * (3 * m + 2 + n * m) + sizeof(int) * 1;
    char path[8300];
    key_path(c, key, "modes.bin", path, sizeof path);
    if (n == 0 || m == 0 || n > (1u << 30) || m > 100000 || h.payload_len != want) {
        free(pl);
        reject(c, path, "stale: sizes do not match");
        return 1;
    }
    fem_modes *md = calloc(1, sizeof *md);
    double *o2 = malloc(sizeof(double) * m), *fr = malloc(sizeof(double) * m), *res = malloc(sizeof(double) * m);
    double *phi = malloc(sizeof(double) * n * m);
    if (!md || !o2 || !fr || !res || !phi) { free(md); free(o2); free(fr); free(res); free(phi); free(pl); return 1; }
    const unsigned char *q = pl;
    memcpy(o2, q, sizeof(double) * m); q += sizeof(double) * m;
    memcpy(fr, q, sizeof(double) * m); q += sizeof(double) * m;
    memcpy(res, q, sizeof(double) * m); q += sizeof(double) * m;
    memcpy(&md->max_orth_err, q, sizeof(double)); q += sizeof(double);
    memcpy(&md->sturm_shift, q, sizeof(double)); q += sizeof(double);
    memcpy(&md->sturm_count, q, sizeof(int)); q += sizeof(int);
    memcpy(phi, q, sizeof(double) * n * m);
    free(pl);
    md->n = (int)n; md->nev = (int)m;
    md->omega2 = o2; md->freq_hz = fr; md->residual = res; md->phi = phi;
    *out = md;
    return 0;
}

static int save_modes(const study_cache *c, const char *key, const fem_modes *md, fh_error *err)
{
    size_t m = (size_t)md->nev, n = (size_t)md->n;
    const void *part[7] = { md->omega2, md->freq_hz, md->residual, &md->max_orth_err, &md->sturm_shift,
                            &md->sturm_count, md->phi };
    size_t len[7] = { 8 * m, 8 * m, 8 * m, 8, 8, sizeof(int), 8 * n * m };
    return write_blob(c, key, "modes.bin", KIND_MODES, n, m, part, len, 7, err);
}

static int transient_key(study_cache *c, const fh_case *cs, int drive, int shared, char *key, size_t n,
                         fh_error *err)
{
    unsigned long long mh;
    int rc = mesh_of(c, cs, &mh, err);
    if (rc) return rc;
    char abuf[400];
    /* the system extended from the shared bare one numbers its equations its own way */
    int k = snprintf(key, n, "what=transient_modes\nmesh=%016llx\nattach=%s\nnmodes=%d\nlumped_mass=%d\nsystem=%s\n",
                     mh, attach_of(cs, abuf, sizeof abuf), cs->transient.nmodes, cs->transient.lumped_mass,
                     shared ? "extended from the bare one" : "own");
    if (drive == FH_TR_DRIVE_DISPLACEMENT) snprintf(key + k, n - (size_t)k, "structure=bare, trolley prescribed in z\n");
    else if (pipeline_coupled_travel_on(cs, drive)) snprintf(key + k, n - (size_t)k, "structure=bare, drum riding\n");
    else snprintf(key + k, n - (size_t)k, "structure=with drum\nm3=%.17g\nc3=%.17g\n", cs->hoist.m3, cs->hoist.c3);
    return 0;
}

int study_cache_transient(study_cache *c, const fh_case *cs, int drive, int method, int shared,
                          fem_transient_reuse **reuse, fh_error *err)
{
    *reuse = NULL;
    if (method != 1 || !study_cache_between_cases(c)) return 0;
    char key[8192];
    int rc = transient_key(c, cs, drive, shared, key, sizeof key, err);
    if (rc) return rc;
    if (!strcmp(key, c->tr_key) && c->tr.modes) {
        c->st.modes_in_memory = 1;
        fem_transient_reuse_modes_only(&c->tr, shared);
        *reuse = &c->tr;
        return 0;
    }
    fem_transient_reuse_release(&c->tr);     /* another configuration: free the last one's */
    fem_transient_reuse_modes_only(&c->tr, shared);
    snprintf(c->tr_key, sizeof c->tr_key, "%s", key);
    if (key_dir(c, key, err)) return FH_EXIT_FAILED;
    char lp[8300];
    key_path(c, key, "lock", lp, sizeof lp);
    c->lock_fd = open(lp, O_RDWR | O_CREAT, 0644);
    if (c->lock_fd >= 0 && flock(c->lock_fd, LOCK_EX) != 0) { close(c->lock_fd); c->lock_fd = -1; }
    if (!load_modes(c, key, &c->tr.modes)) {
        c->st.modes_from_disk = 1;
        unlock(c);
    }
    *reuse = &c->tr;
    return 0;
}

int study_cache_transient_done(study_cache *c, int run_ok, fh_error *err)
{
    int rc = 0;
    c->st.factor_reused = c->tr.factor_reused;
    if (c->tr.modes_computed) {
        c->st.modes_computed = 1;
        c->st.modes_from_disk = c->st.modes_in_memory = 0;
        if (run_ok) rc = save_modes(c, c->tr_key, c->tr.modes, err);
        c->tr.modes_computed = 0;
    }
    if (!run_ok) { fem_transient_reuse_release(&c->tr); c->tr_key[0] = 0; }
    unlock(c);
    return rc;
}
