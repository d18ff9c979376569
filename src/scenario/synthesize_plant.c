/* The bridge's generalized plant for LPV synthesis on a grid of vehicle 1's position, the
 * frozen closed loop with a synthesised controller, and that controller as the simulation
 * needs it (mlpv/synthesize.h). */
#include "mlpv/synthesize.h"

#include "mlpv/analyze.h"
#include "mlpv/cert.h"
#include "mlpv/lpv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) (M)[(i) + (j) * (size_t)(ld)]

static double grid_value(const mlpv_synthesize_spec *s, int k)
{
    return s->count > 1 ? s->from + (s->to - s->from) * k / (s->count - 1) : s->from;
}

/* Actuator a's column in the full state x (p->nx): f@X a force on the structure, bw(X); fsusp.V
 * the suspension's force pair, G in vehicle V's states and bw(zeta_j) h_j for its contacts. */
static void actuator_column(const mlpv_plant *p, const mlpv_synthesize_spec *s, int a, const double *zeta,
                            double *b, double *bw)
{
    int ns = p->ns;
    memset(b, 0, (size_t)p->nx * sizeof *b);
    if (!s->susp_vehicle) {
        p->cont->eval(p->cont, s->actuator[a], b, NULL, NULL, NULL);
        return;
    }
    int v = s->susp_vehicle - 1, q;
    double G[8], h[MLPV_MAX_CONTACTS];
    mlpv_lpv_susp_actuator(&p->veh[v], G, h, &q);
    for (int i = 0; i < p->veh[v].ns; i++) b[p->veh_offset[v] + i] = G[i];
    for (int j = 0; j < p->ncontacts; j++) {
        if (p->contact_veh[j] != v) continue;
        p->cont->eval(p->cont, zeta[j], bw, NULL, NULL, NULL);
        for (int i = 0; i < ns; i++) b[i] += bw[i] * h[p->contact_local[j]];
    }
}

/* Point k of sys from the frozen system f (channels: w inputs, z then the bridge y outputs),
 * the actuator columns and the stroke measurements added, weights applied, states
 * keep[0..nkeep). */
static void fill_point(const mlpv_plant *p, const mlpv_synthesize_spec *s, const mlpv_ss *f,
                       const mlpv_lpv_channels *ch, const int *keep, int k, const double *zeta,
                       mlpv_lpvsys *sys, double *b, double *bw, double *cv)
{
    int nx = sys->nx, nu = sys->nu, ny = sys->ny, nd = ch->nu, nz = s->nz, na = s->nu;
    int nw = sys->partition[0]; /* nd disturbances then the sensor noises */
    double *A = sys->A + (size_t)k * nx * nx, *B = sys->B + (size_t)k * nx * nu;
    double *C = sys->C + (size_t)k * ny * nx, *D = sys->D + (size_t)k * ny * nu;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < nx; j++) AT(A, nx, i, j) = MLPV_AT(&f->A, keep[i], keep[j]);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < nd; j++) AT(B, nx, i, j) = MLPV_AT(&f->B, keep[i], j);
    /* output row r of f: z rows 0..nz-1 (weighted), y rows after the effort rows */
    for (int r = 0; r < ch->ny; r++) {
        int row = r < nz ? r : r + na;
        double wgt = r < nz ? s->z_weight[r] : 1;
        for (int j = 0; j < nx; j++) AT(C, ny, row, j) = wgt * MLPV_AT(&f->C, r, keep[j]);
        for (int j = 0; j < nd; j++) AT(D, ny, row, j) = wgt * MLPV_AT(&f->D, r, j);
    }
    if (s->susp_vehicle && s->ny) { /* y = the stroke state of vehicle V */
        int v = s->susp_vehicle - 1, q;
        double G[8], h[MLPV_MAX_CONTACTS];
        mlpv_lpv_susp_actuator(&p->veh[v], G, h, &q);
        for (int j = 0; j < nx; j++) AT(C, ny, nz + na, j) = keep[j] == p->veh_offset[v] + q;
    }
    if (nw > nd)
        for (int i = 0; i < s->ny; i++) AT(D, ny, nz + na + i, nd + i) = s->noise;
    int ns = p->ns;
    for (int a = 0; a < na; a++) {
        int col = nw + a;
        actuator_column(p, s, a, zeta, b, bw);
        for (int i = 0; i < nx; i++) AT(B, nx, i, col) = b[keep[i]];
        for (int r = 0; r < ch->ny; r++) {
            if (ch->out_kind[r] != MLPV_OUT_A) continue; /* a force accelerates the deck at once */
            p->cont->eval(p->cont, ch->out_x[r], NULL, NULL, cv, NULL);
            double d = 0;
            for (int i = 0; i < ns; i++) d += cv[i] * b[i]; /* the full continuum: as for d */
            int row = r < nz ? r : r + na;
            AT(D, ny, row, col) = (r < nz ? s->z_weight[r] : 1) * d;
        }
        AT(D, ny, nz + a, col) = s->effort;
    }
}

