/* Private: the Fortran BLAS/LAPACK routines mlpv uses (column-major, by reference), loaded
 * at their first call (lapack.c says why). Each routine's type is mlpv__NAME_fn; a call
 * `dgemm_(...)` is a macro that loads the library once and calls through its pointer, so
 * call sites read as plain LAPACK. */
#ifndef MLPV_LAPACK_H
#define MLPV_LAPACK_H

/* LOGICAL FUNCTION SELECT(WR, WI) for dgees; LOGICAL is a Fortran default integer. */
typedef int (*mlpv_dgees_select)(const double *wr, const double *wi);

/* BLAS */
typedef void mlpv__dgemm_fn(const char *ta, const char *tb, const int *m, const int *n,
                            const int *k, const double *alpha, const double *a, const int *lda,
                            const double *b, const int *ldb, const double *beta, double *c,
                            const int *ldc);
typedef void mlpv__dgemv_fn(const char *t, const int *m, const int *n, const double *alpha,
                            const double *a, const int *lda, const double *x, const int *incx,
                            const double *beta, double *y, const int *incy);
/* linear systems */
typedef void mlpv__dgesv_fn(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv,
                            double *b, const int *ldb, int *info);
typedef void mlpv__dgetrf_fn(const int *m, const int *n, double *a, const int *lda, int *ipiv,
                             int *info);
typedef void mlpv__dgetrs_fn(const char *t, const int *n, const int *nrhs, const double *a,
                             const int *lda, const int *ipiv, double *b, const int *ldb,
                             int *info);
typedef void mlpv__dgtsv_fn(const int *n, const int *nrhs, double *dl, double *d, double *du,
                            double *b, const int *ldb, int *info);
typedef void mlpv__dpotrf_fn(const char *uplo, const int *n, double *a, const int *lda, int *info);
/* Solve A X = B with the Cholesky factor of dpotrf. */
typedef void mlpv__dpotrs_fn(const char *uplo, const int *n, const int *nrhs, const double *a,
                             const int *lda, double *b, const int *ldb, int *info);
typedef void mlpv__zgbsv_fn(const int *n, const int *kl, const int *ku, const int *nrhs,
                            double _Complex *ab, const int *ldab, int *ipiv, double _Complex *b,
                            const int *ldb, int *info);
typedef void mlpv__zgetrf_fn(const int *m, const int *n, double _Complex *a, const int *lda,
                             int *ipiv, int *info);
typedef void mlpv__zgetrs_fn(const char *trans, const int *n, const int *nrhs,
                             const double _Complex *a, const int *lda, const int *ipiv,
                             double _Complex *b, const int *ldb, int *info);
typedef void mlpv__dtrsyl_fn(const char *trana, const char *tranb, const int *isgn, const int *m,
                             const int *n, const double *a, const int *lda, const double *b,
                             const int *ldb, double *c, const int *ldc, double *scale, int *info);
/* eigenvalues and singular values */
typedef void mlpv__dgeev_fn(const char *jobvl, const char *jobvr, const int *n, double *a,
                            const int *lda, double *wr, double *wi, double *vl, const int *ldvl,
                            double *vr, const int *ldvr, double *work, const int *lwork,
                            int *info);
typedef void mlpv__dgees_fn(const char *jobvs, const char *sort, mlpv_dgees_select select,
                            const int *n, double *a, const int *lda, int *sdim, double *wr,
                            double *wi, double *vs, const int *ldvs, double *work,
                            const int *lwork, int *bwork, int *info);
typedef void mlpv__dgebal_fn(const char *job, const int *n, double *a, const int *lda, int *ilo,
                             int *ihi, double *scale, int *info);
typedef void mlpv__dgehrd_fn(const int *n, const int *ilo, const int *ihi, double *a,
                             const int *lda, double *tau, double *work, const int *lwork,
                             int *info);
typedef void mlpv__dorghr_fn(const int *n, const int *ilo, const int *ihi, double *a,
                             const int *lda, const double *tau, double *work, const int *lwork,
                             int *info);
typedef void mlpv__dsyev_fn(const char *jobz, const char *uplo, const int *n, double *a,
                            const int *lda, double *w, double *work, const int *lwork, int *info);
