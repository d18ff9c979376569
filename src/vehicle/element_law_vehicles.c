/* The vehicles built with laws: the linear model from the laws' tangents at static
 * equilibrium, an element wherever a law is not linear (mlpv/element.h). */
#include "mlpv/element.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An element under construction: laws by reference (copied when attached). */
typedef struct {
    mlpv_element e;
    int nonlinear;
} draft;

static mlpv_status start(draft *d, const char *name, int ns, const mlpv_law *spring,
                         const mlpv_law *damper, double static_force, double gravity,
                         mlpv_error *err)
{
    memset(d, 0, sizeof *d);
    if (!spring || !damper) return MLPV_FAIL(err, MLPV_EINVAL, "%s: law is NULL", name);
    snprintf(d->e.name, sizeof d->e.name, "%s", name);
    d->e.ns = ns, d->e.contact = -1;
    d->e.spring = *spring, d->e.damper = *damper; /* shallow: attach deep-copies */
    d->e.static_force = static_force, d->e.gravity = gravity;
    d->nonlinear = spring->kind != MLPV_LAW_LINEAR || damper->kind != MLPV_LAW_LINEAR;
    return mlpv_element_prepare(&d->e, err);
}

static mlpv_status attach(mlpv_vehicle *v, draft *d, int n, mlpv_error *err)
{
    mlpv_status s = MLPV_OK;
    for (int i = 0; i < n && !s; i++)
        if (d[i].nonlinear) s = mlpv_vehicle_add_element(v, &d[i].e, err);
    if (s) mlpv_vehicle_clear(v);
    return s;
}

static int valid_gravity(double g)
{
    return isfinite(g) && g >= 0;
}

/* States (e, vz): spring + damper on e, e' = vz - u', m vz' = -force, y = force. */
mlpv_status mlpv_vehicle_sprung_mass_laws(mlpv_vehicle *v, double mass, const mlpv_law *spring,
                                          const mlpv_law *damper, double gravity, mlpv_error *err)
{
    if (!v) return MLPV_FAIL(err, MLPV_EINVAL, "vehicle is NULL");
    if (!(isfinite(mass) && mass > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "mass must be > 0 (got %g)", mass);
    if (!valid_gravity(gravity)) return MLPV_FAIL(err, MLPV_EINVAL, "gravity must be >= 0");
    draft d;
    mlpv_status s = start(&d, "spring", 2, spring, damper, mass * gravity, gravity, err);
    if (s || (s = mlpv_vehicle_sprung_mass(v, mass, d.e.k0, d.e.c0, err))) return s;
    d.e.a[0] = 1, d.e.r[1] = 1, d.e.q[0] = -1, d.e.F[1] = -1 / mass, d.e.h[0] = 1;
    d.e.contact = 0;
    return attach(v, &d, 1, err);
}

/* States (e_t, e_s, v_b, v_a). */
mlpv_status mlpv_vehicle_quarter_car_laws(mlpv_vehicle *v, double mb, double ma,
                                          const mlpv_law laws[4], double gravity, mlpv_error *err)
{
    if (!v || !laws) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (!(isfinite(mb) && mb > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "body_mass must be > 0 (got %g)", mb);
    if (!(isfinite(ma) && ma > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "axle_mass must be > 0 (got %g)", ma);
    if (!valid_gravity(gravity)) return MLPV_FAIL(err, MLPV_EINVAL, "gravity must be >= 0");
    draft d[2];
    mlpv_status s;
    if ((s = start(&d[0], "suspension", 4, &laws[0], &laws[1], mb * gravity, gravity, err)) ||
        (s = start(&d[1], "tyre", 4, &laws[2], &laws[3], (mb + ma) * gravity, gravity, err)) ||
        (s = mlpv_vehicle_quarter_car(v, mb, ma, d[0].e.k0, d[0].e.c0, d[1].e.k0, d[1].e.c0, err)))
        return s;
    mlpv_element *es = &d[0].e, *et = &d[1].e;
    es->a[1] = 1, es->r[2] = 1, es->r[3] = -1, es->F[2] = -1 / mb, es->F[3] = 1 / ma;
    et->a[0] = 1, et->r[3] = 1, et->q[0] = -1, et->F[3] = -1 / ma, et->h[0] = 1;
    et->contact = 0;
    return attach(v, d, 2, err);
}

/* States e_tf, e_tr, e_sf, e_sr, v_b, omega, v_f, v_r (mlpv_vehicle_half_car). */
mlpv_status mlpv_vehicle_half_car_laws(mlpv_vehicle *v, double mb, double I, double L, double a,
                                       double maf, double mar, const mlpv_law front[4],
                                       const mlpv_law rear[4], double gravity, mlpv_error *err)
{
    enum { TF, TR, SF, SR, VB, OM, VF, VR, NS };
    if (!v || !front || !rear) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (!(isfinite(mb) && mb > 0 && isfinite(L) && L > 0 && isfinite(a) && a > 0 && a < L &&
          isfinite(maf) && maf > 0 && isfinite(mar) && mar > 0))
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "half_car: masses, axle_spacing and cg_to_front are out of range");
    if (!valid_gravity(gravity)) return MLPV_FAIL(err, MLPV_EINVAL, "gravity must be >= 0");
    const mlpv_law *laws[2] = {front, rear};
    const char *side[2] = {"front", "rear"};
    double b = L - a, arm[2] = {a, -b}, ma[2] = {maf, mar};
    double body[2] = {mb * b / L, mb * a / L}; /* lever rule */
    draft d[4];
    mlpv_status s;
    for (int i = 0; i < 2; i++) {
        char ns[32], nt[32];
        snprintf(ns, sizeof ns, "%s.suspension", side[i]);
        snprintf(nt, sizeof nt, "%s.tyre", side[i]);
        if ((s = start(&d[2 * i], ns, NS, &laws[i][0], &laws[i][1], body[i] * gravity, gravity,
                       err)) ||
            (s = start(&d[2 * i + 1], nt, NS, &laws[i][2], &laws[i][3], (body[i] + ma[i]) * gravity,
                       gravity, err)))
            return s;
    }
    mlpv_axle ax[2];
    for (int i = 0; i < 2; i++) {
        ax[i].axle_mass = ma[i];
        ax[i].suspension_stiffness = d[2 * i].e.k0, ax[i].suspension_damping = d[2 * i].e.c0;
        ax[i].tyre_stiffness = d[2 * i + 1].e.k0, ax[i].tyre_damping = d[2 * i + 1].e.c0;
    }
    if ((s = mlpv_vehicle_half_car(v, mb, I, L, a, &ax[0], &ax[1], err))) return s;
    for (int i = 0; i < 2; i++) {
        mlpv_element *es = &d[2 * i].e, *et = &d[2 * i + 1].e;
        int va = VF + i;
        /* S acts down on the axle, up on the body at the arm (see vehicle_half_car.c) */
        es->a[SF + i] = 1, es->r[VB] = 1, es->r[OM] = arm[i], es->r[va] = -1;
        es->F[VB] = -1 / mb, es->F[OM] = -arm[i] / I, es->F[va] = 1 / ma[i];
        et->a[TF + i] = 1, et->r[va] = 1, et->q[i] = -1, et->F[va] = -1 / ma[i], et->h[i] = 1;
        et->contact = i;
    }
    return attach(v, d, 4, err);
}
