/* Private pieces shared by the synthesis files. */
#ifndef MLPV_SYNTH_IMPL_H
#define MLPV_SYNTH_IMPL_H

#include "mlpv/synth.h"

/* The actuator feedback f = -(K x_v + cu u') of suspension gains g (one set, one knot) on
 * vehicle v: K has v->ns entries. */
void mlpv_synth_active_terms(const mlpv_controller *k, const mlpv_vehicle *v, const double *g,
                             double *K, double *cu);
/* 1 if the suspension law puts an actuator on the vehicles (any law but passive). */
int mlpv_synth_is_active(const mlpv_controller *k);

/* mlpv_tune_evaluate, with the frozen norm of every grid point in fk (npos, may be NULL;
 * +INFINITY where the point is unstable). */
mlpv_status mlpv_synth_evaluate_points(const mlpv_plant *open, const mlpv_tune_spec *spec,
                                       const double *x, mlpv_tune_value *val, double *fk,
                                       mlpv_error *err);

#endif
