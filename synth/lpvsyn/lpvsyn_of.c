/* Gridded, rate-bounded LPV output feedback (mlpv/lpvsyn.h): one SDP in X_b, Y_b, the
 * per-point Ah, Bh, Ch, Dh and gamma (then, with a back-off, a second one centring X, Y), the
 * controller reconstructed point by point and our own check of the closed loop. */
#include "mlpv/lpvsyn.h"

#include "lpvsyn_impl.h"
#include "lpvsyn_of_impl.h"
#include "lapack.h"
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIZE_WEIGHT 1e-9 /* small: with 1e-6 the size term moved the Grid_Synthesis minimum by 0.3 % (X, Y ~ 1e5 there) */

void mlpv_lpvsyn_of_result_clear(mlpv_lpvsyn_of_result *r)
{
    if (!r) return;
    for (int k = 0; r->AK && k < r->npoints; k++)
        mlpv_mat_clear(&r->AK[k]), mlpv_mat_clear(&r->BK[k]), mlpv_mat_clear(&r->CK[k]), mlpv_mat_clear(&r->DK[k]);
    for (int k = 0; r->AK_rate && k < r->npoints * r->nparams; k++) mlpv_mat_clear(&r->AK_rate[k]);
    free(r->AK), free(r->BK), free(r->CK), free(r->DK), free(r->AK_rate);
    r->AK = r->BK = r->CK = r->DK = r->AK_rate = NULL;
}

static mlpv__of_plant plant_at(const mlpv_lpvsys *s, int k)
{
    int n = s->nx, NU = s->nu, NY = s->ny, nw = s->partition[0], nz = s->partition[2];
    const double *B = s->B + (size_t)k * n * NU, *C = s->C + (size_t)k * NY * n, *D = s->D + (size_t)k * NY * NU;
    mlpv__of_plant p = {n, nw, s->partition[1], nz, s->partition[3], NY, s->A + (size_t)k * n * n,
                        B, B + (size_t)nw * n, C, C + nz, D, D + (size_t)nw * NY, D + nz, D + (size_t)nw * NY + nz, NULL, NULL};
    return p;
}

/* The SDP's variables. */
typedef struct {
    mlpv_lmi_sym *X, *Y;
    int *var; /* per point (or per function of cval): Ah (n n), Bh (n ny), Ch (nu n), Dh (nu ny), column-major */
    int g, sigma, t, per_point;
    int ncv;            /* the controller variables' hat functions (0: free at every point) */
    const double *cval; /* their values at the points (npoints x ncv) */
} vars;

/* The controller variable e at point k: free there, or sum_f h_f(rho_k) var_f on the hats. */
static mlpv_status add_ctrl(mlpv_lmi *L, const vars *v, int k, int blk, int r0, int c0, int e,
                            const mlpv_mat *T, int size, double coef, mlpv_error *err)
{
    if (!v->ncv) return mlpv_lmi_add_scalar(L, blk, r0, c0, v->var[(size_t)k * v->per_point + e], T, size, coef, err);
    mlpv_status st = MLPV_OK;
    for (int f = 0; f < v->ncv && !st; f++) {
        double h = v->cval[(size_t)k * v->ncv + f];
        if (h != 0) st = mlpv_lmi_add_scalar(L, blk, r0, c0, v->var[(size_t)f * v->per_point + e], T, size, coef * h, err);
    }
    return st;
}

/* The SDP's value of controller variable block [e, e + m) at point k into h. */
static void ctrl_value(const vars *v, const double *y, int k, int m, double *h)
{
    for (int e = 0; e < m; e++) {
        if (!v->ncv) {
            h[e] = y[v->var[(size_t)k * v->per_point + e]];
            continue;
        }
        h[e] = 0;
        for (int f = 0; f < v->ncv; f++) h[e] += v->cval[(size_t)k * v->ncv + f] * y[v->var[(size_t)f * v->per_point + e]];
    }
}

/* A matrix with one entry set: E(i, j) = 1 ... as the outer product u v' of two columns. */
static void outer(mlpv_mat *T, const double *u, int su, const double *v, int sv)
{
    for (int j = 0; j < T->cols; j++)
        for (int i = 0; i < T->rows; i++) MLPV_AT(T, i, j) = u[(size_t)i * su] * v[(size_t)j * sv];
}

/* Stage 1 (gfix NAN): minimise g with every LMI <= -eps I and [X I; I Y] >= t I, t >= eps.
 * Stage 2 (the back-off): g <= gfix, X, Y <= sigcap I, every LMI <= t I and
 * [X I; I Y] >= -t I, t minimised: the solution is centred, so the controller's
 * reconstruction (through I - Y X) is better conditioned. */
