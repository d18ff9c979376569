/* System norms of a state-space system (A, B, C, D): H2, H-infinity, frequency response. */
#ifndef MLPV_NORMS_H
#define MLPV_NORMS_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/norms.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/ss.h"

#ifdef __cplusplus
extern "C" {
#endif

/* H2 norm sqrt(trace(C Wc C')), Wc the controllability Gramian (A Wc + Wc A' + B B' = 0).
 * *norm = +INFINITY (status MLPV_OK) when D != 0, when A is not Hurwitz (max Re lambda >= 0),
 * or when the Lyapunov equation is numerically singular (poles on the imaginary axis up to
 * rounding). A system with no states has norm 0 if D = 0.
 * Errors: MLPV_EINVAL (NULL, inconsistent shapes, non-finite entries), MLPV_ENUMERIC. */
MLPV_API mlpv_status mlpv_h2_norm(const mlpv_ss *sys, double *norm, mlpv_error *err);

/* Frequency response G(jw) = C (jwI - A)^-1 B + D evaluated repeatedly: A is balanced (dgebal)
 * and reduced to Hessenberg form once (dgehrd/dorghr), so each frequency costs one banded solve
 * (zgbsv, O(n^2 m)) and one small SVD. The object holds workspace: use one per thread. */
typedef struct mlpv_freqresp mlpv_freqresp;

MLPV_API mlpv_status mlpv_freqresp_create(const mlpv_ss *sys, mlpv_freqresp **fr, mlpv_error *err);
MLPV_API void mlpv_freqresp_free(mlpv_freqresp *fr);
/* Largest singular value of G(jw), w in rad/s (any sign; w = +-INFINITY gives sigma_max(D)).
 * jw on a pole gives +INFINITY with MLPV_OK. NaN w is MLPV_EINVAL. */
MLPV_API mlpv_status mlpv_freqresp_sigma_max(mlpv_freqresp *fr, double w, double *smax, mlpv_error *err);

/* One-off sigma_max(G(jw)) (builds and frees a mlpv_freqresp). */
MLPV_API mlpv_status mlpv_sigma_max(const mlpv_ss *sys, double w, double *smax, mlpv_error *err);

/* H-infinity norm details. The true norm lies in [lower, upper]: lower = sigma_max(G(j peak_freq))
 * is attained, upper = lower (1 + 2 tol) is certified by a Hamiltonian without imaginary-axis
 * eigenvalues (when converged is 1). */
typedef struct {
    double norm;      /* = lower; +INFINITY for an unstable A */
    double peak_freq; /* rad/s, >= 0; +INFINITY if the sup is sigma_max(D) at infinite
                       * frequency; for an unstable A: |Im| of the rightmost pole */
    double lower, upper;
    int iterations;  /* Hamiltonian eigenvalue problems solved */
    int evaluations; /* sigma_max evaluations */
    int converged;   /* 1: last Hamiltonian had no imaginary eigenvalues (upper certified);
                      * 0: stopped because no midpoint raised the level (rounding floor) */
} mlpv_hinf_result;

/* H-infinity norm by the level-set method of Boyd-Balakrishnan / Bruinsma-Steinbuch
 * (quadratically convergent): sup_w sigma_max(G(jw)) to relative tolerance tol (e.g. 1e-8,
 * must be in (0, 0.1]). warm_freq > 0 (rad/s) is an extra starting frequency, e.g. the peak
 * at the neighbouring grid point; <= 0 means none. The lower bound starts from sigma_max at 0,
 * infinity, warm_freq, and at |lambda| and |Im lambda| of every pole (lightly damped modes).
 * An unstable A (max Re lambda >= 0) gives norm = +INFINITY with MLPV_OK.
 * Errors: MLPV_EINVAL (NULL, shapes, non-finite entries, bad tol or warm_freq),
 * MLPV_ENOMEM, MLPV_ENUMERIC (LAPACK failure, no convergence in 60 iterations, or the final
 * check sigma_max(G(j peak_freq)) against the norm failing). */
MLPV_API mlpv_status mlpv_hinf_compute(const mlpv_ss *sys, double tol, double warm_freq,
                              mlpv_hinf_result *res, mlpv_error *err);

/* Same, returning only the norm and the peak frequency (either pointer may be NULL). */
MLPV_API mlpv_status mlpv_hinf_norm(const mlpv_ss *sys, double tol, double warm_freq, double *norm,
                           double *peak_freq, mlpv_error *err);

/* Move a warm-start frequency w0 (rad/s) onto the nearby local maximum of sigma_max(G(jw))
 * (Brent's method on log w within [w0 / 1.25, 1.25 w0], resolution 3e-6 relative): *w_out,
 * *s_out the frequency and sigma there, evals (may be NULL) the sigma evaluations. w0 <= 0 or
 * not finite: *w_out = w0, *s_out = NAN, nothing evaluated. */
MLPV_API mlpv_status mlpv_hinf_refine_peak(const mlpv_ss *sys, double w0, double *w_out, double *s_out,
                                  int *evals, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
