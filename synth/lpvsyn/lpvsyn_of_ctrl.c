/* Output-feedback LPV synthesis: the controller at one grid point from the SDP's variables
 * (mlpv/lpvsyn.h states the formulas); our check of the closed loop it makes is
 * lpvsyn_of_check.c. */
#include "lpvsyn_of_impl.h"

#include "lapack.h"
#include "mlpv/matrix.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* C (m x n, ld ldc) += alpha op(A) B, op(A) m x k (ta: A stored k x m); |alpha||op(A)||B| into
 * E when given (the rounding bound's scale). */
static void mm(int m, int k, int n, const double *A, int lda, int ta, const double *B, int ldb,
               double *C, int ldc, double alpha, double *E)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            double v = 0, a = 0;
            for (int l = 0; l < k; l++) {
                double x = (ta ? MLPV__EL(A, l, i, lda) : MLPV__EL(A, i, l, lda)) * MLPV__EL(B, l, j, ldb);
                v += x, a += fabs(x);
            }
            MLPV__EL(C, i, j, ldc) += alpha * v;
            if (E) MLPV__EL(E, i, j, ldc) += fabs(alpha) * a;
        }
}

/* R (m x n) := R M'^-1 with LU of M'^T = lu (ipiv): solve M'^T W = R^T. */
static int rdiv(int m, int n, const double *lu, const int *ipiv, double *R, double *w)
{
    int info = 0;
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++) w[j + (size_t)i * n] = MLPV__EL(R, i, j, m);
    if (m > 0) dgetrs_("N", &n, &m, lu, &n, ipiv, w, &n, &info);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++) MLPV__EL(R, i, j, m) = w[j + (size_t)i * n];
    return info;
}

int mlpv__of_lsolve(int n, int m, const double *N, double *B)
{
    double *lu = malloc((size_t)n * n * sizeof *lu);
    int *ipiv = malloc((size_t)n * sizeof *ipiv), info = -1;
    if (lu && ipiv) {
        memcpy(lu, N, (size_t)n * n * sizeof *lu);
        dgetrf_(&n, &n, lu, &n, ipiv, &info);
        if (!info && m > 0) dgetrs_("N", &n, &m, lu, &n, ipiv, B, &n, &info);
    }
    free(lu), free(ipiv);
    return info;
}

int mlpv__of_controller(const mlpv__of_plant *p, const double *X, const double *Y, const double *Ah,
                        const double *Bh, const double *Ch, const double *Dh, double *AK,
                        double *BK, double *CK, double *DK, double *Z, double *condm)
{
    int n = p->n, nu = p->nu, ny = p->ny, ld = p->ldc, info = -1;
    size_t nn = (size_t)n * n;
    int mx = n > ny ? n : ny, lw = 16 * n + 64;
    double *lu = calloc(nn, sizeof *lu), *sv = malloc(nn * sizeof *sv), *s = malloc((size_t)n * sizeof *s);
    double *w = malloc(((size_t)mx * n + 1) * sizeof *w), *work = malloc((size_t)lw * sizeof *work);
    double *T = calloc(nn, sizeof *T), *T2 = calloc(((size_t)n * mx + 1), sizeof *T2);
    int *ipiv = malloc((size_t)n * sizeof *ipiv);
    if (!lu || !sv || !s || !w || !work || !T || !T2 || !ipiv) goto done;
    if (p->Mt) /* M'^T */
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) lu[i + (size_t)j * n] = MLPV__EL(p->Mt, j, i, n);
    else {
        for (int i = 0; i < n; i++) lu[i + (size_t)i * n] = 1;
        mm(n, n, n, X, n, 0, Y, n, lu, n, -1.0, NULL); /* M'^T = I - X Y */
    }
    memcpy(sv, lu, nn * sizeof *sv);
    double dummy = 0;
    int one = 1;
    dgesvd_("N", "N", &n, &n, sv, &n, s, &dummy, &one, &dummy, &one, work, &lw, &info);
    *condm = info == 0 && s[n - 1] > 0 ? s[0] / s[n - 1] : INFINITY;
    dgetrf_(&n, &n, lu, &n, ipiv, &info);
    if (info) goto done;
    memcpy(DK, Dh, (size_t)nu * ny * sizeof *DK);
    memcpy(BK, Bh, (size_t)n * ny * sizeof *BK); /* N B_K = Bh - Y B2 D_K */
    memset(T2, 0, (size_t)n * mx * sizeof *T2);
    mm(n, nu, ny, p->B2, n, 0, DK, nu, T2, n, 1.0, NULL);
    mm(n, n, ny, Y, n, 0, T2, n, BK, n, -1.0, NULL);
    memcpy(CK, Ch, (size_t)nu * n * sizeof *CK); /* C_K = (Ch - D_K C2 X) / M' */
    memset(T2, 0, (size_t)n * mx * sizeof *T2);
    mm(ny, n, n, p->C2, ld, 0, X, n, T2, ny, 1.0, NULL); /* C2 X (ny x n) */
    mm(nu, ny, n, DK, nu, 0, T2, ny, CK, nu, -1.0, NULL);
    if ((info = rdiv(nu, n, lu, ipiv, CK, w))) goto done;
    /* A_K0 = N^-1 (Ah - Y A X - N B_K C2 X - Y B2 Ch) / M' (BK holds N B_K until the solve) */
    memcpy(AK, Ah, nn * sizeof *AK);
    memset(T, 0, nn * sizeof *T);
    mm(n, n, n, p->A, n, 0, X, n, T, n, 1.0, NULL);
    mm(n, n, n, Y, n, 0, T, n, AK, n, -1.0, NULL);
    mm(n, ny, n, BK, n, 0, T2, ny, AK, n, -1.0, NULL);
    memset(T, 0, nn * sizeof *T);
    mm(n, nu, n, p->B2, n, 0, Ch, nu, T, n, 1.0, NULL);
    mm(n, n, n, Y, n, 0, T, n, AK, n, -1.0, NULL);
    if (p->N && ((info = mlpv__of_lsolve(n, n, p->N, AK)) || (info = mlpv__of_lsolve(n, ny, p->N, BK)))) goto done;
    if ((info = rdiv(n, n, lu, ipiv, AK, w))) goto done;
    memcpy(Z, X, nn * sizeof *Z);
    info = rdiv(n, n, lu, ipiv, Z, w);
done:
    free(lu), free(sv), free(s), free(w), free(work), free(T), free(T2), free(ipiv);
    return info;
}
