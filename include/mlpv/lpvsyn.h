/* Full-order LPV synthesis on a gridded system (mlpv/lpvsys.h, SPEC "Full-order LPV
 * synthesis"): gridded, rate-bounded state feedback u = K(rho) x and full-order output feedback.
 *
 * The system's partition says the channels: inputs [w; u] (nw disturbances, nu controls),
 * outputs [z; y] (nz performance outputs first; the measurements are not used: the state is
 * measured). With X(rho) = sum_b f_b(rho) X_b and W_k = K_k X(rho_k) free at each grid
 * point, at every grid point and every vertex of the rate box:
 *   X(rho_k) > 0
 *   [ A X + X A' + B2 W + W'B2' - sum_i nu_i dX/drho_i   B1     (C1 X + D12 W)' ]
 *   [ B1'                                                -g I   D11'            ]  < 0
 *   [ C1 X + D12 W                                       D11    -g I            ]
 * with g minimised by CSDP (the dual bounded-real lemma: P = X^-1 then proves the closed
 * loop's induced L2 gain <= g). K_k = W_k X_k^-1 is computed by a Cholesky solve (no
 * inverse formed), its conditioning reported, and the closed loop with that K_k re-checked
 * independently at every grid point: its frozen eigenvalues, and the LMI above formed from
 * A + B2 K_k, C1 + D12 K_k in double precision with the certificates' scale-free test, at
 * g_opt and, if that fails, at g_opt (1 + f) for f = 1e-6, 1e-5, .., 1e-3 and `backoff`: the
 * smallest that passes is the certified gamma. As solved: the states scaled diagonally by a
 * first solution (x = T x~, t_i = X_ii^1/2), K = K~ T^-1 and X_b = T X~_b T returned. */
#ifndef MLPV_LPVSYN_H
#define MLPV_LPVSYN_H

/* The synth layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_SYNTH
#error "mlpv/lpvsyn.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpvsys.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    mlpv_lpvnorm_basis basis; /* X(rho): as for mlpv_lpvnorm (default CONSTANT) */
    int knots;                /* PWL (default 5) */
    double eps;               /* LMIs <= -eps I, X(rho_k) >= eps I (default 1e-7) */
    double min_margin;        /* our check (default 1e-10) */
    mlpv_sdp_options sdp;
    /* Output feedback only: Y(rho)'s basis, CONSTANT (default: the controller does not depend
     * on rho') or the same as `basis` when that is FILE_BASIS or PWL (the controller's A then
     * has a term linear in rho'; with PWL no grid point may be an interior knot, where Y would
     * have two slopes); and the back-off: gamma fixed at (1 + backoff) g_opt in a second
     * SDP that maximises the coupling margin (default 0.02, LPVTools' BackOffFactor 1.02).
     * State feedback: the largest back-off of its check (no second SDP). */
    mlpv_lpvnorm_basis ybasis;
    double backoff;
    /* Output feedback only: the SDP's controller variables Ah .. Dh free at every grid point (0,
     * the default), or on piecewise-linear hats with this many knots per parameter (>= 2):
     * fewer variables (121 per point on a 10-state bridge plant, per knot instead), a
     * restriction of the same LMIs (gamma can only rise), the controller still reconstructed
     * and checked point by point. */
    int ctrl_knots;
} mlpv_lpvsyn_options;

MLPV_API void mlpv_lpvsyn_options_default(mlpv_lpvsyn_options *o);

typedef struct {
    mlpv_cert_status status;  /* certified: the closed loop passed our check */
    char message[256];
    double gamma;             /* certified closed-loop bound (NAN if not certified) */
    double sdp_objective;
    double check;             /* worst closed-loop LMI value at the grid points */
    double max_abscissa;      /* worst frozen closed-loop abscissa (1/s) */
    double max_cond_x;        /* largest 2-norm condition number of X(rho_k) */
    int npoints, nx, nu, nbasis;
    mlpv_mat *K;              /* npoints gains, nu x nx */
    mlpv_mat *X;              /* nbasis matrices X_b */
    char (*bname)[MLPV_NAME_LEN];
    int sdp_vars, sdp_blocks, sdp_size, csdp_code;
    double sdp_seconds, seconds;
} mlpv_lpvsyn_sf_result;

MLPV_API void mlpv_lpvsyn_sf_result_clear(mlpv_lpvsyn_sf_result *r);

/* State feedback. r is always filled (free it); MLPV_OK whenever r says what happened.
 * Errors: MLPV_EINVAL (no partition, no disturbance, control or performance channel, bad
 * options), MLPV_ENOMEM. */
MLPV_API mlpv_status mlpv_lpvsyn_state_feedback(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *opts,
                                                mlpv_lpvsyn_sf_result *r, mlpv_error *err);

