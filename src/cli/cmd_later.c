/* Subcommands of later stages (sweeps). They are part of the command-line contract
 * already; until their stage lands they answer --help with their usage and otherwise say
 * so and exit 1, so a script that calls them fails loudly, not silently. */
#include <stdio.h>
#include "cli/cli_util.h"
#include "cli/commands.h"

static int not_yet(int argc, char **argv, const char *usage)
{
    if (cli_help(argc, argv, usage, "This stage is not built yet: the command exits 1.\n")) return 0;
    fprintf(stderr, "fehybrid %s: this stage is not built yet\n", argv[0]);
    return 1;
}
int cmd_sweep(int argc, char **argv)
{
    return not_yet(argc, argv, "fehybrid sweep SWEEP.toml [-j N] [--resume]\n"
                   "  -j N       cases run at once (default 1)\n"
                   "  --resume   skip the cases the results database already holds");
}
