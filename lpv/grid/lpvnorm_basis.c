/* The Lyapunov matrix's basis functions (constant, the file's, piecewise-linear hats), the
 * rate-box vertices, and multilinear interpolation on the tensor grid. */
#include "lpvnorm_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define KNOT_TOL 1e-9 /* relative: a grid value this close to a knot sits on it */

int mlpv__lpvsys_corners(const mlpv_lpvsys *s, const double *rho, int *pt, double *w)
{
    int lo[MLPV_LPVSYS_MAX_PARAMS];
    double t[MLPV_LPVSYS_MAX_PARAMS];
    int np = s->nparams;
    for (int i = 0; i < np; i++) {
        const mlpv_lpvsys_param *p = &s->param[i];
        int c = p->count, j = 0;
        if (c == 1 || rho[i] <= p->values[0]) {
            lo[i] = 0, t[i] = 0;
            continue;
        }
        if (rho[i] >= p->values[c - 1]) {
            lo[i] = c - 2, t[i] = 1;
            continue;
        }
        while (j < c - 2 && rho[i] >= p->values[j + 1]) j++;
        lo[i] = j, t[i] = (rho[i] - p->values[j]) / (p->values[j + 1] - p->values[j]);
    }
    int n = 0;
    for (int m = 0; m < (1 << np); m++) {
        double wt = 1;
        int k = 0;
        for (int i = 0; i < np; i++) {
            int up = (m >> i) & 1;
            double f = up ? t[i] : 1 - t[i];
            if (up && s->param[i].count == 1) f = 0;
            wt *= f;
            k = k * s->param[i].count + lo[i] + (s->param[i].count > 1 ? up : 0);
        }
        if (wt == 0) continue;
        pt[n] = k, w[n] = wt, n++;
    }
    return n;
}

void mlpv__lpvsys_interp(const mlpv_lpvsys *s, const double *rho, double *A, double *B, double *C,
                         double *D)
{
    int pt[1 << MLPV_LPVSYS_MAX_PARAMS];
    double w[1 << MLPV_LPVSYS_MAX_PARAMS];
    int nc = mlpv__lpvsys_corners(s, rho, pt, w);
    size_t sz[4] = {(size_t)s->nx * s->nx, (size_t)s->nx * s->nu, (size_t)s->ny * s->nx,
                    (size_t)s->ny * s->nu};
    double *out[4] = {A, B, C, D};
    const double *in[4] = {s->A, s->B, s->C, s->D};
    for (int m = 0; m < 4; m++) {
        if (!out[m]) continue;
        memset(out[m], 0, sz[m] * sizeof(double));
        for (int c = 0; c < nc; c++)
            for (size_t e = 0; e < sz[m]; e++) out[m][e] += w[c] * in[m][(size_t)pt[c] * sz[m] + e];
    }
}

void mlpv__lpvn_basis_clear(mlpv__lpvn_basis *b)
{
    if (!b) return;
    free(b->keep), free(b->name);
    for (int i = 0; i < MLPV_LPVSYS_MAX_PARAMS; i++) free(b->knots[i]);
    memset(b, 0, sizeof *b);
}

static int bounded(const mlpv_lpvsys_param *p)
{
    return isfinite(p->rate[0]) && isfinite(p->rate[1]);
}

