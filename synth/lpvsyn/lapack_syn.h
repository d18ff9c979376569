/* Private: the LAPACK routines of the LPV synthesis beyond src/base/lapack*.h. */
#ifndef MLPV_LAPACK_SYN_H
#define MLPV_LAPACK_SYN_H

#include "lapack.h"
#include "lapack_lpv.h"

/* Solve A X = B with the Cholesky factor of dpotrf. */
void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda,
             double *b, const int *ldb, int *info);

#endif
