/* Controller synthesis (SPEC "tune section", docs/controller.md): controller laws for the
 * vehicle suspensions [K_L] and the structure [K_c], closed around a plant by one function
 * (the closed loop is again a plant), objectives and constraints, and the NLopt tuning.
 *
 * Suspension laws act on every vehicle whose model has a suspension (sprung_mass,
 * quarter_car, half_car; other vehicles are left as they are). An active law puts an
 * actuator force f (on the body, downward positive; the reaction acts on the axle, or for
 * sprung_mass on the contact) between body and axle; a half car has one per axle, between
 * the axle and the body point above it:
 *     f = -(K x_v + c_u u')       x_v the vehicle's states, u' its contact velocity
 * skyhook:   K = c_sky on the body velocity (vz, v_b; half car: v_b + arm x omega)
 * groundhook (quarter_car, half_car): K = -c_gnd on the axle velocity (the axle sees
 *     -c_gnd v_a)
 * state_feedback: K_i = k_<state name> (k_e, k_vz; k_e_t, k_e_s, k_v_b, k_v_a; half car:
 *     front.k_<state>, rear.k_<state> for the two actuators)
 * bridge_feedback: c_u on u' = bridge velocity under the contact + convection
 *     (speed x bridge slope) + road rate (-speed x dh/dx): what the tyre feels.
 * For sprung_mass the reaction acts on the contact, so the contact force becomes
 * W = d + k e + c (vz - u') - f. Laws are affine in their gains, so a gain schedule
 * (values at knots of the vehicle's front-contact position, linear in between, constant
 * outside) is the vehicle's matrices interpolated (mlpv_vehicle_set_schedule).
 * passive: the vehicle's own keys are tuned and the vehicle rebuilt (sprung_mass:
 * frequency, damping_ratio or stiffness, damping; quarter_car: suspension_stiffness,
 * suspension_damping; half_car: those two on both axles, or front.suspension_stiffness,
 * rear.suspension_damping, ... on one); a key whose element has a nonlinear law
 * (mlpv/element.h) is tuned through the law's parameters instead, "<key>.<param>":
 * bilinear bump, rebound; bump_stop base, gap, stiffness; coulomb force, smoothing (e.g.
 * "suspension_damping.rebound"). With a schedule the matrices interpolate between knots
 * (linear vehicles only: a law's parameters cannot be scheduled).
 * Structure laws add a parked weightless controller vehicle (mlpv_vehicle_controller):
 * velocity_feedback (force -gain x bridge velocity at the sensor) and dynamic (an order
 * 1..4 state space x' = A x + B v_s from the sensor velocity, force -(C x + D v_s),
 * entries A11.., B1.., C1.., D all tuned): one sign, positive gain or D = damping.
 * Parameter names: the gain ("c_sky"), then ".V" (vehicle number, 1-based) when not
 * shared, then "@X" (knot X, %g) when scheduled; e.g. "c_sky.2@10". */
#ifndef MLPV_SYNTH_H
#define MLPV_SYNTH_H

/* The synth layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SYNTH
#error "mlpv/synth.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/analyze.h"
#include "mlpv/plant.h"
#include "mlpv/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_SYNTH_MAX_GAINS 24
#define MLPV_SYNTH_MAX_KNOTS 64
#define MLPV_SYNTH_MAX_PARAMS 256
#define MLPV_SYNTH_NAME 64

typedef enum {
    MLPV_SUSP_NONE = 0,
    MLPV_SUSP_PASSIVE,
    MLPV_SUSP_SKYHOOK,
    MLPV_SUSP_GROUNDHOOK,
    MLPV_SUSP_STATE_FEEDBACK,
    MLPV_SUSP_BRIDGE_FEEDBACK
} mlpv_susp_law;

typedef enum { MLPV_STRUCT_NONE = 0, MLPV_STRUCT_VELOCITY_FEEDBACK, MLPV_STRUCT_DYNAMIC } mlpv_struct_law;

/* A controller for a given open plant: its laws and its parameter values. */
typedef struct {
    mlpv_susp_law susp;
    int shared;                                   /* 1: one gain set for every vehicle */
    int ngain;                                    /* tuned gains per set */
    char gain[MLPV_SYNTH_MAX_GAINS][MLPV_SYNTH_NAME]; /* their names (law order) */
    int nsets;                                    /* 1 if shared, else suspended vehicles */
    int nknots;                                   /* 0: no schedule */
    double knots[MLPV_SYNTH_MAX_KNOTS];
    mlpv_struct_law structure;
    int order;                                    /* dynamic: 1..4 */
    double sensor, actuator;                      /* m along the span */
    int nsusp;                                    /* suspension parameters (first in value) */
    int np;                                       /* all parameters */
    char name[MLPV_SYNTH_MAX_PARAMS][MLPV_SYNTH_NAME];
    double value[MLPV_SYNTH_MAX_PARAMS];
} mlpv_controller;

