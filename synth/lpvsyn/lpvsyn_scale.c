/* The synthesis's diagonal state scaling of a gridded plant (lpvsyn_impl.h). */
#include "lpvsyn_impl.h"

#include "mlpv/lyap.h"

#include <math.h>
#include <string.h>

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

/* Sum over the points of trace(W) for one Gramian: A W + W A' + M M' = 0 (trans 'N', M = B's
 * first m columns) or A'W + W A + M'M = 0 (trans 'T', M = C's first m rows). Points whose
 * equation cannot be solved (A not Hurwitz) are skipped; *used counts the others. */
static double gramian_traces(const mlpv_lpvsys *s, char trans, int m, int *used)
{
    int n = s->nx, NU = s->nu, NY = s->ny;
    double sum = 0;
    mlpv_mat A = {0}, Q = {0}, W = {0};
    *used = 0;
    if (mlpv_mat_alloc(&A, n, n, NULL) || mlpv_mat_alloc(&Q, n, n, NULL)) goto done;
    for (int k = 0; k < s->npoints; k++) {
        const double *a = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * NU, *C = s->C + (size_t)k * NY * n;
        memcpy(A.data, a, (size_t)n * n * sizeof *a);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double e = 0;
                for (int l = 0; l < m; l++)
                    e += trans == 'N' ? B[i + (size_t)l * n] * B[j + (size_t)l * n] : C[l + (size_t)i * NY] * C[l + (size_t)j * NY];
                MLPV_AT(&Q, i, j) = e;
            }
        if (!mlpv_lyap_solve(trans, &A, &Q, &W, NULL)) {
            double tr = 0;
            for (int i = 0; i < n; i++) tr += MLPV_AT(&W, i, i);
            if (isfinite(tr) && tr > 0) sum += tr, ++*used;
        }
        mlpv_mat_clear(&W);
    }
done:
    mlpv_mat_clear(&A), mlpv_mat_clear(&Q), mlpv_mat_clear(&W);
    return sum;
}

double mlpv__lpvsyn_gramian_scale(const mlpv_lpvsys *s)
{
    int uc = 0, uo = 0;
    double wc = gramian_traces(s, 'N', s->partition[0], &uc), wo = gramian_traces(s, 'T', s->partition[2], &uo);
    if (!(uc > 0 && uo > 0 && wc > 0 && wo > 0)) return 1;
    double c = exp2(round(log2(wc / wo) / 4)); /* a power of 2: the scaling is exact in binary */
    return isfinite(c) && c > 0 ? c : 1;
}
