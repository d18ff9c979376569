/* A generic gridded LPV system (SPEC "Generic LPV systems"): state-space matrices sampled on a
 * tensor grid of named scheduling parameters, each with a rate bound, optionally with basis
 * functions for parameter-dependent Lyapunov matrices. It is what an mlpv-lpv file holds
 * (format 1 as mlpv export writes it, format 2 for any system), and what the rate-bounded
 * induced-L2 analysis (mlpv_lpvnorm, the lpvnorm problem) and the frozen analysis work on.
 *
 *   x' = A(rho) x + B(rho) u,   y = C(rho) x + D(rho) u,   rho = (rho_1, .., rho_np)
 *   rho_i in its grid values, rho_i' in [rate_lo_i, rate_hi_i]
 *
 * Point k of the grid is the multi-index (i_1, .., i_np), first parameter slowest:
 * k = ((i_1 n_2 + i_2) n_3 + i_3) ... Matrices are stacked column-major as in mlpv_lpv_table:
 * A_k(i, j) = A[i + j nx + k nx nx], B_k(i, j) = B[i + j nx + k nx nu], C_k(i, j) =
 * C[i + j ny + k ny nx], D_k(i, j) = D[i + j ny + k ny nu]. */
#ifndef MLPV_LPVSYS_H
#define MLPV_LPVSYS_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/lpvsys.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/cert.h"
#include "mlpv/lmi.h"
#include "mlpv/ss.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Limits checked before anything is allocated (a file states its own sizes). */
#define MLPV_LPVSYS_MAX_PARAMS 6
#define MLPV_LPVSYS_MAX_POINTS 100000
#define MLPV_LPVSYS_MAX_ORDER 2000   /* nx, nu, ny each */
#define MLPV_LPVSYS_MAX_BASIS 256

typedef struct {
    char name[MLPV_NAME_LEN];
    int count;
    double *values;  /* count values, strictly ascending */
    double rate[2];  /* rho' in [lo, hi]; -INFINITY, +INFINITY: arbitrarily fast */
} mlpv_lpvsys_param;

typedef struct {
    int nparams, npoints, nx, nu, ny;
    mlpv_lpvsys_param *param;
    double *A, *B, *C, *D;
    char (*xname)[MLPV_NAME_LEN];
    char (*uname)[MLPV_NAME_LEN];
    char (*yname)[MLPV_NAME_LEN];
    /* Basis functions f_b of the Lyapunov matrix P(rho) = sum_b f_b(rho) P_b (nbasis = 0:
     * none given): values[k nbasis + b] = f_b(rho_k), grad[(k nparams + i) nbasis + b] =
     * d f_b / d rho_i at rho_k. */
    int nbasis;
    char (*bname)[MLPV_NAME_LEN];
    double *basis, *grad;
    /* Synthesis partition: inputs [w; u], outputs [z; y]: nw, nu, nz, ny (-1: not given). */
    int partition[4];
    int format_version; /* of the file it came from (0: built in memory) */
} mlpv_lpvsys;

/* Allocate zero matrices, parameters with count[i] zero values and unbounded rates, default
 * names ("x1", "u1", "y1", "p1"), nbasis basis functions (0: none), no partition. */
MLPV_API mlpv_status mlpv_lpvsys_alloc(mlpv_lpvsys *s, int nparams, const int *count, int nx, int nu,
                                       int ny, int nbasis, mlpv_error *err);
MLPV_API void mlpv_lpvsys_clear(mlpv_lpvsys *s); /* NULL and a zeroed struct accepted */

/* Check everything a reader cannot trust: sizes, names, values finite and strictly ascending,
 * rates ordered, every matrix entry and basis value finite, the partition adding up. The
 * message names the variable and the grid point ("B at point 3 (delta = -0.5)"). */
MLPV_API mlpv_status mlpv_lpvsys_check(const mlpv_lpvsys *s, mlpv_error *err);

/* The parameter values of point k (rho[nparams]); and "delta = -0.5, v = 3" into buf. */
MLPV_API void mlpv_lpvsys_point(const mlpv_lpvsys *s, int k, double *rho);
MLPV_API void mlpv_lpvsys_point_label(const mlpv_lpvsys *s, int k, char *buf, size_t size);

/* The frozen system at point k from inputs [u0, u0 + nu) to outputs [y0, y0 + ny)
 * (allocated here; free with mlpv_ss_clear). */
MLPV_API mlpv_status mlpv_lpvsys_frozen(const mlpv_lpvsys *s, int k, int u0, int nu, int y0, int ny,
                                        mlpv_ss *out, mlpv_error *err);

/* ---- Frozen analysis at every grid point ---- */
typedef struct {
    int npoints, nx;
    double *re, *im;          /* npoints x nx eigenvalues, point k at k nx */
    double *abscissa, *min_damping, *h2, *hinf, *hinf_freq;
    int *lyap;                /* 1: the frozen Lyapunov equation has a P > 0 */
    int u0, nu, y0, ny;       /* the channels of the norms */
} mlpv_lpvsys_frozen_result;

/* Frozen eigenvalues, H2 and H-infinity norms (u0.. y0.. as in mlpv_lpvsys_frozen; nu = 0 or
 * ny = 0: no norms, NAN) and the frozen Lyapunov test. */
MLPV_API mlpv_status mlpv_lpvsys_frozen_analysis(const mlpv_lpvsys *s, int u0, int nu, int y0, int ny,
                                                 mlpv_lpvsys_frozen_result *r, mlpv_error *err);
MLPV_API void mlpv_lpvsys_frozen_result_clear(mlpv_lpvsys_frozen_result *r);

