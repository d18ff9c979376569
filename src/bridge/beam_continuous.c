/* Continuous Euler-Bernoulli beam over pinned supports: exact modes.
 *
 * Frequencies: Wittrick-Williams. With the support rotations as unknowns the dynamic
 * stiffness K(w) (tridiagonal, one 2x2 block per span) is exact, and the number of natural
 * frequencies below w is J0(w) + s{K(w)}: J0 counts the clamped-clamped frequencies of the
 * spans below w, s{K} the negative pivots of K's LDL^T. Bisection on that count brackets
 * every root (none skipped, multiple roots included) to 1e-13 relative.
 * Shapes: on span j (local xi in [0, l]) phi = A sin(b xi) + B cos(b xi) + C e^{-b xi} +
 * D e^{-b (l - xi)}, a basis bounded by 1 for any b l (no overflow for high modes). The 4n
 * coefficients are the null vector (SVD) of the assembled end and support conditions:
 * pinned ends (w = w'' = 0), at each inner support w = 0 on both sides, slope and moment
 * EI w'' continuous. Mass normalisation is analytic (Gram matrix of the basis). */
#include "lapack.h"
#include "mlpv/continuum.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int ns;     /* spans */
    double *xs; /* ns + 1 support positions */
    double *b;  /* beta[n * ns + j] (1/m) */
    double *cf; /* coefficients A, B, C, D at cf[(n * ns + j) * 4] */
} cb_beam;

static void cb_free(void *p)
{
    cb_beam *b = p;
    if (!b) return;
    free(b->xs);
    free(b->b);
    free(b->cf);
    free(b);
}

static void eval(const mlpv_continuum *c, double x, double *bw, double *cw, double *cv, double *cx)
{
    const cb_beam *b = c->impl;
    int N = c->nmodes, ns = b->ns;
    int inside = (x >= 0 && x <= c->length);
    int lo = 0, hi = ns; /* span j with xs[j] <= x < xs[j + 1] (last span for x = L) */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (x >= b->xs[mid])
            lo = mid;
        else
            hi = mid;
    }
    double xi = x - b->xs[lo], l = b->xs[lo + 1] - b->xs[lo];
    for (int n = 0; n < N; n++) {
        double phi = 0, dphi = 0;
        if (inside) {
            double be = b->b[n * ns + lo];
            const double *k = &b->cf[(size_t)(n * ns + lo) * 4];
            double s = sin(be * xi), co = cos(be * xi), e1 = exp(-be * xi),
                   e2 = exp(-be * (l - xi));
            phi = k[0] * s + k[1] * co + k[2] * e1 + k[3] * e2;
            dphi = be * (k[0] * co - k[1] * s - k[2] * e1 + k[3] * e2);
        }
        if (bw) bw[n] = 0, bw[N + n] = phi;
        if (cw) cw[n] = phi, cw[N + n] = 0;
        if (cv) cv[n] = 0, cv[N + n] = phi;
        if (cx) cx[n] = dphi, cx[N + n] = 0;
    }
}

/* ---- frequencies: Wittrick-Williams count ------------------------------------------ */

typedef struct {
    int ns;
    const double *l;
    double *EI, *m; /* one per span */
} cb_prob;

static double span_beta(const cb_prob *p, int j, double w)
{
    return sqrt(w) * pow(p->m[j] / p->EI[j], 0.25);
}

/* Rotational dynamic stiffness of a span with both ends held in translation:
 * k_aa = EI b (sin u cosh u - cos u sinh u) / (1 - cos u cosh u), k_ab = EI b (sinh u -
 * sin u) / (1 - cos u cosh u), u = b l (4 EI / l and 2 EI / l when static). For u < 1
 * power series divided by u^3 and u^4 avoid the cancellation; above, dividing by cosh u
 * avoids overflow. */
