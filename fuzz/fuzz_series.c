/* libFuzzer target: the time-series reader (CSV and UFF 58, src/signal/sig_series.h) and
 * the spectrum of what it accepts. Any input must end in a series or a clean
 * FH_EXIT_BADINPUT with a message; a crash, a leak, undefined behaviour, a hang or a
 * non-finite sample passed on is a finding. The reader takes a path, so each input is
 * written to a file first. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "signal/sig_series.h"
#include "signal/sig_spectrum.h"

static char path[64];

static void fail_if(int bad, const char *what)
{
    if (bad) { fprintf(stderr, "fuzz_series: %s\n", what); abort(); }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!path[0]) snprintf(path, sizeof path, "/tmp/fuzz_series_%ld.csv", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    sig_series *s = NULL;
    fh_error err = { 0, "" };
    if (sig_series_read(path, NULL, &s, &err)) {
        fail_if(err.msg[0] == 0, "reader failed without a message");
        return 0;
    }
    fail_if(!s || s->n < SIG_MIN_SAMPLES || !(s->dt > 0) || !isfinite(s->dt), "accepted a series without samples or step");
    for (int c = 0; c < s->ncol; c++)
        for (int i = 0; i < s->n; i++) fail_if(!isfinite(s->col[c][i]), "accepted a non-finite sample");
    if (s->ncol > 0 && s->n <= 1 << 16) {
        sig_spectrum_opts o = { SIG_WIN_HANN, SIG_DETREND_MEAN, 1 };
        sig_spectrum *sp = NULL;
        err = (fh_error){ 0, "" };
        if (sig_spectrum_new(s->col[0], s->n, s->dt, &o, &sp, &err) == 0) {
            sig_peak pk[8];
            int np = 0;
            err = (fh_error){ 0, "" };
            if (sig_find_peaks(sp, NULL, pk, 8, &np, &err) == 0)
                for (int k = 0; k < np; k++) fail_if(!isfinite(pk[k].f_hz) || !isfinite(pk[k].amplitude), "non-finite peak");
            sig_spectrum_free(sp);
        } else {
            fail_if(err.msg[0] == 0, "spectrum failed without a message");
        }
    }
    sig_series_free(s);
    return 0;
}