static mlpv_status build(mlpv_lmi *L, const mlpv_lpvsys *s, const mlpv__lpvn_basis *b, int ny_b,
                         const double *val, double *const *coef, const int *ncombo, double eps,
                         double gfix, double sigcap, vars *v, mlpv_error *err)
{
    int n = s->nx, nw = s->partition[0], nu = s->partition[1], nz = s->partition[2], ny = s->partition[3];
    int nb = b->nb, N = s->npoints, Nb = 2 * n + nw + nz, ow = 2 * n, oz = 2 * n + nw, blk;
    int nyb = ny_b ? nb : 1;
    v->per_point = n * n + n * ny + nu * n + nu * ny;
    mlpv_status st = MLPV_OK;
    for (int f = 0; f < nb && !st; f++) st = mlpv_lmi_symmetric(L, n, &v->X[f], err);
    for (int f = 0; f < nyb && !st; f++) st = mlpv_lmi_symmetric(L, n, &v->Y[f], err);
    for (int e = 0; e < (v->ncv ? v->ncv : N) * v->per_point && !st; e++) st = mlpv_lmi_scalar(L, &v->var[e], err);
    if (!st) st = mlpv_lmi_scalar(L, &v->g, err);
    if (!st) st = mlpv_lmi_scalar(L, &v->sigma, err);
    if (!st) st = mlpv_lmi_scalar(L, &v->t, err);
    if (!st) st = mlpv_lmi_objective(L, v->sigma, SIZE_WEIGHT, err);
    if (!st) st = isnan(gfix) ? mlpv_lmi_objective(L, v->g, 1.0, err) : mlpv_lmi_objective(L, v->t, 1.0, err);
    mlpv_mat one = {0}, In = {0}, At = {0}, Tnn = {0}, Twn = {0}, Tzn = {0}, Tzw = {0}, IN = {0};
    if (!st) st = mlpv_mat_alloc(&one, 1, 1, err);
    if (!st) st = mlpv_mat_alloc(&In, n, n, err);
    if (!st) st = mlpv_mat_alloc(&At, n, n, err);
    if (!st) st = mlpv_mat_alloc(&Tnn, n, n, err);
    if (!st) st = mlpv_mat_alloc(&Twn, nw, n, err);
    if (!st) st = mlpv_mat_alloc(&Tzn, nz, n, err);
    if (!st) st = mlpv_mat_alloc(&Tzw, nz, nw, err);
    if (!st) st = mlpv_mat_alloc(&IN, Nb, Nb, err);
    for (int i = 0; i < n && !st; i++) MLPV_AT(&In, i, i) = 1;
    for (int i = 0; i < Nb && !st; i++) MLPV_AT(&IN, i, i) = eps;
    if (!st) MLPV_AT(&one, 0, 0) = 1;
    /* t >= eps (stage 1); g <= gfix, sigma <= sigcap (stage 2) */
    if (!st && isnan(gfix)) {
        st = mlpv_lmi_block(L, 1, MLPV_LMI_PSD, &blk, err);
        if (!st) st = mlpv_lmi_add_scalar(L, blk, 0, 0, v->t, NULL, 1, 1.0, err);
        if (!st) st = mlpv_lmi_add_const(L, blk, 0, 0, &one, -eps, err);
    }
    for (int c = 0; c < 2 && !st && !isnan(gfix); c++) {
        st = mlpv_lmi_block(L, 1, MLPV_LMI_NSD, &blk, err);
        if (!st) st = mlpv_lmi_add_scalar(L, blk, 0, 0, c ? v->sigma : v->g, NULL, 1, 1.0, err);
        if (!st) st = mlpv_lmi_add_const(L, blk, 0, 0, &one, c ? -sigcap : -gfix, err);
    }
    for (int k = 0; k < N && !st; k++) {
        mlpv__of_plant p = plant_at(s, k);
        const double *vk = val + (size_t)k * nb;
        const int eB = n * n, eC = eB + n * ny, eD = eC + nu * n; /* Ah at 0 */
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) MLPV_AT(&At, i, j) = MLPV__EL(p.A, j, i, n);
        /* [X I; I Y] - t I >= 0; X, Y <= sigma I */
        st = mlpv_lmi_block(L, 2 * n, MLPV_LMI_PSD, &blk, err);
        for (int f = 0; f < nb && !st; f++)
            if (vk[f] != 0) st = mlpv_lmi_add_var(L, blk, 0, v->X[f], vk[f], err);
        for (int f = 0; f < nyb && !st; f++)
            if (!ny_b || vk[f] != 0) st = mlpv_lmi_add_var(L, blk, n, v->Y[f], ny_b ? vk[f] : 1.0, err);
        if (!st) st = mlpv_lmi_add_const(L, blk, n, 0, &In, 1.0, err);
        if (!st) st = mlpv_lmi_add_scalar(L, blk, 0, 0, v->t, NULL, 2 * n, isnan(gfix) ? -1.0 : 1.0, err);
        for (int side = 0; side < 2 && !st; side++) {
            st = mlpv_lmi_block(L, n, MLPV_LMI_NSD, &blk, err);
            for (int f = 0; f < (side ? nyb : nb) && !st; f++) {
                double c = side && !ny_b ? 1.0 : vk[f];
                if (c != 0) st = mlpv_lmi_add_var(L, blk, 0, side ? v->Y[f] : v->X[f], c, err);
            }
            if (!st) st = mlpv_lmi_add_scalar(L, blk, 0, 0, v->sigma, NULL, n, -1.0, err);
        }
        for (int c = 0; c < ncombo[k] && !st; c++) {
            const double *cf = coef[k] + (size_t)c * nb;
            st = mlpv_lmi_block(L, Nb, MLPV_LMI_NSD, &blk, err);
            for (int f = 0; f < nb && !st; f++) { /* A X + X A' - X', C1 X */
                mlpv_mat A = {n, n, n, (double *)p.A}, C1 = {nz, n, p.ldc, (double *)p.C1};
                if (vk[f] != 0) st = mlpv_lmi_add_sym(L, blk, 0, 0, v->X[f], &A, NULL, vk[f], err);
                if (!st && vk[f] != 0) st = mlpv_lmi_add_sym(L, blk, oz, 0, v->X[f], &C1, NULL, vk[f], err);
                if (!st && cf[f] != 0) st = mlpv_lmi_add_var(L, blk, 0, v->X[f], -cf[f], err);
            }
            for (int f = 0; f < nyb && !st; f++) { /* A'Y + Y A + Y', B1'Y */
                double w = ny_b ? vk[f] : 1.0, d = ny_b ? cf[f] : 0.0;
                mlpv_mat B1t = {0};
                if (w != 0) st = mlpv_lmi_add_sym(L, blk, n, n, v->Y[f], &At, NULL, w, err);
                if (!st && d != 0) st = mlpv_lmi_add_var(L, blk, n, v->Y[f], d, err);
                if (!st && w != 0 && !(st = mlpv_mat_alloc(&B1t, nw, n, err))) {
                    for (int j = 0; j < n; j++)
                        for (int i = 0; i < nw; i++) MLPV_AT(&B1t, i, j) = MLPV__EL(p.B1, j, i, n);
                    st = mlpv_lmi_add_sym(L, blk, ow, n, v->Y[f], &B1t, NULL, w, err);
                }
                mlpv_mat_clear(&B1t);
            }
            /* Ah; Ch: B2 Ch + (.)', D12 Ch; Bh: Bh C2 + (.)', D21'Bh' */
            for (int j = 0; j < n && !st; j++)
                for (int i = 0; i < n && !st; i++) {
                    mlpv_mat_zero(&Tnn);
                    MLPV_AT(&Tnn, i, j) = 1;
                    st = add_ctrl(L, v, k, blk, n, 0, i + j * n, &Tnn, n, 1.0, err);
                }
            for (int j = 0; j < n && !st; j++)
                for (int i = 0; i < nu && !st; i++) {
                    double e1[1] = {1};
                    int var1 = eC + i + j * nu;
                    mlpv_mat_zero(&Tnn), mlpv_mat_zero(&Tzn);
                    for (int l = 0; l < n; l++) MLPV_AT(&Tnn, l, j) = MLPV__EL(p.B2, l, i, n);
                    for (int l = 0; l < nz; l++) MLPV_AT(&Tzn, l, j) = MLPV__EL(p.D12, l, i, p.ldc) * e1[0];
                    st = add_ctrl(L, v, k, blk, 0, 0, var1, &Tnn, n, 2.0, err);
                    if (!st) st = add_ctrl(L, v, k, blk, oz, 0, var1, &Tzn, n, 1.0, err);
                }
            for (int j = 0; j < ny && !st; j++)
                for (int i = 0; i < n && !st; i++) {
                    int var1 = eB + i + j * n;
                    mlpv_mat_zero(&Tnn), mlpv_mat_zero(&Twn);
                    for (int l = 0; l < n; l++) MLPV_AT(&Tnn, i, l) = MLPV__EL(p.C2, j, l, p.ldc);
                    for (int l = 0; l < nw; l++) MLPV_AT(&Twn, l, i) = MLPV__EL(p.D21, j, l, p.ldc);
                    st = add_ctrl(L, v, k, blk, n, n, var1, &Tnn, n, 2.0, err);
                    if (!st) st = add_ctrl(L, v, k, blk, ow, n, var1, &Twn, n, 1.0, err);
                }
            /* Dh(a, b): (B2 E C2)' at (y, x), (B2 E D21)' at (w, x), D12 E C2 at (z, y),
             * D12 E D21 at (z, w) */
            for (int bb = 0; bb < ny && !st; bb++)
                for (int a = 0; a < nu && !st; a++) {
                    int var1 = eD + a + bb * nu;
                    outer(&Tnn, p.C2 + bb, p.ldc, p.B2 + (size_t)a * n, 1);
                    outer(&Twn, p.D21 + bb, p.ldc, p.B2 + (size_t)a * n, 1);
                    outer(&Tzn, p.D12 + (size_t)a * p.ldc, 1, p.C2 + bb, p.ldc);
                    outer(&Tzw, p.D12 + (size_t)a * p.ldc, 1, p.D21 + bb, p.ldc);
                    st = add_ctrl(L, v, k, blk, n, 0, var1, &Tnn, n, 1.0, err);
                    if (!st) st = add_ctrl(L, v, k, blk, ow, 0, var1, &Twn, n, 1.0, err);
                    if (!st) st = add_ctrl(L, v, k, blk, oz, n, var1, &Tzn, n, 1.0, err);
                    if (!st) st = add_ctrl(L, v, k, blk, oz, ow, var1, &Tzw, nw, 1.0, err);
                }
            /* constants: A' at (y, x), B1' at (w, x), C1 at (z, y), D11 at (z, w) */
            for (int j = 0; j < n && !st; j++)
                for (int i = 0; i < nw; i++) MLPV_AT(&Twn, i, j) = MLPV__EL(p.B1, j, i, n);
            for (int j = 0; j < n && !st; j++)
                for (int i = 0; i < nz; i++) MLPV_AT(&Tzn, i, j) = MLPV__EL(p.C1, i, j, p.ldc);
            for (int j = 0; j < nw && !st; j++)
                for (int i = 0; i < nz; i++) MLPV_AT(&Tzw, i, j) = MLPV__EL(p.D11, i, j, p.ldc);
            if (!st) st = mlpv_lmi_add_const(L, blk, n, 0, &At, 1.0, err);
            if (!st) st = mlpv_lmi_add_const(L, blk, ow, 0, &Twn, 1.0, err);
            if (!st) st = mlpv_lmi_add_const(L, blk, oz, n, &Tzn, 1.0, err);
            if (!st) st = mlpv_lmi_add_const(L, blk, oz, ow, &Tzw, 1.0, err);
            if (!st) st = mlpv_lmi_add_scalar(L, blk, ow, ow, v->g, NULL, nw, -1.0, err);
            if (!st) st = mlpv_lmi_add_scalar(L, blk, oz, oz, v->g, NULL, nz, -1.0, err);
            if (!st && isnan(gfix) && eps > 0) st = mlpv_lmi_add_const(L, blk, 0, 0, &IN, 1.0, err);
            if (!st && !isnan(gfix)) st = mlpv_lmi_add_scalar(L, blk, 0, 0, v->t, NULL, Nb, -1.0, err);
        }
    }
    mlpv_mat_clear(&one), mlpv_mat_clear(&In), mlpv_mat_clear(&At), mlpv_mat_clear(&Tnn);
    mlpv_mat_clear(&Twn), mlpv_mat_clear(&Tzn), mlpv_mat_clear(&Tzw), mlpv_mat_clear(&IN);
    return st;
}

