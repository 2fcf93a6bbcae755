/* `fehybrid modes MODEL.inp|CASE.toml [--nev N] [--shift S] [--block B] [--json] [-o DIR]`: natural
 * modes of a model. For an .inp, every *FREQUENCY step (its number of eigenvalues, range,
 * shift and boundary conditions; --nev and --shift override; no number but a highest
 * frequency: every mode up to it); with no such step, the
 * model's own boundary conditions and 10 modes (or --nev). For a CASE.toml, the case's FE
 * model (bridge with the hoist hung on it) and the case's [structure] nev.
 * S is in Hz^2 (cycles/time squared), as the shift of Abaqus' *FREQUENCY.
 *
 * Prints a table (or with --json one JSON document, DESIGN.md's `modes` contract plus
 * checks and timings). With -o DIR writes modes.csv, modes.vtu (every mode shape as a
 * point field mode_001, ... that ParaView can animate) and summary.json; further
 * *FREQUENCY steps write stepN_modes.csv / .vtu. */
#include "case/case.h"
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "pipeline/output/modes_output.h"
#include "fem/reader/fem_inp.h"
#include "pipeline/study/case_model.h"
#include "pipeline/study/modes.h"
#include "util/json.h"
#include "util/outfile.h"
#include "util/progress.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *usage =
    "fehybrid modes MODEL.inp|CASE.toml [--nev N] [--shift S_HZ2] [--block B] [--lumped-mass] [--ordering NAME] [--ooc] [--scratch DIR] [--json] [-o DIR]";
static const char *help =
    "Natural modes (Lanczos, shift-invert) of an .inp (each *FREQUENCY step, else its own\n"
    "boundary conditions) or of a case's bridge with the hoist hung on it. Frequencies in Hz,\n"
    "effective masses in kg.\n"
    "\n"
    "options:\n"
    "  --nev N         number of modes (default: the *FREQUENCY step's, a case's\n"
    "                  structure.nev, else 10)\n"
    "  --shift S_HZ2   spectral shift in Hz^2, as Abaqus' *FREQUENCY (default: the step's, else 0)\n"
    "  --block B       Lanczos block size, right-hand sides per solve (default 4, and 8 from 21\n"
    "                  modes on; 1: single-vector Lanczos)\n"
    "  --lumped-mass   lumped instead of consistent mass matrices (default consistent)\n"
    CLI_ORDERING_HELP
    "  --ooc           factorise out of core (MUMPS, the factor in files on disk; docs/ooc.md).\n"
    "                  Default: in core, and out of core by itself (with a note on stderr) when\n"
    "                  the in-core factor will not fit the memory available and the out-of-core\n"
    "                  one will\n"
    "  --scratch DIR   folder for the out-of-core factor files (default $FEHYBRID_SCRATCH, else\n"
    "                  $TMPDIR, else /tmp); a private fehybrid-ooc-XXXXXX folder is made there and\n"
    "                  removed at the end, on an error and on SIGINT/SIGTERM\n"
    "  -o DIR          write DIR/modes.csv, modes.vtu (mode shapes for ParaView), summary.json\n"
    "                  (default: nothing written)\n"
    "  --json          print one JSON document on stdout, nothing else there\n"
    "  -h, --help      this text\n"
    "MPI build (make MPI=1): mpirun -np K build-mpi/fehybrid modes ... factorises across the\n"
    "ranks (docs/mpi.md).\n";

