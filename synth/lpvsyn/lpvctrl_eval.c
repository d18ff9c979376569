/* The controller's matrices at a parameter value (mlpv/lpvctrl.h): multilinear on the tensor
 * grid, clamped at its edges, plus the rate term. controller.h (synth/io/lpvctrl_header.c)
 * carries the same operations in the same order, so both agree to the last bits. */
#include "mlpv/lpvctrl.h"

#include <string.h>

/* Accumulate w * M_k (n entries) into out (if both are there). */
static void add(double *out, const double *M, int k, size_t n, double w)
{
    if (!out || !n) return;
    const double *m = M + (size_t)k * n;
    for (size_t e = 0; e < n; e++) out[e] += w * m[e];
}

void mlpv_lpvctrl_eval(const mlpv_lpvctrl *c, const double *rho, const double *rate, double *A,
                       double *B, double *C, double *D)
{
    int np = c->nparams, lo[MLPV_LPVSYS_MAX_PARAMS];
    double t[MLPV_LPVSYS_MAX_PARAMS];
    size_t na = (size_t)c->nk * c->nk, nb = (size_t)c->nk * c->ny, nc = (size_t)c->nu * c->nk,
           nd = (size_t)c->nu * c->ny;
    for (int i = 0; i < np; i++) { /* the interval of each parameter and the weight in it */
        const double *v = c->param[i].values;
        int n = c->param[i].count, j = 0;
        double x = rho[i], f = 0;
        if (n == 1 || !(x > v[0])) {
            j = 0, f = 0;
        } else if (x >= v[n - 1]) {
            j = n - 2, f = 1;
        } else {
            while (x >= v[j + 1]) j++;
            f = (x - v[j]) / (v[j + 1] - v[j]);
        }
        lo[i] = j, t[i] = f;
    }
    if (A) memset(A, 0, na * sizeof *A);
    if (B) memset(B, 0, nb * sizeof *B);
    if (C) memset(C, 0, nc * sizeof *C);
    if (D) memset(D, 0, nd * sizeof *D);
    for (int corner = 0; corner < 1 << np; corner++) {
        double w = 1;
        int k = 0;
        for (int i = 0; i < np; i++) { /* first parameter slowest */
            int up = (corner >> i) & 1;
            w *= up ? t[i] : 1 - t[i];
            k = k * c->param[i].count + lo[i] + up;
        }
        if (w == 0) continue; /* also every corner beyond a one-value parameter */
        add(A, c->A, k, na, w), add(B, c->B, k, nb, w), add(C, c->C, k, nc, w), add(D, c->D, k, nd, w);
        for (int i = 0; rate && c->A_rate && i < np; i++)
            add(A, c->A_rate, k * np + i, na, w * rate[i]);
    }
}
