/* Simply supported Euler-Bernoulli beam: phi_n = sqrt(2/(m L)) sin(n pi x / L). */
#include "mlpv/continuum.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double amp; /* sqrt(2 / (m L)): mass normalisation */
} ss_beam;

/* sin(n t), cos(n t) for n = 1..N by repeated rotation: norm-preserving, error ~ n eps. */
static void eval(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx)
{
    const ss_beam *b = c->impl;
    int N = c->nmodes;
    double L = c->length;
    int inside = (x > 0 && x < L); /* exactly 0 at the supports, not sin(n pi) ~ 1e-16 */
    int at_end = (x == 0 || x == L);
    double t = M_PI * x / L, s1 = sin(t), c1 = cos(t);
    double sn = s1, cn = c1;
    for (int n = 0; n < N; n++) {
        double phi = 0, dphi = 0;
        if (at_end) dphi = b->amp * (n + 1) * M_PI / L * (x == 0 || n % 2 == 1 ? 1 : -1);
        if (inside) {
            phi = b->amp * sn;
            dphi = b->amp * (n + 1) * M_PI / L * cn;
            double s2 = sn * c1 + cn * s1, c2 = cn * c1 - sn * s1;
            sn = s2, cn = c2;
        }
        if (bw) bw[n] = 0, bw[N + n] = phi;
        if (cw) cw[n] = phi, cw[N + n] = 0;
        if (cv) cv[n] = 0, cv[N + n] = phi;
        if (cx) cx[n] = dphi, cx[N + n] = 0;
    }
}

mlpv_status mlpv_continuum_simply_supported(double length, double mass_per_length, double EI,
                                            double first_frequency, const double *damping,
                                            int ndamping, int nmodes, mlpv_continuum **out,
                                            mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    if (!(isfinite(length) && length > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "length must be > 0 (got %g)", length);
    if (!(isfinite(mass_per_length) && mass_per_length > 0))
        return MLPV_FAIL(err, MLPV_EINVAL, "mass_per_length must be > 0 (got %g)", mass_per_length);
    int use_ei = EI > 0;
    if (use_ei == (first_frequency > 0) || !isfinite(EI) || !isfinite(first_frequency) || EI < 0 ||
        first_frequency < 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "give exactly one of EI > 0 and first_frequency > 0");
    if (nmodes < 1) return MLPV_FAIL(err, MLPV_EINVAL, "modes must be >= 1 (got %d)", nmodes);
    if (!damping || !(ndamping == 1 || ndamping == nmodes))
        return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio needs 1 or %d values (got %d)", nmodes,
                         damping ? ndamping : 0);
    for (int i = 0; i < ndamping; i++)
        if (!(damping[i] >= 0 && damping[i] < 1))
            return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio[%d] must be in [0, 1) (got %g)", i,
                             damping[i]);

    mlpv_continuum *c = calloc(1, sizeof *c);
    ss_beam *b = calloc(1, sizeof *b);
    if (!c || !b) goto nomem;
    c->a11 = calloc((size_t)nmodes, sizeof(double));
    c->a12 = calloc((size_t)nmodes, sizeof(double));
    c->a21 = calloc((size_t)nmodes, sizeof(double));
    c->a22 = calloc((size_t)nmodes, sizeof(double));
    if (!c->a11 || !c->a12 || !c->a21 || !c->a22) goto nomem;
    strcpy(c->model, "simply_supported");
    c->nmodes = nmodes;
    c->length = length;
    c->eval = eval;
    c->impl = b;
    c->free_impl = free;
    b->amp = sqrt(2.0 / (mass_per_length * length));
    double w1 = use_ei ? pow(M_PI / length, 2) * sqrt(EI / mass_per_length) : 2 * M_PI * first_frequency;
    for (int n = 0; n < nmodes; n++) {
        double wn = w1 * (double)(n + 1) * (double)(n + 1);
        double z = damping[ndamping == 1 ? 0 : n];
        c->a12[n] = 1;
        c->a21[n] = -wn * wn;
        c->a22[n] = -2 * z * wn;
    }
    *out = c;
    return MLPV_OK;
nomem:
    free(b);
    if (c) c->free_impl = NULL;
    mlpv_continuum_free(c);
    return MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate %d modes", nmodes);
}
