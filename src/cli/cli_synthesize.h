/* mlpv synthesize SOURCE [-o DIR] (SPEC "Full-order LPV synthesis"). */
#ifndef MLPV_CLI_SYNTHESIZE_H
#define MLPV_CLI_SYNTHESIZE_H

int cli_synthesize(int argc, char **argv);

#endif
