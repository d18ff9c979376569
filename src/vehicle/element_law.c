/* Force laws of nonlinear springs and dampers: value, derivative, kinks, inverse. */
#include "mlpv/element.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void mlpv_law_clear(mlpv_law *l)
{
    if (!l) return;
    free(l->x), free(l->f), free(l->s);
    memset(l, 0, sizeof *l);
}

void mlpv_law_linear(mlpv_law *l, double rate)
{
    memset(l, 0, sizeof *l);
    l->kind = MLPV_LAW_LINEAR;
    l->rate = rate;
}

static int nonneg(double x)
{
    return isfinite(x) && x >= 0;
}

mlpv_status mlpv_law_bilinear(mlpv_law *l, double bump, double rebound, mlpv_error *err)
{
    if (!l) return MLPV_FAIL(err, MLPV_EINVAL, "law is NULL");
    if (!nonneg(bump)) return MLPV_FAIL(err, MLPV_EINVAL, "bump must be >= 0 (got %g)", bump);
    if (!nonneg(rebound))
        return MLPV_FAIL(err, MLPV_EINVAL, "rebound must be >= 0 (got %g)", rebound);
    memset(l, 0, sizeof *l);
    l->kind = MLPV_LAW_BILINEAR;
    l->bump = bump, l->rebound = rebound;
    return MLPV_OK;
}

