/* mlpv export SCENARIO --lpv FILE: the gridded LPV plant (.json or .mat). */
#ifndef MLPV_CLI_EXPORT_LPV_H
#define MLPV_CLI_EXPORT_LPV_H

#include <stdio.h>

/* Load the scenario (with the --set overrides, in order), sample the frozen plant over its
 * analyze grid (analyze.grid, analyze.speeds) for its analyze.inputs / outputs, and write
 * FILE atomically, creating its folder if needed. Prints errors (and, unless quiet, a line
 * saying what was written). Returns the SPEC exit status: 0 done, 1 the work or writing
 * failed, 2 bad usage (FILE not .json / .mat) or a bad scenario. */
int cli_export_lpv(const char *scenario, const char *file, const char *const *sets, int nsets,
                   int quiet);

/* The --lpv part of `mlpv export --help` (a few lines, ends in a newline). */
void cli_export_lpv_usage(FILE *f);

#endif
