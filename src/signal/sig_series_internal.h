/* Shared between the two readers of sig_series.h (CSV in sig_series.c, UFF 58 in
 * sig_uff58.c): allocation of a series, the number parse both use, unit names, and the
 * last step (units applied, options applied). Not part of the public API. */
#ifndef SIG_SERIES_INTERNAL_H
#define SIG_SERIES_INTERNAL_H
#include <stdio.h>
#include "signal/sig_series.h"

/* A series with ncol empty, named-later columns, each with room for cap samples. */
sig_series *sig_series_alloc(int ncol, int cap);
/* Grows every column to room for cap samples; 0 or -1 (out of memory). */
int sig_series_reserve(sig_series *s, int cap);
int sig_series_set_name(sig_series *s, int j, const char *name, size_t len);

/* Parses the characters [b, e) (blanks around allowed) as a number.
 * 0: ok; 1: empty; 2: not a number; 3: NaN or Inf. Fortran D exponents are read. */
enum { SIG_NUM_OK = 0, SIG_NUM_EMPTY = 1, SIG_NUM_TEXT = 2, SIG_NUM_NONFINITE = 3 };
int sig_parse_number(const char *b, const char *e, double *v);
/* Half a unit in the last digit of a number as printed in [b, e) ("1.25E-03": 5e-6). */
double sig_printed_ulp(const char *b, const char *e);
/* SIG_UNIT_G, SIG_UNIT_MS2 or SIG_UNIT_UNKNOWN for a unit label ("g", "m/s^2", "m/s²"...). */
int sig_unit_parse(const char *b, const char *e);

/* Applies o->unit (override) and converts g columns to m/s^2. */
void sig_series_apply_units(sig_series *s, const sig_read_opts *o);

/* The UFF 58 reader (sig_uff58.c); f positioned at the start. */
int sig_uff58_read(FILE *f, const char *path, const sig_read_opts *o, sig_series **out, fh_error *err);
/* 1 if the first non-blank line of the text starting at f is a UFF "-1" delimiter (rewinds). */
int sig_uff58_detect(FILE *f);
#endif
