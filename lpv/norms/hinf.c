/* H-infinity norm (Boyd-Balakrishnan / Bruinsma-Steinbuch level sets) and frequency response. */
#include "mlpv/norms.h"
#include "norms_impl.h"

#include "lapack.h"
#include "util.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HINF_MAXIT 60
/* Hamiltonian eigenvalues with |Re| <= IMAG_TOL ||H||_1 count as imaginary. Loose on purpose:
 * a false candidate only costs midpoint evaluations, a missed one stops the iteration early. */
#define IMAG_TOL 1e-6

struct mlpv_freqresp {
    int n, m, p, lwork;
    double *H, *Bh, *Ch, *D; /* Hessenberg H = Q'AQ, Bh = Q'B, Ch = CQ, D */
    double _Complex *ab, *x, *y, *work;
    double *s, *rwork;
    int *ipiv;
};

void mlpv_freqresp_free(mlpv_freqresp *fr)
{
    if (!fr) return;
    free(fr->H);
    free(fr->Bh);
    free(fr->Ch);
    free(fr->D);
    free(fr->ab);
    free(fr->x);
    free(fr->y);
    free(fr->work);
    free(fr->s);
    free(fr->rwork);
    free(fr->ipiv);
    free(fr);
}

static void *alloc0(size_t count, size_t size, int *fail)
{
    void *p = calloc(count ? count : 1, size);
    if (!p) *fail = 1;
    return p;
}

/* In-place diagonal balancing (dgebal 'S', exact powers of 2): A -> D^-1 A D, B -> D^-1 B,
 * C -> C D leaves G(s) unchanged and tames modal plants whose entries span 1 .. omega^2. */
static mlpv_status balance(mlpv_ss *sys, mlpv_error *err)
{
    int n = sys->nx, ilo = 1, ihi = n, info = 0;
    if (n == 0) return MLPV_OK;
    double *d = malloc((size_t)n * sizeof *d);
    if (!d) return MLPV_FAIL(err, MLPV_ENOMEM, "balancing workspace");
    dgebal_("S", &n, sys->A.data, &sys->A.ld, &ilo, &ihi, d, &info);
    if (info == 0) {
        for (int j = 0; j < sys->nu; j++)
            for (int i = 0; i < n; i++)
                MLPV_AT(&sys->B, i, j) /= d[i];
        for (int j = 0; j < n; j++)
            for (int i = 0; i < sys->ny; i++)
                MLPV_AT(&sys->C, i, j) *= d[j];
    }
    free(d);
    if (info) return MLPV_FAIL(err, MLPV_ENUMERIC, "balancing failed (dgebal info %d)", info);
    return MLPV_OK;
}

