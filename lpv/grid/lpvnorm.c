/* The rate-bounded analysis of a gridded LPV system (mlpv/lpvsys.h, the lpvnorm problem):
 * one SDP over the grid points and the vertices of the rate box, solved by CSDP in balanced
 * coordinates, mapped back and handed to our own check (lpvnorm_check.c), then looked at
 * between the grid points.
 *
 * Balanced as the certificates (cert_solve.c): x = T x~, A~ = T^-1 A T, B~ = T^-1 B sc,
 * C~ = C T / (sc g0), D~ = D / g0 (sc equalises B~ and C~, g0 a frozen H-infinity norm), so
 * P = sc^2 g0 T^-1 P~ T^-1 and gamma = g0 gamma~.
 *   stability: min t  s.t. A~'P~ + P~A~ + sum_i rho_i' dP~/drho_i <= t I, I/kappa <= P~(rho_k) <= I
 *   L2:        min gamma~ + 1e-6 s  s.t. the bounded-real LMI <= -eps I, eps I <= P~(rho_k) <= s I
 * and, unless the L2 optimum passes our check with room, up to three passes with gamma~ fixed
 * just above it (factor 1 + b 10^i): min t + 1e-6 s s.t. the LMI <= t I, -t I <= P~(rho_k)
 * <= s I (a centred P); the last certified pass is kept. */
#include "cert_impl.h"
#include "lpvnorm_impl.h"

#include "mlpv/norms.h"
#include "util.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIZE_WEIGHT 1e-6
#define COMFORT 1e-8
#define MAX_DENSE_POINTS 200000

void mlpv_lpvnorm_options_default(mlpv_lpvnorm_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->basis = MLPV_LPVNORM_CONSTANT;
    o->knots = 5;
    o->u0 = 0, o->nu = -1, o->y0 = 0, o->ny = -1;
    o->kappa = 1e6;
    o->eps = 1e-7;
    o->min_margin = 1e-10;
    o->gamma_backoff = 1e-5;
    o->dense = 4;
    o->balance = 1;
    mlpv_sdp_options_default(&o->sdp);
}

void mlpv_lpvnorm_result_clear(mlpv_lpvnorm_result *r)
{
    if (!r) return;
    for (int j = 0; r->P && j < r->nbasis; j++) mlpv_mat_clear(&r->P[j]);
    free(r->P), free(r->bname);
    r->P = NULL, r->bname = NULL, r->nbasis = 0;
}

void mlpv__lpvn_message(char *buf, size_t size, mlpv_cert_status *status, mlpv_cert_status st,
                        const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    *status = st;
}

/* The system restricted to the analysed channels (all parameters, basis as given). */
static mlpv_status restrict_channels(const mlpv_lpvsys *s, int u0, int nu, int y0, int ny,
                                     mlpv_lpvsys *w, mlpv_error *err)
{
    int count[MLPV_LPVSYS_MAX_PARAMS];
    for (int i = 0; i < s->nparams; i++) count[i] = s->param[i].count;
    mlpv_status st = mlpv_lpvsys_alloc(w, s->nparams, count, s->nx, nu, ny, s->nbasis, err);
    if (st) return st;
    for (int i = 0; i < s->nparams; i++) {
        memcpy(w->param[i].name, s->param[i].name, MLPV_NAME_LEN);
        memcpy(w->param[i].values, s->param[i].values, (size_t)count[i] * sizeof(double));
        w->param[i].rate[0] = s->param[i].rate[0], w->param[i].rate[1] = s->param[i].rate[1];
    }
    int n = s->nx;
    for (int k = 0; k < s->npoints; k++) {
        memcpy(w->A + (size_t)k * n * n, s->A + (size_t)k * n * n, (size_t)n * n * sizeof(double));
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < n; i++)
                w->B[(size_t)k * n * nu + i + (size_t)j * n] =
                    s->B[(size_t)k * n * s->nu + i + (size_t)(u0 + j) * n];
        for (int j = 0; j < n; j++)
            for (int i = 0; i < ny; i++)
                w->C[(size_t)k * ny * n + i + (size_t)j * ny] =
                    s->C[(size_t)k * s->ny * n + (y0 + i) + (size_t)j * s->ny];
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < ny; i++)
                w->D[(size_t)k * ny * nu + i + (size_t)j * ny] =
                    s->D[(size_t)k * s->ny * s->nu + (y0 + i) + (size_t)(u0 + j) * s->ny];
    }
    if (s->nbasis) {
        memcpy(w->bname, s->bname, (size_t)s->nbasis * sizeof *s->bname);
        memcpy(w->basis, s->basis, (size_t)s->npoints * s->nbasis * sizeof(double));
        memcpy(w->grad, s->grad, (size_t)s->npoints * s->nbasis * s->nparams * sizeof(double));
    }
    return MLPV_OK;
}

