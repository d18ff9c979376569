/* Gridded, rate-bounded LPV state feedback (mlpv/lpvsyn.h): one SDP in X_b, W_k and gamma,
 * the gains K_k = W_k X_k^-1 by a Cholesky solve, and our own check of the closed loop. */
#include "mlpv/lpvsyn.h"

#include "cert_impl.h"
#include "lapack.h"
#include "lpvsyn_impl.h"
#include "util.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIZE_WEIGHT 1e-6

void mlpv_lpvsyn_options_default(mlpv_lpvsyn_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->basis = MLPV_LPVNORM_CONSTANT;
    o->knots = 5;
    o->eps = 1e-7;
    o->min_margin = 1e-10;
    mlpv_sdp_options_default(&o->sdp);
    o->ybasis = MLPV_LPVNORM_CONSTANT;
    o->backoff = 0.02;
}

void mlpv_lpvsyn_sf_result_clear(mlpv_lpvsyn_sf_result *r)
{
    if (!r) return;
    for (int k = 0; r->K && k < r->npoints; k++) mlpv_mat_clear(&r->K[k]);
    for (int b = 0; r->X && b < r->nbasis; b++) mlpv_mat_clear(&r->X[b]);
    free(r->K), free(r->X), free(r->bname);
    r->K = r->X = NULL, r->bname = NULL;
}


/* Views of point k's blocks: A (n x n), B1 (n x nw), B2 (n x nu), C1 (nz x n), D11, D12. */
typedef struct {
    mlpv_mat A, B1, B2, C1, D11, D12;
} blocks;

static blocks point_blocks(const mlpv_lpvsys *s, int k, int nw, int nu, int nz)
{
    int n = s->nx, NU = s->nu, NY = s->ny;
    double *A = s->A + (size_t)k * n * n, *B = s->B + (size_t)k * n * NU;
    double *C = s->C + (size_t)k * NY * n, *D = s->D + (size_t)k * NY * NU;
    blocks b = {{n, n, n, A},           {n, nw, n, B},       {n, nu, n, B + (size_t)nw * n},
                {nz, n, NY, C},         {nz, nw, NY, D},     {nz, nu, NY, D + (size_t)nw * NY}};
    return b;
}

/* M (N x N, leading dimension N) = the dual LMI of the closed loop with gain K at X, S. */
static double check_closed_loop(const blocks *b, const double *K, const double *X,
                                const double *S, double gamma, int *fail)
{
    int n = b->A.rows, nw = b->B1.cols, nu = b->B2.cols, nz = b->C1.rows, N = n + nw + nz;
    size_t NN = (size_t)N * N;
    double *M = calloc(NN, sizeof *M), *E = calloc(NN, sizeof *E);
    double *AclT = malloc((size_t)n * n * sizeof *AclT), *Ccl = malloc(((size_t)nz * n + 1) * sizeof *Ccl);
    double *wk = malloc((3 * NN + N) * sizeof *wk), worst = INFINITY;
    if (!M || !E || !AclT || !Ccl || !wk) {
        *fail = 1;
        goto done;
    }
    for (int j = 0; j < n; j++) /* AclT = (A + B2 K)' */
        for (int i = 0; i < n; i++) {
            double v = MLPV_AT(&b->A, i, j);
            for (int l = 0; l < nu; l++) v += MLPV_AT(&b->B2, i, l) * K[l + (size_t)j * nu];
            AclT[j + (size_t)i * n] = v;
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < nz; i++) {
            double v = MLPV_AT(&b->C1, i, j);
            for (int l = 0; l < nu; l++) v += MLPV_AT(&b->D12, i, l) * K[l + (size_t)j * nu];
            Ccl[i + (size_t)j * nz] = v;
        }
    mlpv_mat At = {n, n, n, AclT};
    mlpv__cert_lyap_term(n, &At, X, S, -1.0, M, E, N); /* Acl X + X Acl' - S */
    double c = 4.0 * (n + 2) * DBL_EPSILON;
    for (int j = 0; j < nw; j++)
        for (int i = 0; i < n; i++)
            M[i + (size_t)(n + j) * N] = M[(n + j) + (size_t)i * N] = MLPV_AT(&b->B1, i, j);
    for (int i = 0; i < nz; i++) {
        for (int j = 0; j < n; j++) { /* Ccl X */
            double m = 0, e = 0;
            for (int l = 0; l < n; l++) {
                double t = Ccl[i + (size_t)l * nz] * X[l + (size_t)j * n];
                m += t, e += fabs(t);
            }
            M[(n + nw + i) + (size_t)j * N] = M[j + (size_t)(n + nw + i) * N] = m;
            E[(n + nw + i) + (size_t)j * N] = E[j + (size_t)(n + nw + i) * N] = c * e;
        }
        for (int j = 0; j < nw; j++)
            M[(n + nw + i) + (size_t)(n + j) * N] = M[(n + j) + (size_t)(n + nw + i) * N] =
                MLPV_AT(&b->D11, i, j);
    }
    for (int i = n; i < N; i++) M[i + (size_t)i * N] = -gamma;
    worst = mlpv__cert_definite_value(N, M, E, 1, wk, fail);
done:
    free(M), free(E), free(AclT), free(Ccl), free(wk);
    return *fail ? INFINITY : worst;
}

