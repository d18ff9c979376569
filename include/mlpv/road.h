/* Road surface elevation h(x), upward positive, seen through a tyre patch.
 *
 * A road is a sum of features (smooth, bump, pothole, iso8608, table). The vehicle
 * feels the moving average of h over a patch of length p centred on the contact:
 *     h_p(x) = (1/p) * integral_{x-p/2}^{x+p/2} h,   h_p'(x) = (h(x+p/2) - h(x-p/2)) / p
 * so a rectangular edge has a finite slope; p = 0 disables the filter. */
#ifndef MLPV_ROAD_H
#define MLPV_ROAD_H

/* The road layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_ROAD
#error "mlpv/road.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/status.h"

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mlpv_road mlpv_road;

typedef enum { MLPV_SHAPE_COSINE = 0, MLPV_SHAPE_RECTANGULAR = 1 } mlpv_road_shape;

/* A smooth road with the given patch length (m, >= 0; SPEC default 0.24). */
MLPV_API mlpv_status mlpv_road_create(double patch, mlpv_road **out, mlpv_error *err);
MLPV_API void mlpv_road_free(mlpv_road *r);

/* A bump (sign +1) or pothole (sign -1) starting at `at`, `length` long, `height` > 0 deep. */
MLPV_API mlpv_status mlpv_road_add_bump(mlpv_road *r, double at, double length, double height, int sign,
                               mlpv_road_shape shape, mlpv_error *err);
/* ISO 8608 random profile: class 'A'..'H', seeded generator (same seed, same road on every
 * machine), spatial frequency band [n_lo, n_hi] cycles/m (SPEC: 0.01..4), reference
 * n0 (cycles/m, default 0.1), waviness w (default 2), over x in [x_from, x_to].
 * n0 = 0, waviness = 0 and n_lo = n_hi = 0 select those defaults. */
MLPV_API mlpv_status mlpv_road_add_iso8608(mlpv_road *r, char road_class, unsigned long long seed,
                                  double n0, double waviness, double n_lo, double n_hi,
                                  double x_from, double x_to, mlpv_error *err);
/* Tabulated profile: n points (x ascending, h), interpolated smoothly; h = 0 outside. */
MLPV_API mlpv_status mlpv_road_add_table(mlpv_road *r, int n, const double *x, const double *h,
                                mlpv_error *err);

/* Elevation seen by a contact at x (patch-filtered), and its slope dh/dx. */
MLPV_API void mlpv_road_eval(const mlpv_road *r, double x, double *h, double *dhdx);
/* Positions at which h_p' is not smooth (edges of features, widened by the patch):
 * writes up to max of them, ascending, and returns how many there are in all. */
MLPV_API int mlpv_road_breakpoints(const mlpv_road *r, double *x, int max);

/* The generator behind iso8608, public so its stream can be pinned and reused:
 * xoshiro256** (Blackman & Vigna) with its state seeded by four SplitMix64 outputs. */
typedef struct {
    uint64_t s[4];
} mlpv_rng;
MLPV_API void mlpv_rng_seed(mlpv_rng *g, uint64_t seed);
MLPV_API uint64_t mlpv_rng_next(mlpv_rng *g);
MLPV_API double mlpv_rng_uniform(mlpv_rng *g); /* in [0, 1): the top 53 bits times 2^-53 */

#ifdef __cplusplus
}
#endif
#endif
