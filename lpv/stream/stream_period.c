/* The period map of a stream: RK4 on the augmented propagator between the contacts' entry
 * and exit times, the relabelling shift, Floquet multipliers, the gravity fixed point and
 * the peaks over one period, with the step halved until the results settle. */
#include "mlpv/stream.h"

#include "lapack.h"
#include "util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Samples kept per period for the peaks, at most (plus the sub-interval edges): Hermite
 * interpolation between samples H = T/4096 apart errs by ~(w H)^4 / 384 of a component
 * at w rad/s: 5e-11 for a 15 Hz vehicle at T = 0.5 s. */
#define MAX_SAMPLES 4096

typedef struct {
    const mlpv_plant *q; /* the K-copy plant */
    mlpv_plant_work *w;
    int nx, nz, ns, np, K, nv;
    double T, eps;
    int nedge;
    double *edge;         /* nedge: 0, breakpoints, T */
    double *J1, *J2, *J3; /* nz x nz augmented A(t) */
    double *Z, *Kb, *Y, *acc;
    double *zero, *b; /* nx */
    double *CW, *CV;  /* np x ns: deflection and velocity at the points */
    int nsamp, capsamp;
    double *ts, *rw, *rv; /* capsamp; capsamp x (np x nz) */
} prop;

static void prop_free(prop *c)
{
    mlpv_plant_work_free(c->w);
    free(c->edge), free(c->J1), free(c->J2), free(c->J3), free(c->Z), free(c->Kb), free(c->Y);
    free(c->acc), free(c->zero), free(c->b), free(c->CW), free(c->CV), free(c->ts), free(c->rw);
    free(c->rv);
}

/* Sub-interval edges: A(t) jumps when a contact crosses 0 or L (the slope term zetadot
 * w_x switches on or off), so no RK4 step may straddle one. */
static int edges(prop *c, double spacing, double speed)
{
    const mlpv_vehicle *v = &c->q->veh[0];
    double L = c->q->cont->length;
    int cap = 2 * c->K * v->nc + 2, n = 0;
    c->edge = malloc((size_t)cap * sizeof(double));
    if (!c->edge) return -1;
    c->edge[n++] = 0;
    for (int k = 0; k < c->K; k++)
        for (int j = 0; j < v->nc; j++)
            for (int e = 0; e < 2; e++) {
                double t = ((e ? L : 0) + v->offset[j] - k * spacing) / speed;
                if (t > 0 && t < c->T) c->edge[n++] = t;
            }
    qsort(c->edge + 1, (size_t)(n - 1), sizeof(double), mlpv__cmp_double);
    c->edge[n++] = c->T;
    int m = 1; /* drop edges closer than 1e-9 T: a sub-interval must hold its two nudges */
    for (int i = 1; i < n; i++)
        if (c->edge[i] - c->edge[m - 1] > 1e-9 * c->T)
            c->edge[m++] = c->edge[i];
        else if (i == n - 1)
            c->edge[m - 1] = c->T;
    c->nedge = m;
    return 0;
}

/* Augmented [A b; 0 0] at t, evaluated inside [lo, hi]: at an edge the one-sided limit of
 * the sub-interval being integrated. */
static void jac(prop *c, double t, double lo, double hi, double *J)
{
    int nx = c->nx, nz = c->nz;
    t = fmin(fmax(t, lo + c->eps), hi - c->eps);
    mlpv_plant_jacobian(c->q, c->w, t, NULL, J, nz);
    mlpv_plant_rhs(c->q, c->w, t, c->zero, NULL, c->b, NULL); /* x = 0: gravity only */
    memcpy(J + (size_t)nx * nz, c->b, (size_t)nx * sizeof(double));
    for (int j = 0; j < nz; j++)
        J[nx + (size_t)j * nz] = 0;
}

static void mul(prop *c, const double *A, const double *B, double *C)
{
    const double one = 1, zero = 0;
    dgemm_("N", "N", &c->nz, &c->nz, &c->nz, &one, A, &c->nz, B, &c->nz, &zero, C, &c->nz);
}