static mlpv_status names(const mlpv_synthesize_spec *s, const mlpv_ss *f, const mlpv_lpv_channels *ch,
                         const int *keep, mlpv_lpvsys *sys)
{
    for (int i = 0; i < sys->nx; i++) snprintf(sys->xname[i], MLPV_NAME_LEN, "%s", f->xname[keep[i]]);
    int nw = sys->partition[0];
    for (int j = 0; j < ch->nu; j++) snprintf(sys->uname[j], MLPV_NAME_LEN, "%s", ch->uname[j]);
    for (int j = ch->nu; j < nw; j++) snprintf(sys->uname[j], MLPV_NAME_LEN, "noise%d", j - ch->nu + 1);
    for (int a = 0; a < s->nu; a++)
        if (s->susp_vehicle) snprintf(sys->uname[nw + a], MLPV_NAME_LEN, "fsusp.%d", s->susp_vehicle);
        else snprintf(sys->uname[nw + a], MLPV_NAME_LEN, "f@%.6g", s->actuator[a]);
    for (int r = 0; r < ch->ny; r++)
        snprintf(sys->yname[r < s->nz ? r : r + s->nu], MLPV_NAME_LEN, "%s", ch->yname[r]);
    if (s->susp_vehicle && s->ny) snprintf(sys->yname[s->nz + s->nu], MLPV_NAME_LEN, "%s", s->y[0]);
    for (int a = 0; a < s->nu; a++) snprintf(sys->yname[s->nz + a], MLPV_NAME_LEN, "effort%d", a + 1);
    snprintf(sys->param[0].name, MLPV_NAME_LEN, "X1");
    return MLPV_OK;
}

