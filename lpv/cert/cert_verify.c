/* Our own check of a certificate, in the original coordinates, with LAPACK eigenvalues.
 *
 * For each LMI M < 0 (and each knot P > 0) the matrix is formed in floating point from the
 * grid's matrices and res->P, together with an elementwise bound E on the rounding of that
 * formation (|fl(M) - M| <= E). With S = diag(|M_ii|)^-1/2, S M S has the inertia of M and a
 * unit diagonal, so states in any units are judged alike; the LMI holds if
 *     lambda_max(S M S) + ||S E S||_F + 8 size eps < -min_margin
 * (Weyl: the exact M differs from fl(M) by at most E; 8 size eps covers dsyev itself). */
#include "cert_impl.h"

#include "lapack.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Eigenvalues of the symmetric a (n x n, destroyed), ascending in w. */
static int sym_eig(int n, double *a, double *w)
{
    int lw = 8 * n + 64, info;
    double *work = malloc((size_t)lw * sizeof *work);
    if (!work) return -1;
    dsyev_("N", "U", &n, a, &n, w, work, &lw, &info);
    free(work);
    return info;
}

/* The scale-free value lambda_max(S M S) + ||S E S||_F + 8 n eps (sign = +1), or for P > 0
 * (sign = -1) -lambda_min(S P S) + ... ; +INFINITY if a diagonal entry has the wrong sign. */
double mlpv__cert_definite_value(int n, const double *M, const double *E, int sign, double *wk,
                                 int *fail)
{
    double *a = wk, *w = wk + (size_t)n * n, fe = 0;
    for (int i = 0; i < n; i++)
        if (!(sign * M[i + (size_t)i * n] < 0) || !isfinite(M[i + (size_t)i * n])) return INFINITY;
    for (int j = 0; j < n; j++) {
        double sj = 1 / sqrt(fabs(M[j + (size_t)j * n]));
        for (int i = 0; i < n; i++) {
            double si = 1 / sqrt(fabs(M[i + (size_t)i * n])), e = E ? E[i + (size_t)j * n] : 0;
            a[i + (size_t)j * n] = sign * M[i + (size_t)j * n] * si * sj;
            fe += (e * si * sj) * (e * si * sj);
        }
    }
    if (sym_eig(n, a, w)) {
        *fail = 1;
        return INFINITY;
    }
    return w[n - 1] + sqrt(fe) + 8.0 * n * DBL_EPSILON;
}

/* Largest generalized eigenvalue of (M, P), P > 0, both diagonally scaled by P first. */
static double gen_max(int n, const double *M, const double *P, double *wk, int *fail)
{
    double *a = wk, *b = wk + (size_t)n * n, *w = b + (size_t)n * n;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double s = 1 / sqrt(P[i + (size_t)i * n] * P[j + (size_t)j * n]);
            a[i + (size_t)j * n] = M[i + (size_t)j * n] * s;
            b[i + (size_t)j * n] = P[i + (size_t)j * n] * s;
        }
    int one = 1, lw = 8 * n + 64, info;
    double *work = malloc((size_t)lw * sizeof *work);
    if (!work) {
        *fail = 1;
        return NAN;
    }
    dsygv_(&one, "N", "U", &n, a, &n, b, &n, w, work, &lw, &info);
    free(work);
    if (info) {
        *fail = 1;
        return NAN;
    }
    return w[n - 1];
}

/* M11 = A'P + P A + rate S and its rounding bound E (cert_impl.h). */
void mlpv__cert_lyap_term(int n, const mlpv_mat *A, const double *P, const double *S, double rate,
                          double *M, double *E, int ldm)
{
    double c = 4.0 * (n + 4) * DBL_EPSILON;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double m = rate * S[i + (size_t)j * n], e = fabs(rate * S[i + (size_t)j * n]);
            for (int l = 0; l < n; l++) {
                double t1 = MLPV_AT(A, l, i) * P[l + (size_t)j * n];
                double t2 = P[i + (size_t)l * n] * MLPV_AT(A, l, j);
                m += t1 + t2, e += fabs(t1) + fabs(t2);
            }
            M[i + (size_t)j * ldm] = m;
            E[i + (size_t)j * ldm] = c * e;
        }
}

