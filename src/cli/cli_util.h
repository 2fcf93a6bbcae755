/* Small helpers shared by the subcommands: reporting errors, usage errors, and the
 * warning sink that prints to standard error. */
#ifndef FH_CLI_UTIL_H
#define FH_CLI_UTIL_H
#include "util/fh_error.h"

/* Prints "fehybrid: MSG" on stderr and returns err->code (1 if unset). */
int cli_report(const fh_error *err);
/* Prints "fehybrid CMD: MSG" and the usage line on stderr, returns 2. */
int cli_usage(const char *usage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A warning sink printing "fehybrid: warning: MSG" on stderr. */
extern const fh_warn_sink cli_warn_stderr;
/* 1 if s ends with suffix (case-insensitive). */
int cli_ends_with(const char *s, const char *suffix);
/* Parses a whole string as a double / int; returns 0 on success. */
int cli_parse_double(const char *s, double *v);
int cli_parse_int(const char *s, int *v);
/* --ordering NAME (amd, metis, nesdis, best): sets the sparse factorisations' ordering for
 * the rest of the run; returns 0, or a usage error (2) naming cmd. */
int cli_set_ordering(const char *usage, const char *cmd, const char *name);
/* A case's [structure] ordering (1 amd, 2 metis, 3 nesdis, 4 best; 0 not given), unless
 * --ordering was given. */
void cli_case_ordering(int index);
/* The help text of --ordering, for the subcommands' -h. */
extern const char *const cli_ordering_help;
#endif
