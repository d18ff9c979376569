/* Private pieces shared by the synthesis files. */
#ifndef MLPV_SYNTH_IMPL_H
#define MLPV_SYNTH_IMPL_H

#include "mlpv/synth.h"
#include "mlpv/synth_lpv.h"

/* Suspended vehicle models (synth_vehicle.c): 0 for any other vehicle. */
enum { MLPV_SYNTH_SPRUNG = 1, MLPV_SYNTH_QUARTER, MLPV_SYNTH_HALF };
int mlpv__synth_vehicle_kind(const mlpv_vehicle *v);
/* The passive law's keys on vehicle v (at most max names); its value of one (NAN if none). */
int mlpv__synth_passive_keys(const mlpv_vehicle *v, char (*names)[MLPV_SYNTH_NAME], int max);
double mlpv__synth_passive_value(const mlpv_vehicle *v, const char *name);
/* base rebuilt with the passive law's keys (ctl->gain) set to g (its elements' laws, masses
 * and motion kept). */
mlpv_status mlpv__synth_passive_vehicle(const mlpv_vehicle *base, const mlpv_controller *ctl,
                                       const double *g, mlpv_vehicle *out, mlpv_error *err);
/* The actuators of an active law on vehicle v (returns 1, or 2 for a half car; 0 if none):
 * actuator a's force f_a (on the body, downward positive; the reaction on its axle, or for
 * sprung_mass on the contact) enters x_v' through column G[a] and the contact forces y
 * through h[a]; arm[a] is the body point's distance ahead of the centre of gravity. */
int mlpv__synth_actuators(const mlpv_vehicle *v, double G[2][8], double h[2][MLPV_MAX_CONTACTS],
                         double arm[2]);
/* The actuator feedback f_a = -(K[a] x_v + cu[a] u') of suspension gains g (one set, one
 * knot) on vehicle v, for each of its actuators, with arm as mlpv__synth_actuators gives it
 * (callers compute it once per vehicle); returns the number of actuators. */
int mlpv__synth_active_terms(const mlpv_controller *k, const mlpv_vehicle *v, const double arm[2],
                            const double *g, double K[2][8], double cu[2][MLPV_MAX_CONTACTS]);
/* 1 if the suspension law puts an actuator on the vehicles (any law but passive). */
int mlpv__synth_is_active(const mlpv_controller *k);

/* mlpv_tune_evaluate, with the frozen norm of every grid point in fk (npos, may be NULL;
 * +INFINITY where the point is unstable) and for hinf_max its peak frequency in wk (rad/s,
 * may be NULL). */
mlpv_status mlpv__synth_evaluate_points(const mlpv_plant *open, const mlpv_tune_spec *spec,
                                       const double *x, mlpv_tune_value *val, double *fk,
                                       double *wk, mlpv_error *err);
/* Grid position i of the spec (vehicle 1's front contact), and the spec's channels. */
double mlpv__synth_grid_position(const mlpv_tune_spec *spec, int i);
mlpv_status mlpv__synth_channels(const mlpv_plant *open, const mlpv_tune_spec *spec,
                                mlpv_lpv_channels *ch, mlpv_error *err);
/* d fk[p] / d z_j for the hinf_max or h2_mean points at parameters x (synth_gradient.c):
 * fk and wk from the evaluation at x, z_j = (x[idx[j]] - lo) / (hi - lo) the scaled free
 * parameters; grad is npos x n row-major, 0 where a point has no finite norm. */
mlpv_status mlpv__synth_norm_gradient(const mlpv_plant *open, const mlpv_tune_spec *spec, const double *x,
                                     const double *fk, const double *wk, int n, const int *idx,
                                     double *grad, mlpv_error *err);

/* The numbers of verify.json (synth_lpv_verify.c): peaks of the three crossings, forces,
 * the full-order frozen check, gamma, the tuned law and its gap; synthesize.json of a
 * scenario has them as "comparison". NULL when out of memory. */
struct cJSON;
struct cJSON *mlpv__lpv_verification_json(const mlpv_lpv_verification *v);

#endif
