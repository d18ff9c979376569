/* Test helper: the H-infinity Riccati test written independently of the library (used by
 * the state- and output-feedback synthesis tests). */
#ifndef MLPV_TEST_HINF_RICCATI_H
#define MLPV_TEST_HINF_RICCATI_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"

static int stable_sel(const double *wr, const double *wi)
{
    (void)wi;
    return *wr < 0;
}

/* 1 if gamma is achievable by state feedback (the Riccati test: the Hamiltonian of
 * A'X + XA + X(B1B1'/g^2 - B2B2')X + C'C = 0 has no imaginary-axis eigenvalue and its stable
 * subspace gives X >= 0) for the n-state plant; X into Xout when given. */
static int riccati_solve(int n, const double *A, const double *B1, int nw, const double *B2, int nu,
                         const double *C, int nc, double g, double *Xout)
{
    int N = 2 * n, sdim, info, lw = 64 * N, ok = 0;
    double *H = calloc((size_t)N * N, sizeof *H), *wr = malloc(N * sizeof *wr);
    double *wi = malloc(N * sizeof *wi), *vs = malloc((size_t)N * N * sizeof *vs);
    double *work = malloc(lw * sizeof *work);
    int *bw = malloc(N * sizeof *bw);
    double scale = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double r = 0, q = 0;
            for (int l = 0; l < nw; l++) r += B1[i + l * n] * B1[j + l * n] / (g * g);
            for (int l = 0; l < nu; l++) r -= B2[i + l * n] * B2[j + l * n];
            for (int l = 0; l < nc; l++) q += C[l + i * nc] * C[l + j * nc];
            H[i + j * N] = A[i + j * n];
            H[i + (n + j) * N] = r;
            H[(n + i) + j * N] = -q;
            H[(n + i) + (n + j) * N] = -A[j + i * n];
        }
    for (int e = 0; e < N * N; e++) scale = fmax(scale, fabs(H[e]));
    dgees_("V", "S", stable_sel, &N, H, &N, &sdim, wr, wi, vs, &N, work, &lw, bw, &info);
    if (info || sdim != n) goto done;
    for (int i = 0; i < N; i++)
        if (fabs(wr[i]) < 1e-9 * scale) goto done; /* on the imaginary axis */
    /* X = V2 V1^-1 from the stable subspace [V1; V2]: solve V1' X' = V2' */
    double *V1 = malloc((size_t)n * n * sizeof *V1), *X = malloc((size_t)n * n * sizeof *X);
    int *piv = malloc(n * sizeof *piv);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            V1[j + i * n] = vs[i + j * N];     /* V1' */
            X[j + i * n] = vs[(n + i) + j * N]; /* V2' */
        }
    dgesv_(&n, &n, V1, &n, piv, X, &n, &info);
    if (!info) { /* X' solved: X >= 0 (symmetric up to rounding) */
        double *w = malloc(n * sizeof *w);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < j; i++) X[i + j * n] = X[j + i * n] = 0.5 * (X[i + j * n] + X[j + i * n]);
        dsyev_("N", "U", &n, X, &n, w, work, &lw, &info);
        if (Xout) memcpy(Xout, X, (size_t)n * n * sizeof *X);
        ok = !info && w[0] >= -1e-9 * fabs(w[n - 1]);
        free(w);
    }
    free(V1), free(X), free(piv);
done:
    free(H), free(wr), free(wi), free(vs), free(work), free(bw);
    return ok;
}

#endif
