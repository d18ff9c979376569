/* The continuum (bridge) behind one interface: a time-invariant modal model.
 *
 * Every continuum model, real-mode or complex-mode, is presented to the plant as
 * N mode pairs with a 2N real state s. Mode n couples s[n] and s[N+n]:
 *     s'[n]   = a11[n] s[n] + a12[n] s[N+n]
 *     s'[N+n] = a21[n] s[n] + a22[n] s[N+n]      (+ force terms below)
 * Proportionally damped (Eqs. 16-18): s = [q; q'], a = [0 1; -w^2 -2 z w].
 * Complex modes (Eqs. 6-8): s = [q^R; q^I], a = [alpha -eta; eta alpha].
 * At any position x the model gives four 2N-vectors:
 *     bw: s' += bw * W for a point force W (downward positive) at x
 *     cw: deflection    w(x)   = cw . s
 *     cv: velocity      w_t(x) = cv . s      (no feed-through: see the algebraic-loop check)
 *     cx: slope         w_x(x) = cx . s
 * All four are zero outside [0, length] (the extended domain). */
#ifndef MLPV_CONTINUUM_H
#define MLPV_CONTINUUM_H

#include "mlpv/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mlpv_continuum mlpv_continuum;

struct mlpv_continuum {
    char model[32];
    int nmodes;    /* N; the state has 2N entries */
    double length; /* m */
    double *a11, *a12, *a21, *a22; /* N each */
    /* Evaluate the vectors at x; any output pointer may be NULL. */
    void (*eval)(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx);
    void *impl;
    void (*free_impl)(void *impl);
};

/* Simply supported Euler-Bernoulli beam, mass-normalised sine modes.
 * Give EI > 0, or EI = 0 and first_frequency > 0 (Hz). damping has ndamping entries:
 * 1 (same ratio for all modes) or nmodes (one per mode), each in [0, 1). */
mlpv_status mlpv_continuum_simply_supported(double length, double mass_per_length, double EI,
                                            double first_frequency, const double *damping,
                                            int ndamping, int nmodes, mlpv_continuum **out,
                                            mlpv_error *err);

void mlpv_continuum_free(mlpv_continuum *c);

/* Eigenvalues of the free continuum, 2N of them (re, im each of length 2N). */
mlpv_status mlpv_continuum_eigenvalues(const mlpv_continuum *c, double *re, double *im,
                                       mlpv_error *err);

/* Static deflection at x of point forces F[k] at positions pos[k] (k < nf), from the
 * retained modes: s = -A^-1 sum bw F, w = cw . s. */
mlpv_status mlpv_continuum_static(const mlpv_continuum *c, int nf, const double *pos,
                                  const double *F, double x, double *w, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