mlpv_status mlpv__lpvn_basis_make(const mlpv_lpvsys *s, const mlpv_lpvnorm_options *o,
                                  mlpv__lpvn_basis *b, char *note, size_t note_size,
                                  mlpv_error *err)
{
    memset(b, 0, sizeof *b);
    b->kind = o->basis, b->s = s, b->np = s->nparams;
    note[0] = 0;
    if (o->basis == MLPV_LPVNORM_CONSTANT) {
        b->nb = 1;
    } else if (o->basis == MLPV_LPVNORM_FILE_BASIS) {
        if (s->nbasis < 1)
            return MLPV_FAIL(err, MLPV_EINVAL, "the system has no basis functions");
        b->keep = malloc((size_t)s->nbasis * sizeof *b->keep);
        if (!b->keep) return MLPV_FAIL(err, MLPV_ENOMEM, "basis");
        size_t used = 0;
        for (int f = 0; f < s->nbasis; f++) {
            int drop = -1;
            for (int i = 0; i < s->nparams && drop < 0; i++) {
                if (bounded(&s->param[i])) continue;
                for (int k = 0; k < s->npoints && drop < 0; k++)
                    if (s->grad[((size_t)k * s->nparams + i) * s->nbasis + f] != 0) drop = i;
            }
            if (drop < 0) {
                b->keep[b->nb++] = f;
            } else if (used + 1 < note_size) {
                int w = snprintf(note + used, note_size - used, "%s%.31s (varies with '%.31s', "
                                 "whose rate is unbounded)", used ? ", " : "basis left out: ",
                                 s->bname[f], s->param[drop].name);
                if (w > 0) used += (size_t)w;
                if (used >= note_size) used = note_size - 1;
            }
        }
        if (b->nb == 0)
            return MLPV_FAIL(err, MLPV_EINVAL, "no basis function is left: every one varies with "
                             "a parameter whose rate is unbounded");
    } else {
        if (o->knots < 2 || o->knots > 1000)
            return MLPV_FAIL(err, MLPV_EINVAL, "knots %d (2 to 1000 allowed)", o->knots);
        long nb = 1;
        for (int i = 0; i < s->nparams; i++) {
            const mlpv_lpvsys_param *p = &s->param[i];
            int K = !bounded(p) || p->count == 1 ? 1
                    : p->rate[0] == 0 && p->rate[1] == 0 ? p->count
                    : o->knots < p->count ? o->knots : p->count;
            b->K[i] = K;
            if (!(b->knots[i] = malloc((size_t)K * sizeof(double))))
                return MLPV_FAIL(err, MLPV_ENOMEM, "knots");
            for (int j = 0; j < K; j++)
                b->knots[i][j] = K == p->count ? p->values[j]
                                 : j == K - 1  ? p->values[p->count - 1]
                                               : p->values[0] + j * (p->values[p->count - 1] -
                                                                     p->values[0]) / (K - 1);
            nb *= K;
            if (nb > MLPV_LPVSYS_MAX_BASIS)
                return MLPV_FAIL(err, MLPV_EINVAL, "the piecewise-linear basis has more than %d "
                                 "functions: fewer knots", MLPV_LPVSYS_MAX_BASIS);
        }
        b->nb = (int)nb;
    }
    if (!(b->name = calloc((size_t)b->nb, sizeof *b->name))) return MLPV_FAIL(err, MLPV_ENOMEM, "basis");
    for (int f = 0; f < b->nb; f++) {
        if (o->basis == MLPV_LPVNORM_CONSTANT) snprintf(b->name[f], MLPV_NAME_LEN, "1");
        else if (o->basis == MLPV_LPVNORM_FILE_BASIS) memcpy(b->name[f], s->bname[b->keep[f]], MLPV_NAME_LEN);
        else {
            char buf[64] = "hat";
            size_t used = 3;
            int idx[MLPV_LPVSYS_MAX_PARAMS];
            for (int i = s->nparams - 1, r = f; i >= 0; i--) idx[i] = r % b->K[i], r /= b->K[i];
            for (int i = 0; i < s->nparams && used < sizeof buf; i++) {
                int w = snprintf(buf + used, sizeof buf - used, "%c%d", i ? ',' : '[', idx[i] + 1);
                if (w > 0) used += (size_t)w;
            }
            if (used + 1 < sizeof buf) buf[used] = ']', buf[used + 1] = 0;
            snprintf(b->name[f], MLPV_NAME_LEN, "%.31s", buf);
        }
    }
    return MLPV_OK;
}

