/* Vehicles: lumped linear systems in the SPEC realization.
 *
 * A vehicle with nc contacts and ns states is driven by its contact velocities u'
 * (downward positive) and returns its dynamic contact forces y (compressive positive):
 *     x' = A x + B u',   y = C x + D u'
 * Its states are zero at static equilibrium; the total contact force is W = d + y with
 * d = the static share of the weight per contact. For lift-off the model also gives
 * F = dx'/dy (how the contact element's force enters the state equations), the index
 * of each contact element's deflection state and its stiffness and damping, so that in
 * free flight y can be replaced by -d. */
#ifndef MLPV_VEHICLE_H
#define MLPV_VEHICLE_H

/* The vehicle layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_VEHICLE
#error "mlpv/vehicle.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Contacts of one vehicle: a train is one vehicle with one contact per axle (HSLM-A1 has
 * 50 axles, a double-unit high-speed train 64 to 68, a long freight train about 100). */
#define MLPV_MAX_CONTACTS 128

struct mlpv_element; /* mlpv/element.h */

typedef struct {
    char model[32];
    int ns, nc;
    double *A, *B, *C, *D, *F; /* column-major: ns x ns, ns x nc, nc x ns, nc x nc, ns x nc */
    char (*state_name)[32];    /* ns names, e.g. "e", "vz" */
    double mass;               /* total mass, kg */
    double offset[MLPV_MAX_CONTACTS];    /* m behind the front contact (offset[0] = 0) */
    double static_share[MLPV_MAX_CONTACTS]; /* fraction of the weight on each contact */
    int contact_state[MLPV_MAX_CONTACTS];  /* deflection state of each contact element, -1 none */
    double contact_k[MLPV_MAX_CONTACTS], contact_c[MLPV_MAX_CONTACTS];
    /* trajectory of the front contact */
    double position, speed, acceleration;
    /* Where contact k senses its velocity u'_k, relative to the contact (m, along +x):
     * 0 for a tyre; a structural controller acts at one point and senses at another. */
    double sense_offset[MLPV_MAX_CONTACTS];
    /* Gain schedule (0 knots: time invariant): A, B, C, D at each knot (front-contact
     * positions, ascending), linear in between, constant outside; see mlpv_vehicle_mats. */
    int nknots;
    double *knots, *sched; /* nknots; nknots x mlpv_vehicle_mats_size(v) */
    /* Which front contact moves the schedule: 0 its own; k >= 1 the front contact of the
     * plant's vehicle k (1-based), e.g. a parked LPV controller scheduled by vehicle 1. */
    int schedule_vehicle;
    /* Nonlinear elements (mlpv/element.h): corrections on top of the linear model. */
    int nelem;
    struct mlpv_element *elem;
} mlpv_vehicle;

/* A structural controller [K_c] (seed paper Fig. 2) as a parked, weightless "vehicle":
 * its one contact sits at the actuator (force on the structure, downward positive) and
 * senses the structure's velocity at the sensor (downward positive), through
 * x' = A x + B v_s, force = C x + D v_s (ns >= 0 states; A, B, C may be NULL if ns = 0).
 * Velocity feedback of gain g is ns = 0, D = -g. It never lifts off and carries no weight. */
MLPV_API mlpv_status mlpv_vehicle_controller(mlpv_vehicle *v, int ns, const double *A, const double *B,
                                    const double *C, double D, double actuator_x,
                                    double sensor_x, mlpv_error *err);

/* Number of doubles in one set of A, B, C, D. */
MLPV_API int mlpv_vehicle_mats_size(const mlpv_vehicle *v);
/* Matrices at front-contact position `front`: the vehicle's own when it has no schedule,
 * else interpolated into buf (mlpv_vehicle_mats_size doubles). */
MLPV_API void mlpv_vehicle_mats(const mlpv_vehicle *v, double front, double *buf, const double **A,
                       const double **B, const double **C, const double **D);
/* Give the vehicle a schedule: mats holds nknots sets of A, B, C, D (each set
 * column-major, in that order, mlpv_vehicle_mats_size doubles); knots strictly ascending. */
MLPV_API mlpv_status mlpv_vehicle_set_schedule(mlpv_vehicle *v, int nknots, const double *knots,
                                      const double *mats, mlpv_error *err);

/* Constructors fill *v (caller owns it; release with mlpv_vehicle_clear). */
MLPV_API mlpv_status mlpv_vehicle_force(mlpv_vehicle *v, double mass, mlpv_error *err);
MLPV_API mlpv_status mlpv_vehicle_sprung_mass(mlpv_vehicle *v, double mass, double stiffness,
                                     double damping, mlpv_error *err);
/* frequency in Hz, damping_ratio in [0, 1): k = m (2 pi f)^2, c = 2 zeta sqrt(k m). */
MLPV_API mlpv_status mlpv_vehicle_sprung_mass_freq(mlpv_vehicle *v, double mass, double frequency,
                                          double damping_ratio, mlpv_error *err);
MLPV_API mlpv_status mlpv_vehicle_quarter_car(mlpv_vehicle *v, double body_mass, double axle_mass,
                                     double ks, double cs, double kt, double ct, mlpv_error *err);
