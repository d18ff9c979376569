/* Non-self-adjoint continuum: a real-mode beam plus discrete dampers to ground (see
 * dampers.h). In the Galerkin coordinates of the base's undamped, mass-normalised modes,
 *     q'' + (C_p + sum_d c_d phi(x_d) phi(x_d)^T) q' + Omega^2 q = phi(zeta) W,
 * i.e. z' = A z + [0; phi(zeta)] W with z = [q; q']. With right and left eigenvectors
 * v_n, u_n of A (u_n^H v_n = 1) and z = sum_n v_n eta_n, each complex pair obeys
 *     eta_n' = lambda_n eta_n + f_n W,  f_n = u_n^H [0; phi(zeta)],
 * and contributes 2 Re(r_n eta_n) to w(x), r_n = phi(x)^T v_n(q part). With
 * eta_n = a + i b this is the real block [alpha -eta; eta alpha] of continuum.h, with
 * bw = [Re f; Im f], cw = [2 Re r; -2 Im r] (cv, cx likewise from the velocity part of
 * v_n and from phi'). A pair of real (overdamped) eigenvalues makes a diagonal block. */
#include "mlpv/dampers.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"

typedef struct {
    mlpv_continuum *base;
    int N, Ng;
    /* N x Ng row-major coefficient rows over the base's phi_k (or phi'_k for cx):
     * block n first half (row n) and second half (row N + n) */
    double *Pf, *Pw, *Pv; /* 2N x Ng each */
    double *phi, *dphi;   /* Ng scratch per eval: not thread-safe, so allocated per call */
} damped;

static void damped_free(void *impl)
{
    damped *d = impl;
    if (!d) return;
    mlpv_continuum_free(d->base);
    free(d->Pf), free(d->Pw), free(d->Pv);
    free(d);
}

static void eval(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx)
{
    const damped *d = c->impl;
    int N = d->N, Ng = d->Ng;
    double stackbuf[4 * 256], *buf = stackbuf, *heap = NULL;
    if (4 * Ng > 4 * 256) {
        heap = malloc(4 * (size_t)Ng * sizeof(double));
        if (!heap) { /* cannot evaluate: report no coupling rather than garbage */
            for (int i = 0; i < 2 * N; i++) {
                if (bw) bw[i] = NAN;
                if (cw) cw[i] = NAN;
                if (cv) cv[i] = NAN;
                if (cx) cx[i] = NAN;
            }
            return;
        }
        buf = heap;
    }
    double *w = buf, *sl = buf + 2 * Ng; /* base cw = [phi; 0], cx = [phi'; 0] */
    d->base->eval(d->base, x, NULL, w, NULL, sl);
    for (int r = 0; r < 2 * N; r++) {
        const double *pf = d->Pf + (size_t)r * Ng, *pw = d->Pw + (size_t)r * Ng;
        const double *pv = d->Pv + (size_t)r * Ng;
        double sf = 0, sw = 0, sv = 0, sx = 0;
        for (int k = 0; k < Ng; k++) {
            sf += pf[k] * w[k], sw += pw[k] * w[k], sv += pv[k] * w[k], sx += pw[k] * sl[k];
        }
        if (bw) bw[r] = sf;
        if (cw) cw[r] = sw;
        if (cv) cv[r] = sv;
        if (cx) cx[r] = sx;
    }
    free(heap);
}

typedef struct {
    double re, im;
    int col;  /* first column in dgeev's VR/VL */
    int real; /* 1 for a real eigenvalue */
} eigsel;

static int cmp_mod(const void *a, const void *b)
{
    const eigsel *x = a, *y = b;
    double mx = hypot(x->re, x->im), my = hypot(y->re, y->im);
    if (mx != my) return (mx > my) - (mx < my);
    return (x->col > y->col) - (x->col < y->col);
}

/* Galerkin model on `base` (Ng real modes) reduced to nkeep blocks; fills lam (2 nkeep:
 * the eigenvalue of each block's first and second row) and, when d is not NULL, the
 * coefficient rows. */
static mlpv_status reduce(const mlpv_continuum *base, int nd, const double *xd, const double *cd,
                          int nkeep, double *lam_re, double *lam_im, damped *d, mlpv_error *err)
{
    int Ng = base->nmodes, n = 2 * Ng, info = 0, lwork = -1;
    mlpv_status s = MLPV_OK;
    for (int k = 0; k < Ng; k++)
        if (base->a11[k] != 0 || base->a12[k] != 1)
            return MLPV_FAIL(err, MLPV_EINVAL, "the base of a damped continuum must have real modes");
    double *A = calloc((size_t)n * n, sizeof *A), *wr = malloc((size_t)n * sizeof *wr);
    double *wi = malloc((size_t)n * sizeof *wi), *VL = malloc((size_t)n * n * sizeof *VL);
    double *VR = malloc((size_t)n * n * sizeof *VR), *phi = calloc(2 * (size_t)Ng, sizeof *phi);
    eigsel *sel = malloc((size_t)n * sizeof *sel);
    double *work = NULL, q;
    if (!A || !wr || !wi || !VL || !VR || !phi || !sel) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "damped continuum with %d modes", Ng);
        goto done;
    }