/* Everything one solve needs. */
typedef struct {
    const mlpv_lpvsys *w;
    const mlpv__lpvn_basis *b;
    const mlpv_lpvnorm_options *o;
    int l2, n, nu, ny, nb;
    double *val;      /* npoints x nb */
    double **coef;    /* per point: ncombo[k] x nb */
    int *ncombo;
    double *t, sc, g0, pscale;
    mlpv_mat *At, *Bt, *Ct, *Dt; /* balanced, per point (At transposed) */
    mlpv_lmi_sym *P;
    int obj;
} problem;

static void problem_free(problem *p)
{
    int N = p->w ? p->w->npoints : 0;
    for (int k = 0; k < N; k++) {
        if (p->coef) free(p->coef[k]);
        if (p->At) mlpv_mat_clear(&p->At[k]);
        if (p->Bt) mlpv_mat_clear(&p->Bt[k]);
        if (p->Ct) mlpv_mat_clear(&p->Ct[k]);
        if (p->Dt) mlpv_mat_clear(&p->Dt[k]);
    }
    free(p->val), free(p->coef), free(p->ncombo), free(p->t), free(p->At), free(p->Bt);
    free(p->Ct), free(p->Dt), free(p->P);
}

/* The balanced data, and the basis values and rate terms at every grid point. */
static mlpv_status prepare(problem *p, mlpv_error *err)
{
    const mlpv_lpvsys *w = p->w;
    int N = w->npoints, n = p->n, nu = p->nu, ny = p->ny, nb = p->nb, np = w->nparams;
    p->val = malloc((size_t)N * nb * sizeof *p->val);
    p->coef = calloc((size_t)N, sizeof *p->coef);
    p->ncombo = calloc((size_t)N, sizeof *p->ncombo);
    p->t = malloc((size_t)n * sizeof *p->t);
    p->At = calloc((size_t)N, sizeof *p->At), p->Bt = calloc((size_t)N, sizeof *p->Bt);
    p->Ct = calloc((size_t)N, sizeof *p->Ct), p->Dt = calloc((size_t)N, sizeof *p->Dt);
    p->P = calloc((size_t)nb, sizeof *p->P);
    double *grad = malloc((size_t)np * 2 * nb * sizeof *grad);
    double *tmp = malloc((size_t)MLPV__LPVN_MAX_COMBOS * nb * sizeof *tmp);
    mlpv_mat *views = calloc((size_t)N, sizeof *views);
    mlpv_status st = MLPV_OK;
    if (!p->val || !p->coef || !p->ncombo || !p->t || !p->At || !p->Bt || !p->Ct || !p->Dt ||
        !p->P || !grad || !tmp || !views) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "lpvnorm problem");
        goto done;
    }
    for (int k = 0; k < N && !st; k++) {
        double rho[MLPV_LPVSYS_MAX_PARAMS];
        int nsides[MLPV_LPVSYS_MAX_PARAMS];
        mlpv_lpvsys_point(w, k, rho);
        mlpv__lpvn_basis_eval(p->b, rho, p->val + (size_t)k * nb, grad, nsides);
        int nc = mlpv__lpvn_rate_terms(p->b, grad, nsides, tmp), kept = 0;
        for (int c = 0; c < nc; c++) { /* identical rate terms give identical LMIs */
            int dup = 0;
            for (int d = 0; d < kept && !dup; d++)
                dup = !memcmp(tmp + (size_t)c * nb, tmp + (size_t)d * nb, (size_t)nb * sizeof *tmp);
            if (!dup) memmove(tmp + (size_t)kept++ * nb, tmp + (size_t)c * nb, (size_t)nb * sizeof *tmp);
        }
        p->ncombo[k] = kept;
        if (!(p->coef[k] = malloc((size_t)kept * nb * sizeof(double))))
            st = MLPV_FAIL(err, MLPV_ENOMEM, "lpvnorm rate terms");
        else
            memcpy(p->coef[k], tmp, (size_t)kept * nb * sizeof(double));
        views[k] = (mlpv_mat){n, n, n, w->A + (size_t)k * n * n};
    }
    if (st) goto done;
    if (p->o->balance) {
        mlpv_cert_grid g;
        memset(&g, 0, sizeof g);
        g.nx = n, g.ngrid = N, g.nrate = 1, g.A = views;
        if ((st = mlpv__cert_balance(&g, p->t, err))) goto done;
    } else {
        for (int i = 0; i < n; i++) p->t[i] = 1;
    }
    const double *t = p->t;
    double bmax = 0, cmax = 0;
    for (int k = 0; k < N && !st; k++) {
        const double *A = w->A + (size_t)k * n * n, *B = w->B + (size_t)k * n * nu;
        const double *C = w->C + (size_t)k * ny * n, *D = w->D + (size_t)k * ny * nu;
        if ((st = mlpv_mat_alloc(&p->At[k], n, n, err)) || (st = mlpv_mat_alloc(&p->Bt[k], n, nu, err)) ||
            (st = mlpv_mat_alloc(&p->Ct[k], ny, n, err)) || (st = mlpv_mat_alloc(&p->Dt[k], ny, nu, err)))
            break;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) MLPV_AT(&p->At[k], j, i) = A[i + (size_t)j * n] * t[j] / t[i];
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < n; i++)
                bmax = fmax(bmax, fabs(MLPV_AT(&p->Bt[k], i, j) = B[i + (size_t)j * n] / t[i]));
        for (int j = 0; j < n; j++)
            for (int i = 0; i < ny; i++)
                cmax = fmax(cmax, fabs(MLPV_AT(&p->Ct[k], i, j) = C[i + (size_t)j * ny] * t[j]));
        for (int e = 0; e < ny * nu; e++) p->Dt[k].data[e] = D[e];
    }
    if (st) goto done;
    p->sc = 1, p->g0 = 1, p->pscale = 1;
    if (p->l2) {
        p->sc = bmax > 0 && cmax > 0 ? sqrt(cmax / bmax) : 1;
        for (int k = 0; k < N; k++) {
            for (int e = 0; e < n * nu; e++) p->Bt[k].data[e] *= p->sc;
            for (int e = 0; e < n * ny; e++) p->Ct[k].data[e] /= p->sc;
        }
        /* g0: the largest finite frozen H-infinity norm of a few points (1 if none) */
        double g0 = 0;
        int step = N > 9 ? N / 9 : 1;
        for (int k = 0; k < N; k += step) {
            mlpv_ss sys = {0};
            mlpv_error e2;
            double norm = NAN;
            if (mlpv_ss_alloc(&sys, n, nu, ny, &e2) == MLPV_OK) {
                for (int j = 0; j < n; j++)
                    for (int i = 0; i < n; i++) MLPV_AT(&sys.A, i, j) = MLPV_AT(&p->At[k], j, i);
                memcpy(sys.B.data, p->Bt[k].data, (size_t)n * nu * sizeof(double));
                memcpy(sys.C.data, p->Ct[k].data, (size_t)ny * n * sizeof(double));
                memcpy(sys.D.data, p->Dt[k].data, (size_t)ny * nu * sizeof(double));
                if (mlpv_hinf_norm(&sys, 1e-4, 0, &norm, NULL, &e2) != MLPV_OK) norm = NAN;
            }
            mlpv_ss_clear(&sys);
            if (isfinite(norm) && norm > g0) g0 = norm;
        }
        p->g0 = g0 > 0 ? g0 : 1;
        for (int k = 0; k < N; k++) {
            for (int e = 0; e < n * ny; e++) p->Ct[k].data[e] /= p->g0;
            for (int e = 0; e < ny * nu; e++) p->Dt[k].data[e] /= p->g0;
        }
        p->pscale = p->sc * p->sc * p->g0;
    }
