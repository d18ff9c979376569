/* The periodic-stream part of mlpv analyze (analyze.stream, SPEC "analyze section"). */
#ifndef MLPV_CLI_STREAM_H
#define MLPV_CLI_STREAM_H

#include "mlpv/scenario.h"

#include "stage.h"

/* Stream analysis of vehicles[0] every analyze.stream.spacing metres at each speed of
 * analyze.speeds (default: its own), peaks at the w@X outputs of analyze.outputs (L/2 if
 * there are none): writes stream.csv and stream.png with its stream.gp into the run's
 * stage (st->path; st->dir is the DIR printed). Prints a short report unless quiet, errors always. Returns 0 (CLI_OK) or 1
 * (CLI_FAILED: no stream section, the analysis or writing failed). */
int cli_write_stream(const mlpv_scenario *sc, const mlpv__stage *st, int quiet);

#endif
