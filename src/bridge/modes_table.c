/* Real modes from a table (x, phi_1..phi_N, as exported by finite-element programs),
 * interpolated by not-a-knot cubic splines (spline.h). The CSV reader is in the scenario
 * layer (src/scenario/modes_table_csv.c). */
#include "mlpv/continuum.h"
#include "spline.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define END_TOL 1e-3  /* |phi| at the ends (supports), relative to max |phi| of the mode */
#define MASS_TOL 0.01 /* | int m phi^2 - 1 | */

typedef struct {
    int n;
    double *x;     /* n knots */
    double *y, *s; /* n x N values and spline slopes, column-major */
} mt_table;

static void mt_free(void *p)
{
    mt_table *t = p;
    if (!t) return;
    free(t->x);
    free(t->y);
    free(t->s);
    free(t);
}

static void eval(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx)
{
    const mt_table *t = c->impl;
    int N = c->nmodes, n = t->n;
    int inside = (x >= 0 && x <= c->length);
    mlpv_spline_at a = mlpv__spline_locate(n, t->x, x);
    for (int m = 0; m < N; m++) {
        double phi = 0, dphi = 0;
        if (inside) {
            const double *y = &t->y[(size_t)m * n], *s = &t->s[(size_t)m * n];
            phi = mlpv__spline_value(&a, y, s);
            dphi = mlpv__spline_deriv(&a, y, s);
        }
        if (bw) bw[m] = 0, bw[N + m] = phi;
        if (cw) cw[m] = phi, cw[N + m] = 0;
        if (cv) cv[m] = 0, cv[N + m] = phi;
        if (cx) cx[m] = dphi, cx[N + m] = 0;
    }
}

/* int_0^L phi_m^2 of the spline: 4-point Gauss-Legendre per interval, exact for the
 * degree-6 integrand. */
static double spline_sq_integral(const mlpv_continuum *c, int m)
{
    static const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                 0.8611363115940526};
    static const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                 0.3478548451374538};
    const mt_table *t = c->impl;
    int N = c->nmodes;
    double *cw = malloc(sizeof(double) * 2 * (size_t)N), sum = 0;
    if (!cw) return NAN;
    for (int i = 0; i + 1 < t->n; i++) {
        double h = t->x[i + 1] - t->x[i];
        for (int q = 0; q < 4; q++) {
            c->eval(c, t->x[i] + 0.5 * h * (1 + gx[q]), NULL, cw, NULL, NULL);
            sum += 0.5 * h * gw[q] * cw[m] * cw[m];
        }
    }
    free(cw);
    return sum;
}

mlpv_status mlpv_continuum_modes_table(int n, const double *x, const double *phi, int N,
                                       const double *freq_hz, const double *damping, int ndamping,
                                       double mass_per_length, mlpv_continuum **out,
                                       mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    if (!x || !phi || !freq_hz) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (n < 4)
        return MLPV_FAIL(err, MLPV_EINVAL, "a modes table needs at least 4 rows (got %d)", n);
    if (N < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "a modes table needs at least 1 mode (got %d)", N);
    if (!(isfinite(mass_per_length) && mass_per_length > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "mass_per_length must be > 0 (got %g)", mass_per_length);
    if (x[0] != 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "x must start at 0 (the left support), got %g", x[0]);
    for (int i = 1; i < n; i++)
        if (!isfinite(x[i]) || !(x[i] > x[i - 1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "x must increase: x[%d] = %g after %g", i, x[i],
                             x[i - 1]);
    for (size_t i = 0; i < (size_t)n * (size_t)N; i++)
        if (!isfinite(phi[i]))
            return MLPV_FAIL(err, MLPV_EINVAL, "mode %d: phi at row %zu is not finite",
                             (int)(i / (size_t)n) + 1, i % (size_t)n + 1);
    for (int m = 0; m < N; m++)
        if (!(isfinite(freq_hz[m]) && freq_hz[m] > 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "frequencies[%d] must be > 0 (got %g)", m,
                             freq_hz[m]);
    if (!damping || !(ndamping == 1 || ndamping == N))
        return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio needs 1 or %d values (got %d)", N,
                         damping ? ndamping : 0);
    for (int i = 0; i < ndamping; i++)
        if (!(damping[i] >= 0 && damping[i] < 1))
            return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio[%d] must be in [0, 1) (got %g)", i,
                             damping[i]);
    /* the ends are supports: a mode that does not vanish there is a wrong column or file */
    for (int m = 0; m < N; m++) {
        const double *p = &phi[(size_t)m * n];
        double pmax = 0;
        for (int i = 0; i < n; i++)
            pmax = fmax(pmax, fabs(p[i]));
        if (pmax == 0) return MLPV_FAIL(err, MLPV_EINVAL, "mode %d is zero everywhere", m + 1);
        if (fabs(p[0]) > END_TOL * pmax || fabs(p[n - 1]) > END_TOL * pmax)
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "mode %d does not vanish at the supports: phi(0) = %g, phi(%g) = %g "
                             "(must be within %g of max |phi| = %g)",
                             m + 1, p[0], x[n - 1], p[n - 1], END_TOL, pmax);
    }

    mlpv_status st = MLPV_OK;
    mlpv_continuum *c = calloc(1, sizeof *c);
    mt_table *t = calloc(1, sizeof *t);
    size_t nN = (size_t)n * (size_t)N;
    if (!c || !t) goto nomem;
    t->n = n;
    t->x = malloc(sizeof(double) * (size_t)n);
    t->y = malloc(sizeof(double) * nN);
    t->s = malloc(sizeof(double) * nN);
    c->a11 = calloc((size_t)N, sizeof(double));
    c->a12 = calloc((size_t)N, sizeof(double));
    c->a21 = calloc((size_t)N, sizeof(double));
    c->a22 = calloc((size_t)N, sizeof(double));
    if (!t->x || !t->y || !t->s || !c->a11 || !c->a12 || !c->a21 || !c->a22) goto nomem;
    memcpy(t->x, x, sizeof(double) * (size_t)n);
    memcpy(t->y, phi, sizeof(double) * nN);
    strcpy(c->model, "modes_table");
    c->nmodes = N;
    c->length = x[n - 1];
    c->eval = eval;
    c->impl = t;
    c->free_impl = mt_free;
    int info = mlpv__spline_slopes(n, N, t->x, t->y, t->s);
    if (info == -100) goto nomem;
    if (info != 0) {
        st = MLPV_FAIL(err, MLPV_ENUMERIC, "spline system is singular (dgtsv info %d)", info);
        goto done;
    }
    for (int m = 0; m < N; m++) {
        double I = mass_per_length * spline_sq_integral(c, m);
        if (!(fabs(I - 1) <= MASS_TOL)) {
            st = MLPV_FAIL(err, MLPV_EINVAL,
                           "mode %d is not mass-normalised: integral m phi^2 = %.4g (must be 1 "
                           "within %g %%)",
                           m + 1, I, 100 * MASS_TOL);
            goto done;
        }
        double w = 2 * M_PI * freq_hz[m], z = damping[ndamping == 1 ? 0 : m];
        c->a12[m] = 1;
        c->a21[m] = -w * w;
        c->a22[m] = -2 * z * w;
    }
    *out = c;
    return MLPV_OK;
nomem:
    st = MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate a modes table of %d x %d", n, N);
done:
    if (c && !c->free_impl) mt_free(t);
    mlpv_continuum_free(c);
    return st;
}