mlpv_status mlpv_cert_verify(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                             mlpv_cert_result *res, mlpv_error *err)
{
    if (!g || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_cert_options o;
    mlpv_cert_options_default(&o);
    if (opts) o = *opts;
    int n = g->nx, l2 = res->kind == MLPV_CERT_L2GAIN, nu = l2 ? g->nu : 0, ny = l2 ? g->ny : 0;
    int N = n + nu + ny, nk = res->nknots;
    if (!res->P || nk < 1 || res->nx != n || (l2 && (!g->B || !g->C)))
        return MLPV_FAIL(err, MLPV_EINVAL, "result and grid do not match");
    double gam = res->gamma, t0 = g->theta[0], t1 = g->theta[g->ngrid - 1];
    size_t nn = (size_t)n * n, NN = (size_t)N * N;
    double *P = malloc(nn * sizeof *P), *S = malloc(nn * sizeof *S);
    double *M = malloc(NN * sizeof *M), *E = malloc(NN * sizeof *E);
    double *M11 = malloc(nn * sizeof *M11), *wk = malloc((3 * NN + N) * sizeof *wk);
    mlpv_status s = MLPV_OK;
    if (!P || !S || !M || !E || !M11 || !wk) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "certificate check");
        goto done;
    }
    double worst = -INFINITY, alpha = INFINITY;
    int fail = 0, bad_k = -1, bad_r = 0, bad_knot = -1, who = 0; /* knot, gamma, LMI */
    for (int j = 0; j < nk; j++) { /* knots: P_j > 0 (then P(theta) > 0 between them) */
        for (size_t e = 0; e < nn; e++) P[e] = res->P[j].data[e % n + (e / n) * res->P[j].ld];
        double v = mlpv__cert_definite_value(n, P, NULL, -1, wk, &fail);
        if (v > worst) worst = v, bad_knot = j;
    }
    if (l2 && !(gam > 0 && isfinite(gam))) worst = INFINITY, who = 1;
    for (int k = 0; k < g->ngrid && !fail; k++) {
        mlpv_cert_seg seg[2];
        int ns = mlpv__cert_segments(g->theta[k], t0, t1, nk, seg);
        for (int r = 0; r < g->nrate; r++)
            for (int q = 0; q < ns; q++) {
                const mlpv_mat *Pl = &res->P[seg[q].lo], *Ph = &res->P[seg[q].hi];
                const mlpv_mat *A = &g->A[k * g->nrate + r];
                double lam = seg[q].lambda, rate = mlpv__cert_rate(g, r);
                for (int j = 0; j < n; j++)
                    for (int i = 0; i < n; i++) {
                        double pl = MLPV_AT(Pl, i, j), ph = MLPV_AT(Ph, i, j);
                        P[i + (size_t)j * n] = lam == 0 ? pl : lam == 1 ? ph : (1 - lam) * pl + lam * ph;
                        S[i + (size_t)j * n] = (ph - pl) * seg[q].inv_h;
                    }
                memset(M, 0, NN * sizeof *M), memset(E, 0, NN * sizeof *E);
                mlpv__cert_lyap_term(n, A, P, S, rate, M, E, N);
                for (int j = 0; j < n; j++)
                    for (int i = 0; i < n; i++) M11[i + (size_t)j * n] = M[i + (size_t)j * N];
                if (l2) { /* [M11, PB, C'; B'P, -g I, D'; C, D, -g I] */
                    const mlpv_mat *B = &g->B[k * g->nrate + r], *C = &g->C[k * g->nrate + r];
                    double c = 4.0 * (n + 2) * DBL_EPSILON;
                    for (int b = 0; b < nu; b++)
                        for (int i = 0; i < n; i++) {
                            double m = 0, e = 0;
                            for (int l = 0; l < n; l++) {
                                double t = P[i + (size_t)l * n] * MLPV_AT(B, l, b);
                                m += t, e += fabs(t);
                            }
                            M[i + (size_t)(n + b) * N] = M[(n + b) + (size_t)i * N] = m;
                            E[i + (size_t)(n + b) * N] = E[(n + b) + (size_t)i * N] = c * e;
                        }
                    for (int i = 0; i < ny; i++) {
                        for (int l = 0; l < n; l++)
                            M[(n + nu + i) + (size_t)l * N] = M[l + (size_t)(n + nu + i) * N] =
                                MLPV_AT(C, i, l);
                        for (int b = 0; b < nu; b++)
                            M[(n + nu + i) + (size_t)(n + b) * N] =
                                M[(n + b) + (size_t)(n + nu + i) * N] = MLPV_AT(&g->D, i, b);
                    }
                    for (int i = n; i < N; i++) M[i + (size_t)i * N] = -gam;
                }
                double v = mlpv__cert_definite_value(N, M, E, 1, wk, &fail);
                if (v > worst) worst = v, bad_k = k, bad_r = r, who = 2;
                if (mlpv__cert_definite_value(n, P, NULL, -1, wk, &fail) < 0) {
                    double lm = gen_max(n, M11, P, wk, &fail);
                    if (-0.5 * lm < alpha) alpha = -0.5 * lm;
                } else {
                    alpha = NAN;
                }
            }
    }
    if (fail) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "eigenvalue routine failed in the certificate check");
        goto done;
    }
    res->check = worst;
    res->margin = alpha;
    if (worst < -o.min_margin) {
        mlpv__cert_result_msg(res, MLPV_CERT_CERTIFIED, "every LMI holds (check %.3g)", worst);
    } else if (who == 0) {
        mlpv__cert_result_msg(res, MLPV_CERT_NOT_CERTIFIED,
                             "P at knot %d is not positive definite (check %.3g)", bad_knot + 1,
                             worst);
    } else if (who == 1) {
        mlpv__cert_result_msg(res, MLPV_CERT_NOT_CERTIFIED, "gamma %g is not a positive bound", gam);
    } else {
        mlpv__cert_result_msg(res, MLPV_CERT_NOT_CERTIFIED,
                             "the LMI at theta = %g, rate %g fails our check (check %.3g)",
                             g->theta[bad_k], mlpv__cert_rate(g, bad_r), worst);
    }
done:
    free(P), free(S), free(M), free(E), free(M11), free(wk);
    return s;
}
