/* State balancing before the SDP: the plant's states differ by orders of magnitude (modal
 * displacements ~ 1/omega of their velocities, vehicle deflections), and an interior-point
 * solver with I <= P <= kappa I would otherwise spend kappa on units. */
#include "cert_impl.h"

#include "lapack.h"
#include "mlpv/lyap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

mlpv_status mlpv__cert_balance(const mlpv_cert_grid *g, double *t, mlpv_error *err)
{
    int n = g->nx, nm = g->ngrid * g->nrate, used = 0;
    double *acc = calloc((size_t)n, sizeof *acc);
    mlpv_mat I = {0}, X = {0};
    mlpv_status s = MLPV_OK;
    if (!acc) return MLPV_FAIL(err, MLPV_ENOMEM, "balancing");
    if ((s = mlpv_mat_alloc(&I, n, n, err))) goto done;
    for (int i = 0; i < n; i++) MLPV_AT(&I, i, i) = 1;
    /* at most ~50 points spread over the grid: the diagonal barely changes between them */
    int step = nm > 50 ? nm / 50 : 1;
    for (int idx = 0; idx < nm; idx += step) {
        mlpv_error e2;
        int ok = mlpv_lyap_solve('T', &g->A[idx], &I, &X, &e2) == MLPV_OK;
        for (int i = 0; ok && i < n; i++) ok = MLPV_AT(&X, i, i) > 0 && isfinite(MLPV_AT(&X, i, i));
        if (ok) {
            for (int i = 0; i < n; i++) acc[i] += log(MLPV_AT(&X, i, i));
            used++;
        }
        mlpv_mat_clear(&X);
    }
    if (used) {
        for (int i = 0; i < n; i++) t[i] = exp(-0.5 * acc[i] / used);
    } else { /* no stable point: dgebal's diagonal scaling of A (A~ = T^-1 A T) */
        mlpv_mat B = {0};
        int ilo, ihi, info;
        if ((s = mlpv_mat_copy(&B, &g->A[0], err))) goto done;
        dgebal_("S", &n, B.data, &B.ld, &ilo, &ihi, t, &info);
        mlpv_mat_clear(&B);
        if (info != 0) {
            s = MLPV_FAIL(err, MLPV_ENUMERIC, "dgebal failed (info %d)", info);
            goto done;
        }
    }
    /* geometric mean 1, so the balanced P keeps the magnitude of a unit-free one */
    double lg = 0;
    for (int i = 0; i < n; i++) lg += log(t[i]);
    for (int i = 0; i < n; i++) t[i] *= exp(-lg / n);
done:
    mlpv_mat_clear(&I);
    free(acc);
    return s;
}