/* Rows giving deflection and velocity at the points from [x; 1] at time t. */
static void sample(prop *c, double t)
{
    const double one = 1, zero = 0;
    if (c->nsamp >= c->capsamp) return; /* cannot happen: capsamp counts every edge */
    size_t k = (size_t)c->nsamp++, sz = (size_t)c->np * c->nz;
    c->ts[k] = t;
    dgemm_("N", "N", &c->np, &c->nz, &c->ns, &one, c->CW, &c->np, c->Z, &c->nz, &zero,
           c->rw + k * sz, &c->np);
    dgemm_("N", "N", &c->np, &c->nz, &c->ns, &one, c->CV, &c->np, c->Z, &c->nz, &zero,
           c->rv + k * sz, &c->np);
}

/* Propagate Z from I over [0, T] in about n steps (split over the sub-intervals). */
static void run(prop *c, int n)
{
    size_t nn = (size_t)c->nz * c->nz;
    memset(c->Z, 0, nn * sizeof(double));
    for (int i = 0; i < c->nz; i++)
        c->Z[i + (size_t)i * c->nz] = 1;
    c->nsamp = 0;
    sample(c, 0);
    double last = 0, gap = c->T / MAX_SAMPLES * (1 - 1e-9);
    for (int e = 0; e + 1 < c->nedge; e++) {
        double a = c->edge[e], bnd = c->edge[e + 1];
        int m = (int)ceil(n * (bnd - a) / c->T - 1e-9);
        if (m < 1) m = 1;
        double h = (bnd - a) / m;
        jac(c, a, a, bnd, c->J1);
        for (int s = 0; s < m; s++) {
            double t = a + s * h, t1 = s == m - 1 ? bnd : a + (s + 1) * h;
            jac(c, t + 0.5 * h, a, bnd, c->J2);
            jac(c, t1, a, bnd, c->J3);
            mul(c, c->J1, c->Z, c->Kb); /* k1 */
            memcpy(c->acc, c->Kb, nn * sizeof(double));
            for (size_t i = 0; i < nn; i++)
                c->Y[i] = c->Z[i] + 0.5 * h * c->Kb[i];
            mul(c, c->J2, c->Y, c->Kb); /* k2 */
            for (size_t i = 0; i < nn; i++)
                c->acc[i] += 2 * c->Kb[i], c->Y[i] = c->Z[i] + 0.5 * h * c->Kb[i];
            mul(c, c->J2, c->Y, c->Kb); /* k3 */
            for (size_t i = 0; i < nn; i++)
                c->acc[i] += 2 * c->Kb[i], c->Y[i] = c->Z[i] + h * c->Kb[i];
            mul(c, c->J3, c->Y, c->Kb); /* k4 */
            for (size_t i = 0; i < nn; i++)
                c->Z[i] += h / 6 * (c->acc[i] + c->Kb[i]);
            double *sw = c->J1;
            c->J1 = c->J3, c->J3 = sw;
            if (s == m - 1 || t1 - last >= gap) sample(c, t1), last = t1;
        }
    }
}

/* Largest value on [t0, t1] of the cubic Hermite interpolant of values f and rates g. */
static double hermite_max(double t0, double t1, double f0, double f1, double g0, double g1,
                          double *at)
{
    double h = t1 - t0, c1 = h * g0, c2 = -3 * f0 - 2 * h * g0 + 3 * f1 - h * g1;
    double c3 = 2 * f0 + h * g0 - 2 * f1 + h * g1, best = f0, u[2];
    *at = t0;
    if (f1 > best) best = f1, *at = t1;
    int nr = 0; /* roots of c1 + 2 c2 u + 3 c3 u^2 in (0, 1) */
    if (fabs(c3) > 1e-14 * (fabs(c2) + fabs(c1))) {
        double d = 4 * c2 * c2 - 12 * c3 * c1;
        if (d >= 0)
            u[nr++] = (-2 * c2 + sqrt(d)) / (6 * c3), u[nr++] = (-2 * c2 - sqrt(d)) / (6 * c3);
    } else if (c2 != 0) {
        u[nr++] = -c1 / (2 * c2);
    }
    for (int i = 0; i < nr; i++)
        if (u[i] > 0 && u[i] < 1) {
            double p = f0 + u[i] * (c1 + u[i] * (c2 + u[i] * c3));
            if (p > best) best = p, *at = t0 + u[i] * h;
        }
    return best;
}

