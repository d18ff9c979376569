/* A small column-major dense matrix over BLAS/LAPACK. */
#ifndef MLPV_MATRIX_H
#define MLPV_MATRIX_H

#include "mlpv/api.h"
#include "mlpv/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* rows x cols, element (i,j) at data[i + j*ld], 0-based; ld >= rows. */
typedef struct {
    int rows, cols, ld;
    double *data;
} mlpv_mat;

#define MLPV_AT(M, i, j) ((M)->data[(size_t)(i) + (size_t)(j) * (size_t)(M)->ld])

/* Allocate a zero matrix (rows, cols >= 0). */
MLPV_API mlpv_status mlpv_mat_alloc(mlpv_mat *m, int rows, int cols, mlpv_error *err);
MLPV_API void mlpv_mat_clear(mlpv_mat *m); /* NULL and a zeroed matrix are accepted */
MLPV_API mlpv_status mlpv_mat_copy(mlpv_mat *dst, const mlpv_mat *src, mlpv_error *err); /* allocates dst */
MLPV_API void mlpv_mat_zero(mlpv_mat *m);

/* C = alpha op(A) op(B) + beta C (dgemm); shapes are checked. */
MLPV_API mlpv_status mlpv_mat_gemm(char ta, char tb, double alpha, const mlpv_mat *a, const mlpv_mat *b,
                          double beta, mlpv_mat *c, mlpv_error *err);

/* Eigenvalues of a general square matrix (dgeev): re, im of length n. */
MLPV_API mlpv_status mlpv_mat_eig(const mlpv_mat *a, double *re, double *im, mlpv_error *err);

/* Solve A X = B in place of B by LU (dgesv); A is left untouched. */
MLPV_API mlpv_status mlpv_mat_solve(const mlpv_mat *a, mlpv_mat *b, mlpv_error *err);

/* Largest |a_ij|; 1 if every entry is finite, else 0. */
MLPV_API double mlpv_mat_maxabs(const mlpv_mat *a);
MLPV_API int mlpv_mat_isfinite(const mlpv_mat *a);

#ifdef __cplusplus
}
#endif
#endif