/* One axle of a half car: the quarter-car axle keys (N/m, N s/m, kg). */
typedef struct {
    double axle_mass, suspension_stiffness, suspension_damping, tyre_stiffness, tyre_damping;
} mlpv_axle;
/* Half car: rigid body (body_mass, pitch_inertia about its centre of gravity) on two
 * axles; contacts front (offset 0) and rear (offset axle_spacing), the centre of gravity
 * cg_to_front behind the front axle (0 < cg_to_front < axle_spacing). All displacements
 * down positive, pitch positive nose-down. States (zero at static equilibrium):
 *   e_tf, e_tr  tyre compressions        e_sf, e_sr  suspension compressions
 *   v_b, omega  body bounce velocity at the centre of gravity, pitch rate
 *   v_f, v_r    axle velocities
 * Static shares by the lever rule: front (body_mass b / L + front axle_mass) / mass,
 * b = axle_spacing - cg_to_front. Both tyres can lift off (contact elements e_tf, e_tr). */
MLPV_API mlpv_status mlpv_vehicle_half_car(mlpv_vehicle *v, double body_mass, double pitch_inertia,
                                  double axle_spacing, double cg_to_front, const mlpv_axle *front,
                                  const mlpv_axle *rear, mlpv_error *err);
/* Any linear vehicle in the convention above: ns states (0 allowed: a pure feedthrough D),
 * nc contacts (1..MLPV_MAX_CONTACTS). A (ns x ns), B (ns x nc), C (nc x ns), D (nc x nc)
 * are column-major like every matrix here (the scenario's row-major arrays are
 * transposed on reading); A, B, C may be NULL when ns = 0. axle_offsets: m behind the
 * front contact, first 0, non-decreasing; static_share: >= 0, summing to 1 (within 1e-9),
 * so contact k carries static_share[k] * mass * g. The matrices give no contact element,
 * so such a vehicle cannot lift off: contact_state is -1 and under unilateral contact its
 * contacts stay bilateral (W may go negative). States are named x1..xns. */
MLPV_API mlpv_status mlpv_vehicle_state_space(mlpv_vehicle *v, int ns, int nc, const double *A,
                                     const double *B, const double *C, const double *D,
                                     const double *axle_offsets, double mass,
                                     const double *static_share, mlpv_error *err);
/* A train (SPEC "Trains"): naxles (1..MLPV_MAX_CONTACTS) axles moving together, at
 * offsets (m behind the front axle: first 0, non-decreasing) with static loads (N, > 0),
 * one contact per axle, front to rear. The loads are weights: mass = sum(loads) / gravity
 * (gravity > 0, the plant's), static_share[k] = loads[k] / sum(loads).
 *   sprung NULL: "forces", each axle a moving constant force (no states; never lifts off).
 *   sprung given: "sprung_axles", each axle a quarter car (mlpv_vehicle_quarter_car) with
 *     the axle model's unsprung mass (axle_mass), suspension and tyre (wheel-rail contact)
 *     springs and dampers, and sprung mass loads[k] / gravity - axle_mass (must be > 0).
 *     States 4k..4k+3 are axle k's e_t, e_s, v_b, v_a (named e_t1, e_s1, v_b1, v_a1, ...);
 *     each wheel can lift off (contact element e_t). */
MLPV_API mlpv_status mlpv_vehicle_train(mlpv_vehicle *v, int naxles, const double *offsets,
                                        const double *loads, double gravity,
                                        const mlpv_axle *sprung, mlpv_error *err);

/* EN 1991-2 HSLM-A trains, which = 1..10 (A1..A10); docs/rail.md derives the geometry.
 * mlpv_hslm_a_params gives the table row (N intermediate coaches, coach length D and bogie
 * axle spacing d in m, point force P in N; any pointer may be NULL) and returns the axle
 * count 2 N + 14; mlpv_hslm_a writes the axle offsets (m behind the front axle, room for
 * MLPV_HSLM_MAX_AXLES) and loads (N; may be NULL) and returns the count. Both return -1
 * for a `which` outside 1..10. */
#define MLPV_HSLM_MAX_AXLES 50
MLPV_API int mlpv_hslm_a_params(int which, int *N, double *D, double *d, double *P);
MLPV_API int mlpv_hslm_a(int which, double *offsets, double *loads);

/* Set the trajectory: front contact at `position` when t = 0. */
MLPV_API mlpv_status mlpv_vehicle_set_motion(mlpv_vehicle *v, double position, double speed,
                                    double acceleration, mlpv_error *err);
MLPV_API mlpv_status mlpv_vehicle_copy(mlpv_vehicle *dst, const mlpv_vehicle *src, mlpv_error *err);
MLPV_API void mlpv_vehicle_clear(mlpv_vehicle *v);

/* Front-contact position and speed at time t: x0 + v t + a t^2/2; a vehicle that
 * decelerates to rest stays at rest (it never reverses). */
MLPV_API void mlpv_vehicle_motion(const mlpv_vehicle *v, double t, double *pos, double *vel);
/* 1 if the vehicle never moves (speed and acceleration 0): a structural controller. A
 * scenario's vehicles always move. */
MLPV_API int mlpv_vehicle_parked(const mlpv_vehicle *v);
/* Position of contact k at time t (offsets trail the direction of travel). */
MLPV_API double mlpv_vehicle_contact_position(const mlpv_vehicle *v, int k, double front);
/* The times t >= 0 (ascending, at most `max`) at which the front reaches position x. */
MLPV_API int mlpv_vehicle_times_at(const mlpv_vehicle *v, double x, double *t, int max);

#ifdef __cplusplus
}
#endif
#endif
