/* See sig_filter.h. */
#include "signal/sig_filter.h"
#include "util/fh_math.h"
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int sig_lowpass(const double *x, int n, double dt, double f_pass, double f_stop, double *y, fh_error *err)
{
    if (n < 2 || !(dt > 0) || !(f_pass > 0) || !(f_stop >= f_pass))
        return fh_fail(err, FH_EXIT_BADINPUT, "low-pass: need n >= 2, dt > 0, 0 < f_pass <= f_stop");
    /* the linear trend through the end points goes out, so the padded record has no jump */
    double a = x[0], b = (x[n - 1] - x[0]) / (n - 1);
    int m = 2 * n, nc = m / 2 + 1;
    double *buf = fftw_malloc(sizeof(double) * (size_t)m);
    fftw_complex *spec = fftw_malloc(sizeof(fftw_complex) * (size_t)nc);
    if (!buf || !spec) { fftw_free(buf); fftw_free(spec); return fh_fail(err, FH_EXIT_FAILED, "out of memory"); }
    fftw_plan fwd = fftw_plan_dft_r2c_1d(m, buf, spec, FFTW_ESTIMATE);
    fftw_plan inv = fftw_plan_dft_c2r_1d(m, spec, buf, FFTW_ESTIMATE);
    for (int i = 0; i < n; i++) buf[i] = x[i] - (a + b * i);
    memset(buf + n, 0, sizeof(double) * (size_t)(m - n));
    fftw_execute(fwd);
    double df = 1.0 / (m * dt);
    for (int k = 0; k < nc; k++) {
        double f = k * df, w;
        if (f <= f_pass) w = 1;
        else if (f >= f_stop) w = 0;
        else w = 0.5 * (1 + cos(FH_PI * (f - f_pass) / (f_stop - f_pass)));
        spec[k][0] *= w / m;
        spec[k][1] *= w / m;
    }
    fftw_execute(inv);
    for (int i = 0; i < n; i++) y[i] = buf[i] + a + b * i;
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
    fftw_free(buf);
    fftw_free(spec);
    return 0;
}
