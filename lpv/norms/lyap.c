/* Continuous Lyapunov equations by Bartels-Stewart on the real Schur form. */
#include "mlpv/lyap.h"

#include "lapack.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* dgees is called with sort = 'N', but wants a valid function pointer anyway. */
static int select_none(const double *wr, const double *wi)
{
    (void)wr;
    (void)wi;
    return 0;
}

static mlpv_status check_square(const mlpv_mat *m, int n, const char *what, mlpv_error *err)
{
    if (!m || !m->data) return MLPV_FAIL(err, MLPV_EINVAL, "%s is NULL", what);
    if (m->rows != m->cols)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s is not square (%d x %d)", what, m->rows, m->cols);
    if (n >= 0 && m->rows != n)
        return MLPV_FAIL(err, MLPV_EINVAL, "%s is %d x %d, expected %d x %d", what, m->rows,
                         m->cols, n, n);
    if (!mlpv_mat_isfinite(m))
        return MLPV_FAIL(err, MLPV_EINVAL, "%s has non-finite entries", what);
    return MLPV_OK;
}

/* Core solver; *singular is set when dtrsyl reports a (nearly) singular equation. */
static mlpv_status solve(char trans, const mlpv_mat *A, const mlpv_mat *Q, mlpv_mat *X,
                         int *singular, mlpv_error *err)
{
    mlpv_status s;
    *singular = 0;
    if (X) memset(X, 0, sizeof *X);
    if (!X) return MLPV_FAIL(err, MLPV_EINVAL, "output X is NULL");
    if (trans != 'N' && trans != 'T')
        return MLPV_FAIL(err, MLPV_EINVAL, "trans must be 'N' or 'T' (got '%c')", trans);
    if ((s = check_square(A, -1, "A", err)) || (s = check_square(Q, A->rows, "Q", err))) return s;
    int n = A->rows;
    double qmax = mlpv_mat_maxabs(Q);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < j; i++)
            if (fabs(MLPV_AT(Q, i, j) - MLPV_AT(Q, j, i)) > 1e-12 * qmax)
                return MLPV_FAIL(err, MLPV_EINVAL, "Q is not symmetric (entries %d,%d and %d,%d)",
                                 i, j, j, i);
    if ((s = mlpv_mat_alloc(X, n, n, err))) return s;
    if (n == 0) return MLPV_OK;

    mlpv_mat T = {0}, U = {0}, W = {0}, Qb = {0};
    double *wr = NULL, *work = NULL, *d = NULL;
    int *bwork = NULL;
    if ((s = mlpv_mat_copy(&T, A, err)) || (s = mlpv_mat_alloc(&U, n, n, err)) ||
        (s = mlpv_mat_alloc(&W, n, n, err)) || (s = mlpv_mat_copy(&Qb, Q, err)))
        goto done;
    wr = malloc(2 * (size_t)n * sizeof *wr);
    d = malloc((size_t)n * sizeof *d);
    bwork = malloc((size_t)n * sizeof *bwork);
    if (!wr || !d || !bwork) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "Schur workspace (n = %d)", n);
        goto done;
    }
    int sdim = 0, info = 0, lwork = -1, ilo = 1, ihi = n;
    double q;
    /* Balance first (A -> D^-1 A D, D diagonal powers of 2, exact): modal plants mix entries 1
     * and omega^2, and unbalanced Schur blocks make dtrsyl see false near-singularity.
     * 'N': Y = D^-1 X D^-1 solves the balanced equation with D^-1 Q D^-1; 'T': Y = D X D, DQD. */
    dgebal_("S", &n, T.data, &T.ld, &ilo, &ihi, d, &info);
    if (info != 0) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "balancing failed (dgebal info %d)", info);
        goto done;
    }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            MLPV_AT(&Qb, i, j) *= trans == 'N' ? 1.0 / (d[i] * d[j]) : d[i] * d[j];
    dgees_("V", "N", select_none, &n, T.data, &T.ld, &sdim, wr, wr + n, U.data, &U.ld, &q, &lwork,
           bwork, &info);
    lwork = (int)q > 3 * n ? (int)q : 3 * n;
    if (!(work = malloc((size_t)lwork * sizeof *work))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "Schur workspace (n = %d)", n);
        goto done;
    }
    dgees_("V", "N", select_none, &n, T.data, &T.ld, &sdim, wr, wr + n, U.data, &U.ld, work, &lwork,
           bwork, &info);
    if (info != 0) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "real Schur form failed (dgees info %d)", info);
        goto done;
    }
    /* C = -U' Q U, then T Y + Y T' = C ('N') or T' Y + Y T = C ('T'); X = U Y U'. */
    if ((s = mlpv_mat_gemm('T', 'N', 1.0, &U, &Qb, 0.0, &W, err)) ||
        (s = mlpv_mat_gemm('N', 'N', -1.0, &W, &U, 0.0, X, err)))
        goto done;
    double scale = 1.0;
    int isgn = 1;
    const char *ta = trans == 'N' ? "N" : "T", *tb = trans == 'N' ? "T" : "N";
    dtrsyl_(ta, tb, &isgn, &n, &n, T.data, &T.ld, T.data, &T.ld, X->data, &X->ld, &scale, &info);
    if (info < 0) {
        s = MLPV_FAIL(err, MLPV_EINVAL, "dtrsyl argument %d is invalid", -info);
        goto done;
    }
    if (info == 1 || scale < 1.0) {
        *singular = 1;
        s = MLPV_FAIL(err, MLPV_ENUMERIC,
                      "Lyapunov equation is (nearly) singular: A has eigenvalues with "
                      "lambda_i + lambda_j ~ 0 (dtrsyl info %d, scale %g)",
                      info, scale);
        goto done;
    }
    if ((s = mlpv_mat_gemm('N', 'N', 1.0, &U, X, 0.0, &W, err)) ||
        (s = mlpv_mat_gemm('N', 'T', 1.0, &W, &U, 0.0, X, err)))
        goto done;
    for (int j = 0; j < n; j++)
        for (int i = 0; i <= j; i++) {
            double v = 0.5 * (MLPV_AT(X, i, j) + MLPV_AT(X, j, i));
            v *= trans == 'N' ? d[i] * d[j] : 1.0 / (d[i] * d[j]);
            MLPV_AT(X, i, j) = MLPV_AT(X, j, i) = v;
        }
    if (!mlpv_mat_isfinite(X)) s = MLPV_FAIL(err, MLPV_ENUMERIC, "Lyapunov solution is not finite");