/* Generalized symmetric-definite eigenproblem A x = lambda B x (itype 1). */
typedef void mlpv__dsygv_fn(const int *itype, const char *jobz, const char *uplo, const int *n,
                            double *a, const int *lda, double *b, const int *ldb, double *w,
                            double *work, const int *lwork, int *info);
typedef void mlpv__dgesvd_fn(const char *jobu, const char *jobvt, const int *m, const int *n,
                             double *a, const int *lda, double *s, double *u, const int *ldu,
                             double *vt, const int *ldvt, double *work, const int *lwork,
                             int *info);
typedef void mlpv__zgesvd_fn(const char *jobu, const char *jobvt, const int *m, const int *n,
                             double _Complex *a, const int *lda, double *s, double _Complex *u,
                             const int *ldu, double _Complex *vt, const int *ldvt,
                             double _Complex *work, const int *lwork, double *rwork, int *info);

/* Every routine above, once: X(name) */
#define MLPV__LAPACK_ROUTINES(X)                                                          \
    X(dgemm) X(dgemv) X(dgesv) X(dgetrf) X(dgetrs) X(dgtsv) X(dpotrf) X(dpotrs) X(zgbsv) \
    X(zgetrf) X(zgetrs) X(dtrsyl) X(dgeev) X(dgees) X(dgebal) X(dgehrd) X(dorghr)         \
    X(dsyev) X(dsygv) X(dgesvd) X(zgesvd)

typedef struct {
#define MLPV__LAPACK_FIELD(name) mlpv__##name##_fn *name;
    MLPV__LAPACK_ROUTINES(MLPV__LAPACK_FIELD)
#undef MLPV__LAPACK_FIELD
} mlpv__lapack_table;

/* The routines, loaded: the first call loads BLAS and LAPACK (thread-safe, once). When they
 * cannot be loaded, the process ends as the dynamic loader would end it for a missing
 * library: a message on stderr and exit status 127. */
const mlpv__lapack_table *mlpv__lapack(void);

#define dgemm_(...) (mlpv__lapack()->dgemm(__VA_ARGS__))
#define dgemv_(...) (mlpv__lapack()->dgemv(__VA_ARGS__))
#define dgesv_(...) (mlpv__lapack()->dgesv(__VA_ARGS__))
#define dgetrf_(...) (mlpv__lapack()->dgetrf(__VA_ARGS__))
#define dgetrs_(...) (mlpv__lapack()->dgetrs(__VA_ARGS__))
#define dgtsv_(...) (mlpv__lapack()->dgtsv(__VA_ARGS__))
#define dpotrf_(...) (mlpv__lapack()->dpotrf(__VA_ARGS__))
#define dpotrs_(...) (mlpv__lapack()->dpotrs(__VA_ARGS__))
#define zgbsv_(...) (mlpv__lapack()->zgbsv(__VA_ARGS__))
#define zgetrf_(...) (mlpv__lapack()->zgetrf(__VA_ARGS__))
#define zgetrs_(...) (mlpv__lapack()->zgetrs(__VA_ARGS__))
#define dtrsyl_(...) (mlpv__lapack()->dtrsyl(__VA_ARGS__))
#define dgeev_(...) (mlpv__lapack()->dgeev(__VA_ARGS__))
#define dgees_(...) (mlpv__lapack()->dgees(__VA_ARGS__))
#define dgebal_(...) (mlpv__lapack()->dgebal(__VA_ARGS__))
#define dgehrd_(...) (mlpv__lapack()->dgehrd(__VA_ARGS__))
#define dorghr_(...) (mlpv__lapack()->dorghr(__VA_ARGS__))
#define dsyev_(...) (mlpv__lapack()->dsyev(__VA_ARGS__))
#define dsygv_(...) (mlpv__lapack()->dsygv(__VA_ARGS__))
#define dgesvd_(...) (mlpv__lapack()->dgesvd(__VA_ARGS__))
#define zgesvd_(...) (mlpv__lapack()->zgesvd(__VA_ARGS__))

/* OpenBLAS on one thread even when OPENBLAS_NUM_THREADS says otherwise: for callers whose own
 * worker threads are the parallelism (sweeps, threaded analysis). Now if BLAS is loaded, else
 * when it is. */
void mlpv__blas_single(void);

/* CSDP, which calls LAPACK itself, is loaded after this (lpv/lmi/sdp_csdp.c): the same
 * library instances, already on one thread. */

#endif