done:
    free(grad), free(tmp), free(views);
    return st;
}

/* P~(rho_k) = sum_b val_b P~_b on a fresh block of sense sg. */
static mlpv_status add_p_at(mlpv_lmi *L, const problem *p, int k, mlpv_lmi_sense sg, int *blk,
                            mlpv_error *err)
{
    mlpv_status st = mlpv_lmi_block(L, p->n, sg, blk, err);
    for (int f = 0; f < p->nb && !st; f++) {
        double v = p->val[(size_t)k * p->nb + f];
        if (v != 0) st = mlpv_lmi_add_var(L, *blk, 0, p->P[f], v, err);
    }
    return st;
}

static mlpv_status build(mlpv_lmi *L, problem *p, double gfix, int *nlmis, mlpv_error *err)
{
    const mlpv_lpvsys *w = p->w;
    int n = p->n, nu = p->l2 ? p->nu : 0, ny = p->l2 ? p->ny : 0, N = n + nu + ny, nb = p->nb;
    double eps = p->o->eps;
    mlpv_mat In = {0}, IN = {0};
    mlpv_status st = mlpv_mat_alloc(&In, n, n, err);
    if (!st) st = mlpv_mat_alloc(&IN, N, N, err);
    for (int i = 0; i < N && !st; i++) {
        if (i < n) MLPV_AT(&In, i, i) = 1;
        MLPV_AT(&IN, i, i) = 1;
    }
    for (int f = 0; f < nb && !st; f++) st = mlpv_lmi_symmetric(L, n, &p->P[f], err);
    int sv = -1;
    if (!st) st = mlpv_lmi_scalar(L, &p->obj, err);
    if (!st) st = mlpv_lmi_objective(L, p->obj, 1.0, err);
    if (!st && p->l2 && !(st = mlpv_lmi_scalar(L, &sv, err))) st = mlpv_lmi_objective(L, sv, SIZE_WEIGHT, err);
    *nlmis = 0;
    for (int k = 0; k < w->npoints && !st; k++) {
        /* consecutive points with the same basis values bound the same P~ */
        int blk, same = k && !memcmp(p->val + (size_t)k * nb, p->val + (size_t)(k - 1) * nb,
                                     (size_t)nb * sizeof(double));
        if (!same) {
            if ((st = add_p_at(L, p, k, MLPV_LMI_PSD, &blk, err))) break;
            if (p->l2 && !isnan(gfix)) st = mlpv_lmi_add_scalar(L, blk, 0, 0, p->obj, NULL, n, 1.0, err);
            else st = mlpv_lmi_add_const(L, blk, 0, 0, &In, p->l2 ? -eps : -1.0 / p->o->kappa, err);
            if (!st) st = add_p_at(L, p, k, MLPV_LMI_NSD, &blk, err);
            if (!st) st = p->l2 ? mlpv_lmi_add_scalar(L, blk, 0, 0, sv, NULL, n, -1.0, err)
                                : mlpv_lmi_add_const(L, blk, 0, 0, &In, -1.0, err);
        }
        for (int c = 0; c < p->ncombo[k] && !st; c++) {
            const double *cf = p->coef[k] + (size_t)c * nb, *v = p->val + (size_t)k * nb;
            st = mlpv_lmi_block(L, N, MLPV_LMI_NSD, &blk, err);
            (*nlmis)++;
            for (int f = 0; f < nb && !st; f++) {
                if (v[f] != 0) st = mlpv_lmi_add_sym(L, blk, 0, 0, p->P[f], &p->At[k], NULL, v[f], err);
                if (!st && v[f] != 0 && p->l2 && nu)
                    st = mlpv_lmi_add_sym(L, blk, 0, n, p->P[f], NULL, &p->Bt[k], v[f], err);
                if (!st && cf[f] != 0) st = mlpv_lmi_add_var(L, blk, 0, p->P[f], cf[f], err);
            }
            if (st) break;
            if (!p->l2) {
                st = mlpv_lmi_add_scalar(L, blk, 0, 0, p->obj, NULL, n, -1.0, err);
                continue;
            }
            if (ny && (st = mlpv_lmi_add_const(L, blk, n + nu, 0, &p->Ct[k], 1.0, err))) break;
            if (ny && nu && (st = mlpv_lmi_add_const(L, blk, n + nu, n, &p->Dt[k], 1.0, err))) break;
            if (isnan(gfix)) {
                st = mlpv_lmi_add_scalar(L, blk, n, n, p->obj, NULL, nu, -1.0, err);
                if (!st) st = mlpv_lmi_add_scalar(L, blk, n + nu, n + nu, p->obj, NULL, ny, -1.0, err);
                if (!st && eps > 0) st = mlpv_lmi_add_const(L, blk, 0, 0, &IN, eps, err);
            } else {
                for (int i = n; i < N && !st; i++) {
                    mlpv_mat one = {1, 1, 1, &(double){-gfix}};
                    st = mlpv_lmi_add_const(L, blk, i, i, &one, 1.0, err);
                }
                if (!st) st = mlpv_lmi_add_scalar(L, blk, 0, 0, p->obj, NULL, N, -1.0, err);
            }
        }
    }
    mlpv_mat_clear(&In), mlpv_mat_clear(&IN);
    return st;
}

