/* cqlf, pdlf and l2gain: one SDP formulation in balanced coordinates, solved by CSDP, mapped
 * back to the original coordinates and handed to our own check (cert_verify.c).
 *
 * Balanced: x = T x~, T = diag(t) (cert_scale.c), A~ = T^-1 A T, P~ = T P T, so
 * P = T^-1 P~ T^-1; for l2gain also B~ = T^-1 B s, C~ = C T / (s g0), D~ = D / g0 with s
 * equalising the sizes of B~ and C~ (the gain does not change) and g0 a frozen H-infinity norm
 * (gamma = g0 gamma~), so the SDP sees numbers near 1. The storage inequality
 * V' + |y|^2 / gamma - gamma |u|^2 <= 0 then maps back with P = s^2 g0 T^-1 P~ T^-1.
 *   cqlf, pdlf: min t  s.t. A~'P~ + P~A~ + r dP~ <= t I at every LMI, I/kappa <= P~_j <= I
 *   l2gain:     min gamma~ + 1e-6 s  s.t. the bounded-real LMI <= -eps I, eps I <= P~_j <= s I
 * and, unless the l2gain optimum passes our check with room (check <= -1e-8; the optimum
 * sits on the boundary of the LMIs), up to three more passes with gamma~ fixed just above it
 * (factor 1 + b 10^i, i = 0, 1, 2, b = gamma_backoff): min t + 1e-6 s s.t. the bounded-real
 * LMI <= t I and -t I <= P~_j <= s I (a centred P), until one passes with room; the last
 * certified pass is kept. */
#include "cert_impl.h"

#include "mlpv/norms.h"
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIZE_WEIGHT 1e-6 /* l2gain: objective weight of the bound on P */
#define COMFORT 1e-8     /* l2gain: a check this far below 0 needs no further pass */

static mlpv_status check_input(const mlpv_cert_grid *g, const mlpv_cert_options *o, int l2,
                               mlpv_error *err)
{
    if (!g || !g->A || !g->theta || g->nx < 1 || g->ngrid < 1 || g->nrate < 1 || g->nrate > 2)
        return MLPV_FAIL(err, MLPV_EINVAL, "empty or malformed grid");
    for (int k = 0; k < g->ngrid; k++)
        if (!isfinite(g->theta[k]) || (k && g->theta[k] <= g->theta[k - 1]))
            return MLPV_FAIL(err, MLPV_EINVAL, "grid must be finite and strictly ascending");
    for (int r = 0; r < g->nrate; r++)
        if (!isfinite(mlpv__cert_rate(g, r)))
            return MLPV_FAIL(err, MLPV_EINVAL, "rate must be finite");
    if (g->nrate == 2 && !(g->rate[0] < g->rate[1]))
        return MLPV_FAIL(err, MLPV_EINVAL, "rate interval [%g, %g] is not ordered", g->rate[0],
                         g->rate[1]);
    int nm = g->ngrid * g->nrate;
    for (int i = 0; i < nm; i++) {
        const mlpv_mat *A = &g->A[i];
        if (!A->data || A->rows != g->nx || A->cols != g->nx || !mlpv_mat_isfinite(A))
            return MLPV_FAIL(err, MLPV_EINVAL, "A %d is not a finite %d x %d matrix", i, g->nx,
                             g->nx);
        if (!l2) continue;
        const mlpv_mat *B = &g->B[i], *C = &g->C[i];
        if (!B->data || B->rows != g->nx || B->cols != g->nu || !mlpv_mat_isfinite(B) ||
            !C->data || C->rows != g->ny || C->cols != g->nx || !mlpv_mat_isfinite(C))
            return MLPV_FAIL(err, MLPV_EINVAL, "B or C %d is not finite or has the wrong shape", i);
    }
    if (l2 && (!g->D.data || g->D.rows != g->ny || g->D.cols != g->nu || !mlpv_mat_isfinite(&g->D)))
        return MLPV_FAIL(err, MLPV_EINVAL, "D is not a finite %d x %d matrix", g->ny, g->nu);
    if (o->knots < 2 || o->knots > 1000 || !(o->kappa > 1) || !isfinite(o->kappa) ||
        !(o->eps >= 0 && o->eps < 1e-2) || !(o->min_margin >= 0 && o->min_margin < 1) ||
        !(o->gamma_backoff >= 0 && o->gamma_backoff < 1))
        return MLPV_FAIL(err, MLPV_EINVAL, "bad certificate options (knots %d, kappa %g, eps %g, "
                         "min_margin %g)", o->knots, o->kappa, o->eps, o->min_margin);
    return MLPV_OK;
}

