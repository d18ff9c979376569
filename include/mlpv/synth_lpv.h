/* A gridded full-order LPV controller (mlpv/lpvsyn.h's output feedback) in the bridge's
 * time simulation: the controller from measurements y to force actuators u,
 *   x_K' = A_K(X1) x_K + B_K(X1) y,   u = C_K(X1) x_K + D_K(X1) y,
 * scheduled by X1, vehicle 1's front-contact position, its matrices linear between the grid
 * points and constant outside (as every gain schedule, mlpv_vehicle_mats). It is one more
 * parked, weightless vehicle of the plant (model "controller", as the structure laws of
 * mlpv/synth.h), whose schedule moves with vehicle 1 (mlpv_vehicle.schedule_vehicle = 1):
 * one contact per actuator (its force on the structure, downward positive) and one per
 * sensor (it senses the bridge velocity there, downward positive; a deflection sensor w@X
 * is that velocity integrated in one more controller state, exact from the plant's rest
 * state). The measurements enter through the sensed velocities only, so the loop has
 * integral causality: no algebraic loop for v@X and w@X sensors with force actuators
 * (D22 = 0). An acceleration sensor would make one; it is refused.
 * Or the controller sits in vehicle V's suspension (susp_vehicle = V): its one actuator is the
 * active suspension's (the force pair of the tune laws [K_L], mlpv/synth.h: on the body,
 * downward positive, the reaction on the axle, or for sprung_mass on the contact) and its one
 * sensor the suspension stroke (sprung_mass e, quarter_car e_s). Vehicle V is then replaced by
 * itself with the controller's states appended, scheduled by vehicle 1; a stroke does not
 * depend on the force at once, so D22 = 0 again. */
#ifndef MLPV_SYNTH_LPV_H
#define MLPV_SYNTH_LPV_H

/* The synth layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SYNTH
#error "mlpv/synth_lpv.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"
#include "mlpv/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_LPV_CTRL_MAX_IO 16 /* actuators, sensors each */

typedef struct {
    int npoints, nk, nu, ny;  /* grid points, controller order, actuators, sensors */
    const double *knots;      /* npoints positions of vehicle 1's front contact, ascending */
    /* Stacked column-major per point as in mlpv_lpvsys: A_k(i, j) = A[i + j nk + k nk nk],
     * B (nk x ny), C (nu x nk), D (nu x ny); a rate-dependent A_K already evaluated at the
     * crossing's rate. */
    const double *A, *B, *C, *D;
    double actuator[MLPV_LPV_CTRL_MAX_IO]; /* m */
    double sensor[MLPV_LPV_CTRL_MAX_IO];   /* m */
    int sensor_w[MLPV_LPV_CTRL_MAX_IO];    /* 1: deflection w@X, 0: velocity v@X */
    int susp_vehicle;  /* 0: on the structure (above); V >= 1: in vehicle V's suspension,
                        * nu = ny = 1, actuator and sensor positions unused */
} mlpv_lpv_controller;

/* The one suspension actuator of vehicle v (sprung_mass, quarter_car; returns 1, else 0: a
 * half car has two, other models none): its force f enters x_v' through G (v->ns), the
 * contact forces through h (v->nc, W += h f), and *stroke is the stroke state's index. */
MLPV_API int mlpv_lpv_susp_actuator(const mlpv_vehicle *v, double G[8], double h[MLPV_MAX_CONTACTS],
                                    int *stroke);

/* The controller vehicle (caller owns it; mlpv_vehicle_clear). Errors: sizes, positions
 * outside [0, L] of the plant's continuum, knots not ascending, entries not finite. */
MLPV_API mlpv_status mlpv_lpv_controller_vehicle(const mlpv_plant *open, const mlpv_lpv_controller *K,
                                                 mlpv_vehicle *out, mlpv_error *err);
/* open's vehicles (copies) then the controller vehicle, or (susp_vehicle = V) open's vehicles
 * with vehicle V holding the controller: a plant that BORROWS open's continuum and road
 * (release with mlpv_synth_closed_free before freeing open). Errors: as above; V not a
 * vehicle of open, or one without a single suspension actuator, or with nonlinear elements. */
MLPV_API mlpv_status mlpv_synth_close_lpv(const mlpv_plant *open, const mlpv_lpv_controller *K,
                                          mlpv_plant **closed, mlpv_error *err);

/* ---- the verification crossing (synth/io: verify.csv, verify.json, verify.png) -------- */

#define MLPV_LPV_VERIFY_MAX_Z 16

typedef struct {
    int nt, nz, nu;
    double *t;                        /* nt */
    double *z[3];                     /* open, LPV, tuned: nt x nz row-major (NULL: not run) */
    double *u[3];                     /* LPV: nt x nu forces (N, down); tuned: nt x 1 */
    char zname[MLPV_LPV_VERIFY_MAX_Z][32];  /* "w@12.5", "a@12.5" */
    /* frozen numbers reported beside the peaks (NAN: not computed) */
    double gamma, gamma_opt;          /* the full-order synthesis */
    double full_hinf_max, full_abscissa_max; /* its frozen closed loop on the full plant */
    int full_stable;                  /* every frozen full-order closed loop is stable */
    double tuned_gain, tuned_hinf_max; /* the fixed-structure law tuned on the same objective */
    double tuned_bound;               /* its constant-P induced-L2 bound (lpvnorm) */
    char tuned_what[256];             /* what the tuned controller is and was tuned on */
    char tuned_law[32];               /* "velocity_feedback", "state_feedback" ("": none) */
    char tuned_param[64];             /* its tuned parameter's name in tune ("gain", "k_e") */
    double tuned_bounds[2];           /* the parameter's bounds */
    double tuned_open_hinf_max;       /* the same objective without controller (gain 0) */
    int tuned_evals;                  /* objective evaluations of the tuning */
    char tuned_algorithm[128];        /* NLopt's stages ("GN_DIRECT_L+LN_COBYLA") */
} mlpv_lpv_verification;

MLPV_API void mlpv_lpv_verification_clear(mlpv_lpv_verification *v);
/* Peak |z_i| of run r (0 open, 1 LPV, 2 tuned) over the crossing (NAN when not run). */
MLPV_API double mlpv_lpv_verification_peak(const mlpv_lpv_verification *v, int r, int i);
/* DIR/verify.csv (t, then per output <name>:open, :lpv, :tuned, then u<i>:lpv, u:tuned),
 * DIR/verify.json (the peaks of the three runs, their reductions, the frozen numbers) and
 * DIR/verify.gp, verify.png (if run; title through mlpv__gp_string). */
MLPV_API mlpv_status mlpv_lpv_write_verify(const char *dir, const char *title,
                                           const mlpv_lpv_verification *v, int run_plot,
                                           mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
