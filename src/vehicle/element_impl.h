/* Private: what the plant needs of a vehicle's elements beyond mlpv/element.h. */
#ifndef MLPV_ELEMENT_IMPL_H
#define MLPV_ELEMENT_IMPL_H

#include "mlpv/element.h"

/* The correction dF at dynamic deflection `delta` and rate `rate`, and its derivatives
 * ka = d dF / d delta, ca = d dF / d rate (all exactly 0 for linear laws). */
void mlpv__element_correction(const mlpv_element *e, double delta, double rate, double *dF,
                              double *ka, double *ca);

#endif
