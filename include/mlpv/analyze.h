/* Frozen-parameter analysis over a grid (SPEC "analyze section"): eigenvalues, spectral
 * abscissa, minimum damping, H2 and H-infinity norms and the frozen Lyapunov test of the
 * LPV form (mlpv/lpv.h) at every grid point, in parallel threads.
 *
 * Grid point (position X, speed V): vehicle 1's front contact is at X. Without a speed
 * axis every vehicle sits where it is when vehicle 1 is there: t is the first time >= 0
 * at which vehicle 1's front reaches X on its trajectory, and every contact is taken at t
 * (position and speed). A position vehicle 1 never reaches (behind its start, beyond the
 * point where a braking vehicle stops) keeps the contacts at their offsets from the nearest
 * reachable state (t = 0, or the stop), shifted to X, at that state's speeds; its time is
 * extrapolated at vehicle 1's speed there (NAN if that is 0). With a speed axis every
 * vehicle runs at constant speed V (each in its own direction, no acceleration), so the
 * spacings of t = 0 are kept; t = (X - x1(0)) / V.
 *
 * Results do not depend on the number of threads, bit for bit: every point is computed
 * from its own data, except the H-infinity warm start, which comes from the previous
 * position at the same speed within a fixed block of positions (the first point of a block
 * starts cold). Blocks are the units of work handed to the threads, and their boundaries
 * depend on the grid only. The warm start is an extra starting frequency for the level-set
 * iteration; the norm it converges to is the same to the tolerance either way (the
 * benchmark measures warm against cold: relative differences ~1e-14). */
#ifndef MLPV_ANALYZE_H
#define MLPV_ANALYZE_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/analyze.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/lpv.h"
#include "mlpv/norms.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int npos;
    const double *position;  /* npos positions of vehicle 1's front contact (m) */
    int nspeeds;             /* 0: no speed axis (the vehicles' own trajectories) */
    const double *speeds;    /* nspeeds speed magnitudes (m/s, > 0) */
    int eig, h2, hinf, lyap; /* what to compute (eig: eigenvalues, abscissa, min_damping) */
    double hinf_tol;         /* relative tolerance of the H-infinity norm; <= 0: 1e-7 */
    int warm;                /* H-infinity warm start from the previous point: 0 none (cold),
                              * 1 its peak frequency, 2 (default) that frequency refined onto
                              * this point's local peak (mlpv_hinf_refine_peak) */
    int block;               /* warm-start block length in positions; <= 0: 16 */
    int threads;             /* worker threads; <= 0: 1 */
    /* Optional: called with the fraction of points done, from the worker threads but never
     * two at once. */
    void (*progress)(void *ctx, double fraction);
    void *progress_ctx;
} mlpv_analyze_opts;

MLPV_API void mlpv_analyze_opts_default(mlpv_analyze_opts *o);

#define MLPV_STABILITY_RTOL 1e-8
enum { MLPV_UNSTABLE = -1, MLPV_MARGINAL = 0, MLPV_STABLE = 1 };

/* Results, point k = i * max(1, nspeeds) + s for position i and speed s (position-major,
 * the row order of analyze.csv). Quantities not computed are NAN (lyap: -1). */
typedef struct {
    int npos, nspeeds, npoints, nx, nu, ny, ncontacts;
    double *position, *speed; /* npoints; speed NAN without a speed axis */
    double *time;             /* npoints */
    double *zeta, *zetadot;   /* npoints x ncontacts (row k at k * ncontacts) */
    double *abscissa, *min_damping, *h2, *hinf, *hinf_freq; /* npoints; inf: +INFINITY */
    int *lyap;                                              /* npoints: 1, 0, or -1 */
    /* The stability verdict (with eig), npoints: MLPV_STABLE where abscissa <
     * -MLPV_STABILITY_RTOL max|lambda| (the fastest eigenvalue's modulus sets the scale of
     * rounding), MLPV_MARGINAL where |abscissa| <= that (an undamped mode: 0 or +-1e-14 by
     * rounding, the same verdict at every speed), MLPV_UNSTABLE above; -2 not computed.
     * The H2 and H-infinity norms of a point that is not stable are +INFINITY. */
    int *stable;
    int *hinf_iterations;                                   /* npoints: Hamiltonians solved */
    /* Eigenvalues, npoints x nx (row k at k * nx): entry b continues branch b from the
     * previous position at the same speed (mlpv_eig_track). */
    double *eig_re, *eig_im;
    int nfailed;             /* points where a norm or the Lyapunov test failed (NAN) */
    char first_failure[512]; /* the first such failure's message */
    double seconds;          /* wall time of the sweep */
} mlpv_analysis;

/* Contacts at grid point (position, speed); speed <= 0: the trajectories (see above).
 * zeta, zetadot have p->ncontacts entries; *time may be NULL. */
MLPV_API mlpv_status mlpv_analyze_contacts(const mlpv_plant *p, double position, double speed, double *zeta,
                                  double *zetadot, double *time, mlpv_error *err);

/* Run the sweep. res is filled (free with mlpv_analysis_clear, also after an error).
 * A point whose norm or Lyapunov solve fails numerically gets NAN and is counted in
 * res->nfailed; other errors stop the sweep. Errors: MLPV_EINVAL (arguments, grid),
 * MLPV_ENOMEM, MLPV_ENUMERIC (eigenvalues), MLPV_ESOLVER (threads). */
MLPV_API mlpv_status mlpv_analyze(const mlpv_plant *p, const mlpv_lpv_channels *ch,
                         const mlpv_analyze_opts *o, mlpv_analysis *res, mlpv_error *err);
MLPV_API void mlpv_analysis_clear(mlpv_analysis *res);

/* Index of the point with the largest abscissa / hinf (+INFINITY counts as largest; the
 * first one on ties), or -1 when none was computed. */
MLPV_API int mlpv_analysis_worst_abscissa(const mlpv_analysis *res);
MLPV_API int mlpv_analysis_max_hinf(const mlpv_analysis *res);

#ifdef __cplusplus
}
#endif
#endif