/* Build and solve one pass; *y (allocated) is CSDP's answer, NULL when the size was refused
 * (res says why). */
static mlpv_status solve(problem *p, double gfix, double **y, mlpv_sdp_info *info,
                         mlpv_lpvnorm_result *res, mlpv_error *err)
{
    mlpv_lmi *L = NULL;
    *y = NULL;
    mlpv_status st = mlpv_lmi_create(&L, err);
    if (!st) st = build(L, p, gfix, &res->nlmis, err);
    if (st) goto done;
    res->sdp_vars = mlpv_lmi_nvars(L), res->sdp_blocks = mlpv_lmi_nblocks(L);
    res->sdp_size = mlpv_lmi_total_size(L);
    if (!(*y = calloc((size_t)res->sdp_vars, sizeof **y))) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "SDP solution");
        goto done;
    }
    mlpv_error serr;
    mlpv_error_clear(&serr);
    st = mlpv_lmi_solve(L, &p->o->sdp, *y, info, &serr);
    res->sdp_seconds += info->seconds, res->csdp_code = info->code;
    if (st == MLPV_EINVAL) { /* too large for CSDP: say so in the result */
        MLPV__LPVN_MSG(res, MLPV_CERT_FAILED, "%s", serr.message);
        free(*y), *y = NULL;
        st = MLPV_OK;
    } else if (st) {
        if (err) *err = serr;
    }