mlpv_status mlpv_synthesize_plant(const mlpv_plant *p, const mlpv_synthesize_spec *s, int modes,
                                  mlpv_lpvsys *sys, mlpv_error *err)
{
    if (!sys) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(sys, 0, sizeof *sys);
    if (!p || !s) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    if (s->nw < 1 || s->nu < 1 || s->nz < 1 || s->count < 1)
        return MLPV_FAIL(err, MLPV_EINVAL, "synthesize: a disturbance, an actuator, a performance output "
                         "and a grid point are needed");
    const char *in[MLPV_SYN_MAX_CH], *out[2 * MLPV_SYN_MAX_CH];
    for (int i = 0; i < s->nw; i++) in[i] = s->w[i];
    for (int i = 0; i < s->nz; i++) out[i] = s->z[i];
    int nyb = s->susp_vehicle ? 0 : s->ny; /* bridge measurements: channels of the LPV form */
    for (int i = 0; i < nyb; i++) out[s->nz + i] = s->y[i];
    mlpv_lpv_channels ch;
    memset(&ch, 0, sizeof ch);
    int m = p->ncontacts, *keep = malloc((size_t)p->nx * sizeof *keep), nkeep = 0;
    double *zeta = malloc((size_t)(m + 1) * sizeof *zeta), *zd = malloc((size_t)(m + 1) * sizeof *zd);
    double *bw = malloc((size_t)p->ns * sizeof *bw), *cv = malloc((size_t)p->ns * sizeof *cv);
    double *b = malloc((size_t)p->nx * sizeof *b);
    mlpv_ss f;
    memset(&f, 0, sizeof f);
    mlpv_status st = MLPV_OK;
    if (!keep || !zeta || !zd || !bw || !cv || !b) {
        st = MLPV_FAIL(err, MLPV_ENOMEM, "synthesis plant");
        goto done;
    }
    if (s->susp_vehicle && (s->nu != 1 || s->ny > 1 || s->susp_vehicle > p->nveh)) {
        st = MLPV_FAIL(err, MLPV_EINVAL, "synthesize: a suspension actuator comes alone, with its stroke");
        goto done;
    }
    if ((st = mlpv_lpv_channels_parse(p, in, s->nw, out, s->nz + nyb, &ch, err)) ||
        (st = mlpv_cert_keep_states(p, modes, keep, &nkeep, err)))
        goto done;
    int nw = ch.nu + (s->noise > 0 ? s->ny : 0), count = s->count;
    if ((st = mlpv_lpvsys_alloc(sys, 1, &count, nkeep, nw + s->nu, s->nz + s->nu + s->ny, 0, err))) goto done;
    sys->param[0].rate[0] = s->rate[0], sys->param[0].rate[1] = s->rate[1];
    sys->partition[0] = nw, sys->partition[1] = s->nu;
    sys->partition[2] = s->nz + s->nu, sys->partition[3] = s->ny;
    for (int k = 0; k < count && !st; k++) {
        double X = grid_value(s, k);
        sys->param[0].values[k] = X;
        if ((st = mlpv_analyze_contacts(p, X, 0, zeta, zd, NULL, err)) ||
            (st = mlpv_lpv_frozen(p, &ch, zeta, zd, &f, err)))
            break;
        if (k == 0) names(s, &f, &ch, keep, sys);
        fill_point(p, s, &f, &ch, keep, k, zeta, sys, b, bw, cv);
        mlpv_ss_clear(&f);
    }
    if (!st) st = mlpv_lpvsys_check(sys, err);
done:
    if (st) mlpv_lpvsys_clear(sys);
    mlpv_ss_clear(&f);
    mlpv_lpv_channels_clear(&ch);
    free(keep), free(zeta), free(zd), free(bw), free(cv), free(b);
    return st;
}

/* A_K at point k and rate (the rate-dependent term of a file-basis Y added). */
static void controller_a(const mlpv_lpvsyn_of_result *r, int k, double rate, double *A)
{
    int n = r->nx;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double a = MLPV_AT(&r->AK[k], i, j);
            if (r->rate_dependent && r->AK_rate) a += rate * MLPV_AT(&r->AK_rate[(size_t)k * r->nparams], i, j);
            AT(A, n, i, j) = a;
        }
}

/* out(r0.., c0..) += L K R: L (n1 x nl, column-major, leading dimension ldl), K (nl x nr,
 * NULL: the identity), R (nr x n2, leading dimension ldr); out with leading dimension ldo. */
static void add_lkr(double *out, int ldo, int r0, int c0, int n1, int n2, const double *L, int ldl, int nl,
                    const mlpv_mat *K, int nr, const double *R, int ldr)
{
    for (int i = 0; i < n1; i++)
        for (int j = 0; j < n2; j++) {
            double v = 0;
            for (int q = 0; q < nl; q++) {
                double lk = 0;
                if (!K) lk = q < nr ? L[i + (size_t)q * ldl] * R[q + (size_t)j * ldr] : 0;
                else
                    for (int s = 0; s < nr; s++) lk += MLPV_AT(K, q, s) * R[s + (size_t)j * ldr];
                v += K ? L[i + (size_t)q * ldl] * lk : lk;
            }
            out[r0 + i + (size_t)(c0 + j) * ldo] += v;
        }
}