/* After a run: M = Shift * Phi, psi, the multipliers, x* and the peaks into r. */
static mlpv_status finish(prop *c, mlpv_stream_period *r, double *work, int lwork, int *ipiv,
                          double *Mc, mlpv_error *err)
{
    int nx = c->nx, nz = c->nz, info = 0, one = 1;
    const mlpv_plant *q = c->q;
    for (int i = 0; i < nx; i++) { /* row i of M is row src(i) of Phi, or 0 */
        int src = i;
        if (i >= c->ns) {
            int k = (i - c->ns) / (c->nv ? c->nv : 1), loc = (i - c->ns) - k * c->nv;
            src = k == 0 ? -1 : q->veh_offset[k - 1] + loc;
        }
        for (int j = 0; j <= nx; j++) {
            double v = src < 0 ? 0 : c->Z[src + (size_t)j * nz];
            if (j < nx)
                r->M[i + (size_t)j * nx] = v;
            else
                r->psi[i] = v;
        }
    }
    memcpy(Mc, r->M, (size_t)nx * nx * sizeof(double));
    dgeev_("N", "N", &nx, Mc, &nx, r->mult_re, r->mult_im, NULL, &one, NULL, &one, work, &lwork,
           &info);
    if (info != 0) return MLPV_FAIL(err, MLPV_ENUMERIC, "dgeev of the monodromy: info %d", info);
    r->max_multiplier = 0;
    for (int i = 0; i < nx; i++)
        r->max_multiplier = fmax(r->max_multiplier, hypot(r->mult_re[i], r->mult_im[i]));
    if (!isfinite(r->max_multiplier))
        return MLPV_FAIL(err, MLPV_ENUMERIC, "the monodromy is not finite");
    if (r->max_multiplier >= 1) { /* no attracting steady state: the response grows */
        for (int i = 0; i < nx; i++)
            r->xstar[i] = NAN;
        for (int p = 0; p < c->np; p++)
            r->peak[p] = INFINITY, r->t_peak[p] = NAN;
        return MLPV_OK;
    }
    for (size_t i = 0; i < (size_t)nx * nx; i++)
        Mc[i] = -r->M[i];
    for (int i = 0; i < nx; i++)
        Mc[i + (size_t)i * nx] += 1, r->xstar[i] = r->psi[i];
    dgesv_(&nx, &one, Mc, &nx, ipiv, r->xstar, &nx, &info);
    if (info != 0) return MLPV_FAIL(err, MLPV_ENUMERIC, "I - M is singular (dgesv info %d)", info);
    double *z = work; /* [x*; 1] */
    memcpy(z, r->xstar, (size_t)nx * sizeof(double));
    z[nx] = 1;
    size_t sz = (size_t)c->np * nz;
    for (int p = 0; p < c->np; p++) {
        double fprev = 0, gprev = 0, best = -INFINITY, at = 0;
        for (int s = 0; s < c->nsamp; s++) {
            double f = 0, g = 0;
            const double *rw = c->rw + s * sz, *rv = c->rv + s * sz;
            for (int j = 0; j < nz; j++)
                f += rw[p + (size_t)j * c->np] * z[j];
            for (int j = 0; j < nz; j++)
                g += rv[p + (size_t)j * c->np] * z[j];
            if (s > 0) {
                double ta, v = hermite_max(c->ts[s - 1], c->ts[s], fprev, f, gprev, g, &ta);
                if (v > best) best = v, at = ta;
            }
            fprev = f, gprev = g;
        }
        r->peak[p] = best, r->t_peak[p] = at;
    }
    return MLPV_OK;
}

void mlpv_stream_period_clear(mlpv_stream_period *r)
{
    if (!r) return;
    free(r->M), free(r->psi), free(r->mult_re), free(r->mult_im), free(r->xstar);
    free(r->points), free(r->peak), free(r->t_peak);
    memset(r, 0, sizeof *r);
}

static mlpv_status period_alloc(mlpv_stream_period *r, int nx, int np)
{
    r->M = malloc((size_t)nx * nx * sizeof(double));
    r->psi = malloc((size_t)nx * sizeof(double));
    r->mult_re = malloc((size_t)nx * sizeof(double));
    r->mult_im = malloc((size_t)nx * sizeof(double));
    r->xstar = malloc((size_t)nx * sizeof(double));
    r->points = malloc((size_t)np * sizeof(double));
    r->peak = malloc((size_t)np * sizeof(double));
    r->t_peak = malloc((size_t)np * sizeof(double));
    return r->M && r->psi && r->mult_re && r->mult_im && r->xstar && r->points && r->peak &&
                   r->t_peak
               ? MLPV_OK
               : MLPV_ENOMEM;
}