static void span_stiffness(double EI, double l, double u, double *kaa, double *kab)
{
    if (u < 1) {
        /* sin u cosh u, cos u sinh u, cos u cosh u from e^{(+-1 + i) u}: the coefficients
         * of u^n / n! are real/imaginary parts of (1 + i)^n and (-1 + i)^n (integers). */
        double pr = 1, pi = 0, qr = 1, qi = 0;
        double a = 0, bq = 0, f = 0, g = 0, d = 0; /* a = u^{n-3}/n!, bq = u^{n-4}/n! */
        for (int n = 0; n <= 40; n++) {
            if (n == 3) a = 1.0 / 6;
            if (n == 4) bq = 1.0 / 24;
            if (n > 3) a *= u / n;
            if (n > 4) bq *= u / n;
            f += 0.5 * (pi + qi - pr + qr) * a;   /* sin cosh - cos sinh */
            g += (n % 4 == 3 ? 2.0 : 0.0) * a;    /* sinh - sin */
            d += -0.5 * (pr + qr) * bq;           /* 1 - cos cosh */
            double npr = pr - pi, npi = pr + pi;  /* times (1 + i) */
            double nqr = -qr - qi, nqi = qr - qi; /* times (-1 + i) */
            pr = npr, pi = npi, qr = nqr, qi = nqi;
        }
        /* f and g hold (.)/u^3; d holds (1 - cos cosh)/u^4 (its first term is u^4/6) */
        *kaa = EI / l * f / d;
        *kab = EI / l * g / d;
        return;
    }
    double e = exp(-u), e2 = e * e;
    double th = (1 - e2) / (1 + e2), sh = 2 * e / (1 + e2);
    double den = sh - cos(u);
    if (den == 0) den = DBL_MIN; /* exactly at a clamped-clamped frequency: a pole */
    double b = u / l;
    *kaa = EI * b * (sin(u) - cos(u) * th) / den;
    *kab = EI * b * (th - sin(u) * sh) / den;
}

/* Clamped-clamped frequencies of a span below u = b l (Williams & Wittrick 1970). */
static int span_j0(double u)
{
    if (u < 1) return 0;
    int i = (int)floor(u / M_PI);
    double e = exp(-u), sg = (2 * e / (1 + e * e) - cos(u)) >= 0 ? 1 : -1;
    double par = (i % 2) ? -1 : 1;
    return i - (int)((1 - par * sg) / 2);
}

/* Number of natural frequencies strictly below w (rad/s). */
static long count_below(const cb_prob *p, double w)
{
    long J = 0;
    double dprev = 0, offprev = 0;
    for (int k = 0; k <= p->ns; k++) { /* support k: spans k-1 (its right end) and k */
        double diag = 0, off = 0;
        if (k > 0) {
            double kaa, kab, u = span_beta(p, k - 1, w) * p->l[k - 1];
            span_stiffness(p->EI[k - 1], p->l[k - 1], u, &kaa, &kab);
            diag += kaa;
            J += span_j0(u);
        }
        if (k < p->ns) {
            double kaa, kab, u = span_beta(p, k, w) * p->l[k];
            span_stiffness(p->EI[k], p->l[k], u, &kaa, &kab);
            diag += kaa;
            off = kab;
        }
        double d = k == 0 ? diag : diag - offprev * offprev / dprev;
        if (d == 0) d = DBL_MIN; /* a zero pivot: the root itself; either side is fine */
        if (d < 0) J++;
        dprev = d, offprev = off;
    }
    return J;
}

/* ---- shapes ------------------------------------------------------------------------ */

