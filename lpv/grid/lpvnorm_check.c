/* Our check of an lpvnorm answer at one point, in the original coordinates, with the
 * certificates' scale-free eigenvalue test (cert_impl.h): P(rho) > 0 and the LMI at every
 * rate combination. */
#include "cert_impl.h"
#include "lpvnorm_impl.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

double mlpv__lpvn_check_point(const mlpv__lpvn_basis *b, mlpv_lpvnorm_kind kind, const mlpv_mat *P,
                              double gamma, const double *A, const double *B, const double *C,
                              const double *D, const double *val, const double *coef, int ncombo,
                              int *fail)
{
    const mlpv_lpvsys *s = b->s;
    int n = s->nx, l2 = kind == MLPV_LPVNORM_L2, nu = l2 ? s->nu : 0, ny = l2 ? s->ny : 0;
    int N = n + nu + ny, nb = b->nb;
    size_t nn = (size_t)n * n, NN = (size_t)N * N;
    double *Pm = calloc(nn, sizeof *Pm), *S = malloc(nn * sizeof *S);
    double *M = malloc(NN * sizeof *M), *E = malloc(NN * sizeof *E);
    double *wk = malloc((3 * NN + N) * sizeof *wk);
    double worst = INFINITY;
    if (!Pm || !S || !M || !E || !wk) {
        *fail = 1;
        goto done;
    }
    if (l2 && !(gamma > 0 && isfinite(gamma))) goto done;
    for (int f = 0; f < nb; f++)
        if (val[f] != 0)
            for (size_t e = 0; e < nn; e++) Pm[e] += val[f] * P[f].data[e % n + (e / n) * P[f].ld];
    worst = mlpv__cert_definite_value(n, Pm, NULL, -1, wk, fail);
    mlpv_mat Am = {n, n, n, (double *)A};
    double c = 4.0 * (n + 2) * DBL_EPSILON;
    for (int q = 0; q < ncombo && !*fail; q++) {
        const double *cf = coef + (size_t)q * nb;
        memset(S, 0, nn * sizeof *S);
        for (int f = 0; f < nb; f++)
            if (cf[f] != 0)
                for (size_t e = 0; e < nn; e++) S[e] += cf[f] * P[f].data[e % n + (e / n) * P[f].ld];
        memset(M, 0, NN * sizeof *M), memset(E, 0, NN * sizeof *E);
        mlpv__cert_lyap_term(n, &Am, Pm, S, 1.0, M, E, N);
        if (l2) { /* [M11, PB, C'; B'P, -g I, D'; C, D, -g I] */
            for (int j = 0; j < nu; j++)
                for (int i = 0; i < n; i++) {
                    double m = 0, e = 0;
                    for (int l = 0; l < n; l++) {
                        double t = Pm[i + (size_t)l * n] * B[l + (size_t)j * n];
                        m += t, e += fabs(t);
                    }
                    M[i + (size_t)(n + j) * N] = M[(n + j) + (size_t)i * N] = m;
                    E[i + (size_t)(n + j) * N] = E[(n + j) + (size_t)i * N] = c * e;
                }
            for (int i = 0; i < ny; i++) {
                for (int l = 0; l < n; l++)
                    M[(n + nu + i) + (size_t)l * N] = M[l + (size_t)(n + nu + i) * N] =
                        C[i + (size_t)l * ny];
                for (int j = 0; j < nu; j++)
                    M[(n + nu + i) + (size_t)(n + j) * N] = M[(n + j) + (size_t)(n + nu + i) * N] =
                        D[i + (size_t)j * ny];
            }
            for (int i = n; i < N; i++) M[i + (size_t)i * N] = -gamma;
        }
        double v = mlpv__cert_definite_value(N, M, E, 1, wk, fail);
        if (v > worst) worst = v;
    }
done:
    free(Pm), free(S), free(M), free(E), free(wk);
    return *fail ? INFINITY : worst;
}
