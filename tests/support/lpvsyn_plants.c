/* The small gridded plants of the LPV synthesis tests (lpvsyn_plants.h). */
#include "lpvsyn_plants.h"

#include <stdio.h>
#include <string.h>

int lpvsyn_test_oscillator(mlpv_lpvsys *s, int count, double rate)
{
    int c[1] = {count};
    mlpv_error err;
    if (mlpv_lpvsys_alloc(s, 1, c, 2, 2, 2, 0, &err) != MLPV_OK) return -1;
    snprintf(s->param[0].name, MLPV_NAME_LEN, "rho");
    if (rate >= 0) s->param[0].rate[0] = -rate, s->param[0].rate[1] = rate;
    for (int k = 0; k < count; k++) {
        double r = count == 1 ? 0.5 : (double)k / (count - 1);
        s->param[0].values[k] = r;
        double *A = s->A + 4 * k, *B = s->B + 4 * k, *C = s->C + 4 * k, *D = s->D + 4 * k;
        A[0] = 0, A[1] = -(1 + r), A[2] = 1, A[3] = -0.2;
        B[0] = 0, B[1] = 1, B[2] = 0, B[3] = 1; /* B1 = B2 = [0; 1] */
        C[0] = 1, C[1] = 0, C[2] = 0, C[3] = 0; /* C1 = [1 0; 0 0] */
        D[0] = 0, D[1] = 0, D[2] = 0, D[3] = 1; /* D11 = 0, D12 = [0; 1] */
    }
    s->partition[0] = 1, s->partition[1] = 1, s->partition[2] = 2, s->partition[3] = 0;
    return 0;
}

int lpvsyn_test_oscillator_loop(const mlpv_lpvsys *s, const double *const *K, mlpv_lpvsys *cl)
{
    int c[1] = {s->param[0].count};
    mlpv_error err;
    if (mlpv_lpvsys_alloc(cl, 1, c, 2, 1, 2, 0, &err) != MLPV_OK) return -1;
    memcpy(cl->param[0].values, s->param[0].values, (size_t)c[0] * sizeof(double));
    cl->param[0].rate[0] = s->param[0].rate[0], cl->param[0].rate[1] = s->param[0].rate[1];
    for (int k = 0; k < s->npoints; k++) {
        const double *A = s->A + 4 * k, *Kk = K[k];
        double *Ac = cl->A + 4 * k, *Bc = cl->B + 2 * k, *Cc = cl->C + 4 * k;
        for (int j = 0; j < 2; j++) {
            Ac[0 + 2 * j] = A[0 + 2 * j];
            Ac[1 + 2 * j] = A[1 + 2 * j] + Kk[j];
            Cc[0 + 2 * j] = j == 0;
            Cc[1 + 2 * j] = Kk[j];
        }
        Bc[0] = 0, Bc[1] = 1;
    }
    return 0;
}

int lpvsyn_test_oscillator_sf_loop(const mlpv_lpvsys *s, const mlpv_lpvsyn_sf_result *r, mlpv_lpvsys *cl)
{
    const double *K[64];
    if (s->npoints > 64) return -1;
    for (int k = 0; k < s->npoints; k++) K[k] = r->K[k].data;
    return lpvsyn_test_oscillator_loop(s, K, cl);
}
