/* M' = N^-1 (I - Y X) for our check (lpvsyn_of_impl.h, mlpv__of_exact_m), close enough that
 * the congruence Pi1 = [X I; M' 0] it builds is the exact one to within a long double's
 * rounding: an error dM' in M' enters the check multiplied by the closed loop and Pi2, and
 * the identities the check relies on hold for the exact M' only.
 *
 * Why double-double: the residual R = N W - (I - Y X) of any W bounds the distance,
 * |W - M'| = |N^-1 R| <= ||N^-1||_inf max_i |R_ij| (column j), and ||N^-1|| is cond(N)/||N||
 * (6e6 on Grid_Synthesis): a W stored in double (or long double) has a residual of its own
 * rounding, u ||N|| ||W||, so its bound is cond(N) u relative, 1e-9 (3e-13), which the check
 * then multiplies by |Pi2'||Acl| (measured: check +7.35 instead of -1.5e-7). Here W is a
 * pair hi + lo of doubles refined by iterative refinement (the residual in double-double:
 * products split exactly by fma, sums by TwoSum), so R is at the level of u^2 and the only
 * sizeable error left is rounding hi + lo to long double, which is not amplified.
 *
 * Bounds (round to nearest, no underflow or overflow): a sum of m exactly split terms x
 * accumulated by TwoSum into s + c (Ogita, Rump and Oishi 2005, Sum2 before its last
 * rounding) is within g_m^2 sum |x| of the exact sum, g_m = m u/(1 - m u), u = 2^-53; and
 * ||N^-1||_inf <= ||V||_inf / (1 - ||I - V N||_inf) for any V (V = N^-1 by LU in double),
 * with I - V N in double-double and its bound. */
#include "lpvsyn_of_impl.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define U (DBL_EPSILON / 2)
#define SLACK (1 + 1e-10) /* the bounds' own arithmetic in double */

/* s + c: a compensated sum of exactly split terms, with sum |x| and their count. */
typedef struct {
    double s, c, abs;
    int m;
} acc;

static void acc_add(acc *a, double x)
{
    double s = a->s + x, z = s - a->s;
    a->c += (a->s - (s - z)) + (x - z); /* TwoSum's error term */
    a->s = s, a->abs += fabs(x), a->m++;
}

static void acc_prod(acc *a, double x, double y)
{
    double p = x * y;
    acc_add(a, p), acc_add(a, fma(x, y, -p)); /* x y = p + fma(x, y, -p) exactly */
}

/* |(s + c) - exact| <= g_m^2 sum |x| */
static double acc_bound(const acc *a)
{
    double g = a->m * U / (1 - a->m * U);
    return g * g * a->abs * SLACK;
}

/* R = N (hi + lo) - (I - Y X) (entry i, j) in double-double; N NULL: I. */
static acc residual(int n, const double *X, const double *Y, const double *N, const double *hi, const double *lo,
                    int i, int j)
{
    acc a = {0, 0, 0, 0};
    if (i == j) acc_add(&a, -1);
    for (int l = 0; l < n; l++) {
        acc_prod(&a, Y[i + (size_t)l * n], X[l + (size_t)j * n]);
        double nil = N ? N[i + (size_t)l * n] : i == l;
        if (nil != 0) acc_prod(&a, nil, hi[l + (size_t)j * n]), acc_prod(&a, nil, lo[l + (size_t)j * n]);
    }
    return a;
}

/* An upper bound of ||N^-1||_inf, or +INFINITY. */
static double inv_norm(int n, const double *N, double *V)
{
    memset(V, 0, (size_t)n * n * sizeof *V);
    for (int i = 0; i < n; i++) V[i + (size_t)i * n] = 1;
    if (mlpv__of_lsolve(n, n, N, V)) return INFINITY;
    double alpha = 0, vn = 0;
    for (int i = 0; i < n; i++) {
        double rg = 0, rv = 0;
        for (int j = 0; j < n; j++) { /* (I - V N)_ij */
            acc a = {0, 0, 0, 0};
            if (i == j) acc_add(&a, 1);
            for (int l = 0; l < n; l++) acc_prod(&a, -V[i + (size_t)l * n], N[l + (size_t)j * n]);
            rg += fabs(a.s + a.c) * (1 + 2 * U) + acc_bound(&a);
            rv += fabs(V[i + (size_t)j * n]);
        }
        alpha = fmax(alpha, rg * SLACK), vn = fmax(vn, rv * SLACK);
    }
    return alpha < 0.5 ? vn / (1 - alpha) * SLACK : INFINITY;
}

int mlpv__of_exact_m(int n, const double *X, const double *Y, const double *N, const double *W0, long double *W,
                     double *eb)
{
    size_t nn = (size_t)n * n;
    double *hi = malloc(nn * sizeof *hi), *lo = calloc(nn, sizeof *lo), *D = malloc(nn * sizeof *D);
    int rc = -1;
    if (!hi || !lo || !D) goto done;
    if (W0) memcpy(hi, W0, nn * sizeof *hi);
    else
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double v = i == j;
                for (int l = 0; l < n; l++) v -= Y[i + (size_t)l * n] * X[l + (size_t)j * n];
                hi[i + (size_t)j * n] = v;
            }
    /* each step shrinks the error by about cond(N) u: three reach the u^2 level from a W0
     * that LU gave (cond(N) < 1e5 .. 1e7) */
    for (int it = 0; it < 3; it++) {
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                acc a = residual(n, X, Y, N, hi, lo, i, j);
                D[i + (size_t)j * n] = a.s + a.c;
            }
        if (N && mlpv__of_lsolve(n, n, N, D)) goto done;
        for (size_t e = 0; e < nn; e++) { /* hi + lo -= D, renormalised */
            double s = hi[e] - D[e], z = s - hi[e], t = (hi[e] - (s - z)) + (-D[e] - z) + lo[e];
            hi[e] = s + t, lo[e] = t - (hi[e] - s);
        }
    }
    double ninv = N ? inv_norm(n, N, D) : 1;
    if (!isfinite(ninv)) goto done;
    for (int j = 0; j < n; j++) {
        double rmax = 0;
        for (int i = 0; i < n; i++) {
            acc a = residual(n, X, Y, N, hi, lo, i, j);
            rmax = fmax(rmax, fabs(a.s + a.c) * (1 + 2 * U) + acc_bound(&a));
        }
        for (int i = 0; i < n; i++) {
            size_t e = i + (size_t)j * n;
            W[e] = (long double)hi[e] + (long double)lo[e];
            /* rounding hi + lo to long double, then the distance of hi + lo from M' */
            eb[e] = (1.001 * ((double)LDBL_EPSILON / 2) * fabs((double)W[e]) + ninv * rmax) * SLACK;
        }
    }
    rc = 0;
done:
    free(hi), free(lo), free(D);
    return rc;
}