/* Largest |eigenvalue| of A(t) at three times: the RK4 step starts at h rho = 1 (stable:
 * RK4 reaches 2.8 on both axes). */
static mlpv_status spectral_radius(prop *c, double *Mc, double *work, int lwork, double *wr,
                                   double *wi, double *rho, mlpv_error *err)
{
    int nx = c->nx, info = 0, one = 1;
    *rho = 0;
    for (int k = 1; k <= 3; k++) {
        mlpv_plant_jacobian(c->q, c->w, c->T * k / 4, NULL, Mc, nx);
        dgeev_("N", "N", &nx, Mc, &nx, wr, wi, NULL, &one, NULL, &one, work, &lwork, &info);
        if (info != 0) return MLPV_FAIL(err, MLPV_ENUMERIC, "dgeev of A(t): info %d", info);
        for (int i = 0; i < nx; i++)
            *rho = fmax(*rho, hypot(wr[i], wi[i]));
    }
    return MLPV_OK;
}

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

/* Relative change between two results: every multiplier's modulus (in descending order,
 * against the largest) and the peaks. ma, mb: nx scratch each. */
static double rel_change(const mlpv_stream_period *a, const mlpv_stream_period *b, double *ma,
                         double *mb)
{
    int nx = b->nx;
    for (int i = 0; i < nx; i++)
        ma[i] = hypot(a->mult_re[i], a->mult_im[i]), mb[i] = hypot(b->mult_re[i], b->mult_im[i]);
    qsort(ma, (size_t)nx, sizeof(double), cmp_desc);
    qsort(mb, (size_t)nx, sizeof(double), cmp_desc);
    double d = 0, scale = fmax(b->max_multiplier, 1e-300);
    for (int i = 0; i < nx; i++)
        d = fmax(d, fabs(ma[i] - mb[i]) / scale);
    for (int p = 0; p < b->npoints; p++) {
        if (!isfinite(a->peak[p]) || !isfinite(b->peak[p])) continue;
        double s = fmax(fabs(b->peak[p]), 1e-300);
        if (b->peak[p] != 0 || a->peak[p] != 0) d = fmax(d, fabs(a->peak[p] - b->peak[p]) / s);
    }
    return d;
}

