/* See sig_compare.h. */
#include "signal/sig_compare.h"
#include "signal/sig_filter.h"
#include "signal/sig_resample.h"
#include "util/fh_math.h"
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

static double mean_of(const double *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += x[i];
    return n > 0 ? s / n : 0;
}

/* r[k] = sum_i a[i+k] b[i] for k = -(nb-1) .. na-1, into r[k + nb - 1] (means out). */
static int xcorr_full(const double *a, int na, const double *b, int nb, double *r, double *energy, fh_error *err)
{
    int m = fft_size(na + nb), nc = m / 2 + 1;
    double *buf = fftw_malloc(sizeof(double) * (size_t)m);
    fftw_complex *fa = fftw_malloc(sizeof(fftw_complex) * (size_t)nc);
    fftw_complex *fb = fftw_malloc(sizeof(fftw_complex) * (size_t)nc);
    if (!buf || !fa || !fb) {
        fftw_free(buf); fftw_free(fa); fftw_free(fb);
        return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    }
    fftw_plan pa = fftw_plan_dft_r2c_1d(m, buf, fa, FFTW_ESTIMATE);
    fftw_plan pb = fftw_plan_dft_r2c_1d(m, buf, fb, FFTW_ESTIMATE);
    fftw_plan inv = fftw_plan_dft_c2r_1d(m, fa, buf, FFTW_ESTIMATE);
    double ma = mean_of(a, na), mb = mean_of(b, nb), ea = 0, eb = 0;
    memset(buf, 0, sizeof(double) * (size_t)m);
    for (int i = 0; i < na; i++) { buf[i] = a[i] - ma; ea += buf[i] * buf[i]; }
    fftw_execute(pa);
    memset(buf, 0, sizeof(double) * (size_t)m);
    for (int i = 0; i < nb; i++) { buf[i] = b[i] - mb; eb += buf[i] * buf[i]; }
    fftw_execute(pb);
    for (int k = 0; k < nc; k++) fa[k] = fa[k] * conj(fb[k]) / m;
    fftw_execute(inv);
    for (int k = -(nb - 1); k <= na - 1; k++) r[k + nb - 1] = buf[(k % m + m) % m];
    *energy = sqrt(ea * eb);
    fftw_destroy_plan(pa);
    fftw_destroy_plan(pb);
    fftw_destroy_plan(inv);
    fftw_free(buf);
    fftw_free(fa);
    fftw_free(fb);
    return 0;
}

int sig_xcorr_lag(const double *a, int na, const double *b, int nb, int kmin, int kmax, double *lag, double *rnorm,
                  fh_error *err)
{
    if (na < 2 || nb < 2) return fh_fail(err, FH_EXIT_BADINPUT, "cross-correlation: need at least 2 samples each");
    if (kmin < -(nb - 1)) kmin = -(nb - 1);
    if (kmax > na - 1) kmax = na - 1;
    if (kmin > kmax) return fh_fail(err, FH_EXIT_BADINPUT, "cross-correlation: no lag in the allowed range");
    double *r = malloc(sizeof(double) * (size_t)(na + nb - 1)), energy = 0;
    if (!r) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    if (xcorr_full(a, na, b, nb, r, &energy, err)) { free(r); return err ? err->code : FH_EXIT_FAILED; }
    int off = nb - 1, kb = kmin;
    for (int k = kmin + 1; k <= kmax; k++)
        if (r[k + off] > r[kb + off]) kb = k;
    double d = 0;
    if (kb > -(nb - 1) && kb < na - 1) {   /* the parabola through the three values round it */
        double rm = r[kb - 1 + off], r0 = r[kb + off], rp = r[kb + 1 + off], den = rm - 2 * r0 + rp;
        if (den < 0) d = 0.5 * (rm - rp) / den;
        if (d > 0.5) d = 0.5;
        if (d < -0.5) d = -0.5;
    }
    *lag = kb + d;
    if (rnorm) *rnorm = energy > 0 ? r[kb + off] / energy : 0;
    free(r);
    return 0;
}

sig_sprague_geers sig_sprague_geers_of(const double *m, const double *c, int n)
{
    double mm = 0, cc = 0, mc = 0;
    for (int i = 0; i < n; i++) {
        mm += m[i] * m[i];
        cc += c[i] * c[i];
        mc += m[i] * c[i];
    }
    sig_sprague_geers s = { NAN, NAN, NAN };
    if (!(mm > 0 && cc > 0)) return s;
    double q = mc / sqrt(mm * cc);
    if (q > 1) q = 1;          /* rounding of identical records */
    if (q < -1) q = -1;
    s.M = sqrt(cc / mm) - 1;
    s.P = acos(q) / FH_PI;
    s.C = sqrt(s.M * s.M + s.P * s.P);
    return s;
}