/* The balanced data: At = (T^-1 A T)' (transposed, as add_sym wants L = A'), Bt, Ct, Dt. */
typedef struct {
    double *t, g0, pscale; /* P = pscale T^-1 P~ T^-1 */
    mlpv_mat *At, *Bt, *Ct, Dt, I;
} balanced;

static void balanced_free(balanced *b, int nm)
{
    for (int i = 0; i < nm; i++) {
        if (b->At) mlpv_mat_clear(&b->At[i]);
        if (b->Bt) mlpv_mat_clear(&b->Bt[i]);
        if (b->Ct) mlpv_mat_clear(&b->Ct[i]);
    }
    free(b->At), free(b->Bt), free(b->Ct), free(b->t);
    mlpv_mat_clear(&b->Dt), mlpv_mat_clear(&b->I);
}

/* A frozen H-infinity norm of the balanced system at the middle grid point (1 if unstable). */
static double gain_scale(const mlpv_cert_grid *g, const balanced *b, int idx)
{
    mlpv_ss sys = {0};
    mlpv_error e;
    double norm = NAN;
    if (mlpv_ss_alloc(&sys, g->nx, g->nu, g->ny, &e) == MLPV_OK) {
        for (int j = 0; j < g->nx; j++)
            for (int i = 0; i < g->nx; i++) MLPV_AT(&sys.A, i, j) = MLPV_AT(&b->At[idx], j, i);
        mlpv_mat_clear(&sys.B), mlpv_mat_clear(&sys.C), mlpv_mat_clear(&sys.D);
        if (mlpv_mat_copy(&sys.B, &b->Bt[idx], &e) == MLPV_OK &&
            mlpv_mat_copy(&sys.C, &b->Ct[idx], &e) == MLPV_OK &&
            mlpv_mat_copy(&sys.D, &b->Dt, &e) == MLPV_OK &&
            mlpv_hinf_norm(&sys, 1e-4, 0, &norm, NULL, &e) != MLPV_OK)
            norm = NAN;
    }
    mlpv_ss_clear(&sys);
    return isfinite(norm) && norm > 0 ? norm : 1;
}

static mlpv_status balance(const mlpv_cert_grid *g, const mlpv_cert_options *o, int l2,
                           balanced *b, mlpv_error *err)
{
    int n = g->nx, nm = g->ngrid * g->nrate;
    memset(b, 0, sizeof *b);
    b->t = malloc((size_t)n * sizeof *b->t);
    b->At = calloc((size_t)nm, sizeof *b->At);
    if (l2) b->Bt = calloc((size_t)nm, sizeof *b->Bt), b->Ct = calloc((size_t)nm, sizeof *b->Ct);
    if (!b->t || !b->At || (l2 && (!b->Bt || !b->Ct)))
        return MLPV_FAIL(err, MLPV_ENOMEM, "balanced grid");
    mlpv_status s;
    if (o->balance) {
        if ((s = mlpv__cert_balance(g, b->t, err))) return s;
    } else {
        for (int i = 0; i < n; i++) b->t[i] = 1;
    }
    const double *t = b->t;
    double bmax = 0, cmax = 0;
    for (int x = 0; x < nm; x++) {
        if ((s = mlpv_mat_alloc(&b->At[x], n, n, err))) return s;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                MLPV_AT(&b->At[x], j, i) = MLPV_AT(&g->A[x], i, j) * t[j] / t[i];
        if (!l2) continue;
        if ((s = mlpv_mat_alloc(&b->Bt[x], n, g->nu, err)) ||
            (s = mlpv_mat_alloc(&b->Ct[x], g->ny, n, err)))
            return s;
        for (int c = 0; c < g->nu; c++)
            for (int i = 0; i < n; i++)
                bmax = fmax(bmax, fabs(MLPV_AT(&b->Bt[x], i, c) = MLPV_AT(&g->B[x], i, c) / t[i]));
        for (int j = 0; j < n; j++)
            for (int i = 0; i < g->ny; i++)
                cmax = fmax(cmax, fabs(MLPV_AT(&b->Ct[x], i, j) = MLPV_AT(&g->C[x], i, j) * t[j]));
    }
    b->g0 = 1, b->pscale = 1;
    if (l2) {
        double sc = bmax > 0 && cmax > 0 ? sqrt(cmax / bmax) : 1;
        for (int x = 0; x < nm; x++) {
            for (int e = 0; e < n * g->nu; e++) b->Bt[x].data[e] *= sc;
            for (int e = 0; e < n * g->ny; e++) b->Ct[x].data[e] /= sc;
        }
        if ((s = mlpv_mat_copy(&b->Dt, &g->D, err))) return s;
        b->g0 = gain_scale(g, b, (g->ngrid / 2) * g->nrate);
        for (int x = 0; x < nm; x++)
            for (int e = 0; e < n * g->ny; e++) b->Ct[x].data[e] /= b->g0;
        for (int e = 0; e < g->ny * g->nu; e++) b->Dt.data[e] /= b->g0;
        b->pscale = sc * sc * b->g0;
    }
    int N = n + (l2 ? g->nu + g->ny : 0);
    if ((s = mlpv_mat_alloc(&b->I, N, N, err))) return s;
    for (int i = 0; i < N; i++) MLPV_AT(&b->I, i, i) = 1;
    return MLPV_OK;
}

