/* The ISO 2631-1 Wk weighting and its exposure figures (src/signal/sig_iso2631.h) against
 * outside oracles:
 *  - the filter's gain, measured by passing a sine through sig_wk_filter and fitting the
 *    settled output, at the one-third-octave frequencies of ISO 2631-1:1997 Table 3 (Wk
 *    column), within 0.5 dB;
 *  - a sine's a_w = A / sqrt 2 * |Wk(f)|, |Wk| from Annex A's formulas written out here
 *    again (not the library's);
 *  - the VDV of a sine against its closed form (integral of sin^4 over whole periods is
 *    3T/8), raw and weighted; the MTVV (1 s running RMS) of a sine burst, A / sqrt 2. */
#include "signal/sig_iso2631.h"
#include "testlib.h"
#include "util/fh_math.h"
#include <complex.h>
#include <stdlib.h>

/* ISO 2631-1:1997, Table 3, "Wk" column: weighting factors x 1000 at the nominal
 * one-third-octave mid-band frequencies 0.1 .. 80 Hz. Transcribed from the standard as
 * quoted in a public ISO 2631-1 analysis script (the dictionary "Principal weightings
 * (Table 3)", 'Wk', found by the search tool); the 6.3 Hz value 1.054 agrees with
 * ISO 8041-1:2017 Table B.8 (Wk at 6.31 Hz) quoted in the phonometry project's
 * reference data. */
static const double table3_f[] = { 0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5,
                                   3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80 };
static const double table3_wk[] = { 31.2, 48.6, 79.0, 121, 182, 263, 352, 418, 459, 477, 482, 484, 494, 531, 631,
                                    804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132 };
#define NTAB ((int)(sizeof table3_f / sizeof table3_f[0]))

/* |Wk(j 2 pi f)| of ISO 2631-1 Annex A (A.2), written out independently of the library:
 * |Hh Hl Ht Hs| with the magnitudes of each factor. */
static double annex_a_gain(double f)
{
    double w = 2 * FH_PI * f, w1 = 2 * FH_PI * 0.4, w2 = 2 * FH_PI * 100, w3 = 2 * FH_PI * 12.5, w4 = w3;
    double w5 = 2 * FH_PI * 2.37, w6 = 2 * FH_PI * 3.35, q1 = 1 / sqrt(2.0);
    double hh = w * w / hypot(w1 * w1 - w * w, w1 * w / q1);
    double hl = w2 * w2 / hypot(w2 * w2 - w * w, w2 * w / q1);
    double ht = hypot(1, w / w3) / hypot(1 - w * w / (w4 * w4), w / (0.63 * w4));
    double hs = hypot(w5 * w5 - w * w, w5 * w / 0.91) / hypot(w6 * w6 - w * w, w6 * w / 0.91);
    return hh * hl * ht * hs;
}

/* Amplitude of the f component of y[i0..n) by a least-squares fit of a sin + b cos. */
static double fit_amplitude(const double *y, int i0, int n, double dt, double f)
{
    double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
    for (int i = i0; i < n; i++) {
        double s = sin(2 * FH_PI * f * i * dt), c = cos(2 * FH_PI * f * i * dt);
        ss += s * s; cc += c * c; sc += s * c; ys += y[i] * s; yc += y[i] * c;
    }
    double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
    return hypot(a, b);
}

/* The filter's gain at f: a unit sine from rest, 12 s to settle (the 0.4 Hz high-pass's
 * transient decays as exp(-1.78 t)), then at least 10 s and 20 periods fitted. */
static double measured_gain(double f, double fs)
{
    double dt = 1 / fs, settle = 12, span = fmax(10, 20 / f);
    int n = (int)((settle + span) * fs), i0 = (int)(settle * fs);
    double *x = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) x[i] = sin(2 * FH_PI * f * i * dt);
    fh_error err = { 0 };
    double g = NAN;
    if (!sig_wk_filter(x, n, dt, x, &err)) g = fit_amplitude(x, i0, n, dt, f);
    free(x);
    return g;
}