/* Solve one stage; *ok = 0 (with the message set) when CSDP gave no usable point. */
static mlpv_status solve(const mlpv_lpvsys *s, const mlpv__lpvn_basis *b, int ny_b, const double *val,
                         double *const *coef, const int *ncombo, double eps, double gfix,
                         double sigcap, const mlpv_sdp_options *so, vars *v, double **y, mlpv_lpvsyn_of_result *r,
                         int stage, int *ok, mlpv_error *err)
{
    mlpv_lmi *L = NULL;
    *ok = 0;
    mlpv_status st = mlpv_lmi_create(&L, err);
    if (!st) st = build(L, s, b, ny_b, val, coef, ncombo, eps, gfix, sigcap, v, err);
    if (!st && isnan(gfix)) {
        r->sdp_vars = mlpv_lmi_nvars(L), r->sdp_blocks = mlpv_lmi_nblocks(L);
        r->sdp_size = mlpv_lmi_total_size(L);
    }
    free(*y);
    if (!st && !(*y = calloc((size_t)mlpv_lmi_nvars(L), sizeof **y))) st = MLPV_FAIL(err, MLPV_ENOMEM, "SDP solution");
    mlpv_sdp_info info;
    mlpv_error serr;
    mlpv_error_clear(&serr);
    if (!st) {
        st = mlpv_lmi_solve(L, so, *y, &info, &serr);
        r->sdp_seconds += info.seconds;
        if (isnan(gfix)) r->csdp_code = info.code;
        else r->csdp_code2 = info.code;
        r->sdp_iterations[stage] = info.iterations;
        if (st == MLPV_EINVAL) {
            MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", serr.message);
            st = MLPV_OK;
        } else if (st) {
            if (err) *err = serr;
        } else if (info.outcome == MLPV_SDP_INFEASIBLE || info.outcome == MLPV_SDP_UNBOUNDED ||
                   info.outcome == MLPV_SDP_FAILED) {
            MLPV__LPVN_MSG(r, info.outcome == MLPV_SDP_INFEASIBLE ? MLPV_CERT_NOT_CERTIFIED : MLPV_CERT_FAILED,
                           "CSDP (%s): %s (code %d)", isnan(gfix) ? "minimum gamma" : "back-off",
                           mlpv_sdp_outcome_name(info.outcome), info.code);
        } else *ok = 1;
    }
    mlpv_lmi_free(L);
    return st;
}

