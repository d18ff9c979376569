/* A scenario's `synthesize` section (docs/guide.md "The synthesize section"): the bridge's
 * generalized plant for full-order LPV synthesis (mlpv/lpvsyn.h), built from the channels
 * of the LPV form (mlpv/lpv.h), and its verification.
 *
 * The plant, scheduled by rho = X1, vehicle 1's front-contact position, on a grid of X1:
 *   inputs  [w; u]: w the disturbances (d, dK, road as in analyze) then one sensor noise
 *           per measurement (y += noise n_i), u one force per
 *           actuator f@X (N, downward, on the structure: B = bw(X), and a@X rows get
 *           D = cv(X_a)' bw(X) as for d), or fsusp.V, vehicle V's suspension actuator
 *           (the force pair of the tune laws [K_L]: B = G in the vehicle's states plus
 *           bw(zeta_j) h_j for its contacts j, mlpv_lpv_susp_actuator);
 *   outputs [z; y]: z the weighted performance outputs (weight x w@X or a@X), then
 *           effort x u (one row per actuator), y the measurements (v@X, w@X, or susp.V:
 *           vehicle V's suspension stroke). Suspension channels come alone: one actuator
 *           fsusp.V and the one measurement susp.V of the same vehicle (the controller then
 *           sits in that vehicle, mlpv/synth_lpv.h).
 * Every vehicle keeps its place relative to vehicle 1 at each grid point
 * (mlpv_analyze_contacts): the vehicles of a synthesis move together, at one constant speed,
 * so X1 fixes every contact, and the rate bound is that speed, [V, V] (or `rate`).
 * `modes` keeps the first modes for the synthesis (mlpv_cert_keep_states); the controller is
 * then closed around the full-order plant at every grid point and checked there. */
#ifndef MLPV_SYNTHESIZE_H
#define MLPV_SYNTHESIZE_H

/* The scenario layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SCENARIO
#error "mlpv/synthesize.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpvsyn.h"
#include "mlpv/lpvsys.h"
#include "mlpv/scenario.h"
#include "mlpv/synth.h"
#include "mlpv/synth_lpv.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_SYN_MAX_CH 16

typedef enum { MLPV_SYN_OUTPUT_FEEDBACK = 0, MLPV_SYN_STATE_FEEDBACK = 1 } mlpv_syn_method;

typedef struct {
    int nw;                                  /* disturbance channel names (each may expand) */
    char w[MLPV_SYN_MAX_CH][32];
    int nu;
    double actuator[MLPV_SYN_MAX_CH];        /* f@X: X in m (NAN for fsusp.V) */
    int susp_vehicle;                        /* 0: f@X and v@X, w@X; V (1-based): fsusp.V and
                                              * susp.V, the suspension of vehicle V */
    int nz;
    char z[MLPV_SYN_MAX_CH][32];             /* w@X, a@X */
    double z_weight[MLPV_SYN_MAX_CH];        /* default 1 */
    double effort;                           /* weight of every control force (default 1e-6 / N) */
    double noise;                            /* sensor noise: one more disturbance per measurement,
                                              * y += noise n_i (default 1e-6; 0: none). Without it
                                              * D21 = 0 and the problem is singular */
    int ny;
    char y[MLPV_SYN_MAX_CH][32];             /* v@X, w@X, susp.V */
    double from, to;                         /* grid of X1 (default the analyze grid's range) */
    int count;                               /* default 21 */
    double rate[2];                          /* X1' bounds (default [V, V]) */
    int modes;                               /* 0: all */
    mlpv_syn_method method;                  /* default output feedback */
    mlpv_lpvnorm_basis basis;                /* default constant */
    int knots;                               /* pwl knots (default 5) */
    mlpv_lpvnorm_basis ybasis;               /* output feedback: Y constant (default) or pwl as X */
    int ctrl_knots;                          /* output feedback: the SDP's controller variables
                                              * on this many hats (0, default: free per point) */
    double backoff;                          /* default 0.02 */
    int compare;                             /* tune the fixed-structure comparison (default 1) */
    double compare_bounds[2];                /* its gain's bounds (default [0, 1e7]) */
} mlpv_synthesize_spec;

/* The section as a spec (checked when the scenario was loaded; MLPV_EINVAL if absent). */
MLPV_API mlpv_status mlpv_scenario_synthesize_spec(const mlpv_scenario *sc, mlpv_synthesize_spec *spec,
                                                   mlpv_error *err);