mlpv_status mlpv_stream_period_compute(const mlpv_plant *p, double speed, const mlpv_stream_opts *o,
                                       mlpv_stream_period *out, mlpv_error *err)
{
    if (!p || !o || !out) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(out, 0, sizeof *out);
    if (!(speed > 0 && isfinite(speed)))
        return MLPV_FAIL(err, MLPV_EINVAL, "stream speed must be > 0 (got %g)", speed);
    if (o->npoints < 0 || (o->npoints > 0 && !o->points))
        return MLPV_FAIL(err, MLPV_EINVAL, "output points are missing");
    if (!(o->tol > 0 && o->tol < 1) || o->min_steps < 1 || o->max_steps < o->min_steps)
        return MLPV_FAIL(err, MLPV_EINVAL, "tol must be in (0, 1) and 1 <= min_steps <= max_steps");
    prop c;
    memset(&c, 0, sizeof c);
    mlpv_stream_period coarse;
    memset(&coarse, 0, sizeof coarse);
    double *Mc = NULL, *work = NULL, *wr = NULL, *wi = NULL;
    int *ipiv = NULL;
    double L = p->cont->length;
    int np = o->npoints > 0 ? o->npoints : 1;
    for (int i = 0; i < o->npoints; i++)
        if (!(o->points[i] >= 0 && o->points[i] <= L))
            return MLPV_FAIL(err, MLPV_EINVAL, "point %d (%g m) is outside the span [0, %g]", i + 1,
                             o->points[i], L);
    c.K = mlpv_stream_vehicles(p, o->spacing);
    if (c.K < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "stream spacing must be > 0 (got %g)", o->spacing);
    mlpv_plant *q = NULL;
    mlpv_status s = mlpv_stream_plant(p, o->spacing, speed, c.K, 1, &q, err);
    if (s) return s;
    c.q = q, c.nx = q->nx, c.nz = q->nx + 1, c.ns = q->ns, c.np = np, c.nv = q->veh[0].ns;
    c.T = o->spacing / speed, c.eps = 1e-11 * c.T;
    size_t nn = (size_t)c.nz * c.nz;
    int nx = c.nx, lwork = 8 * nx + 64;
    c.capsamp = MAX_SAMPLES + 2 * c.K * q->veh[0].nc + 8;
    if ((s = mlpv_plant_work_create(q, &c.w, err))) goto done;
    c.J1 = malloc(nn * sizeof(double)), c.J2 = malloc(nn * sizeof(double));
    c.J3 = malloc(nn * sizeof(double)), c.Z = malloc(nn * sizeof(double));
    c.Kb = malloc(nn * sizeof(double)), c.Y = malloc(nn * sizeof(double));
    c.acc = malloc(nn * sizeof(double));
    c.zero = calloc((size_t)nx, sizeof(double)), c.b = malloc((size_t)nx * sizeof(double));
    c.CW = malloc((size_t)np * c.ns * sizeof(double)),
    c.CV = malloc((size_t)np * c.ns * sizeof(double));
    c.ts = malloc((size_t)c.capsamp * sizeof(double));
    c.rw = malloc((size_t)c.capsamp * np * c.nz * sizeof(double));
    c.rv = malloc((size_t)c.capsamp * np * c.nz * sizeof(double));
    Mc = malloc((size_t)nx * nx * sizeof(double)),
    work = malloc((size_t)(lwork + c.nz) * sizeof(double));
    wr = malloc((size_t)nx * sizeof(double)), wi = malloc((size_t)nx * sizeof(double));
    ipiv = malloc((size_t)nx * sizeof(int));
    if (!c.J1 || !c.J2 || !c.J3 || !c.Z || !c.Kb || !c.Y || !c.acc || !c.zero || !c.b || !c.CW ||
        !c.CV || !c.ts || !c.rw || !c.rv || !Mc || !work || !wr || !wi || !ipiv ||
        edges(&c, o->spacing, speed) || period_alloc(out, nx, np) ||
        period_alloc(&coarse, nx, np)) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "stream period map (%d states)", nx);
        goto done;
    }
    double *tmp = malloc((size_t)2 * c.ns * sizeof(double));
    if (!tmp) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "stream points");
        goto done;
    }
    for (int k = 0; k < np; k++) {
        double x = o->npoints > 0 ? o->points[k] : 0.5 * L;
        out->points[k] = coarse.points[k] = x;
        p->cont->eval(p->cont, x, NULL, tmp, tmp + c.ns, NULL);
        for (int i = 0; i < c.ns; i++)
            c.CW[k + (size_t)i * np] = tmp[i], c.CV[k + (size_t)i * np] = tmp[c.ns + i];
    }
    free(tmp);
    out->nx = coarse.nx = nx, out->nveh = coarse.nveh = c.K, out->npoints = coarse.npoints = np;
    out->speed = coarse.speed = q->veh[0].speed, out->period = coarse.period = c.T;
    double rho;
    if ((s = spectral_radius(&c, Mc, work, lwork, wr, wi, &rho, err))) goto done;
    double n0 = fmax(o->min_steps, ceil(c.T * rho));
    if (n0 > o->max_steps) {
        s = MLPV_FAIL(err, MLPV_EINVAL,
                      "the stream needs %.0f RK4 steps per period (|lambda| up to %.3g 1/s over "
                      "T = %.3g s), above max_steps %d: fewer modes would do",
                      n0, rho, c.T, o->max_steps);
        goto done;
    }
    int n = (int)n0;
    double last = NAN;
    run(&c, n);
    if ((s = finish(&c, &coarse, work, lwork, ipiv, Mc, err))) goto done;
    coarse.steps = n;
    for (;;) { /* halve until the reported numbers settle */
        if (2.0 * n > o->max_steps) {
            s = MLPV_FAIL(err, MLPV_ENUMERIC,
                          "the stream's period map did not settle to %g within %d RK4 steps per "
                          "period (last change %.3g)",
                          o->tol, o->max_steps, last);
            goto done;
        }
        n *= 2;
        run(&c, n);
        if ((s = finish(&c, out, work, lwork, ipiv, Mc, err))) goto done;
        out->steps = n;
        out->change = last = rel_change(&coarse, out, wr, wi);
        if (out->change <= o->tol) break;
        mlpv_stream_period sw = coarse;
        coarse = *out, *out = sw;
    }
done:
    mlpv_stream_period_clear(&coarse);
    if (s) mlpv_stream_period_clear(out);
    prop_free(&c);
    mlpv_plant_free(q);
    free(Mc), free(work), free(wr), free(wi), free(ipiv);
    return s;
}
