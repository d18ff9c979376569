/* Private to the norms: what every norm checks first. */
#ifndef MLPV_NORMS_IMPL_H
#define MLPV_NORMS_IMPL_H

#include "mlpv/ss.h"

/* Check a system before a norm: non-NULL, A square, B, C, D shapes consistent with nx, nu, ny,
 * entries finite (MLPV_EINVAL otherwise). Every norm calls it. */
mlpv_status mlpv__norms_check(const mlpv_ss *sys, mlpv_error *err);

#endif
