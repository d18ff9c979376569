/* Private pieces of the synthesize files (src/scenario/synthesize_*.c). */
#ifndef MLPV_SYNTHESIZE_IMPL_H
#define MLPV_SYNTHESIZE_IMPL_H

#include "mlpv/synthesize.h"

/* The static law u_iu = -g y_iy closed on the generalized plant sys (frozen, w -> z). */
mlpv_status mlpv__synthesize_static_close(const mlpv_lpvsys *sys, int iu, int iy, double g, mlpv_lpvsys *cl,
                                         mlpv_error *err);

#endif