/* ---- The rate-bounded analysis (lpvnorm) ---- */

/* Which Lyapunov matrix: constant (P), the file's basis functions, or piecewise-linear hats
 * (tensor products; per parameter: one knot for an arbitrarily fast parameter, every grid
 * value for a constant one (rate [0, 0]), else `knots` evenly spaced knots, at most its
 * count). */
typedef enum {
    MLPV_LPVNORM_CONSTANT = 0,
    MLPV_LPVNORM_FILE_BASIS = 1,
    MLPV_LPVNORM_PWL = 2
} mlpv_lpvnorm_basis;

typedef enum { MLPV_LPVNORM_STABILITY = 0, MLPV_LPVNORM_L2 = 1 } mlpv_lpvnorm_kind;

typedef struct {
    mlpv_lpvnorm_basis basis;
    int knots;            /* PWL: per parameter (default 5) */
    int u0, nu, y0, ny;   /* L2: the channels (nu = ny = -1: all, the default) */
    double kappa;         /* stability: I / kappa <= P(rho_k) <= I, balanced (default 1e6) */
    double eps;           /* L2: LMIs <= -eps I, P(rho_k) >= eps I, balanced (default 1e-7) */
    double min_margin;    /* our check: scale-free margin required (default 1e-10) */
    double gamma_backoff; /* L2: re-solve at gamma (1 + b 10^i), i = 0..2 (default 1e-5) */
    int dense;            /* the between-points look: each interval cut in `dense` (default 4;
                           * 1 or 0: none) */
    int balance;          /* 1 (default): diagonal state balancing before the SDP */
    mlpv_sdp_options sdp;
} mlpv_lpvnorm_options;

MLPV_API void mlpv_lpvnorm_options_default(mlpv_lpvnorm_options *o);

typedef struct {
    mlpv_lpvnorm_kind kind;
    mlpv_cert_status status;
    char message[256];
    double gamma;         /* L2: the certified bound (NAN if not certified) */
    double sdp_objective; /* gamma (L2) or t (stability: certified if < 0) at CSDP's optimum */
    /* Our check at the grid points (certifies when < -min_margin): max over the LMIs and
     * P(rho_k) > 0 of lambda_max(S M S) plus its rounding bound, S = diag(|M_ii|)^-1/2. */
    double check;
    int bad_point;        /* where the check is worst (-1: none) */
    /* The same check at every point of the grid refined `dense` times (system matrices and
     * the file's basis interpolated multilinearly between grid points): not part of the
     * certificate, it shows what happens between the points. NAN when not computed. */
    double dense_check;
    int dense_points;
    double dense_worst_rho[MLPV_LPVSYS_MAX_PARAMS];
    int nx, nbasis, nlmis;
    char (*bname)[MLPV_NAME_LEN];
    mlpv_mat *P;          /* nbasis matrices P_b, original coordinates (NULL if none) */
    int sdp_vars, sdp_blocks, sdp_size, csdp_code;
    double sdp_seconds, seconds;
} mlpv_lpvnorm_result;

MLPV_API void mlpv_lpvnorm_result_clear(mlpv_lpvnorm_result *r);

/* Solve the rate-bounded problem on the grid: find P_b with P(rho_k) > 0 and, at every grid
 * point and every vertex of the rate box (both one-sided slopes at a knot of the PWL basis),
 *   stability: A'P + P A + sum_i rho_i' dP/drho_i < 0
 *   L2:        [A'P + P A + sum_i rho_i' dP/drho_i, P B, C'; B'P, -gamma I, D'; C, D, -gamma I] < 0
 * with gamma minimised. An arbitrarily fast parameter allows no dependence of P on it: basis
 * functions with a gradient along it are left out (the message says so). Every answer of
 * CSDP is re-checked in double precision in the original coordinates (res->check) and only
 * that check certifies; the dense look follows. res is always filled (free it); MLPV_OK
 * whenever res says what happened. Errors: MLPV_EINVAL (bad system or options, no basis in
 * the file for FILE_BASIS), MLPV_ENOMEM. */
MLPV_API mlpv_status mlpv_lpvnorm(const mlpv_lpvsys *s, mlpv_lpvnorm_kind kind,
                                  const mlpv_lpvnorm_options *opts, mlpv_lpvnorm_result *res,
                                  mlpv_error *err);

/* ---- Result files (lpv/io), written atomically into the existing folder dir ---- */

/* analyze.csv: one row per grid point: the parameters by name, then abscissa, min_damping,
 * h2, hinf, hinf_freq, lyap (SPEC "Output files", the position columns replaced by the
 * parameters); eig.csv: the parameters, re, im of every frozen eigenvalue. Not finite: inf
 * or nan, as analyze.csv of a scenario. */
MLPV_API mlpv_status mlpv_lpvsys_write_frozen(const char *dir, const mlpv_lpvsys *s,
                                              const mlpv_lpvsys_frozen_result *r, mlpv_error *err);

/* certificate.json for a gridded system: {"source": name, "parameters": [{name, values,
 * rate}], "states": [...], "cqlf": {...}, "pdlf": {...}, "l2gain": {...}} (a NULL result
 * is left out): status, message, gamma, check, dense_check, the basis and P_b when
 * certified, SDP sizes and times. Non-finite numbers are null. */
MLPV_API mlpv_status mlpv_lpvnorm_write_json(const char *dir, const char *name, const mlpv_lpvsys *s,
                                             const mlpv_lpvnorm_result *cqlf,
                                             const mlpv_lpvnorm_result *pdlf,
                                             const mlpv_lpvnorm_result *l2gain, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