done:
    if (s) mlpv_mat_zero(X);
    free(wr);
    free(d);
    free(bwork);
    free(work);
    mlpv_mat_clear(&T);
    mlpv_mat_clear(&U);
    mlpv_mat_clear(&W);
    mlpv_mat_clear(&Qb);
    return s;
}

mlpv_status mlpv_lyap_solve(char trans, const mlpv_mat *A, const mlpv_mat *Q, mlpv_mat *X,
                            mlpv_error *err)
{
    int singular;
    return solve(trans, A, Q, X, &singular, err);
}

mlpv_status mlpv_lyap_check(const mlpv_mat *A, int *is_pd, double *min_eig, mlpv_error *err)
{
    if (!is_pd) return MLPV_FAIL(err, MLPV_EINVAL, "is_pd is NULL");
    *is_pd = 0;
    if (min_eig) *min_eig = -INFINITY;
    mlpv_status s = check_square(A, -1, "A", err);
    if (s) return s;
    int n = A->rows, singular = 0, info = 0, lwork = -1;
    mlpv_mat I = {0}, P = {0};
    double *w = NULL, *work = NULL, q;
    mlpv_error local;
    if ((s = mlpv_mat_alloc(&I, n, n, err))) goto done;
    for (int i = 0; i < n; i++)
        MLPV_AT(&I, i, i) = 1.0;
    if ((s = solve('T', A, &I, &P, &singular, &local))) {
        if (singular)
            s = MLPV_OK; /* no unique solution: no certificate, not a failure */
        else if (err)
            *err = local;
        goto done;
    }
    if (n == 0) {
        *is_pd = 1;
        if (min_eig) *min_eig = 1.0;
        goto done;
    }
    /* Definiteness is invariant under congruence: test S P S with S = diag(P_ii^-1/2), whose
     * unit diagonal makes the eigenvalue threshold independent of the state scaling. */
    for (int i = 0; i < n; i++)
        if (!(MLPV_AT(&P, i, i) > 0)) {
            if (min_eig) *min_eig = -1.0;
            goto done;
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            if (i != j) MLPV_AT(&P, i, j) /= sqrt(MLPV_AT(&P, i, i)) * sqrt(MLPV_AT(&P, j, j));
    for (int i = 0; i < n; i++)
        MLPV_AT(&P, i, i) = 1.0;
    if (!(w = malloc((size_t)n * sizeof *w))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "eigenvalue workspace");
        goto done;
    }
    dsyev_("N", "U", &n, P.data, &P.ld, w, &q, &lwork, &info);
    lwork = (int)q > 3 * n ? (int)q : 3 * n;
    if (!(work = malloc((size_t)lwork * sizeof *work))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "eigenvalue workspace");
        goto done;
    }
    dsyev_("N", "U", &n, P.data, &P.ld, w, work, &lwork, &info);
    if (info != 0) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "symmetric eigenvalues of P failed (dsyev info %d)",
                      info);
        goto done;
    }
    /* dsyev sorts ascending; the scaled matrix has trace n, so w[n-1] >= 1. */
    *is_pd = w[0] > (double)n * DBL_EPSILON * w[n - 1];
    if (min_eig) *min_eig = w[0];
done:
    free(w);
    free(work);
    mlpv_mat_clear(&I);
    mlpv_mat_clear(&P);
    return s;
}
