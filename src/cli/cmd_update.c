/* `fehybrid update CASE.toml`: FE model updating from measured modes (pipeline/identify/update.h,
 * docs/update.md). Parses the options, runs the fit, writes the output folder at once
 * (util/outdir.h) and prints the before/after table or the JSON document. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "case/case.h"
#include "cli/cli_util.h"
#include "cli/commands.h"
#include "pipeline/identify/sensors.h"
#include "pipeline/identify/update.h"
#include "signal/sig_mac.h"
#include "util/outdir.h"
#include "util/outfile.h"

static const char *usage = "fehybrid update CASE.toml [-o DIR] [--json] [--check-gradient]";

static const char *help =
    "FE model updating: the scales of the case's [update] parameters (shell thickness per ELSET,\n"
    "Young's modulus per material, *MASS and *SPRING per ELSET) fitted so that the model's natural\n"
    "frequencies (and, with update.mac_weight, their shapes at the sensors) meet the measured ones\n"
    "(an oma.json or a CSV with a column f_hz), by bounded Levenberg-Marquardt with analytic\n"
    "eigenvalue and shape sensitivities; Rayleigh alpha, beta fitted to measured damping ratios\n"
    "when the modes carry them (update.damping). See docs/update.md.\n"
    "\n"
    "-o DIR            write DIR/updated.inp (the deck with the fitted values), DIR/updated.toml\n"
    "                  (the case pointing at it: `fehybrid DIR/updated.toml` runs the study on\n"
    "                  the updated model) and DIR/update.json; default out/update\n"
    "--json            print update.json on stdout: parameters {name: scale}, parameter_details[],\n"
    "                  frequencies_before_hz[], frequencies_after_hz[], frequencies_measured_hz[],\n"
    "                  mac[] and mac_before[] (paired, null without measured shapes), fe_modes[],\n"
    "                  left_out[] (measured modes like no FE mode, not fitted), iterations,\n"
    "                  converged, objective_terms, damping, singular_values[], sensitivities,\n"
    "                  unidentifiable[], gradient_check, gradient_check_mac, cost\n"
    "--check-gradient  compare the analytic frequency (and MAC) sensitivities with central differences\n"
    "                  (two more modes runs per parameter) at the start\n"
    "Exit status: 0 ok, 1 failed, 2 bad input (a parameter with no effect on any measured mode\n"
    "included).\n";

static void print_table(const fh_case *c, const update_result *r)
{
    printf("update: %d iterations, %s; objective %.4g -> %.4g\n", r->iterations,
           r->converged ? "converged" : "not converged (update.max_iterations reached)", r->objective_before,
           r->objective_after);
    printf("%-20s %-10s %-20s %10s %14s %s\n", "parameter", "kind", "target", "scale", "value", "");
    for (int k = 0; k < r->np; k++)
        printf("%-20s %-10s %-20s %10.6f %14.6g %s\n", c->update.par[k].name, c->update.par[k].kind,
               c->update.par[k].target, r->scale[k], r->value[k], r->unidentifiable[k] ? "unidentifiable: not fitted" : "");
    printf("%5s %12s %12s %12s %8s %10s %9s\n", "mode", "measured_hz", "before_hz", "after_hz", "error", "MAC_before",
           "MAC_after");
    for (int i = 0; i < r->nm; i++) {
        printf("%5d %12.6g %12.6g %12.6g %7.3f%%", i + 1, r->f_meas[i], r->f_before[i], r->f_after[i],
               100 * (r->f_after[i] - r->f_meas[i]) / r->f_meas[i]);
        if (isfinite(r->mac[i])) printf(" %10.4f %9.4f\n", r->mac_before[i], r->mac[i]);
        else printf(" %10s %9s\n", "-", "-");
    }
    if (r->mac_weight > 0)
        printf("objective terms: frequencies %.4g -> %.4g, (1 - MAC)^2 x %g: %.4g -> %.4g\n", r->obj_f[0], r->obj_f[1],
               r->mac_weight, r->obj_mac[0], r->obj_mac[1]);
    if (r->has_damping)
        printf("damping: Rayleigh alpha = %.6g 1/s, beta = %.6g s fitted to the measured ratios (rms error %.3g)\n",
               r->alpha[1], r->beta[1], r->damping_rms);
}

static void say_unidentifiable(const fh_case *c, const update_result *r)
{
    for (int l = 0; l < r->nleft; l++)
        fh_warn(&cli_warn_stderr, "%s: measured mode %d (%g Hz) is like no FE mode (its largest MAC, %.3f with FE "
                "mode %d, is below %g): left out of the fit (a spurious pole, a motion the model lacks, or a mode "
                "above the update.nev computed)", c->update.measured, r->left_mode[l] + 1, r->left_f_hz[l],
                r->left_mac[l], r->left_fe[l] + 1, SIG_MAC_PAIR_MIN);
    for (int k = 0; k < r->np; k++)
        if (r->unidentifiable[k])
            fh_warn(&cli_warn_stderr, "update.parameters.%s (%s of %s): the measured modes cannot determine it "
                    "(the sensitivity matrix's singular values fall below %g of the largest with it): kept at its "
                    "initial scale %g, not fitted", c->update.par[k].name, c->update.par[k].kind,
                    c->update.par[k].target, c->update.svd_tolerance, c->update.par[k].initial);
}

static int print_json(const char *dir)
{
    char p[4200];
    FILE *f = fopen(fh_path_join(p, sizeof p, dir, "update.json"), "r");
    if (!f) return 1;
    char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) fwrite(buf, 1, n, stdout);
    fclose(f);
    return 0;
}

static int run(const char *path, const char *dir, int json, const update_opts *o)
{
    fh_error err = { 0 };
    fh_case *c = malloc(sizeof *c);
    update_measured ms = { 0 };
    update_result r = { 0 };
    fh_outdir od;
    int rc = !c ? fh_fail(&err, FH_EXIT_FAILED, "out of memory") : fh_case_load(path, c, &err), begun = 0;
    if (!rc && !c->update.present)
        rc = fh_fail(&err, FH_EXIT_BADINPUT, "%s: no [update] table: it names the parameters and the measured "
                     "modes (docs/update.md)", path);
    if (!rc && c->measured.nsensors) {   /* placed on the deck before any modes run */
        rc = sensors_place_file(c->structure.mesh, c->measured.sensors, c->measured.nsensors, &cli_warn_stderr, &err);
        if (rc) fh_error_prefix(&err, "%s: ", path);
        else cli_say_sensors(c->measured.sensors, c->measured.nsensors, c->structure.mesh);
    }
    if (!rc) rc = update_measured_read_sensors(c->update.measured, c->measured.sensors, c->measured.nsensors, &ms, &err);
    if (!rc) rc = update_run(c, &ms, o, &r, &cli_warn_stderr, &err);
    if (!rc) say_unidentifiable(c, &r);
    if (!rc && !(rc = fh_outdir_begin(&od, dir, &err))) begun = 1;
    if (!rc) rc = update_write(c, &ms, &r, od.work, &err);
    if (!rc) rc = fh_outdir_commit(&od, &err);
    else if (begun) fh_outdir_abort(&od);
    if (!rc && isfinite(r.gradient_check))
        fprintf(stderr, "fehybrid: gradient check: analytic against central differences, largest relative "
                "difference %.3g\n", r.gradient_check);
    if (!rc && isfinite(r.gradient_check_mac))
        fprintf(stderr, "fehybrid: gradient check of the MACs: largest relative difference %.3g\n", r.gradient_check_mac);
    if (!rc) {
        if (json) print_json(dir);
        else print_table(c, &r);
    }
    update_result_free(&r);
    update_measured_free(&ms);
    free(c);
    return rc ? cli_report(&err) : 0;
}

int cmd_update(int argc, char **argv)
{
    if (cli_help(argc, argv, usage, help)) return 0;
    const char *path = NULL, *dir = "out/update";
    int json = 0;
    update_opts o = { .check_gradient = 0 };
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-o")) {
            if (i + 1 >= argc) return cli_usage(usage, "update: -o needs a folder");
            dir = argv[++i];
        } else if (!strcmp(argv[i], "--json")) json = 1;
        else if (!strcmp(argv[i], "--check-gradient")) o.check_gradient = 1;
        else if (argv[i][0] == '-') return cli_usage(usage, "update: unknown option %s", argv[i]);
        else if (path) return cli_usage(usage, "update: one case only (got %s and %s)", path, argv[i]);
        else path = argv[i];
    }
    if (!path) return cli_usage(usage, "update: no case given");
    return run(path, dir, json, &o);
}
