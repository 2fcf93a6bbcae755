/* See sig_resample.h. */
#include "signal/sig_resample.h"
#include "signal/sig_filter.h"
#include "util/fh_math.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Kaiser window parameter of the interpolation kernel: beta = 9 puts the kernel's
 * passband ripple near 1e-4 and its transition band within the top ~12 % below Nyquist
 * for SIG_SINC_HALF = 32 (measured in tests/test_sig_resample.c). */
#define SINC_BETA 9.0

/* Modified Bessel function I0 by its power series (converges fast for x <= 20). */
static double bessel_i0(double x)
{
    double sum = 1, term = 1, q = x * x / 4;
    for (int k = 1; k < 60 && term > 1e-17 * sum; k++) {
        term *= q / ((double)k * k);
        sum += term;
    }
    return sum;
}

/* The Kaiser window tabulated on |r| = |d| / SIG_SINC_HALF in [0, 1] (WIN_N + 1 points,
 * linear interpolation between them: an error below 1e-8 of the window's peak), so that a
 * tap costs no Bessel series. */
#define WIN_N 8192
typedef struct { double w[WIN_N + 2]; } win_table;

static void win_table_init(win_table *t)
{
    double i0b = bessel_i0(SINC_BETA);
    for (int i = 0; i <= WIN_N; i++) {
        double r = (double)i / WIN_N;
        t->w[i] = bessel_i0(SINC_BETA * sqrt(1 - r * r)) / i0b;
    }
    t->w[WIN_N + 1] = 0;
}

static double win_at(const win_table *t, double d)
{
    double r = fabs(d) / SIG_SINC_HALF * WIN_N;
    if (r >= WIN_N) return 0;
    int i = (int)r;
    double f = r - i;
    return t->w[i] * (1 - f) + t->w[i + 1] * f;
}

/* Value of the detrended record r (n samples) at fractional position u. Samples outside
 * the record count as 0 (the trend is out, so the record ends at 0 both sides).
 * sinc(u - k) = sin(pi frac) (-1)^(k0 - k) / (pi (u - k)), frac = u - k0. */
static double interp_one(const double *r, int n, double u, const win_table *t)
{
    int k0 = (int)floor(u);
    double frac = u - k0;
    if (frac < 1e-12) return r[k0];          /* on a sample: the sample itself */
    double s = sin(FH_PI * frac) / FH_PI, sum = 0;
    for (int k = k0 - SIG_SINC_HALF + 1; k <= k0 + SIG_SINC_HALF; k++) {
        if (k < 0 || k >= n) continue;
        double d = u - k, sg = ((k0 - k) & 1) ? -1 : 1;
        sum += r[k] * sg * s / d * win_at(t, d);
    }
    return sum;
}

int sig_interp(const double *x, int n, const double *pos, int m, double *y, fh_error *err)
{
    if (n < 2 || m < 0) return fh_fail(err, FH_EXIT_BADINPUT, "interpolation: need at least 2 samples");
    for (int j = 0; j < m; j++)
        if (!(pos[j] >= 0 && pos[j] <= n - 1))
            return fh_fail(err, FH_EXIT_BADINPUT, "interpolation: position %g outside the record's 0..%d", pos[j], n - 1);
    double *r = malloc(sizeof(double) * (size_t)n);
    if (!r) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    /* the straight line through the end points goes out and comes back after */
    double a = x[0], b = (x[n - 1] - x[0]) / (n - 1);
    for (int i = 0; i < n; i++) r[i] = x[i] - (a + b * i);
    win_table *t = malloc(sizeof *t);
    if (!t) { free(r); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    win_table_init(t);
    for (int j = 0; j < m; j++) {
        double u = pos[j];
        y[j] = (u >= n - 1 ? 0 : interp_one(r, n, u, t)) + a + b * u;
    }
    free(t);
    free(r);
    return 0;
}

double sig_common_dt(double dt_a, double dt_b, double rate_hz)
{
    if (rate_hz > 0) return 1.0 / rate_hz;
    return dt_a > dt_b ? dt_a : dt_b;
}

int sig_resample(const double *x, int n, double dt_in, double dt_out, double **y, int *ny, fh_error *err)
{
    *y = NULL;
    *ny = 0;
    if (n < 2 || !(dt_in > 0) || !(dt_out > 0) || !isfinite(dt_in) || !isfinite(dt_out))
        return fh_fail(err, FH_EXIT_BADINPUT, "resample: need at least 2 samples and positive intervals");
    double span = (n - 1) * dt_in;
    int m = (int)floor(span / dt_out * (1 + 1e-12)) + 1;
    double *out = malloc(sizeof(double) * (size_t)m);
    if (!out) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (fabs(dt_out - dt_in) <= 1e-9 * dt_in) {
        memcpy(out, x, sizeof(double) * (size_t)(m < n ? m : n));
        *y = out;
        *ny = m < n ? m : n;
        return 0;
    }
    const double *src = x;
    double *lp = NULL;
    if (dt_out > dt_in) {   /* anti-aliasing: nothing at or above the new Nyquist */
        double f_ny = 0.5 / dt_out;
        lp = malloc(sizeof(double) * (size_t)n);
        if (!lp) { free(out); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
        if (sig_lowpass(x, n, dt_in, 0.8 * f_ny, f_ny, lp, err)) { free(lp); free(out); return err ? err->code : 1; }
        src = lp;
    }
    double *pos = malloc(sizeof(double) * (size_t)m);
    if (!pos) { free(lp); free(out); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    for (int j = 0; j < m; j++) {
        double u = j * dt_out / dt_in;
        pos[j] = u > n - 1 ? n - 1 : u;
    }
    int rc = sig_interp(src, n, pos, m, out, err);
    free(pos);
    free(lp);
    if (rc) { free(out); return rc; }
    *y = out;
    *ny = m;
    return 0;
}