static void copy_block(double *out, int ldo, int r0, int c0, int n1, int n2, const double *M, int ldm)
{
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n1; i++) out[r0 + i + (size_t)(c0 + j) * ldo] = M[i + (size_t)j * ldm];
}

mlpv_status mlpv_synthesize_close_frozen(const mlpv_lpvsys *sys, const mlpv_lpvsyn_of_result *r, double rate,
                                         mlpv_lpvsys *cl, mlpv_error *err)
{
    if (!cl) return MLPV_FAIL(err, MLPV_EINVAL, "system is NULL");
    memset(cl, 0, sizeof *cl);
    if (!sys || !r || !r->AK || r->npoints != sys->npoints)
        return MLPV_FAIL(err, MLPV_EINVAL, "plant and controller do not match");
    int nx = sys->nx, nw = sys->partition[0], nu = sys->partition[1], nz = sys->partition[2],
        ny = sys->partition[3], nk = r->nx, n = nx + nk;
    if (r->nu != nu || r->ny != ny) return MLPV_FAIL(err, MLPV_EINVAL, "controller channels do not match");
    for (int k = 0; k < r->npoints; k++)
        if ((nk && !r->AK[k].data) || !r->DK[k].data)
            return MLPV_FAIL(err, MLPV_EINVAL, "the synthesis gave no controller at point %d", k + 1);
    int count = sys->param[0].count;
    mlpv_status st = mlpv_lpvsys_alloc(cl, 1, &count, n, nw, nz, 0, err);
    if (st) return st;
    memcpy(cl->param[0].name, sys->param[0].name, MLPV_NAME_LEN);
    cl->param[0].rate[0] = sys->param[0].rate[0], cl->param[0].rate[1] = sys->param[0].rate[1];
    double *AK = malloc((size_t)nk * nk * sizeof *AK + sizeof(double));
    if (!AK) {
        mlpv_lpvsys_clear(cl);
        return MLPV_FAIL(err, MLPV_ENOMEM, "closed loop");
    }
    int NU = sys->nu, NY = sys->ny;
    /* with D22 = 0 (the synthesis refuses otherwise), u = C_K x_K + D_K (C2 x + D21 w):
     *   A_cl = [A + B2 D_K C2, B2 C_K; B_K C2, A_K]   B_cl = [B1 + B2 D_K D21; B_K D21]
     *   C_cl = [C1 + D12 D_K C2, D12 C_K]             D_cl = D11 + D12 D_K D21 */
    for (int k = 0; k < sys->npoints; k++) {
        const double *A = sys->A + (size_t)k * nx * nx, *B = sys->B + (size_t)k * nx * NU;
        const double *C = sys->C + (size_t)k * NY * nx, *D = sys->D + (size_t)k * NY * NU;
        const double *B2 = B + (size_t)nw * nx, *C2 = C + nz, *D12 = D + (size_t)nw * NY, *D21 = D + nz;
        double *Ac = cl->A + (size_t)k * n * n, *Bc = cl->B + (size_t)k * n * nw;
        double *Cc = cl->C + (size_t)k * nz * n, *Dc = cl->D + (size_t)k * nz * nw;
        const mlpv_mat *BK = &r->BK[k], *CK = &r->CK[k], *DK = &r->DK[k];
        controller_a(r, k, rate, AK);
        copy_block(Ac, n, 0, 0, nx, nx, A, nx);
        add_lkr(Ac, n, 0, 0, nx, nx, B2, nx, nu, DK, ny, C2, NY);
        add_lkr(Ac, n, 0, nx, nx, nk, B2, nx, nu, NULL, nu, CK->data, nu);
        add_lkr(Ac, n, nx, 0, nk, nx, BK->data, nk, ny, NULL, ny, C2, NY);
        copy_block(Ac, n, nx, nx, nk, nk, AK, nk);
        copy_block(Bc, n, 0, 0, nx, nw, B, nx);
        add_lkr(Bc, n, 0, 0, nx, nw, B2, nx, nu, DK, ny, D21, NY);
        add_lkr(Bc, n, nx, 0, nk, nw, BK->data, nk, ny, NULL, ny, D21, NY);
        copy_block(Cc, nz, 0, 0, nz, nx, C, NY);
        add_lkr(Cc, nz, 0, 0, nz, nx, D12, NY, nu, DK, ny, C2, NY);
        add_lkr(Cc, nz, 0, nx, nz, nk, D12, NY, nu, NULL, nu, CK->data, nu);
        copy_block(Dc, nz, 0, 0, nz, nw, D, NY);
        add_lkr(Dc, nz, 0, 0, nz, nw, D12, NY, nu, DK, ny, D21, NY);
    }
    for (int k = 0; k < count; k++) cl->param[0].values[k] = sys->param[0].values[k];
    for (int i = 0; i < nx; i++) snprintf(cl->xname[i], MLPV_NAME_LEN, "%s", sys->xname[i]);
    for (int i = 0; i < nk; i++) snprintf(cl->xname[nx + i], MLPV_NAME_LEN, "k%d", i + 1);
    for (int j = 0; j < nw; j++) snprintf(cl->uname[j], MLPV_NAME_LEN, "%s", sys->uname[j]);
    for (int i = 0; i < nz; i++) snprintf(cl->yname[i], MLPV_NAME_LEN, "%s", sys->yname[i]);
    free(AK);
    return mlpv_lpvsys_check(cl, err);
}

