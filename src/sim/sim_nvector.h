/* Private: compiled vector kernels for CVODE's serial N_Vector. Debian's SUNDIALS 6.4.1
 * is built without optimisation, and its vector operations took a third to a half of a
 * simulation's time (perf: N_VWSqrSumLocal_Serial alone 33 % at 100 modes); the ops
 * table of a serial vector is replaced by these (clones inherit it), fused operations
 * included so CVODE need not fall back to chains of single ones. */
#ifndef MLPV_SIM_NVECTOR_H
#define MLPV_SIM_NVECTOR_H

#include <nvector/nvector_serial.h>

void mlpv__nvector_fast_ops(N_Vector v);

#endif
