/* See prefault.h: why a block is touched on a helper thread and freed again. */
#include "util/prefault.h"
#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>
#include "util/progress.h"

struct fh_prefault {
    char *block;
    size_t bytes;
    pthread_t thread;
};

enum { PAGE = 4096 };      /* one write a page: every page is faulted in, huge or not */

static void *touch(void *arg)
{
    fh_prefault *p = arg;
    volatile char *b = p->block;
    for (size_t k = 0; k < p->bytes; k += PAGE) b[k] = 0;
    return NULL;
}

/* Whether a block of bytes is worth a thread and safe to hold: 256 MB at least, and at most
 * a quarter of the memory the system has free (a model that large may go out of core,
 * fem_factor_fit.h, and memory touched for a factor not made in memory would only stand
 * idle in the process). */
static int worth_it(size_t bytes)
{
    long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0 && bytes > (size_t)pages * (size_t)page / 4) return 0;
    return bytes >= ((size_t)256 << 20);
}

fh_prefault *fh_prefault_start(size_t bytes)
{
    if (!worth_it(bytes)) return NULL;
    fh_prefault *p = malloc(sizeof *p);
    if (!p) return NULL;
    p->bytes = bytes;
    p->block = malloc(bytes);
    if (!p->block || pthread_create(&p->thread, NULL, touch, p) != 0) {
        free(p->block);
        free(p);
        return NULL;
    }
    return p;
}

double fh_prefault_finish(fh_prefault *p)
{
    if (!p) return 0.0;
    double t0 = fh_now();
    pthread_join(p->thread, NULL);
    double waited = fh_now() - t0;
    free(p->block);
    free(p);
    return waited;
}