mlpv_status mlpv_freqresp_create(const mlpv_ss *sys, mlpv_freqresp **out, mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    mlpv_status s = mlpv__norms_check(sys, err);
    if (s) return s;
    int n = sys->nx, m = sys->nu, p = sys->ny, fail = 0, info = 0, ilo = 1, lwork = -1;
    size_t nn = (size_t)n;
    double *tau = NULL, *work = NULL, *Q = NULL, q;
    mlpv_ss bal = {0};
    mlpv_freqresp *fr = calloc(1, sizeof *fr);
    if (!fr) return MLPV_FAIL(err, MLPV_ENOMEM, "frequency response object");
    if ((s = mlpv_ss_copy(&bal, sys, err)) || (s = balance(&bal, err))) goto done;
    sys = &bal;
    fr->n = n, fr->m = m, fr->p = p;
    fr->H = alloc0(nn * nn, sizeof(double), &fail);
    fr->Bh = alloc0(nn * (size_t)m, sizeof(double), &fail);
    fr->Ch = alloc0((size_t)p * nn, sizeof(double), &fail);
    fr->D = alloc0((size_t)p * (size_t)m, sizeof(double), &fail);
    fr->ab = alloc0((nn + 2) * nn, sizeof(double _Complex), &fail);
    fr->x = alloc0(nn * (size_t)m, sizeof(double _Complex), &fail);
    fr->y = alloc0((size_t)p * (size_t)m, sizeof(double _Complex), &fail);
    fr->s = alloc0((size_t)(m < p ? m : p), sizeof(double), &fail);
    fr->rwork = alloc0(5 * (size_t)(m < p ? m : p), sizeof(double), &fail);
    fr->ipiv = alloc0(nn, sizeof(int), &fail);
    tau = alloc0(nn, sizeof(double), &fail);
    Q = alloc0(nn * nn, sizeof(double), &fail);
    if (fail) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "frequency response workspace (n = %d)", n);
        goto done;
    }
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++)
            fr->D[i + (size_t)j * p] = MLPV_AT(&sys->D, i, j);
    if (m > 1 && p > 1) {
        double _Complex cq;
        zgesvd_("N", "N", &p, &m, fr->y, &p, fr->s, NULL, &p, NULL, &m, &cq, &lwork, fr->rwork,
                &info);
        fr->lwork = (int)creal(cq) > 3 * (m + p) ? (int)creal(cq) : 3 * (m + p);
        if (!(fr->work = malloc((size_t)fr->lwork * sizeof *fr->work))) {
            s = MLPV_FAIL(err, MLPV_ENOMEM, "SVD workspace");
            goto done;
        }
    }
    if (n == 0) goto done;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            fr->H[i + j * nn] = MLPV_AT(&sys->A, i, j);
    lwork = -1;
    dgehrd_(&n, &ilo, &n, fr->H, &n, tau, &q, &lwork, &info);
    lwork = (int)q > n ? (int)q : n;
    if (!(work = malloc((size_t)lwork * sizeof *work))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "Hessenberg workspace");
        goto done;
    }
    dgehrd_(&n, &ilo, &n, fr->H, &n, tau, work, &lwork, &info);
    if (info == 0) {
        memcpy(Q, fr->H, nn * nn * sizeof *Q);
        dorghr_(&n, &ilo, &n, Q, &n, tau, work, &lwork, &info);
    }
    if (info != 0) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "Hessenberg reduction failed (info %d)", info);
        goto done;
    }
    for (int j = 0; j < n; j++) /* drop the reflectors stored below the subdiagonal */
        for (int i = j + 2; i < n; i++)
            fr->H[i + j * nn] = 0;
    double one = 1, zero = 0;
    if (m > 0)
        dgemm_("T", "N", &n, &m, &n, &one, Q, &n, sys->B.data, &sys->B.ld, &zero, fr->Bh, &n);
    if (p > 0)
        dgemm_("N", "N", &p, &n, &n, &one, sys->C.data, &sys->C.ld, Q, &n, &zero, fr->Ch, &p);
done:
    free(tau);
    free(work);
    free(Q);
    mlpv_ss_clear(&bal);
    if (s)
        mlpv_freqresp_free(fr);
    else
        *out = fr;
    return s;
}

/* sigma_max of the p x m matrix fr->y (overwritten). */
static mlpv_status sigma_of_y(mlpv_freqresp *fr, double *smax, mlpv_error *err)
{
    int m = fr->m, p = fr->p, info = 0;
    if (m == 0 || p == 0) {
        *smax = 0;
        return MLPV_OK;
    }
    if (m == 1 || p == 1) { /* a vector: its 2-norm, scaled against overflow */
        double big = 0, sum = 0;
        for (int k = 0; k < m * p; k++)
            big = fmax(big, cabs(fr->y[k]));
        if (big == 0 || !isfinite(big)) {
            *smax = big;
            return MLPV_OK;
        }
        for (int k = 0; k < m * p; k++) {
            double a = cabs(fr->y[k]) / big;
            sum += a * a;
        }
        *smax = big * sqrt(sum);
        return MLPV_OK;
    }
    zgesvd_("N", "N", &p, &m, fr->y, &p, fr->s, NULL, &p, NULL, &m, fr->work, &fr->lwork, fr->rwork,
            &info);
    if (info != 0) return MLPV_FAIL(err, MLPV_ENUMERIC, "zgesvd failed (info %d)", info);
    *smax = fr->s[0];
    return MLPV_OK;
}