/* K = W X^-1 by Cholesky (X K' = W'); cond(X) from its eigenvalues. Returns LAPACK's info. */
static int gain(int n, int nu, const double *X, const double *W, double *K, double *cond)
{
    size_t nn = (size_t)n * n;
    double *L = malloc(nn * sizeof *L), *R = malloc(((size_t)n * nu + 1) * sizeof *R);
    double *w = malloc((size_t)n * sizeof *w), *work = malloc((size_t)(8 * n + 64) * sizeof *work);
    int info = -1, lw = 8 * n + 64;
    if (!L || !R || !w || !work) goto done;
    memcpy(L, X, nn * sizeof *L);
    dsyev_("N", "U", &n, L, &n, w, work, &lw, &info);
    *cond = info == 0 && w[0] > 0 ? w[n - 1] / w[0] : INFINITY;
    memcpy(L, X, nn * sizeof *L);
    dpotrf_("L", &n, L, &n, &info);
    if (info) goto done;
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < n; j++) R[j + (size_t)i * n] = W[i + (size_t)j * nu]; /* W' */
    dpotrs_("L", &n, &nu, L, &n, R, &n, &info);
    for (int i = 0; i < nu && !info; i++)
        for (int j = 0; j < n; j++) K[i + (size_t)j * nu] = R[j + (size_t)i * n];
done:
    free(L), free(R), free(w), free(work);
    return info;
}

/* One SDP, the gains and our check on s as given; xdiag (when not NULL) receives the geometric
 * means over the grid points of the diagonal of X(rho_k) (NAN if the SDP gave no X). */