MLPV_API int mlpv_scenario_has_synthesize(const mlpv_scenario *sc);

/* The generalized plant on the spec's grid (one parameter "X1", rate as the spec says, the
 * partition set): `modes` kept (modes <= 0: all). zeta, zetadot (may be NULL) receive the
 * contacts at each grid point (count x m, malloc'd). */
MLPV_API mlpv_status mlpv_synthesize_plant(const mlpv_plant *p, const mlpv_synthesize_spec *spec, int modes,
                                           mlpv_lpvsys *sys, mlpv_error *err);

/* The frozen closed loop of plant sys (its partition) and the output-feedback controller r
 * at every grid point, rate-dependent A_K at rho' = rate, from w to z: an lpvsys without
 * partition, states [x; x_K] (closed loop: x' = (A + B2 D_K C2) x + B2 C_K x_K + ..). */
MLPV_API mlpv_status mlpv_synthesize_close_frozen(const mlpv_lpvsys *sys, const mlpv_lpvsyn_of_result *r,
                                                  double rate, mlpv_lpvsys *cl, mlpv_error *err);

/* The controller of r as a vehicle-ready mlpv_lpv_controller (arrays malloc'd into *buf,
 * free it): actuators and sensors from the spec, rate-dependent A_K at rho' = rate. */
MLPV_API mlpv_status mlpv_synthesize_controller(const mlpv_synthesize_spec *spec, const mlpv_lpvsys *sys,
                                                const mlpv_lpvsyn_of_result *r, double rate,
                                                mlpv_lpv_controller *K, double **buf, mlpv_error *err);

/* The fixed-structure comparison: the law that fits the channels, tuned by mlpv_tune (the
 * code `mlpv tune` runs) on sys's own objective (its grid, weighted z, noises and effort):
 * f@X with v@Y, the structure's velocity_feedback f@X_1 = -gain v@Y (first actuator, first
 * velocity measurement); fsusp.V with susp.V, the suspension law state_feedback with the one
 * gain k_<stroke> of vehicle V (f = -k e; other vehicles' gains fixed at 0). The gain's
 * bounds are s->compare_bounds, NLopt's derivative-free stages (gradient fd). ts receives
 * the tune spec (laws, bounds, grid; frozen reset to NULL), res the result, *iy the
 * measurement fed back. MLPV_EINVAL when no law fits (no velocity measurement). */
MLPV_API mlpv_status mlpv_synthesize_tune(const mlpv_plant *p, const mlpv_synthesize_spec *s, const mlpv_lpvsys *sys,
                                          mlpv_tune_spec *ts, mlpv_tune_result *res, int *iy, mlpv_error *err);

/* Everything `mlpv synthesize SCENARIO` computes. */
typedef struct {
    mlpv_synthesize_spec spec;
    mlpv_lpvsys sys;                 /* the synthesis plant (reduced) */
    mlpv_lpvsys full;                /* the same channels, every mode */
    mlpv_lpvsyn_of_result of;        /* method of */
    mlpv_lpvsyn_sf_result sf;        /* method sf */
    double rate;                     /* the crossing's X1' (vehicle 1's speed) */
    mlpv_lpv_controller K;           /* of: the scheduled controller */
    double *kbuf;
    mlpv_lpv_verification verify;    /* of: the crossing and the frozen comparisons */
    mlpv_tune_result tuned;          /* the comparison (mlpv_synthesize_tune), if run */
    double seconds_synthesis, seconds_verify;
} mlpv_synthesize_run;

/* Synthesise, then (output feedback) verify: frozen on the full plant, the fixed-structure
 * law tuned on the same weighted channels (mlpv_synthesize_tune; r->tuned), and the three
 * crossings (scenario's simulate
 * options, its points replaced by the performance outputs' points). r is always filled
 * (clear it); errors: the spec against the plant (MLPV_EINVAL naming the channel), solvers. */
MLPV_API mlpv_status mlpv_synthesize_scenario(const mlpv_scenario *sc, const mlpv_synthesize_spec *spec,
                                              int simulate, mlpv_synthesize_run *r, mlpv_error *err);
MLPV_API void mlpv_synthesize_run_clear(mlpv_synthesize_run *r);

#ifdef __cplusplus
}
#endif
#endif
