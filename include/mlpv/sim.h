/* Time simulation of a plant with CVODE (Adams or BDF by the modal spread, error control,
 * stop times and lift-off events). */
#ifndef MLPV_SIM_H
#define MLPV_SIM_H

/* The sim layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SIM
#error "mlpv/sim.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* AUTO: the exact modal solution when no vehicle has states (moving forces: sim_modal.c),
 * else CVODE's Adams or BDF, chosen from the modes' frequency spread (sim.c). MODAL asks
 * for the modal solution (MLPV_EINVAL when a vehicle has states); ADAMS and BDF for CVODE
 * whatever the plant (a second formulation to compare with). SDIRK: ARKODE's L-stable
 * singly diagonally implicit Runge-Kutta methods with the same structured Newton solver,
 * max_order 2, 3, 4 (default: SDIRK 5-3-4, five stages) or 5; for many lightly damped modes
 * far more accurate than BDF 2 at a given rtol (bench/README.md, "SciPy beside it"). */
typedef enum {
    MLPV_SIM_AUTO = 0,
    MLPV_SIM_ADAMS = 1,
    MLPV_SIM_BDF = 2,
    MLPV_SIM_MODAL = 3,
    MLPV_SIM_SDIRK = 4
} mlpv_sim_method;

typedef struct {
    double duration;    /* s; <= 0: until the last vehicle has left the span, plus 1 s */
    double output_step; /* s; default 0.001 */
    int npoints;        /* bridge output points */
    const double *points;
    double rtol, atol;  /* <= 0: defaults (peaks right to 4 digits) */
    double max_step;    /* s; <= 0: no limit */
    mlpv_sim_method method; /* default AUTO (above) */
    int max_order;      /* 0: the method's default, else 1..5 (BDF), 1..12 (Adams), 2..5 (SDIRK) */
    long max_steps;     /* CVODE steps for the whole run; <= 0: 10^7. A run that needs more
                         * (an extreme mass or stiffness) fails with a message, never hangs */
    /* Optional: called with the fraction of the run done (0..1), at most ~100 times. */
    void (*progress)(void *ctx, double fraction);
    void *progress_ctx;
} mlpv_sim_options;

MLPV_API void mlpv_sim_options_default(mlpv_sim_options *o);

typedef struct {
    long steps, rhs_evals, jac_evals, lin_setups, nonlin_iters, err_test_fails, conv_fails;
    long events, liftoffs, touchdowns;
    double cpu_seconds;
    mlpv_sim_method method; /* the one that ran: ADAMS, BDF, SDIRK or MODAL (steps: its steps of
                             * exact propagation; rhs_evals: the inputs it evaluated) */
} mlpv_sim_stats;

/* Time histories, row i at time t[i]. Arrays are nt x (columns), row-major. */
typedef struct {
    int nt, npoints, ncontacts, nx;
    double *t;
    double *points;     /* npoints */
    double *w, *v, *a;  /* nt x npoints: bridge deflection, velocity, acceleration */
    double *W;          /* nt x m: total contact force (0 in flight) */
    double *zeta;       /* nt x m: contact positions */
    int *contact;       /* nt x m: 1 in contact, 0 in flight */
    double *x;          /* nt x nx: the state */
    mlpv_sim_stats stats;
    size_t held[9];     /* bytes held by t, points, w, v, a, W, zeta, contact, x (for
                         * mlpv_simulate_into) */
} mlpv_sim_result;

/* Simulate from the unloaded, undeflected state x = 0 at t = 0. */
MLPV_API mlpv_status mlpv_simulate(const mlpv_plant *p, const mlpv_sim_options *o, mlpv_sim_result *res,
                          mlpv_error *err);
MLPV_API void mlpv_sim_result_clear(mlpv_sim_result *r);
/* As mlpv_simulate, but res is zeroed or holds an earlier run's result (not cleared): its
 * arrays are kept when they are large enough, so a loop of runs (a sweep's worker)
 * allocates its rows about once. Clear res after the last run. On failure res is cleared. */
MLPV_API mlpv_status mlpv_simulate_into(const mlpv_plant *p, const mlpv_sim_options *o,
                                        mlpv_sim_result *res, mlpv_error *err);

/* Default duration: until the last contact has left [0, L], plus 1 s (0 if never). */
MLPV_API double mlpv_sim_default_duration(const mlpv_plant *p);

/* Simulation with an event hook: fn is called at every root event (kind 0 lift-off,
 * 1 touchdown, 2 an element kink; index the contact or the kink's element, counted over
 * all vehicles' elements in order) with the time and the state there. */
typedef void (*mlpv_sim_event_fn)(void *ctx, double t, const double *x, int kind, int index);
MLPV_API mlpv_status mlpv_simulate_events(const mlpv_plant *p, const mlpv_sim_options *o,
                                 mlpv_sim_event_fn fn, void *ctx, mlpv_sim_result *res,
                                 mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
