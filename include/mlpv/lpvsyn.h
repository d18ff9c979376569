/* Full-order LPV synthesis on a gridded system (mlpv/lpvsys.h, SPEC "Full-order LPV
 * synthesis"). This layer so far: gridded, rate-bounded state feedback u = K(rho) x.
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
 * A + B2 K_k, C1 + D12 K_k in double precision with the certificates' scale-free test. */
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

#ifdef __cplusplus
}
#endif
#endif