/* Law names: "passive", "skyhook", ...; parse returns -1 for an unknown name. */
MLPV_API const char *mlpv_susp_law_name(mlpv_susp_law l);
MLPV_API int mlpv_susp_law_parse(const char *name);
MLPV_API const char *mlpv_struct_law_name(mlpv_struct_law l);
MLPV_API int mlpv_struct_law_parse(const char *name);
/* The gains a law offers on vehicle v (names into `names`, at most max); 0 and an error
 * when the law does not apply to the vehicle's model. */
MLPV_API int mlpv_susp_law_gains(mlpv_susp_law law, const mlpv_vehicle *v, char (*names)[MLPV_SYNTH_NAME], int max,
                        mlpv_error *err);

MLPV_API void mlpv_controller_init(mlpv_controller *k);
/* Suspension law with the tuned gains (names as mlpv_susp_law_gains gives them, any order:
 * stored in the law's order), shared or per vehicle, optional knots (ascending). Fills the
 * parameter names and their starting values: the vehicle's own for passive, 0 otherwise.
 * Errors: no suspended vehicle, an unknown gain, a scheduled vehicle, too many parameters. */
MLPV_API mlpv_status mlpv_controller_set_suspension(mlpv_controller *k, const mlpv_plant *open,
                                           mlpv_susp_law law, int shared, int ngain,
                                           const char *const *gains, int nknots,
                                           const double *knots, mlpv_error *err);
/* Structure law (after the suspension, if any): sensor and actuator inside [0, L]. */
MLPV_API mlpv_status mlpv_controller_set_structure(mlpv_controller *k, const mlpv_plant *open,
                                          mlpv_struct_law law, int order, double sensor,
                                          double actuator, mlpv_error *err);
MLPV_API int mlpv_controller_find(const mlpv_controller *k, const char *name); /* -1 if absent */
/* Vehicles a suspension set applies to: 1 if vehicle v of the open plant is suspended,
 * *set its set (0 when shared). */
MLPV_API int mlpv_controller_vehicle_set(const mlpv_controller *k, const mlpv_plant *open, int v, int *set);

/* Close k around open. The closed plant has open's vehicles (modified by the suspension
 * law) in the same order, then the structural controller (one more vehicle, one more
 * contact), so open's states, contacts and channels keep their indices. It BORROWS open's
 * continuum and road: release it with mlpv_synth_closed_free before freeing open. With
 * zero active gains (or a passive law at the vehicle's own values) it is the open plant
 * (the frozen matrices equal entry for entry). */
MLPV_API mlpv_status mlpv_synth_close(const mlpv_plant *open, const mlpv_controller *k,
                             mlpv_plant **closed, mlpv_error *err);
MLPV_API void mlpv_synth_closed_free(mlpv_plant *closed);
/* Replace *plant (owned) by its closed loop, which then owns the continuum and the road
 * (free it with mlpv_plant_free). On error *plant is unchanged. */
MLPV_API mlpv_status mlpv_synth_close_owned(mlpv_plant **plant, const mlpv_controller *k, mlpv_error *err);

/* Gains of suspension set `set` at front-contact position x (interpolated, clamped), in
 * the order of k->gain: ngain values. */
MLPV_API void mlpv_controller_gains_at(const mlpv_controller *k, int set, double x, double *gains);

/* Actuator forces along a simulation of closed = mlpv_synth_close(open, k): one column per
 * actuator (each suspended vehicle under an active law: the force on its body; the
 * structural controller: its force on the structure, downward positive), nt x nact
 * row-major in *force (malloc'd), names "u1".. . *nact = 0 for a passive law alone. */
MLPV_API mlpv_status mlpv_synth_actuator_forces(const mlpv_plant *open, const mlpv_controller *k,
                                       const mlpv_plant *closed, const mlpv_sim_result *res,
                                       double **force, int *nact, mlpv_error *err);

/* ---- the tuning problem ------------------------------------------------------------- */

typedef enum { MLPV_OBJ_HINF_MAX = 0, MLPV_OBJ_H2_MEAN, MLPV_OBJ_PEAK, MLPV_OBJ_RMS } mlpv_objective;
MLPV_API const char *mlpv_objective_name(mlpv_objective o);
MLPV_API int mlpv_objective_parse(const char *name);

/* A caller's frozen objective (C API only, mlpv synthesize's comparison): the H-infinity
 * norm at each of the spec's npos grid points (fk, +INFINITY where unstable) and the worst
 * frozen abscissa of the law at parameter values x (NULL: no controller), computed by the
 * caller on its own system instead of the closed loop of open on the spec's channels. */
