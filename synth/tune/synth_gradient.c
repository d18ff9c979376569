/* Gradients of the frozen norms for gradient algorithms: H-infinity (the minimax form of
 * hinf_max) and H2 (h2_mean). At grid point k the norm is sigma_max(G_k(j w_k)), w_k its peak
 * frequency; the peak is stationary in w, so (Danskin) with the singular vectors u, v of
 * that singular value
 *     d sigma / d p = Re(u^H dG v),   dG = dC R B + C R dA R B + C R dB + dD,
 *     R = (j w I - A)^-1,
 * i.e. Re(u^H dC z + y^H dA z + y^H dB v + u^H dD v) with z = R B v, y = R^H C^H u: one
 * complex LU per point. The matrices' derivatives are central differences of the closed
 * loop's frozen matrices, which cost no norm: exact to rounding for the active laws (affine
 * in their gains), O(h^2) for passive keys. This replaces n + 1 full evaluations (every
 * norm recomputed) per gradient by one.
 * H2: J^2 = tr(C P C') with A P + P A' + B B' = 0 and the observability Gramian Q
 * (A' Q + Q A + C' C = 0) give
 *     d J^2 = 2 tr(dC P C') + 2 tr(Q dA P) + 2 tr(Q dB B'),   dJ = d J^2 / (2 J)
 * (D = 0 where J is finite): two Lyapunov solves per point. */
#include "synth_impl.h"

#include "mlpv/analyze.h"
#include "mlpv/lyap.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lapack.h"

typedef double _Complex cplx;

/* Per point: the singular vectors and the two solves. */
typedef struct {
    int ok;
    cplx *u, *v, *y, *z; /* H-infinity: ny, nu, nx, nx */
    double J;            /* H2: the norm, and P C' (nx x ny), P Q (nx x nx), Q B (nx x nu) */
    mlpv_mat PC, PQ, QB;
} point;

/* H2 of point p: the Gramians' products (ok = 0 where J is not finite and positive). */
static mlpv_status h2_prep(const mlpv_ss *s, double J, point *pt, mlpv_error *err)
{
    int n = s->nx;
    mlpv_mat BB = {0}, CC = {0}, P = {0}, Q = {0};
    mlpv_status st = MLPV_OK;
    pt->ok = 0, pt->J = J;
    if (!(isfinite(J) && J > 0) || n == 0) return MLPV_OK;
    mlpv_error e;
    if ((st = mlpv_mat_alloc(&BB, n, n, err)) || (st = mlpv_mat_alloc(&CC, n, n, err)) ||
        (st = mlpv_mat_gemm('N', 'T', 1.0, &s->B, &s->B, 0.0, &BB, err)) ||
        (st = mlpv_mat_gemm('T', 'N', 1.0, &s->C, &s->C, 0.0, &CC, err)))
        goto done;
    if (mlpv_lyap_solve('N', &s->A, &BB, &P, &e) || mlpv_lyap_solve('T', &s->A, &CC, &Q, &e))
        goto done; /* (nearly) singular: no gradient at this point */
    if ((st = mlpv_mat_alloc(&pt->PC, n, s->ny, err)) || (st = mlpv_mat_alloc(&pt->PQ, n, n, err)) ||
        (st = mlpv_mat_alloc(&pt->QB, n, s->nu, err)) ||
        (st = mlpv_mat_gemm('N', 'T', 1.0, &P, &s->C, 0.0, &pt->PC, err)) ||
        (st = mlpv_mat_gemm('N', 'N', 1.0, &P, &Q, 0.0, &pt->PQ, err)) ||
        (st = mlpv_mat_gemm('N', 'N', 1.0, &Q, &s->B, 0.0, &pt->QB, err)))
        goto done;
    pt->ok = 1;
done:
    mlpv_mat_clear(&BB), mlpv_mat_clear(&CC), mlpv_mat_clear(&P), mlpv_mat_clear(&Q);
    return st;
}

