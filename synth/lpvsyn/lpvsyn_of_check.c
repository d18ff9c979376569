/* Our check of an output-feedback certificate at one grid point and rate vertex
 * (lpvsyn_of_impl.h, docs/synthesis.md "The check that certifies"): it judges the computed
 * controller alone, whatever the SDP said.
 *
 * The Lyapunov matrix is the exact completion of the stored X, Y (symmetric) and N,
 *     P = [Y N; N' N'(Y - X^-1)^-1 N],  P^-1 = [X M; M' .],  M' = N^-1 (I - Y X)
 * (real numbers: symmetric by construction, never formed), with P' = dP/dt from X', Y'
 * (N is constant). With Pi1 = [X I; M' 0] the identities P Pi1 = Pi2 = [I Y; 0 N'],
 * Pi1'P Pi1 = [X I; I Y] and Pi1'P'Pi1 = [-X', X Y'; Y' X, Y'] hold exactly, so the
 * congruence diag(Pi1, I, I) of the closed loop's bounded-real LMI is
 *     [Pi2'Acl Pi1 + (.)' + Pi1'P'Pi1   Pi2'Bcl   Pi1'Ccl']
 *     [Bcl'Pi2                          -g I      Dcl'    ]  < 0
 *     [Ccl Pi1                          Dcl       -g I    ]
 * and it is < 0 exactly when the LMI is (a congruence that leaves the matrix negative
 * definite is nonsingular); [X I; I Y] > 0 is P > 0 (it makes I - Y X, so Pi1, nonsingular).
 * Every quantity is carried with an elementwise bound on its distance from the exact one:
 *  - the closed loop Acl, Bcl, Ccl, Dcl from the plant and A_K .. D_K (exact data), the
 *    products Pi2'Acl Pi1 etc. in long double: |fl(sum a b) - sum a b| <= g_k sum |a||b|,
 *    g_k = k u/(1 - k u) (u = LDBL_EPSILON/2), plus the propagated bounds of the factors and
 *    the rounding of each addition and of the final conversion to double;
 *  - M' itself, which no floating-point matrix is exactly: refined here from the caller's
 *    to double-double accuracy with a bound on its distance from N^-1 (I - Y X)
 *    (lpvsyn_of_mexact.c), so that what is left is its rounding to long double.
 * The matrix M (double) and its bound E go to the scale-free test (value below). The bounds'
 * own arithmetic in double is covered by a factor 1 + 1e-10 (each is a sum of at most a few
 * thousand non-negative terms: relative error below 1e-12). */
#include "lpvsyn_of_impl.h"

#include "lapack.h"
#include "mlpv/matrix.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define UL ((double)LDBL_EPSILON / 2) /* unit roundoff of long double */
#define BOUND_SLACK (1 + 1e-10)

/* A matrix in long double with an elementwise bound e on |v - exact| (column-major, ld r). */
typedef struct {
    int r, c;
    long double *v;
    double *e;
} bmat;

static int bm_new(bmat *m, int r, int c)
{
    size_t n = (size_t)r * c + 1;
    m->r = r, m->c = c, m->v = calloc(n, sizeof *m->v), m->e = calloc(n, sizeof *m->e);
    return m->v && m->e;
}

static void bm_free(bmat *m)
{
    free(m->v), free(m->e);
    m->v = NULL, m->e = NULL;
}

#define BV(m, i, j) ((m)->v[(i) + (size_t)(j) * (m)->r])
#define BE(m, i, j) ((m)->e[(i) + (size_t)(j) * (m)->r])

/* Exact data (double, leading dimension ld) into the block of m at (i0, j0); t: transposed. */
static void bm_put(bmat *m, int i0, int j0, const double *a, int rows, int cols, int ld, int t)
{
    for (int j = 0; j < cols; j++)
        for (int i = 0; i < rows; i++) BV(m, i0 + i, j0 + j) = t ? a[j + (size_t)i * ld] : a[i + (size_t)j * ld];
}

