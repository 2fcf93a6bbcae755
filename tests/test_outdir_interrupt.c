/* The output folder is filled at once and an interrupted run leaves it whole
 * (util/outdir.h, util/interrupt.h). A child process plays a run: it writes new files
 * into the work folder and is stopped by SIGTERM, by SIGKILL, or lets the commit happen.
 * Checked from outside (the parent): the previous run's files are untouched until the
 * commit, then replaced whole; nothing half-written or temporary is ever in the output
 * folder; the handler removes the work folder and reports the stage; a work folder left by
 * SIGKILL is removed by the next run; a user's own file in the folder survives. */
#include "testlib.h"
#include "util/fh_error.h"
#include "util/interrupt.h"
#include "util/outdir.h"
#include "util/outfile.h"
#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char root[512], out[600];

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) { fputs(text, f); fclose(f); }
}

static int file_is(const char *path, const char *text)
{
    char buf[256] = "";
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return !strcmp(buf, text);
}

/* entries of root whose name starts with "." (work folders) */
static int hidden_entries(void)
{
    DIR *d = opendir(root);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    if (d) closedir(d);
    return n;
}

/* entries of out that are not the run's files or the user's note */
static int foreign_entries(void)
{
    DIR *d = opendir(out);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d))) {
        const char *s = e->d_name;
        if (strcmp(s, ".") && strcmp(s, "..") && strcmp(s, "summary.json") && strcmp(s, "a.csv")
            && strcmp(s, "sub") && strcmp(s, "notes.txt")) n++;
    }
    if (d) closedir(d);
    return n;
}

/* the child: a run that writes a.csv, sub/b.csv and summary.json through fh_outfile into
 * the work folder, then (mode 0) commits, (1) is sent SIGTERM before the commit while a
 * temporary is open, (2) is killed by SIGKILL at the same point */
static void child_run(int mode)
{
    fh_interrupt_install();
    fh_stage_set("transient");
    fh_outdir od;
    fh_error err = { 0, "" };
    if (fh_outdir_begin(&od, out, &err)) _exit(3);
    char p[5000];
    fh_outfile o;
    snprintf(p, sizeof p, "%s/a.csv", od.work);
    if (fh_outfile_open(&o, p, &err)) _exit(3);
    fputs("new a\n", o.f);
    if (fh_outfile_commit(&o, &err)) _exit(3);
    snprintf(p, sizeof p, "%s/sub", od.work);
    if (fh_mkdir_p(p, &err)) _exit(3);
    snprintf(p, sizeof p, "%s/sub/b.csv", od.work);
    if (fh_outfile_open(&o, p, &err)) _exit(3);
    fputs("new b\n", o.f);
    if (fh_outfile_commit(&o, &err)) _exit(3);
    snprintf(p, sizeof p, "%s/summary.json", od.work);
    if (fh_outfile_open(&o, p, &err)) _exit(3);
    fputs("{\"run\": \"ne", o.f);           /* half-written when the signal comes */
    fflush(o.f);
    if (mode == 1) raise(SIGTERM);
    if (mode == 2) raise(SIGKILL);
    fputs("w\"}\n", o.f);
    if (fh_outfile_commit(&o, &err) || fh_outdir_commit(&od, &err)) _exit(3);
    _exit(0);
}

static int run_child(int mode, int *sig)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        if (mode == 1 && !freopen("/dev/null", "w", stderr)) _exit(3);   /* the handler's message */
        child_run(mode);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    *sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void previous_run(void)
{
    char p[700];
    mkdir(out, 0755);
    snprintf(p, sizeof p, "%s/sub", out);
    mkdir(p, 0755);
    snprintf(p, sizeof p, "%s/a.csv", out); write_file(p, "old a\n");
    snprintf(p, sizeof p, "%s/sub/b.csv", out); write_file(p, "old b\n");
    snprintf(p, sizeof p, "%s/summary.json", out); write_file(p, "{\"run\": \"old\"}\n");
    snprintf(p, sizeof p, "%s/notes.txt", out); write_file(p, "the user's own\n");
}

static int outputs_are(const char *which)
{
    char p[700], want[64];
    snprintf(p, sizeof p, "%s/a.csv", out); snprintf(want, sizeof want, "%s a\n", which);
    int ok = file_is(p, want);
    snprintf(p, sizeof p, "%s/sub/b.csv", out); snprintf(want, sizeof want, "%s b\n", which);
    ok = ok && file_is(p, want);
    snprintf(p, sizeof p, "%s/summary.json", out); snprintf(want, sizeof want, "{\"run\": \"%s\"}\n", which);
    return ok && file_is(p, want);
}

int main(void)
{
    test_plan(11);
    snprintf(root, sizeof root, "tests/out/outdir_interrupt_%ld", (long)getpid());
    fh_error err = { 0, "" };
    fh_mkdir_p(root, &err);
    snprintf(out, sizeof out, "%s/run", root);
    char note[700];
    snprintf(note, sizeof note, "%s/notes.txt", out);
    int sig;

    previous_run();
    int rc = run_child(1, &sig);
    test_check(sig == SIGTERM, "sigterm_ends_with_the_signal", "exit %d, signal %d", rc, sig);
    test_check(outputs_are("old"), "sigterm_leaves_previous_outputs_whole", NULL);
    test_check(foreign_entries() == 0, "sigterm_leaves_no_temporary_in_the_folder", "%d foreign", foreign_entries());
    test_check(hidden_entries() == 0, "sigterm_removes_the_work_folder", "%d left", hidden_entries());

    rc = run_child(2, &sig);
    test_check(sig == SIGKILL && outputs_are("old") && foreign_entries() == 0, "sigkill_leaves_previous_outputs_whole",
               "signal %d", sig);
    test_check(hidden_entries() == 1, "sigkill_leaves_only_a_hidden_work_folder_beside", "%d", hidden_entries());

    rc = run_child(0, &sig);
    test_check(rc == 0 && outputs_are("new"), "commit_replaces_every_file_whole", "exit %d", rc);
    test_check(hidden_entries() == 0, "next_run_removes_the_killed_runs_work_folder", "%d left", hidden_entries());
    test_check(file_is(note, "the user's own\n"), "users_own_file_survives", NULL);
    test_check(foreign_entries() == 0, "no_temporary_after_commit", NULL);

    /* a run into a folder that did not exist */
    snprintf(out, sizeof out, "%s/fresh/deep", root);
    rc = run_child(0, &sig);
    test_check(rc == 0 && outputs_are("new"), "commit_creates_a_new_folder", "exit %d", rc);
    return test_summary();
}