/* dJ from the differenced matrices (dM = (Mp - Mm) / h). */
static double dj(const point *pt, const mlpv_ss *p, const mlpv_ss *m, double h)
{
    int nx = p->nx, nu = p->nu, ny = p->ny;
    double acc = 0;
    for (int q = 0; q < nx; q++)
        for (int i = 0; i < ny; i++) /* tr(dC P C') */
            acc += (MLPV_AT(&p->C, i, q) - MLPV_AT(&m->C, i, q)) * MLPV_AT(&pt->PC, q, i);
    for (int j = 0; j < nx; j++)
        for (int i = 0; i < nx; i++) /* tr(Q dA P) = tr(dA P Q) */
            acc += (MLPV_AT(&p->A, i, j) - MLPV_AT(&m->A, i, j)) * MLPV_AT(&pt->PQ, j, i);
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < nx; i++) /* tr(Q dB B') = tr(B' Q dB) */
            acc += (MLPV_AT(&p->B, i, j) - MLPV_AT(&m->B, i, j)) * MLPV_AT(&pt->QB, i, j);
    return 2 * acc / h / (2 * pt->J);
}

static mlpv_status frozen_at(const mlpv_plant *closed, const mlpv_lpv_channels *ch, const double *zeta,
                             const double *zd, mlpv_ss *sys, mlpv_error *err)
{
    memset(sys, 0, sizeof *sys);
    return mlpv_lpv_frozen(closed, ch, zeta, zd, sys, err);
}

/* u, v, y, z of point k at frequency w (rad/s; +INFINITY: G = D, y = z = 0). */
static mlpv_status vectors(const mlpv_ss *s, double w, point *pt, mlpv_error *err)
{
    int nx = s->nx, nu = s->nu, ny = s->ny, info = 0;
    cplx *M = NULL, *X = NULL, *G = NULL, *U = NULL, *VT = NULL, *work = NULL;
    int *ipiv = NULL;
    double *sv = NULL, *rwork = NULL;
    mlpv_status st = MLPV_OK;
    int mn = nu < ny ? nu : ny, lwork = 4 * (nu + ny) + 64;
    M = calloc((size_t)nx * nx + 1, sizeof *M), X = calloc((size_t)nx * nu + 1, sizeof *X);
    G = calloc((size_t)ny * nu, sizeof *G), U = calloc((size_t)ny * ny, sizeof *U);
    VT = calloc((size_t)nu * nu, sizeof *VT), work = calloc((size_t)lwork, sizeof *work);
    ipiv = calloc((size_t)nx + 1, sizeof *ipiv), sv = calloc((size_t)mn + 1, sizeof *sv);
    rwork = calloc(5 * (size_t)mn + 1, sizeof *rwork);
    if (!M || !X || !G || !U || !VT || !work || !ipiv || !sv || !rwork) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "norm gradient");
        goto done;
    }
    int fin = isfinite(w) && nx > 0;
    if (fin) {
        for (int j = 0; j < nx; j++)
            for (int i = 0; i < nx; i++) M[i + (size_t)j * nx] = (i == j ? I * w : 0) - MLPV_AT(&s->A, i, j);
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < nx; i++) X[i + (size_t)j * nx] = MLPV_AT(&s->B, i, j);
        zgetrf_(&nx, &nx, M, &nx, ipiv, &info);
        if (!info) zgetrs_("N", &nx, &nu, M, &nx, ipiv, X, &nx, &info);
        if (info) goto singular;
    }
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < ny; i++) {
            cplx g = MLPV_AT(&s->D, i, j);
            for (int q = 0; fin && q < nx; q++) g += MLPV_AT(&s->C, i, q) * X[q + (size_t)j * nx];
            G[i + (size_t)j * ny] = g;
        }
    zgesvd_("A", "A", &ny, &nu, G, &ny, sv, U, &ny, VT, &nu, work, &lwork, rwork, &info);
    if (info) goto singular;
    for (int i = 0; i < ny; i++) pt->u[i] = U[i];
    for (int j = 0; j < nu; j++) pt->v[j] = conj(VT[(size_t)j * nu]); /* first row of V^H */
    for (int q = 0; q < nx; q++) {
        cplx zq = 0, yq = 0;
        for (int j = 0; fin && j < nu; j++) zq += X[q + (size_t)j * nx] * pt->v[j];
        for (int i = 0; fin && i < ny; i++) yq += MLPV_AT(&s->C, i, q) * pt->u[i]; /* C^H u (C real) */
        pt->z[q] = zq, pt->y[q] = yq;
    }
    if (fin) {
        int one = 1;
        zgetrs_("C", &nx, &one, M, &nx, ipiv, pt->y, &nx, &info); /* y = M^-H C^H u */
        if (info) goto singular;
    }
    pt->ok = 1;
    goto done;