double sig_correlation(const double *x, const double *y, int n)
{
    double mx = mean_of(x, n), my = mean_of(y, n), sxx = 0, syy = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double dx = x[i] - mx, dy = y[i] - my;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    return sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : NAN;
}

double sig_peak_signed(const double *x, int n)
{
    double p = 0;
    for (int i = 0; i < n; i++)
        if (fabs(x[i]) > fabs(p)) p = x[i];
    return p;
}

void sig_compare_result_free(sig_compare_result *r)
{
    if (!r) return;
    free(r->t);
    free(r->sim);
    free(r->meas);
    r->t = r->sim = r->meas = NULL;
}

/* x (n at dt) on the common interval dt_c, low-passed to band_hz when 0 < band_hz below
 * the new Nyquist. */
static int on_common_grid(const double *x, int n, double dt, double dt_c, double band_hz, double **y, int *ny,
                          fh_error *err)
{
    if (sig_resample(x, n, dt, dt_c, y, ny, err)) return err ? err->code : FH_EXIT_BADINPUT;
    double f_ny = 0.5 / dt_c;
    if (band_hz > 0 && band_hz < f_ny && *ny >= 2) {
        double f_stop = fmin(1.25 * band_hz, f_ny);
        if (sig_lowpass(*y, *ny, dt_c, band_hz, f_stop, *y, err)) {
            free(*y);
            *y = NULL;
            return err ? err->code : FH_EXIT_BADINPUT;
        }
    }
    return 0;
}

/* The whole lags k (lag_s = k dt + t0a - t0b) allowed by the options. */
static void lag_range(int na, int nb, double dt, double t0a, double t0b, const sig_compare_opts *o, int *kmin,
                      int *kmax)
{
    int shorter = na < nb ? na : nb, min_ov = shorter / 2 > 2 ? shorter / 2 : 2;
    *kmin = min_ov - nb;                 /* overlap min(na, nb + k) - max(0, k) >= min_ov */
    *kmax = na - min_ov;
    if (o->max_lag_s > 0) {
        int lo = (int)ceil((-o->max_lag_s - (t0a - t0b)) / dt - 1e-9);
        int hi = (int)floor((o->max_lag_s - (t0a - t0b)) / dt + 1e-9);
        if (lo > *kmin) *kmin = lo;
        if (hi < *kmax) *kmax = hi;
    }
}

/* The overlap after alignment: a[i] against b at position i - kf, for every i where that
 * position is inside b. */
static int align(const double *a, int na, double t0a, const double *b, int nb, double dt, double kf,
                 sig_compare_result *r, fh_error *err)
{
    int i0 = (int)ceil(kf - 1e-9), i1 = (int)floor(kf + nb - 1 + 1e-9);
    if (i0 < 0) i0 = 0;
    if (i1 > na - 1) i1 = na - 1;
    int n = i1 - i0 + 1;
    if (n < SIG_COMPARE_MIN_SAMPLES)
        return fh_fail(err, FH_EXIT_BADINPUT, "the records overlap by %d samples after alignment (fewer than %d)",
                       n < 0 ? 0 : n, SIG_COMPARE_MIN_SAMPLES);
    r->t = malloc(sizeof(double) * (size_t)n);
    r->sim = malloc(sizeof(double) * (size_t)n);
    r->meas = malloc(sizeof(double) * (size_t)n);
    if (!r->t || !r->sim || !r->meas) return fh_fail(err, FH_EXIT_FAILED, "out of memory");
    for (int j = 0; j < n; j++) {
        int i = i0 + j;
        r->t[j] = t0a + i * dt;
        r->sim[j] = a[i];
        double u = i - kf;
        r->meas[j] = u < 0 ? 0 : u > nb - 1 ? nb - 1 : u;   /* positions, interpolated below */
    }
    r->n = n;
    return sig_interp(b, nb, r->meas, n, r->meas, err);
}

