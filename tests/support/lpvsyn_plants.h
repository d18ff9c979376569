/* The small gridded plants of the LPV synthesis tests. */
#ifndef MLPV_TEST_LPVSYN_PLANTS_H
#define MLPV_TEST_LPVSYN_PLANTS_H

#include "mlpv/lpvsyn.h"
#include "mlpv/lpvsys.h"

/* The oscillator of the state-feedback tests: x = [q; q'], q'' = -(1 + rho) q - 0.2 q' + w + u,
 * z = [q; u]: inputs [w; u], outputs [z1; z2] (partition 1, 1, 2, 0: the state is measured),
 * rho on `count` points of [0, 1] (rho = 0.5 for one point), |rho'| <= rate (rate < 0: no
 * bound). Returns 0, or -1 when the allocation fails. */
int lpvsyn_test_oscillator(mlpv_lpvsys *s, int count, double rate);

/* Its closed loop with the gain K[k] (1 x 2) at point k: x' = (A + B2 K) x + B1 w,
 * z = (C1 + D12 K) x (B2 = D12 = e2), one input, two outputs, the same grid and rates.
 * Returns 0, or -1 when the allocation fails. */
int lpvsyn_test_oscillator_loop(const mlpv_lpvsys *s, const double *const *K, mlpv_lpvsys *cl);
/* The same with a state-feedback design's gains r->K[k] (at most 64 points). */
int lpvsyn_test_oscillator_sf_loop(const mlpv_lpvsys *s, const mlpv_lpvsyn_sf_result *r, mlpv_lpvsys *cl);

#endif