/* The block (rows x cols at (i0, j0)) of C += s op(A) op(B), s = +1 or -1, op(A) rows x k
 * (ta: A's block transposed), each factor a block of a bmat at its offset. The bound grows by
 * sum (|a| e_b + e_a |b| + e_a e_b) + g_k sum |a||b| + u |result| (the addition). */
typedef struct {
    const bmat *m;
    int i0, j0, t;
} view;

static long double vv(const view *x, int i, int j, double *e)
{
    int a = x->t ? j : i, b = x->t ? i : j;
    *e = BE(x->m, x->i0 + a, x->j0 + b);
    return BV(x->m, x->i0 + a, x->j0 + b);
}

static void bm_mul(bmat *C, int i0, int j0, int rows, int k, int cols, view A, view B, int s)
{
    double gk = k * UL / (1 - k * UL);
    for (int j = 0; j < cols; j++)
        for (int i = 0; i < rows; i++) {
            long double sum = 0;
            double abs = 0, prop = 0;
            for (int l = 0; l < k; l++) {
                double ea, eb;
                long double a = vv(&A, i, l, &ea), b = vv(&B, l, j, &eb);
                sum += a * b;
                double fa = fabs((double)a), fb = fabs((double)b);
                abs += fa * fb, prop += fa * eb + ea * fb + ea * eb;
            }
            long double *c = &BV(C, i0 + i, j0 + j);
            *c += s < 0 ? -sum : sum;
            /* |a|, |b| and the sums rounded to double: BOUND_SLACK covers them */
            BE(C, i0 + i, j0 + j) += (prop + gk * abs + UL * fabs((double)*c)) * BOUND_SLACK;
        }
}

static view whole(const bmat *m, int t)
{
    view v = {m, 0, 0, t};
    return v;
}

static view part(const bmat *m, int i0, int j0, int t)
{
    view v = {m, i0, j0, t};
    return v;
}

/* The scale-free value of the symmetric n x n M (its upper triangle) with the bound E:
 * S = diag(|M_ii|)^-1/2 (any positive diagonal keeps the inertia), A = sign S M S, then
 *     lambda_max(A) + ||S E S + 2.001 u |A| ||_F + 8 n DBL_EPSILON ||A||_F
 * (Weyl; 2.001 u: the two roundings of each S M S entry; the last term is dsyev's backward
 * error p(n) eps ||A||_2 with p(n) = 8 n, ||A||_2 <= ||A||_F: LAPACK states p(n) only as
 * modestly growing). *bound receives the two last terms. +INFINITY: a diagonal entry of the
 * wrong sign. */
static double definite_value(int n, const double *M, const double *E, int sign, double *bound, int *fail)
{
    double *a = malloc(((size_t)n * n + n + 8 * (size_t)n + 64) * sizeof *a), fe = 0, fa = 0;
    if (!a) {
        *fail = 1;
        return INFINITY;
    }
    double *w = a + (size_t)n * n, *work = w + n, value = INFINITY;
    for (int i = 0; i < n; i++)
        if (!(sign * M[i + (size_t)i * n] < 0) || !isfinite(M[i + (size_t)i * n])) goto done;
    for (int j = 0; j < n; j++) {
        double sj = 1 / sqrt(fabs(M[j + (size_t)j * n]));
        for (int i = 0; i < n; i++) {
            int u = i <= j; /* the upper triangle speaks for both */
            double m = u ? M[i + (size_t)j * n] : M[j + (size_t)i * n];
            double e = E ? (u ? E[i + (size_t)j * n] : E[j + (size_t)i * n]) : 0;
            double si = 1 / sqrt(fabs(M[i + (size_t)i * n]));
            double x = sign * m * si * sj, d = e * si * sj + 2.001 * (DBL_EPSILON / 2) * fabs(x);
            a[i + (size_t)j * n] = x;
            fe += d * d, fa += x * x;
        }
    }
    int lw = 8 * n + 64, info;
    dsyev_("N", "U", &n, a, &n, w, work, &lw, &info);
    if (info) {
        *fail = 1;
        goto done;
    }
    *bound = (sqrt(fe) + 8.0 * n * DBL_EPSILON * sqrt(fa)) * BOUND_SLACK;
    value = w[n - 1] + *bound;
done:
    free(a);
    return value;
}

