/* Dense matrices: allocation and thin checked wrappers over BLAS/LAPACK. */
#include "mlpv/matrix.h"

#include "lapack.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

mlpv_status mlpv_mat_alloc(mlpv_mat *m, int rows, int cols, mlpv_error *err)
{
    if (!m) return MLPV_FAIL(err, MLPV_EINVAL, "matrix is NULL");
    memset(m, 0, sizeof *m);
    if (rows < 0 || cols < 0) return MLPV_FAIL(err, MLPV_EINVAL, "negative size %d x %d", rows, cols);
    size_t n = (size_t)rows * (size_t)cols;
    m->data = calloc(n ? n : 1, sizeof(double));
    if (!m->data) return MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate %d x %d matrix", rows, cols);
    m->rows = rows;
    m->cols = cols;
    m->ld = rows > 0 ? rows : 1;
    return MLPV_OK;
}

void mlpv_mat_clear(mlpv_mat *m)
{
    if (!m) return;
    free(m->data);
    memset(m, 0, sizeof *m);
}

void mlpv_mat_zero(mlpv_mat *m)
{
    if (!m || !m->data) return;
    for (int j = 0; j < m->cols; j++)
        memset(&MLPV_AT(m, 0, j), 0, (size_t)m->rows * sizeof(double));
}

mlpv_status mlpv_mat_copy(mlpv_mat *dst, const mlpv_mat *src, mlpv_error *err)
{
    if (!src || !dst) return MLPV_FAIL(err, MLPV_EINVAL, "matrix is NULL");
    mlpv_status s = mlpv_mat_alloc(dst, src->rows, src->cols, err);
    if (s) return s;
    for (int j = 0; j < src->cols; j++)
        memcpy(&MLPV_AT(dst, 0, j), &MLPV_AT(src, 0, j), (size_t)src->rows * sizeof(double));
    return MLPV_OK;
}

mlpv_status mlpv_mat_gemm(char ta, char tb, double alpha, const mlpv_mat *a, const mlpv_mat *b,
                          double beta, mlpv_mat *c, mlpv_error *err)
{
    if (!a || !b || !c || !a->data || !b->data || !c->data)
        return MLPV_FAIL(err, MLPV_EINVAL, "matrix is NULL");
    int m = (ta == 'N') ? a->rows : a->cols, k = (ta == 'N') ? a->cols : a->rows;
    int kb = (tb == 'N') ? b->rows : b->cols, n = (tb == 'N') ? b->cols : b->rows;
    if (k != kb || c->rows != m || c->cols != n)
        return MLPV_FAIL(err, MLPV_EINVAL, "shape mismatch in product");
    if (m == 0 || n == 0) return MLPV_OK;
    if (k == 0) {
        for (int j = 0; j < n; j++)
            for (int i = 0; i < m; i++) MLPV_AT(c, i, j) *= beta;
        return MLPV_OK;
    }
    dgemm_(&ta, &tb, &m, &n, &k, &alpha, a->data, &a->ld, b->data, &b->ld, &beta, c->data, &c->ld);
    return MLPV_OK;
}

mlpv_status mlpv_mat_eig(const mlpv_mat *a, double *re, double *im, mlpv_error *err)
{
    if (!a || !a->data || !re || !im) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (a->rows != a->cols) return MLPV_FAIL(err, MLPV_EINVAL, "matrix is not square");
    int n = a->rows, info = 0, lwork = -1, one = 1;
    if (n == 0) return MLPV_OK;
    if (!mlpv_mat_isfinite(a)) return MLPV_FAIL(err, MLPV_ENUMERIC, "matrix has non-finite entries");
    mlpv_mat w;
    mlpv_status s = mlpv_mat_copy(&w, a, err);
    if (s) return s;
    double q, dummy = 0;
    dgeev_("N", "N", &n, w.data, &w.ld, re, im, &dummy, &one, &dummy, &one, &q, &lwork, &info);
    lwork = (int)q;
    double *work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "eigenvalue workspace");
        goto done;
    }
    dgeev_("N", "N", &n, w.data, &w.ld, re, im, &dummy, &one, &dummy, &one, work, &lwork, &info);
    if (info != 0) s = MLPV_FAIL(err, MLPV_ENUMERIC, "dgeev failed (info %d)", info);
done:
    free(work);
    mlpv_mat_clear(&w);
    return s;
}

mlpv_status mlpv_mat_solve(const mlpv_mat *a, mlpv_mat *b, mlpv_error *err)
{
    if (!a || !b || !a->data || !b->data) return MLPV_FAIL(err, MLPV_EINVAL, "matrix is NULL");
    if (a->rows != a->cols || b->rows != a->rows) return MLPV_FAIL(err, MLPV_EINVAL, "shape mismatch");
    int n = a->rows, nrhs = b->cols, info = 0;
    if (n == 0 || nrhs == 0) return MLPV_OK;
    mlpv_mat w;
    mlpv_status s = mlpv_mat_copy(&w, a, err);
    if (s) return s;
    int *ipiv = malloc((size_t)n * sizeof *ipiv);
    if (!ipiv) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "pivot workspace");
        goto done;
    }
    dgesv_(&n, &nrhs, w.data, &w.ld, ipiv, b->data, &b->ld, &info);
    if (info > 0) s = MLPV_FAIL(err, MLPV_ENUMERIC, "matrix is singular (dgesv info %d)", info);
    else if (info < 0) s = MLPV_FAIL(err, MLPV_EINVAL, "dgesv argument %d is invalid", -info);
done:
    free(ipiv);
    mlpv_mat_clear(&w);
    return s;
}

double mlpv_mat_maxabs(const mlpv_mat *a)
{
    double m = 0;
    if (!a || !a->data) return 0;
    for (int j = 0; j < a->cols; j++)
        for (int i = 0; i < a->rows; i++) {
            double v = fabs(MLPV_AT(a, i, j));
            if (v > m) m = v;
        }
    return m;
}

int mlpv_mat_isfinite(const mlpv_mat *a)
{
    if (!a || !a->data) return 1;
    for (int j = 0; j < a->cols; j++)
        for (int i = 0; i < a->rows; i++)
            if (!isfinite(MLPV_AT(a, i, j))) return 0;
    return 1;
}