/* sum_f c_f V_f (n x n) from the solution. */
static void combine(int n, int nb, const mlpv_lmi_sym *V, const double *c, const double *y, double *out)
{
    memset(out, 0, (size_t)n * n * sizeof *out);
    for (int f = 0; f < nb; f++) {
        if (c[f] == 0) continue;
        for (int j = 0; j < n; j++)
            for (int i = 0; i <= j; i++) {
                double e = c[f] * y[V[f].first + i + j * (j + 1) / 2];
                out[i + (size_t)j * n] += e;
                if (i != j) out[j + (size_t)i * n] += e;
            }
    }
}

/* The rates rho_i' of rate combination c (mlpv__lpvn_rate_terms' order with one slope per
 * parameter, as the file's basis and the constant have). */
static void combo_rates(const mlpv_lpvsys *s, int c, double *rate)
{
    for (int i = s->nparams - 1; i >= 0; i--) {
        const mlpv_lpvsys_param *q = &s->param[i];
        int bounded = isfinite(q->rate[0]) && isfinite(q->rate[1]), nv = bounded && q->rate[0] < q->rate[1] ? 2 : 1;
        rate[i] = bounded ? q->rate[c % nv] : 0;
        c /= nv;
    }
}

/* out = I - Y X (n x n). */
static void i_minus_yx(int n, const double *X, const double *Y, double *out)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double e = i == j;
            for (int l = 0; l < n; l++) e -= Y[i + (size_t)l * n] * X[l + (size_t)j * n];
            out[i + (size_t)j * n] = e;
        }
}