done:
    mlpv_lmi_free(L);
    return st;
}

/* Map CSDP's y back to P_b in the original coordinates and run our check at the grid points. */
static mlpv_status candidate(problem *p, double gamma, const double *y, mlpv_lpvnorm_result *res,
                             mlpv_error *err)
{
    const mlpv_lpvsys *w = p->w;
    int n = p->n, nb = p->nb, fail = 0;
    mlpv_status st = MLPV_OK;
    for (int f = 0; f < nb && !st; f++) {
        mlpv_mat V = {0};
        mlpv_mat_clear(&res->P[f]);
        if ((st = mlpv_lmi_sym_value(p->P[f], y, &V, err))) break;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) MLPV_AT(&V, i, j) *= p->pscale / (p->t[i] * p->t[j]);
        res->P[f] = V;
    }
    if (st) return st;
    res->gamma = p->l2 ? gamma : NAN;
    double worst = -INFINITY;
    res->bad_point = -1;
    for (int k = 0; k < w->npoints && !fail; k++) {
        const double *A = w->A + (size_t)k * n * n, *B = w->B + (size_t)k * n * w->nu;
        const double *C = w->C + (size_t)k * w->ny * n, *D = w->D + (size_t)k * w->ny * w->nu;
        double v = mlpv__lpvn_check_point(p->b, res->kind, res->P, gamma, A, B, C, D,
                                          p->val + (size_t)k * nb, p->coef[k], p->ncombo[k], &fail);
        if (v > worst) worst = v, res->bad_point = k;
    }
    if (fail) return MLPV_FAIL(err, MLPV_ENUMERIC, "eigenvalue routine failed in the lpvnorm check");
    res->check = worst;
    if (worst < -p->o->min_margin) {
        MLPV__LPVN_MSG(res, MLPV_CERT_CERTIFIED, "every LMI holds at the %d grid points (check %.3g)",
                   w->npoints, worst);
    } else {
        char where[200];
        mlpv_lpvsys_point_label(w, res->bad_point, where, sizeof where);
        MLPV__LPVN_MSG(res, MLPV_CERT_NOT_CERTIFIED, "the LMI at point %d (%s) fails our check "
                   "(check %.3g)", res->bad_point + 1, where, worst);
    }
    return MLPV_OK;
}

