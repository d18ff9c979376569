/* Private helpers shared by the certificate files (lpv/cert_*.c). */
#ifndef MLPV_CERT_IMPL_H
#define MLPV_CERT_IMPL_H

#include "mlpv/cert.h"

/* Where grid point theta sits between the knots: P(theta) = (1 - lambda) P_lo + lambda P_hi,
 * dP/dtheta = (P_hi - P_lo) inv_h. */
typedef struct {
    int lo, hi;
    double lambda, inv_h;
} mlpv_cert_seg;

/* The segments of grid point theta (2 at an interior knot: both one-sided slopes, else 1)
 * for nknots knots evenly spaced on [t0, t1]; nknots = 1 is the constant P. Returns the count. */
int mlpv__cert_segments(double theta, double t0, double t1, int nknots, mlpv_cert_seg seg[2]);

/* The rate of vertex r. */
double mlpv__cert_rate(const mlpv_cert_grid *g, int r);

/* Diagonal balancing T = diag(t) (x = T x~): t_i = Pbar_ii^-1/2, Pbar the geometric mean of
 * the diagonals of the solutions of A'X + XA = -I at the grid points where A is stable, so the
 * balanced states carry comparable energy; dgebal's scaling of the first A if none is. */
mlpv_status mlpv__cert_balance(const mlpv_cert_grid *g, double *t, mlpv_error *err);

/* Scratch result state set-up and messages. */
void mlpv__cert_result_init(mlpv_cert_result *r, mlpv_cert_kind kind, const mlpv_cert_grid *g);
void mlpv__cert_result_msg(mlpv_cert_result *r, mlpv_cert_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
