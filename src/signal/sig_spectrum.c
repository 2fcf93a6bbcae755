/* Amplitude spectra and their peaks (sig_spectrum.h). The spectrum is one real-to-complex
 * FFTW transform of the detrended, windowed, zero-padded record. A peak is first a local
 * maximum of the bins that stands out by its prominence; its place between the bins comes
 * from a parabola through the log amplitudes of three bins, and is then refined on the
 * record's windowed Fourier transform X(f) = sum_i y_i exp(-2 pi j f i dt), evaluated at
 * any f: Newton steps on |X(f)|^2 of the Hann-windowed record find the frequency, and the
 * spectrum's own window, evaluated there, gives the amplitude whole, wherever the sine
 * falls between bins. */
#include "signal/sig_spectrum.h"
#include "util/fh_math.h"
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Matlab's flattopwin (ANSI S1.11-2004 / ISO 18431-1) 5-term flat-top coefficients. */
static const double flattop_a[5] = { 0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368 };

const char *sig_window_name(int window)
{
    return window == SIG_WIN_HANN ? "hann" : window == SIG_WIN_FLATTOP ? "flattop" : "rect";
}

int sig_window_parse(const char *s)
{
    if (!strcasecmp(s, "rect") || !strcasecmp(s, "rectangular") || !strcasecmp(s, "none")) return SIG_WIN_RECT;
    if (!strcasecmp(s, "hann") || !strcasecmp(s, "hanning")) return SIG_WIN_HANN;
    if (!strcasecmp(s, "flattop") || !strcasecmp(s, "flat-top")) return SIG_WIN_FLATTOP;
    return -1;
}

int sig_window(int window, int n, double *w, fh_error *err)
{
    if (n < 1) return fh_fail(err, FH_EXIT_BADINPUT, "window: n = %d", n);
    for (int i = 0; i < n; i++) {
        double x = 2 * FH_PI * i / n;
        switch (window) {
        case SIG_WIN_RECT: w[i] = 1; break;
        case SIG_WIN_HANN: w[i] = 0.5 - 0.5 * cos(x); break;
        case SIG_WIN_FLATTOP:
            w[i] = flattop_a[0] - flattop_a[1] * cos(x) + flattop_a[2] * cos(2 * x) - flattop_a[3] * cos(3 * x) +
                   flattop_a[4] * cos(4 * x);
            break;
        default: return fh_fail(err, FH_EXIT_BADINPUT, "unknown window %d", window);
        }
    }
    return 0;
}

/* Mean or least-squares line out of x into y. */
static void detrend(const double *x, int n, int how, double *y)
{
    double a = 0, b = 0;
    if (how == SIG_DETREND_MEAN || how == SIG_DETREND_LINEAR) {
        double sx = 0;
        for (int i = 0; i < n; i++) sx += x[i];
        a = sx / n;
    }
    if (how == SIG_DETREND_LINEAR && n > 1) {
        double c = 0.5 * (n - 1), sxy = 0, sxx = 0;
        for (int i = 0; i < n; i++) {
            sxy += (i - c) * (x[i] - a);
            sxx += (i - c) * (i - c);
        }
        b = sxy / sxx;
        for (int i = 0; i < n; i++) y[i] = x[i] - a - b * (i - c);
        return;
    }
    for (int i = 0; i < n; i++) y[i] = x[i] - a;
}

static long transform_length(int n, int pad)
{
    if (pad <= 0) return n;
    long want = (long)pad * n, m = 1;
    while (m < want) m *= 2;
    return m;
}

void sig_spectrum_free(sig_spectrum *s)
{
    if (!s) return;
    free(s->f);
    free(s->amp);
    if (s->xh != s->xw) free(s->xh);
    free(s->xw);
    free(s);
}