static mlpv_status sf_solve(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *opts, mlpv_lpvsyn_sf_result *r,
                            double *xdiag, mlpv_error *err)
{
    double start = mlpv__now();
    if (!r) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(r, 0, sizeof *r);
    r->status = MLPV_CERT_FAILED, r->csdp_code = -1;
    r->gamma = r->sdp_objective = r->check = r->max_abscissa = r->max_cond_x = NAN;
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    if (opts) o = *opts;
    mlpv__lpvn_basis b;
    memset(&b, 0, sizeof b);
    mlpv_lmi *L = NULL;
    mlpv_lmi_sym *X = NULL;
    int *W = NULL, *ncombo = NULL;
    double *y = NULL, *val = NULL, **coef = NULL;
    char note[200] = "";
    mlpv_status st = mlpv_lpvsys_check(s, err);
    int nw = 0, nu = 0, nz = 0;
    if (!st) {
        nw = s->partition[0], nu = s->partition[1], nz = s->partition[2];
        if (s->partition[0] < 0 || nw < 1 || nu < 1 || nz < 1)
            st = MLPV_FAIL(err, MLPV_EINVAL, "state feedback needs a partition with disturbances, "
                           "controls and performance outputs");
    }
    if (!st && !(o.eps >= 0 && o.eps < 1e-2 && o.min_margin >= 0 && o.min_margin < 1 && o.backoff >= 0 &&
                 o.backoff <= 10))
        st = MLPV_FAIL(err, MLPV_EINVAL, "bad synthesis options (eps %g, min_margin %g, backoff %g)", o.eps,
                       o.min_margin, o.backoff);
    if (!st) st = mlpv__lpvsyn_basis(s, &o, &b, note, sizeof note, err);
    if (st) {
        MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", err ? err->message : "bad input");
        goto done;
    }
    int n = s->nx, N = s->npoints, nb = b.nb, Nb = n + nw + nz;
    r->npoints = N, r->nx = n, r->nu = nu, r->nbasis = nb;
    r->K = calloc((size_t)N, sizeof *r->K), r->X = calloc((size_t)nb, sizeof *r->X);
    r->bname = calloc((size_t)nb, sizeof *r->bname);
    X = calloc((size_t)nb, sizeof *X), W = malloc((size_t)N * nu * n * sizeof *W);
    val = malloc((size_t)N * nb * sizeof *val), coef = calloc((size_t)N, sizeof *coef);
    ncombo = calloc((size_t)N, sizeof *ncombo);
    double *grad = malloc((size_t)s->nparams * 2 * nb * sizeof *grad);
    double *tmp = malloc((size_t)MLPV__LPVN_MAX_COMBOS * nb * sizeof *tmp);
    if (!r->K || !r->X || !r->bname || !X || !W || !val || !coef || !ncombo || !grad || !tmp) {
        free(grad), free(tmp);
        st = MLPV_FAIL(err, MLPV_ENOMEM, "state feedback");
        goto done;
    }
    memcpy(r->bname, b.name, (size_t)nb * sizeof *b.name);
    for (int k = 0; k < N && !st; k++) {
        double rho[MLPV_LPVSYS_MAX_PARAMS];
        int nsides[MLPV_LPVSYS_MAX_PARAMS];
        mlpv_lpvsys_point(s, k, rho);
        mlpv__lpvn_basis_eval(&b, rho, val + (size_t)k * nb, grad, nsides);
        ncombo[k] = mlpv__lpvn_rate_terms(&b, grad, nsides, tmp);
        if (!(coef[k] = malloc((size_t)ncombo[k] * nb * sizeof(double))))
            st = MLPV_FAIL(err, MLPV_ENOMEM, "rate terms");
        else memcpy(coef[k], tmp, (size_t)ncombo[k] * nb * sizeof(double));
    }
    free(grad), free(tmp);
    /* the SDP */
    int gv = -1, sv = -1, blk;
    mlpv_mat In = {0};
    if (!st) st = mlpv_lmi_create(&L, err);
    if (!st) st = mlpv_mat_alloc(&In, n, n, err);
    for (int i = 0; i < n && !st; i++) MLPV_AT(&In, i, i) = 1;
    for (int f = 0; f < nb && !st; f++) st = mlpv_lmi_symmetric(L, n, &X[f], err);
    for (int e = 0; e < N * nu * n && !st; e++) st = mlpv_lmi_scalar(L, &W[e], err);
    if (!st) st = mlpv_lmi_scalar(L, &gv, err);
    if (!st) st = mlpv_lmi_objective(L, gv, 1.0, err);
    if (!st) st = mlpv_lmi_scalar(L, &sv, err);
    if (!st) st = mlpv_lmi_objective(L, sv, SIZE_WEIGHT, err);
    for (int k = 0; k < N && !st; k++) {
        blocks bk = point_blocks(s, k, nw, nu, nz);
        const double *v = val + (size_t)k * nb;
        for (int sense = 0; sense < 2 && !st; sense++) { /* eps I <= X(rho_k) <= sigma I */
            st = mlpv_lmi_block(L, n, sense ? MLPV_LMI_NSD : MLPV_LMI_PSD, &blk, err);
            for (int f = 0; f < nb && !st; f++)
                if (v[f] != 0) st = mlpv_lmi_add_var(L, blk, 0, X[f], v[f], err);
            if (!st) st = sense ? mlpv_lmi_add_scalar(L, blk, 0, 0, sv, NULL, n, -1.0, err)
                                : mlpv_lmi_add_const(L, blk, 0, 0, &In, -o.eps, err);
        }
        for (int c = 0; c < ncombo[k] && !st; c++) {
            const double *cf = coef[k] + (size_t)c * nb;
            st = mlpv_lmi_block(L, Nb, MLPV_LMI_NSD, &blk, err);
            for (int f = 0; f < nb && !st; f++) {
                if (v[f] != 0) st = mlpv_lmi_add_sym(L, blk, 0, 0, X[f], &bk.A, NULL, v[f], err);
                if (!st && v[f] != 0)
                    st = mlpv_lmi_add_sym(L, blk, n + nw, 0, X[f], &bk.C1, NULL, v[f], err);
                if (!st && cf[f] != 0) st = mlpv_lmi_add_var(L, blk, 0, X[f], -cf[f], err);
            }
            /* B2 W + W'B2' and D12 W, one scalar W_k(i, j) at a time */
            mlpv_mat Mn = {0}, Mz = {0};
            if (!st) st = mlpv_mat_alloc(&Mn, n, n, err);
            if (!st) st = mlpv_mat_alloc(&Mz, nz, n, err);
            for (int i = 0; i < nu && !st; i++)
                for (int j = 0; j < n && !st; j++) {
                    int var = W[((size_t)k * nu + i) * n + j];
                    mlpv_mat_zero(&Mn), mlpv_mat_zero(&Mz);
                    for (int l = 0; l < n; l++) MLPV_AT(&Mn, l, j) = MLPV_AT(&bk.B2, l, i);
                    for (int l = 0; l < nz; l++) MLPV_AT(&Mz, l, j) = MLPV_AT(&bk.D12, l, i);
                    st = mlpv_lmi_add_scalar(L, blk, 0, 0, var, &Mn, n, 2.0, err);
                    if (!st) st = mlpv_lmi_add_scalar(L, blk, n + nw, 0, var, &Mz, n, 1.0, err);
                }
            mlpv_mat_clear(&Mn), mlpv_mat_clear(&Mz);
            mlpv_mat B1 = bk.B1, D11 = bk.D11;
            if (!st) st = mlpv_lmi_add_const(L, blk, 0, n, &B1, 1.0, err);
            if (!st) st = mlpv_lmi_add_const(L, blk, n + nw, n, &D11, 1.0, err);
            if (!st) st = mlpv_lmi_add_scalar(L, blk, n, n, gv, NULL, nw, -1.0, err);
            if (!st) st = mlpv_lmi_add_scalar(L, blk, n + nw, n + nw, gv, NULL, nz, -1.0, err);
            mlpv_mat IN = {0};
            if (!st && o.eps > 0 && !(st = mlpv_mat_alloc(&IN, Nb, Nb, err))) {
                for (int i = 0; i < Nb; i++) MLPV_AT(&IN, i, i) = o.eps;
                st = mlpv_lmi_add_const(L, blk, 0, 0, &IN, 1.0, err);
            }
            mlpv_mat_clear(&IN);
        }
    }
    mlpv_mat_clear(&In);
    if (st) goto done;
    r->sdp_vars = mlpv_lmi_nvars(L), r->sdp_blocks = mlpv_lmi_nblocks(L);
    r->sdp_size = mlpv_lmi_total_size(L);
    if (!(y = calloc((size_t)r->sdp_vars, sizeof *y))) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "SDP solution");
        goto done;
    }
    mlpv_sdp_info info;
    mlpv_error serr;
    mlpv_error_clear(&serr);
    st = mlpv_lmi_solve(L, &o.sdp, y, &info, &serr);
    r->sdp_seconds = info.seconds, r->csdp_code = info.code;
    if (st == MLPV_EINVAL) {
        MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", serr.message);
        st = MLPV_OK;
        goto done;
    }
    if (st) {
        if (err) *err = serr;
        goto done;
    }
    if (info.outcome == MLPV_SDP_INFEASIBLE || info.outcome == MLPV_SDP_UNBOUNDED || info.outcome == MLPV_SDP_FAILED) {
        MLPV__LPVN_MSG(r, info.outcome == MLPV_SDP_INFEASIBLE ? MLPV_CERT_NOT_CERTIFIED : MLPV_CERT_FAILED,
            "CSDP: %s (code %d)", mlpv_sdp_outcome_name(info.outcome), info.code);
        goto done;
    }
    r->sdp_objective = y[gv];
    for (int f = 0; f < nb && !st; f++) st = mlpv_lmi_sym_value(X[f], y, &r->X[f], err);
    if (st) goto done;
    for (int i = 0; xdiag && i < n; i++) {
        double l = 0;
        for (int k = 0; k < N; k++) {
            double d = 0;
            for (int f = 0; f < nb; f++) d += val[(size_t)k * nb + f] * MLPV_AT(&r->X[f], i, i);
            l += log(fmax(d, 1e-300)) / N;
        }
        xdiag[i] = exp(l);
    }
    /* the gains and our check of the closed loop, point by point */
    /* the same gains and X checked at gamma_opt and backed off by 1e-6 .. 1e-3 and `backoff`: the
     * SDP's optimum is on the LMIs' boundary, where rounding may decide; the smallest gamma that
     * passes is certified */
    double fac[6] = {0}, wq[6], worst = -INFINITY, absc = -INFINITY, cmax = 0, gam = y[gv];
    int nfac = 1, badq[6];
    for (double f = 1e-6; f < o.backoff && f <= 1e-3; f *= 10) fac[nfac++] = f;
    if (o.backoff > 0) fac[nfac++] = o.backoff;
    for (int q = 0; q < nfac; q++) wq[q] = -INFINITY, badq[q] = -1;
    int fail = 0, bad = -1;
    double *Xk = malloc((size_t)n * n * sizeof *Xk), *S = malloc((size_t)n * n * sizeof *S);
    double *Wk = malloc(((size_t)nu * n + 1) * sizeof *Wk), *re = malloc((size_t)n * sizeof *re);
    double *im = malloc((size_t)n * sizeof *im);
    for (int k = 0; k < N && !st && Xk && S && Wk && re && im; k++) {
        const double *v = val + (size_t)k * nb;
        memset(Xk, 0, (size_t)n * n * sizeof *Xk);
        for (int f = 0; f < nb; f++)
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) Xk[i + (size_t)j * n] += v[f] * MLPV_AT(&r->X[f], i, j);
        for (int i = 0; i < nu; i++)
            for (int j = 0; j < n; j++) Wk[i + (size_t)j * nu] = y[W[((size_t)k * nu + i) * n + j]];
        if ((st = mlpv_mat_alloc(&r->K[k], nu, n, err))) break;
        double cond;
        if (gain(n, nu, Xk, Wk, r->K[k].data, &cond)) {
            MLPV__LPVN_MSG(r, MLPV_CERT_NOT_CERTIFIED, "X at point %d is not positive definite", k + 1);
            bad = k, worst = INFINITY;
            break;
        }
        cmax = fmax(cmax, cond);
        blocks bk = point_blocks(s, k, nw, nu, nz);
        for (int c = 0; c < ncombo[k]; c++) {
            const double *cf = coef[k] + (size_t)c * nb;
            memset(S, 0, (size_t)n * n * sizeof *S);
            for (int f = 0; f < nb; f++)
                if (cf[f] != 0)
                    for (int j = 0; j < n; j++)
                        for (int i = 0; i < n; i++) S[i + (size_t)j * n] += cf[f] * MLPV_AT(&r->X[f], i, j);
            for (int q = 0; q < nfac; q++) {
                double w = check_closed_loop(&bk, r->K[k].data, Xk, S, gam * (1 + fac[q]), &fail);
                if (w > wq[q]) wq[q] = w, badq[q] = k;
            }
        }
        mlpv_mat Acl = {0}; /* frozen closed-loop eigenvalues */
        if ((st = mlpv_mat_copy(&Acl, &bk.A, err))) break;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                for (int l = 0; l < nu; l++) MLPV_AT(&Acl, i, j) += MLPV_AT(&bk.B2, i, l) * MLPV_AT(&r->K[k], l, j);
        st = mlpv_mat_eig(&Acl, re, im, err);
        mlpv_mat_clear(&Acl);
        for (int i = 0; i < n && !st; i++) absc = fmax(absc, re[i]);
    }
    int oom = !Xk || !S || !Wk || !re || !im;
    free(Xk), free(S), free(Wk), free(re), free(im);
    if (oom) st = MLPV_FAIL(err, MLPV_ENOMEM, "closed-loop check");
    if (!st && fail) st = MLPV_FAIL(err, MLPV_ENUMERIC, "eigenvalue routine failed in the closed-loop check");
    if (st) goto done;
    int q = 0;
    while (q + 1 < nfac && !(wq[q] < -o.min_margin)) q++;
    if (!(wq[q] < -o.min_margin)) q = 0; /* none passes: report gamma_opt's */
    if (worst != INFINITY) worst = wq[q], bad = badq[q];
    gam *= 1 + fac[q];
    r->check = worst, r->max_abscissa = absc, r->max_cond_x = cmax;
    if (r->status == MLPV_CERT_NOT_CERTIFIED) goto done;
    if (worst < -o.min_margin && absc < 0) {
        r->gamma = gam;
        MLPV__LPVN_MSG(r, MLPV_CERT_CERTIFIED, "closed loop checked at the %d grid points (check %.3g, "
            "abscissa %.3g, cond(X) <= %.3g%s)%s%s", N, worst, absc, cmax,
            gam > y[gv] ? "; gamma backed off from the SDP minimum, which failed the check" : "", note[0] ? "; " : "", note);
    } else {
        char where[200];
        mlpv_lpvsys_point_label(s, bad < 0 ? 0 : bad, where, sizeof where);
        MLPV__LPVN_MSG(r, MLPV_CERT_NOT_CERTIFIED, "the closed loop fails our check at point %d (%s): check "
            "%.3g, abscissa %.3g", bad + 1, where, worst, absc);
    }