singular:
    pt->ok = 0; /* a pole on the axis: no gradient here (the point is unstable or failed) */
done:
    free(M), free(X), free(G), free(U), free(VT), free(work), free(ipiv), free(sv), free(rwork);
    return st;
}

/* Re(u^H dC z + y^H dA z + y^H dB v + u^H dD v) with dM = (Mp - Mm) / h. */
static double dsigma(const point *pt, const mlpv_ss *p, const mlpv_ss *m, double h)
{
    int nx = p->nx, nu = p->nu, ny = p->ny;
    cplx acc = 0;
    for (int j = 0; j < nx; j++)
        for (int i = 0; i < nx; i++) {
            double d = MLPV_AT(&p->A, i, j) - MLPV_AT(&m->A, i, j);
            if (d != 0) acc += conj(pt->y[i]) * d * pt->z[j];
        }
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < nx; i++) {
            double d = MLPV_AT(&p->B, i, j) - MLPV_AT(&m->B, i, j);
            if (d != 0) acc += conj(pt->y[i]) * d * pt->v[j];
        }
    for (int j = 0; j < nx; j++)
        for (int i = 0; i < ny; i++) {
            double d = MLPV_AT(&p->C, i, j) - MLPV_AT(&m->C, i, j);
            if (d != 0) acc += conj(pt->u[i]) * d * pt->z[j];
        }
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < ny; i++) {
            double d = MLPV_AT(&p->D, i, j) - MLPV_AT(&m->D, i, j);
            if (d != 0) acc += conj(pt->u[i]) * d * pt->v[j];
        }
    return creal(acc) / h;
}

static mlpv_status close_at(const mlpv_plant *open, const mlpv_tune_spec *spec, const double *x,
                            mlpv_controller *k, mlpv_plant **closed, mlpv_error *err)
{
    *k = spec->k;
    memcpy(k->value, x, (size_t)k->np * sizeof *x);
    return mlpv_synth_close(open, k, closed, err);
}