/* One certificate problem, shared by every pass: the grid and options, the balanced data, the
 * knot variables, and the LMI being built (L, set by solve) with its objective variable. */
typedef struct {
    const mlpv_cert_grid *g;
    const mlpv_cert_options *o;
    const balanced *b;
    int l2;          /* l2gain: B, C, D blocks and the size variable s */
    int nk;          /* knots of P */
    mlpv_lmi_sym *P; /* nk knot variables, set by build */
    mlpv_lmi *L;     /* the SDP of the current pass (NULL between passes) */
    int obj;         /* index of the objective variable, set by build */
} cert_lmi_ctx;

/* One grid LMI: grid point k, rate vertex r, segment sg. gfix NAN: obj is gamma~ (l2gain) or
 * t (cqlf, pdlf); else (l2gain, second pass) gamma~ = gfix and obj is t on the whole block. */
static mlpv_status add_lmi(const cert_lmi_ctx *c, double gfix, int k, int r, mlpv_cert_seg sg,
                           mlpv_error *err)
{
    mlpv_lmi *L = c->L;
    const mlpv_cert_grid *g = c->g;
    const balanced *b = c->b;
    const mlpv_lmi_sym *P = c->P;
    int l2 = c->l2, obj = c->obj;
    double eps = c->o->eps;
    int n = g->nx, nu = l2 ? g->nu : 0, ny = l2 ? g->ny : 0, N = n + nu + ny, blk;
    int x = k * g->nrate + r;
    double rate = mlpv__cert_rate(g, r), w[2] = {1 - sg.lambda, sg.lambda};
    int pv[2] = {sg.lo, sg.hi};
    mlpv_status s = mlpv_lmi_block(L, N, MLPV_LMI_NSD, &blk, err);
    for (int q = 0; q < 2 && !s; q++) {
        if (w[q] == 0 || (q == 1 && sg.hi == sg.lo)) continue;
        double wq = sg.hi == sg.lo ? 1 : w[q];
        s = mlpv_lmi_add_sym(L, blk, 0, 0, P[pv[q]], &b->At[x], NULL, wq, err);
        if (!s && l2) s = mlpv_lmi_add_sym(L, blk, 0, n, P[pv[q]], NULL, &b->Bt[x], wq, err);
    }
    if (!s && rate != 0 && sg.inv_h != 0 && sg.hi != sg.lo) {
        s = mlpv_lmi_add_var(L, blk, 0, P[sg.hi], rate * sg.inv_h, err);
        if (!s) s = mlpv_lmi_add_var(L, blk, 0, P[sg.lo], -rate * sg.inv_h, err);
    }
    if (s) return s;
    if (!l2) return mlpv_lmi_add_scalar(L, blk, 0, 0, obj, NULL, n, -1.0, err);
    if ((s = mlpv_lmi_add_const(L, blk, n + nu, 0, &b->Ct[x], 1.0, err)) ||
        (s = mlpv_lmi_add_const(L, blk, n + nu, n, &b->Dt, 1.0, err)))
        return s;
    if (isnan(gfix)) {
        if ((s = mlpv_lmi_add_scalar(L, blk, n, n, obj, NULL, nu, -1.0, err)) ||
            (s = mlpv_lmi_add_scalar(L, blk, n + nu, n + nu, obj, NULL, ny, -1.0, err)))
            return s;
        return eps > 0 ? mlpv_lmi_add_const(L, blk, 0, 0, &b->I, eps, err) : MLPV_OK;
    }
    for (int i = n; i < N && !s; i++) { /* -gfix on the two gamma blocks */
        mlpv_mat one = {1, 1, 1, &(double){-gfix}};
        s = mlpv_lmi_add_const(L, blk, i, i, &one, 1.0, err);
    }
    return s ? s : mlpv_lmi_add_scalar(L, blk, 0, 0, obj, NULL, N, -1.0, err);
}

