/* Periodic traffic streams: one vehicle repeated every `spacing` metres, forever.
 *
 * At speed v the plant of a stream is periodic with period T = spacing / v. One period
 * is modelled with K = ceil((L + a) / spacing) copies of the vehicle (a: its last axle's
 * offset), the ones that can touch the span within a period: copy k's front contact is
 * k * spacing past the span entry at t = 0, so copy 0 enters at t = 0 and copy K-1 has
 * left by t = T. Over [0, T] the linear dynamics x' = A(t) x + b(t) (b: gravity, the
 * static weights d_j of Eq. 14) are integrated, then the copies are relabelled: copy k
 * takes the place of copy k+1, the one that left is dropped (it no longer touches the
 * span: the extended domain) and a new one enters at rest (zero states). The period map
 * is x+ = M x + psi with the monodromy M = Shift * Phi(T):
 * - its eigenvalues are the Floquet multipliers of the stream; the largest modulus > 1
 *   means parametric instability (the response grows from period to period);
 * - its fixed point x* = (I - M)^-1 psi is the periodic steady state under gravity, from
 *   which the response over one period gives the peak deflections.
 * The road is taken smooth (a vehicle approaching on a rough road would not arrive at
 * rest) and contacts bilateral: the analysis is of the linear plant, gravity only.
 *
 * Integration: classical RK4 on the (nx+1)-square propagator of the augmented system
 * [x; 1]' = [A b; 0 0] [x; 1], with A(t) from mlpv_plant_jacobian, steps aligned with
 * every contact's entry to and exit from the span (A jumps there: the slope term), the
 * step count doubled until one more halving changes every multiplier's modulus (relative
 * to the largest) and every peak (relative) by less than `tol` (RK4 errors fall 16-fold
 * per halving). Peaks come from the step values and rates by cubic Hermite interpolation
 * (error O(h^4)). */
#ifndef MLPV_STREAM_H
#define MLPV_STREAM_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/stream.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double spacing;       /* m, > 0 */
    int nspeeds;          /* 0: the vehicle's own speed */
    const double *speeds; /* m/s, magnitudes > 0: the vehicle keeps its direction */
    int npoints;          /* bridge points (m) for the peak deflections; 0: L/2 */
    const double *points;
    double tol;    /* accepted relative change on halving the step (default 1e-8) */
    int min_steps; /* steps per period to start from, at least (default 256) */
    int max_steps; /* give up above this many steps per period (default 1 << 20) */
    /* Optional: called with the fraction done (0..1) after each speed. */
    void (*progress)(void *ctx, double fraction);
    void *progress_ctx;
} mlpv_stream_opts;

MLPV_API void mlpv_stream_opts_default(mlpv_stream_opts *o);

/* The period map at one speed. Matrices column-major. */
typedef struct {
    int nx;                    /* states of the K-copy plant: 2N + K * (vehicle states) */
    int nveh;                  /* K */
    double speed, period;      /* m/s (signed, the vehicle's direction), s */
    double *M;                 /* nx x nx monodromy */
    double *psi;               /* nx: the shifted gravity response over one period from 0 */
    double *mult_re, *mult_im; /* nx Floquet multipliers (LAPACK order) */
    double max_multiplier;
    double *xstar; /* nx: periodic state at the period start (NAN if unstable) */
    int npoints;
    double *points;        /* npoints, m */
    double *peak, *t_peak; /* npoints: largest deflection over the period (m; inf if
                            * max_multiplier >= 1) and its time after copy 0 entered (s) */
    int steps;             /* RK4 steps per period of the accepted result */
    double change;         /* relative change of the multipliers and peaks on the last halving */
} mlpv_stream_period;

/* Vehicles on the span at once for a stream of p->veh[0] at this spacing: K. */
MLPV_API int mlpv_stream_vehicles(const mlpv_plant *p, double spacing);

/* A plant of `count` copies of p->veh[0] (same continuum, gravity; smooth road, bilateral
 * contact) at constant speed `speed` (magnitude; the direction of p->veh[0]). ahead = 1:
 * copy k's front contact k * spacing past the span entry at t = 0 (the period's layout);
 * ahead = 0: k * spacing before it (a platoon whose lead enters at t = 0). The vehicles
 * are copies; the continuum's model data are borrowed from p: mlpv_plant_free the new
 * plant before p. */
MLPV_API mlpv_status mlpv_stream_plant(const mlpv_plant *p, double spacing, double speed, int count,
                              int ahead, mlpv_plant **out, mlpv_error *err);

/* The period map of the stream of p->veh[0] at speed (magnitude, > 0); o gives spacing,
 * points, tol and the step limits (its speeds are not used). */
MLPV_API mlpv_status mlpv_stream_period_compute(const mlpv_plant *p, double speed, const mlpv_stream_opts *o,
                                       mlpv_stream_period *out, mlpv_error *err);
MLPV_API void mlpv_stream_period_clear(mlpv_stream_period *r);

/* Every speed: the rows of stream.csv. */
typedef struct {
    int nspeeds, npoints;
    int nveh, nx;   /* K and the period map's states */
    double spacing; /* m */
    double f1;      /* lowest undamped bridge frequency (Hz), for the plot */
    double *speed, *period, *max_multiplier; /* nspeeds (speed: magnitude, m/s) */
    double *change;                          /* nspeeds: halving change */
    int *steps;                              /* nspeeds */
    double *points;                          /* npoints */
    double *peak;   /* nspeeds x npoints, row-major (speed i: peak + i * npoints) */
    double *t_peak; /* same layout */
    double seconds; /* wall-clock time of the analysis */
} mlpv_stream_result;

MLPV_API mlpv_status mlpv_stream_analyze(const mlpv_plant *p, const mlpv_stream_opts *o,
                                mlpv_stream_result *r, mlpv_error *err);
MLPV_API void mlpv_stream_result_clear(mlpv_stream_result *r);

/* DIR/stream.csv (SPEC): speed, period, max_multiplier, peak_<label> per point, then the
 * extensions vehicles (K), steps, halving_change. labels[i] (may be NULL: "w@%g") name
 * point i as the outputs were given, e.g. "w@10". Numbers %.10g, inf and nan spelled so. */
MLPV_API mlpv_status mlpv_stream_write_csv(const char *dir, const mlpv_stream_result *r,
                                  const char *const *labels, mlpv_error *err);
/* stream.gp -> stream.png: peak deflection (mm) per point against speed, the largest
 * Floquet multiplier on the right axis, the passing frequency v / spacing on the top axis
 * and the speeds at which it meets f1 (and f1 / 2, f1 / 3) marked. Reads stream.csv. */
MLPV_API mlpv_status mlpv_stream_plot(const char *dir, const char *title, const mlpv_stream_result *r,
                             const char *const *labels, int run, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
