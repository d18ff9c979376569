/* The general complex-mode continuum from tables (SPEC "complex_modes"; seed paper Eqs.
 * 3-8): eigenvalues lambda_n and tabulated right and left eigenfunctions phi_n, psi_n,
 * normalised so that Eqs. (3)-(5) hold as written:
 *     q_n' = lambda_n q_n + conj(psi_n(zeta)) W / lambda_n,     w(x) = sum_n Re(phi_n(x) q_n).
 * With q_n = q^R_n + i q^I_n this is the real block [alpha -eta; eta alpha] of continuum.h
 * (the same real form mlpv_continuum_with_dampers builds), with
 *     bw = [Re g; Im g], g = conj(psi)/lambda      cw = [Re phi; -Im phi]
 *     cv = [Re(lambda phi); -Im(lambda phi)]      cx = [Re phi'; -Im phi'].
 * cv is the velocity without the feed-through Re(phi conj(psi)/lambda) W of the paper's
 * Sec. 3: mlpv_plant_create measures that term (cw . bw) and refuses a plant it would
 * matter in. The four real functions of each mode are not-a-knot cubic splines (spline.h).
 * The CSV reader is in the scenario layer (src/scenario/complex_modes_csv.c). */
#include "mlpv/continuum.h"
#include "spline.h"

#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define END_TOL 1e-3   /* |phi|, |psi| at the ends (supports), relative to their max */
#define MAX_MODES MLPV_COMPLEX_MODES_MAX

typedef struct {
    int n;
    double *x;         /* n knots */
    double *y, *s;     /* n x 4N values and spline slopes, column-major; column 4m + k holds
                          Re phi_m, Im phi_m, Re psi_m, Im psi_m for k = 0..3 */
    double *lre, *lim; /* N */
} cm_table;

static void cm_free(void *p)
{
    cm_table *t = p;
    if (!t) return;
    free(t->x);
    free(t->y);
    free(t->s);
    free(t->lre);
    free(t->lim);
    free(t);
}

static void eval(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx)
{
    const cm_table *t = c->impl;
    int N = c->nmodes, n = t->n;
    if (!(x >= 0 && x <= c->length)) { /* the extended domain: zero off the structure */
        for (int i = 0; i < 2 * N; i++) {
            if (bw) bw[i] = 0;
            if (cw) cw[i] = 0;
            if (cv) cv[i] = 0;
            if (cx) cx[i] = 0;
        }
        return;
    }
    mlpv_spline_at a = mlpv__spline_locate(n, t->x, x);
    for (int m = 0; m < N; m++) {
        double v[4], d[2];
        for (int k = 0; k < 4; k++) {
            const double *y = &t->y[(size_t)(4 * m + k) * n], *s = &t->s[(size_t)(4 * m + k) * n];
            v[k] = mlpv__spline_value(&a, y, s);
            if (k < 2) d[k] = mlpv__spline_deriv(&a, y, s);
        }
        double complex lam = t->lre[m] + I * t->lim[m];
        if (bw) {
            double complex g = conj(v[2] + I * v[3]) / lam;
            bw[m] = creal(g), bw[N + m] = cimag(g);
        }
        if (cw) cw[m] = v[0], cw[N + m] = -v[1];
        if (cv) {
            double complex lp = lam * (v[0] + I * v[1]);
            cv[m] = creal(lp), cv[N + m] = -cimag(lp);
        }
        if (cx) cx[m] = d[0], cx[N + m] = -d[1];
    }
}

/* |re + i im| of mode m's function (n x N column-major arrays) at its ends and largest. */
static void end_values(int n, int m, const double *re, const double *im, double *a0, double *a1,
                       double *amax)
{
    const double *r = &re[(size_t)m * n], *i = &im[(size_t)m * n];
    *amax = 0;
    for (int k = 0; k < n; k++)
        *amax = fmax(*amax, hypot(r[k], i[k]));
    *a0 = hypot(r[0], i[0]), *a1 = hypot(r[n - 1], i[n - 1]);
}

