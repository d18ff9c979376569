/* mlpv tune and mlpv export --schedule (cli_tune.c, cli_export.c). */
#ifndef MLPV_CLI_TUNE_H
#define MLPV_CLI_TUNE_H

#include "cli.h"

#include "mlpv/synth.h"

/* Tune a loaded scenario (it has a tune section) and write tune.json, tuned.json, verify.*
 * into dir. threads <= 0: tune.threads, else 2. *out (may be NULL) receives the result.
 * Prints a summary unless quiet. Returns an exit status. */
int cli_run_tune(const mlpv_scenario *sc, const char *dir, int quiet, int threads,
                 mlpv_tune_result *out);
int cli_tune(int argc, char **argv);
int cli_export(int argc, char **argv);
/* mlpv demo's tuned platoon into base/tuned (sets: the demo's --set overrides). */
int cli_demo_tune(const char *base, const char *const *sets, int nsets, int quiet);
extern const char cli_demo_tune_text[];

#endif
