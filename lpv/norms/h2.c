/* H2 norm from the controllability Gramian; the system check shared by the norms. */
#include "mlpv/lyap.h"
#include "mlpv/norms.h"
#include "norms_impl.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

static mlpv_status check_mat(const mlpv_mat *m, int rows, int cols, const char *what,
                             mlpv_error *err)
{
    if (!m->data) return MLPV_FAIL(err, MLPV_EINVAL, "%s has no data", what);
    if (m->rows != rows || m->cols != cols)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s is %d x %d, expected %d x %d", what, m->rows,
                         m->cols, rows, cols);
    if (m->ld < (rows > 0 ? rows : 1))
        return MLPV_FAIL(err, MLPV_EINVAL, "%s has leading dimension %d < %d", what, m->ld, rows);
    if (!mlpv_mat_isfinite(m))
        return MLPV_FAIL(err, MLPV_EINVAL, "%s has non-finite entries", what);
    return MLPV_OK;
}

mlpv_status mlpv__norms_check(const mlpv_ss *sys, mlpv_error *err)
{
    if (!sys) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    if (sys->nx < 0 || sys->nu < 0 || sys->ny < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "negative dimension (%d, %d, %d)", sys->nx, sys->nu,
                         sys->ny);
    if (sys->A.rows != sys->A.cols)
        return MLPV_FAIL(err, MLPV_EINVAL, "A is not square (%d x %d)", sys->A.rows, sys->A.cols);
    mlpv_status s;
    if ((s = check_mat(&sys->A, sys->nx, sys->nx, "A", err)) ||
        (s = check_mat(&sys->B, sys->nx, sys->nu, "B", err)) ||
        (s = check_mat(&sys->C, sys->ny, sys->nx, "C", err)) ||
        (s = check_mat(&sys->D, sys->ny, sys->nu, "D", err)))
        return s;
    return MLPV_OK;
}

mlpv_status mlpv_h2_norm(const mlpv_ss *sys, double *norm, mlpv_error *err)
{
    if (!norm) return MLPV_FAIL(err, MLPV_EINVAL, "norm is NULL");
    *norm = NAN;
    mlpv_status s = mlpv__norms_check(sys, err);
    if (s) return s;
    int n = sys->nx;
    if (mlpv_mat_maxabs(&sys->D) > 0) { /* direct feedthrough: not square integrable */
        *norm = INFINITY;
        return MLPV_OK;
    }
    if (n == 0 || sys->nu == 0 || sys->ny == 0) {
        *norm = 0;
        return MLPV_OK;
    }
    double *ev = malloc(2 * (size_t)n * sizeof *ev);
    mlpv_mat BB = {0}, W = {0}, CW = {0};
    if (!ev) return MLPV_FAIL(err, MLPV_ENOMEM, "eigenvalue workspace");
    if ((s = mlpv_mat_eig(&sys->A, ev, ev + n, err))) goto done;
    double abscissa = -INFINITY;
    for (int i = 0; i < n; i++)
        abscissa = fmax(abscissa, ev[i]);
    if (abscissa >= 0) {
        *norm = INFINITY;
        goto done;
    }
    if ((s = mlpv_mat_alloc(&BB, n, n, err)) ||
        (s = mlpv_mat_gemm('N', 'T', 1.0, &sys->B, &sys->B, 0.0, &BB, err)))
        goto done;
    mlpv_error local;
    if ((s = mlpv_lyap_solve('N', &sys->A, &BB, &W, &local))) {
        if (s == MLPV_ENUMERIC) { /* singular: poles on the axis up to rounding */
            s = MLPV_OK;
            *norm = INFINITY;
        } else if (err) {
            *err = local;
        }
        goto done;
    }
    if ((s = mlpv_mat_alloc(&CW, sys->ny, n, err)) ||
        (s = mlpv_mat_gemm('N', 'N', 1.0, &sys->C, &W, 0.0, &CW, err)))
        goto done;
    /* trace(C W C') = sum_ij (C W)_ij C_ij; |terms| bound the rounding of the sum. */
    double t = 0, tabs = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < sys->ny; i++) {
            double v = MLPV_AT(&CW, i, j) * MLPV_AT(&sys->C, i, j);
            t += v;
            tabs += fabs(v);
        }
    /* W itself is right to about n eps max|W| per entry: a transfer that is zero (a load
     * off the span driven by the road) sums to a tiny negative number below tabs' scale. */
    double wmax = 0, cc = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) wmax = fmax(wmax, fabs(MLPV_AT(&W, i, j)));
    for (int i = 0; i < sys->ny; i++) {
        double row = 0;
        for (int j = 0; j < n; j++) row += fabs(MLPV_AT(&sys->C, i, j));
        cc += row * row;
    }
    if (t < -1e3 * (double)n * DBL_EPSILON * (tabs + wmax * cc) || !isfinite(t)) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "trace(C Wc C') = %g is not a valid squared norm", t);
        goto done;
    }
    *norm = sqrt(fmax(t, 0.0));
done:
    free(ev);
    mlpv_mat_clear(&BB);
    mlpv_mat_clear(&W);
    mlpv_mat_clear(&CW);
    return s;
}