mlpv_status mlpv_freqresp_sigma_max(mlpv_freqresp *fr, double w, double *smax, mlpv_error *err)
{
    if (!fr || !smax) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (isnan(w)) return MLPV_FAIL(err, MLPV_EINVAL, "frequency is NaN");
    int n = fr->n, m = fr->m, p = fr->p, kl = 1, ku = n - 1, ldab = n + 2, info = 0;
    size_t nn = (size_t)n;
    for (int k = 0; k < p * m; k++)
        fr->y[k] = fr->D[k];
    if (n > 0 && m > 0 && p > 0 && isfinite(w)) {
        /* (jwI - H) in LAPACK band storage with kl = 1, ku = n-1 (row kl+ku+i-j of column j). */
        memset(fr->ab, 0, (nn + 2) * nn * sizeof *fr->ab);
        for (int j = 0; j < n; j++) {
            int iend = j + 1 < n ? j + 1 : n - 1;
            for (int i = 0; i <= iend; i++)
                fr->ab[(size_t)(n + i - j) + (size_t)j * (size_t)ldab] = -fr->H[i + j * nn];
            fr->ab[(size_t)n + (size_t)j * (size_t)ldab] += I * w;
        }
        for (size_t k = 0; k < nn * (size_t)m; k++)
            fr->x[k] = fr->Bh[k];
        zgbsv_(&n, &kl, &ku, &m, fr->ab, &ldab, fr->ipiv, fr->x, &n, &info);
        if (info > 0) { /* jw is an eigenvalue of A */
            *smax = INFINITY;
            return MLPV_OK;
        }
        if (info < 0) return MLPV_FAIL(err, MLPV_EINVAL, "zgbsv argument %d is invalid", -info);
        for (int j = 0; j < m; j++)
            for (int k = 0; k < n; k++) {
                double _Complex xk = fr->x[k + j * nn];
                for (int i = 0; i < p; i++)
                    fr->y[i + j * p] += fr->Ch[i + k * (size_t)p] * xk;
            }
    }
    return sigma_of_y(fr, smax, err);
}

mlpv_status mlpv_sigma_max(const mlpv_ss *sys, double w, double *smax, mlpv_error *err)
{
    mlpv_freqresp *fr = NULL;
    mlpv_status s = mlpv_freqresp_create(sys, &fr, err);
    if (!s) s = mlpv_freqresp_sigma_max(fr, w, smax, err);
    mlpv_freqresp_free(fr);
    return s;
}

/* Level-set iteration state: the system scaled so that the level is ~1 and ||B|| = ||C||. */
typedef struct {
    int n, m, p;
    const mlpv_mat *A;
    mlpv_mat Bs, Cs, Ds, R, X, Hm, CD;
    double g0;  /* sigma of the scaled system = sigma of the original / g0 */
    double *ev; /* 4n: re, im of the Hamiltonian eigenvalues */
    double *w;  /* 2n: imaginary-axis frequencies */
} level_set;

static void level_set_free(level_set *ls)
{
    mlpv_mat_clear(&ls->Bs);
    mlpv_mat_clear(&ls->Cs);
    mlpv_mat_clear(&ls->Ds);
    mlpv_mat_clear(&ls->R);
    mlpv_mat_clear(&ls->X);
    mlpv_mat_clear(&ls->Hm);
    mlpv_mat_clear(&ls->CD);
    free(ls->ev);
    free(ls->w);
}

static double frob(const mlpv_mat *a)
{
    double s = 0;
    for (int j = 0; j < a->cols; j++)
        for (int i = 0; i < a->rows; i++)
            s += MLPV_AT(a, i, j) * MLPV_AT(a, i, j);
    return sqrt(s);
}

