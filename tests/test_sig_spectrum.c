/* The amplitude spectrum against closed forms (signal/sig_spectrum.h):
 * - each window's coherent gain sum(w)/n is its a_0 (periodic windows): rect 1, Hann 1/2,
 *   flat-top 0.21557895 (Matlab's flattopwin coefficients); the windows' own values at
 *   their centre (rect 1, Hann 1, flat-top sum of a_k = 1.000000003);
 * - rect on sines centred on bins: every bin is exact (the sine's amplitude where it is,
 *   the offset at 0 Hz, zero elsewhere), and the peaks are those sines;
 * - a sum of four off-bin sines (amplitudes 1 to 0.1) with white noise (sigma 0.01) plus an
 *   offset and a trend:
 *   with Hann and with flat-top, the four peaks, strongest first, at their frequencies
 *   within a tenth of a bin and their amplitudes within 1 %, with and without padding;
 *   a prominence threshold keeps exactly these four; none keeps the noise's maxima too;
 * - linear detrending removes a ramp exactly. */
#include "testlib.h"
#include "signal/sig_spectrum.h"
#include "util/fh_math.h"
#include <stdlib.h>
#include <string.h>

static double gauss(unsigned long long *st)
{
    /* xorshift64* then Box-Muller: a fixed, portable noise */
    double u[2];
    for (int k = 0; k < 2; k++) {
        *st ^= *st >> 12; *st ^= *st << 25; *st ^= *st >> 27;
        u[k] = ((*st * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
    }
    return sqrt(-2 * log(u[0] + 1e-300)) * cos(2 * FH_PI * u[1]);
}

static void test_gains(void)
{
    static const int win[3] = { SIG_WIN_RECT, SIG_WIN_HANN, SIG_WIN_FLATTOP };
    static const double cg[3] = { 1.0, 0.5, 0.21557895 };
    static const double mid[3] = { 1.0, 1.0, 0.21557895 + 0.41663158 + 0.277263158 + 0.083578947 + 0.006947368 };
    int n = 1000;
    double *x = calloc((size_t)n, sizeof *x), *w = malloc(sizeof(double) * (size_t)n);
    for (int k = 0; k < 3; k++) {
        sig_spectrum_opts o = { win[k], SIG_DETREND_NONE, 0 };
        sig_spectrum *s = NULL;
        fh_error err = { 0 };
        sig_spectrum_new(x, n, 1e-3, &o, &s, &err);
        char name[80];
        snprintf(name, sizeof name, "%s: coherent gain sum(w)/n = a0", sig_window_name(win[k]));
        test_close(name, s ? s->coherent_gain : NAN, cg[k], 1e-12);
        sig_window(win[k], n, w, &err);
        snprintf(name, sizeof name, "%s: w(n/2) = sum of a_k", sig_window_name(win[k]));
        test_close(name, w[n / 2], mid[k], 1e-12);
        sig_spectrum_free(s);
    }
    free(x);
    free(w);
}

static void test_rect_bin_centred(void)
{
    int n = 1024;
    double dt = 1.0 / 1024, *x = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        x[i] = 0.3 + 1.5 * sin(2 * FH_PI * 50 * i * dt + 0.4) + 0.7 * cos(2 * FH_PI * 120 * i * dt);
    sig_spectrum_opts o = { SIG_WIN_RECT, SIG_DETREND_NONE, 1 };
    sig_spectrum *s = NULL;
    fh_error err = { 0 };
    int rc = sig_spectrum_new(x, n, dt, &o, &s, &err);
    test_check(rc == 0 && s && s->nfft == 1024 && fabs(s->df - 1) < 1e-15, "rect: 1024 samples at 1024 Hz, df = 1 Hz", "%s", err.msg);
    if (!s) { free(x); return; }
    double other = 0;
    for (int k = 0; k < s->nf; k++)
        if (k != 0 && k != 50 && k != 120) other = fmax(other, s->amp[k]);
    test_close("rect: bin 50 Hz = 1.5 exactly", s->amp[50], 1.5, 1e-12);
    test_close("rect: bin 120 Hz = 0.7 exactly", s->amp[120], 0.7, 1e-12);
    test_close("rect: 0 Hz = the offset 0.3", s->amp[0], 0.3, 1e-12);
    test_check(other < 1e-12, "rect: every other bin is zero", "largest %.3g", other);
    sig_peak pk[4];
    int np = 0;
    sig_peak_opts po = { 0.01, 0, 0 };
    sig_find_peaks(s, &po, pk, 4, &np, &err);
    test_check(np == 2 && fabs(pk[0].f_hz - 50) < 1e-4 && fabs(pk[1].f_hz - 120) < 1e-4 &&
                   fabs(pk[0].amplitude - 1.5) < 1e-6 * 1.5 && fabs(pk[1].amplitude - 0.7) < 1e-6 * 0.7,
               "rect: peaks 50 Hz 1.5 and 120 Hz 0.7 (1e-4 bin, 1e-6), strongest first", "%d peaks, %.9g Hz %.9g, %.9g Hz %.9g", np,
               np > 0 ? pk[0].f_hz : 0, np > 0 ? pk[0].amplitude : 0, np > 1 ? pk[1].f_hz : 0, np > 1 ? pk[1].amplitude : 0);
    sig_spectrum_free(s);
    free(x);
}

#ifndef NOISE
#define NOISE 0.01
#endif
#define NSINE 4
static const double sf[NSINE] = { 3.8273, 7.6119, 23.3712, 61.0937 };   /* Hz, off-bin */
static const double sa[NSINE] = { 1.0, 0.4, 0.25, 0.1 };                 /* strongest first */

static double *noisy_record(int n, double dt)
{
    double *x = malloc(sizeof(double) * (size_t)n);
    unsigned long long st = 0x9e3779b97f4a7c15ULL;
    for (int i = 0; i < n; i++) {
        double t = i * dt;
        x[i] = 0.5 + 0.2 * t + NOISE * gauss(&st);
        for (int k = 0; k < NSINE; k++) x[i] += sa[k] * sin(2 * FH_PI * sf[k] * t + 0.3 + k);
    }
    return x;
}

static void test_sines(int window, int pad)
{
    int n = 10000;
    double dt = 1e-3, *x = noisy_record(n, dt);
    sig_spectrum_opts o = { window, SIG_DETREND_LINEAR, pad };
    sig_spectrum *s = NULL;
    fh_error err = { 0 };
    sig_spectrum_new(x, n, dt, &o, &s, &err);
    sig_peak pk[10];
    int np = 0;
    sig_peak_opts po = { 0.05, 0, 0 };
    if (s) sig_find_peaks(s, &po, pk, 10, &np, &err);
    char name[160];
    snprintf(name, sizeof name, "%s, pad %d: prominence 0.05 keeps exactly the 4 sines", sig_window_name(window), pad);
    test_check(np == NSINE, name, "%d peaks", np);
    double ferr = 0, aerr = 0;
    for (int k = 0; k < NSINE && k < np; k++) {
        ferr = fmax(ferr, fabs(pk[k].f_hz - sf[k]) / s->df);
        aerr = fmax(aerr, fabs(pk[k].amplitude - sa[k]) / sa[k]);
    }
    snprintf(name, sizeof name, "%s, pad %d: frequencies within 0.1 bin (strongest first)", sig_window_name(window), pad);
    test_check(np == NSINE && ferr < 0.1, name, "worst %.3g bins of %.4g Hz", ferr, s ? s->df : 0);
    snprintf(name, sizeof name, "%s, pad %d: amplitudes within 1 %%", sig_window_name(window), pad);
    test_check(np == NSINE && aerr < 0.01, name, "worst %.3g %%", 100 * aerr);
    sig_spectrum_free(s);
    free(x);
}

static void test_prominence_zero(void)
{
    int n = 10000;
    double dt = 1e-3, *x = noisy_record(n, dt);
    sig_spectrum_opts o = { SIG_WIN_HANN, SIG_DETREND_LINEAR, 1 };
    sig_spectrum *s = NULL;
    fh_error err = { 0 };
    sig_spectrum_new(x, n, dt, &o, &s, &err);
    sig_peak pk[500];
    int np = 0;
    sig_peak_opts po = { 0, 0, 0 };
    sig_find_peaks(s, &po, pk, 500, &np, &err);
    int sorted = 1;
    for (int k = 1; k < np; k++) sorted &= pk[k].amplitude <= pk[k - 1].amplitude;
    test_check(np == 500 && sorted, "prominence 0: the noise's maxima too (500 of them), strongest first", "%d", np);
    sig_spectrum_free(s);
    free(x);
}

static void test_detrend(void)
{
    int n = 256;
    double x[256];
    for (int i = 0; i < n; i++) x[i] = 2.0 - 0.01 * i;
    sig_spectrum_opts o = { SIG_WIN_RECT, SIG_DETREND_LINEAR, 0 };
    sig_spectrum *s = NULL;
    fh_error err = { 0 };
    sig_spectrum_new(x, n, 0.01, &o, &s, &err);
    double m = 0;
    for (int k = 0; s && k < s->nf; k++) m = fmax(m, s->amp[k]);
    test_check(s && m < 1e-13, "linear detrend removes a ramp: every bin zero", "largest %.3g", m);
    sig_spectrum_free(s);
}

int main(void)
{
    test_plan(6 + 6 + 4 * 3 + 1 + 1);
    test_gains();
    test_rect_bin_centred();
    test_sines(SIG_WIN_HANN, 0);
    test_sines(SIG_WIN_HANN, 2);
    test_sines(SIG_WIN_FLATTOP, 0);
    test_sines(SIG_WIN_FLATTOP, 2);
    test_prominence_zero();
    test_detrend();
    return test_summary();
}