double mlpv__of_check(const mlpv__of_plant *p, const double *X0, const double *Y0, const double *Xd0,
                      const double *Yd0, const double *AK, const double *BK, const double *CK,
                      const double *DK, double gamma, double *coupling, double *absc, double *bound,
                      int *fail)
{
    int n = p->n, nw = p->nw, nu = p->nu, nz = p->nz, ny = p->ny, ld = p->ldc;
    int n2 = 2 * n, NN = n2 + nw + nz;
    double worst = INFINITY, bd = 0;
    *coupling = *absc = *bound = INFINITY;
    bmat X = {0}, Y = {0}, Xd = {0}, Yd = {0}, Pl = {0}, K = {0}, DC = {0}, DD = {0};
    bmat Acl = {0}, Bcl = {0}, Ccl = {0}, Dcl = {0}, Pi1 = {0}, Pi2 = {0}, T = {0}, Q = {0}, L = {0};
    double *M = calloc((size_t)NN * NN + (size_t)n2 * n2, sizeof *M), *E = calloc((size_t)NN * NN, sizeof *E);
    double *Ad = malloc(((size_t)n2 * n2 + 2 * (size_t)n2) * sizeof *Ad);
    int ok = M && E && Ad && bm_new(&X, n, n) && bm_new(&Y, n, n) && bm_new(&Xd, n, n) && bm_new(&Yd, n, n) &&
             bm_new(&Pl, n + nz + ny, n + nw + nu) && bm_new(&K, nu + n, n + ny) &&
             bm_new(&DC, nu, n) && bm_new(&DD, nu, nw) && bm_new(&Acl, n2, n2) && bm_new(&Bcl, n2, nw) &&
             bm_new(&Ccl, nz, n2) && bm_new(&Dcl, nz, nw) && bm_new(&Pi1, n2, n2) && bm_new(&Pi2, n2, n2) &&
             bm_new(&T, n2, n2) && bm_new(&Q, n2, n2) && bm_new(&L, nw + nz, n2);
    if (!ok) {
        *fail = 1;
        goto done;
    }
    /* X, Y, X', Y' as their upper triangles say (symmetric exactly) */
    const double *src[4] = {X0, Y0, Xd0, Yd0};
    bmat *dst[4] = {&X, &Y, &Xd, &Yd};
    for (int m = 0; m < 4; m++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) BV(dst[m], i, j) = i <= j ? src[m][i + (size_t)j * n] : src[m][j + (size_t)i * n];
    /* the plant [A B1 B2; C1 D11 D12; C2 D21 .] and the controller [D_K C_K; B_K A_K], exact */
    bm_put(&Pl, 0, 0, p->A, n, n, n, 0), bm_put(&Pl, 0, n, p->B1, n, nw, n, 0), bm_put(&Pl, 0, n + nw, p->B2, n, nu, n, 0);
    bm_put(&Pl, n, 0, p->C1, nz, n, ld, 0), bm_put(&Pl, n, n, p->D11, nz, nw, ld, 0);
    bm_put(&Pl, n, n + nw, p->D12, nz, nu, ld, 0);
    bm_put(&Pl, n + nz, 0, p->C2, ny, n, ld, 0), bm_put(&Pl, n + nz, n, p->D21, ny, nw, ld, 0);
    bm_put(&K, 0, 0, DK, nu, ny, nu, 0), bm_put(&K, 0, ny, CK, nu, n, nu, 0);
    bm_put(&K, nu, 0, BK, n, ny, n, 0), bm_put(&K, nu, ny, AK, n, n, n, 0);
    view B2 = part(&Pl, 0, n + nw, 0), D12 = part(&Pl, n, n + nw, 0), C2 = part(&Pl, n + nz, 0, 0);
    view D21 = part(&Pl, n + nz, n, 0), DKv = part(&K, 0, 0, 0), CKv = part(&K, 0, ny, 0), BKv = part(&K, nu, 0, 0);
    /* the closed loop: Acl = [A + B2 D_K C2, B2 C_K; B_K C2, A_K], Bcl = [B1 + B2 D_K D21;
     * B_K D21], Ccl = [C1 + D12 D_K C2, D12 C_K], Dcl = D11 + D12 D_K D21 */
    bm_mul(&DC, 0, 0, nu, ny, n, DKv, C2, 1);
    bm_mul(&DD, 0, 0, nu, ny, nw, DKv, D21, 1);
    bm_put(&Acl, 0, 0, p->A, n, n, n, 0), bm_put(&Acl, n, n, AK, n, n, n, 0);
    bm_mul(&Acl, 0, 0, n, nu, n, B2, whole(&DC, 0), 1);
    bm_mul(&Acl, 0, n, n, nu, n, B2, CKv, 1);
    bm_mul(&Acl, n, 0, n, ny, n, BKv, C2, 1);
    bm_put(&Bcl, 0, 0, p->B1, n, nw, n, 0);
    bm_mul(&Bcl, 0, 0, n, nu, nw, B2, whole(&DD, 0), 1);
    bm_mul(&Bcl, n, 0, n, ny, nw, BKv, D21, 1);
    bm_put(&Ccl, 0, 0, p->C1, nz, n, ld, 0);
    bm_mul(&Ccl, 0, 0, nz, nu, n, D12, whole(&DC, 0), 1);
    bm_mul(&Ccl, 0, n, nz, nu, n, D12, CKv, 1);
    bm_put(&Dcl, 0, 0, p->D11, nz, nw, ld, 0);
    bm_mul(&Dcl, 0, 0, nz, nu, nw, D12, whole(&DD, 0), 1);
    /* Pi1 = [X I; M' 0] with M' = the caller's (or I - Y X) and its distance from
     * N^-1 (I - Y X) bounded through R = N M' - (I - Y X); Pi2 = [I Y; 0 N'] */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            BV(&Pi1, i, j) = BV(&X, i, j), BV(&Pi2, i, n + j) = BV(&Y, i, j);
            BV(&Pi2, n + i, n + j) = p->N ? p->N[j + (size_t)i * n] : i == j;
        }
    for (int i = 0; i < n; i++) BV(&Pi1, i, n + i) = 1, BV(&Pi2, i, i) = 1;
    { /* M' to double-double accuracy (lpvsyn_of_mexact.c): its bound is the rounding to long
       * double; the caller's M' (from LU in double) is off by cond(N) u */
        double *xy = malloc(2 * (size_t)n * n * sizeof *xy), *eb = malloc((size_t)n * n * sizeof *eb);
        long double *W = malloc((size_t)n * n * sizeof *W);
        int bad = !xy || !eb || !W;
        for (size_t e = 0; !bad && e < (size_t)n * n; e++) xy[e] = (double)X.v[e], xy[e + (size_t)n * n] = (double)Y.v[e];
        if (!bad && mlpv__of_exact_m(n, xy, xy + (size_t)n * n, p->N, p->Mt, W, eb)) bad = 2;
        for (int j = 0; !bad && j < n; j++)
            for (int i = 0; i < n; i++) BV(&Pi1, n + i, j) = W[i + (size_t)j * n], BE(&Pi1, n + i, j) = eb[i + (size_t)j * n];
        free(xy), free(eb), free(W);
        if (bad == 1) *fail = 1;
        if (bad) goto done; /* 2: N singular or no bound on M' (not certified) */
    }
    /* top-left: Q + Q' + [-X', X Y'; Y' X, Y'] with Q = Pi2'(Acl Pi1) */
    bm_mul(&T, 0, 0, n2, n2, n2, whole(&Acl, 0), whole(&Pi1, 0), 1);
    bm_mul(&Q, 0, 0, n2, n2, n2, whole(&Pi2, 1), whole(&T, 0), 1);
    bmat YX = {0};
    if (!bm_new(&YX, n, n)) {
        bm_free(&YX); /* one of its two arrays may be there */
        *fail = 1;
        goto done;
    }
    bm_mul(&YX, 0, 0, n, n, n, whole(&Yd, 0), whole(&X, 0), 1);
    /* rows w: Bcl'Pi2; rows z: Ccl Pi1 */
    bm_mul(&L, 0, 0, nw, n2, n2, whole(&Bcl, 1), whole(&Pi2, 0), 1);
    bm_mul(&L, nw, 0, nz, n2, n2, whole(&Ccl, 0), whole(&Pi1, 0), 1);
    for (int j = 0; j < NN; j++)
        for (int i = 0; i <= j; i++) {
            long double v = 0;
            double e = 0;
            if (j < n2) {
                v = BV(&Q, i, j) + BV(&Q, j, i);
                e = BE(&Q, i, j) + BE(&Q, j, i);
                if (i < n && j < n) v -= BV(&Xd, i, j);
                else if (i >= n && j >= n) v += BV(&Yd, i - n, j - n);
                else if (i < n) v += BV(&YX, j - n, i), e += BE(&YX, j - n, i); /* (X Y')_ij = (Y' X)_ji */
                e += 2 * UL * fabs((double)v) * (1 + DBL_EPSILON);  /* the two additions */
            } else if (i < n2) {
                v = BV(&L, j - n2, i), e = BE(&L, j - n2, i);
            } else if (i == j) {
                v = -gamma;
            } else if (i < n2 + nw && j >= n2 + nw) {
                v = BV(&Dcl, j - n2 - nw, i - n2), e = BE(&Dcl, j - n2 - nw, i - n2);
            }
            double d = (double)v;
            e += fabs((double)(v - (long double)d)); /* the conversion to double (exact difference) */
            M[i + (size_t)j * NN] = M[j + (size_t)i * NN] = d;
            E[i + (size_t)j * NN] = E[j + (size_t)i * NN] = e;
        }
    bm_free(&YX);
    worst = definite_value(NN, M, E, 1, &bd, fail);
    *bound = bd;
    /* [X I; I Y] > 0 (P > 0), exact data */
    memset(M, 0, (size_t)n2 * n2 * sizeof *M);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            M[i + (size_t)j * n2] = (double)BV(&X, i, j);
            M[(n + i) + (size_t)(n + j) * n2] = (double)BV(&Y, i, j);
        }
    for (int i = 0; i < n; i++) M[(n + i) + (size_t)i * n2] = M[i + (size_t)(n + i) * n2] = 1;
    *coupling = definite_value(n2, M, NULL, -1, &bd, fail);
    /* the frozen closed loop's abscissa (a diagnostic: at rho' = 0 the LMI implies it < 0) */
    for (size_t e = 0; e < (size_t)n2 * n2; e++) Ad[e] = (double)Acl.v[e];
    mlpv_mat Am = {n2, n2, n2, Ad};
    if (mlpv_mat_eig(&Am, Ad + (size_t)n2 * n2, Ad + (size_t)n2 * n2 + n2, NULL)) *fail = 1;
    else {
        *absc = -INFINITY;
        for (int i = 0; i < n2; i++) *absc = fmax(*absc, Ad[(size_t)n2 * n2 + i]);
    }
done:
    free(M), free(E), free(Ad);
    bmat *all[] = {&X, &Y, &Xd, &Yd, &Pl, &K, &DC, &DD, &Acl, &Bcl, &Ccl, &Dcl, &Pi1, &Pi2, &T, &Q, &L};
    for (size_t i = 0; i < sizeof all / sizeof *all; i++) bm_free(all[i]);
    return *fail ? INFINITY : worst;
}