static mlpv_status build(cert_lmi_ctx *c, double gfix, mlpv_error *err)
{
    mlpv_lmi *L = c->L;
    const mlpv_cert_grid *g = c->g;
    const mlpv_cert_options *o = c->o;
    mlpv_lmi_sym *P = c->P;
    int l2 = c->l2, nk = c->nk, *obj = &c->obj;
    int n = g->nx, blk;
    mlpv_mat In = {0};
    mlpv_status s = mlpv_mat_alloc(&In, n, n, err);
    for (int i = 0; i < n && !s; i++) MLPV_AT(&In, i, i) = 1;
    for (int j = 0; j < nk && !s; j++) s = mlpv_lmi_symmetric(L, n, &P[j], err);
    if (!s) s = mlpv_lmi_scalar(L, obj, err);
    if (!s) s = mlpv_lmi_objective(L, *obj, 1.0, err);
    /* Bounds on the knots, with no large constant anywhere: CSDP's tolerances are relative to
     * the size of the data, so a kappa I term would loosen every LMI by kappa x 1e-8.
     * cqlf, pdlf: I / kappa <= P_j <= I. l2gain: eps I <= P_j <= s I, s a variable with
     * weight SIZE_WEIGHT in the objective (keeps P bounded where the gain does not care:
     * states the inputs and outputs do not reach). */
    int sv = -1;
    if (!s && l2 && !(s = mlpv_lmi_scalar(L, &sv, err))) s = mlpv_lmi_objective(L, sv, SIZE_WEIGHT, err);
    double lower = l2 ? o->eps : 1.0 / o->kappa;
    for (int j = 0; j < nk && !s; j++) {
        if (!(s = mlpv_lmi_block(L, n, MLPV_LMI_PSD, &blk, err)) &&
            !(s = mlpv_lmi_add_var(L, blk, 0, P[j], 1.0, err))) {
            if (l2 && !isnan(gfix)) /* centring pass: P_j >= -t I, as strict as the LMIs */
                s = mlpv_lmi_add_scalar(L, blk, 0, 0, *obj, NULL, n, 1.0, err);
            else if (lower > 0)
                s = mlpv_lmi_add_const(L, blk, 0, 0, &In, -lower, err);
        }
        if (!s && !(s = mlpv_lmi_block(L, n, MLPV_LMI_NSD, &blk, err)) &&
            !(s = mlpv_lmi_add_var(L, blk, 0, P[j], 1.0, err)))
            s = l2 ? mlpv_lmi_add_scalar(L, blk, 0, 0, sv, NULL, n, -1.0, err)
                   : mlpv_lmi_add_const(L, blk, 0, 0, &In, -1.0, err);
    }
    double t0 = g->theta[0], t1 = g->theta[g->ngrid - 1];
    for (int k = 0; k < g->ngrid && !s; k++) {
        mlpv_cert_seg seg[2];
        int ns = mlpv__cert_segments(g->theta[k], t0, t1, nk, seg);
        for (int r = 0; r < g->nrate && !s; r++)
            for (int q = 0; q < ns && !s; q++)
                s = add_lmi(c, gfix, k, r, seg[q], err);
    }
    mlpv_mat_clear(&In);
    return s;
}

/* Build and solve one SDP; on MLPV_OK, *y (allocated) holds CSDP's answer, c->obj the index
 * of the objective variable and c->P[] the knot variables. A refused size is reported in res. */
