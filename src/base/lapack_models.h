/* LAPACK routines used by the bridge models only (beam_continuous.c, modes_table.c); the
 * shared prototypes are in lapack.h. Fortran symbols, column-major, by reference. */
#ifndef MLPV_LAPACK_MODELS_H
#define MLPV_LAPACK_MODELS_H

void dgtsv_(const int *n, const int *nrhs, double *dl, double *d, double *du, double *b,
            const int *ldb, int *info);
void dgesvd_(const char *jobu, const char *jobvt, const int *m, const int *n, double *a,
             const int *lda, double *s, double *u, const int *ldu, double *vt, const int *ldvt,
             double *work, const int *lwork, int *info);

#endif