/* The check on the grid refined o->dense times, the system and the file's basis interpolated. */
static mlpv_status dense_look(const problem *p, mlpv_lpvnorm_result *res, mlpv_error *err)
{
    const mlpv_lpvsys *w = p->w;
    int np = w->nparams, f = p->o->dense, n = p->n, nb = p->nb, cnt[MLPV_LPVSYS_MAX_PARAMS];
    long total = 1;
    for (int i = 0; i < np; i++) {
        int c = w->param[i].count;
        cnt[i] = c > 1 ? (c - 1) * f + 1 : 1;
        total *= cnt[i];
        if (total > MAX_DENSE_POINTS) return MLPV_OK; /* too many: not looked at (NAN) */
    }
    double *A = malloc((size_t)n * n * sizeof *A), *B = malloc(((size_t)n * w->nu + 1) * sizeof *B);
    double *C = malloc(((size_t)w->ny * n + 1) * sizeof *C), *D = malloc(((size_t)w->ny * w->nu + 1) * sizeof *D);
    double *val = malloc((size_t)nb * sizeof *val), *grad = malloc((size_t)np * 2 * nb * sizeof *grad);
    double *coef = malloc((size_t)MLPV__LPVN_MAX_COMBOS * nb * sizeof *coef);
    mlpv_status st = MLPV_OK;
    if (!A || !B || !C || !D || !val || !grad || !coef) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "dense check");
        goto done;
    }
    double worst = -INFINITY;
    int fail = 0;
    for (long m = 0; m < total && !fail; m++) {
        double rho[MLPV_LPVSYS_MAX_PARAMS];
        int nsides[MLPV_LPVSYS_MAX_PARAMS];
        long r = m;
        for (int i = np - 1; i >= 0; i--) {
            const mlpv_lpvsys_param *q = &w->param[i];
            long j = r % cnt[i];
            r /= cnt[i];
            int lo = (int)(j / f), sub = (int)(j % f);
            rho[i] = q->count == 1 ? q->values[0]
                     : sub == 0    ? q->values[lo]
                                   : q->values[lo] + (q->values[lo + 1] - q->values[lo]) * sub / f;
        }
        mlpv__lpvsys_interp(w, rho, A, B, C, D);
        mlpv__lpvn_basis_eval(p->b, rho, val, grad, nsides);
        int nc = mlpv__lpvn_rate_terms(p->b, grad, nsides, coef);
        double v = mlpv__lpvn_check_point(p->b, res->kind, res->P, res->kind == MLPV_LPVNORM_L2
                                          ? res->gamma : NAN, A, B, C, D, val, coef, nc, &fail);
        if (v > worst) {
            worst = v;
            memcpy(res->dense_worst_rho, rho, (size_t)np * sizeof *rho);
        }
    }
    if (fail) st = MLPV_FAIL(err, MLPV_ENUMERIC, "eigenvalue routine failed in the dense check");
    else res->dense_check = worst, res->dense_points = (int)total;
