/* Private: the default absolute tolerances of a simulation, the error weights CVODE and
 * ARKODE test each step against (sim_weights.c). */
#ifndef MLPV_SIM_WEIGHTS_H
#define MLPV_SIM_WEIGHTS_H

#include "mlpv/plant.h"

/* atol[nx] for the relative tolerance rtol: atol_user everywhere if it is > 0, else the
 * defaults; accel: the Adams case (narrow modal spread), see sim_weights.c. */
void mlpv__sim_atol(const mlpv_plant *p, double rtol, double atol_user, int accel, double *atol);

#endif
