/* Eigenvalue tracking by minimum-cost assignment (Hungarian algorithm) and spectral summaries. */
#include "mlpv/eigtrack.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Square assignment minimising sum cost[i][col[i]] (n x n row-major), by shortest augmenting
 * paths with potentials (Kuhn-Munkres, O(n^3)). Works 1-based inside; col[] is 0-based. */
static int hungarian(int n, const double *cost, int *col)
{
    size_t m = (size_t)n + 1;
    double *u = calloc(m, sizeof *u), *v = calloc(m, sizeof *v), *minv = malloc(m * sizeof *minv);
    int *p = calloc(m, sizeof *p), *way = calloc(m, sizeof *way);
    char *used = malloc(m);
    int ok = u && v && minv && p && way && used;
    for (int i = 1; ok && i <= n; i++) {
        int j0 = 0;
        p[0] = i;
        for (size_t j = 0; j < m; j++)
            minv[j] = INFINITY;
        memset(used, 0, m);
        do { /* grow the alternating tree from row i until a free column is reached */
            used[j0] = 1;
            int i0 = p[j0], j1 = 0;
            double delta = INFINITY;
            for (int j = 1; j <= n; j++) {
                if (used[j]) continue;
                double cur = cost[(size_t)(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
                if (cur < minv[j]) minv[j] = cur, way[j] = j0;
                if (minv[j] < delta) delta = minv[j], j1 = j;
            }
            for (int j = 0; j <= n; j++) {
                if (used[j])
                    u[p[j]] += delta, v[j] -= delta;
                else
                    minv[j] -= delta;
            }
            j0 = j1;
        } while (p[j0] != 0);
        do { /* flip the augmenting path */
            int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0);
    }
    if (ok)
        for (int j = 1; j <= n; j++)
            col[p[j] - 1] = j - 1;
    free(u);
    free(v);
    free(minv);
    free(p);
    free(way);
    free(used);
    return ok;
}

static int finite_all(int n, const double *x)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

mlpv_status mlpv_eig_track(int n, const double *prev_re, const double *prev_im,
                           const double *prev2_re, const double *prev2_im, double *re, double *im,
                           mlpv_error *err)
{
    if (n < 0) return MLPV_FAIL(err, MLPV_EINVAL, "negative count %d", n);
    if (!prev_re || !prev_im || !re || !im) return MLPV_FAIL(err, MLPV_EINVAL, "array is NULL");
    if (!prev2_re != !prev2_im)
        return MLPV_FAIL(err, MLPV_EINVAL, "prev2_re and prev2_im must both be given or NULL");
    if (!finite_all(n, prev_re) || !finite_all(n, prev_im) || !finite_all(n, re) ||
        !finite_all(n, im) || (prev2_re && (!finite_all(n, prev2_re) || !finite_all(n, prev2_im))))
        return MLPV_FAIL(err, MLPV_EINVAL, "eigenvalues must be finite");
    if (n <= 1) return MLPV_OK;
    size_t nn = (size_t)n;
    mlpv_status s = MLPV_OK;
    double *cost = malloc(nn * nn * sizeof *cost), *tmp = malloc(2 * nn * sizeof *tmp);
    int *col = malloc(nn * sizeof *col);
    if (!cost || !tmp || !col) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "assignment workspace (n = %d)", n);
        goto done;
    }
    /* Distances relative to the largest modulus, so squares cannot overflow. */
    double scale = 0;
    for (int i = 0; i < n; i++) {
        scale = fmax(scale, fmax(fabs(re[i]), fabs(im[i])));
        scale = fmax(scale, fmax(fabs(prev_re[i]), fabs(prev_im[i])));
        if (prev2_re) scale = fmax(scale, fmax(fabs(prev2_re[i]), fabs(prev2_im[i])));
    }
    if (scale == 0) goto done;
    for (int i = 0; i < n; i++) {
        double pr = prev_re[i] / scale, pi = prev_im[i] / scale;
        if (prev2_re) pr = 2 * pr - prev2_re[i] / scale, pi = 2 * pi - prev2_im[i] / scale;
        for (int j = 0; j < n; j++) {
            double dr = re[j] / scale - pr, di = im[j] / scale - pi;
            cost[(size_t)i * nn + j] = dr * dr + di * di;
        }
    }
    if (!hungarian(n, cost, col)) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "assignment workspace (n = %d)", n);
        goto done;
    }
    for (int i = 0; i < n; i++)
        tmp[i] = re[col[i]], tmp[n + i] = im[col[i]];
    memcpy(re, tmp, nn * sizeof *re);
    memcpy(im, tmp + n, nn * sizeof *im);
done:
    free(cost);
    free(tmp);
    free(col);
    return s;
}

double mlpv_eig_abscissa(int n, const double *re)
{
    if (!re && n > 0) return NAN;
    double a = -INFINITY;
    for (int i = 0; i < n; i++)
        a = fmax(a, re[i]);
    return a;
}

double mlpv_eig_min_damping(int n, const double *re, const double *im)
{
    if ((!re || !im) && n > 0) return NAN;
    double big = 0, z = NAN;
    for (int i = 0; i < n; i++)
        big = fmax(big, hypot(re[i], im[i]));
    double tiny = fmax(1e-12 * big, DBL_MIN);
    for (int i = 0; i < n; i++) {
        double r = hypot(re[i], im[i]);
        if (r <= tiny) continue;
        double zi = -re[i] / r;
        if (isnan(z) || zi < z) z = zi;
    }
    return z;
}
