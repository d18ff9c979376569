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

/* The bridge layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_BRIDGE
#error "mlpv/continuum.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mlpv_continuum mlpv_continuum;

struct mlpv_continuum {
    char model[32];
    int nmodes;    /* N; the state has 2N entries */
    double length; /* m */
    /* m: the middle of the longest span, where the DAF is measured (multi-span beams);
     * 0 means length / 2 (one span, or spans the model does not know: tables) */
    double midspan;
    double *a11, *a12, *a21, *a22; /* N each */
    /* Evaluate the vectors at x; any output pointer may be NULL. Outside [0, length] every
     * vector is exactly zero (a contact off the span acts on nothing): the plant and the
     * summary skip contacts there without calling it. */
    void (*eval)(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx);
    void *impl;
    void (*free_impl)(void *impl);
};

/* Simply supported Euler-Bernoulli beam, mass-normalised sine modes.
 * Give EI > 0, or EI = 0 and first_frequency > 0 (Hz). damping has ndamping entries:
 * 1 (same ratio for all modes) or nmodes (one per mode), each in [0, 1). */
MLPV_API mlpv_status mlpv_continuum_simply_supported(double length, double mass_per_length, double EI,
                                            double first_frequency, const double *damping,
                                            int ndamping, int nmodes, mlpv_continuum **out,
                                            mlpv_error *err);

/* Continuous Euler-Bernoulli beam over nspans spans (lengths spans[j] > 0, length = their
 * sum), pinned at both ends and at every inner support (w = 0 there, slope and moment
 * continuous). EI and mass_per_length: nEI / nmass values, 1 (uniform) or nspans (one per
 * span). Exact modes (Wittrick-Williams count, bisection to 1e-13 relative), mass-
 * normalised, sign such that phi'(0) > 0. damping as for simply_supported. */
MLPV_API mlpv_status mlpv_continuum_continuous(int nspans, const double *spans, const double *EI, int nEI,
                                      const double *mass_per_length, int nmass,
                                      const double *damping, int ndamping, int nmodes,
                                      mlpv_continuum **out, mlpv_error *err);

/* Real modes from a table, as exported by finite-element programs: n rows x[i] (from 0,
 * strictly increasing; length = x[n-1]) and phi (n x N, column-major, mode m in column m),
 * natural frequencies freq_hz (N, Hz), damping as for simply_supported. Shapes and slopes
 * are not-a-knot cubic splines (errors O(h^4) and O(h^3)). Checked: n >= 4, finite values,
 * every mode within 1e-3 of its max |phi| of 0 at both ends (supports), and mass-normalised:
 * mass_per_length * int phi^2 (exact quadrature of the spline) within 1 % of 1 (the modes
 * are used as given, not rescaled). */
MLPV_API mlpv_status mlpv_continuum_modes_table(int n, const double *x, const double *phi, int N,
                                       const double *freq_hz, const double *damping,
                                       int ndamping, double mass_per_length,
                                       mlpv_continuum **out, mlpv_error *err);

/* The general (non-self-adjoint) complex-mode form of seed paper Eqs. (3)-(8) from tables:
 * N modes, each one complex-conjugate pair given once by lambda_n = lambda_re[n] +
 * i lambda_im[n] (lambda_re < 0: the free continuum decays; lambda_im > 0), its right
 * eigenfunction phi_n and its left one psi_n, tabulated at n rows x[i] (from 0, strictly
 * increasing; length = x[n-1]); phi_re, phi_im, psi_re, psi_im are n x N, column-major.
 * Normalised so that Eqs. (3)-(5) hold as written:
 *     q_n' = lambda_n q_n + conj(psi_n(zeta)) W / lambda_n,     w(x) = sum_n Re(phi_n(x) q_n),
 * i.e. int conj(psi_m) ((lambda_m + lambda_n) L_M + L_D) phi_n dx = 2 lambda_n delta_mn over
 * the modes and their conjugates (L_M, L_D the mass and damping operators). The state is s = [q^R;
 * q^I] with blocks [alpha -eta; eta alpha], bw = [Re; Im](conj(psi)/lambda), cw = [Re; -Im](phi),
 * cv = [Re; -Im](lambda phi) and cx = [Re; -Im](phi'). The functions are not-a-knot cubic
 * splines (O(h^4); slopes O(h^3)). Checked: n >= 4, finite values, lambda as above, every
 * phi_n and psi_n nonzero and within 1e-3 of its max |.| of 0 at both ends (supports).
 * Biorthogonality cannot be checked without the operators; a psi that breaks it usually
 * shows as a velocity feed-through, which mlpv_plant_create refuses (algebraic loop).
 * N is at most MLPV_COMPLEX_MODES_MAX. */
