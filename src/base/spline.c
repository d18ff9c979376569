/* Not-a-knot cubic splines (spline.h): O(h^4) for the values and O(h^3) for the slopes
 * whatever the end conditions (a natural spline would force y'' = 0 at the ends, wrong for
 * a clamped end of a mode shape). */
#include "spline.h"

#include "lapack.h"

#include <stdlib.h>

/* All N columns at once (de Boor; the tridiagonal form of MATLAB's spline.m): one dgtsv. */
int mlpv__spline_slopes(int n, int N, const double *x, const double *y, double *s)
{
    double *dl = malloc(sizeof(double) * (size_t)(n - 1)), *d = malloc(sizeof(double) * (size_t)n);
    double *du = malloc(sizeof(double) * (size_t)(n - 1));
    int info = -100;
    if (!dl || !d || !du) goto done;
    double x31 = x[2] - x[0], xn = x[n - 1] - x[n - 3];
    d[0] = x[2] - x[1], du[0] = x31;
    for (int i = 1; i < n - 1; i++)
        dl[i - 1] = x[i + 1] - x[i], d[i] = 2 * (x[i + 1] - x[i - 1]), du[i] = x[i] - x[i - 1];
    dl[n - 2] = xn, d[n - 1] = x[n - 2] - x[n - 3];
    for (int m = 0; m < N; m++) {
        const double *ym = &y[(size_t)m * n];
        double *b = &s[(size_t)m * n];
#define DX(i) (x[(i) + 1] - x[(i)])
#define DD(i) ((ym[(i) + 1] - ym[(i)]) / DX(i))
        b[0] = ((DX(0) + 2 * x31) * DX(1) * DD(0) + DX(0) * DX(0) * DD(1)) / x31;
        for (int i = 1; i < n - 1; i++)
            b[i] = 3 * (DX(i) * DD(i - 1) + DX(i - 1) * DD(i));
        b[n - 1] =
            (DX(n - 2) * DX(n - 2) * DD(n - 3) + (2 * xn + DX(n - 2)) * DX(n - 3) * DD(n - 2)) / xn;
#undef DX
#undef DD
    }
    dgtsv_(&n, &N, dl, d, du, s, &n, &info);
done:
    free(dl);
    free(d);
    free(du);
    return info;
}

mlpv_spline_at mlpv__spline_locate(int n, const double *x, double xq)
{
    mlpv_spline_at a;
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (xq >= x[mid])
            lo = mid;
        else
            hi = mid;
    }
    double h = x[lo + 1] - x[lo], u = (xq - x[lo]) / h, u2 = u * u, u3 = u2 * u;
    a.lo = lo, a.h = h;
    a.h00 = 2 * u3 - 3 * u2 + 1, a.h10 = u3 - 2 * u2 + u, a.h01 = -2 * u3 + 3 * u2, a.h11 = u3 - u2;
    a.d00 = 6 * u2 - 6 * u, a.d10 = 3 * u2 - 4 * u + 1, a.d11 = 3 * u2 - 2 * u;
    return a;
}