mlpv_status mlpv_continuum_complex_modes(int n, const double *x, int N, const double *lambda_re,
                                         const double *lambda_im, const double *phi_re,
                                         const double *phi_im, const double *psi_re,
                                         const double *psi_im, mlpv_continuum **out,
                                         mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    if (!x || !lambda_re || !lambda_im || !phi_re || !phi_im || !psi_re || !psi_im)
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (n < 4)
        return MLPV_FAIL(err, MLPV_EINVAL, "complex modes need a table of at least 4 rows (got %d)",
                         n);
    if (N < 1 || N > MAX_MODES)
        return MLPV_FAIL(err, MLPV_EINVAL, "complex modes need 1 to %d modes (got %d)", MAX_MODES,
                         N);
    if (x[0] != 0)
        return MLPV_FAIL(err, MLPV_EINVAL, "x must start at 0 (the left support), got %g", x[0]);
    for (int i = 1; i < n; i++)
        if (!isfinite(x[i]) || !(x[i] > x[i - 1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "x must increase: x[%d] = %g after %g", i, x[i],
                             x[i - 1]);
    for (int m = 0; m < N; m++) {
        if (!isfinite(lambda_re[m]) || !isfinite(lambda_im[m]))
            return MLPV_FAIL(err, MLPV_EINVAL, "mode %d: lambda is not finite", m + 1);
        if (!(lambda_re[m] < 0))
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "mode %d: Re lambda must be < 0 (got %g): every mode of the free "
                             "bridge must decay",
                             m + 1, lambda_re[m]);
        if (!(lambda_im[m] > 0))
            return MLPV_FAIL(err, MLPV_EINVAL,
                             "mode %d: Im lambda must be > 0 (got %g): each complex-conjugate "
                             "pair is given once, with Im > 0 (real eigenvalues are not supported)",
                             m + 1, lambda_im[m]);
    }
    const double *arr[4] = {phi_re, phi_im, psi_re, psi_im};
    static const char *const part[4] = {"Re phi", "Im phi", "Re psi", "Im psi"};
    size_t nN = (size_t)n * (size_t)N;
    for (int k = 0; k < 4; k++)
        for (size_t i = 0; i < nN; i++)
            if (!isfinite(arr[k][i]))
                return MLPV_FAIL(err, MLPV_EINVAL, "mode %d: %s at row %zu is not finite",
                                 (int)(i / (size_t)n) + 1, part[k], i % (size_t)n + 1);
    /* the ends are supports: a function that does not vanish there is a wrong column or
     * file, and a vehicle would meet a step where it enters */
    for (int m = 0; m < N; m++)
        for (int f = 0; f < 2; f++) {
            const char *nm = f ? "psi" : "phi";
            double a0, a1, amax;
            end_values(n, m, arr[2 * f], arr[2 * f + 1], &a0, &a1, &amax);
            if (amax == 0)
                return MLPV_FAIL(err, MLPV_EINVAL, "mode %d: %s is zero everywhere", m + 1, nm);
            if (a0 > END_TOL * amax || a1 > END_TOL * amax)
                return MLPV_FAIL(err, MLPV_EINVAL,
                                 "mode %d: %s does not vanish at the supports: |%s(0)| = %g, "
                                 "|%s(%g)| = %g (must be within %g of max |%s| = %g)",
                                 m + 1, nm, nm, a0, nm, x[n - 1], a1, END_TOL, nm, amax);
        }

    mlpv_status st = MLPV_OK;
    mlpv_continuum *c = calloc(1, sizeof *c);
    cm_table *t = calloc(1, sizeof *t);
    if (!c || !t) goto nomem;
    t->n = n;
    t->x = malloc(sizeof(double) * (size_t)n);
    t->y = malloc(sizeof(double) * 4 * nN);
    t->s = malloc(sizeof(double) * 4 * nN);
    t->lre = malloc(sizeof(double) * (size_t)N);
    t->lim = malloc(sizeof(double) * (size_t)N);
    c->a11 = malloc(sizeof(double) * (size_t)N);
    c->a12 = malloc(sizeof(double) * (size_t)N);
    c->a21 = malloc(sizeof(double) * (size_t)N);
    c->a22 = malloc(sizeof(double) * (size_t)N);
    if (!t->x || !t->y || !t->s || !t->lre || !t->lim || !c->a11 || !c->a12 || !c->a21 || !c->a22)
        goto nomem;
    memcpy(t->x, x, sizeof(double) * (size_t)n);
    memcpy(t->lre, lambda_re, sizeof(double) * (size_t)N);
    memcpy(t->lim, lambda_im, sizeof(double) * (size_t)N);
    for (int m = 0; m < N; m++) {
        for (int k = 0; k < 4; k++)
            memcpy(&t->y[(size_t)(4 * m + k) * n], &arr[k][(size_t)m * n], sizeof(double) * n);
        c->a11[m] = lambda_re[m], c->a12[m] = -lambda_im[m];
        c->a21[m] = lambda_im[m], c->a22[m] = lambda_re[m];
    }
    strcpy(c->model, "complex_modes");
    c->nmodes = N;
    c->length = x[n - 1];
    c->eval = eval;
    c->impl = t;
    c->free_impl = cm_free;
    int info = mlpv__spline_slopes(n, 4 * N, t->x, t->y, t->s);
    if (info == -100) goto nomem;
    if (info != 0) {
        st = MLPV_FAIL(err, MLPV_ENUMERIC, "spline system is singular (dgtsv info %d)", info);
        goto done;
    }
    *out = c;
    return MLPV_OK;
nomem:
    st = MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate complex modes of %d x %d", n, N);
done:
    if (c && !c->free_impl) cm_free(t);
    mlpv_continuum_free(c);
    return st;
}