/* Hats on knots t[0..K-1] at x: value h[K], one-sided slopes d[2][K]; returns the sides. */
static int hats(const double *t, int K, double x, double *h, double *d)
{
    memset(h, 0, (size_t)K * sizeof *h), memset(d, 0, 2 * (size_t)K * sizeof *d);
    if (K == 1) {
        h[0] = 1;
        return 1;
    }
    int j = 0;
    while (j < K - 2 && x >= t[j + 1]) j++;
    double len = t[j + 1] - t[j], lam = (x - t[j]) / len, tol = KNOT_TOL;
    if (lam < tol) lam = 0;
    if (lam > 1 - tol) lam = 1;
    if (lam < 0) lam = 0;
    h[j] = 1 - lam, h[j + 1] = lam;
    d[j] = -1 / len, d[j + 1] = 1 / len;
    if (lam == 0 && j > 0) { /* on interior knot j: the left slope too */
        double l2 = t[j] - t[j - 1];
        d[K + j - 1] = -1 / l2, d[K + j] = 1 / l2;
        return 2;
    }
    if (lam == 1 && j + 1 < K - 1) { /* on interior knot j + 1 from the left: the right slope */
        double l2 = t[j + 2] - t[j + 1];
        d[K + j + 1] = -1 / l2, d[K + j + 2] = 1 / l2;
        return 2;
    }
    return 1;
}

/* The file's basis at rho: cubic Hermite interpolation from the values and gradients at the
 * corners of rho's cell, per parameter h00, h01 (values) and h10, h11 (slopes), combined as
 * the tensor product without cross-derivative terms (the file has none). At a grid point it
 * returns the file's values; along one parameter it is the exact cubic through both ends
 * (so a polynomial basis of degree <= 3 in each parameter is reproduced), and its gradient
 * is the interpolant's own, consistent with the values. */
static void file_basis_hermite(const mlpv__lpvn_basis *b, const double *rho, double *val,
                               double *grad)
{
    const mlpv_lpvsys *s = b->s;
    int np = b->np, nb = b->nb, lo[MLPV_LPVSYS_MAX_PARAMS];
    double H0[MLPV_LPVSYS_MAX_PARAMS][2], H1[MLPV_LPVSYS_MAX_PARAMS][2]; /* weights */
    double dH0[MLPV_LPVSYS_MAX_PARAMS][2], dH1[MLPV_LPVSYS_MAX_PARAMS][2]; /* d/drho */
    double len[MLPV_LPVSYS_MAX_PARAMS];
    for (int i = 0; i < np; i++) {
        const mlpv_lpvsys_param *p = &s->param[i];
        int c = p->count, j = 0;
        double t = 0;
        if (c > 1) {
            while (j < c - 2 && rho[i] >= p->values[j + 1]) j++;
            len[i] = p->values[j + 1] - p->values[j];
            t = (rho[i] - p->values[j]) / len[i];
            t = t < 0 ? 0 : t > 1 ? 1 : t;
        } else {
            len[i] = 1;
        }
        lo[i] = j;
        double t2 = t * t, t3 = t2 * t, L = len[i];
        H0[i][0] = 2 * t3 - 3 * t2 + 1, H0[i][1] = -2 * t3 + 3 * t2;
        H1[i][0] = L * (t3 - 2 * t2 + t), H1[i][1] = L * (t3 - t2);
        dH0[i][0] = (6 * t2 - 6 * t) / L, dH0[i][1] = (-6 * t2 + 6 * t) / L;
        dH1[i][0] = 3 * t2 - 4 * t + 1, dH1[i][1] = 3 * t2 - 2 * t;
        if (c == 1) H0[i][1] = H1[i][0] = H1[i][1] = dH0[i][0] = dH0[i][1] = dH1[i][0] = dH1[i][1] = 0;
    }
    memset(val, 0, (size_t)nb * sizeof *val);
    for (int m = 0; m < (1 << np); m++) {
        int k = 0, skip = 0, cr[MLPV_LPVSYS_MAX_PARAMS];
        for (int i = 0; i < np; i++) {
            cr[i] = (m >> i) & 1;
            if (cr[i] && s->param[i].count == 1) skip = 1;
            k = k * s->param[i].count + lo[i] + cr[i];
        }
        if (skip) continue;
        const double *f = s->basis + (size_t)k * s->nbasis;
        const double *g = s->grad + (size_t)k * np * s->nbasis;
        for (int q = 0; q < nb; q++) {
            int src = b->keep[q];
            double pv = 1; /* the value term */
            for (int i = 0; i < np; i++) pv *= H0[i][cr[i]];
            val[q] += pv * f[src];
            for (int i = 0; i < np; i++) { /* the slope terms, one per parameter */
                double ps = H1[i][cr[i]];
                for (int j = 0; j < np; j++)
                    if (j != i) ps *= H0[j][cr[j]];
                val[q] += ps * g[(size_t)i * s->nbasis + src];
            }
            for (int d = 0; d < np; d++) { /* d/drho_d of both */
                double gv = dH0[d][cr[d]];
                for (int j = 0; j < np; j++)
                    if (j != d) gv *= H0[j][cr[j]];
                double acc = gv * f[src];
                for (int i = 0; i < np; i++) {
                    double ps = i == d ? dH1[d][cr[d]] : H1[i][cr[i]] * dH0[d][cr[d]];
                    for (int j = 0; j < np; j++)
                        if (j != i && j != d) ps *= H0[j][cr[j]];
                    acc += ps * g[(size_t)i * s->nbasis + src];
                }
                grad[(d * 2) * nb + q] += acc;
            }
        }
    }
}