static mlpv_status level_set_init(level_set *ls, const mlpv_ss *sys, double g0, mlpv_error *err)
{
    int n = sys->nx, m = sys->nu, p = sys->ny;
    mlpv_status s;
    memset(ls, 0, sizeof *ls);
    ls->n = n, ls->m = m, ls->p = p, ls->A = &sys->A, ls->g0 = g0;
    if ((s = mlpv_mat_copy(&ls->Bs, &sys->B, err)) || (s = mlpv_mat_copy(&ls->Cs, &sys->C, err)) ||
        (s = mlpv_mat_copy(&ls->Ds, &sys->D, err)) || (s = mlpv_mat_alloc(&ls->R, m, m, err)) ||
        (s = mlpv_mat_alloc(&ls->X, m, 2 * n, err)) ||
        (s = mlpv_mat_alloc(&ls->Hm, 2 * n, 2 * n, err)) ||
        (s = mlpv_mat_alloc(&ls->CD, n, m, err)))
        return s;
    ls->ev = malloc(4 * (size_t)n * sizeof *ls->ev);
    ls->w = malloc(2 * (size_t)n * sizeof *ls->w);
    if (!ls->ev || !ls->w) return MLPV_FAIL(err, MLPV_ENOMEM, "Hamiltonian workspace (n = %d)", n);
    /* G -> alpha beta G with alpha beta = 1/g0 and alpha ||B|| = beta ||C||: keeps the
     * Hamiltonian's blocks balanced, so the imaginary-axis test relative to ||H|| is fair. */
    double b = frob(&sys->B), c = frob(&sys->C);
    double alpha = sqrt(c / (b * g0)), beta = sqrt(b / (c * g0));
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            MLPV_AT(&ls->Bs, i, j) *= alpha;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < p; i++)
            MLPV_AT(&ls->Cs, i, j) *= beta;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++)
            MLPV_AT(&ls->Ds, i, j) /= g0;
    return mlpv_mat_gemm('T', 'N', 1.0, &ls->Cs, &ls->Ds, 0.0, &ls->CD, err);
}

/* Frequencies w >= ... (both signs, sorted) where sigma(G(jw)) may cross level gamma: the
 * imaginary parts of the near-imaginary eigenvalues of the Hamiltonian (R = g^2 I - D'D)
 *   [ A + B R^-1 D'C          B R^-1 B'  ]
 *   [ -C'(I + D R^-1 D')C   -(A + B R^-1 D'C)' ]   (scaled system, g = gamma / g0). */
