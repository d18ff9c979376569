/* Private pieces of the rate-bounded analysis (lpv/grid/lpvnorm*.c). */
#ifndef MLPV_LPVNORM_IMPL_H
#define MLPV_LPVNORM_IMPL_H

#include "mlpv/lpvsys.h"

#include <stddef.h>

/* The basis functions of P(rho) actually used. */
typedef struct {
    mlpv_lpvnorm_basis kind;
    const mlpv_lpvsys *s;
    int nb, np;
    int *keep;                          /* FILE_BASIS: the file's functions kept */
    int K[MLPV_LPVSYS_MAX_PARAMS];      /* PWL: knots per parameter */
    double *knots[MLPV_LPVSYS_MAX_PARAMS];
    char (*name)[MLPV_NAME_LEN];
} mlpv__lpvn_basis;

/* Build the basis of kind o->basis for s; note receives what was left out and why. */
mlpv_status mlpv__lpvn_basis_make(const mlpv_lpvsys *s, const mlpv_lpvnorm_options *o,
                                  mlpv__lpvn_basis *b, char *note, size_t note_size,
                                  mlpv_error *err);
void mlpv__lpvn_basis_clear(mlpv__lpvn_basis *b);

/* The values val[nb] and gradients grad[(i 2 + side) nb + b] at rho, with nsides[i] one-sided
 * slopes along parameter i (2 at an interior knot of the PWL basis, else 1). Between grid
 * points the file's basis is interpolated by cubic Hermite from its values and gradients. */
void mlpv__lpvn_basis_eval(const mlpv__lpvn_basis *b, const double *rho, double *val, double *grad,
                           int *nsides);

/* The grid points around rho and their multilinear weights (at most 2^np; rho outside the
 * grid is clamped to it): the count. */
int mlpv__lpvsys_corners(const mlpv_lpvsys *s, const double *rho, int *pt, double *w);
/* A, B, C, D at rho, interpolated multilinearly (column-major, the sizes of one point). */
void mlpv__lpvsys_interp(const mlpv_lpvsys *s, const double *rho, double *A, double *B, double *C,
                         double *D);

/* The rate-box vertices and slopes at one point: coef[c nb + b] = sum_i rho_i'(c) d f_b / d
 * rho_i (side(c)) for combination c of (vertex, side) over the parameters. Returns the count
 * (at most 4^np). */
int mlpv__lpvn_rate_terms(const mlpv__lpvn_basis *b, const double *grad, const int *nsides,
                          double *coef);
#define MLPV__LPVN_MAX_COMBOS 4096 /* 4^MLPV_LPVSYS_MAX_PARAMS */

/* Our check of the LMI of kind at one point (original coordinates): P(rho) > 0 and every rate
 * combination; P = sum_b val_b P_b. Returns the worst scale-free value (certified when
 * < -min_margin), +INFINITY if unusable; *fail on an eigenvalue failure. */
double mlpv__lpvn_check_point(const mlpv__lpvn_basis *b, mlpv_lpvnorm_kind kind, const mlpv_mat *P,
                              double gamma, const double *A, const double *B, const double *C,
                              const double *D, const double *val, const double *coef, int ncombo,
                              int *fail);

/* Set a result's message (printf-style) and status. */
void mlpv__lpvn_message(char *buf, size_t size, mlpv_cert_status *status, mlpv_cert_status st,
                        const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
#define MLPV__LPVN_MSG(r, st, ...)                                                                 \
    mlpv__lpvn_message((r)->message, sizeof (r)->message, &(r)->status, (st), __VA_ARGS__)

#endif