static int spectrum_fft(sig_spectrum *s, fh_error *err)
{
    double *buf = fftw_malloc(sizeof(double) * (size_t)s->nfft);
    fftw_complex *X = fftw_malloc(sizeof(fftw_complex) * (size_t)s->nf);
    if (!buf || !X) { fftw_free(buf); fftw_free(X); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    fftw_plan p = fftw_plan_dft_r2c_1d(s->nfft, buf, X, FFTW_ESTIMATE);
    memcpy(buf, s->xw, sizeof(double) * (size_t)s->n);
    memset(buf + s->n, 0, sizeof(double) * (size_t)(s->nfft - s->n));
    fftw_execute(p);
    for (int k = 0; k < s->nf; k++) {
        double c = (k == 0 || 2 * k == s->nfft) ? 0.5 : 1;
        s->f[k] = k * s->df;
        s->amp[k] = c * s->scale * hypot(X[k][0], X[k][1]);
    }
    fftw_destroy_plan(p);
    fftw_free(buf);
    fftw_free(X);
    return 0;
}

int sig_spectrum_new(const double *x, int n, double dt, const sig_spectrum_opts *o, sig_spectrum **out,
                     fh_error *err)
{
    sig_spectrum_opts def = { 0 };
    if (!o) o = &def;
    *out = NULL;
    if (n < 2 || !(dt > 0) || !isfinite(dt))
        return fh_fail(err, FH_EXIT_BADINPUT, "spectrum: need at least 2 samples and dt > 0 (n = %d, dt = %g)", n, dt);
    if (o->window < SIG_WIN_RECT || o->window > SIG_WIN_FLATTOP || o->detrend < 0 || o->detrend > SIG_DETREND_LINEAR)
        return fh_fail(err, FH_EXIT_BADINPUT, "spectrum: unknown window %d or detrend %d", o->window, o->detrend);
    long m = transform_length(n, o->pad);
    if (o->pad > 64 || m > (1L << 28))
        return fh_fail(err, FH_EXIT_BADINPUT, "spectrum: padding %d x %d samples is too long", o->pad, n);
    sig_spectrum *s = calloc(1, sizeof *s);
    if (!s) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    s->n = n;
    s->nfft = (int)m;
    s->nf = s->nfft / 2 + 1;
    s->dt = dt;
    s->df = 1 / (s->nfft * dt);
    s->window = o->window;
    s->f = malloc(sizeof(double) * (size_t)s->nf);
    s->amp = malloc(sizeof(double) * (size_t)s->nf);
    s->xw = malloc(sizeof(double) * (size_t)n);
    s->xh = o->window == SIG_WIN_HANN ? s->xw : malloc(sizeof(double) * (size_t)n);
    double *w = malloc(sizeof(double) * (size_t)n);
    int rc = 0;
    if (!s->f || !s->amp || !s->xw || !s->xh || !w) rc = fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int i = 0; !rc && i < n; i++)
        if (!isfinite(x[i])) rc = fh_fail(err, FH_EXIT_BADINPUT, "spectrum: sample %d is not finite", i + 1);
    if (!rc && s->xh != s->xw) {
        detrend(x, n, o->detrend, s->xh);
        if (!(rc = sig_window(SIG_WIN_HANN, n, w, err)))
            for (int i = 0; i < n; i++) s->xh[i] *= w[i];
    }
    if (!rc) rc = sig_window(o->window, n, w, err);
    if (!rc) {
        double sw = 0;
        detrend(x, n, o->detrend, s->xw);
        for (int i = 0; i < n; i++) {
            s->xw[i] *= w[i];
            sw += w[i];
        }
        s->coherent_gain = sw / n;
        s->scale = 2 / sw;
    }
    free(w);
    if (!rc) rc = spectrum_fft(s, err);
    if (rc) { sig_spectrum_free(s); return rc; }
    *out = s;
    return 0;
}

/* ---- peaks ------------------------------------------------------------------------ */

/* |X|^2 at angular step th (radians per sample) and its first two derivatives in th.
 * The phase is taken about the record's centre (the magnitude does not depend on it), so
 * the derivative sums stay small; the rotation is recomputed exactly every 256 samples. */
static void dtft(const double *y, int n, double th, double *p, double *dp, double *ddp)
{
    double c0 = 0.5 * (n - 1);
    double xr = 0, xi = 0, d1r = 0, d1i = 0, d2r = 0, d2i = 0, zr = 0, zi = 0;
    double rr = cos(th), ri = -sin(th);
    for (int i = 0; i < n; i++) {
        double u = i - c0;
        if ((i & 255) == 0) { zr = cos(th * u); zi = -sin(th * u); }
        else { double t = zr * rr - zi * ri; zi = zr * ri + zi * rr; zr = t; }
        double vr = y[i] * zr, vi = y[i] * zi;
        xr += vr; xi += vi;
        d1r += u * vi; d1i -= u * vr;          /* -j u v */
        d2r -= u * u * vr; d2i -= u * u * vi;  /* -u^2 v */
    }
    *p = xr * xr + xi * xi;
    *dp = 2 * (xr * d1r + xi * d1i);
    *ddp = 2 * (d1r * d1r + d1i * d1i + xr * d2r + xi * d2i);
}