typedef mlpv_status (*mlpv_tune_frozen_fn)(void *ctx, const double *x, double *fk, double *abscissa,
                                           mlpv_error *err);

typedef struct {
    mlpv_controller k;                  /* laws and parameter names; values = the start */
    double lo[MLPV_SYNTH_MAX_PARAMS], hi[MLPV_SYNTH_MAX_PARAMS];
    mlpv_objective objective;
    int ninputs, noutputs;
    char inputs[32][32], outputs[32][32]; /* channels as in analyze (of the open plant) */
    int npos;                           /* analysis grid: positions of vehicle 1 */
    double from, to;
    int grid_given;
    int has_abscissa, has_force, has_stroke;
    double abscissa_max, force_max, stroke_max; /* 1/s, N, m */
    char algorithm[64];                 /* "" : the default global + local stages */
    int max_evals;                      /* <= 0: 300 */
    double max_time;                    /* s, <= 0: none */
    unsigned long seed;
    int threads;                        /* analysis threads, <= 0: 1 */
    /* Gradients for gradient-based (LD_*) algorithms: hinf_max and h2_mean have analytic
     * ones (singular vectors at each point's peak; the two Gramians: synth_gradient.c);
     * the time-domain terms, or MLPV_GRADIENT_FD, use forward differences of full
     * evaluations. */
    int gradient;                       /* MLPV_GRADIENT_ANALYTIC (0, default) or _FD */
    mlpv_sim_options sim;               /* the verification crossing (time-domain terms) */
    char note[256];                     /* free text, copied to tune.json */
    /* NULL (default): the objective of the channels above. Set: objective hinf_max only (no
     * crossing terms), the worst of frozen()'s points; gradients by finite differences. */
    mlpv_tune_frozen_fn frozen;
    void *frozen_ctx;
} mlpv_tune_spec;

enum { MLPV_GRADIENT_ANALYTIC = 0, MLPV_GRADIENT_FD = 1 };

/* Where tuned value x of parameter i sits in its bounds: -1 on the lower, +1 on the upper
 * (within 1e-9 of the box's width), 2 fixed (lo = hi), 0 inside. */
MLPV_API int mlpv_tune_at_bound(const mlpv_tune_spec *s, int i, double x);
/* "lower", "upper", "fixed" or NULL (inside), for messages and tune.json. */
MLPV_API const char *mlpv_tune_bound_name(int at);

/* Defaults: no laws, hinf_max from "d" to "w@L/2", 33 positions from 0 to L. */
MLPV_API void mlpv_tune_spec_default(mlpv_tune_spec *s, const mlpv_plant *open);

/* Objective and constraint values of one parameter set. */
typedef struct {
    double objective;   /* +INFINITY when the closed loop is unstable on the grid */
    double abscissa;    /* largest frozen abscissa over the grid (1/s) */
    double force;       /* peak actuator force in the crossing (N; NAN if not simulated) */
    double stroke;      /* peak suspension stroke (m; NAN if not simulated) */
    int feasible;       /* every constraint holds (and the objective is finite) */
    int evals_analysis, evals_sim;
} mlpv_tune_value;

/* Evaluate at parameter values x (spec->k.np of them; NULL: the open plant, no
 * controller). Errors from the analysis or simulation are returned. */
MLPV_API mlpv_status mlpv_tune_evaluate(const mlpv_plant *open, const mlpv_tune_spec *spec,
                               const double *x, mlpv_tune_value *val, mlpv_error *err);

typedef struct {
    /* called after each evaluation (from the calling thread) */
    void (*progress)(void *ctx, int evals, int max_evals, double best);
    void *progress_ctx;
} mlpv_tune_opts;

typedef struct {
    mlpv_controller k;       /* the tuned values in k.value */
    mlpv_tune_value passive, tuned; /* tuned: a fresh evaluation at k.value */
    int evals;
    int gradients;           /* analytic norm gradients computed (LD_* algorithms) */
    double seconds, seconds_to_best;
    int nlopt_result;        /* the last stage's nlopt_result code */
    char algorithm[128];     /* "GN_DIRECT_L+LN_BOBYQA" */
    char note[256];          /* e.g. "the optimiser's returned point was worse than ..." */
    /* A frozen objective (hinf_max, h2_mean) from a frozen-unstable start: the tuning
     * first minimises the worst abscissa, then the norm from the stable point found.
     * stable = 0: no stabilising point was found (the result is the least unstable
     * point, not a tuned controller); always 1 for time-domain objectives. */
    int start_unstable, stable;
} mlpv_tune_result;

/* Tune: NLopt on the parameters scaled to [0, 1] within their bounds; keeps the best
 * feasible point seen and re-evaluates it. Errors: MLPV_EINVAL (spec), MLPV_ESOLVER (NLopt
 * refused the problem, e.g. an unknown algorithm), analysis/simulation errors. */
