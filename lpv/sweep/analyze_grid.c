/* Grid points to contact positions and speeds: where every vehicle is when vehicle 1's
 * front contact is at a grid position (mlpv/analyze.h). */
#include "mlpv/analyze.h"

#include <math.h>

static double direction(const mlpv_vehicle *v)
{
    return v->speed != 0 ? (v->speed > 0 ? 1 : -1) : (v->acceleration < 0 ? -1 : 1);
}

/* Front position and speed at t: the trajectory, or constant speed V in the vehicle's own
 * direction when V > 0 (the speed axis). */
static void motion(const mlpv_vehicle *v, double V, double t, double *pos, double *vel)
{
    if (V > 0) {
        *pos = v->position + direction(v) * V * t;
        *vel = direction(v) * V;
    } else {
        mlpv_vehicle_motion(v, t, pos, vel);
    }
}

/* Time a decelerating vehicle comes to rest, else INFINITY (as in vehicle.c). */
static double stop_time(const mlpv_vehicle *v, double V)
{
    if (V <= 0 && v->speed != 0 && v->acceleration != 0 && (v->speed > 0) != (v->acceleration > 0))
        return -v->speed / v->acceleration;
    return INFINITY;
}

static void contacts_at(const mlpv_plant *p, double V, double t, double shift, double *zeta,
                        double *zetadot)
{
    for (int j = 0; j < p->ncontacts; j++) {
        const mlpv_vehicle *v = &p->veh[p->contact_veh[j]];
        double pos, vel;
        motion(v, V, t, &pos, &vel);
        zeta[j] = mlpv_vehicle_contact_position(v, p->contact_local[j], pos) + shift;
        zetadot[j] = vel;
    }
}

mlpv_status mlpv_analyze_contacts(const mlpv_plant *p, double X, double V, double *zeta,
                                  double *zetadot, double *time, mlpv_error *err)
{
    if (!p || !zeta || !zetadot) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (p->nveh < 1) return MLPV_FAIL(err, MLPV_EINVAL, "the plant has no vehicle");
    if (!isfinite(X) || isnan(V) || isinf(V))
        return MLPV_FAIL(err, MLPV_EINVAL, "grid position %g, speed %g: must be finite", X, V);
    const mlpv_vehicle *v1 = &p->veh[0];
    double t = NAN;
    int reached = 0;
    if (V > 0) {
        t = (X - v1->position) / (direction(v1) * V);
        reached = t >= 0;
    } else {
        double ts[2];
        if (mlpv_vehicle_times_at(v1, X, ts, 2) > 0) t = ts[0], reached = 1;
    }
    if (reached) {
        contacts_at(p, V, t, 0, zeta, zetadot);
    } else { /* constant offsets from the nearest reachable state */
        int behind = direction(v1) * (X - v1->position) < 0;
        double tref = behind ? 0 : stop_time(v1, V), front, vel;
        if (!isfinite(tref)) tref = 0; /* a vehicle that never moves */
        motion(v1, V, tref, &front, &vel);
        contacts_at(p, V, tref, X - front, zeta, zetadot);
        t = vel != 0 ? tref + (X - front) / vel : NAN;
    }
    if (time) *time = t == 0 ? 0 : t; /* no -0 in the reports */
    return MLPV_OK;
}