#define AA(i, j) A[(size_t)(i) + (size_t)(j) * (size_t)n]
    for (int k = 0; k < Ng; k++) {
        AA(k, Ng + k) = 1;
        AA(Ng + k, k) = base->a21[k];
        AA(Ng + k, Ng + k) = base->a22[k];
    }
    for (int e = 0; e < nd; e++) { /* damper e: -c phi(x) phi(x)^T on the velocities */
        base->eval(base, xd[e], NULL, phi, NULL, NULL);
        for (int i = 0; i < Ng; i++)
            for (int j = 0; j < Ng; j++) AA(Ng + i, Ng + j) -= cd[e] * phi[i] * phi[j];
    }
#undef AA
    dgeev_("V", "V", &n, A, &n, wr, wi, VL, &n, VR, &n, &q, &lwork, &info);
    lwork = (int)q;
    work = malloc((size_t)(lwork > 1 ? lwork : 1) * sizeof *work);
    if (!work) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "eigenvalue workspace");
        goto done;
    }
    dgeev_("V", "V", &n, A, &n, wr, wi, VL, &n, VR, &n, work, &lwork, &info);
    if (info != 0) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC, "dgeev failed on the damped Galerkin model (info %d)", info);
        goto done;
    }
    int ns = 0;
    for (int j = 0; j < n; j++) {
        if (wi[j] > 0) sel[ns++] = (eigsel){wr[j], wi[j], j, 0}, j++; /* pair j, j+1 */
        else if (wi[j] == 0) sel[ns++] = (eigsel){wr[j], 0, j, 1};
    }
    qsort(sel, (size_t)ns, sizeof *sel, cmp_mod);
    /* blocks: a complex pair each, or two real eigenvalues together */
    int blk = 0, pend = -1;
    for (int i = 0; i < ns && blk < nkeep; i++) {
        int rows[2], cols[2], nreal = 0;
        if (sel[i].real) {
            if (pend < 0) {
                pend = i;
                continue;
            }
            rows[0] = pend, rows[1] = i, nreal = 2, pend = -1;
        } else {
            rows[0] = rows[1] = i;
        }
        cols[0] = sel[rows[0]].col, cols[1] = sel[rows[1]].col;
        for (int h = 0; h < 2; h++) {
            lam_re[h * nkeep + blk] = sel[rows[h]].re;
            lam_im[h * nkeep + blk] = nreal ? 0 : (h ? -sel[rows[h]].im : sel[rows[h]].im);
        }
        if (d) {
            double *fa = d->Pf + (size_t)blk * Ng, *fb = d->Pf + (size_t)(nkeep + blk) * Ng;
            double *wa = d->Pw + (size_t)blk * Ng, *wb = d->Pw + (size_t)(nkeep + blk) * Ng;
            double *va = d->Pv + (size_t)blk * Ng, *vb = d->Pv + (size_t)(nkeep + blk) * Ng;
            if (!nreal) { /* complex pair: v = VR[:,c] + i VR[:,c+1], u likewise from VL */
                int c0 = cols[0];
                const double *vr = VR + (size_t)c0 * n, *vi = VR + (size_t)(c0 + 1) * n;
                const double *ur = VL + (size_t)c0 * n, *ui = VL + (size_t)(c0 + 1) * n;
                double complex dd = 0;
                for (int k = 0; k < n; k++) dd += conj(ur[k] + I * ui[k]) * (vr[k] + I * vi[k]);
                double complex sc = 1.0 / conj(dd); /* u <- u / conj(u^H v) */
                for (int k = 0; k < Ng; k++) {
                    double complex u = (ur[Ng + k] + I * ui[Ng + k]) * sc, f = conj(u);
                    fa[k] = creal(f), fb[k] = cimag(f);
                    wa[k] = 2 * vr[k], wb[k] = -2 * vi[k];
                    va[k] = 2 * vr[Ng + k], vb[k] = -2 * vi[Ng + k];
                }
            } else { /* two real modes: eta_h' = lambda_h eta_h + f_h W, w += r_h eta_h */
                for (int h = 0; h < 2; h++) {
                    const double *v = VR + (size_t)cols[h] * n, *u = VL + (size_t)cols[h] * n;
                    double dd = 0;
                    for (int k = 0; k < n; k++) dd += u[k] * v[k];
                    double *f = h ? fb : fa, *w = h ? wb : wa, *vv = h ? vb : va;
                    for (int k = 0; k < Ng; k++)
                        f[k] = u[Ng + k] / dd, w[k] = v[k], vv[k] = v[Ng + k];
                }
            }
        }
        blk++;
    }
    if (blk < nkeep)
        s = MLPV_FAIL(err, MLPV_ENUMERIC,
                      "only %d of %d modes could be kept (an unpaired overdamped mode?)", blk, nkeep);
done:
    free(A), free(wr), free(wi), free(VL), free(VR), free(phi), free(sel), free(work);
    return s;
}

