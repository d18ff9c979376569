/* Lyapunov certificates of the LPV plant over a grid of the scheduling parameter theta (the
 * position of vehicle 1's front contact) with rate thetadot in [rate_lo, rate_hi]:
 *   cqlf    one P > 0 with A(theta_k)'P + P A(theta_k) < 0 at every grid point: stability
 *           however fast theta varies (A still takes the speeds of the rate vertices)
 *   pdlf    P(theta) > 0 piecewise linear between knots with
 *           A'P + P A + thetadot dP/dtheta < 0 at every grid point and rate vertex (at an
 *           interior knot with both one-sided slopes)
 *   l2gain  the same P(theta) in the bounded-real LMI
 *           [A'P + P A + thetadot dP, P B, C'; B'P, -gamma I, D'; C, D, -gamma I] < 0,
 *           gamma minimised: a bound on the induced L2 gain for every motion with that rate
 * The LMIs are affine in thetadot (A is, and so is the rate term), so holding at the two
 * vertices means holding on the whole interval. They are imposed at the grid points only.
 * The SDP is solved in balanced coordinates; the answer is then checked by our own
 * eigenvalue test in the original coordinates, and only that check certifies
 * (docs/certificates.md). */
#ifndef MLPV_CERT_H
#define MLPV_CERT_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/cert.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"

#include "mlpv/lmi.h"
#include "mlpv/lpv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The gridded LPV system. Matrices at grid point k and rate vertex r are at index
 * k * nrate + r; B and C are NULL when nu = ny = 0 (no l2gain). */
typedef struct {
    int nx, nu, ny, ngrid, nrate;
    double *theta;   /* ngrid, strictly ascending */
    double rate[2];  /* thetadot interval [lo, hi]; nrate = 1 when lo == hi */
    mlpv_mat *A, *B, *C;
    mlpv_mat D;      /* ny x nu, the same everywhere */
    int modes;       /* continuum modes kept (0: not from a plant) */
    char (*xname)[MLPV_NAME_LEN];
} mlpv_cert_grid;

/* Allocate zero matrices and default names "x1".. (theta and rate are left to the caller). */
MLPV_API mlpv_status mlpv_cert_grid_alloc(mlpv_cert_grid *g, int nx, int nu, int ny, int ngrid, int nrate,
                                 mlpv_error *err);
MLPV_API void mlpv_cert_grid_clear(mlpv_cert_grid *g); /* NULL and a zeroed struct accepted */

/* States kept by a reduced model with the first `modes` continuum modes: q_1..q_k,
 * qdot_1..qdot_k (s = [q; q'], or the pairs of a complex-mode continuum) and every vehicle
 * state. keep receives *nkeep indices into x (room for p->nx). modes <= 0 or >= N keeps all. */
MLPV_API mlpv_status mlpv_cert_keep_states(const mlpv_plant *p, int modes, int *keep, int *nkeep,
                                  mlpv_error *err);

/* The grid of plant p: theta (ngrid positions of vehicle 1's front contact, ascending).
 * zeta, zetadot (ngrid x m, row k at k m) are the contacts at each grid point, e.g. from
 * mlpv_analyze_contacts; NULL: every vehicle keeps its speed and position relative to
 * vehicle 1 at t = 0 (vehicle 1's front at theta_k). The rate thetadot is vehicle 1's speed
 * there (rate_lo, rate_hi NAN) or the interval [rate_lo, rate_hi]: at rate r every contact
 * moves at r times its speed over vehicle 1's (r itself when vehicle 1 is at rest). With
 * channels ch (NULL: none) B, C, D are the frozen generalized plant's (mlpv_lpv_frozen) and
 * must not depend on the speeds through D. modes as in mlpv_cert_keep_states. */
MLPV_API mlpv_status mlpv_cert_grid_from_plant(const mlpv_plant *p, const mlpv_lpv_channels *ch, int ngrid,
                                      const double *theta, const double *zeta,
                                      const double *zetadot, double rate_lo, double rate_hi,
                                      int modes, mlpv_cert_grid *g, mlpv_error *err);

typedef enum {
    MLPV_CERT_CERTIFIED = 0,     /* our own check passed */
    MLPV_CERT_NOT_CERTIFIED = 1, /* no certificate found (none exists, or none within kappa) */
    MLPV_CERT_FAILED = 2         /* could not decide: solver failure, too large, bad input */
} mlpv_cert_status;

typedef enum { MLPV_CERT_CQLF = 0, MLPV_CERT_PDLF = 1, MLPV_CERT_L2GAIN = 2 } mlpv_cert_kind;