void mlpv__lpvn_basis_eval(const mlpv__lpvn_basis *b, const double *rho, double *val, double *grad,
                           int *nsides)
{
    int np = b->np, nb = b->nb;
    memset(grad, 0, (size_t)np * 2 * nb * sizeof *grad);
    for (int i = 0; i < np; i++) nsides[i] = 1;
    if (b->kind == MLPV_LPVNORM_CONSTANT) {
        val[0] = 1;
        return;
    }
    if (b->kind == MLPV_LPVNORM_FILE_BASIS) {
        file_basis_hermite(b, rho, val, grad);
        return;
    }
    double h[MLPV_LPVSYS_MAX_PARAMS][MLPV_LPVSYS_MAX_BASIS];
    double d[MLPV_LPVSYS_MAX_PARAMS][2 * MLPV_LPVSYS_MAX_BASIS];
    for (int i = 0; i < np; i++) nsides[i] = hats(b->knots[i], b->K[i], rho[i], h[i], d[i]);
    for (int f = 0; f < nb; f++) {
        int idx[MLPV_LPVSYS_MAX_PARAMS];
        for (int i = np - 1, r = f; i >= 0; i--) idx[i] = r % b->K[i], r /= b->K[i];
        double v = 1;
        for (int i = 0; i < np; i++) v *= h[i][idx[i]];
        val[f] = v;
        for (int i = 0; i < np; i++)
            for (int sd = 0; sd < nsides[i]; sd++) {
                double g = d[i][sd * b->K[i] + idx[i]];
                for (int l = 0; l < np; l++)
                    if (l != i) g *= h[l][idx[l]];
                grad[(i * 2 + sd) * nb + f] = g;
            }
    }
}

int mlpv__lpvn_rate_terms(const mlpv__lpvn_basis *b, const double *grad, const int *nsides,
                          double *coef)
{
    const mlpv_lpvsys *s = b->s;
    int np = b->np, nb = b->nb, nv[MLPV_LPVSYS_MAX_PARAMS], ncombo = 1;
    for (int i = 0; i < np; i++) {
        const mlpv_lpvsys_param *p = &s->param[i];
        nv[i] = bounded(p) && p->rate[0] < p->rate[1] ? 2 : 1;
        ncombo *= nv[i] * nsides[i];
    }
    for (int c = 0; c < ncombo; c++) {
        double *cf = coef + (size_t)c * nb;
        memset(cf, 0, (size_t)nb * sizeof *cf);
        for (int i = np - 1, r = c; i >= 0; i--) {
            int per = nv[i] * nsides[i], q = r % per, vtx = q % nv[i], sd = q / nv[i];
            r /= per;
            const mlpv_lpvsys_param *p = &s->param[i];
            double rate = bounded(p) ? p->rate[vtx] : 0; /* unbounded: P does not depend on it */
            if (rate == 0) continue;
            for (int f = 0; f < nb; f++) cf[f] += rate * grad[(i * 2 + sd) * nb + f];
        }
    }
    return ncombo;
}
