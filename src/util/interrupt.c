/* The interruption handler (interrupt.h). Only async-signal-safe calls run in the handler:
 * unlink, write, fork/execve/waitpid (to remove a folder with rm -rf, as nftw is not
 * signal-safe), signal and raise. The table of paths is filled outside the handler and
 * each slot's flag is written last, so the handler never reads a half-copied path. */
#include "util/interrupt.h"
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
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

static void remove_tree(const char *dir)
{
    pid_t pid = fork();
    if (pid == 0) {
        char *const argv[] = { "rm", "-rf", "--", (char *)dir, NULL };
        char *const envp[] = { NULL };
        execve("/bin/rm", argv, envp);
        _exit(127);
    }
    if (pid > 0) { int st; waitpid(pid, &st, 0); }
}

static void on_signal(int sig)
{
    for (int i = 0; i < MAX_CLEANUP; i++) {
        if (!cleanup[i].used) continue;
        if (cleanup[i].is_dir) remove_tree(cleanup[i].path);
        else unlink(cleanup[i].path);
    }
    const char *name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    say("\nfehybrid: interrupted by ");
    say(name);
    if (stage_now) { say(" during the "); say(stage_now); say(" stage"); }
    say("; the files being written were removed, the output folder holds only whole files\n");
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
