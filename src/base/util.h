/* Small helpers shared by every layer, private to the library: a monotonic clock for the
 * seconds reported with results. */
#ifndef MLPV_UTIL_H
#define MLPV_UTIL_H

/* Seconds on CLOCK_MONOTONIC (an arbitrary origin: only differences mean something). */
double mlpv__now(void);

#endif