/* The 4n x 4n condition matrix at w, column-major, rows scaled to O(1). */
static void assemble(const cb_prob *p, double w, double *M)
{
    int n4 = 4 * p->ns;
    memset(M, 0, sizeof(double) * (size_t)n4 * (size_t)n4);
#define M_(r, j, col) M[(size_t)(4 * (j) + (col)) * (size_t)n4 + (size_t)(r)]
    int r = 0;
    double b0 = span_beta(p, 0, w), E0 = exp(-b0 * p->l[0]);
    M_(r, 0, 1) = 1, M_(r, 0, 2) = 1, M_(r, 0, 3) = E0, r++;  /* w(0) = 0 */
    M_(r, 0, 1) = -1, M_(r, 0, 2) = 1, M_(r, 0, 3) = E0, r++; /* w''(0) = 0 */
    for (int j = 0; j + 1 < p->ns; j++) {
        double ba = span_beta(p, j, w), ua = ba * p->l[j], Ea = exp(-ua);
        double bb = span_beta(p, j + 1, w), Eb = exp(-bb * p->l[j + 1]);
        double sa = sin(ua), ca = cos(ua);
        M_(r, j, 0) = sa, M_(r, j, 1) = ca, M_(r, j, 2) = Ea, M_(r, j, 3) = 1, r++;
        M_(r, j + 1, 1) = 1, M_(r, j + 1, 2) = 1, M_(r, j + 1, 3) = Eb, r++;
        double sl = 1 / fmax(ba, bb); /* slope */
        M_(r, j, 0) = sl * ba * ca, M_(r, j, 1) = -sl * ba * sa, M_(r, j, 2) = -sl * ba * Ea;
        M_(r, j, 3) = sl * ba;
        M_(r, j + 1, 0) = -sl * bb, M_(r, j + 1, 2) = sl * bb, M_(r, j + 1, 3) = -sl * bb * Eb;
        r++;
        double ma = p->EI[j] * ba * ba, mb = p->EI[j + 1] * bb * bb, sm = 1 / fmax(ma, mb);
        M_(r, j, 0) = -sm * ma * sa, M_(r, j, 1) = -sm * ma * ca, M_(r, j, 2) = sm * ma * Ea;
        M_(r, j, 3) = sm * ma;
        M_(r, j + 1, 1) = sm * mb, M_(r, j + 1, 2) = -sm * mb, M_(r, j + 1, 3) = -sm * mb * Eb;
        r++;
    }
    int j = p->ns - 1;
    double bl = span_beta(p, j, w), ul = bl * p->l[j], El = exp(-ul);
    M_(r, j, 0) = sin(ul), M_(r, j, 1) = cos(ul), M_(r, j, 2) = El, M_(r, j, 3) = 1, r++;
    M_(r, j, 0) = -sin(ul), M_(r, j, 1) = -cos(ul), M_(r, j, 2) = El, M_(r, j, 3) = 1, r++;
#undef M_
}

/* Gram matrix G = int_0^l f_a f_b of the basis sin, cos, e^{-b xi}, e^{-b (l - xi)}. */
static void gram(double b, double l, double G[4][4])
{
    double u = b * l, E = exp(-u), su = sin(u), cu = cos(u);
    double Is = (1 - E * (su + cu)) / (2 * b), Ic = (1 + E * (su - cu)) / (2 * b);
    G[0][0] = l / 2 - sin(2 * u) / (4 * b);
    G[1][1] = l / 2 + sin(2 * u) / (4 * b);
    G[0][1] = su * su / (2 * b);
    G[2][2] = G[3][3] = (1 - E * E) / (2 * b);
    G[2][3] = l * E;
    G[0][2] = Is, G[1][2] = Ic;
    G[0][3] = su * Ic - cu * Is;
    G[1][3] = cu * Ic + su * Is;
    for (int a = 0; a < 4; a++)
        for (int c = 0; c < a; c++)
            G[a][c] = G[c][a];
}

/* <u, v>_m = sum_j m_j u_j^T G_j v_j over the span coefficient blocks. */
static double mass_inner(const cb_prob *p, const double *beta, const double *u, const double *v)
{
    double s = 0;
    for (int j = 0; j < p->ns; j++) {
        double G[4][4];
        gram(beta[j], p->l[j], G);
        for (int a = 0; a < 4; a++)
            for (int c = 0; c < 4; c++)
                s += p->m[j] * u[4 * j + a] * G[a][c] * v[4 * j + c];
    }
    return s;
}

