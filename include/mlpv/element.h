/* Nonlinear vehicle elements: springs and dampers with force laws.
 *
 * A vehicle keeps its LINEAR model (A, B, C, D: the tangent at static equilibrium) and
 * carries a list of elements. Element e has a dynamic deflection delta = a . x_v (its
 * total compression is delta0 + delta, delta0 the static one), a rate
 * delta' = r . x_v + q . u' (u' the vehicle's contact velocities), a column F (how its
 * force enters x_v') and a row h (how it enters the contact forces y). Its force is
 * spring(delta0 + delta) + damper(delta'); the linear model already holds
 * k0 delta + c0 delta' (k0, c0 the laws' tangents at (delta0, 0)), and the plant adds the
 * correction
 *     dF = spring(delta0 + delta) - spring(delta0) - k0 delta + damper(delta') - c0 delta'
 * through F and h. dF(0, 0) = 0, so static equilibrium stays at x = 0.
 *
 * Laws (argument: total compression for springs, compression rate for dampers, both
 * compression positive, so a rate > 0 is bump):
 *   linear     force = rate * arg
 *   bilinear   damper: bump * v for v > 0, rebound * v for v < 0 (kink at v = 0; the
 *              tangent at v = 0 is the mean of the two)
 *   piecewise  table of (arg, force) points, arg strictly increasing, force increasing
 *              (strictly for springs); monotone cubic (PCHIP, C1) or linear interpolation,
 *              extended linearly with the end slopes. A damper table must give 0 at v = 0.
 *   bump_stop  spring: base * arg + stiffness * (arg - origin - gap) when arg > origin + gap;
 *              gap is the free travel from STATIC EQUILIBRIUM (origin = delta0), so the stop
 *              is clear at rest whatever the preload
 *   coulomb    damper: force * tanh(v / smoothing) (friction of magnitude `force`, smoothed
 *              over +-smoothing m/s so the right-hand side stays smooth)
 * Kinks (bilinear at v = 0, the stop's contact, the breakpoints of a linear table) are
 * reported by mlpv_law_kinks; the simulation finds them as root events. */
#ifndef MLPV_ELEMENT_H
#define MLPV_ELEMENT_H

/* The vehicle layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_VEHICLE
#error "mlpv/element.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/status.h"
#include "mlpv/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    MLPV_LAW_LINEAR = 0,
    MLPV_LAW_BILINEAR,
    MLPV_LAW_PIECEWISE,
    MLPV_LAW_BUMP_STOP,
    MLPV_LAW_COULOMB
} mlpv_law_kind;

typedef struct {
    mlpv_law_kind kind;
    double rate;             /* linear: N/m or N s/m; bump_stop: the base spring, N/m */
    double bump, rebound;    /* bilinear, N s/m */
    double gap, stiffness;   /* bump_stop: m from static equilibrium, N/m */
    double origin;           /* bump_stop: delta0, set when attached to an element */
    double force, smoothing; /* coulomb: N, m/s */
    int npoints, linear;     /* piecewise: points; 1 = linear interpolation, 0 = PCHIP */
    double *x, *f, *s;       /* piecewise: abscissae, forces, slopes at the points */
} mlpv_law;

/* Constructors (a law owns its table: release with mlpv_law_clear). */
MLPV_API void mlpv_law_linear(mlpv_law *l, double rate);
MLPV_API mlpv_status mlpv_law_bilinear(mlpv_law *l, double bump, double rebound, mlpv_error *err);
MLPV_API mlpv_status mlpv_law_bump_stop(mlpv_law *l, double base, double gap, double stiffness,
                               mlpv_error *err);
MLPV_API mlpv_status mlpv_law_coulomb(mlpv_law *l, double force, double smoothing, mlpv_error *err);
/* spring = 1: a spring table (deflection, force), force strictly increasing; 0: a damper
 * table (velocity, force), force non-decreasing and 0 at velocity 0. */