MLPV_API mlpv_status mlpv_tune(const mlpv_plant *open, const mlpv_tune_spec *spec, const mlpv_tune_opts *o,
                      mlpv_tune_result *res, mlpv_error *err);

/* 1 if NLopt knows the algorithm name ("LN_COBYLA"). */
MLPV_API int mlpv_tune_algorithm_known(const char *name);


/* ---- results (synth_report.c; files written atomically) ---------------------------- */

#define MLPV_MAX_VERIFY 256 /* contacts reported in verify.csv */

/* The verification crossing: the open plant and the closed loop simulated with the same
 * options (rows at the same times), and the actuator forces of the closed loop. */
typedef struct {
    mlpv_sim_result passive, tuned;
    double *force; /* nt x nact */
    int nact, ncontacts;
    double d[MLPV_MAX_VERIFY]; /* static contact forces of the open plant */
} mlpv_tune_verification;

MLPV_API mlpv_status mlpv_tune_verify(const mlpv_plant *open, const mlpv_controller *k,
                             const mlpv_sim_options *sim, mlpv_tune_verification *v,
                             mlpv_error *err);
MLPV_API void mlpv_tune_verification_clear(mlpv_tune_verification *v);
/* DIR/verify.csv (t, w@X:passive, w@X:tuned per point, W<i>:passive, W<i>:tuned per
 * contact, u<i>:tuned per actuator) and DIR/verify.json (peaks and reductions). */
MLPV_API mlpv_status mlpv_tune_write_verify(const char *dir, const mlpv_tune_verification *v,
                                   mlpv_error *err);
/* DIR/verify.gp and, if run, verify.png. */
MLPV_API mlpv_status mlpv_tune_plot_verify(const char *dir, const char *title,
                                  const mlpv_tune_verification *v, int run, mlpv_error *err);
/* DIR/tune.json: parameters, bounds, schedule, objective passive/tuned, constraints,
 * algorithm, evaluations, NLopt result. */
MLPV_API mlpv_status mlpv_tune_write_json(const char *dir, const char *name, const mlpv_tune_spec *spec,
                                 const mlpv_tune_result *r, mlpv_error *err);

/* ---- gain schedules ----------------------------------------------------------------- */

typedef struct {
    int nknots, ngain;                   /* nknots >= 1 (1: constant gains) */
    int from_scenario;                   /* parse: read from a tuned scenario's controller */
    char symbol[MLPV_SYNTH_NAME];        /* C prefix of the header's names: SYMBOL_schedule_eval
                                          * ("" : "gain"); parse derives it from "name" */
    double knots[MLPV_SYNTH_MAX_KNOTS];
    char gain[MLPV_SYNTH_MAX_PARAMS][MLPV_SYNTH_NAME];
    double values[MLPV_SYNTH_MAX_KNOTS * MLPV_SYNTH_MAX_PARAMS]; /* row k: knot k */
} mlpv_schedule;

/* The schedule of a controller: knot rows of every parameter that is not a per-knot copy,
 * i.e. the gains of each set (names without "@X") then the structure's (constant). */
MLPV_API void mlpv_schedule_from_controller(const mlpv_controller *k, mlpv_schedule *s);
/* Gains at position x: linear between knots, clamped outside. */
MLPV_API void mlpv_schedule_eval(const mlpv_schedule *s, double x, double *gains);
/* Write FILE by its extension: .csv (position, gains), .json ({"knots", "names",
 * "values"}), .h (a C11 header defining void SYMBOL_schedule_eval(double, double *) and
 * SYMBOL_SCHEDULE_NKNOTS / _NGAINS, SYMBOL from s->symbol: it links beside libmlpv). */
MLPV_API mlpv_status mlpv_schedule_write(const mlpv_schedule *s, const char *file, mlpv_error *err);
/* A C prefix made of text: letters, digits and '_' kept, anything else '_'; "s" before a
 * leading digit or '_'; "my_" before a name that starts with "mlpv" (the library's own
 * namespace); "gain" for an empty text. Writes at most MLPV_SYNTH_NAME bytes. */
MLPV_API void mlpv_schedule_symbol_from(const char *text, char *symbol);
/* 1 if symbol may be used as it is: a C identifier of letters, digits and '_', not starting
 * with a digit, '_' or "mlpv" (any case), shorter than MLPV_SYNTH_NAME - 16. */
MLPV_API int mlpv_schedule_symbol_valid(const char *symbol);
/* 1 if name is a gain name as the laws make them: a letter or '_', then letters, digits,
 * '_' and '.' ("c_sky", "front.k_body"), shorter than MLPV_SYNTH_NAME. Nothing else is
 * written into a schedule file. */
MLPV_API int mlpv_schedule_name_valid(const char *name);

#ifdef __cplusplus
}
#endif
#endif
