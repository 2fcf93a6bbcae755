/* Minimal test helpers: a program calls test_plan(n) first, then every check prints one
 * "PASS: name", "FAIL: name" or "SKIP: name (why)" line, which tests/run.sh counts against
 * the plan. A test program returns test_summary() from main. */
#ifndef FEHYBRID_TESTLIB_H
#define FEHYBRID_TESTLIB_H
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int test_failures_ __attribute__((unused));
static int test_planned_ __attribute__((unused)) = -1;  /* -1: no plan declared */
static int test_run_ __attribute__((unused));          /* PASS, FAIL and SKIP lines printed */

static inline void test_check(int ok, const char *name, const char *fmt, ...)
{
    va_list ap;
    printf("%s: %s", ok ? "PASS" : "FAIL", name);
    if (fmt && fmt[0]) {
        printf(" (");
        va_start(ap, fmt);
        vprintf(fmt, ap);
        va_end(ap);
        printf(")");
    }
    printf("\n");
    fflush(stdout);
    test_run_++;
    if (!ok) test_failures_++;
}

/* |got - want| <= rtol * |want| (or <= rtol when want is 0). */
static inline void test_close(const char *name, double got, double want, double rtol)
{
    double err = fabs(got - want), scale = fabs(want) > 0 ? fabs(want) : 1.0;
    test_check(isfinite(got) && err <= rtol * scale, name, "got %.10g, want %.10g, rel err %.3g, tol %.3g",
               got, want, err / scale, rtol);
}

/* A test program declares at its start how many checks it will run ("PLAN: n"); the
 * runner counts a program that prints fewer (or more) PASS/FAIL/SKIP lines as failed, so a
 * check cannot vanish behind an early return. */
static inline void test_plan(int n)
{
    test_planned_ = n;
    printf("PLAN: %d\n", n);
    fflush(stdout);
}

/* A check that cannot run here (a missing optional tool): counted and shown as skipped. */
static inline void test_skip(const char *name, const char *why)
{
    printf("SKIP: %s (%s)\n", name, why);
    fflush(stdout);
    test_run_++;
}

/* Non-zero when a check failed or the plan was not kept (the runner says so too; this
 * makes a program run by hand tell the same). */
static inline int test_summary(void)
{
    if (test_planned_ >= 0 && test_run_ != test_planned_) {
        printf("plan not kept: %d checks planned, %d run\n", test_planned_, test_run_);
        return 1;
    }
    return test_failures_ ? 1 : 0;
}
#endif
