/* mlpv synthesize SOURCE [-o DIR] (SPEC "Full-order LPV synthesis"). */
#ifndef MLPV_CLI_SYNTHESIZE_H
#define MLPV_CLI_SYNTHESIZE_H

#include "cli.h"

int cli_synthesize(int argc, char **argv);
/* The scenario source (cli_synthesize_scenario.c). */
int cli_synthesize_scenario(const cli_args *a);

#endif