MLPV_API mlpv_status mlpv_law_piecewise(mlpv_law *l, int n, const double *x, const double *f, int linear,
                               int spring, mlpv_error *err);
MLPV_API mlpv_status mlpv_law_copy(mlpv_law *dst, const mlpv_law *src, mlpv_error *err);
MLPV_API void mlpv_law_clear(mlpv_law *l);

/* Force and its derivative at argument `arg`. */
MLPV_API void mlpv_law_eval(const mlpv_law *l, double arg, double *force, double *deriv);
/* Arguments at which the law's derivative jumps (at most max written); returns how many. */
MLPV_API int mlpv_law_kinks(const mlpv_law *l, double *arg, int max);
/* Total compression at which a spring law carries `force` (monotone inverse). */
MLPV_API mlpv_status mlpv_law_solve(const mlpv_law *l, double force, double *arg, mlpv_error *err);

#define MLPV_ELEMENT_MAX_STATES 16

typedef struct mlpv_element {
    char name[32];                     /* "spring", "suspension", "tyre", "front.tyre", ... */
    int ns;                            /* the vehicle's states */
    double a[MLPV_ELEMENT_MAX_STATES]; /* delta = a . x_v */
    double r[MLPV_ELEMENT_MAX_STATES]; /* delta' = r . x_v + q . u' */
    double F[MLPV_ELEMENT_MAX_STATES]; /* x_v' += F dF */
    double q[MLPV_MAX_CONTACTS];       /* rate per contact velocity */
    double h[MLPV_MAX_CONTACTS];       /* y += h dF */
    int contact;                       /* the contact whose element this is (lifts off), or -1 */
    mlpv_law spring, damper;
    double static_force, gravity; /* N; the gravity the preload was computed with */
    double delta0, k0, c0;        /* static compression; tangents in the linear model */
    /* Frozen analysis: linearise at this dynamic deflection and rate instead of (0, 0). */
    int lin_set;
    double lin_delta, lin_rate;
} mlpv_element;

/* Fill the element's preload and tangents from its laws: delta0 solves
 * spring(delta0) = static_force, k0 = spring'(delta0), c0 = damper'(0) (> 0 and >= 0). */
MLPV_API mlpv_status mlpv_element_prepare(mlpv_element *e, mlpv_error *err);

/* Vehicles with laws: like the linear constructors, with each stiffness and damping given as
 * a law; the linear model is built from the laws' tangents at static equilibrium under
 * `gravity`, and an element is attached wherever a law is not linear. Elements: sprung_mass
 * "spring" (spring + damper on e); quarter_car "suspension", "tyre"; half_car
 * "front.suspension", "front.tyre", "rear.suspension", "rear.tyre". laws[] order per axle:
 * suspension stiffness, suspension damping, tyre stiffness, tyre damping. The laws are
 * copied. */
MLPV_API mlpv_status mlpv_vehicle_sprung_mass_laws(mlpv_vehicle *v, double mass, const mlpv_law *spring,
                                          const mlpv_law *damper, double gravity, mlpv_error *err);
MLPV_API mlpv_status mlpv_vehicle_quarter_car_laws(mlpv_vehicle *v, double body_mass, double axle_mass,
                                          const mlpv_law laws[4], double gravity, mlpv_error *err);
MLPV_API mlpv_status mlpv_vehicle_half_car_laws(mlpv_vehicle *v, double body_mass, double pitch_inertia,
                                       double axle_spacing, double cg_to_front,
                                       double front_axle_mass, double rear_axle_mass,
                                       const mlpv_law front[4], const mlpv_law rear[4],
                                       double gravity, mlpv_error *err);
/* Attach an element (copied; its laws deep-copied) to a vehicle. */
MLPV_API mlpv_status mlpv_vehicle_add_element(mlpv_vehicle *v, const mlpv_element *e, mlpv_error *err);
/* Element by name, or NULL. */
MLPV_API mlpv_element *mlpv_vehicle_element(mlpv_vehicle *v, const char *name);

#ifdef __cplusplus
}
#endif
#endif
