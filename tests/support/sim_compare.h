/* For the tests that make a crossing's summary two ways and compare them (threads, the
 * pipeline): an example scenario loaded, and two summaries asserted equal bit for bit. */
#ifndef MLPV_TEST_SIM_COMPARE_H
#define MLPV_TEST_SIM_COMPARE_H

#include "mlpv/report.h"
#include "mlpv/scenario.h"

/* examples/EXAMPLE (from MLPV_SOURCE_DIR) with one --set (NULL: none); fails the test if
 * it does not load. */
mlpv_scenario *test_load_example(const char *example, const char *set);
/* Every size, array, maximum and warning of a and b the same, bit for bit. */
void test_same_summary(const mlpv_sim_summary *a, const mlpv_sim_summary *b);

#endif