/* The diagonal state scaling x = T x~ that equalises diag(X~) and diag(Y~) (X~ = T^-1 X T^-1,
 * Y~ = T Y T; t_i = (X_ii / Y_ii)^1/4, X_ii, Y_ii geometric means over the points), applied to
 * s's A, B, C into As, Bs, Cs. The controller from y to u does not depend on the plant's state
 * coordinates, so the one designed on the scaled plant serves the original. */
static void scale_plant(const mlpv_lpvsys *s, double c, const vars *v, int nb, int ny_b, const double *val,
                        const double *y, double *work, double *As, double *Bs, double *Cs)
{
    int n = s->nx, N = s->npoints;
    double *X = work, *Y = work + (size_t)n * n, *lx = Y + (size_t)n * n, *ly = lx + n, one = 1;
    memset(lx, 0, 2 * (size_t)n * sizeof *lx);
    for (int k = 0; k < N; k++) {
        combine(n, nb, v->X, val + (size_t)k * nb, y, X);
        combine(n, ny_b ? nb : 1, v->Y, ny_b ? val + (size_t)k * nb : &one, y, Y);
        for (int i = 0; i < n; i++)
            lx[i] += log(fmax(X[i + (size_t)i * n], 1e-300)) / N, ly[i] += log(fmax(Y[i + (size_t)i * n], 1e-300)) / N;
    }
    for (int i = 0; i < n; i++) lx[i] = c * exp(0.25 * (lx[i] - ly[i])); /* t_i */
    mlpv__lpvsyn_scale_states(s, lx, As, Bs, Cs);
}

/* The controller's coordinates N = U S^1/2 from the SVD I - Y X = U S V' at one point (there
 * M' = N^-1 (I - Y X) = S^1/2 V'): the conditioning of I - Y X split evenly between N and M',
 * where N = I puts it all in M'. Returns LAPACK's info, or -1 when memory is short. */
static int balanced_n(int n, const double *X, const double *Y, double *Nm)
{
    int lw = 16 * n + 64, info = -1, one = 1;
    double *a = malloc((size_t)n * n * sizeof *a), *sv = malloc((size_t)n * sizeof *sv);
    double *work = malloc((size_t)lw * sizeof *work), dummy = 0;
    if (a && sv && work) {
        i_minus_yx(n, X, Y, a);
        dgesvd_("A", "N", &n, &n, a, &n, sv, Nm, &n, &dummy, &one, work, &lw, &info);
        for (int j = 0; j < n && !info; j++)
            for (int i = 0; i < n; i++) Nm[i + (size_t)j * n] *= sqrt(sv[j]);
    }
    free(a), free(sv), free(work);
    return info;
}

