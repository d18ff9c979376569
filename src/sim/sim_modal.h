/* Private: the exact modal solution of a plant whose vehicles have no states (every
 * vehicle a moving force, a train of forces: EN 1991-2's moving-load model), and the stop
 * times the two solvers share. */
#ifndef MLPV_SIM_MODAL_H
#define MLPV_SIM_MODAL_H

#include "mlpv/sim.h"

/* 1 if mlpv__sim_modal can solve p: no vehicle states (the bridge alone is the state). */
int mlpv__sim_modal_applies(const mlpv_plant *p);

/* The run of mlpv_simulate for such a plant: rows at k dt (the last at T), res filled as
 * CVODE's path fills it. T and dt checked by the caller; res's arrays may be reused. */
mlpv_status mlpv__sim_modal(const mlpv_plant *p, const mlpv_sim_options *o, double T, double dt,
                            mlpv_sim_result *res, mlpv_error *err);

/* The times in (0, T) where the right-hand side jumps or kinks: contacts entering or
 * leaving the span, road breakpoints under a contact, a vehicle coming to rest. Sorted,
 * distinct; malloc'd into *out; the count, or -1 when out of memory. */
int mlpv__sim_stops(const mlpv_plant *p, double T, double **out);

/* res's rows for nt output rows of p at o's points (sim.c): its arrays kept where they are
 * large enough (a result reused by mlpv_simulate_into), the points copied. */
mlpv_status mlpv__sim_result_alloc(const mlpv_plant *p, const mlpv_sim_options *o, int nt,
                                   mlpv_sim_result *res, mlpv_error *err);

#endif
