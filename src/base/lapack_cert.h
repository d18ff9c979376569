/* Extra Fortran LAPACK prototypes used by the certificate check in lpv/cert_*.c (private). */
#ifndef MLPV_LAPACK_CERT_H
#define MLPV_LAPACK_CERT_H

#include "lapack.h"

/* Generalized symmetric-definite eigenproblem A x = lambda B x (itype 1). */
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
            const int *lda, double *b, const int *ldb, double *w, double *work, const int *lwork,
            int *info);
void dgebal_(const char *job, const int *n, double *a, const int *lda, int *ilo, int *ihi,
             double *scale, int *info);

#endif