static mlpv_status crossings(level_set *ls, double gamma, int *count, mlpv_error *err)
{
    int n = ls->n, m = ls->m, N = 2 * n;
    double g = gamma / ls->g0, one = 1, mone = -1, zero = 0;
    mlpv_status s;
    mlpv_mat *R = &ls->R, *X = &ls->X, *H = &ls->Hm;
    *count = 0;
    /* R = g^2 I - D'D;  X = R^-1 [D'C, B']. */
    if ((s = mlpv_mat_gemm('T', 'N', -1.0, &ls->Ds, &ls->Ds, 0.0, R, err))) return s;
    for (int i = 0; i < m; i++)
        MLPV_AT(R, i, i) += g * g;
    mlpv_mat X1 = {m, n, X->ld, X->data};
    if ((s = mlpv_mat_gemm('T', 'N', 1.0, &ls->Ds, &ls->Cs, 0.0, &X1, err))) return s;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            MLPV_AT(X, i, n + j) = MLPV_AT(&ls->Bs, j, i);
    if ((s = mlpv_mat_solve(R, X, err))) return s;
    double *h = H->data, *x2 = X->data + (size_t)n * X->ld;
    int ldh = H->ld;
    /* H11 = A + B X1; H12 = B X2; H21 = -C'C - (C'D) X1; H22 = -H11'. */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            h[i + (size_t)j * ldh] = MLPV_AT(ls->A, i, j);
    dgemm_("N", "N", &n, &n, &m, &one, ls->Bs.data, &ls->Bs.ld, X->data, &X->ld, &one, h, &ldh);
    dgemm_("N", "N", &n, &n, &m, &one, ls->Bs.data, &ls->Bs.ld, x2, &X->ld, &zero,
           h + (size_t)n * ldh, &ldh);
    dgemm_("T", "N", &n, &n, &ls->p, &mone, ls->Cs.data, &ls->Cs.ld, ls->Cs.data, &ls->Cs.ld, &zero,
           h + n, &ldh);
    dgemm_("N", "N", &n, &n, &m, &mone, ls->CD.data, &ls->CD.ld, X->data, &X->ld, &one, h + n,
           &ldh);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            h[n + i + (size_t)(n + j) * ldh] = -h[j + (size_t)i * ldh];
    double hnorm = 0;
    for (int j = 0; j < N; j++) {
        double c = 0;
        for (int i = 0; i < N; i++)
            c += fabs(h[i + (size_t)j * ldh]);
        hnorm = fmax(hnorm, c);
    }
    if (!isfinite(hnorm)) return MLPV_FAIL(err, MLPV_ENUMERIC, "Hamiltonian is not finite");
    if ((s = mlpv_mat_eig(H, ls->ev, ls->ev + N, err))) return s;
    for (int k = 0; k < N; k++)
        if (fabs(ls->ev[k]) <= IMAG_TOL * hnorm) ls->w[(*count)++] = ls->ev[N + k];
    qsort(ls->w, (size_t)*count, sizeof *ls->w, mlpv__cmp_double);
    return MLPV_OK;
}

/* Evaluate sigma at w and keep the best (value, frequency) pair. */
static mlpv_status probe(mlpv_freqresp *fr, double w, double *best, double *wbest, int *evals,
                         mlpv_error *err)
{
    double v;
    mlpv_status s = mlpv_freqresp_sigma_max(fr, w, &v, err);
    if (s) return s;
    (*evals)++;
    if (v > *best) *best = v, *wbest = fabs(w);
    return MLPV_OK;
}

