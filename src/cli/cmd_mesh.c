/* `fehybrid mesh bridge [--preset coarse|medium|full] [--param KEY=VALUE]... [-o FILE.inp]`:
 * writes the paper's bridge crane as an .inp (to standard output without -o). */
#include <stdio.h>
#include <string.h>
#include "cli/commands.h"
#include "cli/cli_util.h"
#include "mesh/mesh_bridge.h"

static const char *usage =
    "fehybrid mesh bridge [--preset coarse|medium|full] [--param KEY=VALUE]... [-o FILE.inp]";
static const char *help =
    "Writes the paper's 20 m single-girder bridge crane as an Abaqus-style .inp (shells,\n"
    "supports of its Fig. 3, probe sets S, S1, S2, the TROLLEY set the hoist hangs from).\n"
    "\n"
    "options:\n"
    "  --preset P        coarse, medium or full: mesh density (default coarse)\n"
    "  --param KEY=VALUE one geometry or mesh parameter (repeatable; list below)\n"
    "  -o FILE.inp       output file (default: standard output)\n"
    "  -h, --help        this text\n"
    "\n"
    "parameters (coarse defaults, SI units):\n";

static int apply_param(mesh_bridge_params *p, const char *kv, fh_error *err)
{
    char key[64];
    const char *eq = strchr(kv, '=');
    if (!eq || eq == kv || (size_t)(eq - kv) >= sizeof key)
        return fh_fail(err, FH_EXIT_BADINPUT, "--param %s: expected KEY=VALUE", kv);
    memcpy(key, kv, (size_t)(eq - kv));
    key[eq - kv] = '\0';
    return mesh_bridge_set(p, key, eq + 1, err);
}

int cmd_mesh(int argc, char **argv)
{
    const char *preset = "coarse", *out = NULL;
    const char *kv[64];
    int nkv = 0;
    if (cli_help(argc, argv, usage, help)) {
        mesh_bridge_describe(stdout);
        return 0;
    }
    if (argc < 2 || strcmp(argv[1], "bridge"))
        return cli_usage(usage, "mesh: the only model is 'bridge'%s%s", argc >= 2 ? ", not " : "",
                         argc >= 2 ? argv[1] : "");
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--preset") && i + 1 < argc) preset = argv[++i];
        else if (!strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--param") && i + 1 < argc) {
            if (nkv == 64) return cli_usage(usage, "mesh: too many --param");
            kv[nkv++] = argv[++i];
        } else return cli_usage(usage, "mesh: unexpected argument '%s'", argv[i]);
    }
    fh_error err = { 0 };
    mesh_bridge_params p;
    if (mesh_bridge_defaults(&p, preset, &err)) return cli_report(&err);
    for (int i = 0; i < nkv; i++)
        if (apply_param(&p, kv[i], &err)) return cli_report(&err);
    mesh_bridge *b = NULL;
    if (mesh_bridge_build(&p, &b, &err)) return cli_report(&err);
    int rc = out ? mesh_bridge_write_file(b, out, &err) : mesh_bridge_write_inp(b, stdout, &err);
    if (!rc) fprintf(stderr, "fehybrid mesh: %s preset, %d nodes, %d elements%s%s\n", preset, b->nnode, b->nelem,
                     out ? " -> " : "", out ? out : "");
    mesh_bridge_free(b);
    return rc ? cli_report(&err) : 0;
}
