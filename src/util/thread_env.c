/* See thread_env.h: why the process restarts itself once with its threading variables set. */
#include "util/thread_env.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MARK "FEHYBRID_THREAD_ENV"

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

/* Adds glibc.malloc.hugetlb=1 to GLIBC_TUNABLES unless a hugetlb tunable is there. */
static int add_tunable(void)
{
    const char *t = getenv("GLIBC_TUNABLES");
    if (t && strstr(t, "glibc.malloc.hugetlb")) return 0;
    char buf[1024];
    int n = t && *t ? snprintf(buf, sizeof buf, "%s:glibc.malloc.hugetlb=1", t)
                    : snprintf(buf, sizeof buf, "glibc.malloc.hugetlb=1");
    if (n <= 0 || (size_t)n >= sizeof buf) return 0;
    return setenv("GLIBC_TUNABLES", buf, 1) == 0;
}

void fh_thread_env_reexec(char **argv)
{
    const char *mark = getenv(MARK);
    if (mark || under_valgrind()) return;          /* done once already, or turned off (=0) */
    int changed = set_default("OMP_WAIT_POLICY", "PASSIVE");
    changed |= set_default("OMP_THREAD_LIMIT", "1");
    changed |= add_tunable();
    setenv(MARK, "1", 1);
    if (!changed) return;
    fflush(NULL);
    execv("/proc/self/exe", argv);
    /* execv failed (no /proc, say): go on with the libraries as they started */
}