mlpv_status mlpv_lpvsyn_output_feedback(const mlpv_lpvsys *s, const mlpv_lpvsyn_options *opts,
                                        mlpv_lpvsyn_of_result *r, mlpv_error *err)
{
    double start = mlpv__now();
    if (!r) return MLPV_FAIL(err, MLPV_EINVAL, "result is NULL");
    memset(r, 0, sizeof *r);
    r->status = MLPV_CERT_FAILED, r->csdp_code = r->csdp_code2 = -1;
    r->sdp_iterations[0] = r->sdp_iterations[1] = r->sdp_iterations[2] = -1;
    r->gamma = r->gamma_opt = r->check = r->max_abscissa = r->max_cond_m = r->coupling_check = r->check_bound = NAN;
    mlpv_lpvsyn_options o;
    mlpv_lpvsyn_options_default(&o);
    if (opts) o = *opts;
    mlpv__lpvn_basis b, cb;
    memset(&b, 0, sizeof b), memset(&cb, 0, sizeof cb);
    vars v = {0};
    int *ncombo = NULL;
    double *y = NULL, *val = NULL, **coef = NULL, *grad = NULL, *tmp = NULL, *work = NULL;
    double *As = NULL, *Bs = NULL, *Cs = NULL, *cval = NULL, *cgrad = NULL;
    char note[200] = "";
    mlpv_status st = mlpv_lpvsys_check(s, err);
    int ny_b = o.ybasis != MLPV_LPVNORM_CONSTANT;
    if (!st && (s->partition[0] < 1 || s->partition[1] < 1 || s->partition[2] < 1 || s->partition[3] < 1))
        st = MLPV_FAIL(err, MLPV_EINVAL, "output feedback needs a partition with disturbances, controls, "
                       "performance outputs and measurements");
    if (!st && !(o.eps >= 0 && o.eps < 1e-2 && o.min_margin >= 0 && o.min_margin < 1 && o.backoff >= 0 &&
                 o.backoff <= 10 && (o.ctrl_knots == 0 || (o.ctrl_knots >= 2 && o.ctrl_knots <= MLPV_LPVSYS_MAX_BASIS))))
        st = MLPV_FAIL(err, MLPV_EINVAL, "bad synthesis options (eps %g, min_margin %g, backoff %g, ctrl_knots %d)",
                       o.eps, o.min_margin, o.backoff, o.ctrl_knots);
    if (!st && ny_b && (o.ybasis != o.basis || (o.basis != MLPV_LPVNORM_FILE_BASIS && o.basis != MLPV_LPVNORM_PWL)))
        st = MLPV_FAIL(err, MLPV_EINVAL, "Y(rho) may be constant or use X's basis when that is the file's basis "
                       "or pwl (a rate-dependent controller needs one slope per point)");
    for (int k = 0; !st && k < s->npoints; k++) {
        mlpv__of_plant p = plant_at(s, k);
        for (int j = 0; j < p.nu; j++)
            for (int i = 0; i < p.ny && !st; i++)
                if (MLPV__EL(p.D22, i, j, p.ldc) != 0) {
                    char where[200];
                    mlpv_lpvsys_point_label(s, k, where, sizeof where);
                    st = MLPV_FAIL(err, MLPV_EINVAL, "D22 (measurement %d, control %d) is not zero at point %d "
                                   "(%s): output feedback needs D22 = 0", i + 1, j + 1, k + 1, where);
                }
    }
    if (!st) st = mlpv__lpvsyn_basis(s, &o, &b, note, sizeof note, err);
    if (st) {
        MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", err ? err->message : "bad input");
        goto done;
    }
    int n = s->nx, N = s->npoints, nb = b.nb, nu = s->partition[1], ny = s->partition[3], np = s->nparams;
    int nyb = ny_b ? nb : 1;
    r->npoints = N, r->nx = n, r->nu = nu, r->ny = ny, r->nparams = np, r->nbasis_x = nb, r->nbasis_y = nyb;
    r->rate_dependent = ny_b;
    r->AK = calloc((size_t)N, sizeof *r->AK), r->BK = calloc((size_t)N, sizeof *r->BK);
    r->CK = calloc((size_t)N, sizeof *r->CK), r->DK = calloc((size_t)N, sizeof *r->DK);
    if (ny_b) r->AK_rate = calloc((size_t)N * np, sizeof *r->AK_rate);
    v.X = calloc((size_t)nb, sizeof *v.X), v.Y = calloc((size_t)nyb, sizeof *v.Y);
    if (o.ctrl_knots) { /* the controller variables' hats */
        mlpv_lpvnorm_options co;
        mlpv_lpvnorm_options_default(&co);
        co.basis = MLPV_LPVNORM_PWL, co.knots = o.ctrl_knots;
        char cnote[200];
        if ((st = mlpv__lpvn_basis_make(s, &co, &cb, cnote, sizeof cnote, err))) {
            MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", err ? err->message : "controller basis");
            goto done;
        }
        v.ncv = cb.nb;
        if (!(cval = malloc((size_t)N * cb.nb * sizeof *cval)) || !(cgrad = malloc((size_t)np * 2 * cb.nb * sizeof *cgrad))) {
            st = MLPV_FAIL(err, MLPV_ENOMEM, "controller basis");
            goto done;
        }
        for (int k = 0; k < N; k++) {
            double rho[MLPV_LPVSYS_MAX_PARAMS];
            int nsides[MLPV_LPVSYS_MAX_PARAMS];
            mlpv_lpvsys_point(s, k, rho);
            mlpv__lpvn_basis_eval(&cb, rho, cval + (size_t)k * cb.nb, cgrad, nsides);
        }
        v.cval = cval;
    }
    v.var = malloc(((size_t)(v.ncv ? v.ncv : N) * (n * n + n * ny + nu * n + nu * ny)) * sizeof *v.var);
    val = malloc((size_t)N * nb * sizeof *val), coef = calloc((size_t)N, sizeof *coef);
    ncombo = calloc((size_t)N, sizeof *ncombo);
    grad = malloc((size_t)N * np * 2 * nb * sizeof *grad);
    tmp = malloc((size_t)MLPV__LPVN_MAX_COMBOS * nb * sizeof *tmp);
    work = malloc((size_t)8 * n * n * sizeof *work);
    if (!r->AK || !r->BK || !r->CK || !r->DK || (ny_b && !r->AK_rate) || !v.X || !v.Y || !v.var || !val ||
        !coef || !ncombo || !grad || !tmp || !work) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "output feedback");
        goto done;
    }
    for (int k = 0; k < N && !st; k++) {
        double rho[MLPV_LPVSYS_MAX_PARAMS];
        int nsides[MLPV_LPVSYS_MAX_PARAMS];
        mlpv_lpvsys_point(s, k, rho);
        mlpv__lpvn_basis_eval(&b, rho, val + (size_t)k * nb, grad + (size_t)k * np * 2 * nb, nsides);
        for (int i = 0; ny_b && i < np && !st; i++)
            if (nsides[i] != 1) {
                char where[200];
                mlpv_lpvsys_point_label(s, k, where, sizeof where);
                st = MLPV_FAIL(err, MLPV_EINVAL, "Y(rho) on pwl hats: point %d (%s) is a knot of parameter %d, "
                               "where Y has two slopes and the controller no single rate term (choose knots "
                               "between the grid points)", k + 1, where, i + 1);
            }
        ncombo[k] = mlpv__lpvn_rate_terms(&b, grad + (size_t)k * np * 2 * nb, nsides, tmp);
        if (!(coef[k] = malloc((size_t)ncombo[k] * nb * sizeof(double))))
            st = MLPV_FAIL(err, MLPV_ENOMEM, "rate terms");
        else memcpy(coef[k], tmp, (size_t)ncombo[k] * nb * sizeof(double));
    }
    int ok = 0;
    mlpv_lpvsys sc = *s;
    if (!st && (!(As = malloc((size_t)N * n * n * sizeof *As)) || !(Bs = malloc((size_t)N * n * s->nu * sizeof *Bs)) ||
        !(Cs = malloc((size_t)N * s->ny * n * sizeof *Cs)))) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "scaled plant");
        goto done;
    }
    /* the first SDP on the plant scaled uniformly (X and Y of one size), then again on the
     * plant scaled state by state from its solution (every step after on that plant). When the
     * pre-scaled SDP fails, the first SDP runs on the plant as given (a suspension actuator on
     * the bridge example: code 5 with c = 2^-10, certified without) */
    double c0 = mlpv__lpvsyn_gramian_scale(s), *t = work;
    for (int i = 0; i < n; i++) t[i] = c0;
    mlpv__lpvsyn_scale_states(s, t, As, Bs, Cs);
    sc.A = As, sc.B = Bs, sc.C = Cs;
    if (!st) st = solve(&sc, &b, ny_b, val, coef, ncombo, o.eps, NAN, 0, &o.sdp, &v, &y, r, 0, &ok, err);
    if (!st && !ok && c0 != 1) {
        c0 = 1, r->status = MLPV_CERT_FAILED, r->message[0] = 0;
        st = solve(s, &b, ny_b, val, coef, ncombo, o.eps, NAN, 0, &o.sdp, &v, &y, r, 0, &ok, err);
    }
    if (st || !ok) goto done;
    scale_plant(s, c0, &v, nb, ny_b, val, y, work, As, Bs, Cs);
    s = &sc;
    st = solve(s, &b, ny_b, val, coef, ncombo, o.eps, NAN, 0, &o.sdp, &v, &y, r, 1, &ok, err);
    if (st || !ok) goto done;
    r->gamma_opt = y[v.g];
    double gam = y[v.g];
    if (o.backoff > 0) {
        gam = y[v.g] * (1 + o.backoff);
        double sigcap = 10 * y[v.sigma];
        if (!(st = solve(s, &b, ny_b, val, coef, ncombo, o.eps, gam, sigcap, &o.sdp, &v, &y, r, 2, &ok, err)) && !ok)
            goto done;
        if (st) goto done;
    }
    /* the controller and our check, point by point */
    double *X = work, *Y = X + n * n, *Xd = Y + n * n, *Yd = Xd + n * n, *Z = Yd + n * n, *AKc = Z + n * n;
    double worst = -INFINITY, absc = -INFINITY, cmax = 0, cpl = -INFINITY, one = 1, bmax = 0;
    int fail = 0, bad = -1, pp = v.per_point;
    /* the controller's coordinates: N constant (chosen at the middle point), M' = N^-1 (I - Y X) */
    double *Nm = malloc((size_t)n * n * sizeof *Nm), *Mt = malloc((size_t)n * n * sizeof *Mt);
    if (!Nm || !Mt) st = MLPV_FAIL(err, MLPV_ENOMEM, "controller");
    if (!st) {
        combine(n, nb, v.X, val + (size_t)(N / 2) * nb, y, X);
        combine(n, nyb, v.Y, ny_b ? val + (size_t)(N / 2) * nb : &one, y, Y);
        if (balanced_n(n, X, Y, Nm)) free(Nm), Nm = NULL; /* then N = I */
    }
    for (int k = 0; k < N && !st; k++) {
        mlpv__of_plant p = plant_at(s, k);
        const double *vk = val + (size_t)k * nb;
        combine(n, nb, v.X, vk, y, X);
        combine(n, nyb, v.Y, ny_b ? vk : &one, y, Y);
        if (Nm) {
            i_minus_yx(n, X, Y, Mt);
            if (mlpv__of_lsolve(n, n, Nm, Mt)) {
                MLPV__LPVN_MSG(r, MLPV_CERT_NOT_CERTIFIED, "the controller's coordinates N are singular at point %d", k + 1);
                bad = k, worst = INFINITY;
                break;
            }
            p.N = Nm, p.Mt = Mt;
        }
        double *h = malloc(((size_t)pp + 1) * sizeof *h);
        if (!h) {
            st = MLPV_FAIL(err, MLPV_ENOMEM, "controller");
            break;
        }
        ctrl_value(&v, y, k, pp, h);
        st = mlpv_mat_alloc(&r->AK[k], n, n, err);
        if (!st) st = mlpv_mat_alloc(&r->BK[k], n, ny, err);
        if (!st) st = mlpv_mat_alloc(&r->CK[k], nu, n, err);
        if (!st) st = mlpv_mat_alloc(&r->DK[k], nu, ny, err);
        double cond = INFINITY;
        int info = st ? 0 : mlpv__of_controller(&p, X, Y, h, h + n * n, h + n * n + n * ny,
                                                h + n * n + n * ny + nu * n, r->AK[k].data, r->BK[k].data,
                                                r->CK[k].data, r->DK[k].data, Z, &cond);
        free(h);
        if (st) break;
        if (info) {
            MLPV__LPVN_MSG(r, MLPV_CERT_NOT_CERTIFIED, "M' = N^-1 (I - Y X) is singular at point %d: no controller", k + 1);
            bad = k, worst = INFINITY;
            break;
        }
        cmax = fmax(cmax, cond);
        for (int i = 0; ny_b && i < np && !st; i++) { /* AK_rate_i = -N^-1 (dY/drho_i) Z */
            mlpv_mat *R = &r->AK_rate[(size_t)k * np + i];
            if ((st = mlpv_mat_alloc(R, n, n, err))) break;
            combine(n, nb, v.Y, grad + ((size_t)k * np * 2 + (size_t)i * 2) * nb, y, Yd);
            for (int j = 0; j < n; j++)
                for (int a = 0; a < n; a++) {
                    double e = 0;
                    for (int l = 0; l < n; l++) e -= Yd[a + (size_t)l * n] * Z[l + (size_t)j * n];
                    MLPV_AT(R, a, j) = e;
                }
            if (Nm && mlpv__of_lsolve(n, n, Nm, R->data)) st = MLPV_FAIL(err, MLPV_ENUMERIC, "N is singular");
        }
        for (int c = 0; c < ncombo[k] && !st; c++) {
            const double *cf = coef[k] + (size_t)c * nb;
            combine(n, nb, v.X, cf, y, Xd);
            if (ny_b) combine(n, nb, v.Y, cf, y, Yd);
            else memset(Yd, 0, (size_t)n * n * sizeof *Yd);
            /* A_K at this rate, as returned: AK + sum_i rho_i' AK_rate_i */
            double rate[MLPV_LPVSYS_MAX_PARAMS];
            combo_rates(s, c, rate);
            memcpy(AKc, r->AK[k].data, (size_t)n * n * sizeof *AKc);
            for (int i = 0; ny_b && i < np; i++)
                for (int e = 0; e < n * n; e++) AKc[e] += rate[i] * r->AK_rate[(size_t)k * np + i].data[e];
            double cp, ab, bd;
            double w = mlpv__of_check(&p, X, Y, Xd, Yd, AKc, r->BK[k].data, r->CK[k].data, r->DK[k].data,
                                      gam, &cp, &ab, &bd, &fail);
            if (w > worst) worst = w, bad = k;
            if (!(bd <= bmax)) bmax = bd; /* the largest rounding bound (NaN, Inf kept) */
            cpl = fmax(cpl, cp);
        }
        /* frozen eigenvalues: the controller at rho' = 0 (the rate term is not a frozen
         * quantity: at a rate vertex the LMI holds with P' and need not give a stable A) */
        memset(Xd, 0, (size_t)n * n * sizeof *Xd), memset(Yd, 0, (size_t)n * n * sizeof *Yd);
        double cp, ab, bd;
        mlpv__of_check(&p, X, Y, Xd, Yd, r->AK[k].data, r->BK[k].data, r->CK[k].data, r->DK[k].data, gam,
                       &cp, &ab, &bd, &fail);
        absc = fmax(absc, ab);
    }
    free(Nm), free(Mt);
    int zero_rate = 1; /* rho' = 0 is an admissible motion: then the frozen loops must be stable */
    for (int i = 0; i < np; i++) zero_rate &= s->param[i].rate[0] <= 0 && s->param[i].rate[1] >= 0;
    if (!st && fail) st = MLPV_FAIL(err, MLPV_ENUMERIC, "eigenvalue routine failed in the closed-loop check");
    if (st) goto done;
    r->check = worst, r->max_abscissa = absc, r->max_cond_m = cmax, r->coupling_check = cpl;
    r->check_bound = bmax;
    if (r->status == MLPV_CERT_NOT_CERTIFIED) goto done;
    if (worst < -o.min_margin && cpl < -o.min_margin && (absc < 0 || !zero_rate)) {
        r->gamma = gam;
        MLPV__LPVN_MSG(r, MLPV_CERT_CERTIFIED, "closed loop checked at the %d grid points (gamma_opt %.6g, check "
            "%.3g, [X I; I Y] %.3g, abscissa %.3g, cond(M') <= %.3g)%s%s", N, r->gamma_opt, worst, cpl, absc,
            cmax, note[0] ? "; " : "", note);
    } else {
        char where[200];
        mlpv_lpvsys_point_label(s, bad < 0 ? 0 : bad, where, sizeof where);
        MLPV__LPVN_MSG(r, MLPV_CERT_NOT_CERTIFIED, "the closed loop fails our check at point %d (%s): check %.3g, "
            "[X I; I Y] %.3g, abscissa %.3g", bad + 1, where, worst, cpl, absc);
    }
done:
    if (st) MLPV__LPVN_MSG(r, MLPV_CERT_FAILED, "%s", err ? err->message : "error");
    for (int k = 0; coef && k < s->npoints; k++) free(coef[k]);
    free(coef), free(ncombo), free(val), free(grad), free(tmp), free(work), free(y);
    free(v.X), free(v.Y), free(v.var), free(As), free(Bs), free(Cs), free(cval), free(cgrad);
    mlpv__lpvn_basis_clear(&b);
    mlpv__lpvn_basis_clear(&cb);
    r->seconds = mlpv__now() - start;
    return st;
}
