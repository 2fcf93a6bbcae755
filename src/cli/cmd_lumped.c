/* `fehybrid lumped CASE.toml [-o DIR] [--json] [--set TABLE.KEY=VALUE ...]`: the hoist
 * model alone. --json prints only the JSON document on stdout; -o DIR writes lumped.csv
 * and summary.json; --set overrides one case key (repeatable), as a sweep would. */
#include <stdio.h>
#include <string.h>
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/lumped_output.h"
#include "pipeline/hoist.h"

static const char *usage = "fehybrid lumped CASE.toml [-o DIR] [--json] [--set TABLE.KEY=VALUE ...]";

int cmd_lumped(int argc, char **argv)
{
    const char *case_path = NULL, *dir = NULL;
    const char *sets[64];
    int json = 0, nsets = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "-o") || !strcmp(argv[i], "--set")) {
            if (i + 1 >= argc) return cli_usage(usage, "lumped: %s needs a value", argv[i]);
            if (argv[i][1] == 'o') dir = argv[++i];
            else if (nsets < 64) sets[nsets++] = argv[++i];
            else return cli_usage(usage, "lumped: too many --set options");
        } else if (argv[i][0] == '-' && argv[i][1]) return cli_usage(usage, "lumped: unknown option '%s'", argv[i]);
        else if (!case_path) case_path = argv[i];
        else return cli_usage(usage, "lumped: more than one case file ('%s')", argv[i]);
    }
    if (!case_path) return cli_usage(usage, "lumped: no case file given");
    static fh_case c;
    fh_error err = { 0, "" };
    if (fh_case_load(case_path, &c, &err)) return cli_report(&err);
    for (int k = 0; k < nsets; k++)
        if (fh_case_override(&c, sets[k], &err)) return cli_report(&err);
    fh_case_warn(&c, &cli_warn_stderr);
    pipeline_hoist r;
    int rc = pipeline_hoist_stage(&c, json, &cli_warn_stderr, &r, &err);
    if (rc) { pipeline_hoist_free(&r); return cli_report(&err); }
    if (dir && lumped_report_write_dir(dir, &c, &r, &err)) { pipeline_hoist_free(&r); return cli_report(&err); }
    if (json) {
        json_writer w;
        json_init(&w, stdout);
        json_begin_object(&w);
        lumped_report_json(&w, &c, &r);
        json_end_object(&w);
        json_finish(&w);
        if (w.nonfinite) fprintf(stderr, "fehybrid lumped: warning: %d non-finite values written as null\n", w.nonfinite);
    } else {
        lumped_report_print(stdout, &c, &r);
        if (dir) printf("lumped: wrote %s/lumped.csv and %s/summary.json\n", dir, dir);
    }
    pipeline_hoist_free(&r);
    return 0;
}
