/* The LPV plant: continuum + vehicles + road joined by the moving contacts.
 *
 * State x = [s (2N continuum states: q, q' for real modes); vehicle states in order].
 * Contact j of the whole system sits at zeta_j(t) and carries W_j = d_j + y_j, where
 * d_j is its static weight share (gravity, Eq. 14) and y_j the vehicle's dynamic force.
 * Each vehicle is driven by its contact velocities (Eqs. 19-20)
 *     u'_j = cv(zeta_j).s + zetadot_j cx(zeta_j).s + r'_j,   r'_j = -zetadot_j h_p'(zeta_j)
 * and the continuum by s' = A_c s + sum_j bw(zeta_j) W_j. No algebraic loop: u' depends
 * on the state only. The plant owns the parts given to it. */
#ifndef MLPV_PLANT_H
#define MLPV_PLANT_H

/* The plant layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_PLANT
#error "mlpv/plant.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/continuum.h"
#include "mlpv/matrix.h"
#include "mlpv/road.h"
#include "mlpv/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { MLPV_CONTACT_BILATERAL = 0, MLPV_CONTACT_UNILATERAL = 1 } mlpv_contact_law;

typedef struct {
    mlpv_continuum *cont;
    int nveh;
    mlpv_vehicle *veh;
    mlpv_road *road; /* may be NULL: smooth */
    double gravity;
    mlpv_contact_law contact;
    /* derived */
    int ns;          /* 2N */
    int nx;          /* ns + sum of vehicle states */
    int ncontacts;   /* m */
    int *veh_offset; /* first state of vehicle v in x (nveh) */
    int *contact_veh, *contact_local; /* vehicle and local index of contact j (m) */
    double *d;       /* static force of contact j, N (m) */
    /* Algebraic-loop check (seed paper Sec. 3): the continuum's velocity feed-through
     * w_t(x) <- cw(x).bw(x') W (zero for real modes, small for truncated complex modes)
     * times the vehicles' largest |D| (contact damping): the relative error of the contact
     * damper forces if it is neglected. The plant neglects it up to 1e-2 and refuses to
     * build above (MLPV_EINVAL, with an explanation). */
    double loop_gain;
} mlpv_plant;

/* Build a plant from its parts; on success the plant owns cont, the vehicles array
 * (nveh entries, malloc'd) and road; on failure the caller still owns them. */
MLPV_API mlpv_status mlpv_plant_create(mlpv_continuum *cont, mlpv_vehicle *veh, int nveh, mlpv_road *road,
                              double gravity, mlpv_contact_law contact, mlpv_plant **out,
                              mlpv_error *err);
MLPV_API void mlpv_plant_free(mlpv_plant *p);

/* Contacts with the road: the first m_road of the m contacts. A structural controller
 * (mlpv_vehicle_controller, appended last by mlpv_synth_close) is a "vehicle" only to
 * the equations: its contacts are actuators, which no channel, result or plot counts as
 * contacts (channels d, dK, road and W range over the road contacts). */
MLPV_API int mlpv_plant_road_contacts(const mlpv_plant *p);

/* The front-contact position that moves vehicle v's gain schedule at contact positions
 * zeta (m entries): its own front contact's, or its schedule_vehicle's (mlpv/vehicle.h). */
MLPV_API double mlpv_plant_schedule_front(const mlpv_plant *p, int v, const double *zeta);
/* Contact positions and speeds at time t (m each). */
MLPV_API void mlpv_plant_contacts(const mlpv_plant *p, double t, double *zeta, double *zetadot);

/* Frozen system at positions zeta and speeds zetadot (m each): x' = A x + Bd d + Br hdot,
 * d the contact force disturbance (N, downward), hdot the road elevation rate under each
 * contact (m/s, upward). A is nx x nx; Bd, Br are nx x m (either may be NULL). */
MLPV_API mlpv_status mlpv_plant_frozen(const mlpv_plant *p, const double *zeta, const double *zetadot,
                              mlpv_mat *A, mlpv_mat *Bd, mlpv_mat *Br, mlpv_error *err);

/* Workspace for the time-varying right-hand side (one per thread). */
typedef struct mlpv_plant_work mlpv_plant_work;
MLPV_API mlpv_status mlpv_plant_work_create(const mlpv_plant *p, mlpv_plant_work **out, mlpv_error *err);
MLPV_API void mlpv_plant_work_free(mlpv_plant_work *w);

/* Right-hand side x' = f(t, x). in_contact[j] (m flags, NULL = all in contact) selects the
 * unilateral contacts that touch; W (m, may be NULL) receives the total contact forces. */
MLPV_API void mlpv_plant_rhs(const mlpv_plant *p, mlpv_plant_work *w, double t, const double *x,
                    const int *in_contact, double *xdot, double *W);
/* Dense Jacobian df/dx (nx x nx, column-major with leading dimension ld). */
MLPV_API void mlpv_plant_jacobian(const mlpv_plant *p, mlpv_plant_work *w, double t, const int *in_contact,
                         double *J, int ld);

/* Bridge response at x: deflection, velocity, acceleration (any may be NULL); xdot must
 * be the right-hand side at (t, x) when acc is wanted. */
MLPV_API void mlpv_plant_bridge(const mlpv_plant *p, const double *x, const double *xdot, double pos,
                       double *w, double *v, double *a);

/* Which linearisation the plant's frozen matrices use: "static_equilibrium" (the linear
 * model: every element at (0, 0)) or "linearize_at" (some element has lin_set). */
MLPV_API const char *mlpv_plant_linearization(const mlpv_plant *p);

#ifdef __cplusplus
}
#endif
#endif
