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

/* Our check's two pieces (cert_verify.c), shared with the generic grid (lpv/grid):
 * the scale-free value lambda_max(S M S) + ||S E S||_F + 8 n eps of the symmetric n x n M
 * (sign = +1: M < 0 holds when it is negative; sign = -1: the same for P > 0, E may be NULL),
 * +INFINITY when a diagonal entry has the wrong sign; wk holds 3 n^2 + n doubles, *fail is set
 * when dsyev fails. And M11 = A'P + P A + rate S with its elementwise rounding bound E (both
 * with leading dimension ldm; A as a matrix, P and S n x n column-major). */
double mlpv__cert_definite_value(int n, const double *M, const double *E, int sign, double *wk,
                                 int *fail);
void mlpv__cert_lyap_term(int n, const mlpv_mat *A, const double *P, const double *S, double rate,
                          double *M, double *E, int ldm);

/* Scratch result state set-up and messages. */
void mlpv__cert_result_init(mlpv_cert_result *r, mlpv_cert_kind kind, const mlpv_cert_grid *g);
void mlpv__cert_result_msg(mlpv_cert_result *r, mlpv_cert_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
