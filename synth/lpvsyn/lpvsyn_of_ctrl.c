/* Output-feedback LPV synthesis: the controller at one grid point from the SDP's variables, and
 * our check of the closed loop it makes (mlpv/lpvsyn.h states the formulas). */
#include "lpvsyn_of_impl.h"

#include "cert_impl.h"
#include "lapack.h"
#include "lapack_models.h"
#include "mlpv/matrix.h"

#include <float.h>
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

double mlpv__of_check(const mlpv__of_plant *p, const double *X, const double *Y, const double *Xd,
                      const double *Yd, const double *AK, const double *BK, const double *CK,
                      const double *DK, double gamma, double *coupling, double *absc, int *fail)
{
    int n = p->n, nw = p->nw, nu = p->nu, nz = p->nz, ny = p->ny, ld = p->ldc;
    int n2 = 2 * n, N = n2 + nw + nz;
    size_t NN = (size_t)N * N, mm2 = (size_t)n2 * n2;
    double *M = calloc(NN, sizeof *M), *E = calloc(NN, sizeof *E), *wk = malloc((3 * NN + N) * sizeof *wk);
    double *Acl = calloc(mm2, sizeof *Acl), *Bcl = calloc((size_t)n2 * nw, sizeof *Bcl);
    double *Ccl = calloc((size_t)nz * n2, sizeof *Ccl), *Dcl = calloc((size_t)nz * nw + 1, sizeof *Dcl);
    double *P1 = calloc(mm2, sizeof *P1), *P2 = calloc(mm2, sizeof *P2);
    double *T = calloc((size_t)N * n2, sizeof *T), *TE = calloc((size_t)N * n2, sizeof *TE), *t = calloc((size_t)n * n + (size_t)nu * (n + nw) + 1, sizeof *t);
    size_t ts = (size_t)n * n + (size_t)nu * (n + nw) + 1;
    double *re = malloc((size_t)n2 * sizeof *re), *im = malloc((size_t)n2 * sizeof *im), worst = INFINITY;
    *coupling = *absc = INFINITY;
    if (!M || !E || !wk || !Acl || !Bcl || !Ccl || !Dcl || !P1 || !P2 || !T || !TE || !t || !re || !im) {
        *fail = 1;
        goto done;
    }
    /* the closed loop */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            MLPV__EL(Acl, i, j, n2) = MLPV__EL(p->A, i, j, n);
            MLPV__EL(Acl, n + i, n + j, n2) = MLPV__EL(AK, i, j, n);
        }
    double *DC = t; /* D_K C2 (nu x n), then D_K D21 (nu x nw) */
    memset(DC, 0, ts * sizeof *DC);
    mm(nu, ny, n, DK, nu, 0, p->C2, ld, DC, nu, 1.0, NULL);
    mm(n, nu, n, p->B2, n, 0, DC, nu, Acl, n2, 1.0, NULL);
    mm(n, nu, n, p->B2, n, 0, CK, nu, Acl + (size_t)n * n2, n2, 1.0, NULL);
    mm(n, ny, n, BK, n, 0, p->C2, ld, Acl + n, n2, 1.0, NULL);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < nz; i++) MLPV__EL(Ccl, i, j, nz) = MLPV__EL(p->C1, i, j, ld);
    mm(nz, nu, n, p->D12, ld, 0, DC, nu, Ccl, nz, 1.0, NULL);
    mm(nz, nu, n, p->D12, ld, 0, CK, nu, Ccl + (size_t)n * nz, nz, 1.0, NULL);
    memset(DC, 0, ts * sizeof *DC);
    mm(nu, ny, nw, DK, nu, 0, p->D21, ld, DC, nu, 1.0, NULL);
    for (int j = 0; j < nw; j++) {
        for (int i = 0; i < n; i++) MLPV__EL(Bcl, i, j, n2) = MLPV__EL(p->B1, i, j, n);
        for (int i = 0; i < nz; i++) MLPV__EL(Dcl, i, j, nz) = MLPV__EL(p->D11, i, j, ld);
    }
    mm(n, nu, nw, p->B2, n, 0, DC, nu, Bcl, n2, 1.0, NULL);
    mm(n, ny, nw, BK, n, 0, p->D21, ld, Bcl + n, n2, 1.0, NULL);
    mm(nz, nu, nw, p->D12, ld, 0, DC, nu, Dcl, nz, 1.0, NULL);
    /* Pi1 = [X I; M' 0], M' = N^-1 (I - Y X); Pi2 = [I Y; 0 N'] */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            MLPV__EL(P1, i, j, n2) = MLPV__EL(X, i, j, n);
            MLPV__EL(P1, n + i, j, n2) = i == j;
            MLPV__EL(P2, i, n + j, n2) = MLPV__EL(Y, i, j, n);
        }
    for (int i = 0; i < n; i++) MLPV__EL(P1, i, n + i, n2) = 1, MLPV__EL(P2, i, i, n2) = 1;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            MLPV__EL(P2, n + i, n + j, n2) = p->N ? MLPV__EL(p->N, j, i, n) : i == j;
            if (p->Mt) MLPV__EL(P1, n + i, j, n2) = MLPV__EL(p->Mt, i, j, n);
        }
    if (!p->Mt) mm(n, n, n, Y, n, 0, X, n, P1 + n, n2, -1.0, NULL);
    /* Q = Pi2' Acl Pi1 into M's top-left block as Q + Q'. Formed in long double: with
     * cond(P) ~ 1e10 (Grid_Synthesis) its terms cancel by 1e14, and the rounding bound of that
     * cancellation, not the LMI, decided our check in double. The bound below is the same
     * expression in the precision used (LDBL_EPSILON; DBL_EPSILON where long double is
     * double), plus the final rounding of Q + Q' to double. */
    mm(n2, n2, n2, Acl, n2, 0, P1, n2, T, n2, 1.0, TE);
    long double *Tl = calloc(mm2, sizeof *Tl), *Ql = calloc(mm2, sizeof *Ql);
    double *QE = calloc(mm2, sizeof *QE), *aP2 = malloc(mm2 * sizeof *aP2);
    if (!Tl || !Ql || !QE || !aP2) {
        free(Tl), free(Ql), free(QE), free(aP2);
        *fail = 1;
        goto done;
    }
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n2; i++) {
            long double v = 0;
            for (int l = 0; l < n2; l++) v += (long double)MLPV__EL(Acl, i, l, n2) * MLPV__EL(P1, l, j, n2);
            Tl[i + (size_t)j * n2] = v;
        }
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n2; i++) {
            long double v = 0;
            for (int l = 0; l < n2; l++) v += (long double)MLPV__EL(P2, l, i, n2) * Tl[l + (size_t)j * n2];
            Ql[i + (size_t)j * n2] = v;
        }
    for (size_t i = 0; i < mm2; i++) aP2[i] = fabs(P2[i]);
    mm(n2, n2, n2, aP2, n2, 1, TE, n2, QE, n2, 1.0, NULL);
    double c = 4.0 * (2 * n2 + 4) * DBL_EPSILON, cl = 4.0 * (2 * n2 + 4) * (double)LDBL_EPSILON;
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n2; i++) {
            double q = (double)(Ql[i + (size_t)j * n2] + Ql[j + (size_t)i * n2]);
            M[i + (size_t)j * N] = q;
            E[i + (size_t)j * N] = cl * (MLPV__EL(QE, i, j, n2) + MLPV__EL(QE, j, i, n2)) * (1 + DBL_EPSILON) +
                                   DBL_EPSILON * fabs(q);
        }
    free(Tl), free(Ql), free(QE), free(aP2);
    /* + Pi1' P' Pi1 = [-X', X Y'; Y' X, Y'] */
    double *YX = t;
    memset(YX, 0, ts * sizeof *YX);
    mm(n, n, n, Yd, n, 0, X, n, YX, n, 1.0, NULL);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            M[i + (size_t)j * N] -= MLPV__EL(Xd, i, j, n);
            M[(n + i) + (size_t)(n + j) * N] += MLPV__EL(Yd, i, j, n);
            M[(n + i) + (size_t)j * N] += MLPV__EL(YX, i, j, n);
            M[j + (size_t)(n + i) * N] += MLPV__EL(YX, i, j, n);
        }
    /* rows w: Bcl' Pi2; rows z: Ccl Pi1 and Dcl; -gamma on their diagonal */
    memset(T, 0, (size_t)N * n2 * sizeof *T), memset(TE, 0, (size_t)N * n2 * sizeof *TE);
    mm(nw, n2, n2, Bcl, n2, 1, P2, n2, T, nw, 1.0, TE);
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < nw; i++) {
            M[(n2 + i) + (size_t)j * N] = M[j + (size_t)(n2 + i) * N] = MLPV__EL(T, i, j, nw);
            E[(n2 + i) + (size_t)j * N] = E[j + (size_t)(n2 + i) * N] = c * MLPV__EL(TE, i, j, nw);
        }
    memset(T, 0, (size_t)N * n2 * sizeof *T), memset(TE, 0, (size_t)N * n2 * sizeof *TE);
    mm(nz, n2, n2, Ccl, nz, 0, P1, n2, T, nz, 1.0, TE);
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < nz; i++) {
            M[(n2 + nw + i) + (size_t)j * N] = M[j + (size_t)(n2 + nw + i) * N] = MLPV__EL(T, i, j, nz);
            E[(n2 + nw + i) + (size_t)j * N] = E[j + (size_t)(n2 + nw + i) * N] = c * MLPV__EL(TE, i, j, nz);
        }
    for (int j = 0; j < nw; j++)
        for (int i = 0; i < nz; i++)
            M[(n2 + nw + i) + (size_t)(n2 + j) * N] = M[(n2 + j) + (size_t)(n2 + nw + i) * N] = MLPV__EL(Dcl, i, j, nz);
    for (int i = n2; i < N; i++) M[i + (size_t)i * N] = -gamma;
    worst = mlpv__cert_definite_value(N, M, E, 1, wk, fail);
    /* [X I; I Y] > 0 */
    memset(M, 0, mm2 * sizeof *M);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            M[i + (size_t)j * n2] = MLPV__EL(X, i, j, n);
            M[(n + i) + (size_t)(n + j) * n2] = MLPV__EL(Y, i, j, n);
        }
    for (int i = 0; i < n; i++) M[(n + i) + (size_t)i * n2] = M[i + (size_t)(n + i) * n2] = 1;
    *coupling = mlpv__cert_definite_value(n2, M, NULL, -1, wk, fail);
    mlpv_mat Am = {n2, n2, n2, Acl};
    if (mlpv_mat_eig(&Am, re, im, NULL)) *fail = 1;
    else {
        *absc = -INFINITY;
        for (int i = 0; i < n2; i++) *absc = fmax(*absc, re[i]);
    }
done:
    free(M), free(E), free(wk), free(Acl), free(Bcl), free(Ccl), free(Dcl), free(P1), free(P2);
    free(T), free(TE), free(t), free(re), free(im);
    return *fail ? INFINITY : worst;
}
