/* The interruption handler (interrupt.h). Only async-signal-safe calls run in the handler:
 * unlink, write, open/openat, the getdents64 system call, unlinkat, close, signal and raise.
 * A folder is removed by walking it with getdents64 (opendir/nftw allocate, so are not
 * signal-safe). It used to be removed by fork + execve("rm -rf"), but glibc's fork runs
 * the atfork handlers, and OpenBLAS' (blas_thread_shutdown_) deadlocks when the signal lands
 * inside a BLAS call: SIGTERM during a factorisation then hung the process for good
 * (tests/test_ooc_modes.sh met it). The table of paths is filled outside the handler and
 * each slot's flag is written last, so the handler never reads a half-copied path. */
#define _DEFAULT_SOURCE   /* syscall */
#include "util/interrupt.h"
#include <fcntl.h>
#include <stdint.h>
#include <sys/syscall.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define MAX_CLEANUP 64

static struct { char path[4700]; int is_dir; volatile sig_atomic_t used; } cleanup[MAX_CLEANUP];
static const char *volatile stage_now;

void fh_stage_set(const char *stage) { stage_now = stage; }

int fh_cleanup_add(const char *path, int is_dir)
{
    for (int i = 0; i < MAX_CLEANUP; i++) {
        if (cleanup[i].used) continue;
        snprintf(cleanup[i].path, sizeof cleanup[i].path, "%s", path);
        cleanup[i].is_dir = is_dir;
        cleanup[i].used = 1;
        return i;
    }
    return -1;
}

void fh_cleanup_forget(int slot)
{
    if (slot >= 0 && slot < MAX_CLEANUP) cleanup[slot].used = 0;
}

static void say(const char *s) { ssize_t r = write(2, s, strlen(s)); (void)r; }

/* What getdents64 fills (the kernel's struct linux_dirent64). */
struct dirent64_raw { uint64_t ino; int64_t off; unsigned short reclen; unsigned char type; char name[]; };

/* Removes name (relative to the folder open as parent) and, for a folder, all below it
 * (at most 16 levels; symbolic links are removed, not followed). Entries are read again
 * from the start after each pass, as removing them while reading may skip some. */
static void remove_at(int parent, const char *name, int depth)
{
    if (unlinkat(parent, name, 0) == 0 || depth > 16) return;
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
    if (fd < 0) return;
    char buf[4096] __attribute__((aligned(8)));
    for (int pass = 0, removed = 1; removed && pass < 8; pass++) {
        removed = 0;
        lseek(fd, 0, SEEK_SET);
        long n;
        while ((n = syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0)
            for (long off = 0; off < n;) {
                const struct dirent64_raw *d = (const struct dirent64_raw *)(buf + off);
                off += d->reclen;
                if (!strcmp(d->name, ".") || !strcmp(d->name, "..")) continue;
                remove_at(fd, d->name, depth + 1);
                removed = 1;
            }
    }
    close(fd);
    unlinkat(parent, name, AT_REMOVEDIR);
}

static void remove_tree(const char *dir) { remove_at(AT_FDCWD, dir, 0); }

static void on_signal(int sig)
{
    static volatile sig_atomic_t busy;
    if (busy) return;         /* another thread is already cleaning up; it ends the process */
    busy = 1;
    for (int i = 0; i < MAX_CLEANUP; i++) {
        if (!cleanup[i].used) continue;
        if (cleanup[i].is_dir) remove_tree(cleanup[i].path);
        else unlink(cleanup[i].path);
    }
    const char *name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    say("\nfehybrid: interrupted by ");
    say(name);
    if (stage_now) { say(" during the "); say(stage_now); say(" stage"); }
    say("; the files it was writing and its work folder were removed: every file in the output folder is whole (for run and transient: as the previous run left it)\n");
    signal(sig, SIG_DFL);
    raise(sig);
}

void fh_interrupt_install(void)
{
    static int done;
    if (done) return;
    done = 1;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sigaddset(&sa.sa_mask, SIGHUP);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}