static mlpv_status solve(cert_lmi_ctx *c, double gfix, double **y, mlpv_sdp_info *info,
                         mlpv_cert_result *res, mlpv_error *err)
{
    mlpv_lmi *L = NULL;
    *y = NULL;
    mlpv_status s = mlpv_lmi_create(&L, err);
    c->L = L;
    if (!s) s = build(c, gfix, err);
    if (s) goto done;
    res->sdp_vars = mlpv_lmi_nvars(L), res->sdp_blocks = mlpv_lmi_nblocks(L);
    res->sdp_size = mlpv_lmi_total_size(L);
    *y = calloc((size_t)res->sdp_vars, sizeof **y);
    if (!*y) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "SDP solution");
        goto done;
    }
    mlpv_error serr;
    mlpv_error_clear(&serr);
    s = mlpv_lmi_solve(L, &c->o->sdp, *y, info, &serr);
    res->sdp_seconds += info->seconds, res->csdp_code = info->code;
    if (s == MLPV_EINVAL) { /* too large: a failure to decide, not a bad input */
        mlpv__cert_result_msg(res, MLPV_CERT_FAILED, "%s", serr.message);
        info->outcome = MLPV_SDP_FAILED;
        s = MLPV_OK;
    } else if (s && err) {
        *err = serr;
    }
done:
    mlpv_lmi_free(L);
    c->L = NULL;
    if (s) free(*y), *y = NULL;
    return s;
}

/* CSDP's answer back in the original coordinates, then our check. */
static mlpv_status candidate(const cert_lmi_ctx *c, double gamma, const double *y,
                             mlpv_cert_result *res, mlpv_error *err)
{
    const balanced *b = c->b;
    int n = c->g->nx;
    mlpv_status s = MLPV_OK;
    for (int j = 0; j < c->nk && !s; j++) {
        mlpv_mat_clear(&res->P[j]);
        if ((s = mlpv_lmi_sym_value(c->P[j], y, &res->P[j], err))) break;
        for (int col = 0; col < n; col++)
            for (int i = 0; i < n; i++)
                MLPV_AT(&res->P[j], i, col) *= b->pscale / (b->t[i] * b->t[col]);
    }
    if (c->l2) res->gamma = gamma;
    return s ? s : mlpv_cert_verify(c->g, c->o, res, err);
}

/* A copy of a certified l2gain result while a later pass tries for more room. */
static mlpv_status keep_result(const mlpv_cert_result *res, mlpv_cert_result *kept,
                               mlpv_error *err)
{
    if (!kept->P) {
        kept->nknots = res->nknots;
        kept->P = calloc((size_t)res->nknots, sizeof *kept->P);
        if (!kept->P) return MLPV_FAIL(err, MLPV_ENOMEM, "certificate copy");
    }
    for (int j = 0; j < res->nknots; j++) {
        mlpv_mat_clear(&kept->P[j]);
        mlpv_status s = mlpv_mat_copy(&kept->P[j], &res->P[j], err);
        if (s) return s;
    }
    kept->gamma = res->gamma, kept->check = res->check, kept->margin = res->margin;
    kept->status = res->status;
    memcpy(kept->message, res->message, sizeof kept->message);
    return MLPV_OK;
}