/* Spectrum peaks of x (n at dt) into p[], strongest first. */
static int peaks_of(const double *x, int n, double dt, const sig_compare_opts *o, sig_peak *p, int *np,
                    fh_error *err)
{
    sig_spectrum_opts so = { .window = o->window, .detrend = SIG_DETREND_MEAN, .pad = 2 };
    sig_spectrum *s = NULL;
    if (sig_spectrum_new(x, n, dt, &so, &s, err)) return err ? err->code : FH_EXIT_FAILED;
    /* below two cycles in the overlap a "frequency" is the record's length, not a mode */
    sig_peak_opts po = { .prominence = o->prominence > 0 ? o->prominence : 0.05, .fmin = 2.0 / (n * dt) };
    int max = o->npeaks > 0 && o->npeaks <= SIG_COMPARE_MAX_PEAKS ? o->npeaks : 5;
    int rc = sig_find_peaks(s, &po, p, max, np, err);
    sig_spectrum_free(s);
    return rc;
}

static int judge(sig_compare_result *r, const sig_compare_opts *o, fh_error *err)
{
    int n = r->n;
    double dt = r->dt_s;
    r->peak_sim = sig_peak_signed(r->sim, n);
    r->peak_meas = sig_peak_signed(r->meas, n);
    r->rms_sim = sig_rms(r->sim, n);
    r->rms_meas = sig_rms(r->meas, n);
    if (!(r->rms_sim > 0) || !(r->rms_meas > 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "the %s record is zero over the aligned overlap",
                       r->rms_sim > 0 ? "measured" : "simulated");
    r->correlation = sig_correlation(r->sim, r->meas, n);
    r->sg = sig_sprague_geers_of(r->meas, r->sim, n);
    if (peaks_of(r->sim, n, dt, o, r->peaks_sim, &r->npeaks_sim, err)) return err ? err->code : 1;
    if (peaks_of(r->meas, n, dt, o, r->peaks_meas, &r->npeaks_meas, err)) return err ? err->code : 1;
    r->f_main_sim_hz = r->npeaks_sim > 0 ? r->peaks_sim[0].f_hz : NAN;
    r->f_main_meas_hz = r->npeaks_meas > 0 ? r->peaks_meas[0].f_hz : NAN;
    r->f_diff_hz = r->f_main_sim_hz - r->f_main_meas_hz;
    if (sig_iso2631_wk(r->sim, n, dt, &r->iso_sim, err)) return err ? err->code : 1;
    if (sig_iso2631_wk(r->meas, n, dt, &r->iso_meas, err)) return err ? err->code : 1;
    return 0;
}

int sig_compare(const double *sim, int ns, double dt_sim, double t0_sim, const double *meas, int nm, double dt_meas,
                double t0_meas, const sig_compare_opts *o, sig_compare_result *r, fh_error *err)
{
    static const sig_compare_opts defaults = { 0 };
    if (!o) o = &defaults;
    memset(r, 0, sizeof *r);
    if (ns < SIG_COMPARE_MIN_SAMPLES || nm < SIG_COMPARE_MIN_SAMPLES)
        return fh_fail(err, FH_EXIT_BADINPUT, "compare: the %s record has fewer than %d samples",
                       ns < SIG_COMPARE_MIN_SAMPLES ? "simulated" : "measured", SIG_COMPARE_MIN_SAMPLES);
    if (!(dt_sim > 0) || !(dt_meas > 0) || !(o->rate_hz >= 0))
        return fh_fail(err, FH_EXIT_BADINPUT, "compare: sample intervals and the rate must be positive");
    double dt = sig_common_dt(dt_sim, dt_meas, o->rate_hz);
    r->dt_s = dt;
    double *a = NULL, *b = NULL;
    int na = 0, nb = 0, rc = on_common_grid(sim, ns, dt_sim, dt, o->band_hz, &a, &na, err);
    if (!rc) rc = on_common_grid(meas, nm, dt_meas, dt, o->band_hz, &b, &nb, err);
    if (!rc && (na < SIG_COMPARE_MIN_SAMPLES || nb < SIG_COMPARE_MIN_SAMPLES))
        rc = fh_fail(err, FH_EXIT_BADINPUT, "compare: fewer than %d samples at the common rate %g Hz",
                     SIG_COMPARE_MIN_SAMPLES, 1 / dt);
    double kf = 0;
    if (!rc) {
        int kmin, kmax;
        lag_range(na, nb, dt, t0_sim, t0_meas, o, &kmin, &kmax);
        rc = sig_xcorr_lag(a, na, b, nb, kmin, kmax, &kf, &r->xcorr_max, err);
    }
    if (!rc) {
        r->lag_s = kf * dt + t0_sim - t0_meas;
        rc = align(a, na, t0_sim, b, nb, dt, kf, r, err);
    }
    if (!rc) rc = judge(r, o, err);
    free(a);
    free(b);
    if (rc) sig_compare_result_free(r);
    return rc;
}
