/* Continuous Lyapunov equations (Bartels-Stewart) and the frozen Lyapunov test. */
#ifndef MLPV_LYAP_H
#define MLPV_LYAP_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/lyap.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/matrix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Solve  A X + X A' + Q = 0  (trans 'N')  or  A' X + X A + Q = 0  (trans 'T').
 * A is n x n, Q symmetric n x n (checked to 1e-12 relative). X is allocated here
 * (n x n, symmetrised); on error X is left zeroed (free it anyway, it accepts that).
 * Method: balancing (dgebal, diagonal scaling only), real Schur form A = U T U' (dgees),
 * dtrsyl on T, back-transform.
 * Errors: MLPV_EINVAL (NULL, shapes, non-finite, non-symmetric Q, bad trans),
 * MLPV_ENUMERIC when the equation is (nearly) singular, i.e. A has eigenvalues with
 * lambda_i + lambda_j ~ 0 (dtrsyl perturbed them, info = 1) or the solution had to be
 * scaled down to avoid overflow (scale < 1), or when dgees fails. */
MLPV_API mlpv_status mlpv_lyap_solve(char trans, const mlpv_mat *A, const mlpv_mat *Q, mlpv_mat *X,
                            mlpv_error *err);

/* Frozen Lyapunov test: solve A'P + P A = -I and set *is_pd = 1 iff P is positive definite,
 * else 0. The test is dsyev on S P S, S = diag(P_ii^-1/2) (same inertia as P, unit diagonal):
 * P > 0 iff every P_ii > 0 and lambda_min(S P S) > n eps lambda_max(S P S), so badly scaled
 * states (modal q and q') do not fool it. A singular equation (eigenvalues with
 * lambda_i + lambda_j ~ 0, e.g. undamped modes) gives *is_pd = 0 and MLPV_OK: no Lyapunov
 * certificate exists there. By Lyapunov's theorem *is_pd = 1 iff A is Hurwitz, up to rounding.
 * Optional min_eig (NULL allowed) receives lambda_min(S P S) (in (0, 1] when P > 0; -1 if some
 * P_ii <= 0; -INFINITY when the equation is singular). */
MLPV_API mlpv_status mlpv_lyap_check(const mlpv_mat *A, int *is_pd, double *min_eig, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