typedef struct args {
    const char *model, *dir;
    int nev, json, has_shift, lumped_mass, block, ooc;
    const char *scratch;
    double shift_hz2;
    fem_factor_options fo;   /* the factorisations' options, handed to the modes */
    int ordering_given;      /* --ordering, over the case's */
} args;

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    a->fo = (fem_factor_options)FEM_FACTOR_DEFAULTS;
    if (cli_help(argc, argv, usage, help)) return -1;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--json")) a->json = 1;
        else if (!strcmp(s, "--lumped-mass")) a->lumped_mass = 1;
        else if (!strcmp(s, "--ooc")) a->ooc = 1;
        else if (!strcmp(s, "--nev") || !strcmp(s, "--shift") || !strcmp(s, "--block") || !strcmp(s, "-o") ||
                 !strcmp(s, "--ordering") || !strcmp(s, "--scratch")) {
            if (i + 1 >= argc) return cli_usage(usage, "modes: %s needs a value", s);
            const char *v = argv[++i];
            if (!strcmp(s, "-o")) a->dir = v;
            else if (!strcmp(s, "--scratch")) {
                struct stat sb;
                if (stat(v, &sb) != 0 || !S_ISDIR(sb.st_mode))
                    return cli_usage(usage, "modes: --scratch '%s': not an existing folder", v);
                a->scratch = v;
            }
            else if (!strcmp(s, "--ordering")) {
                if (cli_set_ordering(usage, "modes", v, &a->fo)) return FH_EXIT_BADINPUT;
                a->ordering_given = 1;
            }
            else if (!strcmp(s, "--nev")) {
                if (cli_parse_int(v, &a->nev) || a->nev < 1)
                    return cli_usage(usage, "modes: --nev '%s': a whole number of modes >= 1 expected", v);
            } else if (!strcmp(s, "--block")) {
                if (cli_parse_int(v, &a->block) || a->block < 1 || a->block > 64)
                    return cli_usage(usage, "modes: --block '%s': a whole number from 1 to 64 expected", v);
            } else {
                if (cli_parse_double(v, &a->shift_hz2) || !isfinite(a->shift_hz2))
                    return cli_usage(usage, "modes: --shift '%s': a number (Hz^2) expected", v);
                a->has_shift = 1;
            }
        } else if (s[0] == '-' && s[1]) return cli_usage(usage, "modes: unknown option '%s'", s);
        else if (a->model) return cli_usage(usage, "modes: more than one model ('%s')", s);
        else a->model = s;
    }
    if (!a->model) return cli_usage(usage, "modes: no model given");
    return 0;
}

static int load_model(args *a, fem_model **m, int *case_nev, fh_error *err)
{
    *case_nev = 0;
    if (cli_ends_with(a->model, ".toml")) {
        fh_case c;
        int rc = fh_case_load(a->model, &c, err);
        if (rc) return rc;
        *case_nev = c.structure.nev;
        cli_case_ordering(c.structure.ordering, a->ordering_given, &a->fo);
        return pipeline_case_fe_model(a->model, &cli_warn_stderr, m, err);
    }
    return fem_inp_read(a->model, &cli_warn_stderr, m, err);
}

int cmd_modes(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc) return rc < 0 ? 0 : rc;   /* -1: help was printed */
    fh_error err;
    fh_error_clear(&err);
    fem_model *m = NULL;
    int case_nev = 0;
    rc = load_model(&a, &m, &case_nev, &err);
    if (rc) return cli_report(&err);
    cli_factor_ooc_options(&a.fo, a.ooc, a.scratch, a.nev ? a.nev : case_nev ? case_nev : 20, a.block);
    pipeline_modes_request req = { .nev = a.nev, .has_shift = a.has_shift, .shift_hz2 = a.shift_hz2,
                                   .lumped_mass = a.lumped_mass, .quiet = a.json, .block = a.block,
                                   .factor_opts = &a.fo };
    pipeline_modes *an = NULL;
    int nan = 0;
    rc = pipeline_modes_of_model(m, &req, case_nev, &an, &nan, &err);
    if (!rc && a.dir) rc = modes_write_outputs(a.dir, m, an, nan, &err);
    if (!rc && a.json) {
        char *buf = NULL;
        size_t len = 0;
        FILE *mem = open_memstream(&buf, &len);
        int nonfinite = 0;
        if (!mem) rc = fh_fail(&err, FH_EXIT_FAILED, "out of memory");
        else {
            modes_json_doc(mem, m, an, nan, &nonfinite);
            fclose(mem);
            if (nonfinite) rc = fh_fail(&err, FH_EXIT_FAILED, "modes: a result is not a finite number");
            else fwrite(buf, 1, len, stdout);
        }
        free(buf);
    } else if (!rc) {
        for (int i = 0; i < nan; i++) modes_print_text(stdout, &an[i]);
        if (a.dir) printf("wrote %s/modes.csv, modes.vtu, summary.json\n", a.dir);
    }
    pipeline_modes_free(an, nan);
    fem_model_free(m);
    return rc ? cli_report(&err) : 0;
}