mlpv_status mlpv__synth_norm_gradient(const mlpv_plant *open, const mlpv_tune_spec *spec, const double *x,
                                     const double *fk, const double *wk, int n, const int *idx,
                                     double *grad, mlpv_error *err)
{
    int np = spec->npos;
    mlpv_controller *k = malloc(sizeof *k);
    point *pts = calloc((size_t)np, sizeof *pts);
    mlpv_ss *sys = calloc((size_t)np, sizeof *sys);
    double *zeta = NULL, *zd = NULL, *xx = malloc((size_t)spec->k.np * sizeof *xx);
    cplx *store = NULL;
    mlpv_plant *closed = NULL;
    mlpv_lpv_channels ch;
    memset(&ch, 0, sizeof ch);
    mlpv_status s = MLPV_OK;
    if (!k || !pts || !sys || !xx) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "norm gradient");
        goto done;
    }
    memset(grad, 0, (size_t)np * n * sizeof *grad);
    if ((s = mlpv__synth_channels(open, spec, &ch, err)) || (s = close_at(open, spec, x, k, &closed, err)))
        goto done;
    int m = closed->ncontacts;
    zeta = calloc((size_t)np * m + 1, sizeof *zeta), zd = calloc((size_t)np * m + 1, sizeof *zd);
    if (!zeta || !zd) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "norm gradient");
        goto done;
    }
    for (int p = 0; p < np && !s; p++) {
        double t;
        if (!(s = mlpv_analyze_contacts(closed, mlpv__synth_grid_position(spec, p), 0, zeta + (size_t)p * m,
                                        zd + (size_t)p * m, &t, err)))
            s = frozen_at(closed, &ch, zeta + (size_t)p * m, zd + (size_t)p * m, &sys[p], err);
    }
    if (s) goto done;
    int nx = sys[0].nx, nu = sys[0].nu, ny = sys[0].ny, per = ny + nu + 2 * nx;
    if (!(store = calloc((size_t)np * per + 1, sizeof *store))) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "norm gradient");
        goto done;
    }
    int h2 = spec->objective == MLPV_OBJ_H2_MEAN;
    for (int p = 0; p < np && !s; p++) {
        cplx *b = store + (size_t)p * per;
        pts[p].u = b, pts[p].v = b + ny, pts[p].y = b + ny + nu, pts[p].z = b + ny + nu + nx;
        if (h2) {
            s = h2_prep(&sys[p], fk[p], &pts[p], err);
            continue;
        }
        if (!isfinite(fk[p]) || isnan(wk[p])) continue;
        /* the norm's peak frequency is as accurate as its tolerance allows (~ its square
         * root); the formula wants the stationary point, so refine it (3e-6 relative) */
        double w = wk[p], wr, sr;
        mlpv_error e;
        if (isfinite(w) && w > 0 && !mlpv_hinf_refine_peak(&sys[p], w, &wr, &sr, NULL, &e) && isfinite(sr) &&
            sr >= fk[p] * (1 - 1e-6))
            w = wr;
        s = vectors(&sys[p], w, &pts[p], err);
    }
    mlpv_synth_closed_free(closed), closed = NULL;
    for (int j = 0; j < n && !s; j++) {
        int i = idx[j];
        double lo = spec->lo[i], hi = spec->hi[i], h = 1e-5 * (hi - lo);
        double a = fmax(lo, x[i] - h), b = fmin(hi, x[i] + h); /* one-sided at a bound */
        mlpv_plant *cp = NULL, *cm = NULL;
        memcpy(xx, x, (size_t)spec->k.np * sizeof *xx);
        xx[i] = b;
        if ((s = close_at(open, spec, xx, k, &cp, err))) break;
        xx[i] = a;
        if ((s = close_at(open, spec, xx, k, &cm, err))) {
            mlpv_synth_closed_free(cp);
            break;
        }
        for (int p = 0; p < np && !s; p++) {
            if (!pts[p].ok) continue;
            mlpv_ss sp, sm;
            const double *zt = zeta + (size_t)p * m, *zv = zd + (size_t)p * m;
            if ((s = frozen_at(cp, &ch, zt, zv, &sp, err))) break;
            if (!(s = frozen_at(cm, &ch, zt, zv, &sm, err)))
                grad[(size_t)p * n + j] = (h2 ? dj(&pts[p], &sp, &sm, b - a) : dsigma(&pts[p], &sp, &sm, b - a)) *
                                          (hi - lo); /* d/dz */
            mlpv_ss_clear(&sp), mlpv_ss_clear(&sm);
        }
        mlpv_synth_closed_free(cp), mlpv_synth_closed_free(cm);
    }
done:
    for (int p = 0; sys && p < np; p++) mlpv_ss_clear(&sys[p]);
    for (int p = 0; pts && p < np; p++) mlpv_mat_clear(&pts[p].PC), mlpv_mat_clear(&pts[p].PQ), mlpv_mat_clear(&pts[p].QB);
    mlpv_synth_closed_free(closed);
    mlpv_lpv_channels_clear(&ch);
    free(k), free(pts), free(sys), free(zeta), free(zd), free(xx), free(store);
    return s;
}
