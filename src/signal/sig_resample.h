/* Resampling of a uniformly sampled record to another sample interval, so that a simulated
 * history (the transient's output step) and a measured one (the logger's rate) can be set
 * sample against sample. Plain arrays in and out; src/signal knows nothing of meshes.
 *
 * The method: when the new interval is longer (fewer samples), the record is first
 * low-passed below the new Nyquist frequency by sig_lowpass (zero-phase, sig_filter.h:
 * flat to 0.8 of the new Nyquist, a raised-cosine taper to zero at it), so nothing above
 * the new Nyquist folds back; then every new sample is interpolated from the old ones by a
 * band-limited (Hann-windowed sinc, SIG_SINC_HALF samples either side) kernel, with the
 * record's end-to-end linear trend taken out first and put back after, so the truncated
 * kernel sees no jump at the ends. The same interpolator evaluates a record at any
 * fractional sample position (sig_interp), which is how sig_compare shifts one record by a
 * sub-sample lag. */
#ifndef SIG_RESAMPLE_H
#define SIG_RESAMPLE_H
#include "util/fh_error.h"

/* Half-width of the interpolation kernel in input samples (the kernel has 2*SIG_SINC_HALF
 * taps). Its passband is flat to 2e-5 up to 0.9 of the input's Nyquist (tests/test_sig_resample.c). */
#define SIG_SINC_HALF 32

/* y[j] = x evaluated at the fractional sample position pos[j] (0 = x[0], n-1 = x[n-1]),
 * j < m, by the windowed-sinc kernel. Every pos must lie in [0, n-1]; n >= 2. y may be pos. */
int sig_interp(const double *x, int n, const double *pos, int m, double *y, fh_error *err);

/* The record x (n samples, interval dt_in, first sample at time 0) on the grid
 * t_j = j dt_out, j = 0 .. *ny-1, covering [0, (n-1) dt_in]. Low-passed below
 * 1/(2 dt_out) first when dt_out > dt_in (anti-aliasing); when dt_out equals dt_in (to
 * 1e-9 relative) the samples are copied. *y is malloc'ed (the caller frees it). */
int sig_resample(const double *x, int n, double dt_in, double dt_out, double **y, int *ny, fh_error *err);

/* The common sample interval of two records: rate_hz's interval when rate_hz > 0, else
 * the longer of the two intervals (the coarser record sets the band both resolve). */
double sig_common_dt(double dt_a, double dt_b, double rate_hz);
#endif