mlpv_status mlpv_continuum_with_dampers(mlpv_continuum_factory make_base, void *ctx, int nd,
                                        const double *x, const double *c, int nkeep,
                                        int max_basis, mlpv_continuum **out, int *basis_used,
                                        mlpv_error *err)
{
    if (!make_base || !out || (nd > 0 && (!x || !c)))
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    *out = NULL;
    if (nd < 0 || nkeep < 1 || max_basis < nkeep)
        return MLPV_FAIL(err, MLPV_EINVAL, "need nd >= 0, nkeep >= 1 and max_basis >= nkeep");
    for (int e = 0; e < nd; e++)
        if (!isfinite(x[e]) || !isfinite(c[e]) || c[e] < 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "damper %d: x must be finite and c >= 0", e + 1);
    mlpv_status s = MLPV_OK;
    mlpv_continuum *base = NULL, *res = NULL;
    damped *d = NULL;
    size_t m2 = 2 * (size_t)nkeep;
    double *re = malloc(m2 * sizeof *re), *im = malloc(m2 * sizeof *im);
    double *re0 = malloc(m2 * sizeof *re0), *im0 = malloc(m2 * sizeof *im0);
    if (!re || !im || !re0 || !im0) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "eigenvalues");
        goto done;
    }
    int Ng = 2 * nkeep <= max_basis ? 2 * nkeep : nkeep, converged = 0;
    double change = INFINITY;
    for (int first = 1;; first = 0) {
        mlpv_continuum_free(base);
        base = NULL;
        if ((s = make_base(ctx, Ng, &base, err))) goto done;
        for (int e = 0; e < nd; e++)
            if (x[e] < 0 || x[e] > base->length) {
                s = MLPV_FAIL(err, MLPV_EINVAL, "damper %d: x = %g is outside [0, %g]", e + 1, x[e],
                              base->length);
                goto done;
            }
        if ((s = reduce(base, nd, x, c, nkeep, re, im, NULL, err))) goto done;
        if (!first) {
            change = 0;
            for (size_t i = 0; i < m2; i++)
                change = fmax(change, hypot(re[i] - re0[i], im[i] - im0[i]) / hypot(re[i], im[i]));
            if (change < 1e-6) {
                converged = 1;
                break;
            }
        }
        if (2 * Ng > max_basis) break; /* only full doublings are compared */
        memcpy(re0, re, m2 * sizeof *re), memcpy(im0, im, m2 * sizeof *im);
        Ng *= 2;
    }
    if (!converged && nd > 0 && !isfinite(change)) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC,
                      "the damped modes did not converge: a basis of at most %d modes allows no "
                      "doubling from %d (needs max_basis >= %d)", max_basis, Ng, 4 * nkeep);
        goto done;
    }
    if (!converged && nd > 0) {
        s = MLPV_FAIL(err, MLPV_ENUMERIC,
                      "the damped modes did not converge: eigenvalues still change by %.1e with "
                      "%d basis modes (raise the basis or keep fewer modes)", change, Ng);
        goto done;
    }
    res = calloc(1, sizeof *res);
    d = calloc(1, sizeof *d);
    if (!res || !d) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "damped continuum");
        goto done;
    }
    d->N = nkeep, d->Ng = Ng;
    d->Pf = malloc(m2 * (size_t)Ng * sizeof(double));
    d->Pw = malloc(m2 * (size_t)Ng * sizeof(double));
    d->Pv = malloc(m2 * (size_t)Ng * sizeof(double));
    res->a11 = malloc((size_t)nkeep * sizeof(double));
    res->a12 = malloc((size_t)nkeep * sizeof(double));
    res->a21 = malloc((size_t)nkeep * sizeof(double));
    res->a22 = malloc((size_t)nkeep * sizeof(double));
    if (!d->Pf || !d->Pw || !d->Pv || !res->a11 || !res->a12 || !res->a21 || !res->a22) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "damped continuum");
        goto done;
    }
    if ((s = reduce(base, nd, x, c, nkeep, re, im, d, err))) goto done;
    for (int b = 0; b < nkeep; b++) {
        if (im[b] != 0) { /* [alpha -eta; eta alpha] */
            res->a11[b] = re[b], res->a12[b] = -im[b], res->a21[b] = im[b], res->a22[b] = re[b];
        } else { /* diag(lambda_1, lambda_2) */
            res->a11[b] = re[b], res->a12[b] = 0, res->a21[b] = 0, res->a22[b] = re[nkeep + b];
        }
    }
    snprintf(res->model, sizeof res->model, "%.20s+dampers", base->model);
    res->nmodes = nkeep;
    res->length = base->length, res->midspan = base->midspan;
    res->eval = eval;
    d->base = base;
    base = NULL;
    res->impl = d;
    res->free_impl = damped_free;
    d = NULL;
    if (basis_used) *basis_used = Ng;
    *out = res;
    res = NULL;
done:
    if (d) free(d->Pf), free(d->Pw), free(d->Pv), free(d);
    mlpv_continuum_free(res);
    mlpv_continuum_free(base);
    free(re), free(im), free(re0), free(im0);
    return s;
}
