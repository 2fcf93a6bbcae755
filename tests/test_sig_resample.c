/* Resampling (src/signal/sig_resample.h) against closed forms: a sine below the new
 * Nyquist frequency comes out as the same sine sampled on the new grid; one above it
 * (which plain decimation would fold down into the band) is removed; upsampling and the
 * fractional-position interpolator reproduce a sine to the accuracy the header states. */
#include "signal/sig_resample.h"
#include "testlib.h"
#include "util/fh_math.h"
#include <stdlib.h>

static double *sine(int n, double dt, double f, double ph)
{
    double *x = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) x[i] = sin(2 * FH_PI * f * i * dt + ph);
    return x;
}

/* Largest |y[j] - sin(2 pi f j dt + ph)| over the samples at least `edge` s from either end. */
static double max_dev(const double *y, int n, double dt, double f, double ph, double edge)
{
    double e = 0;
    for (int j = 0; j < n; j++) {
        double t = j * dt;
        if (t < edge || t > (n - 1) * dt - edge) continue;
        double d = fabs(y[j] - sin(2 * FH_PI * f * t + ph));
        if (d > e) e = d;
    }
    return e;
}

static double rms_inside(const double *y, int n, double dt, double edge)
{
    double s = 0;
    int m = 0;
    for (int j = 0; j < n; j++) {
        double t = j * dt;
        if (t < edge || t > (n - 1) * dt - edge) continue;
        s += y[j] * y[j];
        m++;
    }
    return m ? sqrt(s / m) : NAN;
}

int main(void)
{
    test_plan(8);
    fh_error err = { 0 };
    const double dt = 1e-3, dt2 = 5e-3;   /* 1 kHz down to 200 Hz: new Nyquist 100 Hz */
    const int n = 4001;                   /* 4 s */
    double *y = NULL;
    int ny = 0;

    double *x = sine(n, dt, 40, 0.3);
    int rc = sig_resample(x, n, dt, dt2, &y, &ny, &err);
    test_check(!rc && ny == 801, "1 kHz to 200 Hz gives floor(span/dt)+1 samples", "rc %d, %d samples", rc, ny);
    double e = rc ? NAN : max_dev(y, ny, dt2, 40, 0.3, 0.2);
    test_check(e < 1e-3, "a 40 Hz sine (below the new 100 Hz Nyquist) is kept", "max deviation %.2e", e);
    free(x);
    free(y);

    const double above[2] = { 110, 300 };   /* 110 Hz would fold to 90 Hz, 300 Hz to 100 Hz */
    for (int k = 0; k < 2; k++) {
        x = sine(n, dt, above[k], 0.7);
        rc = sig_resample(x, n, dt, dt2, &y, &ny, &err);
        double r = rc ? NAN : rms_inside(y, ny, dt2, 0.2);
        char name[96];
        snprintf(name, sizeof name, "a %g Hz sine (above the new Nyquist) is removed", above[k]);
        test_check(r < 1e-3, name, "RMS left %.2e of 0.707", r);
        free(x);
        free(y);
    }

    /* upsampling 500 Hz -> 1 kHz of a 180 Hz sine (0.72 of the old Nyquist) */
    x = sine(2001, 2e-3, 180, 0.1);
    rc = sig_resample(x, 2001, 2e-3, 1e-3, &y, &ny, &err);
    e = rc ? NAN : max_dev(y, ny, 1e-3, 180, 0.1, 0.2);
    test_check(!rc && ny == 4001 && e < 1e-4, "upsampling 500 Hz to 1 kHz keeps a 180 Hz sine", "%d samples, max deviation %.2e", ny, e);
    free(x);
    free(y);

    /* the interpolator at fractional positions, a sine at 0.9 of Nyquist */
    x = sine(3000, 1.0, 0.45, 0.2);
    double pos[500], v[500];
    for (int j = 0; j < 500; j++) pos[j] = 1000 + j * 1.731 + 0.37;
    rc = sig_interp(x, 3000, pos, 500, v, &err);
    e = 0;
    for (int j = 0; j < 500 && !rc; j++) e = fmax(e, fabs(v[j] - sin(2 * FH_PI * 0.45 * pos[j] + 0.2)));
    test_check(!rc && e < 1e-4, "windowed-sinc interpolation at 0.9 Nyquist within 1e-4", "max deviation %.2e", e);
    free(x);

    test_check(sig_common_dt(1e-3, 2e-3, 0) == 2e-3 && sig_common_dt(1e-3, 2e-3, 250) == 1.0 / 250,
               "common interval: the coarser record's, or the asked rate's", NULL);
    double p1 = 5;
    rc = sig_interp(v, 3, &p1, 1, v, &err);
    test_check(rc == FH_EXIT_BADINPUT, "a position outside the record is refused", "rc %d: %s", rc, err.msg);
    return test_summary();
}
