/* Subcommands of later stages (sweeps). They are part of the command-line contract already;
 * until their stage lands they say so and exit 1, so a script that calls them fails loudly, not silently. */
#include <stdio.h>
#include "cli/commands.h"

static int not_yet(const char *name)
{
    fprintf(stderr, "fehybrid %s: this stage is not built yet\n", name);
    return 1;
}
int cmd_sweep(int argc, char **argv) { (void)argc; (void)argv; return not_yet("sweep"); }
