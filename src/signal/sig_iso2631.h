/* Whole-body vibration of the crane operator after ISO 2631-1:1997: the frequency weighting
 * Wk (vertical, z-axis, seated/standing/recumbent) of its Annex A, and the three figures
 * the standard evaluates a weighted acceleration by: the weighted RMS a_w (its 6.1), the
 * maximum transient vibration value MTVV, the largest running RMS over tau = 1 s with
 * linear integration (6.3.1, eq. 2), and the vibration dose value
 * VDV = (integral of a_w^4 dt)^(1/4) (6.3.2). Plain arrays; src/signal knows no cranes.
 *
 * Wk is the product of four analog transfer functions (s = j 2 pi f, w_i = 2 pi f_i):
 *   band limiting  Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)          high-pass, f1 = 0.4 Hz
 *                  Hl = w2^2 / (s^2 + w2 s / Q2 + w2^2)          low-pass,  f2 = 100 Hz
 *                  (2nd-order Butterworth, Q1 = Q2 = 1/sqrt 2)
 *   a-v transition Ht = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)   f3 = f4 = 12.5 Hz, Q4 = 0.63
 *   upward step    Hs = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)
 *                       f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91
 *                  (gain (f5/f6)^2 = 0.50 at 0 Hz rising to 1 above f6: written with its
 *                  numerator and denominator normalised to 1 at 0 Hz, the step would be 2
 *                  above f6 and every Wk factor twice ISO 2631-1's Table 3)
 * (parameters: ISO 2631-1:1997 Annex A, Table A.1; the same in ISO 8041:2005 Table 3.1 as
 * quoted in the Larson Davis HVM200 reference manual, p. 3-16; docs/compare.md).
 *
 * Implementation: in the frequency domain by FFT (FFTW3), not by a bilinear-transformed
 * IIR cascade. The record, zero-padded by SIG_WK_PAD_S seconds so that the weighting's
 * impulse response (its slowest part, the 0.4 Hz high-pass, decays as exp(-1.78 t)) does
 * not wrap round onto the start, is transformed, each bin is multiplied by the complex
 * analog Wk(j 2 pi f), and transformed back. Why: the result is the analog filter's
 * response (magnitude and phase, so the same causal filter a weighting meter has) at
 * every frequency below Nyquist at any sample rate, with no frequency warping; a bilinear
 * IIR cannot place the 100 Hz band limit at all when a record is sampled at 200 Hz or
 * less (a coarse transient step) and bends the response near Nyquist above. The cost is
 * that of one spectrum of the record. */
#ifndef SIG_ISO2631_H
#define SIG_ISO2631_H
#include "util/fh_error.h"

/* Zero padding of the weighting filter [s] (see above: exp(-1.78 * 10) < 2e-8). */
#define SIG_WK_PAD_S 10.0
/* Integration time of the running RMS whose maximum is the MTVV [s] (ISO 2631-1 6.3.1). */
#define SIG_MTVV_TAU_S 1.0

/* Wk(j 2 pi f) of Annex A: real and imaginary parts (either pointer may be NULL). */
void sig_wk_response(double f_hz, double *re, double *im);
/* |Wk(j 2 pi f)|. */
double sig_wk_gain(double f_hz);

/* y (n samples, may be x) = x weighted by Wk; dt the sample interval [s]. The record is
 * taken as at rest before its first sample (what a meter started then would show). */
int sig_wk_filter(const double *x, int n, double dt, double *y, fh_error *err);

/* Figures of a weighted acceleration aw (n samples at dt; units of aw, so m/s^2 in,
 * a_w and MTVV in m/s^2, VDV in m/s^1.75). */
double sig_rms(const double *x, int n);
/* sqrt(sum x^2 dt / tau) over every window of round(tau/dt) samples, the largest; a record
 * shorter than tau gives sig_rms of the whole record. */
double sig_running_rms_max(const double *x, int n, double dt, double tau_s);
/* (sum x^4 dt)^(1/4). */
double sig_vdv(const double *x, int n, double dt);

typedef struct sig_iso2631_result {
    double a_w;        /* weighted RMS [m/s^2] */
    double mtvv;       /* largest 1 s running RMS of the weighted record [m/s^2] */
    double vdv;        /* vibration dose value [m/s^1.75] */
    double crest;      /* peak |a_w(t)| / a_w (6.2.1: the basic method suffices below 9) */
    double duration_s; /* n dt */
} sig_iso2631_result;

/* Weights x (an acceleration [m/s^2], n samples at dt) by Wk and evaluates it. */
int sig_iso2631_wk(const double *x, int n, double dt, sig_iso2631_result *r, fh_error *err);
#endif
