/* Linear time-invariant state space (A, B, C, D) with named channels. */
#ifndef MLPV_SS_H
#define MLPV_SS_H

#include "mlpv/api.h"
#include "mlpv/matrix.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MLPV_NAME_LEN 32

/* x' = A x + B u, y = C x + D u. Names are fixed-size strings, one per channel. */
typedef struct {
    int nx, nu, ny;
    mlpv_mat A, B, C, D;
    char (*xname)[MLPV_NAME_LEN];
    char (*uname)[MLPV_NAME_LEN];
    char (*yname)[MLPV_NAME_LEN];
} mlpv_ss;

/* Allocate a zero system with empty names ("x1", "u1", "y1" by default). */
MLPV_API mlpv_status mlpv_ss_alloc(mlpv_ss *sys, int nx, int nu, int ny, mlpv_error *err);
MLPV_API void mlpv_ss_clear(mlpv_ss *sys);
MLPV_API mlpv_status mlpv_ss_copy(mlpv_ss *dst, const mlpv_ss *src, mlpv_error *err);

/* Name a channel: kind is 'x', 'u' or 'y'. Longer names are cut to fit. */
MLPV_API mlpv_status mlpv_ss_set_name(mlpv_ss *sys, char kind, int index, const char *name, mlpv_error *err);
/* Index of the channel called name, or -1. */
MLPV_API int mlpv_ss_find(const mlpv_ss *sys, char kind, const char *name);

/* Frozen poles: eigenvalues of A (re, im of length nx). */
MLPV_API mlpv_status mlpv_ss_poles(const mlpv_ss *sys, double *re, double *im, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