mlpv_status mlpv_law_bump_stop(mlpv_law *l, double base, double gap, double stiffness,
                               mlpv_error *err)
{
    if (!l) return MLPV_FAIL(err, MLPV_EINVAL, "law is NULL");
    if (!(isfinite(base) && base > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "base (the spring's own rate) must be > 0 (got %g)",
                         base);
    if (!(isfinite(gap) && gap > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "gap must be > 0 (got %g)", gap);
    if (!nonneg(stiffness))
        return MLPV_FAIL(err, MLPV_EINVAL, "stiffness must be >= 0 (got %g)", stiffness);
    memset(l, 0, sizeof *l);
    l->kind = MLPV_LAW_BUMP_STOP;
    l->rate = base, l->gap = gap, l->stiffness = stiffness;
    return MLPV_OK;
}

mlpv_status mlpv_law_coulomb(mlpv_law *l, double force, double smoothing, mlpv_error *err)
{
    if (!l) return MLPV_FAIL(err, MLPV_EINVAL, "law is NULL");
    if (!nonneg(force)) return MLPV_FAIL(err, MLPV_EINVAL, "force must be >= 0 (got %g)", force);
    if (!(isfinite(smoothing) && smoothing > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "smoothing must be > 0 (got %g)", smoothing);
    memset(l, 0, sizeof *l);
    l->kind = MLPV_LAW_COULOMB;
    l->force = force, l->smoothing = smoothing;
    return MLPV_OK;
}

/* Fritsch-Carlson slopes with the shape-preserving end rule (as MATLAB's pchip): the
 * interpolant is monotone where the data are and reproduces straight lines exactly. */
static void pchip_slopes(int n, const double *x, const double *f, double *s)
{
    if (n == 2) {
        s[0] = s[1] = (f[1] - f[0]) / (x[1] - x[0]);
        return;
    }
    for (int k = 1; k < n - 1; k++) {
        double h0 = x[k] - x[k - 1], h1 = x[k + 1] - x[k];
        double d0 = (f[k] - f[k - 1]) / h0, d1 = (f[k + 1] - f[k]) / h1;
        if (d0 * d1 <= 0) {
            s[k] = 0;
        } else {
            double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
            s[k] = (w1 + w2) / (w1 / d0 + w2 / d1);
        }
    }
    for (int end = 0; end < 2; end++) {
        int i = end ? n - 1 : 0, di = end ? -1 : 1;
        double h0 = fabs(x[i + di] - x[i]), h1 = fabs(x[i + 2 * di] - x[i + di]);
        double d0 = (f[i + di] - f[i]) / (x[i + di] - x[i]);
        double d1 = (f[i + 2 * di] - f[i + di]) / (x[i + 2 * di] - x[i + di]);
        double e = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if (e * d0 <= 0)
            e = 0;
        else if (d0 * d1 <= 0 && fabs(e) > fabs(3 * d0))
            e = 3 * d0;
        s[i] = e;
    }
}

mlpv_status mlpv_law_piecewise(mlpv_law *l, int n, const double *x, const double *f, int linear,
                               int spring, mlpv_error *err)
{
    if (!l || !x || !f) return MLPV_FAIL(err, MLPV_EINVAL, "law or points are NULL");
    if (n < 2 || n > 100000)
        return MLPV_FAIL(err, MLPV_EINVAL, "points: need 2..100000 points (got %d)", n);
    const char *arg = spring ? "deflection" : "velocity";
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(f[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "points[%d]: must be finite", i);
        if (i > 0 && !(x[i] > x[i - 1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "points[%d]: %s must increase (got %g after %g)", i,
                             arg, x[i], x[i - 1]);
        if (i > 0 && (spring ? !(f[i] > f[i - 1]) : !(f[i] >= f[i - 1])))
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "points[%d]: not monotone: force %g after %g (a %s's force must %s "
                             "with its %s)",
                             i, f[i], f[i - 1], spring ? "spring" : "damper",
                             spring ? "increase" : "not decrease", arg);
    }
    memset(l, 0, sizeof *l);
    l->kind = MLPV_LAW_PIECEWISE;
    l->npoints = n, l->linear = linear != 0;
    l->x = malloc((size_t)n * sizeof(double));
    l->f = malloc((size_t)n * sizeof(double));
    l->s = malloc((size_t)n * sizeof(double));
    if (!l->x || !l->f || !l->s) {
        mlpv_law_clear(l);
        return MLPV_FAIL(err, MLPV_ENOMEM, "law table of %d points", n);
    }
    memcpy(l->x, x, (size_t)n * sizeof(double));
    memcpy(l->f, f, (size_t)n * sizeof(double));
    if (l->linear) { /* s[k]: slope of segment k (the last one repeats) */
        for (int k = 0; k < n - 1; k++)
            l->s[k] = (f[k + 1] - f[k]) / (x[k + 1] - x[k]);
        l->s[n - 1] = l->s[n - 2];
    } else {
        pchip_slopes(n, x, f, l->s);
    }
    if (!spring) {
        double f0, d0, scale = fmax(fabs(f[0]), fabs(f[n - 1]));
        mlpv_law_eval(l, 0.0, &f0, &d0);
        if (!(fabs(f0) <= 1e-12 * scale)) {
            mlpv_law_clear(l);
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "points: a damper must carry no force at velocity 0 (the table "
                             "gives %g N)",
                             f0);
        }
    }
    return MLPV_OK;
}

mlpv_status mlpv_law_copy(mlpv_law *dst, const mlpv_law *src, mlpv_error *err)
{
    if (!dst || !src) return MLPV_FAIL(err, MLPV_EINVAL, "law is NULL");
    *dst = *src;
    if (src->kind != MLPV_LAW_PIECEWISE) {
        dst->x = dst->f = dst->s = NULL;
        return MLPV_OK;
    }
    size_t n = (size_t)src->npoints;
    dst->x = malloc(n * sizeof(double));
    dst->f = malloc(n * sizeof(double));
    dst->s = malloc(n * sizeof(double));
    if (!dst->x || !dst->f || !dst->s) {
        mlpv_law_clear(dst);
        return MLPV_FAIL(err, MLPV_ENOMEM, "law table");
    }
    memcpy(dst->x, src->x, n * sizeof(double));
    memcpy(dst->f, src->f, n * sizeof(double));
    memcpy(dst->s, src->s, n * sizeof(double));
    return MLPV_OK;
}

/* Segment k with x[k] <= a < x[k+1] (clamped to 0..n-2). */
static int segment(const mlpv_law *l, double a)
{
    int lo = 0, hi = l->npoints - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (a >= l->x[mid])
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static void eval_table(const mlpv_law *l, double a, double *force, double *deriv)
{
    int n = l->npoints;
    const double *x = l->x, *f = l->f, *s = l->s;
    if (a <= x[0] || a >= x[n - 1]) { /* straight on with the end slope */
        int i = a <= x[0] ? 0 : n - 1;
        double sl = l->linear && i == n - 1 ? s[n - 2] : s[i];
        *force = f[i] + sl * (a - x[i]), *deriv = sl;
        return;
    }
    int k = segment(l, a);
    double h = x[k + 1] - x[k], t = (a - x[k]) / h;
    if (l->linear) {
        *force = f[k] + s[k] * (a - x[k]), *deriv = s[k];
        return;
    }
    double t2 = t * t, t3 = t2 * t;
    double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    *force = h00 * f[k] + h10 * h * s[k] + h01 * f[k + 1] + h11 * h * s[k + 1];
    *deriv = ((6 * t2 - 6 * t) * (f[k] - f[k + 1])) / h + (3 * t2 - 4 * t + 1) * s[k] +
             (3 * t2 - 2 * t) * s[k + 1];
}

void mlpv_law_eval(const mlpv_law *l, double a, double *force, double *deriv)
{
    double f = 0, d = 0;
    switch (l->kind) {
    case MLPV_LAW_LINEAR:
        f = l->rate * a, d = l->rate;
        break;
    case MLPV_LAW_BILINEAR:
        d = a > 0 ? l->bump : a < 0 ? l->rebound : 0.5 * (l->bump + l->rebound);
        f = a > 0 ? l->bump * a : l->rebound * a;
        break;
    case MLPV_LAW_PIECEWISE:
        eval_table(l, a, &f, &d);
        break;
    case MLPV_LAW_BUMP_STOP: {
        double over = a - (l->origin + l->gap);
        f = l->rate * a + (over > 0 ? l->stiffness * over : 0);
        d = l->rate + (over > 0 ? l->stiffness : 0);
        break;
    }
    case MLPV_LAW_COULOMB: {
        double th = tanh(a / l->smoothing);
        f = l->force * th, d = l->force / l->smoothing * (1 - th * th);
        break;
    }
    }
    if (force) *force = f;
    if (deriv) *deriv = d;
}

int mlpv_law_kinks(const mlpv_law *l, double *arg, int max)
{
    int n = 0;
    if (l->kind == MLPV_LAW_BILINEAR && l->bump != l->rebound) {
        if (n < max) arg[n] = 0;
        n++;
    } else if (l->kind == MLPV_LAW_BUMP_STOP && l->stiffness > 0) {
        if (n < max) arg[n] = l->origin + l->gap;
        n++;
    } else if (l->kind == MLPV_LAW_PIECEWISE && l->linear) {
        for (int k = 1; k < l->npoints - 1; k++)
            if (l->s[k] != l->s[k - 1]) {
                if (n < max) arg[n] = l->x[k];
                n++;
            }
    }
    return n;
}

mlpv_status mlpv_law_solve(const mlpv_law *l, double force, double *arg, mlpv_error *err)
{
    if (l->kind == MLPV_LAW_LINEAR || l->kind == MLPV_LAW_BUMP_STOP) {
        if (!(l->rate > 0)) return MLPV_FAIL(err, MLPV_EINVAL, "a spring's rate must be > 0");
        *arg = force / l->rate; /* a bump stop is clear at rest (gap > 0) */
        return MLPV_OK;
    }
    if (l->kind != MLPV_LAW_PIECEWISE)
        return MLPV_FAIL(err, MLPV_EINVAL, "this law (a damper's) cannot carry a static load");
    /* bracket, then bisect: the law is strictly increasing */
    double lo = l->x[0], hi = l->x[l->npoints - 1], f, d;
    mlpv_law_eval(l, lo, &f, &d);
    for (int i = 0; f > force && i < 200; i++)
        lo -= (hi - lo), mlpv_law_eval(l, lo, &f, &d);
    mlpv_law_eval(l, hi, &f, &d);
    for (int i = 0; f < force && i < 200; i++)
        hi += (hi - lo), mlpv_law_eval(l, hi, &f, &d);
    mlpv_law_eval(l, lo, &f, NULL);
    double fh;
    mlpv_law_eval(l, hi, &fh, NULL);
    if (!(f <= force && force <= fh) || !(fh > f))
        return MLPV_FAIL(err, MLPV_EINVAL,
                         "the spring cannot carry its static load %g N (its table's end slopes "
                         "do not rise)",
                         force);
    for (int i = 0; i < 200 && hi - lo > 1e-15 * fmax(fabs(lo), fabs(hi)); i++) {
        double mid = 0.5 * (lo + hi), fm;
        mlpv_law_eval(l, mid, &fm, NULL);
        if (fm < force)
            lo = mid;
        else
            hi = mid;
    }
    *arg = 0.5 * (lo + hi);
    return MLPV_OK;
}