mlpv_status mlpv_synthesize_controller(const mlpv_synthesize_spec *s, const mlpv_lpvsys *sys,
                                       const mlpv_lpvsyn_of_result *r, double rate, mlpv_lpv_controller *K,
                                       double **buf, mlpv_error *err)
{
    if (!K || !buf) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    memset(K, 0, sizeof *K);
    *buf = NULL;
    if (!s || !sys || !r || !r->AK || r->nu != s->nu || r->ny != s->ny || s->nu > MLPV_LPV_CTRL_MAX_IO ||
        s->ny > MLPV_LPV_CTRL_MAX_IO)
        return MLPV_FAIL(err, MLPV_EINVAL, "controller and spec do not match");
    int n = r->npoints, nk = r->nx, nu = r->nu, ny = r->ny;
    size_t sz = (size_t)nk * nk + (size_t)nk * ny + (size_t)nu * nk + (size_t)nu * ny;
    double *b = malloc(((size_t)n * sz + (size_t)n + 1) * sizeof *b);
    if (!b) return MLPV_FAIL(err, MLPV_ENOMEM, "controller");
    double *kn = b, *A = kn + n, *B = A + (size_t)n * nk * nk, *C = B + (size_t)n * nk * ny,
           *D = C + (size_t)n * nu * nk;
    for (int k = 0; k < n; k++) {
        kn[k] = sys->param[0].values[k];
        controller_a(r, k, rate, A + (size_t)k * nk * nk);
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nk; i++) B[(size_t)k * nk * ny + i + (size_t)j * nk] = MLPV_AT(&r->BK[k], i, j);
        for (int j = 0; j < nk; j++)
            for (int i = 0; i < nu; i++) C[(size_t)k * nu * nk + i + (size_t)j * nu] = MLPV_AT(&r->CK[k], i, j);
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nu; i++) D[(size_t)k * nu * ny + i + (size_t)j * nu] = MLPV_AT(&r->DK[k], i, j);
    }
    K->npoints = n, K->nk = nk, K->nu = nu, K->ny = ny;
    K->knots = kn, K->A = A, K->B = B, K->C = C, K->D = D;
    K->susp_vehicle = s->susp_vehicle;
    for (int a = 0; a < nu; a++) K->actuator[a] = s->susp_vehicle ? 0 : s->actuator[a];
    for (int i = 0; i < ny && !s->susp_vehicle; i++) {
        K->sensor[i] = strtod(s->y[i] + 2, NULL);
        K->sensor_w[i] = s->y[i][0] == 'w';
    }
    *buf = b;
    return MLPV_OK;
}
