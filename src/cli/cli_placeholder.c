/* Placeholders for the commands still to come: analyze, tune, export. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

int cli_placeholder(const char *cmd, int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            printf("usage: mlpv %s SCENARIO [-o DIR] [--set PATH=VALUE]... [-q]\n"
                   "\n"
                   "(coming) not implemented yet: see the analysis/synthesis issues.\n",
                   cmd);
            return CLI_OK;
        }
    cli_error("%s: not implemented yet (see issue analysis/synthesis)", cmd);
    return CLI_FAILED;
}
