/* The synthesis's diagonal state scaling of a gridded plant (lpvsyn_impl.h). */
#include "lpvsyn_impl.h"

void mlpv__lpvsyn_scale_states(const mlpv_lpvsys *s, const double *t, double *As, double *Bs, double *Cs)
{
    int n = s->nx, NU = s->nu, NY = s->ny;
    for (int k = 0; k < s->npoints; k++) {
        const double *A = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * NU, *C = s->C + (size_t)k * NY * n;
        double *a = As + (size_t)k * n * n, *b = Bs + (size_t)k * n * NU, *c = Cs + (size_t)k * NY * n;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) a[i + (size_t)j * n] = A[i + (size_t)j * n] * t[j] / t[i];
        for (int j = 0; j < NU; j++)
            for (int i = 0; i < n; i++) b[i + (size_t)j * n] = B[i + (size_t)j * n] / t[i];
        for (int j = 0; j < n; j++)
            for (int i = 0; i < NY; i++) c[i + (size_t)j * NY] = C[i + (size_t)j * NY] * t[j];
    }
}
