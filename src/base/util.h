/* Small helpers shared by every layer, private to the library: a monotonic clock for the
 * seconds reported with results, and the qsort comparator of doubles. */
#ifndef MLPV_UTIL_H
#define MLPV_UTIL_H

/* Seconds on CLOCK_MONOTONIC (an arbitrary origin: only differences mean something). */
double mlpv__now(void);

/* qsort comparator of doubles, ascending: -1, 0 or 1. A NaN compares equal to everything
 * (not an ordering), so the callers sort finite values only. */
int mlpv__cmp_double(const void *a, const void *b);

#endif