static double *sine(int n, double dt, double a, double f)
{
    double *x = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) x[i] = a * sin(2 * FH_PI * f * i * dt);
    return x;
}

int main(void)
{
    test_plan(NTAB + 2 + 3 + 2 + 2);
    /* 1. gain at Table 3's frequencies, at a logger's 1 kHz */
    for (int i = 0; i < NTAB; i++) {
        double g = measured_gain(table3_f[i], 1000), want = table3_wk[i] / 1000, db = 20 * log10(g / want);
        char name[96];
        snprintf(name, sizeof name, "Wk gain at %g Hz within 0.5 dB of ISO 2631-1 Table 3", table3_f[i]);
        test_check(isfinite(db) && fabs(db) <= 0.5, name, "filter %.4f, table %.3f, %+.3f dB", g, want, db);
    }
    /* 1b. the same filter on a coarse record (200 Hz: Nyquist at Wk's 100 Hz band limit,
     *     where a bilinear IIR could not place that pole) */
    const double fc[2] = { 10, 80 }, wc[2] = { 988, 132 };
    for (int k = 0; k < 2; k++) {
        double g = measured_gain(fc[k], 200), db = 20 * log10(g / (wc[k] / 1000));
        char name[96];
        snprintf(name, sizeof name, "Wk gain at %g Hz sampled at 200 Hz within 0.5 dB of Table 3", fc[k]);
        test_check(isfinite(db) && fabs(db) <= 0.5, name, "%+.3f dB", db);
    }
    /* 2. a_w of a sine of amplitude A = A / sqrt 2 |Wk(f)|, over 60 s from rest */
    const double fa[3] = { 1.0, 5.0, 16.0 };
    for (int k = 0; k < 3; k++) {
        double dt = 1e-3, A = 2.5;
        int n = 60000;
        double *x = sine(n, dt, A, fa[k]);
        sig_iso2631_result r;
        fh_error err = { 0 };
        int rc = sig_iso2631_wk(x, n, dt, &r, &err);
        char name[96];
        snprintf(name, sizeof name, "a_w of a %g Hz sine = A/sqrt2 |Wk| (Annex A) within 0.5 %%", fa[k]);
        test_close(name, rc ? NAN : r.a_w, A / sqrt(2.0) * annex_a_gain(fa[k]), 5e-3);
        free(x);
    }
    /* 3. VDV of a sine over whole periods: (A^4 3T/8)^(1/4), raw and weighted */
    {
        double dt = 1e-3, A = 1.7, f = 4, T = 30;
        int n = (int)lround(T / dt);
        double *x = sine(n, dt, A, f);
        test_close("VDV of a sine = A (3T/8)^(1/4)", sig_vdv(x, n, dt), A * pow(3 * T / 8, 0.25), 1e-9);
        sig_iso2631_result r;
        fh_error err = { 0 };
        int rc = sig_iso2631_wk(x, n, dt, &r, &err);
        test_close("VDV of a weighted 4 Hz sine = A |Wk| (3T/8)^(1/4) within 1 %", rc ? NAN : r.vdv,
                   A * annex_a_gain(f) * pow(3 * T / 8, 0.25), 1e-2);
        free(x);
    }
    /* 4. MTVV: a 2 s burst of a 5 Hz sine in 20 s of rest: largest 1 s RMS A/sqrt2,
     *    RMS of the whole record A/sqrt2 sqrt(2/20) */
    {
        double dt = 1e-3, A = 3;
        int n = 20000;
        double *x = calloc((size_t)n, sizeof(double));
        for (int i = 5000; i < 7000; i++) x[i] = A * sin(2 * FH_PI * 5 * (i - 5000) * dt);
        test_close("MTVV (1 s running RMS) of a 2 s sine burst = A/sqrt2", sig_running_rms_max(x, n, dt, 1.0),
                   A / sqrt(2.0), 1e-9);
        test_close("RMS of the burst record = A/sqrt2 sqrt(2/20)", sig_rms(x, n), A / sqrt(2.0) * sqrt(0.1), 1e-9);
        free(x);
    }
    return test_summary();
}
