/* Eigenvalue curves over a parameter grid: matching, spectral abscissa, damping. */
#ifndef MLPV_EIGTRACK_H
#define MLPV_EIGTRACK_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/eigtrack.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reorder the n eigenvalues (re[i], im[i]) of grid point k in place so that entry i continues
 * the curve whose value at point k-1 is (prev_re[i], prev_im[i]). The assignment minimises the
 * total squared distance to the predicted values (Hungarian algorithm, O(n^3), exact).
 * The prediction is prev itself, or the linear extrapolation 2 prev - prev2 when prev2_re and
 * prev2_im (point k-2, same order) are given: needed to keep two branches apart where they
 * cross. Pass NULL for both at the second grid point.
 * Errors: MLPV_EINVAL (NULL arrays, n < 0, non-finite values), MLPV_ENOMEM. */
MLPV_API mlpv_status mlpv_eig_track(int n, const double *prev_re, const double *prev_im,
                           const double *prev2_re, const double *prev2_im, double *re, double *im,
                           mlpv_error *err);

/* Spectral abscissa max_i re[i]; -INFINITY for n = 0, NaN for NULL. */
MLPV_API double mlpv_eig_abscissa(int n, const double *re);

/* Minimum damping ratio min_i -re[i] / |lambda_i| over the eigenvalues with
 * |lambda_i| > 1e-12 * max_j |lambda_j| (and > DBL_MIN). A real eigenvalue has ratio +1
 * (stable) or -1 (unstable); unstable complex ones are negative. Zero eigenvalues (rigid-body
 * modes, integrators) have no damping ratio and are skipped. Returns NaN when no eigenvalue
 * qualifies (n = 0 or all zero) or for NULL arrays. */
MLPV_API double mlpv_eig_min_damping(int n, const double *re, const double *im);

#ifdef __cplusplus
}
#endif
#endif