static mlpv_status certify(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                           mlpv_cert_kind kind, mlpv_cert_result *res, mlpv_error *err)
{
    double start = mlpv__now();
    if (!res) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    mlpv__cert_result_init(res, kind, g);
    mlpv_cert_options o;
    mlpv_cert_options_default(&o);
    if (opts) o = *opts;
    int l2 = kind == MLPV_CERT_L2GAIN;
    mlpv_status s = check_input(g, &o, 0, err);
    if (!s && l2 && (g->nu < 1 || g->ny < 1 || !g->B || !g->C))
        s = MLPV_FAIL(err, MLPV_EINVAL, "l2gain needs inputs and outputs (B, C, D) on the grid");
    if (!s && l2) s = check_input(g, &o, 1, err);
    if (s) {
        mlpv__cert_result_msg(res, MLPV_CERT_FAILED, "%s", err ? err->message : "bad input");
        return s;
    }
    int nm = g->ngrid * g->nrate;
    int nk = kind == MLPV_CERT_CQLF || g->ngrid < 2 ? 1 : o.knots;
    balanced b;
    memset(&b, 0, sizeof b);
    mlpv_cert_result kept;
    memset(&kept, 0, sizeof kept);
    mlpv_lmi_sym *P = calloc((size_t)nk, sizeof *P);
    double *y = NULL;
    mlpv_sdp_info info;
    cert_lmi_ctx c = {.g = g, .o = &o, .b = &b, .l2 = l2, .nk = nk, .P = P, .L = NULL, .obj = -1};
    res->nknots = nk;
    res->P = calloc((size_t)nk, sizeof *res->P);
    if (kind != MLPV_CERT_CQLF) res->knots = malloc((size_t)nk * sizeof *res->knots);
    if (!P || !res->P || (kind != MLPV_CERT_CQLF && !res->knots)) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "certificate");
        goto done;
    }
    for (int j = 0; res->knots && j < nk; j++)
        res->knots[j] = nk == 1 ? g->theta[0]
                                : g->theta[0] + j * (g->theta[g->ngrid - 1] - g->theta[0]) / (nk - 1);
    if ((s = balance(g, &o, l2, &b, err)) ||
        (s = solve(&c, NAN, &y, &info, res, err)))
        goto done;
    if (info.outcome == MLPV_SDP_INFEASIBLE || info.outcome == MLPV_SDP_UNBOUNDED) {
        mlpv__cert_result_msg(res, info.outcome == MLPV_SDP_INFEASIBLE ? MLPV_CERT_NOT_CERTIFIED
                                                                      : MLPV_CERT_FAILED,
                             "CSDP: the LMIs are %s (code %d)",
                             info.outcome == MLPV_SDP_INFEASIBLE ? "infeasible" : "unbounded",
                             info.code);
        goto done;
    }
    if (!y) goto done; /* refused: res says why */
    double best = y[c.obj];
    res->sdp_objective = best;
    if ((s = candidate(&c, b.g0 * best, y, res, err))) goto done;
    /* l2gain: CSDP's optimum sits on the boundary of the LMIs, so it may miss our strict check;
     * then fix gamma a little above it and centre P (min t with the LMI <= t I) */
    for (int pass = 0; pass < 3 && l2 && info.outcome != MLPV_SDP_FAILED &&
                       !(res->status == MLPV_CERT_CERTIFIED && res->check <= -COMFORT);
         pass++) {
        if (res->status == MLPV_CERT_CERTIFIED && (s = keep_result(res, &kept, err))) goto done;
        double gfix = best * (1 + o.gamma_backoff * pow(10, pass));
        free(y);
        if ((s = solve(&c, gfix, &y, &info, res, err))) goto done;
        if (!y || info.outcome == MLPV_SDP_INFEASIBLE || info.outcome == MLPV_SDP_UNBOUNDED)
            continue;
        if ((s = candidate(&c, b.g0 * gfix, y, res, err))) goto done;
    }
    if (kept.P && res->status != MLPV_CERT_CERTIFIED) { /* the thin pass it was, then */
        mlpv_mat *tmp = res->P;
        res->P = kept.P, kept.P = tmp;
        res->gamma = kept.gamma, res->check = kept.check, res->margin = kept.margin;
        res->status = kept.status;
        memcpy(res->message, kept.message, sizeof res->message);
    }
    if (res->status == MLPV_CERT_CERTIFIED) {
        if (info.outcome != MLPV_SDP_SOLVED)
            snprintf(res->message + strlen(res->message), sizeof res->message - strlen(res->message),
                     "; CSDP code %d", info.code);
    } else if (info.outcome == MLPV_SDP_FAILED) {
        char m[sizeof res->message];
        memcpy(m, res->message, sizeof m);
        mlpv__cert_result_msg(res, MLPV_CERT_FAILED, "CSDP failed (code %d): %.200s", info.code, m);
    } else if (!l2 && best >= 0) {
        mlpv__cert_result_msg(res, MLPV_CERT_NOT_CERTIFIED,
                             "none exists on this grid with cond(P) <= kappa = %g in balanced "
                             "coordinates (SDP optimum t = %.3g >= 0)",
                             o.kappa, best);
    }
    if (l2 && res->status != MLPV_CERT_CERTIFIED) res->gamma = NAN;
done:
    if (s) mlpv__cert_result_msg(res, MLPV_CERT_FAILED, "%s", err ? err->message : "error");
    balanced_free(&b, b.At ? nm : 0);
    mlpv_cert_result_clear(&kept);
    free(P), free(y);
    res->seconds = mlpv__now() - start;
    return s;
}

mlpv_status mlpv_cert_cqlf(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                           mlpv_cert_result *res, mlpv_error *err)
{
    return certify(g, opts, MLPV_CERT_CQLF, res, err);
}

mlpv_status mlpv_cert_pdlf(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                           mlpv_cert_result *res, mlpv_error *err)
{
    return certify(g, opts, MLPV_CERT_PDLF, res, err);
}

mlpv_status mlpv_cert_l2gain(const mlpv_cert_grid *g, const mlpv_cert_options *opts,
                             mlpv_cert_result *res, mlpv_error *err)
{
    return certify(g, opts, MLPV_CERT_L2GAIN, res, err);
}
