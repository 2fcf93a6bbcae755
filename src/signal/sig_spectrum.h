/* Single-sided amplitude spectra of sampled signals and their peaks (FFTW3; plain arrays).
 * The record (n samples, interval dt) has its mean or linear trend removed, is multiplied by
 * a window w, zero-padded to nfft (a power of two >= pad * n) and transformed; the amplitude
 *     amp[k] = c_k |X_k| / sum(w),  c_0 = c_{nfft/2} = 1, else 2,
 * so that a sine of amplitude A at a bin centre shows as A with every window (the window's
 * coherent gain sum(w)/n is divided out). Windows (periodic, "DFT-even", over the n samples:
 * w_i = sum_k (-1)^k a_k cos(2 pi k i / n)): rect; Hann (a = 1/2, 1/2); flat-top, the 5-term
 * coefficients of Matlab's flattopwin (ANSI S1.11 / ISO 18431-1; docs/signal.md). Their
 * coherent gain is a_0 exactly. Peaks: local maxima whose prominence passes a threshold,
 * placed between bins by a parabola through the log amplitudes of three bins, then refined
 * in the continuous frequency: the frequency is where the Hann-windowed Fourier transform
 * of the record, X_hann(f), is largest (Newton on |X_hann(f)|^2; Hann's main lobe is narrow
 * and its side lobes fall fast, so neighbours and noise move it little, even when the
 * spectrum's own window is the broad flat-top), and the amplitude is the spectrum's window
 * evaluated there, scale |X_w(f)|, free of the scalloping loss between bins. Strongest
 * first. */
#ifndef SIG_SPECTRUM_H
#define SIG_SPECTRUM_H
#include "util/fh_error.h"

enum { SIG_WIN_RECT = 0, SIG_WIN_HANN = 1, SIG_WIN_FLATTOP = 2 };
enum { SIG_DETREND_NONE = 0, SIG_DETREND_MEAN = 1, SIG_DETREND_LINEAR = 2 };

typedef struct sig_spectrum_opts {
    int window;                   /* SIG_WIN_*; default (0) rect */
    int detrend;                  /* SIG_DETREND_*; default (0) none */
    int pad;                      /* nfft = smallest power of two >= pad * n; <= 1: >= n */
} sig_spectrum_opts;

typedef struct sig_spectrum {
    int n, nfft;                  /* samples used, transform length */
    int nf;                       /* bins: nfft/2 + 1, from 0 Hz to Nyquist */
    double df;                    /* bin spacing [Hz] = 1 / (nfft dt) */
    double *f, *amp;              /* nf frequencies [Hz] and amplitudes (units of x) */
    int window;                   /* as used */
    double coherent_gain;         /* sum(w) / n of the window used */
    double dt;                    /* sample interval [s] */
    double *xw;                   /* the detrended, windowed record (n), for sig_find_peaks */
    double scale;                 /* amp = scale * |X|: 2 / sum(w) */
    double *xh;                   /* the detrended record, Hann-windowed (n; may be xw) */
} sig_spectrum;

typedef struct sig_peak { double f_hz, amplitude; } sig_peak;

typedef struct sig_peak_opts {
    double prominence;            /* keep a peak whose prominence >= prominence * the largest
                                   * amplitude (0..1); 0: every local maximum */
    double fmin, fmax;            /* search band [Hz]; fmax <= 0: up to Nyquist */
} sig_peak_opts;

/* o may be NULL (rect, no detrend, no padding). */
int sig_spectrum_new(const double *x, int n, double dt, const sig_spectrum_opts *o, sig_spectrum **out,
                     fh_error *err);
void sig_spectrum_free(sig_spectrum *s);
/* Up to maxpeaks peaks into peaks[], strongest first; *npeaks how many. o may be NULL. */
int sig_find_peaks(const sig_spectrum *s, const sig_peak_opts *o, sig_peak *peaks, int maxpeaks, int *npeaks,
                   fh_error *err);
/* The window's n coefficients into w (SIG_WIN_*). */
int sig_window(int window, int n, double *w, fh_error *err);
/* Name of a window ("rect", "hann", "flattop") and its parse (-1 when unknown). */
const char *sig_window_name(int window);
int sig_window_parse(const char *s);
#endif
