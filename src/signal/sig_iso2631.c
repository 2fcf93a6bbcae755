/* See sig_iso2631.h. */
#include "signal/sig_iso2631.h"
#include "util/fh_math.h"
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ISO 2631-1:1997 Annex A, Table A.1, weighting Wk [Hz and dimensionless]. */
#define WK_F1 0.4
#define WK_F2 100.0
#define WK_Q12 0.70710678118654752 /* 1/sqrt(2): 2nd-order Butterworth */
#define WK_F3 12.5
#define WK_F4 12.5
#define WK_Q4 0.63
#define WK_F5 2.37
#define WK_Q5 0.91
#define WK_F6 3.35
#define WK_Q6 0.91

static double complex wk_at(double f_hz)
{
    double complex s = I * 2 * FH_PI * f_hz;
    double w1 = 2 * FH_PI * WK_F1, w2 = 2 * FH_PI * WK_F2, w3 = 2 * FH_PI * WK_F3;
    double w4 = 2 * FH_PI * WK_F4, w5 = 2 * FH_PI * WK_F5, w6 = 2 * FH_PI * WK_F6;
    double complex hh = s * s / (s * s + w1 * s / WK_Q12 + w1 * w1);
    double complex hl = w2 * w2 / (s * s + w2 * s / WK_Q12 + w2 * w2);
    double complex ht = (1 + s / w3) / (1 + s / (WK_Q4 * w4) + s * s / (w4 * w4));
    double complex hs = (s * s + w5 * s / WK_Q5 + w5 * w5) / (s * s + w6 * s / WK_Q6 + w6 * w6);
    return hh * hl * ht * hs;
}

void sig_wk_response(double f_hz, double *re, double *im)
{
    double complex h = wk_at(f_hz);
    if (re) *re = creal(h);
    if (im) *im = cimag(h);
}

double sig_wk_gain(double f_hz) { return cabs(wk_at(f_hz)); }

/* Smallest m' >= m whose only prime factors are 2, 3 and 5 (FFTW's fastest sizes). */
static int fft_size(int m)
{
    for (;; m++) {
        int r = m;
        while (r % 2 == 0) r /= 2;
        while (r % 3 == 0) r /= 3;
        while (r % 5 == 0) r /= 5;
        if (r == 1) return m;
    }
}

int sig_wk_filter(const double *x, int n, double dt, double *y, fh_error *err)
{
    if (n < 1 || !(dt > 0) || !isfinite(dt))
        return fh_fail(err, FH_EXIT_BADINPUT, "Wk weighting: need at least one sample and dt > 0");
    double pad_d = ceil(SIG_WK_PAD_S / dt);
    if (pad_d > 1e8 - n) return fh_fail(err, FH_EXIT_BADINPUT, "Wk weighting: dt %g s is too small", dt);
    int m = fft_size(n + (int)pad_d), nc = m / 2 + 1;
    double *buf = fftw_malloc(sizeof(double) * (size_t)m);
    fftw_complex *spec = fftw_malloc(sizeof(fftw_complex) * (size_t)nc);
    if (!buf || !spec) { fftw_free(buf); fftw_free(spec); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    fftw_plan fwd = fftw_plan_dft_r2c_1d(m, buf, spec, FFTW_ESTIMATE);
    fftw_plan inv = fftw_plan_dft_c2r_1d(m, spec, buf, FFTW_ESTIMATE);
    memcpy(buf, x, sizeof(double) * (size_t)n);
    memset(buf + n, 0, sizeof(double) * (size_t)(m - n));
    fftw_execute(fwd);
    double df = 1.0 / (m * dt);
    for (int k = 0; k < nc; k++)
        spec[k] *= wk_at(k * df) / m;   /* fftw_complex is double complex after <complex.h> */
    if (m % 2 == 0) spec[nc - 1] = creal(spec[nc - 1]);   /* the Nyquist bin of a real record is real */
    fftw_execute(inv);
    memcpy(y, buf, sizeof(double) * (size_t)n);
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
    fftw_free(buf);
    fftw_free(spec);
    return 0;
}

double sig_rms(const double *x, int n)
{
    if (n < 1) return 0;
    double s = 0;
    for (int i = 0; i < n; i++) s += x[i] * x[i];
    return sqrt(s / n);
}

double sig_running_rms_max(const double *x, int n, double dt, double tau_s)
{
    int w = (int)lround(tau_s / dt);
    if (w < 1) w = 1;
    if (n <= w) return sig_rms(x, n);
    /* a sliding sum of squares, summed afresh at every window length so that rounding
     * cannot build up over a long record */
    double sum = 0, best;
    for (int i = 0; i < w; i++) sum += x[i] * x[i];
    best = sum;
    for (int i = w; i < n; i++) {
        if ((i + 1) % w == 0) {
            sum = 0;
            for (int k = i - w + 1; k <= i; k++) sum += x[k] * x[k];
        } else {
            sum += x[i] * x[i] - x[i - w] * x[i - w];
        }
        if (sum > best) best = sum;
    }
    return sqrt(best > 0 ? best / w : 0);
}

double sig_vdv(const double *x, int n, double dt)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        double q = x[i] * x[i];
        s += q * q;
    }
    return pow(s * dt, 0.25);
}

int sig_iso2631_wk(const double *x, int n, double dt, sig_iso2631_result *r, fh_error *err)
{
    memset(r, 0, sizeof *r);
    double *aw = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    if (!aw) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (sig_wk_filter(x, n, dt, aw, err)) { free(aw); return err ? err->code : FH_EXIT_BADINPUT; }
    double peak = 0;
    for (int i = 0; i < n; i++)
        if (fabs(aw[i]) > peak) peak = fabs(aw[i]);
    r->a_w = sig_rms(aw, n);
    r->mtvv = sig_running_rms_max(aw, n, dt, SIG_MTVV_TAU_S);
    r->vdv = sig_vdv(aw, n, dt);
    r->crest = r->a_w > 0 ? peak / r->a_w : 0;
    r->duration_s = n * dt;
    free(aw);
    return 0;
}
