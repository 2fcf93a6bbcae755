/* The factorisation options' defaults and the memory check before a numeric factorisation (see
 * fem_factor_fit.h and fem_solver.h). */
#include "fem/solvers/fem_factor_fit.h"
#include "fem/solvers/fem_solver.h"
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const fem_factor_options defaults = FEM_FACTOR_DEFAULTS;

const fem_factor_options *fem_factor_options_or_default(const fem_factor_options *o) { return o ? o : &defaults; }

static const char *const order_names[] = { "amd", "metis", "nesdis", "best" };

int fem_ordering_parse(const char *s, fem_ordering *o)
{
    for (int k = 0; k < 4; k++)
        if (s && !strcmp(s, order_names[k])) { *o = (fem_ordering)k; return 0; }
    return -1;
}

const char *fem_ordering_name(fem_ordering o)
{
    return (unsigned)o < 4 ? order_names[o] : "?";
}

/* "12345", "512M", "6G", "1.5g": bytes, or 0 for an unreadable value. */
static double parse_bytes(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || !(v > 0)) return 0;
    while (isspace((unsigned char)*end)) end++;
    switch (toupper((unsigned char)*end)) {
    case 'K': v *= 1024.0; end++; break;
    case 'M': v *= 1024.0 * 1024.0; end++; break;
    case 'G': v *= 1024.0 * 1024.0 * 1024.0; end++; break;
    case 'T': v *= 1024.0 * 1024.0 * 1024.0 * 1024.0; end++; break;
    default: break;
    }
    if (toupper((unsigned char)*end) == 'B') end++;
    return *end ? 0 : v;
}

static double meminfo_available(void)
{
    FILE *f = fopen("/proc/meminfo", "r");
    if (!f) return 0;
    char line[256];
    double kb = 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "MemAvailable: %lf kB", &kb) == 1) break;
    fclose(f);
    return kb * 1024.0;
}

double fem_mem_available(double given, const char **source)
{
    const char *dummy;
    if (!source) source = &dummy;
    if (given > 0) { *source = "the options"; return given; }
    const char *e = getenv("FEHYBRID_MEM_AVAILABLE");
    double v = e && *e ? parse_bytes(e) : 0;
    if (v > 0) { *source = "FEHYBRID_MEM_AVAILABLE"; return v; }
    *source = "MemAvailable in /proc/meminfo";
    return meminfo_available();
}

const char *fem_bytes_text(double b, char *buf, size_t n)
{
    if (b < 1024.0 * 1024.0) snprintf(buf, n, "%.0f KiB", b / 1024.0);
    else if (b < 1024.0 * 1024.0 * 1024.0) snprintf(buf, n, "%.0f MiB", b / (1024.0 * 1024.0));
    else snprintf(buf, n, "%.2f GiB", b / (1024.0 * 1024.0 * 1024.0));
    return buf;
}

double fem_fit_total(const fem_fit_sizes *sz, double *avail, const char **source, int *fits)
{
    const char *src;
    double a = fem_mem_available(sz->budget, &src);
    int budget = strcmp(src, "MemAvailable in /proc/meminfo") != 0;
    double total = sz->need + sz->later + (budget ? sz->held : 0.0);
    if (avail) *avail = a;
    if (source) *source = src;
    if (fits) *fits = !(a > 0) || total <= a;
    return total;
}

int fem_factor_fit_check(const fem_fit_sizes *sz, fh_error *err)
{
    double avail;
    const char *src;
    int fits;
    double total = fem_fit_total(sz, &avail, &src, &fits);
    if (fits) return 0;
    char per[96] = "", need[32], have[32], rest[32];
    if (sz->ranks > 1) snprintf(per, sizeof per, " (the largest share of %d MPI ranks)", sz->ranks);
    return fh_fail(err, FH_EXIT_FAILED,
                   "the model will not fit in memory: %d equations, nnz(K) = %.0f; the %s analysis "
                   "(%s ordering) predicts nnz(L) = %.4g entries and %.4g GFLOP; the numeric "
                   "factorisation needs about %s%s, %s available (%s), and beside it the matrices "
                   "and the Lanczos basis %s. Use a coarser mesh, a machine with more memory, "
                   "another --ordering, the out-of-core factorisation (--ooc, docs/ooc.md), or the "
                   "MPI build across several machines (docs/mpi.md)",
                   sz->n, sz->nnz_a, sz->solver, sz->ordering, sz->nnz_l, sz->flops / 1e9,
                   fem_bytes_text(sz->need, need, sizeof need), per, fem_bytes_text(avail, have, sizeof have), src,
                   fem_bytes_text(total - sz->need, rest, sizeof rest));
}