/* Output feedback x_K' = A_K x_K + B_K y, u = C_K x_K + D_K y (full order, nx states; needs
 * D22 = 0). With X(rho) = sum_b f_b X_b, Y(rho) (constant or the same basis) and, at each
 * grid point, free Ah (nx x nx), Bh (nx x ny), Ch (nu x nx), Dh (nu x ny), at every point and
 * rate vertex (X' = sum_i nu_i dX/drho_i, Y' likewise):
 *   [X I; I Y] > 0 and
 *   [ A X + X A' + B2 Ch + (B2 Ch)' - X'   *                                  *     * ]
 *   [ Ah + (A + B2 Dh C2)'                 A'Y + Y A + Bh C2 + (Bh C2)' + Y'  *     * ]  < 0
 *   [ (B1 + B2 Dh D21)'                    (Y B1 + Bh D21)'                   -g I  * ]
 *   [ C1 X + D12 Ch                        C1 + D12 Dh C2             D11 + D12 Dh D21  -g I ]
 * g minimised; then (optionally) g fixed at (1 + backoff) g_opt and the margin t of
 * [X I; I Y] >= t I maximised. The controller, with N constant over the grid (the controller's
 * states mean the same at every grid point, and no N' term): N = U S^1/2 from the SVD
 * I - Y X = U S V' at the middle grid point (the conditioning split between N and M'), and
 * M' = N^-1 (I - Y X) at each point:
 *   D_K = Dh, B_K = N^-1 (Bh - Y B2 D_K), C_K = (Ch - D_K C2 X) M'^-1,
 *   A_K = N^-1 (Ah - Y A X - N B_K C2 X - Y B2 Ch - Y' X) M'^-1
 * (LU solves, no inverse formed; cond(M') reported). The check: the closed
 * loop's frozen eigenvalues, and its bounded-real LMI with the exact symmetric completion
 * P = [Y N; N' N'(Y - X^-1)^-1 N] of X, Y, N (never formed) and its rate term, from the
 * computed A_K .. D_K, as Pi1' (.) Pi1 (Pi1 = [X I; M' 0], P Pi1 = Pi2 = [I Y; 0 N'] exactly
 * for the exact M' = N^-1 (I - Y X)), in long double, with an elementwise bound on every
 * rounding (the closed loop's, the products', the distance of the computed M' from the exact
 * one) and on the eigensolver's, at every point and rate vertex; certified only if the
 * largest eigenvalue plus the bound is below -min_margin (docs/synthesis.md). As solved: a
 * first SDP on the plant scaled uniformly (x = c x~, c^4 the ratio of the summed traces of the
 * Gramians of (A, B1) and (A, C1), rounded to a power of 2; on the plant as given if that SDP
 * fails), then the states scaled diagonally by its solution (x = T x~,
 * t_i = (X_ii / Y_ii)^1/4), then both SDPs and the check on the scaled plant (the controller
 * from y to u is the same for both). */
typedef struct {
    mlpv_cert_status status;
    char message[256];
    double gamma;        /* certified closed-loop bound (NAN if not certified) */
    double gamma_opt;    /* the first SDP's minimum */
    double check;        /* worst closed-loop LMI value at the grid points */
    double max_abscissa; /* worst frozen closed-loop abscissa at rho' = 0 (1/s) */
    double max_cond_m;   /* largest cond(M') over the points (M' = N^-1 (I - Y X)) */
    double coupling_check; /* worst scale-free value of [X I; I Y] > 0 (holds when < 0) */
    int npoints, nx, nu, ny, nparams, nbasis_x, nbasis_y;
    int rate_dependent;  /* A_K(rho, rho') = AK + sum_i rho_i' AK_rate[k nparams + i] */
    mlpv_mat *AK, *BK, *CK, *DK; /* npoints each */
    mlpv_mat *AK_rate;   /* npoints nparams (NULL unless rate_dependent) */
    int sdp_vars, sdp_blocks, sdp_size, csdp_code, csdp_code2;
    double sdp_seconds, seconds;
    double check_bound;  /* the largest rounding bound inside check (scale-free; check is
                            lambda_max + this bound at its point) */
    /* CSDP's iterations in each SDP (mlpv_sdp_info.iterations): the first, the one on the
     * plant scaled by its solution, the back-off (-1: not run or not known) */
    int sdp_iterations[3];
} mlpv_lpvsyn_of_result;

MLPV_API void mlpv_lpvsyn_of_result_clear(mlpv_lpvsyn_of_result *r);

/* Output feedback. r is always filled (free it); MLPV_OK whenever r says what happened.
 * Errors: MLPV_EINVAL (no partition or an empty channel, D22 != 0, bad options), MLPV_ENOMEM. */
MLPV_API mlpv_status mlpv_lpvsyn_output_feedback(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *opts,
                                                 mlpv_lpvsyn_of_result *r, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
