/* See thread_env.h: why the process restarts itself once with its threading variables set. */
#include "util/thread_env.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MARK "FEHYBRID_THREAD_ENV"
#define KEEP_FREED_BYTES "68719476736"    /* 64 GiB: freed memory stays in the process (thread_env.h) */

/* Valgrind runs the program under its own loader: an execv would leave the tool behind. */
static int under_valgrind(void)
{
    const char *p = getenv("LD_PRELOAD");
    return p && strstr(p, "vgpreload") != NULL;
}

/* Sets name=value when name is absent; returns 1 if it set it. */
static int set_default(const char *name, const char *value)
{
    if (getenv(name)) return 0;
    return setenv(name, value, 0) == 0;
}

/* Appends name=value to GLIBC_TUNABLES unless a tunable of that name is there; returns 1
 * if it added it. */
static int add_tunable(const char *name, const char *value)
{
    const char *t = getenv("GLIBC_TUNABLES");
    if (t && strstr(t, name)) return 0;
    char buf[1024];
    int n = t && *t ? snprintf(buf, sizeof buf, "%s:%s=%s", t, name, value)
                    : snprintf(buf, sizeof buf, "%s=%s", name, value);
    if (n <= 0 || (size_t)n >= sizeof buf) return 0;
    return setenv("GLIBC_TUNABLES", buf, 1) == 0;
}

void fh_thread_env_reexec(char **argv)
{
    const char *mark = getenv(MARK);
    if (mark || under_valgrind()) return;          /* done once already, or turned off (=0) */
    int changed = set_default("OMP_WAIT_POLICY", "PASSIVE");
    changed |= set_default("OMP_THREAD_LIMIT", "1");
    changed |= add_tunable("glibc.malloc.hugetlb", "1");
    changed |= add_tunable("glibc.malloc.mmap_max", "0");
    changed |= add_tunable("glibc.malloc.trim_threshold", KEEP_FREED_BYTES);
    setenv(MARK, "1", 1);
    if (!changed) return;
    fflush(NULL);
    execv("/proc/self/exe", argv);
    /* execv failed (no /proc, say): go on with the libraries as they started */
}
