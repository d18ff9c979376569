/* mlpv synthesize SOURCE [-o DIR] (SPEC "Full-order LPV synthesis"). */
#ifndef MLPV_CLI_SYNTHESIZE_H
#define MLPV_CLI_SYNTHESIZE_H

#include "cli.h"

int cli_synthesize(int argc, char **argv);
/* The scenario source (cli_synthesize_scenario.c); prefix: controller.h's names (valid). */
int cli_synthesize_scenario(const cli_args *a, const char *prefix);

/* NULL or a valid controller.h prefix (mlpv_lpvctrl_prefix_valid); else the message naming
 * cmd's --prefix and CLI_USAGE. */
int cli_check_prefix(const char *cmd, const char *prefix);

#endif
