/* Comparison of a simulated history with a measured one (DESIGN.md, `compare`): both on a
 * common sample interval (sig_resample.h, anti-aliased), aligned by cross-correlation,
 * and judged over the part where they overlap after alignment: main frequencies (the
 * strongest spectral peak of each, sig_spectrum.h), peak and RMS, the correlation
 * coefficient, the Sprague-Geers errors and the ISO 2631-1 Wk figures of each. Plain
 * arrays in, a struct out; src/signal knows nothing of cranes or meshes.
 *
 * Lag. The mean of each record goes out, r[k] = sum_i a[i+k] b[i] is computed for every k
 * by FFT (zero-padded to at least na + nb samples, so it is the linear, not the circular,
 * correlation), its largest value over the allowed k is refined by the parabola through
 * r[k-1], r[k], r[k+1] (vertex at k + (r[k-1] - r[k+1]) / (2 (r[k-1] - 2 r[k] + r[k+1]))),
 * and
 *     lag_s = k dt + t0_sim - t0_meas,
 * how much LATER the first (simulated) signal is than the second (measured) on their own
 * clocks: an event the measured record shows at its time t shows in the simulated one at
 * t + lag_s. The largest r, not the largest |r|: a record of the opposite sign (a sensor
 * mounted upside down) shows as a negative correlation, not as a shifted lag.
 *
 * Sprague-Geers (Geers 1984; Schwer, "Validation metrics for response histories",
 * Engineering with Computers 23 (2007), eqs. 1-3), with m the MEASURED and c the COMPUTED
 * (simulated) history over the aligned overlap:
 *     M = sqrt(sum c^2 / sum m^2) - 1,  P = acos(sum m c / sqrt(sum m^2 sum c^2)) / pi,
 *     C = sqrt(M^2 + P^2).
 * M > 0: the simulation is larger than the measurement. (Sums over equally spaced
 * samples: the integrals' dt cancels.) */
#ifndef SIG_COMPARE_H
#define SIG_COMPARE_H
#include "signal/sig_iso2631.h"
#include "signal/sig_spectrum.h"
#include "util/fh_error.h"

#define SIG_COMPARE_MAX_PEAKS 16
/* Fewest samples of a record and of the aligned overlap. */
#define SIG_COMPARE_MIN_SAMPLES 8

typedef struct sig_compare_opts {
    double rate_hz;        /* common sample rate [Hz]; 0: the lower of the two records' */
    double band_hz;        /* > 0: both low-passed (zero-phase) to band_hz before aligning */
    double max_lag_s;      /* > 0: |lag_s| at most this; 0: any lag that leaves an overlap
                            * of at least half the shorter record */
    int window;            /* SIG_WIN_* of the spectra (0: rect; the CLI's default is Hann) */
    int npeaks;            /* peaks kept per record, <= SIG_COMPARE_MAX_PEAKS; 0: 5 */
    double prominence;     /* peak prominence threshold (sig_peak_opts); 0: 0.05 */
} sig_compare_opts;

typedef struct sig_sprague_geers { double M, P, C; } sig_sprague_geers;

typedef struct sig_compare_result {
    double dt_s;                 /* the common sample interval */
    double lag_s;                /* see above */
    double xcorr_max;            /* r at the lag, divided by sqrt(sum a^2 sum b^2) (means out) */
    int n;                       /* samples of the aligned overlap */
    double *t, *sim, *meas;      /* the overlap: time on the simulated record's clock, the
                                  * simulated samples and the measured ones shifted by lag_s
                                  * (band-limited interpolation); owned, n each */
    sig_peak peaks_sim[SIG_COMPARE_MAX_PEAKS], peaks_meas[SIG_COMPARE_MAX_PEAKS];
    int npeaks_sim, npeaks_meas; /* strongest first */
    double f_main_sim_hz, f_main_meas_hz, f_diff_hz; /* strongest peaks; diff = sim - meas */
    double peak_sim, peak_meas;  /* largest magnitude over the overlap, signed */
    double rms_sim, rms_meas;
    double correlation;          /* Pearson's coefficient over the overlap */
    sig_sprague_geers sg;
    sig_iso2631_result iso_sim, iso_meas; /* Wk figures of each over the overlap */
} sig_compare_result;

/* Lag in samples (fractional) by which a is later than b, both at one interval, searched
 * over the whole lags kmin..kmax (kmin >= -(nb-1), kmax <= na-1). Means are removed.
 * *rnorm (may be NULL) gets r at the lag over sqrt(sum a^2 sum b^2). */
int sig_xcorr_lag(const double *a, int na, const double *b, int nb, int kmin, int kmax, double *lag,
                  double *rnorm, fh_error *err);

/* m: measured, c: computed (simulated), n samples each; NaN parts when sum m^2 or sum c^2
 * is 0. */
sig_sprague_geers sig_sprague_geers_of(const double *m, const double *c, int n);
/* Pearson's correlation coefficient (NaN when either is constant). */
double sig_correlation(const double *x, const double *y, int n);
/* The sample of largest magnitude, with its sign. */
double sig_peak_signed(const double *x, int n);

/* Compares sim (ns samples at dt_sim, first at t0_sim) with meas (nm at dt_meas, first at
 * t0_meas); o may be NULL. On success r owns its arrays (sig_compare_result_free). */
int sig_compare(const double *sim, int ns, double dt_sim, double t0_sim, const double *meas, int nm, double dt_meas,
                double t0_meas, const sig_compare_opts *o, sig_compare_result *r, fh_error *err);
void sig_compare_result_free(sig_compare_result *r);
#endif
