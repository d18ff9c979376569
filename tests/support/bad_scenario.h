/* The check every bad-scenario table runs. */
#ifndef MLPV_TEST_BAD_SCENARIO_H
#define MLPV_TEST_BAD_SCENARIO_H

#include <stddef.h>

/* Parse text (set: one --set override, or NULL) and expect MLPV_ESCENARIO with err.path ==
 * path, err.line == line and msg inside the message; then again without an error record
 * (same status, nothing built: asserted). Prints what differs for case i ("what") and
 * returns 1 on a mismatch, else 0, so a table reports every failing case at once. */
int expect_bad_scenario(size_t i, const char *what, const char *text, const char *origin,
                        const char *set, const char *path, int line, const char *msg);

#endif