/* The peak near bin k: parabola on log amplitudes, then Newton on |X_hann(f)|^2 within one
 * natural bin (1/(n dt)) of that; the amplitude from the spectrum's window there. */
static sig_peak refine(const sig_spectrum *s, int k)
{
    double a = s->amp[k - 1], b = s->amp[k], c = s->amp[k + 1], d = 0;
    if (a > 0 && b > 0 && c > 0) {
        double la = log(a), lb = log(b), lc = log(c), den = la - 2 * lb + lc;
        if (den < 0) d = 0.5 * (la - lc) / den;
        if (d > 0.5) d = 0.5;
        if (d < -0.5) d = -0.5;
    }
    double nat = 2 * FH_PI / s->n, th0 = (k + d) * 2 * FH_PI / s->nfft, th = th0, p, dp, ddp;
    for (int it = 0; it < 12; it++) {
        dtft(s->xh, s->n, th, &p, &dp, &ddp);
        double step = ddp < 0 ? -dp / ddp : (dp > 0 ? 0.1 : -0.1) * nat;
        if (fabs(step) > 0.25 * nat) step = step > 0 ? 0.25 * nat : -0.25 * nat;
        th += step;
        if (th < th0 - nat) th = th0 - nat;
        if (th > th0 + nat) th = th0 + nat;
        if (th < 0) th = 0;
        if (fabs(step) < 1e-10 * nat) break;
    }
    dtft(s->xw, s->n, th, &p, &dp, &ddp);
    sig_peak pk = { th / (2 * FH_PI * s->dt), fmax(s->scale * sqrt(p), b) };
    return pk;
}

/* Topographic prominence of the maximum at k: its height above the higher of the lowest
 * points met walking each way until a higher bin or the end of the band [lo, hi]. */
static double prominence(const double *a, int k, int lo, int hi)
{
    double ml = a[k], mr = a[k];
    for (int i = k - 1; i >= lo && a[i] <= a[k]; i--) if (a[i] < ml) ml = a[i];
    for (int i = k + 1; i <= hi && a[i] <= a[k]; i++) if (a[i] < mr) mr = a[i];
    return a[k] - fmax(ml, mr);
}

static int cmp_peak(const void *x, const void *y)
{
    const sig_peak *a = x, *b = y;
    return (a->amplitude < b->amplitude) - (a->amplitude > b->amplitude);
}

int sig_find_peaks(const sig_spectrum *s, const sig_peak_opts *o, sig_peak *peaks, int maxpeaks, int *npeaks,
                   fh_error *err)
{
    sig_peak_opts def = { 0 };
    if (!o) o = &def;
    *npeaks = 0;
    if (maxpeaks < 0 || !(o->prominence >= 0 && o->prominence <= 1))
        return fh_fail(err, FH_EXIT_BADINPUT, "peaks: prominence %g must be in [0, 1]", o->prominence);
    int lo = (int)ceil(o->fmin / s->df), hi = o->fmax > 0 ? (int)floor(o->fmax / s->df) : s->nf - 1;
    if (lo < 0) lo = 0;
    if (hi > s->nf - 1) hi = s->nf - 1;
    if (hi - lo < 2 || maxpeaks == 0) return 0;
    double top = 0;
    for (int k = lo; k <= hi; k++) top = fmax(top, s->amp[k]);
    sig_peak *cand = malloc(sizeof *cand * (size_t)(hi - lo + 1));
    if (!cand) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    int nc = 0;
    for (int k = lo > 1 ? lo : 1; k < hi && k < s->nf - 1; k++)
        if (s->amp[k] > s->amp[k - 1] && s->amp[k] >= s->amp[k + 1] && s->amp[k] > 0 &&
            prominence(s->amp, k, lo, hi) >= o->prominence * top)
            cand[nc++] = (sig_peak){ k, s->amp[k] };   /* f_hz holds the bin for now */
    qsort(cand, (size_t)nc, sizeof *cand, cmp_peak);
    int np = nc < maxpeaks ? nc : maxpeaks;
    for (int i = 0; i < np; i++) peaks[i] = refine(s, (int)cand[i].f_hz);
    free(cand);
    qsort(peaks, (size_t)np, sizeof *peaks, cmp_peak);
    *npeaks = np;
    return 0;
}