mlpv_status mlpv_hinf_compute(const mlpv_ss *sys, double tol, double warm_freq,
                              mlpv_hinf_result *res, mlpv_error *err)
{
    if (!res) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(res, 0, sizeof *res);
    res->norm = res->lower = res->upper = res->peak_freq = NAN;
    mlpv_status s = mlpv__norms_check(sys, err);
    if (s) return s;
    if (!(tol > 0 && tol <= 0.1))
        return MLPV_FAIL(err, MLPV_EINVAL, "tolerance must be in (0, 0.1] (got %g)", tol);
    if (isnan(warm_freq)) return MLPV_FAIL(err, MLPV_EINVAL, "warm-start frequency is NaN");
    int n = sys->nx, evals = 0;
    double *pole = NULL, lb = 0, wpk = 0;
    mlpv_freqresp *fr = NULL;
    mlpv_ss bal = {0};
    level_set ls = {0};
    res->converged = 1;
    if (sys->nu == 0 || sys->ny == 0) {
        res->norm = res->lower = res->upper = res->peak_freq = 0;
        return MLPV_OK;
    }
    if (!(pole = malloc(2 * (size_t)(n ? n : 1) * sizeof *pole)))
        return MLPV_FAIL(err, MLPV_ENOMEM, "pole workspace");
    if ((s = mlpv_mat_eig(&sys->A, pole, pole + n, err))) goto done;
    int right = -1;
    for (int i = 0; i < n; i++)
        if (right < 0 || pole[i] > pole[right]) right = i;
    if (right >= 0 && pole[right] >= 0) { /* unstable or marginal: unbounded */
        res->norm = res->lower = res->upper = INFINITY;
        res->peak_freq = fabs(pole[n + right]);
        goto done;
    }
    if ((s = mlpv_freqresp_create(sys, &fr, err))) goto done;
    /* Lower bound: infinity (D), 0, the warm start and every pole's |lambda| and |Im lambda|. */
    if ((s = mlpv_freqresp_sigma_max(fr, INFINITY, &lb, err))) goto done;
    wpk = INFINITY;
    evals = 1;
    if ((s = probe(fr, 0.0, &lb, &wpk, &evals, err))) goto done;
    if (warm_freq > 0 && (s = probe(fr, warm_freq, &lb, &wpk, &evals, err))) goto done;
    for (int i = 0; i < n && !s; i++) {
        if (pole[n + i] < 0) continue; /* conjugates give the same frequencies */
        s = probe(fr, hypot(pole[i], pole[n + i]), &lb, &wpk, &evals, err);
        if (!s && pole[n + i] > 0) s = probe(fr, pole[n + i], &lb, &wpk, &evals, err);
    }
    if (s) goto done;
    if (lb == 0 || !isfinite(lb) || frob(&sys->B) == 0 || frob(&sys->C) == 0) {
        /* G = D (or G vanishes at every probe, or a pole sits on jw numerically). */
        res->converged = isfinite(lb) && (frob(&sys->B) == 0 || frob(&sys->C) == 0);
        res->upper = lb;
        goto finish;
    }
    if ((s = mlpv_ss_copy(&bal, sys, err)) || (s = balance(&bal, err)) ||
        (s = level_set_init(&ls, &bal, lb, err)))
        goto done;
    res->converged = 0;
    while (res->iterations < HINF_MAXIT) {
        double gamma = lb * (1 + 2 * tol), best = 0, wbest = 0;
        int count = 0;
        if ((s = crossings(&ls, gamma, &count, err))) goto done;
        res->iterations++;
        if (count == 0) {
            res->converged = 1;
            break;
        }
        /* Bruinsma-Steinbuch: sigma > gamma between consecutive crossings; try every midpoint
         * (w >= 0 only: sigma is even in w). Spurious crossings only add wasted probes. */
        for (int k = 0; k + 1 < count; k++) {
            double mid = 0.5 * (ls.w[k] + ls.w[k + 1]);
            if (mid >= 0 && (s = probe(fr, mid, &best, &wbest, &evals, err))) goto done;
        }
        if (best > lb) lb = best, wpk = wbest;
        if (best <= gamma) { /* no interval above the level: it was a rounding artefact */
            res->converged = 1;
            break;
        }
    }
    if (!res->converged) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "H-infinity iteration did not converge in %d steps",
                      HINF_MAXIT);
        goto done;
    }
    res->upper = lb * (1 + 2 * tol);
finish:;
    /* Final check: the reported norm must be what the frequency response gives at the peak. */
    double check;
    if ((s = mlpv_freqresp_sigma_max(fr, wpk, &check, err))) goto done;
    if (!(fabs(check - lb) <= tol * lb) && !(isinf(check) && isinf(lb))) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "norm %.17g disagrees with sigma_max %.17g at w = %g", lb,
                      check, wpk);
        goto done;
    }
    res->norm = res->lower = lb;
    res->peak_freq = wpk;
    res->evaluations = evals + 1;
done:
    free(pole);
    level_set_free(&ls);
    mlpv_ss_clear(&bal);
    mlpv_freqresp_free(fr);
    return s;
}

mlpv_status mlpv_hinf_norm(const mlpv_ss *sys, double tol, double warm_freq, double *norm,
                           double *peak_freq, mlpv_error *err)
{
    mlpv_hinf_result r;
    mlpv_status s = mlpv_hinf_compute(sys, tol, warm_freq, &r, err);
    if (norm) *norm = r.norm;
    if (peak_freq) *peak_freq = r.peak_freq;
    return s;
}
