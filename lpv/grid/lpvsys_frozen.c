/* Frozen analysis of a gridded LPV system: at every grid point the eigenvalues of A, the H2
 * and H-infinity norms of the chosen channels and the frozen Lyapunov test. */
#include "mlpv/eigtrack.h"
#include "mlpv/lpvsys.h"
#include "mlpv/lyap.h"
#include "mlpv/norms.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HINF_TOL 1e-7

void mlpv_lpvsys_frozen_result_clear(mlpv_lpvsys_frozen_result *r)
{
    if (!r) return;
    free(r->re), free(r->im), free(r->abscissa), free(r->min_damping), free(r->h2), free(r->hinf);
    free(r->hinf_freq), free(r->lyap);
    memset(r, 0, sizeof *r);
}

mlpv_status mlpv_lpvsys_frozen_analysis(const mlpv_lpvsys *s, int u0, int nu, int y0, int ny,
                                        mlpv_lpvsys_frozen_result *r, mlpv_error *err)
{
    if (!r) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(r, 0, sizeof *r);
    mlpv_status st = mlpv_lpvsys_check(s, err);
    if (st) return st;
    if (u0 < 0 || nu < 0 || u0 + nu > s->nu || y0 < 0 || ny < 0 || y0 + ny > s->ny)
        return MLPV_FAIL(err, MLPV_EINVAL, "channels out of range");
    int N = s->npoints, n = s->nx;
    r->npoints = N, r->nx = n, r->u0 = u0, r->nu = nu, r->y0 = y0, r->ny = ny;
    size_t pts = (size_t)N;
    r->re = malloc(pts * n * sizeof *r->re), r->im = malloc(pts * n * sizeof *r->im);
    r->abscissa = malloc(pts * sizeof(double)), r->min_damping = malloc(pts * sizeof(double));
    r->h2 = malloc(pts * sizeof(double)), r->hinf = malloc(pts * sizeof(double));
    r->hinf_freq = malloc(pts * sizeof(double)), r->lyap = malloc(pts * sizeof(int));
    if (!r->re || !r->im || !r->abscissa || !r->min_damping || !r->h2 || !r->hinf ||
        !r->hinf_freq || !r->lyap) {
        mlpv_lpvsys_frozen_result_clear(r);
        return MLPV_FAIL(err, MLPV_ENOMEM, "frozen analysis of %d points", N);
    }
    int norms = nu > 0 && ny > 0;
    for (int k = 0; k < N && !st; k++) {
        mlpv_ss sys = {0};
        double *re = r->re + (size_t)k * n, *im = r->im + (size_t)k * n;
        st = mlpv_lpvsys_frozen(s, k, u0, nu, y0, ny, &sys, err);
        if (!st) st = mlpv_mat_eig(&sys.A, re, im, err);
        if (!st) {
            r->abscissa[k] = mlpv_eig_abscissa(n, re);
            r->min_damping[k] = mlpv_eig_min_damping(n, re, im);
            r->h2[k] = r->hinf[k] = r->hinf_freq[k] = NAN;
        }
        if (!st && norms) st = mlpv_h2_norm(&sys, &r->h2[k], err);
        if (!st && norms) st = mlpv_hinf_norm(&sys, HINF_TOL, 0, &r->hinf[k], &r->hinf_freq[k], err);
        if (!st) st = mlpv_lyap_check(&sys.A, &r->lyap[k], NULL, err);
        mlpv_ss_clear(&sys);
        if (st) {
            char where[200], msg[sizeof err->message] = "";
            mlpv_lpvsys_point_label(s, k, where, sizeof where);
            if (err) memcpy(msg, err->message, sizeof msg);
            st = MLPV_FAIL(err, st, "point %d (%s): %.200s", k + 1, where, msg);
        }
    }
    if (st) mlpv_lpvsys_frozen_result_clear(r);
    return st;
}