done:
    if (st) MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", err ? err->message : "error");
    mlpv_lmi_free(L);
    for (int k = 0; coef && k < s->npoints; k++) free(coef[k]);
    free(coef), free(ncombo), free(val), free(W), free(X), free(y);
    mlpv__lpvn_basis_clear(&b);
    r->seconds = mlpv__now() - start;
    return st;
}

/* r's gains and X from the plant in the coordinates x = T x~ back to the plant's own: K = K~ T^-1,
 * X_b = T X~_b T. */
static void unscale_result(mlpv_lpvsyn_sf_result *r, const double *t)
{
    int n = r->nx;
    for (int k = 0; r->K && k < r->npoints; k++)
        for (int j = 0; r->K[k].data && j < n; j++)
            for (int i = 0; i < r->nu; i++) MLPV_AT(&r->K[k], i, j) /= t[j];
    for (int b = 0; r->X && b < r->nbasis; b++)
        for (int j = 0; r->X[b].data && j < n; j++)
            for (int i = 0; i < n; i++) MLPV_AT(&r->X[b], i, j) *= t[i] * t[j];
}

/* sf_solve on s in the coordinates x = T x~ (As, Bs, Cs: room for s's arrays), r mapped back. */
static mlpv_status sf_solve_scaled(const mlpv_lpvsys *s, const double *t, const mlpv_lpvsyn_options *opts,
                                   double *As, double *Bs, double *Cs, mlpv_lpvsyn_sf_result *r, double *xdiag,
                                   mlpv_error *err)
{
    mlpv__lpvsyn_scale_states(s, t, As, Bs, Cs);
    mlpv_lpvsys sc = *s;
    sc.A = As, sc.B = Bs, sc.C = Cs;
    mlpv_status st = sf_solve(&sc, opts, r, xdiag, err);
    unscale_result(r, t);
    return st;
}