mlpv_status mlpv_continuum_continuous(int nspans, const double *spans, const double *EI, int nEI,
                                      const double *mass_per_length, int nmass,
                                      const double *damping, int ndamping, int nmodes,
                                      mlpv_continuum **out, mlpv_error *err)
{
    if (!out) return MLPV_FAIL(err, MLPV_EINVAL, "output pointer is NULL");
    *out = NULL;
    if (nspans < 1 || !spans)
        return MLPV_FAIL(err, MLPV_EINVAL, "spans needs at least one span (got %d)", nspans);
    for (int j = 0; j < nspans; j++)
        if (!(isfinite(spans[j]) && spans[j] > 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "spans[%d] must be > 0 (got %g)", j, spans[j]);
    if (!EI || !(nEI == 1 || nEI == nspans))
        return MLPV_FAIL(err, MLPV_EINVAL, "EI needs 1 or %d values (got %d)", nspans,
                         EI ? nEI : 0);
    if (!mass_per_length || !(nmass == 1 || nmass == nspans))
        return MLPV_FAIL(err, MLPV_EINVAL, "mass_per_length needs 1 or %d values (got %d)", nspans,
                         mass_per_length ? nmass : 0);
    for (int j = 0; j < nEI; j++)
        if (!(isfinite(EI[j]) && EI[j] > 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "EI[%d] must be > 0 (got %g)", j, EI[j]);
    for (int j = 0; j < nmass; j++)
        if (!(isfinite(mass_per_length[j]) && mass_per_length[j] > 0))
            return MLPV_FAIL(err, MLPV_EINVAL, "mass_per_length[%d] must be > 0 (got %g)", j,
                             mass_per_length[j]);
    if (nmodes < 1) return MLPV_FAIL(err, MLPV_EINVAL, "modes must be >= 1 (got %d)", nmodes);
    if (!damping || !(ndamping == 1 || ndamping == nmodes))
        return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio needs 1 or %d values (got %d)", nmodes,
                         damping ? ndamping : 0);
    for (int i = 0; i < ndamping; i++)
        if (!(damping[i] >= 0 && damping[i] < 1))
            return MLPV_FAIL(err, MLPV_EINVAL, "damping_ratio[%d] must be in [0, 1) (got %g)", i,
                             damping[i]);

    mlpv_status st = MLPV_OK;
    int N = nmodes, ns = nspans, n4 = 4 * ns, lwork = -1, info = 0;
    mlpv_continuum *c = calloc(1, sizeof *c);
    cb_beam *b = calloc(1, sizeof *b);
    cb_prob p = {ns, spans, malloc(sizeof(double) * (size_t)ns),
                 malloc(sizeof(double) * (size_t)ns)};
    double *w = malloc(sizeof(double) * (size_t)N);
    double *M = malloc(sizeof(double) * (size_t)n4 * (size_t)n4);
    double *VT = malloc(sizeof(double) * (size_t)n4 * (size_t)n4);
    double *sv = malloc(sizeof(double) * (size_t)n4), *work = NULL, wq;
    if (!c || !b || !p.EI || !p.m || !w || !M || !VT || !sv) goto nomem;
    b->ns = ns;
    b->xs = malloc(sizeof(double) * (size_t)(ns + 1));
    b->b = malloc(sizeof(double) * (size_t)N * (size_t)ns);
    b->cf = malloc(sizeof(double) * (size_t)N * (size_t)n4);
    c->a11 = calloc((size_t)N, sizeof(double));
    c->a12 = calloc((size_t)N, sizeof(double));
    c->a21 = calloc((size_t)N, sizeof(double));
    c->a22 = calloc((size_t)N, sizeof(double));
    if (!b->xs || !b->b || !b->cf || !c->a11 || !c->a12 || !c->a21 || !c->a22) goto nomem;
    strcpy(c->model, "continuous");
    c->nmodes = N;
    c->eval = eval;
    c->impl = b;
    c->free_impl = cb_free;
    b->xs[0] = 0;
    for (int j = 0; j < ns; j++) {
        b->xs[j + 1] = b->xs[j] + spans[j];
        p.EI[j] = EI[nEI == 1 ? 0 : j];
        p.m[j] = mass_per_length[nmass == 1 ? 0 : j];
    }
    c->length = b->xs[ns];
    for (int j = 0, longest = 0; j < ns; j++) /* the first of the longest spans */
        if (j == 0 || spans[j] > spans[longest]) longest = j, c->midspan = 0.5 * (b->xs[j] + b->xs[j + 1]);
    dgesvd_("N", "A", &n4, &n4, M, &n4, sv, NULL, &n4, VT, &n4, &wq, &lwork, &info);
    lwork = (int)wq;
    if (!(work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1)))) goto nomem;

    /* Frequencies: an upper bracket by doubling until N roots lie below it, then bisection
     * for each root on the count, starting just below the previous root. */
    double hi = 1e-3;
    for (int j = 0; j < ns; j++)
        hi = fmax(hi, pow(M_PI / spans[j], 2) * sqrt(p.EI[j] / p.m[j]) / 4);
    for (int it = 0; count_below(&p, hi) < N; it++) {
        if (it > 200 || !isfinite(hi)) {
            st = MLPV_FAIL(err, MLPV_ENUMERIC, "cannot bracket %d natural frequencies", N);
            goto done;
        }
        hi *= 2;
    }
    for (int n = 0; n < N; n++) { /* smallest w with count_below(w) > n */
        double lo = n ? w[n - 1] * (1 - 1e-12) : 0, up = hi;
        if (n && count_below(&p, lo) > n) lo = 0; /* multiple root: restart from 0 */
        for (int it = 0; it < 400 && up - lo > 1e-13 * up; it++) {
            double mid = 0.5 * (lo + up);
            if (count_below(&p, mid) > n)
                up = mid;
            else
                lo = mid;
        }
        w[n] = 0.5 * (lo + up);
    }

    /* Shapes: null vectors; a group of g coincident roots takes the g smallest singular
     * vectors, made mass-orthonormal by Gram-Schmidt. */
    for (int n = 0; n < N;) {
        int g = 1;
        while (n + g < N && w[n + g] - w[n] <= 1e-10 * w[n + g])
            g++;
        if (g > n4) g = n4;
        double wg = w[n + g / 2];
        assemble(&p, wg, M);
        dgesvd_("N", "A", &n4, &n4, M, &n4, sv, NULL, &n4, VT, &n4, work, &lwork, &info);
        if (info != 0 || !(sv[n4 - g] <= 1e-7 * sv[0])) {
            st = MLPV_FAIL(err, MLPV_ENUMERIC,
                           "mode %d: support conditions not singular at the computed frequency "
                           "(%g rad/s, singular value ratio %g)",
                           n + 1, wg, info ? NAN : sv[n4 - g] / sv[0]);
            goto done;
        }
        for (int k = 0; k < g; k++) {
            int mode = n + k;
            double *beta = &b->b[mode * ns], *cf = &b->cf[(size_t)mode * n4];
            for (int j = 0; j < ns; j++)
                beta[j] = span_beta(&p, j, w[mode]);
            for (int i = 0; i < n4; i++) /* row n4-1-k of VT */
                cf[i] = VT[(size_t)i * n4 + (size_t)(n4 - 1 - k)];
            for (int q = n; q < mode; q++) {
                double *cq = &b->cf[(size_t)q * n4];
                double pr = mass_inner(&p, beta, cf, cq);
                for (int i = 0; i < n4; i++)
                    cf[i] -= pr * cq[i];
            }
            double nrm = mass_inner(&p, beta, cf, cf);
            if (!(nrm > 0) || !isfinite(nrm)) {
                st = MLPV_FAIL(err, MLPV_ENUMERIC, "mode %d: zero shape", mode + 1);
                goto done;
            }
            /* sign: phi'(0) > 0 like the sine modes; else phi > 0 at mid first span */
            double d0 = cf[0] - cf[2] + cf[3] * exp(-beta[0] * spans[0]);
            double amax = 0;
            for (int i = 0; i < n4; i++)
                amax = fmax(amax, fabs(cf[i]));
            if (fabs(d0) < 1e-6 * amax) {
                double h = 0.5 * beta[0] * spans[0];
                d0 = cf[0] * sin(h) + cf[1] * cos(h) + (cf[2] + cf[3]) * exp(-h);
            }
            double sc = (d0 < 0 ? -1 : 1) / sqrt(nrm);
            for (int i = 0; i < n4; i++)
                cf[i] *= sc;
        }
        n += g;
    }
    for (int n = 0; n < N; n++) {
        double z = damping[ndamping == 1 ? 0 : n];
        c->a12[n] = 1;
        c->a21[n] = -w[n] * w[n];
        c->a22[n] = -2 * z * w[n];
    }
    *out = c;
    c = NULL;
    goto done;
nomem:
    st = MLPV_FAIL(err, MLPV_ENOMEM, "cannot allocate %d modes on %d spans", nmodes, nspans);
done:
    if (c && !c->free_impl) cb_free(b);
    mlpv_continuum_free(c);
    free(p.EI);
    free(p.m);
    free(w);
    free(M);
    free(VT);
    free(sv);
    free(work);
    return st;
}
