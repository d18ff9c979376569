/* Extra Fortran LAPACK prototypes used by the analysis kernels in lpv/ (private). */
#ifndef MLPV_LAPACK_LPV_H
#define MLPV_LAPACK_LPV_H

#include "lapack.h"

/* LOGICAL FUNCTION SELECT(WR, WI) for dgees; LOGICAL is a Fortran default integer. */
typedef int (*mlpv_dgees_select)(const double *wr, const double *wi);

void dgees_(const char *jobvs, const char *sort, mlpv_dgees_select select, const int *n, double *a,
            const int *lda, int *sdim, double *wr, double *wi, double *vs, const int *ldvs,
            double *work, const int *lwork, int *bwork, int *info);
void dgebal_(const char *job, const int *n, double *a, const int *lda, int *ilo, int *ihi,
             double *scale, int *info);
void dtrsyl_(const char *trana, const char *tranb, const int *isgn, const int *m, const int *n,
             const double *a, const int *lda, const double *b, const int *ldb, double *c,
             const int *ldc, double *scale, int *info);
void dgehrd_(const int *n, const int *ilo, const int *ihi, double *a, const int *lda, double *tau,
             double *work, const int *lwork, int *info);
void dorghr_(const int *n, const int *ilo, const int *ihi, double *a, const int *lda,
             const double *tau, double *work, const int *lwork, int *info);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
void zgbsv_(const int *n, const int *kl, const int *ku, const int *nrhs, double _Complex *ab,
            const int *ldab, int *ipiv, double _Complex *b, const int *ldb, int *info);
void zgesvd_(const char *jobu, const char *jobvt, const int *m, const int *n, double _Complex *a,
             const int *lda, double *s, double _Complex *u, const int *ldu, double _Complex *vt,
             const int *ldvt, double _Complex *work, const int *lwork, double *rwork, int *info);

#endif