/* A first SDP on the plant scaled uniformly, x = c x~ with c from the Gramians (as the output
 * feedback: on the bridge example X ~ 1e-11 as given, 1e4 below eps = 1e-7, and CSDP stopped
 * with code 5 at gamma 578 against 0.1), on the plant as given when that one fails; its X gives
 * the diagonal state scaling t_i = c sqrt(X~_ii) (geometric means over the points), then the
 * SDP, the gains and the check again on the plant scaled by t, whose K~ and X~ are mapped back:
 * K = K~ T^-1, X_b = T X~_b T (the closed loop A + B2 K = T (A~ + B2~ K~) T^-1, and the check's
 * scale-free value is invariant under the diagonal congruence). When the second's closed loop
 * fails our check and the first's passed, the first is returned (the suspension actuator on
 * the bridge example: first certified at 5.98057, second's SDP 5.98043 failing by 8.4e-6). */
mlpv_status mlpv_lpvsyn_state_feedback(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *opts,
                                       mlpv_lpvsyn_sf_result *r, mlpv_error *err)
{
    double start = mlpv__now();
    if (!r || !s || mlpv_lpvsys_check(s, NULL) || s->partition[0] < 1 || s->partition[1] < 1 || s->partition[2] < 1)
        return sf_solve(s, opts, r, NULL, err); /* which says what is wrong */
    int n = s->nx, N = s->npoints;
    double *t = malloc(2 * (size_t)n * sizeof *t), *xd = t + n, *As = malloc((size_t)N * n * n * sizeof *As);
    double *Bs = malloc((size_t)N * n * s->nu * sizeof *Bs), *Cs = malloc(((size_t)N * s->ny * n + 1) * sizeof *Cs);
    mlpv_status st;
    if (!t || !As || !Bs || !Cs) {
        free(t), free(As), free(Bs), free(Cs);
        mlpv_status e = MLPV_FAIL(err, MLPV_ENOMEM, "scaled plant");
        memset(r, 0, sizeof *r); /* as sf_solve leaves a failed result: status 0 reads as certified */
        r->csdp_code = -1;
        r->gamma = r->sdp_objective = r->check = r->max_abscissa = r->max_cond_x = NAN;
        MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "out of memory (scaled plant)");
        return e;
    }
    double c = mlpv__lpvsyn_gramian_scale(s);
    for (int i = 0; i < n; i++) t[i] = c;
    st = sf_solve_scaled(s, t, opts, As, Bs, Cs, r, xd, err);
    if (!st && c != 1 && !isfinite(r->sdp_objective)) {
        mlpv_lpvsyn_sf_result_clear(r);
        c = 1;
        st = sf_solve(s, opts, r, xd, err);
    }
    if (st || !isfinite(r->sdp_objective)) {
        free(t), free(As), free(Bs), free(Cs);
        r->seconds = mlpv__now() - start;
        return st;
    }
    mlpv_lpvsyn_sf_result r2;
    memset(&r2, 0, sizeof r2);
    for (int i = 0; i < n; i++) t[i] = c * sqrt(xd[i]);
    st = sf_solve_scaled(s, t, opts, As, Bs, Cs, &r2, NULL, err);
    if (!st && (r2.status == MLPV_CERT_CERTIFIED || r->status != MLPV_CERT_CERTIFIED)) {
        r2.sdp_seconds += r->sdp_seconds;
        mlpv_lpvsyn_sf_result_clear(r);
        *r = r2;
    } else { /* the first SDP's gains, certified by the same check, are kept */
        r->sdp_seconds += r2.sdp_seconds;
        mlpv_lpvsyn_sf_result_clear(&r2);
    }
    free(t), free(As), free(Bs), free(Cs);
    r->seconds = mlpv__now() - start;
    return st;
}