#define MLPV_COMPLEX_MODES_MAX 1000
MLPV_API mlpv_status mlpv_continuum_complex_modes(int n, const double *x, int N, const double *lambda_re,
                                         const double *lambda_im, const double *phi_re,
                                         const double *phi_im, const double *psi_re,
                                         const double *psi_im, mlpv_continuum **out,
                                         mlpv_error *err);

MLPV_API void mlpv_continuum_free(mlpv_continuum *c);

/* Where the DAF and the default outputs are measured: c->midspan, or length / 2. */
MLPV_API double mlpv_continuum_midspan(const mlpv_continuum *c);

/* Eigenvalues of the free continuum, 2N of them (re, im each of length 2N). */
MLPV_API mlpv_status mlpv_continuum_eigenvalues(const mlpv_continuum *c, double *re, double *im,
                                       mlpv_error *err);

/* Mode n's (0-based) undamped natural frequency in Hz and damping ratio, from its 2x2
 * block: sqrt(det) / (2 pi) and -trace / (2 sqrt(det)); for real modes omega_n / (2 pi) and
 * zeta_n, for complex modes |lambda_n| / (2 pi) and -Re(lambda_n) / |lambda_n|. Either
 * pointer may be NULL; 0 and 0 for a block with det <= 0 (no oscillation). */
MLPV_API void mlpv_continuum_mode(const mlpv_continuum *c, int n, double *freq_hz, double *zeta);

/* EN 1991-2 for railway bridges (docs/rail.md, "Railway outputs").
 *
 * The frequency range of a dynamic analysis (EN 1991-2 6.4.6.5 (3), EN 1990 A2.4.4.2.1
 * (4)P): modes up to max(30 Hz, 1.5 n0, n3), n0 the first natural frequency and n3 that of
 * the third mode. From the model's modes, sorted by frequency: kept = N, n0 the lowest,
 * n3 the third lowest (NAN when N < 3; the cut-off is then max(30, 1.5 n0) and the model
 * is not enough, it lacks the third mode), highest the highest; enough = N >= 3 and
 * highest >= cutoff. */
typedef struct {
    int kept;
    double n0, n3, highest, cutoff; /* Hz */
    int enough;
} mlpv_en1991_modes;
MLPV_API void mlpv_en1991_mode_cutoff(const mlpv_continuum *c, mlpv_en1991_modes *out);

/* The additional damping for vehicle-bridge interaction of EN 1991-2 6.4.6.3.1 (3),
 * Eq. (6.13), Figure 6.15, for spans L < 30 m, as a ratio (the code gives it in %):
 *     Delta zeta = (0.0187 L - 0.00064 L^2) / (1 - 0.0441 L - 0.0044 L^2 + 0.000255 L^3) / 100.
 * 0 for L <= 0, for L >= 30 m, and where the formula turns negative (29.22 m < L < 30 m). */
MLPV_API double mlpv_en1991_additional_damping(double L);

/* Static deflection at x of point forces F[k] at positions pos[k] (k < nf), from the
 * retained modes: s = -A^-1 sum bw F, w = cw . s. */
MLPV_API mlpv_status mlpv_continuum_static(const mlpv_continuum *c, int nf, const double *pos,
                                  const double *F, double x, double *w, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
