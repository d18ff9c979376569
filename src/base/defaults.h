/* The integrator's and the optimiser's defaults and limits, named in one place. Private to
 * the library; in the base layer, so every layer sees it. docs/guide.md states the values
 * a user meets (the simulate and tune keys, the integrator section): keep them alike. */
#ifndef MLPV_DEFAULTS_H
#define MLPV_DEFAULTS_H

/* ---- the integrator (src/sim/sim.c) --------------------------------------------------- */

/* s: output sampling when none is given (mlpv_sim_options.output_step, simulate.output_step) */
#define MLPV_SIM_OUTPUT_STEP 0.001
/* s: a default run lasts until the last contact has left the span, plus this */
#define MLPV_SIM_DURATION_TAIL 1.0
/* most output rows (duration / output_step) one run may ask for */
#define MLPV_SIM_MAX_ROWS 5e7
/* CVODE's step limit between two restarts (CVodeSetMaxNumSteps) */
#define MLPV_SIM_MAX_STEPS 10000000
/* Total CVODE steps of one run unless mlpv_sim_options.max_steps says otherwise: the paper's
 * platoon takes 5.3e3 (10 modes), 1.6e4 with 100 modes; a run past it is refused with a message
 * instead of running for ever (mass_per_length 1e-308 took 0 % progress in minutes). */
#define MLPV_SIM_TOTAL_STEPS 10000000L
/* widest spread |lambda_max| / |lambda_min| of the modes integrated by Adams (else BDF) */
#define MLPV_SIM_ADAMS_SPREAD 200
/* Adams' default highest order and relative tolerance (narrow spread) */
#define MLPV_SIM_ADAMS_ORDER 5
#define MLPV_SIM_ADAMS_RTOL 1e-6
/* BDF's default highest order and relative tolerance (wide spread: BDF 2, error ~ rtol^1/2) */
#define MLPV_SIM_BDF_ORDER 2
#define MLPV_SIM_BDF_RTOL 1e-7
/* SDIRK's default order (SDIRK 5-3-4) and relative tolerance (its error falls as rtol) */
#define MLPV_SIM_SDIRK_ORDER 4
#define MLPV_SIM_SDIRK_RTOL 1e-6
/* CVODE's highest orders: the bounds of max_order, and the default of a method named by it */
#define MLPV_SIM_ADAMS_MAX_ORDER 12
#define MLPV_SIM_BDF_MAX_ORDER 5
/* m: least scale of the vehicle states in the default absolute tolerances */
#define MLPV_SIM_ATOL_VEHICLE_MIN 1e-6
/* least scale of the vehicle states, as a share of the modal displacement scale */
#define MLPV_SIM_ATOL_VEHICLE_SHARE 1e-3

/* ---- the optimiser (synth/tune/synth_optimize.c, src/scenario/scenario_control.c) ------ */

/* evaluations when none are given (mlpv_tune_spec.max_evals, tune.max_evals) */
#define MLPV_TUNE_MAX_EVALS 300
/* most evaluations a scenario may ask for (tune.max_evals) */
#define MLPV_TUNE_MAX_EVALS_LIMIT 10000000
/* positions of the analysis grid when none are given (tune.grid.count) */
#define MLPV_TUNE_GRID_COUNT 33
/* most positions a scenario may ask for (tune.grid.count) */
#define MLPV_TUNE_GRID_COUNT_LIMIT 100000
/* NLopt's seed when none is given (tune.seed) */
#define MLPV_TUNE_SEED 1
/* the scaled value of an unstable point (1000 times the passive worst case), in the
 * objective, the merit and the minimax form, and of a constraint not evaluated */
#define MLPV_TUNE_UNSTABLE 1e3
/* phase 1 of a tuning from a frozen-unstable start stops once the worst frozen abscissa
 * is below minus this (1/s); then the norm is tuned from there */
#define MLPV_TUNE_STABLE_MARGIN 1e-3
/* share of the evaluations the default global stage (GN_DIRECT_L) may use */
#define MLPV_TUNE_GLOBAL_SHARE 0.6
/* initial step of the default local polish, in the variables scaled to [0, 1] */
#define MLPV_TUNE_POLISH_STEP 0.05
/* NLopt's relative stopping tolerances on the objective and on the variables */
#define MLPV_TUNE_FTOL_REL 1e-8
#define MLPV_TUNE_XTOL_REL 1e-7
/* NLopt's tolerance on each inequality constraint */
#define MLPV_TUNE_CONSTRAINT_TOL 1e-9
/* forward-difference step, in the variables scaled to [0, 1] */
#define MLPV_TUNE_FD_STEP 1e-6

#endif
