/* Private helpers shared by the LPV-form files. */
#ifndef MLPV_LPV_IMPL_H
#define MLPV_LPV_IMPL_H

#include "mlpv/lpv.h"

/* State names of x: q1.., dq1.. (real modes) or sR1.., sI1.., then "name.v" per vehicle. */
void mlpv__lpv_name_states(const mlpv_plant *p, mlpv_ss *sys);

#endif