done:
    free(A), free(B), free(C), free(D), free(val), free(grad), free(coef);
    return st;
}

static mlpv_status keep_copy(mlpv_lpvnorm_result *dst, const mlpv_lpvnorm_result *src, int nb,
                             mlpv_error *err)
{
    for (int f = 0; f < nb; f++) {
        mlpv_mat_clear(&dst->P[f]);
        mlpv_status st = mlpv_mat_copy(&dst->P[f], &src->P[f], err);
        if (st) return st;
    }
    dst->gamma = src->gamma, dst->check = src->check, dst->bad_point = src->bad_point;
    dst->status = src->status;
    memcpy(dst->message, src->message, sizeof dst->message);
    return MLPV_OK;
}

mlpv_status mlpv_lpvnorm(const mlpv_lpvsys *s, mlpv_lpvnorm_kind kind,
                         const mlpv_lpvnorm_options *opts, mlpv_lpvnorm_result *res,
                         mlpv_error *err)
{
    double start = mlpv__now();
    if (!res) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(res, 0, sizeof *res);
    res->kind = kind, res->status = MLPV_CERT_FAILED, res->csdp_code = -1, res->bad_point = -1;
    res->gamma = res->sdp_objective = res->check = res->dense_check = NAN;
    for (int i = 0; i < MLPV_LPVSYS_MAX_PARAMS; i++) res->dense_worst_rho[i] = NAN;
    mlpv_lpvnorm_options o;
    mlpv_lpvnorm_options_default(&o);
    if (opts) o = *opts;
    mlpv_lpvsys w;
    memset(&w, 0, sizeof w);
    mlpv__lpvn_basis b;
    memset(&b, 0, sizeof b);
    problem p;
    memset(&p, 0, sizeof p);
    mlpv_lpvnorm_result kept; /* the last certified pass (status: none yet) */
    memset(&kept, 0, sizeof kept);
    kept.status = MLPV_CERT_FAILED;
    double *y = NULL;
    char note[200] = "";
    mlpv_status st = mlpv_lpvsys_check(s, err);
    int l2 = kind == MLPV_LPVNORM_L2;
    if (!st && kind != MLPV_LPVNORM_STABILITY && !l2)
        st = MLPV_FAIL(err, MLPV_EINVAL, "unknown analysis kind %d", (int)kind);
    if (!st && (!(o.kappa > 1) || !isfinite(o.kappa) || !(o.eps >= 0 && o.eps < 1e-2) ||
                !(o.min_margin >= 0 && o.min_margin < 1) ||
                !(o.gamma_backoff >= 0 && o.gamma_backoff < 1) || o.dense < 0 || o.dense > 100))
        st = MLPV_FAIL(err, MLPV_EINVAL, "bad lpvnorm options (kappa %g, eps %g, min_margin %g, "
                       "dense %d)", o.kappa, o.eps, o.min_margin, o.dense);
    int u0 = 0, nu = 0, y0 = 0, ny = 0;
    if (!st && l2) {
        u0 = o.u0, y0 = o.y0;
        nu = o.nu < 0 ? s->nu - u0 : o.nu, ny = o.ny < 0 ? s->ny - y0 : o.ny;
        if (u0 < 0 || y0 < 0 || nu < 1 || ny < 1 || u0 + nu > s->nu || y0 + ny > s->ny)
            st = MLPV_FAIL(err, MLPV_EINVAL, "L2 analysis needs inputs and outputs (channels %d+%d "
                           "of %d inputs, %d+%d of %d outputs)", u0, nu, s->nu, y0, ny, s->ny);
    }
    if (!st) st = restrict_channels(s, u0, nu, y0, ny, &w, err);
    if (!st) st = mlpv__lpvn_basis_make(&w, &o, &b, note, sizeof note, err);
    if (st) {
        MLPV__LPVN_MSG(res, MLPV_CERT_FAILED, "%s", err ? err->message : "bad input");
        goto done;
    }
    res->nx = s->nx, res->nbasis = b.nb;
    res->P = calloc((size_t)b.nb, sizeof *res->P);
    res->bname = calloc((size_t)b.nb, sizeof *res->bname);
    kept.P = calloc((size_t)b.nb, sizeof *kept.P), kept.nbasis = b.nb;
    if (!res->P || !res->bname || !kept.P) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "lpvnorm result");
        goto done;
    }
    memcpy(res->bname, b.name, (size_t)b.nb * sizeof *b.name);
    p = (problem){.w = &w, .b = &b, .o = &o, .l2 = l2, .n = s->nx, .nu = nu, .ny = ny, .nb = b.nb};
    if ((st = prepare(&p, err))) goto done;
    mlpv_sdp_info info;
    if ((st = solve(&p, NAN, &y, &info, res, err))) goto done;
    if (info.outcome == MLPV_SDP_INFEASIBLE || info.outcome == MLPV_SDP_UNBOUNDED) {
        MLPV__LPVN_MSG(res, info.outcome == MLPV_SDP_INFEASIBLE ? MLPV_CERT_NOT_CERTIFIED : MLPV_CERT_FAILED,
                   "CSDP: the LMIs are %s (code %d)",
                   info.outcome == MLPV_SDP_INFEASIBLE ? "infeasible" : "unbounded", info.code);
        goto done;
    }
    if (!y) goto done;
    double best = y[p.obj];
    res->sdp_objective = l2 ? p.g0 * best : best;
    if ((st = candidate(&p, p.g0 * best, y, res, err))) goto done;
    for (int pass = 0; pass < 3 && l2 && info.outcome != MLPV_SDP_FAILED &&
                       !(res->status == MLPV_CERT_CERTIFIED && res->check <= -COMFORT);
         pass++) {
        if (res->status == MLPV_CERT_CERTIFIED && (st = keep_copy(&kept, res, b.nb, err))) goto done;
        double gfix = best * (1 + o.gamma_backoff * pow(10, pass));
        free(y);
        if ((st = solve(&p, gfix, &y, &info, res, err))) goto done;
        if (!y || info.outcome == MLPV_SDP_INFEASIBLE || info.outcome == MLPV_SDP_UNBOUNDED) continue;
        if ((st = candidate(&p, p.g0 * gfix, y, res, err))) goto done;
    }
    if (kept.status == MLPV_CERT_CERTIFIED && res->status != MLPV_CERT_CERTIFIED &&
        (st = keep_copy(res, &kept, b.nb, err)))
        goto done;
    if (res->status != MLPV_CERT_CERTIFIED && info.outcome == MLPV_SDP_FAILED) {
        char m[sizeof res->message];
        memcpy(m, res->message, sizeof m);
        MLPV__LPVN_MSG(res, MLPV_CERT_FAILED, "CSDP failed (code %d): %.200s", info.code, m);
    } else if (!l2 && res->status != MLPV_CERT_CERTIFIED && best >= 0) {
        MLPV__LPVN_MSG(res, MLPV_CERT_NOT_CERTIFIED, "no such P on this grid with cond(P) <= kappa = "
                   "%g in balanced coordinates (SDP optimum t = %.3g >= 0)", o.kappa, best);
    }
    if (res->status == MLPV_CERT_CERTIFIED && o.dense > 1 && (st = dense_look(&p, res, err))) goto done;
    if (l2 && res->status != MLPV_CERT_CERTIFIED) res->gamma = NAN;
    if (note[0] && res->status != MLPV_CERT_FAILED) {
        size_t used = strlen(res->message);
        snprintf(res->message + used, sizeof res->message - used, "; %s", note);
    }
done:
    if (st) MLPV__LPVN_MSG(res, MLPV_CERT_FAILED, "%s", err ? err->message : "error");
    problem_free(&p);
    mlpv_lpvnorm_result_clear(&kept);
    mlpv__lpvn_basis_clear(&b);
    mlpv_lpvsys_clear(&w);
    free(y);
    res->seconds = mlpv__now() - start;
    return st;
}