typedef struct {
    int knots;         /* pdlf, l2gain: evenly spaced knots over the grid (>= 2; default 5) */
    double kappa;      /* cqlf, pdlf: I / kappa <= P <= I in balanced coordinates (default 1e6) */
    double eps;        /* l2gain: LMIs <= -eps I and P >= eps I, balanced (default 1e-7) */
    double min_margin; /* our check: scale-free margin required (default 1e-10) */
    double gamma_backoff; /* l2gain: re-solve at gamma (1 + b 10^i), i = 0..2, until our check
                           * passes with room (default 1e-5) */
    int balance;       /* 1 (default): diagonal state balancing before the SDP */
    mlpv_sdp_options sdp;
} mlpv_cert_options;

MLPV_API void mlpv_cert_options_default(mlpv_cert_options *o);

typedef struct {
    mlpv_cert_kind kind;
    mlpv_cert_status status;
    char message[256];
    /* Guaranteed decay rate alpha (1/s): V' <= -2 alpha V at every grid LMI (for l2gain from
     * its A'P + PA + thetadot dP block), from the generalized eigenvalues of (A'P + PA + ..., P)
     * in the original coordinates; negative when the candidate does not decay, NAN when it
     * has no P > 0. */
    double margin;
    /* Our check: max over the LMIs of lambda_max(S M S) plus its rounding bound, S =
     * diag(|M_ii|)^-1/2 (same inertia as M, unit diagonal): < -min_margin to certify. */
    double check;
    double sdp_objective; /* t (cqlf, pdlf; balanced) or gamma (l2gain) at CSDP's optimum */
    double gamma;         /* l2gain: the certified bound; NAN otherwise or not certified */
    double rate[2];
    int nx, nknots;       /* nknots = 1 for cqlf */
    double *knots;        /* nknots theta values (cqlf: NULL) */
    mlpv_mat *P;          /* nknots matrices, original coordinates (NULL if none) */
    int sdp_vars, sdp_blocks, sdp_size, csdp_code;
    double sdp_seconds, seconds; /* inside CSDP; whole call */
} mlpv_cert_result;

MLPV_API void mlpv_cert_result_clear(mlpv_cert_result *r); /* NULL and a zeroed struct accepted */
MLPV_API const char *mlpv_cert_status_name(mlpv_cert_status s); /* "certified", ... */
MLPV_API const char *mlpv_cert_kind_name(mlpv_cert_kind k);     /* "cqlf", "pdlf", "l2gain" */

/* Compute a certificate. res is always filled (free it). Returns MLPV_OK whenever res says
 * what happened, including not_certified and failed (solver trouble, problem too large:
 * res->message). Errors, with res->status = failed: MLPV_EINVAL (bad grid or options, no
 * B/C for l2gain), MLPV_ENOMEM. opts may be NULL. */
MLPV_API mlpv_status mlpv_cert_cqlf(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                           mlpv_cert_result *res, mlpv_error *err);
MLPV_API mlpv_status mlpv_cert_pdlf(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                           mlpv_cert_result *res, mlpv_error *err);
MLPV_API mlpv_status mlpv_cert_l2gain(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                             mlpv_cert_result *res, mlpv_error *err);

/* The independent check (used by the three above): re-evaluates every LMI of res's kind on g
 * from res->P (and res->gamma) in the original coordinates and sets res->check,
 * res->margin and, when it passes, res->status = certified (else not_certified, message
 * saying which LMI failed). */
MLPV_API mlpv_status mlpv_cert_verify(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                             mlpv_cert_result *res, mlpv_error *err);

/* certificate.json: {"cqlf": {...}, "pdlf": {...}, "l2gain": {...}, "modes": k,
 * "states": [...], "grid": [...]}; a certificate not computed (NULL) is left out.
 * Non-finite numbers are written as null. As text (*text malloc'd: free it), or as the
 * file DIR/NAME written atomically. */
MLPV_API mlpv_status mlpv_cert_json_text(const mlpv_cert_grid *g, const mlpv_cert_result *cqlf,
                                         const mlpv_cert_result *pdlf,
                                         const mlpv_cert_result *l2gain, char **text,
                                         mlpv_error *err);
MLPV_API mlpv_status mlpv_cert_write_json(const char *dir, const char *name, const mlpv_cert_grid *g,
                                          const mlpv_cert_result *cqlf, const mlpv_cert_result *pdlf,
                                          const mlpv_cert_result *l2gain, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
