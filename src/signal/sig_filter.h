/* Filters for sampled signals (plain arrays; src/signal knows nothing of meshes or hoists).
 * sig_lowpass: zero-phase low-pass through the FFT (FFTW3): the signal, with its linear
 * trend taken out and put back, zero-padded to twice its length (no wrap-around), its
 * spectrum kept below f_pass, tapered by a raised cosine to zero at f_stop, and transformed
 * back. What an accelerometer's anti-aliasing filter does to a record, without a phase lag,
 * so that two histories can be compared in the band both resolve. */
#ifndef SIG_FILTER_H
#define SIG_FILTER_H
#include "util/fh_error.h"

/* y (n samples, may be x) = x low-passed; dt the sample interval [s]; 0 < f_pass <= f_stop. */
int sig_lowpass(const double *x, int n, double dt, double f_pass, double f_stop, double *y, fh_error *err);
#endif
