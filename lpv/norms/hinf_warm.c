/* Warm start for the H-infinity level-set iteration: the neighbouring grid point's peak
 * frequency, moved onto this point's nearby local peak of sigma_max(G(jw)) by Brent's
 * method. With the lower bound at the peak to within the tolerance, the first Hamiltonian
 * already certifies the norm (one eigenvalue problem of order 2n instead of two), and a
 * sigma evaluation costs ~1/50 of one. */

#include "mlpv/norms.h"

#include <math.h>
#include <stddef.h>

/* Bracket: the peak moves little between neighbouring grid points; a peak that jumps to
 * another mode is found by the Hamiltonian anyway (the refined value is then only a local
 * maximum, still a valid lower bound). */
#define HALF_WIDTH 0.2231435513142098 /* log(1.25) */
/* Frequency resolution in log w: the peak is quadratic, sigma(w (1 + e)) ~ sigma (1 - e^2 /
 * (2 z^2)) near a mode of damping z, so 3e-6 keeps the loss below 1e-8 for z >= 0.02. */
#define TOL_U 3e-6
#define MAXIT 60

static mlpv_status neg_sigma(mlpv_freqresp *fr, double u, double *f, mlpv_error *err)
{
    double s;
    mlpv_status st = mlpv_freqresp_sigma_max(fr, exp(u), &s, err);
    *f = -s;
    return st;
}

mlpv_status mlpv_hinf_refine_peak(const mlpv_ss *sys, double w0, double *w_out, double *s_out,
                                  int *evals, mlpv_error *err)
{
    *w_out = w0, *s_out = NAN;
    if (evals) *evals = 0;
    if (!(w0 > 0 && isfinite(w0))) return MLPV_OK;
    mlpv_freqresp *fr = NULL;
    mlpv_status s = mlpv_freqresp_create(sys, &fr, err);
    if (s) return s;
    /* Brent's minimisation of -sigma(exp(u)) on [a, b] (golden sections + parabolas). */
    const double cg = 0.3819660112501051;
    double a = log(w0) - HALF_WIDTH, b = log(w0) + HALF_WIDTH;
    double x = log(w0), w = x, v = x, fx, fw, fv, d = 0, e = 0, u, fu;
    int n = 1;
    if ((s = neg_sigma(fr, x, &fx, err))) goto done;
    fw = fv = fx;
    for (int it = 0; it < MAXIT && isfinite(fx); it++) {
        double m = 0.5 * (a + b), tol1 = TOL_U, tol2 = 2 * tol1;
        if (fabs(x - m) <= tol2 - 0.5 * (b - a)) break;
        int golden = 1;
        if (fabs(e) > tol1) { /* try a parabola through x, w, v */
            double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
            q = 2 * (q - r);
            if (q > 0) p = -p;
            q = fabs(q);
            double etemp = e;
            e = d;
            if (fabs(p) < fabs(0.5 * q * etemp) && p > q * (a - x) && p < q * (b - x)) {
                d = p / q, golden = 0;
                u = x + d;
                if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
            }
        }
        if (golden) e = (x < m ? b : a) - x, d = cg * e;
        u = x + (fabs(d) >= tol1 ? d : (d > 0 ? tol1 : -tol1));
        if ((s = neg_sigma(fr, u, &fu, err))) goto done;
        n++;
        if (fu <= fx) {
            if (u < x)
                b = x;
            else
                a = x;
            v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
        } else {
            if (u < x)
                a = u;
            else
                b = u;
            if (fu <= fw || w == x)
                v = w, fv = fw, w = u, fw = fu;
            else if (fu <= fv || v == x || v == w)
                v = u, fv = fu;
        }
    }
    *w_out = exp(x), *s_out = -fx;
    if (evals) *evals = n;
done:
    mlpv_freqresp_free(fr);
    return s;
}
